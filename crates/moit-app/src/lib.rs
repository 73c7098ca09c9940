//! # moit-app
//!
//! The desktop window of **moit** (eframe on wgpu): pick a model or a scenario, move its
//! parameters, and watch the motion, its phase portrait and a time series in real time.
//!
//! The app is a library with a thin binary (`src/main.rs`):
//! - [`state`]: the logic, no UI: the scenario, the running simulation on a fixed
//!   timestep, the recent history. Tests drive it with injected time;
//! - [`series`]: the recorded samples and jumps, and samples as plot lines (no UI; the
//!   state and the cycle job both make samples);
//! - [`MoitApp`]: the UI around an [`AppState`], as an [`eframe::App`]; [`MoitApp::show`]
//!   draws into any [`egui::Ui`], so `egui_kittest` tests run it without a GPU. The
//!   panels and widgets are in `ui/`, one file each;
//! - [`cycle`]: the limit cycle of the current parameters, computed on a background
//!   thread (`moit_core::metrics::scenario_cycle`, then one period simulated from the
//!   fixed point);
//! - [`experiments`]: the thesis's experiments (`moit reproduce`'s runs) in a window, each
//!   on a background thread, moit's numbers beside the thesis's;
//! - [`motion_graph`]: the scenario's cell map and motion graph (thesis 5.2) in a window,
//!   computed on a background thread; a click starts or moves the run;
//! - [`world3d`]: the walker in the world (thesis 8.2): the 3-D, top-down and frontal
//!   views' scene, camera and painter;
//! - [`SwimView`]: the fish (thesis 8.4) seen from above, its spine and its path, with its
//!   joints' phase plot and time series in the right panel (`ui/swim.rs`,
//!   `ui/swim_plots.rs`); the arrows steer it;
//! - [`export`]: the phase portrait's PNG (a crop of an egui screenshot);
//! - [`solid`]: untextured shapes drawn with a one-line fragment shader (software
//!   renderers);
//! - [`Settings`]: what persists between runs (eframe storage);
//!
//! The fronts compute no physics: everything drawn comes from `moit-core` (the model's
//! `draw()`, `phase_pairs()` and `energy()`, and the simulation's events); a walker's Stop
//! and Walk are the core's `transition::Switcher`, its stance's bands and basin the
//! core's `Stance`, its support leg's journey the switcher's rows.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cycle;
pub mod experiments;
pub mod export;
mod frame_log;
pub mod motion_graph;
pub mod series;
pub mod solid;
pub mod state;
mod ui;
pub mod world3d;

use std::time::Instant;

pub use cycle::{CycleStatus, LimitCycle};
pub use eframe::egui;
pub use state::settings::Settings;
pub use state::{AppState, RunStatus, default_scenario};
pub use ui::{SwimDrawn, SwimView};

use frame_log::FrameLog;

/// What Up and Down add to the speed action (ε).
pub const SPEED_STEP: f64 = 0.05;
/// What Right and Left add to and take from the offset action (its unit: rad or m).
pub const OFFSET_STEP: f64 = 0.01;
/// What Up and Down add to the speed action while the swim view is shown (the fish).
pub const SWIM_SPEED_STEP: f64 = 0.1;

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
    /// The motion graph and its window.
    pub graph: motion_graph::GraphExplorer,
    /// The world views (3-D, top-down, frontal) and their camera.
    pub world: world3d::WorldView,
    /// The fish's swim view (its zoom, and what it drew).
    pub swim: SwimView,
    view: ui::ViewState,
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
        settings.apply(&mut state);
        Self {
            state,
            scenario_path: settings.scenario_path,
            export_path: settings.export_path,
            experiments: experiments::Experiments::default(),
            graph: motion_graph::GraphExplorer::from_env(),
            world: world3d::WorldView::from_env(),
            swim: SwimView::default(),
            view: ui::ViewState::default(),
            frame_log: FrameLog::from_env(),
        }
    }

    /// The settings to persist now.
    pub fn settings(&self) -> Settings {
        Settings::of(&self.state, &self.scenario_path, &self.export_path)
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
        self.graph.poll();
        if self.graph.busy() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        let paths = ui::Paths {
            scenario: &mut self.scenario_path,
            export: &mut self.export_path,
            experiments_open: &mut self.experiments.open,
            graph_open: &mut self.graph.open,
        };
        ui::show(
            ui,
            &mut self.state,
            paths,
            &mut self.view,
            &mut self.world,
            &mut self.swim,
        );
        let report = format!("{}-experiments.md", self.export_path.trim());
        experiments::window::show(
            ui.ctx(),
            &mut self.experiments,
            self.state.scenario(),
            &report,
        );
        motion_graph::window::show(ui.ctx(), &mut self.graph, &mut self.state);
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
        self.group_keys(ui);
    }

    /// Up and Down change the speed action by ±[`SPEED_STEP`], Left and Right the offset
    /// by ∓/±[`OFFSET_STEP`], on models that have them. A value out of range stays as
    /// it was, and the core's error shows. While the swim view is shown (the fish) they
    /// steer: Left turns left (the offset by +[`OFFSET_STEP`]: a positive offset bends
    /// every joint the same way and curves the path counter-clockwise), Right turns right,
    /// the speed by ±[`SWIM_SPEED_STEP`], both clamped to their table's range.
    fn group_keys(&mut self, ui: &egui::Ui) {
        use moit_core::models::group::{OFFSET, SPEED};
        if ui.memory(|m| m.focused().is_some()) {
            // A focused widget takes the arrows (egui moves the focus or the slider).
            return;
        }
        let swim = self.state.fish().is_some();
        let (speed_step, right) = if swim {
            (SWIM_SPEED_STEP, -OFFSET_STEP)
        } else {
            (SPEED_STEP, OFFSET_STEP)
        };
        let nudges = ui.input(|i| {
            [
                (egui::Key::ArrowUp, SPEED, speed_step),
                (egui::Key::ArrowDown, SPEED, -speed_step),
                (egui::Key::ArrowRight, OFFSET, right),
                (egui::Key::ArrowLeft, OFFSET, -right),
            ]
            .into_iter()
            .filter(|(key, _, _)| i.key_pressed(*key))
            .map(|(_, param, delta)| (param, delta))
            .collect::<Vec<_>>()
        });
        for (param, delta) in nudges {
            // The error is kept in the state and shown.
            let _ = if swim {
                self.state.nudge_param_clamped(param, delta)
            } else {
                self.state.nudge_param(param, delta)
            };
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
        // The panels leave their fill to the clear in dark mode (see `ui::panel_frame`).
        if visuals.dark_mode {
            ui::BACKGROUND.to_normalized_gamma_f32()
        } else {
            visuals.panel_fill.to_normalized_gamma_f32()
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.settings());
    }
}
