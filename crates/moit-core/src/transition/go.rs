//! Stance → walk at mid-stance moving forward (thesis 7.3.2, 7.3.3).

use super::plan::{GoSettings, VelocityRule};
use super::{Primitive, Request, Switch, Switcher};
use crate::cycle::{MetricsOptions, scenario_cycle};
use crate::scenario::Scenario;
use crate::sim::Simulation;

/// How far the stance's feet may be from the walker's step (relative) for a go.
pub const STEP_TOLERANCE: f64 = 0.1;

/// The most a wind-up multiplies the centre speed by per half swing (the energy action
/// on the inward quarter over the speed action on the outward one).
pub const WIND_UP_RATIO: f64 = 2.5;

impl Switcher {
    /// The walker's cycle just after a heel strike at its own speed (speed action 1):
    /// found by Newton from the model's initial state, or that state if there is no
    /// cycle to find.
    pub fn reference(&mut self) -> Result<Vec<f64>, String> {
        if let Some(r) = &self.reference {
            return Ok(r.clone());
        }
        let mut params = self.walker.params.clone();
        if params.try_get("speed").is_ok() {
            params.set("speed", 1.0).map_err(|e| e.to_string())?;
        }
        let mut sc = Scenario::for_model(self.walker.model);
        sc.terrain = self.walker.terrain.clone();
        sc.sim = self.walker.sim;
        sc.set_params(params).map_err(|e| e.to_string())?;
        let state = match scenario_cycle(&sc, &MetricsOptions::default()) {
            Ok(c) => c.state,
            Err(_) => sc.initial.clone(),
        };
        self.reference = Some(state.clone());
        Ok(state)
    }

    /// Where a go fires: the gait's hip just after a strike, from the feet's midpoint
    /// (horizontal, m): 0 on level ground, ahead of the midpoint on a downhill slope.
    pub fn go_q(&mut self) -> Result<f64, String> {
        if let Some(q) = self.go_q {
            return Ok(q);
        }
        let reference = self.reference()?;
        let model = self.plain_walker()?;
        let biped = model
            .biped()
            .ok_or("the walking model has no legs to walk on")?;
        let mode = model.cycle_spec().map_or(0, |c| c.mode);
        let s = biped.support(mode, &reference);
        let q = s.hip.0 - 0.5 * (s.stance_foot.0 + s.swing_foot.0);
        self.go_q = Some(q);
        Ok(q)
    }

    /// The hip speed a go starts walking at: `pace · v*`.
    pub(super) fn start_speed(&mut self, set: &GoSettings) -> Result<f64, String> {
        let reference = self.reference()?;
        let model = self.plain_walker()?;
        let biped = model
            .biped()
            .ok_or("the walking model has no legs to walk on")?;
        Ok(set.pace * biped.stance_angle_and_speed(&reference).1)
    }

    /// The walker at its own speed (speed action 1).
    fn plain_walker(&self) -> Result<Box<dyn crate::models::Model>, String> {
        let mut p = self.walker.params.clone();
        if p.try_get("speed").is_ok() {
            p.set("speed", 1.0).map_err(|e| e.to_string())?;
        }
        self.walker
            .model
            .build_on(&p, self.walker.terrain.as_ref())
            .map_err(|e| e.to_string())
    }

    /// Mid-stance at `(t, x)` (the feet's midpoint, moving forward): grow the wobble by
    /// the schedule with the energy action above the speed action, so that the hip passes
    /// the gait's strike position `q_go` next time at `target` (or grows by at most
    /// `WIND_UP_RATIO` per half swing), the speed action keeping the swing inside the
    /// support region. With the ratio `r = ε_e/ε_s` the next centre speed is `v r²`, and
    /// the speed at `q_go` is `√(v_c² − (ε ω0 q_go)²)` with the quarter's `ε` there.
    pub(super) fn wind_up(&mut self, t: f64, x: &[f64], target: f64) -> Result<(), String> {
        let stance = *self.sim.system().as_stance().ok_or("not standing")?;
        let mut params = self
            .stance_params
            .clone()
            .ok_or("the stance was not entered by a stop")?;
        let q_go = self.go_q()?;
        let v = x[1].max(1e-12);
        let w0 = stance.omega0;
        let v_top = (target * target + (3.0 * w0 * q_go).powi(2)).sqrt();
        let eps_s = (1.05 * v_top / (w0 * stance.q_s()))
            .max(params.get("eps_speed"))
            .max(1.0);
        let (a, b) = (v * v, (eps_s * w0 * q_go).powi(2));
        let r2 = if q_go < 0.0 {
            // q_go is passed in the inward quarter, under ε_e = r ε_s.
            (b + (b * b + 4.0 * a * target * target).sqrt()) / (2.0 * a)
        } else {
            ((b + target * target) / a).sqrt()
        };
        let ratio = r2.sqrt().min(WIND_UP_RATIO);
        let eps_e = (eps_s * ratio).min(10.0);
        let set = |p: &mut crate::params::Params, k: &str, v: f64| {
            p.set(k, v)
                .map_err(|e| format!("winding the wobble up: {e}"))
        };
        set(&mut params, "speed", 1.0)?;
        set(&mut params, "schedule", 1.0)?;
        set(&mut params, "eps_speed", eps_s)?;
        set(&mut params, "eps_energy", eps_e)?;
        let model = crate::models::ModelKind::Stance
            .build(&params)
            .map_err(|e| e.to_string())?;
        let mode = model.mode_at(0, x);
        let sim = Simulation::new_at(model, t, mode, x, *self.sim.options())
            .map_err(|e| e.to_string())?;
        self.sim = sim;
        self.stance_params = Some(params);
        self.action = "none";
        self.push_row("wind-up");
        Ok(())
    }

