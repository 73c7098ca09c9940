//! Simulation of hybrid systems: integration, event location, Zeno detection, traces.
//!
//! A [`Simulation`] owns a system, its state `(t, mode, x)` and an integrator. Each call to
//! [`Simulation::step`] takes one accepted integration step and then looks for guard
//! crossings on that step's **dense output**:
//!
//! ```text
//!   1. integrate [t0, t0 + h] (RK4 fixed, or Dopri5 / Dop853 / Vern7 adaptive)
//!   2. for each guard of the mode, evaluate it at up to `guard_samples` evenly spaced
//!      interior points of the dense output (fewer in a short step: no more than
//!      `⌊h / guard_spacing⌋`, so samples lie about `guard_spacing` apart in time, not a
//!      fixed fraction of a step) and at the end; a bracket is a pair of points with the guard on its
//!      safe side (> 0 for Falling) and then at or past zero (Dop853 and Vern7, whose
//!      dense outputs cost three and five more evaluations, sample the free cubic Hermite
//!      interpolant of the step's ends first and build their own interpolant, sampled
//!      again, only for a step where those samples bracket a crossing or a guard comes
//!      closer to zero than it moves over the step)
//!   3. refine each bracket by Illinois regula falsi on g(x(t)) to |Δt| ≤ event_tol
//!   4. the earliest root wins; the trace gets the state just before and just after the jump
//! ```
//!
//! A guard that starts at zero (|g| ≤ `zero_tol`, e.g. right after the reset that put it
//! there) does not fire at once: it is armed only if the flow carries it to its safe side
//! (the sign of dg/dt along the flow, by a central difference), so a short excursion to
//! the safe side and back (the last tiny bounces of a ball) is still located, while a
//! guard moving to its firing side (a foot scuffing right after heel strike) waits until
//! it has been seen strictly on its safe side. A guard that starts past its threshold
//! likewise waits.
//!
//! The step size carries over from step to step and across events, except into another
//! mode: a mode is entered with the step proposed after the first step of its last visit
//! (modes move on their own time scales; for the kneed walker, carrying the knee-locked
//! swing's 0.05 s into the knee-free swing cost a rejected attempt every step).
//!
//! Every run is bounded: by time (`t_max`), by the number of steps and of events, and by
//! Zeno detection — when `zeno_count` consecutive events are closer than `zeno_interval`,
//! the run ends with [`Outcome::Zeno`] carrying the accumulation time estimated from the
//! geometric decay of the last intervals, `t∞ = t_k + Δ_k r / (1 - r)`, `r = Δ_k / Δ_{k-1}`.
//!
//! ```
//! use moit_core::models::MassSpring;
//! use moit_core::sim::{SimOptions, Simulation, Trace};
//!
//! let model = MassSpring { m: 1.0, k: 1.0 };
//! let mut sim = Simulation::new(&model, 0, &[1.0, 0.0], SimOptions::default()).unwrap();
//! let mut trace = Trace::every_step(&sim);
//! let outcome = sim.run_until(std::f64::consts::PI, &mut trace);
//! assert!(outcome.is_none(), "still running at t = pi");
//! assert!((sim.state()[0] + 1.0).abs() < 1e-8, "half a period: q = -1");
//! ```

use std::borrow::Cow;

use crate::Error;
use crate::hybrid::{Direction, HybridSystem, Jump, Mode, Termination};
use crate::integrate::{Method, Stepper, initial_step};

/// How close to zero, against its variation over the step, a guard may come at an
/// interior sample of the cheap Hermite interpolant before the step is sampled again on
/// the method's dense output (see `Simulation::scan_guards`): the least factor, used on
/// steps that are short against the motion (`Simulation::close_call_factor` raises it, to
/// 1 at most, on long ones).
///
/// The two interpolants agree at the step's ends and differ inside by the cubic
/// Hermite's error, `h⁴ θ²(1-θ)² x⁗ / 24`, at most `h⁴ x⁗ / 384`. A guard grazing zero
/// varies over the step by at least about `g̈ h² / 8` (least when its minimum is at the
/// step's middle), so the interpolants' difference in `g` is below its variation by a
/// factor of about `(h/T)² / 48` for motion on the time scale `T`: under 1/16 with a
/// margin of 3 while `h < T`; the factor used grows as `(h/T)²` from `h = T/4` and is 1
/// from `h ≈ T` on (Dop853 takes `h/T` of 0.1-0.4 on the walkers at rtol 1e-8, up to
/// about 3 on a unit spring at rtol 1e-2; this module's unit test checks that the cheap
/// pass finds exactly the events the dense output finds there). A guard that only
/// starts or ends at zero (just reset, or about to fire in the next step) is not a close
/// call on a short step with up to two samples: its interior samples are a fixed share
/// of its variation (`θ²` for one leaving zero with zero rate: 1/9 at the first of two
/// samples), above 1/16.
const CLOSE_CALL: f64 = 1.0 / 16.0;

/// Settings of a simulation run. Every run is bounded by `t_max`, `max_steps` and
/// `max_events`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimOptions {
    /// The integrator and its settings.
    pub integrator: Method,
    /// End time of [`Simulation::run`] (seconds).
    pub t_max: f64,
    /// Largest number of accepted steps before the run ends with [`Outcome::StepLimit`].
    pub max_steps: usize,
    /// Largest number of events before the run ends with [`Outcome::EventLimit`].
    pub max_events: usize,
    /// Two events closer than this (seconds) count as a short interval.
    pub zeno_interval: f64,
    /// This many consecutive short intervals end the run with [`Outcome::Zeno`].
    pub zeno_count: usize,
    /// The most interior points of a step at which guards are sampled (besides its end);
    /// a step shorter than `guard_samples` spacings takes `⌊h / guard_spacing⌋` (see
    /// [`Self::guard_spacing`]).
    pub guard_samples: usize,
    /// The time between guard samples that is enough (seconds): a step of length `h`
    /// samples its guards at `min(guard_samples, ⌊h / guard_spacing⌋)` evenly spaced
    /// interior points, so samples (and the steps' ends) lie at most `guard_spacing` apart
    /// wherever `guard_samples` allows that, and a step that is already shorter
    /// than `guard_spacing` is sampled at its end only. The default, 1/60 s, is the
    /// spacing of two interior samples at the default `h_max` (0.05 s). 0 samples every
    /// step at `guard_samples` points, however short.
    pub guard_spacing: f64,
    /// A guard with |g| ≤ `zero_tol` at the start of a step counts as "at zero".
    pub zero_tol: f64,
    /// Event times are located to this absolute tolerance (seconds), or to a few ulps
    /// of `t` when that is larger.
    pub event_tol: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            integrator: Method::default(),
            t_max: 100.0,
            max_steps: 10_000_000,
            max_events: 100_000,
            zeno_interval: 1e-4,
            zeno_count: 3,
            guard_samples: 2,
            guard_spacing: 1.0 / 60.0,
            zero_tol: 1e-13,
            event_tol: 1e-14,
        }
    }
}

impl SimOptions {
    /// Options with this integrator and the other settings at their defaults.
    pub fn with_method(integrator: Method) -> Self {
        Self {
            integrator,
            ..Self::default()
        }
    }
    /// Check every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), Error> {
        self.integrator.validate()?;
        let check = |field: &str, value: f64, ok: bool, range: &str| {
            if ok {
                Ok(())
            } else {
                Err(Error::OutOfRange {
                    field: format!("sim.{field}"),
                    value,
                    range: range.into(),
                })
            }
        };
        check(
            "t_max",
            self.t_max,
            self.t_max.is_finite() && self.t_max > 0.0 && self.t_max <= 1e7,
            "(0, 1e7] s",
        )?;
        check(
            "max_steps",
            self.max_steps as f64,
            (1..=1_000_000_000).contains(&self.max_steps),
            "[1, 1e9]",
        )?;
        check(
            "max_events",
            self.max_events as f64,
            (1..=100_000_000).contains(&self.max_events),
            "[1, 1e8]",
        )?;
        check(
            "zeno_interval",
            self.zeno_interval,
            self.zeno_interval.is_finite() && self.zeno_interval >= 0.0,
            "[0, inf) s",
        )?;
        check(
            "zeno_count",
            self.zeno_count as f64,
            (1..=1000).contains(&self.zeno_count),
            "[1, 1000]",
        )?;
        check(
            "guard_samples",
            self.guard_samples as f64,
            self.guard_samples <= 64,
            "[0, 64]",
        )?;
        check(
            "guard_spacing",
            self.guard_spacing,
            self.guard_spacing.is_finite() && (0.0..=1e3).contains(&self.guard_spacing),
            "[0, 1000] s",
        )?;
        check(
            "zero_tol",
            self.zero_tol,
            self.zero_tol.is_finite() && (0.0..=1e-3).contains(&self.zero_tol),
            "[0, 1e-3]",
        )?;
        check(
            "event_tol",
            self.event_tol,
            self.event_tol.is_finite() && self.event_tol > 0.0 && self.event_tol <= 1e-3,
            "(0, 1e-3] s",
        )
    }
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The run reached its end time `t_max` (the normal end of a timed run).
    TimeUp {
        /// The end time.
        t: f64,
    },
    /// The run took `max_steps` accepted steps.
    StepLimit {
        /// Time reached.
        t: f64,
    },
    /// The run had `max_events` events.
    EventLimit {
        /// Time reached.
        t: f64,
    },
    /// Events piled up in vanishing time (a ball coming to rest on a paddle).
    Zeno {
        /// Time of the last event simulated.
        t_last: f64,
        /// Estimated accumulation time of the events.
        t_accumulation: f64,
        /// Mode at the end.
        mode: Mode,
    },
    /// The model ended the run: a fall, a rest, a lift-off.
    Terminated {
        /// When.
        t: f64,
        /// What and why.
        termination: Termination,
    },
    /// A section-seeking run found no event within its time limit.
    NoEvent {
        /// The time limit.
        t: f64,
    },
    /// The integrator could not continue (step size underflow, non-finite state).
    Failed {
        /// When.
        t: f64,
        /// Why.
        reason: Cow<'static, str>,
    },
}

