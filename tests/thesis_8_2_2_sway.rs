//! Thesis 8.2.2, eq. 8.2: lateral sway. Walking on a plane tilted by the sway angle α,
//! gravity in the sagittal plane is `g cos α` (`N' = cos α N`), which is the speed action
//! with ε² = cos α; the compensating speed action cancels it for any α(t); a PD-stabilised
//! coronal pendulum with the 3-D clearance makes the early heel collisions of fig. 8.8.
//! SPEC-CH5-7-8.md §3.2, AC-SY-1..3.

use moit::hybrid::HybridSystem;
use moit::models::out_of_plane::measure::walk;
use moit::models::out_of_plane::{SwayMotion, Swayed, cycle_options, find_limit_cycle};
use moit::models::{Model, ModelKind};
use moit::params::Params;
use moit::scenario::Scenario;
use moit::sim::Simulation;

fn with(name: &str, set: &[(&str, f64)]) -> (Box<dyn Model>, Params) {
    let mut p = Scenario::builtin(name).unwrap().params;
    for (k, v) in set {
        p.set(k, *v).unwrap();
    }
    (ModelKind::from_name(name).unwrap().build(&p).unwrap(), p)
}

fn cycle_of(name: &str, set: &[(&str, f64)]) -> moit::models::out_of_plane::LimitCycle {
    let (m, p) = with(name, set);
    let (mode, x) = ModelKind::from_name(name).unwrap().default_initial(&p);
    find_limit_cycle(m.as_ref(), mode, &x, "sway").unwrap()
}

/// The largest difference of the first `n` components of two runs sampled every 0.05 s.
fn trajectory_gap(
    a: &dyn Model,
    b: &dyn Model,
    mode: usize,
    xa: &[f64],
    xb: &[f64],
    n: usize,
    t_end: f64,
) -> f64 {
    let mut sa = Simulation::new(a, mode, xa, cycle_options()).unwrap();
    let mut sb = Simulation::new(b, mode, xb, cycle_options()).unwrap();
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    while t < t_end {
        t += 0.05;
        assert!(sa.run_until(t, &mut ()).is_none() && sb.run_until(t, &mut ()).is_none());
        for i in 0..n {
            worst = worst.max((sa.state()[i] - sb.state()[i]).abs());
        }
    }
    worst
}

/// AC-SY-1: a constant sway of 0.2 rad lengthens the period by 1/sqrt(cos 0.2) =
/// 1.01012 and leaves the step length and the multipliers (gravity's time scaling is a
/// symmetry of the passive walker: its strikes do not see g).
#[test]
fn ac_sy_1_constant_sway_scales_the_period_only() {
    let plain = cycle_of("kneed-walker", &[]);
    let swayed = cycle_of("kneed-walker", &[("sway", 0.2)]);
    let ratio = swayed.period / plain.period;
    let expected = 1.0 / 0.2f64.cos().sqrt();
    eprintln!(
        "AC-SY-1 kneed walker: period {:.6} -> {:.6}, ratio {ratio:.8} (1/sqrt(cos 0.2) = {expected:.8})",
        plain.period, swayed.period
    );
    assert!((ratio - expected).abs() < 1e-6, "{ratio} vs {expected}");
    assert!((expected - 1.01012).abs() < 1e-5);
    let (a, b) = (plain.step_length.unwrap(), swayed.step_length.unwrap());
    assert!((a - b).abs() < 1e-9, "step {a} vs {b}");
    let mods = |c: &moit::models::out_of_plane::LimitCycle| {
        let mut m: Vec<f64> = c.multipliers.iter().map(|(x, y)| x.hypot(*y)).collect();
        m.sort_by(f64::total_cmp);
        m
    };
    for (x, y) in mods(&plain).iter().zip(mods(&swayed)) {
        assert!((x - y).abs() < 1e-6, "{x} vs {y}");
    }
    // The entrained walker: its CPG keeps its own clock, so the period does not scale.
    let plain = cycle_of("kneed-walker-cpg", &[]);
    let swayed = cycle_of("kneed-walker-cpg", &[("sway", 0.2)]);
    let r = swayed.period / plain.period;
    eprintln!(
        "AC-SY-1 kneed-walker-cpg: period {:.6} -> {:.6}, ratio {r:.6} (passive {expected:.6}): the CPG's difference {:+.2e}; |λ|max {:.4} -> {:.4}",
        plain.period,
        swayed.period,
        r - expected,
        plain
            .multipliers
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max),
        swayed
            .multipliers
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
    );
    assert!(r > 0.99 && r < expected + 1e-3);
}

