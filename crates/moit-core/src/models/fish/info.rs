//! The fish's parameter table, its registry entry and its `impl Model`.

use super::water::Water;
use super::{Fish, FishBody, World};
use crate::Error;
use crate::cpg::{
    MATSUOKA_C1, MATSUOKA_C2, MATSUOKA_C3, MATSUOKA_H_I, MATSUOKA_H_O, MATSUOKA_TAU1,
    MATSUOKA_TAU2, Matsuoka, Network,
};
use crate::hybrid::Mode;
use crate::models::group::{EnergySupport, Exactness, OffsetKind, OffsetSupport};
use crate::models::{Ground, Model, ModelInfo, ModelKind, Motion, Symmetries};
use crate::params::{ParamGroup, ParamSpec, Params};
use crate::pose::Drawing;
use crate::symmetry::{Action, Measure};

/// The most joints a fish may have: the water model's work arrays live on the stack.
pub const MAX_JOINTS: usize = super::water::MAX_JOINTS;

/// Membrane time constant: the thesis's 0.1 s scaled so the free CPG's period is 1 s
/// (0.8973 s at 0.1 s), the joint spring's natural period.
const TAU1: f64 = 0.1114;
/// Input gain (found by the search in docs/fish.md).
pub(crate) const H_I: f64 = 0.2;
/// Output gain (found by the search in docs/fish.md).
pub(crate) const H_O: f64 = 32.0;
/// `c_v`: a mean speed of about one body length per second (docs/fish.md).
const C_V: f64 = 0.032;

/// `world`'s choices.
pub const WORLDS: &[&str] = &["kinematic", "water"];

/// Parameter table of [`Fish`].
pub const FISH_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "joints",
        "1",
        8.0,
        2.0,
        MAX_JOINTS as f64,
        "number of joint DOFs, one CPG each (thesis 8.4: 8; the body has joints + 1 links)",
    ),
    ParamSpec::new(
        "stiffness",
        "1/s^2",
        39.47841760435743,
        0.0,
        1e4,
        "joint stiffness K of q'' = -K q - d q' + torque (eq. 8.5 read as a spring; (2 pi)^2: 1 Hz)",
    ),
    ParamSpec::new(
        "damping",
        "1/s",
        0.0,
        0.0,
        100.0,
        "joint damping d (thesis: none; the speed action is exact at d = 0)",
    ),
    ParamSpec::new("body_length", "m", 1.0, 1e-3, 100.0, "length of the body"),
    ParamSpec::choice(
        "world",
        WORLDS,
        "how the body moves: the thesis's kinematic law (psi' = v kappa, kappa = c_kappa sum q, \
         v = c_v sum q'^2, thesis 8.4.1) or water (resistive-force drag on the links)",
    ),
    ParamSpec::new(
        "c_kappa",
        "1/(m rad)",
        1.0,
        -100.0,
        100.0,
        "kinematic world: path curvature per radian of summed joint angle",
    ),
    ParamSpec::new(
        "c_v",
        "m s/rad^2",
        C_V,
        0.0,
        100.0,
        "kinematic world: speed per unit of summed squared joint rate",
    ),
    ParamSpec::new(
        "drag_axial",
        "N s/m^2",
        1.0,
        0.0,
        1e4,
        "water: drag per unit length along a link (resistive-force theory)",
    ),
    ParamSpec::new(
        "drag_lateral",
        "N s/m^2",
        3.0,
        0.0,
        1e4,
        "water: drag per unit length across a link (larger than the axial one to swim)",
    ),
    ParamSpec::new(
        "lag",
        "periods",
        0.125,
        0.0,
        1.0,
        "time shift between neighbouring joints in periods of the joint cycle, in [0, 1) \
         (thesis 8.4: the one group action that tells the joints apart)",
    )
    .in_group(ParamGroup::Action)
    .live(),
    MATSUOKA_C1,
    MATSUOKA_C2,
    MATSUOKA_C3,
    MATSUOKA_TAU1.with_default(TAU1),
    MATSUOKA_TAU2.with_default(2.0 * TAU1),
    MATSUOKA_H_I.with_default(H_I),
    MATSUOKA_H_O.with_default(H_O),
];

/// The checks beyond the table's ranges.
pub(super) fn check(p: &Params) -> Result<(), Error> {
    let joints = p.get("joints");
    if joints.fract() != 0.0 {
        return Err(Error::OutOfRange {
            field: "params.joints".into(),
            value: joints,
            range: format!("a whole number in [2, {MAX_JOINTS}]"),
        });
    }
    let k = p.get("stiffness");
    if k <= 0.0 {
        return Err(Error::OutOfRange {
            field: "params.stiffness".into(),
            value: k,
            range: "(0, 10000] 1/s^2 (a spring: eq. 8.5's q'' = K q with K > 0 is unstable)".into(),
        });
    }
    let lag = p.get("lag");
    if !(0.0..1.0).contains(&lag) {
        return Err(Error::OutOfRange {
            field: "params.lag".into(),
            value: lag,
            range: "[0, 1) periods".into(),
        });
    }
    Ok(())
}

