//! The support leg's phase plot across walking and standing (thesis figs. 7.11, 7.13):
//! `(q1, q̇1)` of the leg the walker stands on, walking and standing in one layout (the
//! core's journey rows: standing, the front leg's angle from the vertical), with the
//! walker's limit cycle dashed and the switches marked.

use eframe::egui::{self, Color32, RichText};
use egui_plot::{Legend, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};
use moit_core::transition::{JourneyRow, Primitive};

use super::palette::{CYCLE_COLOR, ENERGY_COLOR, NOW_COLOR, STAND_COLOR, WALK_COLOR};
use super::plot_lines::{plot_frame, x_axis};
use crate::series::MAX_PLOT_POINTS;
use crate::state::AppState;

/// Whether the plot is shown: on a walker, once it was asked to stop.
pub(super) fn wanted(state: &AppState) -> bool {
    state.can_switch() && (!state.switches().is_empty() || state.waiting().is_some())
}

/// The heading and the plot, `height` points tall.
pub(super) fn support_leg(ui: &mut egui::Ui, state: &AppState, height: f32) {
    ui.horizontal(|ui| {
        ui.label(RichText::new("Support leg").strong());
        ui.label(
            RichText::new("walking, standing; the switches marked")
                .small()
                .weak(),
        );
    })
    .response
    .on_hover_text(
        "q1 and q1_dot of the leg the walker stands on; standing, the front leg's angle \
         from the vertical, q1 = atan2(x_front - x_hip, h)",
    );
    let journey = state.journey();
    let (walk, stand) = lines(journey.iter());
    let dof = state.model_kind().info().dof.unwrap_or(1);
    let cycle: Option<Vec<[f64; 2]>> = state.limit_cycle().map(|c| {
        c.orbit
            .iter()
            .filter_map(|s| Some([*s.x.first()?, *s.x.get(dof)?]))
            .collect()
    });
    let response = Plot::new("support-leg")
        .show_background(false)
        .height(height)
        .custom_x_axes(vec![x_axis("q1 (rad)".into())])
        .y_axis_label("q1_dot (rad/s)")
        .legend(Legend::default().position(egui_plot::Corner::RightBottom))
        .show(ui, |plot| {
            for (name, color, pieces) in [
                ("walking", WALK_COLOR, walk),
                ("standing", STAND_COLOR, stand),
            ] {
                for (k, points) in pieces.into_iter().enumerate() {
                    plot.line(
                        Line::new(name, PlotPoints::new(points))
                            .color(color)
                            .width(1.5)
                            .id((name, k)),
                    );
                }
            }
            if let Some(points) = cycle {
                plot.line(
                    Line::new("walk cycle", PlotPoints::new(points))
                        .color(CYCLE_COLOR)
                        .width(1.5)
                        .style(LineStyle::dashed_loose()),
                );
            }
            for (event, name, shape, color) in [
                (
                    "stop",
                    "stop",
                    MarkerShape::Square,
                    Color32::from_rgb(255, 90, 90),
                ),
                ("go", "walk", MarkerShape::Diamond, ENERGY_COLOR),
                ("wind-up", "wind-up", MarkerShape::Circle, NOW_COLOR),
            ] {
                let marks: Vec<[f64; 2]> = journey
                    .iter()
                    .filter(|r| r.event.trim_end_matches(['-', '+']) == event)
                    .map(|r| [r.q1.0, r.q1.1])
                    .collect();
                if !marks.is_empty() {
                    plot.points(
                        Points::new(name, PlotPoints::new(marks))
                            .shape(shape)
                            .color(color)
                            .filled(true)
                            .radius(5.0),
                    );
                }
            }
            if let Some(r) = journey.back() {
                plot.points(
                    Points::new("now", PlotPoints::new(vec![[r.q1.0, r.q1.1]]))
                        .color(NOW_COLOR)
                        .radius(4.0),
                );
            }
        });
    plot_frame(ui, &response.transform);
}

/// The rows as lines, walking and standing apart: a jump (a row just after one, `…+`)
/// or a switch starts a new line; long histories are thinned.
fn lines<'a>(
    rows: impl ExactSizeIterator<Item = &'a JourneyRow>,
) -> (Vec<Vec<[f64; 2]>>, Vec<Vec<[f64; 2]>>) {
    let stride = rows.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let (mut walk, mut stand): (Vec<Vec<[f64; 2]>>, Vec<Vec<[f64; 2]>>) = Default::default();
    let mut last = None;
    for (i, r) in rows.enumerate() {
        let p = [r.q1.0, r.q1.1];
        if !(p[0].is_finite() && p[1].is_finite()) {
            continue;
        }
        let out = match r.primitive {
            Primitive::Walk => &mut walk,
            Primitive::Stand => &mut stand,
        };
        let breaks = r.event.ends_with('+') || last != Some(r.primitive);
        if breaks {
            out.push(Vec::new());
            last = Some(r.primitive);
        } else if i % stride != 0 && !r.event.ends_with('-') {
            // Thinned, but the state just before a jump stays, so jumps stay sharp.
            continue;
        }
        if let Some(line) = out.last_mut() {
            line.push(p);
        }
    }
    (walk, stand)
}
