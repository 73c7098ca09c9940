//! The models of moit and their registry.
//!
//! The `registry!` list at the bottom of this file is the one place that lists the
//! models: it generates [`ModelKind`] (the serde enum of scenario files), [`ModelKind::ALL`]
//! and [`ModelKind::info`]. Each model's file declares its [`ModelInfo`] (name, title,
//! parameter table, degrees of freedom, motion, ground, scenarios, build, initial state,
//! cycle) and its `impl Model`; the CLI's `moit models`, the app's model picker, scenario
//! files and the benches all go through the registry. Adding a model is one new file
//! here, one line in the list and its scenario file (docs/architecture.md walks through
//! it).
//!
//! ```
//! use moit_core::models::ModelKind;
//!
//! let kind = ModelKind::from_name("rimless-wheel").unwrap();
//! let model = kind.build(&kind.default_params()).unwrap();
//! assert_eq!(model.state_name(1), "theta_dot");
//! assert!(ModelKind::from_name("rimless-whel").unwrap_err().to_string().contains("rimless-wheel"));
//! ```

/// The `impl Model` of a model whose energy is its [`Invariants::energy`]: its kind, its
/// drawing (`|model, mode, x, u| …`) and any other methods. Its number of coordinates
/// comes from its [`ModelInfo`].
///
/// [`Invariants::energy`]: crate::hybrid::Invariants::energy
macro_rules! mechanical_model {
    ($ty:ty, kind = |$ks:ident| $kind:expr,
     draw = |$s:ident, $m:pat_param, $x:ident, $u:pat_param| $draw:expr
     $(, { $($rest:tt)* })? $(,)?) => {
        impl $crate::models::Model for $ty {
            fn kind(&self) -> $crate::models::ModelKind {
                let $ks = self;
                $kind
            }
            fn energy(&self, mode: $crate::hybrid::Mode, x: &[f64]) -> Option<f64> {
                Some($crate::hybrid::Invariants::energy(self, mode, x))
            }
            fn draw(
                &self,
                $m: $crate::hybrid::Mode,
                $x: &[f64],
                $u: &[f64],
            ) -> $crate::pose::Drawing {
                let $s = self;
                $draw
            }
            $($($rest)*)?
        }
    };
}

/// `fn mechanical` of a model that is [`crate::hybrid::Mechanical`] (its potential can be
/// shaped by the group actions).
macro_rules! is_mechanical {
    () => {
        fn mechanical(&self) -> Option<&dyn $crate::hybrid::Mechanical> {
            Some(self)
        }
    };
}

mod ball_cpg;
pub mod biped;
mod bouncing_ball;
mod compass_gait;
mod duffing;
pub mod fish;
pub mod group;
mod kneed_walker;
pub mod kneed_walker_torso;
mod model;
pub mod out_of_plane;
mod planar;
mod registry;
mod rimless_wheel;
mod ship;
mod simplest_walker;
mod spring;
pub mod stance;
pub mod terrain_walker;
pub mod walker_actions;
pub mod walker_cpg;

