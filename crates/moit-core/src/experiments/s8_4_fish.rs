//! Thesis 8.4 (l.2504-2543, figs. 8.15-8.22; ../shared/SPEC-CH5-7-8.md §3.4, AC-FI-1..7):
//! the fish's joints share one limit cycle and are told apart by a time shift alone; the
//! offset turns it on a circle, the speed action makes it swim faster (as ε², the thesis's
//! v-law), the energy action scales the intensity, a lag changed while swimming moves the
//! joints along their cycle, and from random CPG starts every joint finds the same cycle.
//! The physics is the model's (`models::fish`); tests/fish.rs asserts the same claims by
//! its own measurements. Kinematic world only: the water world is section 8.4.1's
//! (`s8_4_1_water`).
//!
//! ```text
//!   T        the one-joint cycle's period (Fish::joint_cycle, 0.62157 s at the defaults)
//!   samples  dense output at T/64 (a lag of 1/8 is 8 samples, 1/16 is 4)
//!   periods  return times of q_i = level rising, event-located (Poincaré map)
//!   peaks    the largest sample refined by the parabola through it and its neighbours
//! ```

use super::{Comparison, Experiment, report, row, trace_of};
use crate::Error;
use crate::analysis::{PoincareMap, Section};
use crate::hybrid::{Direction, HybridSystem};
use crate::integrate::Method;
use crate::models::group::live_change;
use crate::models::fish::JointCycle;
use crate::models::{Fish, Model, ModelKind};
use crate::scenario::Scenario;
use crate::sim::{SimOptions, Simulation, Trace};

const SECTION: &str = "8.4";

/// Samples per period of the dense traces (a multiple of 16, so that the lags 1/8 and
/// 1/16 are whole numbers of samples).
const PER_PERIOD: usize = 64;

/// Tight integration: the claims are checked to 1e-6..1e-9.
fn tight() -> SimOptions {
    SimOptions {
        t_max: 1e4,
        ..SimOptions::with_method(Method::dop853(1e-12))
    }
}

/// The built-in fish with `set` applied (group actions included), integrated tightly.
fn scenario(set: &[(&str, f64)]) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin("fish")?;
    let mut p = s.params.clone();
    for (k, v) in set {
        p.set(k, *v)?;
    }
    s.set_params(p)?;
    s.sim = tight();
    Ok(s)
}

/// The reference fish (defaults) and its one-joint cycle.
fn reference() -> Result<(Fish, JointCycle), Error> {
    let fish = Fish::from_params(&ModelKind::Fish.default_params())?;
    let cycle = fish.joint_cycle()?.clone();
    Ok((fish, cycle))
}

/// A run of `s` for `periods` periods of length `period`, sampled `PER_PERIOD` times a
/// period; the simulation at its end.
fn swim(
    s: &Scenario,
    period: f64,
    periods: usize,
) -> Result<(Trace, Simulation<Box<dyn Model>>), Error> {
    let mut sim = s.simulation()?;
    let mut trace = Trace::sampled(&sim, period / PER_PERIOD as f64);
    let t_end = sim.time() + periods as f64 * period;
    if let Some(o) = sim.run_until(t_end, &mut trace) {
        return Err(ended(o));
    }
    Ok((trace, sim))
}

fn ended(o: crate::sim::Outcome) -> Error {
    Error::Invalid {
        field: format!("experiment {SECTION}"),
        message: format!("the fish's run ended: {o}"),
    }
}

/// The largest of `v`, refined by the parabola through it and its two neighbours.
fn peak(v: &[f64]) -> f64 {
    let (k, &m) = v
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &f64::NAN));
    if k == 0 || k + 1 >= v.len() {
        return m;
    }
    let (a, b, c) = (v[k - 1], m, v[k + 1]);
    let den = a - 2.0 * b + c;
    if den == 0.0 { m } else { b - 0.125 * (a - c).powi(2) / den }
}

