//! The compass gait and the arc-foot walker (thesis 8.2.1, figs. 8.1–8.4), one model
//! family: two straight legs with circular feet of radius `R`; `R = 0` is the point-foot
//! compass gait of Goswami, Thuilot & Espiau (1996, 1998), `R > 0` the arc-foot walker
//! (McGeer 1990, "Passive dynamic walking"; the stance foot rolls without slipping).
//!
//! ```text
//!   masses   hip m_h; one m per leg at a from the leg's end (b from the hip), l = a + b
//!   feet     a circular arc of radius R, centre on the leg at l - R from the hip
//!   angles   q1 stance leg, q2 swing leg, from the vertical (gravity), counter-clockwise
//!            positive; the walker walks towards +x, down a slope γ that descends
//!            towards +x. e(q) = (-sin q, cos q) points from a leg's foot to the hip, so
//!            q1 + γ > 0 is a stance leg leaning back (the start of a step), and the swing
//!            foot is ahead of the stance foot when q2 > q1.
//!   state    [q1, q2, q1_dot, q2_dot, x_foot]; the stance contact is at
//!            s = x_foot - R (q1 + γ) along the slope (x_foot = s when the stance leg is
//!            normal to the slope; for R = 0 it is the stance foot), updated at heel strike
//!   flow     M(q) q̈ + C(q, q̇) q̇ + N(q) = u,    u = [u1, u2] generalised torques
//!     K   = m (a - R) + (m_h + m)(l - R),      c1 = cos(q1 + γ), s1 = sin(q1 + γ)
//!     M11 = m (R² + (a-R)² + 2R(a-R) c1) + (m_h + m)(R² + (l-R)² + 2R(l-R) c1)
//!     M12 = -m b (R cos(q2 + γ) + (l - R) cos(q1 - q2)),   M22 = m b²
//!     C q̇ = [ -R K s1 q̇1² + m b (R sin(q2 + γ) - (l - R) sin(q1 - q2)) q̇2²,
//!              m b (l - R) sin(q1 - q2) q̇1² ]
//!     N   = [ g ((2m + m_h) R sin γ - K sin q1),  m b g sin q2 ]
//!   energy   ½ q̇ᵀ M q̇ + g ((2m + m_h)(R cos γ - s sin γ) + K cos q1 - m b cos q2)
//!   heel strike   the swing foot reaches the slope ahead of the stance foot:
//!            q1 + q2 + 2γ = 0 with α = (q2 - q1)/2 > 0 (half the angle between the legs)
//!     guard  g = (l - R) max(2 sin β, -2 sin α),   β = (q1 + q2)/2 + γ   (falling)
//!     reset  J⁺(q⁺) q̇⁺ = J⁻(q⁻) q̇⁻,  q1⁺ = q2⁻, q2⁺ = q1⁻:  angular momentum of the
//!            whole walker about the new contact point and of the old stance leg (the new
//!            swing leg) about the hip are conserved (the old contact leaves the ground
//!            without an impulse); x_foot⁺ = x_foot + R (q2 - q1) + (l - R)(sin(q2 + γ) -
//!            sin(q1 + γ)); the step length along the slope is 2 l sin α for R = 0
//! ```
//!
//! The matrices are those of Goswami et al. (their `θ_s = q1`, `θ_ns = q2` with the
//! opposite rotation sense) and of Drake's `examples/compass_gait`, extended by the rolling
//! terms; `tools/compass_gait.py` derives them by Lagrange and the strike from the angular
//! momenta, checks the closed forms above, checks the simplest-walker limit and prints the
//! reference values the tests compare to 1e-12.
//!
//! **The strike guard.** For a foot ahead (`α > 0`) the swing foot's height above the
//! slope is `h = 2 (l - R) sin β sin α`, so `(l - R) 2 sin β = h / sin α` has the sign of
//! the height and crosses zero downwards exactly when the foot comes down on the slope.
//! When the foot is behind (`α < 0`) the second term `-2 (l - R) sin α` is positive, so a
//! trailing foot that scuffs the slope never ends a step. At mid-swing (`α = 0`) the guard
//! is `2 (l - R) max(sin β, 0)`: positive when the stance leg has not yet passed the slope
//! normal (the usual case, the foot passes below the slope only while it is behind:
//! mid-swing scuffing, ignored as in Garcia et al. 1998). If the stance leg is already past
//! the normal when the legs cross, the foot comes down *ahead* of the stance foot inside
//! the slope: the guard fires at `α ≈ 0` and the reset reports a fall (the swing foot
//! stubbed). This is Drake's witness `max(2γ - q_st - q_sw, q_sw - q_st)` in the mirrored
//! convention; it is continuous everywhere, so it can only fire by crossing zero.
//!
//! **Falls** are outcomes, never panics: the stance leg past horizontal (the hip reaches
//! the ground), the swing leg swung past horizontal (a kick, not a step), and the
//! stubbed foot above. A passive step that neither strikes nor falls is bounded by the
//! simulation's `t_max`.

mod info;
pub(crate) use info::{ARC_FOOT_WALKER_INFO, COMPASS_GAIT_INFO};

mod cycle;
mod draw;
mod dynamics;
mod impacts;
mod kinematics;
mod system;

