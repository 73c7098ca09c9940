//! Embedding moit in a game: characters stepped on a fixed internal substep, poses in
//! world coordinates, pushes and pulls.
//!
//! A [`Character`] owns a simulation of any registry model on a fixed RK4 substep, so a
//! frame costs the same every time and two runs with the same frame times give the same
//! numbers. [`Character::step`] takes the frame's `dt`, advances as many whole substeps as
//! fit (carrying the remainder, capped so a long stall cannot freeze the game) and
//! allocates nothing. [`Character::pose_into`] refills a reusable [`Drawing`].
//!
//! ```
//! use moit_core::game::Character;
//! use moit_core::pose::Drawing;
//! use moit_core::scenario::Scenario;
//!
//! let mut crowd: Vec<Character> = (0..100)
//!     .map(|i| {
//!         let mut s = Scenario::builtin("rimless-wheel").unwrap();
//!         s.set(&format!("slope={}", 0.08 + 0.0002 * i as f64)).unwrap();
//!         Character::new(&s, 1.0 / 600.0).unwrap()
//!     })
//!     .collect();
//! let mut pose = Drawing::default();
//! for _frame in 0..60 {
//!     for c in crowd.iter_mut() {
//!         c.step(1.0 / 60.0);
//!         c.pose_into(&mut pose); // hand `pose.segments`, `pose.discs` to the renderer
//!     }
//! }
//! assert!((crowd[0].time() - 1.0).abs() < 1e-9);
//! ```

use crate::Error;
use crate::hybrid::Mode;
use crate::integrate::Method;
use crate::models::Model;
use crate::pose::Drawing;
use crate::scenario::Scenario;
use crate::sim::{Event, Observer, Outcome, Simulation};
use crate::transition::{Primitive, Request, Switcher};
use crate::world::{Footprint, WorldPose, WorldTracker};

/// Largest number of substeps one call to [`Character::step`] takes (a stalled frame
/// drops the backlog instead of freezing the game).
pub const MAX_SUBSTEPS_PER_FRAME: u32 = 240;

/// The fixed-substep clock of a game-loop runner ([`Character`] and
/// [`crate::swimmer::Swimmer`]): a frame's `dt` is added to a backlog, and the whole
/// substeps in it (at most [`MAX_SUBSTEPS_PER_FRAME`]) are due; the rest carries over.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FrameClock {
    substep: f64,
    backlog: f64,
    substeps: u64,
}

impl FrameClock {
    pub(crate) fn new(substep: f64) -> Self {
        Self {
            substep,
            backlog: 0.0,
            substeps: 0,
        }
    }

    /// The time to run to for a frame of `dt` seconds, or `None` when no whole substep is
    /// due (or `dt` is not a positive number). Targets are on the substep grid,
    /// `t = k · substep`, so a long game does not drift.
    pub(crate) fn frame(&mut self, dt: f64) -> Option<f64> {
        if !(dt.is_finite() && dt > 0.0) {
            return None;
        }
        self.backlog += dt;
        let n = ((self.backlog / self.substep) as u64).min(MAX_SUBSTEPS_PER_FRAME as u64);
        if n == 0 {
            return None;
        }
        self.substeps += n;
        self.backlog = (self.backlog - n as f64 * self.substep).min(self.substep);
        Some(self.substeps as f64 * self.substep)
    }
}

/// A game-loop runner's settings from a scenario's: RK4 on a fixed `substep`, and no
/// time, step or event limit of its own (a game runs until it stops the body).
pub(crate) fn game_options(
    scenario: &Scenario,
    substep: f64,
) -> Result<crate::sim::SimOptions, Error> {
    let mut options = scenario.sim;
    options.integrator = Method::rk4(substep);
    options.t_max = 1e7;
    options.max_steps = 1_000_000_000;
    options.max_events = 100_000_000;
    options.validate()?;
    Ok(options)
}

/// One simulated character (a walker, a wheel, a ball) for a game loop.
pub struct Character {
    scenario: Scenario,
    /// The running primitive: the scenario's model, or the stance a walker stopped into.
    switcher: Switcher,
    clock: FrameClock,
    /// The world frame: heading, footprints (thesis 8.2.2 turning).
    tracker: WorldTracker,
    /// The walker's model, for the tracker's heel strikes (the running primitive may be
    /// the stance by the time a frame's events are read).
    walker_model: Box<dyn Model>,
    /// The jumps of the frame being stepped, read by the tracker after it.
    jumps: Jumps,
}

/// The jumps of one frame, kept for the world tracker (an observer cannot see the model).
#[derive(Default)]
struct Jumps {
    list: Vec<Jump>,
}

