//! The simplest walking model (Garcia, Chatterjee, Ruina & Coleman 1998, "The simplest
//! walking model: stability, complexity, and scaling", J. Biomech. Eng. 120(2):281–288):
//! the compass gait of thesis 8.2.1 with a point-mass hip `M`, point masses `m` at the
//! feet and `m/M -> 0`, in time scaled by `sqrt(l/g)`. Its one parameter is the slope.
//!
//! ```text
//!   θ  stance leg angle from the slope normal (> 0 leaning back, at the start of a step)
//!   φ  angle between the legs, φ = θ - (swing leg angle from the normal)
//!   state [θ, φ, θ̇, φ̇, x_foot]   (x_foot: stance foot along the slope, in leg lengths)
//!   flow   θ̈ = sin(θ - γ)
//!          φ̈ = sin(θ - γ) + sin φ (θ̇² - cos(θ - γ))                     Garcia eq. (3)
//!   heel strike  φ = 2θ with the swing foot ahead (φ < 0 here: θ < 0 at the strike)
//!          guard  2 max(sin(θ - φ/2), sin(φ/2))   (falling)
//!          θ⁺ = -θ⁻,  φ⁺ = -2θ⁻,  θ̇⁺ = cos(2θ⁻) θ̇⁻,
//!          φ̇⁺ = cos(2θ⁻)(1 - cos(2θ⁻)) θ̇⁻                              Garcia eq. (4)
//!   energy  ½ θ̇² + cos(θ - γ) - x_foot sin γ   (per M l², the feet carry none)
//! ```
//!
//! In the compass gait's coordinates ([`super::compass_gait`], counter-clockwise angles
//! from the vertical) `θ = q1 + γ` and `φ = q1 - q2`; `tools/compass_gait.py` derives both
//! lines above as the limit `m/m_h -> 0` (a = 0, b = l) of the compass gait, and
//! `tests/walkers_compass.rs` checks the limit numerically, fixed points included.
//!
//! The guard is the compass gait's (foot height over `sin α`, positive when the foot is
//! behind): the swing foot passes through the slope near mid-swing (`φ ≈ 0`, "foot
//! scuffing", which Garcia et al. ignore) without ending the step. A foot that comes down
//! ahead of the stance foot right at mid-swing (the stance leg already past the normal)
//! is a fall (stubbed), as are the stance or the swing leg passing horizontal.
//!
//! The model has no inputs and is not a [`crate::hybrid::Mechanical`] system: the swing
//! equation is the feet's equation divided by their vanishing mass, so no common
//! potential `V(θ, φ)` gives both rows.

use std::borrow::Cow;
use std::f64::consts::FRAC_PI_2;

use crate::Error;
use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

use super::{Ground, ModelInfo, ModelKind, Motion, Symmetries};
use crate::analysis::CycleSpec;

/// Parameter table of [`SimplestWalker`]: the slope alone (dimensionless model).
pub const SIMPLEST_WALKER_PARAMS: &[ParamSpec] = &[ParamSpec::new(
    "slope",
    "rad",
    0.009,
    -0.1,
    0.1,
    "slope angle gamma (> 0: downhill); Garcia et al.'s period-one gait is stable for 0 < gamma < 0.015",
)];

const GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("stance-past-horizontal"),
    GuardSpec::falling("swing-past-horizontal"),
];

/// Below this half inter-leg angle (rad) a strike is a stubbed foot at mid-swing.
const STUB_ANGLE: f64 = 1e-6;

/// Garcia et al.'s simplest walking model on a slope (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimplestWalker {
    /// Slope `γ` (rad).
    pub slope: f64,
}

impl Default for SimplestWalker {
    fn default() -> Self {
        Self { slope: 0.009 }
    }
}

impl SimplestWalker {
    /// Index of the heel-strike guard (the Poincaré section of a walking cycle).
    pub const HEEL_STRIKE: usize = 0;
    /// Index of the "stance leg past horizontal" guard.
    pub const STANCE_FALL: usize = 1;
    /// Index of the "swing leg past horizontal" guard.
    pub const SWING_FALL: usize = 2;

    /// Garcia et al. (1998), γ = 0.009: the stable "long-period" gait just after heel
    /// strike, `(θ*, θ̇*)`.
    pub const GARCIA_LONG_PERIOD: (f64, f64) = (0.200_310_900_494_83, -0.199_832_472_917_64);
    /// Garcia et al. (1998), γ = 0.009: the unstable "short-period" gait, `(θ*, θ̇*)`.
    pub const GARCIA_SHORT_PERIOD: (f64, f64) = (0.193_937_369_606_24, -0.203_866_927_319_62);

    /// From a validated parameter set of [`SIMPLEST_WALKER_PARAMS`].
    pub fn from_params(p: &Params) -> Self {
        Self {
            slope: p.get("slope"),
        }
    }

    /// State just after a heel strike with stance angle `theta` (> 0) and rate
    /// `theta_dot`: `[θ, 2θ, θ̇, (1 - cos 2θ) θ̇, 0]` (on the strike surface, with the
    /// swing rate the strike map leaves).
    pub fn post_strike_state(theta: f64, theta_dot: f64) -> [f64; 5] {
        [
            theta,
            2.0 * theta,
            theta_dot,
            (1.0 - (2.0 * theta).cos()) * theta_dot,
            0.0,
        ]
    }

