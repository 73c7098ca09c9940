//! Thesis 7.2 (fig. 7.5-7.10) and 7.3.1's knee bending (fig. 7.12): the speed action
//! stretches the stance's basin along `q̇`, fast convergence shrinks its wobble, a CPG
//! entrains it without enlarging its support region, a lower hip restores the support
//! (../shared/SPEC-CH5-7-8.md §2.4, AC-ST-3, 5-9).

use super::s7_1_stance::{V0, run_from, stance_of};
use super::{Comparison, Experiment, row, trace_of};
use crate::Error;
use crate::scenario::Scenario;
use crate::sim::{EventLog, Simulation};

fn scenario(name: &str, sets: &[&str]) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin(name)?;
    for a in sets {
        s.set(a)?;
    }
    Ok(s)
}

/// The largest start speed `(0, v)` (the rest of the state the scenario's) that stands
/// for 20 s, by bisection to 3e-9 m/s: the edge of a stance's support along `q̇`.
pub fn largest_standing_speed(s: &Scenario) -> Result<f64, Error> {
    let (mut lo, mut hi) = (0.0, 3.0);
    for _ in 0..30 {
        let v = 0.5 * (lo + hi);
        let mut x = s.initial.clone();
        x[0] = 0.0;
        x[1] = v;
        if run_from(s, &x, 20.0)?.0.code() == "time-up" {
            lo = v;
        } else {
            hi = v;
        }
    }
    Ok(lo)
}

/// The least speed action that keeps `(0, v0)` standing, by bisection on `speed`.
fn least_speed(base: &Scenario) -> Result<f64, Error> {
    let (mut lo, mut hi) = (1.0, 3.0);
    for _ in 0..30 {
        let e = 0.5 * (lo + hi);
        let mut s = base.clone();
        s.set(&format!("speed={e}"))?;
        if run_from(&s, &[0.0, V0], 10.0)?.0.code() == "time-up" {
            hi = e;
        } else {
            lo = e;
        }
    }
    Ok(hi)
}

/// Thesis 7.2: the speed and energy actions on the stance, the CPG, the knees.
pub(super) fn run() -> Result<Experiment, Error> {
    let plain = scenario("stance", &[])?;
    let m = stance_of(&plain)?;
    let eps_min = least_speed(&plain)?;
    let speed = scenario("stance", &["speed=1.6"])?;
    let period = 2.0 * std::f64::consts::PI / (1.6 * m.omega0);
    let mut sim = Simulation::new(speed.build()?, 0, &[0.0, V0], super::s7_1_stance::opts(60.0))?;
    sim.run_until(0.25 * period, &mut ());
    let amplitude = sim.state()[0];
    let wobbles = run_from(&speed, &[0.0, V0], 50.0 * period)?.0.code() == "time-up";
    let (halving, after7) = fast_convergence()?;
    // Entrainment, and the claim that it does not enlarge the support region.
    let cpg = scenario("stance-entrained", &[])?;
    let with = largest_standing_speed(&cpg)?;
    let without = largest_standing_speed(&scenario("stance-entrained", &["h_o=0"])?)?;
    let cycle = crate::cycle::scenario_cycle(&cpg, &crate::metrics::MetricsOptions::default())
        .map_err(super::analysis_error("7.2"))?;
    let mut rows = vec![
        row("least speed action for the heel strike (0, 1.09)", eps_min, 1.198, 1e-3),
        row("  ... against v0 / (omega0 q_s)", eps_min, V0 / (m.omega0 * m.q_s()), 1e-6),
        row("amplitude under the speed action 1.6 (m, fig. 7.9)", amplitude, 0.2144, 1e-4),
        Comparison {
            quantity: "speed action 1.6: stands 50 periods (\"wobbles endlessly\")".into(),
            moit: wobbles.to_string(),
            reference: "true".into(),
            agrees: wobbles,
        },
        row("fast convergence 1.6 / 0.8: centre speed per half swing", halving, 0.5, 1e-8),
        Comparison {
            quantity: "fast convergence: amplitude after 7 half swings / first (fig. 7.10)".into(),
            moit: format!("{after7:.5}"),
            reference: "< 0.01".into(),
            agrees: after7 < 0.01,
        },
        Comparison {
            quantity: "CPG entrainment: a stable limit cycle forms (7.2.1)".into(),
            moit: format!(
                "period {:.4} s, |multiplier| max {:.3}",
                cycle.period(),
                cycle.max_abs_multiplier()
            ),
            reference: "a limit cycle".into(),
            agrees: cycle.is_stable(),
        },
        Comparison {
            quantity: "largest standing start speed, with / without the CPG".into(),
            moit: format!("{with:.4} / {without:.4} = {:.3}", with / without),
            reference: "\"entrainment does not boost the stability\": [0.9, 1.1]".into(),
            agrees: (0.9..=1.1).contains(&(with / without)),
        },
    ];
    rows.extend(knee_rows()?);
    Ok(Experiment {
        section: "7.2",
        claim: "the speed action enlarges the stance's basin, speed and energy actions by quarters make the wobble converge fast, a CPG entrains it but does not enlarge its support, bent knees restore the support",
        rows,
        trace: Some((
            "stance-fast".into(),
            trace_of(&scenario("stance-fast", &[])?, 8.0, 0.01)?,
            "q".into(),
            "q_dot".into(),
        )),
    })
}

