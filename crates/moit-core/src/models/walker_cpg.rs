//! The kneed walker with a Matsuoka CPG at the hip (thesis 6.2, eq. 6.4; fig. 6.5-6.33).
//!
//! The [`KneedWalker`] coupled to one [`Matsuoka`] oscillator through a [`CpgCoupling`]
//! with a torque drive:
//!
//! ```text
//!   M(q) q̈ + C(q, q̇) q̇ + N(q) = D u_o                         (thesis eq. 6.4)
//!   u_i = h_i (q1 - q2)        input weights [1, -1, 0, ...]: the hip angle
//!   u_o = h_o ([s1]⁺ - [s2]⁺)  a hip torque, D = [1, -1, 0] (knee free); in the
//!                              knee-locked phase the walker projects it, Sᵀ D = [1, -1]
//!   state [q1, q2, q3, q̇1, q̇2, q̇3, x_foot, step_time, osc_s1, osc_l1, osc_s2, osc_l2]
//! ```
//!
//! The CPG's state passes through the strikes unchanged; the hip angle `q1 - q2` changes
//! sign at heel strike (the legs swap), so the input repeats every step and the
//! oscillator locks one of its periods to one step.
//!
//! The system *is* a [`Coupled`] (this type is a thin wrapper that adds a parameter table,
//! the step map and the thesis's parameter ratios); no physics is written here.
//!
//! **Parameters** (the thesis gives none besides `c = [1, 2, 2]`, `τ1/τ2 = 0.5`, "τ set
//! to make the oscillating frequency close to the walking frequency", "h_o small"). The
//! defaults `τ1 = 0.056 s` (free CPG period 0.502 s), `h_i = 0.3 /rad`, `h_o = 0.5 N·m`
//! were found by a search (tests/thesis_6_2_1_entrainment.rs checks the result):
//!
//! 1. grids over `τ1` (free period 0.6–1.5 × the passive step period 0.564 s),
//!    `h_i ∈ [0.03, 10]`, `h_o ∈ [0.05, 1]`, each point started from the passive cycle
//!    (neuron 2 active) on level ground and on the 0.0504 rad slope, 30 steps then Newton
//!    on the step map; kept: a stable cycle on both;
//! 2. ranked by the level cycle's largest multiplier (a slow real "speed" mode, 0.82–0.97
//!    everywhere: level walking has no slope to restore the energy balance) and by the
//!    pushes `Δq̇1 ∈ [-0.4, 0.4]` recovered.
//!
//! Larger `h_o` walks faster and recovers quicker but hyperextends the knee after a
//! strike (the CPG is still pushing the new swing thigh back), which ends the run; CPG
//! periods longer than the step do the same; `h_i ≤ 0.1` cannot follow the slope's slower
//! gait. The defaults give: slope 0.0504 period 0.5480 s, step 0.4549 m, 0.830 m/s,
//! `|λ|max` 0.534 (passive: 0.5643, 0.4727, 0.838, 0.655); level ground 0.5060 s,
//! 0.1402 m, 0.277 m/s, `|λ|max` 0.876; pushes `Δq̇1` down to -0.206 rad/s and pulls up
//! to +0.052 rad/s just after a strike recovered.
//!
//! **Ratios** (thesis 6.2.2). [`with_mass_ratio`] and [`with_length_ratio`] map the
//! mass distribution ratio `α_m = m_h / m_s` and the leg length ratio `α_l = l_t / l_s`
//! to masses and lengths keeping the total mass `m_h + 2 m_t + 2 m_s`, the leg length
//! `L`, the thigh/shank mass ratio `m_t / m_s` and where the masses sit along each
//! segment (as fractions of its length). The unbalanced ratio `α_b` = left/right leg mass
//! is the walker's parameter `alpha_b` ([`with_unbalance_ratio`]; the legs' summed mass,
//! each leg's thigh/shank ratio and the mass positions kept). With `α_b ≠ 1` the legs
//! swing differently, the gait has period two (thesis 6.2.2: "the limit cycle is split
//! into two"), and its return map is [`KneedWalkerCpg::two_step_map`]
//! (tests/thesis_6_2_2_unbalanced.rs).

