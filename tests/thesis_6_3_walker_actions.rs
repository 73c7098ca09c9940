//! Thesis 6.3 (local motor invariant control of the kneed walker, fig. 6.34-6.36) and the
//! energy-scaling approximation of 6.3.1/6.4.1: the offset action walks the passive gait
//! up slopes the passive walker cannot climb, the speed action changes the walking speed
//! keeping the gait's shape, and a slope plus an offset approximates energy scaling.
//!
//! Numbers are moit's (default walker, Chen 2007 table 3.1; reference gait on 0.0504 rad:
//! `KneedWalker::PASSIVE_FIXED_POINT`, period 0.564328 s, step 0.472657 m,
//! multipliers 0.3526 ± 0.5522i, 0.1438).

use moit::actions::{Action, Symmetric};
use moit::analysis::FixedPoint;
use moit::integrate::Method;
use moit::models::KneedWalker;
use moit::models::walker_actions::{
    energy_scaling, joint_torques, kinetic_energy, offset_walker, post_strike_state, speed_walker,
    walk_until_it_ends, walker_fixed_point,
};
use moit::sim::{EventLog, SimOptions, Simulation, Trace};

const GAIT_SLOPE: f64 = 0.0504;
const REF: [f64; 6] = KneedWalker::PASSIVE_FIXED_POINT;
const PERIOD: f64 = 0.564_328_166;
const STEP: f64 = 0.472_656_786;

fn opts() -> SimOptions {
    SimOptions {
        t_max: 20.0,
        ..SimOptions::with_method(Method::dop853(1e-11))
    }
}

