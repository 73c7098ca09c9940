//! # moit-core
//!
//! The engine of **moit**, a toolkit for *Motor Invariant Theory* (F. Liu, *Adaptive
//! Motion Synthesis and Motor Invariant Theory*, PhD thesis, Bournemouth University):
//! motion from the attractors of natural dynamics.
//!
//! - [`hybrid`]: the [`HybridSystem`] trait (modes, flows, signed guards, resets) and
//!   [`Invariants`];
//! - [`integrate`] and [`sim`]: RK4, Dopri5, Dop853 and Vern7 with dense output; events located
//!   by root finding on the dense output; Zeno and time limits as named [`Outcome`]s;
//!   traces that keep the state before and after every jump;
//! - [`analysis`]: Poincaré maps, fixed points by damped Newton, Floquet multipliers,
//!   convergence, basins of attraction;
//! - [`compose`]: systems under control laws, and plants coupled to oscillators, are
//!   systems again;
//! - [`cpg`]: the Matsuoka oscillator and its coupling to a plant;
//! - [`actions`]: the Lie-group actions (offset, time scaling, energy scaling, time
//!   offset) and their controlled symmetries;
//! - [`models`]: the model registry ([`ModelKind`]) and the models;
//! - [`experiments`]: the thesis experiments as data, moit beside the thesis;
//! - [`metrics`]: per-point measures for sweeps (cycle, period, step length, speed,
//!   multipliers, cost of transport);
//! - [`params`] and [`scenario`]: parameter tables and TOML scenario files;
//! - [`pose`]: drawings in world coordinates (glam types) for renderers and games;
//! - [`game`]: characters on a fixed substep for a game loop: step, pose, push;
//! - [`terrain`]: slope segments along the path and a walker that crosses them.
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

pub mod actions;
pub mod analysis;
pub mod compose;
pub mod cost;
pub mod cpg;
mod error;
pub mod experiments;
pub mod game;
pub mod hybrid;
pub mod integrate;
pub mod metrics;
pub mod models;
mod numerics;
pub mod params;
pub mod pose;
pub mod scenario;
pub mod sim;
pub mod terrain;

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