use crate::Error;
use crate::analysis::{AnalysisError, FixedPoint, NewtonOptions, PoincareMap, Section};
use crate::compose::Coupled;
use crate::cpg::{
    CpgCoupling, Drive, MATSUOKA_C1, MATSUOKA_C2, MATSUOKA_C3, MATSUOKA_H_I, MATSUOKA_H_O,
    MATSUOKA_TAU1, MATSUOKA_TAU2, Matsuoka,
};
use crate::hybrid::Mode;
use crate::params::{ParamSpec, Params};
use crate::pose::Drawing;
use crate::sim::SimOptions;

use super::kneed_walker::{
    KW_A1, KW_A2, KW_ALPHA_B, KW_ALPHA_L, KW_ALPHA_M, KW_B1, KW_B2, KW_G, KW_M_H, KW_M_S, KW_M_T,
    KW_SLOPE,
};
use super::kneed_walker::{kneed_cycle_spec, kneed_pushed};
use super::{Ground, KneedWalker, Model, ModelInfo, ModelKind, Motion, Symmetries};
use crate::analysis::CycleSpec;
use crate::hybrid::Invariants;

/// Default slope: level ground (the experiment the CPG is for, thesis fig. 6.10).
const SLOPE: f64 = 0.0;
/// Default membrane time constant (s).
const TAU1: f64 = 0.056;
/// Default input gain.
const H_I: f64 = 0.3;
/// Default output gain (N·m per unit of neuron output).
const H_O: f64 = 0.5;

/// Parameter table of [`KneedWalkerCpg`]: the walker's (level ground by default) and the
/// CPG's (defaults found by a search, see the module docs).
pub const KNEED_WALKER_CPG_PARAMS: &[ParamSpec] = &[
    KW_M_H,
    KW_M_T,
    KW_M_S,
    KW_A1,
    KW_B1,
    KW_A2,
    KW_B2,
    WC_SLOPE,
    KW_G,
    MATSUOKA_C1,
    MATSUOKA_C2,
    MATSUOKA_C3,
    WC_TAU1,
    WC_TAU2,
    WC_H_I,
    WC_H_O,
    // Appended last so the earlier entries keep their places.
    KW_ALPHA_B,
    KW_ALPHA_M,
    KW_ALPHA_L,
];

/// `slope` of [`KNEED_WALKER_CPG_PARAMS`]: the walker's, level by default.
pub const WC_SLOPE: ParamSpec = ParamSpec {
    default: SLOPE,
    ..KW_SLOPE
};
/// `tau1` of [`KNEED_WALKER_CPG_PARAMS`] (default found by the search in the module docs).
pub const WC_TAU1: ParamSpec = ParamSpec {
    default: TAU1,
    ..MATSUOKA_TAU1
};
/// `tau2` of [`KNEED_WALKER_CPG_PARAMS`]: twice `tau1`.
pub const WC_TAU2: ParamSpec = ParamSpec {
    default: 2.0 * TAU1,
    ..MATSUOKA_TAU2
};
/// `h_i` of [`KNEED_WALKER_CPG_PARAMS`]: the hip angle's gain.
pub const WC_H_I: ParamSpec = ParamSpec {
    default: H_I,
    doc: "input gain: u_i = h_i (q1 - q2), the hip angle (1/rad)",
    ..MATSUOKA_H_I
};
/// `h_o` of [`KNEED_WALKER_CPG_PARAMS`]: the hip torque's gain.
pub const WC_H_O: ParamSpec = ParamSpec {
    default: H_O,
    doc: "output gain: hip torque u_o = h_o ([s1]+ - [s2]+) (N m)",
    ..MATSUOKA_H_O
};

/// The coupled system this model is.
pub type KneedWalkerCpgSystem = Coupled<KneedWalker, Matsuoka, CpgCoupling>;

/// The kneed walker with a CPG at the hip: a [`Coupled`] walker and Matsuoka oscillator.
#[derive(Debug, Clone)]
pub struct KneedWalkerCpg {
    /// The coupled system (walker, oscillator, coupling); every trait method delegates here.
    pub system: KneedWalkerCpgSystem,
}

/// Free coordinates of the step map: the walker's angles and rates and the CPG's state.
pub const STEP_MAP_FREE: [usize; 10] = [0, 1, 2, 3, 4, 5, 8, 9, 10, 11];

impl KneedWalkerCpg {
    /// Index of the CPG's first state component (`osc_s1`).
    pub const OSC: usize = 8;

