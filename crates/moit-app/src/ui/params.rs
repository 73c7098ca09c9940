//! The side panel's parameter sliders, generic from the model's parameter table, in the
//! groups each parameter declares ([`ParamGroup`]: live controls, the CPG's, the body's,
//! the terrain's; the group actions have their own panel, [`super::group_panel`]), so a
//! new model's sliders need no edit here. A choice (`ParamSpec::choices`: a stance's
//! `region`, its `schedule`; the sway's mode) is a combo box of its names instead, and a
//! switch of the out-of-plane group (`unit = "on/off"`: `sway_comp`, `sway_clearance`)
//! a checkbox; the other switches have their own panels (the terrain editor's).

use eframe::egui::{self, ComboBox, RichText, Slider};
use moit_core::params::{ParamGroup, ParamSpec};

use crate::state::AppState;

fn param_label(key: &str, unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        key.to_string()
    } else {
        format!("{key} ({unit})")
    }
}

/// Every group that has parameters (but the actions), with its heading; a moved slider
/// sets its parameter.
pub(super) fn param_sliders(ui: &mut egui::Ui, state: &mut AppState) {
    let specs = state.scenario().params.specs();
    let mut change: Option<(&str, f64)> = None;
    for group in ParamGroup::ALL {
        if group == ParamGroup::Action {
            continue;
        }
        let members: Vec<&'static ParamSpec> = specs.iter().filter(|s| s.group == group).collect();
        if members.is_empty() {
            continue;
        }
        ui.separator();
        if group == ParamGroup::World {
            // Folded by default: ten rarely moved sliders would push the run's buttons
            // below a laptop screen; open while any of them is off its default.
            let moved = members.iter().any(|s| {
                state
                    .scenario()
                    .params
                    .try_get(s.key)
                    .is_ok_and(|v| v != s.default)
            });
            egui::CollapsingHeader::new(RichText::new(group.title()).strong())
                .id_salt("params-world")
                .default_open(moved)
                .show(ui, |ui| {
                    group_sliders(ui, state, group, &members, &mut change)
                });
        } else {
            ui.label(RichText::new(group.title()).strong());
            group_sliders(ui, state, group, &members, &mut change);
        }
    }
    if let Some((key, value)) = change {
        // The error (if any) is kept in the state and shown above.
        let _ = state.set_param(key, value);
    }
}

/// One group's sliders (switches and choices as such); a moved one into `change`.
fn group_sliders(
    ui: &mut egui::Ui,
    state: &AppState,
    group: ParamGroup,
    members: &[&'static ParamSpec],
    change: &mut Option<(&'static str, f64)>,
) {
    for spec in members {
        let switch = spec.unit == "on/off";
        if switch && group != ParamGroup::World {
            // A switch, shown by its own panel (the terrain editor's look-ahead).
            continue;
        }
        let Ok(value) = state.scenario().params.try_get(spec.key) else {
            continue;
        };
        let moved = if switch {
            checkbox(ui, spec, value)
        } else if spec.choices.is_empty() {
            slider(ui, spec, value)
        } else {
            choice(ui, spec, value)
        };
        if let Some(value) = moved {
            *change = Some((spec.key, value));
        }
    }
}

/// The hover text of a parameter: its doc, range and default, and whether it applies
/// live.
fn hover_text(spec: &ParamSpec) -> String {
    let default = spec
        .choice_name(spec.default)
        .map_or_else(|| spec.default.to_string(), str::to_string);
    format!(
        "{}\nrange {}, default {default}; {}",
        spec.doc,
        spec.range_text(),
        if spec.restarts {
            "changing it restarts the run"
        } else {
            "applies live, the run goes on"
        }
    )
}

/// A choice parameter (`ParamSpec::choices`: `region = proportional | geometric`) as a
/// combo box of its names; the new value (the name's index) when another was picked.
pub(super) fn choice(ui: &mut egui::Ui, spec: &ParamSpec, value: f64) -> Option<f64> {
    let current = spec.choice_name(value).unwrap_or("?");
    let mut picked = value;
    ui.horizontal(|ui| {
        ComboBox::from_label(spec.key)
            .selected_text(current)
            .show_ui(ui, |ui| {
                for (i, name) in spec.choices.iter().enumerate() {
                    ui.selectable_value(&mut picked, i as f64, *name);
                }
            })
            .response
            .on_hover_text(hover_text(spec));
        if !spec.restarts {
            ui.weak("live");
        }
    });
    (picked != value).then_some(picked)
}

/// A switch (`unit = "on/off"`: sway compensation, the 3-D clearance) as a checkbox;
/// the new value (0 or 1) when it was clicked.
pub(super) fn checkbox(ui: &mut egui::Ui, spec: &ParamSpec, value: f64) -> Option<f64> {
    let mut on = value != 0.0;
    ui.horizontal(|ui| {
        let response = ui
            .checkbox(&mut on, spec.key)
            .on_hover_text(hover_text(spec));
        if !spec.restarts {
            ui.weak("live");
        }
        response.changed().then_some(if on { 1.0 } else { 0.0 })
    })
    .inner
}

/// One parameter's slider (logarithmic over a range of 100 or more), with its doc, range
/// and default on hover and a "live" mark when it applies without a restart; the new
/// value when it was moved.
pub(super) fn slider(ui: &mut egui::Ui, spec: &ParamSpec, value: f64) -> Option<f64> {
    slider_labelled(ui, spec, value, param_label(spec.key, spec.unit))
}

/// [`slider`] with another label than the key and unit.
pub(super) fn slider_labelled(
    ui: &mut egui::Ui,
    spec: &ParamSpec,
    mut value: f64,
    label: String,
) -> Option<f64> {
    let log = spec.min > 0.0 && spec.max / spec.min >= 100.0;
    ui.horizontal(|ui| {
        let response = ui
            .add(
                Slider::new(&mut value, spec.min..=spec.max)
                    .text(label)
                    .logarithmic(log),
            )
            .on_hover_text(hover_text(spec));
        if !spec.restarts {
            ui.weak("live");
        }
        response.changed().then_some(value)
    })
    .inner
}
