//! `moit sweep SCENARIO --vary key=start:stop:count ... -o sweep.csv`: the metrics of
//! every point of a grid (or of a `--list`), in parallel, streamed to a CSV file.
//!
//! ```text
//!   columns   index, the varied keys, outcome, converged, steps_to_converge, period,
//!             step_length, speed, max_abs_multiplier, cost_of_transport, fall_reason
//!             (empty cells where a metric does not apply; numbers in Rust's shortest
//!             round-trip form, so a value read back is bit-identical)
//!   order     rows in index order: workers (rayon) take the next point, finished rows
//!             wait in a reorder window of at most WINDOW_PER_THREAD x threads rows and
//!             are written, each whole and flushed, as soon as all before them are
//!   shard     --shard K/N runs the points with index % N == K - 1
//!   file      rows stream to OUT.part, renamed to OUT when the last row is written:
//!             a file at OUT is complete; an interrupted run (even kill -9) leaves OUT.part
//!   resume    --resume continues OUT.part (or a complete or truncated OUT): checks the
//!             header and that the rows are this sweep's first points in order, truncates
//!             a partial last line, and computes only the points after the last row
//! ```
//!
//! The metrics come from [`crate::metrics`] (moit-core); this module only schedules
//! points and writes rows. A point depends only on the scenario and its values, so the
//! content is bit-identical for any thread count, and the rows of shards merged by
//! `moit merge` are exactly the unsharded run's.

mod resume;
mod rows;

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use moit_core::prelude::*;

pub use resume::part_path;
pub use rows::run_rows;

use crate::common::{MetricsArgs, OutputFile, ScenarioArgs, ThreadsArgs};
use crate::grid::{self, Points};
use crate::metrics::{self, MetricsOptions, PointMetrics};
use crate::output::{csv_line, num};

/// Rows each worker may run ahead of the writer (the reorder window per thread).
pub const WINDOW_PER_THREAD: usize = 64;

/// The metric columns, after `index` and the varied keys.
pub const METRIC_COLUMNS: [&str; 10] = [
    "outcome",
    "converged",
    "steps_to_converge",
    "period",
    "step_length",
    "speed",
    "max_abs_multiplier",
    "cost_of_transport",
    "turn_rate",
    "fall_reason",
];

/// Arguments of `moit sweep`.
#[derive(Debug, Args)]
#[command(
    after_help = "Rows stream to OUT.part and the file is renamed to OUT when complete; \
                        an interrupted sweep (even kill -9) is continued with --resume.\n\n\
                        Examples:\n  \
                        moit sweep rimless-wheel --vary slope=0.01:0.2:20 -o slope.csv\n  \
                        moit sweep rimless-wheel --vary slope=0.02:0.1:5 \
                        --vary theta_dot=0.5:3:6 -o grid.csv --threads 4\n  \
                        moit sweep rimless-wheel --vary slope=0.01:0.2:1000 \
                        --shard 3/8 -o part3.csv --resume"
)]
pub struct SweepArgs {
    /// The scenario every point starts from, and its `--set`s (for every point).
    #[command(flatten)]
    pub scenario: ScenarioArgs,

    /// Vary a parameter (`moit params MODEL`) or an initial-state component (a state
    /// name, or initial.NAME) over COUNT evenly spaced values from START to STOP
    /// (repeatable: the cartesian grid, the last --vary varying fastest).
    #[arg(long, value_name = "KEY=START:STOP:COUNT", allow_hyphen_values = true)]
    pub vary: Vec<String>,

    /// Take the points from a CSV file instead: a header of keys, one row per point.
    #[arg(long, value_name = "POINTS.CSV", conflicts_with = "vary")]
    pub list: Option<PathBuf>,

    /// The output CSV file.
    #[command(flatten)]
    pub output: OutputFile,

    /// The worker threads.
    #[command(flatten)]
    pub threads: ThreadsArgs,

    /// Run only the K-th of N slices (the points with index % N == K - 1), for job
    /// arrays; join the shard files with `moit merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,

