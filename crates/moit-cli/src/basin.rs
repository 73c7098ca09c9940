//! `moit basin SCENARIO --x key=a:b:n --y key=a:b:n -o basin.csv [--png basin.png]`: the
//! basin of attraction over a grid of two keys (initial-state components or parameters):
//! per cell the outcome and the returns to the section until the cycle is reached.
//!
//! ```text
//!   grid      moit-core's BasinGrid: cell i at (x_i mod nx, y_i div nx), x fastest
//!   target    both keys free coordinates of the model's map: PoincareMap::basin_cell
//!             from the section, towards the cycle of the scenario's initial state
//!             both keys state components: the first return from each cell's initial
//!             state, then returns towards that same cycle (metrics::converge_to)
//!             a parameter among the keys: each cell's own cycle (metrics::evaluate)
//!   columns   index, x key, y key, outcome, converged, steps_to_converge, fall_reason
//! ```
//!
//! Cells run in parallel (rayon) and are collected in index order, so the file is the
//! same for any thread count.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use moit_core::analysis::{BasinGrid, Convergence, PoincareMap};
use rayon::prelude::*;

use crate::grid::{self, Target};
use crate::metrics::{self, MetricsOptions, PointMetrics};
use crate::output::AtomicFile;
use crate::plot::{self, HeatCell, HeatMap};
use crate::run::{apply_sets, load_scenario};
use crate::sweep::{csv_line, num};

/// Arguments of `moit basin`.
#[derive(Debug, Args)]
#[command(
    after_help = "Example (the rimless wheel's fates over the state after a strike):\n  \
                        moit basin rimless-wheel --x theta=-0.3:0.08:41 \
                        --y theta_dot=0.05:3:41 -o basin.csv --png basin.png"
)]
pub struct BasinArgs {
    /// A built-in scenario (see `moit scenarios`) or the path of a scenario .toml file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,

    /// Override a parameter, e.g. `--set slope=0.1` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,

    /// The horizontal axis: a state component or parameter, from A to B in N cells.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub x: String,

    /// The vertical axis.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub y: String,

    /// The CSV file of cells.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,

    /// Also draw the heat map (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,

    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// Converged when the free coordinates are within TOL of the fixed point.
    #[arg(long, value_name = "TOL", default_value_t = MetricsOptions::default().tol)]
    pub tol: f64,

    /// Returns to the section before a cell counts as not converged.
    #[arg(long, value_name = "N", default_value_t = MetricsOptions::default().max_returns)]
    pub max_returns: usize,
}

fn invalid(e: impl ToString) -> PointMetrics {
    PointMetrics::ended("invalid", e.to_string())
}

fn from_convergence(c: Convergence) -> PointMetrics {
    let mut m = invalid("");
    m.fall_reason.clear();
    match c {
        Convergence::Converged { steps } => {
            m.outcome = "converged";
            m.converged = true;
            m.steps_to_converge = Some(steps);
        }
        Convergence::NotConverged { distance } => {
            m.outcome = "not-converged";
            m.fall_reason = format!("still {distance:.3e} from the fixed point");
        }
        Convergence::Failed { error, .. } => {
            let (code, reason) = metrics::error_outcome(&error);
            m.outcome = code;
            m.fall_reason = reason;
        }
    }
    m
}

