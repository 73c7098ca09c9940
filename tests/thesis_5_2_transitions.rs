//! Thesis 5.2.2 (figs. 5.6, 5.7): the two transition methods (../shared/SPEC-CH5-7-8.md
//! §1.3: AC-TR-1, switching the ball's CPG where the entrained basins overlap; AC-TR-2,
//! an offset pulse that starts a resting rimless wheel rolling, and one that stops it).

use moit::models::RimlessWheel;
use moit::transition::{CpgSwitch, CpgSwitchReport, OffsetPulse, PulseFate};

/// The 8 evenly spaced phases of AC-TR-1.
fn phases() -> Vec<f64> {
    (0..8).map(|k| k as f64 / 8.0).collect()
}

fn sweep(from: &str, to: &str, apex: f64) -> Vec<CpgSwitchReport> {
    CpgSwitch::builtin(from, to)
        .unwrap()
        .target(apex, 0.01)
        .sweep(&phases())
        .unwrap()
}

/// AC-TR-1, 5 → 15: from phase 1/8 on, the ball climbs to 15 ± 0.01 within 40 bounces
/// (24-31 of them), CPG and ball state kept. At phase 0, just after a bounce, the
/// switched paddle (its output gain ×3) would start above the ball: the switch is
/// refused and reported as a failure.
#[test]
fn the_cpg_switch_lifts_the_ball_to_15_at_every_phase_but_the_bounce() {
    let reports = sweep("ball-cpg", "ball-cpg-height-15", 15.0);
    assert_eq!(reports.len(), 8);
    for r in &reports {
        assert!((r.before - 5.0).abs() < 1e-3, "{r:?}");
        assert!((r.period - 1.9996).abs() < 1e-3, "{r:?}");
    }
    let refused = &reports[0];
    assert!(!refused.reached && refused.crossings.is_none());
    let note = refused.note.as_deref().unwrap();
    assert!(
        note.contains("switch refused") && note.contains("above the paddle"),
        "{note}"
    );
    assert!(
        refused.summary().contains("failed"),
        "{}",
        refused.summary()
    );
    for r in &reports[1..] {
        assert!(r.reached, "{}", r.summary());
        let n = r.crossings.unwrap();
        assert!((20..=35).contains(&n), "{}", r.summary());
        assert!(r.measures[n - 1..].iter().all(|m| (m - 15.0).abs() <= 0.01));
        assert!((r.measures[n - 2] - 15.0).abs() > 0.01);
        // The state kept is the apex-5 cycle's: the ball below 5.01 and not yet the CPG's.
        assert_eq!(r.state.len(), 6);
        assert!(r.state[0] < 5.01, "{r:?}");
    }
}

/// AC-TR-1, 15 → 5: every phase (phase 0 included: the new paddle is below the ball)
/// settles at 5 ± 0.01 within 40 bounces.
#[test]
fn the_cpg_switch_lowers_the_ball_to_5_at_every_phase() {
    for r in sweep("ball-cpg-height-15", "ball-cpg", 5.0) {
        assert!((r.before - 15.0).abs() < 1e-3, "{r:?}");
        assert!(r.reached, "{}", r.summary());
        assert!(r.crossings.unwrap() <= 40, "{}", r.summary());
        assert!((r.measures.last().unwrap() - 5.0).abs() <= 0.01);
    }
}

/// AC-TR-2: b = 0.4 (> α - γ) for 1 s from rest, then removed: the wheel rolls on to its
/// cycle, the post-strike speed within 1e-6 of cot(2α) √(4 (g/l) sin α sin γ) = 1.0955.
#[test]
fn an_offset_pulse_starts_the_resting_wheel_rolling() {
    let w = RimlessWheel::default();
    let star = (4.0 * w.g / w.l * w.alpha.sin() * w.slope.sin()).sqrt() / (2.0 * w.alpha).tan();
    assert!((star - 1.0955).abs() < 1e-4);
    let r = OffsetPulse::new(w)
        .offset(0.4)
        .for_duration(1.0)
        .run()
        .unwrap();
    assert!(r.moved);
    assert_eq!(r.fate, PulseFate::Rolling, "{r:?}");
    assert!((r.post_strike.last().unwrap() - star).abs() < 1e-6, "{r:?}");
    assert_eq!(r.t_removed, Some(1.0));
}

