//! The run in the world (thesis 8.2): the core's [`WorldTracker`] fed every event of the
//! run (heading, footprints, sides, the friction a turn needs), the hip's world path for
//! the 3-D views, and the energy foot actuation put in at the last step (the core's
//! `Model::foot_actuation_energy` at each event) for the status line.
//!
//! The tracker lives as long as the run: a live parameter change (a new `turn_rate`)
//! tells it the new parameters and the path goes on from where it is; a restart (or a
//! time shift that moves the clock) starts a new one.

use std::collections::VecDeque;

use moit_core::glam::Vec3;
use moit_core::models::Model;
use moit_core::world::WorldTracker;

use super::history::push_bounded;
use super::{AppState, EventMark, TRAIL};

/// The energy foot actuation injected at one event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepEnergy {
    /// When (s).
    pub t: f64,
    /// ΔE (J): positive when the blend sped the walker up.
    pub delta: f64,
}

/// What the app keeps of the run in the world.
#[derive(Debug, Clone, Default)]
pub(super) struct World {
    /// The run's tracker (none only before the first run starts).
    tracker: Option<WorldTracker>,
    /// The hip's world positions, oldest first.
    path: VecDeque<Vec3>,
    /// The last step's foot-actuation energy (none while the model reports none).
    step_energy: Option<StepEnergy>,
    /// Steps with foot actuation so far, and their total ΔE.
    steps: usize,
    total: f64,
}

impl World {
    /// Take note of an event of `model` (after the simulation took it).
    pub(super) fn on_event(&mut self, model: &dyn Model, e: &EventMark) {
        let (Some(mode_after), Some(after)) = (e.mode_after, &e.after) else {
            return;
        };
        if let Some(tracker) = &mut self.tracker {
            tracker.on_jump(
                model,
                e.t,
                (e.mode_before, e.guard_index, &e.before),
                (mode_after, after),
            );
        }
        if let Some(delta) =
            model.foot_actuation_energy(e.mode_before, e.guard_index, &e.before, after)
        {
            self.step_energy = Some(StepEnergy { t: e.t, delta });
            self.steps += 1;
            self.total += delta;
        }
    }
}

impl AppState {
    /// A new tracker for the run as it stands now, the path and the step energies
    /// forgotten (a restart).
    pub(super) fn reset_world(&mut self) {
        let sim = self.run.sim();
        let tracker = WorldTracker::new(
            sim.system().as_ref(),
            &self.scenario.params,
            sim.time(),
            sim.mode(),
            sim.state(),
        );
        self.world = World {
            tracker: Some(tracker),
            ..World::default()
        };
    }

    /// The parameters changed live: the tracker turns at the new rate from now on.
    pub(super) fn world_params_changed(&mut self) {
        let t = self.time();
        if let Some(tracker) = &mut self.world.tracker {
            tracker.set_params(&self.scenario.params, t);
        }
    }

    /// Once per tick: a standing walker stops turning, and turns again when it walks.
    pub(super) fn world_follow_primitive(&mut self) {
        let standing = self.run.standing();
        let sim = self.run.sim();
        let Some(tracker) = &mut self.world.tracker else {
            return;
        };
        if standing {
            tracker.stand(sim.time());
        } else {
            tracker.resume(sim.system().as_ref(), sim.time(), sim.mode(), sim.state());
        }
    }

    /// Add the hip's world position now to the path (`p`: the drawing's hip).
    pub(super) fn record_world_point(&mut self, p: (f64, f64)) {
        let sim = self.run.sim();
        let sway = sim.system().sway_angle(sim.mode(), sim.state());
        if let Some(tracker) = &self.world.tracker {
            let [x, y, z] = tracker.world_point(p, sim.time(), sway);
            push_bounded(
                &mut self.world.path,
                Vec3::new(x as f32, y as f32, z as f32),
                TRAIL,
            );
        }
    }

    /// Forget the world path (with the trail).
    pub(super) fn clear_world_path(&mut self) {
        self.world.path.clear();
    }

    /// The run's world tracker: the heading, the footprints, the world pose.
    pub fn world_tracker(&self) -> Option<&WorldTracker> {
        self.world.tracker.as_ref()
    }

    /// The hip's recent world positions (metres, z up), oldest first.
    pub fn world_path(&self) -> &VecDeque<Vec3> {
        &self.world.path
    }

    /// The tracker's warning when the turn needs more foot friction than `mu`.
    pub fn friction_warning(&self) -> Option<String> {
        self.world.tracker.as_ref()?.friction_warning()
    }

    /// The energy foot actuation injected at the last step that had some (None while the
    /// model reports none: no foot actuation, or no heel strike yet).
    pub fn step_energy(&self) -> Option<StepEnergy> {
        self.world.step_energy
    }

    /// The foot-actuated steps since the restart and the mean ΔE per step (J).
    pub fn mean_step_energy(&self) -> Option<(usize, f64)> {
        let w = &self.world;
        (w.steps > 0).then(|| (w.steps, w.total / w.steps as f64))
    }
}