/// The next `n` return times of `x[index]` to `level` rising, from state `x` of `model`
/// (each the time since the previous return), and the state at the last.
fn returns(
    model: &dyn Model,
    x: &[f64],
    index: usize,
    level: f64,
    n: usize,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let section = Section::Plane {
        index,
        value: level,
        direction: Direction::Rising,
    };
    let free: Vec<usize> = (0..model.dim()).collect();
    let map = PoincareMap::new(model, section, 0, x, &free, tight())
        .map_err(super::analysis_error(SECTION))?;
    let (mut y, mut times) = (x.to_vec(), Vec::with_capacity(n));
    for _ in 0..n {
        let r = map.apply(&y).map_err(super::analysis_error(SECTION))?;
        times.push(r.time);
        y = r.x;
    }
    Ok((times, y))
}

/// Largest `|q_i(t) - q_0(t - i lag T)|` (and the same of `q̇`) over a trace sampled
/// `PER_PERIOD` times a period, `lag · PER_PERIOD` a whole number of samples.
fn shift_error(trace: &Trace, joints: usize, lag: f64) -> (f64, f64) {
    let step = (lag * PER_PERIOD as f64).round() as usize;
    let (mut dq, mut dv) = (0.0f64, 0.0f64);
    for i in 1..joints {
        for k in i * step..trace.rows.len() {
            let (a, b) = (&trace.rows[k].x, &trace.rows[k - i * step].x);
            dq = dq.max((a[i] - b[0]).abs());
            dv = dv.max((a[joints + i] - b[joints]).abs());
        }
    }
    (dq, dv)
}

/// Mean of `q̇²` over the one-joint cycle (the periodic trapezoid rule at T/4096).
fn mean_rate_squared(fish: &Fish, cycle: &JointCycle) -> Result<f64, Error> {
    let n = 4096;
    let sys = fish.joint_system(0)?;
    let mut sim = Simulation::new(&sys, 0, &cycle.state, tight())?;
    let mut trace = Trace::sampled(&sim, cycle.period / n as f64);
    sim.run_until(cycle.period, &mut trace);
    Ok(trace.rows.iter().take(n).map(|r| r.x[1].powi(2)).sum::<f64>() / n as f64)
}

/// AC-FI-1: the joints share joint 0's orbit and are its time shifts, over 100 periods.
fn ac_fi_1(fish: &Fish, cycle: &JointCycle) -> Result<Vec<Comparison>, Error> {
    let periods = 100;
    let (trace, _) = swim(&scenario(&[])?, cycle.period, periods)?;
    let n = fish.joints();
    let (dq, dv) = shift_error(&trace, n, fish.lag);
    // Each joint's amplitudes over the last period (the same phases sampled: a lag of
    // 1/8 is 8 samples), relative to joint 0's.
    let last = &trace.rows[trace.rows.len() - PER_PERIOD - 8..];
    let amp = |i: usize, k: usize| peak(&last.iter().map(|r| r.x[k * n + i].abs()).collect::<Vec<_>>());
    let (a0, w0) = (amp(0, 0), amp(0, 1));
    let spread = (1..n)
        .map(|i| ((amp(i, 0) - a0) / a0).abs().max(((amp(i, 1) - w0) / w0).abs()))
        .fold(0.0, f64::max);
    let orbit = dq.max(dv / w0 * a0) / a0;
    Ok(vec![
        report(
            format!("AC-FI-1 (figs. 8.18, 8.19): {n} joints, {periods} periods: largest |q_i(t) - q_0(t - i lag T)| (rad)"),
            format!("{dq:.1e} (T = {:.5} s)", cycle.period),
            "the joints \"oscillate with the same amplitude but differentiate by a time offset\" (l.2541): < 1e-6",
            dq < 1e-6,
        ),
        report(
            "AC-FI-1: each joint's (q, q̇) orbit against joint 0's: the shifted states' largest gap relative to the amplitude; the amplitudes' (max |q|, max |q̇|) largest relative spread (sampled peaks, reported)",
            format!("{orbit:.1e}; {spread:.1e} (max |q| {a0:.4} rad, max |q̇| {w0:.4} rad/s)"),
            "\"the phase plot of the 4 DOF almost overlap\" (fig. 8.18, l.2541): one orbit, < 1e-6 relative",
            // The amplitudes are peaks of T/64 samples refined by a parabola, good to
            // about 1e-4: reported, the shifted states decide.
            orbit < 1e-6,
        ),
    ])
}