    /// The walker's state just after a strike on its cycle, started from a stance hip
    /// speed `v` on the stance's front foot, and the walker's speed action (the rule's).
    fn walker_start(
        &mut self,
        stance: &crate::models::Stance,
        set: &GoSettings,
        v: f64,
    ) -> Result<(Vec<f64>, f64), String> {
        let reference = self.reference()?;
        let plain = self.plain_walker()?;
        let biped = plain
            .biped()
            .ok_or("the walking model has no legs to walk on")?;
        let (q1, v_star) = biped.stance_angle_and_speed(&reference);
        let step = biped.step_length(&reference) * self.placement.tilt.cos();
        if (stance.d - step).abs() > STEP_TOLERANCE * step {
            return Err(format!(
                "the feet stand {:.4} m apart but the walker's gait steps {step:.4} m (more than {:.0} % off): stand with the gait's step to walk again",
                stance.d,
                100.0 * STEP_TOLERANCE
            ));
        }
        let (_, front) = stance.feet(&self.placement);
        let x_foot = front.0 / self.placement.tilt.cos();
        let dof = 3;
        Ok(match set.rule {
            VelocityRule::Scaled => {
                let eps = v / v_star;
                let (r1, r2) = (eps * reference[dof], eps * reference[dof + 1]);
                (biped.post_strike(&reference, r1, r2, x_foot), eps)
            }
            VelocityRule::SupportLeg => {
                let q1_dot = -v / (biped.leg_length() * q1.cos());
                let y = biped.post_strike(&reference, q1_dot, reference[dof + 1], x_foot);
                (y, 1.0)
            }
        })
    }

    /// Start walking from the stance state `x` at time `t` (where the gait's hip is just
    /// after a strike, moving forward).
    pub(super) fn go(&mut self, set: &GoSettings, t: f64, x: &[f64]) -> Result<(), String> {
        let stance = *self
            .sim
            .system()
            .as_stance()
            .ok_or("not standing: there is no stance to start from")?;
        let v = x[1];
        if v <= 0.0 {
            return Err("the hip is not moving forward".into());
        }
        let (state, eps) = self.walker_start(&stance, set, v)?;
        let mut params = self.walker.params.clone();
        if params.try_get("speed").is_ok() {
            params.set("speed", eps).map_err(|e| {
                format!("the hip's speed {v:.4} m/s asks the walker's speed action {eps:.4}: {e}")
            })?;
        }
        let model = self
            .walker
            .model
            .build_on(&params, self.walker.terrain.as_ref())
            .map_err(|e| e.to_string())?;
        let mode = model.cycle_spec().map_or(0, |c| c.mode);
        model.check_state(mode, &state).map_err(|e| e.to_string())?;
        let sup = model
            .biped()
            .ok_or("the walking model has no legs to walk on")?
            .support(mode, &state);
        let sim = Simulation::new_at(model, t, mode, &state, *self.sim.options())
            .map_err(|e| e.to_string())?;
        let hip_before = stance.hip(x, &self.placement);
        // The row before the switch: the stance at the located crossing.
        let before = self.row_at(t, self.sim.mode(), x, "go-");
        if let Some(r) = &mut self.rows {
            r.rows.push(before);
        }
        let feet_before = stance.feet(&self.placement);
        self.sim = sim;
        self.walker.params = params;
        self.stance_params = None;
        self.primitive = Primitive::Walk;
        self.action = if eps != 1.0 { "speed" } else { "none" };
        self.ramp = set.ramp.filter(|_| eps != 1.0);
        let rule = match set.rule {
            VelocityRule::Scaled => "scaled",
            VelocityRule::SupportLeg => "support-leg",
        };
        let ramp = self
            .ramp
            .map_or(String::new(), |r| format!(", ramped to 1 by {r} per step"));
        self.switches.push(Switch {
            t,
            request: Request::Go,
            eps,
            hip_before: (hip_before.0, hip_before.1, v),
            hip_after: (sup.hip.0, sup.hip.1, sup.hip_velocity.0),
            kinetic_energy: (0.5 * stance.m * v * v, sup.kinetic_energy),
            vertical_energy: 0.0,
            feet: (
                [feet_before.0, feet_before.1],
                [sup.swing_foot, sup.stance_foot],
            ),
            states: (x.to_vec(), state),
            detail: format!("walker's cycle with {rule} velocities, speed action {eps:.4}{ramp}"),
        });
        self.push_row("go+");
        Ok(())
    }
}
