//! What the flows and the strikes keep (AC-TO-1), measured from the point masses and not
//! from the impact maps, so that a wrong map shows: the shaped energy over the swing
//! phases (with `torso_reaction = none` the torso torque is a potential force, so the
//! energy with `−k m l g cos q_t` added is a first integral) and the angular momenta each
//! strike must keep (module docs). Shared by tests/thesis_8_3_torso.rs and the 8.3
//! experiment.

use super::{KneedWalkerTorso, Part, PointMass};
use crate::hybrid::{Invariants, Mode};
use crate::sim::{EventLog, EventRecord, SimOptions, Simulation};

/// `Σ m (r − P) × v` about `about` over the masses `keep` selects.
pub fn momentum(masses: &[PointMass], about: (f64, f64), keep: impl Fn(Part) -> bool) -> f64 {
    masses
        .iter()
        .filter(|m| keep(m.part))
        .map(|m| m.m * ((m.pos.0 - about.0) * m.vel.1 - (m.pos.1 - about.1) * m.vel.0))
        .sum()
}

fn hip(masses: &[PointMass]) -> (f64, f64) {
    masses
        .iter()
        .find(|m| m.part == Part::Hip)
        .map_or((f64::NAN, f64::NAN), |m| m.pos)
}

fn is_upper(p: Part) -> bool {
    matches!(p, Part::Torso | Part::Arm(_))
}

impl KneedWalkerTorso {
    /// The shoulder in world coordinates, on the segment hip-torso.
    fn shoulder(&self, masses: &[PointMass]) -> (f64, f64) {
        let h = hip(masses);
        let t = masses
            .iter()
            .find(|m| m.part == Part::Torso)
            .map_or((f64::NAN, f64::NAN), |m| m.pos);
        let r = self.l_sh / self.l_tor;
        (h.0 + r * (t.0 - h.0), h.1 + r * (t.1 - h.1))
    }

    /// Each momentum strike `ev` must keep, `(name, after − before)`: the upper body's
    /// about the hip and each arm's about its shoulder at both strikes; at the knee strike
    /// the whole body's about the stance foot and the swing leg's about the hip; at the
    /// heel strike the whole body's about the new contact and the old stance leg's (the
    /// new swing leg) about the hip.
    pub fn strike_momentum_jumps(&self, ev: &EventRecord) -> Vec<(&'static str, f64)> {
        let Some(mode_after) = ev.mode_after else {
            return Vec::new();
        };
        let mb = self.point_masses(ev.mode_before, &ev.x_before);
        let ma = self.point_masses(mode_after, &ev.x_after);
        let (hb, ha) = (hip(&mb), hip(&ma));
        let (sb, sa) = (self.shoulder(&mb), self.shoulder(&ma));
        let jump = |about: ((f64, f64), (f64, f64)),
                    before: &dyn Fn(Part) -> bool,
                    after: &dyn Fn(Part) -> bool| {
            momentum(&ma, about.1, after) - momentum(&mb, about.0, before)
        };
        let mut out = vec![
            (
                "upper body about the hip",
                jump((hb, ha), &is_upper, &is_upper),
            ),
            (
                "arm a about its shoulder",
                jump((sb, sa), &|p| p == Part::Arm(0), &|p| p == Part::Arm(0)),
            ),
            (
                "arm b about its shoulder",
                jump((sb, sa), &|p| p == Part::Arm(1), &|p| p == Part::Arm(1)),
            ),
        ];
        let all = |_: Part| true;
        if ev.guard_name == "knee-strike" {
            let foot = self.stance_foot(&ev.x_before);
            out.push((
                "whole body about the stance foot",
                jump((foot, foot), &all, &all),
            ));
            let swing = |p| p == Part::SwingLeg;
            out.push(("swing leg about the hip", jump((hb, ha), &swing, &swing)));
        } else {
            let contact = self.stance_foot(&ev.x_after);
            out.push((
                "whole body about the new contact",
                jump((contact, contact), &all, &all),
            ));
            out.push((
                "old stance leg about the hip",
                jump((hb, ha), &|p| p == Part::StanceLeg, &|p| {
                    p == Part::SwingLeg
                }),
            ));
        }
        out
    }
}

/// What [`energy_and_momenta`] saw over a run of strikes.
#[derive(Debug, Clone, Default)]
pub struct StrikeCheck {
    /// The largest change of the energy within a swing phase (J).
    pub drift: f64,
    /// The energy just before and just after each strike (J).
    pub energies: Vec<(f64, f64)>,
    /// The largest `|jump|` of the momenta each strike keeps (kg m²/s).
    pub worst_jump: f64,
    /// The strikes.
    pub log: EventLog,
}

/// Run `w` from `(mode, x)` over `strikes` events, the energy sampled every 0.01 s and
/// compared with its value at the start of the phase, each strike's momenta compared
/// across it ([`KneedWalkerTorso::strike_momentum_jumps`]). Stops early on a fall.
pub fn energy_and_momenta(
    w: KneedWalkerTorso,
    mode: Mode,
    x: &[f64],
    strikes: usize,
    options: SimOptions,
) -> Result<StrikeCheck, crate::Error> {
    let mut sim = Simulation::new(w, mode, x, options)?;
    let mut c = StrikeCheck::default();
    let mut e_start = w.energy(mode, x);
    while c.log.events.len() < strikes {
        if sim.run_until(sim.time() + 0.01, &mut c.log).is_some() && c.log.events.len() < strikes {
            break;
        }
        let seen = c.energies.len();
        for ev in &c.log.events[seen..] {
            let before = w.energy(ev.mode_before, &ev.x_before);
            c.drift = c.drift.max((before - e_start).abs());
            let Some(after) = ev.mode_after else { break };
            e_start = w.energy(after, &ev.x_after);
            c.energies.push((before, e_start));
            for (_, j) in w.strike_momentum_jumps(ev) {
                c.worst_jump = c.worst_jump.max(j.abs());
            }
        }
        if c.energies.len() == seen {
            c.drift = c
                .drift
                .max((w.energy(sim.mode(), sim.state()) - e_start).abs());
        }
    }
    Ok(c)
}
