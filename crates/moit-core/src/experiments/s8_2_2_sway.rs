//! Thesis 8.2.2: lateral sway (eq. 8.2, figs. 8.6-8.8; SPEC-CH5-7-8.md §3.2, AC-SY-1..3).
//! `run` gives the sway rows; the turning rows are another file's, joined by the section.

use super::{Comparison, Experiment, report, trace_of};
use crate::Error;
use crate::models::out_of_plane::measure::walk;
use crate::models::out_of_plane::{LimitCycle, cycle_options, find_limit_cycle};
use crate::models::{Model, ModelKind};
use crate::params::Params;
use crate::scenario::Scenario;
use crate::sim::Simulation;

fn with(name: &str, set: &[(&str, f64)]) -> Result<(Box<dyn Model>, Params), Error> {
    let mut p = Scenario::builtin(name)?.params;
    for (k, v) in set {
        p.set(k, *v)?;
    }
    Ok((ModelKind::from_name(name)?.build(&p)?, p))
}

fn cycle(name: &str, set: &[(&str, f64)]) -> Result<LimitCycle, Error> {
    let (m, p) = with(name, set)?;
    let (mode, x) = ModelKind::from_name(name)?.default_initial(&p);
    find_limit_cycle(m.as_ref(), mode, &x, "sway")
}

fn moduli(c: &LimitCycle) -> Vec<f64> {
    let mut m: Vec<f64> = c.multipliers.iter().map(|(a, b)| a.hypot(*b)).collect();
    m.sort_by(f64::total_cmp);
    m
}

/// The largest gap of the first `n` components of two runs, sampled every 0.05 s.
fn gap(a: &dyn Model, b: &dyn Model, mode: usize, xa: &[f64], xb: &[f64], n: usize, t_end: f64) -> Result<f64, Error> {
    let mut sa = Simulation::new(a, mode, xa, cycle_options())?;
    let mut sb = Simulation::new(b, mode, xb, cycle_options())?;
    let (mut worst, mut t) = (0.0f64, 0.0);
    while t < t_end {
        t += 0.05;
        if sa.run_until(t, &mut ()).is_some() || sb.run_until(t, &mut ()).is_some() {
            return Ok(f64::INFINITY);
        }
        for i in 0..n {
            worst = worst.max((sa.state()[i] - sb.state()[i]).abs());
        }
    }
    Ok(worst)
}

