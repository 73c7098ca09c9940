//! What the UI displays about the run: the status line, the limit cycle, the time
//! series' channels and the names of the state's components.

use super::{AppState, CONVERGED_TOL, Sample};
use crate::cycle::{CycleStatus, LimitCycle};
use moit_core::models::Motion;
use moit_core::transition::{Primitive, Request};

impl AppState {
    /// One line for the status display: the outcome once the run has ended (`fell: ...`
    /// with the reason, `Zeno: ...`), else `converged` (to the limit cycle), `walking`
    /// (`rolling`, `running`) and `paused`.
    pub fn status_text(&self) -> String {
        let motion = self.motion_text();
        match (&self.outcome, self.paused) {
            (Some(o), _) => o.to_string(),
            (None, true) => format!("paused ({motion})"),
            (None, false) => motion,
        }
    }

    /// `converged (|Δ| = …)`, `walking (|Δ| = … from the limit cycle)` or just the verb;
    /// a stopped walker is `standing (<mode>)`, and a request waiting says so.
    fn motion_text(&self) -> String {
        let due = |r: Request| {
            self.waiting_since()
                .is_some_and(|(w, after)| w == r && after <= self.time())
        };
        if self.primitive() == Primitive::Stand {
            let mode = self.model().mode_name(self.sim().mode());
            return if due(Request::Go) {
                format!("standing ({mode}), winding up to walk")
            } else {
                format!("standing ({mode})")
            };
        }
        let verb = self.model_kind().info().motion.verb();
        let text = match self.section_distance {
            Some(d) if d < CONVERGED_TOL => format!("converged to the limit cycle (|Δ| = {d:.1e})"),
            Some(d) => format!("{verb} (|Δ| = {d:.1e} from the limit cycle)"),
            None => verb.to_string(),
        };
        if due(Request::Stop) {
            format!("{text}, stopping at the next heel strike")
        } else {
            text
        }
    }

    /// Whether the model is a legged walker (its registry entry's motion).
    pub fn is_walker(&self) -> bool {
        self.model_kind().info().motion == Motion::Walk
    }

    /// Whether the last crossing of the cycle's section was within [`CONVERGED_TOL`] of
    /// the fixed point.
    pub fn converged(&self) -> bool {
        self.outcome.is_none() && self.section_distance.is_some_and(|d| d < CONVERGED_TOL)
    }

    /// Distance from the fixed point at the last section crossing (once the cycle is
    /// known).
    pub fn section_distance(&self) -> Option<f64> {
        self.section_distance
    }

    /// The limit cycle of the current parameters: not applicable, computing, ready or
    /// failed. Call [`AppState::poll_cycle`] to collect a finished job.
    pub fn cycle_status(&self) -> &CycleStatus {
        self.cycle.status()
    }

    /// The limit cycle, once known.
    pub fn limit_cycle(&self) -> Option<&LimitCycle> {
        match self.cycle.status() {
            CycleStatus::Ready(c) => Some(c),
            _ => None,
        }
    }

    /// Collect the background cycle computation if it has finished (the UI calls this
    /// every frame). Returns whether anything changed.
    pub fn poll_cycle(&mut self) -> bool {
        // Both, whatever the first says.
        let current = self.cycle.poll();
        self.reference.poll() | current
    }

    /// Whether a background cycle computation (the current or the reference cycle) is
    /// running.
    pub fn cycle_busy(&self) -> bool {
        self.cycle.busy() || self.reference.busy()
    }

    /// Names of the time-series channels: the state components, the inputs (`u.name`)
    /// and, for CPG models, the CPG's output (the paddle).
    pub fn series_names(&self) -> Vec<String> {
        let m = self.model();
        let mut names: Vec<String> = (0..m.dim()).map(|i| self.state_name(i)).collect();
        names.extend((0..m.input_dim()).map(|i| format!("u.{}", m.input_name(i))));
        if let Some(name) = self.cpg_output_name() {
            names.push(name.into());
        }
        names
    }

    /// The channel the time series shows: the chosen one, else the CPG's output for CPG
    /// models, else the phase portrait's coordinate.
    pub fn series_index(&self) -> usize {
        let n = self.series_names().len();
        match self.series_channel {
            Some(c) if c < n => c,
            _ if self.cpg_output_name().is_some() => n - 1,
            _ => self.phase_indices().0,
        }
    }

    /// Channel `c` of a sample, as a function (built once per plot).
    pub fn series(&self, c: usize) -> impl Fn(&Sample) -> Option<f64> + '_ {
        let model = self.model();
        let dim = model.dim();
        let inputs = model.input_dim();
        move |s: &Sample| {
            if c < dim {
                s.x.get(c).copied()
            } else if c < dim + inputs {
                s.u.get(c - dim).copied()
            } else {
                model.cpg_output(&s.x).map(|(_, v)| v)
            }
        }
    }

    /// The name of the CPG's output, for models coupled to a CPG (core's
    /// `Model::cpg_output`: the ball's paddle, the walker's hip torque).
    fn cpg_output_name(&self) -> Option<&'static str> {
        self.model()
            .cpg_output(self.sim().state())
            .map(|(name, _)| name)
    }

    /// The `(q, q̇)` index pair of the phase portrait.
    pub fn phase_indices(&self) -> (usize, usize) {
        let pairs = self.model().phase_pairs();
        pairs
            .get(self.phase_pair)
            .or(pairs.first())
            .copied()
            .unwrap_or((0, 1.min(self.model().dim().saturating_sub(1))))
    }

    /// Name of state component `i`.
    pub fn state_name(&self, i: usize) -> String {
        if i < self.model().dim() {
            self.model().state_name(i).into_owned()
        } else {
            format!("x{i}")
        }
    }
}
