//! The terrain editor: the slope segments of a model that walks a terrain, a preset
//! picker, and the look-ahead offset controller on or off. Every edit restarts the run
//! on the new terrain (the core validates it; a bad value shows its message and the run
//! goes on unchanged).

use eframe::egui::{self, DragValue, RichText};
use moit_core::terrain::{Segment, Terrain};

use crate::state::AppState;

/// Largest slope magnitude the editor offers (rad; the core's limit is π/4, open).
const SLOPE_LIMIT: f64 = 0.78;

/// The editor; nothing when the model walks no terrain.
pub(super) fn terrain_editor(ui: &mut egui::Ui, state: &mut AppState) {
    let Some(terrain) = state.terrain().cloned() else {
        return;
    };
    ui.separator();
    ui.label(RichText::new("Terrain").strong())
        .on_hover_text("slope segments in walking order; > 0 is downhill");
    let mut segments = terrain.segments.clone();
    let mut changed = segment_grid(ui, &mut segments);
    changed |= add_and_presets(ui, &mut segments);
    if changed {
        // The error (if any) is kept in the state and shown at the top.
        let _ = state.set_terrain(segments);
    }
    switches(ui, state);
}

/// The segments' lengths and slopes, each with a button to remove it (all but the last
/// one); whether any changed.
fn segment_grid(ui: &mut egui::Ui, segments: &mut Vec<Segment>) -> bool {
    let mut changed = false;
    egui::Grid::new("terrain-segments")
        .num_columns(4)
        .striped(true)
        .show(ui, |ui| {
            ui.weak("#");
            ui.weak("length (m)");
            ui.weak("slope (rad)");
            ui.end_row();
            let mut remove = None;
            let many = segments.len() > 1;
            for (i, seg) in segments.iter_mut().enumerate() {
                ui.label(i.to_string());
                changed |= ui
                    .add(
                        DragValue::new(&mut seg.length)
                            .range(0.1..=100.0)
                            .speed(0.05),
                    )
                    .on_hover_text(format!("segment {i}: length along the surface"))
                    .changed();
                changed |= ui
                    .add(
                        DragValue::new(&mut seg.slope)
                            .range(-SLOPE_LIMIT..=SLOPE_LIMIT)
                            .speed(0.002)
                            .fixed_decimals(3),
                    )
                    .on_hover_text(format!("segment {i}: slope, > 0 downhill"))
                    .changed();
                if ui
                    .add_enabled(many, egui::Button::new("-").small())
                    .on_hover_text(format!("remove segment {i}"))
                    .clicked()
                {
                    remove = Some(i);
                }
                ui.end_row();
            }
            if let Some(i) = remove {
                segments.remove(i);
                changed = true;
            }
        });
    changed
}

/// "Add segment" (a copy of the last) and the preset picker; whether either changed
/// the segments.
fn add_and_presets(ui: &mut egui::Ui, segments: &mut Vec<Segment>) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        if ui
            .button("Add segment")
            .on_hover_text("a copy of the last segment at the end")
            .clicked()
        {
            let last = segments.last().copied().unwrap_or(Segment {
                length: 2.0,
                slope: 0.0,
            });
            segments.push(last);
            changed = true;
        }
        let mut preset: Option<Terrain> = None;
        egui::ComboBox::from_id_salt("terrain-preset")
            .selected_text("Preset")
            .show_ui(ui, |ui| {
                for (name, t) in Terrain::presets() {
                    if ui.selectable_label(false, name).clicked() {
                        preset = Some(t);
                    }
                }
            });
        if let Some(t) = preset {
            *segments = t.segments;
            changed = true;
        }
    });
    changed
}

/// The look-ahead and capture controllers on or off, for models that have them.
fn switches(ui: &mut egui::Ui, state: &mut AppState) {
    if let Ok(on) = state.scenario().params.try_get("look_ahead") {
        let mut look = on >= 0.5;
        if ui
            .checkbox(&mut look, "Look-ahead offset controller")
            .on_hover_text(
                "at each heel strike, offset = gait_slope - slope of the step starting \
                 (thesis 6.4.2); off: the entrained walker alone",
            )
            .changed()
        {
            let _ = state.set_param("look_ahead", if look { 1.0 } else { 0.0 });
        }
    }
    if let Ok(on) = state.scenario().params.try_get("capture") {
        let mut capture = on >= 0.5;
        if ui
            .checkbox(&mut capture, "Capture controller")
            .on_hover_text(
                "with the look-ahead on: offset from the post-strike state,                  q1 - gait's q1 + capture_rate_gain (q1_dot - gait's), so the walker                  also crosses changes towards steeper (thesis 6.4.2)",
            )
            .changed()
        {
            let _ = state.set_param("capture", if capture { 1.0 } else { 0.0 });
        }
    }
}
