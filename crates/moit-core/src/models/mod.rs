//! The models of moit and their registry.
//!
//! [`ModelKind`] is the one place that lists the models: the CLI's `moit models`, the
//! app's model picker, scenario files and the benches all go through it. Adding a model
//! means one new file here and one arm in each `match` below.
//!
//! ```
//! use moit_core::models::ModelKind;
//!
//! let kind = ModelKind::from_name("rimless-wheel").unwrap();
//! let model = kind.build(&kind.default_params()).unwrap();
//! assert_eq!(model.state_name(1), "theta_dot");
//! assert!(ModelKind::from_name("rimless-whel").unwrap_err().to_string().contains("rimless-wheel"));
//! ```

mod ball_cpg;
mod bouncing_ball;
mod compass_gait;
mod duffing;
mod kneed_walker;
mod rimless_wheel;
mod ship;
mod simplest_walker;
mod spring;
pub mod walker_actions;
pub mod walker_cpg;

pub use ball_cpg::{BALL_CPG_PARAMS, BallCpg, BallCpgSystem};
pub use bouncing_ball::{BOUNCING_BALL_PARAMS, BouncingBall};
pub use compass_gait::{ARC_FOOT_WALKER_PARAMS, COMPASS_GAIT_PARAMS, CompassGait};
pub use duffing::{DUFFING_PARAMS, Duffing};
pub use kneed_walker::{KNEED_WALKER_PARAMS, KneedWalker, LegMasses};
pub use rimless_wheel::{RIMLESS_WHEEL_PARAMS, RimlessWheel, WheelFate};
pub use ship::{SHIP_PARAMS, Ship};
pub use simplest_walker::{SIMPLEST_WALKER_PARAMS, SimplestWalker};
pub use spring::{DAMPED_SPRING_PARAMS, DampedSpring, MASS_SPRING_PARAMS, MassSpring};
pub use walker_cpg::{KNEED_WALKER_CPG_PARAMS, KneedWalkerCpg, KneedWalkerCpgSystem};

use crate::Error;
use crate::hybrid::{HybridSystem, Invariants, Mode};
use crate::params::{ParamSpec, Params};
use crate::pose::Drawing;
use crate::sim::Simulation;
use crate::terrain::{KNEED_WALKER_TERRAIN_PARAMS, Terrain, TerrainWalker};

/// A model as the fronts use it: a hybrid system that can also report its energy, draw
/// itself and check an initial state. Object safe: fronts hold `Box<dyn Model>`.
pub trait Model: HybridSystem + Send + Sync {
    /// Which model this is.
    fn kind(&self) -> ModelKind;
    /// Total energy, for models that have one.
    fn energy(&self, _mode: Mode, _x: &[f64]) -> Option<f64> {
        None
    }
    /// The configuration in world coordinates (Y up) for drawing; `u` is the input.
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing;
    /// Check that `(mode, x)` is a valid initial state; the error names the field and
    /// the allowed range.
    fn check_state(&self, _mode: Mode, _x: &[f64]) -> Result<(), Error> {
        Ok(())
    }
    /// Number of generalised coordinates when the state is laid out `[q, q̇, extras…]`
    /// (what a push adds velocity to); `None` for systems without that layout.
    fn dof(&self) -> Option<usize> {
        None
    }
    /// For models coupled to a CPG: the CPG's output at state `x`, with its name and unit
    /// (`"CPG output: hip torque (N m)"`), for plots and traces.
    fn cpg_output(&self, _x: &[f64]) -> Option<(&'static str, f64)> {
        None
    }
    /// Pairs of state indices `(q, q̇)` that make phase portraits.
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        vec![(0, 1)]
    }
    /// The terrain, for models that walk one.
    fn terrain(&self) -> Option<&Terrain> {
        None
    }
    /// Where this model's limit cycle is sampled ([`crate::metrics::CycleSpec`]): the
    /// kind's ([`crate::metrics::cycle_spec`]) unless the parameters change it (a kneed
    /// walker with unbalanced legs returns after two steps).
    fn cycle_spec(&self) -> Option<crate::metrics::CycleSpec> {
        crate::metrics::cycle_spec(self.kind())
    }
    /// The state after a push (a pull: negative entries) that adds `delta_velocity` to
    /// the generalised velocities of `(mode, x)` (the components `dof..2 dof`). Modes
    /// with constraints keep them: in a kneed walker's knee-locked mode the shank moves
    /// with the thigh, so `q̇3` gets `q̇2`'s change. Errors name the field.
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        let _ = mode;
        add_velocity(self, x, delta_velocity)
    }
    /// The velocity change of a unit push *forward*: `+1` or `-1` on the first velocity,
    /// whichever moves the drawing's focus (a walker's hip) towards `+x` when the first
    /// coordinate moves that way (a walker's stance angle grows backwards). `None` for
    /// models without velocity coordinates.
    fn forward_push(&self, mode: Mode, x: &[f64], u: &[f64]) -> Option<Vec<f64>> {
        let dof = self.dof()?;
        let mut y = x.to_vec();
        let h = 1e-4;
        y[0] = x[0] + h;
        let ahead = self.draw(mode, &y, u).focus.x;
        y[0] = x[0] - h;
        let behind = self.draw(mode, &y, u).focus.x;
        let mut dv = vec![0.0; dof];
        dv[0] = if ahead < behind { -1.0 } else { 1.0 };
        Some(dv)
    }
}

