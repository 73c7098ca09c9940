//! The stance models' parameter tables, registry entries and `impl Model`s: `stance`
//! (optionally under the fast-convergence supervisor) and `stance-cpg` (entrained by a
//! Matsuoka CPG, thesis 7.2.1).
//!
//! **The CPG's gains** (thesis 7.2.1 gives none; `../shared/SPEC-CH5-7-8.md` §2.3):
//! `u_i = h_i q` (the centre's position), the output a leg torque `τ = h_o ([s1]⁺ − [s2]⁺)`
//! entering as `q̈ += τ / (m h)`. `τ1` is set so that the free CPG's period is the
//! stance's `2π/ω0` (`τ1 = 0.1 × 1.978 / 0.8973 = 0.2204 s`, `τ2 = 2 τ1`). On the
//! undamped spring the CPG's torque at resonance only pumps energy in: every gain tried
//! (`h_i` 0.3-10, `h_o` 0.05-0.4) either fell or grew without settling, so the entrained
//! stance has viscous damping **[choice]** (the legs' and muscles' losses the thesis's
//! "without damping effects" sets aside). A grid over `damping ∈ {0.1, 0.3, 0.6, 1}`,
//! `h_i ∈ {0.3, 1, 3, 10}`, `h_o ∈ {0.05 … 1.5}` from `(0, 0.3 m/s)` kept the points whose
//! cycle settles (the amplitude over 60-65 s and 75-80 s agree to 1e-6) with an amplitude
//! of 0.2-0.5 `q_s`, ranked by how fast they settle and by the thesis's claim (the largest
//! centre speed that does not fall, with the CPG over without, near 1). The choice,
//! `damping = 0.6`, `h_i = 1`, `h_o = 0.7 N m`: amplitude 0.1057 m (0.37 `q_s`), settled
//! within 20 periods; `damping = 1` settles faster but its CPG costs 10 % of the largest
//! start speed, `0.3` settles too slowly (3e-4 after 20 periods).

use crate::Error;
use crate::compose::Coupled;
use crate::cpg::{
    CpgCoupling, Drive, MATSUOKA_C1, MATSUOKA_C2, MATSUOKA_C3, MATSUOKA_H_I, MATSUOKA_H_O,
    MATSUOKA_TAU1, MATSUOKA_TAU2, Matsuoka,
};
use crate::hybrid::{Invariants, Mode};
use crate::params::{ParamGroup, ParamSpec, Params};
use crate::pose::Drawing;
use crate::supervisor::FastConvergence;
use crate::symmetry::{Action, Measure, adjoint};

use super::super::group::GroupValues;
use super::super::{
    EnergySupport, Exactness, Ground, Model, ModelInfo, ModelKind, Motion, Symmetries,
};
use super::Stance;

const H: ParamSpec = ParamSpec::new(
    "h",
    "m",
    0.9717,
    0.05,
    3.0,
    "hip height, constant (Stephens & Atkeson 2009); default: the kneed walker's at heel strike",
);
const D: ParamSpec = ParamSpec::new(
    "d",
    "m",
    0.4727,
    1e-3,
    3.0,
    "distance between the feet; default: the kneed walker's step on the 0.0504 slope",
);
const FOOT: ParamSpec = ParamSpec::new(
    "foot",
    "m",
    0.05,
    0.0,
    0.5,
    "half-length of a foot: single support reaches q_ds + foot",
);
const OMEGA0: ParamSpec = ParamSpec::new(
    "omega0",
    "rad/s",
    0.0,
    0.0,
    100.0,
    "double-support frequency of the closed loop; 0: sqrt(g/h)",
);
const OMEGA_SS: ParamSpec = ParamSpec::new(
    "omega_ss",
    "rad/s",
    0.0,
    0.0,
    100.0,
    "single-support frequency (the force stays continuous); 0: omega0",
);
const REGION: ParamSpec = ParamSpec::choice(
    "region",
    &["proportional", "geometric"],
    "support region: proportional (q_ds = d/2, thesis l.2184) or geometric (both straight legs reach their feet, 7.3.1)",
);
const L_T: ParamSpec = ParamSpec::new(
    "l_t",
    "m",
    0.5,
    0.01,
    5.0,
    "thigh length (drawing, geometric rule)",
);
const L_S: ParamSpec = ParamSpec::new(
    "l_s",
    "m",
    0.5,
    0.01,
    5.0,
    "shank length (drawing, geometric rule)",
);
const G: ParamSpec = ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity");
const M: ParamSpec = ParamSpec::new(
    "m",
    "kg",
    1.6,
    1e-3,
    1e3,
    "mass (the kneed walker's total): turns a leg torque into an acceleration",
);
const DAMPING: ParamSpec = ParamSpec::new(
    "damping",
    "1/s",
    0.0,
    0.0,
    100.0,
    "viscous damping c: q'' -= c q' (0 in the thesis's model)",
)
.live();
const SCHEDULE: ParamSpec = ParamSpec::choice(
    "schedule",
    &["none", "fast"],
    "fast: thesis 7.2.2's fast convergence (eps_speed on the outward quarters, eps_energy on the inward ones)",
)
.in_group(ParamGroup::Control);
const EPS_SPEED: ParamSpec = ParamSpec::new(
    "eps_speed",
    "1",
    1.6,
    0.1,
    10.0,
    "fast convergence: the speed action on the outward quarters",
)
.live();
const EPS_ENERGY: ParamSpec = ParamSpec::new(
    "eps_energy",
    "1",
    0.8,
    0.1,
    10.0,
    "fast convergence: the energy action on the inward quarters (< 1 shrinks the wobble)",
)
.live();

