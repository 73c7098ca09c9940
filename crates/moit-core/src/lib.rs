//! # moit-core
//!
//! The engine of **moit**, a toolkit for *Motor Invariant Theory* (F. Liu, *Adaptive
//! Motion Synthesis and Motor Invariant Theory*, PhD thesis, Bournemouth University):
//! motion from the attractors of natural dynamics.
//!
//! The crate is built in floors, each importing only the floors below it
//! (docs/architecture.md; `tests/layering.rs` checks it):
//!
//! 1. [`params`], [`pose`] and the error type: parameter tables, drawings in world
//!    coordinates (glam types) for renderers and games;
//! 2. [`hybrid`] and [`integrate`]: the [`HybridSystem`] trait (modes, flows, signed
//!    guards, resets), [`Invariants`] and [`hybrid::Mechanical`]; RK4, Dopri5, Dop853 and
//!    Vern7 with dense output;
//! 3. [`sim`] and [`compose`]: events located by root finding on the dense output, Zeno
//!    and time limits as named [`Outcome`]s, traces that keep the state before and after
//!    every jump; systems under control laws, and plants coupled to oscillators, are
//!    systems again;
//! 4. [`analysis`] and [`terrain`]: Poincaré maps, fixed points by damped Newton, Floquet
//!    multipliers, convergence, basins of attraction, where a cycle lives
//!    ([`analysis::CycleSpec`]); slope segments along a path;
//! 5. [`cpg`], [`symmetry`] and [`supervisor`]: the Matsuoka oscillator and its coupling
//!    to a plant; the Lie-group actions (offset, time scaling, energy scaling, time
//!    offset) and their controlled symmetries (also at their old path, `actions`);
//!    controllers that switch actions at events (fast convergence, thesis 7.2.2);
//! 6. [`models`]: one file per model, each declaring its [`models::ModelInfo`], and the
//!    one `registry!` list that makes [`ModelKind`];
//! 7. [`scenario`], [`cycle`], [`measures`], [`recovery`], [`cost`], [`transition`],
//!    [`game`]: TOML scenario files, limit cycles and per-point measures for sweeps
//!    ([`metrics`] has them together), cost of transport, transitions between motion
//!    primitives (walk and stance, thesis 7.3), characters on a fixed substep for a game
//!    loop;
//! 8. [`experiments`]: the thesis experiments as data, moit beside the thesis.
//!
//! ```
//! use moit_core::prelude::*;
//!
//! // A rimless wheel from the built-in scenario, run until it has struck 50 times.
//! let scenario = Scenario::builtin("rimless-wheel").unwrap();
//! let mut sim = scenario.simulation().unwrap();
//! let mut log = EventLog::default();
//! let outcome = sim.run(&mut log);
//! assert!(log.events.len() >= 10, "{outcome}");
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod basin_plan;
pub mod cellmap;
pub mod compose;
pub mod cost;
pub mod cpg;
pub mod cycle;
mod error;
pub mod experiments;
pub mod game;
pub mod graph_plan;
pub mod hybrid;
pub mod integrate;
pub mod measures;
pub mod metrics;
pub mod models;
mod numerics;
pub mod params;
pub mod pose;
pub mod recovery;
pub mod scenario;
pub mod sim;
pub mod supervisor;
pub mod swimmer;
pub mod symmetry;
pub mod terrain;
pub mod transition;
pub mod world;

/// The Lie-group actions at their old path ([`symmetry`]), kept for one release.
pub use self::symmetry as actions;

pub use error::Error;
/// The glam version moit's poses use (so games need not match it by hand).
pub use glam;
pub use hybrid::{HybridSystem, Invariants};
pub use models::{Model, ModelKind};
/// The nalgebra version moit's analysis uses.
pub use nalgebra;
pub use sim::Outcome;

/// The names most programs need.
pub mod prelude {
    pub use crate::Error;
    pub use crate::analysis::{PoincareMap, Section};
    pub use crate::hybrid::{Direction, GuardSpec, HybridSystem, Invariants, Jump, Mode};
    pub use crate::integrate::Method;
    pub use crate::models::{Model, ModelKind};
    pub use crate::params::{ParamSpec, Params};
    pub use crate::scenario::Scenario;
    pub use crate::sim::{EventLog, Observer, Outcome, SimOptions, Simulation, Trace};
}