impl Fish {
    /// From a validated parameter set (errors: `joints` not whole, `lag` outside `[0, 1)`,
    /// the water's drag).
    pub fn from_params(p: &Params) -> Result<Self, Error> {
        check(p)?;
        let joints = p.get("joints") as usize;
        let world = match p.get("world") as usize {
            0 => World::Kinematic {
                c_kappa: p.get("c_kappa"),
                c_v: p.get("c_v"),
            },
            _ => World::Water(Water::new(
                joints,
                p.get("body_length"),
                p.get("drag_axial"),
                p.get("drag_lateral"),
            )?),
        };
        let body = FishBody {
            joints,
            stiffness: p.get("stiffness"),
            damping: p.get("damping"),
            body_length: p.get("body_length"),
            world,
        };
        Fish::new(body, Matsuoka::from_params(p), p.get("lag"))
    }
}

/// The registry's adjoint: every cell transformed for the joints' action (the input is a
/// rate, the output a torque).
fn adjoint_build(p: &Params, action: &Action) -> Result<Box<dyn Model>, Error> {
    let fish = Fish::from_params(p)?;
    let one = Action {
        offset: vec![action.offset.first().copied().unwrap_or(0.0)],
        ..action.clone()
    };
    let network: Network = fish.network().map_cells(|cell| {
        let coupling = crate::cpg::CpgCoupling {
            cpg: *cell,
            input_weights: Vec::new(),
            d: Vec::new(),
            drive: crate::cpg::Drive::Force,
            limits: None,
        };
        Ok(crate::symmetry::adjoint(cell, &coupling, &one, Measure::Velocity)?.0)
    })?;
    Ok(Box::new(Fish::with_network(
        fish.body().clone(),
        network,
        fish.lag,
    )?))
}

/// The registry's entry for `fish`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "fish",
    title: "fish: spring joints with one CPG each, a lag apart (thesis 8.4, figs. 8.15-8.22)",
    params: FISH_PARAMS,
    dof: Some(8),
    motion: Motion::Swim,
    ground: Ground::None,
    scenarios: &[("fish", include_str!("../../../scenarios/fish.toml"))],
    build: |p, _| Ok(Box::new(Fish::from_params(p)?)),
    initial,
    cycle: crate::models::without_cycle,
    symmetry: Symmetries {
        offset: Some(OffsetSupport {
            unit: "rad",
            min: -0.3,
            max: 0.3,
            kind: OffsetKind::Potential,
            exactness: Exactness::Exact,
        }),
        speed: Some(Exactness::ExactWhenZero {
            key: "damping",
            doc: "speed action on every joint: u = (1 - eps^2) K q and the CPGs' adjoint; \
                  exact at damping = 0 (the joints' damping is not shaped)",
        }),
        speed_max: 3.0,
        energy: Some(EnergySupport::Natural { posture: 1 }),
        time_shift: true,
        adjoint: Some(adjoint_build),
    },
};

/// Every joint on the shared cycle, a lag apart (the default start when the cycle search
/// fails: all joints at rest, CPGs at their start state).
fn initial(p: &Params, _: Option<&crate::terrain::Terrain>) -> (Mode, Vec<f64>) {
    let Ok(fish) = Fish::from_params(p) else {
        return (0, Vec::new());
    };
    match fish.start_state() {
        Ok(x) => (0, x),
        Err(_) => {
            let mut x = vec![0.0; fish.dim()];
            let z = fish.network().cells()[0].start_state();
            for i in 0..fish.joints() {
                let c = fish.body().dim() + 4 * i;
                x[c..c + 4].copy_from_slice(&z);
            }
            (0, x)
        }
    }
}

use crate::hybrid::HybridSystem;

impl Model for Fish {
    fn kind(&self) -> ModelKind {
        ModelKind::Fish
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(self.joint_energy(mode, x))
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(x)
    }
    fn dof(&self) -> Option<usize> {
        Some(self.joints())
    }
    fn mechanical(&self) -> Option<&dyn crate::hybrid::Mechanical> {
        Some(self)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        let n = self.joints();
        (0..n).map(|i| (i, n + i)).collect()
    }
    fn as_fish(&self) -> Option<&Fish> {
        Some(self)
    }
    fn planar_pose(&self, x: &[f64]) -> Option<[f64; 3]> {
        let w = self.body().world_index()?;
        Some([x[w], x[w + 1], x[w + 2]])
    }
}
