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
//! - [`experiments`]: the thesis's experiments (`moit reproduce`'s runs) in a window, each
//!   on a background thread, moit's numbers beside the thesis's;
//! - [`export`]: the phase portrait's PNG (a crop of an egui screenshot);
//! - [`solid`]: untextured shapes drawn with a one-line fragment shader (software
//!   renderers);
//! - [`Settings`]: what persists between runs (eframe storage).
//!
//! The fronts compute no physics: everything drawn comes from `moit-core` (the model's
//! `draw()`, `phase_pairs()` and `energy()`, and the simulation's events).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cycle;
pub mod experiments;
pub mod export;
pub mod solid;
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

/// Frame-time statistics over windows of about [`FrameLog::WINDOW`] seconds, logged to
/// stderr when `MOIT_APP_FRAME_LOG=1` (one line per window, see [`FrameLog::line`]).
///
/// A frame's time is the wall time from its start to the next frame's start, so it holds
/// everything: `ui()`, eframe's tessellation and paint, and the wait for the renderer and
/// presentation (with a software renderer, most of it). Gaps after a frame that asked for
/// no next frame (paused, ended) are idle time, not frame time, and are left out.
struct FrameLog {
    last_frame: Option<Instant>,
    /// Whether the last frame asked for the next one (the run was going).
    last_continuous: bool,
    window_start: Instant,
    /// Frame times (seconds) and `ui()` times of this window.
    dts: Vec<f64>,
    uis: Vec<f64>,
    /// eframe's CPU time of the previous frame (ui, tessellation, paint; not the wait
    /// for presentation), summed.
    cpu_sum: f64,
    cpu_frames: u32,
    /// CPU time of the whole process (all threads, the renderer's too) at the window start.
    process_cpu_start: Option<f64>,
}

/// Mean, median and 95th percentile (nearest rank) of `xs`, which it sorts; `None` when
/// empty.
fn summary(xs: &mut [f64]) -> Option<(f64, f64, f64)> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(f64::total_cmp);
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let rank = |q: f64| xs[((q * xs.len() as f64).ceil() as usize).clamp(1, xs.len()) - 1];
    Some((mean, rank(0.5), rank(0.95)))
}

/// CPU time (user + system, seconds) used so far by all threads of this process, from
/// `/proc/self/stat` (Linux; `None` elsewhere). Its fields 14 and 15 count in units of
/// `USER_HZ`, which Linux fixes at 100 for this interface.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: skip past it.
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut fields = rest.split_whitespace().skip(11);
    let utime: f64 = fields.next()?.parse().ok()?;
    let stime: f64 = fields.next()?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

impl FrameLog {
    /// Seconds of frames per logged line.
    const WINDOW: f64 = 2.0;

    fn from_env() -> Option<Self> {
        (std::env::var("MOIT_APP_FRAME_LOG").as_deref() == Ok("1")).then(|| Self {
            last_frame: None,
            last_continuous: false,
            window_start: Instant::now(),
            dts: Vec::new(),
            uis: Vec::new(),
            cpu_sum: 0.0,
            cpu_frames: 0,
            process_cpu_start: process_cpu_seconds(),
        })
    }

    fn cpu(&mut self, seconds: Option<f32>) {
        if let Some(s) = seconds {
            self.cpu_sum += f64::from(s);
            self.cpu_frames += 1;
        }
    }

    /// Record the frame that started at `frame_start`, whose `ui()` took `ui_seconds`;
    /// `continuous`: it asked for the next frame right away.
    fn frame(&mut self, frame_start: Instant, ui_seconds: f64, continuous: bool) {
        if let Some(last) = self.last_frame
            && self.last_continuous
        {
            self.dts
                .push(frame_start.duration_since(last).as_secs_f64());
            self.uis.push(ui_seconds);
        }
        self.last_frame = Some(frame_start);
        self.last_continuous = continuous;
        let elapsed = self.window_start.elapsed().as_secs_f64();
        if elapsed < Self::WINDOW {
            return;
        }
        if let Some(line) = self.line() {
            eprintln!("{line}");
        }
        self.dts.clear();
        self.uis.clear();
        self.cpu_sum = 0.0;
        self.cpu_frames = 0;
        self.window_start = Instant::now();
        self.process_cpu_start = process_cpu_seconds();
    }

