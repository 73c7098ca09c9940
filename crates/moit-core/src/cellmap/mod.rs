//! Cell-to-cell mapping (Hsu 1980, 1987): the attractors of a map and their domains of
//! attraction over a box of cells, and the motion graph of thesis 5.2.1 (a node per
//! attractor, an edge where two domains share a face).
//!
//! ```text
//!   box         1 to 3 coordinates of the state (or of a Poincaré section), n cells each
//!   map         P: a point of the box -> a point (maybe outside), or a sink:
//!                 fall, escape, error (terminal outcomes) and rest (an attractor)
//!               a point outside the box is mapped again (up to `reentry` times) before
//!               it counts as "left the box": a time-T map's transient may swing out
//!   simple      image(cell) = the cell holding P(centre); Hsu's unravelling gives each
//!               cell its periodic group, the steps to it, the group's period
//!   merging     groups whose periodic cells share a face are one attractor; then each
//!               attractor's representative state is iterated under P itself: where it
//!               ends (a fixed point, a period-p orbit, a ring, a sink, another group's
//!               cell) labels the node and merges spurious groups into what they feed
//!   generalised s^dim samples per cell give transition probabilities; the closed
//!               communicating classes are the attractors, each cell's absorption
//!               probabilities say where it goes, cells split between two attractors are
//!               boundary cells, and the split is the edge's tipping probability
//!   graph       node per attractor (and per sink reached), edge {a, b} where a cell of
//!               domain a and one of domain b share a face (corners do not count), with
//!               the number of shared faces and min_push: the smallest velocity-only
//!               change taking a's attractor into b's domain (thesis fig 5.5)
//! ```
//!
//! The module is generic: anything that implements [`CellSystem`] (a closure from a point
//! to an [`Image`] does) can be mapped. `moit_core::graph_plan` drives scenarios through
//! it (a time-T flow map, or the model's Poincaré section).
//!
//! ```
//! use moit_core::cellmap::{CellAxis, CellGrid, CellMap, CellMapOptions, Image, NodeKind};
//!
//! // x' = x - x^3 sampled at T = 1 (closed form): attractors at -1 and +1, split at 0.
//! let flow = |p: &[f64]| {
//!     let x = p[0];
//!     let e = (-2.0f64).exp(); // x(T)^2 = 1 / (1 + (1/x^2 - 1) e^{-2T})
//!     Image::Point(vec![x.signum() / (1.0 + (1.0 / (x * x) - 1.0) * e).sqrt()])
//! };
//! let grid = CellGrid::new(vec![CellAxis::new("x", -2.0, 2.0, 40)]).unwrap();
//! let map = CellMap::compute(&flow, grid, &CellMapOptions::default());
//! assert_eq!(map.nodes.len(), 2);
//! assert!(map.nodes.iter().all(|n| n.kind == NodeKind::FixedPoint && n.cells == 20));
//! assert_eq!(map.edges.len(), 1);
//! ```
//!
//! The files: `grid.rs` (the box), `unravel.rs` (Hsu's algorithm), `nodes.rs`
//! (merging and labelling), `gcm.rs` (the generalised mapping), `graph.rs` (edges,
//! `min_push`, Graphviz, paths).

mod gcm;
mod graph;
mod grid;
mod nodes;
mod refine;
mod unravel;

pub use graph::{Edge, MotionGraph};
pub use grid::{BYTES_PER_CELL, CellAxis, CellGrid, MAX_CELLS};
pub use nodes::{Node, NodeKind};

use serde::Serialize;

/// A terminal outcome of the map, one sink cell each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Sink {
    /// The system fell (a walker's hip hit the ground).
    Fall,
    /// The system escaped (a wheel lifted off, a state diverged).
    Escape,
    /// The system came to rest (a Zeno pile-up, a wheel on two spokes): an attractor.
    Rest,
    /// The image left the box and did not come back.
    Outside,
    /// The map could not be evaluated at this point (the reason is in the image).
    Error,
}

impl Sink {
    /// Every sink, in id order.
    pub const ALL: [Sink; 5] = [
        Sink::Fall,
        Sink::Escape,
        Sink::Rest,
        Sink::Outside,
        Sink::Error,
    ];

