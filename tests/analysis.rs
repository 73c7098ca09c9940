//! Poincaré maps, Newton fixed points, Floquet multipliers, convergence and basins.

use std::f64::consts::PI;

use moit::analysis::{AnalysisError, BasinGrid, Convergence, NewtonOptions, PoincareMap, Section};
use moit::hybrid::Direction;
use moit::integrate::Method;
use moit::models::{DampedSpring, MassSpring, RimlessWheel};
use moit::sim::SimOptions;

fn opts() -> SimOptions {
    let mut o = SimOptions::with_method(Method::dop853(1e-12));
    o.t_max = 20.0;
    o
}

fn wheel(alpha: f64, slope: f64) -> RimlessWheel {
    RimlessWheel {
        alpha,
        slope,
        l: 1.0,
        g: 9.81,
        eps: 0.0,
    }
}

/// The section just after the wheel's forward strike.
const STRIKE: Section = Section::Event { mode: 0, guard: 0 };

/// The strike-to-strike map of `w` over the coordinates `free`, from the state just
/// after a strike.
fn strike_map<'a>(w: &'a RimlessWheel, free: &[usize]) -> PoincareMap<&'a RimlessWheel> {
    PoincareMap::new(w, STRIKE, 0, &w.post_strike_state(1.0), free, opts()).unwrap()
}

#[test]
fn newton_finds_the_rimless_wheel_cycle_and_its_multiplier() {
    // Tedrake, Underactuated Robotics: fixed point omega* = cot(2a) sqrt(4 g/l sin a sin g),
    // return-map slope cos^2(2a) (one step: strike to strike).
    for (alpha, slope) in [(PI / 8.0, 0.08), (PI / 6.0, 0.2), (PI / 10.0, 0.1)] {
        let w = wheel(alpha, slope);
        let map = strike_map(&w, &[1]);
        let fp = map.fixed_point(&[1.2], &NewtonOptions::default()).unwrap();
        let star = w.steady_speed().unwrap();
        assert!(
            (fp.y[0] - star).abs() < 1e-9,
            "alpha {alpha}: {} vs {star}",
            fp.y[0]
        );
        assert!(
            (fp.multipliers[0].0 - w.return_map_slope()).abs() < 1e-6,
            "{:?}",
            fp.multipliers
        );
        assert_eq!(fp.multipliers[0].1, 0.0);
        assert!(fp.is_stable());
        assert!(fp.iterations <= 8, "{} iterations", fp.iterations);
        // The period is the rolling time over one step: positive and finite.
        assert!(fp.period > 0.0 && fp.period < 2.0);
        // Step length as the contact advances by 2 l sin(alpha) per step.
        assert!((fp.x[2] - w.step_length()).abs() < 1e-12);
    }
}

#[test]
fn full_state_map_has_the_trivial_multiplier_zero() {
    // With both theta and theta_dot free, the strike fixes theta: multipliers cos^2(2a), 0.
    let w = wheel(PI / 8.0, 0.08);
    let map = strike_map(&w, &[0, 1]);
    let fp = map
        .fixed_point(&[w.slope - w.alpha + 0.01, 1.2], &NewtonOptions::default())
        .unwrap();
    assert!((fp.multipliers[0].0 - w.return_map_slope()).abs() < 1e-6);
    assert!(fp.multipliers[1].0.abs() < 1e-6, "{:?}", fp.multipliers);
}

#[test]
fn plane_section_gives_the_damped_spring_decay_per_period() {
    // Section q = 0 crossed upwards; the map is v -> exp(-zeta omega T_d) v exactly.
    let model = DampedSpring {
        spring: MassSpring { m: 1.0, k: 4.0 },
        c: 0.4,
    };
    let section = Section::Plane {
        index: 0,
        value: 0.0,
        direction: Direction::Rising,
    };
    let map = PoincareMap::new(&model, section, 0, &[0.0, 1.0], &[1], opts()).unwrap();
    let j = map.jacobian(&[0.5], 1e-5).unwrap();
    let (w, zeta): (f64, f64) = (2.0, 0.4 / (2.0 * 2.0));
    let td = 2.0 * PI / (w * (1.0 - zeta * zeta).sqrt());
    let exact = (-zeta * w * td).exp();
    assert!((j[(0, 0)] - exact).abs() < 1e-8, "{} vs {exact}", j[(0, 0)]);
    let r = map.apply(&[0.5]).unwrap();
    assert!(
        (r.time - td).abs() < 1e-10,
        "return time {} vs damped period {td}",
        r.time
    );
    assert!((r.y[0] - 0.5 * exact).abs() < 1e-10);
}

