//! The fish (thesis 8.4, l.2504-2543; ../shared/SPEC-CH5-7-8.md §3.4, AC-FI-1..7), in the
//! kinematic world: the joints on one cycle a time shift apart, straight at lag 1/8, the
//! offset's circle, the speed and energy actions, a lag changed while swimming, random
//! CPG starts, the parameter checks, a diverging network ending with an outcome, and a
//! joint kicked past half a turn ending as diverged.
//! Measured here by dense samples `T/64` apart (a lag of 1/8 is 8 samples), independent
//! of the `moit reproduce --section 8.4` report's code. The water world's tests are at
//! the end.
//!
//! Pointwise comparisons of two runs (the offset's, the speed's and the energy's against
//! the reference) run both on the same fixed RK4 steps (`T/512`, and `T/(512 ε)` for the
//! speed ε, so step k of one is step k of the other) and are held to the spec's 1e-9: two
//! adaptive Dop853 runs at 1e-12 choose different steps and drift apart in phase by
//! 1.5-3e-8 rad over 30 periods at the cells' kinks, which would measure the integrator,
//! not the action. The ratios (period, amplitude, speed), on the adaptive runs, meet 1e-8. The mean speed's check uses 64 samples a period (the trapezoid's error is
//! 7e-6 there, so 1e-5); the report's 4096-sample mean meets 1e-6.

use moit::cpg::{Matsuoka, Network};
use moit::hybrid::HybridSystem;
use moit::integrate::Method;
use moit::models::fish::{DIVERGED, JointCycle, World};
use moit::models::group::live_change;
use moit::models::{Fish, FishBody, Model, ModelKind};
use moit::scenario::Scenario;
use moit::sim::{Outcome, SimOptions, Simulation, Trace};
use moit::world::turning::circle_through;

const PER_PERIOD: usize = 64;

fn tight() -> SimOptions {
    SimOptions {
        t_max: 1e4,
        ..SimOptions::with_method(Method::dop853(1e-12))
    }
}

fn scenario(set: &[(&str, f64)]) -> Scenario {
    let mut s = Scenario::builtin("fish").unwrap();
    let mut p = s.params.clone();
    for (k, v) in set {
        p.set(k, *v).unwrap();
    }
    s.set_params(p).unwrap();
    s.sim = tight();
    s
}

fn cycle() -> JointCycle {
    let fish = Fish::from_params(&ModelKind::Fish.default_params()).unwrap();
    fish.joint_cycle().unwrap().clone()
}

/// `periods` periods of `period` sampled `PER_PERIOD` times each; the simulation at the end.
fn run(s: &Scenario, period: f64, periods: f64) -> (Trace, Simulation<Box<dyn Model>>) {
    let mut sim = s.simulation().unwrap();
    let mut trace = Trace::sampled(&sim, period / PER_PERIOD as f64);
    let end = sim.time() + periods * period;
    assert!(
        sim.run_until(end, &mut trace).is_none(),
        "the fish swims on"
    );
    (trace, sim)
}

/// [`run`] on fixed RK4 steps of `step` (the runs whose states are compared pointwise).
fn run_fixed(set: &[(&str, f64)], step: f64, period: f64, periods: f64) -> Trace {
    let mut s = scenario(set);
    s.sim.integrator = Method::rk4(step);
    run(&s, period, periods).0
}

/// Largest `|q_i(t) - q_0(t - i lag T)|` and the same of `q̇` over the trace.
fn shift_error(trace: &Trace, n: usize, lag: f64) -> (f64, f64) {
    let step = (lag * PER_PERIOD as f64).round() as usize;
    assert_eq!(
        step as f64,
        lag * PER_PERIOD as f64,
        "a whole number of samples"
    );
    let (mut dq, mut dv) = (0.0f64, 0.0f64);
    for i in 1..n {
        for k in i * step..trace.rows.len() {
            let (a, b) = (&trace.rows[k].x, &trace.rows[k - i * step].x);
            dq = dq.max((a[i] - b[0]).abs());
            dv = dv.max((a[n + i] - b[n]).abs());
        }
    }
    (dq, dv)
}

