//! The kneed walker with a torso and arms (thesis 8.3.1, eq. 8.3-8.4; SPEC §3.3).
//!
//! The [`KneedWalker`]'s legs with an upper body on the hip: a torso, a point mass
//! `m_tor` at `l_tor` above the hip at the angle `q_t` from the vertical, and two arms,
//! passive pendulums hanging from a shoulder `l_sh` along the torso, each a point mass
//! `m_arm` at `l_arm` from the shoulder at the angles `q_a`, `q_b` from the vertical. All
//! of it is one point-mass chain, derived together (the arms are coupled exactly, not
//! treated as the thesis's perturbation):
//!
//! ```text
//!   stance foot F, e(θ) = (−sin θ, cos θ); every point mass is F + Σ_j c_j e(q_j):
//!     hip H = F + L e(q1)          torso T = H + l_tor e(q_t)
//!     shoulder S = H + l_sh e(q_t) arm A = S − l_arm e(q_a),  arm B = S − l_arm e(q_b)
//!     the legs' masses as in the kneed walker (swing thigh H − b2 e(q2), ...)
//!   so  M_ij = K_ij cos(q_i − q_j),  (C q̇)_i = Σ_j K_ij sin(q_i − q_j) q̇_j²,
//!       N_i = −g G_i sin q_i,  with K_ij = Σ m c_i c_j,  G_i = Σ m c_i.
//!   The stance row (i = 1) gets m_tor l_tor L cos(q1 − q_t) q̈_t + m_tor l_tor L
//!   sin(q1 − q_t) q̇_t² (thesis eq. 8.3), and the torso row reads
//!     m l² q̈_t = u_t + m l (g sin q_t − L cos(q1 − q_t) q̈1 + L sin(q1 − q_t) q̇1²)
//!   (the centripetal sign is + : the thesis's eq. 8.4 prints −, a typo; see the spec).
//!   Control (thesis l.2490): u_t = −k_tor m_tor l_tor g sin q_t − d_tor q̇_t;
//!   torso_reaction = stance: +u_t on q_t and −u_t on q1 (a hip torque between the torso
//!   and the stance leg), none: +u_t on q_t only (the thesis's literal form).
//!   Shoulder dampers: −d_arm (q̇_a − q̇_t) on q_a and its reaction on q_t.
//! ```
//!
//! **The thesis's gaps, made explicit** (checked by `tools/kneed_walker_torso.py` with
//! sympy, and by tests/thesis_8_3_torso.rs):
//! - eq. 8.3 holds only if `M`, `C`, `N` and the strikes carry `m_tor` (and the arms) in
//!   the hip mass: `M11`, `N1` grow by `(m_tor + 2 m_arm) L²`, `(m_tor + 2 m_arm) L`;
//! - eq. 8.4's centripetal term has the sign above (the thesis's own antisymmetry of `C`);
//! - strikes: at the knee strike `Sᵀ M q̇` is continuous (whole-body momentum about the
//!   stance foot, the swing leg's about the hip, the torso's and arms' about the hip, each
//!   arm's about the shoulder). At the heel strike the impulse acts at the new foot only
//!   (extended coordinates with the old foot free): the whole body's angular momentum
//!   about the new contact is kept, the old stance leg's about the hip, the upper body's
//!   about the hip and each arm's about its shoulder. For the torso alone this is
//!   `l q̇_t + L q̇1 cos(q1 − q_t)` continuous with `q1` the stance leg before and after.
//!
//! **Modes** as the kneed walker's with equal legs: [`KneedWalkerTorso::KNEE_FREE`] (0)
//! and [`KneedWalkerTorso::KNEE_LOCKED`] (1, `q3 = q2`). `torso_clamp = clamped` freezes
//! the upper body at its initial angles (the limit `k_tor → ∞` with the arms held too):
//! its masses then ride on the hip and the gait is the kneed walker's with
//! `m_h + m_tor + 2 m_arm`.
//!
//! **Falls**: the kneed walker's, and the torso past horizontal (`|q_t| > π/2`), a
//! [`Termination::fall`] whose reason starts with `torso`.
//!
//! The state is `[q1, q2, q3, q_t, q_a, q_b, q̇1, q̇2, q̇3, q̇_t, q̇_a, q̇_b, x_foot,
//! step_time]`; inputs are generalised torques on the six angles (a hip torque `τ` is
//! `[τ, −τ, 0, 0, 0, 0]`, as for the kneed walker).
//!
//! [`Termination::fall`]: crate::hybrid::Termination::fall
//!
//! ```
//! use moit_core::models::{KneedWalkerTorso, ModelKind};
//! let kind = ModelKind::from_name("kneed-walker-torso").unwrap();
//! let mut p = kind.default_params();
//! p.set("k_tor", -1.0).unwrap_err(); // the table's range: k_tor >= 0
//! p.set("l_tor", 1.5).unwrap();
//! let e = kind.build(&p).err().unwrap().to_string();
//! assert!(e.contains("params.l_tor"), "{e}");
//! let w = KneedWalkerTorso::default();
//! assert_eq!(w.total_mass(), w.legs.total_mass() + w.m_tor + 2.0 * w.m_arm);
//! ```

