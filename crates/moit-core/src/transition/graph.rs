//! The walker's motion graph with the stance joined (thesis 5.2.1 with chapter 7; SPEC
//! AC-MG-6): nodes `gait`, `stance` and `fall`, the gait and the stance joined by the
//! transitions that perform the move (`stop`, `go`), each added only once a
//! [`Switcher`] run has performed it.
//!
//! ```text
//!   gait     the walker's limit cycle (a fixed point of its 12-coordinate section map,
//!            found by Newton: a cell map of a few coordinates would reset the others
//!            every step and is not the walker's map)
//!   stance   the cell map of the stance the walker stops into, over (q, q_dot), by its
//!            time map: nodes stance and fall, their border
//!   fall     one node for both (MotionGraph::absorb merges terminal kinds)
//!   edges    gait -- stance "stop" (walk -> stance) and "go" (stance -> walk), from the
//!            switches of the journey; gait -- fall: a push beyond the basin
//! ```

use crate::Error;
use crate::cellmap::{CellMapOptions, Edge, MotionGraph, Node, NodeKind};
use crate::cycle::scenario_cycle;
use crate::graph_plan::{GraphAxis, GraphPlan, MapKind};
use crate::metrics::MetricsOptions;
use crate::models::ModelKind;
use crate::scenario::Scenario;

use super::{Request, Switcher};

/// The joined graph and what the journey did.
#[derive(Debug, Clone)]
pub struct WalkStanceGraph {
    /// Nodes gait, stance (and its fall), and the edges.
    pub graph: MotionGraph,
    /// The transitions the journey performed, in order (`stop`, `go`).
    pub performed: Vec<&'static str>,
}

/// Build the graph of `journey` (a walker scenario whose `transitions` stop and start
/// it), run to `t_end`; the stance's cell map covers `q` in ±`q_half` and `q_dot` in
/// ±`v_half` in `n × n` cells at the time map `T = 1 s`.
pub fn walk_stance_graph(
    journey: &Scenario,
    t_end: f64,
    (q_half, v_half, n): (f64, f64, usize),
) -> Result<WalkStanceGraph, Error> {
    let mut walker = journey.clone();
    walker.transitions.clear();
    let cycle =
        scenario_cycle(&walker, &MetricsOptions::default()).map_err(|e| Error::Invalid {
            field: format!("{}: the gait", journey.name),
            message: e.to_string(),
        })?;
    let mut switcher = Switcher::new(journey)?;
    switcher.run_until(t_end, &mut ());
    let performed: Vec<&'static str> = switcher
        .switches()
        .iter()
        .map(|s| s.request.name())
        .collect();
    let mut stance = Scenario::for_model(ModelKind::Stance);
    if let Some(p) = switcher.stance_params() {
        stance.set_params(p.clone())?;
    }
    let axes = [
        GraphAxis::new("q", -q_half, q_half, n),
        GraphAxis::new("q_dot", -v_half, v_half, n),
    ];
    let stance_map =
        GraphPlan::new(stance, &axes, MapKind::Time(1.0))?.run(&CellMapOptions::default());
    let gait = Node {
        id: 0,
        label: "gait".into(),
        kind: NodeKind::FixedPoint,
        cells: 0,
        attractor_cells: Vec::new(),
        state: Some(cycle.state.clone()),
        cell_period: 1,
        period_s: Some(cycle.period()),
    };
    let mut graph = MotionGraph {
        nodes: vec![gait],
        edges: Vec::new(),
    };
    let ids = graph.absorb(stance_map.graph());
    let stance_id = stance_map
        .nodes
        .iter()
        .position(|k| k.label == "stance")
        .map(|i| ids[i]);
    if let Some(fall) = graph.nodes.iter().position(|k| k.kind == NodeKind::Fall) {
        graph
            .edges
            .push(Edge::transition(0, fall, "push past the basin"));
    }
    if let Some(s) = stance_id {
        let label = match (
            performed.contains(&Request::Stop.name()),
            performed.contains(&Request::Go.name()),
        ) {
            (true, true) => Some("stop (walk -> stance) / go (stance -> walk)"),
            (true, false) => Some("stop (walk -> stance)"),
            (false, true) => Some("go (stance -> walk)"),
            (false, false) => None,
        };
        if let Some(label) = label {
            graph.edges.push(Edge::transition(0, s, label));
        }
    }
    graph.edges.sort_by_key(|e| (e.a, e.b));
    Ok(WalkStanceGraph { graph, performed })
}
