//! The torso walker's registry entries, `impl Model` and `impl Biped`.

use super::{KneedWalkerTorso, KneedWalkerTorsoCpg, N};
use crate::Error;
use crate::analysis::CycleSpec;
use crate::hybrid::{Invariants, Mode};
use crate::models::{
    Biped, Exactness, Ground, Model, ModelInfo, ModelKind, Motion, Support, Symmetries,
    add_velocity,
};
use crate::params::Params;
use crate::pose::Drawing;

/// The group actions: the walker's, with the speed exact only without the dampers and
/// with the control's reaction left out (a reaction on the stance leg is a force no
/// potential gives, so the speed action cannot scale it).
const SYMMETRY: Symmetries = Symmetries {
    speed: Some(Exactness::Approximate(
        "exact with torso_reaction = none and d_tor = d_arm = 0 (the dampers and the \
         stance reaction are not scaled)",
    )),
    ..Symmetries::walker(-1.0)
};

/// The registry's entry for `kneed-walker-torso`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "kneed-walker-torso",
    title: "kneed walker with a torso and arms (thesis 8.3.1)",
    params: super::KNEED_WALKER_TORSO_PARAMS,
    dof: Some(N),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[(
        "kneed-walker-torso",
        include_str!("../../../scenarios/kneed-walker-torso.toml"),
    )],
    build: |p, _| Ok(Box::new(KneedWalkerTorso::from_params(p)?)),
    initial: |p, _| match KneedWalkerTorso::from_params(p) {
        Ok(w) => w.default_initial(),
        Err(_) => KneedWalkerTorso::default().default_initial(),
    },
    cycle,
    symmetry: SYMMETRY,
};

/// The registry's entry for `kneed-walker-torso-cpg`.
pub(crate) const CPG_INFO: ModelInfo = ModelInfo {
    name: "kneed-walker-torso-cpg",
    title: "kneed walker with a torso, arms and a CPG at the hip (thesis 8.3.1, fig. 8.13)",
    params: super::KNEED_WALKER_TORSO_CPG_PARAMS,
    dof: Some(N),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[(
        "kneed-walker-torso-cpg",
        include_str!("../../../scenarios/kneed-walker-torso-cpg.toml"),
    )],
    build: |p, _| Ok(Box::new(KneedWalkerTorsoCpg::from_params(p)?)),
    initial: |p, _| match KneedWalkerTorsoCpg::from_params(p) {
        Ok(w) => w.default_initial(),
        Err(_) => KneedWalkerTorsoCpg::default_model().default_initial(),
    },
    cycle: cpg_cycle,
    symmetry: SYMMETRY,
};

/// Just after heel strike: the map starts knee-free, free on the angles and rates.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(
        KneedWalkerTorso::KNEE_LOCKED,
        KneedWalkerTorso::HEEL_STRIKE,
        KneedWalkerTorso::KNEE_FREE,
        (0..2 * N).collect(),
        Some(KneedWalkerTorso::X_FOOT),
    ))
}

/// As [`cycle`], the CPG's state free too.
fn cpg_cycle() -> Option<CycleSpec> {
    let mut free: Vec<usize> = (0..2 * N).collect();
    free.extend(KneedWalkerTorsoCpg::OSC..KneedWalkerTorsoCpg::OSC + 4);
    Some(CycleSpec::after_jump(
        KneedWalkerTorso::KNEE_LOCKED,
        KneedWalkerTorso::HEEL_STRIKE,
        KneedWalkerTorso::KNEE_FREE,
        free,
        Some(KneedWalkerTorso::X_FOOT),
    ))
}

/// [`add_velocity`], the locked knee kept locked and a clamped upper body kept still.
pub(crate) fn torso_pushed<M: Model + ?Sized>(
    w: &KneedWalkerTorso,
    model: &M,
    mode: Mode,
    x: &[f64],
    dv: &[f64],
) -> Result<Vec<f64>, Error> {
    let mut y = add_velocity(model, x, dv)?;
    if KneedWalkerTorso::is_knee_locked(mode) {
        y[N + 2] = y[N + 1];
    }
    if w.clamped {
        y[N + 3..2 * N].fill(0.0);
    }
    Ok(y)
}

