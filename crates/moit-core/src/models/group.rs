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

use super::{Model, ModelInfo, ModelKind};
use crate::Error;
use crate::hybrid::{Mechanical, Mode, delegate_hybrid_methods};
use crate::params::{ParamGroup, ParamSpec, Params};
use crate::pose::Drawing;
use crate::symmetry::{Action, Symmetric};
use crate::terrain::Terrain;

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

const SPEED_EXACT: &str = "speed action eps (thesis 4.2 eq. 4.10, 6.3.1): t -> t/eps, q' -> eps q', \
     torque u = (1 - eps^2) grad V; exact (guards see q only, resets are linear in q')";
const OFFSET_POTENTIAL: &str = "offset action b (thesis 4.2 eq. 4.7-4.9): q -> q + b, torque \
     u = grad V(q) - grad V(q - b); exact (constant mass, no guard)";
const OFFSET_GROUND: &str = "offset action b (thesis 6.3.1, fig. 6.36): every angle + b, torque \
     u = N(q) - N(q - b), the ground tilted with it: the same gait on another slope; exact";
const ENERGY_NATURAL: &str = "energy action eps (thesis 4.3 eq. 4.11): E -> eps^2 E, q -> f q, \
     q' -> eps q' (f = eps for a quadratic potential, eps^2 for gravity); a symmetry of the \
     field, no torque; exact";
const ENERGY_CONTROLLED: &str = "energy action eps (thesis 4.3 eq. 4.11): q -> eps q, q' -> eps q' \
     by the torque u = grad V(q) - eps grad V(q/eps); exact for the motion (E scales by \
     eps^2 in the quadratic part)";
const ENERGY_GAIT: &str = "energy action eps, the thesis's approximation (6.3, 6.4.1): the \
     passive gait of slope eps^2 slope, offset back onto this ground; energy about eps^2 E";
const TIME_SHIFT_DOC: &str = "time shift tau (thesis 4.1.4): t -> t + tau, the motion runs tau s \
     late; no torque; exact";
const ADJOINT_DOC: &str = "the CPG's adjoint transformation (thesis 5.1.2): 1 transforms the \
     CPG with the plant (tau -> tau/s, gains rescaled) so the entrained cycle moves with it, \
     0 transforms the plant only";

/// The model's table followed by its action parameters (what [`ModelKind::params`]
/// returns); `N` is `info.params.len() + info.symmetry.count()`.
pub(crate) const fn table<const N: usize>(info: &ModelInfo) -> [ParamSpec; N] {
    let mut out = [ParamSpec::new("", "", 0.0, 0.0, 0.0, ""); N];
    let mut n = 0;
    while n < info.params.len() {
        out[n] = info.params[n];
        n += 1;
    }
    let s = &info.symmetry;
    if let Some(o) = &s.offset {
        let doc = o.exactness.doc_or(match o.kind {
            OffsetKind::Potential => OFFSET_POTENTIAL,
            OffsetKind::RotateGround { .. } => OFFSET_GROUND,
        });
        out[n] = action(OFFSET, o.unit, 0.0, o.min, o.max, doc);
        n += 1;
    }
    if let Some(e) = &s.speed {
        let doc = e.doc_or(SPEED_EXACT);
        out[n] = action(SPEED, "1", 1.0, 0.2, 3.0, doc);
        n += 1;
    }
    if let Some(e) = &s.energy {
        let doc = match e {
            EnergySupport::Natural { .. } => ENERGY_NATURAL,
            EnergySupport::Controlled { .. } => ENERGY_CONTROLLED,
            EnergySupport::GaitSlope => ENERGY_GAIT,
        };
        // The walkers' passive gaits span about half to twice the reference slope.
        let (lo, hi) = match e {
            EnergySupport::GaitSlope => (0.8, 1.4),
            _ => (0.2, 3.0),
        };
        out[n] = action(ENERGY, "1", 1.0, lo, hi, doc);
        n += 1;
    }
    if s.time_shift {
        out[n] = action(TIME_SHIFT, "s", 0.0, -10.0, 10.0, TIME_SHIFT_DOC);
        n += 1;
    }
    if s.adjoint.is_some() {
        out[n] = action(ADJOINT, "on/off", 1.0, 0.0, 1.0, ADJOINT_DOC);
        n += 1;
    }
    assert!(n == N, "table length is params + actions");
    out
}

const fn action(
    key: &'static str,
    unit: &'static str,
    default: f64,
    min: f64,
    max: f64,
    doc: &'static str,
) -> ParamSpec {
    ParamSpec::new(key, unit, default, min, max, doc)
        .live()
        .in_group(ParamGroup::Action)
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

    /// Whether the plant is the unactioned one (the time shift never changes it).
    pub fn plant_is_identity(&self) -> bool {
        self.offset == 0.0 && self.speed == 1.0 && self.energy == 1.0
    }
}

impl ModelKind {
    /// The group element that carries a running motion from the group parameters `from`
    /// to `to` (`g_to ∘ g_from⁻¹`): what a live change applies to the state, so a motion
    /// on the old transformed cycle lands on the new one.
    pub fn group_change(self, from: &Params, to: &Params) -> Result<Action, Error> {
        Ok(self
            .group_action(to)?
            .compose(&self.group_action(from)?.inverse()))
    }
}

