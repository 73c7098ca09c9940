//! Per-point metrics of a run and the limit cycle it settles on: what a sweep writes in a
//! row, what `moit cycle` prints, what a basin cell reports. Generic over models: a
//! model's cycle is described by a [`CycleSpec`] (its Poincaré section, the free
//! coordinates of the map, the mode at the section and the coordinate that measures the
//! distance travelled), and everything else comes from the [`Model`] trait,
//! [`PoincareMap`] and [`Simulation`].
//!
//! ```text
//!   approach:  x₀ (the scenario's initial state) ─flow to Σ→ x₁ = first return
//!   map P:     on the free coordinates y of the spec, base state x₁ with the distance
//!              coordinate set to 0
//!   cycle:     y* = P(y*) by damped Newton from y₁ (or, if that fails, from where repeated
//!              returns settle); period T, Floquet multipliers λᵢ = eig DP(y*)
//!   outcome:   returns from y₁ until max |y_k - y*| < tol ("converged", steps = k + 1
//!              counting the first return), or why they stopped (fall, zeno, ...)
//!   step:      d = x_dist(T) - x_dist(0) over one period, speed v = d / T
//!   cost of transport  c = Σ_events (E⁻ - E⁺) / (g d)   energy lost at the jumps of one
//!              period per unit weight and distance (= sin γ for a passive walker on a
//!              slope γ, where the impacts dissipate exactly the potential drop)
//! ```
//!
//! Models without a cycle (a ball on a fixed paddle, the springs) get the outcome of a
//! plain run ([`Outcome::code`]) and no cycle metrics.
//!
//! [`Model::cycle_spec`] says where a built model's cycle lives; its default is
//! [`cycle_spec`], the table by [`ModelKind`] (a kneed walker with unbalanced legs moves
//! the section to the right leg's heel strike, so its cycle is two steps: the period
//! and the step length are then those of the two steps).
//!
//! Everything here is deterministic: the same scenario gives bit-identical metrics on
//! any thread, so sweeps are reproducible for any thread count and sharding.

use super::Error;
use super::analysis::{
    AnalysisError, Convergence, FixedPoint, NewtonOptions, PoincareMap, Section,
};
use super::hybrid::{HybridSystem, Mode};
use super::models::{Model, ModelKind};
use super::scenario::Scenario;
use super::sim::{Event, Observer, Outcome, SimOptions, Simulation};

/// Where a model's limit cycle is sampled and which coordinates its map acts on.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleSpec {
    /// The Poincaré section (for a walker: just after heel strike).
    pub section: Section,
    /// State indices the map acts on (the others are fixed by the section or neutral).
    pub free: Vec<usize>,
    /// The mode the map starts in, at the section.
    pub mode: Mode,
    /// The state index that measures the distance travelled (neutral for the map; set
    /// to 0 at the section), for step length, speed and cost of transport.
    pub distance: Option<usize>,
}

