//! The plots' shared pieces: the fading trajectory, the event markers, a compact x
//! axis and the plot's outline.

use eframe::egui::{self, Color32};
use egui_plot::{AxisHints, Line, MarkerShape, PlotPoints, Points};

use super::coverage::visible_runs;
use super::palette::{EVENT_COLORS, FADE_BANDS, PUSH_COLOR, TRAJECTORY_RGB};
use crate::series::PlotLine;
use crate::state::AppState;

/// Lines of the trajectory (see [`visible_runs`]), split into [`FADE_BANDS`] age bands,
/// oldest faintest: one plot line per band and run.
pub(super) fn faded_lines(
    plot: &mut egui_plot::PlotUi<'_>,
    lines: Vec<PlotLine>,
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
pub(super) fn x_axis(label: String) -> AxisHints<'static> {
    AxisHints::new_x().label(label).label_spacing(28.0..=40.0)
}

/// Event markers, one series per guard name (before the jump: circle; after: diamond).
pub(super) fn event_points(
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

/// The outline egui_plot draws with its background, which the plots here leave out: the
/// window is already cleared to a dark colour, and a fill is the costly part of a frame
/// with a software renderer (see [`super::panel_frame`]).
pub(super) fn plot_frame(ui: &egui::Ui, transform: &egui_plot::PlotTransform) {
    ui.painter().rect_stroke(
        *transform.frame(),
        2,
        ui.visuals().widgets.noninteractive.bg_stroke,
        egui::StrokeKind::Inside,
    );
}
