//! The limit cycle in words: a one-line summary above the phase portrait and its
//! details on hover; with a group action set, the predicted cycle against the measured
//! one.

use eframe::egui::{self, Color32, RichText};

use super::palette::{CYCLE_COLOR, ERROR_COLOR, PREDICTED_COLOR};
use crate::cycle::{CycleStatus, LimitCycle};
use crate::state::{AppState, Prediction};

/// The one-line summary of where the limit cycle stands, and its colour.
pub(super) fn cycle_text(state: &AppState) -> (String, Color32) {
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

/// With a group action set: the predicted period `T_ref / s`, the measured period and
/// the conjugacy error (`|g(x*_ref) - x*|` over the free coordinates), which is ~0 where
/// the action is exact and the approximation's gap elsewhere.
pub(super) fn prediction_lines(
    ui: &mut egui::Ui,
    state: &AppState,
    prediction: Option<&Prediction>,
) {
    if state.actions_at_identity() {
        return;
    }
    let small = |ui: &mut egui::Ui, text: String, color: Color32| {
        ui.label(RichText::new(text).small().color(color));
    };
    let Some(p) = prediction else {
        match state.reference_cycle_status() {
            CycleStatus::Computing => small(
                ui,
                "predicted (g · cycle): computing the reference cycle…".into(),
                Color32::GRAY,
            ),
            CycleStatus::Failed(why) => small(
                ui,
                format!("predicted (g · cycle): no reference cycle: {why}"),
                ERROR_COLOR,
            ),
            _ => {}
        }
        return;
    };
    small(
        ui,
        format!(
            "predicted period T_ref / s = {:.9} s (T_ref = {:.6} s, s = {:.4})",
            p.period, p.reference_period, p.action.time_scale
        ),
        PREDICTED_COLOR,
    );
    let measured = match p.measured_period {
        Some(t) => format!("measured period T = {t:.9} s"),
        None => "measured period: computing…".into(),
    };
    small(ui, measured, CYCLE_COLOR);
    if let Some(e) = p.conjugacy_error {
        let (label, color) = if p.exact {
            ("exact: should be ~0", PREDICTED_COLOR)
        } else {
            ("approximation", ERROR_COLOR)
        };
        small(
            ui,
            format!("conjugacy error |g(x*_ref) - x*| = {e:.2e} ({label})"),
            color,
        );
    }
}

/// The limit cycle in full (the hover text of the phase portrait's cycle line): the
/// section, the fixed point by coordinate name, period, step, speed, cost of transport
/// and every Floquet multiplier.
pub(super) fn cycle_details(ui: &mut egui::Ui, c: &LimitCycle) {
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
