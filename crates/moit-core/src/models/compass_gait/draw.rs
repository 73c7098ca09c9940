//! The compass gait's stick figure (world coordinates, Y up).

use super::CompassGait;
use super::kinematics::axpy;
use crate::pose::{Drawing, Role, v2};

impl CompassGait {
    /// Stick figure in world coordinates (Y up): the slope, stance leg, swing leg, their
    /// arc feet, the masses; the camera follows the hip.
    pub fn draw_at(&self, x: &[f64]) -> Drawing {
        let mut d = Drawing::default();
        let k = self.kinematics(x[0], x[1], x[4]);
        let (t, n) = (self.tangent(), self.normal());
        let l = self.leg_length();
        let contact = axpy(-self.r, n, k.c1);
        d.line(
            v2(contact[0] - 3.0 * l * t[0], contact[1] - 3.0 * l * t[1]),
            v2(contact[0] + 5.0 * l * t[0], contact[1] + 5.0 * l * t[1]),
            Role::Ground,
        );
        for (q, centre, role) in [(x[0], k.c1, Role::Stance), (x[1], k.c2, Role::Swing)] {
            let e = [-q.sin(), q.cos()];
            let end = axpy(-self.r, e, centre);
            d.line(v2(k.hip[0], k.hip[1]), v2(end[0], end[1]), role);
            if self.r > 0.0 {
                // The foot: an arc of ±0.6 rad about the leg's end.
                let pts = 8;
                let point = |i: usize| {
                    let ang = q + (-0.6 + 1.2 * i as f64 / pts as f64);
                    axpy(-self.r, [-ang.sin(), ang.cos()], centre)
                };
                for i in 0..pts {
                    let (p0, p1) = (point(i), point(i + 1));
                    d.line(v2(p0[0], p0[1]), v2(p1[0], p1[1]), role);
                }
            }
        }
        let scale = (0.05 * l) as f32;
        let mass_r = |mass: f64| scale * (mass / self.m_h.max(1e-12)).cbrt().clamp(0.2, 1.5) as f32;
        d.disc(v2(k.hip[0], k.hip[1]), scale, Role::Body);
        d.disc(v2(k.stance[0], k.stance[1]), mass_r(self.m), Role::Stance);
        d.disc(v2(k.swing[0], k.swing[1]), mass_r(self.m), Role::Swing);
        d.focus = v2(k.hip[0], k.hip[1]);
        d
    }
}
