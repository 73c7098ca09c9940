//! Motion-graph planning: a scenario's cell map over 1 to 3 of its state coordinates,
//! by its time-T flow map or by its model's Poincaré section. What `moit graph` and the
//! app's *Motion graph* window compute; the fronts parse the axes and run the cells.
//!
//! ```text
//!   time:T    P(p) = the state T seconds after the scenario's initial state with the
//!             axes' coordinates set to p (the others as the scenario gives them)
//!   section   P(p) = the next crossing of the model's cycle section (a walker's heel
//!             strike, a wheel's spoke strike) from the section state with the axes set
//!             to p: the scenario's cycle state when it has one, else its initial state,
//!             completed by Model::complete_section (a walker's swing leg after a strike)
//!   outcomes  fall / escape / rest (a terminal kind or a Zeno pile-up) become sinks;
//!             a failure (no return, an integrator failure) is the error sink, per cell
//! ```
//!
//! A node is named after the model's motion where that reads better than its kind: on a
//! walker's section a fixed point is the `gait` (`period-2 gait` for a period-two one),
//! on a wheel's the `roll`, a ring of a time map is a `limit cycle`, a fixed point of a
//! time map an `equilibrium`.
//!
//! ```
//! use moit_core::cellmap::{CellMap, CellMapOptions};
//! use moit_core::graph_plan::{GraphAxis, GraphPlan, MapKind};
//! use moit_core::scenario::Scenario;
//!
//! let wheel = Scenario::builtin("rimless-wheel").unwrap();
//! let axes = vec![GraphAxis::new("theta_dot", 0.0, 3.5, 35)];
//! let plan = GraphPlan::new(wheel, &axes, MapKind::Section).unwrap();
//! let map = plan.label(CellMap::compute(&plan, plan.grid().clone(), &CellMapOptions::default()));
//! let labels: Vec<&str> = map.nodes.iter().map(|n| n.label.as_str()).collect();
//! assert_eq!(labels, ["roll", "rest", "escape"]);
//! ```

use crate::Error;
use crate::analysis::{AnalysisError, PoincareMap};
use crate::cellmap::{
    CellAxis, CellGrid, CellMap, CellMapOptions, CellSystem, Image, NodeKind, Sink,
};
use crate::cycle::scenario_cycle;
use crate::hybrid::{Direction, Jump, Mode, TerminationKind};
use crate::metrics::MetricsOptions;
use crate::models::{Model, Motion};
use crate::scenario::Scenario;
use crate::sim::{Outcome, Simulation};

/// Which map the cells follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapKind {
    /// The model's Poincaré section (its cycle spec).
    Section,
    /// The flow for this many seconds.
    Time(f64),
}

impl MapKind {
    /// Parse `section` or `time:T` (`field` names the flag in errors).
    pub fn parse(field: &str, text: &str) -> Result<Self, Error> {
        let text = text.trim();
        if text == "section" {
            return Ok(MapKind::Section);
        }
        let bad = || Error::Invalid {
            field: field.into(),
            message: format!("'{text}': expected `section` or `time:T` with T > 0 seconds"),
        };
        let t: f64 = text
            .strip_prefix("time:")
            .ok_or_else(bad)?
            .trim()
            .parse()
            .map_err(|_| bad())?;
        if !(t.is_finite() && t > 0.0) {
            return Err(Error::OutOfRange {
                field: field.into(),
                value: t,
                range: "time:T with T in (0, inf) s".into(),
            });
        }
        Ok(MapKind::Time(t))
    }
}

/// One axis of a motion graph: a state key over `[lo, hi]` in `n` cells.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphAxis {
    /// A state component's name (`theta_dot`).
    pub key: String,
    /// Lower edge.
    pub lo: f64,
    /// Upper edge.
    pub hi: f64,
    /// Cells.
    pub n: usize,
}

impl GraphAxis {
    /// An axis.
    pub fn new(key: &str, lo: f64, hi: f64, n: usize) -> Self {
        Self {
            key: key.into(),
            lo,
            hi,
            n,
        }
    }
}

/// The Poincaré map of a scenario's model.
type SectionMap = PoincareMap<Box<dyn Model>>;

