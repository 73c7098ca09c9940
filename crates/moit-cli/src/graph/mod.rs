//! `moit graph SCENARIO --x KEY=A:B:N [--y ..] [--z ..] [--map section|time:T]
//! [--samples S] [-o cells.csv] [--graph graph.json] [--dot graph.dot] [--png cells.png]`:
//! the dynamic motion graph of thesis 5.2 by cell-to-cell mapping. The plan and the
//! algorithm are moit-core's ([`moit_core::graph_plan`], [`moit_core::cellmap`]); this
//! module parses the axes, evaluates the cells on the thread pool and writes the files.
//!
//! ```text
//!   cells.csv   cell, i[, j[, k]], the keys' centre values, image, group, kind, steps,
//!               node, label, boundary
//!   graph.json  {scenario, map, samples, axes, nodes, edges} (moit_core::cellmap types)
//!   graph.dot   Graphviz: `dot -Tpng graph.dot -o graph.png`
//!   --images F  every cell's images as they finish (resume; --shard K/N fills one slice)
//! ```
//! Cells are evaluated in parallel and collected in index order, so every file is the
//! same for any thread count or sharding.

mod draw;
mod images;

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use moit_core::cellmap::{self, CellMap, CellMapOptions, Target};
use moit_core::graph_plan::{GraphAxis, GraphPlan, MapKind};
use rayon::prelude::*;

use crate::common::{ScenarioArgs, ThreadsArgs};
use crate::grid;
use crate::output::{AtomicFile, csv_line, num};
use crate::sweep::Shard;

/// Arguments of `moit graph`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  \
    moit graph four-basins --x x=-2:2:100 --y y=-2:2:100 --map time:1 -o cells.csv \
    --graph graph.json --dot graph.dot --png cells.png\n  \
    moit graph rimless-wheel --x theta_dot=0:3.5:700 --graph wheel.json\n  \
    moit graph simplest-walker --x theta=0.1:0.3:200 --y theta_dot=-0.35:-0.05:200 \
    --images cells.img --shard 1/4")]
pub struct GraphArgs {
    /// The scenario and its `--set`s.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The first axis: a state key over [A, B] in N cells (N >= 2); without it, the
    /// scenario's `[graph]` box.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// A second axis.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub y: Option<String>,
    /// A third axis.
    #[arg(long, value_name = "KEY=A:B:N", allow_hyphen_values = true)]
    pub z: Option<String>,
    /// The map: `section` (the model's Poincaré section) or `time:T` (the flow for T s);
    /// default: the scenario's `[graph]` map, else `section`.
    #[arg(long)]
    pub map: Option<String>,
    /// Samples per axis and cell: 1 = simple cell mapping, S > 1 = generalised (S^dim
    /// samples per cell, absorption probabilities, boundary cells); default: the
    /// scenario's `[graph]` samples, else 1.
    #[arg(long)]
    pub samples: Option<usize>,
    /// The cells CSV.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// The graph as JSON.
    #[arg(long, value_name = "FILE")]
    pub graph: Option<PathBuf>,
    /// The graph in Graphviz dot.
    #[arg(long, value_name = "FILE")]
    pub dot: Option<PathBuf>,
    /// The coloured cell map (.png or .svg; 1 or 2 axes).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Keep every cell's images in FILE as they finish: a rerun resumes from it; give one
    /// per shard to assemble shards.
    #[arg(long, value_name = "FILE")]
    pub images: Vec<PathBuf>,
    /// Evaluate only cells with index % N == K - 1 into the (last) --images file, then
    /// stop: a job array's slice.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The worker threads.
    #[command(flatten)]
    pub threads: ThreadsArgs,
}

/// What to map: the flags, or the scenario's `[graph]` box where they are not given.
struct Settings {
    axes: Vec<GraphAxis>,
    map: String,
    samples: usize,
}

fn settings(
    args: &GraphArgs,
    scenario: &moit_core::scenario::Scenario,
) -> anyhow::Result<Settings> {
    let given = scenario.graph.as_ref();
    let axes = match (&args.x, given) {
        (Some(_), _) => axes(args)?,
        (None, Some(b)) => b
            .parsed_axes()?
            .into_iter()
            .map(|(key, lo, hi, n)| GraphAxis::new(&key, lo, hi, n))
            .collect(),
        (None, None) => bail!(
            "--x: needed (the scenario {} has no [graph] box to map)",
            scenario.name
        ),
    };
    let map = args
        .map
        .clone()
        .or_else(|| given.map(|b| b.map.clone()))
        .unwrap_or_else(|| "section".into());
    let samples = args.samples.or(given.map(|b| b.samples)).unwrap_or(1);
    Ok(Settings { axes, map, samples })
}

