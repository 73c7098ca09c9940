//! Thesis 1.3.3: the ship's two postures. Upright (`q = 0`) is an attractor, capsized
//! (`q = pi`) a saddle of the roll flow, and a start at `q = 3` rad flows from the
//! repeller to the attractor.

use super::{Comparison, Experiment, row, trace_of};
use crate::Error;
use crate::analysis::{EquilibriumKind, classify_equilibrium};
use crate::models::Ship;
use crate::scenario::Scenario;

/// Thesis 1.3.3: the equilibria of the ship and the heel after 40 s.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("ship")?;
    let ship = Ship::from_params(&s.params);
    let kind0 = classify_equilibrium(&ship, 0, &[0.0, 0.0], &[0.0]);
    let kind_pi = classify_equilibrium(&ship, 0, &[std::f64::consts::PI, 0.0], &[0.0]);
    let trace = trace_of(&s, 40.0, 0.02)?;
    let last = trace.rows.last().map(|r| r.x[0]).unwrap_or(f64::NAN);
    Ok(Experiment {
        section: "1.3.3",
        claim: "the ship has one attractive and one repelling posture; flows go from the repeller to the attractor",
        rows: vec![
            Comparison {
                quantity: "upright posture q = 0".into(),
                moit: format!("{kind0:?}"),
                reference: "attractive".into(),
                agrees: kind0 == EquilibriumKind::Attractor,
            },
            Comparison {
                quantity: "capsized posture q = pi".into(),
                moit: format!("{kind_pi:?}"),
                reference: "repelling".into(),
                agrees: kind_pi == EquilibriumKind::Saddle,
            },
            row("heel after 40 s from q = 3 rad", last, 0.0, 1e-3),
        ],
        trace: Some(("ship".into(), trace, "q".into(), "q_dot".into())),
    })
}
