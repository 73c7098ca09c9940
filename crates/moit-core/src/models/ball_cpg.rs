//! A ball on a paddle driven by a Matsuoka CPG (thesis 3.4, fig. 3.11; 5.1.3, fig. 5.2).
//!
//! The bouncing ball of eq. 3.7 ([`BouncingBall`]) coupled to a Matsuoka oscillator
//! ([`Matsuoka`], eq. 3.4) through a [`CpgCoupling`] with a position drive:
//!
//! ```text
//!   u_i      = q̇                               (input weights [0, 1]: the ball's velocity)
//!   p        = clamp(h_o ([s1]⁺ - [s2]⁺), -L, L)    (the output drives the paddle position)
//!   ṗ        = d/dt h_o ([s1]⁺ - [s2]⁺), 0 while clamped
//!   flight:  q̈ = -g                              while q > p
//!   bounce:  q̇⁺ - ṗ = -e (q̇⁻ - ṗ),  q⁺ = p       (thesis ε = -e)
//!   state    [q, q̇, s1, l1, s2, l2]             (the CPG's names prefixed "osc_")
//! ```
//!
//! The paddle's position is continuous, its velocity is not: `ṗ` is the output's rate
//! along the CPG's flow, which depends on the input `q̇`, so it jumps at a bounce with the
//! ball's velocity (at the settled bounce from +0.099 m/s just before to -0.198 m/s just
//! after). The impact law uses the velocity just before.
//!
//! The system *is* a [`Coupled`] (this type is a thin wrapper that adds a parameter table,
//! the paddle for drawing and the section helpers); no physics is written here.
//!
//! **How it holds a height.** A period-one bounce of period `T` reaches the apex
//! `h = g T² / 8` above the paddle, and it is sustained when the paddle's upward velocity at
//! impact replaces what the impact takes: `ṗ = v (1 - e)/(1 + e)` with `v = √(2 g h)`. The
//! paddle moves within `[-L, L]` (`L = 0.1`, thesis 3.4), so it can only move at a few
//! tenths of a metre per second at `T ≈ 2 s`, and the restitution must be high. The
//! oscillator's own period sets `T`, and so the height: the ball entrains to the CPG.
//!
//! **Parameters.** The thesis gives none for this experiment. The defaults hold an apex
//! of 5 from drops of 2, 5, 8 and 12 (thesis fig. 3.11) and were found by a search:
//!
//! 1. a grid over `e ∈ {0.9, 0.95, 0.96, 0.97, 0.98, 0.99}`, `τ1 ∈ [0.18, 1]` (with
//!    `τ2 = 2 τ1`, the thesis's ratio), `h_o ∈ [0.1, 2]`, `h_i ∈ [0.003, 1]`, each point
//!    simulated from the four drops for 80–120 s; kept were the points where the last five
//!    apexes of every drop agreed to 1e-2 (a period-one cycle reached from all four);
//! 2. for the kept points near an apex of 5, `τ1` tuned by the secant method until the
//!    settled apex is 5, then the fixed point of the bounce map found by Newton and the
//!    points ranked by their largest Floquet multiplier.
//!
//! The winner is `e = 0.98`, `h_o = 0.2`, `h_i = 0.05`, `τ1 = 0.330667`, `τ2 = 2 τ1`
//! (`c = [1, 2, 2]` as in the thesis): bounce period 1.9996 s, largest multiplier 0.38,
//! within 1% of the apex after 26, 6, 11 and 19 bounces from drops of 2, 5, 8 and 12. The
//! paddle meets the ball near the top of its stroke, rising at `v (1 - e)/(1 + e)`
//! ≈ 0.099 m/s and slowing down (the stable phase, as for a ball on a vibrating table), and
//! it never reaches its limits on the cycle (`p ∈ [-0.095, 0.097]`). With `h_o ≥ 0.25`
//! the paddle clamps and the bounce turns irregular. At `e = 0.97` only `h_o = 0.22`
//! (largest multiplier 0.54, the paddle grazing its limits) held 5 from every drop; at
//! `e = 0.97, h_o = 0.2` and at every point tried with `e ≤ 0.96` a second, low-bounce
//! attractor captures the drop from 2. A ±0.1 paddle at a 2 s period cannot make up for
//! much more loss (thesis: "the height variation of the paddle can be almost neglected").
//!
//! **Height control** (thesis 5.1.3): the energy scaling `g_e = [ε² q, ε q̇]`, `t ↦ ε t`, is
//! a symmetry of the ball; the adjoint transformation of the CPG ([`BallCpg::adjoint`],
//! [`crate::symmetry::adjoint`]: `τ ↦ ε τ`, `h_i ↦ h_i / ε`, `h_o ↦ ε² h_o`) makes it a
//! symmetry of the coupled system, so the cycle keeps its shape and stability and its apex
//! becomes `ε² h`. The paddle's range scales too (`L ↦ ε² L`): the position drive has to
//! move the paddle `ε²` times as far, `[-0.3, 0.3]` for the thesis's `ε² = 3`.

