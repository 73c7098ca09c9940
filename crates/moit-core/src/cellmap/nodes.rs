//! From periodic groups to nodes: merging the groups that are one attractor, labelling
//! each node by iterating the map from its representative state, and the simple cell
//! mapping's domains.
//!
//! ```text
//!   1. groups whose periodic cells share a face are merged (a fixed point on a cell
//!      corner gives one group per corner cell; a ring of cells gives many)
//!   2. from the lowest periodic cell's centre, iterate P (up to refine_steps):
//!        |P(x) - x| < 1e-6 cell widths   -> fixed point at x
//!        x_k = x_{k-p} (p = 2..8)        -> period-p orbit
//!        a sink                          -> the group is spurious: merged into the sink
//!        otherwise                       -> ring (an invariant curve: a limit cycle of a
//!                                           flow seen by its time-T map)
//!      and where the iteration ends (its cell's group) is merged with the group: two
//!      groups whose states converge to the same attractor are one node
//! ```

use serde::Serialize;

use super::grid::CellGrid;
use super::refine::{Ending, orbit_cells, refine};
use super::unravel::unravel;
use super::{Cell, CellKind, CellMap, CellMapOptions, CellSystem, Sink, target_of};

/// What a node's attractor is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeKind {
    /// A fixed point of the map (an equilibrium of a time map, a limit cycle of a flow
    /// seen on its Poincaré section).
    FixedPoint,
    /// A periodic orbit of the map of this period (a period-p gait on a section).
    Periodic(usize),
    /// A closed invariant curve of the map: a limit cycle seen by a time-T map.
    Ring,
    /// The system at rest (a sink that is an attractor).
    Rest,
    /// The fall sink.
    Fall,
    /// The escape sink.
    Escape,
    /// Left the box.
    Outside,
    /// The map failed.
    Error,
}

impl NodeKind {
    /// Its name in files: `fixed point`, `period-2`, `ring`, `rest`, `fall`, `escape`,
    /// `outside`, `error`.
    pub fn name(self) -> String {
        match self {
            NodeKind::FixedPoint => "fixed point".into(),
            NodeKind::Periodic(p) => format!("period-{p}"),
            NodeKind::Ring => "ring".into(),
            NodeKind::Rest => "rest".into(),
            NodeKind::Fall => "fall".into(),
            NodeKind::Escape => "escape".into(),
            NodeKind::Outside => "outside".into(),
            NodeKind::Error => "error".into(),
        }
    }

    /// Whether the node is an attractor (not a terminal outcome): rest is one.
    pub fn is_attractor(self) -> bool {
        matches!(
            self,
            NodeKind::FixedPoint | NodeKind::Periodic(_) | NodeKind::Ring | NodeKind::Rest
        )
    }

    fn of_sink(s: Sink) -> Self {
        match s {
            Sink::Fall => NodeKind::Fall,
            Sink::Escape => NodeKind::Escape,
            Sink::Rest => NodeKind::Rest,
            Sink::Outside => NodeKind::Outside,
            Sink::Error => NodeKind::Error,
        }
    }
}

impl Serialize for NodeKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

/// A node of the motion graph: an attractor (or a sink) and its domain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Node {
    /// Its index in the graph.
    pub id: usize,
    /// A unique label (`fixed point`, `fixed point 2`, or a name the plan gives: `gait`).
    pub label: String,
    /// What the attractor is.
    pub kind: NodeKind,
    /// Cells in its domain.
    pub cells: usize,
    /// Its attractor's cells (the periodic cells; a rest node's rest cell).
    pub attractor_cells: Vec<usize>,
    /// A state on the attractor, in box coordinates (the fixed point, a point of the
    /// orbit or ring, the rest point).
    pub state: Option<Vec<f64>>,
    /// The period of its cells (the shortest periodic group's length).
    pub cell_period: usize,
    /// The time one application of the map takes on the attractor, when known (set by
    /// the plan that drives the map: the gait's step time).
    pub period_s: Option<f64>,
}

/// A disjoint-set forest over group ids.
pub(crate) struct UnionFind(Vec<u32>);

impl UnionFind {
    pub fn new(n: usize) -> Self {
        Self((0..n as u32).collect())
    }
    pub fn find(&mut self, mut a: u32) -> u32 {
        while self.0[a as usize] != a {
            let up = self.0[self.0[a as usize] as usize];
            self.0[a as usize] = up;
            a = up;
        }
        a
    }
    /// Join two sets; the smaller root stays the root (deterministic).
    pub fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.0[hi as usize] = lo;
        }
    }
}

