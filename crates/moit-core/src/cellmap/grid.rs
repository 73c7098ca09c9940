//! The box of cells: 1 to 3 axes, `n` cells per axis, cell centres, the cell holding a
//! point, and face neighbours.
//!
//! ```text
//!   axis k:   [lo, hi] in n cells of width w = (hi - lo) / n, centres lo + (i + 1/2) w
//!   cell id:  i0 + n0 (i1 + n1 i2)          (the first axis fastest, as `moit basin`)
//!   faces:    cells whose coordinates differ by 1 along exactly one axis
//! ```

use serde::Serialize;

use crate::Error;

/// The most cells a grid may have: 2^24 (about 16.8 million), so that cell ids fit a
/// `u32` with room for the sinks and the build stays within a few gigabytes (about
/// [`BYTES_PER_CELL`] per cell for simple cell mapping, times the samples for the
/// generalised one).
pub const MAX_CELLS: usize = 1 << 24;

/// Memory a cell costs in a simple cell mapping (image, group, steps, node, kind).
pub const BYTES_PER_CELL: usize = 24;

/// One axis of the box: which coordinate, over which range, in how many cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellAxis {
    /// The coordinate's name (a state key such as `theta_dot`).
    pub key: String,
    /// Lower edge of the box.
    pub lo: f64,
    /// Upper edge of the box.
    pub hi: f64,
    /// Cells along the axis (at least 2).
    pub n: usize,
    /// Whether the coordinate is a velocity: `min_push` (the smallest push from one
    /// domain into another) moves only along velocity axes.
    pub velocity: bool,
}

impl CellAxis {
    /// An axis over `[lo, hi]` in `n` cells; `velocity` from the key's name (`*_dot`,
    /// `v*`, `q_dot`): set the field when the name does not tell.
    pub fn new(key: &str, lo: f64, hi: f64, n: usize) -> Self {
        Self {
            key: key.to_string(),
            lo,
            hi,
            n,
            velocity: key.ends_with("_dot") || key == "v" || key.starts_with("v_"),
        }
    }

    /// Width of one cell.
    pub fn width(&self) -> f64 {
        (self.hi - self.lo) / self.n as f64
    }

    /// Centre of cell `i`.
    pub fn centre(&self, i: usize) -> f64 {
        self.lo + (i as f64 + 0.5) * self.width()
    }

    /// The cell holding `v` (`None` outside `[lo, hi]`; `hi` itself is in the last cell).
    pub fn index_of(&self, v: f64) -> Option<usize> {
        if !(v >= self.lo && v <= self.hi) {
            return None;
        }
        let i = ((v - self.lo) / self.width()).floor() as usize;
        Some(i.min(self.n - 1))
    }
}

/// The box of cells a cell mapping runs on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellGrid {
    axes: Vec<CellAxis>,
}

impl CellGrid {
    /// A grid over 1 to 3 axes; each must have `lo < hi` (finite) and `n >= 2`, and the
    /// whole at most [`MAX_CELLS`] cells. `field` names the setting in errors (`--x`).
    pub fn new(axes: Vec<CellAxis>) -> Result<Self, Error> {
        if axes.is_empty() || axes.len() > 3 {
            return Err(Error::Invalid {
                field: "cell grid".into(),
                message: format!("needs 1 to 3 axes, got {}", axes.len()),
            });
        }
        let mut total: usize = 1;
        for a in &axes {
            if !a.lo.is_finite() || !a.hi.is_finite() {
                return Err(Error::NotFinite {
                    field: format!("axis {}", a.key),
                });
            }
            if a.hi <= a.lo {
                return Err(Error::Invalid {
                    field: format!("axis {}", a.key),
                    message: format!(
                        "the box [{}, {}] has zero or negative width: need A < B",
                        a.lo, a.hi
                    ),
                });
            }
            if a.n < 2 {
                return Err(Error::OutOfRange {
                    field: format!("axis {} cells", a.key),
                    value: a.n as f64,
                    range: "[2, 16777216]".into(),
                });
            }
            total = total.saturating_mul(a.n);
        }
        if total > MAX_CELLS {
            return Err(Error::Invalid {
                field: "cell grid".into(),
                message: format!(
                    "{total} cells is over the budget of {MAX_CELLS} cells: it would take at \
                     least {:.1} GB; use fewer cells per axis",
                    total as f64 * BYTES_PER_CELL as f64 / 1e9
                ),
            });
        }
        Ok(Self { axes })
    }

