//! [`MechanicalModel`]: a `dyn Model` that is [`Mechanical`], so that [`Symmetric`] can
//! shape its potential; and the `impl Model` of the wrapped model.

use crate::Error;
use crate::hybrid::{Mechanical, Mode, delegate_hybrid_methods};
use crate::models::{Model, ModelKind};
use crate::pose::Drawing;
use crate::symmetry::Symmetric;
use crate::terrain::Terrain;

/// A model known to be [`Mechanical`] (checked when it is made), so that
/// [`Symmetric`] can shape its potential through the `dyn Model`.
pub struct MechanicalModel(pub(super) Box<dyn Model>);

impl MechanicalModel {
    fn mech(&self) -> &dyn Mechanical {
        // Made only by `build` after `mechanical()` answered.
        self.0
            .mechanical()
            .expect("a MechanicalModel wraps a mechanical model")
    }
}

impl std::fmt::Debug for MechanicalModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MechanicalModel({})", self.0.kind())
    }
}

impl crate::hybrid::HybridSystem for MechanicalModel {
    delegate_hybrid_methods!(|s| s.0 =>
        dim, input_dim, state_name, input_name, mode_count, mode_name, flow_constants,
        guards, flow, flow_prepared, guard, reset, check);
}

impl Mechanical for MechanicalModel {
    fn dof(&self) -> usize {
        self.mech().dof()
    }
    fn potential(&self, mode: Mode, q: &[f64]) -> f64 {
        self.mech().potential(mode, q)
    }
    fn potential_gradient(&self, mode: Mode, q: &[f64], out: &mut [f64]) {
        self.mech().potential_gradient(mode, q, out)
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        self.mech().force_input(k)
    }
    fn guards_read_forces(&self) -> bool {
        self.mech().guards_read_forces()
    }
}

/// A model under its group action: the plant's answers, the flow with the symmetry torque.
impl Model for Symmetric<MechanicalModel> {
    fn kind(&self) -> ModelKind {
        self.plant.0.kind()
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        self.plant.0.energy(mode, x)
    }
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing {
        self.plant.0.draw(mode, x, u)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.plant.0.check_state(mode, x)
    }
    fn dof(&self) -> Option<usize> {
        Model::dof(self.plant.0.as_ref())
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        self.plant.0.cpg_output(x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.plant.0.phase_pairs()
    }
    fn terrain(&self) -> Option<&Terrain> {
        self.plant.0.terrain()
    }
    fn cycle_spec(&self) -> Option<crate::analysis::CycleSpec> {
        self.plant.0.cycle_spec()
    }
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        self.plant.0.pushed(mode, x, delta_velocity)
    }
    fn mode_at(&self, mode: Mode, x: &[f64]) -> Mode {
        self.plant.0.mode_at(mode, x)
    }
    // The plant's section relation: exact for the speed and energy actions (they keep
    // positions) and the time shift; an offset moves the section with the state.
    fn complete_section(&self, x: &mut [f64]) {
        self.plant.0.complete_section(x)
    }
    fn as_stance(&self) -> Option<&super::super::Stance> {
        self.plant.0.as_stance()
    }
    fn biped(&self) -> Option<&dyn super::super::Biped> {
        self.plant.0.biped()
    }
    fn as_fish(&self) -> Option<&super::super::Fish> {
        self.plant.0.as_fish()
    }
    fn planar_pose(&self, x: &[f64]) -> Option<[f64; 3]> {
        self.plant.0.planar_pose(x)
    }
    // The plant's potential and force inputs: a force given to this model's inputs reaches
    // the plant's beside the symmetry torque (the lateral sway's share of gravity,
    // [`super::super::out_of_plane`], is a force on the plant, not on the controller).
    fn mechanical(&self) -> Option<&dyn Mechanical> {
        Some(&self.plant)
    }
}