/// Parameter table of [`Stance`].
pub const STANCE_PARAMS: &[ParamSpec] = &[
    H, D, FOOT, OMEGA0, OMEGA_SS, REGION, L_T, L_S, G, M, DAMPING, SCHEDULE, EPS_SPEED, EPS_ENERGY,
];

/// Default `τ1` of the entrained stance: the free CPG's period `2π/ω0` (1.978 s).
const TAU1: f64 = 0.2204;
/// Default input gain (1/m).
const H_I: f64 = 1.0;
/// Default output gain (N m).
const H_O: f64 = 0.7;
/// Default damping of the entrained stance (1/s).
const CPG_DAMPING: f64 = 0.6;

/// Parameter table of [`StanceCpg`]: the stance's body and the CPG's.
pub const STANCE_CPG_PARAMS: &[ParamSpec] = &[
    H,
    D,
    FOOT,
    OMEGA0,
    OMEGA_SS,
    REGION,
    L_T,
    L_S,
    G,
    M,
    DAMPING.with_default(CPG_DAMPING),
    MATSUOKA_C1,
    MATSUOKA_C2,
    MATSUOKA_C3,
    MATSUOKA_TAU1.with_default(TAU1),
    MATSUOKA_TAU2.with_default(2.0 * TAU1),
    MATSUOKA_H_I.with_default(H_I),
    MATSUOKA_H_O.with_default(H_O),
];

/// The coupled system of [`StanceCpg`].
pub type StanceCpgSystem = Coupled<Stance, Matsuoka, CpgCoupling>;

/// The stance entrained by a Matsuoka CPG (thesis 7.2.1): input the centre's position,
/// output a leg torque.
#[derive(Debug, Clone)]
pub struct StanceCpg {
    /// The coupled system.
    pub system: StanceCpgSystem,
}

impl StanceCpg {
    /// The thesis's coupling: `u_i = q`, the torque entering as `q̈ += τ/(m h)`.
    pub fn coupling(stance: &Stance, cpg: Matsuoka) -> CpgCoupling {
        CpgCoupling {
            cpg,
            input_weights: vec![1.0, 0.0],
            d: vec![1.0 / (stance.m * stance.h)],
            drive: Drive::Force,
            limits: None,
        }
    }

    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Result<Self, Error> {
        let stance = Stance::from_params(p)?;
        let cpg = Matsuoka::from_params(p);
        Self::new(stance, cpg)
    }

    /// Couple a stance and a CPG.
    pub fn new(stance: Stance, cpg: Matsuoka) -> Result<Self, Error> {
        let coupling = Self::coupling(&stance, cpg);
        Ok(Self {
            system: Coupled::new(stance, cpg, coupling)?,
        })
    }

    /// The stance.
    pub fn stance(&self) -> &Stance {
        &self.system.plant
    }

    /// The CPG.
    pub fn cpg(&self) -> &Matsuoka {
        &self.system.oscillator
    }

    /// The leg torque `τ` at state `x` (N m).
    pub fn torque(&self, x: &[f64]) -> f64 {
        self.cpg().output(&x[2..6])
    }
}

crate::hybrid::delegate_hybrid_system!([] StanceCpg, |s| s.system);

// The stance's mechanics, so the group actions act on the entrained stance too.
crate::hybrid::delegate_mechanical!(StanceCpg, |s| s.stance());

/// The registry's build of `stance`: the model, or under the supervisor with
/// `schedule = fast` (whose outward quarters are the speed action: the group's `speed`
/// must then stay 1).
fn build(p: &Params) -> Result<Box<dyn Model>, Error> {
    let stance = Stance::from_params(p)?;
    if p.get("schedule") == 0.0 {
        return Ok(Box::new(stance));
    }
    let g = GroupValues::of(p);
    if g.speed != 1.0 || g.energy != 1.0 {
        return Err(Error::Invalid {
            field: "params.speed".into(),
            message: "with schedule = fast the supervisor applies the actions (eps_speed, eps_energy): leave speed and energy at 1".into(),
        });
    }
    Ok(Box::new(FastConvergence::new(
        stance,
        0,
        p.get("eps_speed"),
        p.get("eps_energy"),
    )?))
}

