//! What runs: a model's simulation, or, for a walker that can stop ([`Model::biped`]), a
//! [`Switcher`] that runs the walker or its stance on one clock and switches between
//! them at the next eligible event after a request (thesis 7.3).
//!
//! The switcher's simulation changes its state layout at a switch (the walker's angles,
//! the stance's `[q, q̇]`), so the history that assumes one layout starts again there
//! (see `driver`); the journey rows ([`JourneyRow`], one layout for both primitives: the
//! support leg's `(q1, q̇1)`) are the core's and are drained into a ring of bounded length
//! each tick.

use moit_core::hybrid::Mode;
use moit_core::models::Model;
use moit_core::pose::Drawing;
use moit_core::scenario::Scenario;
use moit_core::sim::{Observer, Outcome, Simulation};
use moit_core::transition::{JourneyRow, Primitive, Switcher};

/// Seconds between the journey rows sampled between events (the support-leg plot's
/// resolution; the rows at every jump and switch come as well).
pub(super) const JOURNEY_DT: f64 = 1.0 / 60.0;

/// The running simulation, plain or under a [`Switcher`] (each boxed: a simulation is
/// large, and a switcher holds one).
pub(crate) enum Run {
    /// A model that cannot stop and walk again (or whose switcher could not start).
    Plain(Box<Simulation<Box<dyn Model>>>),
    /// A walker that can: its simulation, or its stance's while standing.
    Switched(Box<Switcher>),
}

impl Run {
    /// The run of `scenario` from `sim` (its simulation, built by the caller): under a
    /// switcher when the model is a biped (the scenario's planned transitions with it).
    pub(crate) fn new(scenario: &Scenario, sim: Simulation<Box<dyn Model>>) -> Self {
        if sim.system().biped().is_none() {
            return Run::Plain(Box::new(sim));
        }
        match Switcher::new(scenario) {
            Ok(mut switcher) => {
                // The caller's simulation may start elsewhere than the scenario's own
                // (`simulation_for` falls back to the model's default start).
                switcher.replace_sim(sim);
                switcher.record(Some(JOURNEY_DT));
                Run::Switched(Box::new(switcher))
            }
            Err(_) => Run::Plain(Box::new(sim)),
        }
    }

    /// The running simulation (the walker's or the stance's under a switcher).
    pub(crate) fn sim(&self) -> &Simulation<Box<dyn Model>> {
        match self {
            Run::Plain(sim) => sim,
            Run::Switched(s) => s.sim(),
        }
    }

    /// The switcher, for walkers.
    pub(crate) fn switcher(&self) -> Option<&Switcher> {
        match self {
            Run::Plain(_) => None,
            Run::Switched(s) => Some(s),
        }
    }

    /// The switcher, to make requests of.
    pub(crate) fn switcher_mut(&mut self) -> Option<&mut Switcher> {
        match self {
            Run::Plain(_) => None,
            Run::Switched(s) => Some(s),
        }
    }

    /// The primitive running: a plain run is "walking" whatever it does.
    pub(crate) fn primitive(&self) -> Primitive {
        self.switcher().map_or(Primitive::Walk, Switcher::primitive)
    }

    /// Whether a switcher runs the stance now.
    pub(crate) fn standing(&self) -> bool {
        self.primitive() == Primitive::Stand
    }

    /// Advance to `t`, performing the planned transitions on the way.
    pub(crate) fn run_until<O: Observer>(&mut self, t: f64, obs: &mut O) -> Option<Outcome> {
        match self {
            Run::Plain(sim) => sim.run_until(t, obs),
            Run::Switched(s) => s.run_until(t, obs),
        }
    }

    /// Carry on with `sim` (a live change or a push rebuilt the running model): the
    /// switcher keeps its primitive and its plan.
    pub(crate) fn replace(&mut self, sim: Simulation<Box<dyn Model>>) {
        match self {
            Run::Plain(old) => **old = sim,
            Run::Switched(s) => s.replace_sim(sim),
        }
    }

    /// The drawing now: the switcher's places the stance at the walker's feet.
    pub(crate) fn draw(&self) -> Drawing {
        match self {
            Run::Plain(sim) => sim.system().draw(sim.mode(), sim.state(), sim.input()),
            Run::Switched(s) => s.draw(),
        }
    }

    /// The drawing of the running model at `(mode, x)` (a state of its layout), placed in
    /// the world as [`Run::draw`] places it (but at the stance's own hip height).
    pub(crate) fn draw_state(&self, mode: Mode, x: &[f64]) -> Drawing {
        let sim = self.sim();
        match (self.switcher(), sim.system().as_stance()) {
            (Some(s), Some(stance)) if s.primitive() == Primitive::Stand => {
                stance.draw_placed(x, &s.placement())
            }
            _ => sim.system().draw(mode, x, sim.input()),
        }
    }

    /// The journey rows kept since the last drain, emptied: the switcher records afresh
    /// (its `record` starts a new list), so the app's copy is the only one that grows,
    /// and it is bounded. The first row of each list repeats the current state and is
    /// left out.
    pub(crate) fn drain_journey(&mut self, into: &mut impl FnMut(JourneyRow)) {
        let Run::Switched(s) = self else {
            return;
        };
        for row in s.rows().iter().skip(1) {
            into(row.clone());
        }
        s.record(Some(JOURNEY_DT));
    }
}

impl Run {
    /// Replace the running state (a push), keeping time and mode. Under a switcher the
    /// walker's model is rebuilt from its scenario and starts at the new state; the
    /// stance cannot be pushed (the switcher builds it and keeps it to itself).
    pub(crate) fn set_state(&mut self, mode: Mode, x: &[f64]) -> Result<(), String> {
        match self {
            Run::Plain(sim) => sim.set_state(mode, x).map_err(|e| e.to_string()),
            Run::Switched(s) if s.primitive() == Primitive::Stand => {
                Err("not while standing: the stance is the switcher's own (walk first)".into())
            }
            Run::Switched(s) => {
                let model = s.walker().build().map_err(|e| e.to_string())?;
                let sim = Simulation::new_at(model, s.time(), mode, x, *s.sim().options())
                    .map_err(|e| e.to_string())?;
                s.replace_sim(sim);
                Ok(())
            }
        }
    }
}
