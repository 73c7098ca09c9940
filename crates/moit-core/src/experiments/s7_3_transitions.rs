//! Thesis 7.3 (fig. 7.11-7.13): walk → stance at a heel strike and stance → walk at
//! mid-stance, on the entrained walker's level gait and the passive walker's 0.0504 slope
//! gait (../shared/SPEC-CH5-7-8.md §2.5-2.6, AC-WS-1..3, AC-SW-1..4).

use super::{Comparison, Experiment};
use crate::Error;
use crate::scenario::Scenario;
use crate::sim::EventLog;
use crate::transition::{Planned, Primitive, Switcher};

fn switcher(walker: &str, plan: &[&str]) -> Result<Switcher, Error> {
    let mut sw = Switcher::new(&Scenario::builtin(walker)?)?;
    for p in plan {
        sw.plan(Planned::parse(p)?);
    }
    Ok(sw)
}

/// The post-strike states after `t`, their distance from `reference` (max norm over the
/// walker's angles and rates).
fn distances(log: &EventLog, t: f64, reference: &[f64]) -> Vec<f64> {
    log.events
        .iter()
        .filter(|e| e.t > t && e.guard_name == "heel-strike")
        .map(|e| (0..6).map(|i| (e.x_after[i] - reference[i]).abs()).fold(0.0, f64::max))
        .collect()
}

/// Whether a `support-leg` go at `pace` walks 40 steps and comes back to the cycle.
fn support_leg_recovers(pace: f64) -> Result<bool, Error> {
    let mut sw = switcher(
        "kneed-walker-cpg",
        &["stop@2", &format!("go@6,rule=support-leg,pace={pace}")],
    )?;
    let mut log = EventLog::default();
    if sw.run_until(60.0, &mut log).is_some() || sw.switches().len() < 2 {
        return Ok(false);
    }
    let reference = sw.reference().map_err(|m| Error::Invalid {
        field: "reference".into(),
        message: m,
    })?;
    let d = distances(&log, sw.switches()[1].t, &reference);
    Ok(d.len() >= 40 && d.last().is_some_and(|x| *x < 1e-3))
}

