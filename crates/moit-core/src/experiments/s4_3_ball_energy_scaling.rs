//! Thesis 4.3: the energy scaling `g_e = [eps^2 q, eps q_dot]` with `eps = sqrt 2` is a
//! symmetry of the bouncing ball: it maps the drop from 5 onto the drop from 10 with time
//! scaled by `eps`.

use super::{Comparison, Experiment, trace_of};
use crate::Error;
use crate::symmetry::{Action, conjugacy_error};
use crate::models::BouncingBall;
use crate::scenario::Scenario;

/// Thesis 4.3: the conjugacy error of the energy scaling over 8 s (Dop853 at 1e-12).
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("bouncing-ball")?;
    let ball = BouncingBall::from_params(&s.params);
    let eps = 2f64.sqrt();
    let mut o = s.sim;
    o.integrator = crate::integrate::Method::dop853(1e-12);
    let (err, _) = conjugacy_error(
        &ball,
        &Action::energy_scaling(1, eps, 2.0),
        0,
        &[5.0, 0.0],
        8.0,
        0.02,
        o,
    )?;
    Ok(Experiment {
        section: "4.3",
        claim: "g_e = [eps^2 q, eps q_dot], eps = sqrt 2, maps the drop from 5 onto the drop from 10 (t -> eps t)",
        rows: vec![Comparison {
            quantity: "max |g_e(x_5(t)) - x_10(eps t)| over 8 s".into(),
            moit: format!("{err:.2e}"),
            reference: "0 (a symmetry)".into(),
            agrees: err < 1e-7,
        }],
        trace: Some((
            "bouncing-ball-drop-10".into(),
            trace_of(&Scenario::builtin("bouncing-ball-drop-10")?, 10.0, 0.005)?,
            "q".into(),
            "q_dot".into(),
        )),
    })
}