impl Outcome {
    /// A short machine-friendly name: `time-up`, `zeno`, `fall`, `rest`, ...
    pub fn code(&self) -> &'static str {
        match self {
            Outcome::TimeUp { .. } => "time-up",
            Outcome::StepLimit { .. } => "step-limit",
            Outcome::EventLimit { .. } => "event-limit",
            Outcome::Zeno { .. } => "zeno",
            Outcome::Terminated { termination, .. } => match termination.kind {
                crate::hybrid::TerminationKind::Fall => "fall",
                crate::hybrid::TerminationKind::Rest => "rest",
                crate::hybrid::TerminationKind::Escape => "escape",
            },
            Outcome::NoEvent { .. } => "no-event",
            Outcome::Failed { .. } => "failed",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::TimeUp { t } => write!(f, "ran to t = {t} s"),
            Outcome::StepLimit { t } => write!(f, "step limit reached at t = {t} s"),
            Outcome::EventLimit { t } => write!(f, "event limit reached at t = {t} s"),
            Outcome::Zeno {
                t_last,
                t_accumulation,
                ..
            } => write!(
                f,
                "Zeno: events accumulate at t = {t_accumulation:.9} s (last simulated at {t_last:.9} s)"
            ),
            Outcome::Terminated { t, termination } => write!(f, "{termination} (t = {t} s)"),
            Outcome::NoEvent { t } => write!(f, "no event before t = {t} s"),
            Outcome::Failed { t, reason } => write!(f, "integration failed at t = {t} s: {reason}"),
        }
    }
}

/// A guard crossing, as observers see it.
#[derive(Debug, Clone, Copy)]
pub struct Event<'a> {
    /// Event time.
    pub t: f64,
    /// Mode before the jump.
    pub mode_before: Mode,
    /// Mode after the jump (`None` when the reset ended the run).
    pub mode_after: Option<Mode>,
    /// Index of the guard in `mode_before`.
    pub guard: usize,
    /// Name of the guard.
    pub guard_name: &'static str,
    /// State just before the jump.
    pub x_before: &'a [f64],
    /// State just after the jump (equal to `x_before` when the run ended).
    pub x_after: &'a [f64],
}

/// One accepted step (or the part of it up to an event), with its dense output.
pub struct StepView<'a> {
    t0: f64,
    t1: f64,
    h: f64,
    mode: Mode,
    stepper: &'a Stepper,
    ends_in_event: bool,
}

