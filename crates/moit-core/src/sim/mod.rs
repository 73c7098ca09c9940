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

mod arming;
mod events;
mod jump;
mod observer;
mod options;
mod outcome;
mod step;
mod trace;

#[cfg(test)]
mod tests;

pub use observer::{Event, EventLog, EventRecord, Observer, StepView};
pub use options::SimOptions;
pub use outcome::{Outcome, StepResult};
pub use trace::{EnergyFn, Row, RowKind, Trace};

use crate::Error;
use crate::hybrid::{HybridSystem, Mode};
use crate::integrate::Stepper;
use events::CLOSE_CALL;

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
        Self::check_start(&system, t0, mode, x0)?;
        let n = system.dim();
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

    /// Check the initial state's length and values, the mode and the start time; the error
    /// names what is wrong.
    fn check_start(system: &S, t0: f64, mode: Mode, x0: &[f64]) -> Result<(), Error> {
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
        Ok(())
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

    /// End the run with `outcome`.
    fn finish(&mut self, outcome: Outcome) -> StepResult {
        self.finished = Some(outcome.clone());
        StepResult::Finished(outcome)
    }
}
