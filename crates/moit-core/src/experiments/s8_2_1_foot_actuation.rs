//! Thesis 8.2.1: foot actuation (eq. 8.1) on the kneed walker and the simplest walker,
//! and the three walkers' cycles (figs. 8.3, 8.4). Rows appended to section "8.2.1"
//! (SPEC-CH5-7-8.md §3.1, AC-FA-1..4, AC-CS-1).

use super::{Comparison, report};
use crate::Error;
use crate::hybrid::{HybridSystem, Jump};
use crate::models::out_of_plane::measure::{intervals, intervals_text, scaled_start, walk};
use crate::models::out_of_plane::{FootActuated, LimitCycle, cycle_options, find_limit_cycle};
use crate::models::{KneedWalker, Model};
use crate::scenario::Scenario;
use crate::sim::{EventLog, Simulation};

/// A scenario's model and its limit cycle.
fn plain(name: &str) -> Result<(Box<dyn Model>, LimitCycle), Error> {
    let s = Scenario::builtin(name)?;
    let m = s.build()?;
    let c = find_limit_cycle(m.as_ref(), s.initial_mode, &s.initial, "foot_r")?;
    Ok((m, c))
}

fn actuated(name: &str, r: f64) -> Result<FootActuated, Error> {
    let (m, c) = plain(name)?;
    FootActuated::new(m, r, c.mode, &c.state)
}

fn max_modulus(c: &LimitCycle) -> f64 {
    c.multipliers
        .iter()
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max)
}

/// AC-FA-1: the largest violation of the blend identity over the strikes of a pushed run.
fn identity_error(r: f64) -> Result<(f64, usize), Error> {
    let fa = actuated("kneed-walker", r)?;
    let plain = Scenario::builtin("kneed-walker")?.build()?;
    let mut x = fa.cycle().state.clone();
    x[3] *= 1.05;
    let mut sim = Simulation::new(&fa, fa.cycle().mode, &x, cycle_options())?;
    let mut log = EventLog::default();
    sim.run_until(6.0, &mut log);
    let (mut worst, mut n) = (0.0f64, 0);
    for e in log
        .events
        .iter()
        .filter(|e| KneedWalker::is_heel_strike(e.mode_before, e.guard))
    {
        let mut xp = vec![0.0; e.x_before.len()];
        if let Jump::To(_) =
            plain.reset(e.mode_before, e.guard, e.t, &e.x_before, &[0.0; 3], &mut xp)
        {
            let target = fa.target(e.mode_before, e.guard);
            for k in 0..3 {
                let d = (e.x_after[3 + k] - target[k]) - (1.0 - r) * (xp[3 + k] - target[k]);
                worst = worst.max(d.abs());
            }
            n += 1;
        }
    }
    Ok((worst, n))
}

/// AC-FA-2: how far the cycle's state returns from itself, and the energy the blend
/// injects there, worst over r.
fn fixed_point_error() -> Result<(f64, f64), Error> {
    let (mut dx, mut de) = (0.0f64, 0.0f64);
    for r in [0.25, 0.5, 0.75, 1.0] {
        let fa = actuated("kneed-walker", r)?;
        let c = fa.cycle().clone();
        let (steps, _) = walk(&fa, c.mode, &c.state, 2, 2.0, cycle_options())?;
        for s in &steps {
            dx = dx.max(
                (0..6)
                    .map(|i| (s.state[i] - c.state[i]).abs())
                    .fold(0.0, f64::max),
            );
            de = de.max(s.foot_input.abs());
        }
    }
    Ok((dx, de))
}

/// AC-FA-3: |λ|max of the actuated walker's map for each r, and its multipliers' moduli at
/// the last r.
fn multipliers(name: &str, rs: &[f64]) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let mut max = Vec::new();
    let mut last = Vec::new();
    for &r in rs {
        let fa = actuated(name, r)?;
        let c = find_limit_cycle(&fa, fa.cycle().mode, &fa.cycle().state.clone(), "foot_r")?;
        max.push(max_modulus(&c));
        last = c.multipliers.iter().map(|(a, b)| a.hypot(*b)).collect();
    }
    Ok((max, last))
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// AC-FA-4: the velocity range with only the start blended and with every strike.
fn ranges(r: f64, ks: &[f64], steps: usize) -> Result<[Vec<(f64, f64)>; 3], Error> {
    let fa = actuated("kneed-walker", r)?;
    let (passive, _) = plain("kneed-walker")?;
    let c = fa.cycle().clone();
    let (lm, hs) = (KneedWalker::KNEE_LOCKED, KneedWalker::HEEL_STRIKE);
    let mut ok = [Vec::new(), Vec::new(), Vec::new()];
    for &k in ks {
        let x = scaled_start(&c.state, 3, k);
        let mut y = x.clone();
        fa.blend(lm, hs, &mut y);
        ok[0].push(walk(passive.as_ref(), c.mode, &x, steps, 3.0, cycle_options())?.1);
        ok[1].push(walk(passive.as_ref(), c.mode, &y, steps, 3.0, cycle_options())?.1);
        ok[2].push(walk(&fa, c.mode, &y, steps, 3.0, cycle_options())?.1);
    }
    Ok(ok.map(|o| intervals(ks, &o)))
}

fn stretched(iv: &[(f64, f64)], r: f64) -> Vec<(f64, f64)> {
    iv.iter()
        .map(|(a, b)| (1.0 + (a - 1.0) / (1.0 - r), 1.0 + (b - 1.0) / (1.0 - r)))
        .collect()
}

