//! Changing the run: a parameter (live or restarting), the terrain, a reset, a push or
//! pull.

use moit_core::models::Model;
use moit_core::models::group::live_change;
use moit_core::scenario::Scenario;
use moit_core::sim::Simulation;
use moit_core::terrain::{Segment, Terrain};

use super::history::push_bounded;
use super::open::simulation_for;
use super::run::Run;
use super::{AppState, EVENT_HISTORY, EventMark};

impl AppState {
    /// Set a parameter of the model and rebuild it. A parameter whose table entry says
    /// `restarts` restarts the run from the initial state; the others apply live: the
    /// rebuilt model carries on from the current time, mode and state (a group
    /// parameter maps the state, and a time shift moves the clock, by the core's
    /// `live_change`). Out-of-range values and unknown keys are errors (also kept for
    /// display) and leave the run alone. The limit cycle is recomputed in the background.
    pub fn set_param(&mut self, key: &str, value: f64) -> Result<(), String> {
        self.set_params(&[(key, value)])
    }

    /// Set several parameters in one change (live if every one is live), as
    /// [`AppState::set_param`] does one; the first bad value is the error and nothing
    /// changes. A walker that stands keeps standing: a live change then only changes the
    /// walker it walks off as again.
    pub fn set_params(&mut self, changes: &[(&str, f64)]) -> Result<(), String> {
        let mut scenario = self.scenario.clone();
        let specs = scenario.params.specs();
        let restarts = changes.iter().any(|(key, _)| {
            specs
                .iter()
                .find(|s| s.key == *key)
                .is_none_or(|s| s.restarts)
        });
        let mut params = scenario.params.clone();
        let result = changes
            .iter()
            .try_for_each(|&(key, value)| params.set(key, value))
            // Through the scenario, so that the initial state follows the parameters (an
            // actioned scenario starts at g(x0): its cycle search starts there too).
            .and_then(|()| scenario.set_params(params))
            .map_err(|e| e.to_string())
            .and_then(|()| {
                if restarts {
                    return simulation_for(&mut scenario).map(Change::Restart);
                }
                if self.run.standing() && self.outcome.is_none() {
                    return Ok(Change::Standing);
                }
                // Live: the running state under the new model (mapped by the change of
                // group element); if the state does not suit it, restart instead.
                match self.live_sim(&scenario) {
                    Ok(sim) if self.outcome.is_none() => Ok(Change::Live(sim)),
                    _ => simulation_for(&mut scenario).map(Change::Restart),
                }
            });
        self.adopt(scenario, result)
    }

    /// The running simulation rebuilt for `scenario`'s parameters (the core's
    /// `live_change`, from the parameters the walker runs with under a switcher: a walk
    /// may have set its speed action).
    fn live_sim(&self, scenario: &Scenario) -> Result<Simulation<Box<dyn Model>>, String> {
        let from = match self.run.switcher() {
            Some(s) => &s.walker().params,
            None => &self.scenario.params,
        };
        live_change(
            scenario.model,
            from,
            &scenario.params,
            scenario.terrain.as_ref(),
            self.run.sim(),
        )
        .map_err(|e| e.to_string())
    }

    /// Take a changed scenario and what it asks of the run, or keep everything and show
    /// the error.
    fn adopt(&mut self, scenario: Scenario, result: Result<Change, String>) -> Result<(), String> {
        let change = match result {
            Ok(change) => change,
            Err(message) => {
                self.error = Some(message.clone());
                return Err(message);
            }
        };
        self.scenario = scenario;
        match change {
            Change::Restart(sim) => self.start(sim),
            Change::Live(sim) => {
                if let Some(s) = self.run.switcher_mut() {
                    s.set_walker(self.scenario.clone());
                }
                self.go_on_with(sim);
            }
            Change::Standing => {
                if let Some(s) = self.run.switcher_mut() {
                    s.set_walker(self.scenario.clone());
                }
                self.notice = Some("standing: the change applies when it walks again".into());
                self.world_params_changed();
            }
        }
        self.error = None;
        self.request_cycles();
        Ok(())
    }

    /// Start a new run from `sim` (under a switcher for a walker), the history afresh.
    pub(super) fn start(&mut self, sim: Simulation<Box<dyn Model>>) {
        self.run = Run::new(&self.scenario, sim);
        self.restarted();
    }

    /// Carry on with `sim`, the rebuilt simulation of a live change.
    fn go_on_with(&mut self, sim: Simulation<Box<dyn Model>>) {
        let old = self.run.sim();
        let clock_moved = sim.time() != old.time();
        let state_moved = sim.state() != old.state();
        self.events_before += old.events();
        self.run.replace(sim);
        if clock_moved {
            // A time shift moved the clock, maybe backwards: the plots, the trace and
            // the world's heading assume a clock that only goes forward, so they start
            // again here.
            self.reset_world();
            self.clear_history();
            return;
        }
        // The world path goes on: the tracker turns at the new rate from now.
        self.world_params_changed();
        if state_moved {
            // The group mapped the state: a jump in the plots, not a line across, and
            // the distance from the cycle is for the new cycle, at the next crossing.
            self.piece += 1;
            self.section_distance = None;
            self.record_sample();
        }
    }

    /// The terrain the model walks, if it walks one.
    pub fn terrain(&self) -> Option<&Terrain> {
        self.model().terrain()
    }