use crate::Error;
use crate::compose::{Coupled, Coupling};
use crate::cpg::{
    CpgCoupling, Drive, MATSUOKA_C1, MATSUOKA_C2, MATSUOKA_C3, MATSUOKA_H_I, MATSUOKA_H_O,
    MATSUOKA_TAU1, MATSUOKA_TAU2, Matsuoka,
};
use crate::symmetry::{Action, Measure, adjoint};

use crate::params::{ParamSpec, Params};
use crate::pose::Drawing;

use super::BouncingBall;
use super::bouncing_ball::{BALL_G, BALL_RESTITUTION};

use super::{EnergySupport, Ground, Model, ModelInfo, ModelKind, Motion, Symmetries};
use crate::analysis::CycleSpec;
use crate::hybrid::{Invariants, Mode};

/// Default restitution: high enough for a ±0.1 m paddle to sustain a bounce of 5.
const E: f64 = 0.98;
/// Default membrane time constant (s); sets the bounce period and so the height.
const TAU1: f64 = 0.330667;
/// Default input gain.
const H_I: f64 = 0.05;
/// Default output gain.
const H_O: f64 = 0.2;

/// Parameter table of [`BallCpg`]: the ball's, the CPG's (defaults found for an apex of 5,
/// see the module docs) and the paddle's range.
pub const BALL_CPG_PARAMS: &[ParamSpec] = &[
    BALL_G,
    ParamSpec {
        default: E,
        ..BALL_RESTITUTION
    },
    MATSUOKA_C1,
    MATSUOKA_C2,
    MATSUOKA_C3,
    ParamSpec {
        default: TAU1,
        ..MATSUOKA_TAU1
    },
    ParamSpec {
        default: 2.0 * TAU1,
        ..MATSUOKA_TAU2
    },
    ParamSpec {
        default: H_I,
        ..MATSUOKA_H_I
    },
    ParamSpec {
        default: H_O,
        ..MATSUOKA_H_O
    },
    ParamSpec::new(
        "paddle_limit",
        "m",
        0.1,
        1e-3,
        10.0,
        "the paddle moves within [-paddle_limit, paddle_limit] (thesis 3.4: 0.1)",
    ),
];

/// The coupled system this model is.
pub type BallCpgSystem = Coupled<BouncingBall, Matsuoka, CpgCoupling>;

/// A ball on a CPG-driven paddle: a [`Coupled`] ball and Matsuoka oscillator.
///
/// ```
/// use moit_core::models::{BallCpg, ModelKind};
///
/// let m = BallCpg::from_params(&ModelKind::BouncingBallCpg.default_params());
/// let x = m.drop_state(8.0);
/// // The CPG starts with s1 = c1/2: output h_o c1/2 = 0.1, at the top of the range.
/// assert_eq!(m.paddle(&x), [0.1, 0.0]);
/// // Height control: an apex 3 times higher, with the paddle's range 3 times wider.
/// let high = m.adjoint(3.0).unwrap();
/// assert!((high.paddle_range().1 - 0.3).abs() < 1e-15);
/// assert!((high.cpg().tau1 - 3f64.sqrt() * m.cpg().tau1).abs() < 1e-15);
/// ```
#[derive(Debug, Clone)]
pub struct BallCpg {
    /// The coupled system (ball, oscillator, coupling); every trait method delegates here.
    pub system: BallCpgSystem,
}

