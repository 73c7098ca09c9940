//! Thesis 6.2.1: entrainment. On level ground the passive walker stops or falls; with the
//! CPG at the hip it settles to a smaller stable cycle, recovers from pushes and pulls
//! within a few steps (on the level gait and on the slope gait of 0.0504 rad), and from a
//! big or a small first step (fig. 6.16-6.19).

use super::{Comparison, Experiment, analysis_error, trace_of};
use crate::Error;
use crate::analysis::{AnalysisError, Convergence};
use crate::metrics::{
    Cycle, GaitRecovery, MetricsOptions, RecoveryTolerance, gait_recovery, scenario_cycle,
};
use crate::scenario::Scenario;
use crate::sim::{SimOptions, Simulation};

/// Thesis 6.2.1 with the default cycle-finding options.
pub(super) fn run() -> Result<Experiment, Error> {
    entrainment(&MetricsOptions::default()).map_err(analysis_error("6.2.1"))
}

/// "A few steps" of thesis 6.2.1, for the pushes' `agrees`.
const FEW_STEPS: usize = 5;

/// The pushes and pulls of experiment 6.2.1: `(what, Δq̇1 in rad/s, when as a fraction
/// of the period after heel strike)`. A push forward speeds the stance leg's forward
/// rotation (`Δq̇1 < 0`; the level cycle's `q̇1` after heel strike is -0.393 rad/s).
/// Thesis 6.2.1 pushes "at the end of the first step": just after its heel strike here.
const PUSHES: [(&str, f64, f64); 6] = [
    ("push", -0.1, 0.0),
    ("push", -0.2, 0.0),
    ("pull", 0.02, 0.0),
    ("pull", 0.04, 0.0),
    ("push", -0.1, 0.5),
    ("pull", 0.04, 0.5),
];

/// Thesis 6.2.1: the passive walker on level ground, the entrained one, pushes and pulls.
fn entrainment(opts: &MetricsOptions) -> Result<Experiment, AnalysisError> {
    let mut passive = Scenario::builtin("kneed-walker")?;
    passive.set("slope=0")?;
    let mut sim = passive.simulation()?;
    let outcome = sim.run(&mut ());
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let c = scenario_cycle(&s, opts)?;
    let mut rows = vec![
        Comparison {
            quantity: "passive walker on level ground".into(),
            moit: outcome.to_string(),
            reference: "stops or falls".into(),
            agrees: matches!(outcome.code(), "fall" | "rest" | "zeno"),
        },
        Comparison {
            quantity: "entrained walker on level ground: period / step / |λ|max".into(),
            moit: format!(
                "{:.4} s / {:.4} m / {:.3}",
                c.period(),
                c.step_length.unwrap_or(f64::NAN),
                c.max_abs_multiplier()
            ),
            reference: "a stable cycle with a smaller step than on the slope (0.4727 m)".into(),
            agrees: c.is_stable() && c.step_length.is_some_and(|l| l < 0.4727),
        },
    ];
    rows.extend(level_pushes(&s, &c)?);
    rows.extend(slope_pushes(opts)?);
    rows.extend(first_steps(&s, &c)?);
    Ok(Experiment {
        section: "6.2.1",
        claim: "on level ground the passive walker stops or falls; with the CPG at the hip it settles to a smaller stable cycle; the entrained walker recovers from pushes and pulls within a few steps (level gait and slope gait), and from a big or a small first step",
        rows,
        trace: Some((
            "kneed-walker-cpg".into(),
            trace_of(&s, 10.0, 0.002)?,
            "q1".into(),
            "q1_dot".into(),
        )),
    })
}

/// The pushes and pulls of [`PUSHES`] on the level gait `c` of `s`, a row each, and the
/// worst number of steps until the step length is back.
fn level_pushes(s: &Scenario, c: &Cycle) -> Result<Vec<Comparison>, AnalysisError> {
    let mut rows = Vec::new();
    let tol = RecoveryTolerance::default();
    let mut strides = Vec::new();
    for (what, dv, at) in PUSHES.iter().map(|&(w, dv, f)| (w, dv, f * c.period())) {
        let r = push_recovery(s, c, dv, at)?;
        let after = |n: Option<usize>| {
            n.map_or(format!("not within {} steps", tol.horizon), |n| {
                format!("{n}")
            })
        };
        let moit = match &r.failure {
            Some(why) => format!("fell: {why}"),
            None => format!(
                "first step {:.3} m ({:+.0}%); steps off the cycle's period (2%): {}, off its step length (5%): {}; within {:.0e} of the cycle after {} steps",
                r.step_lengths.first().copied().unwrap_or(f64::NAN),
                100.0
                    * (r.step_lengths.first().copied().unwrap_or(f64::NAN)
                        / c.step_length.unwrap_or(f64::NAN)
                        - 1.0),
                after(r.period_after),
                after(r.step_after),
                tol.state,
                after(r.converged_after),
            ),
        };
        strides.push(r.step_after);
        rows.push(Comparison {
            quantity: format!("{what} dq1_dot = {dv:+} rad/s, {at:.3} s after heel strike: walks on, rhythm back"),
            moit,
            reference: format!(
                "recovered: no fall, the period within {:.0}% of the cycle's after at most {FEW_STEPS} steps (thesis: \"converges to the limit cycle within next a few period\")",
                100.0 * tol.period
            ),
            agrees: r.failure.is_none() && r.period_after.is_some_and(|n| n <= FEW_STEPS),
        });
    }
    let worst = strides
        .iter()
        .map(|n| n.unwrap_or(usize::MAX))
        .max()
        .unwrap_or(0);
    rows.push(Comparison {
        quantity: format!(
            "steps until the step length stays within {:.0}% of the cycle's, worst of the pushes and pulls above",
            100.0 * tol.step_length
        ),
        moit: format!(
            "{} steps (the level gait's slow speed mode, |λ| = {:.3}: a step's excess over the cycle's shrinks by about that factor per step)",
            if worst == usize::MAX { format!("more than {}", tol.horizon) } else { worst.to_string() },
            c.max_abs_multiplier()
        ),
        reference: format!("a few (at most {FEW_STEPS}) for a push; \"several steps\" for a pull"),
        agrees: worst <= FEW_STEPS,
    });
    Ok(rows)
}

