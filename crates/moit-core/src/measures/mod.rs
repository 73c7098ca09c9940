//! Per-point measures of a run for sweeps and basin cells ([`PointMetrics`], [`evaluate`]):
//! the outcome, the steps to converge and, for a model with a cycle, the cycle's measures;
//! for a body in the plane without one (the fish), its stroke, speed and turn rate
//! ([`planar`]). See [`crate::metrics`] for the whole picture.

pub mod planar;

use crate::analysis::{AnalysisError, Convergence, PoincareMap};
use crate::cycle::{Cycle, CycleSpec, MetricsOptions, approach, cycle_from, fixed_point_from};
use crate::hybrid::Mode;
use crate::models::Model;
use crate::scenario::Scenario;
use crate::sim::{Outcome, SimOptions, Simulation};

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
    /// Mean heading rate (rad/s, counter-clockwise positive), for a body in the plane
    /// without a cycle ([`planar`]: the fish); `None` for the others.
    pub turn_rate: Option<f64>,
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
            turn_rate: None,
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

/// A run of `sim.t_max`: its outcome and, for a body in the plane, the measures of its
/// second half ([`planar`]: period and stroke length, speed along the path, turn rate).
fn plain_run(model: &dyn Model, mode: Mode, x0: &[f64], sim: SimOptions) -> PointMetrics {
    let mut run = match Simulation::new(model, mode, x0, sim) {
        Ok(run) => run,
        Err(e) => return PointMetrics::ended("failed", e.to_string()),
    };
    let start = run.time();
    let mut meter = planar::PlanarMeter::new(model, start + 0.5 * (sim.t_max - start));
    let outcome = match meter.as_mut() {
        Some(meter) => run.run(meter),
        None => run.run(&mut ()),
    };
    let planar = meter.and_then(|m| m.measures());
    let reason = match &outcome {
        Outcome::TimeUp { .. } | Outcome::EventLimit { .. } | Outcome::StepLimit { .. } => {
            String::new()
        }
        other => other.to_string(),
    };
    PointMetrics {
        period: planar.map(|m| m.period),
        step_length: planar.map(|m| m.stroke_length),
        speed: planar.map(|m| m.speed),
        turn_rate: planar.map(|m| m.turn_rate),
        ..PointMetrics::ended(outcome.code(), reason)
    }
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