/// AC-FI-2: lag 1/8 swims straight, at the mean speed the world law gives.
fn ac_fi_2(fish: &Fish, cycle: &JointCycle) -> Result<Vec<Comparison>, Error> {
    let periods = 100;
    let (trace, sim) = swim(&scenario(&[])?, cycle.period, periods)?;
    let w = 2 * fish.joints();
    let t_end = sim.time();
    let x = sim.state();
    let psi_rate = x[w + 2] / t_end;
    // The largest lateral excursion within any 10 periods, in body lengths.
    let ten = 10 * PER_PERIOD;
    let body = fish.body().body_length;
    let drift = (0..trace.rows.len().saturating_sub(ten))
        .map(|k| (trace.rows[k + ten].x[w + 1] - trace.rows[k].x[w + 1]).abs() / body)
        .fold(0.0, f64::max);
    let v_bar = x[w] / t_end;
    let c_v = match fish.body().world {
        crate::models::fish::World::Kinematic { c_v, .. } => c_v,
        _ => f64::NAN,
    };
    let predicted = c_v * fish.joints() as f64 * mean_rate_squared(fish, cycle)?;
    Ok(vec![
        report(
            format!("AC-FI-2 (figs. 8.16, 8.17): lag 1/8, {periods} periods: |mean ψ̇| (rad/s); largest lateral drift in 10 periods (body lengths)"),
            format!("{:.1e}; {drift:.1e}", psi_rate.abs()),
            "swimming in line (fig. 8.17): < 1e-6 rad/s; < 1e-4 (Σ q_i ≡ 0: the half-wave-symmetric cycle's harmonics cancel at lag 1/8)",
            psi_rate.abs() < 1e-6 && drift < 1e-4,
        ),
        row(
            format!("AC-FI-2: mean speed x(100 T) / 100 T (m/s; {:.4} body lengths/s) against c_v Σ⟨q̇_i²⟩ over the joint cycle (1e-6)", v_bar / body),
            v_bar,
            predicted,
            1e-6,
        ),
    ])
}

/// A least-squares circle (Kåsa) through the points: centre and radius.
fn fit_circle(p: &[[f64; 2]]) -> ([f64; 2], f64) {
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q[0]).sum::<f64>() / n;
    let my = p.iter().map(|q| q[1]).sum::<f64>() / n;
    let (mut a, mut b) = (nalgebra::Matrix3::<f64>::zeros(), nalgebra::Vector3::<f64>::zeros());
    for q in p {
        let (u, v) = (q[0] - mx, q[1] - my);
        let row = nalgebra::Vector3::new(u, v, 1.0);
        a += row * row.transpose();
        b -= row * (u * u + v * v);
    }
    let s = a.lu().solve(&b).unwrap_or_else(|| nalgebra::Vector3::repeat(f64::NAN));
    let c = [-0.5 * s[0], -0.5 * s[1]];
    ([c[0] + mx, c[1] + my], (c[0] * c[0] + c[1] * c[1] - s[2]).sqrt())
}

