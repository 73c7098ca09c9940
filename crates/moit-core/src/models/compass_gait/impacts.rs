//! The heel strike (the module docs give the equations): the angular momenta of the whole
//! walker about the new contact and of the new swing leg about the hip, conserved through
//! the strike, the legs swapped, and the step length the contact advances by.

use super::CompassGait;
use super::kinematics::{V2, cross, sub};

impl CompassGait {
    /// Half the angle between the legs, `α = (q2 - q1)/2` (> 0: swing foot ahead).
    pub fn half_leg_angle(x: &[f64]) -> f64 {
        0.5 * (x[1] - x[0])
    }

    /// Step length along the slope of a strike at state `x`: the distance from the stance
    /// contact to the swing foot's contact, `(l - R)(sin(q2 + γ) - sin(q1 + γ))`
    /// (`2 l sin α` for point feet on the strike surface).
    pub fn step_length(&self, x: &[f64]) -> f64 {
        let g = self.slope;
        (self.leg_length() - self.r) * ((x[1] + g).sin() - (x[0] + g).sin())
    }

    /// Angular momenta `[about the point p, of the stance leg about the hip]` of the
    /// walker at `x` (for tests and for the strike): `Σ m (r - p) × v`.
    pub fn angular_momenta(&self, x: &[f64], p: [f64; 2]) -> [f64; 2] {
        let j = self.momentum_matrix(x, p, true);
        [
            j[0][0] * x[2] + j[0][1] * x[3],
            j[1][0] * x[2] + j[1][1] * x[3],
        ]
    }

    /// Angular momentum of the swing leg about the hip.
    pub fn swing_momentum_about_hip(&self, x: &[f64]) -> f64 {
        let j = self.momentum_matrix(x, [0.0; 2], false);
        j[1][0] * x[2] + j[1][1] * x[3]
    }

    /// Rows: the whole walker about `p`; the stance leg (`stance_leg`) or the swing leg
    /// about the hip. Columns: coefficients of `q̇1`, `q̇2`.
    fn momentum_matrix(&self, x: &[f64], p: V2, stance_leg: bool) -> [[f64; 2]; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        let (m, mh) = (self.m, self.m_h);
        let rs = sub(k.stance, p);
        let rh = sub(k.hip, p);
        let rw = sub(k.swing, p);
        let row0 = [
            m * cross(rs, k.d_stance) + mh * cross(rh, k.d_hip) + m * cross(rw, k.d_hip),
            m * cross(rw, k.d_swing2),
        ];
        let row1 = if stance_leg {
            [m * cross(sub(k.stance, k.hip), k.d_stance), 0.0]
        } else {
            let rel = sub(k.swing, k.hip);
            [m * cross(rel, k.d_hip), m * cross(rel, k.d_swing2)]
        };
        [row0, row1]
    }

    /// The heel-strike map: the state just after the swing foot lands at `x` (legs
    /// swapped, momenta conserved), whether or not `x` is exactly on the strike surface.
    pub fn heel_strike(&self, x: &[f64]) -> [f64; 5] {
        let p = self.swing_contact(x);
        let jm = self.momentum_matrix(x, p, true);
        let lm = [
            jm[0][0] * x[2] + jm[0][1] * x[3],
            jm[1][0] * x[2] + jm[1][1] * x[3],
        ];
        // The contact advances by the step length; x_foot is the contact's position when
        // the leg is normal to the slope, so the new leg's rolling offset R (q1⁺ + γ) adds.
        let x_foot = x[4] + self.step_length(x) + self.r * (x[1] - x[0]);
        // New coordinates: q1⁺ = q2⁻, q2⁺ = q1⁻; the new swing leg about the hip.
        let xn = [x[1], x[0], 0.0, 0.0, x_foot];
        let jp = self.momentum_matrix(&xn, p, false);
        let det = jp[0][0] * jp[1][1] - jp[0][1] * jp[1][0];
        [
            x[1],
            x[0],
            (jp[1][1] * lm[0] - jp[0][1] * lm[1]) / det,
            (jp[0][0] * lm[1] - jp[1][0] * lm[0]) / det,
            x_foot,
        ]
    }
}
