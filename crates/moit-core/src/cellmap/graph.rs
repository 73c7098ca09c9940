//! The motion graph (thesis 5.2.1, figs 5.3 and 5.4): edges between domains that share a
//! face, the smallest push across each border, Graphviz output, paths between nodes.
//!
//! ```text
//!   shared_faces(a, b) = #{ (c, d) face neighbours : node(c) = a, node(d) = b }
//!   min_push(a -> b)   = min over a's attractor points x and b's cells d with the same
//!                        non-velocity cell indices as x of  | gap(x, d) |,
//!                        gap_k = distance from x_k to d's interval on velocity axis k
//! ```
//! `min_push` is the "small action" of fig 5.5: a velocity-only change that puts the
//! state into the neighbour's domain (measured to the cell's near face, so it is exact to
//! a cell). A fixed point's (or rest point's) own state is used when known, else the
//! centres of its periodic cells.

use std::collections::{BTreeMap, VecDeque};
use std::fmt::Write;

use serde::Serialize;

use super::CellMap;
use super::nodes::{Node, NodeKind};

/// An edge of the motion graph: two nodes whose domains border.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Edge {
    /// One node (the lower id).
    pub a: usize,
    /// The other node.
    pub b: usize,
    /// Cell faces the two domains share (0 for an edge a transition adds).
    pub shared_faces: usize,
    /// Smallest velocity-only change from a's attractor into b's domain (`None` without
    /// velocity axes, or when no cell of b lies along them).
    pub min_push: Option<f64>,
    /// That change, per axis (0 on the other axes).
    pub push: Option<Vec<f64>>,
    /// Smallest velocity-only change from b's attractor into a's domain.
    pub min_push_back: Option<f64>,
    /// That change, per axis.
    pub push_back: Option<Vec<f64>>,
    /// Boundary cells split between a and b (generalised mapping).
    pub boundary_cells: usize,
    /// Mean probability that a boundary cell of the pair whose likeliest end is a ends
    /// in b instead (generalised mapping): how likely the border tips a state over.
    pub tipping: Option<f64>,
    /// The transition that performs the move, when one is known (`stop`, `go`, `push`).
    pub transition: Option<String>,
}

impl Edge {
    /// An edge between two nodes that only a transition makes (no shared faces).
    pub fn transition(a: usize, b: usize, label: &str) -> Self {
        Self {
            a: a.min(b),
            b: a.max(b),
            shared_faces: 0,
            min_push: None,
            push: None,
            min_push_back: None,
            push_back: None,
            boundary_cells: 0,
            tipping: None,
            transition: Some(label.to_string()),
        }
    }
}

