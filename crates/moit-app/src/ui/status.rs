//! The side panel's status: the status line, the readout (time, energy, events, mode,
//! and foot actuation's energy per step when the model reports it; a fish's speed,
//! curvature, heading and distance swum), the world tracker's friction warning and the keys.

use eframe::egui::{self, RichText};

use super::palette::{EVENT_COLORS, NOW_COLOR};
use crate::state::{AppState, RunStatus, SwimReadout};

/// The status line (coloured once the run ended or converged), the readout and the keys.
pub(super) fn status(ui: &mut egui::Ui, state: &AppState) {
    let status = format!("Status: {}", state.status_text());
    let status = match state.status() {
        RunStatus::Ended => RichText::new(status).color(NOW_COLOR),
        _ if state.converged() => RichText::new(status).color(EVENT_COLORS[1]),
        _ => RichText::new(status),
    };
    ui.add(egui::Label::new(status).wrap());
    if let Some(warning) = state.friction_warning() {
        ui.add(
            egui::Label::new(RichText::new(format!("Friction: {warning}")).color(NOW_COLOR)).wrap(),
        );
    }
    readout(ui, state);
    ui.weak("keys: R reset, Space pause, S step, P push, L pull");
    if state.fish().is_some() {
        ui.weak(format!("steer: {}", super::swim::KEYS_HINT));
    }
}

/// Time, energy, the event count and the mode.
fn readout(ui: &mut egui::Ui, state: &AppState) {
    egui::Grid::new("readout").num_columns(2).show(ui, |ui| {
        ui.label("Time");
        ui.monospace(format!("{:.3} s", state.time()));
        ui.end_row();
        ui.label("Energy");
        match state.energy() {
            Some(e) => ui.monospace(format!("{e:.6} {}", state.energy_unit())),
            None => ui.weak("n/a"),
        };
        ui.end_row();
        ui.label("Events");
        ui.monospace(state.event_count().to_string());
        ui.end_row();
        ui.label("Mode");
        let mode = state.model().mode_name(state.sim().mode()).into_owned();
        ui.monospace(mode);
        ui.end_row();
        if let Some(r) = state.swim_readout() {
            swim_rows(ui, &r);
        }
        if let Some(step) = state.step_energy() {
            ui.label("Foot ΔE").on_hover_text(
                "energy foot actuation injected at the last heel strike (thesis eq. 8.1; an impulse, not physics)",
            );
            let mean = state
                .mean_step_energy()
                .map(|(n, m)| format!(", mean {m:+.5} J over {n} steps"))
                .unwrap_or_default();
            ui.monospace(format!("{:+.5} J at t = {:.2} s{mean}", step.delta, step.t));
            ui.end_row();
        }
    });
}

/// A fish's speed, curvature, heading and distance swum (the core's `speed_and_curvature`
/// and state; the distance the head's path summed).
fn swim_rows(ui: &mut egui::Ui, r: &SwimReadout) {
    ui.label("Swim speed v")
        .on_hover_text("v = c_v Σ q_i_dot² in the kinematic world (thesis 8.4.1)");
    ui.monospace(format!("{:.4} m/s", r.speed));
    ui.end_row();
    ui.label("Curvature κ")
        .on_hover_text("κ = c_kappa Σ q_i in the kinematic world: dψ/dt = v κ");
    ui.monospace(format!("{:+.4} 1/m", r.curvature));
    ui.end_row();
    ui.label("Heading ψ");
    ui.monospace(format!("{:+.1}°", r.heading.to_degrees()));
    ui.end_row();
    ui.label("Swum");
    ui.monospace(format!("{:.3} m", r.distance));
    ui.end_row();
}