mod chain;
mod cpg;
mod draw;
pub mod gait;
mod impacts;
mod info;
pub mod invariants;
mod params;
mod staggered;
mod system;

pub use chain::{Part, PointMass};
pub use cpg::{KNEED_WALKER_TORSO_CPG_PARAMS, KneedWalkerTorsoCpg, KneedWalkerTorsoCpgSystem};
pub(crate) use info::{CPG_INFO, INFO};
pub use params::KNEED_WALKER_TORSO_PARAMS;
pub use staggered::{StaggeredResult, rk4_run, staggered_run};

use crate::Error;
use crate::hybrid::Mode;
use crate::models::KneedWalker;
use crate::params::Params;

/// Where the torso's control torque reacts (parameter `torso_reaction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TorsoReaction {
    /// On the stance leg: a hip torque between the torso and the stance leg (the physics).
    Stance,
    /// Nowhere: an external torque on the torso (the thesis's literal eq. 8.4).
    None,
}

/// The kneed walker with a torso and two arms (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneedWalkerTorso {
    /// The legs (masses, lengths, slope, gravity; equal legs).
    pub legs: KneedWalker,
    /// Torso point mass (kg).
    pub m_tor: f64,
    /// Hip to the torso's mass (m).
    pub l_tor: f64,
    /// Potential shaping gain: `u = −k m_tor l_tor g sin q_t` (k > 1: a pendulum).
    pub k_tor: f64,
    /// Torso damping (N·m·s/rad).
    pub d_tor: f64,
    /// Where the torso torque reacts.
    pub reaction: TorsoReaction,
    /// Whether the upper body is frozen (the limit `k_tor → ∞`).
    pub clamped: bool,
    /// Each arm's point mass (kg).
    pub m_arm: f64,
    /// Shoulder to the arm's mass (m).
    pub l_arm: f64,
    /// Hip to the shoulder along the torso (m).
    pub l_sh: f64,
    /// Shoulder damping (N·m·s/rad).
    pub d_arm: f64,
}

impl Default for KneedWalkerTorso {
    fn default() -> Self {
        let p = Params::defaults("kneed-walker-torso", KNEED_WALKER_TORSO_PARAMS);
        Self::from_params(&p).unwrap_or_else(|_| unreachable!("the defaults are valid"))
    }
}

/// Indices of the angles in the state.
pub(crate) const Q1: usize = 0;
pub(crate) const QT: usize = 3;
/// Number of angles.
pub(crate) const N: usize = 6;

impl KneedWalkerTorso {
    /// Knee-free swing phase.
    pub const KNEE_FREE: Mode = 0;
    /// Knee-locked swing phase (`q3 = q2`).
    pub const KNEE_LOCKED: Mode = 1;
    /// Guard index of the knee strike in [`Self::KNEE_FREE`].
    pub const KNEE_STRIKE: usize = 0;
    /// Guard index of the heel strike in [`Self::KNEE_LOCKED`].
    pub const HEEL_STRIKE: usize = 0;
    /// Index of the torso angle `q_t` in the state.
    pub const Q_T: usize = QT;
    /// Index of `x_foot`.
    pub const X_FOOT: usize = 2 * N;
    /// Index of `step_time`.
    pub const STEP_TIME: usize = 2 * N + 1;
    /// State dimension.
    pub const DIM: usize = 2 * N + 2;