    /// Check an initial state: both legs below horizontal.
    pub fn check_initial(&self, x: &[f64]) -> Result<(), Error> {
        let range = "(-pi/2, pi/2) rad (the leg above horizontal)";
        if x[0].abs() >= FRAC_PI_2 {
            return Err(Error::OutOfRange {
                field: "initial.theta".into(),
                value: x[0],
                range: range.into(),
            });
        }
        if (x[0] - x[1]).abs() >= FRAC_PI_2 {
            return Err(Error::OutOfRange {
                field: "initial.phi".into(),
                value: x[1],
                range: format!("theta - phi in {range}"),
            });
        }
        Ok(())
    }

    /// Step length along the slope (leg lengths) of a strike at `x`:
    /// `sin(θ - φ) - sin θ` (`-2 sin θ` on the strike surface).
    pub fn step_length(x: &[f64]) -> f64 {
        (x[0] - x[1]).sin() - x[0].sin()
    }

    /// Stick figure in world coordinates (leg length 1, Y up); the camera follows the hip.
    pub fn draw_at(&self, x: &[f64]) -> Drawing {
        let mut d = Drawing::default();
        let (sg, cg) = self.slope.sin_cos();
        let foot = [x[4] * cg, -x[4] * sg];
        d.line(
            v2(foot[0] - 3.0 * cg, foot[1] + 3.0 * sg),
            v2(foot[0] + 5.0 * cg, foot[1] - 5.0 * sg),
            Role::Ground,
        );
        // Absolute angles from the vertical, counter-clockwise: q1 = θ - γ, q2 = q1 - φ.
        let q1 = x[0] - self.slope;
        let q2 = q1 - x[1];
        let hip = [foot[0] - q1.sin(), foot[1] + q1.cos()];
        let swing = [hip[0] + q2.sin(), hip[1] - q2.cos()];
        d.line(v2(foot[0], foot[1]), v2(hip[0], hip[1]), Role::Stance);
        d.line(v2(hip[0], hip[1]), v2(swing[0], swing[1]), Role::Swing);
        d.disc(v2(hip[0], hip[1]), 0.06, Role::Body);
        d.disc(v2(swing[0], swing[1]), 0.02, Role::Swing);
        d.disc(v2(foot[0], foot[1]), 0.02, Role::Stance);
        d.focus = v2(hip[0], hip[1]);
        d
    }
}

impl HybridSystem for SimplestWalker {
    fn dim(&self) -> usize {
        5
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["theta", "phi", "theta_dot", "phi_dot", "x_foot"][i].into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "single-support".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        let (th, ph, thd) = (x[0], x[1], x[2]);
        let (s, c) = (th - self.slope).sin_cos();
        dx[0] = thd;
        dx[1] = x[3];
        dx[2] = s;
        dx[3] = s + ph.sin() * (thd * thd - c);
        dx[4] = 0.0;
    }
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &GUARDS
    }
    fn guard(&self, _mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match index {
            Self::HEEL_STRIKE => 2.0 * (x[0] - 0.5 * x[1]).sin().max((0.5 * x[1]).sin()),
            Self::STANCE_FALL => x[0].cos(),
            _ => (x[0] - x[1]).cos(),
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
                if -0.5 * x[1] < STUB_ANGLE {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot stubbed the slope at mid-swing (the stance leg had passed the slope normal)",
                    ));
                }
                let c = (2.0 * x[0]).cos();
                xp[0] = -x[0];
                xp[1] = -2.0 * x[0];
                xp[2] = c * x[2];
                xp[3] = c * (1.0 - c) * x[2];
                xp[4] = x[4] + Self::step_length(x);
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

impl Invariants for SimplestWalker {
    /// `½ θ̇² + cos(θ - γ) - x_foot sin γ` per `M l²` (the feet's energy vanishes with
    /// their mass), conserved along a step.
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * x[2] * x[2] + (x[0] - self.slope).cos() - x[4] * self.slope.sin()
    }
}

/// The registry's entry for `simplest-walker`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "simplest-walker",
    title: "simplest walking model (Garcia et al. 1998)",
    params: SIMPLEST_WALKER_PARAMS,
    dof: Some(2),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[(
        "simplest-walker",
        include_str!("../../scenarios/simplest-walker.toml"),
    )],
    build: |p, _| Ok(Box::new(SimplestWalker::from_params(p))),
    initial,
    cycle,
    symmetry: Symmetries::TIME_SHIFT,
};

/// On Garcia's long-period gait, just after heel strike.
fn initial(_: &Params, _: Option<&crate::terrain::Terrain>) -> (Mode, Vec<f64>) {
    let (t, td) = SimplestWalker::GARCIA_LONG_PERIOD;
    (0, SimplestWalker::post_strike_state(t, td).to_vec())
}

/// Just after heel strike, free the angles and rates (the strike's constraints add
/// trivial multipliers 0), distance = the stance foot's position.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(
        0,
        SimplestWalker::HEEL_STRIKE,
        0,
        (0..4).collect(),
        Some(4),
    ))
}

mechanical_model!(
    SimplestWalker,
    kind = |_m| ModelKind::SimplestWalker,
    draw = |m, _, x, _| m.draw_at(x),
    {
        /// Just after a strike the swing leg is at `2θ` with rate `(1 - cos 2θ) θ̇`.
        fn complete_section(&self, x: &mut [f64]) {
            let s = SimplestWalker::post_strike_state(x[0], x[2]);
            x[1] = s[1];
            x[3] = s[3];
        }
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            vec![(0, 2), (1, 3)]
        }
    }
);
