//! The UI: the files bar on top, the side panel of controls, the model's drawing in the
//! centre, the plots on the right. One file per panel or widget: [`files_bar`],
//! [`controls`] (with [`group_panel`], [`params`], [`stop_walk`], [`terrain_editor`] and
//! [`status`]), [`canvas`], and the plots' [`phase_portrait`] (with a stance's
//! [`stance_plot`]), [`support_leg`] and [`time_series`] (with [`cycle_info`], and the
//! lines of [`plot_lines`] and [`coverage`]). A fish (thesis 8.4) has its own centre, the
//! top-down [`swim`] view, and plots, [`swim_plots`]. The logic they call is in
//! [`crate::state`].

use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, Sender};

use eframe::egui::{self, Color32, Rect};

use crate::state::AppState;
use crate::world3d::WorldView;

mod canvas;
mod controls;
mod coverage;
mod cycle_info;
mod files_bar;
mod group_panel;
mod palette;
mod params;
mod phase_portrait;
mod plot_lines;
mod stance_plot;
mod status;
mod stop_walk;
mod support_leg;
mod swim;
mod swim_plots;
mod terrain_editor;
mod time_series;
mod world;

pub(crate) use canvas::role_style;
pub(crate) use files_bar::Paths;
pub(crate) use palette::{BACKGROUND, TRAJECTORY_RGB};
pub use swim::{SwimDrawn, SwimView};

/// View state that is neither logic nor persisted: the camera, the phase portrait's
/// place on screen for the PNG export, screenshots in flight.
pub(crate) struct ViewState {
    camera: canvas::Camera,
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
            camera: canvas::Camera::default(),
            phase_rect: None,
            png_tx,
            png_rx,
            png_pending: 0,
        }
    }
}

/// The whole window: collect finished PNG exports, then lay out the panels.
pub(crate) fn show(
    ui: &mut egui::Ui,
    state: &mut AppState,
    paths: Paths<'_>,
    view: &mut ViewState,
    world: &mut WorldView,
    swim: &mut SwimView,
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
        .show(ui, |ui| {
            files_bar::files_bar(ui, state, paths, &mut world.open)
        })
        .inner;
    egui::Panel::left("controls")
        .frame(panel_frame(ui, egui::Frame::side_top_panel(ui.style())))
        .resizable(true)
        .default_size(300.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| controls::controls(ui, state));
        });
    egui::Panel::right("plots")
        .frame(panel_frame(ui, egui::Frame::side_top_panel(ui.style())))
        .resizable(true)
        .default_size(440.0)
        .show(ui, |ui| plots(ui, state, view, swim));
    egui::CentralPanel::default()
        .frame(panel_frame(ui, egui::Frame::central_panel(ui.style())))
        .show(ui, |ui| {
            if state.fish().is_some() {
                swim::swim_view(ui, state, swim);
            } else if world.open {
                world::world_views(ui, state, &mut view.camera, world);
            } else {
                canvas::canvas(ui, state, &mut view.camera);
            }
        });
    if let Some(path) = export_png {
        request_png(ui.ctx(), state, view, path);
    }
}

/// The right panel: the phase portrait above the time series, and between them a
/// walker's support-leg plot once it was asked to stop; a fish's joints instead.
fn plots(ui: &mut egui::Ui, state: &mut AppState, view: &mut ViewState, swim: &mut SwimView) {
    if state.fish().is_some() {
        let (rect, joints) = swim_plots::swim_plots(ui, state);
        view.phase_rect = Some(rect);
        swim.drawn.joints = joints;
        return;
    }
    let available = ui.available_height();
    let support = support_leg::wanted(state);
    let (phase, leg) = if support { (0.42, 0.3) } else { (0.55, 0.0) };
    let height = |share: f32| ((available - 60.0) * share).max(120.0);
    view.phase_rect = Some(phase_portrait::phase_portrait(ui, state, height(phase)));
    if support {
        ui.add_space(6.0);
        support_leg::support_leg(ui, state, height(leg));
    }
    ui.add_space(6.0);
    time_series::time_series(ui, state);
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
