//! The basin of fig. 6.46 (thesis 6.5.1) as a service: the factors on a cycle's stance
//! rate whose starts return to the cycle. The app's "Basin of the running gait" and the
//! 6.5.1 experiment both call it.

use crate::analysis::{Convergence, PoincareMap};
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::scenario::Scenario;

/// The basin of fig. 6.46: the range of factors `k` on the cycle's post-strike stance
/// velocity (`q1_dot` for the kneed walkers) whose starts converge back to the scenario's
/// cycle, from `n` factors in `[lo, hi]`: `(k_min, k_max, count)`, or `None` when the
/// scenario has no stable cycle (see [`stance_rate_basin`] for why). See
/// [`velocity_basin_of`].
pub fn velocity_basin(
    scenario: &Scenario,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, f64, usize)> {
    stance_rate_basin(scenario, lo, hi, n).ok().flatten()
}

/// [`velocity_basin`] with the reason when there is none: the scenario's model has no
/// cycle, no rate among the cycle's free coordinates, no cycle found from the scenario's
/// initial state, or an unstable one. `Ok(None)`: no start returns (`[lo, hi]` misses 1).
///
/// ```
/// use moit_core::experiments::stance_rate_basin;
/// use moit_core::scenario::Scenario;
/// let walker = Scenario::builtin("kneed-walker").unwrap();
/// let (k_min, k_max, count) = stance_rate_basin(&walker, 0.5, 1.5, 21).unwrap().unwrap();
/// assert!(k_min < 1.0 && 1.0 < k_max && count > 2);
/// let ball = Scenario::builtin("bouncing-ball").unwrap();
/// assert!(stance_rate_basin(&ball, 0.5, 1.5, 21).unwrap_err().contains("no limit cycle"));
/// ```
pub fn stance_rate_basin(
    scenario: &Scenario,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Option<(f64, f64, usize)>, String> {
    let model = scenario.build().map_err(|e| e.to_string())?;
    let spec = model
        .cycle_spec()
        .ok_or_else(|| crate::metrics::no_cycle(scenario.model).to_string())?;
    if rate_index(model.as_ref(), &spec).is_none() {
        return Err(format!(
            "{}: no rate among the cycle's free coordinates to scale",
            scenario.model.name()
        ));
    }
    let cycle = scenario_cycle(scenario, &basin_options())
        .map_err(|e| format!("no limit cycle found: {e}"))?;
    if !cycle.is_stable() {
        return Err(format!(
            "the limit cycle is unstable (largest |multiplier| {:.3}): no basin",
            cycle.max_abs_multiplier()
        ));
    }
    Ok(velocity_basin_of(
        model.as_ref(),
        &spec,
        &cycle.state,
        &cycle.fixed_point.y,
        scenario.sim,
        lo,
        hi,
        n,
    ))
}

/// The coordinate [`velocity_basin_of`] scales: the first of the cycle's free coordinates
/// that is a rate (its name ends in `_dot`): a walker's stance rate just after heel strike
/// (`q1_dot`), the rimless wheel's `theta_dot`.
fn rate_index<S: crate::HybridSystem>(
    system: S,
    spec: &crate::analysis::CycleSpec,
) -> Option<usize> {
    spec.free
        .iter()
        .copied()
        .find(|&i| i < system.dim() && system.state_name(i).ends_with("_dot"))
}

/// Convergence to `1e-6` within 120 steps: what [`velocity_basin`] counts as in the basin.
pub(super) fn basin_options() -> MetricsOptions {
    MetricsOptions {
        max_returns: 120,
        ..MetricsOptions::default()
    }
}

/// The basin of fig. 6.46 for any system with a cycle on `spec`'s section (a walker under
/// an action, which has no scenario): starts `state` (the cycle's state just after the
/// section, distance coordinate 0) with its stance rate (the first free `_dot`
/// coordinate: `q1_dot`, index 3, for the kneed walkers) scaled by `n` factors `k` in
/// `[lo, hi]`, each mapped on `spec.free` until within `1e-6` of `y_star` (120 steps at
/// most): `(k_min, k_max, count)` of those that converge, `None` when none does (or the
/// cycle has no free rate).
#[allow(clippy::too_many_arguments)]
pub fn velocity_basin_of<S: crate::HybridSystem>(
    system: S,
    spec: &crate::analysis::CycleSpec,
    state: &[f64],
    y_star: &[f64],
    sim: crate::sim::SimOptions,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, f64, usize)> {
    let opts = basin_options();
    let rate = rate_index(&system, spec).filter(|&i| i < state.len())?;
    let converged: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64)
        .filter(|k| {
            let mut x0 = state.to_vec();
            x0[rate] *= k;
            let Ok(map) = PoincareMap::new(&system, spec.section, spec.mode, &x0, &spec.free, sim)
            else {
                return false;
            };
            let y0: Vec<f64> = spec.free.iter().map(|&i| x0[i]).collect();
            matches!(
                map.convergence(&y0, y_star, opts.tol, opts.max_returns),
                Convergence::Converged { .. }
            )
        })
        .collect();
    Some((*converged.first()?, *converged.last()?, converged.len()))
}