/// AC-FI-3: an offset `b` on every joint: the cycle moved by `b`, a circle of radius
/// `1 / (n c_kappa |b|)` turned towards `sign(c_kappa b)`.
fn ac_fi_3(
    fish: &Fish,
    cycle: &JointCycle,
    b: f64,
) -> Result<Vec<Comparison>, Error> {
    let periods = 32;
    let n = fish.joints();
    let (turn, sim) = swim(&scenario(&[("offset", b)])?, cycle.period, periods)?;
    // The conjugacy itself, apart from the integrator: both runs on the same fixed RK4
    // steps (two adaptive runs choose different steps and drift apart in phase by ~1e-8
    // over 32 periods at the cells' kinks, which would measure the integrator, not the
    // action).
    let fixed = |set: &[(&str, f64)]| -> Result<Trace, Error> {
        let mut s = scenario(set)?;
        s.sim.integrator = crate::integrate::Method::rk4(cycle.period / 512.0);
        Ok(swim(&s, cycle.period, periods)?.0)
    };
    let (reference, shifted) = (fixed(&[])?, fixed(&[("offset", b)])?);
    let mut gap = 0.0f64;
    for (r, s) in shifted.rows.iter().zip(&reference.rows) {
        for i in 0..n {
            gap = gap.max((r.x[i] - b - s.x[i]).abs()).max((r.x[n + i] - s.x[n + i]).abs());
        }
    }
    let w = 2 * n;
    let pts: Vec<[f64; 2]> = turn.rows.iter().map(|r| [r.x[w], r.x[w + 1]]).collect();
    let (c, r) = fit_circle(&pts);
    let off = pts.iter().map(|p| ((p[0] - c[0]).hypot(p[1] - c[1]) - r).abs()).fold(0.0, f64::max);
    let c_kappa = match fish.body().world {
        crate::models::fish::World::Kinematic { c_kappa, .. } => c_kappa,
        _ => f64::NAN,
    };
    let radius = 1.0 / (n as f64 * c_kappa * b).abs();
    let psi = sim.state()[w + 2];
    let sign_ok = psi.signum() == (c_kappa * b).signum();
    Ok(vec![
        report(
            format!("AC-FI-3 (figs. 8.20-8.22): offset {b:+}: largest |q_i - b - q_i,ref|, |q̇_i - q̇_i,ref| over {periods} periods (both on RK4 steps of T/512)"),
            format!("{gap:.1e}"),
            "the offset on all DOFs moves each joint's cycle by b (l.2537): < 1e-9",
            gap < 1e-9,
        ),
        row(
            format!("AC-FI-3: offset {b:+}: radius of the circle fitted to the head's path over {periods} periods (m); its points' largest miss {off:.1e} m"),
            r,
            radius,
            1e-6,
        ),
        report(
            format!("AC-FI-3: offset {b:+}: heading after {periods} periods (rad)"),
            format!("{psi:+.4}"),
            format!("\"Offset Action will result in the turning\" (l.2535): turning towards sign(c_kappa b) = {:+}", (c_kappa * b).signum()),
            sign_ok && off < 1e-6 * radius,
        ),
    ])
}

/// `(period, peak q_0, mean speed)` of a straight run of `s` over `periods` periods of
/// `period` (the period measured by 5 event-located returns after the run).
fn straight(s: &Scenario, period: f64, periods: usize) -> Result<(f64, f64, f64, Trace), Error> {
    let (trace, mut sim) = swim(s, period, periods)?;
    let n = sim.system().as_fish().map_or(0, Fish::joints);
    let t = sim.time() - trace.rows[0].t;
    let v_bar = sim.state()[2 * n] / t;
    // Off the section (a whole number of periods ends on it) before the returns.
    if let Some(o) = sim.run_until(sim.time() + 0.25 * period, &mut ()) {
        return Err(ended(o));
    }
    let (times, _) = returns(&**sim.system(), sim.state(), 0, 0.0, 5)?;
    let measured = times.iter().sum::<f64>() / times.len() as f64;
    let last = &trace.rows[trace.rows.len() - PER_PERIOD - 2..];
    let amp = peak(&last.iter().map(|r| r.x[0]).collect::<Vec<_>>());
    Ok((measured, amp, v_bar, trace))
}