fn c_v_and_c_kappa(fish: &Fish) -> (f64, f64) {
    match fish.body().world {
        World::Kinematic { c_kappa, c_v } => (c_v, c_kappa),
        _ => panic!("a kinematic fish"),
    }
}

/// AC-FI-1 (figs. 8.18, 8.19): started on the cycle, joint i is joint 0 `i lag T` late
/// over 100 periods, and all joints draw the one orbit (the shifted states coincide).
#[test]
fn ac_fi_1_every_joint_is_joint_0_a_lag_later() {
    let c = cycle();
    let s = scenario(&[]);
    let (trace, sim) = run(&s, c.period, 100.0);
    let fish = sim.system().as_fish().unwrap();
    let n = fish.joints();
    assert_eq!((n, fish.lag), (8, 0.125));
    // The orbit: the amplitudes (max |q|, max |q̇|) of each joint over the last period
    // are joint 0's, and the cycle's (sampled every T/64, so to the sampling's 1e-3).
    let last = &trace.rows[trace.rows.len() - PER_PERIOD - 8 * n..];
    let amp = |i: usize| last.iter().map(|r| r.x[i].abs()).fold(0.0, f64::max);
    for i in 1..2 * n {
        let j = if i < n { 0 } else { n };
        assert!((amp(i) - amp(j)).abs() < 1e-6 * amp(j), "state {i}");
    }
    // The shifted states coincide: to 1e-6 of the amplitudes.
    let (dq, dv) = shift_error(&trace, n, fish.lag);
    assert!(dq < 1e-6 && dv < 1e-6 * amp(n), "{dq:e} {dv:e}");
    assert!((amp(0) - c.amplitude).abs() < 1e-3 * c.amplitude);
    // Joint 0 comes back to the section state after 100 periods.
    let x = sim.state();
    assert!(
        x[0].abs() < 1e-6 && (x[n] - c.state[1]).abs() < 1e-6,
        "{} {}",
        x[0],
        x[n]
    );
}

/// AC-FI-2 (figs. 8.16, 8.17): at lag 1/8 the half-wave-symmetric cycle's harmonics cancel
/// in Σ q_i: the heading stays, no lateral drift, and the mean speed is c_v Σ⟨q̇_i²⟩.
#[test]
fn ac_fi_2_lag_one_eighth_swims_straight_at_the_world_laws_speed() {
    let c = cycle();
    let (trace, sim) = run(&scenario(&[]), c.period, 100.0);
    let fish = sim.system().as_fish().unwrap();
    let n = fish.joints();
    let w = 2 * n;
    let x = sim.state();
    assert!(
        (x[w + 2] / sim.time()).abs() < 1e-6,
        "mean psi rate {}",
        x[w + 2]
    );
    let ten = 10 * PER_PERIOD;
    for k in 0..trace.rows.len() - ten {
        let dy = trace.rows[k + ten].x[w + 1] - trace.rows[k].x[w + 1];
        assert!(dy.abs() < 1e-4 * fish.body().body_length, "{dy:e} at {k}");
    }
    // ⟨q̇_i²⟩ by the periodic trapezoid rule over the 100 periods' samples (all joints).
    let m = 100 * PER_PERIOD;
    assert!(trace.rows.len() >= m);
    let sum: f64 = trace.rows[..m]
        .iter()
        .map(|r| r.x[n..w].iter().map(|v| v * v).sum::<f64>())
        .sum::<f64>()
        / m as f64;
    let (c_v, _) = c_v_and_c_kappa(fish);
    let v_bar = x[w] / sim.time();
    assert!(
        (v_bar - c_v * sum).abs() < 1e-5 * v_bar,
        "{v_bar} vs {}",
        c_v * sum
    );
    // c_v = 0.032 was chosen for about a body length per second (docs/fish.md).
    assert!((v_bar - 1.0).abs() < 0.05, "{v_bar}");
}