impl StepView<'_> {
    /// Start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// End of the step (the event time if an event cut it short).
    pub fn t1(&self) -> f64 {
        self.t1
    }
    /// Mode during the step.
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// Whether an event cut the step short at `t1` (the observer then also gets the
    /// event, with the state just before the jump).
    pub fn ends_in_event(&self) -> bool {
        self.ends_in_event
    }
    /// State at `t ∈ [t0, t1]` from the integrator's dense output.
    /// `out` must have the system's dimension (extra entries are left untouched).
    pub fn state_at(&self, t: f64, out: &mut [f64]) {
        let theta = if self.h > 0.0 {
            ((t - self.t0) / self.h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.stepper.dense(theta, out);
    }
}

/// Receives what a simulation does. All methods default to doing nothing, so an
/// observer implements only what it needs (sweeps keep nothing, traces keep rows).
pub trait Observer {
    /// An accepted step ended at `step.t1()` with state `x` (after an event cut it short,
    /// `x` is the state just before the jump).
    fn on_step(&mut self, _step: &StepView<'_>, _x: &[f64]) {}
    /// A guard fired.
    fn on_event(&mut self, _event: &Event<'_>) {}
    /// Whether [`Self::on_step`] reads states inside the step ([`StepView::state_at`]).
    /// The dense output of a step is built only when something interpolates it (a guard
    /// to sample or locate, or an observer that says yes here), which saves Dop853 its
    /// three extra stages per step; an observer that answers `false` must not call
    /// `state_at`. The default is `true`.
    fn uses_dense_output(&self) -> bool {
        true
    }
}

/// An observer that keeps nothing.
impl Observer for () {
    fn uses_dense_output(&self) -> bool {
        false
    }
}

/// What one call to [`Simulation::step`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum StepResult {
    /// An ordinary step ended at this time.
    Step(f64),
    /// A guard fired and the system jumped.
    Event {
        /// Event time.
        t: f64,
        /// Guard index (in the mode before the jump).
        guard: usize,
        /// Mode before the jump.
        mode_before: Mode,
    },
    /// The requested stop time was reached.
    Reached(f64),
    /// The run is over.
    Finished(Outcome),
}

/// A running simulation: the system, its state and the integrator.
#[derive(Debug, Clone)]
pub struct Simulation<S: HybridSystem> {
    system: S,
    options: SimOptions,
    t: f64,
    mode: Mode,
    x: Vec<f64>,
    u: Vec<f64>,
    f0: Vec<f64>,
    x1: Vec<f64>,
    f1: Vec<f64>,
    xe: Vec<f64>,
    xp: Vec<f64>,
    /// Dense-output states at the interior guard samples of the current step
    /// (`guard_samples` rows of the state's length), shared by all guards of the mode.
    sample_x: Vec<f64>,
    /// Bit `s - 1` set: row `s - 1` of `sample_x` holds the state at sample `s`.
    sample_filled: u64,
    /// `sample_theta[s - 1] = s / (samples + 1)`: where in the step sample `s` lies (the
    /// last entry, `samples + 1`, is the step's end, 1), for `samples = step_samples`.
    sample_theta: Vec<f64>,
    /// Interior guard samples of the step being located (at most `guard_samples`, see
    /// [`SimOptions::guard_spacing`]); `sample_theta` is laid out for this many.
    step_samples: usize,
    /// Per guard: its value at the end of the step just taken, when event location
    /// evaluated it there (NaN otherwise), so arming after the step need not evaluate it
    /// again.
    g_end: Vec<f64>,
    /// Per guard: its value at the current state (NaN when not known): set where a mode
    /// starts and carried over from `g_end` after a plain step, so the cheap pass of
    /// event location need not evaluate it again at the next step's start.
    g_start: Vec<f64>,
    /// The close-call factor of the step being located ([`Self::close_call_factor`]; NaN
    /// until a guard needs it).
    close_call: f64,
    /// Whether Dop853's guard samples read the cheap Hermite interpolant first (always,
    /// but in the unit test that compares the two passes).
    cheap_pass: bool,
    /// Size of the step just accepted (the one event location and the dense output
    /// describe).
    step_h: f64,
    /// Whether the stepper's dense output describes the step just accepted (it is built
    /// on first use, see [`Observer::uses_dense_output`]).
    dense_ready: bool,
    /// Per guard: 0 = disarmed (at zero or past its threshold), ±1 = armed with this
    /// safe side.
    armed: Vec<f64>,
    stepper: Stepper,
    h: f64,
    /// Per mode, the step size proposed after the first step of its last visit (0 before
    /// its first visit): a mode is entered with the step its entry needed last time,
    /// since modes move on their own time scales (the kneed walker's knee-free swing right
    /// after heel strike takes steps of half the knee-locked swing's before it).
    h_mode: Vec<f64>,
    /// The current mode's first step since it was entered is still to come.
    mode_entered: bool,
    steps: usize,
    events: usize,
    /// Times of the last few events, newest last (for Zeno detection).
    recent_events: Vec<f64>,
    short_intervals: usize,
    /// A guard that crossed at the same instant as a jump (or an edit): it fires before
    /// the next step.
    pending: Option<usize>,
    /// A guard that evaluated to NaN in the last step (the run fails, naming it).
    guard_nan: Option<usize>,
    rhs_evals: u64,
    finished: Option<Outcome>,
}

impl<S: HybridSystem> Simulation<S> {
    /// Start a simulation of `system` in `mode` at state `x0`, time 0, all inputs 0.
    pub fn new(system: S, mode: Mode, x0: &[f64], options: SimOptions) -> Result<Self, Error> {
        Self::new_at(system, 0.0, mode, x0, options)
    }

    /// Start at time `t0`.
    pub fn new_at(
        system: S,
        t0: f64,
        mode: Mode,
        x0: &[f64],
        options: SimOptions,
    ) -> Result<Self, Error> {
        options.validate()?;
        let n = system.dim();
        if x0.len() != n {
            return Err(Error::Dimension {
                field: "initial state".into(),
                expected: n,
                got: x0.len(),
            });
        }
        if mode >= system.mode_count() {
            return Err(Error::OutOfRange {
                field: "initial mode".into(),
                value: mode as f64,
                range: format!("[0, {}]", system.mode_count().saturating_sub(1)),
            });
        }
        for (i, v) in x0.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NotFinite {
                    field: format!("initial.{}", system.state_name(i)),
                });
            }
        }
        if !t0.is_finite() {
            return Err(Error::NotFinite { field: "t0".into() });
        }
        let max_guards = (0..system.mode_count())
            .map(|m| system.guards(m).len())
            .max()
            .unwrap_or(0);
        let stepper = Stepper::new(&options.integrator, n);
        let mode_count = system.mode_count();
        let u = vec![0.0; system.input_dim()];
        let z = vec![0.0; n];
        let mut sim = Self {
            system,
            options,
            t: t0,
            mode,
            x: x0.to_vec(),
            u,
            f0: z.clone(),
            x1: z.clone(),
            f1: z.clone(),
            xe: z.clone(),
            sample_x: vec![0.0; n * options.guard_samples],
            sample_filled: 0,
            sample_theta: (1..=options.guard_samples + 1)
                .map(|s| s as f64 / (options.guard_samples + 1) as f64)
                .collect(),
            step_samples: options.guard_samples,
            g_end: vec![f64::NAN; max_guards],
            g_start: vec![f64::NAN; max_guards],
            close_call: CLOSE_CALL,
            cheap_pass: true,
            step_h: 0.0,
            dense_ready: false,
            xp: z,
            armed: vec![0.0; max_guards],
            stepper,
            h: 0.0,
            h_mode: vec![0.0; mode_count],
            mode_entered: true,
            steps: 0,
            events: 0,
            recent_events: Vec::with_capacity(6),
            short_intervals: 0,
            pending: None,
            guard_nan: None,
            rhs_evals: 0,
            finished: None,
        };
        sim.start_mode(None, false);
        Ok(sim)
    }

    /// The system being simulated.
    pub fn system(&self) -> &S {
        &self.system
    }
    /// The options of this run.
    pub fn options(&self) -> &SimOptions {
        &self.options
    }
    /// Current time.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// Current state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }
    /// Current input vector (constant between calls; zeros at start).
    pub fn input(&self) -> &[f64] {
        &self.u
    }
    /// Number of accepted steps so far.
    pub fn steps(&self) -> usize {
        self.steps
    }
    /// Number of events so far.
    pub fn events(&self) -> usize {
        self.events
    }
    /// Number of right-hand-side evaluations so far.
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals
    }
    /// Why the run ended, if it has.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.finished.as_ref()
    }

    /// Set the input vector (held constant until changed). Wrong length or non-finite
    /// values are an error naming the input.
    pub fn set_input(&mut self, u: &[f64]) -> Result<(), Error> {
        if u.len() != self.u.len() {
            return Err(Error::Dimension {
                field: "input".into(),
                expected: self.u.len(),
                got: u.len(),
            });
        }
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFinite {
                field: format!("input.{}", self.system.input_name(i)),
            });
        }
        self.u.copy_from_slice(u);
        // A guard the new input carries across (a paddle jumping past the ball) fires.
        self.start_mode(None, true);
        Ok(())
    }

    /// Replace the state (a push, a pull, a user edit) keeping time and mode. The run
    /// continues even if it had ended.
    pub fn set_state(&mut self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        if x.len() != self.x.len() {
            return Err(Error::Dimension {
                field: "state".into(),
                expected: self.x.len(),
                got: x.len(),
            });
        }
        if mode >= self.system.mode_count() {
            return Err(Error::OutOfRange {
                field: "mode".into(),
                value: mode as f64,
                range: format!("[0, {}]", self.system.mode_count().saturating_sub(1)),
            });
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFinite {
                field: format!("state.{}", self.system.state_name(i)),
            });
        }
        let same_mode = mode == self.mode;
        if !same_mode {
            // As when a jump enters the mode.
            self.mode_entered = true;
            if self.h_mode[mode] > 0.0 {
                self.h = self.h_mode[mode];
            }
        }
        self.x.copy_from_slice(x);
        self.mode = mode;
        self.finished = None;
        self.short_intervals = 0;
        self.recent_events.clear();
        self.start_mode(None, same_mode);
        Ok(())
    }

    /// Re-evaluate the derivative and the guards at the current state (after a jump or
    /// an edit). `fired` is the guard whose reset put the state here; `same_mode` says
    /// the guard indices still mean the same guards as before, so a guard that was armed
    /// and is now at or past zero (it crossed at the same instant) becomes pending.
    fn start_mode(&mut self, fired: Option<usize>, same_mode: bool) {
        let sys = &self.system;
        sys.flow(self.mode, self.t, &self.x, &self.u, &mut self.f0);
        self.rhs_evals += 1;
        let guards = sys.guards(self.mode);
        // Time step of the central difference that gives the guards' rate of change:
        // small against the motion, independent of the clock's magnitude.
        let eps = 1e-7;
        let zero_tol = self.options.zero_tol;
        self.pending = None;
        for (j, spec) in guards.iter().enumerate() {
            let was = if same_mode { self.armed[j] } else { 0.0 };
            let g = sys.guard(self.mode, j, self.t, &self.x, &self.u);
            self.g_start[j] = g;
            let want = |v: f64| match spec.direction {
                Direction::Falling => 1.0,
                Direction::Rising => -1.0,
                Direction::Either => v.signum(),
            };
            let rate = |xe: &mut [f64], xp: &mut [f64]| {
                for i in 0..xe.len() {
                    xe[i] = self.x[i] + eps * self.f0[i];
                    xp[i] = self.x[i] - eps * self.f0[i];
                }
                (sys.guard(self.mode, j, self.t + eps, xe, &self.u)
                    - sys.guard(self.mode, j, self.t - eps, xp, &self.u))
                    / (2.0 * eps)
            };
            if was != 0.0 && fired != Some(j) && was * g <= zero_tol {
                // Armed before and now at or past zero without having fired: it crossed
                // together with the jump (two feet, two balls) or by an edit.
                if was * g < -zero_tol || was * rate(&mut self.xe, &mut self.xp) <= 0.0 {
                    if self.pending.is_none() {
                        self.pending = Some(j);
                    }
                    self.armed[j] = was;
                    continue;
                }
            }
            self.armed[j] = if g.abs() <= zero_tol {
                // At zero (just put there by a reset): armed only if the flow carries it
                // to the safe side, judged by dg/dt along the flow (a central difference,
                // so a tiny excursion such as the last bounces of a ball is not missed,
                // and a guard moving to its firing side does not fire at once).
                let r = rate(&mut self.xe, &mut self.xp);
                let side = want(r);
                if side * r > 0.0 { side } else { 0.0 }
            } else if want(g) * g > 0.0 {
                want(g)
            } else {
                // Already past its threshold: cannot fire until seen on the safe side.
                0.0
            };
        }
    }

    fn finish(&mut self, outcome: Outcome) -> StepResult {
        self.finished = Some(outcome.clone());
        StepResult::Finished(outcome)
    }

    /// Take one accepted step, stopping exactly at `t_stop` if it is reached, and at the
    /// first event inside the step.
    pub fn step<O: Observer + ?Sized>(&mut self, t_stop: f64, obs: &mut O) -> StepResult {
        if let Some(o) = &self.finished {
            return StepResult::Finished(o.clone());
        }
        if let Some(j) = self.pending.take() {
            self.xe.copy_from_slice(&self.x);
            return self.jump(self.t, j, obs);
        }
        let span = t_stop - self.t;
        if span <= 4.0 * f64::EPSILON * self.t.abs().max(1.0) {
            return StepResult::Reached(self.t);
        }
        if self.steps >= self.options.max_steps {
            return self.finish(Outcome::StepLimit { t: self.t });
        }
        let (rtol, atol, h_max, fixed) = match self.options.integrator {
            Method::Rk4 { dt } => (0.0, 0.0, dt, Some(dt)),
            Method::Dopri5 { rtol, atol, h_max }
            | Method::Dop853 { rtol, atol, h_max }
            | Method::Vern7 { rtol, atol, h_max } => (rtol, atol, h_max, None),
        };
        let mode = self.mode;
        let order = self.options.integrator.order();
        // The flow's parameter products, once for all of this step's stages.
        let kc = self.system.flow_constants(mode);
        if self.h <= 0.0 {
            self.h = match fixed {
                Some(dt) => dt,
                None => {
                    let (sys, u) = (&self.system, &self.u);
                    let mut evals = 0u64;
                    let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
                        evals += 1;
                        sys.flow_prepared(mode, &kc, t, x, u, dx)
                    };
                    let h = initial_step(
                        &mut f,
                        self.t,
                        &self.x,
                        &self.f0,
                        order,
                        rtol,
                        atol,
                        h_max,
                        &mut self.xe,
                        &mut self.f1,
                    );
                    self.rhs_evals += evals;
                    h
                }
            };
        }
        let h_min = 16.0 * f64::EPSILON * self.t.abs().max(1.0);
        let mut h_try = self.h.min(h_max);
        let mut clipped = false;
        if h_try >= span {
            h_try = span;
            clipped = true;
        }
        // Attempt steps until one is accepted.
        let mut err;
        let mut rejected = false;
        loop {
            let (sys, u) = (&self.system, &self.u);
            let mut evals = 0u64;
            let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
                evals += 1;
                sys.flow_prepared(mode, &kc, t, x, u, dx)
            };
            err = self.stepper.attempt(
                &mut f,
                self.t,
                &self.x,
                &self.f0,
                h_try,
                &mut self.x1,
                &mut self.f1,
                rtol,
                atol,
            );
            self.rhs_evals += evals;
            if fixed.is_some() || (err <= 1.0 && err.is_finite()) {
                break;
            }
            let fac = if err.is_finite() {
                (0.9 * err.powf(-self.stepper.controller_exponent())).clamp(0.2, 1.0)
            } else {
                0.2
            };
            h_try *= fac;
            clipped = false;
            rejected = true;
            if h_try < h_min {
                return self.finish(Outcome::Failed {
                    t: self.t,
                    reason: "step size underflow".into(),
                });
            }
        }
        if self.x1.iter().any(|v| !v.is_finite()) {
            return self.finish(Outcome::Failed {
                t: self.t,
                reason: "the state became non-finite".into(),
            });
        }
        self.steps += 1;
        self.step_h = h_try;
        self.dense_ready = false;
        // Next step size proposal (a clipped final step keeps the previous proposal).
        if fixed.is_none() && !clipped {
            // No growth right after a rejection (Hairer's rule against reject cycles).
            let fac_max = if rejected { 1.0 } else { 10.0 };
            let fac = (0.9 * err.max(1e-10).powf(-self.stepper.controller_exponent()))
                .clamp(0.2, fac_max);
            self.h = (h_try * fac).min(h_max);
        } else if fixed.is_none() && clipped {
            self.h = self.h.max(h_try);
        }
        // A step clipped to `t_stop` proposes nothing: the first unclipped one does.
        if self.mode_entered && !clipped {
            self.mode_entered = false;
            self.h_mode[mode] = self.h;
        }

        let event = self.locate_event(h_try);
        if let Some(j) = self.guard_nan.take() {
            let name = self.system.guards(mode)[j].name;
            return self.finish(Outcome::Failed {
                t: self.t,
                reason: format!("guard '{name}' evaluated to NaN").into(),
            });
        }
        match event {
            Some((theta, j)) => self.apply_event(theta, j, h_try, obs),
            None => {
                let t1 = if clipped { t_stop } else { self.t + h_try };
                if obs.uses_dense_output() {
                    self.ensure_dense();
                }
                {
                    let view = StepView {
                        t0: self.t,
                        t1,
                        h: h_try,
                        mode,
                        stepper: &self.stepper,
                        ends_in_event: false,
                    };
                    obs.on_step(&view, &self.x1);
                }
                // Guard values event location took at the step's end hold at `t1` only
                // when `t1` is that end to the bit (a clipped step may round differently).
                let ends_agree = t1 == self.t + h_try;
                self.t = t1;
                std::mem::swap(&mut self.x, &mut self.x1);
                std::mem::swap(&mut self.f0, &mut self.f1);
                // A disarmed guard arms once it is seen strictly on its safe side.
                let zero_tol = self.options.zero_tol;
                for (j, spec) in self.system.guards(mode).iter().enumerate() {
                    self.g_start[j] = if ends_agree { self.g_end[j] } else { f64::NAN };
                    if self.armed[j] != 0.0 {
                        continue;
                    }
                    let g = if !self.g_start[j].is_nan() {
                        self.g_start[j]
                    } else {
                        self.system.guard(mode, j, self.t, &self.x, &self.u)
                    };
                    let want = match spec.direction {
                        Direction::Falling => 1.0,
                        Direction::Rising => -1.0,
                        Direction::Either => g.signum(),
                    };
                    if g.abs() > zero_tol && want * g > 0.0 {
                        self.armed[j] = want;
                    }
                }
                if let Some(term) = self.system.check(mode, self.t, &self.x, &self.u) {
                    return self.finish(Outcome::Terminated {
                        t: self.t,
                        termination: term,
                    });
                }
                if clipped {
                    StepResult::Reached(self.t)
                } else {
                    StepResult::Step(self.t)
                }
            }
        }
    }

    /// Build the dense output of the step just accepted if it is not built yet (Dop853
    /// evaluates its three extra stages here).
    fn ensure_dense(&mut self) {
        if self.dense_ready {
            return;
        }
        let (sys, u, mode) = (&self.system, &self.u, self.mode);
        let kc = sys.flow_constants(mode);
        let mut evals = 0u64;
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            evals += 1;
            sys.flow_prepared(mode, &kc, t, x, u, dx)
        };
        self.stepper.build_dense(
            &mut f,
            self.t,
            &self.x,
            &self.f0,
            self.step_h,
            &self.x1,
            &self.f1,
        );
        self.rhs_evals += evals;
        self.dense_ready = true;
    }

    /// Guard value at `theta` of the current step, from the dense output.
    #[inline]
    fn guard_at(&mut self, j: usize, theta: f64, h: f64) -> f64 {
        if theta >= 1.0 {
            return self
                .system
                .guard(self.mode, j, self.t + h, &self.x1, &self.u);
        }
        self.ensure_dense();
        self.stepper.dense(theta, &mut self.xe);
        self.system
            .guard(self.mode, j, self.t + theta * h, &self.xe, &self.u)
    }

    /// Guard value at sample `s` (of `samples + 1`, the last being the step's end) of the
    /// current step: the dense output at an interior sample is evaluated once per step and
    /// shared by the mode's guards.
    /// With `cheap`, interior samples read the cubic Hermite interpolant of the step's
    /// ends instead (see [`Stepper::samples_from_ends`]).
    #[inline(always)]
    fn guard_at_sample(&mut self, j: usize, s: usize, samples: usize, h: f64, cheap: bool) -> f64 {
        let theta = self.sample_theta[s - 1];
        if s > samples {
            let g = self.guard_at(j, theta, h);
            self.g_end[j] = g;
            return g;
        }
        if !cheap {
            self.ensure_dense();
        }
        let n = self.x.len();
        let row = &mut self.sample_x[(s - 1) * n..s * n];
        if self.sample_filled & (1 << (s - 1)) == 0 {
            if cheap {
                crate::integrate::hermite(theta, h, &self.x, &self.f0, &self.x1, &self.f1, row);
            } else {
                self.stepper.dense(theta, row);
            }
            self.sample_filled |= 1 << (s - 1);
        }
        self.system
            .guard(self.mode, j, self.t + theta * h, row, &self.u)
    }

    /// Find the earliest guard crossing in the step just attempted: `(theta, guard)`.
    fn locate_event(&mut self, h: f64) -> Option<(f64, usize)> {
        let n_guards = self.system.guards(self.mode).len();
        if n_guards == 0 {
            return None;
        }
        self.sample_filled = 0;
        self.set_step_samples(h);
        if self.step_samples > 0
            && self.cheap_pass
            && self.stepper.samples_from_ends()
            && !self.dense_ready
        {
            self.close_call = f64::NAN; // computed when a guard first needs it
            // Sample the free interpolant first; only a step where it brackets a
            // crossing pays for the method's dense output, sampled again from scratch.
            let found = self.scan_guards(h, true, false).is_some();
            // A NaN on the Hermite interpolant is not the method's: the dense pass decides.
            let nan = self.guard_nan.take().is_some();
            if !found && !nan {
                return None;
            }
            self.sample_filled = 0;
        }
        self.scan_guards(h, false, true)
    }

    /// Lay out the guard samples of a step of length `h` (see
    /// [`SimOptions::guard_spacing`]): `⌊h / spacing⌋` interior samples, at most
    /// `guard_samples`. Truncation rather than `⌈h / spacing⌉ - 1` costs at most one
    /// sample more and no rounding call.
    fn set_step_samples(&mut self, h: f64) {
        let most = self.options.guard_samples;
        let spacing = self.options.guard_spacing;
        let m = if spacing > 0.0 {
            // `as` saturates: a NaN or huge ratio gives 0 or usize::MAX, both clamped.
            ((h.abs() / spacing) as usize).min(most)
        } else {
            most
        };
        if m != self.step_samples {
            self.step_samples = m;
            let per = (m + 1) as f64;
            for (s, theta) in self.sample_theta.iter_mut().take(m + 1).enumerate() {
                *theta = (s + 1) as f64 / per;
            }
        }
    }

    /// [`Self::close_call_factor`] of the step being located, computed once.
    fn step_close_call(&mut self) -> f64 {
        if self.close_call.is_nan() {
            self.close_call = self.close_call_factor();
        }
        self.close_call
    }

    /// The close-call factor of the step just accepted (see [`CLOSE_CALL`]): `ρ²` between
    /// 1/16 and 1, with `ρ = ‖f(t + h) - f(t)‖ / max(‖f(t)‖, ‖f(t + h)‖)` in the error
    /// norm's weights. `ρ` measures `h/T` from the step's ends (`2 sin(h/2T)` on a
    /// rotation of period `2πT`), so up to `h ≈ T` the factor stays some 48 times above
    /// the interpolants' estimated difference, `(h/T)² / 48` of the guard's variation;
    /// beyond, at 1, the margin shrinks as `48 / (h/T)²` (about 4 at the unit spring's
    /// 3.4 s steps at rtol 1e-2). Below `ρ = 1/4` the floor 1/16 holds. A heuristic, not a
    /// bound: the unit test `the_cheap_pass_finds_what_the_dense_output_finds` measures
    /// it.
    fn close_call_factor(&self) -> f64 {
        let (rtol, atol) = match self.options.integrator {
            Method::Dopri5 { rtol, atol, .. }
            | Method::Dop853 { rtol, atol, .. }
            | Method::Vern7 { rtol, atol, .. } => (rtol, atol),
            Method::Rk4 { .. } => return 1.0,
        };
        let n = self.x.len();
        let (x0, x1, f0, f1) = (&self.x[..n], &self.x1[..n], &self.f0[..n], &self.f1[..n]);
        let (mut d, mut a, mut b) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let w = 1.0 / crate::integrate::error_scale(x0[i], x1[i], rtol, atol);
            let (p, q) = (f0[i] * w, f1[i] * w);
            d += (q - p) * (q - p);
            a += p * p;
            b += q * q;
        }
        let rho2 = d / a.max(b).max(f64::MIN_POSITIVE);
        // NaN (a non-finite derivative) takes the most conservative factor, 1.
        if rho2.is_nan() {
            1.0
        } else {
            rho2.clamp(CLOSE_CALL, 1.0)
        }
    }

    /// Sample every guard of the mode over the current step (`cheap`: interior samples
    /// from the ends' Hermite interpolant) and, with `refine`, locate the earliest
    /// crossing; without, return the first bracket's end as soon as one is found.
    ///
    /// The cheap pass is conservative: the Hermite interpolant is off the method's own
    /// by `O(h⁴)` inside the step, so a guard that grazes zero could be on its safe side
    /// at an interior sample of one and past zero on the other. It therefore also
    /// reports a guard that comes closer to zero at an interior sample than the step's
    /// close-call factor (at least [`CLOSE_CALL`], see [`Self::close_call_factor`]) times
    /// its variation over the step's start, samples and end
    /// (`min |g_interior| <= factor · (max g - min g) + zero_tol`), and the dense pass then
    /// samples that step again. The step's ends are the same points on both
    /// interpolants, so a guard at zero there (one just reset, or about to fire in the
    /// next step) is not by itself a close call.
    // Inlined into its two call sites, so `cheap` and `refine` are constants there.
    #[inline(always)]
    fn scan_guards(&mut self, h: f64, cheap: bool, refine: bool) -> Option<(f64, usize)> {
        let mode = self.mode;
        let n_guards = self.system.guards(mode).len();
        let samples = self.step_samples;
        let zero_tol = self.options.zero_tol;
        let dtheta = 1.0 / (samples + 1) as f64;
        let mut best: Option<(f64, usize)> = None;
        for j in 0..n_guards {
            self.g_end[j] = f64::NAN;
            let direction = self.system.guards(mode)[j].direction;
            let mut side = self.armed[j];
            // (theta, side · g) of the last point seen on the safe side; the start of an
            // armed guard's step is safe by definition and its value is not known here.
            let mut safe: Option<(f64, Option<f64>)> =
                if side != 0.0 { Some((0.0, None)) } else { None };
            let mut bracket: Option<(f64, Option<f64>, f64, f64)> = None;
            // The cheap pass's closeness test: least |g| and the range of g seen.
            let (mut near, mut lo, mut hi) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY);
            if cheap {
                let g0 = match self.g_start[j] {
                    g if !g.is_nan() => g,
                    _ => self.system.guard(mode, j, self.t, &self.x, &self.u),
                };
                (lo, hi) = (g0, g0);
            }
            for s in 1..=samples + 1 {
                let theta = self.sample_theta[s - 1];
                if best.is_some_and(|(b, _)| theta > b + dtheta) {
                    break; // cannot beat the earliest event found so far
                }
                let g = self.guard_at_sample(j, s, samples, h, cheap);
                if g.is_nan() {
                    self.guard_nan = Some(j);
                    return None;
                }
                if cheap {
                    (lo, hi) = (lo.min(g), hi.max(g));
                    if s <= samples {
                        near = near.min(g.abs());
                    }
                }
                if side == 0.0 {
                    if g.abs() > zero_tol {
                        let want = match direction {
                            Direction::Falling => 1.0,
                            Direction::Rising => -1.0,
                            Direction::Either => g.signum(),
                        };
                        if want * g > 0.0 {
                            side = want;
                            safe = Some((theta, Some(want * g)));
                            continue;
                        }
                    }
                    continue;
                }
                if side * g <= 0.0 {
                    let (a, fa) = safe.unwrap_or((0.0, None));
                    bracket = Some((a, fa, theta, side * g));
                    break;
                }
                safe = Some((theta, Some(side * g)));
            }
            // The factor is at most 1: most guards are decided without computing it.
            if cheap
                && near <= (hi - lo) + zero_tol
                && near <= self.step_close_call() * (hi - lo) + zero_tol
            {
                return Some((1.0, j)); // too close a call for the cheap interpolant
            }
            if let Some((a, fa, b, fb)) = bracket {
                if !refine {
                    return Some((b, j));
                }
                let root = self.refine(j, side, (a, fa), (b, fb), h);
                if best.is_none_or(|(bt, _)| root < bt) {
                    best = Some((root, j));
                }
            }
        }
        best
    }

    /// Illinois regula falsi on `side · g(θ)` in `[a, b]` where it is `> 0` at `a` and
    /// `<= 0` at `b`; returns a `θ` at or just past the crossing. The values at the ends
    /// come from the sampling that found the bracket (`fa` is evaluated here when the
    /// bracket starts at the step's start, where sampling did not look).
    fn refine(
        &mut self,
        j: usize,
        side: f64,
        (mut a, fa): (f64, Option<f64>),
        (mut b, mut fb): (f64, f64),
        h: f64,
    ) -> f64 {
        let tol_t = self
            .options
            .event_tol
            .max(4.0 * f64::EPSILON * self.t.abs().max(1.0));
        let tol = tol_t / h;
        let mut fa = match fa {
            Some(v) => v,
            None => side * self.guard_at(j, a, h),
        };
        if fa <= 0.0 {
            // The safe point was the start where the guard was exactly zero.
            fa = f64::MIN_POSITIVE;
        }
        let mut last_side = 0i8;
        for _ in 0..200 {
            if b - a <= tol {
                break;
            }
            let mut c = b - fb * (b - a) / (fb - fa);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            // Keep the root bracket shrinking even when regula falsi stalls.
            let w = b - a;
            if c - a < 1e-3 * w {
                c = a + 1e-3 * w;
            } else if b - c < 1e-3 * w {
                c = b - 1e-3 * w;
            }
            let fc = side * self.guard_at(j, c, h);
            if fc == 0.0 {
                b = c;
                break;
            }
            if fc <= 0.0 {
                b = c;
                fb = fc;
                if last_side == -1 {
                    fa *= 0.5;
                }
                last_side = -1;
            } else {
                a = c;
                fa = fc;
                if last_side == 1 {
                    fb *= 0.5;
                }
                last_side = 1;
            }
        }
        b
    }

    fn apply_event<O: Observer + ?Sized>(
        &mut self,
        theta: f64,
        j: usize,
        h: f64,
        obs: &mut O,
    ) -> StepResult {
        let mode = self.mode;
        let te = self.t + theta * h;
        if theta < 1.0 || obs.uses_dense_output() {
            self.ensure_dense();
        }
        if theta >= 1.0 {
            self.xe.copy_from_slice(&self.x1);
        } else {
            self.stepper.dense(theta, &mut self.xe);
        }
        {
            let view = StepView {
                t0: self.t,
                t1: te,
                h,
                mode,
                stepper: &self.stepper,
                ends_in_event: true,
            };
            obs.on_step(&view, &self.xe);
        }
        self.jump(te, j, obs)
    }

    /// Apply the reset of guard `j` at time `te` to the pre-jump state in `self.xe`.
    fn jump<O: Observer + ?Sized>(&mut self, te: f64, j: usize, obs: &mut O) -> StepResult {
        let mode = self.mode;
        let jump = self
            .system
            .reset(mode, j, te, &self.xe, &self.u, &mut self.xp);
        let guard_name = self.system.guards(mode)[j].name;
        self.t = te;
        self.events += 1;
        match jump {
            Jump::Terminal(termination) => {
                obs.on_event(&Event {
                    t: te,
                    mode_before: mode,
                    mode_after: None,
                    guard: j,
                    guard_name,
                    x_before: &self.xe,
                    x_after: &self.xe,
                });
                std::mem::swap(&mut self.x, &mut self.xe);
                self.finish(Outcome::Terminated { t: te, termination })
            }
            Jump::To(next) => {
                if next >= self.system.mode_count() || self.xp.iter().any(|v| !v.is_finite()) {
                    std::mem::swap(&mut self.x, &mut self.xe);
                    return self.finish(Outcome::Failed {
                        t: te,
                        reason: format!(
                            "reset of guard '{guard_name}' gave an invalid mode or a non-finite state"
                        )
                        .into(),
                    });
                }
                obs.on_event(&Event {
                    t: te,
                    mode_before: mode,
                    mode_after: Some(next),
                    guard: j,
                    guard_name,
                    x_before: &self.xe,
                    x_after: &self.xp,
                });
                if next != mode {
                    self.mode_entered = true;
                    if self.h_mode[next] > 0.0 {
                        self.h = self.h_mode[next];
                    }
                }
                self.mode = next;
                std::mem::swap(&mut self.x, &mut self.xp);
                self.start_mode(Some(j), next == mode);
                if let Some(o) = self.zeno_check(te) {
                    return self.finish(o);
                }
                if let Some(term) = self.system.check(self.mode, self.t, &self.x, &self.u) {
                    return self.finish(Outcome::Terminated {
                        t: te,
                        termination: term,
                    });
                }
                if self.events >= self.options.max_events {
                    return self.finish(Outcome::EventLimit { t: te });
                }
                StepResult::Event {
                    t: te,
                    guard: j,
                    mode_before: mode,
                }
            }
        }
    }

    /// Zeno detection after an event at `te`: `zeno_count` consecutive intervals that are
    /// shorter than `zeno_interval` and shrinking (each below the interval two events
    /// back, so alternating guards count and simultaneous or evenly spaced events do
    /// not). The accumulation time extrapolates the geometric decay of pairs of
    /// intervals, `t∞ = t_k + P_k r / (1 - r)` with `P_k = Δ_k + Δ_{k-1}` and
    /// `r = P_k / P_{k-2}`, which is exact for one guard or two alternating ones.
    fn zeno_check(&mut self, te: f64) -> Option<Outcome> {
        if self.recent_events.len() == 5 {
            self.recent_events.remove(0);
        }
        self.recent_events.push(te);
        let t = &self.recent_events;
        let n = t.len();
        if n < 4 {
            return None;
        }
        let d = |k: usize| t[n - 1 - k] - t[n - 2 - k]; // d(0) = newest interval
        let dk = d(0);
        if dk <= 0.0 {
            return None; // simultaneous events neither count nor reset
        }
        // Shrinking: below the interval two events back (which also covers two guards
        // alternating); equal spacing (to rounding) is not a pile-up.
        if dk < self.options.zeno_interval && dk < (1.0 - 1e-6) * d(2) {
            self.short_intervals += 1;
        } else {
            self.short_intervals = 0;
        }
        if self.short_intervals < self.options.zeno_count {
            return None;
        }
        let t_acc = if n == 5 {
            let (pk, prev) = (d(0) + d(1), d(2) + d(3));
            let r = pk / prev;
            if r > 0.0 && r < 1.0 {
                te + pk * r / (1.0 - r)
            } else {
                te
            }
        } else {
            let r = dk / d(1);
            if r > 0.0 && r < 1.0 {
                te + dk * r / (1.0 - r)
            } else {
                te
            }
        };
        Some(Outcome::Zeno {
            t_last: te,
            t_accumulation: t_acc,
            mode: self.mode,
        })
    }

    /// Integrate until `t_target`. Returns `None` if the run is still going at
    /// `t_target`, or the outcome if it ended before.
    pub fn run_until<O: Observer + ?Sized>(
        &mut self,
        t_target: f64,
        obs: &mut O,
    ) -> Option<Outcome> {
        loop {
            match self.step(t_target, obs) {
                StepResult::Reached(_) => return None,
                StepResult::Finished(o) => return Some(o),
                StepResult::Step(_) | StepResult::Event { .. } => {}
            }
        }
    }

    /// Run to `t_max` (or until the run ends by itself) and return why it ended.
    pub fn run<O: Observer + ?Sized>(&mut self, obs: &mut O) -> Outcome {
        let t_max = self.options.t_max;
        match self.run_until(t_max, obs) {
            Some(o) => o,
            None => self.finish_time_up(),
        }
    }

    fn finish_time_up(&mut self) -> Outcome {
        let o = Outcome::TimeUp { t: self.t };
        self.finished = Some(o.clone());
        o
    }

    /// Run until an event for which `accept(mode_before, guard)` is true, or until
    /// `t_limit`. Returns the event time; the simulation then holds the post-jump state.
    /// Ends with [`Outcome::NoEvent`] when `t_limit` passes first.
    pub fn run_to_event<O: Observer + ?Sized>(
        &mut self,
        t_limit: f64,
        obs: &mut O,
        mut accept: impl FnMut(Mode, usize) -> bool,
    ) -> Result<f64, Outcome> {
        loop {
            match self.step(t_limit, obs) {
                StepResult::Event {
                    t,
                    guard,
                    mode_before,
                } => {
                    if accept(mode_before, guard) {
                        return Ok(t);
                    }
                }
                StepResult::Reached(t) => return Err(Outcome::NoEvent { t }),
                StepResult::Finished(o) => return Err(o),
                StepResult::Step(_) => {}
            }
        }
    }
}

