//! Opening a scenario (a built-in name or a `.toml` path) or a model's defaults, with a
//! scenario known to work when the asked-for one does not.

use std::collections::VecDeque;

use moit_core::models::{Model, ModelKind};
use moit_core::scenario::{BUILTIN, Scenario};
use moit_core::sim::{Simulation, Trace};

use super::run::Run;
use super::{AppState, DEFAULT_PUSH, DEFAULT_SCENARIOS, TRACE_DT};
use super::{swim, world};
use crate::cycle::CycleJobs;

/// A scenario that is known to work, for when the requested one does not.
fn fallback_scenario() -> (Scenario, Simulation<Box<dyn Model>>) {
    let candidates = DEFAULT_SCENARIOS
        .iter()
        .map(|name| Scenario::builtin(name))
        .chain(ModelKind::ALL.iter().map(|&k| Ok(Scenario::for_model(k))));
    for scenario in candidates.flatten() {
        if let Ok(sim) = scenario.simulation() {
            return (scenario, sim);
        }
    }
    // Only reachable if every built-in model is broken, which the core's tests rule out.
    panic!("moit-app: no built-in scenario can be simulated");
}

/// Build the simulation of `scenario`; if its initial state does not suit its parameters
/// (a slider moved the slope past the wheel's stance angle), restart from the model's
/// default initial state for these parameters instead.
pub(super) fn simulation_for(
    scenario: &mut Scenario,
) -> Result<Simulation<Box<dyn Model>>, String> {
    match scenario.simulation() {
        Ok(sim) => Ok(sim),
        Err(first) => {
            let model = scenario.build().map_err(|e| e.to_string())?;
            let (mode, x) = scenario.model.default_initial(&scenario.params);
            if model.check_state(mode, &x).is_err() {
                return Err(first.to_string());
            }
            scenario.initial_mode = mode;
            scenario.initial = x;
            scenario.simulation().map_err(|e| e.to_string())
        }
    }
}

impl AppState {
    /// Open a built-in scenario name or a `.toml` path. On failure the default scenario
    /// runs and [`AppState::error`] says why: this never fails.
    pub fn open(name_or_path: &str) -> Self {
        match Self::try_open(name_or_path) {
            Ok(state) => state,
            Err(message) => {
                let (scenario, sim) = fallback_scenario();
                let name = scenario.name.clone();
                let mut state = Self::with(scenario, name, sim);
                state.error = Some(message);
                state
            }
        }
    }

    /// Open a built-in scenario name or a `.toml` path; the error reads
    /// `could not open <name>: <why>`.
    pub fn try_open(name_or_path: &str) -> Result<Self, String> {
        let (scenario, sim) = Self::load_scenario(name_or_path)?;
        Ok(Self::with(scenario, name_or_path.to_string(), sim))
    }

    fn load_scenario(name_or_path: &str) -> Result<(Scenario, Simulation<Box<dyn Model>>), String> {
        let name = name_or_path.trim();
        let fail = |e: &dyn std::fmt::Display| format!("could not open {name}: {e}");
        if name.is_empty() {
            return Err(fail(&"no scenario name or path given"));
        }
        let mut scenario = Scenario::load(name).map_err(|e| fail(&e))?;
        let sim = simulation_for(&mut scenario).map_err(|e| fail(&e))?;
        Ok((scenario, sim))
    }

    fn with(scenario: Scenario, source: String, sim: Simulation<Box<dyn Model>>) -> Self {
        let trace = Trace::sampled(&sim, TRACE_DT);
        let run = Run::new(&scenario, sim);
        let mut state = Self {
            scenario,
            source,
            run,
            speed: 1.0,
            stop_at_t_max: true,
            phase_pair: 0,
            series_channel: None,
            push_size: DEFAULT_PUSH,
            swim_joints: super::DEFAULT_SWIM_JOINTS,
            paused: false,
            outcome: None,
            error: None,
            notice: None,
            accumulator: 0.0,
            samples: VecDeque::new(),
            events: VecDeque::new(),
            trail: VecDeque::new(),
            footprints: VecDeque::new(),
            trace,
            piece: 0,
            restarts: 0,
            dropped_backlog: 0,
            events_before: 0,
            cycle: CycleJobs::new(),
            reference: CycleJobs::new(),
            reference_of: None,
            reference_shared: true,
            section_distance: None,
            last_ticks: 0,
            journey: VecDeque::new(),
            switches_seen: 0,
            messages_seen: 0,
            world: world::World::default(),
            swim: swim::Swim::default(),
        };
        state.reset_world();
        state.clear_history();
        state.request_cycles();
        state
    }

    /// Replace the running scenario with `name_or_path` (the side panel's "Load"). On
    /// failure the current run goes on and the error is kept for display.
    pub fn load(&mut self, name_or_path: &str) -> Result<(), String> {
        match Self::load_scenario(name_or_path) {
            Ok((scenario, sim)) => {
                self.install(scenario, name_or_path.trim().to_string(), sim);
                self.error = None;
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// Switch to another model: its built-in scenario if there is one, else its defaults.
    pub fn set_model(&mut self, kind: ModelKind) {
        if kind == self.scenario.model {
            return;
        }
        let attempt = if BUILTIN.iter().any(|(n, _)| *n == kind.name()) {
            Self::load_scenario(kind.name())
        } else {
            Err(String::new())
        };
        let result = attempt.or_else(|_| {
            let mut scenario = Scenario::for_model(kind);
            simulation_for(&mut scenario)
                .map(|sim| (scenario, sim))
                .map_err(|e| format!("could not start {kind}: {e}"))
        });
        match result {
            Ok((scenario, sim)) => {
                self.install(scenario, kind.name().to_string(), sim);
                self.error = None;
            }
            Err(message) => self.error = Some(message),
        }
    }

    fn install(&mut self, scenario: Scenario, source: String, sim: Simulation<Box<dyn Model>>) {
        self.scenario = scenario;
        self.source = source;
        self.phase_pair = 0;
        self.series_channel = None;
        self.notice = None;
        self.start(sim);
        self.request_cycles();
    }
}
