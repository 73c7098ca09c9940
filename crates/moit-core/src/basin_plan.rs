//! Basin planning: the basin of attraction of a scenario over a grid of two keys
//! (initial-state components or parameters), and how each cell is measured. What `moit
//! basin` computes; the front only parses the axes, runs the cells and writes them.
//!
//! ```text
//!   grid      analysis::BasinGrid: cell i at (x_{i mod nx}, y_{i div nx}), x fastest
//!   target    both keys free coordinates of the model's map: PoincareMap::basin_cell
//!             from the section (completed by Model::complete_section), towards the
//!             cycle of the scenario's initial state
//!             both keys state components: the first return from each cell's initial
//!             state, then returns towards that same cycle (metrics::converge_to)
//!             a parameter among the keys: each cell's own cycle (metrics::evaluate)
//!   no cycle  a model without a CycleSpec: each cell's plain run (its outcome code)
//! ```
//!
//! A cell depends only on the scenario and its two values, so cells may run in any order
//! on any thread: the same plan gives bit-identical cells.
//!
//! ```
//! use moit_core::basin_plan::{Axis, BasinPlan, Target};
//! use moit_core::metrics::MetricsOptions;
//! use moit_core::scenario::Scenario;
//!
//! let wheel = Scenario::builtin("rimless-wheel").unwrap();
//! let theta_dot = Axis { target: Target::State(1, "theta_dot".into()), start: 0.5, stop: 2.0, count: 2 };
//! let slope = Axis {
//!     target: Target::Param(*wheel.params.specs().iter().find(|s| s.key == "slope").unwrap()),
//!     start: 0.05, stop: 0.1, count: 2,
//! };
//! let plan = BasinPlan::new(wheel, slope, theta_dot, MetricsOptions::default()).unwrap();
//! assert_eq!(plan.len(), 4);
//! let cell = plan.cell(3);
//! assert_eq!((cell.x, cell.y), (0.1, 2.0));
//! assert_eq!(cell.metrics.outcome, "converged");
//! ```

use crate::Error;
use crate::analysis::{AnalysisError, BasinGrid, Convergence, PoincareMap};
use crate::metrics::{self, Cycle, CycleSpec, MetricsOptions, PointMetrics};
use crate::models::Model;
use crate::params::ParamSpec;
use crate::scenario::Scenario;

/// What a key of a grid point sets (the points of a basin, or of a sweep).
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A parameter of the model's table.
    Param(ParamSpec),
    /// An initial-state component, by index and name.
    State(usize, String),
}

/// The scenario with `targets` set to `values`: parameters first (the initial components
/// not given explicitly follow them), then initial components.
pub fn apply(base: &Scenario, targets: &[Target], values: &[f64]) -> Result<Scenario, Error> {
    let mut s = base.clone();
    if targets.iter().any(|t| matches!(t, Target::Param(_))) {
        let mut params = s.params.clone();
        for (t, v) in targets.iter().zip(values) {
            if let Target::Param(spec) = t {
                params.set(spec.key, *v)?;
            }
        }
        s.set_params(params)?;
    }
    for (t, v) in targets.iter().zip(values) {
        if let Target::State(_, name) = t {
            s.set_initial(name, *v)?;
        }
    }
    Ok(s)
}

/// One axis of a basin: what it sets, from `start` to `stop` (inclusive) in `count` cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What the axis sets.
    pub target: Target,
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of cells along the axis.
    pub count: usize,
}

/// Why a basin cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BasinPlanError {
    /// Both keys are initial states, so every cell is measured against the cycle of the
    /// scenario's initial state, and none was found from there.
    #[error("no limit cycle from the scenario's initial state to measure the basin of")]
    NoCycle(#[source] AnalysisError),
    /// The model, or the map on its section, cannot be set up.
    #[error(transparent)]
    Setup(#[from] AnalysisError),
}

/// One cell of a basin: its two values and its metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinPoint {
    /// The value along x.
    pub x: f64,
    /// The value along y.
    pub y: f64,
    /// What happened from there (outcome, converged, steps to converge, reason).
    pub metrics: PointMetrics,
}

/// A basin ready to run: the grid, the cycle every cell is measured against (when the
/// keys are initial states), and the map on the section (when they are free coordinates).
pub struct BasinPlan {
    base: Scenario,
    targets: [Target; 2],
    grid: BasinGrid,
    spec: Option<CycleSpec>,
    cycle: Option<Cycle>,
    on_section: Option<PoincareMap<Box<dyn Model>>>,
    options: MetricsOptions,
}

