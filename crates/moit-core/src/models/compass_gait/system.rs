//! The compass gait as a [`HybridSystem`]: one single-support mode, the flow, the strike
//! guard and the two falls, the strike's reset, and the check on an initial state.

use std::borrow::Cow;
use std::f64::consts::FRAC_PI_2;

use super::CompassGait;
use crate::Error;
use crate::hybrid::{GuardSpec, HybridSystem, Jump, Mode, Termination};

const GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("stance-past-horizontal"),
    GuardSpec::falling("swing-past-horizontal"),
];

/// Below this half inter-leg angle (rad) a strike is a stubbed foot at mid-swing.
const STUB_ANGLE: f64 = 1e-6;

impl CompassGait {
    /// Check an initial state: parameters valid and both legs below horizontal.
    pub fn check_initial(&self, x: &[f64]) -> Result<(), Error> {
        self.check_params()?;
        for (i, name) in [(0, "q1"), (1, "q2")] {
            let rel = x[i] + self.slope;
            if rel.abs() >= FRAC_PI_2 {
                return Err(Error::OutOfRange {
                    field: format!("initial.{name}"),
                    value: x[i],
                    range: format!(
                        "(-pi/2 - slope, pi/2 - slope) = ({:.6}, {:.6}) rad (the leg above horizontal)",
                        -FRAC_PI_2 - self.slope,
                        FRAC_PI_2 - self.slope
                    ),
                });
            }
        }
        Ok(())
    }
}

impl HybridSystem for CompassGait {
    fn dim(&self) -> usize {
        5
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q1", "q2", "q1_dot", "q2_dot", "x_foot"][i].into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "single-support".into()
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["u1", "u2"][i].into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let u = [
            u.first().copied().unwrap_or(0.0),
            u.get(1).copied().unwrap_or(0.0),
        ];
        let qdd = self.accelerations(x, u);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = qdd[0];
        dx[3] = qdd[1];
        dx[4] = 0.0;
    }
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &GUARDS
    }
    fn guard(&self, _mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match index {
            Self::HEEL_STRIKE => {
                let alpha = 0.5 * (x[1] - x[0]);
                let beta = 0.5 * (x[0] + x[1]) + self.slope;
                2.0 * (self.leg_length() - self.r) * beta.sin().max(-alpha.sin())
            }
            Self::STANCE_FALL => (x[0] + self.slope).cos(),
            _ => (x[1] + self.slope).cos(),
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
        match index {
            Self::HEEL_STRIKE => {
                if Self::half_leg_angle(x) < STUB_ANGLE {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot stubbed the slope at mid-swing (the stance leg had passed the slope normal)",
                    ));
                }
                xp.copy_from_slice(&self.heel_strike(x));
                Jump::To(mode)
            }
            Self::STANCE_FALL => Jump::Terminal(Termination::fall(
                "the stance leg passed horizontal (the hip reached the ground)",
            )),
            _ => Jump::Terminal(Termination::fall(
                "the swing leg swung past horizontal (a kick, not a step)",
            )),
        }
    }
}
