//! A model's limit cycle: where it lives ([`CycleSpec`], declared by each model), and
//! finding it from a state or a scenario (the approach, damped Newton on the Poincaré map,
//! Floquet multipliers, step length, speed and cost of transport). [`crate::measures`]
//! turns it into a sweep row; [`crate::metrics`] has the whole picture.

use crate::Error;
use crate::analysis::{AnalysisError, FixedPoint, NewtonOptions, PoincareMap, Section};
use crate::hybrid::Mode;
use crate::models::{Model, ModelKind};
use crate::scenario::Scenario;
use crate::sim::{Event, Observer, SimOptions, Simulation};

pub use crate::analysis::CycleSpec;

/// The cycle of a model kind at its default parameters: its [`crate::models::ModelInfo`]
/// `cycle`, which each model declares in its own file.
pub fn cycle_spec(kind: ModelKind) -> Option<CycleSpec> {
    (kind.info().cycle)()
}

/// Settings of [`evaluate`] and [`find_cycle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsOptions {
    /// Converged when `max |y - y*| <` this (max norm over the free coordinates).
    pub tol: f64,
    /// Largest number of returns to the section before a run counts as not converged.
    pub max_returns: usize,
    /// The Newton iteration for the fixed point.
    pub newton: NewtonOptions,
}

impl Default for MetricsOptions {
    fn default() -> Self {
        Self {
            tol: 1e-6,
            max_returns: 200,
            newton: NewtonOptions::default(),
        }
    }
}

impl MetricsOptions {
    /// Check the settings; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(Error::OutOfRange {
                field: "metrics.tol".into(),
                value: self.tol,
                range: "(0, inf)".into(),
            });
        }
        if self.max_returns == 0 {
            return Err(Error::OutOfRange {
                field: "metrics.max_returns".into(),
                value: 0.0,
                range: "[1, inf)".into(),
            });
        }
        self.newton.validate()
    }
}

/// A limit cycle found by [`find_cycle`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// The section, in words (`after forward-strike`).
    pub section: String,
    /// The state names, in state order.
    pub state_names: Vec<String>,
    /// The full state at the section on the cycle (distance coordinate 0).
    pub state: Vec<f64>,
    /// The fixed point of the map: free coordinates, period, multipliers.
    pub fixed_point: FixedPoint,
    /// Distance travelled in one period (for models with a distance coordinate).
    pub step_length: Option<f64>,
    /// Mean speed, step length over period.
    pub speed: Option<f64>,
    /// Energy lost at the jumps of one period per unit weight and distance.
    pub cost_of_transport: Option<f64>,
}

impl Cycle {
    /// Return time of the map at the fixed point (seconds).
    pub fn period(&self) -> f64 {
        self.fixed_point.period
    }
    /// Largest modulus of the Floquet multipliers.
    pub fn max_abs_multiplier(&self) -> f64 {
        self.fixed_point.max_abs_multiplier()
    }
    /// Whether every multiplier is inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.fixed_point.is_stable()
    }
}

/// The section in words: `after forward-strike`, or `theta = 0.1 rising`.
pub fn section_text(model: &dyn Model, section: &Section) -> String {
    match *section {
        Section::Event { mode, guard } => match model.guards(mode).get(guard) {
            Some(g) => format!("after {}", g.name),
            None => format!("after guard {guard} of mode {mode}"),
        },
        Section::Plane {
            index,
            value,
            direction,
        } => format!("{} = {value} {direction:?}", model.state_name(index)).to_lowercase(),
    }
}

/// Sums the energy lost at the jumps of a run.
struct JumpLoss<'a> {
    model: &'a dyn Model,
    loss: f64,
    complete: bool,
}

impl Observer for JumpLoss<'_> {
    fn on_event(&mut self, e: &Event<'_>) {
        let before = self.model.energy(e.mode_before, e.x_before);
        let after = e.mode_after.and_then(|m| self.model.energy(m, e.x_after));
        match (before, after) {
            (Some(b), Some(a)) => self.loss += b - a,
            _ => self.complete = false,
        }
    }
}

/// The first return to the section from `(mode, x0)` and the map on the spec's free
/// coordinates based there.
pub(crate) fn approach<'m>(
    model: &'m dyn Model,
    spec: &CycleSpec,
    mode: Mode,
    x0: &[f64],
    sim: SimOptions,
) -> Result<(PoincareMap<&'m dyn Model>, Vec<f64>), AnalysisError> {
    let all: Vec<usize> = (0..model.dim()).collect();
    let first = PoincareMap::new(model, spec.section, mode, x0, &all, sim)?.apply(x0)?;
    let mut base = first.x;
    if let Some(d) = spec.distance {
        base[d] = 0.0;
    }
    let map = PoincareMap::new(model, spec.section, first.mode, &base, &spec.free, sim)?;
    let y1 = spec.free.iter().map(|&i| base[i]).collect();
    Ok((map, y1))
}