struct Jump {
    t: f64,
    mode_before: Mode,
    guard: usize,
    mode_after: Mode,
    x_before: Vec<f64>,
    x_after: Vec<f64>,
}

impl Observer for Jumps {
    fn on_event(&mut self, e: &Event<'_>) {
        if let Some(mode_after) = e.mode_after {
            self.list.push(Jump {
                t: e.t,
                mode_before: e.mode_before,
                guard: e.guard,
                mode_after,
                x_before: e.x_before.to_vec(),
                x_after: e.x_after.to_vec(),
            });
        }
    }
    fn uses_dense_output(&self) -> bool {
        false
    }
}

impl Character {
    /// A character running `scenario` with RK4 on a fixed `substep` (seconds).
    pub fn new(scenario: &Scenario, substep: f64) -> Result<Self, Error> {
        let options = game_options(scenario, substep)?;
        let model = scenario.build()?;
        model.check_state(scenario.initial_mode, &scenario.initial)?;
        // From the scenario's time shift, as `Scenario::simulation` starts.
        let t0 = crate::models::group::GroupValues::of(&scenario.params).time_shift;
        let walker_model = scenario.build()?;
        let tracker = WorldTracker::new(
            &*walker_model,
            &scenario.params,
            t0,
            scenario.initial_mode,
            &scenario.initial,
        );
        let sim = Simulation::new_at(model, t0, scenario.initial_mode, &scenario.initial, options)?;
        Ok(Self {
            scenario: scenario.clone(),
            switcher: Switcher::with_simulation(scenario, sim)?,
            clock: FrameClock::new(substep),
            tracker,
            walker_model,
            jumps: Jumps::default(),
        })
    }

    /// Advance by a frame of `dt` seconds in whole substeps; returns the outcome if the
    /// character's run has ended (a fall, a rest).
    pub fn step(&mut self, dt: f64) -> Option<&Outcome> {
        if self.switcher.outcome().is_none()
            && let Some(target) = self.clock.frame(dt)
        {
            let (primitive, switches) = (self.switcher.primitive(), self.switcher.switches().len());
            self.switcher.run_until(target, &mut self.jumps);
            self.follow(primitive, switches);
        }
        self.switcher.outcome()
    }

    /// Feed the frame's jumps and switches, in time order, to the world tracker: heel
    /// strikes while walking, `stand` at a stop, `resume` at a go.
    fn follow(&mut self, mut primitive: Primitive, seen: usize) {
        let switches = &self.switcher.switches()[seen..];
        let mut next = 0;
        for j in self.jumps.list.drain(..) {
            // A stop fires at the strike it follows (same time): the strike comes first.
            while let Some(sw) = switches.get(next).filter(|sw| sw.t < j.t) {
                primitive = switch(&mut self.tracker, &*self.walker_model, sw);
                next += 1;
            }
            if primitive == Primitive::Walk {
                self.tracker.on_jump(
                    &*self.walker_model,
                    j.t,
                    (j.mode_before, j.guard, &j.x_before),
                    (j.mode_after, &j.x_after),
                );
            }
        }
        for sw in &switches[next..] {
            switch(&mut self.tracker, &*self.walker_model, sw);
        }
    }

    /// The configuration in 3-D world coordinates (z up; the walker's heading, sides and
    /// sway: [`crate::world`]), written into `out` (its buffers reused). Joints per
    /// bone for a skeleton ([`crate::world::Joint`]).
    ///
    /// ```
    /// use moit_core::game::Character;
    /// use moit_core::scenario::Scenario;
    /// use moit_core::world::WorldPose;
    ///
    /// let mut s = Scenario::builtin("kneed-walker-cpg").unwrap();
    /// s.set("turn_rate=0.5").unwrap();
    /// let mut c = Character::new(&s, 1.0 / 600.0).unwrap();
    /// let mut pose = WorldPose::default();
    /// for _frame in 0..300 {
    ///     c.step(1.0 / 60.0);
    ///     c.world_pose_into(&mut pose); // place the skeleton: pose.joints
    /// }
    /// assert!((c.heading() - 0.5 * c.time()).abs() < 1e-9);
    /// let pelvis = pose.joints.iter().find(|j| j.name == "pelvis").unwrap();
    /// assert!(pelvis.position.z > 0.5);
    /// assert!(c.footprints().len() >= 8); // one at the start, one per heel strike
    /// ```
    pub fn world_pose_into(&self, out: &mut WorldPose) {
        let sim = self.switcher.sim();
        let sway = sim.system().sway_angle(sim.mode(), sim.state());
        let d = self.switcher.draw();
        self.tracker.pose_of_drawing(&d, self.time(), sway, out);
    }

