//! The kneed walker's continuous dynamics (the module docs give the equations): the mass
//! matrix `M(q)`, the Coriolis and centrifugal vector `C(q, q̇) q̇`, gravity `N(q)` and the
//! potential `V(q)` for either stance leg, and the flow's hot path, `q̈` of the knee-free
//! and knee-locked phases from the parameter products [`Coeffs`] formed once per step.

use nalgebra::{Matrix3, Vector3};

use super::{KNEE_FREE, KneedWalker, LegMasses};
use crate::hybrid::{FlowConstants, Invariants, Mode};
use crate::numerics::fdlibm::{sin_cos, sin_cos2};

impl KneedWalker {
    /// Coefficients `(k12, k13, k23)` of the off-diagonal mass-matrix entries (they hold
    /// the swing leg's masses only).
    fn ks(&self, m: &LegMasses) -> (f64, f64, f64) {
        let (lt, l) = (self.thigh_length(), self.leg_length());
        let (m_t, m_s) = (m.swing_thigh, m.swing_shank);
        (
            -(m_t * self.b2 + m_s * lt) * l,
            -m_s * self.b1 * l,
            m_s * lt * self.b1,
        )
    }

    pub(super) fn m11(&self, m: &LegMasses) -> f64 {
        let (ls, l) = (self.shank_length(), self.leg_length());
        m.stance_shank * self.a1 * self.a1
            + m.stance_thigh * (ls + self.a2).powi(2)
            + (self.m_h + m.swing_thigh + m.swing_shank) * l * l
    }

    fn m22(&self, m: &LegMasses) -> f64 {
        let lt = self.thigh_length();
        m.swing_thigh * self.b2 * self.b2 + m.swing_shank * lt * lt
    }

    fn m33(&self, m: &LegMasses) -> f64 {
        m.swing_shank * self.b1 * self.b1
    }

    /// Gravity coefficients: `N = g [-c1 sin q1, c2 sin q2, c3 sin q3]`.
    fn gs(&self, m: &LegMasses) -> (f64, f64, f64) {
        let (ls, lt, l) = (self.shank_length(), self.thigh_length(), self.leg_length());
        (
            m.stance_shank * self.a1
                + m.stance_thigh * (ls + self.a2)
                + (self.m_h + m.swing_thigh + m.swing_shank) * l,
            m.swing_thigh * self.b2 + m.swing_shank * lt,
            m.swing_shank * self.b1,
        )
    }

    /// The knee-free mass matrix `M(q)` with the left leg in stance (modes 0 and 1; for
    /// either leg, [`Self::mass_matrix_in`]).
    pub fn mass_matrix(&self, q: &[f64]) -> Matrix3<f64> {
        self.mass_matrix_in(KNEE_FREE, q)
    }

    /// The knee-free mass matrix `M(q)` with the stance leg of `mode`.
    pub fn mass_matrix_in(&self, mode: Mode, q: &[f64]) -> Matrix3<f64> {
        let legs = self.leg_masses(mode);
        let (k12, k13, k23) = self.ks(&legs);
        let m12 = k12 * (q[0] - q[1]).cos();
        let m13 = k13 * (q[0] - q[2]).cos();
        let m23 = k23 * (q[1] - q[2]).cos();
        Matrix3::new(
            self.m11(&legs),
            m12,
            m13,
            m12,
            self.m22(&legs),
            m23,
            m13,
            m23,
            self.m33(&legs),
        )
    }

    /// The Coriolis and centrifugal vector `C(q, q̇) q̇` (left leg in stance).
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Vector3<f64> {
        self.coriolis_in(KNEE_FREE, q, qd)
    }

