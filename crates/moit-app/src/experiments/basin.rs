//! The basin of the running scenario's gait, computed on a background thread
//! (`moit_core::experiments::stance_rate_basin`) for the parameters it was asked for.

use std::sync::mpsc::{self, Receiver, TryRecvError};

use moit_core::experiments;
use moit_core::scenario::Scenario;

/// The basin of the running scenario's gait over its stance rate: factors `k` on the
/// cycle's `q1_dot` just after heel strike, in `[BASIN_K.0, BASIN_K.1]`, `BASIN_K.2`
/// starts (fig. 6.46's axis; `experiments::velocity_basin`).
pub const BASIN_K: (f64, f64, usize) = (0.5, 1.5, 21);

/// Where the running scenario's basin stands.
#[derive(Debug)]
pub enum BasinStatus {
    /// Not computed.
    NotRun,
    /// On a background thread, for this scenario (its parameters when it was asked for).
    Running(Box<Scenario>),
    /// For this scenario: `(k_min, k_max, count)` of the starts that return to the cycle
    /// (`None`: none does), or why there is no basin
    /// (`moit_core::experiments::stance_rate_basin`).
    Done(Box<Scenario>, Result<Option<(f64, f64, usize)>, String>),
}

impl BasinStatus {
    /// The scenario the basin is (being) computed for.
    pub fn scenario(&self) -> Option<&Scenario> {
        match self {
            BasinStatus::NotRun => None,
            BasinStatus::Running(s) | BasinStatus::Done(s, _) => Some(s),
        }
    }
}

type BasinResult = Result<Option<(f64, f64, usize)>, String>;

/// The basin's status and its background job, if one runs.
pub(super) struct BasinJob {
    status: BasinStatus,
    rx: Option<Receiver<BasinResult>>,
}

impl BasinJob {
    pub(super) fn new() -> Self {
        Self {
            status: BasinStatus::NotRun,
            rx: None,
        }
    }

    pub(super) fn status(&self) -> &BasinStatus {
        &self.status
    }

    /// Whether a computation is running.
    pub(super) fn busy(&self) -> bool {
        self.rx.is_some()
    }

    /// Start computing the basin of `scenario` (nothing while one is being computed).
    pub(super) fn run(&mut self, scenario: &Scenario) {
        if self.rx.is_some() {
            return;
        }
        let (tx, rx) = mpsc::channel();
        let job = scenario.clone();
        let spawned = std::thread::Builder::new()
            .name("moit-basin".into())
            .spawn(move || {
                let (lo, hi, n) = BASIN_K;
                let _ = tx.send(experiments::stance_rate_basin(&job, lo, hi, n));
            });
        let scenario = Box::new(scenario.clone());
        match spawned {
            Ok(_) => {
                self.rx = Some(rx);
                self.status = BasinStatus::Running(scenario);
            }
            Err(e) => {
                self.status =
                    BasinStatus::Done(scenario, Err(format!("could not start a thread: {e}")))
            }
        }
    }

    /// Collect a finished computation; returns whether one finished.
    pub(super) fn poll(&mut self) -> bool {
        let Some(rx) = &self.rx else {
            return false;
        };
        let result = match rx.try_recv() {
            Ok(result) => result,
            Err(TryRecvError::Empty) => return false,
            Err(TryRecvError::Disconnected) => Err("the basin computation panicked".into()),
        };
        if let BasinStatus::Running(scenario) =
            std::mem::replace(&mut self.status, BasinStatus::NotRun)
        {
            self.status = BasinStatus::Done(scenario, result);
        }
        self.rx = None;
        true
    }
}