    /// The configuration in 3-D world coordinates ([`Character::world_pose_into`]).
    pub fn world_pose(&self) -> WorldPose {
        let mut out = WorldPose::default();
        self.world_pose_into(&mut out);
        out
    }

    /// The footprints so far (world; one at the start, one per heel strike).
    pub fn footprints(&self) -> &[Footprint] {
        self.tracker.footprints()
    }

    /// The heading ψ (rad, from +x towards +y; `turn_rate` × the time walked).
    pub fn heading(&self) -> f64 {
        self.tracker.heading(self.time())
    }

    /// The world tracker (footprints, friction needed: [`WorldTracker`]).
    pub fn world(&self) -> &WorldTracker {
        &self.tracker
    }

    /// The configuration in world coordinates (Y up), written into `out` (its buffers are
    /// reused: no allocation once they have grown).
    pub fn pose_into(&self, out: &mut Drawing) {
        let d = self.switcher.draw();
        out.segments.clear();
        out.segments.extend_from_slice(&d.segments);
        out.discs.clear();
        out.discs.extend_from_slice(&d.discs);
        out.focus = d.focus;
    }

    /// The configuration in world coordinates (Y up).
    pub fn pose(&self) -> Drawing {
        let mut d = Drawing::default();
        self.pose_into(&mut d);
        d
    }

    /// A push (or, with negative values, a pull): add `delta_velocity` to the velocity
    /// components of the state (the second half of `[q, q̇]` for mechanical models; the
    /// slice must have one entry per coordinate; a locked knee stays locked). Errors name
    /// the field. The same push as the app's ([`crate::models::push`]).
    pub fn push(&mut self, delta_velocity: &[f64]) -> Result<(), Error> {
        self.switcher.push(delta_velocity)
    }

    /// The velocity change of a unit push forward (see [`Model::forward_push`]): scale
    /// it and give it to [`Character::push`].
    pub fn forward_push(&self) -> Option<Vec<f64>> {
        let sim = self.switcher.sim();
        sim.system()
            .forward_push(sim.mode(), sim.state(), sim.input())
    }

    /// Change a parameter live (`"speed=1.2"`, `"offset=0.05"`: a group parameter, a gain,
    /// a slope): the model is rebuilt with the new value and the motion continues from the
    /// current time and state; a group parameter's change maps the state by the group
    /// ([`crate::models::group::live_change`]), so a walker on its gait walks the new
    /// gait at once. The value is checked against the model's parameter table.
    ///
    /// While the character stands (after [`Character::stop`]) the change is kept for
    /// the walk it starts again with.
    pub fn set_param(&mut self, assignment: &str) -> Result<(), Error> {
        // The walker's own parameters as they are now (a go may have set its speed).
        let current = self.switcher.walker().params.clone();
        let mut scenario = self.scenario.clone();
        scenario.params = current.clone();
        scenario.params.set_text(assignment)?;
        // The tracker's copy of the walker (before anything changes: an error leaves the
        // character as it was).
        let walker_model = scenario.build()?;
        if self.switcher.primitive() == Primitive::Walk {
            // Rebuilt on the same terrain; a group parameter's change maps the state too.
            let sim = crate::models::group::live_change(
                scenario.model,
                &current,
                &scenario.params,
                scenario.terrain.as_ref(),
                self.switcher.sim(),
            )?;
            self.switcher.replace_sim(sim);
        }
        self.switcher.set_walker(scenario.clone());
        self.walker_model = walker_model;
        self.tracker.set_params(&scenario.params, self.time());
        self.scenario = scenario;
        Ok(())
    }

    /// Ask a walker to stop: at its next heel strike it stands (thesis 7.3.1; the
    /// stance's speed action and fast convergence chosen for its speed). An error for a
    /// model without legs. A refusal when the time comes (a hip beyond the support
    /// region) is in [`Character::messages`], and the walk goes on.
    ///
    /// ```
    /// use moit_core::game::Character;
    /// use moit_core::scenario::Scenario;
    /// use moit_core::transition::Primitive;
    ///
    /// let mut c = Character::new(&Scenario::builtin("kneed-walker-cpg").unwrap(), 1.0 / 600.0).unwrap();
    /// c.step(1.0);
    /// c.stop().unwrap();
    /// for _ in 0..60 { c.step(1.0 / 60.0); }
    /// assert_eq!(c.primitive(), Primitive::Stand);
    /// c.walk().unwrap(); // at a mid-stance moving forward, once the wobble is fast enough
    /// for _ in 0..600 { c.step(1.0 / 60.0); }
    /// assert_eq!(c.primitive(), Primitive::Walk);
    /// assert!(c.outcome().is_none());
    /// assert!(Character::new(&Scenario::builtin("ship").unwrap(), 0.01).unwrap().stop().is_err());
    /// ```
    pub fn stop(&mut self) -> Result<(), Error> {
        self.can_transition("stop")?;
        if self.switcher.primitive() == Primitive::Walk {
            self.switcher.request(Request::Stop, self.time());
        } else {
            self.switcher.cancel();
        }
        Ok(())
    }

