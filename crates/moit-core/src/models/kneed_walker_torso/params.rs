//! The parameter table of [`super::KneedWalkerTorso`]: the kneed walker's legs and the
//! upper body's keys (none collides with the CPG's `c2 c3 tau1 tau2 h_i h_o`).

use crate::models::kneed_walker::{
    KW_A1, KW_A2, KW_B1, KW_B2, KW_G, KW_M_H, KW_M_S, KW_M_T, KW_SLOPE,
};
use crate::params::ParamSpec;

/// Default shaping gain, found by the sweep in docs/torso.md (`|q_t| ≤ 0.05` on the
/// passive and the CPG gait, well above the resonance `k_res ≈ 5`).
pub(crate) const K_TOR: f64 = 20.0;

/// `m_tor`.
pub const KT_M_TOR: ParamSpec = ParamSpec::new(
    "m_tor",
    "kg",
    0.5,
    1e-4,
    100.0,
    "torso point mass (thesis 8.3.1)",
);
/// `l_tor`.
pub const KT_L_TOR: ParamSpec = ParamSpec::new(
    "l_tor",
    "m",
    0.3,
    1e-3,
    10.0,
    "hip to the torso's mass (no longer than the legs)",
);
/// `k_tor`.
pub const KT_K_TOR: ParamSpec = ParamSpec::new(
    "k_tor",
    "1",
    K_TOR,
    0.0,
    1000.0,
    "potential shaping gain: u = -k m_tor l_tor g sin(q_t); k > 1 makes the inverted \
     pendulum a pendulum (thesis l.2490)",
);
/// `d_tor`.
pub const KT_D_TOR: ParamSpec = ParamSpec::new(
    "d_tor",
    "N m s/rad",
    0.0,
    0.0,
    100.0,
    "torso damping torque -d q_t_dot (0: the thesis; critical 2 m l^2 sqrt((k - 1) g / l))",
);
/// `torso_reaction`.
pub const KT_REACTION: ParamSpec = ParamSpec::choice(
    "torso_reaction",
    &["stance", "none"],
    "where the torso torque reacts: stance = on the stance leg (a hip torque), none = \
     nowhere (the thesis's literal eq. 8.4)",
);
/// `torso_clamp`.
pub const KT_CLAMP: ParamSpec = ParamSpec::choice(
    "torso_clamp",
    &["free", "clamped"],
    "clamped: the torso and arms frozen at their initial angles (k -> infinity)",
);
/// `m_arm`.
pub const KT_M_ARM: ParamSpec = ParamSpec::new(
    "m_arm",
    "kg",
    0.05,
    1e-4,
    100.0,
    "each arm's point mass (passive pendulums at the shoulders)",
);
/// `l_arm`.
pub const KT_L_ARM: ParamSpec =
    ParamSpec::new("l_arm", "m", 0.25, 1e-3, 10.0, "shoulder to the arm's mass");
/// `l_sh`.
pub const KT_L_SH: ParamSpec = ParamSpec::new(
    "l_sh",
    "m",
    0.3,
    0.0,
    10.0,
    "hip to the shoulders along the torso",
);
/// `d_arm`.
pub const KT_D_ARM: ParamSpec = ParamSpec::new(
    "d_arm",
    "N m s/rad",
    0.01,
    0.0,
    100.0,
    "shoulder damping: -d (q_arm_dot - q_t_dot), about 0.26 of critical for the defaults",
);

/// `d_tor` of the passive walker: undamped, the passive gait with the stance reaction
/// falls within a few steps; 0.3 N m s/rad (13 % of critical at k_tor = 20) walks.
pub const KT_D_TOR_PASSIVE: ParamSpec = KT_D_TOR.with_default(0.3);

/// Parameter table of [`super::KneedWalkerTorso`].
pub const KNEED_WALKER_TORSO_PARAMS: &[ParamSpec] = &[
    KW_M_H,
    KW_M_T,
    KW_M_S,
    KW_A1,
    KW_B1,
    KW_A2,
    KW_B2,
    KW_SLOPE,
    KW_G,
    KT_M_TOR,
    KT_L_TOR,
    KT_K_TOR,
    KT_D_TOR_PASSIVE,
    KT_REACTION,
    KT_CLAMP,
    KT_M_ARM,
    KT_L_ARM,
    KT_L_SH,
    KT_D_ARM,
];
