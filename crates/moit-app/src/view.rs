//! The UI: side panel of controls, the model's drawing in the centre, plots on the right.

use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, Sender};

use eframe::egui::{
    self, Align2, Color32, ComboBox, FontId, Pos2, Rect, RichText, Sense, Shape, Slider, Stroke,
    emath::RectTransform, pos2, vec2,
};
use egui_plot::{
    AxisHints, ColorConflictHandling, Legend, Line, MarkerShape, Plot, PlotPoints, Points,
};
use moit_core::cpg::MATSUOKA_PARAMS;
use moit_core::metrics::cycle_spec;
use moit_core::models::ModelKind;
use moit_core::params::ParamSpec;
use moit_core::pose::{Drawing, Role};
use moit_core::scenario::BUILTIN;

use crate::cycle::{CycleStatus, LimitCycle};
use crate::state::{AppState, PUSH_RANGE, RunStatus, SPEED_RANGE, Sample, TICK};

/// The window's background: eframe clears to it (see [`panel_frame`]).
pub(crate) const BACKGROUND: Color32 = Color32::from_rgb(22, 24, 30);
const ERROR_COLOR: Color32 = Color32::from_rgb(255, 110, 100);
const TRAJECTORY_RGB: [u8; 3] = [110, 180, 255];
const CYCLE_COLOR: Color32 = Color32::from_rgb(245, 245, 245);
const NOW_COLOR: Color32 = Color32::from_rgb(255, 240, 120);
/// Colours of event markers, by guard in order of first appearance.
const EVENT_COLORS: [Color32; 5] = [
    Color32::from_rgb(255, 170, 60),
    Color32::from_rgb(120, 230, 140),
    Color32::from_rgb(240, 110, 200),
    Color32::from_rgb(160, 140, 255),
    Color32::from_rgb(90, 220, 230),
];
/// Depth (points) of the earth band drawn below a slope.
const EARTH_DEPTH: f32 = 40.0;
const PUSH_COLOR: Color32 = Color32::from_rgb(255, 90, 90);
/// Age bands of the fading trajectory (oldest faintest).
const FADE_BANDS: usize = 8;
/// Most points one plotted line gets (older samples are thinned, jumps are kept).
pub(crate) const MAX_PLOT_POINTS: usize = 1500;

/// The text fields the side panel edits.
pub(crate) struct Paths<'a> {
    pub(crate) scenario: &'a mut String,
    pub(crate) export: &'a mut String,
    /// Whether the thesis-experiments window is open (a toggle in the same bar).
    pub(crate) experiments_open: &'a mut bool,
}

/// View state that is neither logic nor persisted: the camera, the phase portrait's
/// place on screen for the PNG export, screenshots in flight.
pub(crate) struct ViewState {
    /// Pixels per metre; `None` = fit to the drawing at the next frame.
    pixels_per_metre: Option<f32>,
    /// The run the camera was fitted to.
    fitted_to: Option<(u64, ModelKind)>,
    /// Where the phase portrait was drawn last frame (points).
    phase_rect: Option<Rect>,
    /// Results of PNG exports, sent by the screenshot callback.
    png_tx: Sender<Result<String, String>>,
    png_rx: Receiver<Result<String, String>>,
    /// Screenshots requested and not yet written.
    pub(crate) png_pending: usize,
}

impl Default for ViewState {
    fn default() -> Self {
        let (png_tx, png_rx) = mpsc::channel();
        Self {
            pixels_per_metre: None,
            fitted_to: None,
            phase_rect: None,
            png_tx,
            png_rx,
            png_pending: 0,
        }
    }
}

pub(crate) fn show(
    ui: &mut egui::Ui,
    state: &mut AppState,
    paths: Paths<'_>,
    view: &mut ViewState,
) {
    while let Ok(result) = view.png_rx.try_recv() {
        view.png_pending = view.png_pending.saturating_sub(1);
        match result {
            Ok(notice) => state.set_notice(notice),
            Err(e) => state.set_error(e),
        }
    }
    if view.png_pending > 0 {
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(50));
    }
    let export_png = egui::Panel::top("files")
        .frame(panel_frame(ui, egui::Frame::side_top_panel(ui.style())))
        .show(ui, |ui| files_bar(ui, state, paths))
        .inner;
    egui::Panel::left("controls")
        .frame(panel_frame(ui, egui::Frame::side_top_panel(ui.style())))
        .resizable(true)
        .default_size(300.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| controls(ui, state));
        });
    egui::Panel::right("plots")
        .frame(panel_frame(ui, egui::Frame::side_top_panel(ui.style())))
        .resizable(true)
        .default_size(440.0)
        .show(ui, |ui| plots(ui, state, view));
    egui::CentralPanel::default()
        .frame(panel_frame(ui, egui::Frame::central_panel(ui.style())))
        .show(ui, |ui| canvas(ui, state, view));
    if let Some(path) = export_png {
        request_png(ui.ctx(), state, view, path);
    }
}

/// `frame` without its fill in dark mode, where eframe clears the window to
/// [`BACKGROUND`] (`MoitApp::clear_color`) and the panels' own fills would only repaint it.
/// With a software renderer every filled pixel costs (lavapipe: about 55 ns of CPU, so a
/// fill of the whole 1280x760 window is about 55 ms), and the clear is nearly free.
fn panel_frame(ui: &egui::Ui, frame: egui::Frame) -> egui::Frame {
    if ui.visuals().dark_mode {
        frame.fill(Color32::TRANSPARENT)
    } else {
        frame
    }
}

