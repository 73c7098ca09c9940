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

mod draw;
mod dynamics;
mod impacts;
mod maps;
mod ratios;
mod system;

use crate::hybrid::Mode;
use crate::params::{ParamSpec, Params};

/// Parameter table of [`KneedWalker`] (defaults: Chen 2007 table 3.1 and sec. 3.3).
pub const KNEED_WALKER_PARAMS: &[ParamSpec] = &[
    KW_M_H, KW_M_T, KW_M_S, KW_A1, KW_B1, KW_A2, KW_B2, KW_SLOPE, KW_G, KW_ALPHA_B, KW_ALPHA_M,
    KW_ALPHA_L,
];

/// `m_h` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_M_H: ParamSpec =
    ParamSpec::new("m_h", "kg", 0.5, 1e-3, 100.0, "hip mass (body and hip)");
/// `m_t` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_M_T: ParamSpec =
    ParamSpec::new("m_t", "kg", 0.5, 1e-6, 100.0, "thigh point mass (each leg)");
/// `m_s` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_M_S: ParamSpec = ParamSpec::new(
    "m_s",
    "kg",
    0.05,
    1e-6,
    100.0,
    "shank point mass (each leg; > 0: without it the knee-free phase is singular)",
);
/// `a1` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_A1: ParamSpec = ParamSpec::new("a1", "m", 0.375, 1e-3, 10.0, "foot to shank mass");
/// `b1` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_B1: ParamSpec = ParamSpec::new(
    "b1",
    "m",
    0.125,
    1e-3,
    10.0,
    "shank mass to knee (l_s = a1 + b1)",
);
/// `a2` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_A2: ParamSpec = ParamSpec::new("a2", "m", 0.175, 1e-3, 10.0, "knee to thigh mass");
/// `b2` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_B2: ParamSpec = ParamSpec::new(
    "b2",
    "m",
    0.325,
    1e-3,
    10.0,
    "thigh mass to hip (l_t = a2 + b2)",
);
/// `slope` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_SLOPE: ParamSpec = ParamSpec::new(
    "slope",
    "rad",
    0.0504,
    -0.5,
    0.5,
    "slope angle gamma (> 0: downhill)",
);
/// `g` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_G: ParamSpec = ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity");
/// `alpha_b` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_ALPHA_B: ParamSpec = ParamSpec::new(
    "alpha_b",
    "1",
    1.0,
    0.5,
    2.0,
    "unbalanced mass ratio: left / right leg mass (thesis 6.2.2; the legs' sum, their \
         thigh/shank ratio and the mass positions kept)",
);
/// `alpha_m` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_ALPHA_M: ParamSpec = ParamSpec::new(
    "alpha_m",
    "1",
    0.0,
    0.0,
    100.0,
    "mass distribution ratio m_h / m_s (thesis 6.2.2): redistributes the masses keeping \
         their total and m_t / m_s; 0 = the masses as given",
);
/// `alpha_l` of [`KNEED_WALKER_PARAMS`] (named so that coupled models take it by name).
pub const KW_ALPHA_L: ParamSpec = ParamSpec::new(
    "alpha_l",
    "1",
    0.0,
    0.0,
    10.0,
    "leg length ratio l_t / l_s (thesis 6.2.2): moves the knee keeping the leg length \
         and where each mass sits along its segment; 0 = the lengths as given",
);

const KNEE_FREE: Mode = KneedWalker::KNEE_FREE;
const KNEE_LOCKED: Mode = KneedWalker::KNEE_LOCKED;
const KNEE_FREE_RIGHT: Mode = KneedWalker::KNEE_FREE_RIGHT;
const KNEE_LOCKED_RIGHT: Mode = KneedWalker::KNEE_LOCKED_RIGHT;
const KNEE_TOLERANCE: f64 = KneedWalker::KNEE_TOLERANCE;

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
            w = w.with_mass_ratio(alpha_m);
        }
        let alpha_l = p.try_get("alpha_l").unwrap_or(0.0);
        if alpha_l > 0.0 {
            w = w.with_length_ratio(alpha_l);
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