/// `x` with `dv` added to its velocities `dof..2 dof` (the default [`Model::pushed`]).
fn add_velocity<M: Model + ?Sized>(model: &M, x: &[f64], dv: &[f64]) -> Result<Vec<f64>, Error> {
    let dof = model.dof().ok_or_else(|| Error::Invalid {
        field: "push".into(),
        message: format!(
            "model '{}' has no velocity coordinates to push",
            model.kind()
        ),
    })?;
    if dv.len() != dof {
        return Err(Error::Dimension {
            field: "push".into(),
            expected: dof,
            got: dv.len(),
        });
    }
    if let Some(k) = dv.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite {
            field: format!("push[{k}]"),
        });
    }
    let mut y = x.to_vec();
    for (k, v) in dv.iter().enumerate() {
        y[dof + k] += v;
    }
    Ok(y)
}

/// The kind's spec, with the section moved to the right leg's heel strike when the legs
/// differ: the cycle then starts and ends with the left leg in stance (two steps).
fn kneed_cycle_spec(
    w: &KneedWalker,
    spec: Option<crate::metrics::CycleSpec>,
) -> Option<crate::metrics::CycleSpec> {
    let mut spec = spec?;
    if w.alpha_b != 1.0 {
        spec.section = crate::analysis::Section::Event {
            mode: KneedWalker::KNEE_LOCKED_RIGHT,
            guard: KneedWalker::HEEL_STRIKE,
        };
    }
    Some(spec)
}

/// [`add_velocity`] for the kneed walkers: in the knee-locked mode the knee stays locked.
fn kneed_pushed<M: Model + ?Sized>(
    model: &M,
    mode: Mode,
    x: &[f64],
    dv: &[f64],
) -> Result<Vec<f64>, Error> {
    let mut y = add_velocity(model, x, dv)?;
    if KneedWalker::is_knee_locked(mode) {
        y[5] = y[4];
    }
    Ok(y)
}

/// Push (or pull) a running simulation: [`Model::pushed`] at its current mode and state,
/// and the run goes on from there. The one push of moit: the app's buttons, the game API
/// ([`crate::game::Character::push`]) and the tests all come here.
///
/// ```
/// use moit_core::models::{push, Model};
/// use moit_core::scenario::Scenario;
///
/// let mut sim = Scenario::builtin("kneed-walker-cpg").unwrap().simulation().unwrap();
/// sim.run_until(1.0, &mut ());
/// let forward = sim.system().forward_push(sim.mode(), sim.state(), sim.input()).unwrap();
/// assert_eq!(forward, [-1.0, 0.0, 0.0]); // the stance leg rotates faster forward
/// let before = sim.state()[3];
/// push(&mut sim, &[-0.1, 0.0, 0.0]).unwrap();
/// assert!((sim.state()[3] - (before - 0.1)).abs() < 1e-15);
/// assert!(push(&mut sim, &[0.1]).unwrap_err().to_string().contains("push"));
/// ```
pub fn push<M, S>(sim: &mut Simulation<S>, delta_velocity: &[f64]) -> Result<(), Error>
where
    M: Model + ?Sized,
    S: HybridSystem + std::ops::Deref<Target = M>,
{
    let mode = sim.mode();
    let x = sim.system().pushed(mode, sim.state(), delta_velocity)?;
    sim.set_state(mode, &x)
}

