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
