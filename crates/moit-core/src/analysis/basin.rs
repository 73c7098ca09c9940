//! Convergence to a fixed point under repeated returns, basins of attraction over a grid
//! of two free coordinates, and the edge of a region by bisection.
//!
//! ```text
//!   convergence:  y_{k+1} = P(y_k) until max |y_k - y*| < tol  (Converged { steps: k }),
//!                 or the map fails (Failed), or max_steps returns pass (NotConverged)
//!   grid cell i:  (x_{i mod nx}, y_{i div nx}),  x_k = a + (b - a) k / (n - 1)
//! ```

use crate::Error;
use crate::hybrid::HybridSystem;

use super::poincare::{AnalysisError, PoincareMap};

/// How an initial condition behaves under repeated application of the map.
#[derive(Debug, Clone, PartialEq)]
pub enum Convergence {
    /// Within tolerance of the fixed point after this many returns.
    Converged {
        /// Returns needed.
        steps: usize,
    },
    /// The map failed (a fall, no return) after this many returns.
    Failed {
        /// Returns completed before the failure.
        steps: usize,
        /// Why.
        error: AnalysisError,
    },
    /// Still not within tolerance after the allowed number of returns.
    NotConverged {
        /// Distance to the fixed point at the end.
        distance: f64,
    },
}

impl Convergence {
    /// Short code: `converged`, `fall`, `failed`, `not-converged`.
    pub fn code(&self) -> &'static str {
        match self {
            Convergence::Converged { .. } => "converged",
            Convergence::Failed { error, .. } if error.is_fall() => "fall",
            Convergence::Failed { .. } => "failed",
            Convergence::NotConverged { .. } => "not-converged",
        }
    }
}

impl<S: HybridSystem> PoincareMap<S> {
    /// Apply the map from `y0` until within `tol` (max norm) of `y_star`.
    pub fn convergence(
        &self,
        y0: &[f64],
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> Convergence {
        let dist = |y: &[f64]| {
            y.iter()
                .zip(y_star)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        if y0.len() != self.free.len() || y_star.len() != self.free.len() {
            return Convergence::Failed {
                steps: 0,
                error: Error::Dimension {
                    field: "convergence start or target".into(),
                    expected: self.free.len(),
                    got: y0.len().min(y_star.len()),
                }
                .into(),
            };
        }
        let mut y = y0.to_vec();
        if dist(&y) < tol {
            return Convergence::Converged { steps: 0 };
        }
        for step in 1..=max_steps {
            match self.apply(&y) {
                Ok(r) => y = r.y,
                Err(error) => {
                    return Convergence::Failed {
                        steps: step - 1,
                        error,
                    };
                }
            }
            if dist(&y) < tol {
                return Convergence::Converged { steps: step };
            }
        }
        Convergence::NotConverged { distance: dist(&y) }
    }

    /// Basin of attraction over a grid of two free coordinates (indices into `y`),
    /// the others held at `y_star`. Cells are in row-major order (y index outer).
    pub fn basin(
        &self,
        grid: &BasinGrid,
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> Vec<BasinCell> {
        (0..grid.len())
            .map(|i| self.basin_cell(grid, i, y_star, tol, max_steps))
            .collect()
    }

    /// One cell of [`PoincareMap::basin`] (for fronts that run cells in parallel).
    pub fn basin_cell(
        &self,
        grid: &BasinGrid,
        cell: usize,
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> BasinCell {
        let (a, b) = grid.point(cell);
        let mut y0 = y_star.to_vec();
        if grid.x_index >= y0.len() || grid.y_index >= y0.len() {
            return BasinCell {
                x: a,
                y: b,
                result: Convergence::Failed {
                    steps: 0,
                    error: Error::Invalid {
                        field: "basin grid".into(),
                        message: format!(
                            "x_index {} and y_index {} must be below the number of free coordinates {}",
                            grid.x_index,
                            grid.y_index,
                            y0.len()
                        ),
                    }
                    .into(),
                },
            };
        }
        y0[grid.x_index] = a;
        y0[grid.y_index] = b;
        BasinCell {
            x: a,
            y: b,
            result: self.convergence(&y0, y_star, tol, max_steps),
        }
    }
}

/// A 2-D grid of initial conditions over two free coordinates.
///
/// A start exactly on a guard moving into it does not fire that guard (the zero-start
/// rule of [`crate::sim`]); keep grid edges strictly inside the region bounded by guards
/// (e.g. a wheel's stance range) so edge cells see the physics of their neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinGrid {
    /// Index (into the free coordinates) varied along x.
    pub x_index: usize,
    /// Range along x (inclusive).
    pub x_range: (f64, f64),
    /// Points along x.
    pub nx: usize,
    /// Index varied along y.
    pub y_index: usize,
    /// Range along y (inclusive).
    pub y_range: (f64, f64),
    /// Points along y.
    pub ny: usize,
}

impl BasinGrid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }
    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Coordinates of cell `i`.
    pub fn point(&self, i: usize) -> (f64, f64) {
        let lerp = |r: (f64, f64), n: usize, k: usize| {
            if n <= 1 {
                r.0
            } else {
                r.0 + (r.1 - r.0) * k as f64 / (n - 1) as f64
            }
        };
        (
            lerp(self.x_range, self.nx, i % self.nx.max(1)),
            lerp(self.y_range, self.ny, i / self.nx.max(1)),
        )
    }
}

/// One cell of a basin computation.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinCell {
    /// First coordinate.
    pub x: f64,
    /// Second coordinate.
    pub y: f64,
    /// What happened from there.
    pub result: Convergence,
}

/// The edge of the region where `holds` is true, by bisection: from `ok` (where it holds)
/// and `bad` (where it does not; on either side of `ok`), halve the bracket until it is at
/// most `tol` wide (or cannot be halved further) and return its `ok` end, the last value
/// seen to hold. `holds` is called at midpoints only, so the ends are taken on trust.
///
/// ```
/// use moit_core::analysis::bisect;
///
/// let root2 = bisect(0.0, 2.0, 1e-9, |x| x * x <= 2.0);
/// assert!(root2 <= std::f64::consts::SQRT_2 && std::f64::consts::SQRT_2 - root2 < 1e-9);
/// // The bracket may run downwards: the smallest x with x³ >= 8.
/// let two = bisect(3.0, 0.0, 1e-6, |x| x * x * x >= 8.0);
/// assert!(two >= 2.0 && two - 2.0 < 1e-6);
/// ```
pub fn bisect(mut ok: f64, mut bad: f64, tol: f64, mut holds: impl FnMut(f64) -> bool) -> f64 {
    while (bad - ok).abs() > tol {
        let mid = 0.5 * (ok + bad);
        if mid == ok || mid == bad {
            break;
        }
        if holds(mid) {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    ok
}