/// A live change of a running simulation's parameters (a slider, `set_param`, a key): the
/// model rebuilt for `to`, and the run going on from the current state mapped by
/// [`ModelKind::group_change`] (the identity unless a group parameter changed) at the
/// current time plus the change's time shift (a later `time_shift` delays the motion:
/// the clock jumps ahead and the state stays). Other parameters keep the state as it is.
pub fn live_change(
    kind: ModelKind,
    from: &Params,
    to: &Params,
    terrain: Option<&Terrain>,
    sim: &crate::sim::Simulation<Box<dyn Model>>,
) -> Result<crate::sim::Simulation<Box<dyn Model>>, Error> {
    let model = kind.build_on(to, terrain)?;
    let g = kind.group_change(from, to)?;
    let mut x = sim.state().to_vec();
    if kind.info().dof.is_some() {
        g.apply_state(sim.state(), &mut x);
    }
    model.check_state(sim.mode(), &x)?;
    crate::sim::Simulation::new_at(
        model,
        sim.time() + g.time_shift,
        sim.mode(),
        &x,
        *sim.options(),
    )
}

/// How a model with actions is built: the parameters its plant is built from (a walker's
/// ground slope), the parameters its initial state comes from (the gait's slope), and the
/// action the potential shaping realises.
struct Plan {
    base: Params,
    gait: Params,
    plant: Action,
    /// Whether the plant action needs a torque (not a natural symmetry).
    controlled: bool,
}

fn plan(info: &ModelInfo, params: &Params) -> Result<Plan, Error> {
    let v = GroupValues::of(params);
    let s = &info.symmetry;
    let dof = info.dof.unwrap_or(0);
    let mut base = params.clone();
    let mut gait = params.clone();
    let mut plant = Action::identity(dof);
    let mut controlled = false;
    let mut gait_shift = 0.0;
    if v.energy != 1.0 {
        match s.energy {
            Some(EnergySupport::Natural { posture }) => {
                plant = Action::energy_scaling(dof, v.energy, v.energy.powi(posture));
            }
            Some(EnergySupport::Controlled { posture }) => {
                plant = Action::energy_scaling(dof, v.energy, v.energy.powi(posture));
                controlled = true;
            }
            Some(EnergySupport::GaitSlope) => {
                let slope = params.get("slope");
                let gait_slope = v.energy * v.energy * slope;
                slope_spec(params).check(gait_slope).map_err(|_| Error::Invalid {
                    field: format!("params.{ENERGY}"),
                    message: format!(
                        "energy {} walks the gait of slope energy^2 * slope = {gait_slope:.4} rad, \
                         outside the walker's slopes {}",
                        v.energy,
                        slope_spec(params).range_text()
                    ),
                })?;
                gait.set_unchecked("slope", gait_slope);
                gait_shift = gait_slope - slope;
                controlled = true;
            }
            None => {}
        }
    }
    if v.speed != 1.0 {
        plant = Action::time_scaling(dof, v.speed).compose(&plant);
        controlled = true;
    }
    match s.offset.map(|o| o.kind) {
        Some(OffsetKind::Potential) if v.offset != 0.0 => {
            plant = Action::offset(&vec![v.offset; dof]).compose(&plant);
            controlled = true;
        }
        Some(OffsetKind::RotateGround { sign }) if v.offset != 0.0 || gait_shift != 0.0 => {
            // The plant walks ground `slope + sign b`; the torque rotates the gait of the
            // gait's slope onto it: an offset of `b` plus the gait's own rotation.
            let slope = params.get("slope");
            let ground = slope + sign * v.offset;
            base.set_unchecked("slope", ground);
            let total = v.offset - sign * gait_shift;
            plant = Action::offset(&vec![total; dof]).compose(&plant);
            controlled = true;
        }
        _ => {}
    }
    Ok(Plan {
        base,
        gait,
        plant,
        controlled,
    })
}

fn slope_spec(params: &Params) -> ParamSpec {
    *params
        .specs()
        .iter()
        .find(|s| s.key == "slope")
        .expect("a walker's table has a slope")
}

impl ModelKind {
    /// The group element the model's group parameters compose to: what maps the
    /// reference motion (all actions at the identity) onto the actioned one. Energy first,
    /// then speed, then the offset, then the time shift (so `τ` is the actioned run's
    /// start time). For the walkers' approximate energy
    /// it is the ideal `q̇ ↦ ε q̇`. Errors name the key.
    pub fn group_action(self, params: &Params) -> Result<Action, Error> {
        let v = GroupValues::of(params);
        let s = &self.info().symmetry;
        let dof = self.info().dof.unwrap_or(0);
        let mut g = Action::identity(dof);
        if let Some(e) = s.energy {
            let f = match e {
                EnergySupport::Natural { posture } | EnergySupport::Controlled { posture } => {
                    v.energy.powi(posture)
                }
                EnergySupport::GaitSlope => 1.0,
            };
            g = Action::energy_scaling(dof, v.energy, f).compose(&g);
        }
        g = Action::time_scaling(dof, v.speed).compose(&g);
        if s.offset.is_some() {
            g = Action::offset(&vec![v.offset; dof]).compose(&g);
        }
        // Last, so that `τ` is the start time of the actioned run, not `τ` scaled.
        g = Action::time_offset(dof, v.time_shift).compose(&g);
        g.validate()?;
        Ok(g)
    }

