//! Integrators and event location: orders of convergence, event-time accuracy, guard
//! semantics (direction, zero start, earliest wins), traces around jumps, determinism.

mod common;

use std::f64::consts::PI;

use common::{SpringWithGuards, order, unit_spring};
use moit::Invariants;
use moit::integrate::Method;
use moit::models::Duffing;
use moit::sim::{EventLog, Outcome, RowKind, SimOptions, Simulation, Trace};

/// A fixed step for the adaptive methods: huge tolerances so every step is accepted at
/// `h_max`, which makes their order observable.
fn fixed(method: &str, h: f64) -> Method {
    match method {
        "rk4" => Method::Rk4 { dt: h },
        "dopri5" => Method::Dopri5 {
            rtol: 0.1,
            atol: 0.1,
            h_max: h,
        },
        "vern7" => Method::Vern7 {
            rtol: 0.1,
            atol: 0.1,
            h_max: h,
        },
        _ => Method::Dop853 {
            rtol: 0.1,
            atol: 0.1,
            h_max: h,
        },
    }
}

/// Energy error of the (conservative, nonlinear) Duffing oscillator after t = 4 with
/// steps `h`, and the state error of the mass–spring after t = 2π against its closed form.
fn errors(method: &str, h: f64) -> (f64, f64) {
    let duffing = Duffing {
        alpha: 1.0,
        beta: 1.0,
        delta: 0.0,
    };
    let x0 = [1.0, 0.0];
    let mut sim =
        Simulation::new(&duffing, 0, &x0, SimOptions::with_method(fixed(method, h))).unwrap();
    assert!(sim.run_until(4.0, &mut ()).is_none());
    let e = (duffing.energy(0, sim.state()) - duffing.energy(0, &x0)).abs();
    let spring = unit_spring();
    let mut sim =
        Simulation::new(&spring, 0, &x0, SimOptions::with_method(fixed(method, h))).unwrap();
    assert!(sim.run_until(2.0 * PI, &mut ()).is_none());
    let exact = spring.exact(1.0, 0.0, 2.0 * PI);
    let s = (sim.state()[0] - exact[0])
        .abs()
        .max((sim.state()[1] - exact[1]).abs());
    (e, s)
}

fn check_order(method: &str, h: f64, want: f64) {
    let (e1, s1) = errors(method, h);
    let (e2, s2) = errors(method, h / 2.0);
    let (pe, ps) = (order(e1, e2), order(s1, s2));
    assert!(
        pe > want - 0.5 && ps > want - 0.5 && ps < want + 0.7,
        "{method}: energy errors {e1:e} -> {e2:e} (order {pe:.2}), state errors {s1:e} -> {s2:e} (order {ps:.2}); want {want}"
    );
    eprintln!("{method}: energy order {pe:.2}, state order {ps:.2}");
}

#[test]
fn energy_error_shrinks_at_rk4_order() {
    check_order("rk4", 0.1, 4.0);
}

#[test]
fn energy_error_shrinks_at_dopri5_order() {
    check_order("dopri5", 0.1, 5.0);
}

#[test]
fn energy_error_shrinks_at_vern7_order() {
    check_order("vern7", 0.4, 7.0);
}

#[test]
fn energy_error_shrinks_at_dop853_order() {
    check_order("dop853", 0.5, 8.0);
}

#[test]
fn adaptive_energy_is_conserved_to_tolerance() {
    let model = unit_spring();
    for method in [
        Method::dopri5(1e-10),
        Method::dop853(1e-12),
        Method::vern7(1e-12),
    ] {
        let mut sim =
            Simulation::new(&model, 0, &[1.0, 0.0], SimOptions::with_method(method)).unwrap();
        let mut max_err: f64 = 0.0;
        for k in 1..=100 {
            assert!(sim.run_until(k as f64 * 0.5, &mut ()).is_none());
            max_err = max_err.max((model.energy(0, sim.state()) - 0.5).abs());
        }
        assert!(
            max_err < 5e-9,
            "{method:?}: energy drift {max_err:e} over 50 s"
        );
    }
}

