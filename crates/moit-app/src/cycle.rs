//! The limit cycle of the running scenario, computed on a background thread so the UI
//! never waits for it.
//!
//! A job runs `moit_core::metrics::scenario_cycle` (the fixed point of the model's
//! Poincaré map at its [`cycle_spec`] section, reached from the scenario's initial state),
//! then simulates one period from the fixed point and sends the orbit back over a
//! channel. At most one job runs at a time: a parameter change while one runs marks the
//! result stale, and the next job starts (for the newest parameters) when it finishes, so
//! dragging a slider never piles up threads.

use std::sync::mpsc::{self, Receiver, TryRecvError};

use moit_core::metrics::{self, Cycle, CycleSpec, MetricsOptions, cycle_spec};
use moit_core::scenario::Scenario;
use moit_core::sim::{Simulation, Trace};

use crate::series::{Sample, samples_of};

/// Points sampled along the plotted orbit (per period).
const ORBIT_SAMPLES: f64 = 600.0;

/// A limit cycle and one period of it, ready to plot.
#[derive(Debug, Clone)]
pub struct LimitCycle {
    /// The cycle as the core found it (fixed point, period, multipliers, measures).
    pub cycle: Cycle,
    /// Its spec (section, free coordinates, mode at the section).
    pub spec: CycleSpec,
    /// One period from the fixed point; a jump starts a new piece.
    pub orbit: Vec<Sample>,
}

impl LimitCycle {
    /// Distance (max norm over the spec's free coordinates) of a state at the section
    /// from the fixed point.
    pub fn distance(&self, x: &[f64]) -> Option<f64> {
        self.spec
            .free
            .iter()
            .zip(&self.cycle.fixed_point.y)
            .map(|(&i, y)| x.get(i).map(|v| (v - y).abs()))
            .try_fold(0.0_f64, |m, d| d.map(|d| m.max(d)))
    }
}

/// Where the limit cycle of the current parameters stands.
#[derive(Debug, Clone)]
pub enum CycleStatus {
    /// The model has no cycle spec.
    NotApplicable,
    /// A background job is computing it.
    Computing,
    /// Found.
    Ready(Box<LimitCycle>),
    /// Not found: why.
    Failed(String),
}

/// Compute the limit cycle of `scenario` (on the calling thread).
pub fn compute(scenario: &Scenario) -> Result<LimitCycle, String> {
    let model = scenario.build().map_err(|e| e.to_string())?;
    let spec = model
        .cycle_spec()
        .ok_or_else(|| metrics::no_cycle(scenario.model).to_string())?;
    let cycle =
        metrics::scenario_cycle(scenario, &MetricsOptions::default()).map_err(|e| e.to_string())?;
    let period = cycle.period();
    let mut sim =
        Simulation::new(model, spec.mode, &cycle.state, scenario.sim).map_err(|e| e.to_string())?;
    let mut trace = Trace::sampled(&sim, (period / ORBIT_SAMPLES).max(1e-6));
    sim.run_until(period, &mut trace);
    trace.close(&sim);
    let orbit = samples_of(trace);
    Ok(LimitCycle { cycle, spec, orbit })
}

/// The background jobs: the wanted generation (and its scenario, for the job that starts
/// when the running one finishes stale), the running job and the last result.
pub(crate) struct CycleJobs {
    wanted: u64,
    latest: Option<Scenario>,
    running: Option<(u64, Receiver<Result<LimitCycle, String>>)>,
    status: CycleStatus,
    /// Finished jobs (for tests and the frame log).
    pub(crate) finished: u64,
}

impl CycleJobs {
    pub(crate) fn new() -> Self {
        Self {
            wanted: 0,
            latest: None,
            running: None,
            status: CycleStatus::NotApplicable,
            finished: 0,
        }
    }

    pub(crate) fn status(&self) -> &CycleStatus {
        &self.status
    }

    /// The parameters changed: the cycle of `scenario` is wanted now.
    pub(crate) fn request(&mut self, scenario: &Scenario) {
        if cycle_spec(scenario.model).is_none() {
            self.set(CycleStatus::NotApplicable);
            return;
        }
        self.wanted += 1;
        self.latest = Some(scenario.clone());
        self.status = CycleStatus::Computing;
        if self.running.is_none() {
            self.spawn(scenario);
        }
    }

    /// A result known without a job (the reference cycle taken over from the current
    /// one): a running job's result becomes stale and starts nothing.
    pub(crate) fn set(&mut self, status: CycleStatus) {
        self.wanted += 1;
        self.latest = None;
        self.status = status;
    }

    fn spawn(&mut self, scenario: &Scenario) {
        let (tx, rx) = mpsc::channel();
        let scenario = scenario.clone();
        let spawned = std::thread::Builder::new()
            .name("moit-cycle".into())
            .spawn(move || {
                // The receiver may be gone (the app moved on): nothing to do then.
                let _ = tx.send(compute(&scenario));
            });
        match spawned {
            Ok(_) => self.running = Some((self.wanted, rx)),
            Err(e) => self.status = CycleStatus::Failed(format!("could not start a thread: {e}")),
        }
    }

    /// Collect a finished job; start the next one if the parameters changed meanwhile.
    /// Returns whether the status changed.
    pub(crate) fn poll(&mut self) -> bool {
        let Some((generation, rx)) = &self.running else {
            return false;
        };
        let result = match rx.try_recv() {
            Ok(result) => result,
            Err(TryRecvError::Empty) => return false,
            Err(TryRecvError::Disconnected) => Err("the cycle computation panicked".to_string()),
        };
        let generation = *generation;
        self.running = None;
        self.finished += 1;
        if generation == self.wanted {
            self.status = match result {
                Ok(cycle) => CycleStatus::Ready(Box::new(cycle)),
                Err(e) => CycleStatus::Failed(e),
            };
        } else if let (CycleStatus::Computing, Some(scenario)) = (&self.status, self.latest.clone())
        {
            self.spawn(&scenario);
        }
        true
    }

    /// Whether a job is running.
    pub(crate) fn busy(&self) -> bool {
        self.running.is_some()
    }
}
