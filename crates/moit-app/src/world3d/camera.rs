//! The camera math of the 3-D views, as small pure functions: an orbit camera about a
//! target (yaw about the world's z axis, pitch above the ground plane, distance), its
//! look-at basis, and the perspective and orthographic projections to the screen.
//!
//! ```text
//!   world: right-handed, ground plane (x, y), z up
//!   eye      = target + d (cos p cos y, cos p sin y, sin p)
//!   forward  = (target − eye)/|·|,  right = forward × z / |·|,  up = right × forward
//!   camera   (r, u, f) = ((P − eye)·right, (P − eye)·up, (P − eye)·forward)
//!   screen   perspective: c + focal (r/f, −u/f)        (f > NEAR; screen y grows down)
//!            orthographic: c + ppm (r, −u)             (any f)
//! ```

use moit_core::glam::{Vec2, Vec3};

/// Nearest camera depth drawn (metres): segments are clipped there.
pub const NEAR: f32 = 0.05;
/// Lowest and highest pitch of the orbit (rad above the ground plane).
pub const PITCH_RANGE: (f32, f32) = (0.03, 1.52);
/// Closest and farthest orbit distance (metres).
pub const DISTANCE_RANGE: (f32, f32) = (0.4, 60.0);
/// Radians of orbit per point dragged.
pub const DRAG_RATE: f32 = 0.008;
/// Zoom exponent per point of scroll.
pub const ZOOM_RATE: f32 = 0.003;

/// An orbit about a target point: where the eye is, relative to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Azimuth of the eye about the target (rad, from +x towards +y).
    pub yaw: f32,
    /// Elevation of the eye above the target's ground plane (rad).
    pub pitch: f32,
    /// Eye-to-target distance (metres).
    pub distance: f32,
}

impl Default for Orbit {
    /// Behind the walker's left side (it walks along +x), a little above.
    fn default() -> Self {
        Self {
            yaw: -1.15,
            pitch: 0.38,
            distance: 3.2,
        }
    }
}

impl Orbit {
    /// The eye's position for `target`.
    pub fn eye(&self, target: Vec3) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// The orbit after dragging by `delta` points (right: the eye goes round to the
    /// left; down: the eye goes up), the pitch kept within [`PITCH_RANGE`].
    pub fn dragged(self, delta: Vec2) -> Self {
        let yaw = wrap_angle(self.yaw - DRAG_RATE * delta.x);
        let pitch = (self.pitch + DRAG_RATE * delta.y).clamp(PITCH_RANGE.0, PITCH_RANGE.1);
        Self { yaw, pitch, ..self }
    }

    /// The orbit after scrolling by `scroll` points (up, positive: closer), the distance
    /// kept within [`DISTANCE_RANGE`].
    pub fn zoomed(self, scroll: f32) -> Self {
        let distance =
            (self.distance * (-ZOOM_RATE * scroll).exp()).clamp(DISTANCE_RANGE.0, DISTANCE_RANGE.1);
        Self { distance, ..self }
    }
}

/// `angle` in (−π, π].
pub fn wrap_angle(angle: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    let a = (angle + PI).rem_euclid(TAU) - PI;
    if a <= -PI { a + TAU } else { a }
}

/// A camera's orthonormal basis: right, up, forward (the viewing direction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    /// Screen right.
    pub right: Vec3,
    /// Screen up.
    pub up: Vec3,
    /// Into the screen.
    pub forward: Vec3,
}

/// The basis of an eye looking along `forward` with the world's z up on screen (when
/// `forward` is vertical, the screen's up is world +y).
pub fn look_along(forward: Vec3) -> Basis {
    let forward = forward.try_normalize().unwrap_or(Vec3::NEG_Z);
    let right = forward
        .cross(Vec3::Z)
        .try_normalize()
        .unwrap_or(if forward.z < 0.0 {
            Vec3::X
        } else {
            Vec3::NEG_X
        });
    Basis {
        right,
        up: right.cross(forward),
        forward,
    }
}

/// How a view maps world points to the screen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lens {
    /// Perspective, `focal` points per unit of `lateral / depth`.
    Perspective {
        /// The focal length in points.
        focal: f32,
    },
    /// Orthographic, `ppm` points per metre.
    Orthographic {
        /// Points per metre.
        ppm: f32,
    },
}

/// A camera: an eye, its basis, its lens and the screen point it looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Where the eye is (for an orthographic lens: any point on the viewing axis).
    pub eye: Vec3,
    /// Its orientation.
    pub basis: Basis,
    /// Perspective or orthographic.
    pub lens: Lens,
    /// The screen point on the viewing axis (points).
    pub center: Vec2,
}

