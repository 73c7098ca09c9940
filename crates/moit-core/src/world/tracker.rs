//! [`WorldTracker`]: follows one walker's run in the world (heading, footprints, sides).

use super::map::{Plane, drawn_stance_foot, flat};
use super::turning::{largest_turn_rate, needed_friction};
use super::{Footprint, Side, WorldPose};
use crate::hybrid::Mode;
use crate::models::Model;
use crate::models::out_of_plane::{OutOfPlane, TURN_RATE};
use crate::params::Params;
use crate::pose::Drawing;
use crate::sim::EventRecord;

/// Follows one walker's run in the world frame (module docs: [`super`]): the heading
/// `ψ(t) = ψ0 + ω t` while it walks, a footprint at each heel strike, the sides of its
/// legs; maps the 2-D drawing to a [`WorldPose`].
///
/// Feed it every event of the run ([`WorldTracker::on_event`]) in order; it ignores the
/// ones that are not heel strikes. A model without a `turn_rate` (not a walker) is drawn in
/// the x-z plane unchanged.
#[derive(Debug, Clone)]
pub struct WorldTracker {
    /// Whether the model walks (has the out-of-plane parameters).
    walker: bool,
    omega: f64,
    w: f64,
    mu: f64,
    g: f64,
    /// The current stance's plane (its sway and heading are filled in at each instant).
    plane: Plane,
    /// The heading is `psi_anchor + ω (t − t_anchor)` while walking, `psi_anchor` while
    /// standing.
    psi_anchor: f64,
    t_anchor: f64,
    standing: bool,
    footprints: Vec<Footprint>,
    /// Heel strikes seen: the first one's time, the last one's, and the distance walked
    /// between them (for the mean speed).
    strikes: Option<(f64, f64, f64)>,
}

impl WorldTracker {
    /// Start following `model` (built from `params`) at `(t0, mode, x)`: heading 0, the
    /// stance foot on the left of the centreline at the world's origin in (x, y), its
    /// height the drawing's. Reads `turn_rate`, `hip_width` and `mu`
    /// ([`OutOfPlane::of`]).
    pub fn new(model: &dyn Model, params: &Params, t0: f64, mode: Mode, x: &[f64]) -> Self {
        let v = OutOfPlane::of(params);
        let walker = params.try_get(TURN_RATE).is_ok();
        let g = model
            .biped()
            .map(|b| b.support(mode, x).g)
            .or_else(|| params.try_get("g").ok())
            .unwrap_or(9.81);
        let foot = stance_foot(model, mode, x).unwrap_or((0.0, 0.0));
        let plane = Plane {
            centre: [foot.0, 0.0, foot.1],
            foot,
            psi: 0.0,
            w: v.hip_width,
            stance: Side::Left,
            sway: 0.0,
            standing: false,
        };
        let mut tracker = Self {
            walker,
            omega: if walker { v.turn_rate } else { 0.0 },
            w: v.hip_width,
            mu: v.mu,
            g,
            plane,
            psi_anchor: 0.0,
            t_anchor: t0,
            standing: false,
            footprints: Vec::new(),
            strikes: None,
        };
        if walker {
            tracker.print(t0);
        }
        tracker
    }

    /// The parameters changed live at `t` (a front's slider): the new `turn_rate` turns
    /// from the heading at `t` on, the new `hip_width` and `mu` apply at once.
    pub fn set_params(&mut self, params: &Params, t: f64) {
        let v = OutOfPlane::of(params);
        self.psi_anchor = self.heading(t);
        self.t_anchor = t;
        if self.walker {
            self.omega = v.turn_rate;
        }
        self.w = v.hip_width;
        self.plane.w = v.hip_width;
        self.mu = v.mu;
    }

    /// Whether the model is followed as a walker (it has a `turn_rate`).
    pub fn is_walker(&self) -> bool {
        self.walker
    }