/// A function giving the energy of a state, for [`Trace::write_csv`].
pub type EnergyFn<'a> = &'a dyn Fn(Mode, &[f64]) -> Option<f64>;

/// What a trace row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RowKind {
    /// The initial state.
    Start,
    /// An ordinary sample (step end or uniform sample).
    Sample,
    /// The state just before a jump through the named guard.
    BeforeJump(&'static str),
    /// The state just after a jump through the named guard.
    AfterJump(&'static str),
}

/// One recorded state.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Time.
    pub t: f64,
    /// Mode.
    pub mode: Mode,
    /// State.
    pub x: Vec<f64>,
    /// What the row is.
    pub kind: RowKind,
}

/// An event as a trace keeps it.
#[derive(Debug, Clone, PartialEq)]
pub struct EventRecord {
    /// Event time.
    pub t: f64,
    /// Mode before.
    pub mode_before: Mode,
    /// Mode after (None when the reset ended the run).
    pub mode_after: Option<Mode>,
    /// Guard index in `mode_before`.
    pub guard: usize,
    /// Guard name.
    pub guard_name: &'static str,
    /// State just before.
    pub x_before: Vec<f64>,
    /// State just after.
    pub x_after: Vec<f64>,
}

/// A recorded trajectory: rows (with the state before and after every jump) and events.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// State component names (column names after `t` and `mode`).
    pub state_names: Vec<String>,
    /// Mode names, by index.
    pub mode_names: Vec<String>,
    /// Recorded rows.
    pub rows: Vec<Row>,
    /// Recorded events.
    pub events: Vec<EventRecord>,
    sample_dt: Option<f64>,
    t_start: f64,
    next_k: u64,
}

