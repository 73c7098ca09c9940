//! The recent history of the run: samples for the plots, jumps for the markers, the
//! trail and the foot prints, each a ring of bounded length.

use std::collections::VecDeque;

use moit_core::hybrid::Mode;
use moit_core::pose::Role;
use moit_core::sim::Trace;

use super::{AppState, EventMark, FOOTPRINTS, HISTORY, Sample, TRACE_DT, TRAIL};

pub(super) fn push_bounded<T>(ring: &mut VecDeque<T>, item: T, cap: usize) {
    while ring.len() >= cap {
        ring.pop_front();
    }
    ring.push_back(item);
}

impl AppState {
    pub(super) fn clear_history(&mut self) {
        self.clear_plots();
        self.trail.clear();
        self.clear_world_path();
        self.clear_swim(false);
        self.footprints.clear();
        self.record_sample();
        let sim = self.run.sim();
        if let Some(foot) = self.stance_foot(sim.mode(), sim.state()) {
            self.add_footprint(foot);
        }
    }

    /// Forget what assumes the running model's state layout (the samples, the event
    /// marks, the trace): at a restart, and when a walker stops or walks again. The
    /// trail and the foot prints are in the world and carry on.
    pub(super) fn clear_plots(&mut self) {
        self.samples.clear();
        self.events.clear();
        self.trace = Trace::sampled(self.run.sim(), TRACE_DT);
        self.section_distance = None;
        self.piece += 1;
    }

    /// The lowest end of the stance primitives of the drawing of `(mode, x)` (the
    /// stance foot, the spoke in contact).
    pub(super) fn stance_foot(&self, mode: Mode, x: &[f64]) -> Option<[f32; 2]> {
        let d = self.run.draw_state(mode, x);
        d.segments
            .iter()
            .filter(|s| s.role == Role::Stance)
            .flat_map(|s| [s.a, s.b])
            .min_by(|a, b| a.y.total_cmp(&b.y))
            .map(|p| [p.x, p.y])
    }

    /// A foot print, unless it is where the last one is (a knee strike does not move
    /// the stance foot).
    pub(super) fn add_footprint(&mut self, foot: [f32; 2]) {
        let same = self
            .footprints
            .back()
            .is_some_and(|p| (p[0] - foot[0]).hypot(p[1] - foot[1]) < 1e-3);
        if !same {
            push_bounded(&mut self.footprints, foot, FOOTPRINTS);
        }
    }

    pub(super) fn record_sample(&mut self) {
        let sim = self.run.sim();
        push_bounded(
            &mut self.samples,
            Sample {
                t: sim.time(),
                mode: sim.mode(),
                x: sim.state().to_vec(),
                u: sim.input().to_vec(),
                piece: self.piece,
            },
            HISTORY,
        );
        let d = self.drawing();
        let p = d.discs.first().map(|c| c.center).unwrap_or(d.focus);
        push_bounded(&mut self.trail, [p.x, p.y], TRAIL);
        self.record_world_point((f64::from(p.x), f64::from(p.y)));
        self.record_swim();
    }

    /// Foot prints (world coordinates), oldest first.
    pub fn footprints(&self) -> &VecDeque<[f32; 2]> {
        &self.footprints
    }

    /// The trace of the run since the last restart (uniform samples every
    /// [`TRACE_DT`] plus the states before and after every jump).
    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// Recent samples, oldest first.
    pub fn samples(&self) -> &VecDeque<Sample> {
        &self.samples
    }

    /// Recent jumps, oldest first.
    pub fn events(&self) -> &VecDeque<EventMark> {
        &self.events
    }

    /// Recent positions of the model's first disc (or its focus), world coordinates.
    pub fn trail(&self) -> &VecDeque<[f32; 2]> {
        &self.trail
    }
}
