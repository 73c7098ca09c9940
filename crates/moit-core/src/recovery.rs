//! Recovery: the steps a basin cell takes to converge ([`converge_to`]) and how a walker
//! gets back to its cycle after a disturbance ([`gait_recovery`]).

use crate::analysis::{Convergence, Section};
use crate::cycle::{CycleSpec, MetricsOptions, approach};
use crate::hybrid::{HybridSystem, Mode};
use crate::measures::{PointMetrics, error_outcome};
use crate::models::Model;
use crate::sim::{SimOptions, Simulation};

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
