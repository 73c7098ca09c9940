//! Transitions between motion primitives (thesis 7.3): a walker stops into the stance
//! primitive at a heel strike and starts walking again from it at mid-stance.
//!
//! A [`Switcher`] runs one primitive at a time (a walker's simulation or a stance's) on
//! one clock, and performs the requests it is given at the first eligible event after
//! their time:
//!
//! ```text
//!   stop  (walk → stance) at a heel strike (7.3.1): the post-impact walker state becomes
//!         the stance state, feet fixed where they are, q = hip x − feet midpoint,
//!         q̇ = hip ẋ (both continuous), h = hip height; the hip's vertical velocity is
//!         dropped by the constant-height model (the kinetic energy it carried is
//!         reported). The speed action ε_s = max(1, 1.05 v / (ω0 √(q_s² − q²))) unless
//!         given (the swing from (q, v) then stays inside q_s; q = 0 on level ground), and
//!         the fast-convergence schedule (ε_s outward, ε_e inward) unless switched off.
//!   go    (stance → walk) at q = 0 with q̇ > 0 (7.3.2: "the legs are moving forward at
//!         maximum speed and the position of the hip is in the middle"), located by root
//!         finding on the step's dense output: the walker's post-strike state on its
//!         cycle C* (angles q*), the stance foot at the stance's front foot, velocities by
//!         the rule:
//!           scaled       q̇ = ε_w q̇*, ε_w = q̇_hip / v* (v* = the cycle's post-strike hip
//!                        speed), the walker under the speed action ε_w: exactly on the
//!                        time-scaled cycle (7.3.3, "the speed action of stance and walking
//!                        must have a constant ratio")
//!           support-leg  q̇1 = −q̇_hip / (L cos q1*), swing rates the cycle's (7.3.2, "the
//!                        supporting leg has been given the priority")
//!         and optionally the walker's speed action ramped back to 1 at each heel strike.
//! ```
//!
//! **[choice]** The stance stands in the world frame: `d` is the horizontal distance
//! between the feet, `h` the hip's height above their midpoint, `q̇` the hip's horizontal
//! speed (on the 0.0504 slope that is 1.0900 m/s, 1 % more than the speed along the slope).
//! With the default `region = proportional` the hip stays at the walker's height; with
//! `geometric` the dynamics stand at `h_b = √(L² − d²)` (both legs reach their feet) and
//! the drawing lowers the hip from the walker's height over a quarter period (fig. 7.12).
//!
//! A request that cannot be performed (a stop on a model without heel strikes, a go with
//! feet much further apart than the walker's step) is refused with a message naming why,
//! and the run goes on.
//!
//! ```
//! use moit_core::scenario::Scenario;
//! use moit_core::transition::{Primitive, Request, Switcher};
//!
//! let walker = Scenario::builtin("kneed-walker-cpg").unwrap();
//! let mut sw = Switcher::new(&walker).unwrap();
//! sw.request(Request::Stop, 2.0);
//! sw.run_until(12.0, &mut ());
//! assert_eq!(sw.primitive(), Primitive::Stand);
//! sw.request(Request::Go, 12.0);
//! sw.run_until(30.0, &mut ());
//! assert_eq!(sw.primitive(), Primitive::Walk);
//! assert!(sw.outcome().is_none(), "{:?}", sw.messages());
//! assert_eq!(sw.switches().len(), 2);
//! ```

mod cpg_switch;
mod go;
mod graph;
mod offset_pulse;
pub mod plan;
mod rows;
mod stop;
mod watch;

pub use cpg_switch::{CpgSwitch, CpgSwitchReport, SectionMeasure, ball_apex, switch_parameters};
pub use graph::{WalkStanceGraph, walk_stance_graph};
pub use offset_pulse::{
    OffsetPulse, OffsetPulseReport, PulseBisection, PulseEnd, PulseFate, PulseStart,
};
pub use plan::{GoSettings, Planned, Request, StopSettings, VelocityRule};
pub use rows::{JourneyRow, write_rows_csv};