/// The cycle of each model that has one (the one place that says so; see the module
/// docs for the trait method that should replace it).
///
/// - `rimless-wheel`: just after a forward strike, free `theta_dot` (theta after a strike
///   is `slope - alpha`), distance `x_contact`;
/// - `bouncing-ball-cpg`: just after a bounce, free every component (the ball's height
///   after a bounce is the paddle's, fixed by the CPG state: the map then has one extra
///   multiplier 0 across the section), no distance;
/// - the walkers: just after heel strike, free the angles and rates (the strike's
///   constraints add trivial multipliers 0), distance = the stance foot's position.
pub fn cycle_spec(kind: ModelKind) -> Option<CycleSpec> {
    match kind {
        ModelKind::RimlessWheel => Some(CycleSpec {
            section: Section::Event { mode: 0, guard: 0 },
            free: vec![1],
            mode: 0,
            distance: Some(2),
        }),
        ModelKind::BouncingBallCpg => Some(CycleSpec {
            section: Section::Event { mode: 0, guard: 0 },
            free: (0..6).collect(),
            mode: 0,
            distance: None,
        }),
        ModelKind::CompassGait | ModelKind::ArcFootWalker => Some(CycleSpec {
            section: Section::Event {
                mode: 0,
                guard: crate::models::CompassGait::HEEL_STRIKE,
            },
            free: (0..4).collect(),
            mode: 0,
            distance: Some(4),
        }),
        ModelKind::SimplestWalker => Some(CycleSpec {
            section: Section::Event {
                mode: 0,
                guard: crate::models::SimplestWalker::HEEL_STRIKE,
            },
            free: (0..4).collect(),
            mode: 0,
            distance: Some(4),
        }),
        ModelKind::KneedWalker => Some(CycleSpec {
            section: Section::Event {
                mode: crate::models::KneedWalker::KNEE_LOCKED,
                guard: crate::models::KneedWalker::HEEL_STRIKE,
            },
            free: (0..6).collect(),
            mode: crate::models::KneedWalker::KNEE_FREE,
            distance: Some(6),
        }),
        ModelKind::KneedWalkerCpg => Some(CycleSpec {
            section: Section::Event {
                mode: crate::models::KneedWalker::KNEE_LOCKED,
                guard: crate::models::KneedWalker::HEEL_STRIKE,
            },
            free: crate::models::walker_cpg::STEP_MAP_FREE.to_vec(),
            mode: crate::models::KneedWalker::KNEE_FREE,
            distance: Some(6),
        }),
        ModelKind::MassSpring
        | ModelKind::DampedSpring
        | ModelKind::Duffing
        | ModelKind::Ship
        | ModelKind::BouncingBall => None,
        // Its steps depend on where on the terrain the walker is: no one cycle.
        ModelKind::KneedWalkerTerrain => None,
    }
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

/// The metrics of one point of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMetrics {
    /// What happened from the initial state: `converged`, `not-converged`, `fall`,
    /// `zeno`, `escape`, `rest`, `no-return`, `no-fixed-point`, `failed`, or for models
    /// without a cycle the run's [`Outcome::code`].
    pub outcome: &'static str,
    /// Whether the returns reached the fixed point within the tolerance.
    pub converged: bool,
    /// Returns to the section until within tolerance (counting the first return).
    pub steps_to_converge: Option<usize>,
    /// The cycle's period (s), when a fixed point was found.
    pub period: Option<f64>,
    /// Distance per period.
    pub step_length: Option<f64>,
    /// Mean speed.
    pub speed: Option<f64>,
    /// Largest modulus of the Floquet multipliers.
    pub max_abs_multiplier: Option<f64>,
    /// Mechanical cost of transport.
    pub cost_of_transport: Option<f64>,
    /// Why the run ended early (a fall's reason, a Zeno pile-up), empty otherwise.
    pub fall_reason: String,
}

impl PointMetrics {
    /// The metrics of a point that found no cycle: `outcome` and the `reason` in
    /// `fall_reason`, nothing measured.
    pub fn ended(outcome: &'static str, reason: String) -> Self {
        Self {
            outcome,
            converged: false,
            steps_to_converge: None,
            period: None,
            step_length: None,
            speed: None,
            max_abs_multiplier: None,
            cost_of_transport: None,
            fall_reason: reason,
        }
    }

    fn with_cycle(mut self, cycle: &Cycle) -> Self {
        self.period = Some(cycle.period());
        self.step_length = cycle.step_length;
        self.speed = cycle.speed;
        self.max_abs_multiplier = Some(cycle.max_abs_multiplier());
        self.cost_of_transport = cycle.cost_of_transport;
        self
    }
}