/// The periodic groups (or closed classes) of a map, for labelling.
pub(crate) struct Groups<'a> {
    /// The periodic cells of each group (sinks' groups hold the sink id).
    pub members: &'a [Vec<u32>],
    /// The group of each id (cells, then sinks); `NONE` where a cell is in none.
    pub of: &'a [u32],
    /// Whether each id is on a group's periodic cells.
    pub periodic: &'a [bool],
}

/// No group.
pub(crate) const NONE: u32 = u32::MAX;

/// 1. Merge the groups whose periodic cells share a face.
fn merge_adjacent(grid: &CellGrid, groups: &Groups, uf: &mut UnionFind) {
    let n = grid.len();
    for (g, cells) in groups.members.iter().enumerate() {
        for &c in cells.iter().filter(|&&c| (c as usize) < n) {
            for d in grid.faces(c as usize) {
                let h = groups.of[d];
                if h != NONE && h as usize != g && groups.periodic[d] {
                    uf.union(g as u32, h);
                }
            }
        }
    }
}

/// Each set's representative cell: its periodic cell nearest the centroid of its
/// periodic cells (ties: the lowest id), so that a family of rings (a centre) is
/// iterated from a small inner ring, not from the outermost one near a border.
fn representatives(grid: &CellGrid, groups: &Groups, roots: &[u32]) -> Vec<u32> {
    let n = grid.len();
    let count = groups.members.len();
    let dim = grid.dim();
    let mut sum = vec![0.0; count * dim];
    let mut cells = vec![0usize; count];
    for (g, &root) in roots.iter().enumerate() {
        let r = root as usize;
        for &c in groups.members[g].iter().filter(|&&c| (c as usize) < n) {
            for (k, v) in grid.centre(c as usize).into_iter().enumerate() {
                sum[r * dim + k] += v;
            }
            cells[r] += 1;
        }
    }
    let mut best = vec![(f64::INFINITY, u32::MAX); count];
    for (g, &root) in roots.iter().enumerate() {
        let r = root as usize;
        for &c in groups.members[g].iter().filter(|&&c| (c as usize) < n) {
            let d: f64 = grid
                .centre(c as usize)
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    let w = grid.axes()[k].width();
                    ((v - sum[r * dim + k] / cells[r] as f64) / w).powi(2)
                })
                .sum();
            if (d, c) < best[r] {
                best[r] = (d, c);
            }
        }
    }
    best.into_iter().map(|(_, c)| c).collect()
}

/// Merge the groups that are one attractor and make a node of each set.
/// Returns the node of each group (`NONE` for a group in no node), the nodes (with
/// `cells` still 0), and whether each group was an unstable fixed point merged away
/// (its cells are boundary cells).
pub(crate) fn label<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    groups: &Groups,
) -> (Vec<u32>, Vec<Node>, Vec<bool>) {
    let n = grid.len();
    let count = groups.members.len();
    let mut uf = UnionFind::new(count);
    merge_adjacent(grid, groups, &mut uf);
    // 2. Iterate each set's representative; merge it into where it ends.
    let is_sink_group = |g: usize| groups.members[g].iter().any(|&c| c as usize >= n);
    let roots0: Vec<u32> = (0..count as u32).map(|g| uf.find(g)).collect();
    let lowest = representatives(grid, groups, &roots0);
    let mut own: Vec<Option<(NodeKind, Vec<f64>, bool)>> = vec![None; count];
    let mut unstable = vec![false; count];
    let mut moves = Vec::new();
    for g in 0..count {
        if uf.find(g as u32) as usize != g || is_sink_group(g) || lowest[g] as usize >= n {
            continue;
        }
        let sink_group =
            |s: Sink| groups.of[n + Sink::ALL.iter().position(|k| *k == s).unwrap_or(0)];
        match refine(system, grid, options, grid.centre(lowest[g] as usize)) {
            Ending::Sink(s) => moves.push((g as u32, sink_group(s))),
            Ending::Unstable(away) => {
                unstable[g] = true;
                let h = match away {
                    Ok(z) => grid.cell_of(&z).map_or(NONE, |c| groups.of[c]),
                    Err(s) => sink_group(s),
                };
                moves.push((g as u32, h));
            }
            Ending::Kind(kind, x) => {
                let h = grid.cell_of(&x).map_or(NONE, |z| groups.of[z]);
                let home = h == NONE || uf.find(h) as usize == g;
                if !home {
                    moves.push((g as u32, h));
                }
                own[g] = Some((kind, x, home));
            }
        }
    }
    for (a, b) in moves {
        if b != NONE {
            uf.union(a, b);
        }
    }
    // Groups whose states converged to the same fixed point (within a cell) are one.
    let fixed: Vec<(usize, &Vec<f64>)> = own
        .iter()
        .enumerate()
        .filter_map(|(g, o)| match o {
            Some((NodeKind::FixedPoint, x, _)) => Some((g, x)),
            _ => None,
        })
        .collect();
    for (i, (g, x)) in fixed.iter().enumerate() {
        for (h, y) in &fixed[i + 1..] {
            let same = x
                .iter()
                .zip(y.iter())
                .zip(grid.axes())
                .all(|((a, b), ax)| (a - b).abs() <= ax.width());
            if same {
                uf.union(*g as u32, *h as u32);
            }
        }
    }
    let (node_of_group, nodes) = make_nodes(system, grid, options, groups, &mut uf, &own);
    // Every group of an unstable set was merged away with it.
    let unstable: Vec<bool> = (0..count).map(|g| unstable[roots0[g] as usize]).collect();
    (node_of_group, nodes, unstable)
}

