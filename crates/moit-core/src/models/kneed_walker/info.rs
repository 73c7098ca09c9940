//! The kneed walker's registry entry and `impl Model`, and the two answers the kneed
//! walkers share (the cycle of unbalanced legs, a push that keeps a locked knee locked).

use super::{KNEED_WALKER_PARAMS, KneedWalker};
use crate::Error;
use crate::analysis::{CycleSpec, Section};
use crate::hybrid::Mode;
use crate::models::{Ground, Model, ModelInfo, ModelKind, Motion, Symmetries, add_velocity};
use crate::params::Params;
use crate::terrain::Terrain;

/// The registry's entry for `kneed-walker`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "kneed-walker",
    title: "passive walker with knees on a slope (thesis 6.1, appendix A)",
    params: KNEED_WALKER_PARAMS,
    dof: Some(3),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[
        (
            "kneed-walker",
            include_str!("../../../scenarios/kneed-walker.toml"),
        ),
        (
            "kneed-walker-feet",
            include_str!("../../../scenarios/kneed-walker-feet.toml"),
        ),
        (
            "kneed-walker-sway",
            include_str!("../../../scenarios/kneed-walker-sway.toml"),
        ),
    ],
    build: |p, _| Ok(Box::new(KneedWalker::from_params(p))),
    initial,
    cycle,
    symmetry: Symmetries::walker(-1.0),
};

fn initial(p: &Params, _: Option<&Terrain>) -> (Mode, Vec<f64>) {
    KneedWalker::from_params(p).default_initial()
}

/// Just after heel strike (the knee locked), the map starting knee-free, free the angles
/// and rates, distance = the stance foot's position.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(
        KneedWalker::KNEE_LOCKED,
        KneedWalker::HEEL_STRIKE,
        KneedWalker::KNEE_FREE,
        (0..6).collect(),
        Some(6),
    ))
}

/// The kind's spec, with the section moved to the right leg's heel strike when the legs
/// differ: the cycle then starts and ends with the left leg in stance (two steps).
pub(crate) fn kneed_cycle_spec(w: &KneedWalker, spec: Option<CycleSpec>) -> Option<CycleSpec> {
    let mut spec = spec?;
    if w.alpha_b != 1.0 {
        spec.section = Section::Event {
            mode: KneedWalker::KNEE_LOCKED_RIGHT,
            guard: KneedWalker::HEEL_STRIKE,
        };
    }
    Some(spec)
}

/// [`add_velocity`] for the kneed walkers: in the knee-locked mode the knee stays locked.
pub(crate) fn kneed_pushed<M: Model + ?Sized>(
    model: &M,
    mode: Mode,
    x: &[f64],
    dv: &[f64],
) -> Result<Vec<f64>, Error> {
    let mut y = add_velocity(model, x, dv)?;
    if KneedWalker::is_knee_locked(mode) {
        y[5] = y[4];
    }
    Ok(y)
}

mechanical_model!(
    KneedWalker,
    kind = |_m| ModelKind::KneedWalker,
    draw = |m, mode, x, _| m.draw_at(mode, x),
    {
        is_mechanical!();
        fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(mode, x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            KneedWalker::phase_pairs(self)
        }
        fn cycle_spec(&self) -> Option<CycleSpec> {
            kneed_cycle_spec(self, cycle())
        }
        fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
            kneed_pushed(self, mode, x, delta_velocity)
        }
        fn biped(&self) -> Option<&dyn crate::models::Biped> {
            Some(self)
        }
    }
);
