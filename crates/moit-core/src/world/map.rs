//! The map from a stance's 2-D drawing to the world: the plane of the stance (its pivot,
//! heading, sides and sway), and the skeleton's joints.

use glam::{Quat, Vec3};

use super::{Disc3, Joint, Segment3, Side, WorldPose};
use crate::pose::{Drawing, Role};

/// Names of the joints of each leg, in drawing order (up to four bones a leg).
const STANCE_JOINTS: [&str; 4] = ["stance.0", "stance.1", "stance.2", "stance.3"];
const SWING_JOINTS: [&str; 4] = ["swing.0", "swing.1", "swing.2", "swing.3"];

/// Where one stance's sagittal plane is in the world, at one instant.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plane {
    /// The centreline print `F_k` (world; z the stance foot's 2-D height).
    pub centre: [f64; 3],
    /// The stance foot in the 2-D drawing.
    pub foot: (f64, f64),
    /// The heading ψ (rad).
    pub psi: f64,
    /// Hip half-width `w` (m).
    pub w: f64,
    /// The stance foot's side.
    pub stance: Side,
    /// The sway α (rad, towards the left).
    pub sway: f64,
    /// Standing in double support: the leg whose foot is behind the stance foot is the
    /// other side's (both legs are drawn as [`Role::Stance`]).
    pub standing: bool,
}

impl Plane {
    /// The world point of drawing point `p` on side `sigma` (+1 left, −1 right, 0 the
    /// centreline).
    pub fn point(&self, p: (f64, f64), sigma: f64) -> [f64; 3] {
        let (s, c) = self.psi.sin_cos();
        let along = p.0 - self.foot.0;
        let up = p.1 - self.foot.1;
        // The sway turns the (lateral, up) plane about the stance foot's line.
        let pivot = self.stance.sign() * self.w;
        let rel = sigma * self.w - pivot;
        let (sa, ca) = self.sway.sin_cos();
        let lateral = pivot + rel * ca + up * sa;
        let up = -rel * sa + up * ca;
        [
            self.centre[0] + along * c - lateral * s,
            self.centre[1] + along * s + lateral * c,
            self.centre[2] + up,
        ]
    }

    /// The side factor of a primitive of `role` whose lowest point is at abscissa `x`.
    fn sigma(&self, role: Role, x: f64) -> f64 {
        let stance = self.stance.sign();
        match role {
            Role::Stance | Role::Accent if self.standing => {
                if x < self.foot.0 - 1e-3 {
                    -stance
                } else {
                    stance
                }
            }
            Role::Stance => stance,
            Role::Swing => -stance,
            Role::Body | Role::Ground | Role::Accent => 0.0,
        }
    }

    /// The rotation of a bone along the 2-D direction `d` (local +z along the bone).
    fn bone(&self, d: (f64, f64)) -> Quat {
        let theta = d.0.atan2(d.1) as f32;
        self.frame() * Quat::from_rotation_y(theta)
    }

    /// The stance's frame: heading, then the sway's tilt to the left.
    fn frame(&self) -> Quat {
        Quat::from_rotation_z(self.psi as f32) * Quat::from_rotation_x(-self.sway as f32)
    }

    /// Write the world pose of `d` into `out` (its buffers reused).
    pub fn place(&self, d: &Drawing, out: &mut WorldPose) {
        out.clear();
        let (mut n_stance, mut n_swing) = (0, 0);
        for seg in d.segments.iter().filter(|s| s.role != Role::Ground) {
            let (a, b) = (pair(seg.a), pair(seg.b));
            let sigma = self.sigma(seg.role, if a.1 <= b.1 { a.0 } else { b.0 });
            out.segments.push(Segment3 {
                a: v3(self.point(a, sigma)),
                b: v3(self.point(b, sigma)),
                role: seg.role,
            });
            let names = match (seg.role, sigma * self.stance.sign()) {
                (Role::Stance | Role::Swing | Role::Accent, k) if k > 0.0 => {
                    n_stance += 1;
                    STANCE_JOINTS.get(n_stance - 1)
                }
                (Role::Stance | Role::Swing | Role::Accent, k) if k < 0.0 => {
                    n_swing += 1;
                    SWING_JOINTS.get(n_swing - 1)
                }
                _ => None,
            };
            if let Some(name) = names {
                out.joints.push(Joint {
                    name,
                    position: v3(self.point(a, sigma)),
                    rotation: self.bone((b.0 - a.0, b.1 - a.1)),
                });
            }
        }
        for disc in &d.discs {
            let c = pair(disc.center);
            out.discs.push(Disc3 {
                center: v3(self.point(c, self.sigma(disc.role, c.0))),
                radius: disc.radius,
                role: disc.role,
            });
        }
        let hip = pair(d.focus);
        // The pelvis: the two hips, w either side of the centre.
        out.segments.push(Segment3 {
            a: v3(self.point(hip, 1.0)),
            b: v3(self.point(hip, -1.0)),
            role: Role::Body,
        });
        out.joints.insert(
            0,
            Joint {
                name: "pelvis",
                position: v3(self.point(hip, 0.0)),
                rotation: self.frame(),
            },
        );
        out.focus = v3(self.point(hip, 0.0));
        out.heading = self.psi as f32;
        out.sway = self.sway as f32;
    }
}

/// A drawing of a model without a world frame, in the x-z plane unchanged (what a
/// renderer shows before a run has a [`super::WorldTracker`], and for a model that does
/// not walk).
pub fn flat(d: &Drawing, out: &mut WorldPose) {
    out.clear();
    let up = |p: glam::Vec2| Vec3::new(p.x, 0.0, p.y);
    out.segments.extend(d.segments.iter().map(|s| Segment3 {
        a: up(s.a),
        b: up(s.b),
        role: s.role,
    }));
    out.discs.extend(d.discs.iter().map(|c| Disc3 {
        center: up(c.center),
        radius: c.radius,
        role: c.role,
    }));
    out.focus = up(d.focus);
}

/// The stance foot in a drawing: the lowest end of its stance-leg segments.
pub(super) fn drawn_stance_foot(d: &Drawing) -> Option<(f64, f64)> {
    d.segments
        .iter()
        .filter(|s| s.role == Role::Stance)
        .flat_map(|s| [s.a, s.b])
        .min_by(|p, q| p.y.total_cmp(&q.y))
        .map(pair)
}

/// A model's drawn focus (its hip) at `(mode, x)`, at zero input.
pub(super) fn drawn_focus(
    model: &dyn crate::models::Model,
    mode: crate::hybrid::Mode,
    x: &[f64],
) -> (f64, f64) {
    let u = vec![0.0; model.input_dim()];
    pair(model.draw(mode, x, &u).focus)
}

fn pair(p: glam::Vec2) -> (f64, f64) {
    (p.x as f64, p.y as f64)
}

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}
