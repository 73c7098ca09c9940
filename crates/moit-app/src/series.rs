//! The recorded history the plots draw from, with no UI: [`Sample`]s of the state,
//! [`EventMark`]s of the jumps, a trace's rows as samples ([`samples_of`]) and samples as
//! thinned plot lines ([`pieces`]).
//!
//! Both the running simulation ([`crate::state`]) and the background cycle job
//! ([`crate::cycle`]) make samples, so the types live here, below both.

use moit_core::hybrid::Mode;
use moit_core::sim::{RowKind, Trace};

/// Most points one plotted line gets (older samples are thinned, jumps are kept).
pub const MAX_PLOT_POINTS: usize = 1500;

/// One recorded state. Samples of the same `piece` are joined by a line; a jump starts a
/// new piece, so plots do not draw a line across a reset.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Mode (the stance's support phase and, under its schedule, the quarter's action).
    pub mode: Mode,
    /// State.
    pub x: Vec<f64>,
    /// Input vector (empty for models without inputs).
    pub u: Vec<f64>,
    /// Continuous piece of the trajectory this sample belongs to.
    pub piece: u64,
}

/// One recorded jump.
#[derive(Debug, Clone, PartialEq)]
pub struct EventMark {
    /// Event time.
    pub t: f64,
    /// Name of the guard that fired (`push` or `pull` for the user's impulses).
    pub guard: &'static str,
    /// Index of the guard in `mode_before` (`usize::MAX` for a push or pull).
    pub guard_index: usize,
    /// Mode before the jump.
    pub mode_before: Mode,
    /// Mode after the jump.
    pub mode_after: Option<Mode>,
    /// State just before the jump.
    pub before: Vec<f64>,
    /// State just after (`None` when the jump ended the run).
    pub after: Option<Vec<f64>>,
}

/// A trace's rows as plot samples: a jump starts a new piece (the row after it opens it).
pub fn samples_of(trace: Trace) -> Vec<Sample> {
    let mut piece = 0;
    let mut samples = Vec::with_capacity(trace.rows.len());
    for row in trace.rows {
        if matches!(row.kind, RowKind::AfterJump(_)) {
            piece += 1;
        }
        samples.push(Sample {
            t: row.t,
            mode: row.mode,
            x: row.x,
            u: Vec::new(),
            piece,
        });
    }
    samples
}

/// A plot line: points with the index of the sample each came from (for the fading).
pub type PlotLine = Vec<(usize, [f64; 2])>;

/// Group consecutive samples of the same piece into lines, thinned to about
/// [`MAX_PLOT_POINTS`] (every k-th sample; the first and last of each piece are kept so
/// jumps stay sharp). Each point carries the sample's index for the fading.
pub fn pieces<'a>(
    samples: impl ExactSizeIterator<Item = &'a Sample>,
    f: impl Fn(&Sample) -> Option<[f64; 2]>,
) -> Vec<PlotLine> {
    let stride = samples.len().div_ceil(MAX_PLOT_POINTS).max(1);
    let mut out: Vec<PlotLine> = Vec::new();
    let mut last_piece = None;
    let mut pending: Option<(usize, [f64; 2])> = None;
    for (i, s) in samples.enumerate() {
        let Some(p) = f(s) else { continue };
        if last_piece != Some(s.piece) {
            if let (Some(q), Some(line)) = (pending.take(), out.last_mut()) {
                line.push(q);
            }
            out.push(Vec::new());
            last_piece = Some(s.piece);
            if let Some(line) = out.last_mut() {
                line.push((i, p));
            }
            continue;
        }
        if i % stride == 0 {
            if let Some(line) = out.last_mut() {
                line.push((i, p));
            }
            pending = None;
        } else {
            pending = Some((i, p));
        }
    }
    if let (Some(q), Some(line)) = (pending, out.last_mut()) {
        line.push(q);
    }
    out
}