    /// The thesis's coupling: input the hip angle `q1 - q2`, output a hip torque
    /// `D = [1, -1, 0]`.
    pub fn coupling(cpg: Matsuoka) -> CpgCoupling {
        CpgCoupling {
            cpg,
            input_weights: vec![1.0, -1.0],
            d: vec![1.0, -1.0, 0.0],
            drive: Drive::Force,
            limits: None,
        }
    }

    /// Couple `walker` and `cpg` with [`KneedWalkerCpg::coupling`].
    pub fn new(walker: KneedWalker, cpg: Matsuoka) -> Self {
        Self {
            system: Coupled {
                plant: walker,
                oscillator: cpg,
                coupling: Self::coupling(cpg),
            },
        }
    }

    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self::new(KneedWalker::from_params(p), Matsuoka::from_params(p))
    }

    /// The walker.
    pub fn walker(&self) -> &KneedWalker {
        &self.system.plant
    }

    /// The oscillator.
    pub fn cpg(&self) -> &Matsuoka {
        &self.system.oscillator
    }

    /// The same system with another walker (a retargeted body, another slope).
    pub fn with_walker(&self, walker: KneedWalker) -> Self {
        Self::new(walker, *self.cpg())
    }

    /// The same system with another oscillator.
    pub fn with_cpg(&self, cpg: Matsuoka) -> Self {
        Self::new(*self.walker(), cpg)
    }

    /// The hip torque `u_o` at state `x`.
    pub fn hip_torque(&self, x: &[f64]) -> f64 {
        self.cpg().output(&x[Self::OSC..Self::OSC + 4])
    }

    /// The state just after a heel strike: the walker's
    /// [`KneedWalker::post_heel_strike_state`] and the CPG's state `z`.
    pub fn post_heel_strike_state(
        &self,
        q1: f64,
        q1_dot: f64,
        swing_dot: f64,
        z: &[f64; 4],
    ) -> [f64; 12] {
        let w = self.walker().post_heel_strike_state(q1, q1_dot, swing_dot);
        let mut x = [0.0; 12];
        x[..8].copy_from_slice(&w);
        x[8..].copy_from_slice(z);
        x
    }

    /// The step map on [`STEP_MAP_FREE`], from just after a heel strike to just after the
    /// next (`base` gives `x_foot = step_time = 0`). Its image lies on the section
    /// `q1 + q2 = -2γ, q3 = q2, q̇3 = q̇2`, so three of its ten multipliers vanish. With
    /// `α_b ≠ 1` its image has the other leg in stance: use [`Self::two_step_map`].
    pub fn step_map(
        &self,
        base: &[f64],
        options: SimOptions,
    ) -> Result<PoincareMap<&Self>, AnalysisError> {
        PoincareMap::new(
            self,
            Section::Event {
                mode: KneedWalker::KNEE_LOCKED,
                guard: KneedWalker::HEEL_STRIKE,
            },
            KneedWalker::KNEE_FREE,
            base,
            &STEP_MAP_FREE,
            options,
        )
    }

    /// The two-step map on [`STEP_MAP_FREE`]: from just after a heel strike with the left
    /// leg in stance to just after the second heel strike (see
    /// [`KneedWalker::two_step_map`]); its fixed points are the period-two gaits of the
    /// unbalanced walker.
    pub fn two_step_map(
        &self,
        base: &[f64],
        options: SimOptions,
    ) -> Result<PoincareMap<&Self>, AnalysisError> {
        KneedWalker::two_step_map_of(self, self.walker().alpha_b, base, &STEP_MAP_FREE, options)
    }

    /// A sensible initial `(mode, state)`: just after heel strike on the entrained cycle
    /// (the stored level-ground and 0.0504 rad fixed points, interpolated linearly in the
    /// slope; the swing leg placed on the current slope).
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let (a, b) = (Self::LEVEL_FIXED_POINT, Self::SLOPE_FIXED_POINT);
        let s = (self.walker().slope / 0.0504).clamp(-0.5, 1.5);
        let y: Vec<f64> = a.iter().zip(&b).map(|(a, b)| a + s * (b - a)).collect();
        let z = [y[6], y[7], y[8], y[9]];
        (
            KneedWalker::KNEE_FREE,
            self.post_heel_strike_state(y[0], y[3], y[4], &z).to_vec(),
        )
    }

    /// The entrained cycle on level ground with the default parameters, just after heel
    /// strike, on [`STEP_MAP_FREE`] (tests/thesis_6_2_1_entrainment.rs).
    pub const LEVEL_FIXED_POINT: [f64; 10] = [
        0.070_134_378_554,
        -0.070_134_378_554,
        -0.070_134_378_554,
        -0.393_395_306_789,
        -0.065_554_444_055,
        -0.065_554_444_055,
        0.296_037_504_337,
        0.344_929_756_489,
        0.072_495_244_198,
        0.049_698_243_534,
    ];

    /// The entrained cycle on the 0.0504 rad slope with the default CPG, just after heel
    /// strike, on [`STEP_MAP_FREE`].
    pub const SLOPE_FIXED_POINT: [f64; 10] = [
        0.179_065_400_635,
        -0.279_865_400_635,
        -0.279_865_400_635,
        -1.065_072_755_176,
        0.167_964_404_545,
        0.167_964_404_545,
        0.265_009_772_117,
        0.329_140_494_789,
        0.099_226_107_818,
        0.042_639_511_238,
    ];

    /// The entrained cycle by Newton on [`Self::step_map`] from `guess` (on
    /// [`STEP_MAP_FREE`]), with its step length.
    pub fn entrained_cycle(
        &self,
        guess: &[f64],
        options: SimOptions,
        newton: &NewtonOptions,
    ) -> Result<EntrainedCycle, AnalysisError> {
        let (_, x0) = self.default_initial();
        let map = self.step_map(&x0, options)?;
        let fixed_point = map.fixed_point(guess, newton)?;
        // The fixed point's return state: x_foot = 0 at the base, the step at the return.
        let step_length = fixed_point.x[6];
        Ok(EntrainedCycle {
            fixed_point,
            step_length,
        })
    }

    /// Retargeting by continuation (thesis 6.2.2): the entrained cycle of the body
    /// `body(target)`, followed from this system's cycle `guess` at the body
    /// `body(from)` in `steps` geometric steps of the ratio (`from`, `target` > 0), Newton
    /// from the previous fixed point each time (one solve when `from == target`). The error
    /// names the ratio where the cycle was lost.
    ///
    /// ```
    /// use moit_core::analysis::NewtonOptions;
    /// use moit_core::integrate::Method;
    /// use moit_core::models::KneedWalkerCpg;
    /// use moit_core::models::walker_cpg::{mass_ratio, with_mass_ratio};
    /// use moit_core::sim::SimOptions;
    ///
    /// // The entrained walker on the 0.0504 rad slope, its hip made heavier (α_m 10 → 14).
    /// let s = moit_core::scenario::Scenario::builtin("kneed-walker-cpg-slope").unwrap();
    /// let m = KneedWalkerCpg::from_params(&s.params);
    /// let w = *m.walker();
    /// let opts = SimOptions { t_max: 5.0, ..SimOptions::with_method(Method::dop853(1e-10)) };
    /// let newton = NewtonOptions { tol: 1e-7, ..NewtonOptions::default() };
    /// let c = m
    ///     .continued_cycle(&KneedWalkerCpg::SLOPE_FIXED_POINT, 10.0, 14.0, 4, opts, &newton, |a| {
    ///         with_mass_ratio(&w, a)
    ///     })
    ///     .unwrap();
    /// assert!(c.fixed_point.is_stable() && c.step_length > 0.4);
    /// assert!((mass_ratio(&with_mass_ratio(&w, 14.0)) - 14.0).abs() < 1e-12);
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn continued_cycle(
        &self,
        guess: &[f64],
        from: f64,
        target: f64,
        steps: usize,
        options: SimOptions,
        newton: &NewtonOptions,
        body: impl Fn(f64) -> KneedWalker,
    ) -> Result<EntrainedCycle, String> {
        if !(from > 0.0 && target > 0.0) {
            return Err(format!(
                "continuation from {from} to {target}: both ratios must be positive"
            ));
        }
        // Nothing to follow: one solve at the body itself.
        let steps = if from == target { 1 } else { steps.max(1) };
        let mut guess = guess.to_vec();
        let mut last = None;
        for k in 1..=steps {
            let a = from * (target / from).powf(k as f64 / steps as f64);
            let c = self
                .with_walker(body(a))
                .entrained_cycle(&guess, options, newton)
                .map_err(|e| format!("at {a:.4}: {e}"))?;
            guess.clone_from(&c.fixed_point.y);
            last = Some(c);
        }
        last.ok_or_else(|| "no continuation step".to_string())
    }

    /// Check that `(mode, x)` is a valid initial state.
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        if x.len() != 12 {
            return Err(Error::Dimension {
                field: "initial".into(),
                expected: 12,
                got: x.len(),
            });
        }
        self.walker().check_initial(mode, &x[..8])
    }

    /// The walker (the CPG is not drawn).
    pub(crate) fn draw_at(&self, mode: Mode, x: &[f64]) -> Drawing {
        self.walker().draw_at(mode, &x[..8])
    }
}

