//! The simulation driver: playback on a fixed timestep of [`TICK`] seconds with an
//! accumulator, capped per frame (see the module docs of [`super`]), and the observer that
//! records each tick's jumps.

use std::collections::VecDeque;
use std::time::Instant;

use moit_core::analysis::Section;
use moit_core::hybrid::Mode;
use moit_core::sim::{Event, Observer, Outcome, StepView, Trace};

use super::history::push_bounded;
use super::{
    AppState, EVENT_HISTORY, EventMark, FRAME_BUDGET, HISTORY, MAX_FRAME_DT, MAX_TICKS_PER_FRAME,
    RunStatus, SPEED_RANGE, Sample, TICK, TRACE_ROWS,
};
use crate::cycle::CycleStatus;

/// Collects jumps into the history while the simulation runs.
struct Recorder<'a> {
    samples: &'a mut VecDeque<Sample>,
    events: &'a mut VecDeque<EventMark>,
    trace: &'a mut Trace,
    piece: &'a mut u64,
    u: &'a [f64],
    new_events: usize,
}

impl Observer for Recorder<'_> {
    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        self.trace.on_step(step, x);
    }

    fn on_event(&mut self, e: &Event<'_>) {
        self.trace.on_event(e);
        push_bounded(
            self.samples,
            Sample {
                t: e.t,
                mode: e.mode_before,
                x: e.x_before.to_vec(),
                u: self.u.to_vec(),
                piece: *self.piece,
            },
            HISTORY,
        );
        *self.piece += 1;
        if let Some(mode) = e.mode_after {
            push_bounded(
                self.samples,
                Sample {
                    t: e.t,
                    mode,
                    x: e.x_after.to_vec(),
                    u: self.u.to_vec(),
                    piece: *self.piece,
                },
                HISTORY,
            );
        }
        push_bounded(
            self.events,
            EventMark {
                t: e.t,
                guard: e.guard_name,
                guard_index: e.guard,
                mode_before: e.mode_before,
                mode_after: e.mode_after,
                before: e.x_before.to_vec(),
                after: e.mode_after.map(|_| e.x_after.to_vec()),
            },
            EVENT_HISTORY,
        );
        self.new_events += 1;
    }
}

impl AppState {
    /// Pause or resume.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
        self.accumulator = 0.0;
    }

    /// Toggle pause.
    pub fn toggle_pause(&mut self) {
        self.set_paused(!self.paused);
    }

    /// Pause and advance by exactly one tick of [`TICK`] seconds.
    pub fn step_once(&mut self) {
        self.set_paused(true);
        if self.outcome.is_none() {
            self.tick();
        }
    }

    /// Advance by a frame of `dt` real seconds (scaled by the playback speed). Returns
    /// whether the run is still going (the UI then asks for another frame).
    pub fn advance(&mut self, dt: f64) -> bool {
        self.last_ticks = 0;
        if self.status() != RunStatus::Running {
            return false;
        }
        let dt = if dt.is_finite() {
            dt.clamp(0.0, MAX_FRAME_DT)
        } else {
            0.0
        };
        let speed = self.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
        self.accumulator += dt * speed;
        let started = Instant::now();
        let mut ticks = 0;
        // A small slack so that float round-off in the accumulator does not lose a tick.
        while self.accumulator >= TICK * (1.0 - 1e-9) && self.outcome.is_none() {
            if ticks >= MAX_TICKS_PER_FRAME || started.elapsed() > FRAME_BUDGET {
                self.dropped_backlog += 1;
                self.accumulator = 0.0;
                break;
            }
            self.tick();
            self.accumulator -= TICK;
            ticks += 1;
        }
        self.accumulator = self.accumulator.max(0.0);
        self.last_ticks = ticks;
        self.outcome.is_none()
    }

    fn tick(&mut self) {
        let t_max = self.scenario.sim.t_max;
        let sim = self.run.sim();
        let mut target = sim.time() + TICK;
        if self.stop_at_t_max {
            target = target.min(t_max);
        }
        let u = sim.input().to_vec();
        let events_before_tick = sim.events();
        let mut recorder = Recorder {
            samples: &mut self.samples,
            events: &mut self.events,
            trace: &mut self.trace,
            piece: &mut self.piece,
            u: &u,
            new_events: 0,
        };
        let ended = self.run.run_until(target, &mut recorder);
        let new_events = recorder.new_events;
        if self.trace.rows.len() > TRACE_ROWS {
            self.trace.rows.drain(..TRACE_ROWS / 2);
        }
        if self.after_switches(events_before_tick, new_events) {
            // The plots started again: the stance's feet (or the walker's stance foot).
            let sim = self.run.sim();
            if let Some(foot) = self.stance_foot(sim.mode(), sim.state()) {
                self.add_footprint(foot);
            }
        }
        let first_new = self.events.len().saturating_sub(new_events);
        for k in first_new..self.events.len() {
            let e = &self.events[k];
            if let (Some(mode), Some(after)) = (e.mode_after, e.after.clone()) {
                let (mode_before, guard) = (e.mode_before, e.guard_index);
                self.world
                    .on_event(self.run.sim().system().as_ref(), &self.events[k]);
                if let Some(foot) = self.stance_foot(mode, &after) {
                    self.add_footprint(foot);
                }
                self.check_section(mode_before, guard, &after);
            }
        }
        self.world_follow_primitive();
        self.record_sample();
        self.outcome = match ended {
            Some(outcome) => Some(outcome),
            None if self.stop_at_t_max && self.time() >= t_max => {
                Some(Outcome::TimeUp { t: self.time() })
            }
            None => None,
        };
    }

    /// After a jump through the cycle's section: how far the state is from the cycle.
    fn check_section(&mut self, mode_before: Mode, guard: usize, after: &[f64]) {
        // The cycle is the walker's: a standing walker's stance has another layout.
        let CycleStatus::Ready(cycle) = self.cycle.status() else {
            return;
        };
        if self.run.standing() {
            return;
        }
        if let Section::Event { mode, guard: g } = cycle.spec.section
            && mode == mode_before
            && g == guard
        {
            self.section_distance = cycle.distance(after);
        }
    }
}
