//! The kneed passive walker (thesis 6.1, fig. 6.2, Appendix A; McGeer 1990; Chen 2007).
//!
//! A point-foot biped with a straight stance leg and a swing leg with a knee, down a
//! slope. Point masses only: the hip `m_h`, on each leg a thigh mass `m_t` and a shank
//! mass `m_s`. On either leg, measured from the foot: `a1` foot → shank mass, `b1` shank
//! mass → knee, `a2` knee → thigh mass, `b2` thigh mass → hip, so
//! `l_s = a1 + b1` (shank), `l_t = a2 + b2` (thigh), `L = l_s + l_t` (Chen 2007 table 3.1;
//! the appendix's `N` and `M11` fix this reading).
//!
//! ```text
//!   angles from the vertical (gravity), counter-clockwise positive; walking towards +x,
//!   down a slope γ that descends towards +x. Stance foot F, hip H, knee K:
//!     H = F + L (-sin q1, cos q1)      K = H + l_t (sin q2, -cos q2)
//!     swing foot = K + l_s (sin q3, -cos q3)        knee flexed: q3 < q2
//!
//!   flow (both swing phases, thesis eq. 6.1):   M(q) q̈ + C(q, q̇) q̇ + N(q) = u
//!     M11 = m_s a1² + m_t (l_s + a2)² + (m_h + m_t + m_s) L²
//!     M22 = m_t b2² + m_s l_t²                 M33 = m_s b1²
//!     M12 = k12 cos(q1 - q2),  M13 = k13 cos(q1 - q3),  M23 = k23 cos(q2 - q3)
//!     k12 = -(m_t b2 + m_s l_t) L,  k13 = -m_s b1 L,  k23 = m_s l_t b1
//!     C q̇ = [ k12 s12 q̇2² + k13 s13 q̇3²,  -k12 s12 q̇1² + k23 s23 q̇3²,
//!             -k13 s13 q̇1² - k23 s23 q̇2² ]           s_ij = sin(q_i - q_j)
//!     N = g [ -(m_s a1 + m_t (l_s + a2) + (m_h + m_t + m_s) L) sin q1,
//!             (m_t b2 + m_s l_t) sin q2,  m_s b1 sin q3 ]
//!     V = g [ (m_s a1 + m_t (l_s + a2) + (m_h + m_t + m_s) L) cos q1
//!             - (m_t b2 + m_s l_t) cos q2 - m_s b1 cos q3 ]  - M_tot g x_foot sin γ
//!
//!   knee-locked phase: q3 = q2, q̇ = S q̇_r with S = [[1,0],[0,1],[0,1]]:
//!     (Sᵀ M S) q̈_r = Sᵀ (u - C q̇ - N)        (the 2-DOF dynamics are the projection;
//!                                              a torque u3 on the shank adds to u2)
//!
//!   knee strike (guard q2 - q3 falls to 0: full extension),  Sᵀ M q̇⁻ = Sᵀ M S q̇_r⁺:
//!     conserves the whole system's angular momentum about the stance foot (p1 + p2 + p3)
//!     and the swing leg's about the hip (p2 + p3); q3⁺ = q2, q̇3⁺ = q̇2⁺
//!
//!   heel strike (knee locked, swing foot reaches the slope in front): J⁺ q̇⁺ = J⁻ q̇⁻ with
//!     α = -m_s a1 (l_t + b1) - m_t b2 (l_s + a2),  c = cos(q1 - q2)
//!     J⁻ = [[α + (m_h L + 2 m_t (l_s + a2) + 2 m_s a1) L c,  α],  [α, 0]]
//!     J⁺ = [[M11 + m12,  m12 + m22], [m12, m22]],  m12 = -(m_t b2 + m_s (l_t + b1)) L c,
//!          m22 = m_t b2² + m_s (l_t + b1)²
//!     rows: the whole system about the new stance foot, the new swing leg (the old stance
//!     leg) about the hip. Legs swap: q⁺ = [q2, q1, q1], q̇3⁺ = q̇2⁺ (the new swing leg is
//!     rigid through the collision and starts the knee-free phase with its knee straight,
//!     as Appendix A and Chen 2007 state); x_foot advances by the step length.
//! ```
//!
//! Every expression above is derived by `tools/kneed_walker.py` (sympy: Lagrange for the
//! flows, `Σ m (r - P) × v` for the strikes), which also prints the reference values the
//! tests compare against to 1e-12.
//!
//! **Where this differs from Appendix A** (the script lists these by evaluating every
//! printed entry against the derivation at random states):
//! - `M13` and the matching term of the knee-strike `J⁻11` lack the factor `L`
//!   (`-m_s b1 cos(q3 - q1)`; the correct entry is `-m_s b1 L cos(q3 - q1)`, cf. `C13`);
//! - `C23` has the wrong sign: `m_s l_t b1 sin(q2 - q3)`, not `sin(q3 - q2)`;
//! - knee strike `J⁻12`: the printed `(m_s l_s + m_t) L cos(q1 - q2)` is not even
//!   dimensionally consistent; it is `(m_s l_t + m_t b2) L cos(q1 - q2)`;
//! - knee strike `J⁻13`: `m_s b1 b2` should be `m_s b1²`;
//! - knee-locked `C12` has the wrong sign (it must be
//!   `-(m_t b2 + m_s (l_t + b1)) L sin(q1 - q2)`, as in the knee-free phase) and
//!   `M22 = m_t b2² + m_s (l_t + b1)²` is missing;
//! - heel strike: the printed `J⁻ = [[J11, J22], [J21, 0]]` is read as
//!   `[[J11, J12], [J21, 0]]`, `J⁺12` is printed equal to `J⁺11` (it is
//!   `J⁺21 + m_s (l_t + b1)² + m_t b2²`, as in the knee strike), and the printed
//!   "`J⁺ = [[0,1],[1,0],[1,0]]`" is the relabelling `q⁺ = [q2, q1, q1]` of the legs, not
//!   an inertia matrix.
//!
//! The other printed entries agree with the derivation.
//!
//! **Unbalanced legs** (thesis 6.2.2, parameter `alpha_b`). The legs may differ in mass:
//! the left leg's thigh and shank are `k_L (m_t, m_s)`, the right leg's `k_R (m_t, m_s)`
//! with `k_L = 2 α_b / (1 + α_b)`, `k_R = 2 / (1 + α_b)` (so `α_b` = left/right leg mass;
//! the legs' summed mass, each leg's thigh/shank ratio and the mass positions are kept).
//! The mode says which leg stands: [`KneedWalker::KNEE_FREE`] / [`KneedWalker::KNEE_LOCKED`]
//! (0, 1) the left, [`KneedWalker::KNEE_FREE_RIGHT`] / [`KneedWalker::KNEE_LOCKED_RIGHT`]
//! (2, 3) the right; a heel strike goes 1 → 2 and 3 → 0. With `α_b = 1` the walker stays in
//! modes 0 and 1 (heel strike 1 → 0) and computes bit for bit what it did before legs of
//! unequal mass were modelled (the leg factors are exactly 1; tests/kneed_walker.rs). With
//! the stance leg's masses `(m_t1, m_s1)` and the swing leg's `(m_t2, m_s2)`:
//!
//! ```text
//!   M11 = m_s1 a1² + m_t1 (l_s + a2)² + (m_h + m_t2 + m_s2) L²
//!   N1 = -g (m_s1 a1 + m_t1 (l_s + a2) + (m_h + m_t2 + m_s2) L) sin q1
//!   every other entry of M, C q̇, N (and k12, k13, k23): the swing leg's (m_t2, m_s2)
//!   knee strike: the same form (the legs keep their roles; one mass layout both sides)
//!   heel strike: α1 = -m_s1 a1 (l_t + b1) - m_t1 b2 (l_s + a2),  α2 the same with (m_t2, m_s2)
//!     J⁻ = [[α1 + (m_h L + (m_t1 + m_t2) (l_s + a2) + (m_s1 + m_s2) a1) L c,  α2], [α1, 0]]
//!     J⁺ = [[M11' + m12, m12 + m22], [m12, m22]]  with the legs swapped (the old swing leg
//!          stands): M11' = m_s2 a1² + m_t2 (l_s + a2)² + (m_h + m_t1 + m_s1) L²,
//!          m12 = -(m_t1 b2 + m_s1 (l_t + b1)) L c,  m22 = m_t1 b2² + m_s1 (l_t + b1)²
//! ```
//!
//! (`tools/kneed_walker.py` derives these with separate leg masses and checks them; the
//! tests compare against its reference values for either stance leg.) The methods that
//! take no mode ([`KneedWalker::mass_matrix`], [`KneedWalker::heel_strike_matrices`], ...)
//! are those with the left leg in stance; the `_in(mode, ...)` forms take the stance leg
//! from the mode. With `α_b ≠ 1` the legs swing differently and the gait has period two
//! (the thesis's "limit cycle split into two"): [`KneedWalker::two_step_map`] maps just
//! after a heel strike on the left leg to just after the next one. The passive gait on
//! 0.0504 rad stays stable (tests/thesis_6_2_2_unbalanced.rs): at `α_b` = 1.1, 1.2, 1.3 the
//! left-stance / right-stance steps are 0.4809 / 0.4630, 0.4856 / 0.4550, 0.4870 / 0.4496 m
//! (two-step period 1.1249, 1.1156, 1.1030 s; `|λ|max` 0.436, 0.457, 0.494).
//!
//! **Events and falls.** Guards follow Drake's compass-gait witness functions: the foot
//! contact guard is `max(h, -s)` with `h` the swing foot's height above the slope and `s`
//! its distance ahead of the stance foot along it. It is continuous, positive while the
//! foot is behind (so mid-swing scuffing of the point foot does not end a step; the
//! passive gait clears the slope through the whole swing anyway) and falls through zero
//! only when the foot reaches the slope in front while descending. Falls are
//! [`Termination::fall`] outcomes:
//! - the swing foot reaching the slope in front before the knee has locked (Chen 2007
//!   sec. 3.1 counts landing on a bent knee as a failure);
//! - the foot emerging in front of the stance foot below the slope (it passed under it);
//! - the hip reaching the slope (the stance leg past horizontal), either way;
//! - the knee hyperextending in the knee-free phase (the shank ahead of the thigh by more
//!   than [`KneedWalker::KNEE_TOLERANCE`]: this happens when, right after a heel strike,
//!   the new swing leg's shank would swing forward of its thigh);
//! - a step lasting longer than `max_step_time` (state `step_time`, reset at heel strike).
//!
//! **The passive gait** (thesis 6.1; tests/kneed_walker.rs). With the defaults (Chen 2007
//! table 3.1, slope 0.0504 rad) the step map, sampled just after heel strike, has the
//! fixed point [`KneedWalker::PASSIVE_FIXED_POINT`]: period 0.564328 s, step length
//! 0.472657 m along the slope, speed 0.8376 m/s, multipliers 0.3526 ± 0.5522i and 0.1438
//! (stable). Chen prints `q = [0.1877, -0.2884, -0.2884]`, `q̇ = [-1.1014, -0.0399, -0.0399]`
//! from a fixed-step (1 ms) simulation; the post-strike swing rate is the number most
//! sensitive to when a strike is detected, and taking strikes at the first 1 ms grid
//! point past contact reproduces Chen's value within its step-to-step jitter. The gait
//! is stable for slopes in [0.03179, 0.10621] rad (a saddle-node below, a flip above,
//! followed by a stable period-two gait up to about 0.115 rad).
//!
//! The state is `[q1, q2, q3, q1_dot, q2_dot, q3_dot, x_foot, step_time]`: `x_foot` is
//! the stance foot's distance along the slope, `step_time` the time since the last heel
//! strike. Inputs are the generalised torques `[u1, u2, u3]` on `q1, q2, q3` (a hip
//! torque `τ` between the stance leg and the thigh is `[τ, -τ, 0]`, thesis 6.2.1).