    /// Ask a standing walker to walk again: at the next mid-stance moving forward it
    /// starts on its gait (thesis 7.3.2, the scaled rule); a walker that walks keeps
    /// walking (a stop still waiting is cancelled).
    pub fn walk(&mut self) -> Result<(), Error> {
        self.can_transition("walk")?;
        if self.switcher.primitive() == Primitive::Stand {
            self.switcher.request(Request::Go, self.time());
        } else {
            self.switcher.cancel();
        }
        Ok(())
    }

    fn can_transition(&self, what: &str) -> Result<(), Error> {
        if self.switcher.walker().build()?.biped().is_none() {
            return Err(Error::Invalid {
                field: what.into(),
                message: format!(
                    "model '{}' has no legs: only walkers stop and walk",
                    self.scenario.model
                ),
            });
        }
        Ok(())
    }

    /// Walking or standing.
    pub fn primitive(&self) -> Primitive {
        self.switcher.primitive()
    }

    /// The path through a motion graph from the character's node (`gait` while it
    /// walks, `stance` while it stands) to the node labelled `target`: the nodes' labels
    /// and, for each step, the transition that performs it (the edge's, or `push` for a
    /// border crossed by the smallest push). `None` when no path leads there.
    ///
    /// ```
    /// use moit_core::cellmap::{Edge, MotionGraph, Node, NodeKind};
    /// use moit_core::game::Character;
    /// use moit_core::scenario::Scenario;
    ///
    /// let node = |id, label: &str, kind| Node { id, label: label.into(), kind, cells: 0,
    ///     attractor_cells: vec![], state: None, cell_period: 1, period_s: None };
    /// let graph = MotionGraph {
    ///     nodes: vec![node(0, "gait", NodeKind::FixedPoint), node(1, "stance", NodeKind::FixedPoint)],
    ///     edges: vec![Edge::transition(0, 1, "stop / go")],
    /// };
    /// let walker = Character::new(&Scenario::builtin("kneed-walker-cpg").unwrap(), 0.01).unwrap();
    /// let path = walker.path_to(&graph, "stance").unwrap();
    /// assert_eq!(path, [("gait".to_string(), String::new()), ("stance".into(), "stop / go".into())]);
    /// ```
    pub fn path_to(
        &self,
        graph: &crate::cellmap::MotionGraph,
        target: &str,
    ) -> Option<Vec<(String, String)>> {
        let here = match self.primitive() {
            Primitive::Walk => "gait",
            Primitive::Stand => "stance",
        };
        let path = graph.path(graph.node(here)?, graph.node(target)?)?;
        let mut out = vec![(graph.nodes[path[0]].label.clone(), String::new())];
        for w in path.windows(2) {
            let via = graph
                .edge(w[0], w[1])
                .map(|e| e.transition.clone().unwrap_or_else(|| "push".into()))
                .unwrap_or_default();
            out.push((graph.nodes[w[1]].label.clone(), via));
        }
        Some(out)
    }

    /// Requests refused, and why.
    pub fn messages(&self) -> &[String] {
        self.switcher.messages()
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.switcher.time()
    }

    /// The underlying simulation of the running primitive (state, mode, events so far).
    pub fn simulation(&self) -> &Simulation<Box<dyn Model>> {
        self.switcher.sim()
    }

    /// The outcome, if the character's run has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.switcher.outcome()
    }
}

/// A switch seen by the world tracker; the primitive it starts.
fn switch(
    tracker: &mut WorldTracker,
    walker: &dyn Model,
    sw: &crate::transition::Switch,
) -> Primitive {
    match sw.request {
        Request::Stop => {
            tracker.stand(sw.t);
            Primitive::Stand
        }
        Request::Go => {
            let x = &sw.states.1;
            tracker.resume(walker, sw.t, walker.mode_at(0, x), x);
            Primitive::Walk
        }
    }
}
