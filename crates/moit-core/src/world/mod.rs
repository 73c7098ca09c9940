//! The world frame of a walker (thesis 8.2.2, turning): where a 2-D run is in 3-D, with
//! its footprints, heading and sway, for the app's 3-D view, the CLI's world columns and
//! games.
//!
//! ```text
//!   world frame: right-handed, ground plane (x, y), z up; heading ψ from +x towards +y
//!     e_ψ = (cos ψ, sin ψ, 0)      forward          n_ψ = (−sin ψ, cos ψ, 0)   left
//!   during stance k (footprint F_k, the stance foot's 2-D abscissa x_F, ψ(t) = ψ_k + ω (t − t_k)):
//!     a drawing point (x, y) of side σ ∈ {+1 left, −1 right, 0 centre}
//!       ↦ F_k + (x − x_F) e_ψ(t) + σ w n_ψ(t) + (y − y_F) e_z,  then tilted by the sway α
//!         about the axis e_ψ through the stance foot (towards the left for α > 0)
//!   at each heel strike (step s, the feet's 2-D horizontal distance):
//!     F_{k+1} = F_k + s e_ψ(t_strike),  the sides swap
//!   periodic gait (step s, period T): F_k on a circle of radius R = s / (2 sin(ω T/2)),
//!     the side prints on radii sqrt(R² + w² ∓ 2 R w cos(ω T/2)) (− on the inner side)
//! ```
//!
//! The 2-D dynamics never see the turn ("the dynamic equations of 2D walker remain the
//! same", thesis l.2401): turning is this map alone, so a run is bit for bit the same for
//! any `turn_rate`. The turn's centripetal force `m v ω` is carried by the foot's
//! friction (l.2391): [`WorldTracker::friction_warning`] says when `v̄ ω / g > μ`.
//!
//! The centreline print `F_k` is the pivot of the stance's yaw, as in the thesis's model
//! (the sagittal plane rotates about the stance foot); the drawn stance foot, `w` beside
//! it, swivels with the plane (it moves by at most `w |ω| T` in a step).
//!
//! ```
//! use moit_core::scenario::Scenario;
//! use moit_core::world::{Side, WorldTracker};
//! use moit_core::sim::EventLog;
//!
//! let mut s = Scenario::builtin("kneed-walker").unwrap();
//! s.set("turn_rate=0.4").unwrap();
//! let model = s.build().unwrap();
//! let mut sim = s.simulation().unwrap();
//! let mut tracker = WorldTracker::new(&*model, &s.params, sim.time(), sim.mode(), sim.state());
//! let mut log = EventLog::default();
//! sim.run_until(5.0, &mut log);
//! for e in &log.events {
//!     tracker.on_event(&*model, e);
//! }
//! assert!(tracker.footprints().len() > 5);
//! assert_eq!(tracker.footprints()[0].side, Side::Left);
//! assert!((tracker.heading(5.0) - 0.4 * 5.0).abs() < 1e-12);
//! let pose = tracker.pose(&*model, sim.time(), sim.mode(), sim.state(), sim.input());
//! assert!(pose.focus.z > 0.5); // the hip, above the ground
//! ```

mod circle;
mod columns;
mod map;
mod tracker;
pub mod turning;

pub use circle::{CircleWalk, walk_circle};
pub use columns::{WORLD_COLUMNS, WorldColumns, world_columns, world_row};
pub use map::flat;
pub use tracker::WorldTracker;

use glam::{Quat, Vec3};

use crate::pose::Role;

/// A line segment in the world (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment3 {
    /// Start point.
    pub a: Vec3,
    /// End point.
    pub b: Vec3,
    /// Drawing role (which leg: [`Role::Stance`] or [`Role::Swing`]).
    pub role: Role,
}

/// A disc (a point mass) in the world, drawn as a sphere of `radius`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc3 {
    /// Centre.
    pub center: Vec3,
    /// Radius (m).
    pub radius: f32,
    /// Drawing role.
    pub role: Role,
}

/// A joint (a bone's root) for a game's skeleton: where it is and how its bone is turned.
///
/// The bone's local frame: `+z` along the bone (from this joint towards the next), `+x`
/// forward in the sagittal plane, `+y` to the walker's left; `rotation` turns it into the
/// world. The `"pelvis"` joint is at the hip with the heading and sway only (its `+z` up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// The joint's name: `"pelvis"`, `"stance.0"`, `"stance.1"`, … `"swing.0"`, …, one per
    /// leg segment in the model's drawing order (the kneed walker: `stance.0` the stance
    /// shank from the foot, `stance.1` its thigh, `swing.0` the swing thigh from the hip,
    /// `swing.1` its shank).
    pub name: &'static str,
    /// The joint's position (the bone's start).
    pub position: Vec3,
    /// The bone's rotation (local to world).
    pub rotation: Quat,
}

/// Which side of the centreline a foot is on (looking along the heading).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// At `+w n_ψ`.
    Left,
    /// At `−w n_ψ`.
    Right,
}

impl Side {
    /// The other side.
    pub fn other(self) -> Self {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
    /// `+1` left, `−1` right: the factor of the lateral offset `σ w n_ψ`.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// A footprint: where a foot was put down (the stance foot's print at the start, then one
/// at each heel strike).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// The foot's position (its side's print, `w` beside the centreline).
    pub position: Vec3,
    /// The heading when it was put down (rad).
    pub heading: f32,
    /// Which foot.
    pub side: Side,
    /// When (s).
    pub t: f64,
    /// `position` in f64 (m), for measurements.
    pub print: [f64; 3],
    /// The centreline print `F_k` (the stance's pivot; m, f64).
    pub centre: [f64; 3],
    /// `heading` in f64 (rad).
    pub psi: f64,
}

/// Everything needed to draw one configuration in 3-D (world frame, z up).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorldPose {
    /// Line segments (legs, the pelvis between the two hips; no ground: the ground is the
    /// plane the footprints lie on).
    pub segments: Vec<Segment3>,
    /// Discs (point masses).
    pub discs: Vec<Disc3>,
    /// Joints for a skeleton ([`Joint`]); empty for models without legs.
    pub joints: Vec<Joint>,
    /// A point the camera should follow (a walker's hip).
    pub focus: Vec3,
    /// The heading ψ (rad).
    pub heading: f32,
    /// The sway α (rad, towards the left).
    pub sway: f32,
}

impl WorldPose {
    /// Empty the buffers (keeping their capacity).
    pub fn clear(&mut self) {
        self.segments.clear();
        self.discs.clear();
        self.joints.clear();
        self.focus = Vec3::ZERO;
        self.heading = 0.0;
        self.sway = 0.0;
    }
}
