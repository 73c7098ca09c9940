#![forbid(unsafe_code)]
// The README is the crate's front page; its Rust examples run as doc tests.
#![doc = include_str!("../README.md")]

pub use moit_core::*;

/// Terrain geometry ([`moit_core::terrain`]) and, at their old path for one release, the
/// terrain walker and its controller (now [`moit_core::models::terrain_walker`]).
pub mod terrain {
    pub use moit_core::models::terrain_walker::*;
    pub use moit_core::terrain::*;
}

// The docs/ pages' Rust examples run as doc tests too (`cargo test --doc`). Compiled in
// only under `cfg(doctest)`, they add nothing to the crate's API or its rendered docs.

#[cfg(doctest)]
#[doc = include_str!("../docs/actions.md")]
pub struct ActionsDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/architecture.md")]
pub struct ArchitectureDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/app.md")]
pub struct AppDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/cli.md")]
pub struct CliDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/engine.md")]
pub struct EngineDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/experiments.md")]
pub struct ExperimentsDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/fish.md")]
pub struct FishDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/game.md")]
pub struct GameDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/models.md")]
pub struct ModelsDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/motion-graph.md")]
pub struct MotionGraphDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/motion-transitions.md")]
pub struct MotionTransitionsDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/turning.md")]
pub struct TurningDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/performance.md")]
pub struct PerformanceDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/scenarios.md")]
pub struct ScenariosDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/stance.md")]
pub struct StanceDoc;

#[cfg(doctest)]
#[doc = include_str!("../docs/verification.md")]
pub struct VerificationDoc;
