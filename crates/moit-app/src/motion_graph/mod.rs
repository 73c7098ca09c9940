//! The *Motion graph* window (thesis 5.2, figs 5.3-5.4): the current scenario's cell map
//! over one or two state coordinates, by its time-T flow map or its Poincaré section
//! (`moit_core::graph_plan`), computed on a background thread, drawn as coloured
//! domains beside the node-link graph of its attractors.
//!
//! ```text
//!   settings   axes (state key, lo, hi, n), map (`section` | `time:T`), samples
//!   Compute    GraphPlan::new, then every cell's images on worker threads in chunks
//!              (`job`), then CellMap::build and the plan's labels; cancellable
//!   clicks     a cell:  a new run from plan.state_at(cell centre)
//!              a node:  the run jumps to plan.state_at(node.state)
//!              Switch to: the edge's push (from the current node's attractor into the
//!              neighbour's domain) times SWITCH_MARGIN, as a velocity change
//! ```
//! The app computes no physics here: the cells, nodes, edges and pushes are the core's,
//! and a state is the plan's. The files: `job.rs` (the background computation),
//! `actions.rs` (where the run is on the map, and the clicks), `window.rs` (the
//! controls), `draw.rs` (the cell map and the node-link drawing).

mod actions;
mod draw;
mod job;
pub(crate) mod window;

use std::sync::atomic::Ordering;

use moit_core::cellmap::CellMapOptions;
use moit_core::graph_plan::{GraphAxis, MapKind};
use moit_core::models::{Model, ModelKind};
use moit_core::scenario::Scenario;

pub use self::actions::SwitchTarget;
pub use self::job::GraphResult;
use self::job::Job;

/// The factor on an edge's push when switching: the push reaches the neighbour's
/// domain's near face, so a little more clears the border.
pub const SWITCH_MARGIN: f64 = 1.1;
/// Most cells a map may have in the app (a 500 × 500 box): more would take minutes.
pub const MAX_APP_CELLS: usize = 250_000;
/// Most samples per axis and cell.
pub const MAX_SAMPLES: usize = 3;

/// One axis of the box.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSetting {
    /// A state key of the model.
    pub key: String,
    /// Lower edge.
    pub lo: f64,
    /// Upper edge.
    pub hi: f64,
    /// Cells along the axis.
    pub n: usize,
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphSettings {
    /// One or two axes.
    pub axes: Vec<AxisSetting>,
    /// `section` or `time:T`.
    pub map: String,
    /// Samples per axis and cell: 1 is the simple cell mapping, 2-3 the generalised one.
    pub samples: usize,
}

impl GraphSettings {
    /// The defaults for `scenario` run by `model` now at state `x`: the scenario's
    /// `[graph]` box when its file gives one; else the section's first two coordinates (a
    /// model with a cycle section) or the first two state keys (time:1), each around
    /// its current value.
    pub fn for_scenario(scenario: &Scenario, model: &dyn Model, x: &[f64]) -> Self {
        // The scenario's own box ([graph] in its file), the one `moit graph` maps too.
        if let Some(b) = &scenario.graph
            && let Ok(axes) = b.parsed_axes()
        {
            return Self {
                axes: axes
                    .into_iter()
                    .map(|(key, lo, hi, n)| AxisSetting { key, lo, hi, n })
                    .collect(),
                map: b.map.clone(),
                samples: b.samples.min(3),
            };
        }
        let (keys, map, n): (Vec<usize>, &str, usize) = match model.cycle_spec() {
            Some(spec) => (spec.free.iter().copied().take(2).collect(), "section", 30),
            None => ((0..model.dim().min(2)).collect(), "time:1", 40),
        };
        let axes = keys
            .into_iter()
            .filter(|&i| i < x.len())
            .map(|i| {
                // Around the current value, at least ±0.5 wide.
                let half = (0.5 * x[i].abs()).max(0.5);
                AxisSetting {
                    key: model.state_name(i).into_owned(),
                    lo: x[i] - half,
                    hi: x[i] + half,
                    n,
                }
            })
            .collect();
        Self {
            axes,
            map: map.into(),
            samples: 1,
        }
    }

    /// The core's axes and map, or what is wrong with the settings (checked here so the
    /// window says it at once; the core checks again).
    pub fn validate(
        &self,
        names: &[String],
        has_section: bool,
    ) -> Result<(Vec<GraphAxis>, MapKind), String> {
        if self.axes.is_empty() || self.axes.len() > 2 {
            return Err(format!("needs 1 or 2 axes, has {}", self.axes.len()));
        }
        let mut cells: usize = 1;
        for (k, a) in self.axes.iter().enumerate() {
            if !names.contains(&a.key) {
                return Err(format!(
                    "axis {}: '{}' is not a state of this model (its states: {})",
                    k + 1,
                    a.key,
                    names.join(", ")
                ));
            }
            if self.axes[..k].iter().any(|b| b.key == a.key) {
                return Err(format!("axis {}: '{}' is already an axis", k + 1, a.key));
            }
            if !(a.lo.is_finite() && a.hi.is_finite() && a.lo < a.hi) {
                return Err(format!(
                    "axis {} ({}): needs lo < hi, got [{}, {}]",
                    k + 1,
                    a.key,
                    a.lo,
                    a.hi
                ));
            }
            if a.n < 2 {
                return Err(format!(
                    "axis {} ({}): needs at least 2 cells, got {}",
                    k + 1,
                    a.key,
                    a.n
                ));
            }
            cells = cells.saturating_mul(a.n);
        }
        if cells > MAX_APP_CELLS {
            return Err(format!(
                "{cells} cells is over the app's {MAX_APP_CELLS}: use fewer cells per axis"
            ));
        }
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(format!(
                "samples: 1 to {MAX_SAMPLES} per axis, got {}",
                self.samples
            ));
        }
        let map = MapKind::parse("map", &self.map).map_err(|e| e.to_string())?;
        if map == MapKind::Section && !has_section {
            return Err("this model has no Poincaré section: use time:T (time:1)".into());
        }
        let axes = self
            .axes
            .iter()
            .map(|a| GraphAxis::new(&a.key, a.lo, a.hi, a.n))
            .collect();
        Ok((axes, map))
    }

    /// The core's options.
    pub fn options(&self) -> CellMapOptions {
        CellMapOptions {
            samples: self.samples.clamp(1, MAX_SAMPLES),
            ..CellMapOptions::default()
        }
    }
}