/// The axes, map and options of a scenario's `[graph]` box (`None` without one).
///
/// ```
/// use moit_core::graph_plan::{GraphPlan, MapKind, scenario_box};
/// use moit_core::scenario::Scenario;
///
/// let s = Scenario::builtin("four-basins").unwrap();
/// let (axes, map, options) = scenario_box(&s).unwrap().unwrap();
/// assert_eq!((axes.len(), map), (2, MapKind::Time(1.0)));
/// let plan = GraphPlan::new(s, &axes, map).unwrap();
/// assert_eq!(plan.grid().len(), axes[0].n * axes[1].n);
/// # let _ = options;
/// ```
pub fn scenario_box(
    scenario: &Scenario,
) -> Result<Option<(Vec<GraphAxis>, MapKind, CellMapOptions)>, Error> {
    let Some(b) = &scenario.graph else {
        return Ok(None);
    };
    let axes = b
        .parsed_axes()?
        .into_iter()
        .map(|(key, lo, hi, n)| GraphAxis { key, lo, hi, n })
        .collect();
    let map = MapKind::parse("graph.map", &b.map)?;
    let options = CellMapOptions {
        samples: b.samples,
        ..CellMapOptions::default()
    };
    Ok(Some((axes, map, options)))
}

/// A scenario's cell map, ready to run: the grid, the map, how nodes are named.
pub struct GraphPlan {
    scenario: Scenario,
    model: Box<dyn Model>,
    grid: CellGrid,
    /// State index of each axis.
    indices: Vec<usize>,
    map: MapKind,
    /// The state the axes' coordinates are written into.
    base: Vec<f64>,
    mode: Mode,
    section: Option<PoincareMap<Box<dyn Model>>>,
    motion: Motion,
}

impl GraphPlan {
    /// Plan the cell map of `scenario` over `axes` (distinct state keys, 1 to 3).
    pub fn new(scenario: Scenario, axes: &[GraphAxis], map: MapKind) -> Result<Self, Error> {
        let model = scenario.build()?;
        let names: Vec<String> = (0..model.dim())
            .map(|i| model.state_name(i).into_owned())
            .collect();
        let mut indices = Vec::new();
        let mut cell_axes = Vec::new();
        for a in axes {
            let i = names
                .iter()
                .position(|n| *n == a.key)
                .ok_or_else(|| Error::UnknownKey {
                    field: format!("axis {}", a.key),
                    allowed: names.join(", "),
                })?;
            if indices.contains(&i) {
                return Err(Error::Invalid {
                    field: format!("axis {}", a.key),
                    message: "each axis needs a different state key".into(),
                });
            }
            indices.push(i);
            let mut axis = CellAxis::new(&a.key, a.lo, a.hi, a.n);
            axis.velocity = is_velocity(model.as_ref(), i, &a.key);
            cell_axes.push(axis);
        }
        let grid = CellGrid::new(cell_axes)?;
        let motion = scenario.model.info().motion;
        let (base, mode, section) = match map {
            MapKind::Time(_) => (scenario.initial.clone(), scenario.initial_mode, None),
            MapKind::Section => Self::section(&scenario, &indices, &names)?,
        };
        Ok(Self {
            scenario,
            model,
            grid,
            indices,
            map,
            base,
            mode,
            section,
            motion,
        })
    }

    /// The section's map and the state it starts from.
    fn section(
        scenario: &Scenario,
        indices: &[usize],
        names: &[String],
    ) -> Result<(Vec<f64>, Mode, Option<SectionMap>), Error> {
        let model = scenario.build()?;
        let spec = model.cycle_spec().ok_or_else(|| Error::Invalid {
            field: "--map".into(),
            message: format!(
                "{} has no Poincaré section: use --map time:T",
                scenario.model
            ),
        })?;
        for &i in indices {
            if !spec.free.contains(&i) {
                let free: Vec<&str> = spec.free.iter().map(|&f| names[f].as_str()).collect();
                return Err(Error::Invalid {
                    field: format!("axis {}", names[i]),
                    message: format!(
                        "not a coordinate of the section (its coordinates: {}); use --map time:T",
                        free.join(", ")
                    ),
                });
            }
        }
        // The cycle's state when there is one (the other coordinates on the attractor).
        let base = scenario_cycle(scenario, &MetricsOptions::default())
            .map(|c| c.state)
            .unwrap_or_else(|_| scenario.initial.clone());
        let map = PoincareMap::new(
            model,
            spec.section,
            spec.mode,
            &base,
            &spec.free,
            scenario.sim,
        )
        .map_err(|e| Error::Invalid {
            field: "--map section".into(),
            message: e.to_string(),
        })?;
        Ok((base, spec.mode, Some(map)))
    }