impl Trace {
    /// A trace that records the end of every accepted step (and every jump).
    pub fn every_step<S: HybridSystem>(sim: &Simulation<S>) -> Self {
        Self::build(sim, None)
    }

    /// A trace that records uniform samples every `dt` seconds from the dense output
    /// (and every jump). `dt` must be positive.
    pub fn sampled<S: HybridSystem>(sim: &Simulation<S>, dt: f64) -> Self {
        Self::build(sim, Some(dt.max(1e-9)))
    }

    /// A trace that records only jumps (and the start).
    pub fn events_only<S: HybridSystem>(sim: &Simulation<S>) -> Self {
        Self::build(sim, Some(f64::INFINITY))
    }

    fn build<S: HybridSystem>(sim: &Simulation<S>, sample_dt: Option<f64>) -> Self {
        let sys = sim.system();
        Self {
            state_names: (0..sys.dim())
                .map(|i| sys.state_name(i).into_owned())
                .collect(),
            mode_names: (0..sys.mode_count())
                .map(|m| sys.mode_name(m).into_owned())
                .collect(),
            rows: vec![Row {
                t: sim.time(),
                mode: sim.mode(),
                x: sim.state().to_vec(),
                kind: RowKind::Start,
            }],
            events: Vec::new(),
            sample_dt,
            t_start: sim.time(),
            next_k: 1,
        }
    }

