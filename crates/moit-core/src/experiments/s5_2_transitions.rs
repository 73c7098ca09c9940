//! Thesis 5.2.2's two transition methods as comparison rows (AC-TR-1, AC-TR-2 of the
//! chapter 5-7-8 spec), for section 5.2's experiment to list beside its motion graph.
//!
//! ```text
//!   AC-TR-1  ball-cpg (apex 5) → ball-cpg-height-15 (apex 15) at phases k/8 of the
//!            settled bounce after a bounce, ball and CPG state kept: apex 15 ± 0.01
//!            within 40 bounces; and 15 → 5 (5 ± 0.01). One row per phase and direction.
//!   AC-TR-2  rimless wheel at rest on two spokes: b = 0.4 for 1 s → rolling (θ̇⁺ within
//!            1e-6 of 1.0955); no pulse, and b = 0.3 < α - γ, → never moves; minimal T_b
//!            by bisection (the wheel's energy at the removal is then the upright's,
//!            ½ θ̇² + (g/l) cos θ = g/l); b = -0.3 from the cycle until θ̇⁺ < θ̇_min → rest.
//! ```
//!
//! A phase where the switch fails is a row that disagrees (the thesis expects every
//! phase to lie in the overlap); it is not retried. At phase 0 of 5 → 15 the new paddle,
//! three times as high, is above the ball that has just left the old one: the switch is
//! refused (see [`crate::transition::CpgSwitch`]).

use crate::Error;
use crate::models::RimlessWheel;
use crate::transition::{CpgSwitch, OffsetPulse, PulseFate};

use super::Comparison;

/// The phases of AC-TR-1: 8 evenly spaced in `[0, 1)`.
const PHASES: usize = 8;

/// Tolerance on the bisected `T_b` (s).
const T_B_TOL: f64 = 1e-6;

/// AC-TR-1's and AC-TR-2's rows.
pub(super) fn rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = cpg_rows()?;
    rows.extend(pulse_rows()?);
    Ok(rows)
}

/// AC-TR-1: one row per phase and direction.
fn cpg_rows() -> Result<Vec<Comparison>, Error> {
    let phases: Vec<f64> = (0..PHASES).map(|k| k as f64 / PHASES as f64).collect();
    let mut rows = Vec::new();
    for (from, to, apex) in [
        ("ball-cpg", "ball-cpg-height-15", 15.0),
        ("ball-cpg-height-15", "ball-cpg", 5.0),
    ] {
        let switch = CpgSwitch::builtin(from, to)?.target(apex, 0.01);
        for r in switch.sweep(&phases)? {
            let moit = match (r.crossings, &r.note) {
                (Some(n), _) => format!(
                    "{:.5} after {n} bounces",
                    r.measures.last().copied().unwrap_or(f64::NAN)
                ),
                (None, Some(why)) => why.clone(),
                (None, None) => format!(
                    "{:.5} after {} bounces (not settled)",
                    r.measures.last().copied().unwrap_or(f64::NAN),
                    r.measures.len()
                ),
            };
            rows.push(Comparison {
                quantity: format!(
                    "AC-TR-1: CPG switch {} → {apex} at phase {:.3} of the settled bounce",
                    r.before.round(),
                    r.phase
                ),
                moit,
                reference: format!("apex {apex} ± 0.01 within 40 bounces (state in O)"),
                agrees: r.reached,
            });
        }
    }
    Ok(rows)
}

/// AC-TR-2: the offset pulse on the rimless wheel at its defaults.
fn pulse_rows() -> Result<Vec<Comparison>, Error> {
    let wheel = RimlessWheel::default();
    let star = wheel.steady_speed().unwrap_or(f64::NAN);
    let pulse = OffsetPulse::new(wheel).offset(0.4);
    let on = pulse.clone().for_duration(1.0).run()?;
    let last = on.post_strike.last().copied().unwrap_or(f64::NAN);
    let mut rows = vec![Comparison {
        quantity:
            "AC-TR-2: from rest, b = 0.4 for 1 s, then removed: post-strike θ̇ after 60 strikes"
                .into(),
        moit: format!("{last:.9} ({:?})", on.fate),
        reference: format!("{star:.9} ± 1e-6 (rolling cycle)"),
        agrees: on.fate == PulseFate::Rolling && on.error.is_some_and(|e| e <= 1e-6),
    }];
    for (what, p) in [
        ("no pulse", OffsetPulse::new(wheel).for_duration(5.0)),
        (
            "b = 0.3 < α − γ for 5 s",
            OffsetPulse::new(wheel).offset(0.3).for_duration(5.0),
        ),
    ] {
        let r = p.run()?;
        rows.push(Comparison {
            quantity: format!("AC-TR-2: from rest, {what}: the wheel moves"),
            moit: format!("{:?}, moved: {}", r.fate, r.moved),
            reference: "never moves (rest)".into(),
            agrees: r.fate == PulseFate::Rest && !r.moved,
        });
    }
    rows.push(minimal_row(&pulse, wheel)?);
    let reverse = OffsetPulse::new(wheel)
        .offset(-0.3)
        .from_post_strike(star)
        .until_slower_than(wheel.vault_speed())
        .run()?;
    rows.push(Comparison {
        quantity: format!(
            "AC-TR-2: from the cycle, b = −0.3 until θ̇⁺ < θ̇_min = {:.4}, then removed",
            wheel.vault_speed()
        ),
        moit: format!(
            "{:?} (removed at t = {:.4} s after {} strike(s); {})",
            reverse.fate,
            reverse.t_removed.unwrap_or(f64::NAN),
            reverse.strikes_during,
            reverse.note
        ),
        reference: "comes to rest on two spokes".into(),
        agrees: reverse.fate == PulseFate::Rest,
    });
    Ok(rows)
}

/// The bisected minimal `T_b`: both ends of the bracket simulated, and the wheel's energy
/// at the shortest working pulse's removal that of the upright spoke.
fn minimal_row(pulse: &OffsetPulse, wheel: RimlessWheel) -> Result<Comparison, Error> {
    let b = pulse.minimal_duration(T_B_TOL)?;
    let fails = pulse.clone().for_duration(b.fails).run()?;
    let works = pulse.clone().for_duration(b.works).run()?;
    let x = &works.removed_at;
    let energy = 0.5 * x[1] * x[1] + wheel.g / wheel.l * x[0].cos();
    let upright = wheel.g / wheel.l;
    Ok(Comparison {
        quantity: "AC-TR-2: minimal T_b for b = 0.4 (bisected to 1e-6 s)".into(),
        moit: format!(
            "{:.6} s ({:.6} s rests, {} runs); energy at removal {energy:.6}",
            b.works, b.fails, b.runs
        ),
        reference: format!("shorter rests, longer rolls; energy at removal g/l = {upright:.6}"),
        agrees: fails.fate == PulseFate::Rest
            && works.fate == PulseFate::Rolling
            && x[0] < 0.0
            && (energy - upright).abs() < 1e-4 * upright,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row agrees but the refused phase-0 switch 5 → 15.
    #[test]
    fn the_transition_rows_agree_but_the_refused_phase() {
        let rows = rows().unwrap();
        assert_eq!(rows.len(), 2 * PHASES + 5);
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r.agrees, i != 0, "{r:?}");
        }
        assert!(rows[0].moit.contains("switch refused"), "{:?}", rows[0]);
    }
}
