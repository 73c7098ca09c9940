//! The kneed walker's drawing (world coordinates, Y up) and its phase-portrait pairs.

use super::KneedWalker;
use crate::hybrid::Mode;
use crate::pose::{Drawing, Role, v2};

impl KneedWalker {
    /// Pairs `(q, q̇)` for phase portraits: stance, thigh, shank.
    pub fn phase_pairs(&self) -> Vec<(usize, usize)> {
        vec![(0, 3), (1, 4), (2, 5)]
    }

    /// The configuration in world coordinates (Y up): the slope, the stance leg, the
    /// swing thigh and shank, the point masses (with unequal legs, each leg's discs scaled
    /// by the cube root of its mass factor, so the heavier leg is seen in either stance);
    /// the focus is the hip.
    pub fn draw_at(&self, mode: Mode, x: &[f64]) -> Drawing {
        let mut d = Drawing::default();
        let (sg, cg) = self.slope.sin_cos();
        let (l, lt, ls) = (self.leg_length(), self.thigh_length(), self.shank_length());
        let q3 = if Self::is_knee_locked(mode) {
            x[1]
        } else {
            x[2]
        };
        let foot = (x[6] * cg, -x[6] * sg);
        d.line(
            v2(foot.0 - 4.0 * l * cg, foot.1 + 4.0 * l * sg),
            v2(foot.0 + 6.0 * l * cg, foot.1 - 6.0 * l * sg),
            Role::Ground,
        );
        let up = |th: f64, r: f64, from: (f64, f64)| (from.0 - r * th.sin(), from.1 + r * th.cos());
        let down =
            |th: f64, r: f64, from: (f64, f64)| (from.0 + r * th.sin(), from.1 - r * th.cos());
        let stance_knee = up(x[0], ls, foot);
        let hip = up(x[0], l, foot);
        let knee = down(x[1], lt, hip);
        let swing_foot = down(q3, ls, knee);
        let p = |a: (f64, f64)| v2(a.0, a.1);
        d.line(p(foot), p(stance_knee), Role::Stance);
        d.line(p(stance_knee), p(hip), Role::Stance);
        d.line(p(hip), p(knee), Role::Swing);
        d.line(p(knee), p(swing_foot), Role::Swing);
        let r = (0.04 * l) as f32;
        let (left, right) = self.leg_mass_factors();
        let (st, sw) = if Self::is_right_stance(mode) {
            (right, left)
        } else {
            (left, right)
        };
        let (rs, rw) = (r * st.cbrt() as f32, r * sw.cbrt() as f32);
        d.disc(p(hip), 1.5 * r, Role::Body);
        d.disc(p(up(x[0], self.a1, foot)), 0.5 * rs, Role::Stance);
        d.disc(p(up(x[0], ls + self.a2, foot)), 0.7 * rs, Role::Stance);
        d.disc(p(down(x[1], self.b2, hip)), 0.7 * rw, Role::Swing);
        d.disc(p(down(q3, self.b1, knee)), 0.5 * rw, Role::Swing);
        d.focus = p(hip);
        d
    }
}
