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

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Condvar, Mutex, mpsc};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use moit_core::prelude::*;

use crate::grid::{self, Points};
use crate::metrics::{self, MetricsOptions, PointMetrics};
use crate::run::load_scenario;

/// Rows each worker may run ahead of the writer (the reorder window per thread).
pub const WINDOW_PER_THREAD: usize = 64;

/// The metric columns, after `index` and the varied keys.
pub const METRIC_COLUMNS: [&str; 9] = [
    "outcome",
    "converged",
    "steps_to_converge",
    "period",
    "step_length",
    "speed",
    "max_abs_multiplier",
    "cost_of_transport",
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
    /// A built-in scenario (see `moit scenarios`) or the path of a scenario .toml file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,

    /// Override a parameter for every point, e.g. `--set alpha=0.3` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,

    /// Vary a parameter (`moit params MODEL`) or an initial-state component (a state
    /// name, or initial.NAME) over COUNT evenly spaced values from START to STOP
    /// (repeatable: the cartesian grid, the last --vary varying fastest).
    #[arg(long, value_name = "KEY=START:STOP:COUNT", allow_hyphen_values = true)]
    pub vary: Vec<String>,

    /// Take the points from a CSV file instead: a header of keys, one row per point.
    #[arg(long, value_name = "POINTS.CSV", conflicts_with = "vary")]
    pub list: Option<PathBuf>,

    /// The output CSV file.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,

    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,

    /// Run only the K-th of N slices (the points with index % N == K - 1), for job
    /// arrays; join the shard files with `moit merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,

    /// Continue an interrupted sweep: keep the rows already in OUT.part (or OUT) and
    /// compute only the missing ones. Without a file to continue, start afresh.
    #[arg(long)]
    pub resume: bool,

    /// Converged when the free coordinates are within TOL of the fixed point.
    #[arg(long, value_name = "TOL", default_value_t = MetricsOptions::default().tol)]
    pub tol: f64,

    /// Returns to the section before a point counts as not converged.
    #[arg(long, value_name = "N", default_value_t = MetricsOptions::default().max_returns)]
    pub max_returns: usize,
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
    /// The header row.
    pub fn header(&self) -> Vec<String> {
        std::iter::once("index".to_string())
            .chain(self.points.keys.iter().cloned())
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
            m.fall_reason.replace(['\n', '\r'], " "),
        ]);
        csv_line(&cells)
    }
}

/// A number in Rust's shortest round-trip form.
pub fn num(v: f64) -> String {
    v.to_string()
}

