//! What a walker tells the transitions between walking and standing ([`Biped`]): where its
//! feet and hip are, how fast the hip moves, and how to put it back on its gait.
//!
//! ```text
//!   kneed walker (angles from the vertical, walking towards +x, slope γ):
//!     stance foot F = x_foot (cos γ, −sin γ)        hip H = F + L (−sin q1, cos q1)
//!     hip velocity  Ḣ = L (−cos q1, −sin q1) q̇1
//!     swing foot    = H + l_t (sin q2, −cos q2) + l_s (sin q3, −cos q3)
//! ```

use nalgebra::Vector3;

use super::KneedWalker;
use crate::hybrid::Mode;

/// A biped's support state in world coordinates (m, m/s; Y up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// The stance foot.
    pub stance_foot: (f64, f64),
    /// The swing foot.
    pub swing_foot: (f64, f64),
    /// The hip.
    pub hip: (f64, f64),
    /// The hip's velocity.
    pub hip_velocity: (f64, f64),
    /// Thigh length.
    pub thigh: f64,
    /// Shank length.
    pub shank: f64,
    /// Total mass (kg).
    pub mass: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Kinetic energy of the whole walker (J).
    pub kinetic_energy: f64,
    /// The ground's slope (rad, descending towards +x).
    pub slope: f64,
}

/// A walker whose gait the transitions can stop and start (thesis 7.3).
pub trait Biped {
    /// Where the feet and the hip are at `(mode, x)`.
    fn support(&self, mode: Mode, x: &[f64]) -> Support;
    /// Whether guard `guard` of `mode` is a heel strike (where walking may stop).
    fn is_heel_strike(&self, mode: Mode, guard: usize) -> bool;
    /// The stance angle `q1` of a state just after heel strike, and the hip's horizontal
    /// speed there (`−L cos q1 q̇1`).
    fn stance_angle_and_speed(&self, x: &[f64]) -> (f64, f64);
    /// A state just after heel strike: `reference`'s (a state on the gait just after a
    /// strike, which also gives any CPG state) with the stance leg's rate `q1_dot`, the
    /// swing leg's rates `swing_dot`, and the stance foot at distance `x_foot` along the
    /// slope. The mode is the knee-free one of the reference's stance leg.
    fn post_strike(&self, reference: &[f64], q1_dot: f64, swing_dot: f64, x_foot: f64) -> Vec<f64>;
    /// The step length of a state just after heel strike (m, along the slope).
    fn step_length(&self, x: &[f64]) -> f64;
    /// Leg length (m).
    fn leg_length(&self) -> f64;
}

impl Biped for KneedWalker {
    fn support(&self, mode: Mode, x: &[f64]) -> Support {
        let (sg, cg) = self.slope.sin_cos();
        let (l, lt, ls) = (self.leg_length(), self.thigh_length(), self.shank_length());
        let locked = Self::is_knee_locked(mode);
        let q3 = if locked { x[1] } else { x[2] };
        let foot = (x[6] * cg, -x[6] * sg);
        let hip = (foot.0 - l * x[0].sin(), foot.1 + l * x[0].cos());
        let knee = (hip.0 + lt * x[1].sin(), hip.1 - lt * x[1].cos());
        let swing_foot = (knee.0 + ls * q3.sin(), knee.1 - ls * q3.cos());
        let hip_velocity = (-l * x[0].cos() * x[3], -l * x[0].sin() * x[3]);
        let (q, qd) = if locked {
            ([x[0], x[1], x[1]], [x[3], x[4], x[4]])
        } else {
            ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
        };
        let v = Vector3::from(qd);
        let kinetic_energy = 0.5 * v.dot(&(self.mass_matrix_in(mode, &q) * v));
        Support {
            stance_foot: foot,
            swing_foot,
            hip,
            hip_velocity,
            thigh: lt,
            shank: ls,
            mass: self.total_mass(),
            g: self.g,
            kinetic_energy,
            slope: self.slope,
        }
    }
    fn is_heel_strike(&self, mode: Mode, guard: usize) -> bool {
        Self::is_heel_strike(mode, guard)
    }
    fn stance_angle_and_speed(&self, x: &[f64]) -> (f64, f64) {
        (x[0], -self.leg_length() * x[0].cos() * x[3])
    }
    fn post_strike(&self, reference: &[f64], q1_dot: f64, swing_dot: f64, x_foot: f64) -> Vec<f64> {
        let mut x = reference.to_vec();
        let w = self.post_heel_strike_state(reference[0], q1_dot, swing_dot);
        x[..8].copy_from_slice(&w);
        x[6] = x_foot;
        x
    }
    fn step_length(&self, x: &[f64]) -> f64 {
        // Just after a strike both feet are on the slope: the chord between them.
        2.0 * self.leg_length() * (0.5 * (x[0] - x[1])).sin().abs()
    }
    fn leg_length(&self) -> f64 {
        KneedWalker::leg_length(self)
    }
}