/// Which speed action the sway is: ε² = cos α (the flow `M q̈ + C q̇ + ε² N = 0` of
/// u = (1 − ε²) N), not the printed ε² − 1 = cos α (l.2378), which at α = 0 would already
/// be ε = sqrt 2, a walker 41% faster on level... on no sway at all.
#[test]
fn the_sway_is_the_speed_action_with_eps_squared_cos_alpha() {
    let alpha: f64 = 0.2;
    let (swayed, p) = with("kneed-walker", &[("sway", alpha)]);
    let (mode, x) = ModelKind::KneedWalker.default_initial(&p);
    let (flow, _) = with("kneed-walker", &[("speed", alpha.cos().sqrt())]);
    let gap = trajectory_gap(swayed.as_ref(), flow.as_ref(), mode, &x, &x, 6, 3.0);
    eprintln!("sway 0.2 vs speed sqrt(cos 0.2): {gap:.2e}");
    assert!(gap < 1e-9, "{gap}");
    // The printed relation's ε = sqrt(1 + cos α) is another walker altogether.
    let (thesis, _) = with("kneed-walker", &[("speed", (1.0 + alpha.cos()).sqrt())]);
    let gap = trajectory_gap(swayed.as_ref(), thesis.as_ref(), mode, &x, &x, 6, 0.2);
    eprintln!("sway 0.2 vs speed sqrt(1 + cos 0.2) over 0.2 s: {gap:.2e}");
    assert!(gap > 1e-2, "{gap}");
}

/// AC-SY-2: with the compensation, a sway α(t) = 0.15 sin(π t / T_step) (one sway cycle
/// per two steps, reset at each strike) leaves the walker's trajectory as unswayed (1e-9).
#[test]
fn ac_sy_2_the_compensation_is_exact_for_a_moving_sway() {
    let (plain, p) = with("kneed-walker", &[]);
    let (mode, x) = ModelKind::KneedWalker.default_initial(&p);
    let (comp, pc) = with(
        "kneed-walker",
        &[("sway", 0.15), ("sway_mode", 1.0), ("sway_comp", 1.0)],
    );
    let (_, xc) = ModelKind::KneedWalker.default_initial(&pc);
    assert_eq!(xc.len(), x.len() + 2);
    assert_eq!(comp.state_name(x.len()), "sway_clock");
    let gap = trajectory_gap(plain.as_ref(), comp.as_ref(), mode, &x, &xc, 8, 5.0);
    eprintln!("AC-SY-2: compensated sine sway vs unswayed: {gap:.2e}");
    assert!(gap < 1e-9, "{gap}");
    // The sway really moves, and without the compensation it changes the gait.
    let mut sim = Simulation::new(comp.as_ref(), mode, &xc, cycle_options()).unwrap();
    sim.run_until(0.3, &mut ());
    let a = comp.sway_angle(sim.mode(), sim.state());
    assert!(a.abs() > 0.05, "{a}");
    let (free, pf) = with("kneed-walker", &[("sway", 0.15), ("sway_mode", 1.0)]);
    let (_, xf) = ModelKind::KneedWalker.default_initial(&pf);
    let mut sa = Simulation::new(plain.as_ref(), mode, &x, cycle_options()).unwrap();
    let mut sb = Simulation::new(free.as_ref(), mode, &xf, cycle_options()).unwrap();
    sa.run_until(2.0, &mut ());
    sb.run_until(2.0, &mut ());
    assert!((sa.state()[0] - sb.state()[0]).abs() > 1e-4);
}

/// AC-SY-3 (figs. 8.7, 8.8; report): the PD sway α0 = 0.05 with the 3-D clearance walks
/// at least 100 steps; the return map per step is reported, and whether alternate steps
/// differ by more than 1e-3 (the cycle "split in two").
#[test]
fn ac_sy_3_pd_sway_with_clearance_walks_and_its_return_map_is_reported() {
    let set = [("sway", 0.05), ("sway_mode", 2.0), ("sway_clearance", 1.0)];
    let (m, p) = with("kneed-walker", &set);
    let (mode, x) = ModelKind::KneedWalker.default_initial(&p);
    let (steps, ok) = walk(m.as_ref(), mode, &x, 110, 3.0, cycle_options()).unwrap();
    assert!(ok, "fell after {} steps", steps.len());
    let q1: Vec<f64> = steps.iter().map(|s| s.state[3]).collect();
    let tail = &q1[q1.len() - 10..];
    eprintln!("AC-SY-3 q1_dot after the last 10 strikes: {tail:.6?}");
    let split = (0..tail.len() - 2)
        .map(|i| (tail[i] - tail[i + 1]).abs())
        .fold(0.0, f64::max);
    let period2 = (0..tail.len() - 2)
        .map(|i| (tail[i] - tail[i + 2]).abs())
        .fold(0.0, f64::max);
    eprintln!("alternate steps differ by {split:.2e}; steps two apart by {period2:.2e}");
    // The sway stays near its reference and the pendulum is held.
    let a = steps.last().map(|s| m.sway_angle(1, &s.state)).unwrap();
    assert!(a.abs() < 0.2, "{a}");
}

