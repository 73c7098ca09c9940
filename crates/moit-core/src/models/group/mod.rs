//! The group parameters of every model: the offset, speed, energy and time-shift actions
//! of thesis ch. 4 (and the CPG's adjoint, 5.1.2) as live parameters, declared once.
//!
//! Each model's [`ModelInfo`] says which actions it has ([`Symmetries`]: data, no code),
//! and the registry appends their [`ParamSpec`]s to its table (group
//! [`ParamGroup::Action`], all live), so `moit params`, `--set speed=1.3`, a sweep's
//! `--vary speed=0.8:1.4:7`, a scenario's `[action]` table, the app's group panel and
//! [`crate::game::Character::set_param`] reach them with no front-end code. The keys:
//!
//! ```text
//!   offset      b    q ↦ q + b   u = ∇V(q) - ∇V(q - b)         (4.7-4.9)
//!               on a walker or the wheel: the same gait on ground tilted by b (6.3.1)
//!   speed       ε    t ↦ t/ε, q̇ ↦ ε q̇   u = (1 - ε²) ∇V(q)      (4.10, 6.3.1)
//!   energy      ε    E ↦ ε² E: q ↦ f q, q̇ ↦ ε q̇, f = ε (quadratic V), ε² (gravity)  (4.11)
//!               on the walkers the thesis's approximation (6.3, 6.4.1), see below
//!   time_shift  τ    t ↦ t + τ: the motion runs τ seconds late (4.1.4); u = 0
//!   adjoint     1/0  CPG models: transform the CPG by the adjoint (5.1.2) or not
//! ```
//!
//! The values compose by the group law into one [`Action`] ([`ModelKind::group_action`]:
//! energy first, then speed, then the offset, so an offset always moves the portrait by
//! exactly `b`, and the time shift last, so `τ` is the actioned run's start time), which [`crate::symmetry::Symmetric`] realises with the potential-shaping
//! torque. At the identity (0, 1, 1, 0) the model is built exactly as without actions: not
//! wrapped, bit for bit the same flow.
//!
//! **What "applied" means.** A scenario with an action starts at `g(x0)` (its initial state
//! mapped by the action) at time `τ`, so its run *is* the action applied to the unactioned
//! run, wherever the action is exact. A live change (a slider, `set_param`) keeps the
//! running state, and the motion converges onto the transformed cycle `g(C)` where `C` is
//! stable; [`ModelKind::group_action`] maps the stored reference cycle onto that prediction
//! with no simulation.
//!
//! **The walkers' and the wheel's offset.** Their angles are measured from the vertical
//! and their mass matrices depend on angle differences only, so a uniform offset is a rigid
//! rotation about the stance foot. It is exact once the ground turns with it: the offset
//! `b` walks the gait of the `slope` parameter on ground of slope `slope ∓ b` (the sign is
//! each model's angle convention, [`OffsetKind::RotateGround`]); `b > 0` on the kneed
//! walker walks up a slope `b` steeper (thesis fig. 6.36).
//!
//! **The walkers' energy** is not a symmetry (6.3): gravity is linear, but the strike
//! geometry and leg lengths are fixed. The thesis's combined method walks the passive gait
//! of a steeper slope, offset back onto the ground; moit takes the gait of slope
//! `ε² · slope` (a passive gait's energy grows about linearly with its slope), so the
//! gait's energy is only about `ε²` times the reference's, and its shape is the other
//! slope's gait. The predicted cycle drawn for it is `q̇ ↦ ε q̇`, and the gap is the
//! approximation's. (The exact search, [`crate::models::walker_actions::energy_scaling`],
//! needs a Newton solve per value: not a slider.)
//!
//! ```
//! use moit_core::models::ModelKind;
//! use moit_core::params::ParamGroup;
//!
//! let kind = ModelKind::MassSpring;
//! let keys: Vec<_> = kind.params().iter()
//!     .filter(|s| s.group == ParamGroup::Action).map(|s| s.key).collect();
//! assert_eq!(keys, ["offset", "speed", "energy", "time_shift"]);
//! let mut p = kind.default_params();
//! p.set("speed", 2.0).unwrap();
//! p.set("offset", 0.5).unwrap();
//! let g = kind.group_action(&p).unwrap();
//! assert_eq!((g.time_scale, g.offset[0]), (2.0, 0.5));
//! let err = p.set("speed", 0.0).unwrap_err().to_string();
//! assert!(err.contains("params.speed") && err.contains("[0.2, 3]"), "{err}");
//! ```

mod build;
mod table;
mod wrap;

