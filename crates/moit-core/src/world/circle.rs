//! A walker turning on its limit cycle, measured against the closed forms of
//! [`super::turning`] (SPEC AC-TU-2, AC-TU-3): the prints' circles and the friction the
//! turn needs.

use super::turning::{circle_through, side_radius, turn_radius};
use super::{Footprint, Side, WorldTracker};
use crate::Error;
use crate::cycle::{MetricsOptions, scenario_cycle};
use crate::models::out_of_plane::TURN_RATE;
use crate::scenario::Scenario;
use crate::sim::{EventLog, Simulation};

/// What [`walk_circle`] measured.
#[derive(Debug, Clone)]
pub struct CircleWalk {
    /// The turn rate ω (rad/s).
    pub turn_rate: f64,
    /// The step `s` (m, horizontal: the mean distance of consecutive centreline prints).
    pub step: f64,
    /// The step period `T` (s, the cycle's).
    pub period: f64,
    /// `s / (2 sin(ω T/2))` (m).
    pub radius: f64,
    /// The circle through three centreline prints (first, a third and two thirds on): its
    /// radius (m).
    pub radius_measured: f64,
    /// The largest distance of a centreline print from the closed-form circle about the
    /// measured centre, `max_k | |F_k − C| − R |` (m).
    pub spread: f64,
    /// The inner and outer side prints' radii, closed form (m).
    pub side_radii: (f64, f64),
    /// The inner and outer side prints' largest and smallest distances from the centre
    /// (m): `((min, max) inner, (min, max) outer)`.
    pub side_measured: ((f64, f64), (f64, f64)),
    /// `max_n |ψ_n − ψ_0 − n ω T|` over the prints (rad).
    pub heading_error: f64,
    /// The tracker after the walk (footprints, mean speed, friction).
    pub tracker: WorldTracker,
}

/// Walk `scenario`'s limit cycle (found by [`scenario_cycle`] to 1e-12) for `steps`
/// steps with `turn_rate = omega`, its prints measured. Errors name the scenario's
/// parameter or the analysis that failed.
///
/// ```
/// use moit_core::scenario::Scenario;
/// use moit_core::world::walk_circle;
///
/// let w = walk_circle(&Scenario::builtin("kneed-walker").unwrap(), 0.5, 12).unwrap();
/// assert!((w.radius_measured - w.radius).abs() < 1e-9);
/// ```
pub fn walk_circle(scenario: &Scenario, omega: f64, steps: usize) -> Result<CircleWalk, Error> {
    let mut s = scenario.clone();
    s.params.set(TURN_RATE, omega)?;
    let opts = MetricsOptions {
        tol: 1e-12,
        newton: crate::analysis::NewtonOptions {
            tol: 1e-12,
            ..Default::default()
        },
        ..Default::default()
    };
    let cycle = scenario_cycle(&s, &opts).map_err(|e| Error::Invalid {
        field: format!("scenario {}", s.name),
        message: format!("no limit cycle to turn on: {e}"),
    })?;
    let period = cycle.period();
    let tracker = walk_prints(&s, &cycle.state, (steps as f64 + 0.5) * period)?;
    let prints = tracker.footprints();
    if prints.len() < 4 {
        return Err(Error::Invalid {
            field: format!("scenario {}", s.name),
            message: format!(
                "{} footprints in {steps} steps: it does not walk",
                prints.len()
            ),
        });
    }
    let xy = |f: &Footprint| [f.centre[0], f.centre[1]];
    let n = prints.len() - 1;
    let step = (0..n)
        .map(|k| dist(xy(&prints[k]), xy(&prints[k + 1])))
        .sum::<f64>()
        / n as f64;
    let radius = turn_radius(step, omega, period).abs();
    let (centre, radius_measured) =
        circle_through(xy(&prints[0]), xy(&prints[n / 3]), xy(&prints[2 * n / 3]))
            .unwrap_or(([f64::NAN; 2], f64::INFINITY));
    let spread = prints
        .iter()
        .map(|f| (dist(xy(f), centre) - radius).abs())
        .fold(0.0, f64::max);
    let inner_side = if omega >= 0.0 {
        Side::Left
    } else {
        Side::Right
    };
    let w = crate::models::out_of_plane::OutOfPlane::of(&s.params).hip_width;
    let range = |side: Side| {
        prints
            .iter()
            .filter(|f| f.side == side)
            .map(|f| dist([f.print[0], f.print[1]], centre))
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
                (lo.min(d), hi.max(d))
            })
    };
    let heading_error = prints
        .iter()
        .enumerate()
        .map(|(k, f)| (f.psi - prints[0].psi - k as f64 * omega * period).abs())
        .fold(0.0, f64::max);
    Ok(CircleWalk {
        turn_rate: omega,
        step,
        period,
        radius,
        radius_measured,
        spread,
        side_radii: (
            side_radius(radius, w, omega, period, true),
            side_radius(radius, w, omega, period, false),
        ),
        side_measured: (range(inner_side), range(inner_side.other())),
        heading_error,
        tracker,
    })
}

/// The tracker after walking `scenario` from `state` for `t` seconds.
fn walk_prints(scenario: &Scenario, state: &[f64], t: f64) -> Result<WorldTracker, Error> {
    let model = scenario.build()?;
    let mode = model.mode_at(scenario.initial_mode, state);
    let mut sim_opts = scenario.sim;
    sim_opts.t_max = t;
    let mut sim = Simulation::new(scenario.build()?, mode, state, sim_opts)?;
    let mut log = EventLog::default();
    sim.run(&mut log);
    let mut tracker = WorldTracker::new(&*model, &scenario.params, 0.0, mode, state);
    for e in &log.events {
        tracker.on_event(&*model, e);
    }
    Ok(tracker)
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
