//! What observers of a run see: the [`Event`]s, the [`StepView`] of each accepted step with
//! its dense output, the [`Observer`] trait, and the [`EventLog`] observer.

use crate::hybrid::Mode;
use crate::integrate::Stepper;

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
    pub(super) t0: f64,
    pub(super) t1: f64,
    pub(super) h: f64,
    pub(super) mode: Mode,
    pub(super) stepper: &'a Stepper,
    pub(super) ends_in_event: bool,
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

impl EventRecord {
    /// The record of an event, its states copied.
    pub(super) fn of(e: &Event<'_>) -> Self {
        Self {
            t: e.t,
            mode_before: e.mode_before,
            mode_after: e.mode_after,
            guard: e.guard,
            guard_name: e.guard_name,
            x_before: e.x_before.to_vec(),
            x_after: e.x_after.to_vec(),
        }
    }
}

/// Collects only the events (with their states) of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventLog {
    /// The events, in order.
    pub events: Vec<EventRecord>,
}

impl EventLog {
    /// The states just after each event of the guard named `guard`, in order.
    pub fn after<'a>(&'a self, guard: &'a str) -> impl Iterator<Item = &'a [f64]> + 'a {
        self.events
            .iter()
            .filter(move |e| e.guard_name == guard)
            .map(|e| e.x_after.as_slice())
    }
}

impl Observer for EventLog {
    fn uses_dense_output(&self) -> bool {
        false
    }

    fn on_event(&mut self, e: &Event<'_>) {
        self.events.push(EventRecord::of(e));
    }
}
