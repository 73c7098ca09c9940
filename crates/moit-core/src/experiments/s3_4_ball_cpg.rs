//! Thesis 3.4: a CPG driving the paddle holds the ball at an apex of 5 from any drop
//! height, on a stable limit cycle of the bounce map.

use super::{Comparison, Experiment, analysis_error, row, settled_apex, trace_of};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::models::BallCpg;
use crate::scenario::Scenario;
use crate::sim::Simulation;

/// Thesis 3.4: the settled apex from four drop heights and the bounce map's stability.
pub(super) fn run() -> Result<Experiment, Error> {
    let opts = MetricsOptions::default();
    let analysis = analysis_error("3.4");
    let s = Scenario::builtin("ball-cpg")?;
    let model = BallCpg::from_params(&s.params);
    let g = s.params.get("g");
    let mut rows = Vec::new();
    for h in [2.0, 5.0, 8.0, 12.0] {
        let sim = Simulation::new(&model, 0, &model.drop_state(h), s.sim)?;
        rows.push(row(
            format!("settled apex, dropped from {h}"),
            settled_apex(sim, 90.0, g),
            5.0,
            1e-3,
        ));
    }
    let c = scenario_cycle(&s, &opts).map_err(analysis)?;
    rows.push(Comparison {
        quantity: "largest Floquet multiplier of the bounce map".into(),
        moit: format!("{:.4}", c.max_abs_multiplier()),
        reference: "< 1 (a stable limit cycle)".into(),
        agrees: c.is_stable(),
    });
    Ok(Experiment {
        section: "3.4",
        claim: "a CPG driving the paddle holds the ball at an apex of 5 from any drop height",
        rows,
        trace: Some((
            "ball-cpg".into(),
            trace_of(&s, 60.0, 0.01)?,
            "q".into(),
            "q_dot".into(),
        )),
    })
}