/// The merged sets' groups, in order of each set's lowest cell.
fn sets_of(groups: &Groups, uf: &mut UnionFind) -> Vec<Vec<usize>> {
    let mut sets: Vec<Vec<usize>> = Vec::new();
    let mut set_of_root = std::collections::BTreeMap::new();
    for g in 0..groups.members.len() {
        let r = uf.find(g as u32);
        let k = *set_of_root.entry(r).or_insert_with(|| {
            sets.push(Vec::new());
            sets.len() - 1
        });
        sets[k].push(g);
    }
    let first_cell = |members: &[usize]| {
        members
            .iter()
            .flat_map(|&g| groups.members[g].iter().copied())
            .min()
            .unwrap_or(u32::MAX)
    };
    sets.sort_by_key(|m| first_cell(m));
    sets
}

/// One node per merged set, in order of the set's lowest cell (sinks last).
fn make_nodes<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    groups: &Groups,
    uf: &mut UnionFind,
    own: &[Option<(NodeKind, Vec<f64>, bool)>],
) -> (Vec<u32>, Vec<Node>) {
    let n = grid.len();
    let count = groups.members.len();
    let sets = sets_of(groups, uf);
    let mut node_of_group = vec![NONE; count];
    let mut nodes = Vec::with_capacity(sets.len());
    for members in &sets {
        let id = nodes.len();
        for &g in members {
            node_of_group[g] = id as u32;
        }
        let sink = members
            .iter()
            .flat_map(|&g| groups.members[g].iter())
            .find(|&&c| c as usize >= n)
            .map(|&c| Sink::ALL[c as usize - n]);
        let mut attractor_cells: Vec<usize> = members
            .iter()
            .flat_map(|&g| groups.members[g].iter().copied())
            .filter(|&c| (c as usize) < n)
            .map(|c| c as usize)
            .collect();
        attractor_cells.sort_unstable();
        let mut cell_period = members
            .iter()
            .filter(|&&g| !groups.members[g].is_empty())
            .map(|&g| groups.members[g].len())
            .min()
            .unwrap_or(1);
        // The set's label comes from a member that ended on its own set (consistent),
        // else from the lowest member iterated.
        let consistent = members
            .iter()
            .find(|&&g| matches!(own[g], Some((_, _, true))))
            .or_else(|| members.iter().find(|&&g| own[g].is_some()));
        let (kind, state) = match (sink, consistent) {
            (Some(s), _) => {
                let state = (s == Sink::Rest).then(|| system.rest_point()).flatten();
                if let Some(p) = &state {
                    attractor_cells = vec![grid.nearest_cell(p)];
                }
                (NodeKind::of_sink(s), state)
            }
            (None, Some(&g)) => {
                let (k, x, _) = own[g].clone().unwrap_or((NodeKind::Ring, Vec::new(), true));
                let orbit = orbit_cells(system, grid, options, k, &x);
                for c in &orbit {
                    if let Err(at) = attractor_cells.binary_search(c) {
                        attractor_cells.insert(at, *c);
                    }
                }
                if !orbit.is_empty() {
                    cell_period = orbit.len();
                }
                (k, Some(x))
            }
            (None, None) => (NodeKind::Ring, None),
        };
        nodes.push(Node {
            id,
            label: String::new(),
            kind,
            cells: 0,
            attractor_cells,
            state,
            cell_period: if sink.is_some() { 1 } else { cell_period },
            period_s: None,
        });
    }
    (node_of_group, nodes)
}