/// Fast convergence 1.6 / 0.8 from the heel strike: the first centre speed over `v0`
/// and the 8th turn's amplitude over the first.
fn fast_convergence() -> Result<(f64, f64), Error> {
    // Fast convergence: the centre speeds at the "centre" events.
    let fast = scenario("stance-fast", &[])?;
    let mut run = Simulation::new(fast.build()?, fast.initial_mode, &fast.initial, fast.sim)?;
    let mut log = EventLog::default();
    run.run(&mut log);
    let centres: Vec<f64> = log.after("centre").map(|x| x[1].abs()).collect();
    let turns: Vec<f64> = log.after("turn").map(|x| x[0].abs()).collect();
    let halving = centres.first().map_or(f64::NAN, |c| c / V0);
    let after7 = turns.get(7).zip(turns.first()).map_or(f64::NAN, |(a, b)| a / b);
    Ok((halving, after7))
}

/// Knee bending (the geometric region): the least action against the hip height.
fn knee_rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = Vec::new();
    // Knee bending (geometric region): the least action against the hip height.
    let h0 = (1.0f64 - 0.4727f64.powi(2) / 4.0).sqrt();
    let hb = (1.0f64 - 0.4727f64.powi(2)).sqrt();
    let mut knees = Vec::new();
    let mut needed = Vec::new();
    for h in [h0, 0.95, 0.92, 0.9, hb] {
        let st = stance_of(&scenario("stance", &["region=geometric", &format!("h={h}")])?)?;
        needed.push(st.least_speed_action(V0));
        knees.push(format!("h {h:.4}: {:.3}", st.least_speed_action(V0)));
    }
    let falls = needed.windows(2).all(|w| w[1] < w[0]);
    let straight = stance_of(&scenario("stance", &["region=geometric", &format!("h={h0}")])?)?;
    let bent = stance_of(&scenario("stance", &["region=geometric", &format!("h={hb}")])?)?;
    rows.push(Comparison {
        quantity: "knees straight (geometric region, h = h0): q_s".into(),
        moit: format!("{:.4} m", straight.q_s()),
        reference: "the foot only, 0.05 m (\"the support region is very small\")".into(),
        agrees: (straight.q_s() - 0.05).abs() < 1e-12,
    });
    rows.push(row(
        "knees bent to h_b = 0.8812: least speed action",
        bent.least_speed_action(V0),
        1.141,
        1e-3,
    ));
    rows.push(Comparison {
        quantity: "least speed action against the hip height (fig. 7.12)".into(),
        moit: knees.join("; "),
        reference: "falls as the hip lowers".into(),
        agrees: falls,
    });
    Ok(rows)
}
