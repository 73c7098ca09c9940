//! The kneed walker as a [`HybridSystem`]: its modes, the flow (forwarded to the
//! dynamics), the guards and the foot-contact geometry they read, the resets (the
//! impacts, or a fall) and the checks on a run and on an initial state.

use std::borrow::Cow;

use super::dynamics::Coeffs;
use super::{
    KNEE_FREE, KNEE_FREE_RIGHT, KNEE_LOCKED, KNEE_LOCKED_RIGHT, KNEE_TOLERANCE, KneedWalker,
};
use crate::hybrid::{FlowConstants, GuardSpec, HybridSystem, Jump, Mode, Termination};
use crate::numerics::fdlibm::{sin_cos, sin_cos2};

const FREE_GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("knee-strike"),
    GuardSpec::falling("foot-strike-bent-knee"),
    GuardSpec::falling("hip-ground"),
];
const LOCKED_GUARDS: [GuardSpec; 2] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("hip-ground"),
];

impl KneedWalker {
    /// Swing foot relative to the stance foot, `(s, h)`: distance ahead along the slope
    /// and height above it (m). In the knee-locked modes the shank angle is `q2`.
    pub fn swing_foot(&self, mode: Mode, x: &[f64]) -> (f64, f64) {
        // Each segment's vector turned into the slope's frame: a segment at angle θ from
        // the vertical is at θ + γ from the slope's normal (three `sin_cos`, two when the
        // knee is locked, instead of rotating the world-frame vector).
        let (l, lt, ls) = (self.leg_length(), self.thigh_length(), self.shank_length());
        let ((s1, c1), (s2, c2)) = sin_cos2(x[0] + self.slope, x[1] + self.slope);
        let (s3, c3) = if Self::is_knee_locked(mode) {
            (s2, c2)
        } else {
            sin_cos(x[2] + self.slope)
        };
        (-l * s1 + lt * s2 + ls * s3, l * c1 - lt * c2 - ls * c3)
    }

    /// Hip height above the slope divided by `L`: `cos(q1 + γ)`.
    pub fn hip_height(&self, x: &[f64]) -> f64 {
        sin_cos(x[0] + self.slope).1
    }

    /// Check that `(mode, x)` is a valid initial state (for `Model::check_state`).
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), crate::Error> {
        if x.len() != 8 {
            return Err(crate::Error::Dimension {
                field: "initial".into(),
                expected: 8,
                got: x.len(),
            });
        }
        // The hip-ground guard's range (not `cos(q1 + γ) > 0`, which a stance angle wound
        // by a full turn also passes and the guard could then never fire).
        if (x[0] + self.slope).abs() >= std::f64::consts::FRAC_PI_2 || x[0].is_nan() {
            return Err(crate::Error::OutOfRange {
                field: "initial.q1".into(),
                value: x[0],
                range: format!(
                    "(-pi/2 - slope, pi/2 - slope) = ({:.6}, {:.6}) rad (hip above the slope)",
                    -std::f64::consts::FRAC_PI_2 - self.slope,
                    std::f64::consts::FRAC_PI_2 - self.slope
                ),
            });
        }
        match mode {
            KNEE_FREE | KNEE_FREE_RIGHT if x[2] - x[1] > KNEE_TOLERANCE => {
                Err(crate::Error::OutOfRange {
                    field: "initial.q3".into(),
                    value: x[2],
                    range: format!("(-inf, q2 = {}] rad (the knee cannot hyperextend)", x[1]),
                })
            }
            KNEE_LOCKED | KNEE_LOCKED_RIGHT if x[2] != x[1] || x[5] != x[4] => {
                Err(crate::Error::Invalid {
                    field: "initial.q3".into(),
                    message: "in the knee-locked mode q3 = q2 and q3_dot = q2_dot".into(),
                })
            }
            KNEE_FREE | KNEE_LOCKED | KNEE_FREE_RIGHT | KNEE_LOCKED_RIGHT => Ok(()),
            _ => Err(crate::Error::OutOfRange {
                field: "mode".into(),
                value: mode as f64,
                range: "[0, 3]".into(),
            }),
        }
    }
}