impl Camera {
    /// The perspective camera of `orbit` about `target`, with a vertical field of view
    /// of `fov` rad over a screen `height` points high centred at `center`.
    pub fn orbiting(orbit: &Orbit, target: Vec3, fov: f32, height: f32, center: Vec2) -> Self {
        let eye = orbit.eye(target);
        Self {
            eye,
            basis: look_along(target - eye),
            lens: Lens::Perspective {
                focal: 0.5 * height / (0.5 * fov).tan(),
            },
            center,
        }
    }

    /// An orthographic camera through `target` looking along `forward`, `ppm` points per
    /// metre.
    pub fn orthographic(target: Vec3, forward: Vec3, ppm: f32, center: Vec2) -> Self {
        Self {
            eye: target,
            basis: look_along(forward),
            lens: Lens::Orthographic { ppm },
            center,
        }
    }

    /// `p` in camera coordinates `(right, up, depth)`.
    pub fn to_camera(&self, p: Vec3) -> Vec3 {
        let d = p - self.eye;
        Vec3::new(
            d.dot(self.basis.right),
            d.dot(self.basis.up),
            d.dot(self.basis.forward),
        )
    }

    /// The screen point of camera coordinates `c`, if in front of the near plane (always,
    /// for an orthographic lens).
    pub fn screen_of_camera(&self, c: Vec3) -> Option<Vec2> {
        let scale = match self.lens {
            Lens::Perspective { focal } if c.z > NEAR * 0.999 => focal / c.z,
            Lens::Perspective { .. } => return None,
            Lens::Orthographic { ppm } => ppm,
        };
        Some(self.center + scale * Vec2::new(c.x, -c.y))
    }

    /// The screen point and the depth of world point `p` (None behind the near plane).
    pub fn project(&self, p: Vec3) -> Option<(Vec2, f32)> {
        let c = self.to_camera(p);
        self.screen_of_camera(c).map(|s| (s, c.z))
    }

    /// The screen segment of world segment `a`–`b`, clipped at the near plane (None when
    /// it is wholly behind), with the depth of its midpoint.
    pub fn project_segment(&self, a: Vec3, b: Vec3) -> Option<([Vec2; 2], f32)> {
        let (mut ca, mut cb) = (self.to_camera(a), self.to_camera(b));
        if let Lens::Perspective { .. } = self.lens {
            if ca.z < NEAR && cb.z < NEAR {
                return None;
            }
            // Move the end behind the near plane onto it.
            let clip =
                |from: Vec3, to: Vec3| from + (to - from) * ((NEAR - from.z) / (to.z - from.z));
            if ca.z < NEAR {
                ca = clip(ca, cb);
            } else if cb.z < NEAR {
                cb = clip(cb, ca);
            }
        }
        let (sa, sb) = (self.screen_of_camera(ca)?, self.screen_of_camera(cb)?);
        Some(([sa, sb], 0.5 * (ca.z + cb.z)))
    }

