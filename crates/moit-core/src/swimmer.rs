//! Fish for a game loop: [`Swimmer`], the many-joint counterpart of
//! [`crate::game::Character`] (thesis 8.4).
//!
//! A swimmer owns a fish simulation on a fixed RK4 substep, so a frame costs the same
//! every time and the same frame times give the same numbers. [`Swimmer::step`] advances
//! whole substeps (carrying the remainder, capped like a character's); the spine and the
//! world pose are refilled into caller-owned buffers. Steering is the group actions on all
//! joints: [`Swimmer::steer`] sets the offset (a turn of radius `1 / (joints c_kappa b)`
//! in the kinematic world), [`Swimmer::set_speed`] the speed action (period / ε).
//!
//! ```
//! use moit_core::scenario::Scenario;
//! use moit_core::swimmer::{SwimPose, Swimmer};
//!
//! let scenario = Scenario::builtin("fish").unwrap();
//! let mut school: Vec<Swimmer> = (0..10)
//!     .map(|_| Swimmer::new(&scenario, 1.0 / 240.0).unwrap())
//!     .collect();
//! school[1].steer(0.05).unwrap(); // this one circles, radius 1 / (8 · 1 · 0.05) = 2.5 m
//! let mut pose = SwimPose::default();
//! for _frame in 0..120 {
//!     for s in school.iter_mut() {
//!         s.step(1.0 / 60.0);
//!         s.pose_into(&mut pose); // hand pose.spine to the renderer
//!     }
//! }
//! assert_eq!(pose.spine.len(), 10); // head, 8 joints, tail
//! assert!(school[0].position()[0] > 1.0); // about a body length per second, straight on
//! assert!(school[0].position()[1].abs() < 1e-6);
//! assert!(school[1].heading() > 0.5); // turning left
//! ```

use glam::Vec3;

use crate::Error;
use crate::game::{FrameClock, game_options};
use crate::models::{Fish, Model};
use crate::scenario::Scenario;
use crate::sim::{Outcome, Simulation};

/// A fish's pose in the world (z up, the water plane z = 0), refilled by
/// [`Swimmer::pose_into`] with its buffers reused.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SwimPose {
    /// The spine's points, head first: the head, each joint, the tail.
    pub spine: Vec<Vec3>,
    /// The heading ψ (rad, from +x towards +y).
    pub heading: f32,
    /// The speed (m/s).
    pub speed: f32,
}

/// One simulated fish for a game loop.
pub struct Swimmer {
    scenario: Scenario,
    sim: Simulation<Box<dyn Model>>,
    clock: FrameClock,
    points: Vec<[f64; 2]>,
}

impl Swimmer {
    /// A swimmer running `scenario` (a `fish` scenario) with RK4 on a fixed `substep`.
    pub fn new(scenario: &Scenario, substep: f64) -> Result<Self, Error> {
        let options = game_options(scenario, substep)?;
        let model = scenario.build()?;
        if model.as_fish().is_none() {
            return Err(Error::Invalid {
                field: "model".into(),
                message: format!("a Swimmer swims a fish, not '{}'", scenario.model.name()),
            });
        }
        model.check_state(scenario.initial_mode, &scenario.initial)?;
        let t0 = crate::models::group::GroupValues::of(&scenario.params).time_shift;
        let sim = Simulation::new_at(model, t0, scenario.initial_mode, &scenario.initial, options)?;
        Ok(Self {
            scenario: scenario.clone(),
            sim,
            clock: FrameClock::new(substep),
            points: Vec::new(),
        })
    }

    /// The fish.
    fn fish(&self) -> &Fish {
        self.sim
            .system()
            .as_fish()
            .expect("a swimmer's model is a fish")
    }

    /// Advance by a frame of `dt` seconds in whole substeps; the outcome if the run has
    /// ended (a coupling that diverged).
    pub fn step(&mut self, dt: f64) -> Option<&Outcome> {
        if self.sim.outcome().is_none()
            && let Some(target) = self.clock.frame(dt)
        {
            self.sim.run_until(target, &mut ());
        }
        self.sim.outcome()
    }

    /// The spine in world coordinates (head first) into `out`.
    pub fn spine_into(&self, out: &mut Vec<[f64; 2]>) {
        self.fish().spine(self.sim.state(), out);
    }

    /// The pose in 3-D world coordinates (z up) into `out`, its buffers reused.
    pub fn pose_into(&mut self, out: &mut SwimPose) {
        let mut points = std::mem::take(&mut self.points);
        self.spine_into(&mut points);
        out.spine.clear();
        out.spine.extend(
            points
                .iter()
                .map(|p| Vec3::new(p[0] as f32, p[1] as f32, 0.0)),
        );
        self.points = points;
        out.heading = self.heading() as f32;
        out.speed = self.speed() as f32;
    }

    fn world(&self) -> usize {
        self.fish().body().world_index().expect("a fish in a world")
    }

    /// The reference point `(x, y)` (m): the head in the kinematic world, the centre of
    /// mass in water.
    pub fn position(&self) -> [f64; 2] {
        let (x, w) = (self.sim.state(), self.world());
        [x[w], x[w + 1]]
    }

    /// The heading ψ (rad).
    pub fn heading(&self) -> f64 {
        self.sim.state()[self.world() + 2]
    }

    /// The speed (m/s).
    pub fn speed(&self) -> f64 {
        self.fish().speed_and_curvature(self.sim.state()).0
    }

    /// The path's curvature (1/m).
    pub fn curvature(&self) -> f64 {
        self.fish().speed_and_curvature(self.sim.state()).1
    }

    /// Turn: the offset action `b` (rad) on every joint, live.
    pub fn steer(&mut self, offset: f64) -> Result<(), Error> {
        self.set_param(&format!("offset={offset}"))
    }

    /// Swim faster or slower: the speed action `ε` on every joint, live.
    pub fn set_speed(&mut self, speed: f64) -> Result<(), Error> {
        self.set_param(&format!("speed={speed}"))
    }

    /// Change any parameter live (`"lag=0.0625"`, `"energy=0.8"`), checked against the
    /// table; a group parameter maps the state by the group
    /// ([`crate::models::group::live_change`]), a lag moves each joint along its cycle.
    pub fn set_param(&mut self, assignment: &str) -> Result<(), Error> {
        let mut scenario = self.scenario.clone();
        scenario.params.set_text(assignment)?;
        let sim = crate::models::group::live_change(
            scenario.model,
            &self.scenario.params,
            &scenario.params,
            None,
            &self.sim,
        )?;
        self.sim = sim;
        self.scenario = scenario;
        Ok(())
    }

    /// The simulated time (s).
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The outcome, once the run has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.sim.outcome()
    }

    /// The simulation (its state, time, model).
    pub fn simulation(&self) -> &Simulation<Box<dyn Model>> {
        &self.sim
    }

    /// The parameters as they are now.
    pub fn params(&self) -> &crate::params::Params {
        &self.scenario.params
    }
}
