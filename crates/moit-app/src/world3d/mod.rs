//! The walker in the world (thesis 8.2): what the 3-D, top-down and frontal views draw,
//! and how they draw it. The views are painted with egui's [`egui::Painter`] through the
//! pure projections of [`camera`], no pipeline of their own.
//!
//! - [`camera`]: the orbit camera and the perspective and orthographic projections;
//! - [`scene`]: the [`Scene`] of one frame, built from the app's state (the world pose
//!   of the character, its footprints, the hip's path);
//! - [`paint`]: a scene drawn through a camera into a rectangle, back to front.
//!
//! The app computes nothing of the world itself: the poses, the footprints and the
//! heading come from `moit-core`.

pub mod camera;
pub mod paint;
pub mod scene;

use moit_core::glam::Vec3;
pub use moit_core::world::{Disc3, Segment3};

pub use camera::Orbit;
pub use scene::Scene;

/// Which foot made a print: left, right, or the centreline (a 2-D walker's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Left of the heading.
    Left,
    /// Right of the heading.
    Right,
    /// On the centreline.
    Centre,
}

/// A footprint on the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Print {
    /// Where the foot landed.
    pub position: Vec3,
    /// The heading the foot points along (rad from +x towards +y).
    pub heading: f32,
    /// Which foot.
    pub side: Side,
}

/// The 3-D views' state that is neither logic nor persisted: whether they show, the
/// orbit, and what the last frame drew (for tests and the frame log).
#[derive(Debug, Clone, Default)]
pub struct WorldView {
    /// Whether the world views show (beside the 2-D canvas).
    pub open: bool,
    /// The 3-D view's orbit about the walker's focus.
    pub orbit: Orbit,
    /// What the last frame drew, per view.
    pub drawn: Drawn,
}

impl WorldView {
    /// Closed, unless `MOIT_APP_OPEN=world-3d` (for a screenshot).
    pub fn from_env() -> Self {
        Self {
            open: std::env::var("MOIT_APP_OPEN").as_deref() == Ok("world-3d"),
            ..Self::default()
        }
    }
}

/// What each view drew in the last frame: shapes handed to the painter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Drawn {
    /// The 3-D view.
    pub perspective: paint::Counts,
    /// The top-down view.
    pub top: paint::Counts,
    /// The frontal view.
    pub front: paint::Counts,
}
