//! `moit basin SCENARIO --x key=a:b:n --y key=a:b:n -o basin.csv [--png basin.png]`: the
//! basin of attraction over a grid of two keys (initial-state components or parameters):
//! per cell the outcome and the returns to the section until the cycle is reached.
//!
//! The plan (the grid, the cycle the cells are measured against, the map on the section)
//! and each cell's metrics are moit-core's [`moit_core::basin_plan`]; this module parses
//! the axes, runs the cells and writes them.
//!
//! ```text
//!   columns   index, x key, y key, outcome, converged, steps_to_converge, fall_reason
//! ```
//!
//! Cells run in parallel (rayon) and are collected in index order, so the file is the
//! same for any thread count.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use moit_core::basin_plan::{Axis, BasinPlan, BasinPlanError, BasinPoint};
use moit_core::scenario::Scenario;
use rayon::prelude::*;

use crate::common::{MetricsArgs, OutputFile, ScenarioArgs, ThreadsArgs};
use crate::figure::{self, HeatCell, HeatMap};
use crate::grid::{self, Range, Target};
use crate::output::{AtomicFile, csv_line, num};

/// Arguments of `moit basin`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example (the rimless wheel's fates over the state after a strike):\n  \
                        moit basin rimless-wheel --x theta=-0.3:0.08:41 \
                        --y theta_dot=0.05:3:41 -o basin.csv --png basin.png"
)]
pub struct BasinArgs {
    /// The scenario and its `--set`s.
    #[command(flatten)]
    pub scenario: ScenarioArgs,

    /// The horizontal axis: a state component or parameter, from A to B in N cells.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub x: String,

    /// The vertical axis.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub y: String,

    /// The CSV file of cells.
    #[command(flatten)]
    pub output: OutputFile,

    /// Also draw the heat map (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,

    /// The worker threads.
    #[command(flatten)]
    pub threads: ThreadsArgs,

    /// The convergence settings.
    #[command(flatten)]
    pub metrics: MetricsArgs,
}

/// `--x` and `--y`: parsed, with distinct keys, resolved against the scenario, and
/// parameter values checked against their range.
fn axes(args: &BasinArgs, base: &Scenario) -> anyhow::Result<[(Range, Target); 2]> {
    let rx = grid::parse_range("--x", &args.x)?;
    let ry = grid::parse_range("--y", &args.y)?;
    if rx.key == ry.key {
        bail!(
            "--x {} --y {}: the two axes need different keys",
            args.x,
            args.y
        );
    }
    let tx = grid::resolve("--x", &rx.key, base)?;
    let ty = grid::resolve("--y", &ry.key, base)?;
    for (flag, r, t) in [("--x", &rx, &tx), ("--y", &ry, &ty)] {
        let shown = format!("{flag} {}={}:{}:{}", r.key, r.start, r.stop, r.count);
        grid::check_value(&shown, t, r.start)?;
        grid::check_value(&shown, t, r.stop)?;
    }
    Ok([(rx, tx), (ry, ty)])
}

/// The core's axis for a parsed range.
fn axis(r: &Range, target: Target) -> Axis {
    Axis {
        target,
        start: r.start,
        stop: r.stop,
        count: r.count,
    }
}

/// The plan's error, saying what to try when the scenario's initial state reaches no
/// cycle.
fn plan_error(e: BasinPlanError, base: &Scenario) -> anyhow::Error {
    match e {
        BasinPlanError::NoCycle(e) => anyhow::Error::new(e).context(format!(
            "no limit cycle from the scenario's initial state to measure the basin of \
             ({} has one for other parameters? use --set)",
            base.model
        )),
        e => e.into(),
    }
}

/// `moit basin`.
pub fn execute(args: &BasinArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let base = args.scenario.load()?;
    let [(rx, tx), (ry, ty)] = axes(args, &base)?;
    let options = args.metrics.options()?;
    let threads = args.threads.count()?;
    if let Some(png) = &args.png {
        figure::Format::of(png, "--png")?;
    }
    let cells_total = rx
        .count
        .checked_mul(ry.count)
        .context("--x, --y: too many cells")?;
    let output = &args.output.output;
    // Created before the work so that an unwritable destination fails at once.
    let file = AtomicFile::create(output)?;

    let title = format!("basin of attraction: {}", base.name);
    let plan = BasinPlan::new(base.clone(), axis(&rx, tx), axis(&ry, ty), options)
        .map_err(|e| plan_error(e, &base))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let cells: Vec<BasinPoint> = pool.install(|| {
        (0..cells_total)
            .into_par_iter()
            .map(|i| plan.cell(i))
            .collect()
    });

    file.commit(|w| write_cells(w, [&rx.key, &ry.key], &cells))?;
    writeln!(
        out,
        "{}: {cells_total} cells ({})",
        output.display(),
        outcome_counts(&cells)
    )?;
    if let Some(png) = &args.png {
        let map = HeatMap {
            cells: cells
                .iter()
                .map(|c| HeatCell {
                    x: c.x,
                    y: c.y,
                    outcome: c.metrics.outcome.to_string(),
                    steps: c.metrics.steps_to_converge,
                })
                .collect(),
            nx: rx.count,
            ny: ry.count,
            x: rx.key.clone(),
            y: ry.key.clone(),
            title,
        };
        figure::save(png, "--png", (900, 760), &map)?;
        writeln!(out, "{}: heat map", png.display())?;
    }
    Ok(())
}

/// The CSV of cells: a header with the two keys, one row per cell in index order.
fn write_cells(w: &mut dyn Write, [x, y]: [&str; 2], cells: &[BasinPoint]) -> std::io::Result<()> {
    let header = [
        "index",
        x,
        y,
        "outcome",
        "converged",
        "steps_to_converge",
        "fall_reason",
    ];
    w.write_all(csv_line(&header).as_bytes())?;
    for (i, c) in cells.iter().enumerate() {
        let m = &c.metrics;
        let line = csv_line(&[
            i.to_string(),
            num(c.x),
            num(c.y),
            m.outcome.to_string(),
            m.converged.to_string(),
            m.steps_to_converge
                .map(|s| s.to_string())
                .unwrap_or_default(),
            m.fall_reason.replace(['\n', '\r'], " "),
        ]);
        w.write_all(line.as_bytes())?;
    }
    Ok(())
}

/// How many cells had each outcome, in outcome order: `converged 12, zeno 8`.
fn outcome_counts(cells: &[BasinPoint]) -> String {
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for c in cells {
        match counts.iter_mut().find(|(o, _)| *o == c.metrics.outcome) {
            Some((_, n)) => *n += 1,
            None => counts.push((c.metrics.outcome, 1)),
        }
    }
    counts.sort_unstable();
    counts
        .iter()
        .map(|(o, n)| format!("{o} {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}
