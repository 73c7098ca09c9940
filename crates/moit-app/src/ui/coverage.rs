//! Which part of a long trajectory is worth drawing: a plot's area cut into cells of
//! about [`COVER_CELL`] points, and the segments that add a cell no newer one covers
//! ([`visible_runs`]).

use eframe::egui;

use crate::series::PlotLine;

/// Side (points) of the cells in which [`visible_runs`] merges and hides the trajectory.
const COVER_CELL: f32 = 2.0;

/// A plot's area cut into cells of about [`COVER_CELL`] points, and which of them a
/// newer part of the trajectory already passes through.
struct Coverage {
    min: [f64; 2],
    cells_per_unit: [f64; 2],
    size: [usize; 2],
    covered: Vec<bool>,
}

impl Coverage {
    /// Cells over the bounding box of `lines`, for a plot of about `plot_size` points. The
    /// plot's own bounds hold at least this box, so on screen a cell is at most
    /// [`COVER_CELL`] points wide.
    fn new(lines: &[PlotLine], plot_size: egui::Vec2) -> Self {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for (_, p) in lines.iter().flatten() {
            for k in 0..2 {
                if p[k].is_finite() {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
        }
        let size =
            [plot_size.x, plot_size.y].map(|s| ((s / COVER_CELL).ceil() as usize).clamp(1, 1024));
        let mut cells_per_unit = [0.0; 2];
        for k in 0..2 {
            let extent = max[k] - min[k];
            if extent > 0.0 && extent.is_finite() {
                cells_per_unit[k] = (size[k] - 1) as f64 / extent;
            }
            if !min[k].is_finite() {
                min[k] = 0.0;
            }
        }
        Self {
            min,
            cells_per_unit,
            size,
            covered: vec![false; size[0] * size[1]],
        }
    }

    /// Position in cell units (not rounded).
    fn to_cells(&self, p: [f64; 2]) -> [f64; 2] {
        [0, 1].map(|k| (p[k] - self.min[k]) * self.cells_per_unit[k])
    }

    fn index(&self, c: [f64; 2]) -> usize {
        // `as` saturates (NaN to 0), and the clamp keeps the cell on the grid.
        let [x, y] = [0, 1].map(|k| (c[k].round().max(0.0) as usize).min(self.size[k] - 1));
        y * self.size[0] + x
    }

    /// Cover the cells along the segment `a`-`b`; whether any of them was not covered yet.
    fn cover(&mut self, a: [f64; 2], b: [f64; 2]) -> bool {
        let (ca, cb) = (self.to_cells(a), self.to_cells(b));
        let longest = (cb[0] - ca[0]).abs().max((cb[1] - ca[1]).abs());
        // At most two samples per cell of the grid's diagonal; NaN gives one step.
        let steps = (2.0 * longest).ceil().clamp(1.0, 4096.0) as usize;
        let mut fresh = false;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let i = self.index([0, 1].map(|k| ca[k] + t * (cb[k] - ca[k])));
            fresh |= !self.covered[i];
            self.covered[i] = true;
        }
        fresh
    }
}

/// What of the trajectory `lines` (each point with its sample index, in time order) is
/// worth drawing on a plot of about `plot_size` points: points closer than a cell to the
/// last one kept are merged, and a segment that passes only through cells a newer
/// segment already covers is left out (an orbit that converged retraces itself dozens of
/// times in the history; with a software renderer every pixel drawn costs). A visible
/// run also keeps one segment on each side, so it meets the newer line it dips under.
/// Returns polylines whose points are (sample index, value).
pub(super) fn visible_runs(lines: Vec<PlotLine>, plot_size: egui::Vec2) -> Vec<PlotLine> {
    let mut coverage = Coverage::new(&lines, plot_size);
    // Merge points within a cell of each other (the first and last of a line stay).
    let lines: Vec<PlotLine> = lines
        .into_iter()
        .map(|line| {
            let mut kept: PlotLine = Vec::with_capacity(line.len());
            for (j, &(i, p)) in line.iter().enumerate() {
                let far = kept.last().is_none_or(|&(_, q)| {
                    let (cp, cq) = (coverage.to_cells(p), coverage.to_cells(q));
                    (cp[0] - cq[0]).abs().max((cp[1] - cq[1]).abs()) >= 1.0
                });
                if far || j + 1 == line.len() {
                    kept.push((i, p));
                }
            }
            kept
        })
        .collect();
    // Newest first: which segments add a cell.
    let mut visible: Vec<Vec<bool>> = lines
        .iter()
        .map(|l| vec![false; l.len().saturating_sub(1)])
        .collect();
    for (line, seen) in lines.iter().zip(visible.iter_mut()).rev() {
        for j in (0..seen.len()).rev() {
            seen[j] = coverage.cover(line[j].1, line[j + 1].1);
        }
    }
    let mut out = Vec::new();
    for (line, seen) in lines.iter().zip(&visible) {
        let shown = |j: usize| {
            seen[j] || (j > 0 && seen[j - 1]) || seen.get(j + 1).copied().unwrap_or(false)
        };
        let mut j = 0;
        while j < seen.len() {
            if !shown(j) {
                j += 1;
                continue;
            }
            let start = j;
            while j < seen.len() && shown(j) {
                j += 1;
            }
            out.push(line[start..=j].to_vec());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use eframe::egui::vec2;

    /// Total length in cells of the segments of `runs`.
    fn drawn_cells(runs: &[Vec<(usize, [f64; 2])>], cells_per_unit: f64) -> f64 {
        runs.iter()
            .flat_map(|r| r.windows(2))
            .map(|w| {
                let (a, b) = (w[0].1, w[1].1);
                cells_per_unit * (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum()
    }

    #[test]
    fn a_retraced_orbit_is_drawn_about_once() {
        // A unit circle traced 20 times, 300 samples a turn, on a 200 x 200 point plot
        // (100 x 100 cells of 2 points: the circle's circumference is about 156 cells).
        let turns = 20;
        let per_turn = 300;
        let line: Vec<(usize, [f64; 2])> = (0..=turns * per_turn)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / per_turn as f64;
                (i, [a.cos(), a.sin()])
            })
            .collect();
        let runs = visible_runs(vec![line], vec2(200.0, 200.0));
        let cells_per_unit = 99.0 / 2.0;
        let one_turn = cells_per_unit * std::f64::consts::TAU;
        let drawn = drawn_cells(&runs, cells_per_unit);
        assert!(
            drawn > 0.95 * one_turn && drawn < 1.3 * one_turn,
            "drew {drawn:.0} cells of a {one_turn:.0}-cell orbit traced {turns} times"
        );
        // What is drawn is the newest turn: every run is from it or touches it.
        let newest = turns * per_turn;
        assert!(runs.iter().any(|r| r.last().is_some_and(|p| p.0 == newest)));
        let oldest_drawn = runs.iter().flatten().map(|p| p.0).min().unwrap_or(0);
        assert!(
            oldest_drawn + 2 * per_turn >= newest,
            "a sample {} turns old is still drawn",
            (newest - oldest_drawn) / per_turn
        );
    }

    #[test]
    fn a_line_that_does_not_retrace_is_kept_whole_and_jumps_stay_breaks() {
        // Two pieces of a sine over time, with a jump between them (the second piece is
        // shifted up): nothing overlaps, so each piece stays one polyline from its first
        // sample to its last; samples closer than a cell are merged.
        let piece = |from: usize, to: usize, shift: f64| -> Vec<(usize, [f64; 2])> {
            (from..=to)
                .map(|i| {
                    let t = i as f64 / 100.0;
                    (i, [t, (3.0 * t).sin() + shift])
                })
                .collect()
        };
        let lines = vec![piece(0, 999, 0.0), piece(1000, 1999, 3.0)];
        let runs = visible_runs(lines, vec2(400.0, 300.0));
        assert_eq!(runs.len(), 2, "one run per piece");
        assert_eq!((runs[0][0].0, runs[0].last().map(|p| p.0)), (0, Some(999)));
        assert_eq!(
            (runs[1][0].0, runs[1].last().map(|p| p.0)),
            (1000, Some(1999))
        );
        let points: usize = runs.iter().map(Vec::len).sum();
        assert!(
            points < 2000 / 2,
            "{points} points kept of 2000 on a 200-cell-wide plot"
        );
    }
}