    /// Continue an interrupted sweep: keep the rows already in OUT.part (or OUT) and
    /// compute only the missing ones. Without a file to continue, start afresh.
    #[arg(long)]
    pub resume: bool,

    /// The convergence settings.
    #[command(flatten)]
    pub metrics: MetricsArgs,
}

/// A `--shard K/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice, 1-based.
    pub k: usize,
    /// How many slices.
    pub n: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parse `K/N` with 1 <= K <= N.
    pub fn parse(text: &str) -> anyhow::Result<Self> {
        let form = "expected K/N with 1 <= K <= N, e.g. --shard 3/8";
        let (k, n) = text
            .split_once('/')
            .with_context(|| format!("--shard {text}: {form}"))?;
        let (Ok(k), Ok(n)) = (k.trim().parse::<usize>(), n.trim().parse::<usize>()) else {
            bail!("--shard {text}: {form}");
        };
        if n == 0 || k == 0 || k > n {
            bail!("--shard {text}: K = {k} is not in 1..={n} ({form})");
        }
        Ok(Self { k, n })
    }

    /// Number of points of a sweep of `total` in this slice.
    pub fn count(&self, total: usize) -> usize {
        let first = self.k - 1;
        if first >= total {
            0
        } else {
            (total - first).div_ceil(self.n)
        }
    }

    /// Index of the `p`-th point of this slice.
    pub fn index(&self, p: usize) -> usize {
        self.k - 1 + p * self.n
    }
}

/// A sweep ready to run: the base scenario, its points and the metric settings.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The scenario every point starts from.
    pub base: Scenario,
    /// The points.
    pub points: Points,
    /// Settings of the metrics.
    pub options: MetricsOptions,
}

impl Sweep {
    /// The header row. A varied key that is also a metric's name (the `speed` action
    /// beside the walking speed) is written `params.<key>`, as errors name it.
    pub fn header(&self) -> Vec<String> {
        std::iter::once("index".to_string())
            .chain(self.points.keys.iter().map(|k| {
                if METRIC_COLUMNS.contains(&k.as_str()) {
                    format!("params.{k}")
                } else {
                    k.clone()
                }
            }))
            .chain(METRIC_COLUMNS.iter().map(|c| c.to_string()))
            .collect()
    }

    /// The header as a CSV line (with its newline).
    pub fn header_line(&self) -> String {
        csv_line(&self.header())
    }

    /// The metrics of point `i`.
    pub fn metrics(&self, i: usize) -> (Vec<f64>, PointMetrics) {
        let values = self.points.values(i);
        let m = match grid::apply(&self.base, &self.points.targets, &values) {
            Ok(s) => metrics::evaluate_scenario(&s, &self.options),
            Err(e) => PointMetrics::ended("invalid", e.to_string()),
        };
        (values, m)
    }

    /// Row `i` as a CSV line (with its newline).
    pub fn row(&self, i: usize) -> String {
        let (values, m) = self.metrics(i);
        let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
        let mut cells = vec![i.to_string()];
        cells.extend(values.iter().map(|v| num(*v)));
        cells.extend([
            m.outcome.to_string(),
            m.converged.to_string(),
            m.steps_to_converge
                .map(|s| s.to_string())
                .unwrap_or_default(),
            opt(m.period),
            opt(m.step_length),
            opt(m.speed),
            opt(m.max_abs_multiplier),
            opt(m.cost_of_transport),
            opt(m.turn_rate),
            m.fall_reason.replace(['\n', '\r'], " "),
        ]);
        csv_line(&cells)
    }
}

/// Build the sweep from the arguments (every check before any file is touched).
pub fn prepare(args: &SweepArgs) -> anyhow::Result<Sweep> {
    let base = args.scenario.load()?;
    let points = match &args.list {
        Some(path) => Points::list(path, &base)?,
        None => {
            if args.vary.is_empty() {
                bail!(
                    "nothing to sweep: give --vary KEY=START:STOP:COUNT (repeatable) or \
                     --list POINTS.CSV"
                );
            }
            let ranges = args
                .vary
                .iter()
                .map(|v| grid::parse_range("--vary", v))
                .collect::<anyhow::Result<Vec<_>>>()?;
            Points::grid("--vary", ranges, &base)?
        }
    };
    let options = args.metrics.options()?;
    Ok(Sweep {
        base,
        points,
        options,
    })
}