impl BasinPlan {
    /// Plan the basin of `base` over the axes `x` and `y` (distinct keys, values already
    /// checked against the parameter table); finds the scenario's cycle when both keys are
    /// initial states.
    pub fn new(
        base: Scenario,
        x: Axis,
        y: Axis,
        options: MetricsOptions,
    ) -> Result<Self, BasinPlanError> {
        let model = base.build().map_err(AnalysisError::from)?;
        let spec = model.cycle_spec();
        let both_states = matches!(
            (&x.target, &y.target),
            (Target::State(..), Target::State(..))
        );
        // The cycle every cell is measured against, when the keys are initial states.
        let cycle = match (&spec, both_states) {
            (Some(_), true) => {
                Some(metrics::scenario_cycle(&base, &options).map_err(BasinPlanError::NoCycle)?)
            }
            _ => None,
        };
        let free_of = |t: &Target| match (t, &spec) {
            (Target::State(i, _), Some(s)) => s.free.iter().position(|f| f == i),
            _ => None,
        };
        let (free_x, free_y) = (free_of(&x.target), free_of(&y.target));
        let grid = BasinGrid {
            x_index: free_x.unwrap_or(0),
            x_range: (x.start, x.stop),
            nx: x.count,
            y_index: free_y.unwrap_or(1),
            y_range: (y.start, y.stop),
            ny: y.count,
        };
        let on_section = match (&spec, &cycle, free_x, free_y) {
            (Some(s), Some(c), Some(_), Some(_)) => {
                // Each cell starts on the section: the coordinates it fixes follow the
                // cell's (a walker's swing leg after a strike, Model::complete_section).
                let completer = base.build().map_err(AnalysisError::from)?;
                Some(
                    PoincareMap::new(model, s.section, s.mode, &c.state, &s.free, base.sim)?
                        .with_completion(move |x| completer.complete_section(x)),
                )
            }
            _ => None,
        };
        Ok(Self {
            base,
            targets: [x.target, y.target],
            grid,
            spec,
            cycle,
            on_section,
            options,
        })
    }

    /// The scenario the cells start from.
    pub fn scenario(&self) -> &Scenario {
        &self.base
    }

    /// The grid of cells.
    pub fn grid(&self) -> &BasinGrid {
        &self.grid
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether there are no cells.
    pub fn is_empty(&self) -> bool {
        self.grid.is_empty()
    }

    /// Cell `i` (x fastest).
    pub fn cell(&self, i: usize) -> BasinPoint {
        let (x, y) = self.grid.point(i);
        BasinPoint {
            x,
            y,
            metrics: self.metrics_at(i, x, y),
        }
    }

    /// Every cell, in index order (one thread; fronts may run [`BasinPlan::cell`] in
    /// parallel instead).
    pub fn cells(&self) -> Vec<BasinPoint> {
        (0..self.len()).map(|i| self.cell(i)).collect()
    }

    fn metrics_at(&self, i: usize, a: f64, b: f64) -> PointMetrics {
        let (tol, max_returns) = (self.options.tol, self.options.max_returns);
        if let (Some(map), Some(c)) = (&self.on_section, &self.cycle) {
            let r = map.basin_cell(&self.grid, i, &c.fixed_point.y, tol, max_returns);
            return from_convergence(r.result);
        }
        let s = match apply(&self.base, &self.targets, &[a, b]) {
            Ok(s) => s,
            Err(e) => return invalid(e),
        };
        match (&self.spec, &self.cycle) {
            (Some(spec), Some(c)) => self.converge(&s, spec, c),
            _ => metrics::evaluate_scenario(&s, &self.options),
        }
    }

    /// Returns from the cell's initial state towards the scenario's cycle.
    fn converge(&self, s: &Scenario, spec: &CycleSpec, cycle: &Cycle) -> PointMetrics {
        let model = match s.build() {
            Ok(model) => model,
            Err(e) => return invalid(e),
        };
        match model.check_state(s.initial_mode, &s.initial) {
            Ok(()) => metrics::converge_to(
                model.as_ref(),
                spec,
                s.initial_mode,
                &s.initial,
                &cycle.fixed_point.y,
                s.sim,
                &self.options,
            ),
            Err(e) => invalid(e),
        }
    }
}

/// A cell whose scenario or state is not valid.
fn invalid(e: impl ToString) -> PointMetrics {
    PointMetrics::ended("invalid", e.to_string())
}

/// The metrics of a cell run on the section (steps counted from the section).
fn from_convergence(c: Convergence) -> PointMetrics {
    let mut m = invalid("");
    m.fall_reason.clear();
    match c {
        Convergence::Converged { steps } => {
            m.outcome = "converged";
            m.converged = true;
            m.steps_to_converge = Some(steps);
        }
        Convergence::NotConverged { distance } => {
            m.outcome = "not-converged";
            m.fall_reason = format!("still {distance:.3e} from the fixed point");
        }
        Convergence::Failed { error, .. } => {
            let (code, reason) = metrics::error_outcome(&error);
            m.outcome = code;
            m.fall_reason = reason;
        }
    }
    m
}