mod info;
pub(crate) use info::{INFO, kneed_cycle_spec, kneed_pushed};

use std::borrow::Cow;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use crate::hybrid::{FlowConstants, GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

/// Parameter table of [`KneedWalker`] (defaults: Chen 2007 table 3.1 and sec. 3.3).
pub const KNEED_WALKER_PARAMS: &[ParamSpec] = &[
    ParamSpec::new("m_h", "kg", 0.5, 1e-3, 100.0, "hip mass (body and hip)"),
    ParamSpec::new("m_t", "kg", 0.5, 1e-6, 100.0, "thigh point mass (each leg)"),
    ParamSpec::new(
        "m_s",
        "kg",
        0.05,
        1e-6,
        100.0,
        "shank point mass (each leg; > 0: without it the knee-free phase is singular)",
    ),
    ParamSpec::new("a1", "m", 0.375, 1e-3, 10.0, "foot to shank mass"),
    ParamSpec::new(
        "b1",
        "m",
        0.125,
        1e-3,
        10.0,
        "shank mass to knee (l_s = a1 + b1)",
    ),
    ParamSpec::new("a2", "m", 0.175, 1e-3, 10.0, "knee to thigh mass"),
    ParamSpec::new(
        "b2",
        "m",
        0.325,
        1e-3,
        10.0,
        "thigh mass to hip (l_t = a2 + b2)",
    ),
    ParamSpec::new(
        "slope",
        "rad",
        0.0504,
        -0.5,
        0.5,
        "slope angle gamma (> 0: downhill)",
    ),
    ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity"),
    ParamSpec::new(
        "alpha_b",
        "1",
        1.0,
        0.5,
        2.0,
        "unbalanced mass ratio: left / right leg mass (thesis 6.2.2; the legs' sum, their \
         thigh/shank ratio and the mass positions kept)",
    ),
    ParamSpec::new(
        "alpha_m",
        "1",
        0.0,
        0.0,
        100.0,
        "mass distribution ratio m_h / m_s (thesis 6.2.2): redistributes the masses keeping \
         their total and m_t / m_s; 0 = the masses as given",
    ),
    ParamSpec::new(
        "alpha_l",
        "1",
        0.0,
        0.0,
        10.0,
        "leg length ratio l_t / l_s (thesis 6.2.2): moves the knee keeping the leg length \
         and where each mass sits along its segment; 0 = the lengths as given",
    ),
];

const KNEE_FREE: Mode = KneedWalker::KNEE_FREE;
const KNEE_LOCKED: Mode = KneedWalker::KNEE_LOCKED;
const KNEE_FREE_RIGHT: Mode = KneedWalker::KNEE_FREE_RIGHT;
const KNEE_LOCKED_RIGHT: Mode = KneedWalker::KNEE_LOCKED_RIGHT;
const KNEE_TOLERANCE: f64 = KneedWalker::KNEE_TOLERANCE;

const FREE_GUARDS: [GuardSpec; 3] = [
    GuardSpec::falling("knee-strike"),
    GuardSpec::falling("foot-strike-bent-knee"),
    GuardSpec::falling("hip-ground"),
];
const LOCKED_GUARDS: [GuardSpec; 2] = [
    GuardSpec::falling("heel-strike"),
    GuardSpec::falling("hip-ground"),
];

/// The kneed walker of thesis fig. 6.2 (see the module docs for the equations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneedWalker {
    /// Hip mass (kg).
    pub m_h: f64,
    /// Thigh mass (kg).
    pub m_t: f64,
    /// Shank mass (kg).
    pub m_s: f64,
    /// Foot to shank mass (m).
    pub a1: f64,
    /// Shank mass to knee (m).
    pub b1: f64,
    /// Knee to thigh mass (m).
    pub a2: f64,
    /// Thigh mass to hip (m).
    pub b2: f64,
    /// Slope γ (rad, > 0 downhill).
    pub slope: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Unbalanced mass ratio `α_b` = left leg mass / right leg mass (thesis 6.2.2); 1: the
    /// legs are equal. `m_t`, `m_s` are the masses of the mean leg (see
    /// [`Self::leg_mass_factors`]).
    pub alpha_b: f64,
    /// A step that lasts longer than this (s) ends the run as a fall; `from_params` sets
    /// it to `30 √(L/g)` (the passive gait's step takes about `1.8 √(L/g)`).
    pub max_step_time: f64,
}