/// Cells as one CSV line, quoted where needed.
pub fn csv_line<S: AsRef<str>>(cells: &[S]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = w.write_record(cells.iter().map(|c| c.as_ref()));
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Compute the points `shard.index(p)` for `p` in `from..count` on `threads` workers and
/// hand the rows to `sink` in order. Memory: at most `WINDOW_PER_THREAD × threads` rows.
pub fn run_rows(
    sweep: &Sweep,
    shard: Shard,
    from: usize,
    threads: usize,
    sink: &mut dyn FnMut(&str) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let count = shard.count(sweep.points.len());
    if from >= count {
        return Ok(());
    }
    let threads = threads.max(1);
    let window = WINDOW_PER_THREAD * threads;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    struct Window {
        next: usize,
        written: usize,
        stop: bool,
    }
    let state = Mutex::new(Window {
        next: from,
        written: from,
        stop: false,
    });
    let turn = Condvar::new();
    let (tx, rx) = mpsc::channel::<(usize, String)>();
    let mut result = Ok(());
    pool.in_place_scope(|scope| {
        for _ in 0..threads {
            let tx = tx.clone();
            let (state, turn) = (&state, &turn);
            scope.spawn(move |_| {
                loop {
                    let p = {
                        let Ok(mut w) = state.lock() else { return };
                        while !w.stop && w.next < count && w.next >= w.written + window {
                            w = match turn.wait(w) {
                                Ok(w) => w,
                                Err(_) => return,
                            };
                        }
                        if w.stop || w.next >= count {
                            return;
                        }
                        w.next += 1;
                        w.next - 1
                    };
                    let row = sweep.row(shard.index(p));
                    if tx.send((p, row)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        let mut pending: BTreeMap<usize, String> = BTreeMap::new();
        let mut next = from;
        'rows: for (p, row) in rx.iter() {
            pending.insert(p, row);
            while let Some(row) = pending.remove(&next) {
                if let Err(e) = sink(&row) {
                    result = Err(e);
                    break 'rows;
                }
                next += 1;
                if let Ok(mut w) = state.lock() {
                    w.written = next;
                }
                turn.notify_all();
            }
        }
        if let Ok(mut w) = state.lock() {
            w.stop = true;
        }
        turn.notify_all();
        // Dropping the receiver here makes any worker still sending stop.
        drop(rx);
    });
    result
}

/// The file a sweep streams to until it is complete.
pub fn part_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    output.with_file_name(name)
}

/// What an existing file holds: how many of this sweep's rows, up to which byte.
struct Existing {
    rows: usize,
    valid_len: u64,
    header_ok: bool,
}

/// Read a file of this sweep: the header must match, the rows must be the slice's first
/// points in order with the varied values of this grid; a partial last line is dropped.
fn scan(path: &Path, sweep: &Sweep, shard: Shard) -> anyhow::Result<Existing> {
    let shown = path.display();
    let file = File::open(path).with_context(|| format!("--resume: cannot read {shown}"))?;
    let mut reader = BufReader::new(file);
    let header = sweep.header_line();
    let keys = sweep.points.keys.len();
    let count = shard.count(sweep.points.len());
    let mut line = Vec::new();
    let mut offset = 0u64;
    let mut rows = 0usize;
    let mut header_ok = false;
    let mut line_no = 0usize;
    loop {
        line.clear();
        let n = reader
            .read_until(b'\n', &mut line)
            .with_context(|| format!("--resume: cannot read {shown}"))?;
        if n == 0 || line.last() != Some(&b'\n') {
            // End of file, or a partial last line (a write cut short): dropped.
            break;
        }
        line_no += 1;
        let text = String::from_utf8_lossy(&line);
        if !header_ok {
            if text != header {
                bail!(
                    "--resume: {shown} is not a file of this sweep: its header is {} but \
                     this command writes {} (use another -o, or delete the file)",
                    text.trim_end(),
                    header.trim_end()
                );
            }
            header_ok = true;
        } else {
            if rows >= count {
                bail!("--resume: {shown} line {line_no}: more rows than this sweep has ({count})");
            }
            let expected = shard.index(rows);
            let cells: Vec<&str> = text.trim_end().splitn(keys + 2, ',').collect();
            let values = sweep.points.values(expected);
            let same = cells.len() == keys + 2
                && cells[0] == expected.to_string()
                && values.iter().zip(&cells[1..]).all(|(v, c)| num(*v) == *c);
            if !same {
                bail!(
                    "--resume: {shown} line {line_no} is not point {expected} of this sweep \
                     (a different grid or --shard? use another -o, or delete the file)"
                );
            }
            rows += 1;
        }
        offset += n as u64;
    }
    Ok(Existing {
        rows,
        valid_len: offset,
        header_ok,
    })
}

/// Build the sweep from the arguments (every check before any file is touched).
pub fn prepare(args: &SweepArgs) -> anyhow::Result<Sweep> {
    let mut base = load_scenario(&args.scenario)?;
    crate::run::apply_sets(&mut base, &args.set)?;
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
    let options = MetricsOptions {
        tol: args.tol,
        max_returns: args.max_returns,
        ..MetricsOptions::default()
    };
    options
        .validate()
        .with_context(|| format!("--tol {} --max-returns {}", args.tol, args.max_returns))?;
    Ok(Sweep {
        base,
        points,
        options,
    })
}

/// Check `--threads`: absent means all cores.
pub fn threads(arg: Option<usize>) -> anyhow::Result<usize> {
    match arg {
        Some(0) => bail!("--threads 0: the number of worker threads must be at least 1"),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// `moit sweep`.
pub fn execute(args: &SweepArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let sweep = prepare(args)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    let threads = threads(args.threads)?;
    let output = &args.output;
    let shown = output.display().to_string();
    if output.as_os_str() == "-" {
        bail!("-o -: a sweep streams to a file (so it can resume); give a file name");
    }
    if output.is_dir() {
        bail!("output {shown}: is a directory");
    }
    let part = part_path(output);
    let count = shard.count(sweep.points.len());

    // The file to continue, if any.
    let existing = if args.resume {
        if part.exists() {
            Some(scan(&part, &sweep, shard)?)
        } else if output.exists() {
            let e = scan(output, &sweep, shard)?;
            std::fs::rename(output, &part)
                .with_context(|| format!("--resume: cannot move {shown} to {}", part.display()))?;
            Some(e)
        } else {
            None
        }
    } else {
        if part.exists() {
            bail!(
                "output {shown}: {} is left from an interrupted sweep: add --resume to \
                 continue it, or delete it",
                part.display()
            );
        }
        None
    };

    let mut file = match &existing {
        Some(e) => {
            let mut f = OpenOptions::new()
                .write(true)
                .open(&part)
                .with_context(|| format!("output {}: cannot open", part.display()))?;
            f.set_len(e.valid_len)
                .and_then(|()| f.seek(SeekFrom::End(0)).map(|_| ()))
                .with_context(|| format!("output {}: cannot repair", part.display()))?;
            f
        }
        None => File::create(&part).with_context(|| {
            format!(
                "output {shown}: cannot create {} (is the directory writable?)",
                part.display()
            )
        })?,
    };
    let mut done = existing.as_ref().map_or(0, |e| e.rows);
    if !existing.as_ref().is_some_and(|e| e.header_ok) {
        file.write_all(sweep.header_line().as_bytes())
            .with_context(|| format!("output {}: write failed", part.display()))?;
    }
    let resumed = done;

    let bar = ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points  {per_sec}  {elapsed_precise} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_position(done as u64);
    bar.reset_eta();
    let started = Instant::now();
    let part_shown = part.display().to_string();
    let mut sink = |row: &str| -> anyhow::Result<()> {
        // One write per row, straight to the file (no buffer to lose on kill -9).
        file.write_all(row.as_bytes())
            .with_context(|| format!("output {part_shown}: write failed"))?;
        done += 1;
        bar.inc(1);
        Ok(())
    };
    run_rows(&sweep, shard, resumed, threads, &mut sink)?;
    bar.finish_and_clear();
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
    let computed = count - resumed;
    let shard_text = if shard == Shard::ALL {
        String::new()
    } else {
        format!(
            ", shard {}/{} of {} points",
            shard.k,
            shard.n,
            sweep.points.len()
        )
    };
    writeln!(
        out,
        "{shown}: {count} rows ({computed} computed, {resumed} kept{shard_text}) in {secs:.2} s \
         on {threads} thread{}{}",
        if threads == 1 { "" } else { "s" },
        if computed > 0 && secs > 0.0 {
            format!(", {:.1} points/s", computed as f64 / secs)
        } else {
            String::new()
        }
    )?;
    Ok(())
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

    #[test]
    fn csv_lines_quote_what_needs_it() {
        assert_eq!(csv_line(&["a", "b,c"]), "a,\"b,c\"\n");
    }
}