/// Error of the first event time (q falls through 0 at t = π/2) with steps `h`.
fn event_time_error(method: &str, h: f64) -> f64 {
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.0,
        level1: 10.0,
    };
    let mut sim = Simulation::new(
        &sys,
        0,
        &[1.0, 0.0],
        SimOptions::with_method(fixed(method, h)),
    )
    .unwrap();
    let t = sim.run_to_event(10.0, &mut (), |_, g| g == 0).unwrap();
    (t - PI / 2.0).abs()
}

#[test]
fn event_time_converges_at_rk4_order() {
    // Coarse steps that do not divide π/2, so the event falls inside a step.
    let (a, b) = (
        event_time_error("rk4", 0.13),
        event_time_error("rk4", 0.065),
    );
    let p = order(a, b);
    eprintln!("rk4 event-time order {p:.2} ({a:e} -> {b:e})");
    assert!(
        (3.5..4.7).contains(&p),
        "rk4 event errors {a:e} {b:e}, order {p}"
    );
}

#[test]
fn event_time_converges_at_dopri5_order() {
    let (a, b) = (
        event_time_error("dopri5", 0.26),
        event_time_error("dopri5", 0.13),
    );
    let p = order(a, b);
    eprintln!("dopri5 event-time order {p:.2} ({a:e} -> {b:e})");
    assert!(p > 4.5, "dopri5 event errors {a:e} {b:e}, order {p}");
}

#[test]
fn event_time_converges_at_vern7_order() {
    // The interpolant is of order 6 (local error O(h⁷)).
    let (a, b) = (
        event_time_error("vern7", 0.52),
        event_time_error("vern7", 0.26),
    );
    let p = order(a, b);
    eprintln!("vern7 event-time order {p:.2} ({a:e} -> {b:e})");
    assert!(p > 5.5, "vern7 event errors {a:e} {b:e}, order {p}");
}

#[test]
fn event_time_converges_at_dop853_order() {
    let (a, b) = (
        event_time_error("dop853", 0.52),
        event_time_error("dop853", 0.26),
    );
    let p = order(a, b);
    eprintln!("dop853 event-time order {p:.2} ({a:e} -> {b:e})");
    assert!(p > 6.5, "dop853 event errors {a:e} {b:e}, order {p}");
}

#[test]
fn event_time_accurate_to_1e_12_at_tight_tolerance() {
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.5,
        level1: 10.0,
    };
    for method in [
        Method::dopri5(1e-13),
        Method::dop853(1e-13),
        Method::vern7(1e-13),
    ] {
        let mut sim =
            Simulation::new(&sys, 0, &[1.0, 0.0], SimOptions::with_method(method)).unwrap();
        let mut log = EventLog::default();
        // q = cos t falls through 1/2 at t = π/3 + 2πk.
        for k in 0..3 {
            let t = sim.run_to_event(100.0, &mut log, |_, g| g == 0).unwrap();
            let exact = PI / 3.0 + 2.0 * PI * k as f64;
            assert!(
                (t - exact).abs() < 1e-12,
                "{method:?}: event {k} at {t}, exact {exact}"
            );
        }
    }
}

#[test]
fn guards_fire_only_in_their_direction() {
    // Guard 0 (falling through 0.5) and guard 1 (rising through -0.5): q = cos t.
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.5,
        level1: -0.5,
    };
    let mut sim = Simulation::new(&sys, 0, &[1.0, 0.0], SimOptions::default()).unwrap();
    let mut log = EventLog::default();
    sim.run_until(4.0 * PI, &mut log);
    let got: Vec<(usize, f64)> = log.events.iter().map(|e| (e.guard, e.t)).collect();
    // Falling through 0.5 at π/3 (+2πk); rising through -0.5 at 4π/3 (+2πk).
    let want = [
        (0, PI / 3.0),
        (1, 4.0 * PI / 3.0),
        (0, PI / 3.0 + 2.0 * PI),
        (1, 4.0 * PI / 3.0 + 2.0 * PI),
    ];
    assert_eq!(got.len(), want.len(), "{got:?}");
    for ((g, t), (wg, wt)) in got.iter().zip(want) {
        assert_eq!(*g, wg);
        assert!((t - wt).abs() < 1e-9, "{t} vs {wt}");
    }
}