/// AC-TR-2: without the pulse (and with one too weak to tip it, b = 0.3 < α - γ = 0.3127)
/// the wheel never leaves its two spokes; nudged off them with too little speed to vault
/// (θ̇⁺ = 0.5 < θ̇_min) the plain wheel rocks back to rest (a pile-up of strikes).
#[test]
fn without_the_pulse_the_wheel_stays_at_rest() {
    let w = RimlessWheel::default();
    assert!((w.alpha - w.slope - 0.3127).abs() < 1e-4);
    for b in [0.0, 0.3] {
        let r = OffsetPulse::new(w)
            .offset(b)
            .for_duration(5.0)
            .run()
            .unwrap();
        assert_eq!(r.fate, PulseFate::Rest, "b = {b}: {r:?}");
        assert!(!r.moved && r.post_strike.is_empty(), "b = {b}");
    }
    let nudged = OffsetPulse::new(w).from_post_strike(0.5).run().unwrap();
    assert_eq!(nudged.fate, PulseFate::Rest, "{nudged:?}");
    assert!(nudged.note.contains("Zeno"), "{}", nudged.note);
}

/// AC-TR-2: the bisected minimal T_b (0.48657 s at b = 0.4) lies between a pulse that
/// leaves the wheel at rest and one that starts it rolling, and at that pulse's removal
/// the wheel has just the energy to reach the upright spoke, ½ θ̇² + (g/l) cos θ = g/l.
#[test]
fn the_minimal_pulse_is_bisected_between_a_failure_and_a_success() {
    let w = RimlessWheel::default();
    let pulse = OffsetPulse::new(w).offset(0.4);
    let b = pulse.minimal_duration(1e-5).unwrap();
    assert!(b.works - b.fails <= 1e-5 && b.fails < b.works, "{b:?}");
    assert!((b.works - 0.48657).abs() < 2e-5, "{b:?}");
    let fails = pulse.clone().for_duration(b.fails).run().unwrap();
    let works = pulse.clone().for_duration(b.works).run().unwrap();
    assert_eq!(fails.fate, PulseFate::Rest, "{fails:?}");
    assert_eq!(works.fate, PulseFate::Rolling, "{works:?}");
    let x = &works.removed_at;
    assert!(x[0] < 0.0, "removed before the upright spoke: {x:?}");
    let energy = 0.5 * x[1] * x[1] + w.g / w.l * x[0].cos();
    assert!((energy - w.g / w.l).abs() < 1e-3, "{energy}");
}

/// AC-TR-2 reverse: from the rolling cycle, b = -0.3 until a strike leaves θ̇ below
/// θ̇_min = √(2 (g/l)(1 - cos(α - γ))) = 0.9754, then removed: the wheel comes to rest.
#[test]
fn a_reverse_pulse_brings_the_rolling_wheel_to_rest() {
    let w = RimlessWheel::default();
    let v_min = w.vault_speed();
    assert!((v_min - 0.9754).abs() < 1e-4);
    let r = OffsetPulse::new(w)
        .offset(-0.3)
        .from_post_strike(w.steady_speed().unwrap())
        .until_slower_than(v_min)
        .run()
        .unwrap();
    assert!(r.t_removed.is_some() && r.removed_at[1] < v_min, "{r:?}");
    assert_eq!(r.fate, PulseFate::Rest, "{r:?}");
    assert!(r.post_strike.iter().all(|v| *v < v_min), "{r:?}");
}
