//! Out of the sagittal plane (thesis 8.2): the parameters every walker gets for foot
//! actuation, lateral sway and turning, declared once and appended by the registry to
//! the table of every model whose [`Motion`] is [`Motion::Walk`] (as the group actions'
//! are, [`super::group`]), in the app's *Out of plane* panel ([`ParamGroup::World`]).
//!
//! ```text
//!   foot_r      r ∈ [0, 1]   after each heel strike q̇ ↦ (1 − r) q̇ + r q̇*   (eq. 8.1)
//!   sway        α (rad)      gravity in the sagittal plane g cos α           (eq. 8.2)
//!   sway_mode   constant | sine | pd: α constant, α0 sin synced to the steps, or a
//!               PD-stabilised coronal pendulum (8.2.2)
//!   sway_comp   on/off       the compensating speed action ε = 1/sqrt(cos α)
//!   turn_rate   ω (rad/s)    the sagittal plane yaws about the stance foot (8.2.2)
//!   hip_width   w (m)        feet ±w beside the centreline
//!   mu          μ            foot friction: a turn needing more is warned of
//! ```
//!
//! At their defaults (all zero, `mu` 0.8, `hip_width` 0.1) the walker is built exactly as
//! without them, bit for bit the same flow.
//!
//! ```
//! use moit_core::models::ModelKind;
//! use moit_core::params::ParamGroup;
//!
//! let keys: Vec<_> = ModelKind::KneedWalker.params().iter()
//!     .filter(|s| s.group == ParamGroup::World).map(|s| s.key).collect();
//! assert!(keys.contains(&"foot_r") && keys.contains(&"turn_rate"));
//! assert!(!ModelKind::MassSpring.params().iter().any(|s| s.key == "sway"));
//! ```

mod foot;
mod limit;
pub mod measure;
mod sway;
mod table;

pub use foot::FootActuated;
pub use limit::{LimitCycle, find as find_limit_cycle, options as cycle_options};
pub use sway::{SwayMotion, Swayed};
pub use table::SwayTable;

use super::{Model, ModelInfo, Motion};
use crate::Error;
use crate::hybrid::Mode;
use crate::params::{ParamGroup, ParamSpec, Params};

/// Key of foot actuation's blend `r` (thesis eq. 8.1).
pub const FOOT_R: &str = "foot_r";
/// Key of the sway angle `α` (rad; the amplitude `α0` in the sine and PD modes).
pub const SWAY: &str = "sway";
/// Key of the sway's mode.
pub const SWAY_MODE: &str = "sway_mode";
/// Key of the sway compensation switch.
pub const SWAY_COMP: &str = "sway_comp";
/// Key of the PD sway's stiffness gain.
pub const SWAY_KP: &str = "sway_kp";
/// Key of the PD sway's damping gain.
pub const SWAY_KD: &str = "sway_kd";
/// Key of the swing foot's 3-D clearance switch (the early heel collision).
pub const SWAY_CLEARANCE: &str = "sway_clearance";
/// Key of the turn rate.
pub const TURN_RATE: &str = "turn_rate";
/// Key of the hip half-width.
pub const HIP_WIDTH: &str = "hip_width";
/// Key of the foot friction coefficient.
pub const MU: &str = "mu";

/// The sway modes, in the order of [`SWAY_MODE`]'s choices.
pub const SWAY_MODES: &[&str] = &["constant", "sine", "pd"];

const fn world(spec: ParamSpec) -> ParamSpec {
    spec.live().in_group(ParamGroup::World)
}