use std::collections::VecDeque;

use crate::Error;
use crate::hybrid::Mode;
use crate::models::stance::draw::Placement;
use crate::models::{Model, ModelKind};
use crate::pose::Drawing;
use crate::scenario::Scenario;
use crate::sim::{Observer, Outcome, Simulation, StepResult};
use watch::Watch;

/// Which primitive is running.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// The walker's gait.
    Walk,
    /// The stance.
    Stand,
}

impl Primitive {
    /// `walk` or `stand`.
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Walk => "walk",
            Primitive::Stand => "stand",
        }
    }
}

/// The feet `[rear, front]` in the world (m).
pub type Feet = [(f64, f64); 2];

/// A transition performed.
#[derive(Debug, Clone, PartialEq)]
pub struct Switch {
    /// When.
    pub t: f64,
    /// From which primitive to which.
    pub request: Request,
    /// The speed action of the primitive started: the stance's `ε_s`, the walker's `ε_w`.
    pub eps: f64,
    /// The hip's position `(x, y)` and horizontal speed before and after the switch
    /// (world).
    pub hip_before: (f64, f64, f64),
    /// After.
    pub hip_after: (f64, f64, f64),
    /// Kinetic energy before and after (J): a stop drops the hip's vertical motion and the
    /// legs' own, a go gives the legs theirs.
    pub kinetic_energy: (f64, f64),
    /// The kinetic energy of the hip's vertical velocity at a stop (J, the part the
    /// constant-height stance cannot keep).
    pub vertical_energy: f64,
    /// The feet `[rear, front]` (world) before and after: a stop keeps them where the
    /// walker's strike put them, a go starts the walker on the stance's front foot.
    pub feet: (Feet, Feet),
    /// The full state of the primitive left, and of the one started.
    pub states: (Vec<f64>, Vec<f64>),
    /// What was done, in words.
    pub detail: String,
}

/// Runs a walker and its stance on one clock and switches between them on request.
pub struct Switcher {
    /// The walking scenario (its model, parameters, terrain, settings).
    walker: Scenario,
    sim: Simulation<Box<dyn Model>>,
    primitive: Primitive,
    plan: VecDeque<Planned>,
    /// Where the stance stands (world), while standing.
    placement: Placement,
    /// When the current stance started and the hip height it was entered at (drawing).
    stance_start: (f64, f64),
    /// The walker's cycle state just after a strike (found at the first go).
    reference: Option<Vec<f64>>,
    /// Where on the stance a go fires ([`Switcher::go_q`]).
    go_q: Option<f64>,
    /// The walker's current speed action and its ramp per step.
    ramp: Option<f64>,
    /// A stop waiting for its slowed step (7.3.3: slow the walker first).
    slowed: bool,
    /// The stance's action in words while standing without a schedule.
    action: &'static str,
    /// The stance's parameters while standing.
    stance_params: Option<crate::params::Params>,
    switches: Vec<Switch>,
    messages: Vec<String>,
    rows: Option<rows::Recorder>,
}

impl Switcher {
    /// Start walking `walker` (a scenario of a biped: its model's [`Model::biped`]) from
    /// its initial state. The scenario's `[[transition]]`s are planned.
    pub fn new(walker: &Scenario) -> Result<Self, Error> {
        Self::with_simulation(walker, walker.simulation()?)
    }

    /// [`Switcher::new`] with the walker's simulation made elsewhere (a game's fixed
    /// substep, say); later primitives run with its options.
    pub fn with_simulation(
        walker: &Scenario,
        sim: Simulation<Box<dyn Model>>,
    ) -> Result<Self, Error> {
        let mut s = Self {
            walker: walker.clone(),
            sim,
            primitive: Primitive::Walk,
            plan: VecDeque::new(),
            placement: Placement::default(),
            stance_start: (0.0, 0.0),
            reference: None,
            go_q: None,
            ramp: None,
            slowed: false,
            action: "none",
            stance_params: None,
            switches: Vec::new(),
            messages: Vec::new(),
            rows: None,
        };
        for p in &walker.transitions {
            s.plan.push_back(p.clone());
        }
        Ok(s)
    }

