//! The generalised cell mapping (Hsu 1987, ch. 10-11): `s^dim` samples per cell give
//! transition probabilities; the closed communicating classes of that Markov chain are the
//! attractors, and each cell's absorption probabilities say where it ends.
//!
//! ```text
//!   P(c -> d)      = (samples of c whose image is in d) / s^dim
//!   classes        strongly connected components (Tarjan, iterative); closed = no
//!                  probability leaves it: an attractor (merged and labelled as in the
//!                  simple mapping)
//!   absorption     p_c(A) = sum_d P(c -> d) p_d(A), solved class by class in Tarjan's
//!                  order (every class a class reaches is done before it): one cell by
//!                  division by 1 - P(c -> c), a larger class by Gauss-Seidel
//!   domain(c)      the likeliest node; boundary cell: a second node above 1e-9
//! ```

use super::grid::CellGrid;
use super::nodes::{Groups, NONE, finish, label};
use super::{Cell, CellKind, CellMap, CellMapOptions, CellSystem, Sink, target_of};

/// Sparse transition probabilities, row by row (cells, then the sinks' self loops).
struct Chain {
    start: Vec<usize>,
    to: Vec<u32>,
    p: Vec<f64>,
}

impl Chain {
    fn new(n: usize, m: usize, images: &[u32]) -> Self {
        let total = n + Sink::ALL.len();
        let mut chain = Chain {
            start: Vec::with_capacity(total + 1),
            to: Vec::new(),
            p: Vec::new(),
        };
        let mut row = Vec::with_capacity(m);
        for id in 0..total {
            chain.start.push(chain.to.len());
            if id >= n {
                chain.to.push(id as u32);
                chain.p.push(1.0);
                continue;
            }
            row.clear();
            row.extend_from_slice(&images[id * m..(id + 1) * m]);
            row.sort_unstable();
            let mut k = 0;
            while k < row.len() {
                let run = row[k..].iter().take_while(|&&t| t == row[k]).count();
                chain.to.push(row[k]);
                chain.p.push(run as f64 / m as f64);
                k += run;
            }
        }
        chain.start.push(chain.to.len());
        chain
    }

    fn row(&self, v: usize) -> std::ops::Range<usize> {
        self.start[v]..self.start[v + 1]
    }
}

/// Strongly connected components in Tarjan's emission order (each after all it reaches).
fn components(chain: &Chain, total: usize) -> (Vec<u32>, Vec<Vec<u32>>) {
    const UNDEF: u32 = u32::MAX;
    let mut index = vec![UNDEF; total];
    let mut low = vec![0u32; total];
    let mut on_stack = vec![false; total];
    let mut comp = vec![UNDEF; total];
    let mut comps: Vec<Vec<u32>> = Vec::new();
    let mut stack: Vec<u32> = Vec::new();
    let mut call: Vec<(u32, usize)> = Vec::new();
    let mut counter = 0u32;
    for s in 0..total {
        if index[s] != UNDEF {
            continue;
        }
        index[s] = counter;
        low[s] = counter;
        counter += 1;
        stack.push(s as u32);
        on_stack[s] = true;
        call.push((s as u32, chain.start[s]));
        while let Some(&mut (v, ref mut pos)) = call.last_mut() {
            let v = v as usize;
            if *pos < chain.start[v + 1] {
                let w = chain.to[*pos] as usize;
                *pos += 1;
                if index[w] == UNDEF {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w as u32);
                    on_stack[w] = true;
                    call.push((w as u32, chain.start[w]));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            call.pop();
            if let Some(&(u, _)) = call.last() {
                low[u as usize] = low[u as usize].min(low[v]);
            }
            if low[v] == index[v] {
                let id = comps.len() as u32;
                let mut members = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w as usize] = false;
                    comp[w as usize] = id;
                    members.push(w);
                    if w as usize == v {
                        break;
                    }
                }
                members.sort_unstable();
                comps.push(members);
            }
        }
    }
    (comp, comps)
}

/// Absorption probabilities into `k` nodes, per id (dense, `k` per id).
fn absorb(chain: &Chain, comps: &[Vec<u32>], closed_node: &[u32], k: usize) -> Vec<f64> {
    let total = chain.start.len() - 1;
    let mut p = vec![0.0; total * k];
    let mut acc = vec![0.0; k];
    for (ci, members) in comps.iter().enumerate() {
        if closed_node[ci] != NONE {
            for &v in members {
                p[v as usize * k + closed_node[ci] as usize] = 1.0;
            }
            continue;
        }
        let sweeps = if members.len() == 1 { 1 } else { 10_000 };
        for _ in 0..sweeps {
            let mut change: f64 = 0.0;
            for &v in members {
                let v = v as usize;
                acc.iter_mut().for_each(|a| *a = 0.0);
                let mut stay = 0.0;
                for e in chain.row(v) {
                    let w = chain.to[e] as usize;
                    if w == v {
                        stay += chain.p[e];
                        continue;
                    }
                    for (a, pw) in acc.iter_mut().zip(&p[w * k..(w + 1) * k]) {
                        *a += chain.p[e] * pw;
                    }
                }
                let scale = if stay < 1.0 { 1.0 / (1.0 - stay) } else { 0.0 };
                for (j, a) in acc.iter().enumerate() {
                    let new = a * scale;
                    change = change.max((new - p[v * k + j]).abs());
                    p[v * k + j] = new;
                }
            }
            if change < 1e-13 {
                break;
            }
        }
    }
    p
}

