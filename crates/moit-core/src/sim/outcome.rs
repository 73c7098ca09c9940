//! Why a run ended ([`Outcome`]) and what one step did ([`StepResult`]).

use std::borrow::Cow;

use crate::hybrid::{Mode, Termination};

#[cfg(doc)]
use super::Simulation;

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