impl BallCpg {
    /// The thesis's coupling: input the ball's velocity, output the paddle's position
    /// within `[-paddle_limit, paddle_limit]`.
    pub fn coupling(cpg: Matsuoka, paddle_limit: f64) -> CpgCoupling {
        CpgCoupling {
            cpg,
            input_weights: vec![0.0, 1.0],
            d: Vec::new(),
            drive: Drive::Position,
            limits: Some((-paddle_limit, paddle_limit)),
        }
    }

    /// Couple `ball` and `cpg` with [`BallCpg::coupling`].
    pub fn new(ball: BouncingBall, cpg: Matsuoka, paddle_limit: f64) -> Result<Self, Error> {
        Self::with_coupling(ball, Self::coupling(cpg, paddle_limit))
    }

    /// Couple `ball` and the coupling's oscillator with a given coupling (a transformed
    /// one, say); the coupling must drive a position.
    pub fn with_coupling(ball: BouncingBall, coupling: CpgCoupling) -> Result<Self, Error> {
        if coupling.drive != Drive::Position {
            return Err(Error::Invalid {
                field: "coupling.drive".into(),
                message: "the CPG drives the paddle's position".into(),
            });
        }
        Ok(Self {
            system: Coupled::new(ball, coupling.cpg, coupling)?,
        })
    }

    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        let ball = BouncingBall {
            g: p.get("g"),
            restitution: p.get("restitution"),
        };
        let cpg = Matsuoka::from_params(p);
        let coupling = Self::coupling(cpg, p.get("paddle_limit"));
        Self {
            system: Coupled {
                plant: ball,
                oscillator: cpg,
                coupling,
            },
        }
    }

    /// The ball.
    pub fn ball(&self) -> &BouncingBall {
        &self.system.plant
    }

    /// The oscillator.
    pub fn cpg(&self) -> &Matsuoka {
        &self.system.oscillator
    }

    /// The coupling.
    pub fn coupling_of(&self) -> &CpgCoupling {
        &self.system.coupling
    }

    /// The paddle range `(min, max)`.
    pub fn paddle_range(&self) -> (f64, f64) {
        self.system.coupling.limits.unwrap_or((f64::MIN, f64::MAX))
    }

    /// Paddle position and velocity `[p, ṗ]` at state `x`, from the coupling (what the
    /// ball's guard and reset see).
    pub fn paddle(&self, x: &[f64]) -> [f64; 2] {
        let mut u = [0.0; 2];
        self.system
            .coupling
            .plant_input(0.0, &x[..2], &x[2..], &mut u);
        u
    }

    /// The state just after a bounce with ball velocity `q_dot` and CPG state `z`: the
    /// ball is at the paddle, `q = p(z)`. This is the embedding of the bounce section's
    /// free coordinates `(q̇, z)` into the state.
    pub fn after_bounce_state(&self, q_dot: f64, z: &[f64]) -> [f64; 6] {
        let mut x = [0.0, q_dot, z[0], z[1], z[2], z[3]];
        x[0] = self.paddle(&x)[0];
        x
    }

    /// A drop from rest at height `h` with the CPG at its start state.
    pub fn drop_state(&self, h: f64) -> [f64; 6] {
        let z = self.cpg().start_state();
        [h, 0.0, z[0], z[1], z[2], z[3]]
    }

    /// Height control (thesis 5.1.3): the adjoint transformation for the energy scaling
    /// `E ↦ ε² E` with `ε² = energy_factor`. The CPG gets `τ ↦ ε τ`, `h_i ↦ h_i / ε`,
    /// `h_o ↦ ε² h_o`, and the paddle range scales by `ε²`; the coupled system is
    /// conjugate to this one under `g_e = [ε² q, ε q̇]`, `t ↦ ε t`, so its apex is `ε²` times
    /// this one's.
    pub fn adjoint(&self, energy_factor: f64) -> Result<Self, Error> {
        let (_, coupling) = adjoint(
            self.cpg(),
            self.coupling_of(),
            &Self::energy_scaling(energy_factor),
            Measure::Velocity,
        )?;
        Self::with_coupling(*self.ball(), coupling)
    }

    /// The ball's energy scaling `g_e = [ε² q, ε q̇]`, `t ↦ ε t` with `ε² = energy_factor`
    /// (thesis 4.3), as an [`Action`] on the ball's coordinate.
    pub fn energy_scaling(energy_factor: f64) -> Action {
        let eps = energy_factor.sqrt();
        Action::energy_scaling(1, eps, energy_factor)
    }

    /// The ball and the paddle; the camera frames the current flight (its apex
    /// `q + q̇²/2g` changes only at bounces).
    pub(crate) fn draw_at(&self, x: &[f64]) -> Drawing {
        let paddle = self.paddle(x);
        let mut d = BouncingBall::draw_at(x, &paddle);
        let apex = x[0] + x[1] * x[1] / (2.0 * self.ball().g);
        d.focus = crate::pose::v2(0.0, 0.5 * apex.max(5.0));
        d
    }

    pub(crate) fn check_initial(&self, x: &[f64]) -> Result<(), Error> {
        let p = self.paddle(x)[0];
        if x[0] < p {
            return Err(Error::OutOfRange {
                field: "initial.q".into(),
                value: x[0],
                range: format!("[{p}, inf) m (above the paddle, at the CPG's output)"),
            });
        }
        Ok(())
    }
}

