//! The Motion graph window: the axes, the map and the samples; Compute, its progress and
//! Cancel; the run's node and "Switch to"; the nodes' table; the cell map beside the
//! node-link drawing.

use eframe::egui::{self, Color32, RichText};

use super::{GraphExplorer, GraphResult, MAX_SAMPLES, draw};
use crate::state::AppState;

const ERROR_COLOR: Color32 = Color32::from_rgb(255, 110, 100);
/// Most cells per axis the controls offer.
const MAX_N: usize = 500;

/// The window (when open). The finished computation is collected by the caller's
/// [`GraphExplorer::poll`] each frame.
pub(crate) fn show(ctx: &egui::Context, g: &mut GraphExplorer, state: &mut AppState) {
    if !g.open {
        return;
    }
    g.follow(state.scenario(), state.model(), state.sim().state());
    if std::mem::take(&mut g.compute_on_open) {
        g.compute(state.scenario(), state.model());
    }
    let mut open = g.open;
    egui::Window::new("Motion graph")
        .open(&mut open)
        .default_size([860.0, 720.0])
        .show(ctx, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| contents(ui, g, state));
        });
    g.open = open;
}

fn contents(ui: &mut egui::Ui, g: &mut GraphExplorer, state: &mut AppState) {
    ui.label(
        "The attractors of the current scenario and their domains by cell mapping \
         (thesis 5.2): each node an attractor or an ending, each edge two domains that \
         share a border. Click a cell to start a run there, a node to jump to its \
         attractor.",
    );
    let names: Vec<String> = (0..state.model().dim())
        .map(|i| state.model().state_name(i).into_owned())
        .collect();
    axes_controls(ui, g, &names);
    map_row(ui, g, state.model().cycle_spec().is_some());
    compute_row(ui, g, state);
    if let Some(m) = g.message() {
        ui.colored_label(ERROR_COLOR, m);
    }
    let GraphExplorer {
        result,
        texture,
        action,
        ..
    } = g;
    let Some(result) = result.as_ref() else {
        return;
    };
    ui.separator();
    summary(ui, result, state);
    if let Some(done) = run_row(ui, result, state) {
        *action = Some(done);
    }
    match action {
        Some(Ok(text)) => {
            ui.label(text.as_str());
        }
        Some(Err(e)) => {
            ui.colored_label(ERROR_COLOR, e.as_str());
        }
        None => {}
    }
    // Both pictures in a default-sized window without scrolling.
    let size = ((ui.available_width() - 24.0) / 2.0).clamp(160.0, 360.0);
    let run = result.run_point(state);
    let current = result.current_node(state);
    // The table first: it is short, and stays in view above the pictures.
    let listed = node_list(ui, result, current);
    let mut clicked_cell = None;
    let mut clicked_node = None;
    ui.add_space(6.0);
    ui.horizontal_top(|ui| {
        clicked_cell = draw::cell_map(ui, texture, result, run.as_deref(), size);
        ui.add_space(12.0);
        clicked_node = draw::node_link(ui, result, current, size);
    });
    if let Some(node) = listed.or(clicked_node) {
        let done = result.jump_to_node(state, node);
        *action = Some(outcome(state, done));
    }
    if let Some(point) = clicked_cell {
        let done = result.start_at(state, &point);
        *action = Some(outcome(state, done));
    }
}

/// The message of an action: the state's notice when it worked, else the error.
fn outcome(state: &AppState, result: Result<(), String>) -> Result<String, String> {
    result.map(|()| state.notice().unwrap_or("done").to_string())
}

/// A row per axis: state key, lo, hi, cells; remove the second, or add one.
fn axes_controls(ui: &mut egui::Ui, g: &mut GraphExplorer, names: &[String]) {
    let mut remove = None;
    let count = g.settings.axes.len();
    for (k, axis) in g.settings.axes.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            ui.label(format!("Axis {}", k + 1));
            egui::ComboBox::from_id_salt(("motion graph axis", k))
                .selected_text(axis.key.as_str())
                .show_ui(ui, |ui| {
                    for name in names {
                        ui.selectable_value(&mut axis.key, name.clone(), name.as_str());
                    }
                });
            ui.label("lo");
            ui.add(egui::DragValue::new(&mut axis.lo).speed(0.01));
            ui.label("hi");
            ui.add(egui::DragValue::new(&mut axis.hi).speed(0.01));
            ui.label("cells");
            ui.add(egui::DragValue::new(&mut axis.n).range(2..=MAX_N));
            if count > 1 && ui.small_button("remove").clicked() {
                remove = Some(k);
            }
        });
    }
    if let Some(k) = remove {
        g.settings.axes.remove(k);
    }
    if g.settings.axes.len() < 2 {
        let next = names
            .iter()
            .find(|n| !g.settings.axes.iter().any(|a| &a.key == *n));
        if let Some(key) = next
            && ui.button("Add an axis").clicked()
        {
            let n = g.settings.axes.first().map_or(40, |a| a.n);
            g.settings.axes.push(super::AxisSetting {
                key: key.clone(),
                lo: -1.0,
                hi: 1.0,
                n,
            });
        }
    }
}