use crate::Error;
use crate::params::{ParamSpec, Params};

const P_M_H: ParamSpec = ParamSpec::new("m_h", "kg", 10.0, 0.001, 1000.0, "hip mass m_h");
const P_M: ParamSpec = ParamSpec::new(
    "m",
    "kg",
    5.0,
    1e-9,
    1000.0,
    "point mass m of each leg (m/m_h -> 0 is the simplest walking model)",
);
const P_A: ParamSpec = ParamSpec::new(
    "a",
    "m",
    0.5,
    0.0,
    10.0,
    "distance a from the end of a leg to its mass (leg length l = a + b)",
);
const P_B: ParamSpec = ParamSpec::new(
    "b",
    "m",
    0.5,
    0.01,
    10.0,
    "distance b from the hip to a leg's mass",
);
const P_R: ParamSpec = ParamSpec::new(
    "R",
    "m",
    0.2,
    0.0,
    10.0,
    "foot radius R (the arc's centre is R up the leg from its end; must be below l = a + b)",
);
const P_SLOPE: ParamSpec = ParamSpec::new(
    "slope",
    "rad",
    0.052_359_877_559_829_9,
    -0.5,
    0.5,
    "slope angle gamma (> 0: downhill in the walking direction); default 3 degrees",
);
const P_G: ParamSpec = ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity");

/// Parameter table of the point-foot [`CompassGait`] (defaults: Goswami et al. 1998,
/// `m = 5`, `m_h = 10`, `a = b = 0.5`, slope 3°).
pub const COMPASS_GAIT_PARAMS: &[ParamSpec] = &[P_M_H, P_M, P_A, P_B, P_SLOPE, P_G];

/// Parameter table of the arc-foot walker (a [`CompassGait`] with foot radius `R`).
pub const ARC_FOOT_WALKER_PARAMS: &[ParamSpec] = &[P_M_H, P_M, P_A, P_B, P_R, P_SLOPE, P_G];

/// The compass gait (`r = 0`) or the arc-foot walker (`r > 0`) on a slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompassGait {
    /// Hip mass `m_h` (kg).
    pub m_h: f64,
    /// Mass of each leg `m` (kg).
    pub m: f64,
    /// Leg end to leg mass `a` (m).
    pub a: f64,
    /// Hip to leg mass `b` (m).
    pub b: f64,
    /// Foot radius `R` (m), below `a + b`; 0 for point feet.
    pub r: f64,
    /// Slope `γ` (rad), > 0 downhill in the walking direction.
    pub slope: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Whether this walker was built as the arc-foot walker (its registry name); the
    /// dynamics read only `r`.
    pub arc_foot: bool,
}

impl Default for CompassGait {
    fn default() -> Self {
        Self::goswami()
    }
}

impl CompassGait {
    /// Index of the heel-strike guard (the Poincaré section of a walking cycle).
    pub const HEEL_STRIKE: usize = 0;
    /// Index of the "stance leg past horizontal" guard.
    pub const STANCE_FALL: usize = 1;
    /// Index of the "swing leg past horizontal" guard.
    pub const SWING_FALL: usize = 2;

    /// Goswami, Thuilot & Espiau's walker: `m = 5`, `m_h = 10`, `a = b = 0.5`, slope 3°,
    /// point feet, `g = 9.8` (the value their published cycle needs; the parameter
    /// table's default is 9.81).
    pub fn goswami() -> Self {
        Self {
            m_h: 10.0,
            m: 5.0,
            a: 0.5,
            b: 0.5,
            r: 0.0,
            slope: 3f64.to_radians(),
            g: 9.8,
            arc_foot: false,
        }
    }

    /// From a validated parameter set of [`COMPASS_GAIT_PARAMS`] or
    /// [`ARC_FOOT_WALKER_PARAMS`] (`R` defaults to 0 when the table has none).
    pub fn from_params(p: &Params) -> Self {
        let r = p.try_get("R").ok();
        Self {
            m_h: p.get("m_h"),
            m: p.get("m"),
            a: p.get("a"),
            b: p.get("b"),
            r: r.unwrap_or(0.0),
            slope: p.get("slope"),
            g: p.get("g"),
            arc_foot: r.is_some(),
        }
    }

    /// The same walker with foot radius `r` (an arc-foot walker when `r > 0`).
    pub fn with_foot_radius(mut self, r: f64) -> Self {
        self.r = r;
        self.arc_foot = true;
        self
    }

    /// Registry name: `"arc-foot-walker"` or `"compass-gait"`.
    pub fn model_name(&self) -> &'static str {
        if self.arc_foot {
            "arc-foot-walker"
        } else {
            "compass-gait"
        }
    }

    /// Leg length `l = a + b` (m).
    pub fn leg_length(&self) -> f64 {
        self.a + self.b
    }

    /// Check the parameters that the tables cannot (`R < l`).
    pub fn check_params(&self) -> Result<(), Error> {
        let l = self.leg_length();
        if !(self.r >= 0.0 && self.r < l) {
            return Err(Error::OutOfRange {
                field: "params.R".into(),
                value: self.r,
                range: format!("[0, l) = [0, {l}) m (below the leg length a + b)"),
            });
        }
        Ok(())
    }
}
