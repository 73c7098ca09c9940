//! A stance's layers in the phase portrait (thesis figs. 7.3, 7.5, 7.10): the support
//! bands (double support, single support on a foot, the fall beyond), the basin ellipse
//! under the speed action beside the one without, and the trajectory coloured by the
//! action the fast-convergence schedule applies in each quarter.

use eframe::egui::{Color32, Stroke};
use egui_plot::{Line, LineStyle, PlotPoint, PlotPoints, PlotUi, Span, Text};

use super::palette::{ENERGY_COLOR, ERROR_COLOR, SPEED_COLOR};
use crate::series::{MAX_PLOT_POINTS, Sample};
use crate::state::{StanceAction, StanceView};

/// Points round a basin ellipse.
const ELLIPSE_POINTS: usize = 160;

/// How far beyond the support region the portrait reaches (× q_s), so the fall shows.
pub(super) const FALL_MARGIN: f64 = 1.25;

/// The bands: DS between the dashed lines at ±q_ds, SS shaded out to ±q_s, the fall
/// beyond the red lines, each labelled above the basin (the spans have no names: the
/// legend would list them, and it has to fit in a corner the ellipse leaves free).
pub(super) fn support_bands(plot: &mut PlotUi<'_>, view: &StanceView) {
    let (q_ds, q_s) = (view.q_ds, view.q_s);
    let grey = Stroke::new(1.0, Color32::from_gray(110));
    plot.span(
        Span::new("", -q_ds..=q_ds)
            .border(grey)
            .border_style(LineStyle::dashed_dense()),
    );
    // A light fill over the narrow SS bands only: every filled pixel costs a software
    // renderer (see `panel_frame`), and the fall regions are wide.
    let ss_fill = Color32::from_rgba_unmultiplied(255, 170, 60, 22);
    // Spans of one name share an item id: the legend shows and hides both sides at once.
    for range in [(-q_s)..=(-q_ds), q_ds..=q_s] {
        plot.span(Span::new("", range).fill(ss_fill).border(Stroke::NONE));
    }
    let fall = Stroke::new(1.5, ERROR_COLOR);
    for range in [f64::NEG_INFINITY..=(-q_s), q_s..=f64::INFINITY] {
        plot.span(Span::new("", range).border(fall));
    }
    let top = 1.12 * view.eps.max(1.0) * view.omega0 * q_s;
    let label_color = Color32::from_gray(170);
    let labels = [
        (0.0, "DS"),
        (0.5 * (q_ds + q_s), "SS"),
        (-0.5 * (q_ds + q_s), "SS"),
        (0.5 * (1.0 + FALL_MARGIN) * q_s, "fall"),
        (-0.5 * (1.0 + FALL_MARGIN) * q_s, "fall"),
    ];
    for (q, text) in labels {
        // With no double support (the geometric rule's straight legs) there is no DS.
        if text == "DS" && q_ds <= 0.0 {
            continue;
        }
        plot.text(Text::new("", PlotPoint::new(q, top), text).color(label_color));
    }
}

/// The basin `q² + (q̇/(ε ω0))² < q_s²` for the speed action ε (dashed), and without the
/// action (dotted) when ε ≠ 1: the action stretches it along q̇ (fig. 7.5).
pub(super) fn basins(plot: &mut PlotUi<'_>, view: &StanceView) {
    if view.eps != 1.0 {
        plot.line(
            Line::new(
                "basin, ε = 1",
                PlotPoints::new(view.basin(1.0, ELLIPSE_POINTS)),
            )
            .color(Color32::from_gray(150))
            .width(1.0)
            .style(LineStyle::dotted_dense()),
        );
    }
    let name = format!("basin, ε = {:.3}", view.eps);
    plot.line(
        Line::new(name, PlotPoints::new(view.basin(view.eps, ELLIPSE_POINTS)))
            .color(Color32::from_rgb(235, 235, 235))
            .width(1.5)
            .style(LineStyle::dashed_loose()),
    );
}

/// The recent trajectory in pieces of one action each, coloured by it: the schedule's
/// speed quarters and energy quarters (fig. 7.10). `action` names a sample's action.
pub(super) fn action_lines<'s>(
    plot: &mut PlotUi<'_>,
    samples: impl ExactSizeIterator<Item = &'s Sample>,
    pair: impl Fn(&[f64]) -> Option<[f64; 2]>,
    action: impl Fn(&Sample) -> StanceAction,
) {
    let stride = samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let mut lines: Vec<(StanceAction, Vec<[f64; 2]>)> = Vec::new();
    let mut last: Option<(u64, StanceAction)> = None;
    for (i, s) in samples.enumerate() {
        let Some(p) = pair(&s.x) else { continue };
        let key = (s.piece, action(s));
        if last != Some(key) {
            // A new quarter starts where the last one ended, so the line is unbroken.
            let joint = lines
                .last()
                .filter(|_| last.is_some_and(|(piece, _)| piece == s.piece))
                .and_then(|(_, l)| l.last().copied());
            lines.push((key.1, joint.into_iter().collect()));
            last = Some(key);
        } else if i % stride != 0 {
            continue;
        }
        if let Some((_, line)) = lines.last_mut() {
            line.push(p);
        }
    }
    for (k, (a, points)) in lines.into_iter().enumerate() {
        let (name, color) = match a {
            StanceAction::Speed => ("speed action (outward)", SPEED_COLOR),
            StanceAction::Energy => ("energy action (inward)", ENERGY_COLOR),
            StanceAction::None => ("no action", Color32::from_gray(170)),
        };
        plot.line(
            Line::new(name, PlotPoints::new(points))
                .color(color)
                .width(2.0)
                .id(("action", k)),
        );
    }
}