    /// The axes.
    pub fn axes(&self) -> &[CellAxis] {
        &self.axes
    }

    /// Number of coordinates (1 to 3).
    pub fn dim(&self) -> usize {
        self.axes.len()
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.n).product()
    }

    /// Whether the grid has no cells (never, once built).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The per-axis indices of a cell.
    pub fn coords(&self, cell: usize) -> [usize; 3] {
        let mut c = [0; 3];
        let mut rest = cell;
        for (k, a) in self.axes.iter().enumerate() {
            c[k] = rest % a.n;
            rest /= a.n;
        }
        c
    }

    /// The cell of per-axis indices (entries past `dim` ignored).
    pub fn cell_at(&self, coords: [usize; 3]) -> usize {
        let mut id = 0;
        for (k, a) in self.axes.iter().enumerate().rev() {
            id = id * a.n + coords[k];
        }
        id
    }

    /// Centre of a cell, one value per axis.
    pub fn centre(&self, cell: usize) -> Vec<f64> {
        let c = self.coords(cell);
        self.axes
            .iter()
            .enumerate()
            .map(|(k, a)| a.centre(c[k]))
            .collect()
    }

    /// The `s^dim` sample points of a cell: the centres of an `s × s (× s)` sub-grid
    /// (`s = 1`: the cell's centre).
    pub fn samples(&self, cell: usize, s: usize) -> Vec<Vec<f64>> {
        let s = s.max(1);
        let c = self.coords(cell);
        let count = s.pow(self.dim() as u32);
        (0..count)
            .map(|m| {
                let mut rest = m;
                self.axes
                    .iter()
                    .enumerate()
                    .map(|(k, a)| {
                        let sub = rest % s;
                        rest /= s;
                        a.lo + (c[k] as f64 + (sub as f64 + 0.5) / s as f64) * a.width()
                    })
                    .collect()
            })
            .collect()
    }

    /// The cell holding a point (`None` outside the box).
    pub fn cell_of(&self, point: &[f64]) -> Option<usize> {
        let mut c = [0; 3];
        for (k, a) in self.axes.iter().enumerate() {
            c[k] = a.index_of(*point.get(k)?)?;
        }
        Some(self.cell_at(c))
    }

    /// The cell nearest a point (clamped into the box).
    pub fn nearest_cell(&self, point: &[f64]) -> usize {
        let mut c = [0; 3];
        for (k, a) in self.axes.iter().enumerate() {
            let v = point.get(k).copied().unwrap_or(a.lo).clamp(a.lo, a.hi);
            c[k] = a.index_of(v).unwrap_or(0);
        }
        self.cell_at(c)
    }

    /// The face neighbours of a cell with a higher id (each face counted once when every
    /// cell lists these).
    pub fn upper_faces(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.coords(cell);
        let mut stride = 1;
        self.axes.iter().enumerate().filter_map(move |(k, a)| {
            let s = stride;
            stride *= a.n;
            (c[k] + 1 < a.n).then_some(cell + s)
        })
    }

    /// Every face neighbour of a cell.
    pub fn faces(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.coords(cell);
        let mut stride = 1;
        self.axes.iter().enumerate().flat_map(move |(k, a)| {
            let s = stride;
            stride *= a.n;
            let down = (c[k] > 0).then(|| cell - s);
            let up = (c[k] + 1 < a.n).then_some(cell + s);
            down.into_iter().chain(up)
        })
    }
}