    /// From a validated parameter set; `l_tor` and `l_sh` longer than the legs and
    /// `alpha_*` ratios other than neutral are errors naming the key.
    pub fn from_params(p: &Params) -> Result<Self, Error> {
        let mut legs = KneedWalker {
            m_h: p.get("m_h"),
            m_t: p.get("m_t"),
            m_s: p.get("m_s"),
            a1: p.get("a1"),
            b1: p.get("b1"),
            a2: p.get("a2"),
            b2: p.get("b2"),
            slope: p.get("slope"),
            g: p.get("g"),
            alpha_b: 1.0,
            max_step_time: 0.0,
        };
        // As the kneed walker's: a step takes about 1.8 sqrt(L/g).
        legs.max_step_time = 30.0 * (legs.leg_length() / legs.g).sqrt();
        let w = Self {
            legs,
            m_tor: p.get("m_tor"),
            l_tor: p.get("l_tor"),
            k_tor: p.get("k_tor"),
            d_tor: p.get("d_tor"),
            reaction: if p.get("torso_reaction") == 1.0 {
                TorsoReaction::None
            } else {
                TorsoReaction::Stance
            },
            clamped: p.get("torso_clamp") == 1.0,
            m_arm: p.get("m_arm"),
            l_arm: p.get("l_arm"),
            l_sh: p.get("l_sh"),
            d_arm: p.get("d_arm"),
        };
        w.validate()?;
        Ok(w)
    }

    /// Check the values a parameter table cannot: lengths against the leg length.
    pub fn validate(&self) -> Result<(), Error> {
        let l = self.legs.leg_length();
        let too_long = |key: &str, v: f64| -> Result<(), Error> {
            if v > l || v.is_nan() {
                return Err(Error::OutOfRange {
                    field: format!("params.{key}"),
                    value: v,
                    range: format!("(0, L = {l}] m (no longer than the legs)"),
                });
            }
            Ok(())
        };
        too_long("l_tor", self.l_tor)?;
        too_long("l_sh", self.l_sh)?;
        too_long("l_arm", self.l_arm)?;
        // NaN fails too: `k_tor >= 0` is false for it.
        if self.k_tor.is_nan() || self.k_tor < 0.0 {
            return Err(Error::OutOfRange {
                field: "params.k_tor".into(),
                value: self.k_tor,
                range: "[0, 1000] (k > 1 makes the torso a pendulum)".into(),
            });
        }
        Ok(())
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.legs.total_mass() + self.m_tor + 2.0 * self.m_arm
    }

    /// The shaped torso's natural frequency (rad/s) with the legs still:
    /// `ω_t = sqrt((k − 1) g / l_tor)` (0 when `k ≤ 1`).
    pub fn torso_frequency(&self) -> f64 {
        ((self.k_tor - 1.0).max(0.0) * self.legs.g / self.l_tor).sqrt()
    }

    /// The torso's critical damping (N·m·s/rad) of the shaped pendulum:
    /// `2 m l² ω_t` (so `d_tor = ζ · critical`).
    pub fn torso_critical_damping(&self) -> f64 {
        2.0 * self.m_tor * self.l_tor * self.l_tor * self.torso_frequency()
    }

    /// The resonant gain `k_res = 1 + (2π / T_step)² l_tor / g`: the shaped torso's
    /// frequency equals the step frequency.
    pub fn resonant_gain(&self, step_period: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI / step_period;
        1.0 + w * w * self.l_tor / self.legs.g
    }

    /// The kneed walker the gait reduces to when the upper body is clamped: the legs with
    /// the torso and arms in the hip mass.
    pub fn clamped_equivalent(&self) -> KneedWalker {
        KneedWalker {
            m_h: self.legs.m_h + self.m_tor + 2.0 * self.m_arm,
            ..self.legs
        }
    }

    /// The passive gait of the default walker on the 0.0504 rad slope just after heel
    /// strike (period 0.60054 s, `|λ|max` 0.652; `d_tor` = 0.3, about 13 % of critical), `[q1, q2, q3, q_t, q_a, q_b, q̇1, ..., q̇_b]` (tests/thesis_8_3_torso.rs).
    pub const PASSIVE_FIXED_POINT: [f64; 12] = [
        0.208299152909,
        -0.309099152909,
        -0.309099152909,
        0.018326989729,
        -0.123659851621,
        -0.123659851621,
        -0.930110411442,
        0.214308254584,
        0.214308254584,
        -1.389133014012,
        -1.609916321339,
        -1.609916321339,
    ];

    /// Whether `mode` is the knee-locked phase.
    pub const fn is_knee_locked(mode: Mode) -> bool {
        mode == Self::KNEE_LOCKED
    }

    /// A state just after a heel strike: stance angle `q1`, the swing leg on the slope,
    /// the rates `q1_dot`, `swing_dot`, the upper body upright and at rest.
    pub fn post_heel_strike_state(&self, q1: f64, q1_dot: f64, swing_dot: f64) -> [f64; 14] {
        let q2 = -2.0 * self.legs.slope - q1;
        let mut x = [0.0; 14];
        x[0] = q1;
        x[1] = q2;
        x[2] = q2;
        x[6] = q1_dot;
        x[7] = swing_dot;
        x[8] = swing_dot;
        x
    }
}