/// AC-FI-4: the speed action ε = 1.5.
fn ac_fi_4(cycle: &JointCycle) -> Result<Comparison, Error> {
    let eps = 1.5;
    let (t0, a0, v0, _) = straight(&scenario(&[])?, cycle.period, 15)?;
    let (t1, a1, v1, _) = straight(&scenario(&[("speed", eps)])?, cycle.period / eps, 15)?;
    let (pr, ar, vr) = (t0 / t1, a1 / a0, v1 / v0);
    let worst = (pr - eps).abs().max((ar - 1.0).abs()).max((vr - eps * eps).abs() / (eps * eps));
    Ok(report(
        format!("AC-FI-4: speed ε = {eps}: period ratio T/T_ε, amplitude ratio, mean speed ratio (15 periods)"),
        format!("{pr:.10}, {ar:.10}, {vr:.10} (T_ε {t1:.6} s, v̄_ε {v1:.4} m/s)"),
        "\"Speed Action will make the fish swim faster\" (l.2535): 1.5, 1, 2.25 = ε² (the thesis's v = c Σ q̇²) (1e-8)",
        worst < 1e-8,
    ))
}

/// AC-FI-5: the energy action ε = 0.5 (amplitude, period, speed at lag 1/8; the
/// curvature's ripple at lag 0.1, where Σ q_i does not cancel).
fn ac_fi_5(cycle: &JointCycle) -> Result<Comparison, Error> {
    let eps = 0.5;
    let (t0, a0, v0, _) = straight(&scenario(&[])?, cycle.period, 15)?;
    let (t1, a1, v1, _) = straight(&scenario(&[("energy", eps)])?, cycle.period, 15)?;
    let ripple = |set: &[(&str, f64)]| -> Result<f64, Error> {
        let s = scenario(set)?;
        let model = s.build()?;
        let (trace, _) = swim(&s, cycle.period, 4)?;
        let k: Vec<f64> = trace.rows[PER_PERIOD..]
            .iter()
            .map(|r| model.as_fish().map_or(f64::NAN, |f| f.speed_and_curvature(&r.x).1))
            .collect();
        Ok(peak(&k) + peak(&k.iter().map(|v| -v).collect::<Vec<_>>()))
    };
    let (r0, r1) = (ripple(&[("lag", 0.1)])?, ripple(&[("lag", 0.1), ("energy", eps)])?);
    let (ar, pr, vr, rr) = (a1 / a0, t1 / t0, v1 / v0, r1 / r0);
    let worst = [(ar, eps), (pr, 1.0), (vr, eps * eps), (rr, eps)]
        .iter()
        .map(|(m, e)| (m - e).abs() / e)
        .fold(0.0, f64::max);
    Ok(report(
        format!("AC-FI-5: energy ε = {eps}: amplitude ratio, period ratio, mean speed ratio; curvature ripple ratio at lag 0.1 (ripple {r0:.4} 1/m)"),
        format!("{ar:.10}, {pr:.10}, {vr:.10}; {rr:.10}"),
        "\"Energy Action will modify the swimming intensity\" (l.2535): 0.5, 1, 0.25 = ε², 0.5 (1e-8)",
        worst < 1e-8,
    ))
}

/// AC-FI-6: the lag changed from 1/8 to 1/16 at run time (a live change of `lag`).
fn ac_fi_6(fish: &Fish, cycle: &JointCycle) -> Result<Comparison, Error> {
    let s = scenario(&[])?;
    let mut sim = s.simulation()?;
    // An arbitrary moment, not on a period boundary.
    let t_change = 16.37 * cycle.period;
    if let Some(o) = sim.run_until(t_change, &mut ()) {
        return Err(ended(o));
    }
    let mut to = s.params.clone();
    to.set("lag", 1.0 / 16.0)?;
    let mut sim = live_change(ModelKind::Fish, &s.params, &to, None, &sim)?;
    let periods = 20;
    let mut trace = Trace::sampled(&sim, cycle.period / PER_PERIOD as f64);
    if let Some(o) = sim.run_until(t_change + periods as f64 * cycle.period, &mut trace) {
        return Err(ended(o));
    }
    let (dq, dv) = shift_error(&trace, fish.joints(), 1.0 / 16.0);
    Ok(report(
        format!("AC-FI-6: lag 1/8 → 1/16 at t = {t_change:.4} s (a live change: each joint moved along its cycle); then {periods} periods: largest |q_i(t) - q_0(t - i T/16)| (rad), the same of q̇"),
        format!("{dq:.1e}, {dv:.1e}"),
        "the time shift is a group action (4.2, l.1394-1399): < 1e-6",
        dq < 1e-6 && dv < 1e-6,
    ))
}