    /// Its name in files: `fall`, `escape`, `rest`, `outside`, `error`.
    pub fn name(self) -> &'static str {
        match self {
            Sink::Fall => "fall",
            Sink::Escape => "escape",
            Sink::Rest => "rest",
            Sink::Outside => "outside",
            Sink::Error => "error",
        }
    }

    fn index(self) -> usize {
        Sink::ALL.iter().position(|s| *s == self).unwrap_or(0)
    }
}

/// Where the map takes a point.
#[derive(Debug, Clone, PartialEq)]
pub enum Image {
    /// A point (one value per axis; it may lie outside the box).
    Point(Vec<f64>),
    /// A terminal outcome.
    Sink(Sink),
}

/// A map a cell mapping can run on: from a point of the box (one value per axis) to its
/// image. Called from many threads at once, on points in any order.
pub trait CellSystem: Sync {
    /// The image of a point.
    fn image(&self, point: &[f64]) -> Image;

    /// Where a system at rest sits, in box coordinates, when [`Sink::Rest`] is one of its
    /// outcomes (a wheel at rest has speed 0 after its last strike): the rest node's
    /// attractor cell, from which `min_push` is measured.
    fn rest_point(&self) -> Option<Vec<f64>> {
        None
    }
}

impl<F: Fn(&[f64]) -> Image + Sync> CellSystem for F {
    fn image(&self, point: &[f64]) -> Image {
        self(point)
    }
}

/// Where a cell's sample goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Target {
    /// A cell of the grid.
    Cell(usize),
    /// A sink.
    Sink(Sink),
}

/// How a cell mapping runs.
#[derive(Debug, Clone, PartialEq)]
pub struct CellMapOptions {
    /// Samples per axis and cell: 1 is the simple cell mapping (the centre), `s > 1` the
    /// generalised one with `s^dim` samples per cell (default 1).
    pub samples: usize,
    /// Times an image outside the box is mapped again before it counts as having left
    /// (default 20).
    pub reentry: usize,
    /// Iterations of the map from each attractor's representative state, to label it and
    /// merge the groups that are one attractor (default 300).
    pub refine_steps: usize,
}

impl Default for CellMapOptions {
    fn default() -> Self {
        Self {
            samples: 1,
            reentry: 20,
            refine_steps: 300,
        }
    }
}

impl CellMapOptions {
    /// Samples per cell (`samples^dim`).
    pub fn samples_per_cell(&self, grid: &CellGrid) -> usize {
        self.samples.max(1).pow(grid.dim() as u32)
    }
}

/// The image of a point after re-entry: a point inside the box, or a sink.
pub(crate) fn settle<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    point: &[f64],
    reentry: usize,
) -> Result<Vec<f64>, Sink> {
    let mut image = system.image(point);
    for _ in 0..=reentry {
        match image {
            Image::Sink(s) => return Err(s),
            Image::Point(p) => {
                if p.len() != grid.dim() || p.iter().any(|v| !v.is_finite()) {
                    return Err(Sink::Error);
                }
                if grid.cell_of(&p).is_some() {
                    return Ok(p);
                }
                image = system.image(&p);
            }
        }
    }
    Err(Sink::Outside)
}

/// The targets of one cell's samples, as ids (cells `0..len`, then the sinks).
pub fn evaluate<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    cell: usize,
) -> Vec<u32> {
    let n = grid.len();
    grid.samples(cell, options.samples)
        .iter()
        .map(|p| match settle(system, grid, p, options.reentry) {
            Ok(q) => grid.cell_of(&q).unwrap_or(0) as u32,
            Err(s) => (n + s.index()) as u32,
        })
        .collect()
}

/// The id of a target (cells first, then the sinks).
pub fn target_id(grid: &CellGrid, t: Target) -> u32 {
    match t {
        Target::Cell(c) => c as u32,
        Target::Sink(s) => (grid.len() + s.index()) as u32,
    }
}

/// The target of an id.
pub fn target_of(grid: &CellGrid, id: u32) -> Target {
    let n = grid.len();
    let id = id as usize;
    if id < n {
        Target::Cell(id)
    } else {
        Target::Sink(Sink::ALL[(id - n).min(Sink::ALL.len() - 1)])
    }
}

/// What a cell is, in a cell map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CellKind {
    /// On a periodic group (an attractor's cell).
    Periodic,
    /// On its way to a group.
    Transient,
    /// It maps straight into a sink (fall, escape, rest, outside, error).
    Sink,
}