/// The parameters appended to every walker's table.
pub const OUT_OF_PLANE_PARAMS: &[ParamSpec] = &[
    world(ParamSpec::new(
        FOOT_R,
        "1",
        0.0,
        0.0,
        1.0,
        "foot actuation r (thesis 8.2.1 eq. 8.1): after each heel strike the velocities move \
         a share r of the way to the cycle's, q' -> (1 - r) q' + r q'*; an impulse, not physics",
    )),
    world(ParamSpec::new(
        SWAY,
        "rad",
        0.0,
        -1.5,
        1.5,
        "lateral sway angle alpha (thesis 8.2.2 eq. 8.2): the sagittal plane tilted by alpha, \
         gravity in it g cos(alpha); the amplitude alpha0 in the sine and pd modes",
    )),
    ParamSpec::choice(
        SWAY_MODE,
        SWAY_MODES,
        "how the sway moves (thesis 8.2.2): constant alpha; alpha0 sin, one sway cycle per two \
         steps, reset at heel strikes; or a PD-stabilised coronal pendulum tracking +-alpha0",
    )
    .in_group(ParamGroup::World),
    world(ParamSpec::new(
        SWAY_COMP,
        "on/off",
        0.0,
        0.0,
        1.0,
        "compensate the sway by the speed action eps = 1/sqrt(cos alpha), u = (cos alpha - 1) N \
         (thesis 8.2.2; the printed eps^2 - 1 = cos alpha is a typo): the unswayed gait",
    )),
    world(ParamSpec::new(
        SWAY_KP,
        "1/s^2",
        40.0,
        0.0,
        2000.0,
        "PD sway stiffness k_p: alpha'' = (g/h) sin alpha - k_p (alpha - alpha_ref) - k_d alpha'; \
         must exceed g/h (h the leg length) to stabilise the coronal pendulum",
    )),
    world(ParamSpec::new(
        SWAY_KD,
        "1/s",
        8.0,
        0.0,
        500.0,
        "PD sway damping k_d",
    )),
    world(ParamSpec::new(
        SWAY_CLEARANCE,
        "on/off",
        0.0,
        0.0,
        1.0,
        "heel strike on the swing foot's 3-D height h cos(alpha) +- w sin(alpha) (hip half-width \
         w): the early heel collision the sway causes (thesis 8.2.2, fig. 8.8)",
    )),
    world(ParamSpec::new(
        TURN_RATE,
        "rad/s",
        0.0,
        -3.0,
        3.0,
        "turn rate omega (thesis 8.2.2): the sagittal plane yaws about the stance foot; the 2-D \
         dynamics are unchanged, the world path curves",
    )),
    world(ParamSpec::new(
        HIP_WIDTH,
        "m",
        0.1,
        0.0,
        0.5,
        "hip half-width w: the feet are placed w left and right of the centreline",
    )),
    world(ParamSpec::new(
        MU,
        "1",
        0.8,
        0.0,
        5.0,
        "foot friction coefficient: a turn needing more (v omega / g > mu) is warned of",
    )),
];

/// How many parameters the registry appends to `info`'s table.
pub const fn count(info: &ModelInfo) -> usize {
    match info.motion {
        Motion::Walk => OUT_OF_PLANE_PARAMS.len(),
        _ => 0,
    }
}

/// The out-of-plane parameters' values (the identity for keys a table lacks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfPlane {
    /// Foot actuation `r`.
    pub foot_r: f64,
    /// Sway angle (or amplitude) `α` (rad).
    pub sway: f64,
    /// Sway mode: index into [`SWAY_MODES`].
    pub sway_mode: usize,
    /// Whether the sway is compensated.
    pub sway_comp: bool,
    /// PD stiffness.
    pub sway_kp: f64,
    /// PD damping.
    pub sway_kd: f64,
    /// Whether the strike guard sees the 3-D clearance.
    pub sway_clearance: bool,
    /// Turn rate (rad/s).
    pub turn_rate: f64,
    /// Hip half-width (m).
    pub hip_width: f64,
    /// Foot friction.
    pub mu: f64,
}

