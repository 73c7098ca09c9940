//! The [`Model`] trait: what the fronts ask of every model, and the one push of moit.

use super::ModelKind;
use super::biped::Biped;
use super::stance::Stance;
use crate::Error;
use crate::analysis::CycleSpec;
use crate::hybrid::{HybridSystem, Mechanical, Mode};
use crate::pose::Drawing;
use crate::sim::Simulation;
use crate::terrain::Terrain;

/// A model as the fronts use it: a hybrid system that can also report its energy, draw
/// itself and check an initial state. Object safe: fronts hold `Box<dyn Model>`.
pub trait Model: HybridSystem + Send + Sync {
    /// Which model this is.
    fn kind(&self) -> ModelKind;
    /// Total energy, for models that have one.
    fn energy(&self, _mode: Mode, _x: &[f64]) -> Option<f64> {
        None
    }
    /// The configuration in world coordinates (Y up) for drawing; `u` is the input.
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing;
    /// Check that `(mode, x)` is a valid initial state; the error names the field and
    /// the allowed range.
    fn check_state(&self, _mode: Mode, _x: &[f64]) -> Result<(), Error> {
        Ok(())
    }
    /// Number of generalised coordinates when the state is laid out `[q, q̇, extras…]`
    /// (what a push adds velocity to); `None` for systems without that layout. Comes from
    /// the model's [`ModelInfo`](super::ModelInfo) (`dof`), the one place that says it.
    fn dof(&self) -> Option<usize> {
        self.kind().info().dof
    }
    /// The model as a [`Mechanical`] system (potential, actuated coordinates), for the
    /// group actions' potential shaping ([`super::group`]); `None` for models without a
    /// potential to shape.
    fn mechanical(&self) -> Option<&dyn Mechanical> {
        None
    }
    /// For models coupled to a CPG: the CPG's output at state `x`, with its name and unit
    /// (`"CPG output: hip torque (N m)"`), for plots and traces.
    fn cpg_output(&self, _x: &[f64]) -> Option<(&'static str, f64)> {
        None
    }
    /// Pairs of state indices `(q, q̇)` that make phase portraits.
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        vec![(0, 1)]
    }
    /// The terrain, for models that walk one.
    fn terrain(&self) -> Option<&Terrain> {
        None
    }
    /// Where this model's limit cycle is sampled ([`CycleSpec`]): the kind's (its
    /// [`ModelInfo`](super::ModelInfo) `cycle`) unless the parameters change it (a kneed
    /// walker with unbalanced legs returns after two steps).
    fn cycle_spec(&self) -> Option<CycleSpec> {
        (self.kind().info().cycle)()
    }
    /// The state after a push (a pull: negative entries) that adds `delta_velocity` to
    /// the generalised velocities of `(mode, x)` (the components `dof..2 dof`). Modes
    /// with constraints keep them: in a kneed walker's knee-locked mode the shank moves
    /// with the thigh, so `q̇3` gets `q̇2`'s change. Errors name the field.
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        let _ = mode;
        add_velocity(self, x, delta_velocity)
    }
    /// Complete a state on the model's cycle section from its free coordinates, in
    /// place: the coordinates the section fixes (a walker's swing leg just after a heel
    /// strike follows its stance leg). Cell maps over a section call it so that every
    /// cell starts on the section (default: nothing to complete).
    fn complete_section(&self, _x: &mut [f64]) {}
    /// The mode a state belongs to, for models whose mode follows from the state (the
    /// stance's support phase); `mode` for the rest. Scenarios start in this mode.
    fn mode_at(&self, mode: Mode, _x: &[f64]) -> Mode {
        mode
    }
    /// The model as a stance (its support region and frequency), for the transitions
    /// and the fronts' support bands; `None` for other models.
    fn as_stance(&self) -> Option<&Stance> {
        None
    }
    /// The model as a fish (its joints, lag, world law and spine), for the fronts' swim
    /// views and columns; `None` for other models.
    fn as_fish(&self) -> Option<&crate::models::Fish> {
        None
    }
    /// The body's position and heading `[x, y, ψ]` in the plane at state `x`, for a model
    /// that moves in the plane without a limit cycle of its whole state (the fish): the
    /// sweep measures its speed and turn rate from it ([`crate::measures::planar`]).
    /// `None` for the others.
    fn planar_pose(&self, _x: &[f64]) -> Option<[f64; 3]> {
        None
    }
    /// The model as a biped whose gait can stop and start ([`Biped`]); `None` for
    /// models without legs.
    fn biped(&self) -> Option<&dyn Biped> {
        None
    }
    /// The lateral sway angle `α` (rad, thesis 8.2.2) at `(mode, x)`: the tilt of the
    /// sagittal plane about the walking direction, positive towards the walker's left.
    /// Zero for models without sway ([`super::out_of_plane`] wraps the walkers that sway).
    fn sway_angle(&self, _mode: Mode, _x: &[f64]) -> f64 {
        0.0
    }
    /// The energy (J) that foot actuation (thesis eq. 8.1) injected at an event from
    /// `x_before` (mode `mode_before`, guard `guard`) to `x_after`: `Some` at the heel
    /// strikes of a foot-actuated walker, `None` for every other event and model. Not
    /// physics: the blend is an impulsive change of velocity.
    fn foot_actuation_energy(
        &self,
        _mode_before: Mode,
        _guard: usize,
        _x_before: &[f64],
        _x_after: &[f64],
    ) -> Option<f64> {
        None
    }
    /// The velocity change of a unit push *forward*: `+1` or `-1` on the first velocity,
    /// whichever moves the drawing's focus (a walker's hip) towards `+x` when the first
    /// coordinate moves that way (a walker's stance angle grows backwards). `None` for
    /// models without velocity coordinates.
    fn forward_push(&self, mode: Mode, x: &[f64], u: &[f64]) -> Option<Vec<f64>> {
        let dof = self.dof()?;
        let mut y = x.to_vec();
        let h = 1e-4;
        y[0] = x[0] + h;
        let ahead = self.draw(mode, &y, u).focus.x;
        y[0] = x[0] - h;
        let behind = self.draw(mode, &y, u).focus.x;
        let mut dv = vec![0.0; dof];
        dv[0] = if ahead < behind { -1.0 } else { 1.0 };
        Some(dv)
    }
}

