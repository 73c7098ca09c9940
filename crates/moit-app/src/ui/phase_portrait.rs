//! The phase portrait: the chosen `(q, q̇)` pair of the recent history, fading with age,
//! with the limit cycle dashed, the predicted cycle `g · C_ref` dotted when a group
//! action is set, the event markers and the current state. A stance (a stance model, or
//! a walker that stopped) adds its support bands and basin, and under its schedule the
//! trajectory is coloured by the quarter's action ([`super::stance_plot`]).

use eframe::egui::{self, ComboBox, Rect, RichText, Sense, vec2};
use egui_plot::{ColorConflictHandling, Legend, Line, Plot, PlotPoints, Points};

use super::cycle_info::{cycle_details, cycle_text, prediction_lines};
use moit_core::transition::Primitive;

use super::palette::{CYCLE_COLOR, ENERGY_COLOR, NOW_COLOR, PREDICTED_COLOR, SPEED_COLOR};
use super::plot_lines::{event_points, faded_lines, plot_frame, x_axis};
use super::stance_plot::{FALL_MARGIN, action_lines, basins, support_bands};
use crate::series::{PlotLine, Sample, pieces};
use crate::state::{AppState, Prediction, StanceAction, StanceView};

/// The heading with the pair picker, the limit cycle's summary and the plot; returns
/// where the plot was drawn (for the PNG export).
pub(super) fn phase_portrait(ui: &mut egui::Ui, state: &mut AppState, height: f32) -> Rect {
    // The pair of this frame, before the picker may change it (the next frame shows it).
    let indices = state.phase_indices();
    heading(ui, state);
    cycle_label(ui, state);
    // At the identity the prediction is the measured cycle itself: nothing to compare.
    let prediction = (!state.actions_at_identity() && !standing(state))
        .then(|| state.prediction())
        .flatten();
    prediction_lines(ui, state, prediction.as_ref());
    let stance = state.stance_view().filter(|_| indices == (0, 1));
    if let Some(view) = &stance {
        stance_label(ui, view);
    }
    plot(
        ui,
        state,
        indices,
        prediction.as_ref(),
        stance.as_ref(),
        height,
    )
}

/// Whether a walker stopped: its limit cycle and prediction are of the walker's layout.
fn standing(state: &AppState) -> bool {
    state.primitive() == Primitive::Stand
}

/// The stance's numbers and the action now, in one line.
fn stance_label(ui: &mut egui::Ui, view: &StanceView) {
    let action = match view.action {
        _ if view.wound_up => {
            format!("{} action, winding up to walk", view.action.name())
        }
        StanceAction::Speed if view.schedule => {
            format!("speed action ε_s = {:.3} (outward quarter)", view.eps)
        }
        StanceAction::Speed => format!("speed action ε = {:.3}", view.eps),
        StanceAction::Energy => match view.eps_energy {
            Some(e) => format!("energy action ε_e = {e:.3} (inward quarter)"),
            None => "energy action (inward quarter)".into(),
        },
        StanceAction::None => "no action".into(),
    };
    let color = match view.action {
        StanceAction::Speed => SPEED_COLOR,
        StanceAction::Energy => ENERGY_COLOR,
        StanceAction::None => egui::Color32::GRAY,
    };
    ui.label(
        RichText::new(format!(
            "q_ds = {:.4} m, q_s = {:.4} m; now: {action}",
            view.q_ds, view.q_s
        ))
        .small()
        .color(color),
    );
}

/// "Phase portrait", and a picker when the model has more than one phase pair.
fn heading(ui: &mut egui::Ui, state: &mut AppState) {
    let pairs = state.model().phase_pairs();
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
}

/// The limit cycle's one-line summary, its details on hover once it is known.
fn cycle_label(ui: &mut egui::Ui, state: &AppState) {
    let (mut text, color) = cycle_text(state);
    if standing(state) {
        // The portrait is the stance's; the cycle is the walker's.
        text = format!("walking: {text}");
    }
    let label = ui.add(
        egui::Label::new(RichText::new(text).small().color(color))
            .truncate()
            .sense(Sense::hover()),
    );
    if let Some(c) = state.limit_cycle() {
        label.on_hover_ui(|ui| cycle_details(ui, c));
    }
}

