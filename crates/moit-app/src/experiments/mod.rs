//! The thesis's experiments in the app: the same runs as `moit reproduce`
//! (`moit_core::experiments`), each on a background thread, shown as moit's numbers beside
//! the thesis's with the experiment's representative trace as a phase plot.
//!
//! A section runs on a thread of its own when asked for (its button, or "Run all"), at
//! most [`Experiments::max_threads`] at a time (one core is left to the UI and the running
//! model); the others wait in a queue. The UI polls for finished runs every frame and
//! never waits. A run's result is kept until it is run again.
//!
//! The window is in `window.rs`; the running gait's basin is computed in `basin.rs`.

mod basin;
pub(crate) mod window;

use std::collections::VecDeque;
use std::sync::mpsc::{self, Receiver, TryRecvError};

use moit_core::experiments::{self, Experiment, SECTIONS};
use moit_core::scenario::Scenario;
use moit_core::sim::Trace;

use self::basin::BasinJob;
pub use self::basin::{BASIN_K, BasinStatus};
use crate::series::{Sample, pieces, samples_of};

/// Where one section's experiment stands.
#[derive(Debug)]
pub enum ExperimentStatus {
    /// Not run in this session.
    NotRun,
    /// Waiting for a thread (others are running).
    Queued,
    /// Running on a background thread.
    Running,
    /// Finished: the experiment, or why it could not run.
    Done(Result<Box<Finished>, String>),
}

/// A finished experiment with its trace's plot lines, split and thinned once on the
/// worker thread (not every frame the section is shown). Derefs to the [`Experiment`].
#[derive(Debug)]
pub struct Finished {
    /// The experiment as the core returned it.
    pub experiment: Experiment,
    /// The trace's `(x, y)` lines, one per piece between jumps ([`trace_lines`]).
    pub lines: Vec<Vec<[f64; 2]>>,
}

impl Finished {
    fn new(experiment: Experiment) -> Self {
        let lines = experiment
            .trace
            .as_ref()
            .map(|(_, trace, x, y)| trace_lines(trace, x, y))
            .unwrap_or_default();
        Self { experiment, lines }
    }
}

impl std::ops::Deref for Finished {
    type Target = Experiment;
    fn deref(&self) -> &Experiment {
        &self.experiment
    }
}

/// The experiments of every section of [`SECTIONS`], their runs and the window's state.
pub struct Experiments {
    /// Whether the window is open.
    pub open: bool,
    /// The section shown in the window (an index into [`SECTIONS`]).
    pub selected: usize,
    status: Vec<ExperimentStatus>,
    running: Vec<Option<Receiver<Result<Finished, String>>>>,
    queue: VecDeque<usize>,
    max_threads: usize,
    basin: BasinJob,
    /// What the last "Save report" did: the path written, or why not.
    saved: Option<Result<String, String>>,
}