pub use build::live_change;
pub(crate) use build::{build, initial};
pub(crate) use table::table;
pub use wrap::MechanicalModel;

use super::Model;
use crate::Error;
use crate::params::{ParamGroup, Params};
use crate::symmetry::Action;

/// Key of the offset action.
pub const OFFSET: &str = "offset";
/// Key of the speed action (time scaling).
pub const SPEED: &str = "speed";
/// Key of the energy action.
pub const ENERGY: &str = "energy";
/// Key of the time-shift action.
pub const TIME_SHIFT: &str = "time_shift";
/// Key of the adjoint switch of CPG models.
pub const ADJOINT: &str = "adjoint";

/// Whether an action is a symmetry of the model (the transformed run equals the simulated
/// controlled one) or an approximation, and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exactness {
    /// Exact: guards and resets are equivariant.
    Exact,
    /// An approximation; the text says what breaks (it becomes the key's doc).
    Approximate(&'static str),
    /// Exact while the parameter `key` is zero (a damping), else an approximation; `doc`
    /// becomes the key's doc.
    ExactWhenZero {
        /// The parameter.
        key: &'static str,
        /// The key's doc.
        doc: &'static str,
    },
}

impl Exactness {
    /// Whether it is exact at these parameters.
    pub fn holds(self, params: &Params) -> bool {
        match self {
            Exactness::Exact => true,
            Exactness::Approximate(_) => false,
            Exactness::ExactWhenZero { key, .. } => params.try_get(key).is_ok_and(|v| v == 0.0),
        }
    }

    const fn doc_or(self, exact: &'static str) -> &'static str {
        match self {
            Exactness::Exact => exact,
            Exactness::Approximate(doc) | Exactness::ExactWhenZero { doc, .. } => doc,
        }
    }
}

/// How a model realises the offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OffsetKind {
    /// Potential shaping `u = ∇V(q) - ∇V(q - b)` on every coordinate (constant `M`, no
    /// guard that sees the shift): a spring, the Duffing oscillator, the ship.
    Potential,
    /// A rigid rotation of a walker or wheel: potential shaping on every angle, and the
    /// ground turned with it to slope `slope + sign · b`.
    RotateGround {
        /// `+1` or `-1`: the model's angle convention.
        sign: f64,
    },
}

/// The offset a model has: its unit, range and kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetSupport {
    /// Unit of the coordinates (`"m"`, `"rad"`).
    pub unit: &'static str,
    /// Smallest offset.
    pub min: f64,
    /// Largest offset (for walkers: where the strike geometry still holds).
    pub max: f64,
    /// How it is realised.
    pub kind: OffsetKind,
    /// Whether it is a symmetry.
    pub exactness: Exactness,
}

/// The energy action a model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergySupport {
    /// `q ↦ ε^p q`, `q̇ ↦ ε q̇` is a symmetry of the conservative field (`p = 1`: a
    /// quadratic potential, `p = 2`: gravity): no torque (the plant is built as it is).
    Natural {
        /// The posture exponent `p`.
        posture: i32,
    },
    /// `q ↦ ε^p q`, `q̇ ↦ ε q̇` made a symmetry by the potential-shaping torque
    /// `u = ∇V(q) - ε^p ε^(2-2p) ∇V(q / ε^p)`: exact for the trajectories, though the
    /// energy scales by exactly `ε²` only where `V` is homogeneous (the Duffing
    /// oscillator's cubic term, the ship away from small angles).
    Controlled {
        /// The posture exponent `p`.
        posture: i32,
    },
    /// The walkers' approximation: the passive gait of slope `ε² · slope`, offset back
    /// onto the ground (thesis 6.3, 6.4.1).
    GaitSlope,
}

/// A CPG model's adjoint: build the model from parameters with its CPG transformed for
/// the plant action (thesis 5.1.2).
pub type AdjointFn = fn(&Params, &Action) -> Result<Box<dyn Model>, Error>;

/// Which group actions a model has (declared in its [`ModelInfo`]).
#[derive(Debug, Clone, Copy)]
pub struct Symmetries {
    /// The offset.
    pub offset: Option<OffsetSupport>,
    /// The speed action.
    pub speed: Option<Exactness>,
    /// The largest speed (3 unless the model leaves its validity sooner: a wheel sped up
    /// enough leaves the ground).
    pub speed_max: f64,
    /// The energy action.
    pub energy: Option<EnergySupport>,
    /// The time shift (models with a periodic motion).
    pub time_shift: bool,
    /// The CPG's adjoint, for CPG models.
    pub adjoint: Option<AdjointFn>,
}