/// The shared faces of every pair of domains, and the pushes across each border.
pub(crate) fn edges(map: &CellMap) -> Vec<Edge> {
    let grid = &map.grid;
    let mut faces: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for c in 0..grid.len() {
        let a = map.cells[c].node as usize;
        for d in grid.upper_faces(c) {
            let b = map.cells[d].node as usize;
            if a != b {
                *faces.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
    }
    faces
        .into_iter()
        .map(|((a, b), shared_faces)| {
            let push = min_push(map, a, b);
            let back = min_push(map, b, a);
            Edge {
                a,
                b,
                shared_faces,
                min_push: push.as_ref().map(|p| norm(p)),
                push,
                min_push_back: back.as_ref().map(|p| norm(p)),
                push_back: back,
                boundary_cells: 0,
                tipping: None,
                transition: None,
            }
        })
        .collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The smallest velocity-only change from `from`'s attractor into `to`'s domain.
pub(crate) fn min_push(map: &CellMap, from: usize, to: usize) -> Option<Vec<f64>> {
    let grid = &map.grid;
    let axes = grid.axes();
    let velocity: Vec<usize> = (0..axes.len()).filter(|&k| axes[k].velocity).collect();
    let node = &map.nodes[from];
    if velocity.is_empty() {
        return None;
    }
    let points: Vec<Vec<f64>> = match (&node.state, node.kind) {
        (Some(x), NodeKind::FixedPoint | NodeKind::Rest) if x.len() == axes.len() => {
            vec![x.clone()]
        }
        _ => node
            .attractor_cells
            .iter()
            .map(|&c| grid.centre(c))
            .collect(),
    };
    let span: usize = velocity.iter().map(|&k| axes[k].n).product();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for x in &points {
        let home = grid.coords(grid.nearest_cell(x));
        for m in 0..span {
            let mut c = home;
            let mut rest = m;
            for &k in &velocity {
                c[k] = rest % axes[k].n;
                rest /= axes[k].n;
            }
            let d = grid.cell_at(c);
            if map.cells[d].node as usize != to {
                continue;
            }
            let mut delta = vec![0.0; axes.len()];
            for &k in &velocity {
                let lo = axes[k].lo + c[k] as f64 * axes[k].width();
                let hi = lo + axes[k].width();
                delta[k] = if x[k] < lo {
                    lo - x[k]
                } else if x[k] > hi {
                    hi - x[k]
                } else {
                    0.0
                };
            }
            let size = norm(&delta);
            if best.as_ref().is_none_or(|(b, _)| size < *b) {
                best = Some((size, delta));
            }
        }
    }
    best.map(|(_, d)| d)
}

/// A motion graph: nodes (attractors and sinks) and the edges between them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionGraph {
    /// The nodes, by id.
    pub nodes: Vec<Node>,
    /// The edges (each pair once, `a < b`).
    pub edges: Vec<Edge>,
}

impl MotionGraph {
    /// The node with a label.
    pub fn node(&self, label: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.label == label)
    }

    /// The neighbours of a node, in id order.
    pub fn neighbours(&self, node: usize) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .edges
            .iter()
            .filter_map(|e| match (e.a == node, e.b == node) {
                (true, _) => Some(e.b),
                (_, true) => Some(e.a),
                _ => None,
            })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The edge between two nodes.
    pub fn edge(&self, a: usize, b: usize) -> Option<&Edge> {
        let (lo, hi) = (a.min(b), a.max(b));
        self.edges.iter().find(|e| e.a == lo && e.b == hi)
    }

    /// The shortest path (fewest edges) from one node to another, both included; the
    /// lowest ids win ties, so the path is the same every time. Paths do not pass
    /// through terminal nodes (fall, escape, outside, error): nothing leaves them.
    pub fn path(&self, from: usize, to: usize) -> Option<Vec<usize>> {
        if from >= self.nodes.len() || to >= self.nodes.len() {
            return None;
        }
        if from == to {
            return Some(vec![from]);
        }
        if !self.nodes[from].kind.is_attractor() {
            return None;
        }
        let mut before = vec![usize::MAX; self.nodes.len()];
        before[from] = from;
        let mut queue = VecDeque::from([from]);
        while let Some(n) = queue.pop_front() {
            if n == to {
                break;
            }
            if !self.nodes[n].kind.is_attractor() {
                continue;
            }
            for m in self.neighbours(n) {
                if before[m] == usize::MAX {
                    before[m] = n;
                    queue.push_back(m);
                }
            }
        }
        if before[to] == usize::MAX {
            return None;
        }
        let mut path = vec![to];
        while *path.last()? != from {
            path.push(before[*path.last()?]);
        }
        path.reverse();
        Some(path)
    }

    /// Add another graph's nodes (renumbered after this one's) and edges; nodes with the
    /// same terminal kind (both graphs' `fall`) become one. Returns the new id of each of
    /// the other graph's nodes.
    pub fn absorb(&mut self, other: MotionGraph) -> Vec<usize> {
        let mut ids = Vec::with_capacity(other.nodes.len());
        for mut node in other.nodes {
            let same = (!node.kind.is_attractor())
                .then(|| self.nodes.iter().position(|n| n.kind == node.kind))
                .flatten();
            match same {
                Some(k) => {
                    self.nodes[k].cells += node.cells;
                    ids.push(k);
                }
                None => {
                    node.id = self.nodes.len();
                    ids.push(node.id);
                    self.nodes.push(node);
                }
            }
        }
        for mut e in other.edges {
            let (a, b) = (ids[e.a], ids[e.b]);
            e.a = a.min(b);
            e.b = a.max(b);
            self.edges.push(e);
        }
        ids
    }

    /// The graph in Graphviz dot: attractors as ellipses (labelled with their kind and
    /// domain size), sinks as boxes, edges with their shared faces and pushes.
    pub fn to_dot(&self) -> String {
        let mut s = String::from("graph motion {\n  node [fontname=\"Helvetica\"];\n");
        for n in &self.nodes {
            let shape = if n.kind.is_attractor() {
                "ellipse"
            } else {
                "box"
            };
            let _ = writeln!(
                s,
                "  n{} [label=\"{}\\n{} ({} cells)\", shape={shape}];",
                n.id,
                n.label.replace('"', "'"),
                n.kind.name(),
                n.cells
            );
        }
        for e in &self.edges {
            let mut label = Vec::new();
            if let Some(t) = &e.transition {
                label.push(t.replace('"', "'"));
            }
            if e.shared_faces > 0 {
                label.push(format!("{} faces", e.shared_faces));
            }
            if let Some(p) = e.min_push {
                label.push(format!("push {p:.3}"));
            }
            let _ = writeln!(
                s,
                "  n{} -- n{} [label=\"{}\"];",
                e.a,
                e.b,
                label.join(", ")
            );
        }
        s.push_str("}\n");
        s
    }
}