/// The closed classes (no probability leaves them): their ids among the components,
/// their cells, the class of each id (`NONE` outside them) and whether it is in one.
#[allow(clippy::type_complexity)]
fn closed_classes(
    chain: &Chain,
    comp: &[u32],
    comps: &[Vec<u32>],
    total: usize,
) -> (Vec<usize>, Vec<Vec<u32>>, Vec<u32>, Vec<bool>) {
    let closed = |ci: usize| {
        comps[ci].iter().all(|&v| {
            chain
                .row(v as usize)
                .all(|e| comp[chain.to[e] as usize] == ci as u32)
        })
    };
    let class_ids: Vec<usize> = (0..comps.len()).filter(|&c| closed(c)).collect();
    let members: Vec<Vec<u32>> = class_ids.iter().map(|&c| comps[c].clone()).collect();
    let mut of = vec![NONE; total];
    let mut periodic = vec![false; total];
    for (g, ms) in members.iter().enumerate() {
        for &v in ms {
            of[v as usize] = g as u32;
            periodic[v as usize] = true;
        }
    }
    (class_ids, members, of, periodic)
}

/// The generalised cell mapping: chain, classes, nodes, absorption, domains, edges.
pub(crate) fn generalised<S: CellSystem + ?Sized>(
    system: &S,
    grid: CellGrid,
    options: &CellMapOptions,
    images: &[u32],
) -> CellMap {
    let n = grid.len();
    let m = options.samples_per_cell(&grid);
    let total = n + Sink::ALL.len();
    let chain = Chain::new(n, m, images);
    let (comp, comps) = components(&chain, total);
    let (class_ids, members, of, periodic) = closed_classes(&chain, &comp, &comps, total);
    let groups = Groups {
        members: &members,
        of: &of,
        periodic: &periodic,
    };
    let (node_of_group, nodes, _) = label(system, &grid, options, &groups);
    let k = nodes.len();
    let mut closed_node = vec![NONE; comps.len()];
    for (g, &c) in class_ids.iter().enumerate() {
        closed_node[c] = node_of_group[g];
    }
    let p = absorb(&chain, &comps, &closed_node, k);
    let likeliest = |c: usize| {
        let row = &p[c * k..(c + 1) * k];
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| row[b].total_cmp(&row[a]).then(a.cmp(&b)));
        (order[0], order.get(1).copied().filter(|&j| row[j] > 1e-9))
    };
    let mut cell_node: Vec<u32> = (0..n).map(|c| likeliest(c).0 as u32).collect();
    let (nodes, mapping) = finish(nodes, &mut cell_node);
    let absorption: Vec<Vec<(u32, f64)>> = (0..n)
        .map(|c| {
            (0..k)
                .filter(|&j| p[c * k + j] > 1e-9 && mapping[j] != NONE)
                .map(|j| (mapping[j], p[c * k + j]))
                .collect()
        })
        .collect();
    let cells: Vec<Cell> = (0..n)
        .map(|c| Cell {
            image: target_of(&grid, images[c * m]),
            group: comp[c],
            kind: CellKind::of(&grid, images[c * m], periodic[c]),
            steps: 0,
            node: cell_node[c],
            boundary: likeliest(c).1.is_some(),
        })
        .collect();
    let mut map = CellMap::assemble(grid, options.samples.max(1), cells, nodes, absorption);
    boundary_edges(&mut map);
    map
}

/// Count each pair's boundary cells and their tipping probability (the mean absorption
/// into the less likely of the two), adding edges for pairs that share no face.
fn boundary_edges(map: &mut CellMap) {
    let mut pairs = std::collections::BTreeMap::<(usize, usize), (usize, f64)>::new();
    for (c, cell) in map.cells.iter().enumerate() {
        if !cell.boundary {
            continue;
        }
        let mut row = map.absorption[c].clone();
        row.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
        if row.len() < 2 {
            continue;
        }
        let (a, b) = (row[0].0 as usize, row[1].0 as usize);
        let entry = pairs.entry((a.min(b), a.max(b))).or_insert((0, 0.0));
        entry.0 += 1;
        entry.1 += row[1].1;
    }
    for ((a, b), (count, sum)) in pairs {
        let tipping = Some(sum / count as f64);
        match map.edges.iter_mut().find(|e| e.a == a && e.b == b) {
            Some(e) => {
                e.boundary_cells = count;
                e.tipping = tipping;
            }
            None => {
                let mut e = super::graph::Edge::transition(a, b, "boundary");
                e.transition = None;
                e.boundary_cells = count;
                e.tipping = tipping;
                map.edges.push(e);
            }
        }
    }
    map.edges.sort_by_key(|e| (e.a, e.b));
}
