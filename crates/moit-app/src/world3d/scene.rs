//! One frame's [`Scene`]: the character's segments and discs in the world, its
//! footprints, the hip's path, the focus, the heading and the sway, all from the run's
//! [`WorldTracker`] (the core's `moit_core::world`): the model's 2-D drawing placed in
//! the world by the tracker, its footprints (the last [`FOOTPRINTS`] of them), and the
//! hip's world path the app records.
//!
//! A model that does not walk is drawn by the tracker in the plane (x, z) unchanged, and
//! its foot prints are the 2-D ones lifted into that plane.

use moit_core::glam::Vec3;
use moit_core::pose::{Drawing, Role};
use moit_core::world::{self, WorldPose, WorldTracker};

use super::{Disc3, Print, Segment3, Side};
use crate::state::{AppState, FOOTPRINTS};

/// Everything the world views draw in one frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// The character's segments (legs, pelvis, torso and arms when it has them).
    pub segments: Vec<Segment3>,
    /// Its discs (hip, point masses).
    pub discs: Vec<Disc3>,
    /// Footprints, oldest first.
    pub footprints: Vec<Print>,
    /// The hip's path, oldest first.
    pub path: Vec<Vec3>,
    /// What the cameras follow (the hip).
    pub focus: Vec3,
    /// The walking direction (rad from +x towards +y).
    pub heading: f32,
    /// The lateral sway angle (rad, positive towards the walker's left).
    pub sway: f32,
    /// Height of the ground under the walker (the grid's plane).
    pub ground: f32,
}

fn side(s: world::Side) -> Side {
    match s {
        world::Side::Left => Side::Left,
        world::Side::Right => Side::Right,
    }
}

impl Scene {
    /// The scene of the app's run now.
    pub fn of(state: &AppState) -> Self {
        let drawing = state.drawing();
        let sim = state.sim();
        let sway = state.model().sway_angle(sim.mode(), sim.state());
        let mut pose = WorldPose::default();
        let tracker = state.world_tracker();
        match tracker {
            Some(t) => t.pose_of_drawing(&drawing, sim.time(), sway, &mut pose),
            None => lift(&drawing, sway, &mut pose),
        }
        let mut scene = Self::of_pose(pose);
        scene.footprints = match tracker.filter(|t| t.is_walker()) {
            Some(t) => prints(t),
            None => state
                .footprints()
                .iter()
                .map(|p| Print {
                    position: Vec3::new(p[0], 0.0, p[1]),
                    heading: 0.0,
                    side: Side::Centre,
                })
                .collect(),
        };
        scene.path = state.world_path().iter().copied().collect();
        if let Some(p) = scene.footprints.last() {
            scene.ground = p.position.z;
        }
        scene
    }

    /// A world pose, with no footprints or path yet; the ground under its lowest stance
    /// point.
    pub fn of_pose(pose: WorldPose) -> Self {
        let ground = pose
            .segments
            .iter()
            .filter(|s| s.role == Role::Stance)
            .flat_map(|s| [s.a.z, s.b.z])
            .reduce(f32::min)
            .unwrap_or(0.0);
        Self {
            segments: pose.segments,
            discs: pose.discs,
            footprints: Vec::new(),
            path: Vec::new(),
            focus: pose.focus,
            heading: pose.heading,
            sway: pose.sway,
            ground,
        }
    }

    /// Largest distance of the character's primitives (not the ground's) from the focus.
    pub fn extent(&self) -> f32 {
        let f = self.focus;
        let segs = self
            .segments
            .iter()
            .filter(|s| s.role != Role::Ground)
            .flat_map(|s| [(s.a - f).length(), (s.b - f).length()]);
        let discs = self
            .discs
            .iter()
            .map(|d| (d.center - f).length() + d.radius);
        segs.chain(discs).fold(0.0, f32::max)
    }

    /// The direction the walker faces, on the ground plane.
    pub fn heading_dir(&self) -> Vec3 {
        let (s, c) = self.heading.sin_cos();
        Vec3::new(c, s, 0.0)
    }
}

/// The tracker's last [`FOOTPRINTS`] footprints.
fn prints(tracker: &WorldTracker) -> Vec<Print> {
    let all = tracker.footprints();
    all[all.len().saturating_sub(FOOTPRINTS)..]
        .iter()
        .map(|f| Print {
            position: f.position,
            heading: f.heading,
            side: side(f.side),
        })
        .collect()
}

/// Before any tracker: the drawing's `(x, y)` at the world's `(x, 0, y)` (the core's
/// [`world::flat`]), with the sway.
fn lift(d: &Drawing, sway: f64, out: &mut WorldPose) {
    world::flat(d, out);
    out.sway = sway as f32;
}

#[cfg(test)]
mod tests {
    use super::*;
    use moit_core::scenario::Scenario;
    use moit_core::sim::EventLog;

    #[test]
    fn a_turning_walker_scene_has_both_sides_prints_and_turns() {
        let mut s = Scenario::builtin("kneed-walker").unwrap();
        s.set("turn_rate=0.5").unwrap();
        let model = s.build().unwrap();
        let mut sim = s.simulation().unwrap();
        let mut tracker =
            WorldTracker::new(&*model, &s.params, sim.time(), sim.mode(), sim.state());
        let mut log = EventLog::default();
        sim.run_until(4.0, &mut log);
        for e in &log.events {
            tracker.on_event(&*model, e);
        }
        let pose = tracker.pose(&*model, sim.time(), sim.mode(), sim.state(), sim.input());
        let scene = Scene::of_pose(pose);
        assert!((scene.heading - 2.0).abs() < 1e-5, "{}", scene.heading);
        assert!(
            scene.focus.z > scene.ground + 0.5,
            "the hip is above the ground"
        );
        assert!(scene.extent() > 0.5);
        let d = scene.heading_dir();
        assert!((d.length() - 1.0).abs() < 1e-6 && d.z == 0.0);
        let p = prints(&tracker);
        assert!(p.len() >= 4);
        assert!(p.iter().any(|q| q.side == Side::Left) && p.iter().any(|q| q.side == Side::Right));
        // The prints leave the x axis: the walker turned towards +y.
        assert!(p.last().unwrap().position.y > 0.3, "{:?}", p.last());
    }

    #[test]
    fn without_a_tracker_the_drawing_is_in_the_sagittal_plane() {
        let mut d = Drawing::default();
        d.line(
            moit_core::glam::Vec2::new(0.0, 0.0),
            moit_core::glam::Vec2::new(0.1, 0.9),
            Role::Stance,
        );
        d.focus = moit_core::glam::Vec2::new(0.1, 0.9);
        let mut pose = WorldPose::default();
        lift(&d, 0.1, &mut pose);
        let s = Scene::of_pose(pose);
        assert_eq!(s.segments[0].b, Vec3::new(0.1, 0.0, 0.9));
        assert_eq!(s.focus, Vec3::new(0.1, 0.0, 0.9));
        assert_eq!(s.ground, 0.0);
        assert!((s.sway - 0.1).abs() < 1e-7);
    }
}