    /// Keep [`JourneyRow`]s: every accepted step's end (or samples `every` seconds apart)
    /// and the states on both sides of every jump and switch.
    pub fn record(&mut self, every: Option<f64>) {
        self.rows = Some(rows::Recorder::new(every));
        let row = self.row("start");
        if let Some(r) = &mut self.rows {
            r.rows.push(row);
        }
    }

    /// The rows kept (see [`Switcher::record`]).
    pub fn rows(&self) -> &[JourneyRow] {
        self.rows.as_ref().map_or(&[], |r| &r.rows)
    }

    /// Ask for `request` at the first eligible event after time `after` with the
    /// default settings; it replaces what was waiting.
    pub fn request(&mut self, request: Request, after: f64) {
        self.plan.clear();
        self.plan.push_back(Planned::new(request, after));
    }

    /// Plan `planned` after the requests already waiting.
    pub fn plan(&mut self, planned: Planned) {
        self.plan.push_back(planned);
    }

    /// Ask for `planned` (a request with its settings), replacing what was waiting.
    pub fn request_planned(&mut self, planned: Planned) {
        self.plan.clear();
        self.plan.push_back(planned);
    }

    /// The stance's parameters while standing (its speed and energy actions change at a
    /// wind-up); `None` while walking.
    pub fn stance_params(&self) -> Option<&crate::params::Params> {
        self.stance_params.as_ref()
    }

    /// The rows kept since the last call (see [`Switcher::record`]), for a front that
    /// keeps a bounded history of its own.
    pub fn take_rows(&mut self) -> Vec<JourneyRow> {
        self.rows
            .as_mut()
            .map_or_else(Vec::new, |r| std::mem::take(&mut r.rows))
    }

    /// The requests waiting, the next first.
    pub fn waiting(&self) -> impl Iterator<Item = &Planned> {
        self.plan.iter()
    }

    /// The running primitive.
    pub fn primitive(&self) -> Primitive {
        self.primitive
    }

    /// The running simulation (the walker's or the stance's).
    pub fn sim(&self) -> &Simulation<Box<dyn Model>> {
        &self.sim
    }

    /// The walking scenario.
    pub fn walker(&self) -> &Scenario {
        &self.walker
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Why the run ended, if it has.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.sim.outcome()
    }

    /// The transitions performed.
    pub fn switches(&self) -> &[Switch] {
        &self.switches
    }

    /// Requests refused (and why), in order.
    pub fn messages(&self) -> &[String] {
        &self.messages
    }

    /// Where the stance stands while standing.
    pub fn placement(&self) -> Placement {
        self.placement
    }

    /// Replace the running simulation (a live parameter change by a front); the
    /// primitive stays.
    pub fn replace_sim(&mut self, sim: Simulation<Box<dyn Model>>) {
        self.sim = sim;
    }

    /// A push (or pull) on the running primitive ([`crate::models::push`]).
    pub fn push(&mut self, delta_velocity: &[f64]) -> Result<(), Error> {
        crate::models::push(&mut self.sim, delta_velocity)
    }

    /// Drop the waiting requests.
    pub fn cancel(&mut self) {
        self.plan.clear();
        self.slowed = false;
    }

    /// Replace the walking scenario (its parameters changed live while walking).
    pub fn set_walker(&mut self, walker: Scenario) {
        self.walker = walker;
        self.reference = None;
        self.go_q = None;
    }

    /// The drawing of the running primitive in the world (the stance placed at its feet,
    /// its hip lowered over the first quarter period when its knees bend).
    pub fn draw(&self) -> Drawing {
        let model = self.sim.system();
        match (self.primitive, model.as_stance()) {
            (Primitive::Stand, Some(stance)) => {
                let mut place = self.placement;
                let (t0, h0) = self.stance_start;
                let quarter = 0.5 * std::f64::consts::PI / stance.omega0;
                let s = ((self.sim.time() - t0) / quarter).clamp(0.0, 1.0);
                let smooth = s * s * (3.0 - 2.0 * s);
                place.hip_height = Some(h0 + (stance.h - h0) * smooth);
                stance.draw_placed(self.sim.state(), &place)
            }
            _ => model.draw(self.sim.mode(), self.sim.state(), self.sim.input()),
        }
    }

