//! The app's logic, apart from any UI: the scenario, the running simulation, playback on a
//! fixed timestep, and the recent history the plots and the trail draw from.
//!
//! Time is injected: [`AppState::advance`] takes the frame's `dt` in seconds, so the UI
//! passes `stable_dt` and tests pass whatever they like. Each call advances the
//! simulation by whole ticks of [`TICK`] seconds of simulated time (an accumulator keeps
//! the remainder), at most [`MAX_TICKS_PER_FRAME`] ticks and [`FRAME_BUDGET`] of wall
//! time per call, so a slow model never blocks the UI; the backlog is then dropped.
//!
//! ```
//! use moit_app::state::{AppState, TICK};
//!
//! let mut state = AppState::open("bouncing-ball");
//! assert!(state.error().is_none());
//! for _ in 0..30 {
//!     state.advance(1.0 / 60.0); // what the UI passes: the frame's dt
//! }
//! assert!((state.time() - 0.5).abs() < TICK);
//! ```

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use moit_core::analysis::Section;
use moit_core::hybrid::Mode;
use moit_core::models::{Model, ModelKind};
use moit_core::pose::{Drawing, Role};
use moit_core::scenario::{BUILTIN, Scenario};
use moit_core::sim::{Event, Observer, Outcome, Simulation, StepView, Trace};
use moit_core::terrain::{Segment, Terrain};

use crate::cycle::{CycleJobs, CycleStatus, LimitCycle};

/// Simulated seconds per tick of the fixed timestep.
pub const TICK: f64 = 1.0 / 120.0;
/// Most ticks one call to [`AppState::advance`] takes.
pub const MAX_TICKS_PER_FRAME: usize = 480;
/// Most wall time one call to [`AppState::advance`] spends integrating.
pub const FRAME_BUDGET: Duration = Duration::from_millis(12);
/// Longest frame `dt` honoured (seconds); a longer stall does not make the run jump.
pub const MAX_FRAME_DT: f64 = 0.1;
/// Samples kept for the phase portrait and the time series.
pub const HISTORY: usize = 3000;
/// Events kept for the markers.
pub const EVENT_HISTORY: usize = 400;
/// Points kept in the trail.
pub const TRAIL: usize = 480;
/// Playback speed range (simulated seconds per real second).
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.05..=8.0;
/// Size range of a push or pull (added to the first velocity coordinate, its unit).
pub const PUSH_RANGE: std::ops::RangeInclusive<f64> = 0.01..=3.0;
/// Default size of a push.
pub const DEFAULT_PUSH: f64 = 0.3;
/// Foot prints kept.
pub const FOOTPRINTS: usize = 64;
/// Most rows kept in the exportable trace (the oldest half goes when it is full).
pub const TRACE_ROWS: usize = 400_000;
/// A run whose states at the cycle's section are this close (max norm over the free
/// coordinates) to the fixed point counts as converged.
pub const CONVERGED_TOL: f64 = 1e-3;
/// Sampling interval of the exportable trace (simulated seconds).
pub const TRACE_DT: f64 = 1.0 / 120.0;

/// The scenarios the app opens by default, in order of preference: the first one that
/// is built in (the core's default, the entrained kneed walker on level ground).
pub const DEFAULT_SCENARIOS: &[&str] = &[moit_core::scenario::DEFAULT_SCENARIO, "rimless-wheel"];

/// The scenario the app opens with no arguments: the first of [`DEFAULT_SCENARIOS`]
/// that is built in.
pub fn default_scenario() -> &'static str {
    DEFAULT_SCENARIOS
        .iter()
        .copied()
        .find(|name| BUILTIN.iter().any(|(n, _)| n == name))
        .unwrap_or(moit_core::scenario::DEFAULT_SCENARIO)
}

/// One recorded state. Samples of the same `piece` are joined by a line; a jump starts a
/// new piece, so plots do not draw a line across a reset.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// State.
    pub x: Vec<f64>,
    /// Input vector (empty for models without inputs).
    pub u: Vec<f64>,
    /// Continuous piece of the trajectory this sample belongs to.
    pub piece: u64,
}