/// The map (`section` or `time:T`) and the samples per axis and cell.
fn map_row(ui: &mut egui::Ui, g: &mut GraphExplorer, has_section: bool) {
    ui.horizontal(|ui| {
        let label = ui.label("Map");
        ui.add(egui::TextEdit::singleline(&mut g.settings.map).desired_width(80.0))
            .labelled_by(label.id)
            .on_hover_text("`section` (the model's Poincaré section) or `time:T` (the flow for T s)");
        if has_section && ui.small_button("section").clicked() {
            g.settings.map = "section".into();
        }
        if ui.small_button("time:1").clicked() {
            g.settings.map = "time:1".into();
        }
        ui.separator();
        ui.label("Samples");
        ui.add(egui::DragValue::new(&mut g.settings.samples).range(1..=MAX_SAMPLES))
            .on_hover_text("per axis and cell: 1 is the simple cell mapping, 2-3 the generalised one (boundary cells)");
    });
}

/// Compute (or Cancel with the progress while it runs).
fn compute_row(ui: &mut egui::Ui, g: &mut GraphExplorer, state: &AppState) {
    ui.horizontal(|ui| {
        if let Some(p) = g.progress() {
            if ui.button("Cancel").clicked() {
                g.cancel();
            }
            let (fraction, text) = match (p.total, p.building) {
                (0, _) => (0.0, "preparing the map…".to_string()),
                (_, true) => (1.0, "labelling the attractors…".to_string()),
                (t, false) => (p.done as f32 / t as f32, format!("{} of {t} cells", p.done)),
            };
            ui.add(
                egui::ProgressBar::new(fraction)
                    .text(text)
                    .desired_width(320.0),
            );
        } else if ui.button("Compute").clicked() {
            g.compute(state.scenario(), state.model());
        }
    });
}

/// `4 nodes, 4 edges (400 cells, simple cell mapping, 0.3 s)`, and whose parameters.
fn summary(ui: &mut egui::Ui, result: &GraphResult, state: &AppState) {
    let map = &result.map;
    let method = if map.samples > 1 {
        format!(
            "generalised, {0}^{1} samples a cell",
            map.samples,
            map.grid.dim()
        )
    } else {
        "simple cell mapping".into()
    };
    ui.label(
        RichText::new(format!(
            "{} nodes, {} edges ({} cells, {method}, {:.1} s)",
            map.nodes.len(),
            map.edges.len(),
            map.cells.len(),
            result.seconds
        ))
        .strong(),
    );
    if result.scenario != *state.scenario() {
        ui.label("(computed for earlier parameters: compute again)");
    }
    if let Some(note) = &result.note {
        ui.label(format!("Note: {note}"));
    }
}

/// The run's node and the "Switch to" menu of its neighbours; returns what a switch did.
fn run_row(
    ui: &mut egui::Ui,
    result: &GraphResult,
    state: &mut AppState,
) -> Option<Result<String, String>> {
    if let Err(e) = result.fits(state) {
        ui.colored_label(ERROR_COLOR, e);
        return None;
    }
    let current = result.current_node(state);
    let mut chosen = None;
    ui.horizontal(|ui| {
        let text = match current.and_then(|c| result.map.nodes.get(c)) {
            Some(n) => n.label.clone(),
            None if result.run_point(state).is_none() => "— (not on the section yet)".into(),
            None => "— (outside the box)".into(),
        };
        ui.label(format!("Current node: {text}"));
        let targets = current
            .map(|c| result.switch_targets(c, state))
            .unwrap_or_default();
        ui.add_enabled_ui(!targets.is_empty(), |ui| {
            ui.menu_button("Switch to", |ui| {
                for t in &targets {
                    if ui.button(format!("{}: {}", t.label, t.how)).clicked() {
                        chosen = Some(t.clone());
                        ui.close();
                    }
                }
            })
            .response
            .on_disabled_hover_text(
                "the run's node has no neighbours (or the run is outside the box)",
            );
        });
    });
    let target = chosen?;
    let done = result.switch_to(state, &target);
    Some(outcome(state, done))
}

/// The nodes, one row each (click: jump to its attractor); returns the node clicked.
fn node_list(ui: &mut egui::Ui, result: &GraphResult, current: Option<usize>) -> Option<usize> {
    let mut clicked = None;
    ui.add_space(6.0);
    egui::Grid::new("motion graph nodes")
        .striped(true)
        .show(ui, |ui| {
            for head in ["node", "kind", "cells", "period", "borders"] {
                ui.label(RichText::new(head).strong());
            }
            ui.end_row();
            for (i, n) in result.map.nodes.iter().enumerate() {
                ui.horizontal(|ui| {
                    let (rect, _) =
                        ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
                    ui.painter()
                        .rect_filled(rect, 2.0, draw::node_color(&result.map, i));
                    if ui
                        .selectable_label(current == Some(i), n.label.as_str())
                        .clicked()
                    {
                        clicked = Some(i);
                    }
                });
                ui.label(n.kind.name());
                ui.label(n.cells.to_string());
                ui.label(match n.period_s {
                    Some(t) => format!("{} ({t:.3} s)", n.cell_period),
                    None => n.cell_period.to_string(),
                });
                // With the shared faces: a bare label would read as another node's row.
                let near: Vec<String> = result
                    .graph
                    .neighbours(i)
                    .into_iter()
                    .filter_map(|m| {
                        let faces = result.graph.edge(i, m).map_or(0, |e| e.shared_faces);
                        let label = &result.map.nodes.get(m)?.label;
                        let s = if faces == 1 { "" } else { "s" };
                        Some(format!("{label} ({faces} face{s})"))
                    })
                    .collect();
                ui.label(near.join(", "));
                ui.end_row();
            }
        });
    clicked
}