/// The same pushes and pulls on the entrained gait of the thesis's slope (0.0504 rad,
/// the "normal stable gait" the thesis's characters start from), where the slowest mode
/// is faster (|λ|max 0.53 against the level gait's 0.88).
fn slope_pushes(opts: &MetricsOptions) -> Result<Vec<Comparison>, AnalysisError> {
    let tol = RecoveryTolerance::default();
    let mut rows = Vec::new();
    let slope = Scenario::builtin("kneed-walker-cpg-slope")?;
    let cs = scenario_cycle(&slope, opts)?;
    for (what, dv, at) in PUSHES.iter().map(|&(w, dv, f)| (w, dv, f * cs.period())) {
        let r = push_recovery(&slope, &cs, dv, at)?;
        let n =
            |n: Option<usize>| n.map_or(format!("more than {}", tol.horizon), |n| n.to_string());
        rows.push(Comparison {
            quantity: format!(
                "slope gait (0.0504 rad): {what} dq1_dot = {dv:+} rad/s, {at:.3} s after heel strike: rhythm and stride back"
            ),
            moit: match &r.failure {
                Some(why) => format!("fell: {why}"),
                None => format!(
                    "steps off the period (2%): {}, off the step length (5%): {}; within {:.0e} of the cycle after {} steps",
                    n(r.period_after),
                    n(r.step_after),
                    tol.state,
                    n(r.converged_after)
                ),
            },
            reference: format!(
                "within a few (at most {FEW_STEPS}) steps (\"converges to the limit cycle within next a few period\")"
            ),
            agrees: r.failure.is_none()
                && r.period_after.is_some_and(|n| n <= FEW_STEPS)
                && r.step_after.is_some_and(|n| n <= FEW_STEPS),
        });
    }
    Ok(rows)
}

/// Fig. 6.16-6.19: a big or a small first step. The level cycle's post-strike angles
/// and rates scaled by k (the feet stay on the ground, the CPG starts on its cycle),
/// then the step map until back within 1e-3 of the cycle (tests/thesis_6_2_1_entrainment.rs
/// bisects the smallest start recovered: 0.4 x).
fn first_steps(s: &Scenario, c: &Cycle) -> Result<Vec<Comparison>, AnalysisError> {
    let mut rows = Vec::new();
    let walker = crate::models::KneedWalkerCpg::from_params(&s.params);
    let (_, base) = walker.default_initial();
    let map = walker.step_map(&base, s.sim)?;
    let y_star = &c.fixed_point.y;
    for (what, k) in [("big", 3.0), ("small", 0.7)] {
        let mut y0 = y_star.clone();
        for v in &mut y0[..6] {
            *v *= k;
        }
        let first = map.apply(&y0).map(|r| r.x[6]);
        let back = map.convergence(&y0, y_star, 1e-3, 120);
        let cycle_step = c.step_length.unwrap_or(f64::NAN);
        rows.push(Comparison {
            quantity: format!(
                "a {what} first step: the level cycle's post-strike angles and rates x {k}"
            ),
            moit: match (&first, &back) {
                (Ok(l), Convergence::Converged { steps }) => format!(
                    "first step {l:.3} m ({:.2} x the cycle's {cycle_step:.3} m); within 1e-3 of the cycle after {steps} steps",
                    l / cycle_step
                ),
                (Err(e), _) => format!("no first step: {e}"),
                (_, other) => format!("not recovered: {other:?}"),
            },
            reference: "recovered: back to the same cycle (fig. 6.16-6.19)".into(),
            agrees: first.is_ok() && matches!(back, Convergence::Converged { steps } if steps <= 50),
        });
    }
    Ok(rows)
}

/// A push (`dv < 0`) or a pull on `q1_dot` of the cycle `c` of scenario `s`, `at` seconds
/// after a heel strike, and how the gait recovers ([`gait_recovery`]).
fn push_recovery(s: &Scenario, c: &Cycle, dv: f64, at: f64) -> Result<GaitRecovery, AnalysisError> {
    let model = s.build()?;
    let spec = model
        .cycle_spec()
        .ok_or_else(|| crate::metrics::no_cycle(s.model))?;
    let tol = RecoveryTolerance::default();
    let o = SimOptions {
        t_max: 1e4,
        ..s.sim
    };
    let mut sim = Simulation::new(model.as_ref(), spec.mode, &c.state, o)?;
    if let Some(outcome) = sim.run_until(at, &mut ()) {
        return Err(AnalysisError::LeftDomain(outcome));
    }
    crate::models::push(&mut sim, &[dv, 0.0, 0.0])?;
    Ok(gait_recovery(
        &mut sim,
        &spec,
        &c.fixed_point.y,
        c.step_length.unwrap_or(f64::NAN),
        c.period(),
        at,
        &tol,
    ))
}

