//! Where the run is on a finished motion graph, and what the window's clicks do to it:
//! a cell starts a new run there, a node makes the run jump to its attractor, and
//! "Switch to" pushes the run across a border of the graph.

use moit_core::graph_plan::MapKind;

use super::{GraphResult, SWITCH_MARGIN};
use crate::state::AppState;

/// A neighbour of the current node the run can switch to, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchTarget {
    /// The neighbour's node id.
    pub node: usize,
    /// Its label.
    pub label: String,
    /// The velocity change, one value per state component (the edge's push times
    /// [`SWITCH_MARGIN`]); `None` when the edge has none (no velocity axis): the run
    /// then jumps to the neighbour's attractor, if it has one.
    pub push: Option<Vec<f64>>,
    /// What choosing it does, for the menu (`push theta_dot +0.412`).
    pub how: String,
}

impl GraphResult {
    /// Whether the run can be placed on this graph: it runs the graph's model (a
    /// stopped walker's stance has another state layout).
    pub fn fits(&self, state: &AppState) -> Result<(), String> {
        let (run, ours) = (state.model().kind(), self.scenario.model);
        if run != ours {
            return Err(format!(
                "the run is of {run}, the graph of {ours}: compute the graph again"
            ));
        }
        Ok(())
    }

    /// The state index of each axis in the running model (`None` when a key is not
    /// one of its states).
    fn indices(&self, state: &AppState) -> Option<Vec<usize>> {
        let model = state.model();
        let names: Vec<String> = (0..model.dim())
            .map(|i| model.state_name(i).into_owned())
            .collect();
        self.map
            .grid
            .axes()
            .iter()
            .map(|a| names.iter().position(|n| *n == a.key))
            .collect()
    }

    /// The run's point in the box: its state on the axes now (a time map), or just
    /// after its last crossing of the section (a section map; `None` before the first).
    pub fn run_point(&self, state: &AppState) -> Option<Vec<f64>> {
        self.fits(state).ok()?;
        let x = match self.plan.map() {
            MapKind::Time(_) => state.sim().state().to_vec(),
            MapKind::Section => state.section_state()?,
        };
        let indices = self.indices(state)?;
        indices.iter().map(|&i| x.get(i).copied()).collect()
    }

    /// The node the run is in (`None` outside the box, or not yet on the section).
    pub fn current_node(&self, state: &AppState) -> Option<usize> {
        self.map.node_at(&self.run_point(state)?)
    }

    /// The neighbours of `from` and how to switch to each (the edge's push from
    /// `from`'s attractor into the neighbour's domain).
    pub fn switch_targets(&self, from: usize, state: &AppState) -> Vec<SwitchTarget> {
        let indices = self.indices(state);
        let dim = state.sim().state().len();
        self.graph
            .neighbours(from)
            .into_iter()
            .filter_map(|to| {
                let edge = self.graph.edge(from, to)?;
                let push = if edge.a == from {
                    &edge.push
                } else {
                    &edge.push_back
                };
                let node = self.graph.nodes.get(to)?;
                let (delta, how) = match (push, &indices) {
                    (Some(p), Some(idx)) => {
                        let mut d = vec![0.0; dim];
                        for (&i, v) in idx.iter().zip(p) {
                            d[i] = v * SWITCH_MARGIN;
                        }
                        (Some(d), self.describe_push(p))
                    }
                    _ if node.state.is_some() => {
                        (None, "jump to its attractor (no velocity-only push)".into())
                    }
                    _ => (None, "no push known".into()),
                };
                Some(SwitchTarget {
                    node: to,
                    label: node.label.clone(),
                    push: delta,
                    how,
                })
            })
            .collect()
    }

    /// `push theta_dot +0.412`: the non-zero components of an edge's push, with the
    /// margin.
    fn describe_push(&self, p: &[f64]) -> String {
        let parts: Vec<String> = self
            .map
            .grid
            .axes()
            .iter()
            .zip(p)
            .filter(|(_, v)| **v != 0.0)
            .map(|(a, v)| format!("{} {:+.3}", a.key, v * SWITCH_MARGIN))
            .collect();
        if parts.is_empty() {
            "push 0 (already across)".into()
        } else {
            format!("push {}", parts.join(", "))
        }
    }

    /// Start a new run at a point of the box (`plan.state_at`).
    pub fn start_at(&self, state: &mut AppState, point: &[f64]) -> Result<(), String> {
        self.checked(state)?;
        let (mode, x) = self.plan.state_at(point);
        state.restart_at(mode, &x)
    }

    /// Make the run jump to a node's attractor state.
    pub fn jump_to_node(&self, state: &mut AppState, node: usize) -> Result<(), String> {
        self.checked(state)?;
        let Some(point) = self.graph.nodes.get(node).and_then(|n| n.state.clone()) else {
            let label = self.graph.nodes.get(node).map_or("?", |n| n.label.as_str());
            return Err(Self::keep(
                state,
                format!("{label} has no attractor state to jump to"),
            ));
        };
        let (mode, x) = self.plan.state_at(&point);
        state.jump_to(mode, &x)
    }

    /// Switch to a neighbour: its push as a velocity change while the run goes on, or,
    /// without a push, a jump to its attractor.
    pub fn switch_to(&self, state: &mut AppState, target: &SwitchTarget) -> Result<(), String> {
        self.checked(state)?;
        match &target.push {
            Some(delta) => state.change_velocity(delta, "switch"),
            None => self.jump_to_node(state, target.node),
        }
    }

    /// [`Self::fits`], with the error kept in the state for display.
    fn checked(&self, state: &mut AppState) -> Result<(), String> {
        self.fits(state).map_err(|e| Self::keep(state, e))
    }

    fn keep(state: &mut AppState, message: String) -> String {
        state.set_error(message.clone());
        message
    }
}
