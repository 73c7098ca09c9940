//! Thesis 6.2.1 (fig. 6.5-6.19): the kneed walker with a Matsuoka CPG at the hip
//! (`u_i = h_i (q1 - q2)`, hip torque `D u_o`, `D = [1, -1, 0]`).
//!
//! - on the 0.0504 rad slope the entrained gait is close to the passive one (fig. 6.5-6.8);
//! - on level ground the passive walker's steps shrink until it falls (fig. 6.9), the
//!   entrained walker settles on a smaller stable cycle (fig. 6.10, 6.11);
//! - a push and a pull are recovered (fig. 6.12-6.15), and so are a big and a small first
//!   step (fig. 6.16-6.19).
//!
//! Parameters: `scenarios/kneed-walker-cpg.toml` (the model's defaults; how they were
//! found: `moit::models::walker_cpg`'s docs). Every cycle is a fixed point of the step
//! map just after heel strike on the walker's angles and rates and the CPG's state (10
//! free coordinates; the strike's constraints leave three trivial multipliers 0).

use moit::analysis::{FixedPoint, NewtonOptions, PoincareMap};
use moit::game::Character;
use moit::integrate::Method;
use moit::models::push;
use moit::models::walker_cpg::STEP_MAP_FREE;
use moit::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;
use moit::sim::{EventLog, SimOptions, Simulation};

/// The passive cycle on the 0.0504 rad slope (tests/kneed_walker.rs, moit's Newton).
const PASSIVE_PERIOD: f64 = 0.564328;
const PASSIVE_STEP: f64 = 0.472657;
const PASSIVE_MAX_MULTIPLIER: f64 = 0.655;

fn opts() -> SimOptions {
    SimOptions {
        t_max: 5.0,
        ..SimOptions::with_method(Method::dop853(1e-10))
    }
}

fn newton() -> NewtonOptions {
    NewtonOptions {
        tol: 1e-9,
        ..NewtonOptions::default()
    }
}

/// The model of `scenarios/kneed-walker-cpg.toml` on a slope.
fn model(slope: f64) -> KneedWalkerCpg {
    let s = Scenario::builtin("kneed-walker-cpg").unwrap();
    assert_eq!(s.model, ModelKind::KneedWalkerCpg);
    assert_eq!(
        s.params,
        ModelKind::KneedWalkerCpg.default_params(),
        "the file holds the defaults"
    );
    let mut p = s.params;
    p.set("slope", slope).unwrap();
    KneedWalkerCpg::from_params(&p)
}

fn map(m: &KneedWalkerCpg) -> PoincareMap<&KneedWalkerCpg> {
    let (_, x0) = m.default_initial();
    m.step_map(&x0, opts()).unwrap()
}

