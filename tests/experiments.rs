//! Every experiment `moit reproduce` reports agrees with the thesis (or the cited source)
//! within its stated tolerance, except the disagreements listed in [`KNOWN`], which must
//! still disagree (so a fix has to update the list, docs/experiments.md and the report).

/// `(section, start of the quantity)` of the rows where moit disagrees with the thesis:
///
/// - 5.2: switching the ball's CPG from the apex-5 to the apex-15 parameters exactly at
///   the bounce (phase 0) puts the ball below the new paddle's position: the switch is
///   refused as an invalid state; at the 7 other phases it reaches 15 within 31 bounces.
/// - 6.2.1: after a push or a pull on level ground the entrained walker's rhythm is back
///   within 2% in at most 5 steps, but its step length needs 6-17 steps to stay within
///   5% (the level gait's slow speed mode, |λ| = 0.876); the thesis sees the whole gait
///   back "within next a few period". From the slope gait (|λ|max 0.534) the stride is
///   back in 0-2 steps, and those rows agree.
/// - 6.4.2: on the thesis's terrain walked from 0.08 to 0.4 rad (each change 0.09-0.12
///   rad steeper) the entrained walker with the look-ahead offset alone falls at the
///   first corner: moit's CPG absorbs 0.052 rad towards steeper (the passive walker
///   0.026), the thesis's never let the state escape. With the capture controller (the
///   offset from the post-strike state) it crosses that order, and that row agrees.
/// - 6.2.2: two of the thesis's retargeted bodies have no stable entrained cycle here
///   (tests/thesis_6_2_2_retargeting.rs): at `α_m = 0.3` (a hip much lighter than a shank)
///   the period-one cycle followed from `α_m = 10` exists but has lost its stability
///   through a flip (a multiplier of -1.08); at `α_l = 0.5` (a shank twice the thigh)
///   the cycle followed from `α_l = 1` ends near 0.59, where the knee hyperextends just
///   after the heel strike.
/// - 7.3: the `support-leg` go (the thesis's rule: the stance leg's rate from the hip's
///   speed, the swing leg's the cycle's) walks back onto the level gait from 0.9-1.2 of
///   the gait's hip speed, not from 0.8 as the spec expected: slower, the swing leg is
///   too fast for the stance leg and the knee hyperextends (the level gait recovers
///   pulls of at most +0.05 rad/s on q̇1, 6.2.1). The `scaled` rule is exact at any pace.
/// - 8.2.1: foot actuation on the simplest walker (slope 0.009) destabilises its gait:
///   |λ|max 0.589 at r = 0, 1.63 at r = 0.25, 6.05 at r = 1 (the blend fixes the
///   velocities, and the positions' map alone is unstable); on the kneed walker it falls
///   0.655 → 0.297 at r = 0.75 (0.424 at r = 1), as the thesis says.
/// - 8.2.2: the PD sway (α0 = 0.05, k_p 40, k_d 8) with the 3-D clearance walks 120 steps
///   on a period-one cycle (alternate steps equal to 1e-13): the pendulum settles on its
///   lean towards the stance side within each step, which lifts the swing foot, so the
///   clearance never advances the strike and fig. 8.8's split does not appear.
const KNOWN: &[(&str, &str)] = &[
    ("5.2", "AC-TR-1: CPG switch 5 → 15 at phase 0.000"),
    ("8.2.1", "AC-FA-3: simplest walker"),
    ("8.2.2", "AC-SY-3: PD sway"),
    ("7.3", "support-leg go: start speeds"),
    ("6.2.1", "steps until the step length stays within"),
    ("6.2.2", "alpha_m = 0.3 "),
    ("6.2.2", "alpha_l = 0.5 "),
    (
        "6.4.2",
        "entrained + look-ahead, slopes 0.08, 0.17, 0.28, 0.4",
    ),
];

#[test]
fn every_reproduced_experiment_agrees() {
    let mut known_seen = 0;
    for section in moit::experiments::SECTIONS {
        let e = moit::experiments::run(section).unwrap();
        assert!(!e.rows.is_empty(), "{section}");
        for r in &e.rows {
            eprintln!(
                "{section}: {}: moit {} vs {}",
                r.quantity, r.moit, r.reference
            );
            let known = KNOWN
                .iter()
                .any(|(s, q)| s == section && r.quantity.starts_with(q));
            if known {
                known_seen += 1;
            }
            assert_eq!(
                r.agrees, !known,
                "{section}: {} = {} vs {}",
                r.quantity, r.moit, r.reference
            );
        }
        assert!(e.trace.is_none_or(|(_, t, _, _)| t.rows.len() > 10));
        match *section {
            // All eight rows of table 6.1 and the two claims.
            "6.5.2" => assert_eq!(e.rows.len(), moit::cost::TABLE_6_1.len() + 2),
            // Three bodies per ratio (α_m, α_l, α_b), three slopes, the step's trend.
            "6.2.2" => assert_eq!(e.rows.len(), 13),
            // The passive walker on two slopes, the offset on three, the speed action twice.
            "6.3" => assert_eq!(e.rows.len(), 7),
            // AC-TO-1, 2, 3, the sweep and its frequencies, the damped cycle, AC-TO-5, the
            // arms, the staggered integrator's order.
            "8.3" => assert_eq!(e.rows.len(), 9),
            // AC-FI-1 (2), AC-FI-2 (2), AC-FI-3 (3 per sign), AC-FI-4, 5, 6, 7.
            "8.4" => assert_eq!(e.rows.len(), 14),
            // Per world: swims, straight, two turns, the speed and energy ratios.
            "8.4.1" => assert_eq!(e.rows.len(), 12),
            // The four panels of fig. 6.46 and the CPG on 0.06 rad.
            "6.5.1" => assert!(
                e.rows
                    .iter()
                    .any(|r| r.quantity.starts_with("(d) CPG + offset"))
            ),
            _ => {}
        }
    }
    assert_eq!(known_seen, KNOWN.len());
    for s in ["6.2.1", "6.2.2", "6.3", "6.4.2", "6.5.1", "6.5.2"] {
        assert!(moit::experiments::SECTIONS.contains(&s), "{s}");
    }
    assert!(moit::experiments::run("9.9").is_err());
}

/// The app's "Basin of the running gait" on every built-in scenario: a basin containing
/// the cycle itself (k = 1), or the reason there is none; never a panic.
#[test]
fn every_builtin_scenario_has_a_basin_or_a_reason() {
    let mut with_basin = Vec::new();
    for (name, _) in moit::scenario::BUILTIN {
        let s = moit::scenario::Scenario::builtin(name).unwrap();
        match moit::experiments::stance_rate_basin(&s, 0.5, 1.5, 21) {
            Ok(Some((lo, hi, n))) => {
                eprintln!("{name}: k from {lo} to {hi} ({n} of 21)");
                assert!(lo <= 1.0 && 1.0 <= hi && n >= 1, "{name}");
                with_basin.push(*name);
            }
            Ok(None) => panic!("{name}: a stable cycle whose own start does not return"),
            Err(e) => {
                eprintln!("{name}: {e}");
                assert!(!e.is_empty());
            }
        }
    }
    for name in ["kneed-walker", "kneed-walker-cpg", "rimless-wheel"] {
        assert!(with_basin.contains(&name), "{name}: {with_basin:?}");
    }
}