/// The plot of state components `(qi, vi)`; returns its rect.
fn plot(
    ui: &mut egui::Ui,
    state: &AppState,
    (qi, vi): (usize, usize),
    prediction: Option<&Prediction>,
    stance: Option<&StanceView>,
    height: f32,
) -> Rect {
    let (q_name, v_name) = (state.state_name(qi), state.state_name(vi));
    let get = |x: &[f64], i: usize| x.get(i).copied();
    let pair = |x: &[f64]| Some([get(x, qi)?, get(x, vi)?]);
    let n = state.samples().len();
    let by_action = stance.is_some_and(|v| v.schedule);
    let phase = (!by_action).then(|| pieces(state.samples().iter(), |s| pair(&s.x)));
    let orbit = state
        .limit_cycle()
        .filter(|_| !standing(state))
        .map(|c| pieces(c.orbit.iter(), |s| pair(&s.x)));
    let predicted = prediction.map(|p| pieces(p.orbit.iter(), |s| pair(&s.x)));
    let now_phase = pair(state.sim().state());
    let phase_size = vec2(ui.available_width(), height);
    let model = state.model();
    let action =
        |s: &Sample| StanceAction::of_mode(&model.mode_name(s.mode)).unwrap_or(StanceAction::None);
    let mut phase_plot = Plot::new("phase").show_background(false).height(height);
    if let Some(v) = stance {
        // The fall regions beyond ±q_s in view.
        let reach = FALL_MARGIN * v.q_s;
        phase_plot = phase_plot.include_x(-reach).include_x(reach);
    }
    let response = phase_plot
        .custom_x_axes(vec![x_axis(q_name.clone())])
        .y_axis_label(v_name)
        .legend(legend(stance.is_some()))
        .show(ui, |plot| {
            if let Some(view) = stance {
                support_bands(plot, view);
                basins(plot, view);
            }
            match phase {
                Some(phase) => faded_lines(plot, phase, n, "phase", phase_size),
                None => action_lines(plot, state.samples().iter(), pair, action),
            }
            if let Some(orbit) = orbit {
                let style = egui_plot::LineStyle::dashed_loose();
                cycle_lines(plot, orbit, "limit cycle", CYCLE_COLOR, style);
            }
            if let Some(predicted) = predicted {
                let style = egui_plot::LineStyle::dotted_dense();
                cycle_lines(plot, predicted, PREDICTED, PREDICTED_COLOR, style);
            }
            if stance.is_none() {
                // A stance's jumps are its quarters and support changes, which the
                // colours and the bands show; their names would crowd the legend.
                event_points(plot, state, pair, pair);
            }
            if let Some(p) = now_phase {
                plot.points(
                    Points::new("now", PlotPoints::new(vec![p]))
                        .color(NOW_COLOR)
                        .radius(5.0),
                );
            }
        });
    plot_frame(ui, &response.transform);
    response.response.rect
}

/// The legend: in the right-bottom corner; a stance's in small type at the bottom left,
/// where the basin's ellipse leaves room (the bands' labels are at the top).
fn legend(stance: bool) -> Legend {
    let legend = Legend::default().color_conflict_handling(ColorConflictHandling::PickLast);
    if stance {
        legend
            .position(egui_plot::Corner::LeftBottom)
            .text_style(egui::TextStyle::Small)
    } else {
        legend.position(egui_plot::Corner::RightBottom)
    }
}

/// The predicted cycle's name in the legend.
const PREDICTED: &str = "predicted (g · cycle)";

/// One plot line per piece of a cycle (a jump starts a new piece).
fn cycle_lines(
    plot: &mut egui_plot::PlotUi<'_>,
    orbit: Vec<PlotLine>,
    name: &'static str,
    color: egui::Color32,
    style: egui_plot::LineStyle,
) {
    for (i, line) in orbit.into_iter().enumerate() {
        let points: Vec<[f64; 2]> = line.into_iter().map(|(_, p)| p).collect();
        plot.line(
            Line::new(name, PlotPoints::new(points))
                .color(color)
                .width(2.0)
                .style(style)
                .id((name, i)),
        );
    }
}