impl Symmetries {
    /// No action.
    pub const NONE: Symmetries = Symmetries {
        offset: None,
        speed: None,
        speed_max: 3.0,
        energy: None,
        time_shift: false,
        adjoint: None,
    };

    /// Only the time shift (a periodic motion with no potential to shape).
    pub const TIME_SHIFT: Symmetries = Symmetries {
        time_shift: true,
        ..Symmetries::NONE
    };

    /// A walker's: the ground-turning offset, the speed (exact), the thesis's energy
    /// approximation and the time shift; `sign` is its angle convention.
    pub const fn walker(sign: f64) -> Symmetries {
        Symmetries {
            offset: Some(OffsetSupport {
                unit: "rad",
                min: -0.15,
                max: 0.15,
                kind: OffsetKind::RotateGround { sign },
                exactness: Exactness::Exact,
            }),
            speed: Some(Exactness::Exact),
            speed_max: 3.0,
            energy: Some(EnergySupport::GaitSlope),
            time_shift: true,
            adjoint: None,
        }
    }

    /// An oscillator's (`M q̈ + ∇V(q) = u` with constant `M` and no guard): the offset by
    /// potential shaping in `unit` within `±range`, the speed (`speed` says when it is exact), the energy
    /// (`energy`) and the time shift.
    pub const fn oscillator(
        unit: &'static str,
        range: f64,
        speed: Exactness,
        energy: EnergySupport,
    ) -> Symmetries {
        Symmetries {
            offset: Some(OffsetSupport {
                unit,
                min: -range,
                max: range,
                kind: OffsetKind::Potential,
                exactness: Exactness::Exact,
            }),
            speed: Some(speed),
            speed_max: 3.0,
            energy: Some(energy),
            time_shift: true,
            adjoint: None,
        }
    }

    /// Number of parameters these actions add.
    pub const fn count(&self) -> usize {
        self.offset.is_some() as usize
            + self.speed.is_some() as usize
            + self.energy.is_some() as usize
            + self.time_shift as usize
            + self.adjoint.is_some() as usize
    }
}

/// The key of the parameter that sets a model's number of coordinates (the fish's
/// `joints`); a model without it has [`ModelInfo::dof`] coordinates.
///
/// [`ModelInfo::dof`]: crate::models::ModelInfo::dof
pub const DOF_KEY: &str = "joints";

/// The number of generalised coordinates of `info`'s model at `params`: [`DOF_KEY`] where
/// the table has it, else [`crate::models::ModelInfo::dof`].
pub fn dof_of(info: &crate::models::ModelInfo, params: &Params) -> Option<usize> {
    let n = info.dof?;
    Some(
        params
            .try_get(DOF_KEY)
            .map_or(n, |j| if j >= 1.0 { j as usize } else { n }),
    )
}

/// The group parameters' values (identity for keys a table lacks: parameters made from a
/// model's own table, without the registry's actions, act as the identity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupValues {
    /// Offset `b`.
    pub offset: f64,
    /// Speed `ε`.
    pub speed: f64,
    /// Energy `ε`.
    pub energy: f64,
    /// Time shift `τ` (s).
    pub time_shift: f64,
    /// Whether CPG models transform their CPG by the adjoint.
    pub adjoint: bool,
}

impl GroupValues {
    /// Read them from `params`.
    pub fn of(params: &Params) -> Self {
        let get = |key, default| params.try_get(key).unwrap_or(default);
        Self {
            offset: get(OFFSET, 0.0),
            speed: get(SPEED, 1.0),
            energy: get(ENERGY, 1.0),
            time_shift: get(TIME_SHIFT, 0.0),
            adjoint: get(ADJOINT, 1.0) >= 0.5,
        }
    }

    /// Whether every group parameter is at the identity (the adjoint switch included).
    pub fn is_identity(&self) -> bool {
        self.plant_is_identity() && self.time_shift == 0.0 && self.adjoint
    }

    /// Whether the plant is the unactioned one (the time shift never changes it).
    pub fn plant_is_identity(&self) -> bool {
        self.offset == 0.0 && self.speed == 1.0 && self.energy == 1.0
    }
}

/// `params` with every group parameter at its identity (the reference motion the actions
/// transform): what the app's reference cycle and its *Reset to identity* use.
pub fn at_identity(params: &Params) -> Params {
    let mut out = params.clone();
    for spec in params
        .specs()
        .iter()
        .filter(|s| s.group == ParamGroup::Action)
    {
        out.set_unchecked(spec.key, spec.default);
    }
    out
}