    /// The turn rate ω (rad/s).
    pub fn turn_rate(&self) -> f64 {
        self.omega
    }

    /// An event of the run: a heel strike (the model's [`crate::models::Biped`] says
    /// which; for walkers without one, a jump of the stance foot) places the new
    /// footprint `F_{k+1} = F_k + s e_ψ(t)` and swaps the sides. Other events, and all
    /// events of a model that does not walk, change nothing.
    pub fn on_event(&mut self, model: &dyn Model, event: &EventRecord) {
        if let Some(mode_after) = event.mode_after {
            self.on_jump(
                model,
                event.t,
                (event.mode_before, event.guard, &event.x_before),
                (mode_after, &event.x_after),
            );
        }
    }

    /// [`WorldTracker::on_event`] from the event's parts (for observers, which see
    /// borrowed states): `before` is `(mode, guard, x)`, `after` is `(mode, x)`.
    pub fn on_jump(
        &mut self,
        model: &dyn Model,
        t: f64,
        before: (Mode, usize, &[f64]),
        after: (Mode, &[f64]),
    ) {
        if !self.walker || self.standing {
            return;
        }
        let (Some(foot_before), Some(foot)) = (
            stance_foot(model, before.0, before.2),
            stance_foot(model, after.0, after.1),
        ) else {
            return;
        };
        let strike = match model.biped() {
            Some(b) => b.is_heel_strike(before.0, before.1),
            None => (foot.0 - foot_before.0).abs() > 1e-9,
        };
        if !strike {
            return;
        }
        let psi = self.heading(t);
        let s = foot.0 - self.plane.foot.0;
        let (sn, cs) = psi.sin_cos();
        let c = &mut self.plane.centre;
        *c = [
            c[0] + s * cs,
            c[1] + s * sn,
            c[2] + (foot.1 - self.plane.foot.1),
        ];
        self.plane.foot = foot;
        self.plane.stance = self.plane.stance.other();
        self.strikes = Some(match self.strikes {
            None => (t, t, 0.0),
            Some((t0, _, d)) => (t0, t, d + s.abs()),
        });
        self.print(t);
    }

    /// Stop turning at `t` (a walker standing still: the heading is kept, the legs drawn
    /// on the two last prints' sides).
    pub fn stand(&mut self, t: f64) {
        if !self.standing {
            self.psi_anchor = self.heading(t);
            self.t_anchor = t;
            self.standing = true;
        }
    }

    /// Walk again from `(mode, x)` at `t` (after [`WorldTracker::stand`]): the plane
    /// moves to the new stance foot (the stance's front foot, on the last print) and the
    /// heading turns again from its value at `t`.
    pub fn resume(&mut self, model: &dyn Model, t: f64, mode: Mode, x: &[f64]) {
        if !self.standing {
            return;
        }
        self.t_anchor = t;
        self.standing = false;
        if let Some(foot) = stance_foot(model, mode, x) {
            let (sn, cs) = self.psi_anchor.sin_cos();
            let d = foot.0 - self.plane.foot.0;
            let c = &mut self.plane.centre;
            *c = [
                c[0] + d * cs,
                c[1] + d * sn,
                c[2] + (foot.1 - self.plane.foot.1),
            ];
            self.plane.foot = foot;
        }
    }

    /// The heading ψ at `t` (rad, from +x towards +y).
    pub fn heading(&self, t: f64) -> f64 {
        if self.standing {
            self.psi_anchor
        } else {
            self.psi_anchor + self.omega * (t - self.t_anchor)
        }
    }

    /// The world pose of `model` at `(t, mode, x)` with input `u`.
    pub fn pose(&self, model: &dyn Model, t: f64, mode: Mode, x: &[f64], u: &[f64]) -> WorldPose {
        let mut out = WorldPose::default();
        let d = model.draw(mode, x, u);
        self.pose_of_drawing(&d, t, model.sway_angle(mode, x), &mut out);
        out
    }