/// Where a computation stands: cells evaluated of the total (0 while the plan, for a
/// section the cycle, is made), and whether the attractors are being labelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraphProgress {
    /// Cells evaluated.
    pub done: usize,
    /// Cells in the grid (0: still planning).
    pub total: usize,
    /// Every cell evaluated: building the graph.
    pub building: bool,
}

/// The motion graph window's state: its settings, the computation and its result.
#[derive(Default)]
pub struct GraphExplorer {
    /// Whether the window is open.
    pub open: bool,
    /// Compute with the defaults the first time the window shows (for screenshots:
    /// [`GraphExplorer::from_env`]).
    pub compute_on_open: bool,
    /// What to compute (defaults follow the scenario: [`GraphSettings::for_scenario`]).
    pub settings: GraphSettings,
    /// The scenario and model the settings' defaults were made for.
    settings_for: Option<(String, ModelKind)>,
    job: Option<Job>,
    result: Option<GraphResult>,
    /// The last error (or "cancelled"), shown in the window.
    message: Option<String>,
    /// The cell map's picture, made once per result.
    texture: Option<eframe::egui::TextureHandle>,
    /// What the last click or switch did (its notice), or why it could not.
    action: Option<Result<String, String>>,
}

impl Default for GraphSettings {
    fn default() -> Self {
        Self {
            axes: Vec::new(),
            map: "time:1".into(),
            samples: 1,
        }
    }
}

impl GraphExplorer {
    /// Closed, unless `MOIT_APP_OPEN=motion-graph`: then open and computing its defaults
    /// at start (how CI takes the window's screenshot).
    pub fn from_env() -> Self {
        let open = std::env::var("MOIT_APP_OPEN").as_deref() == Ok("motion-graph");
        Self {
            open,
            compute_on_open: open,
            ..Self::default()
        }
    }

    /// Reset the settings to the defaults of `scenario` when it (or its model) changed
    /// since they were made.
    pub fn follow(&mut self, scenario: &Scenario, model: &dyn Model, x: &[f64]) {
        let key = (scenario.name.clone(), scenario.model);
        if self.settings_for.as_ref() != Some(&key) {
            self.settings = GraphSettings::for_scenario(scenario, model, x);
            self.settings_for = Some(key);
        }
    }

    /// Start computing the motion graph of `scenario` (run by `model`) with the
    /// settings; a bad setting is kept as the window's message instead. Nothing while a
    /// computation runs.
    pub fn compute(&mut self, scenario: &Scenario, model: &dyn Model) {
        if self.job.is_some() {
            return;
        }
        let names: Vec<String> = (0..model.dim())
            .map(|i| model.state_name(i).into_owned())
            .collect();
        let started = self
            .settings
            .validate(&names, model.cycle_spec().is_some())
            .and_then(|(axes, map)| {
                Job::start(scenario.clone(), axes, map, self.settings.options())
            });
        match started {
            Ok(job) => {
                self.job = Some(job);
                self.message = None;
            }
            Err(e) => self.message = Some(e),
        }
    }

    /// Collect a finished computation; returns whether one finished.
    pub fn poll(&mut self) -> bool {
        let Some(result) = self.job.as_ref().and_then(Job::poll) else {
            return false;
        };
        self.job = None;
        match result {
            Ok(r) => {
                self.result = Some(r);
                self.texture = None;
                self.action = None;
                self.message = None;
            }
            Err(e) => self.message = Some(e),
        }
        true
    }

    /// Whether a computation runs.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// Where the running computation stands.
    pub fn progress(&self) -> Option<GraphProgress> {
        self.job.as_ref().map(|j| GraphProgress {
            done: j.progress.done.load(Ordering::Relaxed),
            total: j.progress.total.load(Ordering::Relaxed),
            building: j.progress.building.load(Ordering::Relaxed),
        })
    }

    /// Ask the running computation to stop (its threads see it at their next cell; the
    /// result is "cancelled").
    pub fn cancel(&self) {
        if let Some(j) = &self.job {
            j.progress.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// The last finished motion graph.
    pub fn result(&self) -> Option<&GraphResult> {
        self.result.as_ref()
    }

    /// The last error, or `cancelled`.
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }
}