/// Ask the integration for a screenshot; its callback crops the phase portrait and writes
/// the PNG (off the UI's critical path), then reports back through the channel.
fn request_png(ctx: &egui::Context, state: &mut AppState, view: &mut ViewState, path: String) {
    let Some(rect) = view.phase_rect else {
        state.set_error("could not export the phase portrait: it has not been drawn yet");
        return;
    };
    let ppp = ctx.pixels_per_point();
    let tx = view.png_tx.clone();
    view.png_pending += 1;
    ctx.request_screenshot(move |image| {
        let file = PathBuf::from(&path);
        let result = crate::export::write_png_region(&image, rect, ppp, &file)
            .map(|()| format!("exported the phase portrait to {path}"));
        // The app may be gone; nothing to report to then.
        let _ = tx.send(result);
    });
}

fn param_label(key: &str, unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        key.to_string()
    } else {
        format!("{key} ({unit})")
    }
}

/// The side panel's parameter groups, generic from the table: the CPG's parameters
/// (keys of the Matsuoka table), the other live ones (group actions and controls such as
/// the wheel's speed control `eps`), and the body and terrain parameters.
fn param_group(spec: &ParamSpec) -> usize {
    if MATSUOKA_PARAMS.iter().any(|m| m.key == spec.key) {
        1
    } else if !spec.restarts {
        0
    } else {
        2
    }
}

const PARAM_GROUPS: [&str; 3] = ["Control (live)", "CPG", "Body and slope"];

/// The side panel.
fn controls(ui: &mut egui::Ui, state: &mut AppState) {
    ui.heading("moit");
    ui.label(RichText::new(&state.scenario().title).weak());
    if let Some(message) = state.error().map(str::to_owned) {
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(ERROR_COLOR, message);
        });
        if ui.small_button("Dismiss").clicked() {
            state.clear_error();
        }
    }
    if let Some(notice) = state.notice() {
        ui.label(RichText::new(notice).weak());
    }
    ui.separator();

    // Model and scenario pickers.
    let current = state.model_kind();
    let mut chosen = current;
    ComboBox::from_label("Model")
        .selected_text(current.name())
        .show_ui(ui, |ui| {
            for &kind in ModelKind::ALL {
                ui.selectable_value(&mut chosen, kind, kind.name())
                    .on_hover_text(kind.title());
            }
        });
    if chosen != current {
        state.set_model(chosen);
    }
    let source = state.source().to_string();
    let shown = if BUILTIN.iter().any(|(n, _)| *n == source) {
        source.clone()
    } else {
        format!("file: {}", state.scenario().name)
    };
    let mut picked: Option<&str> = None;
    ComboBox::from_label("Scenario")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            for (name, _) in BUILTIN {
                if ui.selectable_label(source == *name, *name).clicked() {
                    picked = Some(name);
                }
            }
        });
    if let Some(name) = picked {
        // A built-in scenario that fails to load is a bug in the core; the error shows.
        let _ = state.load(name);
    }
    crate::terrain_editor::terrain_editor(ui, state);

    let specs = state.scenario().params.specs();
    let mut change: Option<(&str, f64)> = None;
    for (g, title) in PARAM_GROUPS.iter().enumerate() {
        let group: Vec<&ParamSpec> = specs.iter().filter(|s| param_group(s) == g).collect();
        if group.is_empty() {
            continue;
        }
        ui.separator();
        ui.label(RichText::new(*title).strong());
        for spec in group {
            if spec.unit == "on/off" {
                // A switch, shown by its own panel (the terrain editor's look-ahead).
                continue;
            }
            let Ok(mut value) = state.scenario().params.try_get(spec.key) else {
                continue;
            };
            let log = spec.min > 0.0 && spec.max / spec.min >= 100.0;
            ui.horizontal(|ui| {
                let response = ui
                    .add(
                        Slider::new(&mut value, spec.min..=spec.max)
                            .text(param_label(spec.key, spec.unit))
                            .logarithmic(log),
                    )
                    .on_hover_text(format!(
                        "{}\nrange {}, default {}; {}",
                        spec.doc,
                        spec.range_text(),
                        spec.default,
                        if spec.restarts {
                            "changing it restarts the run"
                        } else {
                            "applies live, the run goes on"
                        }
                    ));
                if !spec.restarts {
                    ui.weak("live");
                }
                if response.changed() {
                    change = Some((spec.key, value));
                }
            });
        }
    }
    if let Some((key, value)) = change {
        // The error (if any) is kept in the state and shown above.
        let _ = state.set_param(key, value);
    }

    ui.separator();
    ui.horizontal(|ui| {
        if ui
            .button("Reset")
            .on_hover_text("restart from the initial state (R)")
            .clicked()
        {
            state.reset();
        }
        let label = if state.paused() { "Resume" } else { "Pause" };
        if ui
            .button(label)
            .on_hover_text("pause or resume (Space)")
            .clicked()
        {
            state.toggle_pause();
        }
        if ui
            .button("Step")
            .on_hover_text(format!("pause and advance {TICK:.4} s (S)"))
            .clicked()
        {
            state.step_once();
        }
    });
    ui.add(
        Slider::new(&mut state.speed, SPEED_RANGE)
            .text("Speed")
            .logarithmic(true)
            .suffix("×"),
    )
    .on_hover_text("simulated seconds per real second");
    let t_max = state.scenario().sim.t_max;
    ui.checkbox(
        &mut state.stop_at_t_max,
        format!("Stop at t_max = {t_max} s"),
    );

    // Push and pull.
    let can_push = state.model().dof().is_some() && state.status() != RunStatus::Ended;
    let v_name = state
        .model()
        .dof()
        .map(|d| state.state_name(d))
        .unwrap_or_default();
    ui.horizontal(|ui| {
        let push = ui
            .add_enabled(can_push, egui::Button::new("Push"))
            .on_hover_text(format!("add the push size to {v_name}, forward (P)"));
        if push.clicked() {
            let _ = state.push(1.0);
        }
        let pull = ui
            .add_enabled(can_push, egui::Button::new("Pull"))
            .on_hover_text("the same, backward (L)");
        if pull.clicked() {
            let _ = state.push(-1.0);
        }
    });
    ui.add(
        Slider::new(&mut state.push_size, PUSH_RANGE)
            .text("Push size")
            .logarithmic(true),
    )
    .on_hover_text(format!("velocity added to {v_name} by a push or pull"));

    ui.separator();
    let status = format!("Status: {}", state.status_text());
    let status = match state.status() {
        RunStatus::Ended => RichText::new(status).color(NOW_COLOR),
        _ if state.converged() => RichText::new(status).color(EVENT_COLORS[1]),
        _ => RichText::new(status),
    };
    ui.add(egui::Label::new(status).wrap());
    egui::Grid::new("readout").num_columns(2).show(ui, |ui| {
        ui.label("Time");
        ui.monospace(format!("{:.3} s", state.time()));
        ui.end_row();
        ui.label("Energy");
        match state.energy() {
            Some(e) => ui.monospace(format!("{e:.6} J")),
            None => ui.weak("n/a"),
        };
        ui.end_row();
        ui.label("Events");
        ui.monospace(state.event_count().to_string());
        ui.end_row();
        ui.label("Mode");
        let mode = state.model().mode_name(state.sim().mode()).into_owned();
        ui.monospace(mode);
        ui.end_row();
    });
    ui.weak("keys: R reset, Space pause, S step, P push, L pull");
}

