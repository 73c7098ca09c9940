//! Labelling an attractor by iterating the map from its representative state: a fixed
//! point (and whether it is stable), a period-p orbit, a ring, or a sink it falls into.

use super::grid::CellGrid;
use super::nodes::NodeKind;
use super::{CellMapOptions, CellSystem, Sink, settle};

/// Where iterating the map from a state ends.
pub(crate) enum Ending {
    Kind(NodeKind, Vec<f64>),
    Sink(Sink),
    /// An unstable fixed point (a saddle or a source the grid's centres happen to sit
    /// on): where a perturbed start goes instead.
    Unstable(Result<Vec<f64>, Sink>),
}

/// Whether a fixed point is stable: starts a quarter cell off it along each axis, both
/// ways, stay within half a cell for 60 iterations. When one leaves, where it went.
fn stability<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    x: &[f64],
) -> Option<Result<Vec<f64>, Sink>> {
    for (k, axis) in grid.axes().iter().enumerate() {
        for sign in [1.0, -1.0] {
            let mut z = x.to_vec();
            z[k] += sign * 0.25 * axis.width();
            for _ in 0..60 {
                match settle(system, grid, &z, options.reentry) {
                    Ok(y) => z = y,
                    Err(s) => return Some(Err(s)),
                }
            }
            let near = z
                .iter()
                .zip(x)
                .zip(grid.axes())
                .all(|((a, b), ax)| (a - b).abs() < 0.5 * ax.width());
            if !near {
                return Some(Ok(z));
            }
        }
    }
    None
}

/// Iterate the map from `x` to label the attractor it is on.
pub(crate) fn refine<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    mut x: Vec<f64>,
) -> Ending {
    let widths: Vec<f64> = grid.axes().iter().map(|a| a.width()).collect();
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .zip(&widths)
            .all(|((u, v), w)| (u - v).abs() < 1e-6 * w)
    };
    let mut history: Vec<Vec<f64>> = Vec::with_capacity(options.refine_steps + 1);
    for _ in 0..options.refine_steps.max(1) {
        match settle(system, grid, &x, options.reentry) {
            Err(s) => return Ending::Sink(s),
            Ok(y) => {
                if close(&x, &y) {
                    return match stability(system, grid, options, &y) {
                        None => Ending::Kind(NodeKind::FixedPoint, y),
                        Some(away) => Ending::Unstable(away),
                    };
                }
                history.push(std::mem::replace(&mut x, y));
            }
        }
    }
    history.push(x.clone());
    let last = history.len() - 1;
    for p in 2..=8 {
        if last >= 2 * p
            && close(&history[last], &history[last - p])
            && close(&history[last - 1], &history[last - 1 - p])
        {
            return Ending::Kind(NodeKind::Periodic(p), x);
        }
    }
    Ending::Kind(NodeKind::Ring, x)
}

/// The distinct cells an attractor's orbit visits: a fixed point's cell, a period-p
/// orbit's p cells (the cells hold the attractor even when the centres spiral round it,
/// as complex multipliers make them); none for a ring.
pub(crate) fn orbit_cells<S: CellSystem + ?Sized>(
    system: &S,
    grid: &CellGrid,
    options: &CellMapOptions,
    kind: NodeKind,
    x: &[f64],
) -> Vec<usize> {
    let p = match kind {
        NodeKind::FixedPoint => 1,
        NodeKind::Periodic(p) => p,
        _ => return Vec::new(),
    };
    let mut cells = Vec::with_capacity(p);
    let mut z = x.to_vec();
    for k in 0..p {
        if let Some(c) = grid.cell_of(&z)
            && !cells.contains(&c)
        {
            cells.push(c);
        }
        if k + 1 < p {
            match settle(system, grid, &z, options.reentry) {
                Ok(y) => z = y,
                Err(_) => break,
            }
        }
    }
    cells
}