/// `moit basin`.
pub fn execute(args: &BasinArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut base = load_scenario(&args.scenario)?;
    apply_sets(&mut base, &args.set)?;
    let rx = grid::parse_range("--x", &args.x)?;
    let ry = grid::parse_range("--y", &args.y)?;
    if rx.key == ry.key {
        bail!(
            "--x {} --y {}: the two axes need different keys",
            args.x,
            args.y
        );
    }
    let tx = grid::resolve("--x", &rx.key, &base)?;
    let ty = grid::resolve("--y", &ry.key, &base)?;
    for (flag, r, t) in [("--x", &rx, &tx), ("--y", &ry, &ty)] {
        let shown = format!("{flag} {}={}:{}:{}", r.key, r.start, r.stop, r.count);
        grid::check_value(&shown, t, r.start)?;
        grid::check_value(&shown, t, r.stop)?;
    }
    let options = MetricsOptions {
        tol: args.tol,
        max_returns: args.max_returns,
        ..MetricsOptions::default()
    };
    options
        .validate()
        .with_context(|| format!("--tol {} --max-returns {}", args.tol, args.max_returns))?;
    let threads = crate::sweep::threads(args.threads)?;
    if let Some(png) = &args.png {
        plot::Format::of(png, "--png")?;
    }
    let cells_total = rx
        .count
        .checked_mul(ry.count)
        .context("--x, --y: too many cells")?;
    // Created before the work so that an unwritable destination fails at once.
    let file = AtomicFile::create(&args.output)?;

    let targets = [tx.clone(), ty.clone()];
    let spec = base.build()?.cycle_spec();
    let both_states = matches!((&tx, &ty), (Target::State(..), Target::State(..)));
    // The cycle every cell is measured against, when the keys are initial states.
    let cycle = match (&spec, both_states) {
        (Some(_), true) => Some(metrics::scenario_cycle(&base, &options).with_context(|| {
            format!(
                "no limit cycle from the scenario's initial state to measure the basin of \
                 ({} has one for other parameters? use --set)",
                base.model
            )
        })?),
        _ => None,
    };
    let model = base.build()?;
    let free_of = |t: &Target| match (t, &spec) {
        (Target::State(i, _), Some(s)) => s.free.iter().position(|f| f == i),
        _ => None,
    };
    let grid = BasinGrid {
        x_index: free_of(&tx).unwrap_or(0),
        x_range: (rx.start, rx.stop),
        nx: rx.count,
        y_index: free_of(&ty).unwrap_or(1),
        y_range: (ry.start, ry.stop),
        ny: ry.count,
    };
    let on_section = match (&spec, &cycle, free_of(&tx), free_of(&ty)) {
        (Some(s), Some(c), Some(_), Some(_)) => Some(PoincareMap::new(
            model.as_ref(),
            s.section,
            s.mode,
            &c.state,
            &s.free,
            base.sim,
        )?),
        _ => None,
    };

    let cell = |i: usize| -> (f64, f64, PointMetrics) {
        let (a, b) = grid.point(i);
        if let (Some(map), Some(c)) = (&on_section, &cycle) {
            let r = map.basin_cell(&grid, i, &c.fixed_point.y, options.tol, options.max_returns);
            return (a, b, from_convergence(r.result));
        }
        let s = match grid::apply(&base, &targets, &[a, b]) {
            Ok(s) => s,
            Err(e) => return (a, b, invalid(e)),
        };
        let m = match (&spec, &cycle) {
            (Some(sp), Some(c)) => match s.build() {
                Ok(model) => match model.check_state(s.initial_mode, &s.initial) {
                    Ok(()) => metrics::converge_to(
                        model.as_ref(),
                        sp,
                        s.initial_mode,
                        &s.initial,
                        &c.fixed_point.y,
                        s.sim,
                        &options,
                    ),
                    Err(e) => invalid(e),
                },
                Err(e) => invalid(e),
            },
            _ => metrics::evaluate_scenario(&s, &options),
        };
        (a, b, m)
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let results: Vec<(f64, f64, PointMetrics)> =
        pool.install(|| (0..cells_total).into_par_iter().map(cell).collect());

    let header = [
        "index",
        rx.key.as_str(),
        ry.key.as_str(),
        "outcome",
        "converged",
        "steps_to_converge",
        "fall_reason",
    ];
    file.commit(|w| {
        w.write_all(csv_line(&header).as_bytes())?;
        for (i, (a, b, m)) in results.iter().enumerate() {
            let line = csv_line(&[
                i.to_string(),
                num(*a),
                num(*b),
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
    })?;

    let mut counts: Vec<(&str, usize)> = Vec::new();
    for (_, _, m) in &results {
        match counts.iter_mut().find(|(o, _)| *o == m.outcome) {
            Some((_, n)) => *n += 1,
            None => counts.push((m.outcome, 1)),
        }
    }
    counts.sort_unstable();
    let summary = counts
        .iter()
        .map(|(o, n)| format!("{o} {n}"))
        .collect::<Vec<_>>()
        .join(", ");
    writeln!(
        out,
        "{}: {cells_total} cells ({summary})",
        args.output.display()
    )?;

    if let Some(png) = &args.png {
        let map = HeatMap {
            cells: results
                .iter()
                .map(|(a, b, m)| HeatCell {
                    x: *a,
                    y: *b,
                    outcome: m.outcome.to_string(),
                    steps: m.steps_to_converge,
                })
                .collect(),
            nx: rx.count,
            ny: ry.count,
            x: rx.key.clone(),
            y: ry.key.clone(),
            title: format!("basin of attraction: {}", base.name),
        };
        plot::save(png, "--png", (900, 760), &map)?;
        writeln!(out, "{}: heat map", png.display())?;
    }
    Ok(())
}
