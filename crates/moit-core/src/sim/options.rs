//! The settings of a run ([`SimOptions`]) and their validation.

use crate::Error;
use crate::integrate::Method;

#[cfg(doc)]
use super::{Outcome, Simulation};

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