impl OutOfPlane {
    /// Read them from `params`.
    pub fn of(params: &Params) -> Self {
        let get = |key, default| params.try_get(key).unwrap_or(default);
        Self {
            foot_r: get(FOOT_R, 0.0),
            sway: get(SWAY, 0.0),
            sway_mode: get(SWAY_MODE, 0.0) as usize,
            sway_comp: get(SWAY_COMP, 0.0) >= 0.5,
            sway_kp: get(SWAY_KP, 40.0),
            sway_kd: get(SWAY_KD, 8.0),
            sway_clearance: get(SWAY_CLEARANCE, 0.0) >= 0.5,
            turn_rate: get(TURN_RATE, 0.0),
            hip_width: get(HIP_WIDTH, 0.1),
            mu: get(MU, 0.8),
        }
    }

    /// Whether the sagittal dynamics are the plain walker's (no foot actuation, no sway):
    /// the turn rate, hip width and friction never change the 2-D flow.
    pub fn dynamics_are_plain(&self) -> bool {
        self.foot_r == 0.0 && self.sway == 0.0 && !self.sway_clearance
    }
}

/// The sway's motion for these values (the PD's `g / h` from the walker's `g` and leg
/// length; the sine's step period from the unswayed cycle). Errors name the key.
fn motion(
    v: &OutOfPlane,
    params: &Params,
    inner: &dyn Model,
    start: &(Mode, Vec<f64>),
) -> Result<SwayMotion, Error> {
    Ok(match v.sway_mode {
        0 => SwayMotion::Constant(v.sway),
        1 => {
            let cycle = limit::find(inner, start.0, &start.1, SWAY_MODE)?;
            SwayMotion::Sine {
                alpha0: v.sway,
                step_period: cycle.step_period(),
            }
        }
        _ => {
            let g = params.try_get("g").unwrap_or(9.81);
            let h = match inner.biped() {
                Some(b) => b.leg_length(),
                None => match (params.try_get("a"), params.try_get("b")) {
                    (Ok(a), Ok(b)) => a + b,
                    _ => 1.0,
                },
            };
            SwayMotion::Pd {
                alpha0: v.sway,
                kp: v.sway_kp,
                kd: v.sway_kd,
                g_over_h: g / h,
            }
        }
    })
}

/// The states the wrappers append to a walker's (the sway's clock, side or pendulum) for
/// these parameters, at their initial values: what a scenario's initial state gets.
pub(crate) fn initial_extras(params: &Params) -> Vec<f64> {
    let v = OutOfPlane::of(params);
    if v.dynamics_are_plain() {
        return Vec::new();
    }
    let m = match v.sway_mode {
        0 => SwayMotion::Constant(v.sway),
        1 => SwayMotion::Sine {
            alpha0: v.sway,
            step_period: 1.0,
        },
        _ => SwayMotion::Pd {
            alpha0: v.sway,
            kp: 0.0,
            kd: 0.0,
            g_over_h: 0.0,
        },
    };
    m.extras(v.sway_clearance)
}

/// Wrap a built walker for its foot actuation and sway (the registry's
/// [`super::ModelKind::build_on`] calls this after the group actions): the model itself
/// when [`OutOfPlane::dynamics_are_plain`], else [`Swayed`] (when it sways) inside
/// [`FootActuated`] (when `foot_r > 0`), the foot actuation's cycle that of the swayed
/// walker.
pub(crate) fn wrap(
    info: &ModelInfo,
    params: &Params,
    model: Box<dyn Model>,
) -> Result<Box<dyn Model>, Error> {
    let v = OutOfPlane::of(params);
    if v.dynamics_are_plain() {
        return Ok(model);
    }
    let start = limit::initial_state(info, params, &[])?;
    let mut model = model;
    if v.sway != 0.0 || v.sway_clearance {
        let m = motion(&v, params, model.as_ref(), &start)?;
        let w = v.sway_clearance.then_some(v.hip_width);
        model = Box::new(Swayed::new(model, m, v.sway_comp, w)?);
    }
    if v.foot_r != 0.0 {
        let mut x0 = start.1.clone();
        x0.extend(initial_extras(params));
        model = Box::new(FootActuated::new(model, v.foot_r, start.0, &x0)?);
    }
    Ok(model)
}