/// AC-FI-3 (figs. 8.20-8.22): an offset b on every joint moves each cycle by b; κ is then
/// n c_kappa b at all times, so the head runs on a circle of radius 1/(n c_kappa |b|),
/// turning with the sign of c_kappa b.
#[test]
fn ac_fi_3_the_offset_turns_the_fish_on_a_circle() {
    let c = cycle();
    let h = c.period / 512.0;
    let base = run_fixed(&[], h, c.period, 30.0);
    for (b, c_kappa) in [(0.05, 1.0), (-0.05, 1.0), (0.05, -0.5)] {
        let set = [("offset", b), ("c_kappa", c_kappa)];
        let n = 8;
        let shifted = run_fixed(&set, h, c.period, 30.0);
        assert_eq!(shifted.rows.len(), base.rows.len());
        for (r, s) in shifted.rows.iter().zip(&base.rows) {
            for i in 0..n {
                assert!(
                    (r.x[i] - b - s.x[i]).abs() < 1e-9,
                    "b {b}: joint {i} at {}",
                    r.t
                );
                assert!((r.x[n + i] - s.x[n + i]).abs() < 1e-9);
            }
        }
        let (turn, sim) = run(&scenario(&set), c.period, 30.0);
        let w = 2 * n;
        let p: Vec<[f64; 2]> = turn.rows.iter().map(|r| [r.x[w], r.x[w + 1]]).collect();
        let k = p.len();
        // Three points a quarter and a half of the run apart (more than 50° of arc).
        let (centre, radius) = circle_through(p[0], p[k / 4], p[k / 2]).unwrap();
        let expected = 1.0 / (n as f64 * c_kappa * b).abs();
        assert!(
            (radius - expected).abs() < 1e-6 * expected,
            "{radius} vs {expected}"
        );
        for q in &p {
            let d = (q[0] - centre[0]).hypot(q[1] - centre[1]);
            assert!((d - expected).abs() < 1e-6 * expected, "{d}");
        }
        let psi = sim.state()[w + 2];
        assert_eq!(
            psi.signum(),
            (c_kappa * b).signum(),
            "b {b}, c_kappa {c_kappa}"
        );
        // 30 periods at about 1 m/s go round the circle more than once at R = 2.5 m.
        assert!(psi.abs() > 3.0, "{psi}");
    }
}

/// AC-FI-4: speed ε = 1.5 on all joints: the run is the reference at ε t (period T/ε, the
/// amplitude kept), and the mean speed ε² times the reference's (v = c_v Σ q̇²).
#[test]
fn ac_fi_4_the_speed_action_shortens_the_period_and_speeds_up_by_eps_squared() {
    let (c, eps) = (cycle(), 1.5);
    let (base, b) = run(&scenario(&[]), c.period, 12.0);
    let (fast, f) = run(&scenario(&[("speed", eps)]), c.period / eps, 12.0);
    let n = 8;
    // Sample k of the fast run is at k T/(64 ε), the reference's at k T/64; on fixed
    // steps, RK4 step k of the fast run (T/(512 ε)) is step k of the reference's (T/512).
    let h = c.period / 512.0;
    let slow_fixed = run_fixed(&[], h, c.period, 12.0);
    let fast_fixed = run_fixed(&[("speed", eps)], h / eps, c.period / eps, 12.0);
    assert_eq!(fast_fixed.rows.len(), slow_fixed.rows.len());
    for (r, s) in fast_fixed.rows.iter().zip(&slow_fixed.rows) {
        for i in 0..n {
            assert!((r.x[i] - s.x[i]).abs() < 1e-9, "joint {i} at {}", r.t);
            assert!((r.x[n + i] - eps * s.x[n + i]).abs() < 1e-9 * eps);
        }
    }
    // Period T/ε: the fast run one period T/ε later is where it was.
    for k in 0..fast.rows.len() - PER_PERIOD {
        let (r, s) = (&fast.rows[k + PER_PERIOD].x, &fast.rows[k].x);
        assert!((r[0] - s[0]).abs() < 1e-7, "{k}");
    }
    let amp = |t: &Trace| t.rows.iter().map(|r| r.x[0].abs()).fold(0.0, f64::max);
    assert!((amp(&fast) - amp(&base)).abs() < 1e-8);
    let w = 2 * n;
    let (v0, v1) = (b.state()[w] / b.time(), f.state()[w] / f.time());
    assert!((v1 / v0 - eps * eps).abs() < 1e-8, "{}", v1 / v0);
}

