//! The side panel: the scenario's title and messages, the model and scenario pickers
//! (with a stance's toggles, a walker's Stop and Walk), the terrain editor, the group
//! actions, the other parameter sliders, playback, push and pull, and the status.

use eframe::egui::{self, ComboBox, RichText, Slider};
use moit_core::models::ModelKind;
use moit_core::scenario::BUILTIN;

use super::palette::ERROR_COLOR;
use super::{group_panel, params, status, stop_walk, terrain_editor};
use crate::state::{AppState, PUSH_RANGE, SPEED_RANGE, TICK};

/// The side panel, section by section.
pub(super) fn controls(ui: &mut egui::Ui, state: &mut AppState) {
    header(ui, state);
    ui.separator();
    pickers(ui, state);
    stop_walk::stance_toggles(ui, state);
    // Near the top: the walker's main interaction stays in view above its many sliders.
    stop_walk::stop_walk(ui, state);
    terrain_editor::terrain_editor(ui, state);
    group_panel::group_panel(ui, state);
    params::param_sliders(ui, state);
    ui.separator();
    playback(ui, state);
    push_and_pull(ui, state);
    ui.separator();
    status::status(ui, state);
}

/// The title, the last error (with a button to dismiss it) and the last notice.
fn header(ui: &mut egui::Ui, state: &mut AppState) {
    ui.heading("moit");
    ui.label(RichText::new(&state.scenario().title).weak());
    if let Some(message) = state.error().map(str::to_owned) {
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(ERROR_COLOR, message);
        });
        if ui.small_button("Dismiss").clicked() {
            state.clear_error();
        }
    }
    if let Some(notice) = state.notice() {
        ui.label(RichText::new(notice).weak());
    }
}

/// The model and scenario pickers.
fn pickers(ui: &mut egui::Ui, state: &mut AppState) {
    let current = state.model_kind();
    let mut chosen = current;
    ComboBox::from_label("Model")
        .selected_text(current.name())
        .show_ui(ui, |ui| {
            for &kind in ModelKind::ALL {
                ui.selectable_value(&mut chosen, kind, kind.name())
                    .on_hover_text(kind.title());
            }
        });
    if chosen != current {
        state.set_model(chosen);
    }
    let source = state.source().to_string();
    let shown = if BUILTIN.iter().any(|(n, _)| *n == source) {
        source.clone()
    } else {
        format!("file: {}", state.scenario().name)
    };
    let mut picked: Option<&str> = None;
    ComboBox::from_label("Scenario")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            for (name, _) in BUILTIN {
                if ui.selectable_label(source == *name, *name).clicked() {
                    picked = Some(name);
                }
            }
        });
    if let Some(name) = picked {
        // A built-in scenario that fails to load is a bug in the core; the error shows.
        let _ = state.load(name);
    }
}

/// Reset, pause and step; the playback speed; whether to stop at `t_max`.
fn playback(ui: &mut egui::Ui, state: &mut AppState) {
    ui.horizontal(|ui| {
        if ui
            .button("Reset")
            .on_hover_text("restart from the initial state (R)")
            .clicked()
        {
            state.reset();
        }
        let label = if state.paused() { "Resume" } else { "Pause" };
        if ui
            .button(label)
            .on_hover_text("pause or resume (Space)")
            .clicked()
        {
            state.toggle_pause();
        }
        if ui
            .button("Step")
            .on_hover_text(format!("pause and advance {TICK:.4} s (S)"))
            .clicked()
        {
            state.step_once();
        }
    });
    ui.add(
        Slider::new(&mut state.speed, SPEED_RANGE)
            .text("Speed")
            .logarithmic(true)
            .suffix("×"),
    )
    .on_hover_text("simulated seconds per real second");
    let t_max = state.scenario().sim.t_max;
    ui.checkbox(
        &mut state.stop_at_t_max,
        format!("Stop at t_max = {t_max} s"),
    );
}

/// The push and pull buttons and the push size.
fn push_and_pull(ui: &mut egui::Ui, state: &mut AppState) {
    let can_push = state.can_push();
    let why_not = state
        .push_blocked()
        .unwrap_or("the run has ended or has no velocities");
    let v_name = state
        .model()
        .dof()
        .map(|d| state.state_name(d))
        .unwrap_or_default();
    ui.horizontal(|ui| {
        let push = ui
            .add_enabled(can_push, egui::Button::new("Push"))
            .on_hover_text(format!("add the push size to {v_name}, forward (P)"))
            .on_disabled_hover_text(why_not);
        if push.clicked() {
            let _ = state.push(1.0);
        }
        let pull = ui
            .add_enabled(can_push, egui::Button::new("Pull"))
            .on_hover_text("the same, backward (L)")
            .on_disabled_hover_text(why_not);
        if pull.clicked() {
            let _ = state.push(-1.0);
        }
    });
    ui.add(
        Slider::new(&mut state.push_size, PUSH_RANGE)
            .text("Push size")
            .logarithmic(true),
    )
    .on_hover_text(format!("velocity added to {v_name} by a push or pull"));
}