/// Every model of moit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// [`MassSpring`], thesis eq. 1.5.
    MassSpring,
    /// [`DampedSpring`], thesis fig. 3.4.
    DampedSpring,
    /// [`Duffing`], thesis eq. 3.3.
    Duffing,
    /// [`Ship`], thesis eq. 1.4.
    Ship,
    /// [`RimlessWheel`], thesis 1.3.5.
    RimlessWheel,
    /// [`BouncingBall`], thesis eq. 3.7.
    BouncingBall,
    /// [`BallCpg`], thesis 3.4 (fig. 3.11) and 5.1.3.
    BouncingBallCpg,
    /// [`CompassGait`], thesis 8.2.1 (fig. 8.1).
    CompassGait,
    /// [`CompassGait`] with arc feet of radius `R`, thesis fig. 8.2.
    ArcFootWalker,
    /// [`SimplestWalker`] (Garcia et al. 1998).
    SimplestWalker,
    /// [`KneedWalker`], thesis 6.1 (fig. 6.2) and appendix A.
    KneedWalker,
    /// [`KneedWalkerCpg`], thesis 6.2 (the kneed walker with a CPG at the hip).
    KneedWalkerCpg,
    /// [`TerrainWalker`] of the entrained walker with the look-ahead offset controller,
    /// thesis 6.4.2 (fig. 6.41-6.45).
    KneedWalkerTerrain,
}