/// The top bar: scenario file (load, save) and exports; returns the path of a PNG
/// export when one was asked for.
fn files_bar(ui: &mut egui::Ui, state: &mut AppState, paths: Paths<'_>) -> Option<String> {
    let mut png = None;
    ui.horizontal(|ui| {
        let label = ui.label("Scenario file");
        ui.add(
            egui::TextEdit::singleline(paths.scenario)
                .hint_text("path/to/scenario.toml")
                .desired_width(200.0),
        )
        .labelled_by(label.id);
        if ui.button("Load scenario…").clicked() {
            let _ = state.load(paths.scenario.as_str());
        }
        if ui.button("Save scenario").clicked() {
            let _ = state.save(paths.scenario.as_str());
        }
        ui.separator();
        let label = ui.label("Export to");
        ui.add(
            egui::TextEdit::singleline(paths.export)
                .hint_text("path/stem (.csv, -phase.png)")
                .desired_width(160.0),
        )
        .labelled_by(label.id);
        let stem = paths.export.trim().to_string();
        if ui
            .button("Export CSV")
            .on_hover_text(format!("the trace since the last restart to {stem}.csv"))
            .clicked()
        {
            let _ = state.export_csv(&format!("{stem}.csv"));
        }
        if ui
            .button("Export PNG")
            .on_hover_text(format!("the phase portrait to {stem}-phase.png"))
            .clicked()
        {
            if stem.is_empty() {
                state.set_error("could not export: no path given");
            } else {
                png = Some(format!("{stem}-phase.png"));
            }
        }
        ui.separator();
        ui.toggle_value(paths.experiments_open, "Experiments")
            .on_hover_text("the thesis's experiments, moit's numbers beside the thesis's");
    });
    png
}

/// Group consecutive samples of the same piece into lines, thinned to about
/// [`MAX_PLOT_POINTS`] (every k-th sample; the first and last of each piece are kept so
/// jumps stay sharp). Each point carries the sample's index for the fading.
pub(crate) fn pieces<'a>(
    samples: impl ExactSizeIterator<Item = &'a Sample>,
    f: impl Fn(&Sample) -> Option<[f64; 2]>,
) -> Vec<Vec<(usize, [f64; 2])>> {
    let stride = samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let mut out: Vec<Vec<(usize, [f64; 2])>> = Vec::new();
    let mut last_piece = None;
    let mut pending: Option<(usize, [f64; 2])> = None;
    for (i, s) in samples.enumerate() {
        let Some(p) = f(s) else { continue };
        if last_piece != Some(s.piece) {
            if let (Some(q), Some(line)) = (pending.take(), out.last_mut()) {
                line.push(q);
            }
            out.push(Vec::new());
            last_piece = Some(s.piece);
            if let Some(line) = out.last_mut() {
                line.push((i, p));
            }
            continue;
        }
        if i % stride == 0 {
            if let Some(line) = out.last_mut() {
                line.push((i, p));
            }
            pending = None;
        } else {
            pending = Some((i, p));
        }
    }
    if let (Some(q), Some(line)) = (pending, out.last_mut()) {
        line.push(q);
    }
    out
}

/// Side (points) of the cells in which [`visible_runs`] merges and hides the trajectory.
const COVER_CELL: f32 = 2.0;

/// A plot's area cut into cells of about [`COVER_CELL`] points, and which of them a
/// newer part of the trajectory already passes through.
struct Coverage {
    min: [f64; 2],
    cells_per_unit: [f64; 2],
    size: [usize; 2],
    covered: Vec<bool>,
}

