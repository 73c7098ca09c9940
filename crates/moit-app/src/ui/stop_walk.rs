//! Walking and standing: the Stop and Walk buttons of a walker (thesis 7.3), which the
//! switcher performs at the next eligible event while the run goes on, and the stance's
//! toggles (speed action, fast convergence, CPG entrainment) on a stance model.

use eframe::egui;
use moit_core::models::ModelKind;
use moit_core::models::group::SPEED;
use moit_core::transition::{Primitive, Request};

use crate::state::AppState;

/// The Stop and Walk buttons and where the walker stands, for walkers: one row, so the
/// sliders below keep their place.
pub(super) fn stop_walk(ui: &mut egui::Ui, state: &mut AppState) {
    if !state.can_switch() {
        return;
    }
    ui.horizontal(|ui| {
        for (request, label, hover) in [
            (Request::Stop, "Stop", "stand at the next heel strike"),
            (
                Request::Go,
                "Walk",
                "walk again at the next mid-stance moving forward",
            ),
        ] {
            let blocked = state.request_blocked(request);
            let button = ui
                .add_enabled(blocked.is_none(), egui::Button::new(label))
                .on_hover_text(hover)
                .on_disabled_hover_text(format!("{hover}: {}", blocked.unwrap_or_default()));
            if button.clicked() {
                // A refusal is kept in the state and shown above.
                let _ = match request {
                    Request::Stop => state.request_stop(),
                    Request::Go => state.request_walk(),
                };
            }
        }
        ui.label(primitive_text(state)).on_hover_text(
            "thesis 7.3: Stop stands at the next heel strike (the stance primitive, its \
             speed action and fast convergence); Walk walks again at the next mid-stance, \
             after winding the wobble up to the gait's pace",
        );
    });
}

/// `walking`, `standing`, or the request waiting for its event (or for its time, a
/// scenario's planned one).
pub(super) fn primitive_text(state: &AppState) -> String {
    let (now, waiting) = (state.primitive(), state.waiting_since());
    let verb = match now {
        Primitive::Walk => "walking",
        Primitive::Stand => "standing",
    };
    match waiting {
        Some((r, after)) if after > state.time() => {
            format!("{verb}; {} planned after t = {after} s", r.name())
        }
        Some((Request::Stop, _)) if now == Primitive::Walk => {
            "stopping at the next heel strike".into()
        }
        Some((Request::Go, _)) if now == Primitive::Stand => "winding up to walk".into(),
        _ => verb.into(),
    }
}

/// The stance's toggles, for the stance models: the speed action (the group's `speed`),
/// fast convergence (the `schedule` choice) and CPG entrainment (the `stance-cpg` model,
/// by its scenario).
pub(super) fn stance_toggles(ui: &mut egui::Ui, state: &mut AppState) {
    let kind = state.model_kind();
    if !matches!(kind, ModelKind::Stance | ModelKind::StanceCpg) {
        return;
    }
    let params = &state.scenario().params;
    let speed = params.try_get(SPEED).unwrap_or(1.0);
    let schedule = params.try_get("schedule").ok();
    let fast = schedule == Some(1.0);
    let eps = params.try_get("eps_speed").unwrap_or(1.6);
    let mut change: Option<Vec<(&'static str, f64)>> = None;
    ui.horizontal_wrapped(|ui| {
        let mut on = speed != 1.0;
        let toggle = ui
            .add_enabled(!fast, egui::Checkbox::new(&mut on, "speed action"))
            .on_hover_text(format!(
                "the group's speed action: {} (fig. 7.5, 7.9: stretches the basin along q_dot)",
                if on { "back to 1" } else { "eps = eps_speed" }
            ))
            .on_disabled_hover_text("fast convergence applies eps_speed on the outward quarters");
        if toggle.changed() {
            change = Some(vec![(SPEED, if on { eps } else { 1.0 })]);
        }
        let mut on = fast;
        let toggle = ui
            .add_enabled(
                schedule.is_some(),
                egui::Checkbox::new(&mut on, "fast convergence"),
            )
            .on_hover_text("schedule = fast (fig. 7.7, 7.10): eps_speed outward, eps_energy inward")
            .on_disabled_hover_text("the entrained stance has no schedule: pick `stance`");
        if toggle.changed() {
            // The schedule applies its actions itself: the group's speed goes back to 1.
            change = Some(vec![(SPEED, 1.0), ("schedule", if on { 1.0 } else { 0.0 })]);
        }
        let mut on = kind == ModelKind::StanceCpg;
        if ui
            .checkbox(&mut on, "CPG entrainment")
            .on_hover_text("entrained by a Matsuoka CPG (7.2.1): the stance-entrained scenario")
            .changed()
        {
            // A built-in scenario that fails to load is a bug in the core; the error shows.
            let _ = state.load(if on { "stance-entrained" } else { "stance" });
        }
    });
    if let Some(changes) = change {
        // The error (if any) is kept in the state and shown above.
        let _ = state.set_params(&changes);
    }
}
