//! Thesis 7.1 (fig. 7.2-7.4): the stance primitive, a spring in double support over feet
//! `d` apart, the end of the stance beyond `q_s = d/2 + l_f`; its basin is the ellipse
//! `q² + (q̇/ω0)² < q_s²` (../shared/SPEC-CH5-7-8.md §2.4, AC-ST-1, 2, 4).

use super::{Comparison, Experiment, row, trace_of};
use crate::Error;
use crate::hybrid::Invariants;
use crate::integrate::Method;
use crate::models::{Model, Stance};
use crate::scenario::Scenario;
use crate::sim::{Outcome, SimOptions, Simulation};

/// The walker's hip speed just after heel strike on the 0.0504 slope (m/s).
pub(super) const V0: f64 = 1.09;

pub(super) fn opts(t_max: f64) -> SimOptions {
    let mut o = SimOptions::with_method(Method::dop853(1e-12));
    o.t_max = t_max;
    o
}

/// A run of the scenario's model from `x` (its mode from the state) for `t` seconds.
pub(super) fn run_from(
    s: &Scenario,
    x: &[f64],
    t: f64,
) -> Result<(Outcome, Simulation<Box<dyn Model>>), Error> {
    let model = s.build()?;
    let mode = model.mode_at(0, x);
    let mut sim = Simulation::new(model, mode, x, opts(t))?;
    let o = sim.run(&mut ());
    Ok((o, sim))
}

pub(super) fn stance_of(s: &Scenario) -> Result<Stance, Error> {
    Ok(*s.build()?.as_stance().expect("a stance model"))
}

/// Thesis 7.1: the stance's closed forms and its basin, computed.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("stance")?;
    let m = stance_of(&s)?;
    let (qs, w0) = (m.q_s(), m.omega0);
    let period = 2.0 * std::f64::consts::PI / w0;
    let fall_t = match run_from(&s, &[0.0, V0], 5.0)?.0 {
        Outcome::Terminated { t, .. } => t,
        _ => f64::NAN,
    };
    let (_, long) = run_from(&s, &[0.1, 0.6], 50.0 * period)?;
    let drift = (Invariants::energy(&m, 0, long.state()) - Invariants::energy(&m, 0, &[0.1, 0.6]))
        .abs();
    // A 41 × 41 grid of starts against the ellipse (cell centres on it skipped).
    let (mut cells, mut matching) = (0, 0);
    for i in 0..41 {
        for j in 0..41 {
            let q = qs * (-1.2 + 2.4 * i as f64 / 40.0);
            let v = w0 * qs * (-1.2 + 2.4 * j as f64 / 40.0);
            let r = ((q / qs).powi(2) + (v / (w0 * qs)).powi(2)).sqrt();
            if (r - 1.0).abs() < 1e-6 {
                continue;
            }
            cells += 1;
            let stands = run_from(&s, &[q, v], 0.5 * period + 0.1)?.0.code() == "time-up";
            matching += (stands == (r < 1.0)) as usize;
        }
    }
    // Fig. 7.4: feet and foot twice as far apart, the portrait twice as large.
    let mut big = s.clone();
    big.set("d=0.9454")?;
    big.set("foot=0.1")?;
    let (_, a) = run_from(&s, &[0.05, 0.7], 3.3)?;
    let (_, b) = run_from(&big, &[0.1, 1.4], 3.3)?;
    let conj = (b.state()[0] - 2.0 * a.state()[0])
        .abs()
        .max((b.state()[1] - 2.0 * a.state()[1]).abs());
    Ok(Experiment {
        section: "7.1",
        claim: "standing is a fixed-point primitive: a spring inside the support region, whose basin is the ellipse q^2 + (q'/omega0)^2 < q_s^2, scaling with the feet (fig. 7.3, 7.4)",
        rows: vec![
            row("omega0 = sqrt(g/h) (rad/s)", w0, 3.1774, 1e-4),
            row("q_s = d/2 + foot (m)", qs, 0.28635, 1e-9),
            row("fall time from the heel strike (0, 1.09), no action (s)", fall_t, 0.3108, 2e-4),
            row(
                "  ... against asin(omega0 q_s / v0) / omega0 (s)",
                fall_t,
                (w0 * qs / V0).asin() / w0,
                1e-6,
            ),
            Comparison {
                quantity: "energy drift over 50 periods from (0.1, 0.6) (J/kg)".into(),
                moit: format!("{drift:.2e}"),
                reference: "conserved (< 1e-10)".into(),
                agrees: drift < 1e-10,
            },
            Comparison {
                quantity: "41 x 41 starts: stand exactly inside the ellipse".into(),
                moit: format!("{matching} of {cells}"),
                reference: "all".into(),
                agrees: matching == cells,
            },
            Comparison {
                quantity: "feet x2: the run from 2 x0 is 2 x(t) (fig. 7.4)".into(),
                moit: format!("{conj:.1e}"),
                reference: "conjugate (< 1e-9)".into(),
                agrees: conj < 1e-9,
            },
        ],
        trace: Some((
            "stance".into(),
            trace_of(&s, 10.0, 0.01)?,
            "q".into(),
            "q_dot".into(),
        )),
    })
}