impl Coverage {
    /// Cells over the bounding box of `lines`, for a plot of about `plot_size` points. The
    /// plot's own bounds hold at least this box, so on screen a cell is at most
    /// [`COVER_CELL`] points wide.
    fn new(lines: &[Vec<(usize, [f64; 2])>], plot_size: egui::Vec2) -> Self {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for (_, p) in lines.iter().flatten() {
            for k in 0..2 {
                if p[k].is_finite() {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
        }
        let size =
            [plot_size.x, plot_size.y].map(|s| ((s / COVER_CELL).ceil() as usize).clamp(1, 1024));
        let mut cells_per_unit = [0.0; 2];
        for k in 0..2 {
            let extent = max[k] - min[k];
            if extent > 0.0 && extent.is_finite() {
                cells_per_unit[k] = (size[k] - 1) as f64 / extent;
            }
            if !min[k].is_finite() {
                min[k] = 0.0;
            }
        }
        Self {
            min,
            cells_per_unit,
            size,
            covered: vec![false; size[0] * size[1]],
        }
    }

    /// Position in cell units (not rounded).
    fn to_cells(&self, p: [f64; 2]) -> [f64; 2] {
        [0, 1].map(|k| (p[k] - self.min[k]) * self.cells_per_unit[k])
    }

    fn index(&self, c: [f64; 2]) -> usize {
        // `as` saturates (NaN to 0), and the clamp keeps the cell on the grid.
        let [x, y] = [0, 1].map(|k| (c[k].round().max(0.0) as usize).min(self.size[k] - 1));
        y * self.size[0] + x
    }

    /// Cover the cells along the segment `a`-`b`; whether any of them was not covered yet.
    fn cover(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        let (ca, cb) = (self.to_cells(a), self.to_cells(b));
        let longest = (cb[0] - ca[0]).abs().max((cb[1] - ca[1]).abs());
        // At most two samples per cell of the grid's diagonal; NaN gives one step.
        let steps = (2.0 * longest).ceil().clamp(1.0, 4096.0) as usize;
        let mut fresh = false;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let i = self.index([0, 1].map(|k| ca[k] + t * (cb[k] - ca[k])));
            fresh |= !self.covered[i];
            self.covered[i] = true;
        }
        fresh
    }
}

/// What of the trajectory `lines` (each point with its sample index, in time order) is
/// worth drawing on a plot of about `plot_size` points: points closer than a cell to the
/// last one kept are merged, and a segment that passes only through cells a newer
/// segment already covers is left out (an orbit that converged retraces itself dozens of
/// times in the history; with a software renderer every pixel drawn costs). A visible
/// run also keeps one segment on each side, so it meets the newer line it dips under.
/// Returns polylines whose points are (sample index, value).
fn visible_runs(
    lines: Vec<Vec<(usize, [f64; 2])>>,
    plot_size: egui::Vec2,
) -> Vec<Vec<(usize, [f64; 2])>> {
    let mut coverage = Coverage::new(&lines, plot_size);
    // Merge points within a cell of each other (the first and last of a line stay).
    let lines: Vec<Vec<(usize, [f64; 2])>> = lines
        .into_iter()
        .map(|line| {
            let mut kept: Vec<(usize, [f64; 2])> = Vec::with_capacity(line.len());
            for (j, &(i, p)) in line.iter().enumerate() {
                let far = kept.last().is_none_or(|&(_, q)| {
                    let (cp, cq) = (coverage.to_cells(p), coverage.to_cells(q));
                    (cp[0] - cq[0]).abs().max((cp[1] - cq[1]).abs()) >= 1.0
                });
                if far || j + 1 == line.len() {
                    kept.push((i, p));
                }
            }
            kept
        })
        .collect();
    // Newest first: which segments add a cell.
    let mut visible: Vec<Vec<bool>> = lines
        .iter()
        .map(|l| vec![false; l.len().saturating_sub(1)])
        .collect();
    for (line, seen) in lines.iter().zip(visible.iter_mut()).rev() {
        for j in (0..seen.len()).rev() {
            seen[j] = coverage.cover(line[j].1, line[j + 1].1);
        }
    }
    let mut out = Vec::new();
    for (line, seen) in lines.iter().zip(&visible) {
        let shown = |j: usize| {
            seen[j] || (j > 0 && seen[j - 1]) || seen.get(j + 1).copied().unwrap_or(false)
        };
        let mut j = 0;
        while j < seen.len() {
            if !shown(j) {
                j += 1;
                continue;
            }
            let start = j;
            while j < seen.len() && shown(j) {
                j += 1;
            }
            out.push(line[start..=j].to_vec());
        }
    }
    out
}

/// Lines of the trajectory (see [`visible_runs`]), split into [`FADE_BANDS`] age bands,
/// oldest faintest: one plot line per band and run.
fn faded_lines(
    plot: &mut egui_plot::PlotUi<'_>,
    lines: Vec<Vec<(usize, [f64; 2])>>,
    n: usize,
    id: &str,
    plot_size: egui::Vec2,
) {
    // Without feathering (off on software renderers, see `MoitApp::new`) a line thinner
    // than two pixels drops pixels where it is steep.
    let width = if plot.ctx().tessellation_options(|o| o.feathering) {
        1.5
    } else {
        2.0
    };
    let n = n.max(1);
    let [r, g, b] = TRAJECTORY_RGB;
    let mut k = 0;
    for line in visible_runs(lines, plot_size) {
        let mut start = 0;
        while start + 1 < line.len() {
            let band = line[start].0 * FADE_BANDS / n;
            let mut end = start + 1;
            while end + 1 < line.len() && line[end].0 * FADE_BANDS / n == band {
                end += 1;
            }
            let alpha = (255 * (band + 1) / FADE_BANDS).clamp(60, 255) as u8;
            let points: Vec<[f64; 2]> = line[start..=end].iter().map(|(_, p)| *p).collect();
            plot.line(
                Line::new("trajectory", PlotPoints::new(points))
                    .color(Color32::from_rgba_unmultiplied(r, g, b, alpha))
                    .width(width)
                    .id((id, k)),
            );
            k += 1;
            start = end;
        }
    }
}

/// An x axis whose tick labels may sit closer than egui_plot's default (60 px), so that
/// narrow plots still get labels at every grid line that fits one.
fn x_axis(label: String) -> AxisHints<'static> {
    AxisHints::new_x().label(label).label_spacing(28.0..=40.0)
}