    /// Record the simulation's current state as the last row, unless the trace already
    /// ends there (call it when a run ends so sampled traces keep the final state).
    pub fn close<S: HybridSystem>(&mut self, sim: &Simulation<S>) {
        let last = self.rows.last();
        if last.is_none_or(|r| r.t < sim.time() || r.x.as_slice() != sim.state()) {
            self.rows.push(Row {
                t: sim.time(),
                mode: sim.mode(),
                x: sim.state().to_vec(),
                kind: RowKind::Sample,
            });
        }
    }

    /// Index of a state column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|n| n == name)
    }

    /// Times of all rows.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        self.rows.iter().map(|r| r.t)
    }
}

impl Trace {
    /// CSV column names: `t`, `mode`, the state names, `energy` (if given), `event`.
    pub fn csv_header(&self, with_energy: bool) -> Vec<String> {
        let mut h = vec!["t".to_string(), "mode".to_string()];
        h.extend(self.state_names.iter().cloned());
        if with_energy {
            h.push("energy".into());
        }
        h.push("event".into());
        h
    }

    /// Write the trace as CSV: a header row, then one row per recorded state. The
    /// `event` column holds `guard-` on the row just before a jump and `guard+` just
    /// after, `start` on the first row, and is empty otherwise. `energy` (when given)
    /// fills the energy column. Numbers use Rust's shortest round-trip format, so the
    /// file reproduces the f64 values exactly.
    pub fn write_csv<W: std::io::Write>(
        &self,
        mut w: W,
        energy: Option<EnergyFn<'_>>,
    ) -> std::io::Result<()> {
        writeln!(w, "{}", self.csv_header(energy.is_some()).join(","))?;
        for row in &self.rows {
            let mode = self
                .mode_names
                .get(row.mode)
                .map(String::as_str)
                .unwrap_or("?");
            write!(w, "{:?},{}", row.t, mode)?;
            for v in &row.x {
                write!(w, ",{v:?}")?;
            }
            if let Some(f) = energy {
                match f(row.mode, &row.x) {
                    Some(e) => write!(w, ",{e:?}")?,
                    None => write!(w, ",")?,
                }
            }
            let ev = match row.kind {
                RowKind::Start => "start".to_string(),
                RowKind::Sample => String::new(),
                RowKind::BeforeJump(g) => format!("{g}-"),
                RowKind::AfterJump(g) => format!("{g}+"),
            };
            writeln!(w, ",{ev}")?;
        }
        Ok(())
    }
}

