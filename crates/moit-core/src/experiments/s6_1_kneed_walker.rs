//! Thesis 6.1: the passive walker with knees has a stable gait down a slope of 0.0504
//! rad, compared with Chen 2007 ("Passive dynamic walking with knees: a point foot
//! model").

use super::{Comparison, Experiment, analysis_error, row, trace_of};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::scenario::Scenario;

/// Thesis 6.1: the passive gait's post-strike state, multipliers and period against Chen's.
pub(super) fn run() -> Result<Experiment, Error> {
    let opts = MetricsOptions::default();
    let analysis = analysis_error("6.1");
    let s = Scenario::builtin("kneed-walker")?;
    let c = scenario_cycle(&s, &opts).map_err(analysis)?;
    // Chen 2007 ("Passive dynamic walking with knees: a point foot model"), slope 0.0504,
    // computed with a coarse fixed-step integrator: see tests/kneed_walker.rs.
    let chen = [0.1877, -0.2884, -1.1014, -0.0399];
    let names = ["q1", "q2", "q1_dot", "q2_dot"];
    let idx = [0, 1, 3, 4];
    let mut rows: Vec<Comparison> = names
        .iter()
        .zip(idx)
        .zip(chen)
        .map(|((n, i), v)| row(format!("{n} after heel strike"), c.state[i], v, 0.02))
        .collect();
    rows.push(Comparison {
        quantity: "largest Floquet multiplier".into(),
        moit: format!("{:.4}", c.max_abs_multiplier()),
        reference: "stable (Chen: 0.41, |-0.21 ± 0.35i| = 0.41)".into(),
        agrees: c.is_stable(),
    });
    rows.push(Comparison {
        quantity: "period / step length / speed".into(),
        moit: format!(
            "{:.4} s / {:.4} m / {:.4} m/s",
            c.period(),
            c.step_length.unwrap_or(f64::NAN),
            c.speed.unwrap_or(f64::NAN)
        ),
        reference: "~0.56 s (Chen, read off a figure)".into(),
        agrees: (c.period() - 0.56).abs() < 0.02,
    });
    Ok(Experiment {
        section: "6.1",
        claim: "the passive walker with knees has a stable gait down a slope of 0.0504 rad",
        rows,
        trace: Some((
            "kneed-walker".into(),
            trace_of(&s, 6.0, 0.002)?,
            "q1".into(),
            "q1_dot".into(),
        )),
    })
}