/// Event markers, one series per guard name (before the jump: circle; after: diamond).
fn event_points(
    plot: &mut egui_plot::PlotUi<'_>,
    state: &AppState,
    f: impl Fn(&[f64]) -> Option<[f64; 2]>,
    f_after: impl Fn(&[f64]) -> Option<[f64; 2]>,
) {
    let mut names: Vec<&'static str> = Vec::new();
    for e in state.events() {
        if !names.contains(&e.guard) {
            names.push(e.guard);
        }
    }
    let mut k = 0;
    for name in names {
        let color = if name == "push" || name == "pull" {
            PUSH_COLOR
        } else {
            let c = EVENT_COLORS[k % EVENT_COLORS.len()];
            k += 1;
            c
        };
        let marks = state.events().iter().filter(|e| e.guard == name);
        let before: Vec<[f64; 2]> = marks.clone().filter_map(|e| f(&e.before)).collect();
        let after: Vec<[f64; 2]> = marks
            .filter_map(|e| e.after.as_deref().and_then(&f_after))
            .collect();
        plot.points(
            Points::new(name, PlotPoints::new(before))
                .color(color)
                .shape(MarkerShape::Circle)
                .radius(3.0)
                .id(("before", name)),
        );
        if !after.is_empty() {
            plot.points(
                Points::new(name, PlotPoints::new(after))
                    .color(color)
                    .shape(MarkerShape::Diamond)
                    .radius(3.0)
                    .id(("after", name)),
            );
        }
    }
}

fn cycle_text(state: &AppState) -> (String, Color32) {
    match state.cycle_status() {
        CycleStatus::NotApplicable => ("no limit cycle for this model".into(), Color32::GRAY),
        CycleStatus::Computing => ("limit cycle: computing…".into(), Color32::GRAY),
        CycleStatus::Ready(c) => {
            let mut text = format!(
                "limit cycle: T = {:.4} s, max |λ| = {:.3}{}",
                c.cycle.period(),
                c.cycle.max_abs_multiplier(),
                if c.cycle.is_stable() {
                    ""
                } else {
                    " (unstable)"
                }
            );
            if let Some(step) = c.cycle.step_length {
                text.push_str(&format!(", step {step:.4} m"));
            }
            (text, CYCLE_COLOR)
        }
        CycleStatus::Failed(why) => (format!("no limit cycle found: {why}"), ERROR_COLOR),
    }
}

/// The limit cycle in full (the hover text of the phase portrait's cycle line): the
/// section, the fixed point by coordinate name, period, step, speed, cost of transport
/// and every Floquet multiplier.
fn cycle_details(ui: &mut egui::Ui, c: &LimitCycle) {
    let cycle = &c.cycle;
    ui.label(RichText::new(format!("Limit cycle, {}", cycle.section)).strong());
    egui::Grid::new("cycle details")
        .num_columns(2)
        .show(ui, |ui| {
            for (&i, y) in c.spec.free.iter().zip(&cycle.fixed_point.y) {
                let name = cycle.state_names.get(i).map_or("?", String::as_str);
                ui.label(name);
                ui.label(format!("{y:.6}"));
                ui.end_row();
            }
            let mut row = |name: &str, value: String| {
                ui.label(name);
                ui.label(value);
                ui.end_row();
            };
            row("period", format!("{:.6} s", cycle.period()));
            if let Some(l) = cycle.step_length {
                row("step", format!("{l:.6} m"));
            }
            if let Some(v) = cycle.speed {
                row("speed", format!("{v:.6} m/s"));
            }
            if let Some(cot) = cycle.cost_of_transport {
                row("cost of transport", format!("{cot:.4}"));
            }
            row(
                "Newton",
                format!("{} iterations", cycle.fixed_point.iterations),
            );
        });
    ui.label(RichText::new("Floquet multipliers").strong());
    for &(re, im) in &cycle.fixed_point.multipliers {
        let modulus = re.hypot(im);
        let value = if im == 0.0 {
            format!("{re:+.5}")
        } else {
            format!(
                "{re:+.5} {} {:.5}i",
                if im < 0.0 { "-" } else { "+" },
                im.abs()
            )
        };
        ui.label(format!("{value}   (modulus {modulus:.5})"));
    }
}