/// One recorded jump.
#[derive(Debug, Clone, PartialEq)]
pub struct EventMark {
    /// Event time.
    pub t: f64,
    /// Name of the guard that fired (`push` or `pull` for the user's impulses).
    pub guard: &'static str,
    /// Index of the guard in `mode_before` (`usize::MAX` for a push or pull).
    pub guard_index: usize,
    /// Mode before the jump.
    pub mode_before: Mode,
    /// Mode after the jump.
    pub mode_after: Option<Mode>,
    /// State just before the jump.
    pub before: Vec<f64>,
    /// State just after (`None` when the jump ended the run).
    pub after: Option<Vec<f64>>,
}

/// Where the run stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunStatus {
    /// Advancing in real time.
    Running,
    /// Paused by the user.
    Paused,
    /// The run ended; see [`AppState::outcome`].
    Ended,
}

/// The app's state, without UI.
pub struct AppState {
    scenario: Scenario,
    /// What the scenario was opened from (a built-in name or a path), for the settings.
    source: String,
    sim: Simulation<Box<dyn Model>>,
    /// Playback speed (simulated seconds per real second), within [`SPEED_RANGE`].
    pub speed: f64,
    /// End the run at the scenario's `sim.t_max`.
    pub stop_at_t_max: bool,
    /// Index into the model's `phase_pairs()` shown in the phase portrait.
    pub phase_pair: usize,
    /// Channel of the time series ([`AppState::series_names`]); `None`: the default
    /// (the CPG's output for CPG models, else the phase portrait's coordinate).
    pub series_channel: Option<usize>,
    /// Size of a push or pull, within [`PUSH_RANGE`].
    pub push_size: f64,
    paused: bool,
    outcome: Option<Outcome>,
    error: Option<String>,
    notice: Option<String>,
    accumulator: f64,
    samples: VecDeque<Sample>,
    events: VecDeque<EventMark>,
    trail: VecDeque<[f32; 2]>,
    footprints: VecDeque<[f32; 2]>,
    trace: Trace,
    piece: u64,
    restarts: u64,
    dropped_backlog: u64,
    /// Events of simulations replaced by a live parameter change (the count carries on).
    events_before: usize,
    cycle: CycleJobs,
    /// Distance from the fixed point at the last section crossing (with a known cycle).
    section_distance: Option<f64>,
    /// Ticks taken by the last call to `advance`.
    last_ticks: usize,
}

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
                x: e.x_before.to_vec(),
                u: self.u.to_vec(),
                piece: *self.piece,
            },
            HISTORY,
        );
        *self.piece += 1;
        if e.mode_after.is_some() {
            push_bounded(
                self.samples,
                Sample {
                    t: e.t,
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

fn push_bounded<T>(ring: &mut VecDeque<T>, item: T, cap: usize) {
    while ring.len() >= cap {
        ring.pop_front();
    }
    ring.push_back(item);
}

/// A scenario that is known to work, for when the requested one does not.
fn fallback_scenario() -> (Scenario, Simulation<Box<dyn Model>>) {
    let candidates = DEFAULT_SCENARIOS
        .iter()
        .map(|name| Scenario::builtin(name))
        .chain(ModelKind::ALL.iter().map(|&k| Ok(Scenario::for_model(k))));
    for scenario in candidates.flatten() {
        if let Ok(sim) = scenario.simulation() {
            return (scenario, sim);
        }
    }
    // Only reachable if every built-in model is broken, which the core's tests rule out.
    panic!("moit-app: no built-in scenario can be simulated");
}

/// Build the simulation of `scenario`; if its initial state does not suit its parameters
/// (a slider moved the slope past the wheel's stance angle), restart from the model's
/// default initial state for these parameters instead.
fn simulation_for(scenario: &mut Scenario) -> Result<Simulation<Box<dyn Model>>, String> {
    match scenario.simulation() {
        Ok(sim) => Ok(sim),
        Err(first) => {
            let model = scenario.build().map_err(|e| e.to_string())?;
            let (mode, x) = scenario.model.default_initial(&scenario.params);
            if model.check_state(mode, &x).is_err() {
                return Err(first.to_string());
            }
            scenario.initial_mode = mode;
            scenario.initial = x;
            scenario.simulation().map_err(|e| e.to_string())
        }
    }
}

impl AppState {
    /// Open a built-in scenario name or a `.toml` path. On failure the default scenario
    /// runs and [`AppState::error`] says why: this never fails.
    pub fn open(name_or_path: &str) -> Self {
        match Self::try_open(name_or_path) {
            Ok(state) => state,
            Err(message) => {
                let (scenario, sim) = fallback_scenario();
                let name = scenario.name.clone();
                let mut state = Self::with(scenario, name, sim);
                state.error = Some(message);
                state
            }
        }
    }

    /// Open a built-in scenario name or a `.toml` path; the error reads
    /// `could not open <name>: <why>`.
    pub fn try_open(name_or_path: &str) -> Result<Self, String> {
        let (scenario, sim) = Self::load_scenario(name_or_path)?;
        Ok(Self::with(scenario, name_or_path.to_string(), sim))
    }

    fn load_scenario(name_or_path: &str) -> Result<(Scenario, Simulation<Box<dyn Model>>), String> {
        let name = name_or_path.trim();
        let fail = |e: &dyn std::fmt::Display| format!("could not open {name}: {e}");
        if name.is_empty() {
            return Err(fail(&"no scenario name or path given"));
        }
        let mut scenario = Scenario::load(name).map_err(|e| fail(&e))?;
        let sim = simulation_for(&mut scenario).map_err(|e| fail(&e))?;
        Ok((scenario, sim))
    }

    fn with(scenario: Scenario, source: String, sim: Simulation<Box<dyn Model>>) -> Self {
        let trace = Trace::sampled(&sim, TRACE_DT);
        let mut state = Self {
            scenario,
            source,
            sim,
            speed: 1.0,
            stop_at_t_max: true,
            phase_pair: 0,
            series_channel: None,
            push_size: DEFAULT_PUSH,
            paused: false,
            outcome: None,
            error: None,
            notice: None,
            accumulator: 0.0,
            samples: VecDeque::new(),
            events: VecDeque::new(),
            trail: VecDeque::new(),
            footprints: VecDeque::new(),
            trace,
            piece: 0,
            restarts: 0,
            dropped_backlog: 0,
            events_before: 0,
            cycle: CycleJobs::new(),
            section_distance: None,
            last_ticks: 0,
        };
        state.clear_history();
        state.cycle.request(&state.scenario);
        state
    }

    /// Replace the running scenario with `name_or_path` (the side panel's "Load"). On
    /// failure the current run goes on and the error is kept for display.
    pub fn load(&mut self, name_or_path: &str) -> Result<(), String> {
        match Self::load_scenario(name_or_path) {
            Ok((scenario, sim)) => {
                self.install(scenario, name_or_path.trim().to_string(), sim);
                self.error = None;
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// Switch to another model: its built-in scenario if there is one, else its defaults.
    pub fn set_model(&mut self, kind: ModelKind) {
        if kind == self.scenario.model {
            return;
        }
        let attempt = if BUILTIN.iter().any(|(n, _)| *n == kind.name()) {
            Self::load_scenario(kind.name())
        } else {
            Err(String::new())
        };
        let result = attempt.or_else(|_| {
            let mut scenario = Scenario::for_model(kind);
            simulation_for(&mut scenario)
                .map(|sim| (scenario, sim))
                .map_err(|e| format!("could not start {kind}: {e}"))
        });
        match result {
            Ok((scenario, sim)) => {
                self.install(scenario, kind.name().to_string(), sim);
                self.error = None;
            }
            Err(message) => self.error = Some(message),
        }
    }

    fn install(&mut self, scenario: Scenario, source: String, sim: Simulation<Box<dyn Model>>) {
        self.scenario = scenario;
        self.source = source;
        self.sim = sim;
        self.phase_pair = 0;
        self.series_channel = None;
        self.notice = None;
        self.restarted();
        self.cycle.request(&self.scenario);
    }

    /// Set a parameter of the model and rebuild it. A parameter whose table entry says
    /// `restarts` restarts the run from the initial state; the others apply live: the
    /// rebuilt model carries on from the current time, mode and state (and the history
    /// stays). Out-of-range values and unknown keys are errors (also kept for display)
    /// and leave the run alone. The limit cycle is recomputed in the background.
    pub fn set_param(&mut self, key: &str, value: f64) -> Result<(), String> {
        let mut scenario = self.scenario.clone();
        let restarts = scenario
            .params
            .specs()
            .iter()
            .find(|s| s.key == key)
            .is_none_or(|s| s.restarts);
        let result = scenario
            .params
            .set(key, value)
            .map_err(|e| e.to_string())
            .and_then(|()| {
                if restarts {
                    return simulation_for(&mut scenario).map(|sim| (sim, true));
                }
                // Live: the same time, mode and state under the new model; if the state
                // does not suit it, restart instead.
                let live = scenario
                    .build()
                    .map_err(|e| e.to_string())
                    .and_then(|model| {
                        Simulation::new_at(
                            model,
                            self.sim.time(),
                            self.sim.mode(),
                            self.sim.state(),
                            *self.sim.options(),
                        )
                        .map_err(|e| e.to_string())
                    });
                match live {
                    Ok(sim) if self.outcome.is_none() => Ok((sim, false)),
                    _ => simulation_for(&mut scenario).map(|sim| (sim, true)),
                }
            });
        self.adopt(scenario, result)
    }

    /// Take a changed scenario and its simulation (`restarted`: a new run; else the run
    /// goes on under the new model), or keep everything and show the error.
    fn adopt(
        &mut self,
        scenario: Scenario,
        result: Result<(Simulation<Box<dyn Model>>, bool), String>,
    ) -> Result<(), String> {
        match result {
            Ok((sim, restarted)) => {
                self.scenario = scenario;
                if restarted {
                    self.sim = sim;
                    self.restarted();
                } else {
                    self.events_before += self.sim.events();
                    self.sim = sim;
                }
                self.error = None;
                self.cycle.request(&self.scenario);
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// The terrain the model walks, if it walks one.
    pub fn terrain(&self) -> Option<&Terrain> {
        self.model().terrain()
    }

    /// Replace the terrain (validated by the core: the error names the segment and the
    /// allowed range, and the run goes on unchanged) and restart on it.
    pub fn set_terrain(&mut self, terrain: Vec<Segment>) -> Result<(), String> {
        let mut scenario = self.scenario.clone();
        let result = Terrain::new(terrain)
            .and_then(|t| scenario.set_terrain(Some(t)))
            .map_err(|e| e.to_string())
            .and_then(|()| simulation_for(&mut scenario))
            .map(|sim| (sim, true));
        self.adopt(scenario, result)
    }

    /// Restart the run from the scenario's initial state.
    pub fn reset(&mut self) {
        match simulation_for(&mut self.scenario) {
            Ok(sim) => {
                self.sim = sim;
                self.restarted();
            }
            Err(message) => self.error = Some(message),
        }
    }

    fn restarted(&mut self) {
        self.outcome = None;
        self.accumulator = 0.0;
        self.restarts += 1;
        self.events_before = 0;
        self.clear_history();
    }

    fn clear_history(&mut self) {
        self.samples.clear();
        self.events.clear();
        self.trail.clear();
        self.footprints.clear();
        self.trace = Trace::sampled(&self.sim, TRACE_DT);
        self.section_distance = None;
        self.piece = 0;
        self.record_sample();
        if let Some(foot) = self.stance_foot(self.sim.mode(), self.sim.state()) {
            self.add_footprint(foot);
        }
    }

    /// Push (`direction = 1`) or pull (`-1`): add `direction · push_size` to the first
    /// velocity coordinate (for a walker, the stance leg's rate), signed so that a push
    /// moves the model's focus (a walker's hip) forward, +x. The same semantics as
    /// `moit_core::game::Character::push`, through `Simulation::set_state`.
    pub fn push(&mut self, direction: f64) -> Result<(), String> {
        let word = if direction >= 0.0 { "push" } else { "pull" };
        let result = self.try_push(direction, word);
        match &result {
            Ok(text) => {
                self.notice = Some(text.clone());
                self.error = None;
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result.map(|_| ())
    }

    fn try_push(&mut self, direction: f64, word: &'static str) -> Result<String, String> {
        if self.outcome.is_some() {
            return Err(format!("cannot {word}: the run has ended (reset first)"));
        }
        let mode = self.sim.mode();
        let forward = self
            .model()
            .forward_push(mode, self.sim.state(), self.sim.input())
            .ok_or_else(|| {
                format!(
                    "cannot {word}: model '{}' has no velocity coordinates",
                    self.model_kind()
                )
            })?;
        let before = self.sim.state().to_vec();
        let scale = direction.signum() * self.push_size;
        let dv: Vec<f64> = forward.iter().map(|f| f * scale).collect();
        moit_core::models::push(&mut self.sim, &dv).map_err(|e| format!("cannot {word}: {e}"))?;
        let x = self.sim.state().to_vec();
        let dof = dv.len();
        push_bounded(
            &mut self.events,
            EventMark {
                t: self.sim.time(),
                guard: word,
                guard_index: usize::MAX,
                mode_before: mode,
                mode_after: Some(mode),
                before,
                after: Some(x),
            },
            EVENT_HISTORY,
        );
        self.piece += 1;
        self.record_sample();
        Ok(format!(
            "{word}: {} {:+.3} at t = {:.3} s",
            self.state_name(dof),
            dv[0],
            self.sim.time()
        ))
    }

    /// +1 if increasing the first velocity pushes the model forward (+x), -1 if it
    /// pushes it backward (a walker's stance angle grows backwards); see
    /// `Model::forward_push`.
    pub fn forward_sign(&self) -> f64 {
        self.model()
            .forward_push(self.sim.mode(), self.sim.state(), self.sim.input())
            .map_or(1.0, |f| f[0])
    }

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
        let mut target = self.sim.time() + TICK;
        if self.stop_at_t_max {
            target = target.min(t_max);
        }
        let u = self.sim.input().to_vec();
        let mut recorder = Recorder {
            samples: &mut self.samples,
            events: &mut self.events,
            trace: &mut self.trace,
            piece: &mut self.piece,
            u: &u,
            new_events: 0,
        };
        let ended = self.sim.run_until(target, &mut recorder);
        let new_events = recorder.new_events;
        if self.trace.rows.len() > TRACE_ROWS {
            self.trace.rows.drain(..TRACE_ROWS / 2);
        }
        let first_new = self.events.len().saturating_sub(new_events);
        for k in first_new..self.events.len() {
            let e = &self.events[k];
            if let (Some(mode), Some(after)) = (e.mode_after, e.after.clone()) {
                let (mode_before, guard) = (e.mode_before, e.guard_index);
                if let Some(foot) = self.stance_foot(mode, &after) {
                    self.add_footprint(foot);
                }
                self.check_section(mode_before, guard, &after);
            }
        }
        self.record_sample();
        self.outcome = match ended {
            Some(outcome) => Some(outcome),
            None if self.stop_at_t_max && self.sim.time() >= t_max => {
                Some(Outcome::TimeUp { t: self.sim.time() })
            }
            None => None,
        };
    }

    /// The lowest end of the stance primitives of the drawing of `(mode, x)` (the
    /// stance foot, the spoke in contact).
    fn stance_foot(&self, mode: Mode, x: &[f64]) -> Option<[f32; 2]> {
        let d = self.model().draw(mode, x, self.sim.input());
        d.segments
            .iter()
            .filter(|s| s.role == Role::Stance)
            .flat_map(|s| [s.a, s.b])
            .min_by(|a, b| a.y.total_cmp(&b.y))
            .map(|p| [p.x, p.y])
    }

    /// A foot print, unless it is where the last one is (a knee strike does not move
    /// the stance foot).
    fn add_footprint(&mut self, foot: [f32; 2]) {
        let same = self
            .footprints
            .back()
            .is_some_and(|p| (p[0] - foot[0]).hypot(p[1] - foot[1]) < 1e-3);
        if !same {
            push_bounded(&mut self.footprints, foot, FOOTPRINTS);
        }
    }

    /// After a jump through the cycle's section: how far the state is from the cycle.
    fn check_section(&mut self, mode_before: Mode, guard: usize, after: &[f64]) {
        let CycleStatus::Ready(cycle) = self.cycle.status() else {
            return;
        };
        if let Section::Event { mode, guard: g } = cycle.spec.section
            && mode == mode_before
            && g == guard
        {
            self.section_distance = cycle.distance(after);
        }
    }

    fn record_sample(&mut self) {
        push_bounded(
            &mut self.samples,
            Sample {
                t: self.sim.time(),
                x: self.sim.state().to_vec(),
                u: self.sim.input().to_vec(),
                piece: self.piece,
            },
            HISTORY,
        );
        let d = self.drawing();
        let p = d.discs.first().map(|c| c.center).unwrap_or(d.focus);
        push_bounded(&mut self.trail, [p.x, p.y], TRAIL);
    }

    /// The scenario being run (with the parameters as currently set).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// What the scenario was opened from: a built-in name or a path.
    pub fn source(&self) -> &str {
        &self.source
    }
    /// The model being simulated.
    pub fn model(&self) -> &dyn Model {
        self.sim.system().as_ref()
    }
    /// Which model.
    pub fn model_kind(&self) -> ModelKind {
        self.scenario.model
    }
    /// The simulation.
    pub fn sim(&self) -> &Simulation<Box<dyn Model>> {
        &self.sim
    }
    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }
    /// Total energy now, for models that have one.
    pub fn energy(&self) -> Option<f64> {
        self.model().energy(self.sim.mode(), self.sim.state())
    }
    /// Whether the user paused the run.
    pub fn paused(&self) -> bool {
        self.paused
    }
    /// Running, paused or ended.
    pub fn status(&self) -> RunStatus {
        if self.outcome.is_some() {
            RunStatus::Ended
        } else if self.paused {
            RunStatus::Paused
        } else {
            RunStatus::Running
        }
    }
    /// Why the run ended, once it has.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }
    /// One line for the status display: the outcome once the run has ended (`fell: ...`
    /// with the reason, `Zeno: ...`), else `converged` (to the limit cycle), `walking`
    /// (`rolling`, `running`) and `paused`.
    pub fn status_text(&self) -> String {
        let motion = self.motion_text();
        match (&self.outcome, self.paused) {
            (Some(o), _) => o.to_string(),
            (None, true) => format!("paused ({motion})"),
            (None, false) => motion,
        }
    }

    /// `converged (|Δ| = …)`, `walking (|Δ| = … from the limit cycle)` or just the verb.
    fn motion_text(&self) -> String {
        let verb = if self.is_walker() {
            "walking"
        } else if self.model_kind() == ModelKind::RimlessWheel {
            "rolling"
        } else {
            "running"
        };
        match self.section_distance {
            Some(d) if d < CONVERGED_TOL => format!("converged to the limit cycle (|Δ| = {d:.1e})"),
            Some(d) => format!("{verb} (|Δ| = {d:.1e} from the limit cycle)"),
            None => verb.to_string(),
        }
    }

    /// Whether the model is a legged walker (stance and swing legs in its drawing).
    pub fn is_walker(&self) -> bool {
        self.drawing()
            .segments
            .iter()
            .any(|s| s.role == Role::Swing)
    }

    /// Whether the last crossing of the cycle's section was within [`CONVERGED_TOL`] of
    /// the fixed point.
    pub fn converged(&self) -> bool {
        self.outcome.is_none() && self.section_distance.is_some_and(|d| d < CONVERGED_TOL)
    }

    /// Distance from the fixed point at the last section crossing (once the cycle is
    /// known).
    pub fn section_distance(&self) -> Option<f64> {
        self.section_distance
    }

    /// The limit cycle of the current parameters: not applicable, computing, ready or
    /// failed. Call [`AppState::poll_cycle`] to collect a finished job.
    pub fn cycle_status(&self) -> &CycleStatus {
        self.cycle.status()
    }

    /// The limit cycle, once known.
    pub fn limit_cycle(&self) -> Option<&LimitCycle> {
        match self.cycle.status() {
            CycleStatus::Ready(c) => Some(c),
            _ => None,
        }
    }

    /// Collect the background cycle computation if it has finished (the UI calls this
    /// every frame). Returns whether anything changed.
    pub fn poll_cycle(&mut self) -> bool {
        self.cycle.poll(&self.scenario)
    }

    /// Whether a background cycle computation is running.
    pub fn cycle_busy(&self) -> bool {
        self.cycle.busy()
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

    /// Write the trace as CSV (the core's `Trace::write_csv`, with an energy column when
    /// the model has one).
    pub fn export_csv(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let result = if path.is_empty() {
            Err("could not export: no path given".to_string())
        } else {
            self.write_trace(path)
                .map_err(|e| format!("could not export {path}: {e}"))
        };
        match &result {
            Ok(()) => {
                self.error = None;
                self.notice = Some(format!(
                    "exported {} rows to {path}",
                    self.trace.rows.len() + 1
                ));
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result
    }

    fn write_trace(&self, path: &str) -> std::io::Result<()> {
        let mut trace = self.trace.clone();
        trace.close(&self.sim);
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let model = self.model();
        let energy = |m: Mode, x: &[f64]| model.energy(m, x);
        let has_energy = model.energy(self.sim.mode(), self.sim.state()).is_some();
        trace.write_csv(file, has_energy.then_some(&energy as _))
    }

    /// Names of the time-series channels: the state components, the inputs (`u.name`)
    /// and, for CPG models, the CPG's output (the paddle).
    pub fn series_names(&self) -> Vec<String> {
        let m = self.model();
        let mut names: Vec<String> = (0..m.dim()).map(|i| self.state_name(i)).collect();
        names.extend((0..m.input_dim()).map(|i| format!("u.{}", m.input_name(i))));
        if let Some(name) = self.cpg_output_name() {
            names.push(name.into());
        }
        names
    }

    /// The channel the time series shows: the chosen one, else the CPG's output for CPG
    /// models, else the phase portrait's coordinate.
    pub fn series_index(&self) -> usize {
        let n = self.series_names().len();
        match self.series_channel {
            Some(c) if c < n => c,
            _ if self.cpg_output_name().is_some() => n - 1,
            _ => self.phase_indices().0,
        }
    }

    /// Channel `c` of a sample, as a function (built once per plot).
    pub fn series(&self, c: usize) -> impl Fn(&Sample) -> Option<f64> + '_ {
        let model = self.model();
        let dim = model.dim();
        let inputs = model.input_dim();
        move |s: &Sample| {
            if c < dim {
                s.x.get(c).copied()
            } else if c < dim + inputs {
                s.u.get(c - dim).copied()
            } else {
                model.cpg_output(&s.x).map(|(_, v)| v)
            }
        }
    }

    /// The name of the CPG's output, for models coupled to a CPG (core's
    /// `Model::cpg_output`: the ball's paddle, the walker's hip torque).
    fn cpg_output_name(&self) -> Option<&'static str> {
        self.model()
            .cpg_output(self.sim.state())
            .map(|(name, _)| name)
    }

    /// Ticks the last call to [`AppState::advance`] took.
    pub fn last_ticks(&self) -> usize {
        self.last_ticks
    }

    /// Events so far in this run (across live parameter changes).
    pub fn event_count(&self) -> usize {
        self.events_before + self.sim.events()
    }
    /// The last error, for display.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }
    /// Forget the last error.
    pub fn clear_error(&mut self) {
        self.error = None;
    }
    /// Record an error for display (a failed save, say).
    pub fn set_error(&mut self, message: impl Into<String>) {
        self.error = Some(message.into());
    }
    /// An informational message (a successful save), for display.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }
    /// Set the informational message.
    pub fn set_notice(&mut self, message: impl Into<String>) {
        self.notice = Some(message.into());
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
    /// How many times the run has (re)started; views reset their camera when it changes.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }
    /// How many frames dropped their backlog because they hit the tick or time cap.
    pub fn dropped_backlog(&self) -> u64 {
        self.dropped_backlog
    }
    /// The model's drawing at the current state (world coordinates, Y up).
    pub fn drawing(&self) -> Drawing {
        self.model()
            .draw(self.sim.mode(), self.sim.state(), self.sim.input())
    }
    /// The `(q, q̇)` index pair of the phase portrait.
    pub fn phase_indices(&self) -> (usize, usize) {
        let pairs = self.model().phase_pairs();
        pairs
            .get(self.phase_pair)
            .or(pairs.first())
            .copied()
            .unwrap_or((0, 1.min(self.model().dim().saturating_sub(1))))
    }
    /// Name of state component `i`.
    pub fn state_name(&self, i: usize) -> String {
        if i < self.model().dim() {
            self.model().state_name(i).into_owned()
        } else {
            format!("x{i}")
        }
    }
    /// Write the scenario (with the current parameters) as TOML to `path`.
    pub fn save(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let result = if path.is_empty() {
            Err("could not save: no path given".to_string())
        } else {
            std::fs::write(path, self.scenario.to_toml())
                .map_err(|e| format!("could not save {path}: {e}"))
        };
        match &result {
            Ok(()) => {
                self.error = None;
                self.notice = Some(format!("saved {path}"));
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result
    }
}
