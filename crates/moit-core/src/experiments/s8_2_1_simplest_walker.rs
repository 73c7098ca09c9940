//! Thesis 8.2.1: compass-gait walkers share the kneed walker's limit-cycle shape; the
//! simplest walker's stable long-period gait on a slope of 0.009 against Garcia,
//! Chatterjee, Ruina & Coleman 1998; and foot actuation's rows and the three walkers' cycles
//! (`s8_2_1_foot_actuation`, `s8_2_1_cycles`).

use super::{Comparison, Experiment, analysis_error, row, trace_of};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::scenario::Scenario;

/// Thesis 8.2.1: the simplest walker's fixed point and multiplier against Garcia et al.
pub(super) fn run() -> Result<Experiment, Error> {
    let opts = MetricsOptions::default();
    let analysis = analysis_error("8.2.1");
    let s = Scenario::builtin("simplest-walker")?;
    let c = scenario_cycle(&s, &opts).map_err(analysis)?;
    // Garcia, Chatterjee, Ruina & Coleman 1998, slope 0.009, the stable long-period gait.
    let mut rows = vec![
            row(
                "theta* (simplest walker, slope 0.009)",
                c.state[0],
                0.200_310_900_5,
                1e-6,
            ),
            row("theta_dot*", c.state[2], -0.199_832_473, 1e-6),
            Comparison {
                quantity: "largest Floquet multiplier".into(),
                moit: format!("{:.4}", c.max_abs_multiplier()),
                reference: "0.589 (|-0.191 ± 0.556i|)".into(),
                agrees: (c.max_abs_multiplier() - 0.589).abs() < 0.01,
            },
        ];
    // Foot actuation (eq. 8.1) and the three walkers' cycles (figs. 8.3, 8.4).
    rows.extend(super::s8_2_1_foot_actuation::rows()?);
    Ok(Experiment {
        section: "8.2.1",
        claim: "compass-gait walkers share the kneed walker's limit-cycle shape (simplest walker: Garcia et al. 1998); foot actuation pushes the walker towards its cycle (eq. 8.1)",
        rows,
        trace: Some((
            "simplest-walker".into(),
            trace_of(&s, 40.0, 0.01)?,
            "theta".into(),
            "theta_dot".into(),
        )),
    })
}
