//! # moit-app
//!
//! The desktop window of **moit** (eframe on wgpu): pick a model or a scenario, move its
//! parameters, and watch the motion, its phase portrait and a time series in real time.
//!
//! The app is a library with a thin binary (`src/main.rs`):
//! - [`state`]: the logic, no UI: the scenario, the running simulation on a fixed
//!   timestep, the recent history. Tests drive it with injected time;
//! - [`MoitApp`]: the UI around an [`AppState`], as an [`eframe::App`]; [`MoitApp::show`]
//!   draws into any [`egui::Ui`], so `egui_kittest` tests run it without a GPU;
//! - [`cycle`]: the limit cycle of the current parameters, computed on a background
//!   thread (`moit_core::metrics::scenario_cycle`, then one period simulated from the
//!   fixed point);
//! - [`export`]: the phase portrait's PNG (a crop of an egui screenshot);
//! - [`Settings`]: what persists between runs (eframe storage).
//!
//! The fronts compute no physics: everything drawn comes from `moit-core` (the model's
//! `draw()`, `phase_pairs()` and `energy()`, and the simulation's events).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cycle;
pub mod export;
pub mod state;
mod terrain_editor;
mod view;

use std::time::Instant;

pub use cycle::{CycleStatus, LimitCycle};
pub use eframe::egui;
pub use state::{AppState, RunStatus, default_scenario};

/// Settings kept between runs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The last scenario opened: a built-in name or a path.
    pub scenario: String,
    /// Playback speed.
    pub speed: f64,
    /// End runs at the scenario's `t_max`.
    pub stop_at_t_max: bool,
    /// Path in the "Scenario file" field.
    pub scenario_path: String,
    /// Size of a push or pull.
    pub push_size: f64,
    /// Where "Export" writes: `<this>.csv` (the trace) and `<this>-phase.png`.
    pub export_path: String,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scenario: default_scenario().to_string(),
            speed: 1.0,
            stop_at_t_max: true,
            scenario_path: "scenario.toml".to_string(),
            push_size: state::DEFAULT_PUSH,
            export_path: "moit-export".to_string(),
        }
    }
}

/// Mean frame time over a window of frames, logged to stderr when `MOIT_APP_FRAME_LOG=1`.
struct FrameLog {
    last_frame: Option<Instant>,
    window_start: Instant,
    frames: u32,
    dt_sum: f64,
    ui_sum: f64,
    /// eframe's CPU time of the previous frame (ui, tessellation, paint; not the wait
    /// for presentation), summed.
    cpu_sum: f64,
    cpu_frames: u32,
}

impl FrameLog {
    fn from_env() -> Option<Self> {
        (std::env::var("MOIT_APP_FRAME_LOG").as_deref() == Ok("1")).then(|| Self {
            last_frame: None,
            window_start: Instant::now(),
            frames: 0,
            dt_sum: 0.0,
            ui_sum: 0.0,
            cpu_sum: 0.0,
            cpu_frames: 0,
        })
    }

    fn cpu(&mut self, seconds: Option<f32>) {
        if let Some(s) = seconds {
            self.cpu_sum += f64::from(s);
            self.cpu_frames += 1;
        }
    }

    fn frame(&mut self, frame_start: Instant, ui_seconds: f64) {
        if let Some(last) = self.last_frame {
            self.dt_sum += frame_start.duration_since(last).as_secs_f64();
            self.ui_sum += ui_seconds;
            self.frames += 1;
        }
        self.last_frame = Some(frame_start);
        if self.window_start.elapsed().as_secs_f64() >= 2.0 && self.frames > 0 {
            let n = f64::from(self.frames);
            let cpu = if self.cpu_frames > 0 {
                format!(
                    ", mean eframe cpu {:.2} ms",
                    1e3 * self.cpu_sum / f64::from(self.cpu_frames)
                )
            } else {
                String::new()
            };
            eprintln!(
                "moit-app: {} frames, mean frame dt {:.2} ms ({:.1} fps), mean ui() {:.2} ms{cpu}",
                self.frames,
                1e3 * self.dt_sum / n,
                n / self.dt_sum.max(1e-9),
                1e3 * self.ui_sum / n,
            );
            self.cpu_sum = 0.0;
            self.cpu_frames = 0;
            self.frames = 0;
            self.dt_sum = 0.0;
            self.ui_sum = 0.0;
            self.window_start = Instant::now();
        }
    }
}