/// An entrained cycle ([`KneedWalkerCpg::entrained_cycle`]) and its step length (m).
#[derive(Debug, Clone)]
pub struct EntrainedCycle {
    /// The fixed point of the step map, its period and multipliers.
    pub fixed_point: FixedPoint,
    /// Distance from the stance foot to the next (m).
    pub step_length: f64,
}

impl EntrainedCycle {
    /// Mean speed over a step (m/s).
    pub fn speed(&self) -> f64 {
        self.step_length / self.fixed_point.period
    }
}

/// The thesis's mass distribution ratio `α_m = m_h / m_s` ([`KneedWalker::mass_ratio`]).
pub fn mass_ratio(w: &KneedWalker) -> f64 {
    w.mass_ratio()
}

/// The thesis's leg length ratio `α_l = l_t / l_s` ([`KneedWalker::length_ratio`]).
pub fn length_ratio(w: &KneedWalker) -> f64 {
    w.length_ratio()
}

/// The thesis's unbalanced mass ratio `α_b` = left leg mass / right leg mass (6.2.2).
pub fn unbalance_ratio(w: &KneedWalker) -> f64 {
    w.alpha_b
}

/// `w` with the unbalanced mass ratio `α_b` = left / right leg mass (thesis 6.2.2): the
/// left leg's thigh and shank become `2 α_b / (1 + α_b) (m_t, m_s)`, the right leg's
/// `2 / (1 + α_b) (m_t, m_s)`, keeping the total mass, each leg's thigh/shank ratio and
/// where the masses sit ([`KneedWalker::leg_mass_factors`]; the same as
/// [`KneedWalker::with_unbalance_ratio`]).
///
/// ```
/// use moit_core::models::{KneedWalker, walker_cpg::with_unbalance_ratio};
/// let w = KneedWalker::default();
/// let u = with_unbalance_ratio(&w, 1.3);
/// let (left, right) = u.leg_mass_factors();
/// assert!((left / right - 1.3).abs() < 1e-12 && (left + right - 2.0).abs() < 1e-12);
/// assert_eq!(u.total_mass(), w.total_mass());
/// // Modes 0 and 1: the left leg stands.
/// let legs = u.leg_masses(KneedWalker::KNEE_FREE);
/// assert!((legs.stance_thigh / legs.swing_thigh - 1.3).abs() < 1e-12);
/// ```
pub fn with_unbalance_ratio(w: &KneedWalker, alpha_b: f64) -> KneedWalker {
    w.with_unbalance_ratio(alpha_b)
}