impl Model for KneedWalkerTorso {
    is_mechanical!();
    fn kind(&self) -> ModelKind {
        ModelKind::KneedWalkerTorso
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self, mode, x))
    }
    fn draw(&self, mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(mode, x)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(mode, x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        KneedWalkerTorso::phase_pairs(self)
    }
    fn cycle_spec(&self) -> Option<CycleSpec> {
        cycle()
    }
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        torso_pushed(self, self, mode, x, delta_velocity)
    }
    fn biped(&self) -> Option<&dyn Biped> {
        Some(self)
    }
}

impl Model for KneedWalkerTorsoCpg {
    is_mechanical!();
    fn kind(&self) -> ModelKind {
        ModelKind::KneedWalkerTorsoCpg
    }
    /// The walker's shaped energy (the CPG has none).
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(
            self.walker(),
            mode,
            &x[..KneedWalkerTorso::DIM],
        ))
    }
    fn draw(&self, mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.walker().draw_at(mode, &x[..KneedWalkerTorso::DIM])
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(mode, x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.walker().phase_pairs()
    }
    fn cycle_spec(&self) -> Option<CycleSpec> {
        cpg_cycle()
    }
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        torso_pushed(self.walker(), self, mode, x, delta_velocity)
    }
    fn biped(&self) -> Option<&dyn Biped> {
        Some(self.walker())
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: hip torque (N m)", self.hip_torque(x)))
    }
}

impl Biped for KneedWalkerTorso {
    fn support(&self, mode: Mode, x: &[f64]) -> Support {
        let w = &self.legs;
        let foot = self.stance_foot(x);
        let (s, h) = self.swing_foot(mode, x);
        let (sg, cg) = w.slope.sin_cos();
        // (s, h) in the slope's frame: along it (cos γ, −sin γ), normal (sin γ, cos γ).
        let swing_foot = (foot.0 + s * cg + h * sg, foot.1 - s * sg + h * cg);
        let l = w.leg_length();
        let hip = (foot.0 - l * x[0].sin(), foot.1 + l * x[0].cos());
        let hip_velocity = (-l * x[0].cos() * x[N], -l * x[0].sin() * x[N]);
        Support {
            stance_foot: foot,
            swing_foot,
            hip,
            hip_velocity,
            thigh: w.thigh_length(),
            shank: w.shank_length(),
            mass: self.total_mass(),
            g: w.g,
            kinetic_energy: self.kinetic_energy(mode, x),
            slope: w.slope,
        }
    }
    fn is_heel_strike(&self, mode: Mode, guard: usize) -> bool {
        Self::is_knee_locked(mode) && guard == Self::HEEL_STRIKE
    }
    fn stance_angle_and_speed(&self, x: &[f64]) -> (f64, f64) {
        (x[0], -self.legs.leg_length() * x[0].cos() * x[N])
    }
    fn post_strike(&self, reference: &[f64], q1_dot: f64, swing_dot: f64, x_foot: f64) -> Vec<f64> {
        let mut x = reference.to_vec();
        let q2 = -2.0 * self.legs.slope - reference[0];
        x[1] = q2;
        x[2] = q2;
        x[N] = q1_dot;
        x[N + 1] = swing_dot;
        x[N + 2] = swing_dot;
        x[Self::X_FOOT] = x_foot;
        x[Self::STEP_TIME] = 0.0;
        x
    }
    fn step_length(&self, x: &[f64]) -> f64 {
        2.0 * self.legs.leg_length() * (0.5 * (x[0] - x[1])).sin().abs()
    }
    fn leg_length(&self) -> f64 {
        self.legs.leg_length()
    }
}

impl KneedWalkerTorso {
    /// The default initial `(mode, state)`: the stored passive gait of the default torso
    /// walker just after heel strike ([`Self::PASSIVE_FIXED_POINT`]), the swing leg on the
    /// current slope; the upper body at its stored angles and rates.
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let c = Self::PASSIVE_FIXED_POINT;
        let mut x = self.post_heel_strike_state(c[0], c[N], c[N + 1]).to_vec();
        x[3..N].copy_from_slice(&c[3..N]);
        x[N + 3..2 * N].copy_from_slice(&c[N + 3..2 * N]);
        if self.clamped {
            x[N + 3..2 * N].fill(0.0);
        }
        (Self::KNEE_FREE, x)
    }

    /// The default parameters' initial state (for a registry entry whose parameters
    /// fail to build: the build then reports the error).
    pub fn default_params() -> Params {
        Params::defaults("kneed-walker-torso", super::KNEED_WALKER_TORSO_PARAMS)
    }
}
