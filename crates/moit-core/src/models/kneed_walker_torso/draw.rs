//! The torso walker's drawing (world coordinates, Y up) and its phase-portrait pairs.

use super::chain::chain_point;
use super::{KneedWalkerTorso, N, QT};
use crate::hybrid::Mode;
use crate::pose::{Drawing, Role, v2};

impl KneedWalkerTorso {
    /// Pairs `(q, q̇)`: stance, thigh, shank, torso, the two arms.
    pub fn phase_pairs(&self) -> Vec<(usize, usize)> {
        (0..5).map(|i| (i, i + N)).collect()
    }

    /// The legs as the kneed walker draws them, the torso from the hip to its mass, the
    /// shoulders and the arms as segments with discs at their masses; the focus is the hip.
    pub fn draw_at(&self, mode: Mode, x: &[f64]) -> Drawing {
        let mut legs = [0.0; 8];
        legs[..3].copy_from_slice(&x[..3]);
        legs[3..6].copy_from_slice(&x[N..N + 3]);
        legs[6] = x[Self::X_FOOT];
        let mut d = self.legs.draw_at(mode, &legs);
        let (q, qd) = self.angles_and_rates(mode, x);
        let foot = self.stance_foot(x);
        let l = self.legs.leg_length();
        let at = |c: [f64; N]| {
            let (p, _) = chain_point(&c, &q, &qd, foot);
            v2(p.0, p.1)
        };
        let hip = at([l, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let top = self.l_tor.max(self.l_sh);
        let neck = at([l, 0.0, 0.0, top, 0.0, 0.0]);
        let torso = at([l, 0.0, 0.0, self.l_tor, 0.0, 0.0]);
        let shoulder = at([l, 0.0, 0.0, self.l_sh, 0.0, 0.0]);
        d.line(hip, neck, Role::Body);
        let r = (0.04 * l) as f32;
        d.disc(torso, 1.6 * r, Role::Body);
        for (arm, role) in [(4, Role::Swing), (5, Role::Stance)] {
            let mut c = [l, 0.0, 0.0, self.l_sh, 0.0, 0.0];
            c[arm] = -self.l_arm;
            let hand = at(c);
            d.line(shoulder, hand, role);
            d.disc(hand, 0.6 * r, role);
        }
        debug_assert!(q[QT].is_finite());
        d
    }
}