/// `x` with `dv` added to its velocities `dof..2 dof` (the default [`Model::pushed`]).
pub(crate) fn add_velocity<M: Model + ?Sized>(
    model: &M,
    x: &[f64],
    dv: &[f64],
) -> Result<Vec<f64>, Error> {
    let dof = model.dof().ok_or_else(|| Error::Invalid {
        field: "push".into(),
        message: format!(
            "model '{}' has no velocity coordinates to push",
            model.kind()
        ),
    })?;
    if dv.len() != dof {
        return Err(Error::Dimension {
            field: "push".into(),
            expected: dof,
            got: dv.len(),
        });
    }
    if let Some(k) = dv.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite {
            field: format!("push[{k}]"),
        });
    }
    let mut y = x.to_vec();
    for (k, v) in dv.iter().enumerate() {
        y[dof + k] += v;
    }
    Ok(y)
}

/// Push (or pull) a running simulation: [`Model::pushed`] at its current mode and state,
/// and the run goes on from there. The one push of moit: the app's buttons, the game API
/// ([`crate::game::Character::push`]) and the tests all come here.
///
/// ```
/// use moit_core::models::{push, Model};
/// use moit_core::scenario::Scenario;
///
/// let mut sim = Scenario::builtin("kneed-walker-cpg").unwrap().simulation().unwrap();
/// sim.run_until(1.0, &mut ());
/// let forward = sim.system().forward_push(sim.mode(), sim.state(), sim.input()).unwrap();
/// assert_eq!(forward, [-1.0, 0.0, 0.0]); // the stance leg rotates faster forward
/// let before = sim.state()[3];
/// push(&mut sim, &[-0.1, 0.0, 0.0]).unwrap();
/// assert!((sim.state()[3] - (before - 0.1)).abs() < 1e-15);
/// assert!(push(&mut sim, &[0.1]).unwrap_err().to_string().contains("push"));
/// ```
pub fn push<M, S>(sim: &mut Simulation<S>, delta_velocity: &[f64]) -> Result<(), Error>
where
    M: Model + ?Sized,
    S: HybridSystem + std::ops::Deref<Target = M>,
{
    let mode = sim.mode();
    let x = sim.system().pushed(mode, sim.state(), delta_velocity)?;
    sim.set_state(mode, &x)
}