fn plots(ui: &mut egui::Ui, state: &mut AppState, view: &mut ViewState) {
    let pairs = state.model().phase_pairs();
    let (qi, vi) = state.phase_indices();
    let (q_name, v_name) = (state.state_name(qi), state.state_name(vi));
    ui.horizontal(|ui| {
        ui.label(RichText::new("Phase portrait").strong());
        if pairs.len() > 1 {
            let names: Vec<String> = pairs
                .iter()
                .map(|&(a, b)| format!("{} vs {}", state.state_name(b), state.state_name(a)))
                .collect();
            let mut index = state.phase_pair.min(pairs.len() - 1);
            ComboBox::from_label("Phase pair")
                .selected_text(names[index].clone())
                .show_ui(ui, |ui| {
                    for (i, name) in names.iter().enumerate() {
                        ui.selectable_value(&mut index, i, name);
                    }
                });
            state.phase_pair = index;
        }
    });
    let (text, color) = cycle_text(state);
    let label = ui.add(
        egui::Label::new(RichText::new(text).small().color(color))
            .truncate()
            .sense(Sense::hover()),
    );
    if let Some(c) = state.limit_cycle() {
        label.on_hover_ui(|ui| cycle_details(ui, c));
    }
    let height = ((ui.available_height() - 60.0) * 0.55).max(120.0);
    let get = |x: &[f64], i: usize| x.get(i).copied();
    let pair = |x: &[f64]| Some([get(x, qi)?, get(x, vi)?]);
    let n = state.samples().len();
    let phase = pieces(state.samples().iter(), |s| pair(&s.x));
    let orbit = state
        .limit_cycle()
        .map(|c| pieces(c.orbit.iter(), |s| pair(&s.x)));
    let now_phase = pair(state.sim().state());
    let phase_size = vec2(ui.available_width(), height);
    let response = Plot::new("phase")
        .show_background(false)
        .height(height)
        .custom_x_axes(vec![x_axis(q_name.clone())])
        .y_axis_label(v_name)
        .legend(
            Legend::default()
                .position(egui_plot::Corner::RightBottom)
                .color_conflict_handling(ColorConflictHandling::PickLast),
        )
        .show(ui, |plot| {
            faded_lines(plot, phase, n, "phase", phase_size);
            if let Some(orbit) = orbit {
                for (i, line) in orbit.into_iter().enumerate() {
                    let points: Vec<[f64; 2]> = line.into_iter().map(|(_, p)| p).collect();
                    plot.line(
                        Line::new("limit cycle", PlotPoints::new(points))
                            .color(CYCLE_COLOR)
                            .width(2.0)
                            .style(egui_plot::LineStyle::dashed_loose())
                            .id(("cycle", i)),
                    );
                }
            }
            event_points(plot, state, pair, pair);
            if let Some(p) = now_phase {
                plot.points(
                    Points::new("now", PlotPoints::new(vec![p]))
                        .color(NOW_COLOR)
                        .radius(5.0),
                );
            }
        });
    plot_frame(ui, &response.transform);
    view.phase_rect = Some(response.response.rect);

    // Time series of a selectable channel.
    ui.add_space(6.0);
    let names = state.series_names();
    let mut c = state.series_index();
    ui.horizontal(|ui| {
        ui.label(RichText::new("Time series").strong());
        ComboBox::from_label("Series")
            .selected_text(names.get(c).cloned().unwrap_or_default())
            .show_ui(ui, |ui| {
                for (i, name) in names.iter().enumerate() {
                    ui.selectable_value(&mut c, i, name);
                }
            });
    });
    if c != state.series_index() {
        state.series_channel = Some(c);
    }
    let name = names.get(c).cloned().unwrap_or_default();
    let value = state.series(c);
    let series = pieces(state.samples().iter(), |s| Some([s.t, value(s)?]));
    let dim = state.model().dim();
    let series_size = vec2(ui.available_width(), ui.available_height().max(100.0));
    let series_response = Plot::new("series")
        .show_background(false)
        .height(ui.available_height().max(100.0))
        .custom_x_axes(vec![x_axis("t (s)".into())])
        .y_axis_label(name.clone())
        .show(ui, |plot| {
            faded_lines(plot, series, n, "series", series_size);
            if c < dim {
                let marks: Vec<[f64; 2]> = state
                    .events()
                    .iter()
                    .filter_map(|e| Some([e.t, get(&e.before, c)?]))
                    .collect();
                plot.points(
                    Points::new("events", PlotPoints::new(marks))
                        .color(EVENT_COLORS[0])
                        .radius(3.0),
                );
            }
        });
    plot_frame(ui, &series_response.transform);
}

/// The outline egui_plot draws with its background, which the plots here leave out: the
/// window is already cleared to a dark colour, and a fill is the costly part of a frame
/// with a software renderer (see [`panel_frame`]).
fn plot_frame(ui: &egui::Ui, transform: &egui_plot::PlotTransform) {
    ui.painter().rect_stroke(
        *transform.frame(),
        2,
        ui.visuals().widgets.noninteractive.bg_stroke,
        egui::StrokeKind::Inside,
    );
}

fn role_style(role: Role) -> (Color32, f32) {
    match role {
        Role::Body => (Color32::from_rgb(215, 220, 230), 3.0),
        Role::Stance => (Color32::from_rgb(255, 150, 60), 4.5),
        Role::Swing => (Color32::from_rgb(90, 170, 255), 4.0),
        Role::Ground => (Color32::from_rgb(130, 175, 95), 3.0),
        Role::Accent => (Color32::from_rgb(200, 140, 255), 2.0),
    }
}