    /// Whether every action this model has is exact: the predicted cycle is where the
    /// run goes (else the fronts label the gap), for the current values.
    pub fn group_action_is_exact(self, params: &Params) -> bool {
        let v = GroupValues::of(params);
        let s = &self.info().symmetry;
        let speed_ok = v.speed == 1.0 || s.speed.is_some_and(|e| e.holds(params));
        let offset_ok = v.offset == 0.0 || s.offset.is_some_and(|o| o.exactness.holds(params));
        let energy_ok = v.energy == 1.0 || s.energy != Some(EnergySupport::GaitSlope);
        let adjoint_ok = s.adjoint.is_none() || v.adjoint || v.plant_is_identity();
        speed_ok && offset_ok && energy_ok && adjoint_ok
    }
}

/// Build a model whose group parameters are not all the identity (the registry's
/// [`ModelKind::build_on`] calls this).
pub(crate) fn build(
    info: &ModelInfo,
    params: &Params,
    terrain: Option<&Terrain>,
) -> Result<Box<dyn Model>, Error> {
    let p = plan(info, params)?;
    let v = GroupValues::of(params);
    let model = match info.symmetry.adjoint {
        Some(adjoint) if v.adjoint => adjoint(&p.base, &p.plant)?,
        _ => (info.build)(&p.base, terrain)?,
    };
    if !p.controlled {
        return Ok(model);
    }
    if model.mechanical().is_none() {
        return Err(Error::Invalid {
            field: "action".into(),
            message: format!("'{}' has no potential to shape for this action", info.name),
        });
    }
    Ok(Box::new(Symmetric::new(MechanicalModel(model), p.plant)?))
}

/// The initial state of a scenario with actions: the reference initial state (of the
/// gait's parameters) mapped by the plant action, and the start time (the time shift).
pub(crate) fn initial(
    kind: ModelKind,
    params: &Params,
    terrain: Option<&Terrain>,
    given: &dyn Fn(&mut Vec<f64>),
) -> Result<(Mode, Vec<f64>, f64), Error> {
    let info = kind.info();
    let v = GroupValues::of(params);
    let (mode, mut x) = (info.initial)(&plan(info, params)?.gait, terrain);
    given(&mut x);
    if v.plant_is_identity() || info.dof.is_none() {
        return Ok((mode, x, v.time_shift));
    }
    let plant = plan(info, params)?.plant;
    let mut y = x.clone();
    plant.apply_state(&x, &mut y);
    Ok((mode, y, v.time_shift))
}

/// A model known to be [`Mechanical`] (checked when it is made), so that
/// [`Symmetric`] can shape its potential through the `dyn Model`.
pub struct MechanicalModel(Box<dyn Model>);

impl MechanicalModel {
    fn mech(&self) -> &dyn Mechanical {
        // Made only by `build` after `mechanical()` answered.
        self.0
            .mechanical()
            .expect("a MechanicalModel wraps a mechanical model")
    }
}

impl std::fmt::Debug for MechanicalModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MechanicalModel({})", self.0.kind())
    }
}

impl crate::hybrid::HybridSystem for MechanicalModel {
    delegate_hybrid_methods!(|s| s.0 =>
        dim, input_dim, state_name, input_name, mode_count, mode_name, flow_constants,
        guards, flow, flow_prepared, guard, reset, check);
}

impl Mechanical for MechanicalModel {
    fn dof(&self) -> usize {
        self.mech().dof()
    }
    fn potential(&self, mode: Mode, q: &[f64]) -> f64 {
        self.mech().potential(mode, q)
    }
    fn potential_gradient(&self, mode: Mode, q: &[f64], out: &mut [f64]) {
        self.mech().potential_gradient(mode, q, out)
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        self.mech().force_input(k)
    }
}

/// A model under its group action: the plant's answers, the flow with the symmetry torque.
impl Model for Symmetric<MechanicalModel> {
    fn kind(&self) -> ModelKind {
        self.plant.0.kind()
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        self.plant.0.energy(mode, x)
    }
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing {
        self.plant.0.draw(mode, x, u)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.plant.0.check_state(mode, x)
    }
    fn dof(&self) -> Option<usize> {
        Model::dof(self.plant.0.as_ref())
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        self.plant.0.cpg_output(x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.plant.0.phase_pairs()
    }
    fn terrain(&self) -> Option<&Terrain> {
        self.plant.0.terrain()
    }
    fn cycle_spec(&self) -> Option<crate::analysis::CycleSpec> {
        self.plant.0.cycle_spec()
    }
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        self.plant.0.pushed(mode, x, delta_velocity)
    }
}