/// Whether two interval lists agree within `tol` at every end.
fn same(a: &[(f64, f64)], b: &[(f64, f64)], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x.0 - y.0).abs() <= tol && (x.1 - y.1).abs() <= tol)
}

/// The per-step energy of the blend after a push (k = 0.97 on q̇1), beside the strikes'.
fn energy_rows(r: f64) -> Result<Comparison, Error> {
    let fa = actuated("kneed-walker", r)?;
    let c = fa.cycle().clone();
    let (steps, ok) = walk(
        &fa,
        c.mode,
        &scaled_start(&c.state, 3, 0.97),
        6,
        3.0,
        cycle_options(),
    )?;
    let weight = (0.5 + 2.0 * 0.55) * 9.81;
    let mut prev = 0.0;
    let mut cells = Vec::new();
    for s in &steps {
        let d = s.state[6] - prev;
        prev = s.state[6];
        cells.push(format!(
            "{:+.4} J ({:+.1}% of the strike's {:.4} J; CoT {:+.4} of {:.4})",
            s.foot_input,
            100.0 * s.foot_input / s.collision_loss,
            s.collision_loss,
            s.foot_input / (weight * d),
            s.collision_loss / (weight * d)
        ));
    }
    Ok(report(
        format!("ΔE of the blend per step after a push (r = {r}, q̇1 × 0.97), first 3 steps"),
        cells.into_iter().take(3).collect::<Vec<_>>().join("; "),
        "not physics (an impulse): reported, 0 on the cycle",
        ok,
    ))
}

/// The foot-actuation rows of section 8.2.1.
pub(super) fn rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = Vec::new();
    let (e, n) = identity_error(0.4)?;
    rows.push(report(
        format!("AC-FA-1: q̇ᶠ − q̇* = (1 − r)(q̇ − q̇*), r = 0.4, worst of {n} strikes"),
        format!("{e:.1e}"),
        "eq. 8.1: exact (1e-12)",
        e < 1e-12 && n > 5,
    ));
    let (dx, de) = fixed_point_error()?;
    rows.push(report(
        "AC-FA-2: the cycle returns to itself, r = 0.25..1 (state; ΔE)",
        format!("{dx:.1e}; {de:.1e} J"),
        "a fixed point for every r (1e-8)",
        dx < 1e-8 && de < 1e-8,
    ));
    let rs = [0.0, 0.25, 0.5, 0.75, 1.0];
    let (kw, last) = multipliers("kneed-walker", &rs)?;
    rows.push(report(
        "AC-FA-3: kneed walker |λ|max at r = 0, .25, .5, .75, 1",
        list(&kw),
        "\"the walking more stable\" (l.2348): below r = 0's for every r > 0",
        kw[1..].iter().all(|m| *m < kw[0]),
    ));
    let nonzero = last.iter().filter(|m| **m > 1e-4).count();
    rows.push(report(
        "AC-FA-3: kneed walker at r = 1, multipliers above 1e-4",
        format!("{nonzero} ({})", list(&last)),
        "1: only the positions on the strike section remain",
        nonzero == 1,
    ));
    let (sw, _) = multipliers("simplest-walker", &rs)?;
    rows.push(report(
        "AC-FA-3: simplest walker (slope 0.009) |λ|max at r = 0, .25, .5, .75, 1",
        list(&sw),
        "\"the walking more stable\" (l.2348)",
        sw[1..].iter().all(|m| *m < sw[0]),
    ));
    rows.extend(range_rows()?);
    rows.push(energy_rows(0.5)?);
    rows.extend(super::s8_2_1_cycles::rows()?);
    Ok(rows)
}

fn range_rows() -> Result<Vec<Comparison>, Error> {
    let ks: Vec<f64> = (0..41).map(|i| 0.5 + 0.025 * i as f64).collect();
    let steps = 20;
    let mut rows = Vec::new();
    for r in [0.25, 0.5] {
        let [s0, start, every] = ranges(r, &ks, steps)?;
        let formula = stretched(&s0, r);
        // Grid resolution of the stretched ends: 0.025 / (1 − r).
        let tol = 0.025 / (1.0 - r) + 1e-9;
        rows.push(report(
            format!("AC-FA-4: k on q̇1 that walk {steps} steps, only the start blended, r = {r}"),
            intervals_text(&start),
            format!(
                "1 + (k_range(0) − 1)/(1 − r) = {} (k_range(0) = {})",
                intervals_text(&formula),
                intervals_text(&s0)
            ),
            same(&start, &clip(&formula, &ks), tol),
        ));
        rows.push(report(
            format!("AC-FA-4: the same range, blended at every strike, r = {r}"),
            intervals_text(&every),
            format!(
                "the thesis's 1/(1 − r) enlargement: {}",
                intervals_text(&formula)
            ),
            same(&every, &clip(&formula, &ks), tol),
        ));
    }
    Ok(rows)
}

/// Intervals cut to the scanned grid.
fn clip(iv: &[(f64, f64)], ks: &[f64]) -> Vec<(f64, f64)> {
    let (lo, hi) = (ks[0], ks[ks.len() - 1]);
    iv.iter()
        .filter(|(a, b)| *b >= lo && *a <= hi)
        .map(|(a, b)| (a.max(lo), b.min(hi)))
        .collect()
}
