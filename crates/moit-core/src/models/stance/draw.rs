//! The stance's drawing: the point mass, two legs with knees by two-link inverse
//! kinematics (thigh at the hip, shank at the foot, knees forward), the feet and the ground.

use super::Stance;
use crate::pose::{Drawing, Role, v2};

/// Where a stance stands in the world: the feet's midpoint and the ground's tilt (a
/// walker that stopped on a slope), and the hip height to draw (the dynamics keep `h`;
/// a transition lowers the drawn hip while the knees bend).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The feet's midpoint `(x, y)` in the world (m).
    pub mid: (f64, f64),
    /// The ground's tilt (rad, positive: descending towards +x).
    pub tilt: f64,
    /// The hip height above the feet's midpoint to draw (`None`: the model's `h`).
    pub hip_height: Option<f64>,
}

impl Default for Placement {
    fn default() -> Self {
        Self {
            mid: (0.0, 0.0),
            tilt: 0.0,
            hip_height: None,
        }
    }
}

/// The knee of a two-link leg from `hip` to `foot` (thigh `lt` at the hip, shank `ls` at
/// the foot), bent forward (+x); a foot out of reach gets the straight leg pointed at it.
pub fn knee(hip: (f64, f64), foot: (f64, f64), lt: f64, ls: f64) -> (f64, f64) {
    let (dx, dy) = (foot.0 - hip.0, foot.1 - hip.1);
    let dist = (dx * dx + dy * dy).sqrt().max(1e-12);
    let reach = dist.clamp((lt - ls).abs() + 1e-12, lt + ls);
    // Law of cosines: the angle at the hip between the hip-foot line and the thigh.
    let cos_a = ((lt * lt + reach * reach - ls * ls) / (2.0 * lt * reach)).clamp(-1.0, 1.0);
    let a = cos_a.acos();
    let (ux, uy) = (dx / dist, dy / dist);
    // Rotate the unit hip-to-foot vector by `a` towards +x (the knee forward): with the
    // foot below the hip (uy < 0) that is counter-clockwise.
    let (s, c) = a.sin_cos();
    let (rx, ry) = (c * ux - s * uy, s * ux + c * uy);
    (hip.0 + lt * rx, hip.1 + lt * ry)
}

impl Stance {
    /// The feet's positions `(rear, front)` in the world for a placement: `d` apart
    /// horizontally, on the tilted ground.
    pub fn feet(&self, place: &Placement) -> ((f64, f64), (f64, f64)) {
        let rise = 0.5 * self.d * place.tilt.tan();
        let half = 0.5 * self.d;
        let (mx, my) = place.mid;
        ((mx - half, my + rise), (mx + half, my - rise))
    }

    /// The hip's world position at state `x` for a placement.
    pub fn hip(&self, x: &[f64], place: &Placement) -> (f64, f64) {
        let h = place.hip_height.unwrap_or(self.h);
        (place.mid.0 + x[0], place.mid.1 + h)
    }

    /// The drawing at the origin (feet at `(±d/2, 0)`).
    pub fn draw_at(&self, x: &[f64]) -> Drawing {
        self.draw_placed(x, &Placement::default())
    }

    /// The drawing placed in the world: the ground, the feet (their length `2 foot`), the
    /// legs with their knees (both standing: neither swings; in single support the one
    /// the mass is not over as a helper line), the mass; the focus is the hip.
    pub fn draw_placed(&self, x: &[f64], place: &Placement) -> Drawing {
        let mut d = Drawing::default();
        let (rear, front) = self.feet(place);
        let hip = self.hip(x, place);
        let (s, c) = place.tilt.sin_cos();
        let along = |p: (f64, f64), r: f64| (p.0 + r * c, p.1 - r * s);
        let p = |a: (f64, f64)| v2(a.0, a.1);
        let span = 2.0 * self.leg();
        d.line(
            p(along(place.mid, -span)),
            p(along(place.mid, span)),
            Role::Ground,
        );
        for foot in [rear, front] {
            d.line(
                p(along(foot, -self.foot)),
                p(along(foot, self.foot)),
                Role::Accent,
            );
        }
        let q_ds = self.q_ds();
        for (foot, is_front) in [(rear, false), (front, true)] {
            let unloaded = (is_front && x[0] < -q_ds) || (!is_front && x[0] > q_ds);
            let role = if unloaded { Role::Accent } else { Role::Stance };
            let k = knee(hip, foot, self.l_t, self.l_s);
            d.line(p(hip), p(k), role);
            d.line(p(k), p(foot), role);
        }
        d.disc(p(hip), (0.06 * self.leg()) as f32, Role::Body);
        d.focus = p(hip);
        d
    }
}

#[cfg(test)]
mod tests {
    use super::knee;

    #[test]
    fn the_knee_keeps_both_lengths_and_bends_forward() {
        let (hip, foot) = ((0.1, 0.9), (0.3, 0.0));
        let k = knee(hip, foot, 0.5, 0.5);
        let len = |a: (f64, f64), b: (f64, f64)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
        assert!((len(hip, k) - 0.5).abs() < 1e-12);
        assert!((len(k, foot) - 0.5).abs() < 1e-12);
        // Forward of the hip-foot line.
        let cross = (foot.0 - hip.0) * (k.1 - hip.1) - (foot.1 - hip.1) * (k.0 - hip.0);
        assert!(cross > 0.0, "knee {k:?}");
        assert!(k.0 > 0.5 * (hip.0 + foot.0));
    }
}