    /// The Coriolis and centrifugal vector `C(q, q̇) q̇` with the stance leg of `mode`.
    pub fn coriolis_in(&self, mode: Mode, q: &[f64], qd: &[f64]) -> Vector3<f64> {
        let (k12, k13, k23) = self.ks(&self.leg_masses(mode));
        let s12 = (q[0] - q[1]).sin();
        let s13 = (q[0] - q[2]).sin();
        let s23 = (q[1] - q[2]).sin();
        let (w1, w2, w3) = (qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]);
        Vector3::new(
            k12 * s12 * w2 + k13 * s13 * w3,
            -k12 * s12 * w1 + k23 * s23 * w3,
            -k13 * s13 * w1 - k23 * s23 * w2,
        )
    }

    /// The gravity vector `N(q) = ∂V/∂q` (left leg in stance).
    pub fn gravity(&self, q: &[f64]) -> Vector3<f64> {
        self.gravity_in(KNEE_FREE, q)
    }

    /// The gravity vector `N(q) = ∂V/∂q` with the stance leg of `mode`.
    pub fn gravity_in(&self, mode: Mode, q: &[f64]) -> Vector3<f64> {
        let (c1, c2, c3) = self.gs(&self.leg_masses(mode));
        Vector3::new(
            -c1 * self.g * q[0].sin(),
            c2 * self.g * q[1].sin(),
            c3 * self.g * q[2].sin(),
        )
    }

    /// Potential energy `V(q)` relative to the stance foot (J), left leg in stance.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.potential_energy_in(KNEE_FREE, q)
    }

    /// Potential energy `V(q)` relative to the stance foot (J) with the stance leg of `mode`.
    pub fn potential_energy_in(&self, mode: Mode, q: &[f64]) -> f64 {
        let (c1, c2, c3) = self.gs(&self.leg_masses(mode));
        self.g * (c1 * q[0].cos() - c2 * q[1].cos() - c3 * q[2].cos())
    }

    /// The parameter products of the flow in `mode`. The walker's fields are public and
    /// callers build walkers on the fly, so nothing is cached in `self`: the simulator
    /// forms them once per step through [`HybridSystem::flow_constants`], and a direct
    /// [`HybridSystem::flow`] forms them for its one evaluation.
    #[inline(always)]
    pub(super) fn coeffs(&self, mode: Mode) -> Coeffs {
        let legs = self.leg_masses(mode);
        let (k12, k13, k23) = self.ks(&legs);
        let (c1, c2, c3) = self.gs(&legs);
        Coeffs {
            k12,
            k13,
            k23,
            m11: self.m11(&legs),
            m22: self.m22(&legs),
            m33: self.m33(&legs),
            g1: c1 * self.g,
            g2: c2 * self.g,
            g3: c3 * self.g,
        }
    }

    /// `q̈` of the knee-free phase: `M(q) q̈ = u - C(q, q̇) q̇ - N(q)` (the flow's hot path;
    /// the public [`Self::mass_matrix`], [`Self::coriolis`] and [`Self::gravity`] give the
    /// same terms one by one). Three `sin_cos` (of `q1, q2, q3`; the differences by the
    /// angle-sum identities) and one division (Cramer's rule on the symmetric `M`).
    #[inline(always)]
    fn qdd_free(k: &Coeffs, q: [f64; 3], qd: [f64; 3], u: [f64; 3]) -> [f64; 3] {
        let ((s1, c1), (s2, c2)) = sin_cos2(q[0], q[1]);
        let (s3, c3) = sin_cos(q[2]);
        let (s12, c12) = (s1 * c2 - c1 * s2, c1 * c2 + s1 * s2);
        let (s13, c13) = (s1 * c3 - c1 * s3, c1 * c3 + s1 * s3);
        let (s23, c23) = (s2 * c3 - c2 * s3, c2 * c3 + s2 * s3);
        let (m12, m13, m23) = (k.k12 * c12, k.k13 * c13, k.k23 * c23);
        let (w1, w2, w3) = (qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]);
        let b1 = u[0] - (k.k12 * s12 * w2 + k.k13 * s13 * w3) + k.g1 * s1;
        let b2 = u[1] - (-k.k12 * s12 * w1 + k.k23 * s23 * w3) - k.g2 * s2;
        let b3 = u[2] - (-k.k13 * s13 * w1 - k.k23 * s23 * w2) - k.g3 * s3;
        // M⁻¹ = adj(M) / det(M), M = [[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]].
        let a11 = k.m22 * k.m33 - m23 * m23;
        let a12 = m13 * m23 - m12 * k.m33;
        let a13 = m12 * m23 - k.m22 * m13;
        let a22 = k.m11 * k.m33 - m13 * m13;
        let a23 = m12 * m13 - k.m11 * m23;
        let a33 = k.m11 * k.m22 - m12 * m12;
        let inv = 1.0 / (k.m11 * a11 + m12 * a12 + m13 * a13);
        [
            (a11 * b1 + a12 * b2 + a13 * b3) * inv,
            (a12 * b1 + a22 * b2 + a23 * b3) * inv,
            (a13 * b1 + a23 * b2 + a33 * b3) * inv,
        ]
    }

    /// `[q̈1, q̈2]` of the knee-locked phase (`q3 = q2`): `(Sᵀ M S) q̈_r = Sᵀ (u - C q̇ - N)`
    /// with `S = [[1,0],[0,1],[0,1]]`; two `sin_cos`, one division.
    #[inline(always)]
    fn qdd_locked(k: &Coeffs, q: [f64; 2], qd: [f64; 2], u: [f64; 3]) -> [f64; 2] {
        let ((s1, c1), (s2, c2)) = sin_cos2(q[0], q[1]);
        // q3 = q2: s13 = s12, c13 = c12, s23 = 0, c23 = 1.
        let (s12, c12) = (s1 * c2 - c1 * s2, c1 * c2 + s1 * s2);
        let (m12, m13) = (k.k12 * c12, k.k13 * c12);
        let (w1, w2) = (qd[0] * qd[0], qd[1] * qd[1]);
        let r1 = u[0] - (k.k12 * s12 * w2 + k.k13 * s12 * w2) + k.g1 * s1;
        let r2 = u[1] + k.k12 * s12 * w1 - k.g2 * s2;
        let r3 = u[2] + k.k13 * s12 * w1 - k.g3 * s2;
        let a11 = k.m11;
        let a12 = m12 + m13;
        let a22 = k.m22 + 2.0 * k.k23 + k.m33;
        let (b1, b2) = (r1, r2 + r3);
        let inv = 1.0 / (a11 * a22 - a12 * a12);
        [(a22 * b1 - a12 * b2) * inv, (a11 * b2 - a12 * b1) * inv]
    }

    /// Generalised accelerations `q̈` in `mode` at state `x` with torques `u` (missing
    /// entries of `u` are zero). In the knee-locked modes, `q̈3 = q̈2` and the locked pair of
    /// coordinates feels `u2 + u3` (the projection `Sᵀ u`).
    pub fn accelerations(&self, mode: Mode, x: &[f64], u: &[f64]) -> Vector3<f64> {
        let a = self.qdd(mode, x, u);
        Vector3::new(a[0], a[1], a[2])
    }

    #[inline(always)]
    fn qdd(&self, mode: Mode, x: &[f64], u: &[f64]) -> [f64; 3] {
        Self::qdd_with(&self.coeffs(mode), mode, x, u)
    }

    #[inline(always)]
    pub(super) fn qdd_with(k: &Coeffs, mode: Mode, x: &[f64], u: &[f64]) -> [f64; 3] {
        let u = match *u {
            [u1, u2, u3, ..] => [u1, u2, u3],
            _ => {
                let uu = |i: usize| u.get(i).copied().unwrap_or(0.0);
                [uu(0), uu(1), uu(2)]
            }
        };
        // One length check for the six angles and rates read below.
        let x = &x[..6];
        if Self::is_knee_locked(mode) {
            let [r1, r2] = Self::qdd_locked(k, [x[0], x[1]], [x[3], x[4]], u);
            [r1, r2, r2]
        } else {
            Self::qdd_free(k, [x[0], x[1], x[2]], [x[3], x[4], x[5]], u)
        }
    }
}

