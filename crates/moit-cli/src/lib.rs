//! # moit-cli
//!
//! The `moit` command line. It computes no physics and keeps no model list or parameter
//! table of its own: models, parameters, scenarios, simulations and trace files all come
//! from [`moit_core`]. This crate parses arguments, prints tables and summaries, and
//! turns traces into files.
//!
//! ```text
//!   moit models                       the models: name and title
//!   moit params MODEL                 a model's parameter table
//!   moit scenarios                    the built-in scenarios
//!   moit run SCENARIO [options]       simulate; summary, optional trace CSV, --push
//!   moit cycle SCENARIO [--json]      limit cycle: fixed point, period, multipliers
//!   moit sweep SCENARIO --vary ...    metrics over a grid (or a --list), streamed to CSV
//!   moit merge SHARDS... -o FILE      join the shard files of a sweep
//!   moit basin SCENARIO --x .. --y .. basin of attraction grid and heat map
//!   moit graph SCENARIO --x .. [--y]  motion graph by cell mapping: cells, nodes, edges
//!   moit plot TRACE.csv --x C --y C   phase portraits and time series (PNG or SVG)
//!   moit reproduce [--out DIR]        the thesis experiments: CSVs, plots, report.md
//! ```
//!
//! Every error is one line `error: <message>` on stderr and exit code 2 (clap's own usage
//! errors also exit with 2). Each subcommand is a module with an `Args` struct and an
//! `execute` function, so a new one is one module and one [`Command`] arm; the flags
//! several commands take (the scenario and its `--set`s, `--tol`/`--max-returns`,
//! `--threads`, the output CSV) are [`common`]'s structs, flattened into each command's.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod basin;
pub mod common;
pub mod cycle;
pub mod figure;
pub mod graph;
pub mod grid;
pub mod journey;
pub mod list;
pub mod merge;
pub mod output;
pub mod plot;
pub mod push;
pub mod reproduce;
pub mod run;
pub mod sweep;
pub mod table;
pub mod world;

/// moit-core's per-point metrics and cycle analysis (compiled here from
/// `crates/moit-core/src/metrics.rs` until moit-core exports `metrics`).
pub use moit_core::metrics;

use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit code of every error the CLI reports (the same code clap uses for usage errors).
pub const EXIT_ERROR: u8 = 2;

/// The command line of `moit`.
#[derive(Debug, Parser)]
#[command(
    name = "moit",
    version,
    about = "Motor Invariant Theory: simulate hybrid dynamical systems",
    long_about = "Motor Invariant Theory: simulate hybrid dynamical systems (walkers, \
                  wheels, balls, springs, oscillators: `moit models` lists them) with \
                  event-located integration, write their traces as CSV, find their limit \
                  cycles, sweep parameters, map basins of attraction, plot traces and \
                  re-run the thesis experiments.",
    after_help = "Examples:\n  \
                  moit models\n  \
                  moit params rimless-wheel\n  \
                  moit scenarios\n  \
                  moit run bouncing-ball -o trace.csv\n  \
                  moit run rimless-wheel --set slope=0.1 --events 40 -o wheel.csv\n  \
                  moit run kneed-walker-cpg --push 2.0:0.1 -o push.csv\n  \
                  moit cycle rimless-wheel --set slope=0.1 --json\n  \
                  moit sweep rimless-wheel --vary slope=0.01:0.2:20 -o slope.csv\n  \
                  moit sweep rimless-wheel --vary slope=0.01:0.2:20 --shard 1/2 -o part1.csv\n  \
                  moit merge part1.csv part2.csv -o slope.csv\n  \
                  moit basin rimless-wheel --x theta=-0.3:0.08:41 --y theta_dot=0.05:3:41 \
                  -o basin.csv --png basin.png\n  \
                  moit graph four-basins --x x=-2:2:100 --y y=-2:2:100 --map time:1 \
                  --graph graph.json --png cells.png\n  \
                  moit plot wheel.csv --x theta --y theta_dot -o phase.png\n  \
                  moit reproduce --out reproduce\n\n\
                  Each command's flags: moit COMMAND --help."
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the models: name and title.
    Models,
    /// Show a model's parameter table: key, unit, default, range, restarts, doc.
    Params(list::ParamsArgs),
    /// List the built-in scenarios: name and title.
    Scenarios,
    /// Simulate a scenario; print a summary and optionally write the trace as CSV.
    Run(run::RunArgs),
    /// Find the limit cycle: fixed point, period, Floquet multipliers, stability.
    Cycle(cycle::CycleArgs),
    /// Compute the metrics over a grid of parameters or initial states, to CSV.
    Sweep(sweep::SweepArgs),
    /// Join the shard files of a sweep into the rows of the unsharded run.
    Merge(merge::MergeArgs),
    /// Map the basin of attraction over two keys: CSV and a heat map.
    Basin(basin::BasinArgs),
    /// The motion graph by cell-to-cell mapping (thesis 5.2): attractors, their
    /// domains, the edges where domains border, the smallest push across each.
    Graph(graph::GraphArgs),
    /// Plot columns of trace CSV files (phase portraits, time series) to PNG or SVG.
    Plot(plot::PlotArgs),
    /// Re-run the thesis experiments; CSVs, plots and a Markdown report comparing moit
    /// with the thesis.
    Reproduce(reproduce::ReproduceArgs),
}

/// Run a parsed command, writing its normal output to `out` and its diagnostics (the run
/// summary when the trace goes to stdout) to `err`.
pub fn execute(cli: Cli, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    match cli.command {
        Command::Models => list::models(out),
        Command::Params(args) => list::params(&args, out),
        Command::Scenarios => list::scenarios(out),
        Command::Run(args) => run::execute(&args, out, err),
        Command::Cycle(args) => cycle::execute(&args, out),
        Command::Sweep(args) => sweep::execute(&args, out),
        Command::Merge(args) => merge::execute(&args, out),
        Command::Basin(args) => basin::execute(&args, out),
        Command::Graph(args) => graph::execute(&args, out),
        Command::Plot(args) => plot::execute(&args, out),
        Command::Reproduce(args) => reproduce::execute(&args, out),
    }
}

/// The error as one line (anyhow's context chain joined by `: `, newlines folded).
pub fn one_line(e: &anyhow::Error) -> String {
    format!("{e:#}")
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Parse `args` (program name first) and run: exit code 0 on success, 2 on any error,
/// with the error printed as one line `error: <message>` on stderr.
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        // --help and --version print and exit 0; usage errors print and exit 2.
        Err(e) => e.exit(),
    };
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let mut out = stdout.lock();
    let mut err = stderr.lock();
    let result = execute(cli, &mut out, &mut err).and_then(|()| Ok(out.flush()?));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that closed the pipe early (`moit run x -o - | head`) is not an error.
        Err(e) if output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(err, "error: {}", one_line(&e));
            ExitCode::from(EXIT_ERROR)
        }
    }
}

/// The entry point of the `moit` binary.
pub fn main() -> ExitCode {
    main_with(std::env::args_os())
}