#[test]
fn convergence_counts_steps_to_the_cycle() {
    // The closed-form return map gives the exact number of strikes to get within tol.
    let w = wheel(PI / 8.0, 0.08);
    let map = strike_map(&w, &[1]);
    let star = w.steady_speed().unwrap();
    let tol = 1e-6;
    let mut v = 2.5;
    let mut expected = 0;
    while (v - star).abs() >= tol {
        v = w.return_map(v);
        expected += 1;
    }
    match map.convergence(&[2.5], &[star], tol, 100) {
        Convergence::Converged { steps } => assert_eq!(steps, expected),
        other => panic!("{other:?}"),
    }
    // Too slow to vault: the wheel rocks to rest on two spokes; the map's returns (forward
    // strikes while rocking) shrink to nothing and it fails with a named reason.
    match map.convergence(&[0.3], &[star], tol, 100) {
        Convergence::Failed { error, .. } => {
            assert!(error.to_string().contains("Zeno"), "{error}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn basin_of_the_rimless_wheel_over_initial_angle_and_speed() {
    let w = wheel(PI / 8.0, 0.08);
    let map = strike_map(&w, &[0, 1]);
    let star = [w.slope - w.alpha, w.steady_speed().unwrap()];
    let grid = BasinGrid {
        x_index: 0,
        x_range: (w.slope - w.alpha + 1e-3, w.slope + w.alpha - 1e-3),
        nx: 5,
        y_index: 1,
        y_range: (-1.0, 2.5),
        ny: 5,
    };
    let cells = map.basin(&grid, &star, 1e-6, 200);
    assert_eq!(cells.len(), 25);
    let codes: Vec<&str> = cells.iter().map(|c| c.result.code()).collect();
    assert!(
        codes.contains(&"converged") && codes.contains(&"failed"),
        "{codes:?}"
    );
    // Fast forward starts converge; at rest on two spokes (speed ~0 behind the top) fails.
    for c in &cells {
        if c.y >= 1.5 {
            assert_eq!(c.result.code(), "converged", "{c:?}");
        }
    }
    // Deterministic: the same grid gives the same cells.
    assert_eq!(cells, map.basin(&grid, &star, 1e-6, 200));
}

#[test]
fn newton_reports_clear_errors() {
    // No rolling cycle on level ground: every return loses energy until the wheel stops.
    let w = wheel(PI / 8.0, 0.0);
    let map = strike_map(&w, &[1]);
    let err = map
        .fixed_point(&[0.5], &NewtonOptions::default())
        .unwrap_err();
    assert!(
        matches!(
            err,
            AnalysisError::LeftDomain(_) | AnalysisError::NoReturn { .. }
        ),
        "{err}"
    );
    // A neutral free coordinate (distance walked) makes DP - I singular.
    let w = wheel(PI / 8.0, 0.08);
    let map = strike_map(&w, &[1, 2]);
    let err = map
        .fixed_point(&[1.0, 0.0], &NewtonOptions::default())
        .unwrap_err();
    assert!(
        matches!(
            err,
            AnalysisError::Singular { .. } | AnalysisError::NewtonFailed { .. }
        ),
        "{err}"
    );
    // Bad setup is an error, not a panic.
    assert!(
        PoincareMap::new(
            &w,
            Section::Event { mode: 0, guard: 7 },
            0,
            &[0.0; 3],
            &[1],
            opts()
        )
        .is_err()
    );
    assert!(PoincareMap::new(&w, STRIKE, 0, &[0.0; 3], &[5], opts()).is_err());
}

#[test]
fn bad_analysis_settings_are_errors_not_nonsense() {
    let w = wheel(PI / 8.0, 0.08);
    let mut map = strike_map(&w, &[1]);
    let bad = NewtonOptions {
        fd_step: 0.0,
        ..NewtonOptions::default()
    };
    assert_eq!(
        map.fixed_point(&[1.0], &bad).unwrap_err().to_string(),
        "newton.fd_step = 0: out of range, allowed (0, 1)"
    );
    assert!(
        map.fixed_point(&[1.0, 2.0], &NewtonOptions::default())
            .is_err(),
        "guess length"
    );
    let grid = BasinGrid {
        x_index: 0,
        x_range: (0.0, 1.0),
        nx: 2,
        y_index: 3,
        y_range: (0.0, 1.0),
        ny: 2,
    };
    let cells = map.basin(&grid, &[1.0], 1e-6, 10);
    assert!(cells.iter().all(|c| c.result.code() == "failed"));
    map.returns = 0;
    assert!(map.apply(&[1.0]).is_err());
}

#[test]
fn maps_of_time_dependent_systems_carry_the_clock() {
    // A ball on a sinusoidally moving paddle (a control law of t): two returns of the
    // map equal a direct simulation to the second bounce.
    use moit::compose::Controlled;
    use moit::models::BouncingBall;
    let ball = BouncingBall {
        g: 9.81,
        restitution: 0.9,
    };
    let (amp, w) = (0.05, 2.0 * PI * 1.3);
    let driven = Controlled::new(ball, move |_m, t: f64, _x: &[f64], u: &mut [f64]| {
        u[0] = amp * (w * t).sin();
        u[1] = amp * w * (w * t).cos();
    })
    .unwrap();
    let x0 = [0.5, 0.0];
    let mut map = PoincareMap::new(&driven, STRIKE, 0, &x0, &[0, 1], opts()).unwrap();
    map.returns = 2;
    let r = map.apply(&x0).unwrap();
    let mut sim = moit::sim::Simulation::new(&driven, 0, &x0, opts()).unwrap();
    sim.run_to_event(20.0, &mut (), |_, _| true).unwrap();
    let t2 = sim.run_to_event(20.0, &mut (), |_, _| true).unwrap();
    assert!((r.time - t2).abs() < 1e-9, "{} vs {t2}", r.time);
    assert!((r.y[1] - sim.state()[1]).abs() < 1e-9);
}