/// AC-FI-5: energy ε = 0.5: amplitude × ε, period kept, mean speed × ε², and the
/// curvature's ripple × ε (at lag 0.1, where Σ q_i does not cancel).
#[test]
fn ac_fi_5_the_energy_action_scales_the_swimming_intensity() {
    let (c, eps) = (cycle(), 0.5);
    let n = 8;
    for lag in [0.125, 0.1] {
        let (base, b) = run(&scenario(&[("lag", lag)]), c.period, 12.0);
        let (soft, e) = run(&scenario(&[("lag", lag), ("energy", eps)]), c.period, 12.0);
        let fish = e.system().as_fish().unwrap();
        let h = c.period / 512.0;
        let loud_fixed = run_fixed(&[("lag", lag)], h, c.period, 12.0);
        let soft_fixed = run_fixed(&[("lag", lag), ("energy", eps)], h, c.period, 12.0);
        for (r, s) in soft_fixed.rows.iter().zip(&loud_fixed.rows) {
            for i in 0..2 * n {
                assert!(
                    (r.x[i] - eps * s.x[i]).abs() < 1e-9 * eps,
                    "lag {lag}, {i} at {}",
                    r.t
                );
            }
        }
        let mut ripple = [(f64::MAX, f64::MIN); 2];
        for (r, s) in soft.rows.iter().zip(&base.rows) {
            for (m, x) in ripple.iter_mut().zip([&s.x, &r.x]) {
                let k = fish.speed_and_curvature(x).1;
                *m = (m.0.min(k), m.1.max(k));
            }
        }
        let [(lo0, hi0), (lo1, hi1)] = ripple;
        if lag == 0.1 {
            assert!(hi0 - lo0 > 0.1, "a ripple to scale: {}", hi0 - lo0);
            assert!(((hi1 - lo1) / (hi0 - lo0) - eps).abs() < 1e-8);
        } else {
            assert!(hi0 - lo0 < 1e-9, "straight at lag 1/8: {}", hi0 - lo0);
            let w = 2 * n;
            let (v0, v1) = (b.state()[w] / b.time(), e.state()[w] / e.time());
            assert!((v1 / v0 - eps * eps).abs() < 1e-8, "{}", v1 / v0);
        }
        // Period kept: a period later the soft run is where it was.
        for k in 0..soft.rows.len() - PER_PERIOD {
            assert!((soft.rows[k + PER_PERIOD].x[0] - soft.rows[k].x[0]).abs() < 1e-7);
        }
    }
}