fn ac_sy_1() -> Result<Vec<Comparison>, Error> {
    let expected = 1.0 / 0.2f64.cos().sqrt();
    let (a, b) = (cycle("kneed-walker", &[])?, cycle("kneed-walker", &[("sway", 0.2)])?);
    let ratio = b.period / a.period;
    let dstep = (a.step_length.unwrap_or(0.0) - b.step_length.unwrap_or(f64::NAN)).abs();
    let dmul = moduli(&a).iter().zip(moduli(&b)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let (c, d) = (cycle("kneed-walker-cpg", &[])?, cycle("kneed-walker-cpg", &[("sway", 0.2)])?);
    let r = d.period / c.period;
    Ok(vec![
        report(
            "AC-SY-1: kneed walker, sway 0.2: period ratio",
            format!("{ratio:.8}"),
            format!("1/sqrt(cos 0.2) = {expected:.8} (1e-6)"),
            (ratio - expected).abs() < 1e-6,
        ),
        report(
            "AC-SY-1: kneed walker, sway 0.2: step length change; multipliers' change",
            format!("{dstep:.1e} m; {dmul:.1e}"),
            "unchanged (1e-9; 1e-6)",
            dstep < 1e-9 && dmul < 1e-6,
        ),
        report(
            "AC-SY-1: kneed-walker-cpg, sway 0.2: period ratio (the CPG keeps its own clock)",
            format!("{r:.6} (difference {:+.2e}); |λ|max {:.4} -> {:.4}", r - expected, moduli(&c).last().unwrap_or(&0.0), moduli(&d).last().unwrap_or(&0.0)),
            format!("passive {expected:.6}; the CPG's difference reported"),
            r > 0.99,
        ),
    ])
}

fn eps_and_compensation() -> Result<Vec<Comparison>, Error> {
    let alpha: f64 = 0.2;
    let (swayed, p) = with("kneed-walker", &[("sway", alpha)])?;
    let (mode, x) = ModelKind::KneedWalker.default_initial(&p);
    let (flow, _) = with("kneed-walker", &[("speed", alpha.cos().sqrt())])?;
    let (printed, _) = with("kneed-walker", &[("speed", (1.0 + alpha.cos()).sqrt())])?;
    let g1 = gap(swayed.as_ref(), flow.as_ref(), mode, &x, &x, 6, 3.0)?;
    let g2 = gap(swayed.as_ref(), printed.as_ref(), mode, &x, &x, 6, 0.2)?;
    let (plain, _) = with("kneed-walker", &[])?;
    let set = [("sway", 0.15), ("sway_mode", 1.0), ("sway_comp", 1.0)];
    let (comp, pc) = with("kneed-walker", &set)?;
    let (_, xc) = ModelKind::KneedWalker.default_initial(&pc);
    let g3 = gap(plain.as_ref(), comp.as_ref(), mode, &x, &xc, 8, 5.0)?;
    Ok(vec![
        report(
            "sway 0.2 vs the speed action ε = sqrt(cos α), 3 s; vs the printed ε² − 1 = cos α, 0.2 s",
            format!("{g1:.1e}; {g2:.2}"),
            "l.2378 prints ε² − 1 = cos α [typo]: the flow M q̈ + C q̇ + ε² N = 0 gives ε² = cos α (1e-9)",
            g1 < 1e-9 && g2 > 1e-2,
        ),
        report(
            "AC-SY-2: compensated sine sway 0.15 sin(π t/T_step) vs unswayed, 5 s",
            format!("{g3:.1e}"),
            "\"totally compensated\" (l.2378): equal (1e-9)",
            g3 < 1e-9,
        ),
    ])
}

/// AC-SY-3 on one PD setting: steps walked, the last returns of q̇1, whether alternate
/// steps differ.
fn pd_row(kp: f64, kd: f64) -> Result<Comparison, Error> {
    let set = [("sway", 0.05), ("sway_mode", 2.0), ("sway_clearance", 1.0), ("sway_kp", kp), ("sway_kd", kd)];
    let (m, p) = with("kneed-walker", &set)?;
    let (mode, x) = ModelKind::KneedWalker.default_initial(&p);
    let (steps, ok) = walk(m.as_ref(), mode, &x, 120, 3.0, cycle_options())?;
    let plain = cycle("kneed-walker", &[])?;
    let q: Vec<f64> = steps.iter().map(|s| s.state[3]).collect();
    let tail = &q[q.len().saturating_sub(10)..];
    let alt = tail.windows(2).map(|w| (w[0] - w[1]).abs()).fold(0.0, f64::max);
    let two = tail.windows(3).map(|w| (w[0] - w[2]).abs()).fold(0.0, f64::max);
    let dt: Vec<f64> = steps.windows(2).map(|w| w[1].t - w[0].t).collect();
    let last_dt = dt.last().copied().unwrap_or(f64::NAN);
    Ok(report(
        format!("AC-SY-3: PD sway α0 0.05 (k_p {kp}, k_d {kd}), clearance: steps; q̇1 after the last strikes; alternate steps differ"),
        format!(
            "{} steps{}; q̇1 {:.6}..{:.6} (unswayed {:.6}); step {:.4} s (unswayed {:.4}); alternate {alt:.1e}, two apart {two:.1e}: {}",
            steps.len(),
            if ok { "" } else { " (fell)" },
            tail.iter().cloned().fold(f64::INFINITY, f64::min),
            tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            plain.state[3],
            last_dt,
            plain.period,
            if alt > 1e-3 { "split in two" } else { "not split" }
        ),
        "fig. 8.8: the cycle \"split in two\", period doubled (l.2384)",
        ok && steps.len() >= 100 && alt > 1e-3,
    ))
}

/// The rows of section 8.2.2: sway (AC-SY-1..3), then turning (AC-TU-1..3).
pub(super) fn rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = ac_sy_1()?;
    rows.extend(eps_and_compensation()?);
    rows.push(pd_row(40.0, 8.0)?);
    rows.extend(super::s8_2_2_turning::rows()?);
    Ok(rows)
}

/// Thesis 8.2.2: the sway rows, with the PD-swayed walker's trace.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("kneed-walker-sway")?;
    Ok(Experiment {
        section: "8.2.2",
        claim: "sway scales sagittal gravity by cos α, a speed action the controller can cancel; PD sway splits the cycle (fig. 8.8); \
                turning rotates the sagittal plane about the stance foot, the 2-D dynamics unchanged, the prints on a circle of radius s / (2 sin(ω T/2))",
        rows: rows()?,
        trace: Some(("kneed-walker-sway".into(), trace_of(&s, 20.0, 0.01)?, "q1".into(), "q1_dot".into())),
    })
}