impl Default for Experiments {
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self {
            open: false,
            selected: 0,
            status: SECTIONS.iter().map(|_| ExperimentStatus::NotRun).collect(),
            running: SECTIONS.iter().map(|_| None).collect(),
            queue: VecDeque::new(),
            max_threads: cores.saturating_sub(1).max(1),
            basin: BasinJob::new(),
            saved: None,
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

    /// Most sections running at once: the cores less one, at least one.
    pub fn max_threads(&self) -> usize {
        self.max_threads
    }

    /// Run section `i` on a background thread, now or when a thread is free (nothing if
    /// it is running or queued already, or `i` is past the end).
    pub fn run(&mut self, i: usize) {
        if i >= SECTIONS.len()
            || matches!(
                self.status[i],
                ExperimentStatus::Running | ExperimentStatus::Queued
            )
        {
            return;
        }
        if self.running.iter().flatten().count() >= self.max_threads {
            self.status[i] = ExperimentStatus::Queued;
            self.queue.push_back(i);
        } else {
            self.spawn(i);
        }
    }

    fn spawn(&mut self, i: usize) {
        let section = SECTIONS[i];
        let (tx, rx) = mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name(format!("moit-experiment-{section}"))
            .spawn(move || {
                let result = experiments::run(section)
                    .map(Finished::new)
                    .map_err(|e| e.to_string());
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

    /// The finished sections as a Markdown report, in section order (the layout of
    /// `moit reproduce`'s `report.md`, without its trace files); `None` before any has
    /// finished.
    pub fn report(&self) -> Option<String> {
        let mut md = String::from(experiments::REPORT_HEADER);
        let mut any = false;
        for (section, status) in SECTIONS.iter().zip(&self.status) {
            match status {
                ExperimentStatus::Done(Ok(e)) => md.push_str(&e.markdown()),
                ExperimentStatus::Done(Err(e)) => {
                    md.push_str(&format!("\n## {section} — could not run\n\n{e}\n"))
                }
                _ => continue,
            }
            any = true;
        }
        any.then_some(md)
    }

    /// Write [`Self::report`] to `path`; the outcome is shown in the window and returned.
    pub fn save_report(&mut self, path: &str) -> Result<String, String> {
        let result = match self.report() {
            None => Err("no experiment has finished yet: nothing to save".to_string()),
            Some(md) => std::fs::write(path, md)
                .map(|()| format!("saved the report to {path}"))
                .map_err(|e| format!("could not save the report to {path}: {e}")),
        };
        self.saved = Some(result.clone());
        result
    }

    /// Where the running scenario's basin stands.
    pub fn basin(&self) -> &BasinStatus {
        self.basin.status()
    }

    /// Compute the basin of `scenario`'s gait over its stance rate ([`BASIN_K`]) on a
    /// background thread (nothing while one is being computed). A model without a stable
    /// cycle (or without a rate to scale) gets the reason instead.
    pub fn run_basin(&mut self, scenario: &Scenario) {
        self.basin.run(scenario);
    }

    /// Run every section that is not running or queued.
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
        changed |= self.basin.poll();
        while self.running.iter().flatten().count() < self.max_threads {
            let Some(i) = self.queue.pop_front() else {
                break;
            };
            self.spawn(i);
        }
        changed
    }

    /// Whether any section (or the basin) is running or queued.
    pub fn busy(&self) -> bool {
        self.running.iter().any(Option::is_some) || !self.queue.is_empty() || self.basin.busy()
    }

    /// What the finished sections say.
    pub fn tally(&self) -> Tally {
        let mut t = Tally::default();
        for s in &self.status {
            match s {
                ExperimentStatus::Done(Ok(e)) => {
                    t.run += 1;
                    t.comparisons += e.rows.len();
                    t.disagreements += e.rows.iter().filter(|r| !r.agrees).count();
                }
                ExperimentStatus::Done(Err(_)) => {
                    t.run += 1;
                    t.failed += 1;
                }
                _ => {}
            }
        }
        t
    }
}

/// Counts over the finished sections ([`Experiments::tally`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Sections finished (whether or not they could run).
    pub run: usize,
    /// Comparisons in the sections that ran.
    pub comparisons: usize,
    /// Comparisons that disagree.
    pub disagreements: usize,
    /// Sections that could not run (an error instead of comparisons).
    pub failed: usize,
}

impl std::fmt::Display for Tally {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} sections run ({} comparisons, {} disagreements",
            self.run,
            SECTIONS.len(),
            self.comparisons,
            self.disagreements
        )?;
        if self.failed > 0 {
            write!(f, "; {} could not run", self.failed)?;
        }
        write!(f, ")")
    }
}