/// AC-FI-6: the lag changed from 1/8 to 1/16 while swimming, by a live change of the
/// parameter and by Fish::relag on the state: afterwards q_i(t) = q_0(t - i T/16).
#[test]
fn ac_fi_6_a_lag_changed_at_run_time_moves_each_joint_along_its_cycle() {
    let c = cycle();
    let s = scenario(&[]);
    let mut sim = s.simulation().unwrap();
    let t_change = 9.61 * c.period;
    assert!(sim.run_until(t_change, &mut ()).is_none());
    let mut to = s.params.clone();
    to.set("lag", 1.0 / 16.0).unwrap();
    let live = live_change(ModelKind::Fish, &s.params, &to, None, &sim).unwrap();
    // The same by hand: relag the state, a fish of lag 1/16 from there.
    let mut x = sim.state().to_vec();
    sim.system()
        .as_fish()
        .unwrap()
        .relag(&mut x, 1.0 / 16.0)
        .unwrap();
    assert_eq!(live.state(), &x[..], "live_change is Fish::relag");
    let model = ModelKind::Fish.build(&to).unwrap();
    let by_hand = Simulation::new_at(model, t_change, 0, &x, tight()).unwrap();
    for mut sim in [live, by_hand] {
        let mut trace = Trace::sampled(&sim, c.period / PER_PERIOD as f64);
        assert!(
            sim.run_until(t_change + 12.0 * c.period, &mut trace)
                .is_none()
        );
        let (dq, dv) = shift_error(&trace, 8, 1.0 / 16.0);
        assert!(dq < 1e-6 && dv < 1e-6, "{dq:e} {dv:e}");
        // Not a full period of lags any more: the fish no longer swims straight.
        let fish = sim.system().as_fish().unwrap();
        let k = trace
            .rows
            .iter()
            .map(|r| fish.speed_and_curvature(&r.x).1.abs());
        assert!(k.fold(0.0, f64::max) > 0.1);
    }
}

/// SplitMix64 in [0, 1): a seeded, platform-independent start.
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / (u64::MAX as f64 + 1.0)
}

/// AC-FI-7 (fig. 3.8's property): joints at rest and random CPG states: every joint
/// reaches the one cycle, each at a phase of its own. Checked where each joint crosses
/// q = 0 rising (the cycle's section) in the last period: its other five states there
/// are the cycle's.
#[test]
fn ac_fi_7_random_cpg_starts_reach_the_one_cycle() {
    let c = cycle();
    let fish = Fish::from_params(&ModelKind::Fish.default_params()).unwrap();
    let n = fish.joints();
    for seed0 in [1u64, 2, 3] {
        let mut seed = seed0;
        let mut x = vec![0.0; fish.dim()];
        for v in x[fish.body().dim()..].iter_mut() {
            *v = 2.0 * uniform(&mut seed) - 1.0;
        }
        let mut sim = Simulation::new(&fish, 0, &x, tight()).unwrap();
        let periods = 40.0;
        assert!(sim.run_until(periods * c.period, &mut ()).is_none());
        // One more period, densely (T/4096), to find each joint's crossing.
        let dt = c.period / 4096.0;
        let mut trace = Trace::sampled(&sim, dt);
        assert!(
            sim.run_until((periods + 1.0) * c.period, &mut trace)
                .is_none()
        );
        let mut phases = Vec::new();
        for i in 0..n {
            let k = trace
                .rows
                .windows(2)
                .position(|w| w[0].x[i] < 0.0 && w[1].x[i] >= 0.0)
                .expect("a crossing each period");
            let (a, b) = (
                fish.joint_state(&trace.rows[k].x, i),
                fish.joint_state(&trace.rows[k + 1].x, i),
            );
            // Linear interpolation to q = 0: good to (dt)² ≈ 2e-8 s² times the curvature.
            let f = -a[0] / (b[0] - a[0]);
            for j in 1..6 {
                let at = a[j] + f * (b[j] - a[j]);
                assert!(
                    (at - c.state[j]).abs() < 1e-4,
                    "seed {seed0}, joint {i}, state {j}"
                );
            }
            phases.push(((trace.rows[k].t + f * dt) / c.period).rem_euclid(1.0));
        }
        // The phases are the starts', not the cycle's: they differ between joints.
        let spread = phases
            .iter()
            .fold(0.0f64, |m, p| m.max((p - phases[0]).abs()));
        assert!(spread > 0.01, "seed {seed0}: {phases:?}");
    }
}