/// Largest distance of the drawing's non-ground primitives from its focus (metres).
fn extent(d: &Drawing) -> f32 {
    let from_focus = |(x, y): (f32, f32)| (x - d.focus.x).hypot(y - d.focus.y);
    let segs = d
        .segments
        .iter()
        .filter(|s| s.role != Role::Ground)
        .flat_map(|s| [from_focus((s.a.x, s.a.y)), from_focus((s.b.x, s.b.y))]);
    let discs = d
        .discs
        .iter()
        .map(|c| from_focus((c.center.x, c.center.y)) + c.radius);
    segs.chain(discs).fold(0.0_f32, f32::max)
}

fn canvas(ui: &mut egui::Ui, state: &AppState, view: &mut ViewState) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::hover());
    let rect = response.rect;
    let drawing = state.drawing();

    let run = (state.restarts(), state.model_kind());
    if view.fitted_to != Some(run) {
        view.pixels_per_metre = None;
        view.fitted_to = Some(run);
    }
    let ppm = *view.pixels_per_metre.get_or_insert_with(|| {
        let e = extent(&drawing).max(0.25);
        (0.36 * rect.width().min(rect.height()) / e).clamp(5.0, 2000.0)
    });
    let ppm = if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        let zoomed = (ppm * (scroll * 0.003).exp()).clamp(5.0, 2000.0);
        view.pixels_per_metre = Some(zoomed);
        zoomed
    } else {
        ppm
    };

    // World (metres, Y up) to screen (points, Y down): the camera follows the focus.
    let (hw, hh) = (0.5 * rect.width() / ppm, 0.5 * rect.height() / ppm);
    let f = drawing.focus;
    let world = Rect::from_min_max(pos2(f.x - hw, f.y + hh), pos2(f.x + hw, f.y - hh));
    let to_screen = RectTransform::from_to(world, rect);
    let at = |x: f32, y: f32| to_screen * pos2(x, y);

    if !ui.visuals().dark_mode {
        // In dark mode the window is cleared to this colour already (see `panel_frame`).
        painter.rect_filled(rect, 0.0, BACKGROUND);
    }
    // A metre grid fixed in the world, so motion shows while the camera follows.
    let grid = if ppm > 60.0 {
        0.5
    } else if ppm > 15.0 {
        1.0
    } else {
        5.0
    };
    let grid_stroke = Stroke::new(1.0, Color32::from_rgb(36, 40, 50));
    let mut gx = ((f.x - hw) / grid).floor() * grid;
    while gx <= f.x + hw {
        painter.line_segment([at(gx, f.y - hh), at(gx, f.y + hh)], grid_stroke);
        gx += grid;
    }
    let mut gy = ((f.y - hh) / grid).floor() * grid;
    while gy <= f.y + hh {
        painter.line_segment([at(f.x - hw, gy), at(f.x + hw, gy)], grid_stroke);
        gy += grid;
    }

    // The ground: for models on a slope (those whose cycle has a distance coordinate:
    // the wheel and the walkers) the ground segments are lines through the whole view,
    // with the earth below them filled.
    let slope_ground = cycle_spec(state.model_kind()).is_some_and(|c| c.distance.is_some());
    let reach = 2.0 * (hw + hh);
    for s in drawing.segments.iter().filter(|s| s.role == Role::Ground) {
        let (color, width) = role_style(s.role);
        let (a, b) = if slope_ground && (s.b - s.a).length() > 0.0 {
            let d = (s.b - s.a).normalize();
            let behind = d.dot(s.a - f) + reach;
            let ahead = reach - d.dot(s.b - f);
            (s.a - d * behind, s.b + d * ahead)
        } else {
            (s.a, s.b)
        };
        if slope_ground {
            // A band, not the whole half-plane below: a fill costs its every pixel.
            let below = vec2(0.0, EARTH_DEPTH / ppm);
            let pts = vec![
                at(a.x, a.y),
                at(b.x, b.y),
                at(b.x, b.y) + below * ppm,
                at(a.x, a.y) + below * ppm,
            ];
            painter.add(Shape::convex_polygon(
                pts,
                Color32::from_rgb(30, 38, 30),
                Stroke::NONE,
            ));
        }
        painter.line_segment([at(a.x, a.y), at(b.x, b.y)], Stroke::new(width, color));
    }

    // Foot prints, older ones fainter.
    let (stance, _) = role_style(Role::Stance);
    let prints = state.footprints();
    let np = prints.len().max(1) as f32;
    for (i, p) in prints.iter().enumerate() {
        let alpha = (60.0 + 195.0 * (i as f32 + 1.0) / np) as u8;
        let c = Color32::from_rgba_unmultiplied(stance.r(), stance.g(), stance.b(), alpha);
        let centre = at(p[0], p[1]);
        painter.line_segment(
            [centre - vec2(5.0, 0.0), centre + vec2(5.0, 0.0)],
            Stroke::new(3.0, c),
        );
    }

    // Fading trail: one polyline per age band (not a shape per segment), points closer
    // than a point to the last one kept merged.
    let mut trail: Vec<Pos2> = Vec::with_capacity(state.trail().len());
    for p in state.trail() {
        let q = at(p[0], p[1]);
        if trail.last().is_none_or(|last| last.distance(q) >= 1.0) {
            trail.push(q);
        }
    }
    let [r, g, b] = TRAJECTORY_RGB;
    let segments = trail.len().saturating_sub(1);
    let band_len = segments.div_ceil(FADE_BANDS).max(1);
    let bands = segments.div_ceil(band_len).max(1);
    for (band, start) in (0..segments).step_by(band_len).enumerate() {
        let end = (start + band_len).min(segments);
        let alpha = (200 * (band + 1) / bands) as u8;
        painter.add(Shape::line(
            trail[start..=end].to_vec(),
            Stroke::new(2.0, Color32::from_rgba_unmultiplied(r, g, b, alpha)),
        ));
    }

    for s in drawing.segments.iter().filter(|s| s.role != Role::Ground) {
        let (color, width) = role_style(s.role);
        painter.line_segment(
            [at(s.a.x, s.a.y), at(s.b.x, s.b.y)],
            Stroke::new(width, color),
        );
    }
    for d in &drawing.discs {
        let (color, _) = role_style(d.role);
        painter.circle_filled(at(d.center.x, d.center.y), (d.radius * ppm).max(2.0), color);
    }

    // Which colour is which leg.
    if drawing.segments.iter().any(|s| s.role == Role::Swing) {
        let mut y = rect.top() + 40.0;
        for (role, name) in [(Role::Stance, "stance leg"), (Role::Swing, "swing leg")] {
            let (color, width) = role_style(role);
            let x = rect.left() + 12.0;
            painter.line_segment([pos2(x, y), pos2(x + 22.0, y)], Stroke::new(width, color));
            painter.text(
                pos2(x + 30.0, y),
                Align2::LEFT_CENTER,
                name,
                FontId::proportional(13.0),
                Color32::from_gray(190),
            );
            y += 18.0;
        }
    }

    // Head-up text.
    let font = FontId::proportional(15.0);
    let text_color = Color32::from_gray(200);
    painter.text(
        rect.left_top() + vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        format!(
            "{}   t = {:.2} s   ×{:.2}",
            state.model_kind().name(),
            state.time(),
            state.speed
        ),
        font.clone(),
        text_color,
    );
    let status = match state.status() {
        RunStatus::Running => None,
        RunStatus::Paused => Some("paused".to_string()),
        RunStatus::Ended => Some(state.status_text()),
    };
    if let Some(status) = status {
        let galley = painter.layout(
            status,
            FontId::proportional(17.0),
            NOW_COLOR,
            (rect.width() - 40.0).max(40.0),
        );
        let pos = rect.center_bottom() - vec2(0.5 * galley.size().x, galley.size().y + 28.0);
        painter.galley(pos, galley, NOW_COLOR);
    }
    painter.text(
        rect.right_bottom() - vec2(10.0, 8.0),
        Align2::RIGHT_BOTTOM,
        format!("{ppm:.0} px/m (scroll to zoom)"),
        FontId::proportional(12.0),
        Color32::from_gray(120),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Total length in cells of the segments of `runs`.
    fn drawn_cells(runs: &[Vec<(usize, [f64; 2])>], cells_per_unit: f64) -> f64 {
        runs.iter()
            .flat_map(|r| r.windows(2))
            .map(|w| {
                let (a, b) = (w[0].1, w[1].1);
                cells_per_unit * (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum()
    }

    #[test]
    fn a_retraced_orbit_is_drawn_about_once() {
        // A unit circle traced 20 times, 300 samples a turn, on a 200 x 200 point plot
        // (100 x 100 cells of 2 points: the circle's circumference is about 156 cells).
        let turns = 20;
        let per_turn = 300;
        let line: Vec<(usize, [f64; 2])> = (0..=turns * per_turn)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / per_turn as f64;
                (i, [a.cos(), a.sin()])
            })
            .collect();
        let runs = visible_runs(vec![line], vec2(200.0, 200.0));
        let cells_per_unit = 99.0 / 2.0;
        let one_turn = cells_per_unit * std::f64::consts::TAU;
        let drawn = drawn_cells(&runs, cells_per_unit);
        assert!(
            drawn > 0.95 * one_turn && drawn < 1.3 * one_turn,
            "drew {drawn:.0} cells of a {one_turn:.0}-cell orbit traced {turns} times"
        );
        // What is drawn is the newest turn: every run is from it or touches it.
        let newest = turns * per_turn;
        assert!(runs.iter().any(|r| r.last().is_some_and(|p| p.0 == newest)));
        let oldest_drawn = runs.iter().flatten().map(|p| p.0).min().unwrap_or(0);
        assert!(
            oldest_drawn + 2 * per_turn >= newest,
            "a sample {} turns old is still drawn",
            (newest - oldest_drawn) / per_turn
        );
    }

    #[test]
    fn a_line_that_does_not_retrace_is_kept_whole_and_jumps_stay_breaks() {
        // Two pieces of a sine over time, with a jump between them (the second piece is
        // shifted up): nothing overlaps, so each piece stays one polyline from its first
        // sample to its last; samples closer than a cell are merged.
        let piece = |from: usize, to: usize, shift: f64| -> Vec<(usize, [f64; 2])> {
            (from..=to)
                .map(|i| {
                    let t = i as f64 / 100.0;
                    (i, [t, (3.0 * t).sin() + shift])
                })
                .collect()
        };
        let lines = vec![piece(0, 999, 0.0), piece(1000, 1999, 3.0)];
        let runs = visible_runs(lines, vec2(400.0, 300.0));
        assert_eq!(runs.len(), 2, "one run per piece");
        assert_eq!((runs[0][0].0, runs[0].last().map(|p| p.0)), (0, Some(999)));
        assert_eq!(
            (runs[1][0].0, runs[1].last().map(|p| p.0)),
            (1000, Some(1999))
        );
        let points: usize = runs.iter().map(Vec::len).sum();
        assert!(
            points < 2000 / 2,
            "{points} points kept of 2000 on a 200-cell-wide plot"
        );
    }
}