/// Thesis 7.3: the transitions, computed.
pub(super) fn run() -> Result<Experiment, Error> {
    let mut rows = stop_rows()?;
    // AC-WS-2: the least action a stop needs, against the step (point feet).
    let mut per_step = Vec::new();
    for walker in ["kneed-walker-cpg", "kneed-walker-cpg-slope", "kneed-walker"] {
        let mut sw = switcher(walker, &["stop@1,foot=0"])?;
        sw.run_until(3.0, &mut ());
        let s = &sw.switches()[0];
        let st = *sw.sim().system().as_stance().expect("standing");
        let need = s.hip_after.2 / (st.omega0 * (0.25 * st.d * st.d - s.states.1[0].powi(2)).sqrt());
        per_step.push((st.d, need, need * st.d * st.omega0 / s.hip_after.2));
    }
    rows.push(Comparison {
        quantity: "least speed action a stop needs (point feet): step d -> eps_min; eps_min d omega0 / v".into(),
        moit: per_step
            .iter()
            .map(|(d, e, k)| format!("{d:.4} m -> {e:.3}; {k:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        reference: "\"a smaller stepsize will require a bigger time scaling\": eps_min ~ 1/d (2 on level ground)".into(),
        agrees: per_step[0].2 > 1.99 && per_step[0].2 < 2.01 && per_step[0].0 < per_step[2].0 && per_step[0].1 > 1.0,
    });
    // AC-SW-1: the scaled go is on the time-scaled cycle.
    let mut sw = switcher("kneed-walker-cpg", &["stop@2", "go@6,pace=0.6"])?;
    let mut log = EventLog::default();
    sw.run_until(30.0, &mut log);
    let g = sw.switches().get(1).cloned();
    let gap = g.as_ref().map_or(f64::NAN, |g| {
        let d = distances(&log, g.t, &g.states.1);
        d.first().copied().unwrap_or(f64::NAN)
    });
    rows.push(Comparison {
        quantity: "scaled go at pace 0.6: first return - start (max norm)".into(),
        moit: format!("{gap:.1e}"),
        reference: "on the time-scaled cycle (< 1e-8, fig. 7.13)".into(),
        agrees: gap < 1e-8,
    });
    // AC-SW-2: the support-leg rule's range of start speeds that come back.
    let paces = [0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2];
    let mut ok = Vec::new();
    for p in paces {
        if support_leg_recovers(p)? {
            ok.push(p);
        }
    }
    let range = match (ok.first(), ok.last()) {
        (Some(a), Some(b)) => format!("[{a}, {b}] v*"),
        _ => "none".into(),
    };
    rows.push(Comparison {
        quantity: "support-leg go: start speeds that walk back onto the cycle (level CPG walker)".into(),
        moit: range,
        reference: "[0.8, 1.2] v* (spec AC-SW-2)".into(),
        agrees: ok.len() == paces.len(),
    });
    rows.extend(ramp_and_round_trip_rows()?);
    Ok(Experiment {
        section: "7.3",
        claim: "a walker stops into the stance at a heel strike with a speed action, and walks again from mid-stance onto its (time-scaled) cycle",
        rows,
        trace: None,
    })
}

/// AC-WS-1 and AC-WS-3: a stop with no action falls, with the automatic one it stands;
/// the hip is continuous.
fn stop_rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = Vec::new();
    // AC-WS-1: a stop with no action falls, with the automatic one it stands.
    for walker in ["kneed-walker-cpg", "kneed-walker"] {
        let mut bare = switcher(walker, &["stop@2,eps_speed=1,schedule=none"])?;
        let fell = bare.run_until(12.0, &mut ())
            .is_some_and(|o| o.code() == "fall");
        let mut sw = switcher(walker, &["stop@2"])?;
        sw.run_until(20.0, &mut ());
        let s = sw.switches()[0].clone();
        let stance = *sw.sim().system().as_stance().expect("standing");
        let wobble = sw.sim().state()[0].abs() / stance.q_s();
        rows.push(Comparison {
            quantity: format!("{walker}: stop, no action / speed action {:.3} + fast convergence", s.eps),
            moit: format!("falls: {fell}; stands: {}, wobble {wobble:.1e} q_s", sw.outcome().is_none()),
            reference: "falls / stands (fig. 7.11)".into(),
            agrees: fell && sw.outcome().is_none() && sw.primitive() == Primitive::Stand,
        });
        let jump = (s.hip_before.0 - s.hip_after.0)
            .abs()
            .max((s.hip_before.1 - s.hip_after.1).abs())
            .max((s.hip_before.2 - s.hip_after.2).abs());
        rows.push(Comparison {
            quantity: format!("{walker}: the stop's jump in hip position and speed (m, m/s)"),
            moit: format!("{jump:.1e}; the hip's vertical motion dropped: {:.4} J of {:.4} J", s.vertical_energy, s.kinetic_energy.0),
            reference: "continuous (< 1e-12)".into(),
            agrees: jump < 1e-12,
        });
    }
    Ok(rows)
}

/// AC-SW-3 and AC-SW-4.
fn ramp_and_round_trip_rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = Vec::new();
    // AC-SW-3 and AC-SW-4: the ramp, and the round trip on both gaits.
    let mut sw = switcher("kneed-walker-cpg", &["stop@2", "go@6,pace=0.6,ramp=0.02"])?;
    let mut log = EventLog::default();
    sw.run_until(60.0, &mut log);
    let reference = sw.reference().map_err(|m| Error::Invalid { field: "reference".into(), message: m })?;
    let d = sw.switches().get(1).map(|g| distances(&log, g.t, &reference)).unwrap_or_default();
    let after40 = d.get(40..).map_or(f64::NAN, |r| r.iter().copied().fold(0.0, f64::max));
    rows.push(Comparison {
        quantity: "ramp 0.02 per step from pace 0.6: distance to the own cycle after 40 steps".into(),
        moit: format!("{after40:.1e}"),
        reference: "< 1e-3".into(),
        agrees: after40 < 1e-3,
    });
    for walker in ["kneed-walker-cpg", "kneed-walker"] {
        let mut sw = switcher(walker, &["stop@2"])?;
        let mut log = EventLog::default();
        sw.run_until(3.0, &mut log);
        let t_stop = sw.switches()[0].t;
        sw.plan(Planned::parse(&format!("go@{}", t_stop + 10.0))?);
        let o = sw.run_until(t_stop + 60.0, &mut log);
        let t_go = sw.switches().get(1).map_or(f64::INFINITY, |g| g.t);
        let steps = log.events.iter().filter(|e| e.t > t_go && e.guard_name == "heel-strike").count();
        rows.push(Comparison {
            quantity: format!("{walker}: walk, stop, stand 10 s, walk again: steps without a fall"),
            moit: format!("{steps} (went at {:.2} s)", t_go),
            reference: ">= 30".into(),
            agrees: o.is_none() && steps >= 30,
        });
    }
    Ok(rows)
}
