//! The experiments window: run buttons and the tally, the running gait's basin, the
//! sections' list, and the selected section's comparisons and trace.

use eframe::egui::{self, Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use moit_core::experiments::SECTIONS;
use moit_core::scenario::Scenario;

use super::{BASIN_K, BasinStatus, ExperimentStatus, Experiments, Finished};

const AGREE_COLOR: Color32 = Color32::from_rgb(120, 230, 140);
const DISAGREE_COLOR: Color32 = Color32::from_rgb(255, 110, 100);
/// One colour for every piece of a trace, so the legend has one entry.
const TRACE_COLOR: Color32 = Color32::from_rgb(110, 180, 255);

/// The experiments window (when open).
pub(crate) fn show(
    ctx: &egui::Context,
    ex: &mut Experiments,
    scenario: &Scenario,
    report_path: &str,
) {
    if !ex.open {
        return;
    }
    let mut open = ex.open;
    egui::Window::new("Thesis experiments")
        .open(&mut open)
        .default_size([760.0, 560.0])
        .vscroll(false)
        .show(ctx, |ui| contents(ui, ex, scenario, report_path));
    ex.open = open;
}

fn contents(ui: &mut egui::Ui, ex: &mut Experiments, scenario: &Scenario, report_path: &str) {
    ui.label(
        "moit's numbers beside the thesis's (and the literature it cites): the runs \
         `moit reproduce` makes, here on background threads.",
    );
    toolbar(ui, ex, report_path);
    ui.horizontal_wrapped(|ui| basin_row(ui, ex, scenario));
    ui.separator();
    egui::Panel::left("experiment sections")
        .resizable(false)
        .default_size(110.0)
        .show(ui, |ui| section_list(ui, ex));
    egui::CentralPanel::default().show(ui, |ui| details(ui, ex));
}

/// "Run all", the tally (with what runs and waits), "Save report" and what it did.
fn toolbar(ui: &mut egui::Ui, ex: &mut Experiments, report_path: &str) {
    ui.horizontal(|ui| {
        if ui.button("Run all").clicked() {
            ex.run_all();
        }
        let count = |want: fn(&ExperimentStatus) -> bool| {
            (0..SECTIONS.len())
                .filter(|&i| ex.status(i).is_some_and(want))
                .count()
        };
        let running = count(|s| matches!(s, ExperimentStatus::Running));
        let queued = count(|s| matches!(s, ExperimentStatus::Queued));
        let mut line = ex.tally().to_string();
        if running + queued > 0 {
            line += &format!("; {running} running, {queued} waiting");
        }
        ui.label(line);
        if ui
            .button("Save report")
            .on_hover_text(format!(
                "the finished sections as Markdown to {report_path} (the top bar's Export to)"
            ))
            .clicked()
        {
            let _ = ex.save_report(report_path);
        }
        match &ex.saved {
            Some(Ok(msg)) => {
                ui.label(msg);
            }
            Some(Err(e)) => {
                ui.colored_label(DISAGREE_COLOR, e);
            }
            None => {}
        }
    });
}

/// The basin button and where the running gait's basin stands (marked stale once the
/// parameters moved on from those it was asked for).
fn basin_row(ui: &mut egui::Ui, ex: &mut Experiments, scenario: &Scenario) {
    let running = matches!(ex.basin(), BasinStatus::Running(_));
    if ui
        .add_enabled(!running, egui::Button::new("Basin of the running gait"))
        .on_hover_text(format!(
            "fig. 6.46's basin for the current parameters: the cycle's stance rate at \
             its section (q1_dot after heel strike for the walkers) times k, k from {} to \
             {} ({} starts), each run until back on the cycle (120 returns at most)",
            BASIN_K.0, BASIN_K.1, BASIN_K.2
        ))
        .clicked()
    {
        ex.run_basin(scenario);
    }
    let Some(asked) = ex.basin().scenario() else {
        return;
    };
    let name = format!("{} ({})", asked.title, asked.model.name());
    // The result belongs to the parameters it was asked for: say so once they moved.
    let stale = asked != scenario;
    let suffix = if stale {
        " (for earlier parameters: compute again)"
    } else {
        ""
    };
    match ex.basin() {
        BasinStatus::NotRun => {}
        BasinStatus::Running(_) => {
            ui.spinner();
            ui.label(format!("{name}: computing…{suffix}"));
        }
        BasinStatus::Done(_, Ok(Some((lo, hi, n)))) => {
            // A basin that reaches an end of the sampled range may go on beyond it;
            // one with fewer starts than grid points between its ends has gaps.
            let step = (BASIN_K.1 - BASIN_K.0) / (BASIN_K.2 - 1) as f64;
            let between = ((hi - lo) / step).round() as usize + 1;
            let mut notes = String::new();
            if *lo <= BASIN_K.0 || *hi >= BASIN_K.1 {
                notes += "; it reaches the sampled range's end";
            }
            if *n < between {
                notes += "; with gaps";
            }
            let text = format!(
                "{name}: back on the cycle for k from {lo:.2} to {hi:.2} ({n} of {} \
                 starts{notes}){suffix}",
                BASIN_K.2
            );
            if stale {
                ui.weak(text);
            } else {
                ui.label(text);
            }
        }
        BasinStatus::Done(_, Ok(None)) => {
            ui.colored_label(
                DISAGREE_COLOR,
                format!("{name}: no start returns to the cycle{suffix}"),
            );
        }
        BasinStatus::Done(_, Err(e)) => {
            ui.colored_label(DISAGREE_COLOR, format!("{name}: {e}{suffix}"));
        }
    }
}

/// The sections, each marked by how its run went; a click selects it.
fn section_list(ui: &mut egui::Ui, ex: &mut Experiments) {
    for (i, section) in SECTIONS.iter().enumerate() {
        let mark = match ex.status(i) {
            Some(ExperimentStatus::Running | ExperimentStatus::Queued) => " …",
            Some(ExperimentStatus::Done(Ok(e))) if e.rows.iter().all(|r| r.agrees) => " ok",
            Some(ExperimentStatus::Done(_)) => " no",
            _ => "",
        };
        if ui
            .selectable_label(ex.selected == i, format!("{section}{mark}"))
            .clicked()
        {
            ex.selected = i;
        }
    }
}

/// The selected section: its run button, its comparisons and its trace.
fn details(ui: &mut egui::Ui, ex: &mut Experiments) {
    let i = ex.selected.min(SECTIONS.len() - 1);
    let section = SECTIONS[i];
    ui.horizontal(|ui| {
        ui.heading(section);
        let running = matches!(
            ex.status(i),
            Some(ExperimentStatus::Running | ExperimentStatus::Queued)
        );
        let label = if matches!(ex.status(i), Some(ExperimentStatus::NotRun)) {
            format!("Run {section}")
        } else {
            format!("Run {section} again")
        };
        if ui.add_enabled(!running, egui::Button::new(label)).clicked() {
            ex.run(i);
        }
        if running {
            ui.spinner();
        }
    });
    egui::ScrollArea::vertical().show(ui, |ui| match ex.status(i) {
        Some(ExperimentStatus::NotRun) | None => {
            ui.label("Not run yet.");
        }
        Some(ExperimentStatus::Running) => {
            ui.label("Running…");
        }
        Some(ExperimentStatus::Queued) => {
            ui.label("Waiting for a free thread…");
        }
        Some(ExperimentStatus::Done(Err(e))) => {
            ui.colored_label(DISAGREE_COLOR, format!("could not run: {e}"));
        }
        Some(ExperimentStatus::Done(Ok(e))) => experiment(ui, e),
    });
}

fn experiment(ui: &mut egui::Ui, e: &Finished) {
    ui.label(RichText::new(e.claim).italics());
    ui.add_space(4.0);
    // Wrapped labels in a grid shrink to their narrowest: the columns get fixed shares of
    // the width instead (the quantity and moit's value are the long ones).
    let spacing = ui.spacing().item_spacing.x;
    let width = (ui.available_width() - 4.0 * spacing).max(200.0);
    let widths = [0.36, 0.32, 0.24, 0.08].map(|share| share * width);
    egui::Grid::new(("experiment rows", e.section))
        .striped(true)
        .num_columns(4)
        .show(ui, |ui| {
            for (w, title) in widths
                .iter()
                .zip(["quantity", "moit", "thesis / source", "agrees"])
            {
                cell(ui, *w, RichText::new(title).strong());
            }
            ui.end_row();
            for r in &e.rows {
                cell(ui, widths[0], r.quantity.as_str());
                cell(ui, widths[1], r.moit.as_str());
                cell(ui, widths[2], r.reference.as_str());
                let (color, text) = if r.agrees {
                    (AGREE_COLOR, "yes")
                } else {
                    (DISAGREE_COLOR, "no")
                };
                cell(ui, widths[3], RichText::new(text).color(color));
                ui.end_row();
            }
        });
    if let Some((name, _, x, y)) = &e.trace {
        ui.add_space(6.0);
        ui.label(format!("{name}: {y} against {x}"));
        Plot::new(("experiment trace", e.section))
            .height(240.0)
            // The wheel scrolls the window's table, not the plot (drag pans, double-click
            // resets).
            .allow_scroll(false)
            .x_axis_label(x.as_str())
            .y_axis_label(y.as_str())
            .legend(Legend::default())
            .show(ui, |plot| {
                for points in &e.lines {
                    plot.line(
                        Line::new(name.as_str(), PlotPoints::from(points.clone()))
                            .color(TRACE_COLOR),
                    );
                }
            });
    }
}

/// A grid cell `width` points wide whose text wraps inside it.
fn cell(ui: &mut egui::Ui, width: f32, text: impl Into<egui::WidgetText>) {
    ui.allocate_ui(egui::vec2(width, 0.0), |ui| {
        ui.set_width(width);
        ui.add(egui::Label::new(text).wrap());
    });
}