crate::hybrid::delegate_hybrid_system!([] BallCpg, |s| s.system);

/// The registry's adjoint ([`super::group`]): the ball from `p` with its CPG transformed
/// for the ball's action (an energy scaling: the position drive moves the paddle `a`
/// times as far, the velocity input is rescaled by `1/(a s)`).
fn adjoint_build(p: &Params, action: &Action) -> Result<Box<dyn Model>, Error> {
    let model = BallCpg::from_params(p);
    let (_, coupling) = adjoint(model.cpg(), model.coupling_of(), action, Measure::Velocity)?;
    Ok(Box::new(BallCpg::with_coupling(*model.ball(), coupling)?))
}

/// The registry's entry for `bouncing-ball-cpg`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "bouncing-ball-cpg",
    title: "ball on a CPG-driven paddle holding its height (thesis 3.4, fig. 3.11; 5.1.3)",
    params: BALL_CPG_PARAMS,
    dof: Some(1),
    motion: Motion::Bounce,
    ground: Ground::None,
    scenarios: &[
        ("ball-cpg", include_str!("../../scenarios/ball-cpg.toml")),
        (
            "ball-cpg-height-15",
            include_str!("../../scenarios/ball-cpg-height-15.toml"),
        ),
    ],
    build: |p, _| Ok(Box::new(BallCpg::from_params(p))),
    initial,
    cycle,
    symmetry: Symmetries {
        energy: Some(EnergySupport::Natural { posture: 2 }),
        time_shift: true,
        adjoint: Some(adjoint_build),
        ..Symmetries::NONE
    },
};

/// Dropped from rest at 8, the CPG at its start state (one neuron active).
fn initial(params: &Params, _: Option<&crate::terrain::Terrain>) -> (Mode, Vec<f64>) {
    (0, BallCpg::from_params(params).drop_state(8.0).to_vec())
}

/// Just after a bounce, free every component (the ball's height after a bounce is the
/// paddle's, fixed by the CPG state: the map then has one extra multiplier 0 across the
/// section), no distance.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(0, 0, 0, (0..6).collect(), None))
}

impl Model for BallCpg {
    fn kind(&self) -> ModelKind {
        ModelKind::BouncingBallCpg
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: paddle (m)", self.paddle(x)[0]))
    }
    /// The ball's energy per unit mass, `½ q̇² + g q` (the CPG has none).
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self.ball(), mode, &x[..2]))
    }
    /// The ball and the paddle at the clamped CPG output (`u` is unused: the system has
    /// no inputs).
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(x)
    }
    fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        vec![(0, 1)]
    }
}
