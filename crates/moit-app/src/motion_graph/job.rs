//! The motion graph's computation on a background thread: the plan (for a section map
//! this finds the scenario's cycle), every cell's images on worker threads in chunks,
//! then the core's `CellMap::build` and the plan's labels.
//!
//! Each cell's images depend on the cell alone, and the chunks are put back in index
//! order, so the map is the same whatever the number of threads and whichever finishes
//! first: the same as the core's sequential `CellMap::compute`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::time::Instant;

use moit_core::cellmap::{self, CellGrid, CellMap, CellMapOptions, MotionGraph};
use moit_core::graph_plan::{GraphAxis, GraphPlan, MapKind};
use moit_core::scenario::Scenario;

/// Cells a worker takes at a time: small enough that the progress bar moves and a
/// cancel is seen soon, large enough that the shared counter is not contended.
const CHUNK: usize = 32;

/// A finished motion graph, with the plan that made it (to turn a cell into a state).
pub struct GraphResult {
    /// The plan: the grid, the map, and `state_at` for the clicks.
    pub plan: GraphPlan,
    /// The labelled cell map.
    pub map: CellMap,
    /// Its nodes and edges.
    pub graph: MotionGraph,
    /// The scenario it was computed for (its parameters at the time).
    pub scenario: Scenario,
    /// Wall time of the computation (seconds).
    pub seconds: f64,
    /// The plan's warning that the box is a slice of the section (computed once here,
    /// not every frame).
    pub note: Option<String>,
}

/// What a computation is doing, shared with its threads.
#[derive(Default)]
pub struct Progress {
    /// Cells evaluated so far.
    pub done: AtomicUsize,
    /// Cells in the grid (0 while the plan is being made).
    pub total: AtomicUsize,
    /// Set to stop the computation.
    pub cancel: AtomicBool,
    /// Every cell evaluated: the attractors are being labelled.
    pub building: AtomicBool,
}

/// One computation in flight.
pub(super) struct Job {
    pub(super) progress: Arc<Progress>,
    rx: Receiver<Result<GraphResult, String>>,
}

impl Job {
    /// Start computing the motion graph of `scenario` over `axes` by `map`.
    pub(super) fn start(
        scenario: Scenario,
        axes: Vec<GraphAxis>,
        map: MapKind,
        options: CellMapOptions,
    ) -> Result<Self, String> {
        let progress = Arc::new(Progress::default());
        let shared = Arc::clone(&progress);
        let (tx, rx) = mpsc::channel();
        std::thread::Builder::new()
            .name("moit-motion-graph".into())
            .spawn(move || {
                let result = compute(scenario, &axes, map, &options, &shared);
                // The window may be gone (the app closed): nothing to report to then.
                let _ = tx.send(result);
            })
            .map_err(|e| format!("could not start a thread: {e}"))?;
        Ok(Self { progress, rx })
    }

    /// The result, once there is one.
    pub(super) fn poll(&self) -> Option<Result<GraphResult, String>> {
        match self.rx.try_recv() {
            Ok(result) => Some(result),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => {
                Some(Err("the motion graph's computation panicked".into()))
            }
        }
    }
}

fn compute(
    scenario: Scenario,
    axes: &[GraphAxis],
    map: MapKind,
    options: &CellMapOptions,
    progress: &Progress,
) -> Result<GraphResult, String> {
    let started = Instant::now();
    let plan = GraphPlan::new(scenario.clone(), axes, map).map_err(|e| e.to_string())?;
    let grid = plan.grid().clone();
    progress.total.store(grid.len(), Ordering::Relaxed);
    let images = evaluate_cells(&plan, &grid, options, progress)?;
    progress.building.store(true, Ordering::Relaxed);
    let map = plan.label(CellMap::build(&plan, grid, options, &images));
    let graph = map.graph();
    let note = plan.note();
    Ok(GraphResult {
        note,
        plan,
        map,
        graph,
        scenario,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Worker threads: the cores less one (the UI and the running model keep one).
fn workers() -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .saturating_sub(1)
        .max(1)
}

/// Every cell's sample targets, cell after cell (as `CellMap::build` wants them).
fn evaluate_cells(
    plan: &GraphPlan,
    grid: &CellGrid,
    options: &CellMapOptions,
    progress: &Progress,
) -> Result<Vec<u32>, String> {
    let n = grid.len();
    let chunks = n.div_ceil(CHUNK);
    let next = AtomicUsize::new(0);
    let mut parts: Vec<Option<Vec<u32>>> = vec![None; chunks];
    let mut panicked = false;
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers())
            .map(|_| s.spawn(|| worker(plan, grid, options, progress, &next, chunks)))
            .collect();
        for h in handles {
            match h.join() {
                Ok(done) => done.into_iter().for_each(|(c, ids)| parts[c] = Some(ids)),
                Err(_) => panicked = true,
            }
        }
    });
    if progress.cancel.load(Ordering::Relaxed) {
        return Err("cancelled".into());
    }
    if panicked {
        return Err("a cell's evaluation panicked".into());
    }
    let parts: Option<Vec<Vec<u32>>> = parts.into_iter().collect();
    parts
        .map(|p| p.concat())
        .ok_or_else(|| "some cells were not evaluated".into())
}

/// Take chunks until none is left (or the computation is cancelled); returns each
/// chunk's index with its cells' targets.
fn worker(
    plan: &GraphPlan,
    grid: &CellGrid,
    options: &CellMapOptions,
    progress: &Progress,
    next: &AtomicUsize,
    chunks: usize,
) -> Vec<(usize, Vec<u32>)> {
    let mut done = Vec::new();
    let n = grid.len();
    loop {
        let c = next.fetch_add(1, Ordering::Relaxed);
        if c >= chunks {
            return done;
        }
        let mut ids = Vec::new();
        for cell in c * CHUNK..((c + 1) * CHUNK).min(n) {
            if progress.cancel.load(Ordering::Relaxed) {
                return done;
            }
            ids.extend(cellmap::evaluate(plan, grid, options, cell));
            progress.done.fetch_add(1, Ordering::Relaxed);
        }
        done.push((c, ids));
    }
}
