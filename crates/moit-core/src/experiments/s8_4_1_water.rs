//! Thesis 8.4.1, the world space of the fish (l.2529-2537): "a simple fluid dynamic model
//! is adopted for the relationship between local space and world space", the curvature
//! `κ = c Σ q_i` and the speed `v = c Σ q̇_i²`. moit has that law (`world = kinematic`) and a
//! physical one beside it (`world = water`: resistive-force drag on the chain of links,
//! [`crate::models::fish::water`]): the same time-shift chain swims in both, the offset
//! turns it and the speed action speeds it up; these rows measure how far the water's
//! laws are from the kinematic ones.
//!
//! In water the body velocity is linear in the joint rates (no inertia: Stokes flow), so a
//! stroke played `ε` times faster traces the same path `ε` times sooner: the speed action
//! multiplies the speed by `ε` exactly, where the thesis's law gives `ε²`. At small
//! amplitude the advance per stroke grows as the amplitude squared, so the energy action's
//! `ε` gives about `ε²` in both.

use super::{Comparison, Experiment, report, row};
use crate::Error;
use crate::scenario::Scenario;
use crate::sim::Trace;

const SECTION: &str = "8.4.1";

/// What a run measures over whole periods.
#[derive(Debug, Clone, Copy)]
struct Swim {
    /// Mean speed (m/s) of the reference point (the head in the kinematic world, the
    /// centre of mass in water).
    speed: f64,
    /// Mean turning rate ψ̇ (rad/s).
    turn: f64,
    /// Sideways displacement (m) over the run, across the mean heading.
    drift: f64,
}

/// The fish in `world` with `sets` applied, over `periods` periods of its joint cycle.
fn swim(world: &str, sets: &[(&str, f64)], periods: usize) -> Result<Swim, Error> {
    let mut s = Scenario::builtin("fish")?;
    s.set(&format!("world={world}"))?;
    for (k, v) in sets {
        s.set(&format!("{k}={v}"))?;
    }
    let sim0 = s.simulation()?;
    let fish = sim0.system().as_fish().expect("a fish");
    let speed_action = s.params.get("speed");
    let reference = crate::models::Fish::from_params(&crate::models::group::at_identity(&s.params))?;
    let period = reference.joint_cycle()?.period / speed_action;
    let w = fish.body().world_index().expect("a world");
    let samples = 256 * periods;
    let dt = periods as f64 * period / samples as f64;
    let mut sim = sim0;
    let mut trace = Trace::sampled(&sim, dt);
    sim.run_until(periods as f64 * period + 0.5 * dt, &mut trace);
    let fish = sim.system().as_fish().expect("a fish");
    let rows = &trace.rows[..samples.min(trace.rows.len())];
    let speed = rows.iter().map(|r| fish.speed_and_curvature(&r.x).0).sum::<f64>() / rows.len() as f64;
    let end = &trace.rows[samples.min(trace.rows.len() - 1)].x;
    let start = &trace.rows[0].x;
    let turn = (end[w + 2] - start[w + 2]) / (periods as f64 * period);
    let (dx, dy) = (end[w] - start[w], end[w + 1] - start[w + 1]);
    // Across the mean heading: the body yaws within a stroke (in water it recoils), and
    // the half-wave symmetry makes the stroke's net motion run along the mean axis.
    let axis = rows.iter().map(|r| r.x[w + 2]).sum::<f64>() / rows.len() as f64;
    let drift = -dx * axis.sin() + dy * axis.cos();
    Ok(Swim { speed, turn, drift })
}

/// Runs the section's comparisons.
pub fn run() -> Result<Experiment, Error> {
    let periods = 8;
    let mut rows: Vec<Comparison> = Vec::new();
    for world in ["kinematic", "water"] {
        let base = swim(world, &[], periods)?;
        rows.push(report(
            format!("{world}: the default fish (lag 1/8) swims: mean speed (m/s) over {periods} periods"),
            format!("{:.6}", base.speed),
            "> 0, head first",
            base.speed > 0.0,
        ));
        rows.push(report(
            format!("{world}: straight: |mean psi_dot| (rad/s), sideways drift (m)"),
            format!("{:.2e}, {:.2e}", base.turn.abs(), base.drift.abs()),
            "< 1e-6 (the half-wave symmetric cycle, lag T/8)",
            base.turn.abs() < 1e-6 && base.drift.abs() < 1e-6,
        ));
        for b in [0.05, -0.05] {
            let t = swim(world, &[("offset", b)], periods)?;
            let radius = t.speed / t.turn;
            let law = 1.0 / (8.0 * b);
            rows.push(report(
                format!("{world}: offset {b} turns: mean psi_dot (rad/s), radius v/psi_dot (m)"),
                format!("{:.6}, {:.4}", t.turn, radius),
                format!("the kinematic law's circle of radius 1/(8 c_kappa b) = {law:.4}"),
                t.turn.abs() > 1e-3,
            ));
        }
        let fast = swim(world, &[("speed", 1.5)], periods)?;
        let ratio = fast.speed / base.speed;
        let (law, why) = match world {
            "kinematic" => (2.25, "eps^2 (the law v = c_v sum q_dot^2)"),
            _ => (1.5, "eps (Stokes flow: the same stroke 1.5 times sooner)"),
        };
        rows.push(row(
            format!("{world}: speed action 1.5: mean speed ratio, predicted {why}"),
            ratio,
            law,
            1e-6,
        ));
        let soft = swim(world, &[("energy", 0.5)], periods)?;
        let ratio = soft.speed / base.speed;
        let (law, tol) = match world {
            "kinematic" => (0.25, 1e-6),
            _ => (0.25, 0.1),
        };
        rows.push(row(
            format!(
                "{world}: energy action 0.5: mean speed ratio (kinematic: eps^2 exactly; \
                 water: about eps^2, the small-amplitude A^2 law)"
            ),
            ratio,
            law,
            tol,
        ));
    }
    Ok(Experiment {
        section: SECTION,
        claim: "the world space follows the joints through a simple fluid model: curvature c sum q, speed c sum q_dot^2; \
                offset turns, speed speeds up (l.2529-2537); moit's water model (resistive-force drag) beside the thesis's law",
        rows,
        trace: None,
    })
}
