//! Recorded trajectories ([`Trace`]): rows with the state before and after every jump, the
//! events, and their CSV form.

use crate::hybrid::{HybridSystem, Mode};

use super::{Event, EventRecord, Observer, Simulation, StepView};

/// A function giving the energy of a state, for [`Trace::write_csv`].
pub type EnergyFn<'a> = &'a dyn Fn(Mode, &[f64]) -> Option<f64>;

/// What a trace row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RowKind {
    /// The initial state.
    Start,
    /// An ordinary sample (step end or uniform sample).
    Sample,
    /// The state just before a jump through the named guard.
    BeforeJump(&'static str),
    /// The state just after a jump through the named guard.
    AfterJump(&'static str),
}

/// One recorded state.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Time.
    pub t: f64,
    /// Mode.
    pub mode: Mode,
    /// State.
    pub x: Vec<f64>,
    /// What the row is.
    pub kind: RowKind,
}

/// A recorded trajectory: rows (with the state before and after every jump) and events.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// State component names (column names after `t` and `mode`).
    pub state_names: Vec<String>,
    /// Mode names, by index.
    pub mode_names: Vec<String>,
    /// Recorded rows.
    pub rows: Vec<Row>,
    /// Recorded events.
    pub events: Vec<EventRecord>,
    sample_dt: Option<f64>,
    t_start: f64,
    next_k: u64,
}

impl Trace {
    /// A trace that records the end of every accepted step (and every jump).
    pub fn every_step<S: HybridSystem>(sim: &Simulation<S>) -> Self {
        Self::build(sim, None)
    }

    /// A trace that records uniform samples every `dt` seconds from the dense output
    /// (and every jump). `dt` must be positive.
    pub fn sampled<S: HybridSystem>(sim: &Simulation<S>, dt: f64) -> Self {
        Self::build(sim, Some(dt.max(1e-9)))
    }

    /// A trace that records only jumps (and the start).
    pub fn events_only<S: HybridSystem>(sim: &Simulation<S>) -> Self {
        Self::build(sim, Some(f64::INFINITY))
    }

    fn build<S: HybridSystem>(sim: &Simulation<S>, sample_dt: Option<f64>) -> Self {
        let sys = sim.system();
        Self {
            state_names: (0..sys.dim())
                .map(|i| sys.state_name(i).into_owned())
                .collect(),
            mode_names: (0..sys.mode_count())
                .map(|m| sys.mode_name(m).into_owned())
                .collect(),
            rows: vec![Row {
                t: sim.time(),
                mode: sim.mode(),
                x: sim.state().to_vec(),
                kind: RowKind::Start,
            }],
            events: Vec::new(),
            sample_dt,
            t_start: sim.time(),
            next_k: 1,
        }
    }

    /// Record the simulation's current state as the last row, unless the trace already
    /// ends there (call it when a run ends so sampled traces keep the final state).
    pub fn close<S: HybridSystem>(&mut self, sim: &Simulation<S>) {
        let last = self.rows.last();
        if last.is_none_or(|r| r.t < sim.time() || r.x.as_slice() != sim.state()) {
            self.rows.push(Row {
                t: sim.time(),
                mode: sim.mode(),
                x: sim.state().to_vec(),
                kind: RowKind::Sample,
            });
        }
    }

    /// Index of a state column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|n| n == name)
    }

    /// Times of all rows.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        self.rows.iter().map(|r| r.t)
    }
}

impl Trace {
    /// CSV column names: `t`, `mode`, the state names, `energy` (if given), `event`.
    pub fn csv_header(&self, with_energy: bool) -> Vec<String> {
        let mut h = vec!["t".to_string(), "mode".to_string()];
        h.extend(self.state_names.iter().cloned());
        if with_energy {
            h.push("energy".into());
        }
        h.push("event".into());
        h
    }

    /// Write the trace as CSV: a header row, then one row per recorded state. The
    /// `event` column holds `guard-` on the row just before a jump and `guard+` just
    /// after, `start` on the first row, and is empty otherwise. `energy` (when given)
    /// fills the energy column. Numbers use Rust's shortest round-trip format, so the
    /// file reproduces the f64 values exactly.
    pub fn write_csv<W: std::io::Write>(
        &self,
        w: W,
        energy: Option<EnergyFn<'_>>,
    ) -> std::io::Result<()> {
        self.write_csv_labelled(w, energy, &[])
    }

    /// [`Trace::write_csv`] with columns of labels after `mode`, each a name and a
    /// function of the mode (a stance's support phase and active action).
    pub fn write_csv_labelled<W: std::io::Write>(
        &self,
        mut w: W,
        energy: Option<EnergyFn<'_>>,
        labels: &[(&str, &dyn Fn(Mode) -> String)],
    ) -> std::io::Result<()> {
        let mut header = self.csv_header(energy.is_some());
        for (k, (name, _)) in labels.iter().enumerate() {
            header.insert(2 + k, name.to_string());
        }
        writeln!(w, "{}", header.join(","))?;
        for row in &self.rows {
            let mode = self
                .mode_names
                .get(row.mode)
                .map(String::as_str)
                .unwrap_or("?");
            write!(w, "{:?},{}", row.t, mode)?;
            for (_, f) in labels {
                write!(w, ",{}", f(row.mode))?;
            }
            for v in &row.x {
                write!(w, ",{v:?}")?;
            }
            if let Some(f) = energy {
                match f(row.mode, &row.x) {
                    Some(e) => write!(w, ",{e:?}")?,
                    None => write!(w, ",")?,
                }
            }
            let ev = match row.kind {
                RowKind::Start => "start".to_string(),
                RowKind::Sample => String::new(),
                RowKind::BeforeJump(g) => format!("{g}-"),
                RowKind::AfterJump(g) => format!("{g}+"),
            };
            writeln!(w, ",{ev}")?;
        }
        Ok(())
    }
}

impl Observer for Trace {
    /// Only a uniformly sampled trace reads the dense output.
    fn uses_dense_output(&self) -> bool {
        self.sample_dt.is_some_and(f64::is_finite)
    }

    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        match self.sample_dt {
            // The event's BeforeJump row records this state.
            None if step.ends_in_event() => {}
            None => self.rows.push(Row {
                t: step.t1(),
                mode: step.mode(),
                x: x.to_vec(),
                kind: RowKind::Sample,
            }),
            Some(dt) if dt.is_finite() => {
                // Sample times t0 + k dt (no accumulated rounding).
                loop {
                    let ts = self.t_start + self.next_k as f64 * dt;
                    if ts > step.t1() {
                        break;
                    }
                    let mut xs = vec![0.0; x.len()];
                    step.state_at(ts, &mut xs);
                    self.rows.push(Row {
                        t: ts,
                        mode: step.mode(),
                        x: xs,
                        kind: RowKind::Sample,
                    });
                    self.next_k += 1;
                }
            }
            Some(_) => {}
        }
    }

    fn on_event(&mut self, e: &Event<'_>) {
        self.rows.push(Row {
            t: e.t,
            mode: e.mode_before,
            x: e.x_before.to_vec(),
            kind: RowKind::BeforeJump(e.guard_name),
        });
        if let Some(m) = e.mode_after {
            self.rows.push(Row {
                t: e.t,
                mode: m,
                x: e.x_after.to_vec(),
                kind: RowKind::AfterJump(e.guard_name),
            });
        }
        self.events.push(EventRecord::of(e));
    }
}
