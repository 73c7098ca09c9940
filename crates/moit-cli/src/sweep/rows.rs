//! The ordered, windowed row writer of `moit sweep`: workers take the next point, the
//! finished rows wait in a reorder window and reach the sink in index order.
//!
//! ```text
//!   window   a worker waits while next >= written + WINDOW_PER_THREAD × threads, so at
//!            most that many rows are computed ahead of the sink
//!   stop     a failed sink stops the workers: each checks `stop` before its next point,
//!            and a send to the dropped receiver ends it
//! ```

use std::collections::BTreeMap;
use std::sync::{Condvar, Mutex, mpsc};

use anyhow::Context;

use super::{Shard, Sweep, WINDOW_PER_THREAD};

/// The shared state of the workers and the writer.
struct Window {
    /// The next point a worker takes.
    next: usize,
    /// Points handed to the sink so far.
    written: usize,
    /// Set when the writer is done (or failed): workers stop.
    stop: bool,
}

/// What the workers and the writer share: the window, its condition variable, the number
/// of points and the window's size.
struct Schedule {
    state: Mutex<Window>,
    turn: Condvar,
    count: usize,
    window: usize,
}

impl Schedule {
    /// The next point to compute, waiting while the window is full; `None` when done.
    fn take(&self) -> Option<usize> {
        let mut w = self.state.lock().ok()?;
        while !w.stop && w.next < self.count && w.next >= w.written + self.window {
            w = self.turn.wait(w).ok()?;
        }
        if w.stop || w.next >= self.count {
            return None;
        }
        w.next += 1;
        Some(w.next - 1)
    }

    /// Record that the sink has taken the points before `next`, and wake the workers.
    fn written(&self, next: usize) {
        if let Ok(mut w) = self.state.lock() {
            w.written = next;
        }
        self.turn.notify_all();
    }

    /// Stop the workers.
    fn stop(&self) {
        if let Ok(mut w) = self.state.lock() {
            w.stop = true;
        }
        self.turn.notify_all();
    }
}

/// Compute the points `shard.index(p)` for `p` in `from..count` on `threads` workers and
/// hand the rows to `sink` in order. Memory: at most `WINDOW_PER_THREAD × threads` rows.
pub fn run_rows(
    sweep: &Sweep,
    shard: Shard,
    from: usize,
    threads: usize,
    sink: &mut dyn FnMut(&str) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let count = shard.count(sweep.points.len());
    if from >= count {
        return Ok(());
    }
    let threads = threads.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start the worker threads")?;
    let schedule = Schedule {
        state: Mutex::new(Window {
            next: from,
            written: from,
            stop: false,
        }),
        turn: Condvar::new(),
        count,
        window: WINDOW_PER_THREAD * threads,
    };
    let (tx, rx) = mpsc::channel::<(usize, String)>();
    let mut result = Ok(());
    pool.in_place_scope(|scope| {
        for _ in 0..threads {
            let tx = tx.clone();
            let schedule = &schedule;
            scope.spawn(move |_| {
                while let Some(p) = schedule.take() {
                    let row = sweep.row(shard.index(p));
                    if tx.send((p, row)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        result = write_in_order(&rx, from, &schedule, sink);
        schedule.stop();
        // Dropping the receiver here makes any worker still sending stop.
        drop(rx);
    });
    result
}

/// Hand the rows arriving on `rx` to `sink` in index order from `from`; stops at the
/// first error of the sink.
fn write_in_order(
    rx: &mpsc::Receiver<(usize, String)>,
    from: usize,
    schedule: &Schedule,
    sink: &mut dyn FnMut(&str) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let mut pending: BTreeMap<usize, String> = BTreeMap::new();
    let mut next = from;
    for (p, row) in rx.iter() {
        pending.insert(p, row);
        while let Some(row) = pending.remove(&next) {
            sink(&row)?;
            next += 1;
            schedule.written(next);
        }
    }
    Ok(())
}