impl Default for KneedWalker {
    fn default() -> Self {
        Self::from_params(&Params::defaults("kneed-walker", KNEED_WALKER_PARAMS))
    }
}

impl KneedWalker {
    /// Mode index of the knee-free swing phase (3 DOF).
    pub const KNEE_FREE: Mode = 0;
    /// Mode index of the knee-locked swing phase (2 DOF, `q3 = q2`).
    pub const KNEE_LOCKED: Mode = 1;
    /// [`Self::KNEE_FREE`] with the right leg in stance (only reached when `α_b ≠ 1`;
    /// modes 0 and 1 then have the left leg in stance).
    pub const KNEE_FREE_RIGHT: Mode = 2;
    /// [`Self::KNEE_LOCKED`] with the right leg in stance (only reached when `α_b ≠ 1`).
    pub const KNEE_LOCKED_RIGHT: Mode = 3;
    /// Guard index of the knee strike in [`Self::KNEE_FREE`].
    pub const KNEE_STRIKE: usize = 0;
    /// Guard index of the heel strike in [`Self::KNEE_LOCKED`] (the Poincaré section of
    /// the gait).
    pub const HEEL_STRIKE: usize = 0;
    /// How far (rad) the shank may pass ahead of the thigh in the knee-free phase before
    /// the run ends with a knee-hyperextension fall.
    pub const KNEE_TOLERANCE: f64 = 1e-6;