pub use ball_cpg::{BALL_CPG_PARAMS, BallCpg, BallCpgSystem};
pub use biped::{Biped, Support};
pub use bouncing_ball::{BOUNCING_BALL_PARAMS, BouncingBall};
pub use compass_gait::{ARC_FOOT_WALKER_PARAMS, COMPASS_GAIT_PARAMS, CompassGait};
pub use duffing::{DUFFING_PARAMS, Duffing};
pub use fish::{FISH_PARAMS, Fish, FishBody};
pub use group::{EnergySupport, Exactness, OffsetKind, OffsetSupport, Symmetries};
pub use kneed_walker::{KNEED_WALKER_PARAMS, KneedWalker, LegMasses};
pub use kneed_walker_torso::{KneedWalkerTorso, KneedWalkerTorsoCpg};
pub use model::{Model, push};
pub use planar::{FOUR_BASINS_PARAMS, FourBasins, RING_CYCLE_PARAMS, RingCycle};
pub use registry::{BuildFn, Ground, InitialFn, ModelInfo, Motion, without_cycle};
pub use rimless_wheel::{RIMLESS_WHEEL_PARAMS, RimlessWheel, WheelFate};
pub use ship::{SHIP_PARAMS, Ship};
pub use simplest_walker::{SIMPLEST_WALKER_PARAMS, SimplestWalker};
pub use spring::{DAMPED_SPRING_PARAMS, DampedSpring, MASS_SPRING_PARAMS, MassSpring};
pub use stance::{STANCE_CPG_PARAMS, STANCE_PARAMS, Stance, StanceCpg};
pub use terrain_walker::{KNEED_WALKER_TERRAIN_PARAMS, TerrainWalker};
pub use walker_cpg::{KNEED_WALKER_CPG_PARAMS, KneedWalkerCpg, KneedWalkerCpgSystem};

pub(crate) use model::add_velocity;

registry::registry! {
    /// [`MassSpring`], thesis eq. 1.5.
    MassSpring => spring::MASS_SPRING_INFO,
    /// [`DampedSpring`], thesis fig. 3.4.
    DampedSpring => spring::DAMPED_SPRING_INFO,
    /// [`Duffing`], thesis eq. 3.3.
    Duffing => duffing::INFO,
    /// [`Ship`], thesis eq. 1.4.
    Ship => ship::INFO,
    /// [`RimlessWheel`], thesis 1.3.5.
    RimlessWheel => rimless_wheel::INFO,
    /// [`BouncingBall`], thesis eq. 3.7.
    BouncingBall => bouncing_ball::INFO,
    /// [`BallCpg`], thesis 3.4 (fig. 3.11) and 5.1.3.
    BouncingBallCpg => ball_cpg::INFO,
    /// [`CompassGait`], thesis 8.2.1 (fig. 8.1).
    CompassGait => compass_gait::COMPASS_GAIT_INFO,
    /// [`CompassGait`] with arc feet of radius `R`, thesis fig. 8.2.
    ArcFootWalker => compass_gait::ARC_FOOT_WALKER_INFO,
    /// [`SimplestWalker`] (Garcia et al. 1998).
    SimplestWalker => simplest_walker::INFO,
    /// [`KneedWalker`], thesis 6.1 (fig. 6.2) and appendix A.
    KneedWalker => kneed_walker::INFO,
    /// [`KneedWalkerCpg`], thesis 6.2 (the kneed walker with a CPG at the hip).
    KneedWalkerCpg => walker_cpg::INFO,
    /// [`TerrainWalker`] of the entrained walker with the look-ahead offset controller,
    /// thesis 6.4.2 (fig. 6.41-6.45).
    KneedWalkerTerrain => terrain_walker::INFO,
    /// [`KneedWalkerTorso`], thesis 8.3.1: the kneed walker with a torso and arms.
    KneedWalkerTorso => kneed_walker_torso::INFO,
    /// [`KneedWalkerTorsoCpg`], thesis 8.3.1 (fig. 8.13): the same with a CPG at the hip.
    KneedWalkerTorsoCpg => kneed_walker_torso::CPG_INFO,
    /// [`Stance`], thesis 7.1-7.2: standing, the fixed-point primitive.
    Stance => stance::INFO,
    /// [`StanceCpg`], thesis 7.2.1: the stance entrained by a CPG.
    StanceCpg => stance::CPG_INFO,
    /// [`Fish`], thesis 8.4: spring joints with one CPG each, a lag apart.
    Fish => fish::INFO,
    /// [`FourBasins`], four basins for cell mapping (thesis fig 5.3 analog).
    FourBasins => planar::FOUR_BASINS_INFO,
    /// [`RingCycle`], a focus inside a limit cycle for cell mapping.
    RingCycle => planar::RING_CYCLE_INFO,
}