/// A deterministic uniform number in [0, 1) (SplitMix64).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / (u64::MAX as f64 + 1.0)
}

/// AC-FI-7: joints at rest, each CPG at a random state (s in [-1, 1], l in [0, 1],
/// seeded): after `periods` periods each joint's state at its next crossing of q = 0
/// rising against the joint cycle's, and where (in periods) each crossed.
fn ac_fi_7(fish: &Fish, cycle: &JointCycle) -> Result<Comparison, Error> {
    let periods = 40;
    let n = fish.joints();
    let mut x = vec![0.0; fish.dim()];
    let mut seed = 842_026;
    for i in 0..n {
        let c = fish.body().dim() + 4 * i;
        for (k, v) in x[c..c + 4].iter_mut().enumerate() {
            let u = uniform(&mut seed);
            *v = if k % 2 == 0 { 2.0 * u - 1.0 } else { u };
        }
    }
    let model: Box<dyn Model> = Box::new(fish.clone());
    let mut sim = Simulation::new(&model, 0, &x, tight())?;
    let t_end = periods as f64 * cycle.period;
    if let Some(o) = sim.run_until(t_end, &mut ()) {
        return Err(ended(o));
    }
    let (mut worst, mut phases) = (0.0f64, Vec::new());
    for i in 0..n {
        let (times, y) = returns(&*model, sim.state(), i, 0.0, 1)?;
        let s = fish.joint_state(&y, i);
        let d = (1..6).map(|k| (s[k] - cycle.state[k]).abs()).fold(0.0, f64::max);
        worst = worst.max(d);
        phases.push(((t_end + times[0]) / cycle.period).rem_euclid(1.0));
    }
    let text: Vec<String> = phases.iter().map(|p| format!("{p:.3}")).collect();
    Ok(report(
        format!("AC-FI-7: joints at rest, random CPG starts (seed 842026): after {periods} periods, largest distance of a joint's section state to the cycle's; the phases (periods) found"),
        format!("{worst:.1e}; {}", text.join(", ")),
        "the CPGs have \"the same limit cycle, but different phases\" (l.2512; fig. 3.8's property): every joint on the one cycle (< 1e-6), the phases arbitrary (report)",
        worst < 1e-6,
    ))
}

/// Thesis 8.4: the rows AC-FI-1..7 in the kinematic world; the trace is joint 0's phase
/// plot (fig. 8.18).
pub(super) fn run() -> Result<Experiment, Error> {
    let (fish, cycle) = reference()?;
    let mut rows = ac_fi_1(&fish, &cycle)?;
    rows.extend(ac_fi_2(&fish, &cycle)?);
    for b in [0.05, -0.05] {
        rows.extend(ac_fi_3(&fish, &cycle, b)?);
    }
    rows.push(ac_fi_4(&cycle)?);
    rows.push(ac_fi_5(&cycle)?);
    rows.push(ac_fi_6(&fish, &cycle)?);
    rows.push(ac_fi_7(&fish, &cycle)?);
    let s = Scenario::builtin("fish")?;
    Ok(Experiment {
        section: SECTION,
        claim: "one CPG per joint, the same parameters, different phases: the joints share one limit cycle and are told apart by a time shift; \
                offset, speed and energy on all joints turn the fish, speed it up and scale its intensity (figs. 8.15-8.22)",
        rows,
        trace: Some(("fish".into(), trace_of(&s, 5.0, 0.01)?, "q0".into(), "q0_dot".into())),
    })
}