impl HybridSystem for KneedWalker {
    fn dim(&self) -> usize {
        8
    }
    fn input_dim(&self) -> usize {
        3
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        [
            "q1",
            "q2",
            "q3",
            "q1_dot",
            "q2_dot",
            "q3_dot",
            "x_foot",
            "step_time",
        ][i]
            .into()
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["u1", "u2", "u3"][i].into()
    }
    fn mode_count(&self) -> usize {
        4
    }
    fn mode_name(&self, mode: Mode) -> Cow<'static, str> {
        match mode {
            KNEE_LOCKED => "knee-locked",
            KNEE_FREE_RIGHT => "knee-free-right",
            KNEE_LOCKED_RIGHT => "knee-locked-right",
            _ => "knee-free",
        }
        .into()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.flow_prepared(mode, &self.flow_constants(mode), t, x, u, dx)
    }
    fn flow_constants(&self, mode: Mode) -> FlowConstants {
        self.coeffs(mode).pack()
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        _t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        // A wrapper that forwards `flow_prepared` but not `flow_constants` would hand over
        // the default (zero) constants: m11 is positive for every walker.
        debug_assert!(
            k.0[3] > 0.0,
            "kneed walker: flow_prepared without its flow_constants"
        );
        let a = Self::qdd_with(&Coeffs::unpack(k), mode, x, u);
        // One length check each instead of one per component.
        let (x, dx) = (&x[..6], &mut dx[..8]);
        dx[0] = x[3];
        dx[1] = x[4];
        dx[2] = if Self::is_knee_locked(mode) {
            x[4]
        } else {
            x[5]
        };
        dx[3] = a[0];
        dx[4] = a[1];
        dx[5] = a[2];
        dx[6] = 0.0;
        dx[7] = 1.0;
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        if Self::is_knee_locked(mode) {
            &LOCKED_GUARDS
        } else {
            &FREE_GUARDS
        }
    }
    fn guard(&self, mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => x[1] - x[2],
            (false, 1) | (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                h.max(-s)
            }
            // The hip reaches the slope when the stance leg, at q1 + γ from the slope's
            // normal, passes horizontal: π/2 - |q1 + γ| has the sign of the hip height
            // cos(q1 + γ) (and the same zero) wherever a gait can be, without a cosine.
            _ => std::f64::consts::FRAC_PI_2 - (x[0] + self.slope).abs(),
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
        let right = Self::is_right_stance(mode);
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => {
                let v = self.knee_strike_velocities_in(mode, &x[0..3], &x[3..6]);
                xp[2] = x[1];
                xp[3] = v[0];
                xp[4] = v[1];
                xp[5] = v[1];
                Jump::To(if right {
                    KNEE_LOCKED_RIGHT
                } else {
                    KNEE_LOCKED
                })
            }
            (false, 1) => Jump::Terminal(Termination::fall(
                "the swing foot struck the ground before the knee locked",
            )),
            (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                let tol = 1e-9 * self.leg_length();
                if h < -tol || s <= tol {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot passed under the stance foot (scuffing)",
                    ));
                }
                let v = self.heel_strike_velocities_in(mode, x[0], x[1], x[3], x[4]);
                xp[0] = x[1];
                xp[1] = x[0];
                xp[2] = x[0];
                xp[3] = v[0];
                xp[4] = v[1];
                xp[5] = v[1];
                xp[6] = x[6] + s;
                xp[7] = 0.0;
                // The other leg stands now; with equal legs which one is not tracked.
                Jump::To(if right || self.alpha_b == 1.0 {
                    KNEE_FREE
                } else {
                    KNEE_FREE_RIGHT
                })
            }
            _ => Jump::Terminal(Termination::fall("the hip hit the ground")),
        }
    }
    fn check(&self, mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        if !Self::is_knee_locked(mode) && x[2] - x[1] > KNEE_TOLERANCE {
            return Some(Termination::fall("the knee hyperextended"));
        }
        if x[7] > self.max_step_time {
            return Some(Termination::fall(format!(
                "the step did not end within {:.3} s",
                self.max_step_time
            )));
        }
        None
    }
}