/// The axes of the flags.
fn axes(args: &GraphArgs) -> anyhow::Result<Vec<GraphAxis>> {
    let mut out: Vec<GraphAxis> = Vec::new();
    for (flag, text) in [
        ("--x", args.x.as_ref()),
        ("--y", args.y.as_ref()),
        ("--z", args.z.as_ref()),
    ] {
        let Some(text) = text else { continue };
        let r = grid::parse_range(flag, text)?;
        if r.count < 2 {
            bail!("{flag} {text}: N = {} cells: need at least 2", r.count);
        }
        if r.stop.partial_cmp(&r.start) != Some(std::cmp::Ordering::Greater) {
            bail!(
                "{flag} {text}: the box [{}, {}] has zero or negative width: need A < B",
                r.start,
                r.stop
            );
        }
        if out.iter().any(|a| a.key == r.key) {
            bail!("{flag} {text}: the key {} is already an axis", r.key);
        }
        out.push(GraphAxis::new(&r.key, r.start, r.stop, r.count));
    }
    if args.y.is_none() && args.z.is_some() {
        bail!("--z needs --y");
    }
    Ok(out)
}

/// What the images file's signature says: the same scenario, grid, map and samples.
fn signature(args: &GraphArgs, set: &Settings) -> String {
    let axes = &set.axes;
    let axes: Vec<String> = axes
        .iter()
        .map(|a| format!("{}={}:{}:{}", a.key, a.lo, a.hi, a.n))
        .collect();
    format!(
        "scenario={} sets=[{}] axes=[{}] map={} samples={}",
        args.scenario.scenario,
        args.scenario.set.join(" "),
        axes.join(" "),
        set.map,
        set.samples
    )
}

