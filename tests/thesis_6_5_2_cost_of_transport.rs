//! Thesis 6.5.2, eq. 6.7 and table 6.1: the cost of transport of the CPG (neural cost),
//! of the offset action (action cost) and of both through one actuator (net cost),
//! `c = ∫|ω u| dt / (m g d)` over one stable cycle, for ground gradients and offsets
//! (`moit::cost`). The offset acts on the entrained walker through
//! `Symmetric<KneedWalkerCpg>`; its gait is the entrained gait of slope
//! `ground + offset` (found by continuation in the slope) rotated onto the ground.
//!
//! Two rows are computed here (level ground with offsets 0.03 and 0.06) to keep the
//! debug run short; the whole table is experiment "6.5.2" (`tests/experiments.rs`,
//! `moit reproduce --section 6.5.2`).

use moit::cost::{TABLE_6_1, cost_of_transport, offset_cost, table_6_1_row};
use moit::models::walker_actions::{entrained_gait, offset_gait};
use moit::models::walker_cpg::STEP_MAP_FREE;
use moit::models::{KneedWalker, KneedWalkerCpg};
use moit::scenario::Scenario;
use moit::sim::SimOptions;

fn model() -> KneedWalkerCpg {
    KneedWalkerCpg::from_params(&Scenario::builtin("kneed-walker-cpg").unwrap().params)
}

fn opts() -> SimOptions {
    SimOptions::default()
}

#[test]
fn table_6_1_action_cost_is_the_offset_and_the_neural_cost_stays() {
    let m = model();
    let row = |g: f64, r: f64| {
        TABLE_6_1
            .iter()
            .find(|t| t.gradient == g && t.offset == r)
            .unwrap()
    };
    let c3 = table_6_1_row(&m, row(0.0, 0.03), opts()).unwrap();
    let c6 = table_6_1_row(&m, row(0.0, 0.06), opts()).unwrap();
    for (b, c) in [(0.03f64, c3), (0.06, c6)] {
        eprintln!(
            "level ground, offset {b}: action {:.4} neural {:.4} net {:.4} (work: action {:.5}, neural {:.5}); step {:.4} m, period {:.4} s",
            c.action, c.neural, c.net, c.action_work, c.neural_work, c.step_length, c.period
        );
        // Energy balance over a cycle: the action supplies what gravity would on the
        // slope b, sin(0 + b) - sin(0) per unit weight and distance ...
        assert!(
            (c.action_work - b.sin()).abs() < 1e-5,
            "{} vs {}",
            c.action_work,
            b.sin()
        );
        // ... with a power of one sign, so its cost is that work: the thesis's "action
        // cost increases linearly with the offset" (table 6.1: 0.030, 0.061).
        assert!((c.action - c.action_work).abs() < 1e-9, "{c:?}");
        // One actuator: the net cost lies between |action - neural| and their sum.
        assert!(c.net <= c.action + c.neural + 1e-12 && c.net >= (c.action - c.neural).abs());
        // The neural cost is of the thesis's size (0.020, 0.021).
        assert!((0.015..0.04).contains(&c.neural), "{c:?}");
    }
    assert!((c6.action / c3.action - 2.0).abs() < 0.01);
    // About constant (thesis: 0.020 and 0.021).
    assert!((c6.neural / c3.neural - 1.0).abs() < 0.1);
    // Ground and offset enter through their sum only (the offset is exact): the neural
    // cost on level ground with offset 0.03 is the CPG's cost of the 0.03 rad gait.
    let on_slope = offset_cost(&m, 0.03, 0.0, opts()).unwrap();
    assert!(on_slope.action == 0.0 && on_slope.action_work == 0.0);
    assert!(
        (on_slope.neural - c3.neural).abs() < 1e-6,
        "{on_slope:?} vs {c3:?}"
    );
    assert!((on_slope.step_length - c3.step_length).abs() < 1e-7);
    assert!((on_slope.period - c3.period).abs() < 1e-7);
}

#[test]
fn the_steep_gait_by_continuation_is_the_cycle_the_walker_settles_on() {
    let m = model();
    let steep = m.with_walker(KneedWalker {
        slope: 0.08,
        ..*m.walker()
    });
    let (_, x0) = steep.default_initial();
    let map = steep.step_map(&x0, opts()).unwrap();
    // Continuation walks the slope up in steps of 0.01 rad: a stable gait.
    let fp = entrained_gait(&m, 0.08, opts()).unwrap();
    let p = map.apply(&fp.y).unwrap();
    eprintln!(
        "entrained gait of 0.08 rad: period {:.4} s, step {:.4} m, |lambda|max {:.4}",
        fp.period,
        p.x[6],
        fp.max_abs_multiplier()
    );
    assert!(fp.is_stable());
    let residual =
        p.y.iter()
            .zip(&fp.y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    assert!(residual < 1e-7, "{residual}");
    // The same cycle as the walker settles on from the model's default start (the
    // stored gaits interpolated: an independent route; the slowest multiplier is about
    // 0.5, so 40 steps bring it within 1e-9).
    let mut y: Vec<f64> = STEP_MAP_FREE.iter().map(|&i| x0[i]).collect();
    for _ in 0..40 {
        y = map.apply(&y).unwrap().y;
    }
    let settled = y
        .iter()
        .zip(&fp.y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(settled < 1e-6, "{settled}");
    // On the heel-strike section of 0.08 rad.
    assert!((fp.y[0] + fp.y[1] + 2.0 * 0.08).abs() < 1e-9);
    // Rotated by 0.08 onto level ground it is a cycle of the offset walker, with the same
    // period and multipliers (the offset is exact), and its action cost is sin 0.08.
    let (sys, cycle) = offset_gait(&m, 0.0, 0.08, &fp, opts()).unwrap();
    assert!((cycle.period - fp.period).abs() < 1e-7);
    // (The multipliers come from finite differences of a map with the CPG's [s]+ kinks,
    // which scatter by a few 1e-3: the largest modulus of this gait's Jacobian is 0.3921,
    // 0.3925, 0.3907 with steps 1e-4, 3e-5, 1e-5 and 0.3875 to 0.417 with smaller ones,
    // and moves by 1e-3 when the guard samples change the event brackets' rounding. The
    // two rotated copies agree within that: 0.3887 and 0.3921.)
    assert!(
        (cycle.max_abs_multiplier() - fp.max_abs_multiplier()).abs() < 5e-3,
        "{} vs {}",
        cycle.max_abs_multiplier(),
        fp.max_abs_multiplier()
    );
    assert!((cycle.y[0] - fp.y[0] - 0.08).abs() < 1e-7);
    let c = cost_of_transport(&sys, &cycle, opts()).unwrap();
    assert!((c.action_work - 0.08f64.sin()).abs() < 1e-5, "{c:?}");
    // On 0.0504 rad (no continuation: the stored gait itself) it is the stored gait.
    let back = entrained_gait(&m, 0.0504, opts()).unwrap();
    let d = back
        .y
        .iter()
        .zip(&KneedWalkerCpg::SLOPE_FIXED_POINT)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-7, "{d}");
}