impl CellKind {
    /// A cell whose first image `image` (an id) is a sink, or which lies on a periodic
    /// group (closed class), or neither.
    pub(crate) fn of(grid: &CellGrid, image: u32, periodic: bool) -> Self {
        if image as usize >= grid.len() {
            CellKind::Sink
        } else if periodic {
            CellKind::Periodic
        } else {
            CellKind::Transient
        }
    }

    /// Its name in files.
    pub fn name(self) -> &'static str {
        match self {
            CellKind::Periodic => "periodic",
            CellKind::Transient => "transient",
            CellKind::Sink => "sink",
        }
    }
}

/// One cell of a finished cell map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    /// Where its centre goes (its first sample, for the generalised mapping).
    pub image: Target,
    /// Its periodic group (simple) or communicating class (generalised).
    pub group: u32,
    /// Periodic, transient or straight into a sink.
    pub kind: CellKind,
    /// Steps to its group (simple mapping; 0 for the generalised one).
    pub steps: u32,
    /// The node whose domain it is in (the likeliest, for the generalised mapping).
    pub node: u32,
    /// Whether it is a boundary cell: its absorption is split between two nodes
    /// (generalised mapping only).
    pub boundary: bool,
}

/// A finished cell map: every cell labelled, the attractors as nodes, the graph.
#[derive(Debug, Clone)]
pub struct CellMap {
    /// The box.
    pub grid: CellGrid,
    /// Samples per axis and cell (1: simple cell mapping).
    pub samples: usize,
    /// Every cell, by id.
    pub cells: Vec<Cell>,
    /// The attractors and sinks reached, in order of their first cell.
    pub nodes: Vec<Node>,
    /// Domains that share faces.
    pub edges: Vec<Edge>,
    /// Absorption probabilities per cell, `(node, probability)` with probability > 0
    /// (generalised mapping only; empty for the simple one).
    pub absorption: Vec<Vec<(u32, f64)>>,
}

impl CellMap {
    /// Evaluate every cell's images (one thread) and build the map. Fronts that run
    /// cells on a thread pool call [`evaluate`] per cell and [`CellMap::build`].
    pub fn compute<S: CellSystem + ?Sized>(
        system: &S,
        grid: CellGrid,
        options: &CellMapOptions,
    ) -> CellMap {
        let images: Vec<u32> = (0..grid.len())
            .flat_map(|c| evaluate(system, &grid, options, c))
            .collect();
        Self::build(system, grid, options, &images)
    }

    /// Build the map from every cell's sample targets (`samples_per_cell` ids per cell,
    /// cell after cell, as [`evaluate`] returns them). The system is used only to iterate
    /// each attractor's representative state.
    pub fn build<S: CellSystem + ?Sized>(
        system: &S,
        grid: CellGrid,
        options: &CellMapOptions,
        images: &[u32],
    ) -> CellMap {
        let m = options.samples_per_cell(&grid);
        debug_assert_eq!(images.len(), grid.len() * m);
        if m == 1 {
            nodes::simple(system, grid, options, images)
        } else {
            gcm::generalised(system, grid, options, images)
        }
    }

    /// A map from its labelled cells and nodes, with the edges between the domains.
    pub(crate) fn assemble(
        grid: CellGrid,
        samples: usize,
        cells: Vec<Cell>,
        nodes: Vec<Node>,
        absorption: Vec<Vec<(u32, f64)>>,
    ) -> CellMap {
        let mut map = CellMap {
            grid,
            samples,
            cells,
            nodes,
            edges: Vec::new(),
            absorption,
        };
        map.edges = graph::edges(&map);
        map
    }

    /// The node a point of the box is in (`None` outside the box).
    pub fn node_at(&self, point: &[f64]) -> Option<usize> {
        self.grid
            .cell_of(point)
            .map(|c| self.cells[c].node as usize)
    }

    /// The node with a label.
    pub fn node_named(&self, label: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.label == label)
    }

    /// The edge between two nodes (either order).
    pub fn edge_between(&self, a: usize, b: usize) -> Option<&Edge> {
        let (lo, hi) = (a.min(b), a.max(b));
        self.edges.iter().find(|e| e.a == lo && e.b == hi)
    }

    /// The graph of the nodes and edges (a copy, to join with others or serialise).
    pub fn graph(&self) -> MotionGraph {
        MotionGraph {
            nodes: self.nodes.clone(),
            edges: self.edges.clone(),
        }
    }
}
