//! Thesis 6.2.2 (fig. 6.20-6.33): walking retargeting. The entrained walker of
//! `scenarios/kneed-walker-cpg-slope.toml` (the same CPG throughout) keeps a stable limit cycle
//! when its body changes: the mass distribution ratio `α_m = m_h / m_s` (0.3, 5, 14; the
//! default is 10), the leg length ratio `α_l = l_t / l_s` (0.5, 0.7, 1.3; default 1), each
//! keeping the total mass and the leg length, and the slope. The unbalanced ratio `α_b`
//! (left/right leg mass, a period-two gait) is in tests/thesis_6_2_2_unbalanced.rs.
//!
//! Each body's cycle: Newton on the step map (10 free coordinates just after heel
//! strike), continued from the stored entrained cycle of the default body in 12 geometric
//! steps of the ratio (`KneedWalkerCpg::continued_cycle`, which `moit reproduce` and the
//! app's experiments window use too); each slope's from its interpolated initial state.

use moit::analysis::{FixedPoint, NewtonOptions};
use moit::integrate::Method;
use moit::models::walker_cpg::{
    EntrainedCycle, length_ratio, mass_ratio, with_length_ratio, with_mass_ratio,
};
use moit::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;
use moit::sim::SimOptions;

fn opts() -> SimOptions {
    SimOptions {
        t_max: 5.0,
        ..SimOptions::with_method(Method::dop853(1e-10))
    }
}

/// The entrained walker of `scenarios/kneed-walker-cpg-slope.toml` (0.0504 rad).
fn base() -> KneedWalkerCpg {
    let s = Scenario::builtin("kneed-walker-cpg-slope").unwrap();
    let mut defaults = ModelKind::KneedWalkerCpg.default_params();
    defaults.set("slope", 0.0504).unwrap();
    assert_eq!(s.params, defaults);
    KneedWalkerCpg::from_params(&s.params)
}

struct Row {
    what: String,
    fp: FixedPoint,
    step: f64,
}

fn newton() -> NewtonOptions {
    NewtonOptions {
        tol: 1e-7,
        ..NewtonOptions::default()
    }
}

fn row(what: String, c: EntrainedCycle) -> Row {
    Row {
        what,
        fp: c.fixed_point,
        step: c.step_length,
    }
}

/// The entrained cycle of `m` by Newton from `guess` (free coordinates).
fn cycle_from(what: &str, m: &KneedWalkerCpg, guess: &[f64]) -> Result<Row, String> {
    m.entrained_cycle(guess, opts(), &newton())
        .map(|c| row(what.to_string(), c))
        .map_err(|e| format!("{what}: {e}"))
}

/// Continuation in a ratio: from the default body's stored cycle to `body(target)` in
/// 12 geometric steps of the ratio (`KneedWalkerCpg::continued_cycle`).
fn continued(
    what: String,
    m: &KneedWalkerCpg,
    from: f64,
    target: f64,
    body: impl Fn(f64) -> KneedWalker,
) -> Result<Row, String> {
    let guess = KneedWalkerCpg::SLOPE_FIXED_POINT;
    m.continued_cycle(&guess, from, target, 12, opts(), &newton(), body)
        .map(|c| row(what.clone(), c))
        .map_err(|e| format!("{what} ({e})"))
}

fn table(title: &str, rows: &[Row]) {
    println!(
        "{title}\n{:<22} {:>9} {:>9} {:>9} {:>11}",
        "", "period", "step", "speed", "|mult| max"
    );
    for r in rows {
        println!(
            "{:<22} {:>9.5} {:>9.5} {:>9.5} {:>11.4}",
            r.what,
            r.fp.period,
            r.step,
            r.step / r.fp.period,
            r.fp.max_abs_multiplier()
        );
    }
}

fn assert_walks(r: &Row) {
    assert!(r.fp.is_stable(), "{}: {:?}", r.what, r.fp.multipliers);
    assert!(
        r.step > 0.05 && r.fp.period > 0.2,
        "{}: step {}",
        r.what,
        r.step
    );
}

