//! A trace's world columns (`wx, wy, wz, heading, sway`), replayed through a
//! [`WorldTracker`]: what `moit run` appends to a walker's CSV.

use super::WorldTracker;
use super::map::drawn_focus;
use crate::hybrid::Mode;
use crate::models::Model;
use crate::params::Params;
use crate::sim::{RowKind, Trace};

/// The names of the world columns, in order: the hip's world position (m; the biped's
/// hip, or the drawing's focus for walkers without a [`crate::models::Biped`]), the
/// heading ψ (rad) and the sway α (rad).
pub const WORLD_COLUMNS: [&str; 5] = ["wx", "wy", "wz", "heading", "sway"];

/// A trace's world columns, one row per trace row, and the tracker after the run (its
/// footprints and friction warning).
#[derive(Debug, Clone)]
pub struct WorldColumns {
    /// `[wx, wy, wz, heading, sway]` per trace row.
    pub rows: Vec<[f64; 5]>,
    /// The tracker at the end of the trace.
    pub tracker: WorldTracker,
}

/// Replay `trace` (a run of `model`, built from `params`, starting at its first row)
/// through a [`WorldTracker`]: each row's world columns, a jump's row before it in the
/// old stance's plane and after it in the new one.
///
/// ```
/// use moit_core::scenario::Scenario;
/// use moit_core::sim::Trace;
/// use moit_core::world::world_columns;
///
/// let mut s = Scenario::builtin("kneed-walker").unwrap();
/// s.set("turn_rate=0.3").unwrap();
/// let mut sim = s.simulation().unwrap();
/// let mut trace = Trace::sampled(&sim, 0.05);
/// sim.run_until(4.0, &mut trace);
/// trace.close(&sim);
/// let model = s.build().unwrap();
/// let w = world_columns(&*model, &s.params, &trace);
/// assert_eq!(w.rows.len(), trace.rows.len());
/// let last = w.rows.last().unwrap();
/// assert!((last[3] - 0.3 * 4.0).abs() < 1e-9); // heading = ω t
/// assert!(w.tracker.friction_warning().is_none());
/// ```
pub fn world_columns(model: &dyn Model, params: &Params, trace: &Trace) -> WorldColumns {
    let Some(first) = trace.rows.first() else {
        let tracker = WorldTracker::new(model, params, 0.0, 0, &vec![0.0; model.dim()]);
        return WorldColumns {
            rows: Vec::new(),
            tracker,
        };
    };
    let mut tracker = WorldTracker::new(model, params, first.t, first.mode, &first.x);
    let mut events = trace.events.iter().peekable();
    let mut rows = Vec::with_capacity(trace.rows.len());
    for row in &trace.rows {
        // The events up to this row: those before it, and the one it is the after-row of.
        while let Some(e) = events.peek() {
            let this_jump =
                matches!(row.kind, RowKind::AfterJump(g) if g == e.guard_name) && e.t == row.t;
            if e.t < row.t || this_jump {
                tracker.on_event(model, e);
                events.next();
            } else {
                break;
            }
        }
        rows.push(world_row(&tracker, model, row.t, row.mode, &row.x));
    }
    WorldColumns { rows, tracker }
}

/// One row's `[wx, wy, wz, heading, sway]`.
pub fn world_row(
    tracker: &WorldTracker,
    model: &dyn Model,
    t: f64,
    mode: Mode,
    x: &[f64],
) -> [f64; 5] {
    let sway = model.sway_angle(mode, x);
    let hip = match model.biped() {
        Some(b) => b.support(mode, x).hip,
        None => drawn_focus(model, mode, x),
    };
    let p = tracker.world_point(hip, t, sway);
    [p[0], p[1], p[2], tracker.heading(t), sway]
}