    /// Replace the terrain (validated by the core: the error names the segment and the
    /// allowed range, and the run goes on unchanged) and restart on it.
    pub fn set_terrain(&mut self, terrain: Vec<Segment>) -> Result<(), String> {
        let mut scenario = self.scenario.clone();
        let result = Terrain::new(terrain)
            .and_then(|t| scenario.set_terrain(Some(t)))
            .map_err(|e| e.to_string())
            .and_then(|()| simulation_for(&mut scenario))
            .map(Change::Restart);
        self.adopt(scenario, result)
    }

    /// Restart the run from the scenario's initial state.
    pub fn reset(&mut self) {
        match simulation_for(&mut self.scenario) {
            Ok(sim) => self.start(sim),
            Err(message) => self.error = Some(message),
        }
    }

    pub(super) fn restarted(&mut self) {
        self.outcome = None;
        self.accumulator = 0.0;
        self.restarts += 1;
        self.events_before = 0;
        self.journey.clear();
        self.switches_seen = 0;
        self.messages_seen = 0;
        self.reset_world();
        self.clear_swim(true);
        self.clear_history();
    }

    /// Push (`direction = 1`) or pull (`-1`): add `direction · push_size` to the first
    /// velocity coordinate (for a walker, the stance leg's rate), signed so that a push
    /// moves the model's focus (a walker's hip) forward, +x. The same semantics as
    /// `moit_core::game::Character::push`, through `Simulation::set_state`.
    pub fn push(&mut self, direction: f64) -> Result<(), String> {
        let word = if direction >= 0.0 { "push" } else { "pull" };
        let result = self.try_push(direction, word);
        match &result {
            Ok(text) => {
                self.notice = Some(text.clone());
                self.error = None;
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result.map(|_| ())
    }

    fn try_push(&mut self, direction: f64, word: &'static str) -> Result<String, String> {
        if self.outcome.is_some() {
            return Err(format!("cannot {word}: the run has ended (reset first)"));
        }
        let sim = self.run.sim();
        let mode = sim.mode();
        let forward = self
            .model()
            .forward_push(mode, sim.state(), sim.input())
            .ok_or_else(|| {
                format!(
                    "cannot {word}: model '{}' has no velocity coordinates",
                    self.model_kind()
                )
            })?;
        let scale = direction.signum() * self.push_size;
        let dv: Vec<f64> = forward.iter().map(|f| f * scale).collect();
        self.apply_push(&dv, word)
    }

    /// Add `dv` (one value per generalised velocity) to the running state by the core's
    /// push (`Model::pushed`), mark it in the plots as an event named `word`, and say
    /// what changed. Push and Pull use it, and so does the motion graph's "Switch to".
    pub(super) fn apply_push(&mut self, dv: &[f64], word: &'static str) -> Result<String, String> {
        if self.outcome.is_some() {
            return Err(format!("cannot {word}: the run has ended (reset first)"));
        }
        let sim = self.run.sim();
        let mode = sim.mode();
        let before = sim.state().to_vec();
        let x = self
            .model()
            .pushed(mode, &before, dv)
            .map_err(|e| format!("cannot {word}: {e}"))?;
        self.run
            .set_state(mode, &x)
            .map_err(|e| format!("cannot {word}: {e}"))?;
        let (dof, t) = (dv.len(), self.time());
        // Name the velocities that changed (the first when none did: a zero push).
        let changed: Vec<String> = (0..dof)
            .filter(|&i| dv[i] != 0.0 || i == 0 && dv.iter().all(|v| *v == 0.0))
            .map(|i| format!("{} {:+.3}", self.state_name(dof + i), dv[i]))
            .collect();
        push_bounded(
            &mut self.events,
            EventMark {
                t,
                guard: word,
                guard_index: usize::MAX,
                mode_before: mode,
                mode_after: Some(mode),
                before,
                after: Some(x),
            },
            EVENT_HISTORY,
        );
        self.piece += 1;
        self.record_sample();
        Ok(format!("{word}: {} at t = {t:.3} s", changed.join(", ")))
    }

    /// +1 if increasing the first velocity pushes the model forward (+x), -1 if it
    /// pushes it backward (a walker's stance angle grows backwards); see
    /// `Model::forward_push`.
    pub fn forward_sign(&self) -> f64 {
        let sim = self.run.sim();
        self.model()
            .forward_push(sim.mode(), sim.state(), sim.input())
            .map_or(1.0, |f| f[0])
    }

    /// Whether a push or pull applies now: the model has velocities, the run goes on, and
    /// a walker is not standing (see [`AppState::push_blocked`]).
    pub fn can_push(&self) -> bool {
        self.model().dof().is_some() && self.outcome.is_none() && self.push_blocked().is_none()
    }

    /// Why a push cannot apply while the model otherwise takes one: a stopped walker's
    /// stance is the switcher's own.
    pub fn push_blocked(&self) -> Option<&'static str> {
        self.run
            .standing()
            .then_some("standing: the stance takes no push (press Walk first)")
    }
}

/// What a parameter change does to the run.
enum Change {
    /// A new run from this simulation.
    Restart(Simulation<Box<dyn Model>>),
    /// The run goes on under this simulation.
    Live(Simulation<Box<dyn Model>>),
    /// A walker stands: only the walker it walks off as changes.
    Standing,
}