    /// Whether `mode` is a knee-locked phase ([`Self::KNEE_LOCKED`] or
    /// [`Self::KNEE_LOCKED_RIGHT`]).
    pub const fn is_knee_locked(mode: Mode) -> bool {
        mode == KNEE_LOCKED || mode == KNEE_LOCKED_RIGHT
    }
    /// Whether the right leg is the stance leg in `mode` (modes 2 and 3).
    pub const fn is_right_stance(mode: Mode) -> bool {
        mode == KNEE_FREE_RIGHT || mode == KNEE_LOCKED_RIGHT
    }
    /// Whether guard `guard` of `mode` is a heel strike (the end of a step).
    pub const fn is_heel_strike(mode: Mode, guard: usize) -> bool {
        Self::is_knee_locked(mode) && guard == Self::HEEL_STRIKE
    }
    /// Whether guard `guard` of `mode` is a knee strike.
    pub const fn is_knee_strike(mode: Mode, guard: usize) -> bool {
        !Self::is_knee_locked(mode) && guard == Self::KNEE_STRIKE
    }

    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        let mut w = Self {
            m_h: p.get("m_h"),
            m_t: p.get("m_t"),
            m_s: p.get("m_s"),
            a1: p.get("a1"),
            b1: p.get("b1"),
            a2: p.get("a2"),
            b2: p.get("b2"),
            slope: p.get("slope"),
            g: p.get("g"),
            alpha_b: p.get("alpha_b"),
            max_step_time: 0.0,
        };
        // The thesis's retargeting ratios, when set, act on the masses and lengths given.
        let alpha_m = p.try_get("alpha_m").unwrap_or(0.0);
        if alpha_m > 0.0 {
            w = crate::models::walker_cpg::with_mass_ratio(&w, alpha_m);
        }
        let alpha_l = p.try_get("alpha_l").unwrap_or(0.0);
        if alpha_l > 0.0 {
            w = crate::models::walker_cpg::with_length_ratio(&w, alpha_l);
        }
        w.max_step_time = 30.0 * (w.leg_length() / w.g).sqrt();
        w
    }

    /// Shank length `l_s = a1 + b1` (m).
    pub fn shank_length(&self) -> f64 {
        self.a1 + self.b1
    }
    /// Thigh length `l_t = a2 + b2` (m).
    pub fn thigh_length(&self) -> f64 {
        self.a2 + self.b2
    }
    /// Leg length `L = l_s + l_t` (m).
    pub fn leg_length(&self) -> f64 {
        self.shank_length() + self.thigh_length()
    }
    /// Total mass `m_h + 2 m_t + 2 m_s` (kg).
    pub fn total_mass(&self) -> f64 {
        self.m_h + 2.0 * (self.m_t + self.m_s)
    }

    /// Mass factors `(k_left, k_right)` of the legs: the left leg's thigh and shank are
    /// `k_left (m_t, m_s)`, the right leg's `k_right (m_t, m_s)`, with
    /// `k_left = 2 α_b / (1 + α_b)`, `k_right = 2 / (1 + α_b)` (so `k_left / k_right = α_b`,
    /// `k_left + k_right = 2`: the total mass is kept); exactly `(1, 1)` when `α_b = 1`.
    pub fn leg_mass_factors(&self) -> (f64, f64) {
        if self.alpha_b == 1.0 {
            (1.0, 1.0)
        } else {
            let r = 2.0 / (1.0 + self.alpha_b);
            (self.alpha_b * r, r)
        }
    }

    /// The thigh and shank masses of the stance and the swing leg in `mode` (modes 0 and 1:
    /// the left leg stands, 2 and 3: the right leg).
    pub fn leg_masses(&self, mode: Mode) -> LegMasses {
        let (left, right) = self.leg_mass_factors();
        let (st, sw) = if Self::is_right_stance(mode) {
            (right, left)
        } else {
            (left, right)
        };
        LegMasses {
            stance_thigh: self.m_t * st,
            stance_shank: self.m_s * st,
            swing_thigh: self.m_t * sw,
            swing_shank: self.m_s * sw,
        }
    }

    /// Coefficients `(k12, k13, k23)` of the off-diagonal mass-matrix entries (they hold
    /// the swing leg's masses only).
    fn ks(&self, m: &LegMasses) -> (f64, f64, f64) {
        let (lt, l) = (self.thigh_length(), self.leg_length());
        let (m_t, m_s) = (m.swing_thigh, m.swing_shank);
        (
            -(m_t * self.b2 + m_s * lt) * l,
            -m_s * self.b1 * l,
            m_s * lt * self.b1,
        )
    }

    fn m11(&self, m: &LegMasses) -> f64 {
        let (ls, l) = (self.shank_length(), self.leg_length());
        m.stance_shank * self.a1 * self.a1
            + m.stance_thigh * (ls + self.a2).powi(2)
            + (self.m_h + m.swing_thigh + m.swing_shank) * l * l
    }

    fn m22(&self, m: &LegMasses) -> f64 {
        let lt = self.thigh_length();
        m.swing_thigh * self.b2 * self.b2 + m.swing_shank * lt * lt
    }

    fn m33(&self, m: &LegMasses) -> f64 {
        m.swing_shank * self.b1 * self.b1
    }

    /// Gravity coefficients: `N = g [-c1 sin q1, c2 sin q2, c3 sin q3]`.
    fn gs(&self, m: &LegMasses) -> (f64, f64, f64) {
        let (ls, lt, l) = (self.shank_length(), self.thigh_length(), self.leg_length());
        (
            m.stance_shank * self.a1
                + m.stance_thigh * (ls + self.a2)
                + (self.m_h + m.swing_thigh + m.swing_shank) * l,
            m.swing_thigh * self.b2 + m.swing_shank * lt,
            m.swing_shank * self.b1,
        )
    }

    /// The knee-free mass matrix `M(q)` with the left leg in stance (modes 0 and 1; for
    /// either leg, [`Self::mass_matrix_in`]).
    pub fn mass_matrix(&self, q: &[f64]) -> Matrix3<f64> {
        self.mass_matrix_in(KNEE_FREE, q)
    }

    /// The knee-free mass matrix `M(q)` with the stance leg of `mode`.
    pub fn mass_matrix_in(&self, mode: Mode, q: &[f64]) -> Matrix3<f64> {
        let legs = self.leg_masses(mode);
        let (k12, k13, k23) = self.ks(&legs);
        let m12 = k12 * (q[0] - q[1]).cos();
        let m13 = k13 * (q[0] - q[2]).cos();
        let m23 = k23 * (q[1] - q[2]).cos();
        Matrix3::new(
            self.m11(&legs),
            m12,
            m13,
            m12,
            self.m22(&legs),
            m23,
            m13,
            m23,
            self.m33(&legs),
        )
    }

    /// The Coriolis and centrifugal vector `C(q, q̇) q̇` (left leg in stance).
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Vector3<f64> {
        self.coriolis_in(KNEE_FREE, q, qd)
    }

    /// The Coriolis and centrifugal vector `C(q, q̇) q̇` with the stance leg of `mode`.
    pub fn coriolis_in(&self, mode: Mode, q: &[f64], qd: &[f64]) -> Vector3<f64> {
        let (k12, k13, k23) = self.ks(&self.leg_masses(mode));
        let s12 = (q[0] - q[1]).sin();
        let s13 = (q[0] - q[2]).sin();
        let s23 = (q[1] - q[2]).sin();
        let (w1, w2, w3) = (qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]);
        Vector3::new(
            k12 * s12 * w2 + k13 * s13 * w3,
            -k12 * s12 * w1 + k23 * s23 * w3,
            -k13 * s13 * w1 - k23 * s23 * w2,
        )
    }

    /// The gravity vector `N(q) = ∂V/∂q` (left leg in stance).
    pub fn gravity(&self, q: &[f64]) -> Vector3<f64> {
        self.gravity_in(KNEE_FREE, q)
    }

    /// The gravity vector `N(q) = ∂V/∂q` with the stance leg of `mode`.
    pub fn gravity_in(&self, mode: Mode, q: &[f64]) -> Vector3<f64> {
        let (c1, c2, c3) = self.gs(&self.leg_masses(mode));
        Vector3::new(
            -c1 * self.g * q[0].sin(),
            c2 * self.g * q[1].sin(),
            c3 * self.g * q[2].sin(),
        )
    }

    /// Potential energy `V(q)` relative to the stance foot (J), left leg in stance.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.potential_energy_in(KNEE_FREE, q)
    }

    /// Potential energy `V(q)` relative to the stance foot (J) with the stance leg of `mode`.
    pub fn potential_energy_in(&self, mode: Mode, q: &[f64]) -> f64 {
        let (c1, c2, c3) = self.gs(&self.leg_masses(mode));
        self.g * (c1 * q[0].cos() - c2 * q[1].cos() - c3 * q[2].cos())
    }

    /// The parameter products of the flow in `mode`. The walker's fields are public and
    /// callers build walkers on the fly, so nothing is cached in `self`: the simulator
    /// forms them once per step through [`HybridSystem::flow_constants`], and a direct
    /// [`HybridSystem::flow`] forms them for its one evaluation.
    #[inline(always)]
    fn coeffs(&self, mode: Mode) -> Coeffs {
        let legs = self.leg_masses(mode);
        let (k12, k13, k23) = self.ks(&legs);
        let (c1, c2, c3) = self.gs(&legs);
        Coeffs {
            k12,
            k13,
            k23,
            m11: self.m11(&legs),
            m22: self.m22(&legs),
            m33: self.m33(&legs),
            g1: c1 * self.g,
            g2: c2 * self.g,
            g3: c3 * self.g,
        }
    }

    /// `q̈` of the knee-free phase: `M(q) q̈ = u - C(q, q̇) q̇ - N(q)` (the flow's hot path;
    /// the public [`Self::mass_matrix`], [`Self::coriolis`] and [`Self::gravity`] give the
    /// same terms one by one). Three `sin_cos` (of `q1, q2, q3`; the differences by the
    /// angle-sum identities) and one division (Cramer's rule on the symmetric `M`).
    #[inline(always)]
    fn qdd_free(k: &Coeffs, q: [f64; 3], qd: [f64; 3], u: [f64; 3]) -> [f64; 3] {
        let ((s1, c1), (s2, c2)) = sin_cos2(q[0], q[1]);
        let (s3, c3) = sin_cos(q[2]);
        let (s12, c12) = (s1 * c2 - c1 * s2, c1 * c2 + s1 * s2);
        let (s13, c13) = (s1 * c3 - c1 * s3, c1 * c3 + s1 * s3);
        let (s23, c23) = (s2 * c3 - c2 * s3, c2 * c3 + s2 * s3);
        let (m12, m13, m23) = (k.k12 * c12, k.k13 * c13, k.k23 * c23);
        let (w1, w2, w3) = (qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]);
        let b1 = u[0] - (k.k12 * s12 * w2 + k.k13 * s13 * w3) + k.g1 * s1;
        let b2 = u[1] - (-k.k12 * s12 * w1 + k.k23 * s23 * w3) - k.g2 * s2;
        let b3 = u[2] - (-k.k13 * s13 * w1 - k.k23 * s23 * w2) - k.g3 * s3;
        // M⁻¹ = adj(M) / det(M), M = [[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]].
        let a11 = k.m22 * k.m33 - m23 * m23;
        let a12 = m13 * m23 - m12 * k.m33;
        let a13 = m12 * m23 - k.m22 * m13;
        let a22 = k.m11 * k.m33 - m13 * m13;
        let a23 = m12 * m13 - k.m11 * m23;
        let a33 = k.m11 * k.m22 - m12 * m12;
        let inv = 1.0 / (k.m11 * a11 + m12 * a12 + m13 * a13);
        [
            (a11 * b1 + a12 * b2 + a13 * b3) * inv,
            (a12 * b1 + a22 * b2 + a23 * b3) * inv,
            (a13 * b1 + a23 * b2 + a33 * b3) * inv,
        ]
    }

    /// `[q̈1, q̈2]` of the knee-locked phase (`q3 = q2`): `(Sᵀ M S) q̈_r = Sᵀ (u - C q̇ - N)`
    /// with `S = [[1,0],[0,1],[0,1]]`; two `sin_cos`, one division.
    #[inline(always)]
    fn qdd_locked(k: &Coeffs, q: [f64; 2], qd: [f64; 2], u: [f64; 3]) -> [f64; 2] {
        let ((s1, c1), (s2, c2)) = sin_cos2(q[0], q[1]);
        // q3 = q2: s13 = s12, c13 = c12, s23 = 0, c23 = 1.
        let (s12, c12) = (s1 * c2 - c1 * s2, c1 * c2 + s1 * s2);
        let (m12, m13) = (k.k12 * c12, k.k13 * c12);
        let (w1, w2) = (qd[0] * qd[0], qd[1] * qd[1]);
        let r1 = u[0] - (k.k12 * s12 * w2 + k.k13 * s12 * w2) + k.g1 * s1;
        let r2 = u[1] + k.k12 * s12 * w1 - k.g2 * s2;
        let r3 = u[2] + k.k13 * s12 * w1 - k.g3 * s2;
        let a11 = k.m11;
        let a12 = m12 + m13;
        let a22 = k.m22 + 2.0 * k.k23 + k.m33;
        let (b1, b2) = (r1, r2 + r3);
        let inv = 1.0 / (a11 * a22 - a12 * a12);
        [(a22 * b1 - a12 * b2) * inv, (a11 * b2 - a12 * b1) * inv]
    }

    /// Generalised accelerations `q̈` in `mode` at state `x` with torques `u` (missing
    /// entries of `u` are zero). In the knee-locked modes, `q̈3 = q̈2` and the locked pair of
    /// coordinates feels `u2 + u3` (the projection `Sᵀ u`).
    pub fn accelerations(&self, mode: Mode, x: &[f64], u: &[f64]) -> Vector3<f64> {
        let a = self.qdd(mode, x, u);
        Vector3::new(a[0], a[1], a[2])
    }

    #[inline(always)]
    fn qdd(&self, mode: Mode, x: &[f64], u: &[f64]) -> [f64; 3] {
        Self::qdd_with(&self.coeffs(mode), mode, x, u)
    }

    #[inline(always)]
    fn qdd_with(k: &Coeffs, mode: Mode, x: &[f64], u: &[f64]) -> [f64; 3] {
        let u = match *u {
            [u1, u2, u3, ..] => [u1, u2, u3],
            _ => {
                let uu = |i: usize| u.get(i).copied().unwrap_or(0.0);
                [uu(0), uu(1), uu(2)]
            }
        };
        // One length check for the six angles and rates read below.
        let x = &x[..6];
        if Self::is_knee_locked(mode) {
            let [r1, r2] = Self::qdd_locked(k, [x[0], x[1]], [x[3], x[4]], u);
            [r1, r2, r2]
        } else {
            Self::qdd_free(k, [x[0], x[1], x[2]], [x[3], x[4], x[5]], u)
        }
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` (with `q̇3⁺ = q̇2⁺`) just after a knee strike from the
    /// knee-free state `(q, qd)`, left leg in stance (for either leg,
    /// [`Self::knee_strike_velocities_in`]).
    pub fn knee_strike_velocities(&self, q: &[f64], qd: &[f64]) -> [f64; 2] {
        self.knee_strike_velocities_in(KNEE_FREE, q, qd)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` (with `q̇3⁺ = q̇2⁺`) just after a knee strike from the
    /// knee-free state `(q, qd)` with the stance leg of `mode`: the momenta `Sᵀ M(q) q̇⁻`
    /// before, `Sᵀ M S q̇_r⁺` after with the knee straight (`q3 = q2`, which it is to the
    /// event tolerance). The legs do not swap, so both sides have the same mass layout.
    pub fn knee_strike_velocities_in(&self, mode: Mode, q: &[f64], qd: &[f64]) -> [f64; 2] {
        let p = self.mass_matrix_in(mode, q) * Vector3::new(qd[0], qd[1], qd[2]);
        let m = self.mass_matrix_in(mode, &[q[0], q[1], q[1]]);
        let a = Matrix2::new(
            m[(0, 0)],
            m[(0, 1)] + m[(0, 2)],
            m[(0, 1)] + m[(0, 2)],
            m[(1, 1)] + 2.0 * m[(1, 2)] + m[(2, 2)],
        );
        let b = Vector2::new(p[0], p[1] + p[2]);
        let v = solve2(&a, &b);
        [v[0], v[1]]
    }

    /// The heel-strike matrices `(J⁻, J⁺)` at the pre-impact angles `(q1, q2)`, left leg in
    /// stance before the strike (for either leg, [`Self::heel_strike_matrices_in`]).
    pub fn heel_strike_matrices(&self, q1: f64, q2: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        self.heel_strike_matrices_in(KNEE_LOCKED, q1, q2)
    }

    /// The heel-strike matrices `(J⁻, J⁺)` at the pre-impact angles `(q1, q2)` with the
    /// stance leg of `mode` before the strike: `J⁻` with the pre-impact mass layout (the
    /// stance leg's masses on the old stance leg), `J⁺` with the post-impact one (the legs
    /// swapped: the old swing leg stands).
    pub fn heel_strike_matrices_in(
        &self,
        mode: Mode,
        q1: f64,
        q2: f64,
    ) -> (Matrix2<f64>, Matrix2<f64>) {
        let (ls, lt, l) = (self.shank_length(), self.thigh_length(), self.leg_length());
        let legs = self.leg_masses(mode);
        let (t1, s1) = (legs.stance_thigh, legs.stance_shank);
        let (t2, s2) = (legs.swing_thigh, legs.swing_shank);
        let c = (q1 - q2).cos();
        // α1 (α2): the old stance (swing) leg's masses times their distances from the foot
        // and from the hip (the old stance leg's in row 2 and column 1, the old swing
        // leg's in column 2; equal when the legs are).
        let alpha1 = -s1 * self.a1 * (lt + self.b1) - t1 * self.b2 * (ls + self.a2);
        let alpha2 = -s2 * self.a1 * (lt + self.b1) - t2 * self.b2 * (ls + self.a2);
        let j_minus = Matrix2::new(
            alpha1 + (self.m_h * l + (t1 + t2) * (ls + self.a2) + (s1 + s2) * self.a1) * l * c,
            alpha2,
            alpha1,
            0.0,
        );
        // After: the knee-locked mass matrix with the legs swapped.
        let after = LegMasses {
            stance_thigh: t2,
            stance_shank: s2,
            swing_thigh: t1,
            swing_shank: s1,
        };
        let m12 = -(t1 * self.b2 + s1 * (lt + self.b1)) * l * c;
        let m22 = t1 * self.b2 * self.b2 + s1 * (lt + self.b1).powi(2);
        let j_plus = Matrix2::new(self.m11(&after) + m12, m12 + m22, m12, m22);
        (j_minus, j_plus)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` in the new coordinates (`q̇3⁺ = q̇2⁺`) just after a heel
    /// strike at the knee-locked state `(q1, q2, q̇1, q̇2)`, left leg in stance before it.
    pub fn heel_strike_velocities(&self, q1: f64, q2: f64, qd1: f64, qd2: f64) -> [f64; 2] {
        self.heel_strike_velocities_in(KNEE_LOCKED, q1, q2, qd1, qd2)
    }

    /// Velocities `[q̇1⁺, q̇2⁺]` in the new coordinates just after a heel strike at the
    /// knee-locked state `(q1, q2, q̇1, q̇2)` with the stance leg of `mode` before it.
    pub fn heel_strike_velocities_in(
        &self,
        mode: Mode,
        q1: f64,
        q2: f64,
        qd1: f64,
        qd2: f64,
    ) -> [f64; 2] {
        let (jm, jp) = self.heel_strike_matrices_in(mode, q1, q2);
        let v = solve2(&jp, &(jm * Vector2::new(qd1, qd2)));
        [v[0], v[1]]
    }

    /// Swing foot relative to the stance foot, `(s, h)`: distance ahead along the slope
    /// and height above it (m). In the knee-locked modes the shank angle is `q2`.
    pub fn swing_foot(&self, mode: Mode, x: &[f64]) -> (f64, f64) {
        // Each segment's vector turned into the slope's frame: a segment at angle θ from
        // the vertical is at θ + γ from the slope's normal (three `sin_cos`, two when the
        // knee is locked, instead of rotating the world-frame vector).
        let (l, lt, ls) = (self.leg_length(), self.thigh_length(), self.shank_length());
        let ((s1, c1), (s2, c2)) = sin_cos2(x[0] + self.slope, x[1] + self.slope);
        let (s3, c3) = if Self::is_knee_locked(mode) {
            (s2, c2)
        } else {
            sin_cos(x[2] + self.slope)
        };
        (-l * s1 + lt * s2 + ls * s3, l * c1 - lt * c2 - ls * c3)
    }

    /// Hip height above the slope divided by `L`: `cos(q1 + γ)`.
    pub fn hip_height(&self, x: &[f64]) -> f64 {
        sin_cos(x[0] + self.slope).1
    }

    /// The state just after a heel strike (knee straight, feet on the slope): the stance
    /// leg at `q1`, the swing leg at `q2 = q3 = -2γ - q1`, rates `q̇1`, `q̇2 = q̇3 = swing_dot`.
    pub fn post_heel_strike_state(&self, q1: f64, q1_dot: f64, swing_dot: f64) -> [f64; 8] {
        let q2 = -2.0 * self.slope - q1;
        [q1, q2, q2, q1_dot, swing_dot, swing_dot, 0.0, 0.0]
    }

    /// Chen 2007's printed fixed point just after heel strike (sec. 3.3, slope 0.0504 rad,
    /// default parameters): `q = [0.1877, -0.2884, -0.2884]`, `q̇ = [-1.1014, -0.0399, -0.0399]`.
    pub const CHEN_FIXED_POINT: [f64; 6] = [0.1877, -0.2884, -0.2884, -1.1014, -0.0399, -0.0399];

    /// moit's fixed point of the step map for the default parameters (slope 0.0504 rad),
    /// just after heel strike, `[q1, q2, q3, q̇1, q̇2, q̇3]`: period 0.564328 s, step
    /// length 0.472657 m, multipliers 0.3526 ± 0.5522i and 0.1438 (tests/kneed_walker.rs).
    pub const PASSIVE_FIXED_POINT: [f64; 6] = [
        0.188_185_460_253,
        -0.288_985_460_253,
        -0.288_985_460_253,
        -1.109_587_331_177,
        -0.057_148_106_338,
        -0.057_148_106_338,
    ];

    /// A sensible initial `(mode, state)`: the passive gait's fixed point just after heel
    /// strike (the stance angle and rates kept, the swing leg placed on the current slope).
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let c = Self::PASSIVE_FIXED_POINT;
        (
            KNEE_FREE,
            self.post_heel_strike_state(c[0], c[3], c[4]).to_vec(),
        )
    }

    /// The step-to-step map: from just after a heel strike (`base`, knee-free mode) to
    /// just after the next one, acting on the six angles and rates (`x_foot` and
    /// `step_time` are neutral and left out). Its image lies on the section
    /// `q1 + q2 = -2γ, q3 = q2, q̇3 = q̇2`, so three of its six multipliers vanish and the
    /// other three are those of the gait. With `α_b ≠ 1` the image is a state with the
    /// other leg in stance ([`Self::KNEE_FREE_RIGHT`]), so iterating this map is not the
    /// gait: use [`Self::two_step_map`].
    pub fn step_map(
        &self,
        base: &[f64],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<&Self>, crate::analysis::AnalysisError> {
        crate::analysis::PoincareMap::new(
            self,
            crate::analysis::Section::Event {
                mode: Self::KNEE_LOCKED,
                guard: Self::HEEL_STRIKE,
            },
            Self::KNEE_FREE,
            base,
            &[0, 1, 2, 3, 4, 5],
            options,
        )
    }

    /// The two-step map: from just after a heel strike with the left leg in stance (`base`,
    /// [`Self::KNEE_FREE`]) to just after the second heel strike, when the left leg stands
    /// again, on the same six coordinates as [`Self::step_map`]. Its fixed points are the
    /// period-two gaits of the unbalanced walker (`α_b ≠ 1`: the section is the heel
    /// strike in [`Self::KNEE_LOCKED_RIGHT`]); with equal legs it is the step map applied
    /// twice.
    pub fn two_step_map(
        &self,
        base: &[f64],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<&Self>, crate::analysis::AnalysisError> {
        Self::two_step_map_of(self, self.alpha_b, base, &[0, 1, 2, 3, 4, 5], options)
    }

    /// [`Self::two_step_map`] of a system built on a kneed walker with ratio `alpha_b`
    /// (the walker itself, the entrained walker), acting on `free`.
    pub(crate) fn two_step_map_of<S: HybridSystem>(
        system: S,
        alpha_b: f64,
        base: &[f64],
        free: &[usize],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<S>, crate::analysis::AnalysisError> {
        let (mode, returns) = if alpha_b == 1.0 {
            (Self::KNEE_LOCKED, 2)
        } else {
            (Self::KNEE_LOCKED_RIGHT, 1)
        };
        let mut map = crate::analysis::PoincareMap::new(
            system,
            crate::analysis::Section::Event {
                mode,
                guard: Self::HEEL_STRIKE,
            },
            Self::KNEE_FREE,
            base,
            free,
            options,
        )?;
        map.returns = returns;
        Ok(map)
    }

    /// Check that `(mode, x)` is a valid initial state (for `Model::check_state`).
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), crate::Error> {
        if x.len() != 8 {
            return Err(crate::Error::Dimension {
                field: "initial".into(),
                expected: 8,
                got: x.len(),
            });
        }
        // The hip-ground guard's range (not `cos(q1 + γ) > 0`, which a stance angle wound
        // by a full turn also passes and the guard could then never fire).
        if (x[0] + self.slope).abs() >= std::f64::consts::FRAC_PI_2 || x[0].is_nan() {
            return Err(crate::Error::OutOfRange {
                field: "initial.q1".into(),
                value: x[0],
                range: format!(
                    "(-pi/2 - slope, pi/2 - slope) = ({:.6}, {:.6}) rad (hip above the slope)",
                    -std::f64::consts::FRAC_PI_2 - self.slope,
                    std::f64::consts::FRAC_PI_2 - self.slope
                ),
            });
        }
        match mode {
            KNEE_FREE | KNEE_FREE_RIGHT if x[2] - x[1] > KNEE_TOLERANCE => {
                Err(crate::Error::OutOfRange {
                    field: "initial.q3".into(),
                    value: x[2],
                    range: format!("(-inf, q2 = {}] rad (the knee cannot hyperextend)", x[1]),
                })
            }
            KNEE_LOCKED | KNEE_LOCKED_RIGHT if x[2] != x[1] || x[5] != x[4] => {
                Err(crate::Error::Invalid {
                    field: "initial.q3".into(),
                    message: "in the knee-locked mode q3 = q2 and q3_dot = q2_dot".into(),
                })
            }
            KNEE_FREE | KNEE_LOCKED | KNEE_FREE_RIGHT | KNEE_LOCKED_RIGHT => Ok(()),
            _ => Err(crate::Error::OutOfRange {
                field: "mode".into(),
                value: mode as f64,
                range: "[0, 3]".into(),
            }),
        }
    }

    /// Pairs `(q, q̇)` for phase portraits: stance, thigh, shank.
    pub fn phase_pairs(&self) -> Vec<(usize, usize)> {
        vec![(0, 3), (1, 4), (2, 5)]
    }

    /// The configuration in world coordinates (Y up): the slope, the stance leg, the
    /// swing thigh and shank, the point masses (with unequal legs, each leg's discs scaled
    /// by the cube root of its mass factor, so the heavier leg is seen in either stance);
    /// the focus is the hip.
    pub fn draw_at(&self, mode: Mode, x: &[f64]) -> Drawing {
        let mut d = Drawing::default();
        let (sg, cg) = self.slope.sin_cos();
        let (l, lt, ls) = (self.leg_length(), self.thigh_length(), self.shank_length());
        let q3 = if Self::is_knee_locked(mode) {
            x[1]
        } else {
            x[2]
        };
        let foot = (x[6] * cg, -x[6] * sg);
        d.line(
            v2(foot.0 - 4.0 * l * cg, foot.1 + 4.0 * l * sg),
            v2(foot.0 + 6.0 * l * cg, foot.1 - 6.0 * l * sg),
            Role::Ground,
        );
        let up = |th: f64, r: f64, from: (f64, f64)| (from.0 - r * th.sin(), from.1 + r * th.cos());
        let down =
            |th: f64, r: f64, from: (f64, f64)| (from.0 + r * th.sin(), from.1 - r * th.cos());
        let stance_knee = up(x[0], ls, foot);
        let hip = up(x[0], l, foot);
        let knee = down(x[1], lt, hip);
        let swing_foot = down(q3, ls, knee);
        let p = |a: (f64, f64)| v2(a.0, a.1);
        d.line(p(foot), p(stance_knee), Role::Stance);
        d.line(p(stance_knee), p(hip), Role::Stance);
        d.line(p(hip), p(knee), Role::Swing);
        d.line(p(knee), p(swing_foot), Role::Swing);
        let r = (0.04 * l) as f32;
        let (left, right) = self.leg_mass_factors();
        let (st, sw) = if Self::is_right_stance(mode) {
            (right, left)
        } else {
            (left, right)
        };
        let (rs, rw) = (r * st.cbrt() as f32, r * sw.cbrt() as f32);
        d.disc(p(hip), 1.5 * r, Role::Body);
        d.disc(p(up(x[0], self.a1, foot)), 0.5 * rs, Role::Stance);
        d.disc(p(up(x[0], ls + self.a2, foot)), 0.7 * rs, Role::Stance);
        d.disc(p(down(x[1], self.b2, hip)), 0.7 * rw, Role::Swing);
        d.disc(p(down(q3, self.b1, knee)), 0.5 * rw, Role::Swing);
        d.focus = p(hip);
        d
    }
}

/// Thigh and shank point masses of the stance and the swing leg in one mode
/// ([`KneedWalker::leg_masses`]), kg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegMasses {
    /// Stance leg's thigh mass.
    pub stance_thigh: f64,
    /// Stance leg's shank mass.
    pub stance_shank: f64,
    /// Swing leg's thigh mass.
    pub swing_thigh: f64,
    /// Swing leg's shank mass.
    pub swing_shank: f64,
}

/// Parameter products of the flow (see [`KneedWalker::coeffs`]): the mass-matrix
/// coefficients and `g_i = c_i g` of `N = [-g1 sin q1, g2 sin q2, g3 sin q3]`.
#[derive(Clone, Copy)]
struct Coeffs {
    k12: f64,
    k13: f64,
    k23: f64,
    m11: f64,
    m22: f64,
    m33: f64,
    g1: f64,
    g2: f64,
    g3: f64,
}

impl Coeffs {
    fn pack(&self) -> FlowConstants {
        let mut k = FlowConstants::default();
        k.0[..9].copy_from_slice(&[
            self.k12, self.k13, self.k23, self.m11, self.m22, self.m33, self.g1, self.g2, self.g3,
        ]);
        k
    }
    #[inline(always)]
    fn unpack(k: &FlowConstants) -> Self {
        let [k12, k13, k23, m11, m22, m33, g1, g2, g3, ..] = k.0;
        Self {
            k12,
            k13,
            k23,
            m11,
            m22,
            m33,
            g1,
            g2,
            g3,
        }
    }
}

/// fdlibm's `__kernel_sin` / `__kernel_cos` minimax coefficients on [-π/4, π/4], with
/// fdlibm's digits (which say more than an f64 holds).
#[allow(clippy::excessive_precision)]
mod fdlibm {
    pub(super) const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    pub(super) const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    pub(super) const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    pub(super) const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    pub(super) const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    pub(super) const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    pub(super) const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    pub(super) const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    pub(super) const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    pub(super) const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    pub(super) const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    pub(super) const C6: f64 = -1.135_964_755_778_819_482_65e-11;
}
use fdlibm::*;

/// `(sin x, cos x)`: inlined fdlibm kernels for `|x| ≤ π/4` (under 1 ulp; the walker's
/// angles and the slope lie there in any gait), `f64::sin_cos` elsewhere (and for NaN).
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        let z = x * x;
        let w = z * z;
        let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
        let s = x + z * x * (S1 + z * r);
        let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        let hz = 0.5 * z;
        let one_minus_hz = 1.0 - hz;
        let c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * r);
        (s, c)
    } else {
        sin_cos_std(x)
    }
}

use crate::lanes::F2;

/// [`sin_cos`] of two angles at once: the same kernels in two lanes (about half the
/// instructions of two calls), bit-identical to two calls.
#[inline(always)]
fn sin_cos2(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    use std::f64::consts::FRAC_PI_4;
    if a.abs() <= FRAC_PI_4 && b.abs() <= FRAC_PI_4 {
        let c = F2::splat;
        let x = F2([a, b]);
        let z = x * x;
        let w = z * z;
        let r = c(S2) + z * (c(S3) + z * c(S4)) + z * w * (c(S5) + z * c(S6));
        let s = x + z * x * (c(S1) + z * r);
        let r = z * (c(C1) + z * (c(C2) + z * c(C3))) + w * w * (c(C4) + z * (c(C5) + z * c(C6)));
        let hz = c(0.5) * z;
        let one_minus_hz = c(1.0) - hz;
        let co = one_minus_hz + (((c(1.0) - one_minus_hz) - hz) + z * r);
        ((s.0[0], co.0[0]), (s.0[1], co.0[1]))
    } else {
        (sin_cos(a), sin_cos(b))
    }
}

/// The general case of [`sin_cos`], out of line: a call in the inlined fast path would
/// make the flow keep its live values on the stack around it.
#[cold]
#[inline(never)]
fn sin_cos_std(x: f64) -> (f64, f64) {
    x.sin_cos()
}

fn solve2(a: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    Vector2::new(
        (a[(1, 1)] * b[0] - a[(0, 1)] * b[1]) / det,
        (a[(0, 0)] * b[1] - a[(1, 0)] * b[0]) / det,
    )
}

impl HybridSystem for KneedWalker {
    fn dim(&self) -> usize {
        8
    }
    fn input_dim(&self) -> usize {
        3
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        [
            "q1",
            "q2",
            "q3",
            "q1_dot",
            "q2_dot",
            "q3_dot",
            "x_foot",
            "step_time",
        ][i]
            .into()
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["u1", "u2", "u3"][i].into()
    }
    fn mode_count(&self) -> usize {
        4
    }
    fn mode_name(&self, mode: Mode) -> Cow<'static, str> {
        match mode {
            KNEE_LOCKED => "knee-locked",
            KNEE_FREE_RIGHT => "knee-free-right",
            KNEE_LOCKED_RIGHT => "knee-locked-right",
            _ => "knee-free",
        }
        .into()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.flow_prepared(mode, &self.flow_constants(mode), t, x, u, dx)
    }
    fn flow_constants(&self, mode: Mode) -> FlowConstants {
        self.coeffs(mode).pack()
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        _t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        // A wrapper that forwards `flow_prepared` but not `flow_constants` would hand over
        // the default (zero) constants: m11 is positive for every walker.
        debug_assert!(
            k.0[3] > 0.0,
            "kneed walker: flow_prepared without its flow_constants"
        );
        let a = Self::qdd_with(&Coeffs::unpack(k), mode, x, u);
        // One length check each instead of one per component.
        let (x, dx) = (&x[..6], &mut dx[..8]);
        dx[0] = x[3];
        dx[1] = x[4];
        dx[2] = if Self::is_knee_locked(mode) {
            x[4]
        } else {
            x[5]
        };
        dx[3] = a[0];
        dx[4] = a[1];
        dx[5] = a[2];
        dx[6] = 0.0;
        dx[7] = 1.0;
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        if Self::is_knee_locked(mode) {
            &LOCKED_GUARDS
        } else {
            &FREE_GUARDS
        }
    }
    fn guard(&self, mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => x[1] - x[2],
            (false, 1) | (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                h.max(-s)
            }
            // The hip reaches the slope when the stance leg, at q1 + γ from the slope's
            // normal, passes horizontal: π/2 - |q1 + γ| has the sign of the hip height
            // cos(q1 + γ) (and the same zero) wherever a gait can be, without a cosine.
            _ => std::f64::consts::FRAC_PI_2 - (x[0] + self.slope).abs(),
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
        xp.copy_from_slice(x);
        let right = Self::is_right_stance(mode);
        match (Self::is_knee_locked(mode), index) {
            (false, 0) => {
                let v = self.knee_strike_velocities_in(mode, &x[0..3], &x[3..6]);
                xp[2] = x[1];
                xp[3] = v[0];
                xp[4] = v[1];
                xp[5] = v[1];
                Jump::To(if right {
                    KNEE_LOCKED_RIGHT
                } else {
                    KNEE_LOCKED
                })
            }
            (false, 1) => Jump::Terminal(Termination::fall(
                "the swing foot struck the ground before the knee locked",
            )),
            (true, 0) => {
                let (s, h) = self.swing_foot(mode, x);
                let tol = 1e-9 * self.leg_length();
                if h < -tol || s <= tol {
                    return Jump::Terminal(Termination::fall(
                        "the swing foot passed under the stance foot (scuffing)",
                    ));
                }
                let v = self.heel_strike_velocities_in(mode, x[0], x[1], x[3], x[4]);
                xp[0] = x[1];
                xp[1] = x[0];
                xp[2] = x[0];
                xp[3] = v[0];
                xp[4] = v[1];
                xp[5] = v[1];
                xp[6] = x[6] + s;
                xp[7] = 0.0;
                // The other leg stands now; with equal legs which one is not tracked.
                Jump::To(if right || self.alpha_b == 1.0 {
                    KNEE_FREE
                } else {
                    KNEE_FREE_RIGHT
                })
            }
            _ => Jump::Terminal(Termination::fall("the hip hit the ground")),
        }
    }
    fn check(&self, mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        if !Self::is_knee_locked(mode) && x[2] - x[1] > KNEE_TOLERANCE {
            return Some(Termination::fall("the knee hyperextended"));
        }
        if x[7] > self.max_step_time {
            return Some(Termination::fall(format!(
                "the step did not end within {:.3} s",
                self.max_step_time
            )));
        }
        None
    }
}

/// `M(q) q̈ + C q̇ + ∇V(q) = u` on `q = [q1, q2, q3]`; every coordinate is actuated.
impl crate::actions::Mechanical for KneedWalker {
    fn dof(&self) -> usize {
        3
    }
    fn potential(&self, mode: Mode, q: &[f64]) -> f64 {
        self.potential_energy_in(mode, q)
    }
    fn potential_gradient(&self, mode: Mode, q: &[f64], out: &mut [f64]) {
        let n = self.gravity_in(mode, q);
        out[..3].copy_from_slice(n.as_slice());
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < 3).then_some(k)
    }
}

impl Invariants for KneedWalker {
    /// `½ q̇ᵀ M q̇ + V(q) - M_tot g x_foot sin γ` (J): constant in the passive swing
    /// phases, dropping at the strikes.
    fn energy(&self, mode: Mode, x: &[f64]) -> f64 {
        let (q, qd) = if Self::is_knee_locked(mode) {
            ([x[0], x[1], x[1]], [x[3], x[4], x[4]])
        } else {
            ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
        };
        let v = Vector3::from(qd);
        0.5 * v.dot(&(self.mass_matrix_in(mode, &q) * v)) + self.potential_energy_in(mode, &q)
            - self.total_mass() * self.g * x[6] * self.slope.sin()
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn inlined_sin_cos_is_within_an_ulp_of_std() {
        let n = 200_000;
        let (mut worst_s, mut worst_c) = (0.0f64, 0.0f64);
        for i in 0..=n {
            let x = std::f64::consts::FRAC_PI_4 * (2.0 * i as f64 / n as f64 - 1.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst_s =
                worst_s.max((s - s0).abs() / (f64::EPSILON * s0.abs().max(f64::MIN_POSITIVE)));
            worst_c = worst_c.max((c - c0).abs() / (f64::EPSILON * c0.abs()));
        }
        // Both are faithfully rounded: they differ by at most one ulp (2 ε relative).
        assert!(worst_s <= 2.0 && worst_c <= 2.0, "{worst_s} {worst_c}");
        for x in [0.0, -0.0, 1e-300, -1e-8, 0.785, 0.786, 1.0, -3.0, 100.0] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.sin().abs(),
                "sin {x}"
            );
            assert!(
                (c - x.cos()).abs() <= 2.0 * f64::EPSILON * x.cos().abs(),
                "cos {x}"
            );
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn two_lane_sin_cos_is_two_calls_bit_for_bit() {
        let xs = [
            0.0, -0.0, 1e-300, -1e-8, 0.3, -0.6, 0.785, 0.786, 1.0, -3.0, 100.0,
        ];
        for &a in &xs {
            for &b in &xs {
                let ((sa, ca), (sb, cb)) = super::sin_cos2(a, b);
                let bits = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
                assert_eq!(
                    (bits((sa, ca)), bits((sb, cb))),
                    (bits(sin_cos(a)), bits(sin_cos(b)))
                );
            }
        }
        for i in 0..=10_000 {
            let a = std::f64::consts::FRAC_PI_4 * (2.0 * i as f64 / 10_000.0 - 1.0);
            let b = -0.37 * a + 0.1;
            let ((sa, ca), (sb, cb)) = super::sin_cos2(a, b);
            assert_eq!(
                [sa, ca, sb, cb].map(f64::to_bits),
                [sin_cos(a).0, sin_cos(a).1, sin_cos(b).0, sin_cos(b).1].map(f64::to_bits)
            );
        }
        let ((s, _), (_, c)) = super::sin_cos2(f64::NAN, 0.1);
        assert!(s.is_nan() && !c.is_nan());
    }
}