/// The trace's `(x, y)` columns (`"t"` is time), one line per piece between jumps,
/// thinned as the app's other plots are ([`pieces`]); empty when a column is unknown.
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
    let value = |s: &Sample, c: Option<usize>| match c {
        None => Some(s.t),
        Some(i) => s.x.get(i).copied(),
    };
    let samples = samples_of(trace.clone());
    pieces(samples.iter(), |s| Some([value(s, cx)?, value(s, cy)?]))
        .into_iter()
        .map(|line| line.into_iter().map(|(_, p)| p).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::MAX_PLOT_POINTS;
    use moit_core::sim::RowKind;

    /// Poll `ex` until nothing runs or waits (two minutes at most).
    fn finish(ex: &mut Experiments) {
        let start = std::time::Instant::now();
        while ex.busy() {
            ex.poll();
            assert!(start.elapsed().as_secs() < 120, "the runs did not finish");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }

    #[test]
    fn a_section_runs_in_the_background_and_reports_its_rows() {
        let mut ex = Experiments::default();
        let i = Experiments::index("1.3.5").unwrap();
        assert!(matches!(ex.status(i), Some(ExperimentStatus::NotRun)));
        ex.run(i);
        // `run` returns at once: the result is collected by a later `poll`.
        assert!(ex.busy());
        assert!(matches!(ex.status(i), Some(ExperimentStatus::Running)));
        finish(&mut ex);
        let Some(ExperimentStatus::Done(Ok(e))) = ex.status(i) else {
            panic!("1.3.5 did not run: {:?}", ex.status(i));
        };
        assert_eq!(e.section, "1.3.5");
        // The rimless wheel's closed forms: all three comparisons agree.
        assert_eq!(e.rows.len(), 3);
        assert!(e.rows.iter().all(|r| r.agrees));
        let t = ex.tally();
        assert_eq!(
            (t.run, t.comparisons, t.disagreements, t.failed),
            (1, 3, 0, 0)
        );
        assert_eq!(
            t.to_string(),
            format!(
                "1 of {} sections run (3 comparisons, 0 disagreements)",
                SECTIONS.len()
            )
        );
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
        // The window draws the lines formed once on the worker thread.
        assert_eq!(e.lines, lines);
        assert!(
            lines
                .iter()
                .flatten()
                .all(|p| p[0].is_finite() && p[1].is_finite())
        );
    }

    #[test]
    fn sections_beyond_the_thread_cap_wait_their_turn() {
        let mut ex = Experiments {
            max_threads: 1,
            ..Experiments::default()
        };
        let (a, b) = (
            Experiments::index("1.3.5").unwrap(),
            Experiments::index("4.3").unwrap(),
        );
        ex.run(a);
        ex.run(b);
        ex.run(b); // already waiting: not queued twice
        assert!(matches!(ex.status(a), Some(ExperimentStatus::Running)));
        assert!(matches!(ex.status(b), Some(ExperimentStatus::Queued)));
        assert_eq!(ex.queue.len(), 1);
        finish(&mut ex);
        for i in [a, b] {
            assert!(
                matches!(ex.status(i), Some(ExperimentStatus::Done(Ok(_)))),
                "{:?}",
                ex.status(i)
            );
        }
        // A section that could not run is counted as such, not as agreeing.
        ex.status[a] = ExperimentStatus::Done(Err("no such model".into()));
        let t = ex.tally();
        assert_eq!((t.run, t.failed), (2, 1));
        assert!(t.to_string().ends_with("; 1 could not run)"), "{t}");
        // Past the end: nothing happens.
        ex.run(SECTIONS.len());
        assert!(!ex.busy());
    }

    #[test]
    fn the_running_gaits_basin_comes_from_the_background_with_its_scenario() {
        let mut ex = Experiments::default();
        let walker = Scenario::builtin("kneed-walker").unwrap();
        ex.run_basin(&walker);
        assert!(matches!(ex.basin(), BasinStatus::Running(_)));
        finish(&mut ex);
        let BasinStatus::Done(asked, Ok(Some((lo, hi, n)))) = ex.basin() else {
            panic!("{:?}", ex.basin());
        };
        assert_eq!(**asked, walker);
        // The passive gait on 0.0504 rad: k from 0.95 to 1.20, 6 of 21 (docs/experiments.md's
        // numbers; fig. 6.46's passive basin is as narrow).
        assert!(
            (lo - 0.95).abs() < 1e-9 && (hi - 1.2).abs() < 1e-9 && *n == 6,
            "{lo} {hi} {n}"
        );
        // A model without a cycle: the reason, from the core.
        let ball = Scenario::builtin("bouncing-ball").unwrap();
        ex.run_basin(&ball);
        finish(&mut ex);
        let BasinStatus::Done(_, Err(e)) = ex.basin() else {
            panic!("{:?}", ex.basin());
        };
        assert!(e.contains("no limit cycle"), "{e}");
    }

    #[test]
    fn the_report_holds_the_finished_sections_in_order() {
        let mut ex = Experiments::default();
        let dir = std::env::temp_dir().join(format!("moit-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("r.md").to_string_lossy().into_owned();
        assert!(ex.report().is_none());
        assert!(
            ex.save_report(&path)
                .unwrap_err()
                .contains("nothing to save")
        );
        let (a, b) = (
            Experiments::index("4.3").unwrap(),
            Experiments::index("1.3.5").unwrap(),
        );
        ex.run(a);
        ex.run(b);
        finish(&mut ex);
        ex.save_report(&path).unwrap();
        let md = std::fs::read_to_string(&path).unwrap();
        assert!(md.starts_with(experiments::REPORT_HEADER));
        let (i, j) = (md.find("## 1.3.5 ").unwrap(), md.find("## 4.3 ").unwrap());
        assert!(i < j, "in section order");
        assert_eq!(md.matches("\n## ").count(), 2);
        // A directory that does not exist: the reason, not a panic.
        let bad = dir.join("no/such/dir/r.md").to_string_lossy().into_owned();
        assert!(ex.save_report(&bad).unwrap_err().contains("could not save"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn an_unknown_column_plots_nothing_and_time_is_a_column() {
        let e = experiments::run("1.3.5").unwrap();
        let (_, trace, _, y) = e.trace.as_ref().unwrap();
        assert!(trace_lines(trace, "no such column", y).is_empty());
        let lines = trace_lines(trace, "t", y);
        let times: Vec<f64> = lines.iter().flatten().map(|p| p[0]).collect();
        assert!(times.len() > 10);
        assert!(times.windows(2).all(|w| w[0] <= w[1]), "time runs forward");
    }

    #[test]
    fn a_long_trace_is_thinned_but_keeps_its_jumps() {
        let e = experiments::run("1.3.5").unwrap();
        let (_, mut trace, x, y) = e.trace.unwrap();
        // The wheel's trace five times over: longer than a plot draws.
        let one = trace.rows.clone();
        while trace.rows.len() < 5 * MAX_PLOT_POINTS {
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
        let points: Vec<[f64; 2]> = lines.iter().flatten().copied().collect();
        // Every k-th row, plus each piece's first and last.
        assert!(
            points.len() <= MAX_PLOT_POINTS + 2 * lines.len(),
            "{} points in {} lines from {} rows",
            points.len(),
            lines.len(),
            trace.rows.len()
        );
        assert!(points.len() >= MAX_PLOT_POINTS / 2);
        // Every row before or after a jump is drawn.
        assert!(jumps.iter().all(|j| points.contains(j)));
    }
}