/// A wobble from the centre at 0.5 m/s, inside the basin (`ω0 q_s = 0.91 m/s`).
fn initial(p: &Params, _: Option<&crate::terrain::Terrain>) -> (Mode, Vec<f64>) {
    let x = vec![0.0, 0.5];
    let mode = match Stance::from_params(p) {
        Ok(s) if p.get("schedule") == 1.0 => 2 * s.mode_of(&x),
        Ok(s) => s.mode_of(&x),
        Err(_) => 0,
    };
    (mode, x)
}

/// The speed action (pure time scaling: exact without damping), the natural energy
/// scaling (exact where `V` is quadratic) and the time shift.
const STANCE_SYMMETRY: Symmetries = Symmetries {
    speed: Some(Exactness::ExactWhenZero {
        key: "damping",
        doc: "speed action t -> t/eps, q_dot -> eps q_dot, u = (1 - eps^2) grad V (thesis 4.10, fig. 7.5): stretches the portrait and the basin along q_dot; exact for damping = 0 (viscous damping does not scale with time)",
    }),
    energy: Some(EnergySupport::Natural { posture: 1 }),
    time_shift: true,
    ..Symmetries::NONE
};

/// The registry's entry for `stance`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "stance",
    title: "stance: a point mass over two feet, double and single support (thesis 7.1-7.2)",
    params: STANCE_PARAMS,
    dof: Some(1),
    motion: Motion::Stand,
    ground: Ground::None,
    scenarios: &[
        ("stance", include_str!("../../../scenarios/stance.toml")),
        (
            "stance-speed",
            include_str!("../../../scenarios/stance-speed.toml"),
        ),
        (
            "stance-fast",
            include_str!("../../../scenarios/stance-fast.toml"),
        ),
    ],
    build: |p, _| build(p),
    initial,
    cycle: super::super::without_cycle,
    symmetry: STANCE_SYMMETRY,
};

/// The registry's adjoint of `stance-cpg`: `τ ↦ τ/s`, `h_i ↦ h_i/a` (the input is a
/// position), `h_o ↦ a s² h_o` (a force drive).
fn adjoint_build(p: &Params, action: &Action) -> Result<Box<dyn Model>, Error> {
    let model = StanceCpg::from_params(p)?;
    let (cpg, _) = adjoint(
        model.cpg(),
        &model.system.coupling,
        action,
        Measure::Position,
    )?;
    Ok(Box::new(StanceCpg::new(*model.stance(), cpg)?))
}

/// The entrained cycle is sampled where the hip passes mid-stance moving forward
/// (`q = 0` rising), free on `q̇` and the CPG's state.
fn cpg_cycle() -> Option<crate::analysis::CycleSpec> {
    Some(crate::analysis::CycleSpec {
        section: crate::analysis::Section::Plane {
            index: 0,
            value: 0.0,
            direction: crate::hybrid::Direction::Rising,
        },
        free: vec![1, 2, 3, 4, 5],
        mode: super::DS,
        distance: None,
    })
}

/// The registry's entry for `stance-cpg`.
pub(crate) const CPG_INFO: ModelInfo = ModelInfo {
    name: "stance-cpg",
    title: "stance entrained by a Matsuoka CPG: input the centre, output a leg torque (thesis 7.2.1)",
    params: STANCE_CPG_PARAMS,
    dof: Some(1),
    motion: Motion::Stand,
    ground: Ground::None,
    scenarios: &[(
        "stance-entrained",
        include_str!("../../../scenarios/stance-entrained.toml"),
    )],
    build: |p, _| Ok(Box::new(StanceCpg::from_params(p)?)),
    initial: |p, _| {
        let z = Matsuoka::from_params(p).start_state();
        (0, vec![0.0, 0.3, z[0], z[1], z[2], z[3]])
    },
    cycle: cpg_cycle,
    symmetry: Symmetries {
        adjoint: Some(adjoint_build),
        ..STANCE_SYMMETRY
    },
};

impl Model for Stance {
    is_mechanical!();
    fn kind(&self) -> ModelKind {
        ModelKind::Stance
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self, mode, x))
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(x)
    }
    fn mode_at(&self, _mode: Mode, x: &[f64]) -> Mode {
        self.mode_of(x)
    }
    fn as_stance(&self) -> Option<&Stance> {
        Some(self)
    }
}

impl Model for FastConvergence<Stance> {
    fn kind(&self) -> ModelKind {
        ModelKind::Stance
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(&self.plant, mode / 2, x))
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.plant.draw_at(x)
    }
    fn mode_at(&self, _mode: Mode, x: &[f64]) -> Mode {
        self.mode_for(self.plant.mode_of(x), x)
    }
    fn as_stance(&self) -> Option<&Stance> {
        Some(&self.plant)
    }
}

impl Model for StanceCpg {
    is_mechanical!();
    fn kind(&self) -> ModelKind {
        ModelKind::StanceCpg
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self.stance(), mode, &x[..2]))
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.stance().draw_at(x)
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: leg torque (N m)", self.torque(x)))
    }
    fn mode_at(&self, _mode: Mode, x: &[f64]) -> Mode {
        self.stance().mode_of(x)
    }
    fn as_stance(&self) -> Option<&Stance> {
        Some(self.stance())
    }
}
