//! The group panel: a slider for each group parameter (offset, speed, energy, time
//! shift; the CPG's adjoint as a switch), the composed action `g` and its inverse, whether
//! it is exact here, and a reset to the identity. The keys (Up/Down: speed, Left/Right:
//! offset) are handled with the others, in `MoitApp::show`.

use eframe::egui::{self, RichText};
use moit_core::models::group::{ADJOINT, ENERGY, OFFSET, SPEED, TIME_SHIFT};
use moit_core::params::{ParamGroup, ParamSpec};
use moit_core::symmetry::Action;

use super::palette::{ERROR_COLOR, PREDICTED_COLOR};
use super::params::{slider, slider_labelled};
use crate::state::AppState;

/// The panel, when the model has group parameters.
pub(super) fn group_panel(ui: &mut egui::Ui, state: &mut AppState) {
    let mut specs = state.action_specs();
    // Offset, speed and energy first, then a model's own actions (the fish's lag), so
    // that the ones steered together sit together; the clock's shift and the switch last.
    specs.sort_by_key(|s| rank(s.key));
    if specs.is_empty() {
        return;
    }
    ui.separator();
    egui::Frame::group(ui.style()).show(ui, |ui| {
        ui.label(RichText::new(ParamGroup::Action.title()).strong())
            .on_hover_text(
                "Lie-group actions on the running motion (thesis ch. 4): the run is mapped \
                 live and the phase portrait shows the predicted cycle g · C (Up/Down: \
                 speed, Left/Right: offset)",
            );
        let mut change = None;
        for spec in &specs {
            if let Some(value) = control(ui, state, spec) {
                change = Some((spec.key, value));
            }
        }
        if let Some((key, value)) = change {
            // The error (if any) is kept in the state and shown above.
            let _ = state.set_param(key, value);
        }
        readout(ui, state, &specs);
        let reset = ui
            .add_enabled(
                !state.actions_at_identity(),
                egui::Button::new("Reset to identity"),
            )
            .on_hover_text("every group parameter back to its default");
        if reset.clicked() {
            let _ = state.reset_group_actions();
        }
    });
}

/// Where a group parameter goes in the panel (a stable sort keeps the table's order
/// among equals).
fn rank(key: &str) -> u8 {
    match key {
        OFFSET => 0,
        SPEED => 1,
        ENERGY => 2,
        TIME_SHIFT => 4,
        ADJOINT => 5,
        _ => 3,
    }
}

/// The fish's lag: the time shift between neighbouring joints (thesis 8.4).
const LAG: &str = "lag";

/// A slider, or the adjoint's switch; the new value when it was changed.
fn control(ui: &mut egui::Ui, state: &AppState, spec: &ParamSpec) -> Option<f64> {
    let value = state.scenario().params.try_get(spec.key).ok()?;
    if spec.key == LAG {
        let label = format!("lag: time shift between joints ({})", spec.unit);
        return slider_labelled(ui, spec, value, label);
    }
    if spec.key != ADJOINT {
        return slider(ui, spec, value);
    }
    let mut on = value >= 0.5;
    ui.checkbox(&mut on, "adjoint: transform the CPG too")
        .on_hover_text(spec.doc)
        .changed()
        .then_some(if on { 1.0 } else { 0.0 })
}

/// `g`, `g⁻¹`, and "exact" or "approximation".
fn readout(ui: &mut egui::Ui, state: &AppState, specs: &[ParamSpec]) {
    let unit = specs
        .iter()
        .find(|s| s.key == OFFSET)
        .map_or("", |s| s.unit);
    match state.group_action() {
        // One short line: every frame's text is drawn by egui's costlier shader (`solid`).
        Ok(_) if state.actions_at_identity() => {
            ui.label(RichText::new("g = g^-1 = identity").small());
        }
        Ok(g) => {
            ui.label(RichText::new(format!("g: {}", action_text(&g, unit))).small());
            ui.label(RichText::new(format!("g^-1: {}", action_text(&g.inverse(), unit))).small());
            if state.group_action_is_exact() {
                ui.label(
                    RichText::new("exact: a symmetry here")
                        .small()
                        .color(PREDICTED_COLOR),
                );
            } else {
                ui.label(
                    RichText::new("approximation: the run may differ from g · cycle")
                        .small()
                        .color(ERROR_COLOR),
                );
            }
        }
        Err(e) => {
            ui.colored_label(ERROR_COLOR, e);
        }
    }
}

/// `scale a = …, offset b = …, time scale s = …, time shift τ = … s` (the offset once when
/// every coordinate has the same).
fn action_text(g: &Action, unit: &str) -> String {
    let unit = if unit.is_empty() || unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    };
    // `+ 0.0` turns the inverse's -0 into 0.
    let offset = match g.offset.split_first() {
        None => "none".to_string(),
        Some((first, rest)) if rest.iter().all(|b| b == first) => {
            format!("{:.4}{unit}", first + 0.0)
        }
        Some(_) => {
            let each: Vec<String> = g.offset.iter().map(|b| format!("{:.4}", b + 0.0)).collect();
            format!("({}){unit}", each.join(", "))
        }
    };
    format!(
        "scale a = {:.4}, offset b = {offset}, time scale s = {:.4}, time shift τ = {:.4} s",
        g.scale,
        g.time_scale,
        g.time_shift + 0.0
    )
}