/// Parameter products of the flow (see [`KneedWalker::coeffs`]): the mass-matrix
/// coefficients and `g_i = c_i g` of `N = [-g1 sin q1, g2 sin q2, g3 sin q3]`.
#[derive(Clone, Copy)]
pub(super) struct Coeffs {
    k12: f64,
    k13: f64,
    k23: f64,
    m11: f64,
    m22: f64,
    m33: f64,
    g1: f64,
    g2: f64,
    g3: f64,
}

impl Coeffs {
    pub(super) fn pack(&self) -> FlowConstants {
        let mut k = FlowConstants::default();
        k.0[..9].copy_from_slice(&[
            self.k12, self.k13, self.k23, self.m11, self.m22, self.m33, self.g1, self.g2, self.g3,
        ]);
        k
    }
    #[inline(always)]
    pub(super) fn unpack(k: &FlowConstants) -> Self {
        let [k12, k13, k23, m11, m22, m33, g1, g2, g3, ..] = k.0;
        Self {
            k12,
            k13,
            k23,
            m11,
            m22,
            m33,
            g1,
            g2,
            g3,
        }
    }
}

/// `M(q) q̈ + C q̇ + ∇V(q) = u` on `q = [q1, q2, q3]`; every coordinate is actuated.
impl crate::hybrid::Mechanical for KneedWalker {
    fn dof(&self) -> usize {
        3
    }
    fn potential(&self, mode: Mode, q: &[f64]) -> f64 {
        self.potential_energy_in(mode, q)
    }
    fn potential_gradient(&self, mode: Mode, q: &[f64], out: &mut [f64]) {
        let n = self.gravity_in(mode, q);
        out[..3].copy_from_slice(n.as_slice());
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < 3).then_some(k)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}

impl Invariants for KneedWalker {
    /// `½ q̇ᵀ M q̇ + V(q) - M_tot g x_foot sin γ` (J): constant in the passive swing
    /// phases, dropping at the strikes.
    fn energy(&self, mode: Mode, x: &[f64]) -> f64 {
        let (q, qd) = if Self::is_knee_locked(mode) {
            ([x[0], x[1], x[1]], [x[3], x[4], x[4]])
        } else {
            ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
        };
        let v = Vector3::from(qd);
        0.5 * v.dot(&(self.mass_matrix_in(mode, &q) * v)) + self.potential_energy_in(mode, &q)
            - self.total_mass() * self.g * x[6] * self.slope.sin()
    }
}
