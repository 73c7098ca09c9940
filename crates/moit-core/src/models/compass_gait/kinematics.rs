//! The compass gait's geometry: where its points are (the feet's centres, the masses, the
//! hip) and the mass Jacobians the momenta are made of, in the world frame; the slope's
//! tangent and normal; the feet's contact points.

use super::CompassGait;

/// A point or a vector in the world frame (Y up).
pub(super) type V2 = [f64; 2];

/// The z component of `u × v`.
pub(super) fn cross(u: V2, v: V2) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

/// `u - v`.
pub(super) fn sub(u: V2, v: V2) -> V2 {
    [u[0] - v[0], u[1] - v[1]]
}

/// `k u + v`.
pub(super) fn axpy(k: f64, u: V2, v: V2) -> V2 {
    [v[0] + k * u[0], v[1] + k * u[1]]
}

/// Positions of the walker's points and the Jacobians `∂r/∂q1`, `∂r/∂q2` of its masses.
#[derive(Debug, Clone, Copy)]
pub(super) struct Kinematics {
    /// Stance foot centre, stance mass, hip, swing mass, swing foot centre.
    pub(super) c1: V2,
    pub(super) stance: V2,
    pub(super) hip: V2,
    pub(super) swing: V2,
    pub(super) c2: V2,
    /// d(stance)/dq1, d(hip)/dq1 (= d(swing)/dq1), d(swing)/dq2.
    pub(super) d_stance: V2,
    pub(super) d_hip: V2,
    pub(super) d_swing2: V2,
}

impl CompassGait {
    /// The slope's unit tangent, pointing downhill (the walking direction).
    pub(super) fn tangent(&self) -> V2 {
        [self.slope.cos(), -self.slope.sin()]
    }

    /// The slope's unit normal, pointing up.
    pub(super) fn normal(&self) -> V2 {
        [self.slope.sin(), self.slope.cos()]
    }

    /// The positions and mass Jacobians at angles `(q1, q2)` and the state's `x_foot`.
    pub(super) fn kinematics(&self, q1: f64, q2: f64, x_foot: f64) -> Kinematics {
        let (r, l) = (self.r, self.leg_length());
        let (t, n) = (self.tangent(), self.normal());
        let s = x_foot - r * (q1 + self.slope);
        let c1 = [s * t[0] + r * n[0], s * t[1] + r * n[1]];
        let (s1, k1) = q1.sin_cos();
        let (s2, k2) = q2.sin_cos();
        let e1 = [-s1, k1];
        let e2 = [-s2, k2];
        let de1 = [-k1, -s1];
        let de2 = [-k2, -s2];
        let hip = axpy(l - r, e1, c1);
        // d(c1)/dq1 = -R t (rolling)
        let dc1 = [-r * t[0], -r * t[1]];
        Kinematics {
            c1,
            stance: axpy(self.a - r, e1, c1),
            hip,
            swing: axpy(-self.b, e2, hip),
            c2: axpy(-(l - r), e2, hip),
            d_stance: axpy(self.a - r, de1, dc1),
            d_hip: axpy(l - r, de1, dc1),
            d_swing2: [-self.b * de2[0], -self.b * de2[1]],
        }
    }

    /// The contact point of the swing foot with the slope (below its centre).
    pub fn swing_contact(&self, x: &[f64]) -> [f64; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        axpy(-self.r, self.normal(), k.c2)
    }

    /// The contact point of the stance foot (below its centre).
    pub fn stance_contact(&self, x: &[f64]) -> [f64; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        axpy(-self.r, self.normal(), k.c1)
    }

    /// World positions `[stance mass, hip, swing mass]` at state `x`.
    pub fn mass_positions(&self, x: &[f64]) -> [[f64; 2]; 3] {
        let k = self.kinematics(x[0], x[1], x[4]);
        [k.stance, k.hip, k.swing]
    }
}
