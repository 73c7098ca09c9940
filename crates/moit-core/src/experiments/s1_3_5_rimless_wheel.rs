//! Thesis 1.3.5: the rimless wheel rolls on a limit cycle. Its post-strike speed and
//! Floquet multiplier against the closed forms (`cot(2a) sqrt(4 g/l sin a sin g)`,
//! `cos^2(2a)`), and the controlled wheel (`u = eps g/L sin(theta)`) stretched by
//! `sqrt(1 + eps)`.

use super::{Experiment, analysis_error, row, trace_of};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::models::RimlessWheel;
use crate::scenario::Scenario;

/// Thesis 1.3.5: the wheel's cycle against its closed forms, passive and controlled.
pub(super) fn run() -> Result<Experiment, Error> {
    let opts = MetricsOptions::default();
    let analysis = analysis_error("1.3.5");
    let s = Scenario::builtin("rimless-wheel")?;
    let w = RimlessWheel::from_params(&s.params);
    let c = scenario_cycle(&s, &opts).map_err(analysis)?;
    let sc = Scenario::builtin("rimless-wheel-controlled")?;
    let cc = scenario_cycle(&sc, &opts).map_err(analysis)?;
    let wc = RimlessWheel::from_params(&sc.params);
    Ok(Experiment {
        section: "1.3.5",
        claim: "the rimless wheel rolls on a limit cycle; u = eps g/L sin(theta) stretches it by sqrt(1 + eps)",
        rows: vec![
            row(
                "post-strike speed (rad/s) vs cot(2a) sqrt(4 g/l sin a sin g)",
                c.fixed_point.y[0],
                w.steady_speed().unwrap_or(f64::NAN),
                1e-8,
            ),
            row(
                "Floquet multiplier vs cos^2(2a)",
                c.fixed_point.multipliers[0].0,
                w.return_map_slope(),
                1e-5,
            ),
            row(
                "controlled speed / passive speed vs sqrt(1 + eps)",
                cc.fixed_point.y[0] / c.fixed_point.y[0],
                (1.0 + wc.eps).sqrt(),
                1e-7,
            ),
        ],
        trace: Some((
            "rimless-wheel".into(),
            trace_of(&s, 10.0, 0.005)?,
            "theta".into(),
            "theta_dot".into(),
        )),
    })
}
