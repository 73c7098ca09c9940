//! Building a model under its group parameters: the plan (the plant's parameters, the
//! gait's, the action the torque realises), the group element, a live change.

use super::{ENERGY, EnergySupport, GroupValues, MechanicalModel, OffsetKind};
use crate::Error;
use crate::models::{Model, ModelInfo, ModelKind};
use crate::params::{ParamSpec, Params};
use crate::symmetry::{Action, Symmetric};
use crate::terrain::Terrain;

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
/// [`ModelKind::group_change`]'s spatial part (the identity unless a group parameter
/// changed), at the current time plus the change of `time_shift` (a later `time_shift`
/// delays the motion: the clock jumps ahead and the state stays; a speed change with a
/// time shift set leaves the clock alone). Other parameters keep the state as it is.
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
    // A fish's lag is the time shift of each joint: carry the joints along their cycle.
    if model.as_fish().is_some() {
        crate::models::fish::live_relag(from, to, &kind.group_action(to)?, &mut x)?;
    }
    model.check_state(sim.mode(), &x)?;
    let shift = GroupValues::of(to).time_shift - GroupValues::of(from).time_shift;
    crate::sim::Simulation::new_at(model, sim.time() + shift, sim.mode(), &x, *sim.options())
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
    if let Ok(a) = params.try_get(super::ADJOINT)
        && a != 0.0
        && a != 1.0
    {
        return Err(Error::OutOfRange {
            field: format!("params.{}", super::ADJOINT),
            value: a,
            range: "0 (the plant only) or 1 (with the CPG's adjoint)".into(),
        });
    }
    let s = &info.symmetry;
    let dof = super::dof_of(info, params).unwrap_or(0);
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
        let dof = super::dof_of(self.info(), params).unwrap_or(0);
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
        // Without the adjoint only the offset keeps the coupled system conjugate (the
        // CPG's input and output do not see a uniform offset); speed and energy do not.
        let adjoint_ok = s.adjoint.is_none() || v.adjoint || (v.speed == 1.0 && v.energy == 1.0);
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
/// gait's parameters) with the `given` components, mapped by the plant action. (The start
/// time, the time shift, is [`crate::scenario::Scenario::simulation`]'s.)
pub(crate) fn initial(
    kind: ModelKind,
    params: &Params,
    terrain: Option<&Terrain>,
    given: &dyn Fn(&mut Vec<f64>),
) -> Result<Vec<f64>, Error> {
    let info = kind.info();
    let plan = plan(info, params)?;
    let (_, mut x) = (info.initial)(&plan.gait, terrain);
    given(&mut x);
    if GroupValues::of(params).plant_is_identity() || info.dof.is_none() {
        return Ok(x);
    }
    let mut y = x.clone();
    plan.plant.apply_state(&x, &mut y);
    Ok(y)
}