impl Observer for Trace {
    /// Only a uniformly sampled trace reads the dense output.
    fn uses_dense_output(&self) -> bool {
        self.sample_dt.is_some_and(f64::is_finite)
    }

    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        match self.sample_dt {
            // The event's BeforeJump row records this state.
            None if step.ends_in_event() => {}
            None => self.rows.push(Row {
                t: step.t1(),
                mode: step.mode(),
                x: x.to_vec(),
                kind: RowKind::Sample,
            }),
            Some(dt) if dt.is_finite() => {
                // Sample times t0 + k dt (no accumulated rounding).
                loop {
                    let ts = self.t_start + self.next_k as f64 * dt;
                    if ts > step.t1() {
                        break;
                    }
                    let mut xs = vec![0.0; x.len()];
                    step.state_at(ts, &mut xs);
                    self.rows.push(Row {
                        t: ts,
                        mode: step.mode(),
                        x: xs,
                        kind: RowKind::Sample,
                    });
                    self.next_k += 1;
                }
            }
            Some(_) => {}
        }
    }

    fn on_event(&mut self, e: &Event<'_>) {
        self.rows.push(Row {
            t: e.t,
            mode: e.mode_before,
            x: e.x_before.to_vec(),
            kind: RowKind::BeforeJump(e.guard_name),
        });
        if let Some(m) = e.mode_after {
            self.rows.push(Row {
                t: e.t,
                mode: m,
                x: e.x_after.to_vec(),
                kind: RowKind::AfterJump(e.guard_name),
            });
        }
        self.events.push(EventRecord {
            t: e.t,
            mode_before: e.mode_before,
            mode_after: e.mode_after,
            guard: e.guard,
            guard_name: e.guard_name,
            x_before: e.x_before.to_vec(),
            x_after: e.x_after.to_vec(),
        });
    }
}

/// Collects only the events (with their states) of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventLog {
    /// The events, in order.
    pub events: Vec<EventRecord>,
}

impl Observer for EventLog {
    fn uses_dense_output(&self) -> bool {
        false
    }

