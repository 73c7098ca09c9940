//! The torso walker as a [`HybridSystem`]: the flow of the point-mass chain, the kneed
//! walker's guards plus the torso's fall, the strikes and the checks.

use std::borrow::Cow;

use super::{KneedWalkerTorso, N, QT};
use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};

const FREE_GUARDS: [GuardSpec; 4] = [
    GuardSpec::falling("knee-strike"),
    GuardSpec::falling("foot-strike-bent-knee"),
    GuardSpec::falling("hip-ground"),
    GuardSpec::falling("torso-fall"),
];
const LOCKED_GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("hip-ground"),
    GuardSpec::falling("torso-fall"),
];
const NAMES: [&str; KneedWalkerTorso::DIM] = [
    "q1",
    "q2",
    "q3",
    "q_t",
    "q_a",
    "q_b",
    "q1_dot",
    "q2_dot",
    "q3_dot",
    "q_t_dot",
    "q_a_dot",
    "q_b_dot",
    "x_foot",
    "step_time",
];
/// The reason of the torso's fall (its first word names the part that fell).
pub(crate) const TORSO_FALL: &str = "torso: the torso fell past horizontal (|q_t| > pi/2)";

impl KneedWalkerTorso {
    /// Swing foot relative to the stance foot: `(s, h)`, distance ahead along the slope
    /// and height above it (m).
    pub fn swing_foot(&self, mode: Mode, x: &[f64]) -> (f64, f64) {
        let w = &self.legs;
        let g = w.slope;
        let q3 = if Self::is_knee_locked(mode) {
            x[1]
        } else {
            x[2]
        };
        let (s1, c1) = (x[0] + g).sin_cos();
        let (s2, c2) = (x[1] + g).sin_cos();
        let (s3, c3) = (q3 + g).sin_cos();
        let (l, lt, ls) = (w.leg_length(), w.thigh_length(), w.shank_length());
        (-l * s1 + lt * s2 + ls * s3, l * c1 - lt * c2 - ls * c3)
    }

    /// Check an initial state (for `Model::check_state`).
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), crate::Error> {
        if x.len() != Self::DIM {
            return Err(crate::Error::Dimension {
                field: "initial".into(),
                expected: Self::DIM,
                got: x.len(),
            });
        }
        if x[QT].abs() >= std::f64::consts::FRAC_PI_2 || x[QT].is_nan() {
            return Err(crate::Error::OutOfRange {
                field: "initial.q_t".into(),
                value: x[QT],
                range: "(-pi/2, pi/2) rad (the torso above the hip)".into(),
            });
        }
        let mut legs = [0.0; 8];
        legs[..3].copy_from_slice(&x[..3]);
        legs[3..6].copy_from_slice(&x[N..N + 3]);
        legs[6] = x[Self::X_FOOT];
        legs[7] = x[Self::STEP_TIME];
        if mode > 1 {
            return Err(crate::Error::OutOfRange {
                field: "mode".into(),
                value: mode as f64,
                range: "[0, 1]".into(),
            });
        }
        self.legs.check_initial(mode, &legs)
    }
}

impl HybridSystem for KneedWalkerTorso {
    fn dim(&self) -> usize {
        Self::DIM
    }
    fn input_dim(&self) -> usize {
        N
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        NAMES[i].into()
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["u1", "u2", "u3", "u_t", "u_a", "u_b"][i].into()
    }
    fn mode_count(&self) -> usize {
        2
    }
    fn mode_name(&self, mode: Mode) -> Cow<'static, str> {
        if Self::is_knee_locked(mode) {
            "knee-locked".into()
        } else {
            "knee-free".into()
        }
    }
    fn flow(&self, mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let a = self.accelerations(mode, x, u);
        let (_, qd) = self.angles_and_rates(mode, x);
        dx[..N].copy_from_slice(&qd);
        dx[N..2 * N].copy_from_slice(&a);
        dx[Self::X_FOOT] = 0.0;
        dx[Self::STEP_TIME] = 1.0;
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        if Self::is_knee_locked(mode) {
            &LOCKED_GUARDS
        } else {
            &FREE_GUARDS
        }
    }
    fn guard(&self, mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        let half_pi = std::f64::consts::FRAC_PI_2;
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => x[1] - x[2],
            (false, 1) | (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                h.max(-s)
            }
            (false, 2) | (true, 1) => half_pi - (x[0] + self.legs.slope).abs(),
            _ => half_pi - x[QT].abs(),
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        _t: f64,
        x: &[f64],
        _u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        xp.copy_from_slice(x);
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => {
                let w = self.knee_strike_rates(x);
                xp[2] = x[1];
                xp[N..2 * N].copy_from_slice(&w);
                Jump::To(Self::KNEE_LOCKED)
            }
            (false, 1) => Jump::Terminal(Termination::fall(
                "the swing foot struck the ground before the knee locked",
            )),
            (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                let tol = 1e-9 * self.legs.leg_length();
                if h < -tol || s <= tol {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot passed under the stance foot (scuffing)",
                    ));
                }
                self.heel_strike_state(x, s, xp);
                Jump::To(Self::KNEE_FREE)
            }
            (false, 2) | (true, 1) => Jump::Terminal(Termination::fall("the hip hit the ground")),
            _ => Jump::Terminal(Termination::fall(TORSO_FALL)),
        }
    }
    fn check(&self, mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        if !Self::is_knee_locked(mode) && x[2] - x[1] > crate::models::KneedWalker::KNEE_TOLERANCE {
            return Some(Termination::fall("the knee hyperextended"));
        }
        if x[Self::STEP_TIME] > self.legs.max_step_time {
            return Some(Termination::fall(format!(
                "the step did not end within {:.3} s",
                self.legs.max_step_time
            )));
        }
        None
    }
}

/// Gravity, the torso's shaping and the dampers' absence: `V + V_s` is the potential of
/// every conservative force (all of them with `torso_reaction = none`, no dampers).
impl crate::hybrid::Mechanical for KneedWalkerTorso {
    fn dof(&self) -> usize {
        N
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.gravity_potential(q) + self.shaping_potential(q)
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        let mut gsum = [0.0; N];
        for (m, _, c) in self.masses() {
            for j in 0..N {
                gsum[j] += m * c[j];
            }
        }
        for j in 0..N {
            out[j] = -self.legs.g * gsum[j] * q[j].sin();
        }
        out[QT] += self.k_tor * self.m_tor * self.l_tor * self.legs.g * q[QT].sin();
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < N).then_some(k)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}

impl Invariants for KneedWalkerTorso {
    /// The shaped energy `½ q̇ᵀ M q̇ + V(q) − k m_tor l_tor g cos q_t − M_tot g x_foot
    /// sin γ` (J): constant in the swing phases with `torso_reaction = none` and no
    /// dampers.
    fn energy(&self, mode: Mode, x: &[f64]) -> f64 {
        let (q, _) = self.angles_and_rates(mode, x);
        self.kinetic_energy(mode, x) + self.gravity_potential(&q) + self.shaping_potential(&q)
            - self.total_mass() * self.legs.g * x[Self::X_FOOT] * self.legs.slope.sin()
    }
}