/// `moit sweep`.
pub fn execute(args: &SweepArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let sweep = prepare(args)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    let threads = args.threads.count()?;
    let output = &args.output.output;
    let shown = output.display().to_string();
    if output.as_os_str() == "-" {
        bail!("-o -: a sweep streams to a file (so it can resume); give a file name");
    }
    if output.is_dir() {
        bail!("output {shown}: is a directory");
    }
    let part = part_path(output);
    let count = shard.count(sweep.points.len());

    let existing = resume::existing(args.resume, output, &part, &sweep, shard)?;
    let mut file = resume::open_part(existing.as_ref(), output, &part)?;
    if !existing.as_ref().is_some_and(|e| e.header_ok) {
        file.write_all(sweep.header_line().as_bytes())
            .with_context(|| format!("output {}: write failed", part.display()))?;
    }
    let resumed = existing.as_ref().map_or(0, |e| e.rows);

    let started = Instant::now();
    stream(&sweep, shard, (resumed, count), threads, &mut file, &part)?;
    file.sync_all()
        .with_context(|| format!("output {}: sync failed", part.display()))?;
    drop(file);
    std::fs::rename(&part, output).with_context(|| {
        format!(
            "output {shown}: cannot rename {} into place",
            part.display()
        )
    })?;
    let secs = started.elapsed().as_secs_f64();
    let total = sweep.points.len();
    writeln!(
        out,
        "{shown}: {}",
        report(shard, total, (count, resumed), threads, secs)
    )?;
    Ok(())
}

/// Run the rows after the `resumed` ones into `file`, one write per row, with a progress
/// bar on stderr.
fn stream(
    sweep: &Sweep,
    shard: Shard,
    (resumed, count): (usize, usize),
    threads: usize,
    file: &mut File,
    part: &Path,
) -> anyhow::Result<()> {
    let bar = ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points  {per_sec}  {elapsed_precise} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_position(resumed as u64);
    bar.reset_eta();
    let part_shown = part.display().to_string();
    let mut sink = |row: &str| -> anyhow::Result<()> {
        // One write per row, straight to the file (no buffer to lose on kill -9).
        file.write_all(row.as_bytes())
            .with_context(|| format!("output {part_shown}: write failed"))?;
        bar.inc(1);
        Ok(())
    };
    run_rows(sweep, shard, resumed, threads, &mut sink)?;
    bar.finish_and_clear();
    Ok(())
}

/// The summary line after the file name: rows, computed and kept, time and rate.
fn report(
    shard: Shard,
    total: usize,
    (count, resumed): (usize, usize),
    threads: usize,
    secs: f64,
) -> String {
    let computed = count - resumed;
    let shard_text = if shard == Shard::ALL {
        String::new()
    } else {
        format!(", shard {}/{} of {total} points", shard.k, shard.n)
    };
    format!(
        "{count} rows ({computed} computed, {resumed} kept{shard_text}) in {secs:.2} s \
         on {threads} thread{}{}",
        if threads == 1 { "" } else { "s" },
        if computed > 0 && secs > 0.0 {
            format!(", {:.1} points/s", computed as f64 / secs)
        } else {
            String::new()
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_points() {
        for total in [0, 1, 5, 10, 11] {
            let mut seen = vec![0; total];
            for k in 1..=3 {
                let s = Shard { k, n: 3 };
                for p in 0..s.count(total) {
                    seen[s.index(p)] += 1;
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "{total}: {seen:?}");
        }
        assert!(Shard::parse("3/2").is_err());
        assert!(Shard::parse("0/2").is_err());
        assert!(Shard::parse("1/0").is_err());
        assert_eq!(Shard::parse("2/2").unwrap(), Shard { k: 2, n: 2 });
    }
}