    /// Run until `t` (or the end of the run), performing the planned requests at their
    /// events; `None` while the run goes on.
    pub fn run_until<O: Observer + ?Sized>(&mut self, t: f64, obs: &mut O) -> Option<Outcome> {
        // Nothing to watch for: the plain run (a game's crowd pays nothing for the
        // transitions it does not ask for).
        if self.plan.is_empty() && self.rows.is_none() && self.ramp.is_none() {
            return self.sim.run_until(t, obs);
        }
        loop {
            if let Some(o) = self.sim.outcome() {
                return Some(o.clone());
            }
            let go_armed = self.primitive == Primitive::Stand
                && self
                    .plan
                    .front()
                    .is_some_and(|p| p.request == Request::Go && self.sim.time() >= p.after);
            // Where the walker's gait has its hip just after a strike, from the feet's
            // midpoint (0 on level ground; ahead of it on a downhill slope).
            let levels = if go_armed {
                vec![self.go_q().unwrap_or(0.0), 0.0]
            } else {
                Vec::new()
            };
            let mut watch = Watch {
                inner: &mut *obs,
                raw: self.rows.as_mut(),
                levels,
                found: None,
            };
            let result = self.sim.step(t, &mut watch);
            let found = watch.found.take();
            if let Some((tc, _, _)) = &found
                && let Some(r) = &mut self.rows
            {
                // The stance stepped past the switch: its rows after it are not the journey's.
                r.raw.retain(|raw| raw.t <= *tc);
            }
            self.flush_rows();
            // A crossing found in the step that reaches `t` counts too: a front that runs
            // in short ticks ends almost every step there.
            let reached = matches!(result, StepResult::Reached(_));
            match result {
                StepResult::Reached(_) | StepResult::Step(_) => {}
                StepResult::Finished(o) => {
                    self.push_row("end");
                    return Some(o);
                }
                StepResult::Event {
                    guard, mode_before, ..
                } => self.after_event(mode_before, guard),
            }
            let crossed = found.is_some();
            if let Some((tc, level, xc)) = found {
                self.at_crossing(tc, level, &xc);
            }
            // A switch or a wind-up at the crossing restarted the run there: go on to `t`.
            if reached && !crossed {
                return None;
            }
        }
    }

    /// Run to the walker scenario's end time (its `t_max` after its start).
    pub fn run<O: Observer + ?Sized>(&mut self, obs: &mut O) -> Outcome {
        let end = self.walker.sim.t_max
            + crate::models::group::GroupValues::of(&self.walker.params).time_shift;
        match self.run_until(end, obs) {
            Some(o) => o,
            None => Outcome::TimeUp { t: self.sim.time() },
        }
    }

    /// A jump happened: a heel strike may stop the walker or ramp its speed.
    fn after_event(&mut self, mode_before: Mode, guard: usize) {
        if self.primitive != Primitive::Walk {
            return;
        }
        let Some(strike) = self
            .sim
            .system()
            .biped()
            .map(|b| b.is_heel_strike(mode_before, guard))
        else {
            if let Some(p) = self.plan.front()
                && p.request == Request::Stop
                && self.sim.time() >= p.after
            {
                let p = self.plan.pop_front().expect("front");
                self.refuse(&p, "the model has no legs to stand on (no heel strike)");
            }
            return;
        };
        if !strike {
            return;
        }
        self.ramp_step();
        let due = self
            .plan
            .front()
            .is_some_and(|p| p.request == Request::Stop && self.sim.time() >= p.after);
        if due {
            let p = self.plan.front().cloned().expect("front");
            if let Some(eps) = p.stop.slow_to
                && !self.slowed
            {
                // 7.3.3's alternative: walk one step at the slower gait, then stop.
                self.slowed = true;
                if let Err(e) = self.set_walker_speed(eps) {
                    self.plan.pop_front();
                    self.refuse(&p, &e.to_string());
                }
                return;
            }
            self.plan.pop_front();
            self.slowed = false;
            if let Err(why) = self.stop(&p.stop) {
                self.refuse(&p, &why);
            }
        }
    }

