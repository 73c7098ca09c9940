//! Thesis 6.2.2 (fig. 6.20-6.33): retargeting. The entrained walker of
//! `kneed-walker-cpg-slope` (the same CPG throughout) keeps a stable limit cycle when its
//! body changes (mass distribution `alpha_m`, leg length ratio `alpha_l`, unbalanced legs
//! `alpha_b`) and on other slopes.

use super::{Comparison, Experiment};
use crate::Error;
use crate::analysis::{FixedPoint, NewtonOptions};
use crate::integrate::Method;
use crate::models::walker_cpg::{
    EntrainedCycle, with_length_ratio, with_mass_ratio, with_unbalance_ratio,
};
use crate::models::{KneedWalker, KneedWalkerCpg};
use crate::scenario::Scenario;
use crate::sim::{SimOptions, Simulation};

/// Thesis 6.2.2 (fig. 6.20-6.33): the entrained walker of `kneed-walker-cpg-slope` (the
/// same CPG throughout) retargeted to other bodies and slopes. Each body's cycle is
/// followed from the default body's by continuation in the ratio (12 geometric steps;
/// [`crate::models::KneedWalkerCpg::continued_cycle`]); the unbalanced walker's
/// period-two gait by Newton on the two-step map, `α_b` raised in steps of 0.1.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("kneed-walker-cpg-slope")?;
    let m = KneedWalkerCpg::from_params(&s.params);
    let sim = SimOptions {
        t_max: 5.0,
        ..SimOptions::with_method(Method::dop853(1e-10))
    };
    let newton = NewtonOptions {
        tol: 1e-7,
        ..NewtonOptions::default()
    };
    let mut rows = mass_rows(&m, sim, &newton);
    rows.extend(length_rows(&m, sim, &newton));
    rows.extend(unbalanced_rows(&m, sim, &newton));
    rows.extend(slope_rows(&m, sim, &newton));
    Ok(Experiment {
        section: "6.2.2",
        claim: "retargeting: the entrained walker keeps a stable limit cycle when its body \
                changes (mass distribution alpha_m, leg length ratio alpha_l, unbalanced legs \
                alpha_b) and on other slopes",
        rows,
        trace: None,
    })
}

/// A continued cycle as `(period, step length, fixed point)`, what [`gait_row`] shows.
fn gait(c: Result<EntrainedCycle, String>) -> Result<(f64, f64, FixedPoint), String> {
    c.map(|c| (c.fixed_point.period, c.step_length, c.fixed_point))
}

/// Fig. 6.20-6.23: the hip's mass ratio `alpha_m` from 0.3 to 14, a row per body and one
/// for the trend of the step length.
fn mass_rows(m: &KneedWalkerCpg, sim: SimOptions, newton: &NewtonOptions) -> Vec<Comparison> {
    let w = *m.walker();
    let start = KneedWalkerCpg::SLOPE_FIXED_POINT;
    let mut rows = Vec::new();
    let mut steps_by_mass = Vec::new();
    for a in [0.3, 5.0, 10.0, 14.0] {
        let c = m.continued_cycle(&start, 10.0, a, 12, sim, newton, |r| {
            with_mass_ratio(&w, r)
        });
        if let Ok(c) = &c {
            steps_by_mass.push((a, c.step_length));
        }
        if a != 10.0 {
            rows.push(gait_row(
                format!("alpha_m = {a} (default 10): period / step / speed / |λ|max"),
                "fig. 6.20-6.23",
                gait(c),
            ));
        }
    }
    let heavier: Vec<f64> = steps_by_mass
        .iter()
        .filter(|(a, _)| *a >= 5.0)
        .map(|&(_, l)| l)
        .collect();
    rows.push(Comparison {
        quantity: "step length at alpha_m = 5, 10, 14".into(),
        moit: heavier
            .iter()
            .map(|l| format!("{l:.4}"))
            .collect::<Vec<_>>()
            .join(" / ")
            + " m",
        reference: "a heavier hip takes a bigger step (fig. 6.20-6.23)".into(),
        agrees: heavier.len() == 3 && heavier.windows(2).all(|p| p[0] < p[1]),
    });
    rows
}

