//! Limit-cycle analysis: Poincaré maps, fixed points, Floquet multipliers, convergence,
//! basins of attraction, and the linearisation of equilibria.
//!
//! ```text
//!   section Σ:  after the jump of a chosen guard (an impact), or a plane x_i = c crossed
//!               in a direction
//!   map P:      y ∈ R^k (the free coordinates) ─embed→ x₀ ─flow to Σ→ x₁ ─project→ P(y)
//!   fixed point y* = P(y*) by damped Newton on F(y) = P(y) - y, with the
//!               finite-difference Jacobian DP (central differences)
//!   Floquet multipliers: eigenvalues of DP(y*); the cycle is stable when all |λ| < 1
//! ```
//!
//! The free coordinates are the state components the map acts on; the others are fixed
//! at the values of the base state (coordinates determined by the section, such as the
//! stance angle after a strike, or neutral ones such as the distance walked, which would
//! otherwise add a trivial multiplier 1 and make Newton singular).
//!
//! ```
//! use moit_core::analysis::{NewtonOptions, PoincareMap, Section};
//! use moit_core::models::RimlessWheel;
//! use moit_core::sim::SimOptions;
//!
//! let wheel = RimlessWheel { alpha: std::f64::consts::PI / 8.0, slope: 0.08, ..RimlessWheel::default() };
//! let base = wheel.post_strike_state(1.0);
//! let map = PoincareMap::new(&wheel, Section::Event { mode: 0, guard: 0 }, 0, &base, &[1],
//!     SimOptions::default()).unwrap();
//! let fp = map.fixed_point(&[1.0], &NewtonOptions::default()).unwrap();
//! assert!((fp.y[0] - wheel.steady_speed().unwrap()).abs() < 1e-8);
//! assert!((fp.multipliers[0].0 - wheel.return_map_slope()).abs() < 1e-5);
//! ```
//!
//! The files: `poincare.rs` (sections, the map, its Jacobian, the errors), `newton.rs`
//! (fixed points), `floquet.rs` (multipliers, equilibria), `basin.rs` (convergence,
//! basins, bisection). Every item is re-exported here: `moit_core::analysis::X` is the
//! one path.

mod basin;
mod cycle_spec;
mod floquet;
mod newton;
mod poincare;

pub use basin::{BasinCell, BasinGrid, Convergence, bisect};
pub use cycle_spec::CycleSpec;
pub use floquet::{EquilibriumKind, classify_equilibrium, linearize, multipliers_of};
pub use newton::{FixedPoint, NewtonOptions};
pub use poincare::{AnalysisError, Completion, PoincareMap, Return, Section};
