//! The kneed walker's impacts (the module docs give the equations): the knee strike, which
//! locks the knee keeping the angular momenta `Sᵀ M q̇`, and the heel strike,
//! `J⁺ q̇⁺ = J⁻ q̇⁻`, which swaps the legs.

use nalgebra::{Matrix2, Vector2, Vector3};

use super::{KNEE_FREE, KNEE_LOCKED, KneedWalker, LegMasses};
use crate::hybrid::Mode;

impl KneedWalker {
    /// Velocities `[q̇1⁺, q̇2⁺]` (with `q̇3⁺ = q̇2⁺`) just after a knee strike from the
    /// knee-free state `(q, qd)`, left leg in stance (for either leg,
    /// [`Self::knee_strike_velocities_in`]).
    pub fn knee_strike_velocities(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        self.knee_strike_velocities_in(KNEE_FREE, q, qd)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` (with `q̇3⁺ = q̇2⁺`) just after a knee strike from the
    /// knee-free state `(q, qd)` with the stance leg of `mode`: the momenta `Sᵀ M(q) q̇⁻`
    /// before, `Sᵀ M S q̇_r⁺` after with the knee straight (`q3 = q2`, which it is to the
    /// event tolerance). The legs do not swap, so both sides have the same mass layout.
    pub fn knee_strike_velocities_in(&self, mode: Mode, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let p = self.mass_matrix_in(mode, q) * Vector3::new(qd[0], qd[1], qd[2]);
        let m = self.mass_matrix_in(mode, &[q[0], q[1], q[1]]);
        let a = Matrix2::new(
            m[(0, 0)],
            m[(0, 1)] + m[(0, 2)],
            m[(0, 1)] + m[(0, 2)],
            m[(1, 1)] + 2.0 * m[(1, 2)] + m[(2, 2)],
        );
        let b = Vector2::new(p[0], p[1] + p[2]);
        let v = solve2(&a, &b);
        [v[0], v[1]]
    }

    /// The heel-strike matrices `(J⁻, J⁺)` at the pre-impact angles `(q1, q2)`, left leg in
    /// stance before the strike (for either leg, [`Self::heel_strike_matrices_in`]).
    pub fn heel_strike_matrices(&self, q1: f64, q2: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        self.heel_strike_matrices_in(KNEE_LOCKED, q1, q2)
    }

    /// The heel-strike matrices `(J⁻, J⁺)` at the pre-impact angles `(q1, q2)` with the
    /// stance leg of `mode` before the strike: `J⁻` with the pre-impact mass layout (the
    /// stance leg's masses on the old stance leg), `J⁺` with the post-impact one (the legs
    /// swapped: the old swing leg stands).
    pub fn heel_strike_matrices_in(
        &self,
        mode: Mode,
        q1: f64,
        q2: f64,
    ) -> (Matrix2<f64>, Matrix2<f64>) {
        let (ls, lt, l) = (self.shank_length(), self.thigh_length(), self.leg_length());
        let legs = self.leg_masses(mode);
        let (t1, s1) = (legs.stance_thigh, legs.stance_shank);
        let (t2, s2) = (legs.swing_thigh, legs.swing_shank);
        let c = (q1 - q2).cos();
        // α1 (α2): the old stance (swing) leg's masses times their distances from the foot
        // and from the hip (the old stance leg's in row 2 and column 1, the old swing
        // leg's in column 2; equal when the legs are).
        let alpha1 = -s1 * self.a1 * (lt + self.b1) - t1 * self.b2 * (ls + self.a2);
        let alpha2 = -s2 * self.a1 * (lt + self.b1) - t2 * self.b2 * (ls + self.a2);
        let j_minus = Matrix2::new(
            alpha1 + (self.m_h * l + (t1 + t2) * (ls + self.a2) + (s1 + s2) * self.a1) * l * c,
            alpha2,
            alpha1,
            0.0,
        );
        // After: the knee-locked mass matrix with the legs swapped.
        let after = LegMasses {
            stance_thigh: t2,
            stance_shank: s2,
            swing_thigh: t1,
            swing_shank: s1,
        };
        let m12 = -(t1 * self.b2 + s1 * (lt + self.b1)) * l * c;
        let m22 = t1 * self.b2 * self.b2 + s1 * (lt + self.b1).powi(2);
        let j_plus = Matrix2::new(self.m11(&after) + m12, m12 + m22, m12, m22);
        (j_minus, j_plus)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` in the new coordinates (`q̇3⁺ = q̇2⁺`) just after a heel
    /// strike at the knee-locked state `(q1, q2, q̇1, q̇2)`, left leg in stance before it.
    pub fn heel_strike_velocities(&self, q1: f64, q2: f64, qd1: f64, qd2: f64) -> [f64; 2] {
        self.heel_strike_velocities_in(KNEE_LOCKED, q1, q2, qd1, qd2)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` in the new coordinates just after a heel strike at the
    /// knee-locked state `(q1, q2, q̇1, q̇2)` with the stance leg of `mode` before it.
    pub fn heel_strike_velocities_in(
        &self,
        mode: Mode,
        q1: f64,
        q2: f64,
        qd1: f64,
        qd2: f64,
    ) -> [f64; 2] {
        let (jm, jp) = self.heel_strike_matrices_in(mode, q1, q2);
        let v = solve2(&jp, &(jm * Vector2::new(qd1, qd2)));
        [v[0], v[1]]
    }
}

fn solve2(a: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    Vector2::new(
        (a[(1, 1)] * b[0] - a[(0, 1)] * b[1]) / det,
        (a[(0, 0)] * b[1] - a[(1, 0)] * b[0]) / det,
    )
}