#[test]
fn a_guard_starting_at_zero_does_not_refire() {
    // Start exactly on guard 0 (q = 0.5) moving down: the guard starts at zero and must
    // not fire at t = 0; the next falling crossing is a full period later.
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.5,
        level1: 10.0,
    };
    let v0 = -(0.75f64).sqrt(); // on the unit circle: q = cos(π/3), q̇ = -sin(π/3)
    let mut sim = Simulation::new(&sys, 0, &[0.5, v0], SimOptions::default()).unwrap();
    let t = sim.run_to_event(20.0, &mut (), |_, _| true).unwrap();
    assert!(
        (t - 2.0 * PI).abs() < 1e-9,
        "first event at {t}, expected 2π"
    );
}

#[test]
fn the_earliest_of_several_guards_wins() {
    // s' = 1 from 0 with RK4 steps of 1 s: guards at s = 0.7 and s = 0.3 both cross
    // inside the first step; the earlier one (listed second) must fire first, and the
    // falling guard at s = -5 never.
    struct Two;
    impl moit::HybridSystem for Two {
        fn dim(&self) -> usize {
            1
        }
        fn state_name(&self, _i: usize) -> std::borrow::Cow<'static, str> {
            "s".into()
        }
        fn flow(&self, _m: usize, _t: f64, _x: &[f64], _u: &[f64], dx: &mut [f64]) {
            dx[0] = 1.0;
        }
        fn guards(&self, _m: usize) -> &[moit::hybrid::GuardSpec] {
            const G: [moit::hybrid::GuardSpec; 3] = [
                moit::hybrid::GuardSpec::rising("late"),
                moit::hybrid::GuardSpec::rising("early"),
                moit::hybrid::GuardSpec::falling("never"),
            ];
            &G
        }
        fn guard(&self, _m: usize, i: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
            [x[0] - 0.7, x[0] - 0.3, x[0] + 5.0][i]
        }
    }
    let mut sim = Simulation::new(
        Two,
        0,
        &[0.0],
        SimOptions::with_method(Method::Rk4 { dt: 1.0 }),
    )
    .unwrap();
    let mut log = EventLog::default();
    sim.run_until(2.0, &mut log);
    let names: Vec<_> = log.events.iter().map(|e| e.guard_name).collect();
    assert_eq!(names, ["early", "late"]);
    assert!((log.events[0].t - 0.3).abs() < 1e-14 && (log.events[1].t - 0.7).abs() < 1e-14);
}

#[test]
fn traces_keep_the_state_before_and_after_every_jump() {
    let scenario = moit::scenario::Scenario::builtin("bouncing-ball").unwrap();
    let mut sim = scenario.simulation().unwrap();
    let mut trace = Trace::every_step(&sim);
    sim.run(&mut trace);
    let before: Vec<_> = trace
        .rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::BeforeJump(_)))
        .collect();
    let after: Vec<_> = trace
        .rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::AfterJump(_)))
        .collect();
    assert!(before.len() > 10);
    assert_eq!(before.len(), after.len());
    assert_eq!(before.len(), trace.events.len());
    for (b, a) in before.iter().zip(&after) {
        assert_eq!(b.t, a.t);
        assert!(
            b.x[1] < 0.0 && a.x[1] > 0.0,
            "falling before, rising after: {b:?} {a:?}"
        );
        assert!((a.x[1] + 0.8 * b.x[1]).abs() < 1e-12, "restitution law");
        assert!(b.x[0].abs() < 1e-12 && a.x[0] == 0.0, "on the paddle");
    }
}

#[test]
fn reruns_are_bit_identical() {
    let run = || {
        let scenario = moit::scenario::Scenario::builtin("rimless-wheel").unwrap();
        let mut sim = scenario.simulation().unwrap();
        let mut trace = Trace::every_step(&sim);
        sim.run(&mut trace);
        trace
            .rows
            .iter()
            .flat_map(|r| std::iter::once(r.t.to_bits()).chain(r.x.iter().map(|v| v.to_bits())))
            .collect::<Vec<u64>>()
    };
    let a = run();
    assert!(a.len() > 1000);
    assert_eq!(a, run());
    // And across threads.
    let b = std::thread::spawn(run).join().unwrap();
    assert_eq!(a, b);
}

