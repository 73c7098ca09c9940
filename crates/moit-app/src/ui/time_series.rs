//! The time series of a selectable channel (a state component, an input, or the CPG's
//! output), fading with age, with the events marked.

use eframe::egui::{self, ComboBox, RichText, vec2};
use egui_plot::{Plot, PlotPoints, Points};

use super::palette::EVENT_COLORS;
use super::plot_lines::{faded_lines, plot_frame, x_axis};
use crate::series::pieces;
use crate::state::AppState;

/// The heading with the channel picker, then the plot.
pub(super) fn time_series(ui: &mut egui::Ui, state: &mut AppState) {
    let names = state.series_names();
    let c = channel_picker(ui, state, &names);
    plot(ui, state, c, &names);
}

/// "Time series" and the channel picker; returns the channel shown (and remembers a
/// change in the state).
fn channel_picker(ui: &mut egui::Ui, state: &mut AppState, names: &[String]) -> usize {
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
    c
}

/// Channel `c` over time, with a marker at each event for a state component.
fn plot(ui: &mut egui::Ui, state: &AppState, c: usize, names: &[String]) {
    let get = |x: &[f64], i: usize| x.get(i).copied();
    let n = state.samples().len();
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
