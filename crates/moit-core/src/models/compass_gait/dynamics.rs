//! The compass gait's continuous dynamics (the module docs give the equations): the mass
//! matrix, the Coriolis and centrifugal terms, gravity, the energies and the accelerations
//! of the flow.

use super::CompassGait;
use crate::hybrid::{Invariants, Mode};

impl CompassGait {
    /// Mass matrix `M(q)` (row major).
    pub fn mass_matrix(&self, q1: f64, q2: f64) -> [[f64; 2]; 2] {
        let (m, mh, a, b, r) = (self.m, self.m_h, self.a, self.b, self.r);
        let lr = self.leg_length() - r;
        let c1 = (q1 + self.slope).cos();
        let m11 = m * (r * r + (a - r).powi(2) + 2.0 * r * (a - r) * c1)
            + (mh + m) * (r * r + lr * lr + 2.0 * r * lr * c1);
        let m12 = -m * b * (r * (q2 + self.slope).cos() + lr * (q1 - q2).cos());
        [[m11, m12], [m12, m * b * b]]
    }

    /// Coriolis and centrifugal terms `C(q, q̇) q̇`.
    pub fn coriolis(&self, q1: f64, q2: f64, d1: f64, d2: f64) -> [f64; 2] {
        let (m, b, r) = (self.m, self.b, self.r);
        let lr = self.leg_length() - r;
        let k = self.first_moment();
        let s12 = (q1 - q2).sin();
        [
            -r * k * (q1 + self.slope).sin() * d1 * d1
                + m * b * (r * (q2 + self.slope).sin() - lr * s12) * d2 * d2,
            m * b * lr * s12 * d1 * d1,
        ]
    }

    /// Gravity terms `N(q) = ∂V/∂q`.
    pub fn gravity(&self, q1: f64, q2: f64) -> [f64; 2] {
        let total = 2.0 * self.m + self.m_h;
        [
            self.g * (total * self.r * self.slope.sin() - self.first_moment() * q1.sin()),
            self.m * self.b * self.g * q2.sin(),
        ]
    }

    /// `K = m (a - R) + (m_h + m)(l - R)`: first moment of the stance-leg masses about the
    /// stance foot centre.
    fn first_moment(&self) -> f64 {
        self.m * (self.a - self.r) + (self.m_h + self.m) * (self.leg_length() - self.r)
    }

    /// Potential energy `V(q, x_foot)` (J), zero at the slope point `x_foot = 0`.
    pub fn potential_energy(&self, q1: f64, q2: f64, x_foot: f64) -> f64 {
        let total = 2.0 * self.m + self.m_h;
        let s = x_foot - self.r * (q1 + self.slope);
        self.g
            * (total * (self.r * self.slope.cos() - s * self.slope.sin())
                + self.first_moment() * q1.cos()
                - self.m * self.b * q2.cos())
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` (J).
    pub fn kinetic_energy(&self, x: &[f64]) -> f64 {
        let mm = self.mass_matrix(x[0], x[1]);
        0.5 * (mm[0][0] * x[2] * x[2] + 2.0 * mm[0][1] * x[2] * x[3] + mm[1][1] * x[3] * x[3])
    }

    /// Accelerations `q̈ = M⁻¹ (u - C q̇ - N)` (closed-form 2×2 solve).
    pub fn accelerations(&self, x: &[f64], u: [f64; 2]) -> [f64; 2] {
        let (q1, q2, d1, d2) = (x[0], x[1], x[2], x[3]);
        let mm = self.mass_matrix(q1, q2);
        let h = self.coriolis(q1, q2, d1, d2);
        let n = self.gravity(q1, q2);
        let r1 = u[0] - h[0] - n[0];
        let r2 = u[1] - h[1] - n[1];
        let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
        [
            (mm[1][1] * r1 - mm[0][1] * r2) / det,
            (mm[0][0] * r2 - mm[1][0] * r1) / det,
        ]
    }
}

/// `M(q) q̈ + C q̇ + N(q) = u` with `N = ∇V` (potential at `x_foot = 0`); both
/// generalised torques are inputs.
impl crate::hybrid::Mechanical for CompassGait {
    fn dof(&self) -> usize {
        2
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.potential_energy(q[0], q[1], 0.0)
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[..2].copy_from_slice(&self.gravity(q[0], q[1]));
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < 2).then_some(k)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}

impl Invariants for CompassGait {
    /// Kinetic plus potential energy (J), including the drop along the slope through
    /// `x_foot`, so it is conserved along a passive step on a slope.
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        self.kinetic_energy(x) + self.potential_energy(x[0], x[1], x[4])
    }
}