impl ModelKind {
    /// All models, in the order fronts list them.
    pub const ALL: &'static [ModelKind] = &[
        ModelKind::MassSpring,
        ModelKind::DampedSpring,
        ModelKind::Duffing,
        ModelKind::Ship,
        ModelKind::RimlessWheel,
        ModelKind::BouncingBall,
        ModelKind::BouncingBallCpg,
        ModelKind::CompassGait,
        ModelKind::ArcFootWalker,
        ModelKind::SimplestWalker,
        ModelKind::KneedWalker,
        ModelKind::KneedWalkerCpg,
        ModelKind::KneedWalkerTerrain,
    ];

    /// Kebab-case name used in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::MassSpring => "mass-spring",
            ModelKind::DampedSpring => "damped-spring",
            ModelKind::Duffing => "duffing",
            ModelKind::Ship => "ship",
            ModelKind::RimlessWheel => "rimless-wheel",
            ModelKind::BouncingBall => "bouncing-ball",
            ModelKind::BouncingBallCpg => "bouncing-ball-cpg",
            ModelKind::CompassGait => "compass-gait",
            ModelKind::ArcFootWalker => "arc-foot-walker",
            ModelKind::SimplestWalker => "simplest-walker",
            ModelKind::KneedWalker => "kneed-walker",
            ModelKind::KneedWalkerCpg => "kneed-walker-cpg",
            ModelKind::KneedWalkerTerrain => "kneed-walker-terrain",
        }
    }

    /// One-line description with its place in the thesis.
    pub fn title(self) -> &'static str {
        match self {
            ModelKind::MassSpring => "mass-spring m q'' + k q = u (thesis eq. 1.5, 1.3.4)",
            ModelKind::DampedSpring => "damped spring m q'' + c q' + k q = u (thesis fig. 3.4)",
            ModelKind::Duffing => "Duffing oscillator q'' + q + q^3 = 0 (thesis eq. 3.3)",
            ModelKind::Ship => "floating ship J q'' + d q' = -W GM sin q (thesis eq. 1.4, 1.3.3)",
            ModelKind::RimlessWheel => "rimless wheel on a slope (thesis 1.3.5)",
            ModelKind::BouncingBall => "ball bouncing on a paddle (thesis eq. 3.7, 3.4)",
            ModelKind::BouncingBallCpg => {
                "ball on a CPG-driven paddle holding its height (thesis 3.4, fig. 3.11; 5.1.3)"
            }
            ModelKind::CompassGait => {
                "compass gait on a slope (thesis 8.2.1, fig. 8.1; Goswami et al. 1998)"
            }
            ModelKind::ArcFootWalker => "arc-foot walker (thesis fig. 8.2; McGeer 1990)",
            ModelKind::SimplestWalker => "simplest walking model (Garcia et al. 1998)",
            ModelKind::KneedWalker => {
                "passive walker with knees on a slope (thesis 6.1, appendix A)"
            }
            ModelKind::KneedWalkerCpg => {
                "kneed walker with a CPG at the hip, on level ground (thesis 6.2)"
            }
            ModelKind::KneedWalkerTerrain => {
                "entrained kneed walker on terrain, look-ahead offset controller (thesis 6.4.2)"
            }
        }
    }

    /// The parameter table.
    pub fn params(self) -> &'static [ParamSpec] {
        match self {
            ModelKind::MassSpring => MASS_SPRING_PARAMS,
            ModelKind::DampedSpring => DAMPED_SPRING_PARAMS,
            ModelKind::Duffing => DUFFING_PARAMS,
            ModelKind::Ship => SHIP_PARAMS,
            ModelKind::RimlessWheel => RIMLESS_WHEEL_PARAMS,
            ModelKind::BouncingBall => BOUNCING_BALL_PARAMS,
            ModelKind::BouncingBallCpg => BALL_CPG_PARAMS,
            ModelKind::CompassGait => COMPASS_GAIT_PARAMS,
            ModelKind::ArcFootWalker => ARC_FOOT_WALKER_PARAMS,
            ModelKind::SimplestWalker => SIMPLEST_WALKER_PARAMS,
            ModelKind::KneedWalker => KNEED_WALKER_PARAMS,
            ModelKind::KneedWalkerCpg => KNEED_WALKER_CPG_PARAMS,
            ModelKind::KneedWalkerTerrain => KNEED_WALKER_TERRAIN_PARAMS,
        }
    }

    /// Parameters at their defaults.
    pub fn default_params(self) -> Params {
        Params::defaults(self.name(), self.params())
    }

    /// Whether the model walks a [`Terrain`] (given by scenario files' `[[terrain]]`).
    pub fn walks_terrain(self) -> bool {
        self == ModelKind::KneedWalkerTerrain
    }

    /// A sensible initial `(mode, state)` for these parameters (on the model's default
    /// terrain, for a model that walks one).
    pub fn default_initial(self, params: &Params) -> (Mode, Vec<f64>) {
        self.default_initial_on(params, None)
    }

    /// [`ModelKind::default_initial`] on `terrain` (`None`: the default terrain; ignored
    /// by models that walk none).
    pub fn default_initial_on(
        self,
        params: &Params,
        terrain: Option<&Terrain>,
    ) -> (Mode, Vec<f64>) {
        match self {
            ModelKind::MassSpring | ModelKind::DampedSpring | ModelKind::Duffing => {
                (0, vec![1.0, 0.0])
            }
            ModelKind::Ship => (0, vec![2.5, 0.0]),
            ModelKind::RimlessWheel => {
                // Just after a strike, rolling a little faster than the steady speed.
                let w = RimlessWheel::from_params(params);
                let speed = w.steady_speed().map_or(1.5, |s| (1.4 * s).max(1.0));
                (0, w.post_strike_state(speed).to_vec())
            }
            ModelKind::BouncingBall => (0, vec![5.0, 0.0]),
            ModelKind::BouncingBallCpg => {
                // Dropped from rest at 8, the CPG at its start state (one neuron active).
                (0, BallCpg::from_params(params).drop_state(8.0).to_vec())
            }
            ModelKind::CompassGait | ModelKind::ArcFootWalker => {
                // A start on the passive cycle (found by continuation from Goswami's).
                (0, CompassGait::from_params(params).walking_start().to_vec())
            }
            ModelKind::SimplestWalker => {
                let (t, td) = SimplestWalker::GARCIA_LONG_PERIOD;
                (0, SimplestWalker::post_strike_state(t, td).to_vec())
            }
            ModelKind::KneedWalker => KneedWalker::from_params(params).default_initial(),
            ModelKind::KneedWalkerCpg => KneedWalkerCpg::from_params(params).default_initial(),
            ModelKind::KneedWalkerTerrain => {
                let terrain = terrain.cloned().unwrap_or_else(Terrain::hills);
                TerrainWalker::<KneedWalkerCpg>::from_params(params, terrain).default_initial()
            }
        }
    }

    /// Look a model up by name; the error lists the known names.
    pub fn from_name(name: &str) -> Result<Self, Error> {
        Self::ALL
            .iter()
            .copied()
            .find(|k| k.name() == name)
            .ok_or_else(|| Error::UnknownModel {
                name: name.to_string(),
                known: Self::ALL
                    .iter()
                    .map(|k| k.name())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Build the model from parameters (which must belong to this model), on its default
    /// terrain if it walks one.
    pub fn build(self, params: &Params) -> Result<Box<dyn Model>, Error> {
        self.build_on(params, None)
    }

    /// Build the model on `terrain` (`None`: the default, [`Terrain::hills`]). A terrain
    /// given to a model that walks none is an error.
    pub fn build_on(
        self,
        params: &Params,
        terrain: Option<&Terrain>,
    ) -> Result<Box<dyn Model>, Error> {
        if terrain.is_some() && !self.walks_terrain() {
            return Err(Error::Invalid {
                field: "terrain".into(),
                message: format!(
                    "'{}' walks no terrain (models that do: {})",
                    self.name(),
                    Self::ALL
                        .iter()
                        .filter(|k| k.walks_terrain())
                        .map(|k| k.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
        if params.model() != self.name() {
            return Err(Error::Invalid {
                field: "params".into(),
                message: format!(
                    "parameters of '{}' given to '{}'",
                    params.model(),
                    self.name()
                ),
            });
        }
        Ok(match self {
            ModelKind::MassSpring => Box::new(MassSpring::from_params(params)),
            ModelKind::DampedSpring => Box::new(DampedSpring::from_params(params)),
            ModelKind::Duffing => Box::new(Duffing::from_params(params)),
            ModelKind::Ship => Box::new(Ship::from_params(params)),
            ModelKind::RimlessWheel => Box::new(RimlessWheel::from_params(params)),
            ModelKind::BouncingBall => Box::new(BouncingBall::from_params(params)),
            ModelKind::BouncingBallCpg => Box::new(BallCpg::from_params(params)),
            ModelKind::CompassGait | ModelKind::ArcFootWalker => {
                let w = CompassGait::from_params(params);
                w.check_params()?;
                Box::new(w)
            }
            ModelKind::SimplestWalker => Box::new(SimplestWalker::from_params(params)),
            ModelKind::KneedWalker => Box::new(KneedWalker::from_params(params)),
            ModelKind::KneedWalkerCpg => Box::new(KneedWalkerCpg::from_params(params)),
            ModelKind::KneedWalkerTerrain => {
                let terrain = terrain.cloned().unwrap_or_else(Terrain::hills);
                Box::new(TerrainWalker::<KneedWalkerCpg>::from_params(
                    params, terrain,
                ))
            }
        })
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The `impl Model` of a model whose energy is its [`Invariants::energy`]: its kind, its
/// number of coordinates, its drawing (`|model, mode, x, u| …`) and any other methods.
macro_rules! mechanical_model {
    ($ty:ty, kind = |$ks:ident| $kind:expr, dof = $dof:expr,
     draw = |$s:ident, $m:pat_param, $x:ident, $u:pat_param| $draw:expr
     $(, { $($rest:tt)* })? $(,)?) => {
        impl Model for $ty {
            fn kind(&self) -> ModelKind {
                let $ks = self;
                $kind
            }
            fn dof(&self) -> Option<usize> {
                Some($dof)
            }
            fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
                Some(Invariants::energy(self, mode, x))
            }
            fn draw(&self, $m: Mode, $x: &[f64], $u: &[f64]) -> Drawing {
                let $s = self;
                $draw
            }
            $($($rest)*)?
        }
    };
}

mechanical_model!(
    MassSpring,
    kind = |_m| ModelKind::MassSpring,
    dof = 1,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0])
);
mechanical_model!(
    DampedSpring,
    kind = |_m| ModelKind::DampedSpring,
    dof = 1,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0])
);
mechanical_model!(
    Duffing,
    kind = |_m| ModelKind::Duffing,
    dof = 1,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0])
);
mechanical_model!(
    Ship,
    kind = |_m| ModelKind::Ship,
    dof = 1,
    draw = |_m, _, x, _| Ship::draw_at(x[0])
);
mechanical_model!(
    RimlessWheel,
    kind = |_m| ModelKind::RimlessWheel,
    dof = 1,
    draw = |m, _, x, _| m.draw_at(x),
    {
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            let (lo, hi) = (self.slope - self.alpha, self.slope + self.alpha);
            if x[0] < lo || x[0] > hi {
                return Err(Error::OutOfRange {
                    field: "initial.theta".into(),
                    value: x[0],
                    range: format!("[slope - alpha, slope + alpha] = [{lo:.6}, {hi:.6}] rad"),
                });
            }
            Ok(())
        }
    }
);
mechanical_model!(
    BouncingBall,
    kind = |_m| ModelKind::BouncingBall,
    dof = 1,
    draw = |_m, _, x, u| BouncingBall::draw_at(x, u),
    {
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            if x[0] < 0.0 {
                return Err(Error::OutOfRange {
                    field: "initial.q".into(),
                    value: x[0],
                    range: "[0, inf) m (above the paddle at 0)".into(),
                });
            }
            Ok(())
        }
    }
);
mechanical_model!(
    CompassGait,
    kind = |m| if m.arc_foot {
        ModelKind::ArcFootWalker
    } else {
        ModelKind::CompassGait
    },
    dof = 2,
    draw = |m, _, x, _| m.draw_at(x),
    {
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            vec![(0, 2), (1, 3)]
        }
    }
);
mechanical_model!(
    SimplestWalker,
    kind = |_m| ModelKind::SimplestWalker,
    dof = 2,
    draw = |m, _, x, _| m.draw_at(x),
    {
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            vec![(0, 2), (1, 3)]
        }
    }
);
mechanical_model!(
    KneedWalker,
    kind = |_m| ModelKind::KneedWalker,
    dof = 3,
    draw = |m, mode, x, _| m.draw_at(mode, x),
    {
        fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(mode, x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            KneedWalker::phase_pairs(self)
        }
        fn cycle_spec(&self) -> Option<crate::metrics::CycleSpec> {
            kneed_cycle_spec(self, crate::metrics::cycle_spec(self.kind()))
        }
        fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
            kneed_pushed(self, mode, x, delta_velocity)
        }
    }
);

impl Model for BallCpg {
    fn kind(&self) -> ModelKind {
        ModelKind::BouncingBallCpg
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: paddle (m)", self.paddle(x)[0]))
    }
    fn dof(&self) -> Option<usize> {
        Some(1)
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

impl Model for KneedWalkerCpg {
    fn cycle_spec(&self) -> Option<crate::metrics::CycleSpec> {
        kneed_cycle_spec(self.walker(), crate::metrics::cycle_spec(self.kind()))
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
    fn dof(&self) -> Option<usize> {
        Some(3)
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

impl Model for TerrainWalker<KneedWalkerCpg> {
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        kneed_pushed(self, mode, x, delta_velocity)
    }
    fn kind(&self) -> ModelKind {
        ModelKind::KneedWalkerTerrain
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: hip torque (N m)", self.walker.hip_torque(x)))
    }
    fn dof(&self) -> Option<usize> {
        Some(3)
    }
    /// The walker's energy (the CPG has none; the potential is in world angles).
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self.walker.walker(), mode, &x[..8]))
    }
    fn draw(&self, mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(mode, x)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(mode, x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.walker.walker().phase_pairs()
    }
    fn terrain(&self) -> Option<&Terrain> {
        Some(&self.terrain)
    }
}