/// `w` with the mass distribution ratio `α_m = m_h / m_s` (thesis 6.2.2), keeping the
/// total mass `m_h + 2 (m_t + m_s)` and the thigh/shank mass ratio `m_t / m_s`:
/// `m_s = M / (α_m + 2 (1 + m_t/m_s))`, `m_t = (m_t/m_s) m_s`, `m_h = α_m m_s`
/// (the same as [`KneedWalker::with_mass_ratio`]).
///
/// ```
/// use moit_core::models::{KneedWalker, walker_cpg::{mass_ratio, with_mass_ratio}};
/// let w = KneedWalker::default();
/// let h = with_mass_ratio(&w, 14.0);
/// assert!((mass_ratio(&h) - 14.0).abs() < 1e-12);
/// assert!((h.total_mass() - w.total_mass()).abs() < 1e-12);
/// assert!((h.m_t / h.m_s - w.m_t / w.m_s).abs() < 1e-12);
/// ```
pub fn with_mass_ratio(w: &KneedWalker, alpha_m: f64) -> KneedWalker {
    w.with_mass_ratio(alpha_m)
}

/// `w` with the leg length ratio `α_l = l_t / l_s` (thesis 6.2.2), keeping the leg
/// length `L` and where each mass sits along its segment: `l_s = L / (1 + α_l)`,
/// `l_t = α_l l_s`, `a1, b1` scaled with `l_s`, `a2, b2` with `l_t`
/// (the same as [`KneedWalker::with_length_ratio`]).
///
/// ```
/// use moit_core::models::{KneedWalker, walker_cpg::{length_ratio, with_length_ratio}};
/// let w = KneedWalker::default();
/// let s = with_length_ratio(&w, 0.5);
/// assert!((length_ratio(&s) - 0.5).abs() < 1e-12);
/// assert!((s.leg_length() - w.leg_length()).abs() < 1e-12);
/// ```
pub fn with_length_ratio(w: &KneedWalker, alpha_l: f64) -> KneedWalker {
    w.with_length_ratio(alpha_l)
}