/// The errors: k_p <= g/h, a sway of a walker without a potential, |α| >= π/2.
#[test]
fn bad_sway_is_an_error_naming_the_key() {
    let mut p = Scenario::builtin("kneed-walker").unwrap().params;
    p.set("sway", 0.05).unwrap();
    p.set("sway_mode", 2.0).unwrap();
    p.set("sway_kp", 5.0).unwrap();
    let err = ModelKind::KneedWalker
        .build(&p)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("params.sway_kp") && err.contains("g/h"),
        "{err}"
    );
    let mut p = ModelKind::SimplestWalker.default_params();
    p.set("sway", 0.1).unwrap();
    let err = ModelKind::SimplestWalker
        .build(&p)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(err.contains("params.sway"), "{err}");
    let kw = ModelKind::KneedWalker
        .build(&ModelKind::KneedWalker.default_params())
        .unwrap();
    let err = Swayed::new(kw, SwayMotion::Constant(1.6), false, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("params.sway") && err.contains("pi/2"), "{err}");
}

/// The `[sway]` table of a scenario maps onto the `sway*` parameters; its errors name
/// `sway.KEY`; the shipped `kneed-walker-sway` scenario sways with the PD and clearance.
#[test]
fn the_sway_table_of_a_scenario() {
    let s = Scenario::builtin("kneed-walker-sway").unwrap();
    assert_eq!(s.params.get("sway_mode"), 2.0);
    assert_eq!(s.params.get("sway"), 0.05);
    assert_eq!(s.params.get("sway_clearance"), 1.0);
    let m = s.build().unwrap();
    assert_eq!(m.state_name(8), "sway");
    assert_eq!(s.initial.len(), 11);
    let again = Scenario::from_toml_str(&s.to_toml(), "again").unwrap();
    assert_eq!(again.params, s.params);
    let head = "model = 'kneed-walker'\n[sway]\n";
    let err = |body: &str| {
        Scenario::from_toml_str(&format!("{head}{body}"), "t")
            .unwrap_err()
            .to_string()
    };
    let e = err("mode = 'wobble'\n");
    assert!(
        e.contains("sway.mode") && e.contains("constant, sine, pd"),
        "{e}"
    );
    let e = err("alpha0 = 2.0\n");
    assert!(e.contains("sway.alpha0") && e.contains("1.5"), "{e}");
    let e = err("kp = 1.0\nmode = 'pd'\nalpha0 = 0.05\n");
    assert!(e.contains("params.sway_kp"), "{e}");
    let e = err("wobble = 1\n");
    assert!(e.contains("wobble"), "{e}");
    let e = Scenario::from_toml_str(
        "model = 'kneed-walker'\n[params]\nsway = 0.1\n[sway]\nalpha0 = 0.1\n",
        "t",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sway.alpha0") && e.contains("once"), "{e}");
    let e = Scenario::from_toml_str("model = 'mass-spring'\n[sway]\nalpha0 = 0.1\n", "t")
        .unwrap_err()
        .to_string();
    assert!(e.contains("sway.alpha0") && e.contains("walk"), "{e}");
}

/// The compass gait sways too (its two coordinates take forces): a constant sway scales
/// its period by 1/sqrt(cos α) and keeps its step.
#[test]
fn the_compass_gait_sways_by_the_same_law() {
    let a = cycle_of("compass-gait", &[]);
    let b = cycle_of("compass-gait", &[("sway", 0.3)]);
    let ratio = b.period / a.period;
    assert!((ratio - 1.0 / 0.3f64.cos().sqrt()).abs() < 1e-6, "{ratio}");
    assert!((a.step_length.unwrap() - b.step_length.unwrap()).abs() < 1e-9);
}
