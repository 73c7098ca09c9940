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

use std::borrow::Cow;
use std::f64::consts::FRAC_PI_2;

use crate::Error;
use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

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

const GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("stance-past-horizontal"),
    GuardSpec::falling("swing-past-horizontal"),
];

/// Below this half inter-leg angle (rad) a strike is a stubbed foot at mid-swing.
const STUB_ANGLE: f64 = 1e-6;

type V2 = [f64; 2];

fn cross(u: V2, v: V2) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

fn sub(u: V2, v: V2) -> V2 {
    [u[0] - v[0], u[1] - v[1]]
}

fn axpy(k: f64, u: V2, v: V2) -> V2 {
    [v[0] + k * u[0], v[1] + k * u[1]]
}

/// Positions of the walker's points and the Jacobians `∂r/∂q1`, `∂r/∂q2` of its masses.
#[derive(Debug, Clone, Copy)]
struct Kinematics {
    /// Stance foot centre, stance mass, hip, swing mass, swing foot centre.
    c1: V2,
    stance: V2,
    hip: V2,
    swing: V2,
    c2: V2,
    /// d(stance)/dq1, d(hip)/dq1 (= d(swing)/dq1), d(swing)/dq2.
    d_stance: V2,
    d_hip: V2,
    d_swing2: V2,
}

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

    /// Check an initial state: parameters valid and both legs below horizontal.
    pub fn check_initial(&self, x: &[f64]) -> Result<(), Error> {
        self.check_params()?;
        for (i, name) in [(0, "q1"), (1, "q2")] {
            let rel = x[i] + self.slope;
            if rel.abs() >= FRAC_PI_2 {
                return Err(Error::OutOfRange {
                    field: format!("initial.{name}"),
                    value: x[i],
                    range: format!(
                        "(-pi/2 - slope, pi/2 - slope) = ({:.6}, {:.6}) rad (the leg above horizontal)",
                        -FRAC_PI_2 - self.slope,
                        FRAC_PI_2 - self.slope
                    ),
                });
            }
        }
        Ok(())
    }

    /// State just after a heel strike with half inter-leg angle `alpha` (> 0), stance and
    /// swing rates `q1_dot`, `q2_dot`, stance contact at `x_foot`: on the strike surface
    /// `q1 = alpha - γ`, `q2 = -alpha - γ` (stance leg leaning back, swing foot behind).
    pub fn post_strike_state(&self, alpha: f64, q1_dot: f64, q2_dot: f64) -> [f64; 5] {
        [alpha - self.slope, -alpha - self.slope, q1_dot, q2_dot, 0.0]
    }

    /// The period-one cycle of [`CompassGait::goswami`] just after heel strike, as moit's
    /// Poincaré map finds it (`tests/walkers_compass.rs`; it matches Goswami et al.'s
    /// published cycle, 0.2187, 0.3234, 1.0918, 0.3772 in magnitude): a good start for
    /// walkers near these parameters. Period 0.7347 s, step 0.5354 m.
    pub const GOSWAMI_CYCLE: [f64; 5] = [
        0.218_668_802_939_063,
        -0.323_388_558_058_726,
        -1.091_826_677_489_818,
        -0.377_181_558_402_947,
        0.0,
    ];

    /// The period-one walking cycle of this walker just after heel strike, found by
    /// continuation from [`CompassGait::goswami`]'s cycle ([`CompassGait::GOSWAMI_CYCLE`]):
    /// every parameter moves linearly to this walker's in `steps` stages, each stage's
    /// fixed point (Poincaré map on the heel strike, free `q1, q2, q̇1, q̇2`) starting the
    /// next. Fails (a fall, no convergence) where the family of cycles ends.
    pub fn limit_cycle(
        &self,
        steps: usize,
    ) -> Result<crate::analysis::FixedPoint, crate::analysis::AnalysisError> {
        use crate::analysis::{NewtonOptions, PoincareMap, Section};
        use crate::integrate::Method;
        use crate::sim::SimOptions;
        let from = Self::goswami();
        let lerp = |a: f64, b: f64, s: f64| a + (b - a) * s;
        let mut guess = Self::GOSWAMI_CYCLE;
        let steps = steps.max(1);
        let mut last = None;
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let w = Self {
                m_h: lerp(from.m_h, self.m_h, s),
                m: lerp(from.m, self.m, s),
                a: lerp(from.a, self.a, s),
                b: lerp(from.b, self.b, s),
                r: lerp(from.r, self.r, s),
                slope: lerp(from.slope, self.slope, s),
                g: lerp(from.g, self.g, s),
                arc_foot: self.arc_foot,
            };
            let map = PoincareMap::new(
                &w,
                Section::Event {
                    mode: 0,
                    guard: Self::HEEL_STRIKE,
                },
                0,
                &guess,
                &[0, 1, 2, 3],
                SimOptions::with_method(Method::dop853(1e-10)),
            )?;
            let fp = map.fixed_point(&guess[..4], &NewtonOptions::default())?;
            guess = [fp.y[0], fp.y[1], fp.y[2], fp.y[3], 0.0];
            last = Some(fp);
        }
        last.ok_or(crate::analysis::AnalysisError::NoReturn { t_limit: 0.0 })
    }

    /// A start on this walker's cycle (just after heel strike, `x_foot = 0`) when
    /// [`CompassGait::limit_cycle`] finds one, else [`CompassGait::GOSWAMI_CYCLE`].
    pub fn walking_start(&self) -> [f64; 5] {
        match self.limit_cycle(8) {
            Ok(fp) => [fp.y[0], fp.y[1], fp.y[2], fp.y[3], 0.0],
            Err(_) => Self::GOSWAMI_CYCLE,
        }
    }

    /// Half the angle between the legs, `α = (q2 - q1)/2` (> 0: swing foot ahead).
    pub fn half_leg_angle(x: &[f64]) -> f64 {
        0.5 * (x[1] - x[0])
    }

    /// Step length along the slope of a strike at state `x`: the distance from the stance
    /// contact to the swing foot's contact, `(l - R)(sin(q2 + γ) - sin(q1 + γ))`
    /// (`2 l sin α` for point feet on the strike surface).
    pub fn step_length(&self, x: &[f64]) -> f64 {
        let g = self.slope;
        (self.leg_length() - self.r) * ((x[1] + g).sin() - (x[0] + g).sin())
    }

    fn tangent(&self) -> V2 {
        [self.slope.cos(), -self.slope.sin()]
    }

    fn normal(&self) -> V2 {
        [self.slope.sin(), self.slope.cos()]
    }

    fn kinematics(&self, q1: f64, q2: f64, x_foot: f64) -> Kinematics {
        let (r, l) = (self.r, self.leg_length());
        let (t, n) = (self.tangent(), self.normal());
        let s = x_foot - r * (q1 + self.slope);
        let c1 = [s * t[0] + r * n[0], s * t[1] + r * n[1]];
        let (s1, k1) = q1.sin_cos();
        let (s2, k2) = q2.sin_cos();
        let e1 = [-s1, k1];
        let e2 = [-s2, k2];
        let de1 = [-k1, -s1];
        let de2 = [-k2, -s2];
        let hip = axpy(l - r, e1, c1);
        // d(c1)/dq1 = -R t (rolling)
        let dc1 = [-r * t[0], -r * t[1]];
        Kinematics {
            c1,
            stance: axpy(self.a - r, e1, c1),
            hip,
            swing: axpy(-self.b, e2, hip),
            c2: axpy(-(l - r), e2, hip),
            d_stance: axpy(self.a - r, de1, dc1),
            d_hip: axpy(l - r, de1, dc1),
            d_swing2: [-self.b * de2[0], -self.b * de2[1]],
        }
    }

    /// Mass matrix `M(q)` (row major).
    pub fn mass_matrix(&self, q1: f64, q2: f64) -> [[f64; 2]; 2] {
        let (m, mh, a, b, r) = (self.m, self.m_h, self.a, self.b, self.r);
        let lr = self.leg_length() - r;
        let c1 = (q1 + self.slope).cos();
        let m11 = m * (r * r + (a - r).powi(2) + 2.0 * r * (a - r) * c1)
            + (mh + m) * (r * r + lr * lr + 2.0 * r * lr * c1);
        let m12 = -m * b * (r * (q2 + self.slope).cos() + lr * (q1 - q2).cos());
        [[m11, m12], [m12, m * b * b]]
    }

    /// Coriolis and centrifugal terms `C(q, q̇) q̇`.
    pub fn coriolis(&self, q1: f64, q2: f64, d1: f64, d2: f64) -> [f64; 2] {
        let (m, b, r) = (self.m, self.b, self.r);
        let lr = self.leg_length() - r;
        let k = self.first_moment();
        let s12 = (q1 - q2).sin();
        [
            -r * k * (q1 + self.slope).sin() * d1 * d1
                + m * b * (r * (q2 + self.slope).sin() - lr * s12) * d2 * d2,
            m * b * lr * s12 * d1 * d1,
        ]
    }

    /// Gravity terms `N(q) = ∂V/∂q`.
    pub fn gravity(&self, q1: f64, q2: f64) -> [f64; 2] {
        let total = 2.0 * self.m + self.m_h;
        [
            self.g * (total * self.r * self.slope.sin() - self.first_moment() * q1.sin()),
            self.m * self.b * self.g * q2.sin(),
        ]
    }

    /// `K = m (a - R) + (m_h + m)(l - R)`: first moment of the stance-leg masses about the
    /// stance foot centre.
    fn first_moment(&self) -> f64 {
        self.m * (self.a - self.r) + (self.m_h + self.m) * (self.leg_length() - self.r)
    }

    /// Potential energy `V(q, x_foot)` (J), zero at the slope point `x_foot = 0`.
    pub fn potential_energy(&self, q1: f64, q2: f64, x_foot: f64) -> f64 {
        let total = 2.0 * self.m + self.m_h;
        let s = x_foot - self.r * (q1 + self.slope);
        self.g
            * (total * (self.r * self.slope.cos() - s * self.slope.sin())
                + self.first_moment() * q1.cos()
                - self.m * self.b * q2.cos())
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` (J).
    pub fn kinetic_energy(&self, x: &[f64]) -> f64 {
        let mm = self.mass_matrix(x[0], x[1]);
        0.5 * (mm[0][0] * x[2] * x[2] + 2.0 * mm[0][1] * x[2] * x[3] + mm[1][1] * x[3] * x[3])
    }

    /// Accelerations `q̈ = M⁻¹ (u - C q̇ - N)` (closed-form 2×2 solve).
    pub fn accelerations(&self, x: &[f64], u: [f64; 2]) -> [f64; 2] {
        let (q1, q2, d1, d2) = (x[0], x[1], x[2], x[3]);
        let mm = self.mass_matrix(q1, q2);
        let h = self.coriolis(q1, q2, d1, d2);
        let n = self.gravity(q1, q2);
        let r1 = u[0] - h[0] - n[0];
        let r2 = u[1] - h[1] - n[1];
        let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
        [
            (mm[1][1] * r1 - mm[0][1] * r2) / det,
            (mm[0][0] * r2 - mm[1][0] * r1) / det,
        ]
    }

    /// Angular momenta `[about the point p, of the stance leg about the hip]` of the
    /// walker at `x` (for tests and for the strike): `Σ m (r - p) × v`.
    pub fn angular_momenta(&self, x: &[f64], p: [f64; 2]) -> [f64; 2] {
        let j = self.momentum_matrix(x, p, true);
        [
            j[0][0] * x[2] + j[0][1] * x[3],
            j[1][0] * x[2] + j[1][1] * x[3],
        ]
    }

    /// Angular momentum of the swing leg about the hip.
    pub fn swing_momentum_about_hip(&self, x: &[f64]) -> f64 {
        let j = self.momentum_matrix(x, [0.0; 2], false);
        j[1][0] * x[2] + j[1][1] * x[3]
    }

    /// Rows: the whole walker about `p`; the stance leg (`stance_leg`) or the swing leg
    /// about the hip. Columns: coefficients of `q̇1`, `q̇2`.
    fn momentum_matrix(&self, x: &[f64], p: V2, stance_leg: bool) -> [[f64; 2]; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        let (m, mh) = (self.m, self.m_h);
        let rs = sub(k.stance, p);
        let rh = sub(k.hip, p);
        let rw = sub(k.swing, p);
        let row0 = [
            m * cross(rs, k.d_stance) + mh * cross(rh, k.d_hip) + m * cross(rw, k.d_hip),
            m * cross(rw, k.d_swing2),
        ];
        let row1 = if stance_leg {
            [m * cross(sub(k.stance, k.hip), k.d_stance), 0.0]
        } else {
            let rel = sub(k.swing, k.hip);
            [m * cross(rel, k.d_hip), m * cross(rel, k.d_swing2)]
        };
        [row0, row1]
    }

    /// The contact point of the swing foot with the slope (below its centre).
    pub fn swing_contact(&self, x: &[f64]) -> [f64; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        axpy(-self.r, self.normal(), k.c2)
    }

    /// The contact point of the stance foot (below its centre).
    pub fn stance_contact(&self, x: &[f64]) -> [f64; 2] {
        let k = self.kinematics(x[0], x[1], x[4]);
        axpy(-self.r, self.normal(), k.c1)
    }

    /// World positions `[stance mass, hip, swing mass]` at state `x`.
    pub fn mass_positions(&self, x: &[f64]) -> [[f64; 2]; 3] {
        let k = self.kinematics(x[0], x[1], x[4]);
        [k.stance, k.hip, k.swing]
    }

    /// The heel-strike map: the state just after the swing foot lands at `x` (legs
    /// swapped, momenta conserved), whether or not `x` is exactly on the strike surface.
    pub fn heel_strike(&self, x: &[f64]) -> [f64; 5] {
        let p = self.swing_contact(x);
        let jm = self.momentum_matrix(x, p, true);
        let lm = [
            jm[0][0] * x[2] + jm[0][1] * x[3],
            jm[1][0] * x[2] + jm[1][1] * x[3],
        ];
        // The contact advances by the step length; x_foot is the contact's position when
        // the leg is normal to the slope, so the new leg's rolling offset R (q1⁺ + γ) adds.
        let x_foot = x[4] + self.step_length(x) + self.r * (x[1] - x[0]);
        // New coordinates: q1⁺ = q2⁻, q2⁺ = q1⁻; the new swing leg about the hip.
        let xn = [x[1], x[0], 0.0, 0.0, x_foot];
        let jp = self.momentum_matrix(&xn, p, false);
        let det = jp[0][0] * jp[1][1] - jp[0][1] * jp[1][0];
        [
            x[1],
            x[0],
            (jp[1][1] * lm[0] - jp[0][1] * lm[1]) / det,
            (jp[0][0] * lm[1] - jp[1][0] * lm[0]) / det,
            x_foot,
        ]
    }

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

impl HybridSystem for CompassGait {
    fn dim(&self) -> usize {
        5
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q1", "q2", "q1_dot", "q2_dot", "x_foot"][i].into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "single-support".into()
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["u1", "u2"][i].into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let u = [
            u.first().copied().unwrap_or(0.0),
            u.get(1).copied().unwrap_or(0.0),
        ];
        let qdd = self.accelerations(x, u);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = qdd[0];
        dx[3] = qdd[1];
        dx[4] = 0.0;
    }
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &GUARDS
    }
    fn guard(&self, _mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match index {
            Self::HEEL_STRIKE => {
                let alpha = 0.5 * (x[1] - x[0]);
                let beta = 0.5 * (x[0] + x[1]) + self.slope;
                2.0 * (self.leg_length() - self.r) * beta.sin().max(-alpha.sin())
            }
            Self::STANCE_FALL => (x[0] + self.slope).cos(),
            _ => (x[1] + self.slope).cos(),
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        _t: f64,
        x: &[f64],
        _u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        match index {
            Self::HEEL_STRIKE => {
                if Self::half_leg_angle(x) < STUB_ANGLE {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot stubbed the slope at mid-swing (the stance leg had passed the slope normal)",
                    ));
                }
                xp.copy_from_slice(&self.heel_strike(x));
                Jump::To(mode)
            }
            Self::STANCE_FALL => Jump::Terminal(Termination::fall(
                "the stance leg passed horizontal (the hip reached the ground)",
            )),
            _ => Jump::Terminal(Termination::fall(
                "the swing leg swung past horizontal (a kick, not a step)",
            )),
        }
    }
}

/// `M(q) q̈ + C q̇ + N(q) = u` with `N = ∇V` (potential at `x_foot = 0`); both
/// generalised torques are inputs.
impl crate::actions::Mechanical for CompassGait {
    fn dof(&self) -> usize {
        2
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.potential_energy(q[0], q[1], 0.0)
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[..2].copy_from_slice(&self.gravity(q[0], q[1]));
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < 2).then_some(k)
    }
}

impl Invariants for CompassGait {
    /// Kinetic plus potential energy (J), including the drop along the slope through
    /// `x_foot`, so it is conserved along a passive step on a slope.
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        self.kinetic_energy(x) + self.potential_energy(x[0], x[1], x[4])
    }
}