#[test]
fn runs_are_bounded() {
    let model = unit_spring();
    let opts = SimOptions {
        max_steps: 50,
        ..SimOptions::default()
    };
    let mut sim = Simulation::new(&model, 0, &[1.0, 0.0], opts).unwrap();
    assert!(matches!(sim.run(&mut ()), Outcome::StepLimit { .. }));
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.0,
        level1: 10.0,
    };
    let opts = SimOptions {
        max_events: 3,
        ..SimOptions::default()
    };
    let mut sim = Simulation::new(&sys, 0, &[1.0, 0.0], opts).unwrap();
    assert!(matches!(sim.run(&mut ()), Outcome::EventLimit { .. }));
    assert_eq!(sim.events(), 3);
    // No event before the time limit is a named outcome for section-seeking runs.
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: 5.0,
        level1: 10.0,
    };
    let mut sim = Simulation::new(&sys, 0, &[1.0, 0.0], SimOptions::default()).unwrap();
    assert_eq!(
        sim.run_to_event(3.0, &mut (), |_, _| true),
        Err(Outcome::NoEvent { t: 3.0 })
    );
}

#[test]
fn bad_options_and_states_are_named_errors() {
    let model = unit_spring();
    let err = Simulation::new(&model, 0, &[1.0], SimOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(err, "initial state: expected 2 values, got 1");
    let err = Simulation::new(&model, 0, &[f64::NAN, 0.0], SimOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(err, "initial.q: must be a finite number");
    let opts = SimOptions::with_method(Method::Rk4 { dt: -1.0 });
    let err = Simulation::new(&model, 0, &[1.0, 0.0], opts)
        .unwrap_err()
        .to_string();
    assert_eq!(err, "integrator.dt = -1: out of range, allowed (0, 1] s");
}

#[test]
fn a_dip_inside_a_step_is_located_by_every_method() {
    // q = cos t is below -0.99 only for 0.28 s around t = π; steps may be up to 2 s long.
    // Guard 0 (falling through -0.99) must fire at π - acos 0.99. Dop853 samples the free
    // Hermite interpolant of a step's ends first and then locates the crossing on its own
    // order-7 dense output, so the time is as accurate as with Dopri5.
    let sys = SpringWithGuards {
        spring: unit_spring(),
        level0: -0.99,
        level1: 10.0,
    };
    let want = PI - 0.99f64.acos();
    for method in [
        Method::Dopri5 {
            rtol: 1e-12,
            atol: 1e-12,
            h_max: 2.0,
        },
        Method::Dop853 {
            rtol: 1e-12,
            atol: 1e-12,
            h_max: 2.0,
        },
        Method::Dop853 {
            rtol: 1e-6,
            atol: 1e-6,
            h_max: 2.0,
        },
        Method::Vern7 {
            rtol: 1e-12,
            atol: 1e-12,
            h_max: 2.0,
        },
        Method::Vern7 {
            rtol: 1e-6,
            atol: 1e-6,
            h_max: 2.0,
        },
    ] {
        let opts = SimOptions {
            guard_samples: 8,
            ..SimOptions::with_method(method)
        };
        let mut sim = Simulation::new(&sys, 0, &[1.0, 0.0], opts).unwrap();
        let t = sim.run_to_event(10.0, &mut (), |_, _| true).unwrap();
        let tol = match method {
            Method::Dop853 { rtol, .. } | Method::Vern7 { rtol, .. } if rtol > 1e-9 => 1e-4,
            _ => 1e-9,
        };
        assert!(
            (t - want).abs() < tol,
            "{method}: event at {t}, want {want}"
        );
    }
}

#[test]
fn dop853_builds_its_dense_output_only_for_steps_with_a_crossing() {
    // Guards at ±2 on q = cos t never fire: every evaluation is a stage of an attempt (12
    // each; no attempt is rejected on this smooth run, a rejected one would cost 11)
    // besides the first derivative and the starting-step probe, none the three extra
    // stages of the dense output, although the guards are sampled inside every step.
    let quiet = SpringWithGuards {
        spring: unit_spring(),
        level0: -2.0,
        level1: 2.0,
    };
    let opts = SimOptions::with_method(Method::dop853(1e-10));
    assert!(opts.guard_samples > 0);
    let mut sim = Simulation::new(&quiet, 0, &[1.0, 0.0], opts).unwrap();
    assert!(sim.run_until(20.0, &mut ()).is_none());
    let evals = sim.rhs_evals();
    assert_eq!(
        (evals - 2) % 12,
        0,
        "{evals} evaluations in {} steps",
        sim.steps()
    );
    // With guards at ±0.5 (seven crossings in 20 s) the event steps build it, and so do
    // the steps near a crossing where a guard comes close to zero at an interior sample
    // (against its variation over the step; see `sim::CLOSE_CALL` and
    // `dop853s_cheap_pass_finds_what_its_dense_output_finds`): against the
    // same run sampling only the steps' ends (no cheap pass; the integration is the same),
    // 3 more evaluations for each such close call, a few per crossing and far fewer than
    // the steps.
    let busy = SpringWithGuards {
        spring: unit_spring(),
        level0: 0.5,
        level1: -0.5,
    };
    let run = |samples: usize| {
        let opts = SimOptions {
            guard_samples: samples,
            ..opts
        };
        let mut sim = Simulation::new(&busy, 0, &[1.0, 0.0], opts).unwrap();
        let mut log = EventLog::default();
        assert!(sim.run_until(20.0, &mut log).is_none());
        assert_eq!(log.events.len(), 7);
        (sim.rhs_evals(), sim.steps())
    };
    let ((ends_only, steps0), (sampled, steps)) = (run(0), run(opts.guard_samples));
    assert_eq!(steps, steps0);
    let extra = sampled - ends_only;
    let close = (extra / 3) as usize;
    assert!(
        extra % 3 == 0 && close <= 8 * 7 && close < steps / 4,
        "{sampled} vs {ends_only} evaluations: {close} close calls in {steps} steps"
    );
}

#[test]
fn grazing_crossings_are_not_lost_to_dop853s_cheap_samples() {
    // q = cos t dips below -a for only 2 acos(a) s at each trough (0.28 s for a = 0.99,
    // 0.09 s for 0.999), and Dop853 at loose tolerances takes steps of about a second:
    // the cheap Hermite samples are then off by more than the overshoot. Every trough in
    // 200 s must still be found, as on the method's own dense output, at its time. (Vern7
    // samples the same way; `sim`'s unit test `the_cheap_pass_finds_what_the_dense_output_finds`
    // checks both methods' cheap passes against their dense ones. Vern7's longer steps at
    // these tolerances put two samples a step too far apart for the 0.09 s troughs, on its
    // own interpolant as well: `guard_samples` or `h_max` bound that, as the docs say.)
    for (rtol, a, samples) in [
        (1e-5, 0.99, 2),
        (1e-5, 0.995, 2),
        (1e-5, 0.99, 8),
        (1e-6, 0.999, 2),
        (1e-7, 0.999, 8),
    ] {
        let sys = SpringWithGuards {
            spring: unit_spring(),
            level0: -a,
            level1: 10.0,
        };
        let opts = SimOptions {
            guard_samples: samples,
            t_max: 200.0,
            max_events: 1000,
            ..SimOptions::with_method(Method::Dop853 {
                rtol,
                atol: rtol,
                h_max: 10.0,
            })
        };
        let mut sim = Simulation::new(&sys, 0, &[1.0, 0.0], opts).unwrap();
        let mut log = EventLog::default();
        sim.run_until(200.0, &mut log);
        let first = PI - a.acos();
        let want: Vec<f64> = (0..)
            .map(|k| first + 2.0 * PI * k as f64)
            .take_while(|&t| t < 200.0)
            .collect();
        let got: Vec<f64> = log.events.iter().map(|e| e.t).collect();
        assert_eq!(
            got.len(),
            want.len(),
            "rtol {rtol}, a {a}, {samples} samples: {} of {} troughs found",
            got.len(),
            want.len()
        );
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() < 1e-2,
                "rtol {rtol}, a {a}: event at {g}, want {w}"
            );
        }
    }
}
