//! Putting the run somewhere else: a new run from a given state (a cell of the motion
//! graph), a jump of the running state (to a node's attractor), a velocity change (the
//! push across a border of the graph), and where the run stands on the model's section.

use moit_core::analysis::Section;
use moit_core::hybrid::Mode;
use moit_core::models::Model;
use moit_core::sim::Simulation;

use super::history::push_bounded;
use super::run::Run;
use super::{AppState, EVENT_HISTORY, EventMark};

impl AppState {
    /// Start a new run of the current model and parameters from `(mode, x)` (a state
    /// of the model's layout), the history afresh. A state the model refuses is an
    /// error (also kept for display) and the run goes on.
    pub fn restart_at(&mut self, mode: Mode, x: &[f64]) -> Result<(), String> {
        let result = self.simulation_at(mode, x);
        match result {
            Ok(sim) => {
                self.run = Run::new(&self.scenario, sim);
                self.restarted();
                self.error = None;
                self.notice = Some(format!("restarted at {}", self.describe(x)));
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    fn simulation_at(&self, mode: Mode, x: &[f64]) -> Result<Simulation<Box<dyn Model>>, String> {
        let fail = |e: &dyn std::fmt::Display| format!("cannot start at that state: {e}");
        let model = self.scenario.build().map_err(|e| fail(&e))?;
        if x.len() != model.dim() {
            return Err(fail(&format!(
                "{} values for a state of {}",
                x.len(),
                model.dim()
            )));
        }
        model.check_state(mode, x).map_err(|e| fail(&e))?;
        Simulation::new(model, mode, x, self.scenario.sim).map_err(|e| fail(&e))
    }

    /// Move the running state to `(mode, x)` while the clock runs on (marked in the plots
    /// as a jump); after the run has ended, a new run starts there instead.
    pub fn jump_to(&mut self, mode: Mode, x: &[f64]) -> Result<(), String> {
        if self.outcome.is_some() {
            return self.restart_at(mode, x);
        }
        let before = self.sim().state().to_vec();
        let mode_before = self.sim().mode();
        let result = if x.len() == before.len() {
            self.model()
                .check_state(mode, x)
                .map_err(|e| e.to_string())
                .and_then(|()| self.run.set_state(mode, x))
        } else {
            Err(format!(
                "{} values for a state of {}",
                x.len(),
                before.len()
            ))
        };
        if let Err(e) = result {
            let message = format!("cannot jump there: {e}");
            self.error = Some(message.clone());
            return Err(message);
        }
        let t = self.time();
        push_bounded(
            &mut self.events,
            EventMark {
                t,
                guard: "jump",
                guard_index: usize::MAX,
                mode_before,
                mode_after: Some(mode),
                before,
                after: Some(x.to_vec()),
            },
            EVENT_HISTORY,
        );
        self.piece += 1;
        self.section_distance = None;
        self.record_sample();
        self.error = None;
        self.notice = Some(format!("jumped to {} at t = {t:.3} s", self.describe(x)));
        Ok(())
    }

    /// Add `delta` (one value per state component; only the velocities may be non-zero)
    /// to the running state through the push of Push and Pull (`Model::pushed`), marked
    /// in the plots as `word`. A change of a position, or a model without velocities, is
    /// an error (kept for display) and the run goes on.
    pub fn change_velocity(&mut self, delta: &[f64], word: &'static str) -> Result<(), String> {
        let dim = self.sim().state().len();
        let result = match self.model().dof() {
            _ if delta.len() != dim => Err(format!(
                "cannot {word}: {} values for a state of {dim}",
                delta.len()
            )),
            Some(dof)
                if delta
                    .iter()
                    .enumerate()
                    .all(|(i, d)| *d == 0.0 || (dof..2 * dof).contains(&i)) =>
            {
                self.apply_push(&delta[dof..2 * dof], word)
            }
            Some(_) => Err(format!("cannot {word}: only velocities can be pushed")),
            None => Err(format!(
                "cannot {word}: model '{}' has no velocity coordinates",
                self.model_kind()
            )),
        };
        match result {
            Ok(text) => {
                self.notice = Some(text);
                self.error = None;
                Ok(())
            }
            Err(message) => {
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// The state just after the run's last crossing of the model's cycle section (a
    /// walker's heel strike), when the section is an event and one is in the history.
    pub fn section_state(&self) -> Option<Vec<f64>> {
        let spec = self.model().cycle_spec()?;
        let Section::Event { mode, guard } = spec.section else {
            return None;
        };
        self.events
            .iter()
            .rev()
            .find(|e| e.mode_before == mode && e.guard_index == guard)
            .and_then(|e| e.after.clone())
    }

    /// `name = value` of each component of a state, for messages.
    fn describe(&self, x: &[f64]) -> String {
        let parts: Vec<String> = x
            .iter()
            .enumerate()
            .take(4)
            .map(|(i, v)| format!("{} = {v:.3}", self.state_name(i)))
            .collect();
        let more = if x.len() > 4 { ", …" } else { "" };
        format!("{}{more}", parts.join(", "))
    }
}
