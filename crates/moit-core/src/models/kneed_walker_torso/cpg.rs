//! The torso walker with the Matsuoka CPG at the hip, coupled as
//! [`crate::models::KneedWalkerCpg`] couples the kneed walker: input the hip angle
//! `q1 − q2`, output a hip torque `D = [1, −1, 0, 0, 0, 0]` (no physics written here).

use super::params::{
    KT_CLAMP, KT_D_ARM, KT_D_TOR, KT_K_TOR, KT_L_ARM, KT_L_SH, KT_L_TOR, KT_M_ARM, KT_M_TOR,
    KT_REACTION,
};
use super::{KneedWalkerTorso, N};
use crate::Error;
use crate::compose::Coupled;
use crate::cpg::{CpgCoupling, Drive, MATSUOKA_C1, MATSUOKA_C2, MATSUOKA_C3, Matsuoka};
use crate::hybrid::Mode;
use crate::models::kneed_walker::{KW_A1, KW_A2, KW_B1, KW_B2, KW_G, KW_M_H, KW_M_S, KW_M_T};
use crate::models::walker_cpg::{WC_H_I, WC_H_O, WC_SLOPE, WC_TAU1, WC_TAU2};
use crate::params::Params;

/// Parameter table of [`KneedWalkerTorsoCpg`]: the torso walker's (level ground by
/// default) and the CPG's (the kneed walker CPG's defaults).
pub const KNEED_WALKER_TORSO_CPG_PARAMS: &[crate::params::ParamSpec] = &[
    KW_M_H,
    KW_M_T,
    KW_M_S,
    KW_A1,
    KW_B1,
    KW_A2,
    KW_B2,
    WC_SLOPE,
    KW_G,
    KT_M_TOR,
    KT_L_TOR,
    KT_K_TOR,
    KT_D_TOR,
    KT_REACTION,
    KT_CLAMP,
    KT_M_ARM,
    KT_L_ARM,
    KT_L_SH,
    KT_D_ARM,
    MATSUOKA_C1,
    MATSUOKA_C2,
    MATSUOKA_C3,
    WC_TAU1,
    WC_TAU2,
    WC_H_I,
    WC_H_O,
];

/// The coupled system.
pub type KneedWalkerTorsoCpgSystem = Coupled<KneedWalkerTorso, Matsuoka, CpgCoupling>;

/// The torso walker with a CPG at the hip.
#[derive(Debug, Clone)]
pub struct KneedWalkerTorsoCpg {
    /// The coupled system; every trait method delegates here.
    pub system: KneedWalkerTorsoCpgSystem,
}

impl KneedWalkerTorsoCpg {
    /// Index of the CPG's first state component.
    pub const OSC: usize = KneedWalkerTorso::DIM;
    /// State dimension.
    pub const DIM: usize = KneedWalkerTorso::DIM + 4;

    /// Couple `walker` and `cpg` (hip angle in, hip torque out).
    pub fn new(walker: KneedWalkerTorso, cpg: Matsuoka) -> Self {
        let mut d = vec![0.0; N];
        d[0] = 1.0;
        d[1] = -1.0;
        Self {
            system: Coupled {
                plant: walker,
                oscillator: cpg,
                coupling: CpgCoupling {
                    cpg,
                    input_weights: vec![1.0, -1.0],
                    d,
                    drive: Drive::Force,
                    limits: None,
                },
            },
        }
    }

    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Result<Self, Error> {
        Ok(Self::new(
            KneedWalkerTorso::from_params(p)?,
            Matsuoka::from_params(p),
        ))
    }

    /// The model with the default parameters.
    pub fn default_model() -> Self {
        let p = Params::defaults("kneed-walker-torso-cpg", KNEED_WALKER_TORSO_CPG_PARAMS);
        Self::from_params(&p).unwrap_or_else(|_| unreachable!("the defaults are valid"))
    }

    /// The walker.
    pub fn walker(&self) -> &KneedWalkerTorso {
        &self.system.plant
    }

    /// The oscillator.
    pub fn cpg(&self) -> &Matsuoka {
        &self.system.oscillator
    }

    /// The same system with another walker.
    pub fn with_walker(&self, walker: KneedWalkerTorso) -> Self {
        Self::new(walker, *self.cpg())
    }

    /// The hip torque at state `x`.
    pub fn hip_torque(&self, x: &[f64]) -> f64 {
        self.cpg().output(&x[Self::OSC..Self::OSC + 4])
    }

    /// The default initial `(mode, state)`: the stored entrained cycle of the default
    /// model on level ground ([`Self::LEVEL_FIXED_POINT`]), the swing leg on the slope.
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let c = Self::LEVEL_FIXED_POINT;
        let w = self.walker();
        let mut x = w.post_heel_strike_state(c[0], c[N], c[N + 1]).to_vec();
        if !w.clamped {
            x[3..N].copy_from_slice(&c[3..N]);
            x[N + 3..2 * N].copy_from_slice(&c[N + 3..2 * N]);
        }
        x.extend_from_slice(&c[2 * N..]);
        (KneedWalkerTorso::KNEE_FREE, x)
    }

    /// The entrained cycle on level ground just after heel strike of the default model
    /// with the torso damped at 20 % of critical (`d_tor` = 0.4487; period 0.50903 s,
    /// `|λ|max` 0.932): the walker's twelve angles and rates and the CPG's four states.
    /// Undamped (the default `d_tor` = 0) the walk wobbles around it (thesis fig. 8.14).
    pub const LEVEL_FIXED_POINT: [f64; 16] = [
        0.047221411457,
        -0.047221411457,
        -0.047221411457,
        0.005980732255,
        -0.026191021669,
        -0.026191021669,
        -0.201045006194,
        0.014012637172,
        0.014012637172,
        -0.397235857777,
        -0.532231663934,
        -0.532231663934,
        0.244180624522,
        0.334954218262,
        0.140024030057,
        0.059913229843,
    ];

    /// Check an initial state.
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        if x.len() != Self::DIM {
            return Err(Error::Dimension {
                field: "initial".into(),
                expected: Self::DIM,
                got: x.len(),
            });
        }
        self.walker()
            .check_initial(mode, &x[..KneedWalkerTorso::DIM])
    }
}

crate::hybrid::delegate_hybrid_system!([] KneedWalkerTorsoCpg, |s| s.system);

// The walker's mechanics (the group actions act on the entrained walker too).
crate::hybrid::delegate_mechanical!(KneedWalkerTorsoCpg, |s| s.walker());