    /// The window's summary, e.g. `moit-app: 120 frames: frame time mean 16.9 ms, p50
    /// 16.7 ms, p95 18.4 ms (59.2 fps); ui() mean 1.10 ms, p95 1.52 ms; eframe cpu 4.05
    /// ms; process cpu 24.1 ms/frame (1.43 cores)`.
    fn line(&mut self) -> Option<String> {
        let n = self.dts.len();
        let total: f64 = self.dts.iter().sum();
        let (mean, p50, p95) = summary(&mut self.dts)?;
        let (ui_mean, _, ui_p95) = summary(&mut self.uis)?;
        let mut line = format!(
            "moit-app: {n} frames: frame time mean {:.1} ms, p50 {:.1} ms, p95 {:.1} ms ({:.1} fps); ui() mean {:.2} ms, p95 {:.2} ms",
            1e3 * mean,
            1e3 * p50,
            1e3 * p95,
            n as f64 / total.max(1e-9),
            1e3 * ui_mean,
            1e3 * ui_p95,
        );
        if self.cpu_frames > 0 {
            let cpu = 1e3 * self.cpu_sum / f64::from(self.cpu_frames);
            line.push_str(&format!("; eframe cpu {cpu:.2} ms"));
        }
        if let (Some(start), Some(now)) = (self.process_cpu_start, process_cpu_seconds()) {
            let used = now - start;
            let wall = self.window_start.elapsed().as_secs_f64();
            line.push_str(&format!(
                "; process cpu {:.1} ms/frame ({:.2} cores)",
                1e3 * used / n as f64,
                used / wall.max(1e-9)
            ));
        }
        Some(line)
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
    /// The thesis's experiments and their window.
    pub experiments: experiments::Experiments,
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
        let app = Self::with_settings(scenario.as_deref(), settings);
        let adapter = cc.wgpu_render_state.as_ref().map(|r| r.adapter.get_info());
        let software = adapter
            .as_ref()
            .is_some_and(|a| a.device_type == eframe::wgpu::DeviceType::Cpu);
        let feathering = match std::env::var("MOIT_APP_FEATHERING").as_deref() {
            Ok("1") => true,
            Ok("0") => false,
            _ => !software,
        };
        // Anti-aliasing by feathering puts a one-pixel fringe of extra triangles around
        // every shape; a software rasteriser pays for each (a third of the frame here).
        cc.egui_ctx
            .tessellation_options_mut(|o| o.feathering = feathering);
        let solid = match std::env::var("MOIT_APP_SOLID_SHADER").as_deref() {
            Ok("1") => true,
            Ok("0") => false,
            _ => software,
        };
        if let (true, Some(render_state)) = (solid, cc.wgpu_render_state.as_ref()) {
            // egui's shader is most of a frame's cost with lavapipe: see `solid`.
            solid::install(&cc.egui_ctx, render_state);
        }
        if app.frame_log.is_some() {
            let ppp = cc.egui_ctx.pixels_per_point();
            match adapter {
                Some(a) => eprintln!(
                    "moit-app: renderer {} ({:?}, {:?}, {}), {ppp} pixels per point, feathering {}, solid shader {}",
                    a.name,
                    a.device_type,
                    a.backend,
                    a.driver_info,
                    if feathering { "on" } else { "off" },
                    if solid { "on" } else { "off" }
                ),
                None => eprintln!("moit-app: renderer not wgpu, {ppp} pixels per point"),
            }
        }
        app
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
            experiments: experiments::Experiments::default(),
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
        let running = self.state.advance(f64::from(dt));
        if running {
            ui.ctx().request_repaint();
        }
        self.state.poll_cycle();
        if self.state.cycle_busy() {
            // Look for the result again soon even when the run is paused or over.
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.experiments.poll();
        if self.experiments.busy() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        let paths = view::Paths {
            scenario: &mut self.scenario_path,
            export: &mut self.export_path,
            experiments_open: &mut self.experiments.open,
        };
        view::show(ui, &mut self.state, paths, &mut self.view);
        let report = format!("{}-experiments.md", self.export_path.trim());
        experiments::window(
            ui.ctx(),
            &mut self.experiments,
            self.state.scenario(),
            &report,
        );
        if let Some(log) = &mut self.frame_log {
            log.frame(frame_start, frame_start.elapsed().as_secs_f64(), running);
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

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        // The panels leave their fill to the clear in dark mode (see `view::panel_frame`).
        if visuals.dark_mode {
            view::BACKGROUND.to_normalized_gamma_f32()
        } else {
            visuals.panel_fill.to_normalized_gamma_f32()
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.settings());
    }
}