/// `moit graph`.
pub fn execute(args: &GraphArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let scenario = args.scenario.load()?;
    let set = settings(args, &scenario)?;
    let axes = set.axes.clone();
    let map_kind = MapKind::parse("--map", &set.map)?;
    if set.samples == 0 || set.samples > 16 {
        bail!("--samples {}: out of range, allowed 1..=16", set.samples);
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if shard.is_some() && args.images.is_empty() {
        bail!("--shard needs --images FILE (where the slice's cells go)");
    }
    for (flag, p) in [("--png", &args.png)] {
        if let Some(p) = p {
            crate::figure::Format::of(p, flag)?;
        }
    }
    let name = scenario.name.clone();
    let plan = GraphPlan::new(scenario, &axes, map_kind)
        .map_err(|e| anyhow::anyhow!(flag_of(&e.to_string())))?;
    let options = CellMapOptions {
        samples: set.samples,
        ..CellMapOptions::default()
    };
    let grid = plan.grid().clone();
    let per_cell = options.samples_per_cell(&grid);
    // Outputs are created before the work so that an unwritable one fails at once.
    let files = Outputs::create(args)?;
    let signature = signature(args, &set);
    let mut rows = images::Rows::new();
    for p in &args.images {
        images::read(p, &grid, per_cell, &signature, &mut rows)?;
    }
    let todo: Vec<usize> = (0..grid.len())
        .filter(|c| !rows.contains_key(c))
        .filter(|c| shard.is_none_or(|s| c % s.n == s.k - 1))
        .collect();
    let resumed = rows.len();
    let threads = args.threads.count()?;
    evaluate_into(
        &plan,
        &options,
        &todo,
        threads,
        args.images.last(),
        &signature,
        &mut rows,
    )?;
    if let Some(s) = shard {
        writeln!(
            out,
            "shard {}/{}: {} cells evaluated ({} resumed) into {}; assemble with every shard's --images",
            s.k,
            s.n,
            todo.len(),
            resumed,
            args.images
                .last()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        )?;
        return Ok(());
    }
    let flat: Vec<u32> = rows.into_values().flatten().collect();
    let error = cellmap::target_id(&grid, Target::Sink(cellmap::Sink::Error));
    if flat.iter().all(|&t| t == error) {
        bail!(
            "--map {}: the map failed from every cell of the box (no return to the section, \
             or the run could not start): nothing to map",
            set.map
        );
    }
    let map = plan.label(CellMap::build(&plan, grid, &options, &flat));
    let note = plan.note();
    files.write(args, &set.map, &name, &map, note.as_deref())?;
    summary(out, &map, todo.len(), resumed)?;
    if let Some(note) = note {
        writeln!(out, "note: {note}")?;
    }
    Ok(())
}

/// Say which flag an error of the plan is about.
fn flag_of(message: &str) -> String {
    if message.starts_with("axis ") {
        format!("--x/--y: {message}")
    } else {
        message.to_string()
    }
}

/// Evaluate `todo`'s cells on the pool in chunks, in index order, appending each to the
/// images file (when given) and to `rows`.
fn evaluate_into(
    plan: &GraphPlan,
    options: &CellMapOptions,
    todo: &[usize],
    threads: usize,
    images: Option<&PathBuf>,
    signature: &str,
    rows: &mut images::Rows,
) -> anyhow::Result<()> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let mut appender = images
        .map(|p| images::Appender::open(p, signature))
        .transpose()?;
    let bar = ProgressBar::with_draw_target(Some(todo.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cells  {per_sec}  ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    for chunk in todo.chunks(512) {
        let done: Vec<Vec<u32>> = pool.install(|| {
            chunk
                .par_iter()
                .map(|&c| cellmap::evaluate(plan, plan.grid(), options, c))
                .collect()
        });
        for (&c, ids) in chunk.iter().zip(done) {
            if let Some(a) = appender.as_mut() {
                a.push(plan.grid(), c, &ids)?;
            }
            rows.insert(c, ids);
        }
        bar.inc(chunk.len() as u64);
    }
    bar.finish_and_clear();
    Ok(())
}

/// The output files, created (empty, temporary) before the work.
struct Outputs {
    cells: Option<AtomicFile>,
    graph: Option<AtomicFile>,
    dot: Option<AtomicFile>,
}

impl Outputs {
    fn create(args: &GraphArgs) -> anyhow::Result<Self> {
        let open = |p: &Option<PathBuf>| p.as_deref().map(AtomicFile::create).transpose();
        Ok(Self {
            cells: open(&args.output)?,
            graph: open(&args.graph)?,
            dot: open(&args.dot)?,
        })
    }

    fn write(
        self,
        args: &GraphArgs,
        map_text: &str,
        name: &str,
        map: &CellMap,
        note: Option<&str>,
    ) -> anyhow::Result<()> {
        if let Some(f) = self.cells {
            f.commit(|w| write_cells(w, map))?;
        }
        if let Some(f) = self.graph {
            let graph = map.graph();
            let doc = serde_json::json!({
                "scenario": name,
                "map": map_text,
                "samples": map.samples,
                "note": note,
                "axes": serde_json::to_value(map.grid.axes())?,
                "nodes": serde_json::to_value(&graph.nodes)?,
                "edges": serde_json::to_value(&graph.edges)?,
            });
            let text = serde_json::to_string_pretty(&doc).context("--graph: cannot serialise")?;
            f.commit(|w| writeln!(w, "{text}"))?;
        }
        if let Some(f) = self.dot {
            let dot = map.graph().to_dot();
            f.commit(|w| w.write_all(dot.as_bytes()))?;
        }
        if let Some(png) = &args.png {
            draw::save(png, name, map)?;
        }
        Ok(())
    }
}

/// The cells CSV, in cell order.
fn write_cells(w: &mut dyn Write, map: &CellMap) -> std::io::Result<()> {
    let grid = &map.grid;
    let dims = ["i", "j", "k"];
    let mut header: Vec<String> = vec!["cell".into()];
    header.extend(dims[..grid.dim()].iter().map(|d| d.to_string()));
    header.extend(grid.axes().iter().map(|a| a.key.clone()));
    header.extend(
        [
            "image", "group", "kind", "steps", "node", "label", "boundary",
        ]
        .map(String::from),
    );
    w.write_all(csv_line(&header).as_bytes())?;
    for (c, cell) in map.cells.iter().enumerate() {
        let coords = grid.coords(c);
        let mut row: Vec<String> = vec![c.to_string()];
        row.extend(coords[..grid.dim()].iter().map(|i| i.to_string()));
        row.extend(grid.centre(c).into_iter().map(num));
        row.push(match cell.image {
            Target::Cell(d) => d.to_string(),
            Target::Sink(s) => s.name().to_string(),
        });
        row.push(cell.group.to_string());
        row.push(cell.kind.name().into());
        row.push(cell.steps.to_string());
        row.push(cell.node.to_string());
        row.push(map.nodes[cell.node as usize].label.clone());
        row.push(cell.boundary.to_string());
        w.write_all(csv_line(&row).as_bytes())?;
    }
    Ok(())
}

/// Nodes, their domains and the edges, one line each.
fn summary(
    out: &mut dyn Write,
    map: &CellMap,
    computed: usize,
    resumed: usize,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "{} cells ({computed} evaluated, {resumed} resumed), {} nodes, {} edges",
        map.grid.len(),
        map.nodes.len(),
        map.edges.len()
    )?;
    for n in &map.nodes {
        let state = n
            .state
            .as_ref()
            .map(|s| {
                s.iter()
                    .map(|v| format!("{v:.5}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        writeln!(
            out,
            "  node {} {:<14} {:>8} cells  kind {}  cell period {}  state ({state})",
            n.id,
            n.label,
            n.cells,
            n.kind.name(),
            n.cell_period
        )?;
    }
    for e in &map.edges {
        let push = |p: Option<f64>| p.map_or("-".to_string(), |v| format!("{v:.4}"));
        let (a, b) = (&map.nodes[e.a].label, &map.nodes[e.b].label);
        writeln!(
            out,
            "  edge {a} -- {b}: {} shared faces, min_push {a} -> {b} {}, {b} -> {a} {}",
            e.shared_faces,
            push(e.min_push),
            push(e.min_push_back)
        )?;
    }
    Ok(())
}