    /// Evaluate every cell on this thread, build and label the map (fronts that use a
    /// thread pool call [`crate::cellmap::evaluate`] per cell, then
    /// [`CellMap::build`] and [`GraphPlan::label`]).
    pub fn run(&self, options: &CellMapOptions) -> CellMap {
        self.label(CellMap::compute(self, self.grid.clone(), options))
    }

    /// The section coordinates the axes neither cover nor determine (through
    /// [`Model::complete_section`]): each return resets them to the base state's, so
    /// the cells follow a projection of the section map, not the map itself. Empty for a
    /// time map over the whole state and for a section the axes span.
    pub fn reset_coordinates(&self) -> Vec<String> {
        let free: Vec<usize> = match (&self.section, self.map) {
            (Some(s), MapKind::Section) => s.free().to_vec(),
            _ => (0..self.model.dim()).collect(),
        };
        // A coordinate is determined when completing moves it as the axes move.
        let centre: Vec<f64> = self
            .grid
            .axes()
            .iter()
            .map(|a| 0.5 * (a.lo + a.hi))
            .collect();
        let moved: Vec<f64> = self
            .grid
            .axes()
            .iter()
            .map(|a| 0.5 * (a.lo + a.hi) + 0.1 * (a.hi - a.lo))
            .collect();
        let (_, x0) = self.state_at(&centre);
        let (_, x1) = self.state_at(&moved);
        free.into_iter()
            .filter(|i| !self.indices.contains(i) && x0[*i] == x1[*i])
            .map(|i| self.model.state_name(i).into_owned())
            .collect()
    }

    /// A warning when the cells follow a projection ([`GraphPlan::reset_coordinates`]).
    pub fn note(&self) -> Option<String> {
        let reset = self.reset_coordinates();
        (!reset.is_empty()).then(|| {
            format!(
                "a projection: {} reset to the base state at every return, so the nodes \
                 are those of the slice, not necessarily the system's attractors; give \
                 them axes (up to 3) for the map itself",
                reset.join(", ")
            )
        })
    }

    /// The box of cells.
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The map the cells follow.
    pub fn map(&self) -> MapKind {
        self.map
    }

    /// The full state (and mode) of a point of the box: where a run that starts "at the
    /// cell" starts.
    pub fn state_at(&self, point: &[f64]) -> (Mode, Vec<f64>) {
        let mut x = self.base.clone();
        for (&i, v) in self.indices.iter().zip(point) {
            x[i] = *v;
        }
        self.model.complete_section(&mut x);
        (self.model.mode_at(self.mode, &x), x)
    }

    /// Name the nodes after the model's motion and give each attractor its period in
    /// seconds (the section map's return time).
    pub fn label(&self, mut map: CellMap) -> CellMap {
        let kinds: Vec<NodeKind> = map.nodes.iter().map(|n| n.kind).collect();
        for node in &mut map.nodes {
            if let Some(name) = self.name_of(node.kind) {
                node.label = if kinds.iter().filter(|k| **k == node.kind).count() == 1 {
                    name
                } else {
                    // Keep the cell map's number: `equilibrium 2`.
                    format!("{name} {}", node.label.rsplit(' ').next().unwrap_or(""))
                };
            }
            if let (Some(section), Some(state)) = (&self.section, &node.state)
                && node.kind.is_attractor()
                && node.kind != NodeKind::Rest
            {
                let y = self.free_of(state);
                node.period_s = section.apply(&y).ok().map(|r| r.time);
            }
        }
        map
    }

    /// The name of a kind of node for this model and map, when it has one.
    fn name_of(&self, kind: NodeKind) -> Option<String> {
        let section = self.map == MapKind::Section;
        Some(match (section, kind, self.motion) {
            (true, NodeKind::FixedPoint, Motion::Walk) => "gait".into(),
            (true, NodeKind::Periodic(p), Motion::Walk) => format!("period-{p} gait"),
            (true, NodeKind::FixedPoint, Motion::Roll) => "roll".into(),
            (true, NodeKind::FixedPoint, Motion::Bounce) => "bounce".into(),
            (true, NodeKind::FixedPoint, _) => "cycle".into(),
            (true, NodeKind::Periodic(p), _) => format!("period-{p} cycle"),
            // The passive stance is a centre: its wobbles are a family of rings.
            (false, NodeKind::FixedPoint | NodeKind::Ring, Motion::Stand) => "stance".into(),
            (false, NodeKind::Ring, _) => "limit cycle".into(),
            (false, NodeKind::FixedPoint, _) => "equilibrium".into(),
            _ => return None,
        })
    }