/// Drop the nodes with no cells, renumber (attractors first, then sinks), and give each
/// a unique label. Returns the nodes and each old node's new id (`NONE` if dropped).
pub(crate) fn finish(nodes: Vec<Node>, cell_node: &mut [u32]) -> (Vec<Node>, Vec<u32>) {
    let mut counts = vec![0usize; nodes.len()];
    for &k in cell_node.iter() {
        counts[k as usize] += 1;
    }
    let mut renumber = vec![NONE; nodes.len()];
    let mut kept: Vec<Node> = Vec::new();
    for (old, mut node) in nodes.into_iter().enumerate() {
        if counts[old] == 0 {
            continue;
        }
        renumber[old] = kept.len() as u32;
        node.id = kept.len();
        node.cells = counts[old];
        kept.push(node);
    }
    for k in cell_node.iter_mut() {
        *k = renumber[*k as usize];
    }
    // Sinks after the attractors, in sink order.
    let mut order: Vec<usize> = (0..kept.len()).collect();
    order.sort_by_key(|&i| {
        (
            !kept[i].kind.is_attractor() || kept[i].kind == NodeKind::Rest,
            i,
        )
    });
    let mut back = vec![0u32; kept.len()];
    for (new, &old) in order.iter().enumerate() {
        back[old] = new as u32;
    }
    for k in cell_node.iter_mut() {
        *k = back[*k as usize];
    }
    let mapping = renumber
        .iter()
        .map(|&r| if r == NONE { NONE } else { back[r as usize] })
        .collect();
    let mut sorted: Vec<Node> = order.iter().map(|&i| kept[i].clone()).collect();
    for (i, node) in sorted.iter_mut().enumerate() {
        node.id = i;
    }
    unique_labels(&mut sorted);
    (sorted, mapping)
}

/// `fixed point`, or `fixed point 1`, `fixed point 2`, ... when the kind repeats.
fn unique_labels(nodes: &mut [Node]) {
    let names: Vec<String> = nodes.iter().map(|n| n.kind.name()).collect();
    let mut seen = std::collections::BTreeMap::<String, usize>::new();
    for (node, name) in nodes.iter_mut().zip(&names) {
        let total = names.iter().filter(|m| *m == name).count();
        let k = seen.entry(name.clone()).or_insert(0);
        *k += 1;
        node.label = if total > 1 {
            format!("{name} {k}")
        } else {
            name.clone()
        };
    }
}

/// The simple cell mapping: unravel, merge, label, domains, edges.
pub(crate) fn simple<S: CellSystem + ?Sized>(
    system: &S,
    grid: CellGrid,
    options: &CellMapOptions,
    images: &[u32],
) -> CellMap {
    let n = grid.len();
    let mut image: Vec<u32> = images.to_vec();
    image.extend((n..n + Sink::ALL.len()).map(|s| s as u32));
    let u = unravel(&image);
    let groups = Groups {
        members: &u.groups,
        of: &u.group,
        periodic: &u.periodic,
    };
    let (node_of_group, nodes, unstable) = label(system, &grid, options, &groups);
    let mut cell_node: Vec<u32> = (0..n).map(|c| node_of_group[u.group[c] as usize]).collect();
    let (nodes, _) = finish(nodes, &mut cell_node);
    let cells: Vec<Cell> = (0..n)
        .map(|c| Cell {
            image: target_of(&grid, image[c]),
            group: u.group[c],
            kind: CellKind::of(&grid, image[c], u.periodic[c]),
            steps: u.steps[c],
            node: cell_node[c],
            // Cells that fed an unstable fixed point sit on its stable manifold.
            boundary: unstable[u.group[c] as usize],
        })
        .collect();
    CellMap::assemble(grid, 1, cells, nodes, Vec::new())
}
