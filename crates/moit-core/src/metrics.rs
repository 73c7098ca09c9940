//! Per-point metrics of a run and the limit cycle it settles on: what a sweep writes in a
//! row, what `moit cycle` prints, what a basin cell reports. Generic over models: a
//! model's cycle is described by a [`CycleSpec`] (its Poincaré section, the free
//! coordinates of the map, the mode at the section and the coordinate that measures the
//! distance travelled), and everything else comes from the [`Model`] trait,
//! [`PoincareMap`] and [`Simulation`].
//!
//! ```text
//!   approach:  x₀ (the scenario's initial state) ─flow to Σ→ x₁ = first return
//!   map P:     on the free coordinates y of the spec, base state x₁ with the distance
//!              coordinate set to 0
//!   cycle:     y* = P(y*) by damped Newton from y₁ (or, if that fails, from where repeated
//!              returns settle); period T, Floquet multipliers λᵢ = eig DP(y*)
//!   outcome:   returns from y₁ until max |y_k - y*| < tol ("converged", steps = k + 1
//!              counting the first return), or why they stopped (fall, zeno, ...)
//!   step:      d = x_dist(T) - x_dist(0) over one period, speed v = d / T
//!   cost of transport  c = Σ_events (E⁻ - E⁺) / (g d)   energy lost at the jumps of one
//!              period per unit weight and distance (= sin γ for a passive walker on a
//!              slope γ, where the impacts dissipate exactly the potential drop)
//! ```
//!
//! Models without a cycle (a ball on a fixed paddle, the springs) get the outcome of a
//! plain run ([`Outcome::code`]) and no cycle metrics.
//!
//! [`Model::cycle_spec`] says where a built model's cycle lives; its default is
//! [`cycle_spec`], what the kind's file declares (a kneed walker with unbalanced legs moves
//! the section to the right leg's heel strike, so its cycle is two steps: the period
//! and the step length are then those of the two steps).
//!
//! Everything here is deterministic: the same scenario gives bit-identical metrics on
//! any thread, so sweeps are reproducible for any thread count and sharding.
//!
//! The code lives in three modules, re-exported here: [`crate::cycle`] (finding the
//! cycle), [`crate::measures`] (a sweep row) and [`crate::recovery`] (converging back).

pub use crate::cycle::*;
pub use crate::measures::*;
pub use crate::recovery::*;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{ModelKind, RimlessWheel};
    use crate::scenario::Scenario;

    fn wheel_scenario(slope: f64) -> Scenario {
        let mut s = Scenario::for_model(ModelKind::RimlessWheel);
        s.set(&format!("slope={slope}")).unwrap();
        s
    }

    /// Tedrake's closed form: θ̇* = cot(2α) √(4 g/l sin α sin γ), multiplier cos²(2α),
    /// step 2 l sin α, and the impacts dissipate the potential drop: cost sin γ.
    #[test]
    fn the_rimless_wheel_cycle_matches_the_closed_form() {
        let s = wheel_scenario(0.1);
        let w = RimlessWheel::from_params(&s.params);
        let c = scenario_cycle(&s, &MetricsOptions::default()).unwrap();
        assert_eq!(c.section, "after forward-strike");
        assert!((c.state[1] - w.steady_speed().unwrap()).abs() < 1e-8);
        assert!((c.state[0] - (w.slope - w.alpha)).abs() < 1e-12);
        assert_eq!(c.state[2], 0.0);
        assert!((c.max_abs_multiplier() - w.return_map_slope()).abs() < 1e-5);
        assert!(c.is_stable());
        assert!((c.step_length.unwrap() - w.step_length()).abs() < 1e-9);
        assert!((c.cost_of_transport.unwrap() - 0.1f64.sin()).abs() < 1e-6);
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert_eq!(m.outcome, "converged");
        assert!(m.converged && m.steps_to_converge.unwrap() > 1, "{m:?}");
        assert_eq!(m.period, Some(c.period()));
    }

    #[test]
    fn a_wheel_on_level_ground_stops_on_two_spokes() {
        let mut s = wheel_scenario(0.0);
        s.set_initial("theta_dot", 0.5).unwrap();
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert!(!m.converged, "{m:?}");
        assert!(m.period.is_none());
        assert!(!m.fall_reason.is_empty(), "{m:?}");
    }

    #[test]
    fn models_without_a_cycle_report_the_run() {
        let s = Scenario::builtin("bouncing-ball").unwrap();
        let m = evaluate_scenario(&s, &MetricsOptions::default());
        assert_eq!(m.outcome, "zeno");
        let err = scenario_cycle(&s, &MetricsOptions::default()).unwrap_err();
        assert!(err.to_string().contains("rimless-wheel"), "{err}");
    }

    #[test]
    fn metrics_are_bit_identical_across_threads() {
        let s = wheel_scenario(0.05);
        let here = evaluate_scenario(&s, &MetricsOptions::default());
        let there = std::thread::spawn(move || evaluate_scenario(&s, &MetricsOptions::default()))
            .join()
            .unwrap();
        assert_eq!(
            here.period.map(f64::to_bits),
            there.period.map(f64::to_bits)
        );
        assert_eq!(here, there);
    }
}