    /// The section's free coordinates of a point of the box.
    fn free_of(&self, point: &[f64]) -> Vec<f64> {
        let (_, x) = self.state_at(point);
        match &self.section {
            Some(s) => s.free().iter().map(|&i| x[i]).collect(),
            None => x,
        }
    }

    /// The sink of a start already past a terminal guard: the event happened before the
    /// run began (a wheel so fast its normal force is negative leaves the ground at once;
    /// the simulator, which fires guards when they cross, would not see it).
    fn past_terminal(&self, mode: Mode, x: &[f64]) -> Option<Sink> {
        let u = vec![0.0; self.model.input_dim()];
        let mut xp = x.to_vec();
        for (i, spec) in self.model.guards(mode).iter().enumerate() {
            let g = self.model.guard(mode, i, 0.0, x, &u);
            let past = match spec.direction {
                Direction::Falling => g < 0.0,
                Direction::Rising => g > 0.0,
                Direction::Either => false,
            };
            if past && let Jump::Terminal(t) = self.model.reset(mode, i, 0.0, x, &u, &mut xp) {
                return Some(sink_of_kind(t.kind));
            }
        }
        None
    }

    fn section_image(&self, section: &PoincareMap<Box<dyn Model>>, point: &[f64]) -> Image {
        let (mode, x) = self.state_at(point);
        if self.model.check_state(mode, &x).is_err() {
            return Image::Sink(Sink::Error);
        }
        if let Some(s) = self.past_terminal(mode, &x) {
            return Image::Sink(s);
        }
        let y = self.free_of(point);
        match section.apply(&y) {
            Ok(r) => Image::Point(self.indices.iter().map(|&i| r.x[i]).collect()),
            Err(e) => Image::Sink(sink_of_error(&e)),
        }
    }

    fn time_image(&self, t: f64, point: &[f64]) -> Image {
        let (mode, x) = self.state_at(point);
        if self.model.check_state(mode, &x).is_err() {
            return Image::Sink(Sink::Error);
        }
        if let Some(s) = self.past_terminal(mode, &x) {
            return Image::Sink(s);
        }
        let mut options = self.scenario.sim;
        options.t_max = t;
        let Ok(mut sim) = Simulation::new(self.model.as_ref(), mode, &x, options) else {
            return Image::Sink(Sink::Error);
        };
        match sim.run_until(t, &mut ()) {
            None => Image::Point(self.indices.iter().map(|&i| sim.state()[i]).collect()),
            Some(o) => Image::Sink(sink_of_outcome(&o)),
        }
    }
}

/// Whether state component `i` is a velocity: past the model's coordinates when it says
/// how many it has, else by name.
fn is_velocity(model: &dyn Model, i: usize, key: &str) -> bool {
    match model.dof() {
        Some(dof) => i >= dof && i < 2 * dof,
        None => key.ends_with("_dot"),
    }
}

/// The sink of a terminal kind.
fn sink_of_kind(kind: TerminationKind) -> Sink {
    match kind {
        TerminationKind::Fall => Sink::Fall,
        TerminationKind::Rest => Sink::Rest,
        TerminationKind::Escape => Sink::Escape,
    }
}

/// The sink of a run's ending.
fn sink_of_outcome(o: &Outcome) -> Sink {
    match o {
        Outcome::Terminated { termination, .. } => sink_of_kind(termination.kind),
        Outcome::Zeno { .. } => Sink::Rest,
        _ => Sink::Error,
    }
}

/// The sink of a failed return.
fn sink_of_error(e: &AnalysisError) -> Sink {
    match e {
        AnalysisError::Ended { termination, .. } => sink_of_kind(termination.kind),
        AnalysisError::LeftDomain(o) => sink_of_outcome(o),
        _ => Sink::Error,
    }
}

impl CellSystem for GraphPlan {
    fn image(&self, point: &[f64]) -> Image {
        match (&self.section, self.map) {
            (Some(s), MapKind::Section) => self.section_image(s, point),
            (_, MapKind::Time(t)) => self.time_image(t, point),
            _ => Image::Sink(Sink::Error),
        }
    }

    /// At rest the velocities are 0 and the positions those of the base state.
    fn rest_point(&self) -> Option<Vec<f64>> {
        Some(
            self.indices
                .iter()
                .zip(self.grid.axes())
                .map(|(&i, a)| if a.velocity { 0.0 } else { self.base[i] })
                .collect(),
        )
    }
}