/// The moit window.
pub struct MoitApp {
    /// The logic (scenario, simulation, history).
    pub state: AppState,
    /// The "Scenario file" text field, for Load and Save.
    pub scenario_path: String,
    /// The "Export to" text field: `<this>.csv` and `<this>-phase.png`.
    pub export_path: String,
    view: view::ViewState,
    frame_log: Option<FrameLog>,
}

impl MoitApp {
    /// Open `scenario` (a built-in name or a `.toml` path). A scenario that cannot be
    /// opened shows its error and the default scenario runs instead.
    pub fn from_scenario(scenario: &str) -> Self {
        Self::with_settings(Some(scenario), Settings::default())
    }

    /// The app as eframe creates it: settings from storage, `scenario` from the command
    /// line (overriding the last one used).
    pub fn new(cc: &eframe::CreationContext<'_>, scenario: Option<String>) -> Self {
        let settings = cc
            .storage
            .and_then(|s| eframe::get_value::<Settings>(s, eframe::APP_KEY))
            .unwrap_or_default();
        Self::with_settings(scenario.as_deref(), settings)
    }

    /// Open `scenario`, or the one in `settings` when `None`.
    pub fn with_settings(scenario: Option<&str>, settings: Settings) -> Self {
        let source = scenario.unwrap_or(&settings.scenario);
        let mut state = AppState::open(source);
        state.speed = if settings.speed.is_finite() {
            settings
                .speed
                .clamp(*state::SPEED_RANGE.start(), *state::SPEED_RANGE.end())
        } else {
            1.0
        };
        state.stop_at_t_max = settings.stop_at_t_max;
        if settings.push_size.is_finite() {
            state.push_size = settings
                .push_size
                .clamp(*state::PUSH_RANGE.start(), *state::PUSH_RANGE.end());
        }
        Self {
            state,
            scenario_path: settings.scenario_path,
            export_path: settings.export_path,
            view: view::ViewState::default(),
            frame_log: FrameLog::from_env(),
        }
    }

    /// The settings to persist now.
    pub fn settings(&self) -> Settings {
        Settings {
            scenario: self.state.source().to_string(),
            speed: self.state.speed,
            stop_at_t_max: self.state.stop_at_t_max,
            scenario_path: self.scenario_path.clone(),
            push_size: self.state.push_size,
            export_path: self.export_path.clone(),
        }
    }

    /// Where the trace CSV goes.
    pub fn csv_path(&self) -> String {
        format!("{}.csv", self.export_path.trim())
    }

    /// Where the phase portrait PNG goes.
    pub fn png_path(&self) -> String {
        format!("{}-phase.png", self.export_path.trim())
    }

    /// Advance the run by the frame's `dt` and draw the whole window into `ui`.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let frame_start = Instant::now();
        self.handle_keys(ui);
        let dt = ui.input(|i| i.stable_dt);
        if self.state.advance(f64::from(dt)) {
            ui.ctx().request_repaint();
        }
        self.state.poll_cycle();
        if self.state.cycle_busy() {
            // Look for the result again soon even when the run is paused or over.
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        let paths = view::Paths {
            scenario: &mut self.scenario_path,
            export: &mut self.export_path,
        };
        view::show(ui, &mut self.state, paths, &mut self.view);
        if let Some(log) = &mut self.frame_log {
            log.frame(frame_start, frame_start.elapsed().as_secs_f64());
        }
    }

    fn handle_keys(&mut self, ui: &egui::Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let (reset, pause, step, push, pull) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::R),
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::S),
                i.key_pressed(egui::Key::P),
                i.key_pressed(egui::Key::L),
            )
        });
        // Errors (a push after a fall) are kept in the state and shown.
        if push {
            let _ = self.state.push(1.0);
        }
        if pull {
            let _ = self.state.push(-1.0);
        }
        if reset {
            self.state.reset();
        }
        if pause {
            self.state.toggle_pause();
        }
        if step {
            self.state.step_once();
        }
    }
}

impl eframe::App for MoitApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(log) = &mut self.frame_log {
            log.cpu(frame.info().cpu_usage);
        }
        self.show(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.settings());
    }
}