    /// The hip passed a watched level moving forward at `(t, x)`: at the gait's strike
    /// position (`level` 0) a due go starts walking if the hip is fast enough; at the
    /// feet's midpoint (`level` 1) a go that waits winds the wobble up.
    fn at_crossing(&mut self, t: f64, level: usize, x: &[f64]) {
        let Some(p) = self.plan.front().cloned() else {
            return;
        };
        if p.request != Request::Go {
            return;
        }
        let target = match self.start_speed(&p.go) {
            Ok(v) => v,
            Err(why) => {
                self.plan.pop_front();
                self.refuse(&p, &why);
                return;
            }
        };
        let result = if level == 0 && x[1] >= target * (1.0 - 1e-6) {
            self.plan.pop_front();
            self.go(&p.go, t, x)
        } else if level == 1 {
            self.wind_up(t, x, target)
        } else {
            Ok(())
        };
        if let Err(why) = result {
            self.plan.retain(|q| q != &p);
            self.refuse(&p, &why);
        }
    }

    fn refuse(&mut self, p: &Planned, why: &str) {
        self.messages.push(format!(
            "{} at t = {:.4} s refused: {why}",
            p.request.name(),
            self.sim.time()
        ));
    }

    fn push_row(&mut self, event: &str) {
        let row = self.row(event);
        if let Some(r) = &mut self.rows {
            r.rows.push(row);
        }
    }

    fn row(&self, event: &str) -> JourneyRow {
        self.row_at(self.sim.time(), self.sim.mode(), self.sim.state(), event)
    }

    fn row_at(&self, t: f64, mode: Mode, x: &[f64], event: &str) -> JourneyRow {
        rows::row_of(
            &rows::Context {
                model: self.sim.system().as_ref(),
                primitive: self.primitive,
                placement: &self.placement,
                action: self.action,
            },
            t,
            mode,
            x,
            event,
        )
    }

    /// Turn the raw states of the last step into rows (they need the model, which the
    /// step borrowed).
    fn flush_rows(&mut self) {
        let Some(r) = &mut self.rows else {
            return;
        };
        let raw = std::mem::take(&mut r.raw);
        let rows: Vec<JourneyRow> = raw
            .iter()
            .map(|w| self.row_at(w.t, w.mode, &w.x, &w.event))
            .collect();
        if let Some(r) = &mut self.rows {
            r.rows.extend(rows);
        }
    }

    /// The walker's speed action now (1 when it has none).
    pub fn walker_speed(&self) -> f64 {
        crate::models::group::GroupValues::of(&self.walker.params).speed
    }

    /// Change the walker's speed action live (the state mapped onto the new gait).
    fn set_walker_speed(&mut self, eps: f64) -> Result<(), Error> {
        let mut to = self.walker.params.clone();
        to.set("speed", eps)?;
        let sim = crate::models::group::live_change(
            self.walker.model,
            &self.walker.params,
            &to,
            self.walker.terrain.as_ref(),
            &self.sim,
        )?;
        self.walker.params = to;
        self.sim = sim;
        Ok(())
    }

    /// At a heel strike after a go with a ramp: the walker's speed action a step closer
    /// to 1.
    fn ramp_step(&mut self) {
        let Some(rate) = self.ramp else {
            return;
        };
        let now = self.walker_speed();
        let next = now + (1.0 - now).clamp(-rate, rate);
        if next == now || self.set_walker_speed(next).is_err() {
            self.ramp = None;
        }
        if next == 1.0 {
            self.ramp = None;
        }
    }

    /// The kind of the walker.
    pub fn walker_kind(&self) -> ModelKind {
        self.walker.model
    }
}
