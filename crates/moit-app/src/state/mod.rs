//! The app's logic, apart from any UI: the scenario, the running simulation, playback on a
//! fixed timestep, and the recent history the plots and the trail draw from.
//!
//! Time is injected: [`AppState::advance`] takes the frame's `dt` in seconds, so the UI
//! passes `stable_dt` and tests pass whatever they like. Each call advances the
//! simulation by whole ticks of [`TICK`] seconds of simulated time (an accumulator keeps
//! the remainder), at most [`MAX_TICKS_PER_FRAME`] ticks and [`FRAME_BUDGET`] of wall
//! time per call, so a slow model never blocks the UI; the backlog is then dropped.
//!
//! The state is one [`AppState`]; its methods live by concern in the files of this
//! module: `open` (opening scenarios and models), `run` (the simulation, or a walker's
//! [`Switcher`] that stops and walks again), `edit` (parameters, terrain, reset, push),
//! `place` (a run from a given state, a jump, a velocity change: the motion graph's
//! clicks), `group` (the group actions and the predicted cycle), `transitions` (the Stop
//! and Walk requests, the journey), `stance` (the stance's support bands and basin),
//! `driver` (the fixed timestep), `history` (samples, events, trail, foot prints),
//! `readout` (what the UI displays), `world` (foot actuation's energy per step), `swim` (the
//! fish's head path and distance swum), `files` (save and export) and [`settings`] (what
//! persists between runs).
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

pub mod settings;

mod driver;
mod edit;
mod files;
mod group;
mod history;
mod open;
mod place;
mod readout;
mod run;
mod stance;
mod swim;
mod transitions;
mod world;

use std::collections::VecDeque;
use std::time::Duration;

use moit_core::models::{Model, ModelKind};
use moit_core::pose::Drawing;
use moit_core::scenario::{BUILTIN, Scenario};
use moit_core::sim::{Outcome, Simulation, Trace};
use moit_core::transition::{JourneyRow, Switcher};

use crate::cycle::CycleJobs;
pub use crate::series::{EventMark, Sample};
pub use group::{Prediction, reference_scenario};
use run::Run;
pub use stance::{StanceAction, StanceView};
pub use swim::{DEFAULT_SWIM_JOINTS, SWIM_TRAIL, SwimReadout};
pub use world::StepEnergy;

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
/// Journey rows kept for the support-leg plot (about a minute).
pub const JOURNEY: usize = 4000;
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
    /// The simulation, or a walker's switcher (see `run`).
    run: Run,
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
    /// The fish's joints the swim plots show ([`AppState::swim_joints`] clamps them).
    swim_joints: [usize; 4],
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
    /// The reference cycle's jobs (every group parameter at the identity), when it is not
    /// the current cycle itself (`reference_shared`); see `group`.
    reference: CycleJobs,
    /// The reference scenario last asked for.
    reference_of: Option<Scenario>,
    /// Whether the reference cycle is the current one (every action at the identity).
    reference_shared: bool,
    /// Distance from the fixed point at the last section crossing (with a known cycle).
    section_distance: Option<f64>,
    /// Ticks taken by the last call to `advance`.
    last_ticks: usize,
    /// The support leg's journey across switches (walkers), oldest first.
    journey: VecDeque<JourneyRow>,
    /// The switcher's switches and messages already taken note of.
    switches_seen: usize,
    messages_seen: usize,
    /// The run out of the sagittal plane: foot actuation's energy per step.
    world: world::World,
    /// The fish's head path and distance swum.
    swim: swim::Swim,
}

impl AppState {
    /// The scenario being run (with the parameters as currently set).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// What the scenario was opened from: a built-in name or a path.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The model being simulated (for a walker that stopped, its stance).
    pub fn model(&self) -> &dyn Model {
        self.run.sim().system().as_ref()
    }

    /// Which model.
    pub fn model_kind(&self) -> ModelKind {
        self.scenario.model
    }

    /// The running simulation (a walker's, or its stance's while it stands).
    pub fn sim(&self) -> &Simulation<Box<dyn Model>> {
        self.run.sim()
    }

    /// The walker's switcher (models whose `biped()` is some), for its primitive, its
    /// switches and its messages.
    pub fn switcher(&self) -> Option<&Switcher> {
        self.run.switcher()
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.sim().time()
    }

    /// Total energy now, for models that have one.
    pub fn energy(&self) -> Option<f64> {
        self.model().energy(self.sim().mode(), self.sim().state())
    }

    /// The energy's unit: the stance's is per unit mass.
    pub fn energy_unit(&self) -> &'static str {
        if self.model().as_stance().is_some() {
            "J/kg"
        } else {
            "J"
        }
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

    /// Ticks the last call to [`AppState::advance`] took.
    pub fn last_ticks(&self) -> usize {
        self.last_ticks
    }

    /// Events so far in this run (across live parameter changes).
    pub fn event_count(&self) -> usize {
        self.events_before + self.sim().events()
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

    /// How many times the run has (re)started; views reset their camera when it changes.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// How many frames dropped their backlog because they hit the tick or time cap.
    pub fn dropped_backlog(&self) -> u64 {
        self.dropped_backlog
    }

    /// The model's drawing at the current state (world coordinates, Y up; a stopped
    /// walker's stance stands at its feet).
    pub fn drawing(&self) -> Drawing {
        self.run.draw()
    }
}
