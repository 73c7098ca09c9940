//! The support leg's phase plot across walking and standing (thesis figs. 7.11, 7.13):
//! `(q1, q̇1)` of the leg the walker stands on, walking and standing in one layout (the
//! core's journey rows: standing, the front leg's angle from the vertical), with the
//! walker's limit cycle dashed and the switches marked.

use eframe::egui::{self, Color32, RichText};
use egui_plot::{AxisHints, Legend, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};
use moit_core::transition::{JourneyRow, Primitive};

use super::palette::{CYCLE_COLOR, ENERGY_COLOR, NOW_COLOR, STAND_COLOR, WALK_COLOR};
use super::plot_lines::{plot_frame, x_axis};
use crate::series::{MAX_PLOT_POINTS, pieces};
use crate::state::AppState;

/// Whether the plot is shown: on a walker, once it was asked to stop.
pub(super) fn wanted(state: &AppState) -> bool {
    state.can_switch() && (!state.switches().is_empty() || state.waiting().is_some())
}

/// Lines of `(q1, q̇1)` points.
type Lines = Vec<Vec<[f64; 2]>>;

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
    let dof = state.model_kind().info().dof.unwrap_or(1);
    // The walker's cycle in pieces: its heel strike jumps.
    let cycle: Lines = state.limit_cycle().map_or_else(Vec::new, |c| {
        pieces(c.orbit.iter(), |s| Some([*s.x.first()?, *s.x.get(dof)?]))
            .into_iter()
            .map(|line| line.into_iter().map(|(_, p)| p).collect())
            .collect()
    });
    let response = Plot::new("support-leg")
        .show_background(false)
        .height(height)
        .custom_x_axes(vec![x_axis("q1 (rad)".into())])
        // A short plot: labels at every grid line that fits one.
        .custom_y_axes(vec![
            AxisHints::new_y()
                .label("q1_dot (rad/s)")
                .label_spacing(12.0..=24.0),
        ])
        .legend(
            Legend::default()
                .position(egui_plot::Corner::RightBottom)
                .text_style(egui::TextStyle::Small),
        )
        .show(ui, |plot| {
            let (walk, stand) = lines(journey.iter());
            plot_lines(plot, "walking", WALK_COLOR, walk, None);
            plot_lines(plot, "standing", STAND_COLOR, stand, None);
            let dashed = Some(LineStyle::dashed_loose());
            plot_lines(plot, "walk cycle", CYCLE_COLOR, cycle, dashed);
            switch_marks(plot, journey.iter());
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

/// One plot line per piece, under one legend name.
fn plot_lines(
    plot: &mut egui_plot::PlotUi<'_>,
    name: &'static str,
    color: Color32,
    lines: Lines,
    style: Option<LineStyle>,
) {
    for (k, points) in lines.into_iter().enumerate() {
        let line = Line::new(name, PlotPoints::new(points))
            .color(color)
            .width(1.5)
            .id((name, k));
        plot.line(match style {
            Some(s) => line.style(s),
            None => line,
        });
    }
}

/// The switches (the rows on both sides of a stop and of a go) and the wind-ups.
fn switch_marks<'a>(
    plot: &mut egui_plot::PlotUi<'_>,
    rows: impl Iterator<Item = &'a JourneyRow> + Clone,
) {
    let stop = Color32::from_rgb(255, 90, 90);
    for (event, name, shape, color) in [
        ("stop", "stop", MarkerShape::Square, stop),
        ("go", "walk", MarkerShape::Diamond, ENERGY_COLOR),
        ("wind-up", "wind-up", MarkerShape::Circle, NOW_COLOR),
    ] {
        let marks: Vec<[f64; 2]> = rows
            .clone()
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
}

/// The rows as lines, walking and standing apart: a jump (a row just after one, `…+`)
/// or a switch starts a new line; long histories are thinned.
fn lines<'a>(rows: impl ExactSizeIterator<Item = &'a JourneyRow>) -> (Lines, Lines) {
    let stride = rows.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let (mut walk, mut stand): (Lines, Lines) = Default::default();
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
