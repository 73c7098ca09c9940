//! The top bar: the scenario file (load, save), the exports and the toggles of the
//! experiments and motion graph windows and of the world views.

use eframe::egui;

use crate::state::AppState;

/// The text fields the top bar edits.
pub(crate) struct Paths<'a> {
    pub(crate) scenario: &'a mut String,
    pub(crate) export: &'a mut String,
    /// Whether the thesis-experiments window is open (a toggle in the same bar).
    pub(crate) experiments_open: &'a mut bool,
    /// Whether the motion graph window is open.
    pub(crate) graph_open: &'a mut bool,
}

/// The top bar: scenario file (load, save), exports and the windows' toggles (`world_open`:
/// the world views); returns the path of a PNG
/// export when one was asked for.
pub(super) fn files_bar(
    ui: &mut egui::Ui,
    state: &mut AppState,
    paths: Paths<'_>,
    world_open: &mut bool,
) -> Option<String> {
    let mut png = None;
    ui.horizontal(|ui| {
        let label = ui.label("Scenario file");
        ui.add(
            egui::TextEdit::singleline(paths.scenario)
                .hint_text("path/to/scenario.toml")
                .desired_width(200.0),
        )
        .labelled_by(label.id);
        if ui.button("Load scenario…").clicked() {
            let _ = state.load(paths.scenario.as_str());
        }
        if ui.button("Save scenario").clicked() {
            let _ = state.save(paths.scenario.as_str());
        }
        ui.separator();
        let label = ui.label("Export to");
        ui.add(
            egui::TextEdit::singleline(paths.export)
                .hint_text("path/stem (.csv, -phase.png)")
                .desired_width(160.0),
        )
        .labelled_by(label.id);
        let stem = paths.export.trim().to_string();
        if ui
            .button("Export CSV")
            .on_hover_text(format!("the trace since the last restart to {stem}.csv"))
            .clicked()
        {
            let _ = state.export_csv(&format!("{stem}.csv"));
        }
        if ui
            .button("Export PNG")
            .on_hover_text(format!("the phase portrait to {stem}-phase.png"))
            .clicked()
        {
            if stem.is_empty() {
                state.set_error("could not export: no path given");
            } else {
                png = Some(format!("{stem}-phase.png"));
            }
        }
        ui.separator();
        ui.toggle_value(paths.experiments_open, "Experiments")
            .on_hover_text("the thesis's experiments, moit's numbers beside the thesis's");
        ui.toggle_value(paths.graph_open, "Motion graph")
            .on_hover_text(
                "the scenario's attractors, their domains and the graph between them (thesis 5.2)",
            );
        ui.toggle_value(world_open, "3-D world").on_hover_text(
            "the walker in the world beside the 2-D canvas: a 3-D view, top-down and frontal (thesis 8.2)",
        );
    });
    png
}
