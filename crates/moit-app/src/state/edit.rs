//! Changing the run: a parameter (live or restarting), the terrain, a reset, a push or
//! pull.

use moit_core::models::Model;
use moit_core::models::group::live_change;
use moit_core::scenario::Scenario;
use moit_core::sim::Simulation;
use moit_core::terrain::{Segment, Terrain};

use super::history::push_bounded;
use super::open::simulation_for;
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
    /// changes.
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
                    return simulation_for(&mut scenario).map(|sim| (sim, true));
                }
                // Live: the running state under the new model (mapped by the change of
                // group element); if the state does not suit it, restart instead.
                let live = live_change(
                    scenario.model,
                    &self.scenario.params,
                    &scenario.params,
                    scenario.terrain.as_ref(),
                    &self.sim,
                )
                .map_err(|e| e.to_string());
                match live {
                    Ok(sim) if self.outcome.is_none() => Ok((sim, false)),
                    _ => simulation_for(&mut scenario).map(|sim| (sim, true)),
                }
            });
        self.adopt(scenario, result)
    }

    /// Take a changed scenario and its simulation (`restarted`: a new run; else the run
    /// goes on under the new model), or keep everything and show the error.
    fn adopt(
        &mut self,
        scenario: Scenario,
        result: Result<(Simulation<Box<dyn Model>>, bool), String>,
    ) -> Result<(), String> {
        match result {
            Ok((sim, restarted)) => {
                self.scenario = scenario;
                if restarted {
                    self.sim = sim;
                    self.restarted();
                } else {
                    self.go_on_with(sim);
                }
                self.error = None;
                self.request_cycles();
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// Carry on with `sim`, the rebuilt simulation of a live change.
    fn go_on_with(&mut self, sim: Simulation<Box<dyn Model>>) {
        let clock_moved = sim.time() != self.sim.time();
        let state_moved = sim.state() != self.sim.state();
        self.events_before += self.sim.events();
        self.sim = sim;
        if clock_moved {
            // A time shift moved the clock, maybe backwards: the plots and the trace
            // assume a clock that only goes forward, so they start again here.
            self.clear_history();
        } else if state_moved {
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
            .map(|sim| (sim, true));
        self.adopt(scenario, result)
    }

    /// Restart the run from the scenario's initial state.
    pub fn reset(&mut self) {
        match simulation_for(&mut self.scenario) {
            Ok(sim) => {
                self.sim = sim;
                self.restarted();
            }
            Err(message) => self.error = Some(message),
        }
    }

    pub(super) fn restarted(&mut self) {
        self.outcome = None;
        self.accumulator = 0.0;
        self.restarts += 1;
        self.events_before = 0;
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
        let mode = self.sim.mode();
        let forward = self
            .model()
            .forward_push(mode, self.sim.state(), self.sim.input())
            .ok_or_else(|| {
                format!(
                    "cannot {word}: model '{}' has no velocity coordinates",
                    self.model_kind()
                )
            })?;
        let before = self.sim.state().to_vec();
        let scale = direction.signum() * self.push_size;
        let dv: Vec<f64> = forward.iter().map(|f| f * scale).collect();
        moit_core::models::push(&mut self.sim, &dv).map_err(|e| format!("cannot {word}: {e}"))?;
        let x = self.sim.state().to_vec();
        let dof = dv.len();
        push_bounded(
            &mut self.events,
            EventMark {
                t: self.sim.time(),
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
        Ok(format!(
            "{word}: {} {:+.3} at t = {:.3} s",
            self.state_name(dof),
            dv[0],
            self.sim.time()
        ))
    }

    /// +1 if increasing the first velocity pushes the model forward (+x), -1 if it
    /// pushes it backward (a walker's stance angle grows backwards); see
    /// `Model::forward_push`.
    pub fn forward_sign(&self) -> f64 {
        self.model()
            .forward_push(self.sim.mode(), self.sim.state(), self.sim.input())
            .map_or(1.0, |f| f[0])
    }
}