    fn on_event(&mut self, e: &Event<'_>) {
        self.events.push(EventRecord {
            t: e.t,
            mode_before: e.mode_before,
            mode_after: e.mode_after,
            guard: e.guard,
            guard_name: e.guard_name,
            x_before: e.x_before.to_vec(),
            x_after: e.x_after.to_vec(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hybrid::GuardSpec;
    use crate::models::{BouncingBall, MassSpring};

    /// A unit spring (`q = cos t` from `(1, 0)`) with a guard falling through `-depth`
    /// (grazing the troughs at `-1`) and one rising through 0.3 (as the integration
    /// tests' `SpringWithGuards`, here for the private `cheap_pass` switch).
    struct Grazing {
        depth: f64,
    }

    const GRAZING_GUARDS: [GuardSpec; 2] = [GuardSpec::falling("down"), GuardSpec::rising("up")];

    impl HybridSystem for Grazing {
        fn dim(&self) -> usize {
            2
        }
        fn state_name(&self, i: usize) -> Cow<'static, str> {
            ["q", "v"][i].into()
        }
        fn flow(&self, m: Mode, t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
            MassSpring { m: 1.0, k: 1.0 }.flow(m, t, x, &[0.0], dx)
        }
        fn guards(&self, _m: Mode) -> &[GuardSpec] {
            &GRAZING_GUARDS
        }
        fn guard(&self, _m: Mode, i: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
            if i == 0 {
                x[0] + self.depth
            } else {
                x[0] - 0.3
            }
        }
        // The trait's default reset: the state and the mode stay.
    }

    /// `guard_spacing` gives a step of length `h` `⌊h / spacing⌋` interior samples, at
    /// most `guard_samples`: samples (and the step's ends) at most `spacing` apart wherever
    /// `guard_samples` allows it, at most one sample more than that needs, evenly spaced,
    /// the last at the step's end; spacing 0 always takes `guard_samples`.
    #[test]
    fn guard_spacing_gives_each_step_the_samples_it_needs() {
        for (most, spacing) in [(2, 1.0 / 60.0), (8, 0.1), (64, 0.013), (3, 0.0), (0, 0.01)] {
            let opts = SimOptions {
                guard_samples: most,
                guard_spacing: spacing,
                ..SimOptions::default()
            };
            let mut sim = Simulation::new(Grazing { depth: 0.5 }, 0, &[1.0, 0.0], opts).unwrap();
            for h in [1e-4, 0.01, 1.0 / 60.0, 0.03, 0.05, 0.2, 3.0, 0.03, 1e-4] {
                sim.set_step_samples(h);
                let m = sim.step_samples;
                let case = format!("h {h}, spacing {spacing}, at most {most}: {m} samples");
                assert!(m <= most, "{case}");
                if spacing == 0.0 {
                    assert_eq!(m, most, "{case}");
                } else {
                    let gap = h / (m + 1) as f64;
                    assert!(m == most || gap <= spacing, "{case}: gap {gap}");
                    // Exactly the documented count: no more samples than the spacing needs
                    // (at most one beyond `⌈h / spacing⌉ - 1`).
                    assert_eq!(m, ((h / spacing) as usize).min(most), "{case}");
                }
                let theta = &sim.sample_theta[..=m];
                for (s, &th) in theta.iter().enumerate() {
                    assert_eq!(th, (s + 1) as f64 / (m + 1) as f64, "{case}");
                }
                assert_eq!(theta[m], 1.0, "{case}");
            }
        }
        // The kneed walker's Vern7 steps at rtol 1e-8 (about 0.03 s knee-free, 0.05 s
        // knee-locked) take one and two samples at the default spacing.
        let mut sim = Simulation::new(
            Grazing { depth: 0.5 },
            0,
            &[1.0, 0.0],
            SimOptions::default(),
        )
        .unwrap();
        sim.set_step_samples(0.03);
        assert_eq!(sim.step_samples, 1);
        sim.set_step_samples(0.05);
        assert_eq!(sim.step_samples, 2);
    }

    /// The spacing bounds in time how long a guard's excursion past zero can stay
    /// unseen: q = cos t spends 2 acos(0.999) = 0.089 s below -0.999 at each trough, and
    /// Dop853 at rtol 1e-5 takes steps of about a second. Two samples a step miss
    /// troughs, and so do up to 64 samples a step held 0.5 s apart; samples at most
    /// 0.04 s apart (up to 64 a step) find all 16 in 100 s, each near its time.
    #[test]
    fn guard_spacing_bounds_how_long_a_crossing_can_hide() {
        let method = Method::Dop853 {
            rtol: 1e-5,
            atol: 1e-5,
            h_max: 10.0,
        };
        let run = |guard_samples: usize, guard_spacing: f64| {
            let opts = SimOptions {
                guard_samples,
                guard_spacing,
                max_events: 1000,
                ..SimOptions::with_method(method)
            };
            let mut sim = Simulation::new(Grazing { depth: 0.999 }, 0, &[1.0, 0.0], opts).unwrap();
            let mut log = EventLog::default();
            assert!(sim.run_until(100.0, &mut log).is_none());
            let troughs: Vec<f64> = log
                .events
                .iter()
                .filter(|e| e.guard == 0)
                .map(|e| e.t)
                .collect();
            (troughs, sim.steps())
        };
        let (sparse, steps) = run(2, 0.0);
        assert!(
            steps < 200,
            "{steps} steps: not the long steps this test needs"
        );
        assert!(
            sparse.len() < 16,
            "two samples a step found {} troughs",
            sparse.len()
        );
        // The spacing, not the cap, decides: samples 0.5 s apart miss troughs too.
        let (coarse, _) = run(64, 0.5);
        assert!(
            coarse.len() < 16,
            "samples 0.5 s apart found {} troughs",
            coarse.len()
        );
        let (spaced, _) = run(64, 0.04);
        assert_eq!(spaced.len(), 16);
        let first = std::f64::consts::PI - 0.999f64.acos();
        for (k, t) in spaced.iter().enumerate() {
            let want = first + 2.0 * std::f64::consts::PI * k as f64;
            // A shallow crossing (q's slope there is 0.045) after up to 100 s of phase
            // drift at rtol 1e-5: 1e-3 in t and growing (as in tests/integrators.rs).
            assert!((t - want).abs() < 1e-2, "trough {k} at {t}, want {want}");
        }
    }

    /// Whatever the cheap Hermite pass (Dop853's and Vern7's) lets through unsampled, the
    /// dense output's
    /// own samples would not have found either: with and without the cheap pass, the
    /// same events at the same times (to the bit), from rtol 1e-9 to 1e-2 (steps of up to
    /// ~3.4 s on this spring, where the two interpolants differ most), for guards grazing
    /// their trough by 0.1% to 20% of its depth, with few and many samples. With a
    /// constant factor of 1/16 (no `close_call_factor`) 16 of these 144 runs lose
    /// events. The cheap runs must also be cheaper, so the pass is not simply off.
    #[test]
    fn the_cheap_pass_finds_what_the_dense_output_finds() {
        let mut saved = 0u64;
        let methods = [
            |rtol| Method::Dop853 {
                rtol,
                atol: rtol,
                h_max: 10.0,
            },
            |rtol| Method::Vern7 {
                rtol,
                atol: rtol,
                h_max: 10.0,
            },
        ];
        for method in methods
            .iter()
            .flat_map(|m| [1e-2, 1e-3, 1e-4, 1e-5, 1e-7, 1e-9].map(m))
        {
            for depth in [0.8, 0.9, 0.97, 0.99, 0.995, 0.999] {
                for samples in [1, 2, 3, 8] {
                    let opts = SimOptions {
                        guard_samples: samples,
                        t_max: 100.0,
                        max_events: 1000,
                        ..SimOptions::with_method(method)
                    };
                    let run = |cheap: bool| {
                        let mut sim = Simulation::new(Grazing { depth }, 0, &[1.0, 0.0], opts)
                            .expect("valid options");
                        sim.cheap_pass = cheap;
                        let mut log = EventLog::default();
                        assert!(sim.run_until(100.0, &mut log).is_none());
                        let events: Vec<(u64, usize)> = log
                            .events
                            .iter()
                            .map(|e| (e.t.to_bits(), e.guard))
                            .collect();
                        (events, sim.rhs_evals())
                    };
                    let ((cheap, n_cheap), (dense, n_dense)) = (run(true), run(false));
                    assert!(!dense.is_empty());
                    assert_eq!(cheap, dense, "{method}, depth {depth}, {samples} samples");
                    assert!(n_cheap <= n_dense);
                    saved += n_dense - n_cheap;
                }
            }
        }
        assert!(
            saved > 20_000,
            "the cheap pass saved only {saved} evaluations"
        );
    }

    /// The dense output is built only when something interpolates it; building it or not
    /// must not change a single bit of the trajectory, and a Dop853 step with nothing to
    /// interpolate saves exactly its three extra stages.
    #[test]
    fn lazy_dense_output_changes_cost_not_trajectory() {
        let spring = MassSpring { m: 1.0, k: 4.0 };
        let opts = SimOptions::with_method(Method::dop853(1e-10));
        let mut plain = Simulation::new(&spring, 0, &[1.0, 0.0], opts).unwrap();
        assert!(plain.run_until(3.0, &mut ()).is_none());
        let mut sampled = Simulation::new(&spring, 0, &[1.0, 0.0], opts).unwrap();
        let mut trace = Trace::sampled(&sampled, 0.01);
        assert!(sampled.run_until(3.0, &mut trace).is_none());
        assert_eq!(plain.steps(), sampled.steps());
        let bits = |s: &[f64]| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(plain.state()), bits(sampled.state()));
        assert_eq!(
            sampled.rhs_evals() - plain.rhs_evals(),
            3 * sampled.steps() as u64,
            "three dense-output stages per kept step, and only when sampled"
        );
        // The samples are the exact motion x = cos(2t) to the tolerance.
        for row in &trace.rows {
            assert!(
                (row.x[0] - (2.0 * row.t).cos()).abs() < 1e-8,
                "t = {}",
                row.t
            );
        }
    }

    /// With guards, events are located on the dense output whatever the observer: a
    /// ball dropped from 5 m bounces first at t = sqrt(2 h / g), with or without a
    /// sampled trace, to the same bit.
    #[test]
    fn events_do_not_depend_on_the_observer() {
        let ball = BouncingBall {
            g: 9.81,
            restitution: 0.8,
        };
        let opts = SimOptions::with_method(Method::dop853(1e-10));
        let first_bounce = |sampled: bool| {
            let mut sim = Simulation::new(&ball, 0, &[5.0, 0.0], opts).unwrap();
            let mut trace = Trace::sampled(&sim, 0.05);
            let t = if sampled {
                sim.run_to_event(10.0, &mut trace, |_, _| true)
            } else {
                sim.run_to_event(10.0, &mut (), |_, _| true)
            };
            (t.unwrap(), sim.state().to_vec())
        };
        let (t0, x0) = first_bounce(false);
        let (t1, x1) = first_bounce(true);
        assert!(
            (t0 - (2.0 * 5.0 / 9.81f64).sqrt()).abs() < 1e-12,
            "t = {t0}"
        );
        assert_eq!(t0.to_bits(), t1.to_bits());
        assert_eq!(x0, x1);
    }
}