/// Fig. 6.24-6.27: the leg length ratio `alpha_l`.
fn length_rows(m: &KneedWalkerCpg, sim: SimOptions, newton: &NewtonOptions) -> Vec<Comparison> {
    let w = *m.walker();
    let start = KneedWalkerCpg::SLOPE_FIXED_POINT;
    let mut rows = Vec::new();
    for a in [0.5, 0.7, 1.3] {
        let c = m.continued_cycle(&start, 1.0, a, 12, sim, newton, |r| {
            with_length_ratio(&w, r)
        });
        rows.push(gait_row(
            format!("alpha_l = {a} (default 1): period / step / speed / |λ|max"),
            "fig. 6.24-6.27",
            gait(c),
        ));
    }
    rows
}

/// Fig. 6.28: unbalanced legs `alpha_b`, whose gait is period two: Newton on the two-step
/// map, each ratio started from the previous one's fixed point.
fn unbalanced_rows(
    m: &KneedWalkerCpg,
    sim: SimOptions,
    newton: &NewtonOptions,
) -> Vec<Comparison> {
    let w = *m.walker();
    let start = KneedWalkerCpg::SLOPE_FIXED_POINT;
    let mut rows = Vec::new();
    let mut guess = start.to_vec();
    for a in [1.1, 1.2, 1.3] {
        let c = m.with_walker(with_unbalance_ratio(&w, a));
        let (_, x0) = c.default_initial();
        let g = c
            .two_step_map(&x0, sim)
            .and_then(|map| map.fixed_point(&guess, newton))
            .map_err(|e| e.to_string());
        // The first of the two steps, walked from the fixed point again: the gait must split
        // into two different steps (a period-one gait walked twice would be no answer).
        let first = g.as_ref().ok().and_then(|fp| {
            let mut run = Simulation::new(&c, KneedWalker::KNEE_FREE, &fp.x, sim).ok()?;
            run.run_to_event(5.0, &mut (), KneedWalker::is_heel_strike)
                .ok()?;
            // From the return state, whose x_foot holds the two steps already.
            Some(run.state()[6] - fp.x[6])
        });
        let both = g.as_ref().ok().map(|fp| fp.x[6]);
        if let Ok(fp) = &g {
            guess.clone_from(&fp.y);
        }
        let mut row = gait_row(
            format!(
                "alpha_b = {a} (left/right leg mass; period-two gait): two steps' period / \
                 length / speed / |λ|max; the two steps"
            ),
            "two different steps, fig. 6.28",
            g.map(|fp| (fp.period, fp.x[6], fp)),
        );
        if let (Some(l1), Some(both)) = (first, both) {
            let split = l1 - (both - l1);
            row.moit += &format!("; {l1:.4} + {:.4} m", both - l1);
            row.agrees &= split.abs() > 1e-3;
        } else {
            row.agrees = false;
        }
        rows.push(row);
    }
    rows
}

/// Fig. 6.30-6.33: the default body on other slopes.
fn slope_rows(m: &KneedWalkerCpg, sim: SimOptions, newton: &NewtonOptions) -> Vec<Comparison> {
    let w = *m.walker();
    let mut rows = Vec::new();
    for slope in [0.0, 0.02, 0.08] {
        let c = m.with_walker(KneedWalker { slope, ..w });
        let (_, x0) = c.default_initial();
        let y: Vec<f64> = crate::models::walker_cpg::STEP_MAP_FREE
            .iter()
            .map(|&i| x0[i])
            .collect();
        let g = c
            .entrained_cycle(&y, sim, newton)
            .map_err(|e| e.to_string());
        rows.push(gait_row(
            format!("slope {slope} rad (default 0.0504): period / step / speed / |λ|max"),
            "fig. 6.30-6.33",
            gait(g),
        ));
    }
    rows
}

/// One retargeted gait as a row: period, step, speed and `|λ|max` against "a stable limit
/// cycle"; a cycle lost on the way (or unstable) disagrees.
fn gait_row(
    quantity: String,
    figure: &str,
    gait: Result<(f64, f64, FixedPoint), String>,
) -> Comparison {
    let reference = format!("keeps a stable limit cycle ({figure})");
    match gait {
        Ok((period, step, fp)) => Comparison {
            quantity,
            moit: format!(
                "{period:.4} s / {step:.4} m / {:.4} m/s / {:.3}{}",
                step / period,
                fp.max_abs_multiplier(),
                if fp.is_stable() { "" } else { " (unstable)" }
            ),
            reference,
            agrees: fp.is_stable() && step > 0.05 && period > 0.2,
        },
        Err(e) => Comparison {
            quantity,
            moit: format!("no cycle: {e}"),
            reference,
            agrees: false,
        },
    }
}