fn free(x: &[f64]) -> Vec<f64> {
    STEP_MAP_FREE.iter().map(|&i| x[i]).collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// The passive walker's post-strike state placed on the slope, with the CPG at `z`.
fn passive_start(m: &KneedWalkerCpg, z: &[f64; 4]) -> Vec<f64> {
    let p = KneedWalker::PASSIVE_FIXED_POINT;
    free(&m.post_heel_strike_state(p[0], p[3], p[4], z))
}

/// Returns from `y` until within `tol` of `fp` (`Ok(steps)`), a fall (`Err`), or
/// `max` returns; the step lengths on the way.
fn recover(
    map: &PoincareMap<&KneedWalkerCpg>,
    y0: &[f64],
    fp: &[f64],
    tol: f64,
    max: usize,
) -> (Result<usize, String>, Vec<f64>) {
    let mut y = y0.to_vec();
    let mut steps = Vec::new();
    for k in 0..max {
        match map.apply(&y) {
            Ok(r) => {
                steps.push(r.x[6]);
                y = r.y;
            }
            Err(e) => return (Err(e.to_string()), steps),
        }
        if dist(&y, fp) < tol {
            return (Ok(k + 1), steps);
        }
    }
    (Err(format!("not within {tol} after {max} steps")), steps)
}

fn cycle(m: &KneedWalkerCpg, guess: &[f64]) -> (FixedPoint, f64) {
    let map = map(m);
    let fp = map.fixed_point(guess, &newton()).unwrap();
    let step = map.apply(&fp.y).unwrap().x[6];
    (fp, step)
}

fn multipliers_text(fp: &FixedPoint) -> String {
    fp.multipliers
        .iter()
        .take(4)
        .map(|(re, im)| format!("{re:.4}{im:+.4}i"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn fig_6_5_to_6_8_on_the_slope_the_entrained_gait_is_close_to_the_passive_one() {
    let m = model(0.0504);
    let (fp, step) = cycle(&m, &KneedWalkerCpg::SLOPE_FIXED_POINT);
    assert!(dist(&fp.y, &KneedWalkerCpg::SLOPE_FIXED_POINT) < 1e-7);
    let (t, v) = (fp.period, step / fp.period);
    let v_passive = PASSIVE_STEP / PASSIVE_PERIOD;
    println!(
        "slope 0.0504   period    step      speed    |mult| max\n\
         passive        {PASSIVE_PERIOD:.5}  {PASSIVE_STEP:.5}  {v_passive:.5}  {PASSIVE_MAX_MULTIPLIER:.3}\n\
         entrained      {t:.5}  {step:.5}  {v:.5}  {:.3}  ({})\n\
         difference     {:+.2}%    {:+.2}%    {:+.2}%",
        fp.max_abs_multiplier(),
        multipliers_text(&fp),
        100.0 * (t / PASSIVE_PERIOD - 1.0),
        100.0 * (step / PASSIVE_STEP - 1.0),
        100.0 * (v / v_passive - 1.0),
    );
    // Close to the passive gait (thesis: "quite similar"): within 3% in period, 4% in step
    // length, 1% in speed. (The thesis sees a slightly longer, faster step; here the step
    // is 3.8% shorter and quicker, the speed 0.9% lower.)
    assert!((t / PASSIVE_PERIOD - 1.0).abs() < 0.035, "period {t}");
    assert!((step / PASSIVE_STEP - 1.0).abs() < 0.045, "step {step}");
    assert!((v / v_passive - 1.0).abs() < 0.015, "speed {v}");
    // ... but more stable than the passive gait.
    assert!(fp.max_abs_multiplier() < PASSIVE_MAX_MULTIPLIER - 0.1);
    // The trivial multipliers of the strike's constraints (and the CPG's fast direction).
    assert!(
        fp.multipliers[7..]
            .iter()
            .all(|(re, im)| re.hypot(*im) < 1e-6)
    );
    // Started on the passive cycle with the CPG at rest-ish, it entrains within a few steps.
    let (got, _) = recover(
        &map(&m),
        &passive_start(&m, &[0.0, 0.0, 0.5, 0.0]),
        &fp.y,
        1e-3,
        40,
    );
    let n = got.unwrap();
    println!("from the passive cycle, within 1e-3 of the entrained one after {n} steps");
    assert!(n <= 20, "{n}");
}

#[test]
fn fig_6_9_on_level_ground_the_passive_walker_falls_and_the_entrained_one_walks_on() {
    // The passive walker started on its 0.0504 rad cycle, on level ground: every step is
    // shorter than the one before until it falls (thesis fig. 6.9: "stop or fall over").
    let w = KneedWalker {
        slope: 0.0,
        ..KneedWalker::default()
    };
    let p = KneedWalker::PASSIVE_FIXED_POINT;
    let x0 = w.post_heel_strike_state(p[0], p[3], p[4]);
    let pmap = w.step_map(&x0, opts()).unwrap();
    let mut y = x0[..6].to_vec();
    let mut steps = Vec::new();
    let fell = loop {
        match pmap.apply(&y) {
            Ok(r) => {
                steps.push(r.x[6]);
                y = r.y;
            }
            Err(e) => break e,
        }
        assert!(
            steps.len() < 30,
            "the passive walker keeps walking: {steps:?}"
        );
    };
    println!(
        "passive on level ground: steps {:?}, then {fell}",
        steps.iter().map(|s| format!("{s:.3}")).collect::<Vec<_>>()
    );
    assert!(fell.is_fall(), "{fell}");
    assert!(steps.windows(2).all(|s| s[1] < s[0]), "{steps:?}");

    // The entrained walker from the same start (CPG with neuron 2 active) settles on a
    // stable cycle with a smaller step (fig. 6.10, 6.11).
    let m = model(0.0);
    let (fp, step) = cycle(&m, &KneedWalkerCpg::LEVEL_FIXED_POINT);
    assert!(dist(&fp.y, &KneedWalkerCpg::LEVEL_FIXED_POINT) < 1e-7);
    let (_, slope_step) = cycle(&model(0.0504), &KneedWalkerCpg::SLOPE_FIXED_POINT);
    let (got, entrained_steps) = recover(
        &map(&m),
        &passive_start(&m, &[0.0, 0.0, 0.5, 0.0]),
        &fp.y,
        1e-3,
        120,
    );
    let n = got.unwrap();
    println!(
        "entrained on level ground: period {:.5} s, step {step:.5} m, speed {:.5} m/s, \
         |mult| max {:.4} ({}); from the passive start within 1e-3 after {n} steps \
         (first steps {:?})",
        fp.period,
        step / fp.period,
        fp.max_abs_multiplier(),
        multipliers_text(&fp),
        entrained_steps[..8]
            .iter()
            .map(|s| format!("{s:.3}"))
            .collect::<Vec<_>>()
    );
    assert!(fp.is_stable());
    assert!((fp.max_abs_multiplier() - 0.8755).abs() < 0.005);
    assert!((fp.period - 0.50596).abs() < 1e-3, "{}", fp.period);
    assert!((step - 0.14015).abs() < 1e-3, "{step}");
    // A smaller step than on the slope (thesis: "u_o is limited to small, leading to a
    // small step size").
    assert!(step < 0.35 * slope_step, "{step} vs {slope_step}");
    assert!(n <= 80, "{n}");
}

/// Steps to recover from `dv` added to `q̇1` just after a heel strike on the level
/// cycle; an error if the walker falls or has not recovered in 200 steps.
fn recover_from(dv: f64) -> (Result<usize, String>, Vec<f64>) {
    let m = model(0.0);
    let fp = KneedWalkerCpg::LEVEL_FIXED_POINT;
    let mut y = fp.to_vec();
    y[3] += dv;
    recover(&map(&m), &y, &fp, 1e-3, 200)
}

/// Largest `|dv|` (in `sign` direction) recovered, by bisection to 0.005 rad/s.
fn largest_recovered(sign: f64) -> f64 {
    let (mut ok, mut bad) = (0.0, 0.6);
    while bad - ok > 0.005 {
        let mid = 0.5 * (ok + bad);
        if recover_from(sign * mid).0.is_ok() {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    ok
}

#[test]
fn fig_6_12_to_6_15_a_push_and_a_pull_are_recovered() {
    // A push forward speeds the stance leg's rotation (q̇1 = -0.393 rad/s on the cycle):
    // Δq̇1 = -0.1 rad/s (25%) just after a heel strike; a pull Δq̇1 = +0.04 rad/s (10%).
    let fp = KneedWalkerCpg::LEVEL_FIXED_POINT;
    let cycle_step = 0.14015;
    let (push_steps, pushed) = recover_from(-0.1);
    let (pull_steps, pulled) = recover_from(0.04);
    let (push_steps, pull_steps) = (push_steps.unwrap(), pull_steps.unwrap());
    let show = |s: &[f64]| s[..5].iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>();
    println!(
        "push dq1 = -0.1: {push_steps} steps to 1e-3, steps {:?}\n\
         pull dq1 = +0.04: {pull_steps} steps to 1e-3, steps {:?}",
        show(&pushed),
        show(&pulled)
    );
    // Pushed, it takes a bigger step; pulled, a smaller one (thesis 6.2.1).
    assert!(pushed[0] > cycle_step + 0.01, "{pushed:?}");
    assert!(pulled[0] < cycle_step - 0.005, "{pulled:?}");
    // Recovered: the dominant multiplier 0.876 sets the pace (ln(1e-3/Δ)/ln 0.876).
    assert!(push_steps <= 45, "{push_steps}");
    assert!(pull_steps <= 45, "{pull_steps}");
    let (max_push, max_pull) = (largest_recovered(-1.0), largest_recovered(1.0));
    println!("largest recovered: push dq1 = -{max_push:.3} rad/s, pull dq1 = +{max_pull:.3} rad/s");
    assert!(max_push >= 0.18, "{max_push}");
    assert!(max_pull >= 0.045, "{max_pull}");

    // The same push through the core API on a running simulation ...
    let m = model(0.0);
    let (mode, x0) = m.default_initial();
    let mut sim = Simulation::new(&m, mode, &x0, opts()).unwrap();
    push(&mut sim, &[-0.1, 0.0, 0.0]).unwrap();
    sim.run_to_event(5.0, &mut EventLog::default(), KneedWalker::is_heel_strike)
        .unwrap();
    let mut y = fp.to_vec();
    y[3] -= 0.1;
    let r = map(&m).apply(&y).unwrap();
    assert!(dist(&free(sim.state()), &r.y) < 1e-8);
    // ... and through the game's character (fixed RK4 substep), which walks on.
    let mut c = Character::new(&Scenario::builtin("kneed-walker-cpg").unwrap(), 1e-3).unwrap();
    c.push(&[-0.1, 0.0, 0.0]).unwrap();
    for _ in 0..600 {
        assert!(c.step(1.0 / 60.0).is_none(), "{:?}", c.outcome());
    }
}

#[test]
fn fig_6_16_to_6_19_a_big_or_small_first_step_is_recovered() {
    // The first step's size: the level cycle's post-strike angles and rates scaled by `k`
    // (the feet stay on the ground, the CPG starts at the cycle's state). k = 3 is a
    // first step of 0.443 m (3.2 x the cycle's 0.140 m), k = 0.7 one of 0.099 m.
    let m = model(0.0);
    let fp = KneedWalkerCpg::LEVEL_FIXED_POINT;
    let start = |k: f64| {
        let mut y = fp.to_vec();
        for v in &mut y[..6] {
            *v *= k;
        }
        y
    };
    let map = map(&m);
    let mut first = Vec::new();
    for k in [3.0, 0.7] {
        let (got, steps) = recover(&map, &start(k), &fp, 1e-3, 120);
        let n = got.unwrap();
        println!(
            "first step from {k} x the cycle's state: within 1e-3 after {n} steps, steps {:?}",
            steps[..5]
                .iter()
                .map(|s| format!("{s:.3}"))
                .collect::<Vec<_>>()
        );
        assert!(n <= 50, "{n}");
        first.push(steps[0]);
    }
    assert!(
        first[0] > 3.0 * 0.14015 && first[1] < 0.75 * 0.14015,
        "{first:?}"
    );
    // The smallest start recovered (bisection to 0.01): below it the knee hyperextends
    // right after the strike (the CPG's torque pushes the slow new swing thigh back).
    let (mut bad, mut ok) = (0.3, 0.7);
    while ok - bad > 0.01 {
        let mid = 0.5 * (ok + bad);
        if recover(&map, &start(mid), &fp, 1e-3, 150).0.is_ok() {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    println!("smallest start recovered: {ok:.3} x the cycle's state");
    assert!(ok < 0.7);
}

/// What "recovered within a few steps" means for a viewer: the rhythm (each step's
/// duration within 2% of the period) and the stride (each step's length within 5% of the
/// cycle's) back for good, with no fall (`moit::metrics::gait_recovery`).
#[test]
fn fig_6_12_to_6_15_the_rhythm_is_back_in_a_few_steps_the_stride_takes_longer() {
    use moit::metrics::{RecoveryTolerance, cycle_spec, gait_recovery};
    let m = model(0.0);
    let (fp, step) = cycle(&m, &KneedWalkerCpg::LEVEL_FIXED_POINT);
    let spec = cycle_spec(ModelKind::KneedWalkerCpg).unwrap();
    let tol = RecoveryTolerance::default();
    let lambda = fp.max_abs_multiplier();
    for (dv, at) in [(-0.1, 0.0), (0.04, 0.5 * fp.period)] {
        let o = SimOptions {
            t_max: 1e3,
            ..opts()
        };
        let mut sim = Simulation::new(&m, KneedWalker::KNEE_FREE, &fp.x, o).unwrap();
        assert!(sim.run_until(at, &mut ()).is_none());
        push(&mut sim, &[dv, 0.0, 0.0]).unwrap();
        let r = gait_recovery(&mut sim, &spec, &fp.y, step, fp.period, at, &tol);
        println!(
            "dq1_dot {dv:+} at {at:.3} s: period off for {:?} steps, step length for {:?}, \
             state within 1e-3 after {:?}; steps {:?}",
            r.period_after,
            r.step_after,
            r.converged_after,
            r.step_lengths[..6]
                .iter()
                .map(|s| format!("{s:.3}"))
                .collect::<Vec<_>>()
        );
        assert!(r.failure.is_none(), "{r:?}");
        let (rhythm, stride) = (r.period_after.unwrap(), r.step_after.unwrap());
        // The CPG restores the rhythm within a few steps ...
        assert!(rhythm <= 5, "{r:?}");
        // ... the stride follows the slow speed mode: its excess shrinks by about
        // lambda = 0.876 a step, so from a ~20-50% change to 5% takes ln(0.1..0.25) /
        // ln(lambda) = 10-18 steps (the pull mid-step changes the first step less).
        let first = (r.step_lengths[0] / step - 1.0).abs();
        let expected = (tol.step_length / first).ln() / lambda.ln();
        assert!(stride > rhythm && stride >= 5, "{r:?}");
        assert!(
            (stride as f64 - expected).abs() < 6.0,
            "{stride} vs {expected:.1}"
        );
        assert_eq!(r.recovered_after, Some(stride.max(rhythm)));
        assert!(r.converged_after.unwrap() > stride);
    }
    // Not pushed: never off the cycle, within tolerance from the first return.
    let mut sim = Simulation::new(&m, KneedWalker::KNEE_FREE, &fp.x, opts()).unwrap();
    let quiet = RecoveryTolerance { horizon: 10, ..tol };
    let r = gait_recovery(&mut sim, &spec, &fp.y, step, fp.period, 0.0, &quiet);
    assert_eq!(
        (r.recovered_after, r.converged_after, r.step_lengths.len()),
        (Some(0), Some(1), 10),
        "{r:?}"
    );
    assert!(r.periods.iter().all(|t| (t - fp.period).abs() < 1e-8));
}
