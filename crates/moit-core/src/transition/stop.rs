//! Walk → stance at a heel strike (thesis 7.3.1).

use super::{Primitive, Request, Switch, Switcher};
use crate::models::stance::Region;
use crate::models::stance::draw::Placement;
use crate::models::{ModelKind, Stance};
use crate::sim::Simulation;

use super::plan::StopSettings;

/// The stance a walker stops into: its parameters, state and placement.
pub(super) struct StanceStart {
    pub params: crate::params::Params,
    pub x: [f64; 2],
    pub placement: Placement,
    /// The hip height at the strike (where the drawing starts to bend the knees).
    pub h0: f64,
    /// The speed action chosen.
    pub eps: f64,
    pub support: crate::models::Support,
}

/// The stance for the post-impact walker state `(mode, x)` of `model` (see the module
/// docs of [`super`]); the error says why there is none.
pub(super) fn stance_start(
    model: &dyn crate::models::Model,
    mode: crate::hybrid::Mode,
    x: &[f64],
    set: &StopSettings,
) -> Result<StanceStart, String> {
    let biped = model
        .biped()
        .ok_or("the model has no legs to stand on (no heel strike)")?;
    let sup = biped.support(mode, x);
    // Just after the strike the landed foot is the stance foot, in front.
    let (rear, front) = (sup.swing_foot, sup.stance_foot);
    let d = front.0 - rear.0;
    if d <= 1e-3 {
        return Err(format!(
            "the feet are {d:.4} m apart: no double support to stand in"
        ));
    }
    let mid = (0.5 * (rear.0 + front.0), 0.5 * (rear.1 + front.1));
    let q = sup.hip.0 - mid.0;
    let h0 = sup.hip.1 - mid.1;
    let v = sup.hip_velocity.0;
    let leg = sup.thigh + sup.shank;
    let h = match set.region {
        Region::Proportional => h0,
        Region::Geometric => {
            let hb = (leg * leg - d * d).sqrt();
            if !(hb.is_finite() && hb > 0.05) {
                return Err(format!(
                    "the feet are {d:.4} m apart, more than the leg ({leg} m): the knees cannot bend enough"
                ));
            }
            hb.min(h0)
        }
    };
    let mut p = stance_params(&sup, d, h, set)?;
    let stance = Stance::from_params(&p).map_err(|e| e.to_string())?;
    if q.abs() >= stance.q_s() {
        return Err(format!(
            "the hip is {q:.4} m from the feet's midpoint, beyond the support region ({:.4} m)",
            stance.q_s()
        ));
    }
    // The swing from (q, v) under the speed action ε reaches √(q² + (v/(ε ω0))²): it
    // stays inside q_s for ε > v / (ω0 √(q_s² − q²)) (q = 0 on level ground); 5 % more.
    let reach = (stance.q_s().powi(2) - q * q).sqrt();
    let eps = match set.eps_speed {
        Some(e) => e,
        None => (1.05 * v.abs() / (stance.omega0 * reach)).max(1.0),
    };
    let named = |e: crate::Error| format!("the speed action {eps:.4} it needs: {e}");
    if set.fast {
        p.set("schedule", 1.0).map_err(|e| e.to_string())?;
        p.set("eps_speed", eps).map_err(named)?;
        p.set("eps_energy", set.eps_energy)
            .map_err(|e| e.to_string())?;
    } else {
        p.set("speed", eps).map_err(named)?;
    }
    Ok(StanceStart {
        params: p,
        x: [q, v],
        placement: Placement {
            mid,
            tilt: sup.slope,
            hip_height: None,
        },
        h0,
        eps,
        support: sup,
    })
}

/// The stance's parameters for feet `d` apart, the hip at `h`, the walker's legs, mass
/// and gravity, and the stop's settings.
fn stance_params(
    sup: &crate::models::Support,
    d: f64,
    h: f64,
    set: &StopSettings,
) -> Result<crate::params::Params, String> {
    let mut p = ModelKind::Stance.default_params();
    let region = match set.region {
        Region::Proportional => 0.0,
        Region::Geometric => 1.0,
    };
    for (k, val) in [
        ("h", h),
        ("d", d),
        ("foot", set.foot),
        ("region", region),
        ("l_t", sup.thigh),
        ("l_s", sup.shank),
        ("g", sup.g),
        ("m", sup.mass),
    ] {
        p.set(k, val).map_err(|e| e.to_string())?;
    }
    Ok(p)
}

impl Switcher {
    /// Stop at the heel strike the simulation has just jumped through.
    pub(super) fn stop(&mut self, set: &StopSettings) -> Result<(), String> {
        let t = self.sim.time();
        let start = stance_start(
            self.sim.system().as_ref(),
            self.sim.mode(),
            self.sim.state(),
            set,
        )?;
        let walker_state = self.sim.state().to_vec();
        let model = ModelKind::Stance
            .build(&start.params)
            .map_err(|e| e.to_string())?;
        let mode = model.mode_at(0, &start.x);
        let stance = *model
            .as_stance()
            .ok_or("the stance model is not a stance")?;
        let sim = Simulation::new_at(model, t, mode, &start.x, *self.sim.options())
            .map_err(|e| e.to_string())?;
        self.push_row("stop-");
        let sup = start.support;
        self.sim = sim;
        self.stance_params = Some(start.params.clone());
        self.primitive = Primitive::Stand;
        self.placement = start.placement;
        self.stance_start = (t, start.h0);
        // With the schedule the mode names the quarter's action.
        self.action = if !set.fast && start.eps != 1.0 {
            "speed"
        } else {
            "none"
        };
        let hip_after = stance.hip(&start.x, &self.placement);
        let vy = sup.hip_velocity.1;
        self.switches.push(Switch {
            t,
            request: Request::Stop,
            eps: start.eps,
            hip_before: (sup.hip.0, sup.hip.1, sup.hip_velocity.0),
            hip_after: (hip_after.0, hip_after.1, start.x[1]),
            kinetic_energy: (sup.kinetic_energy, 0.5 * stance.m * start.x[1] * start.x[1]),
            vertical_energy: 0.5 * stance.m * vy * vy,
            feet: ([sup.swing_foot, sup.stance_foot], {
                let (r, f) = stance.feet(&self.placement);
                [r, f]
            }),
            states: (walker_state, start.x.to_vec()),
            detail: format!(
                "stance d = {:.4} m, h = {:.4} m, q_s = {:.4} m, speed action {:.4}{}",
                stance.d,
                stance.h,
                stance.q_s(),
                start.eps,
                if set.fast {
                    format!(", fast convergence (energy action {})", set.eps_energy)
                } else {
                    String::new()
                }
            ),
        });
        self.push_row("stop+");
        Ok(())
    }
}