/// The outcome code and reason of a failed return.
pub fn error_outcome(e: &AnalysisError) -> (&'static str, String) {
    match e {
        AnalysisError::Ended { termination, t } => (
            match termination.kind {
                super::hybrid::TerminationKind::Fall => "fall",
                super::hybrid::TerminationKind::Rest => "rest",
                super::hybrid::TerminationKind::Escape => "escape",
            },
            format!("{} (t = {t} s)", termination.reason),
        ),
        AnalysisError::NoReturn { .. } => ("no-return", e.to_string()),
        // The map's times are relative to the return: say what happened, not when.
        AnalysisError::LeftDomain(Outcome::Zeno { .. }) => (
            "zeno",
            "events pile up in vanishing time (Zeno: at rest on two supports)".to_string(),
        ),
        AnalysisError::LeftDomain(o) => (o.code(), o.to_string()),
        AnalysisError::NewtonFailed { .. } | AnalysisError::Singular { .. } => {
            ("no-fixed-point", e.to_string())
        }
        AnalysisError::Setup(_) => ("failed", e.to_string()),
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
fn approach<'m>(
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
fn fixed_point_from(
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

fn cycle_from(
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

/// The metrics of one point: where the returns from `(mode, x0)` go (outcome, steps to
/// converge) and the cycle's measures when a fixed point exists near the first return.
/// Without a spec, the outcome of a plain run of `sim.t_max`.
pub fn evaluate(
    model: &dyn Model,
    spec: Option<&CycleSpec>,
    mode: Mode,
    x0: &[f64],
    sim: SimOptions,
    gravity: Option<f64>,
    opts: &MetricsOptions,
) -> PointMetrics {
    let Some(spec) = spec else {
        return plain_run(model, mode, x0, sim);
    };
    if let Err(e) = opts.validate() {
        return PointMetrics::ended("failed", e.to_string());
    }
    let (map, y1) = match approach(model, spec, mode, x0, sim) {
        Ok(a) => a,
        Err(e) => {
            let (code, reason) = error_outcome(&e);
            return PointMetrics::ended(code, reason);
        }
    };
    let cycle = fixed_point_from(&map, &y1, opts)
        .and_then(|fp| cycle_from(model, spec, &map, fp, sim, gravity));
    match cycle {
        Ok(cycle) => {
            let run = map.convergence(&y1, &cycle.fixed_point.y, opts.tol, opts.max_returns);
            let metrics = match run {
                Convergence::Converged { steps } => PointMetrics {
                    converged: true,
                    steps_to_converge: Some(steps + 1),
                    ..PointMetrics::ended("converged", String::new())
                },
                Convergence::NotConverged { distance } => PointMetrics::ended(
                    "not-converged",
                    format!(
                        "{} returns, still {distance:.3e} from the fixed point",
                        opts.max_returns
                    ),
                ),
                Convergence::Failed { error, .. } => {
                    let (code, reason) = error_outcome(&error);
                    PointMetrics::ended(code, reason)
                }
            };
            metrics.with_cycle(&cycle)
        }
        // No fixed point: the returns themselves say what happened.
        Err(e) => {
            let (code, reason) = match returns_outcome(&map, &y1, opts) {
                Some(failure) => failure,
                None => error_outcome(&e),
            };
            PointMetrics::ended(code, reason)
        }
    }
}

/// How repeated returns from `y1` end when they fail within `max_returns` (a fall, a
/// pile-up); `None` when they keep returning.
fn returns_outcome(
    map: &PoincareMap<&dyn Model>,
    y1: &[f64],
    opts: &MetricsOptions,
) -> Option<(&'static str, String)> {
    let mut y = y1.to_vec();
    for _ in 0..opts.max_returns {
        match map.apply(&y) {
            Ok(r) => y = r.y,
            Err(e) => return Some(error_outcome(&e)),
        }
    }
    None
}

fn plain_run(model: &dyn Model, mode: Mode, x0: &[f64], sim: SimOptions) -> PointMetrics {
    let mut run = match Simulation::new(model, mode, x0, sim) {
        Ok(run) => run,
        Err(e) => return PointMetrics::ended("failed", e.to_string()),
    };
    let outcome = run.run(&mut ());
    let reason = match &outcome {
        Outcome::TimeUp { .. } | Outcome::EventLimit { .. } | Outcome::StepLimit { .. } => {
            String::new()
        }
        other => other.to_string(),
    };
    PointMetrics::ended(outcome.code(), reason)
}

/// [`evaluate`] for a scenario: its model, [`cycle_spec`], initial state, settings and
/// `g` (when its table has one).
pub fn evaluate_scenario(scenario: &Scenario, opts: &MetricsOptions) -> PointMetrics {
    let model = match scenario.build() {
        Ok(m) => m,
        Err(e) => return PointMetrics::ended("failed", e.to_string()),
    };
    if let Err(e) = model.check_state(scenario.initial_mode, &scenario.initial) {
        return PointMetrics::ended("failed", e.to_string());
    }
    let spec = model.cycle_spec();
    evaluate(
        model.as_ref(),
        spec.as_ref(),
        scenario.initial_mode,
        &scenario.initial,
        scenario.sim,
        scenario.params.try_get("g").ok(),
        opts,
    )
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

/// The outcome and steps to converge of one basin cell: returns from `(mode, x0)` to a
/// known fixed point `y_star` of the spec's map (the same target for every cell of a
/// grid of initial states).
pub fn converge_to(
    model: &dyn Model,
    spec: &CycleSpec,
    mode: Mode,
    x0: &[f64],
    y_star: &[f64],
    sim: SimOptions,
    opts: &MetricsOptions,
) -> PointMetrics {
    let (map, y1) = match approach(model, spec, mode, x0, sim) {
        Ok(a) => a,
        Err(e) => {
            let (code, reason) = error_outcome(&e);
            return PointMetrics::ended(code, reason);
        }
    };
    match map.convergence(&y1, y_star, opts.tol, opts.max_returns) {
        Convergence::Converged { steps } => PointMetrics {
            converged: true,
            steps_to_converge: Some(steps + 1),
            ..PointMetrics::ended("converged", String::new())
        },
        Convergence::NotConverged { distance } => PointMetrics::ended(
            "not-converged",
            format!("still {distance:.3e} from the fixed point"),
        ),
        Convergence::Failed { error, .. } => {
            let (code, reason) = error_outcome(&error);
            PointMetrics::ended(code, reason)
        }
    }
}

/// What counts as a recovered gait in [`gait_recovery`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecoveryTolerance {
    /// Largest relative change of a step's length from the cycle's (default 5%).
    pub step_length: f64,
    /// Largest relative change of a step's duration from the cycle's period (default 2%).
    pub period: f64,
    /// Distance to the fixed point (max norm over the free coordinates, just after heel
    /// strike) counted as converged (default `1e-3`).
    pub state: f64,
    /// Steps walked (default 60): a gait is recovered only if every step up to here
    /// stays within the tolerances.
    pub horizon: usize,
}

impl Default for RecoveryTolerance {
    fn default() -> Self {
        Self {
            step_length: 0.05,
            period: 0.02,
            state: 1e-3,
            horizon: 60,
        }
    }
}

/// How a walker got back to its cycle after a disturbance ([`gait_recovery`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitRecovery {
    /// The steps' lengths (m) from the disturbance on (the first is the disturbed step).
    pub step_lengths: Vec<f64>,
    /// The steps' durations (s).
    pub periods: Vec<f64>,
    /// The number of steps off the cycle's step length or period (beyond the
    /// tolerances) before every later step within the horizon is within them: 0 when no
    /// step was off; `None` after a fall, or when the last step is still off. The larger
    /// of [`GaitRecovery::period_after`] and [`GaitRecovery::step_after`].
    pub recovered_after: Option<usize>,
    /// As `recovered_after`, for the period alone (the rhythm).
    pub period_after: Option<usize>,
    /// As `recovered_after`, for the step length alone (the stride).
    pub step_after: Option<usize>,
    /// Steps until the state just after heel strike is within the state tolerance of the
    /// fixed point and stays there up to the horizon (the returns [`converge_to`] counts);
    /// `None` after a fall or when the last step is still beyond it.
    pub converged_after: Option<usize>,
    /// Why the walk ended before the horizon (a fall), if it did.
    pub failure: Option<String>,
}

/// Walk `sim` (a walker running on its cycle's section `spec`, an event section; just
/// disturbed by a push, say) heel strike to heel strike for `tol.horizon` steps and
/// measure how it recovers the cycle with fixed point `y_star` (on `spec.free`), step
/// length `cycle_step` and period `cycle_period`. `since_strike` is the time since the
/// last strike when `sim` starts (0 when it starts just after one), so the first step's
/// duration is counted in full. `sim`'s `t_max` must leave room for the horizon.
///
/// A gait is *recovered* after `n` steps when every step from the `n + 1`-th on has its
/// length within `tol.step_length` and its duration within `tol.period` (relative) of
/// the cycle's: what a viewer sees as the walker back in its stride. The state converges
/// (to `tol.state`) at the pace of the slowest multiplier, usually later.
pub fn gait_recovery<S: HybridSystem>(
    sim: &mut Simulation<S>,
    spec: &CycleSpec,
    y_star: &[f64],
    cycle_step: f64,
    cycle_period: f64,
    since_strike: f64,
    tol: &RecoveryTolerance,
) -> GaitRecovery {
    let mut r = GaitRecovery {
        step_lengths: Vec::new(),
        periods: Vec::new(),
        recovered_after: None,
        period_after: None,
        step_after: None,
        converged_after: None,
        failure: None,
    };
    let (Section::Event { mode, guard }, Some(d)) = (spec.section, spec.distance) else {
        r.failure = Some("gait recovery needs an event section and a distance".into());
        return r;
    };
    let (mut t0, mut x0) = (sim.time() - since_strike, sim.state()[d]);
    let (mut last_long, mut last_slow, mut last_far) = (0, 0, 0);
    for k in 1..=tol.horizon {
        let limit = sim.time() + 3.0 * cycle_period + 1.0;
        match sim.run_to_event(limit, &mut (), |m, g| m == mode && g == guard) {
            Ok(t) => {
                let (len, dur) = (sim.state()[d] - x0, t - t0);
                (t0, x0) = (t, sim.state()[d]);
                if (len / cycle_step - 1.0).abs() > tol.step_length {
                    last_long = k;
                }
                if (dur / cycle_period - 1.0).abs() > tol.period {
                    last_slow = k;
                }
                let far = spec
                    .free
                    .iter()
                    .zip(y_star)
                    .any(|(&i, y)| (sim.state()[i] - y).abs() >= tol.state);
                if far {
                    last_far = k;
                }
                r.step_lengths.push(len);
                r.periods.push(dur);
            }
            Err(outcome) => {
                r.failure = Some(outcome.to_string());
                return r;
            }
        }
    }
    let n = tol.horizon;
    r.step_after = (last_long < n).then_some(last_long);
    r.period_after = (last_slow < n).then_some(last_slow);
    r.recovered_after = r
        .step_after
        .max(r.period_after)
        .filter(|_| r.step_after.is_some() && r.period_after.is_some());
    r.converged_after = (last_far < n).then_some(last_far + 1);
    r
}

#[cfg(test)]
mod tests {
    use super::super::models::RimlessWheel;
    use super::*;

    fn wheel_scenario(slope: f64) -> Scenario {
        let mut s = Scenario::for_model(ModelKind::RimlessWheel);
        s.set(&format!("slope={slope}")).unwrap();
        s
    }

    /// Tedrake's closed form: θ̇* = cot(2α) √(4 g/l sin α sin γ), multiplier cos²(2α),
    /// step 2 l sin α, and the impacts dissipate the potential drop: cost sin γ.
    #[test]
    fn the_rimless_wheel_cycle_matches_the_closed_form() {
        let s = wheel_scenario(0.1);
        let w = RimlessWheel::from_params(&s.params);
        let c = scenario_cycle(&s, &MetricsOptions::default()).unwrap();
        assert_eq!(c.section, "after forward-strike");
        assert!((c.state[1] - w.steady_speed().unwrap()).abs() < 1e-8);
        assert!((c.state[0] - (w.slope - w.alpha)).abs() < 1e-12);
        assert_eq!(c.state[2], 0.0);
        assert!((c.max_abs_multiplier() - w.return_map_slope()).abs() < 1e-5);
        assert!(c.is_stable());
        assert!((c.step_length.unwrap() - w.step_length()).abs() < 1e-9);
        assert!((c.cost_of_transport.unwrap() - 0.1f64.sin()).abs() < 1e-6);
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert_eq!(m.outcome, "converged");
        assert!(m.converged && m.steps_to_converge.unwrap() > 1, "{m:?}");
        assert_eq!(m.period, Some(c.period()));
    }

    #[test]
    fn a_wheel_on_level_ground_stops_on_two_spokes() {
        let mut s = wheel_scenario(0.0);
        s.set_initial("theta_dot", 0.5).unwrap();
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert!(!m.converged, "{m:?}");
        assert!(m.period.is_none());
        assert!(!m.fall_reason.is_empty(), "{m:?}");
    }

    #[test]
    fn models_without_a_cycle_report_the_run() {
        let s = Scenario::builtin("bouncing-ball").unwrap();
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert_eq!(m.outcome, "zeno");
        let err = scenario_cycle(&s, &MetricsOptions::default()).unwrap_err();
        assert!(err.to_string().contains("rimless-wheel"), "{err}");
    }

    #[test]
    fn metrics_are_bit_identical_across_threads() {
        let s = wheel_scenario(0.05);
        let here = evaluate_scenario(&s, &MetricsOptions::default());
        let there = std::thread::spawn(move || evaluate_scenario(&s, &MetricsOptions::default()))
            .join()
            .unwrap();
        assert_eq!(
            here.period.map(f64::to_bits),
            there.period.map(f64::to_bits)
        );
        assert_eq!(here, there);
    }
}
