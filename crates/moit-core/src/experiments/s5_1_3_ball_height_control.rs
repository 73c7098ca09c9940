//! Thesis 5.1.3: the adjoint-transformed CPG (`eps^2 = 3`) holds the ball at an apex of
//! 15 with the same topology (a stable limit cycle) as at apex 5.

use super::{Comparison, Experiment, analysis_error, row, settled_apex, trace_of};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::models::BallCpg;
use crate::scenario::Scenario;
use crate::sim::Simulation;

/// Thesis 5.1.3: the settled apex of the transformed CPG and its cycle's stability.
pub(super) fn run() -> Result<Experiment, Error> {
    let opts = MetricsOptions::default();
    let analysis = analysis_error("5.1.3");
    let s = Scenario::builtin("ball-cpg-height-15")?;
    let model = BallCpg::from_params(&s.params);
    let g = s.params.get("g");
    let sim = Simulation::new(&model, 0, &s.initial, s.sim)?;
    let apex = settled_apex(sim, 150.0, g);
    let c = scenario_cycle(&s, &opts).map_err(analysis)?;
    Ok(Experiment {
        section: "5.1.3",
        claim: "the adjoint-transformed CPG (eps^2 = 3) holds an apex of 15 with the same topology",
        rows: vec![
            row("settled apex", apex, 15.0, 1e-3),
            Comparison {
                quantity: "largest Floquet multiplier".into(),
                moit: format!("{:.4}", c.max_abs_multiplier()),
                reference: "< 1, as at apex 5".into(),
                agrees: c.is_stable(),
            },
        ],
        trace: Some((
            "ball-cpg-height-15".into(),
            trace_of(&s, 60.0, 0.01)?,
            "q".into(),
            "q_dot".into(),
        )),
    })
}