#[test]
fn fig_6_20_to_6_23_mass_distribution_ratio() {
    let m = base();
    let w = *m.walker();
    assert!((mass_ratio(&w) - 10.0).abs() < 1e-12);
    let rows: Vec<Row> = [0.3, 5.0, 10.0, 14.0]
        .iter()
        .map(|&a| {
            let v = with_mass_ratio(&w, a);
            assert!((v.total_mass() - w.total_mass()).abs() < 1e-12);
            continued(format!("alpha_m = {a}"), &m, 10.0, a, |r| {
                with_mass_ratio(&w, r)
            })
            .unwrap()
        })
        .collect();
    table(
        "slope 0.0504, mass distribution ratio (thesis fig. 6.20)",
        &rows,
    );
    // 5, 10, 14: stable. A heavier hip walks with a bigger step, faster (thesis: bigger
    // step, slower q̇).
    rows[1..].iter().for_each(assert_walks);
    assert!(rows[1].step < rows[2].step && rows[2].step < rows[3].step);
    // 0.3 (a hip much lighter than a shank): the period-one cycle exists but has lost
    // its stability through a flip (a multiplier below -1): not reproduced.
    let flip = rows[0].fp.multipliers[0];
    assert!(flip.0 < -1.0 && flip.1.abs() < 1e-9, "{flip:?}");
}

#[test]
fn fig_6_24_to_6_27_leg_length_ratio() {
    let m = base();
    let w = *m.walker();
    assert!((length_ratio(&w) - 1.0).abs() < 1e-12);
    let rows: Vec<Result<Row, String>> = [0.5, 0.7, 1.0, 1.3]
        .iter()
        .map(|&a| {
            let v = with_length_ratio(&w, a);
            assert!((v.leg_length() - w.leg_length()).abs() < 1e-12);
            continued(format!("alpha_l = {a}"), &m, 1.0, a, |r| {
                with_length_ratio(&w, r)
            })
        })
        .collect();
    let ok: Vec<Row> = rows
        .iter()
        .filter_map(|r| r.as_ref().ok())
        .map(|r| Row {
            what: r.what.clone(),
            fp: r.fp.clone(),
            step: r.step,
        })
        .collect();
    table("slope 0.0504, leg length ratio (thesis fig. 6.24)", &ok);
    // 0.7, 1, 1.3: stable.
    assert_eq!(ok.len(), 3);
    ok.iter().for_each(assert_walks);
    // 0.5 (a shank twice the thigh): the cycle followed from 1 ends near 0.59, where the
    // knee hyperextends after the strike: not reproduced.
    let e = rows[0].as_ref().err().unwrap();
    println!("{e}");
    assert!(e.contains("hyperextended"), "{e}");
}

#[test]
fn fig_6_30_to_6_33_slopes() {
    let m = base();
    let rows: Vec<Row> = [0.0, 0.02, 0.0504, 0.08]
        .iter()
        .map(|&s| {
            let v = KneedWalker {
                slope: s,
                ..*m.walker()
            };
            let y = m.with_walker(v).default_initial().1;
            let y: Vec<f64> = moit::models::walker_cpg::STEP_MAP_FREE
                .iter()
                .map(|&i| y[i])
                .collect();
            cycle_from(&format!("slope = {s}"), &m.with_walker(v), &y).unwrap()
        })
        .collect();
    table("slopes (thesis fig. 6.30)", &rows);
    rows.iter().for_each(assert_walks);
    // The bigger the slope, the bigger the step and the higher the speed (thesis 6.2.2).
    for p in rows.windows(2) {
        assert!(p[1].step > p[0].step, "{} vs {}", p[1].what, p[0].what);
        assert!(
            p[1].step / p[1].fp.period > p[0].step / p[0].fp.period,
            "{} vs {}",
            p[1].what,
            p[0].what
        );
    }
}
