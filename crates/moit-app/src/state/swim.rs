//! The fish in the app (thesis 8.4): the head's recent world path (the swim view's trail),
//! the distance swum, the readout (speed, curvature, heading) and the four joints the plots
//! show. Everything physical is the core's [`Fish`]: its `spine` and `speed_and_curvature`;
//! the app only keeps the head's positions and adds up how far it went.
//!
//! The path is a ring of [`SWIM_TRAIL`] points (one a tick: the last 20 s), allocated once
//! per run. A restart empties it and the distance; a time shift that moves the clock empties
//! the path (as the other plots) and the distance goes on.

use std::collections::VecDeque;

use moit_core::models::fish::Fish;

use super::history::push_bounded;
use super::{AppState, TICK};

/// Head positions kept for the swim view's trail: 20 s of ticks.
pub const SWIM_TRAIL: usize = (20.0 / TICK) as usize;
/// The joints the swim plots show by default (thesis figs. 8.18-8.19 plot four of eight).
pub const DEFAULT_SWIM_JOINTS: [usize; 4] = [0, 2, 4, 6];

/// What the status line says about a swimming fish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwimReadout {
    /// Speed `v` (m/s): the core's `speed_and_curvature`.
    pub speed: f64,
    /// Path curvature `κ` (1/m).
    pub curvature: f64,
    /// Heading `ψ` (rad, wrapped to `(-π, π]`).
    pub heading: f64,
    /// Distance the head swam since the restart (m).
    pub distance: f64,
}

/// The head's path and the distance swum.
#[derive(Debug, Clone, Default)]
pub(super) struct Swim {
    /// Head positions (world, metres), oldest first.
    path: VecDeque<[f64; 2]>,
    /// Distance swum since the restart (m).
    distance: f64,
    /// The spine of the last tick (reused, so recording allocates nothing).
    spine: Vec<[f64; 2]>,
}

impl Swim {
    /// Take note of the head at `x` of `fish`: the trail grows, the distance adds up.
    fn record(&mut self, fish: &Fish, x: &[f64]) {
        fish.spine(x, &mut self.spine);
        let Some(&head) = self.spine.first() else {
            return;
        };
        if let Some(last) = self.path.back() {
            self.distance += (head[0] - last[0]).hypot(head[1] - last[1]);
        }
        if self.path.capacity() < SWIM_TRAIL {
            self.path.reserve_exact(SWIM_TRAIL - self.path.len());
        }
        push_bounded(&mut self.path, head, SWIM_TRAIL);
    }
}

fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

impl AppState {
    /// The fish, when the running model is one (through the group-action wrapper too).
    pub fn fish(&self) -> Option<&Fish> {
        self.model().as_fish()
    }

    /// The fish's spine now (world points, head first: head, joints, tail) into `out`;
    /// empty for other models.
    pub fn spine(&self, out: &mut Vec<[f64; 2]>) {
        match self.fish() {
            Some(fish) => fish.spine(self.sim().state(), out),
            None => out.clear(),
        }
    }

    /// The head's recent world positions (the last 20 s), oldest first; empty for models
    /// other than the fish.
    pub fn swim_path(&self) -> &VecDeque<[f64; 2]> {
        &self.swim.path
    }

    /// Speed, curvature, heading and distance swum, for a fish.
    pub fn swim_readout(&self) -> Option<SwimReadout> {
        let fish = self.fish()?;
        let x = self.sim().state();
        let (speed, curvature) = fish.speed_and_curvature(x);
        let w = fish.body().world_index()?;
        Some(SwimReadout {
            speed,
            curvature,
            heading: wrap_angle(*x.get(w + 2)?),
            distance: self.swim.distance,
        })
    }

    /// The four joints the swim plots show, each below the fish's joint count.
    pub fn swim_joints(&self) -> [usize; 4] {
        let n = self.fish().map_or(1, Fish::joints).max(1);
        self.swim_joints.map(|j| j.min(n - 1))
    }

    /// Show joint `joint` in plot slot `slot` (0..4).
    pub fn set_swim_joint(&mut self, slot: usize, joint: usize) {
        if let Some(s) = self.swim_joints.get_mut(slot) {
            *s = joint;
        }
    }

    /// Once per tick (and at a restart): the head's position into the path.
    pub(super) fn record_swim(&mut self) {
        let Some(fish) = self.run.sim().system().as_fish() else {
            return;
        };
        let x = self.run.sim().state();
        self.swim.record(fish, x);
    }

    /// Forget the path (with the other plots); `restart`: the distance too.
    pub(super) fn clear_swim(&mut self, restart: bool) {
        self.swim.path.clear();
        if restart {
            self.swim.distance = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::wrap_angle;
    use std::f64::consts::PI;

    #[test]
    fn headings_wrap_into_one_turn() {
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(2.0 * PI + 0.5) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-12);
        assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-12);
    }
}