/// Newton from `y1`; if that fails, from where repeated returns settle (within
/// `tol / 100` from one return to the next, or after `max_returns`), first at the Newton
/// tolerance, then at `tol / 100` (for maps whose integration noise is above the Newton
/// tolerance).
pub(crate) fn fixed_point_from(
    map: &PoincareMap<&dyn Model>,
    y1: &[f64],
    opts: &MetricsOptions,
) -> Result<FixedPoint, AnalysisError> {
    let first = match map.fixed_point(y1, &opts.newton) {
        Ok(fp) => return Ok(fp),
        Err(e) => e,
    };
    let mut y = y1.to_vec();
    for _ in 0..opts.max_returns {
        let next = map.apply(&y)?.y;
        let step = next
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        y = next;
        if step < 1e-2 * opts.tol {
            break;
        }
    }
    if let Ok(fp) = map.fixed_point(&y, &opts.newton) {
        return Ok(fp);
    }
    let relaxed = NewtonOptions {
        tol: opts.newton.tol.max(1e-2 * opts.tol),
        ..opts.newton
    };
    map.fixed_point(&y, &relaxed).map_err(|_| first)
}

/// Step length, speed and cost of transport over one period from the cycle's state.
fn cycle_measures(
    model: &dyn Model,
    spec: &CycleSpec,
    state: &[f64],
    period: f64,
    gravity: Option<f64>,
    sim: SimOptions,
) -> (Option<f64>, Option<f64>, Option<f64>) {
    let Some(d) = spec.distance else {
        return (None, None, None);
    };
    let Ok(mut run) = Simulation::new(model, spec.mode, state, sim) else {
        return (None, None, None);
    };
    let mut loss = JumpLoss {
        model,
        loss: 0.0,
        complete: true,
    };
    let reached = match spec.section {
        Section::Event { mode, guard } => run
            .run_to_event(1.5 * period + 1.0, &mut loss, |m, g| {
                m == mode && g == guard
            })
            .is_ok(),
        Section::Plane { .. } => run.run_until(period, &mut loss).is_none(),
    };
    if !reached {
        return (None, None, None);
    }
    let length = run.state()[d] - state[d];
    let speed = (period > 0.0).then(|| length / period);
    let cot = match gravity {
        Some(g) if loss.complete && g > 0.0 && length.abs() > 0.0 => Some(loss.loss / (g * length)),
        _ => None,
    };
    (Some(length), speed, cot)
}

/// The limit cycle reached from `(mode, x0)`: the first return to the spec's section,
/// then the fixed point of the map on its free coordinates and the cycle's measures.
/// `gravity` (the model's `g`) normalises the cost of transport.
pub fn find_cycle(
    model: &dyn Model,
    spec: &CycleSpec,
    mode: Mode,
    x0: &[f64],
    sim: SimOptions,
    gravity: Option<f64>,
    opts: &MetricsOptions,
) -> Result<Cycle, AnalysisError> {
    opts.validate()?;
    let (map, y1) = approach(model, spec, mode, x0, sim)?;
    let fixed_point = fixed_point_from(&map, &y1, opts)?;
    cycle_from(model, spec, &map, fixed_point, sim, gravity)
}

pub(crate) fn cycle_from(
    model: &dyn Model,
    spec: &CycleSpec,
    map: &PoincareMap<&dyn Model>,
    fixed_point: FixedPoint,
    sim: SimOptions,
    gravity: Option<f64>,
) -> Result<Cycle, AnalysisError> {
    let state = map.embed(&fixed_point.y);
    let (step_length, speed, cost_of_transport) =
        cycle_measures(model, spec, &state, fixed_point.period, gravity, sim);
    Ok(Cycle {
        section: section_text(model, &spec.section),
        state_names: (0..model.dim())
            .map(|i| model.state_name(i).into_owned())
            .collect(),
        state,
        fixed_point,
        step_length,
        speed,
        cost_of_transport,
    })
}

/// [`find_cycle`] for a scenario; an error naming the model when it has no cycle.
pub fn scenario_cycle(scenario: &Scenario, opts: &MetricsOptions) -> Result<Cycle, AnalysisError> {
    let model = scenario.build()?;
    let spec = model.cycle_spec().ok_or_else(|| no_cycle(scenario.model))?;
    model.check_state(scenario.initial_mode, &scenario.initial)?;
    find_cycle(
        model.as_ref(),
        &spec,
        scenario.initial_mode,
        &scenario.initial,
        scenario.sim,
        scenario.params.try_get("g").ok(),
        opts,
    )
}

/// The error for a model without a cycle, listing the models that have one.
pub fn no_cycle(kind: ModelKind) -> Error {
    let with: Vec<&str> = ModelKind::ALL
        .iter()
        .filter(|k| cycle_spec(**k).is_some())
        .map(|k| k.name())
        .collect();
    Error::Invalid {
        field: format!("model '{}'", kind.name()),
        message: format!(
            "has no limit cycle to analyse (models with one: {})",
            with.join(", ")
        ),
    }
}