crate::hybrid::delegate_hybrid_system!([] KneedWalkerCpg, |s| s.system);

// The walker's mechanics: its three angles, potential and torque inputs (which pass
// through the coupling beside the CPG's hip torque), so group actions
// ([`crate::symmetry::Symmetric`]) can act on the entrained walker too.
crate::hybrid::delegate_mechanical!(KneedWalkerCpg, |s| s.walker());

/// The registry's adjoint ([`super::group`]): the walker from `p` with its CPG
/// transformed for the walker's action (thesis 5.1.2). The CPG's input (the hip angle
/// `q1 - q2`) and output (a hip torque) are invariant under the uniform offset, so only
/// the scale and the speed act: `τ ↦ τ/s`, `h_i ↦ h_i/a`, `h_o ↦ a s² h_o` (a force drive).
fn adjoint_build(p: &Params, action: &crate::symmetry::Action) -> Result<Box<dyn Model>, Error> {
    let model = KneedWalkerCpg::from_params(p);
    let without_offset = crate::symmetry::Action {
        offset: vec![0.0; action.dof()],
        ..action.clone()
    };
    let (cpg, _) = crate::symmetry::adjoint(
        model.cpg(),
        &model.system.coupling,
        &without_offset,
        crate::symmetry::Measure::Position,
    )?;
    Ok(Box::new(model.with_cpg(cpg)))
}

/// The registry's entry for `kneed-walker-cpg`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "kneed-walker-cpg",
    title: "kneed walker with a CPG at the hip, on level ground (thesis 6.2)",
    params: KNEED_WALKER_CPG_PARAMS,
    dof: Some(3),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[
        (
            "kneed-walker-cpg",
            include_str!("../../scenarios/kneed-walker-cpg.toml"),
        ),
        (
            "kneed-walker-cpg-slope",
            include_str!("../../scenarios/kneed-walker-cpg-slope.toml"),
        ),
        (
            "kneed-walker-cpg-fast",
            include_str!("../../scenarios/kneed-walker-cpg-fast.toml"),
        ),
        ("walk-stop", include_str!("../../scenarios/walk-stop.toml")),
        ("stance-go", include_str!("../../scenarios/stance-go.toml")),
    ],
    build: |p, _| Ok(Box::new(KneedWalkerCpg::from_params(p))),
    initial: |p, _| KneedWalkerCpg::from_params(p).default_initial(),
    cycle,
    symmetry: Symmetries {
        energy: None,
        adjoint: Some(adjoint_build),
        ..Symmetries::walker(-1.0)
    },
};

/// As the kneed walker's, the map free on the walker's angles and rates and the CPG's
/// state ([`STEP_MAP_FREE`]).
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(
        KneedWalker::KNEE_LOCKED,
        KneedWalker::HEEL_STRIKE,
        KneedWalker::KNEE_FREE,
        STEP_MAP_FREE.to_vec(),
        Some(6),
    ))
}

impl Model for KneedWalkerCpg {
    is_mechanical!();
    fn biped(&self) -> Option<&dyn super::Biped> {
        Some(self.walker())
    }
    fn cycle_spec(&self) -> Option<CycleSpec> {
        kneed_cycle_spec(self.walker(), cycle())
    }
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        kneed_pushed(self, mode, x, delta_velocity)
    }
    fn kind(&self) -> ModelKind {
        ModelKind::KneedWalkerCpg
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: hip torque (N m)", self.hip_torque(x)))
    }
    /// The walker's energy (the CPG has none).
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self.walker(), mode, &x[..8]))
    }
    fn draw(&self, mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(mode, x)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(mode, x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.walker().phase_pairs()
    }
}