    /// Screen size (points) of a length `r` (metres) at depth `depth`.
    pub fn scale_at(&self, r: f32, depth: f32) -> f32 {
        match self.lens {
            Lens::Perspective { focal } => focal * r / depth.max(NEAR),
            Lens::Orthographic { ppm } => ppm * r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::{FRAC_PI_2, PI};

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn eye_is_at_the_orbit_distance_and_elevation() {
        let target = Vec3::new(1.0, -2.0, 0.5);
        let orbit = Orbit {
            yaw: 0.3,
            pitch: 0.4,
            distance: 2.5,
        };
        let eye = orbit.eye(target);
        assert!(((eye - target).length() - 2.5).abs() < 1e-5);
        assert!(((eye.z - target.z) - 2.5 * 0.4_f32.sin()).abs() < 1e-5);
        let flat = (eye - target).truncate();
        assert!((flat.y.atan2(flat.x) - 0.3).abs() < 1e-5);
        // yaw 0, pitch 0: on +x.
        let o = Orbit {
            yaw: 0.0,
            pitch: 0.0,
            distance: 1.0,
        };
        assert!(close(o.eye(Vec3::ZERO), Vec3::X));
    }

    #[test]
    fn basis_is_orthonormal_right_handed_with_z_up_on_screen() {
        for f in [
            Vec3::new(1.0, 0.2, -0.3),
            Vec3::new(-0.4, 1.0, 0.9),
            Vec3::NEG_Z,
            Vec3::Z,
        ] {
            let b = look_along(f);
            for v in [b.right, b.up, b.forward] {
                assert!((v.length() - 1.0).abs() < 1e-5);
            }
            assert!(b.right.dot(b.up).abs() < 1e-5);
            assert!(b.right.dot(b.forward).abs() < 1e-5);
            assert!(b.up.dot(b.forward).abs() < 1e-5);
            // right × up = −forward (a right-handed world seen with forward into the screen).
            assert!(close(b.right.cross(b.up), -b.forward));
            if f.truncate().length() > 0.0 {
                assert!(b.up.z > 0.0, "z is up on screen for {f}");
                assert!(b.right.z.abs() < 1e-6, "the horizon is level for {f}");
            }
        }
        // Looking straight down: +x right, +y up on screen (a map).
        let down = look_along(Vec3::NEG_Z);
        assert!(close(down.right, Vec3::X) && close(down.up, Vec3::Y));
    }

    #[test]
    fn perspective_puts_the_target_at_the_centre_and_shrinks_with_depth() {
        let target = Vec3::new(3.0, 1.0, 0.8);
        let center = Vec2::new(200.0, 150.0);
        let cam = Camera::orbiting(&Orbit::default(), target, 0.8, 300.0, center);
        let (s, depth) = cam.project(target).unwrap();
        assert!((s - center).length() < 1e-3);
        assert!((depth - Orbit::default().distance).abs() < 1e-4);
        // A point above the target is above it on screen (smaller y).
        let (above, _) = cam.project(target + 0.5 * Vec3::Z).unwrap();
        assert!(above.y < center.y);
        // The same offset farther away looks smaller.
        let far = target + 2.0 * cam.basis.forward;
        let (fs, _) = cam.project(far + 0.5 * cam.basis.right).unwrap();
        let (ns, _) = cam.project(target + 0.5 * cam.basis.right).unwrap();
        assert!((fs.x - center.x) < (ns.x - center.x));
        assert!(fs.x > center.x);
        // The field of view: a point at the top edge's angle lands on the top edge.
        let top = target + depth * 0.4_f32.tan() * cam.basis.up;
        let (ts, _) = cam.project(top).unwrap();
        assert!((ts.y - 0.0).abs() < 1e-2, "{}", ts.y);
    }

    #[test]
    fn points_behind_the_eye_are_not_drawn_and_segments_are_clipped() {
        let cam = Camera::orbiting(&Orbit::default(), Vec3::ZERO, 0.8, 300.0, Vec2::ZERO);
        let behind = cam.eye - cam.basis.forward;
        assert!(cam.project(behind).is_none());
        assert!(
            cam.project_segment(behind, behind - cam.basis.forward)
                .is_none()
        );
        let ([a, b], _) = cam.project_segment(behind, Vec3::ZERO).unwrap();
        assert!(a.is_finite() && b.is_finite());
        assert!(
            b.length() < 1e-3,
            "the front end is the target, at the centre"
        );
    }

    #[test]
    fn orthographic_views_top_down_and_frontal() {
        let target = Vec3::new(2.0, 1.0, 0.0);
        let top = Camera::orthographic(target, Vec3::NEG_Z, 100.0, Vec2::ZERO);
        let (s, _) = top.project(target + Vec3::new(0.5, 0.25, 7.0)).unwrap();
        assert!((s - Vec2::new(50.0, -25.0)).length() < 1e-3, "{s}");
        // Frontal: looking along the heading +y (from behind, as a game's camera follows),
        // so lateral is screen x, the walker's right (+x) on the right, and z is up.
        let front = Camera::orthographic(target, Vec3::Y, 100.0, Vec2::ZERO);
        let (s, _) = front.project(target + Vec3::new(0.0, 3.0, 0.5)).unwrap();
        assert!((s - Vec2::new(0.0, -50.0)).length() < 1e-3, "{s}");
        let (s, _) = front.project(target + Vec3::new(0.2, 0.0, 0.0)).unwrap();
        assert!(
            (s - Vec2::new(20.0, 0.0)).length() < 1e-3,
            "facing +y, +x is on the right: {s}"
        );
        assert_eq!(front.scale_at(0.1, -5.0), 10.0);
    }

    #[test]
    fn drag_and_zoom_stay_in_range() {
        let o = Orbit::default();
        let up = o.dragged(Vec2::new(0.0, 1e6));
        assert_eq!(up.pitch, PITCH_RANGE.1);
        let down = o.dragged(Vec2::new(0.0, -1e6));
        assert_eq!(down.pitch, PITCH_RANGE.0);
        let round = o.dragged(Vec2::new(2.0 * PI / DRAG_RATE, 0.0));
        assert!((round.yaw - o.yaw).abs() < 1e-3);
        assert!(o.zoomed(100.0).distance < o.distance);
        assert!(o.zoomed(-100.0).distance > o.distance);
        assert_eq!(o.zoomed(1e9).distance, DISTANCE_RANGE.0);
        assert_eq!(o.zoomed(-1e9).distance, DISTANCE_RANGE.1);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-5);
        assert!((wrap_angle(-FRAC_PI_2) + FRAC_PI_2).abs() < 1e-6);
    }
}