/// Bad parameters are errors that name the key and its range, whether they fail the
/// table's range (set) or the model's own checks (build).
#[test]
fn bad_parameters_name_the_key_and_the_range() {
    let kind = ModelKind::Fish;
    let cases: [(&str, f64, &str); 9] = [
        ("joints", 1.0, "[2, 32]"),
        ("joints", 33.0, "[2, 32]"),
        ("joints", 2.5, "a whole number in [2, 32]"),
        ("stiffness", 0.0, "(0, 10000]"),
        ("stiffness", -1.0, "stiffness"),
        ("lag", 1.0, "[0, 1)"),
        ("lag", -0.1, "[0, 1"),
        ("drag_axial", -0.5, "drag_axial"),
        ("drag_lateral", -1.0, "drag_lateral"),
    ];
    for (key, value, range) in cases {
        let mut p = kind.default_params();
        let e = match p.set(key, value) {
            Err(e) => e.to_string(),
            Ok(()) => kind.build(&p).err().expect("an error").to_string(),
        };
        assert!(e.contains(key) && e.contains(range), "{key} = {value}: {e}");
        let mut s = Scenario::builtin("fish").unwrap();
        let e = s
            .set(&format!("{key}={value}"))
            .and_then(|_| s.simulation().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "scenario: {key} = {value}: {e}");
    }
    assert_eq!(moit::models::fish::MAX_JOINTS, 32);
    // The largest fish builds and swims (no 16-input ceiling in the composition).
    let mut p = kind.default_params();
    p.set("joints", 32.0).unwrap();
    let model = kind.build(&p).unwrap();
    assert_eq!(model.dim(), 32 * 6 + 3);
    let x0 = model.as_fish().unwrap().start_state().unwrap();
    let mut sim =
        moit::sim::Simulation::new(model, 0, &x0, moit::sim::SimOptions::default()).unwrap();
    sim.run_until(2.0, &mut ());
    assert!(sim.outcome().is_none() || sim.time() >= 2.0);
    assert!(
        sim.state()[2 * 32] > 1.0,
        "32 joints swim forward: x = {}",
        sim.state()[64]
    );
}

/// Networks whose links feed the cells back far beyond their own inhibition: a run ends
/// with an outcome (the body's "diverged" escape if a joint passes ±π) and no row is
/// non-finite. (No weight tried, ±3 to ±300 with no phase bias, made it diverge.)
#[test]
fn a_diverging_network_ends_with_an_outcome_not_nan_rows() {
    let p = ModelKind::Fish.default_params();
    let reference = Fish::from_params(&p).unwrap();
    let body: FishBody = reference.body().clone();
    let cell = Matsuoka::from_params(&p);
    let omega = 2.0 * std::f64::consts::PI / cycle().period;
    // Every cell driven by every other one's output with weight w: the runs that end,
    // for weights from weak to far beyond the cells' own inhibition.
    let mut ended = Vec::new();
    for w in [-3.0, 3.0, -30.0, 30.0, -300.0, 300.0] {
        let network = Network::uniform(cell, 8)
            .unwrap()
            .with_links(8, |i, j| if i == j { (0.0, 0.0) } else { (w, 0.0) }, omega)
            .unwrap();
        let fish = Fish::with_network(body.clone(), network, 0.125).unwrap();
        let x0 = fish.start_state().unwrap();
        let mut sim = Simulation::new(&fish, 0, &x0, SimOptions::default()).unwrap();
        let mut trace = Trace::every_step(&sim);
        let outcome = sim.run(&mut trace);
        eprintln!("w {w}: {outcome}");
        match &outcome {
            Outcome::Terminated { .. } => {
                assert_eq!(outcome.code(), "escape");
                assert!(outcome.to_string().contains("diverged"), "{outcome}");
                ended.push(w);
            }
            Outcome::Failed { .. } => ended.push(w),
            _ => {}
        }
        for r in &trace.rows {
            assert!(
                r.x.iter().all(|v| v.is_finite()),
                "w {w}: a non-finite row at {}",
                r.t
            );
            assert!(
                r.x[..8].iter().all(|q| q.abs() <= DIVERGED + 1.0),
                "{:?}",
                &r.x[..8]
            );
        }
    }
    // Measured: none of these ends (every run reaches t_max with bounded cells: the
    // Matsuoka cells saturate rather than blow up); the guarantee checked is that a run
    // ends with an outcome and finite rows whichever way the coupling goes.
    eprintln!("ended: {ended:?}");
}