    /// The world pose of a drawing `d` (the model's, made at time `t`) with sway
    /// `sway`, written into `out` (its buffers reused).
    pub fn pose_of_drawing(&self, d: &Drawing, t: f64, sway: f64, out: &mut WorldPose) {
        if !self.walker {
            flat(d, out);
            return;
        }
        let plane = Plane {
            psi: self.heading(t),
            sway,
            standing: self.standing,
            ..self.plane
        };
        plane.place(d, out);
    }

    /// The world position of a 2-D drawing point `p` on the centreline at `t` (m, f64;
    /// with the sway `sway`): the hip's for the CLI's `wx, wy, wz`.
    pub fn world_point(&self, p: (f64, f64), t: f64, sway: f64) -> [f64; 3] {
        if !self.walker {
            return [p.0, 0.0, p.1];
        }
        let plane = Plane {
            psi: self.heading(t),
            sway,
            ..self.plane
        };
        plane.point(p, 0.0)
    }

    /// The footprints so far: the starting stance foot's, then one per heel strike.
    pub fn footprints(&self) -> &[Footprint] {
        &self.footprints
    }

    /// The mean horizontal speed between the first and the last heel strike (m/s);
    /// `None` before two strikes.
    pub fn mean_speed(&self) -> Option<f64> {
        let (t0, t1, d) = self.strikes?;
        (t1 > t0).then(|| d / (t1 - t0))
    }

    /// The friction the turn needs, `v̄ |ω| / g` (thesis l.2391); `None` before two
    /// heel strikes.
    pub fn needed_friction(&self) -> Option<f64> {
        Some(needed_friction(self.mean_speed()?, self.omega, self.g))
    }

    /// The largest |turn rate| the foot friction `mu` allows at the mean speed, `μ g / v̄`.
    pub fn largest_turn_rate(&self) -> Option<f64> {
        Some(largest_turn_rate(self.mean_speed()?, self.mu, self.g))
    }

    /// A warning when the turn needs more friction than the foot has (`v̄ |ω| / g > μ`,
    /// SPEC AC-TU-3): it names `turn_rate` and the largest value allowed.
    pub fn friction_warning(&self) -> Option<String> {
        let need = self.needed_friction()?;
        (need > self.mu).then(|| {
            format!(
                "params.turn_rate = {} rad/s needs foot friction v*omega/g = {:.4} > mu = {} \
                 (mean speed {:.4} m/s): the feet would slip; the largest turn rate allowed \
                 is |turn_rate| <= {:.4} rad/s",
                self.omega,
                need,
                self.mu,
                self.mean_speed().unwrap_or(0.0),
                self.largest_turn_rate().unwrap_or(0.0)
            )
        })
    }

    /// Put down the stance foot's print at `t`.
    fn print(&mut self, t: f64) {
        let psi = self.heading(t);
        let (sn, cs) = psi.sin_cos();
        let c = self.plane.centre;
        let side = self.plane.stance;
        let off = side.sign() * self.w;
        let print = [c[0] - off * sn, c[1] + off * cs, c[2]];
        self.footprints.push(Footprint {
            position: glam::Vec3::new(print[0] as f32, print[1] as f32, print[2] as f32),
            heading: psi as f32,
            side,
            t,
            print,
            centre: c,
            psi,
        });
    }
}

/// The stance foot of `(mode, x)` in the 2-D drawing: the biped's support, or the lowest
/// point of the drawn stance leg.
fn stance_foot(model: &dyn Model, mode: Mode, x: &[f64]) -> Option<(f64, f64)> {
    match model.biped() {
        Some(b) => Some(b.support(mode, x).stance_foot),
        None => {
            // The drawing at zero input (a stance foot does not depend on the input).
            let u = vec![0.0; model.input_dim()];
            drawn_stance_foot(&model.draw(mode, x, &u))
        }
    }
}
