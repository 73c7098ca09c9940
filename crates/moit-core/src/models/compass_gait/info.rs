//! The compass gait's and the arc-foot walker's registry entries and `impl Model`.

use super::{ARC_FOOT_WALKER_PARAMS, COMPASS_GAIT_PARAMS, CompassGait};
use crate::Error;
use crate::analysis::CycleSpec;
use crate::hybrid::Mode;
use crate::models::{Exactness, Ground, ModelInfo, ModelKind, Motion, OffsetSupport, Symmetries};
use crate::params::Params;
use crate::terrain::Terrain;

/// The registry's entry for `compass-gait`.
pub(crate) const COMPASS_GAIT_INFO: ModelInfo = ModelInfo {
    name: "compass-gait",
    title: "compass gait on a slope (thesis 8.2.1, fig. 8.1; Goswami et al. 1998)",
    params: COMPASS_GAIT_PARAMS,
    dof: Some(2),
    motion: Motion::Walk,
    ground: Ground::Slope,
    scenarios: &[(
        "compass-gait",
        include_str!("../../../scenarios/compass-gait.toml"),
    )],
    build,
    initial,
    cycle,
    symmetry: Symmetries::walker(-1.0),
};

/// The registry's entry for `arc-foot-walker` (no scenario of its own: fronts build it
/// from its defaults).
pub(crate) const ARC_FOOT_WALKER_INFO: ModelInfo = ModelInfo {
    name: "arc-foot-walker",
    title: "arc-foot walker (thesis fig. 8.2; McGeer 1990)",
    params: ARC_FOOT_WALKER_PARAMS,
    scenarios: &[],
    symmetry: Symmetries {
        offset: Some(OffsetSupport {
            exactness: Exactness::ExactWhenZero {
                key: "R",
                doc: "offset action b (thesis 6.3.1): every angle + b, torque u = N(q) - N(q - b), \
                 the ground tilted with it; an approximation for R > 0: the rolling foot's \
                 potential term (2m + m_h) g R sin(slope) does not turn with the ground",
            },
            ..ARC_OFFSET
        }),
        ..Symmetries::walker(-1.0)
    },
    ..COMPASS_GAIT_INFO
};

/// The walkers' offset (the arc-foot walker's differs only in its exactness).
const ARC_OFFSET: OffsetSupport = match Symmetries::walker(-1.0).offset {
    Some(o) => o,
    None => unreachable!(),
};

fn build(p: &Params, _: Option<&Terrain>) -> Result<Box<dyn crate::models::Model>, Error> {
    let w = CompassGait::from_params(p);
    w.check_params()?;
    Ok(Box::new(w))
}

/// A start on the passive cycle (found by continuation from Goswami's).
fn initial(p: &Params, _: Option<&Terrain>) -> (Mode, Vec<f64>) {
    (0, CompassGait::from_params(p).walking_start().to_vec())
}

/// Just after heel strike, free the angles and rates, distance = the stance foot's
/// position.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(
        0,
        CompassGait::HEEL_STRIKE,
        0,
        (0..4).collect(),
        Some(4),
    ))
}

mechanical_model!(
    CompassGait,
    kind = |m| if m.arc_foot {
        ModelKind::ArcFootWalker
    } else {
        ModelKind::CompassGait
    },
    draw = |m, _, x, _| m.draw_at(x),
    {
        is_mechanical!();
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), Error> {
            self.check_initial(x)
        }
        fn phase_pairs(&self) -> Vec<(usize, usize)> {
            vec![(0, 2), (1, 3)]
        }
        /// On the strike surface (point feet) both feet touch the slope:
        /// `q1 + q2 = -2γ` ([`CompassGait::post_strike_state`]); arc feet roll, so their
        /// contact is not this line and nothing is completed.
        fn complete_section(&self, x: &mut [f64]) {
            if !self.arc_foot {
                x[1] = -x[0] - 2.0 * self.slope;
            }
        }
    }
);
