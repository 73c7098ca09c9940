//! The thesis's experiments in the app: the same runs as `moit reproduce`
//! (`moit_core::experiments`), each on a background thread, shown as moit's numbers beside
//! the thesis's with the experiment's representative trace as a phase plot.
//!
//! Each section runs on its own thread when asked for (its button, or "Run all"); the UI
//! polls for finished runs every frame and never waits. A run's result is kept until it is
//! run again.

use std::sync::mpsc::{self, Receiver, TryRecvError};

use eframe::egui::{self, Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use moit_core::experiments::{self, Experiment, SECTIONS};
use moit_core::sim::{RowKind, Trace};

const AGREE_COLOR: Color32 = Color32::from_rgb(120, 230, 140);
const DISAGREE_COLOR: Color32 = Color32::from_rgb(255, 110, 100);
/// One colour for every piece of a trace, so the legend has one entry.
const TRACE_COLOR: Color32 = Color32::from_rgb(110, 180, 255);
/// Most points the trace plot draws (every k-th row beyond that; jumps are kept).
const MAX_TRACE_POINTS: usize = 4000;

/// Where one section's experiment stands.
#[derive(Debug)]
pub enum ExperimentStatus {
    /// Not run in this session.
    NotRun,
    /// Running on a background thread.
    Running,
    /// Finished: the experiment, or why it could not run.
    Done(Result<Box<Experiment>, String>),
}

/// The experiments of every section of [`SECTIONS`], their runs and the window's state.
pub struct Experiments {
    /// Whether the window is open.
    pub open: bool,
    /// The section shown in the window (an index into [`SECTIONS`]).
    pub selected: usize,
    status: Vec<ExperimentStatus>,
    running: Vec<Option<Receiver<Result<Experiment, String>>>>,
}

impl Default for Experiments {
    fn default() -> Self {
        Self {
            open: false,
            selected: 0,
            status: SECTIONS.iter().map(|_| ExperimentStatus::NotRun).collect(),
            running: SECTIONS.iter().map(|_| None).collect(),
        }
    }
}

impl Experiments {
    /// The status of section `i` of [`SECTIONS`] (`None` past the end).
    pub fn status(&self, i: usize) -> Option<&ExperimentStatus> {
        self.status.get(i)
    }

    /// The index of `section` (`"6.5.1"`) in [`SECTIONS`].
    pub fn index(section: &str) -> Option<usize> {
        SECTIONS.iter().position(|s| *s == section)
    }

    /// Start section `i` on a background thread (nothing if it is running already or
    /// `i` is past the end).
    pub fn run(&mut self, i: usize) {
        let Some(&section) = SECTIONS.get(i) else {
            return;
        };
        if self.running[i].is_some() {
            return;
        }
        let (tx, rx) = mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name(format!("moit-experiment-{section}"))
            .spawn(move || {
                let result = experiments::run(section).map_err(|e| e.to_string());
                // The receiver may be gone (the app closed): nothing to report to then.
                let _ = tx.send(result);
            });
        match spawned {
            Ok(_) => {
                self.running[i] = Some(rx);
                self.status[i] = ExperimentStatus::Running;
            }
            Err(e) => {
                self.status[i] =
                    ExperimentStatus::Done(Err(format!("could not start a thread: {e}")))
            }
        }
    }

    /// Start every section that is not running.
    pub fn run_all(&mut self) {
        for i in 0..SECTIONS.len() {
            self.run(i);
        }
    }

    /// Collect finished runs; returns whether any finished.
    pub fn poll(&mut self) -> bool {
        let mut changed = false;
        for (slot, status) in self.running.iter_mut().zip(&mut self.status) {
            let Some(rx) = slot else { continue };
            let result = match rx.try_recv() {
                Ok(result) => result.map(Box::new),
                Err(TryRecvError::Empty) => continue,
                Err(TryRecvError::Disconnected) => Err("the experiment panicked".to_string()),
            };
            *slot = None;
            *status = ExperimentStatus::Done(result);
            changed = true;
        }
        changed
    }

    /// Whether any run is going.
    pub fn busy(&self) -> bool {
        self.running.iter().any(Option::is_some)
    }

    /// `(run, comparisons, disagreements)` over the finished experiments.
    pub fn tally(&self) -> (usize, usize, usize) {
        let done = self.status.iter().filter_map(|s| match s {
            ExperimentStatus::Done(Ok(e)) => Some(e),
            _ => None,
        });
        done.fold((0, 0, 0), |(n, rows, bad), e| {
            let disagree = e.rows.iter().filter(|r| !r.agrees).count();
            (n + 1, rows + e.rows.len(), bad + disagree)
        })
    }
}

/// The experiments window (when open).
pub(crate) fn window(ctx: &egui::Context, ex: &mut Experiments) {
    if !ex.open {
        return;
    }
    let mut open = ex.open;
    egui::Window::new("Thesis experiments")
        .open(&mut open)
        .default_size([760.0, 560.0])
        .vscroll(false)
        .show(ctx, |ui| contents(ui, ex));
    ex.open = open;
}

fn contents(ui: &mut egui::Ui, ex: &mut Experiments) {
    ui.label(
        "moit's numbers beside the thesis's (and the literature it cites): the runs \
         `moit reproduce` makes, here on background threads.",
    );
    ui.horizontal(|ui| {
        if ui.button("Run all").clicked() {
            ex.run_all();
        }
        let (n, rows, bad) = ex.tally();
        let running = (0..SECTIONS.len())
            .filter(|&i| matches!(ex.status(i), Some(ExperimentStatus::Running)))
            .count();
        ui.label(format!(
            "{n} of {} sections run ({rows} comparisons, {bad} disagreements){}",
            SECTIONS.len(),
            if running > 0 {
                format!("; {running} running")
            } else {
                String::new()
            }
        ));
    });
    ui.separator();
    egui::Panel::left("experiment sections")
        .resizable(false)
        .default_size(110.0)
        .show(ui, |ui| {
            for (i, section) in SECTIONS.iter().enumerate() {
                let mark = match ex.status(i) {
                    Some(ExperimentStatus::Running) => " …",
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
        });
    egui::CentralPanel::default().show(ui, |ui| details(ui, ex));
}

/// The selected section: its run button, its comparisons and its trace.
fn details(ui: &mut egui::Ui, ex: &mut Experiments) {
    let i = ex.selected.min(SECTIONS.len() - 1);
    let section = SECTIONS[i];
    ui.horizontal(|ui| {
        ui.heading(section);
        let running = matches!(ex.status(i), Some(ExperimentStatus::Running));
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
        Some(ExperimentStatus::Done(Err(e))) => {
            ui.colored_label(DISAGREE_COLOR, format!("could not run: {e}"));
        }
        Some(ExperimentStatus::Done(Ok(e))) => experiment(ui, e),
    });
}

fn experiment(ui: &mut egui::Ui, e: &Experiment) {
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
    if let Some((name, trace, x, y)) = &e.trace {
        ui.add_space(6.0);
        ui.label(format!("{name}: {y} against {x}"));
        let lines = trace_lines(trace, x, y);
        Plot::new(("experiment trace", e.section))
            .height(240.0)
            // The wheel scrolls the window's table, not the plot (drag pans, double-click
            // resets).
            .allow_scroll(false)
            .x_axis_label(x.as_str())
            .y_axis_label(y.as_str())
            .legend(Legend::default())
            .show(ui, |plot| {
                for points in lines {
                    plot.line(
                        Line::new(name.as_str(), PlotPoints::from(points)).color(TRACE_COLOR),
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

/// The trace's `(x, y)` columns (`"t"` is time), one line per piece between jumps,
/// thinned to about [`MAX_TRACE_POINTS`] in all.
fn trace_lines(trace: &Trace, x: &str, y: &str) -> Vec<Vec<[f64; 2]>> {
    // A column: `None` is time, `Some(i)` state component `i`.
    let column = |name: &str| -> Option<Option<usize>> {
        if name == "t" {
            Some(None)
        } else {
            trace.column(name).map(Some)
        }
    };
    let (Some(cx), Some(cy)) = (column(x), column(y)) else {
        return Vec::new();
    };
    let value = |row: &moit_core::sim::Row, c: Option<usize>| match c {
        None => row.t,
        Some(i) => row.x.get(i).copied().unwrap_or(f64::NAN),
    };
    let every = trace.rows.len().div_ceil(MAX_TRACE_POINTS).max(1);
    let mut lines: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
    let last = trace.rows.len().saturating_sub(1);
    for (k, row) in trace.rows.iter().enumerate() {
        if matches!(row.kind, RowKind::AfterJump(_)) {
            lines.push(Vec::new());
        }
        let keep =
            k % every == 0 || k == last || !matches!(row.kind, RowKind::Sample | RowKind::Start);
        if keep && let Some(line) = lines.last_mut() {
            line.push([value(row, cx), value(row, cy)]);
        }
    }
    lines.retain(|l| !l.is_empty());
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_section_runs_in_the_background_and_reports_its_rows() {
        let mut ex = Experiments::default();
        let i = Experiments::index("1.3.5").unwrap();
        assert!(matches!(ex.status(i), Some(ExperimentStatus::NotRun)));
        ex.run(i);
        assert!(ex.busy());
        let start = std::time::Instant::now();
        while ex.busy() {
            ex.poll();
            assert!(start.elapsed().as_secs() < 120, "1.3.5 did not finish");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let Some(ExperimentStatus::Done(Ok(e))) = ex.status(i) else {
            panic!("1.3.5 did not run: {:?}", ex.status(i));
        };
        assert_eq!(e.section, "1.3.5");
        // The rimless wheel's closed forms: all three comparisons agree.
        assert_eq!(e.rows.len(), 3);
        assert!(e.rows.iter().all(|r| r.agrees));
        assert_eq!(ex.tally(), (1, 3, 0));
        // Its trace plots as pieces between the spoke strikes.
        let (_, trace, x, y) = e.trace.as_ref().unwrap();
        let lines = trace_lines(trace, x, y);
        let strikes = trace
            .rows
            .iter()
            .filter(|r| matches!(r.kind, RowKind::AfterJump(_)))
            .count();
        assert!(strikes > 2);
        assert_eq!(lines.len(), strikes + 1);
        assert!(
            lines
                .iter()
                .flatten()
                .all(|p| p[0].is_finite() && p[1].is_finite())
        );
    }

    #[test]
    fn an_unknown_column_plots_nothing_and_time_is_a_column() {
        let e = experiments::run("1.3.5").unwrap();
        let (_, trace, _, y) = e.trace.as_ref().unwrap();
        assert!(trace_lines(trace, "no such column", y).is_empty());
        let lines = trace_lines(trace, "t", y);
        let times: Vec<f64> = lines.iter().flatten().map(|p| p[0]).collect();
        assert!(times.windows(2).all(|w| w[0] <= w[1]), "time runs forward");
    }

    #[test]
    fn a_long_trace_is_thinned_but_keeps_its_jumps() {
        let e = experiments::run("1.3.5").unwrap();
        let (_, mut trace, x, y) = e.trace.unwrap();
        // The wheel's trace five times over: longer than the plot draws.
        let one = trace.rows.clone();
        while trace.rows.len() < 5 * MAX_TRACE_POINTS {
            trace.rows.extend(one.iter().cloned());
        }
        let (fx, fy) = (trace.column(&x).unwrap(), trace.column(&y).unwrap());
        let jumps: Vec<[f64; 2]> = trace
            .rows
            .iter()
            .filter(|r| !matches!(r.kind, RowKind::Sample | RowKind::Start))
            .map(|r| [r.x[fx], r.x[fy]])
            .collect();
        assert!(!jumps.is_empty());
        let lines = trace_lines(&trace, &x, &y);
        let points: Vec<[f64; 2]> = lines.into_iter().flatten().collect();
        assert!(
            points.len() <= MAX_TRACE_POINTS + jumps.len() + 1,
            "{} points from {} rows",
            points.len(),
            trace.rows.len()
        );
        assert!(points.len() >= MAX_TRACE_POINTS / 2);
        // Every row before or after a jump is drawn.
        assert!(jumps.iter().all(|j| points.contains(j)));
    }
}