/// A joint kicked past half a turn (60 rad/s more on joint 3: about 9.5 rad of swing on
/// the 1 Hz spring) ends the run as the body's "diverged" escape within its first
/// quarter swing, with every row finite: the escape the networks above never reach.
#[test]
fn a_joint_kicked_past_half_a_turn_ends_the_run_as_diverged() {
    let fish = Fish::from_params(&ModelKind::Fish.default_params()).unwrap();
    let mut x0 = fish.start_state().unwrap();
    x0[8 + 3] += 60.0;
    let mut sim = Simulation::new(&fish, 0, &x0, SimOptions::default()).unwrap();
    let mut trace = Trace::every_step(&sim);
    let outcome = sim.run(&mut trace);
    assert_eq!(outcome.code(), "escape", "{outcome}");
    assert!(
        outcome.to_string().contains("diverged: joint 3"),
        "{outcome}"
    );
    assert!(
        sim.time() > 0.0 && sim.time() < 0.25,
        "ended at {} s",
        sim.time()
    );
    let q3 = sim.state()[3];
    assert!((DIVERGED..DIVERGED + 0.5).contains(&q3.abs()), "q3 {q3}");
    for r in &trace.rows {
        assert!(
            r.x.iter().all(|v| v.is_finite()),
            "a non-finite row at {}",
            r.t
        );
    }
}

// The water world (`world = water`, resistive-force drag): the same time-shift chain
// swims, the joints are the kinematic fish's (the water does not load them), and the speed
// action multiplies the speed by eps exactly (Stokes flow), not eps^2.

/// Mean speed of the fish of `sets` in water over 6 periods, and its joint 3 at the end.
fn water_swim(sets: &[&str]) -> (f64, f64) {
    let mut s = moit::scenario::Scenario::builtin("fish").unwrap();
    s.set("world=water").unwrap();
    for a in sets {
        s.set(a).unwrap();
    }
    let speed = s.params.get("speed");
    let period = 0.621571 / speed;
    let mut sim = s.simulation().unwrap();
    let n = 6 * 128;
    let mut v = 0.0;
    for k in 1..=n {
        sim.run_until(k as f64 * 6.0 * period / n as f64, &mut ());
        v += sim
            .system()
            .as_fish()
            .unwrap()
            .speed_and_curvature(sim.state())
            .0;
    }
    (v / n as f64, sim.state()[3])
}

#[test]
fn in_water_the_chain_swims_and_the_speed_action_scales_speed_by_eps() {
    let (v, q3) = water_swim(&[]);
    assert!(v > 0.05 && v < 0.3, "mean speed in water {v} m/s");
    let (fast, _) = water_swim(&["speed=1.5"]);
    assert!((fast / v - 1.5).abs() < 1e-4, "speed ratio {}", fast / v);
    // The joints do not feel the world: joint 3 after 6 periods as in the kinematic world.
    let mut s = moit::scenario::Scenario::builtin("fish").unwrap();
    let mut sim = s.simulation().unwrap();
    sim.run_until(6.0 * 0.621571, &mut ());
    assert!(
        (sim.state()[3] - q3).abs() < 1e-7,
        "{} vs {q3}",
        sim.state()[3]
    );
    // The offset turns it (clockwise for b > 0: the physical sign, docs/fish.md).
    s.set("world=water").unwrap();
    s.set("offset=0.05").unwrap();
    let mut sim = s.simulation().unwrap();
    sim.run_until(5.0, &mut ());
    let psi = sim.state()[2 * 8 + 2];
    assert!(
        psi < -0.2,
        "heading after 5 s in water at offset 0.05: {psi}"
    );
}