fn passive() -> (KneedWalker, FixedPoint) {
    let w = KneedWalker::default();
    let fp = walker_fixed_point(w, GAIT_SLOPE, &REF, opts()).expect("the passive gait");
    (w, fp)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn same_multipliers(a: &FixedPoint, b: &FixedPoint, tol: f64) {
    for (x, y) in a.multipliers.iter().zip(&b.multipliers).take(3) {
        assert!(
            (x.0 - y.0).abs() < tol && (x.1.abs() - y.1.abs()).abs() < tol,
            "{:?} vs {:?}",
            a.multipliers,
            b.multipliers
        );
    }
}

/// Peak |joint torque| `[ankle, hip, knee]` (N m) of a controlled walker over one step
/// from `x0`, sampled every 1 ms.
fn peak_joint_torques(sys: &Symmetric<KneedWalker>, x0: &[f64]) -> [f64; 3] {
    let mut sim = Simulation::new(sys, KneedWalker::KNEE_FREE, x0, opts()).unwrap();
    let mut trace = Trace::sampled(&sim, 1e-3);
    sim.run_to_event(5.0, &mut trace, KneedWalker::is_heel_strike)
        .unwrap();
    let mut peak = [0.0f64; 3];
    for row in &trace.rows {
        let u = sys.control(row.mode, &row.x);
        let tau = joint_torques(&u);
        for k in 0..3 {
            peak[k] = peak[k].max(tau[k].abs());
        }
    }
    peak
}

/// Fig. 6.34: the passive walker cannot walk up a slope. Started from the passive gait's
/// post-strike rates with its stance angle, on slopes 0 and -0.02 rad (uphill), it falls
/// within a few steps.
#[test]
fn s6_3_passive_walker_fails_uphill_and_on_level_ground() {
    let (w, fp) = passive();
    for (slope, max_steps) in [(0.0, 12), (-0.02, 4), (-0.05, 0)] {
        let w = KneedWalker { slope, ..w };
        let (outcome, steps) = walk_until_it_ends(&w, fp.y[0], fp.y[3], fp.y[4], opts()).unwrap();
        println!("passive on {slope}: {steps} steps, {outcome}");
        assert_eq!(outcome.code(), "fall", "slope {slope}: {outcome}");
        assert!(steps <= max_steps, "slope {slope}: {steps} steps");
    }
}

/// Fig. 6.35, 6.36: the offset action `u = N(q) - N(q - b)` on all three angles,
/// `b = 0.0504 - γ_ground`, gives the walker on `γ_ground` the passive gait of 0.0504 rad
/// rotated by `b`: a fixed point with every angle shifted by `b`, the same rates, period,
/// step length and multipliers (Newton's tolerance), on level ground and uphill. The
/// thesis's `u1 = N(q) - N(q + ε)` is this with `ε = -b`, the slope change.
#[test]
fn s6_3_offset_action_walks_the_passive_gait_up_slopes() {
    let (w, fp) = passive();
    println!(
        "passive 0.0504: y {:?} T {} step {} mult {:?}",
        fp.y, fp.period, fp.x[6], fp.multipliers
    );
    for ground in [0.03, 0.0, -0.05, -0.1, -0.2] {
        let b = GAIT_SLOPE - ground;
        let sys = offset_walker(w, GAIT_SLOPE, ground).unwrap();
        let mut guess = fp.y.clone();
        for q in &mut guess[..3] {
            *q += b;
        }
        let c = walker_fixed_point(&sys, ground, &guess, opts()).expect("the offset gait");
        let mut expected = fp.y.clone();
        for q in &mut expected[..3] {
            *q += b;
        }
        let err = max_diff(&c.y, &expected);
        let peak = peak_joint_torques(
            &sys,
            &sys.plant.post_heel_strike_state(c.y[0], c.y[3], c.y[4]),
        );
        println!(
            "ground {ground:+.3} b {b:.4}: |y - (y*+b)| {err:.2e}, T {:.9}, step {:.9}, |λ| {:.6}, mult {:?}, peak |τ| ankle/hip/knee {:.3?} N m",
            c.period,
            c.x[6],
            c.max_abs_multiplier(),
            c.multipliers[..3].to_vec(),
            peak
        );
        assert!(err < 1e-8, "ground {ground}: {err}");
        assert!((c.period - fp.period).abs() < 1e-8);
        assert!((c.x[6] - fp.x[6]).abs() < 1e-8);
        same_multipliers(&c, &fp, 1e-4);
        assert!(c.is_stable());
    }
}

/// The offset is exact along trajectories too (not only at the fixed point): from a
/// perturbed state, five steps of the controlled walker on -0.05 rad equal the passive
/// walker's on 0.0504 rad, angles shifted by b, at every heel strike.
#[test]
fn s6_3_offset_is_a_conjugacy_step_by_step() {
    let (w, fp) = passive();
    let ground = -0.05;
    let b = GAIT_SLOPE - ground;
    let mut x0 = post_strike_state(GAIT_SLOPE, fp.y[0] + 0.01, fp.y[3] - 0.05, fp.y[4] + 0.1);
    x0[6] = 0.0;
    let mut log_p = EventLog::default();
    let mut sim = Simulation::new(&w, KneedWalker::KNEE_FREE, &x0, opts()).unwrap();
    sim.run_until(5.0 * PERIOD, &mut log_p);
    let sys = offset_walker(w, GAIT_SLOPE, ground).unwrap();
    let mut gx0 = x0;
    for q in &mut gx0[..3] {
        *q += b;
    }
    let mut log_c = EventLog::default();
    let mut sim = Simulation::new(&sys, KneedWalker::KNEE_FREE, &gx0, opts()).unwrap();
    sim.run_until(5.0 * PERIOD, &mut log_c);
    assert_eq!(log_p.events.len(), log_c.events.len());
    assert!(log_p.events.len() >= 8);
    let mut worst: f64 = 0.0;
    for (p, c) in log_p.events.iter().zip(&log_c.events) {
        assert_eq!(p.guard_name, c.guard_name);
        worst = worst.max((p.t - c.t).abs());
        let mut gp = p.x_after.clone();
        for q in &mut gp[..3] {
            *q += b;
        }
        worst = worst.max(max_diff(&gp, &c.x_after));
    }
    println!(
        "offset conjugacy over {} events: {worst:.2e}",
        log_p.events.len()
    );
    assert!(worst < 1e-8, "{worst}");
}

/// Fig. 6.35 (blue): the speed action `u = (1 - ε²) N(q)` is exact for the walker (the
/// flow is Lagrangian, the strike maps are linear in the velocities and the guards depend
/// on the configuration only): the controlled cycle is the passive cycle with the rates
/// ×ε and the period /ε, the step length and the multipliers unchanged; the speed ×ε.
/// Also along a trajectory: `conjugacy_error` on the angles and rates.
#[test]
fn s6_3_speed_action_scales_the_walking_speed() {
    let (w, fp) = passive();
    for eps in [0.8, 1.2, 1.5] {
        let sys = speed_walker(w, eps).unwrap();
        let mut guess = fp.y.clone();
        for v in &mut guess[3..] {
            *v *= eps;
        }
        let c = walker_fixed_point(&sys, GAIT_SLOPE, &guess, opts()).expect("the fast gait");
        let err = max_diff(&c.y, &guess);
        let speed = c.x[6] / c.period;
        let peak = peak_joint_torques(
            &sys,
            &sys.plant.post_heel_strike_state(c.y[0], c.y[3], c.y[4]),
        );
        println!(
            "speed eps {eps}: |y - g y*| {err:.2e}, T {:.9} (T*/eps {:.9}), step {:.9}, speed {speed:.6} m/s, mult {:?}, peak |τ| {:.3?}",
            c.period,
            fp.period / eps,
            c.x[6],
            c.multipliers[..3].to_vec(),
            peak
        );
        assert!(err < 1e-8);
        assert!((c.period - PERIOD / eps).abs() < 1e-7);
        assert!((c.x[6] - STEP).abs() < 1e-7);
        assert!((speed - eps * STEP / PERIOD).abs() < 1e-6);
        same_multipliers(&c, &fp, 1e-4);

        // Trajectory: states every 10 ms over two steps, angles and rates (the extras
        // x_foot, step_time are left out: step_time runs on the controlled clock).
        let x0 = w.post_heel_strike_state(fp.y[0] + 0.005, fp.y[3], fp.y[4]);
        let action = Action::time_scaling(3, eps);
        let mut orig = Simulation::new(&w, KneedWalker::KNEE_FREE, &x0, opts()).unwrap();
        let mut trace = Trace::sampled(&orig, 0.01);
        orig.run_until(2.0 * PERIOD, &mut trace);
        let mut gx0 = [0.0; 8];
        action.apply_state(&x0, &mut gx0);
        let mut ctl = Simulation::new(&sys, KneedWalker::KNEE_FREE, &gx0, opts()).unwrap();
        let mut worst: f64 = 0.0;
        let mut gx = [0.0; 8];
        for row in &trace.rows {
            if !matches!(row.kind, moit::sim::RowKind::Sample) {
                continue;
            }
            assert!(ctl.run_until(row.t / eps, &mut ()).is_none());
            action.apply_state(&row.x, &mut gx);
            worst = worst.max(max_diff(&gx[..6], &ctl.state()[..6]));
            assert_eq!(row.mode, ctl.mode());
        }
        println!("  trajectory conjugacy: {worst:.2e}");
        assert!(worst < 1e-7, "{worst}");
    }
}

/// Thesis 6.3.1/6.4.1: energy scaling is not a symmetry of the walker; the thesis
/// approximates it by the passive gait of another slope offset back onto the ground.
/// moit's `energy_scaling` finds the slope whose gait has ε² times the reference gait's
/// post-strike kinetic energy. Checked: on level ground the result walks (a stable cycle
/// of the offset walker) with that energy; steeper for ε > 1 with longer, faster steps;
/// and it is only an approximation of `q̇ ↦ ε q̇`: the rates differ from ε × the reference
/// rates (reported), the posture differs too. With stable passive gaits between 0.0318
/// and 0.1062 rad (post-strike kinetic energy 0.645 to 1.07 J against the reference's
/// 0.780 J), ε is limited to about [0.91, 1.17].
#[test]
fn s6_3_1_energy_scaling_by_slope_and_offset() {
    let (w, fp) = passive();
    let ke0 = kinetic_energy(&w, KneedWalker::KNEE_FREE, &fp.y);
    println!("reference KE after strike {ke0:.6} J");
    let mut last_slope = 0.0;
    for eps in [0.95, 1.05, 1.1, 1.15] {
        let es = energy_scaling(w, GAIT_SLOPE, &fp, 0.0, eps, opts()).expect("a gait");
        let ratio = es.kinetic_energy / ke0;
        let sys = offset_walker(w, es.gait_slope, 0.0).unwrap();
        let mut guess = es.gait.y.clone();
        for q in &mut guess[..3] {
            *q += es.offset;
        }
        let c = walker_fixed_point(&sys, 0.0, &guess, opts()).expect("on level ground");
        // How far the result is from the exact scaling q̇ ↦ ε q̇ of the reference gait
        // (relative, on the rate vector) and from its posture (q1, rad).
        let scaled: Vec<f64> = fp.y[3..].iter().map(|v| eps * v).collect();
        let rate_dev = max_diff(&c.y[3..], &scaled) / scaled[0].abs();
        let q1_dev = c.y[0] - (fp.y[0] + es.offset);
        let speed = c.x[6] / c.period;
        println!(
            "eps {eps}: slope {:.6} offset {:.6} KE ratio {ratio:.9} (eps² {:.4}), step {:.6} m, T {:.6} s, speed {speed:.6} m/s (eps×ref {:.6}), |λ| {:.4}, |q̇ - ε q̇*|/|ε q̇1*| {rate_dev:.4}, q1 - (q1* + b) {q1_dev:+.5} rad",
            es.gait_slope,
            es.offset,
            eps * eps,
            c.x[6],
            c.period,
            eps * STEP / PERIOD,
            c.max_abs_multiplier(),
        );
        assert!((ratio - eps * eps).abs() < 1e-8);
        assert!(c.is_stable());
        assert!(es.gait_slope > last_slope);
        last_slope = es.gait_slope;
        // What it claims: the gait's energy and speed scale (speed within 1% of ε × the
        // reference's: 0.7951 vs 0.7957 m/s at ε = 0.95, 0.9674 vs 0.9632 at 1.15), with
        // a longer step for ε > 1 (0.4374 m at 0.95 ... 0.5897 m at 1.15; the speed
        // action keeps 0.4727); not an exact symmetry: the rates are off ε × the
        // reference's (the largest rate error, over |ε q̇1*|: 0.195 at 0.95, 0.202 at 1.05,
        // 0.419 at 1.1, 0.658 at 1.15) and so is the posture (q1: -0.0078 ... +0.0144 rad).
        assert!(
            (speed / (eps * STEP / PERIOD) - 1.0).abs() < 0.01,
            "{speed}"
        );
        assert!((c.x[6] - STEP) * (eps - 1.0) > 0.0);
        assert!(rate_dev > 0.15 && rate_dev < 0.7, "{rate_dev}");
        assert!(q1_dev.abs() > 1e-3 && q1_dev.abs() < 0.03, "{q1_dev}");
        let ke_c = kinetic_energy(&sys.plant, KneedWalker::KNEE_FREE, &c.y);
        assert!((ke_c / ke0 - eps * eps).abs() < 1e-6);
    }
}
