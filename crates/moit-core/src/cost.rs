//! Cost of transport of the controllers (thesis 6.5.2, eq. 6.7, table 6.1): the CPG at the
//! hip (the *neural* controller), the offset action (the *action*, or local, controller)
//! and both through one actuator (the *net* cost), on a stable cycle of the entrained
//! kneed walker under the offset, `Symmetric<KneedWalkerCpg>`.
//!
//! ```text
//!   neural  c_o   = ∫ |u_o (q̇1 - q̇2)| dt / (m g d)      u_o the CPG's hip torque, D = [1, -1, 0]
//!   action  c_1   = ∫ |u_1 · q̇| dt / (m g d)             u_1 = N(q) - N(q - b), the offset's
//!                                                         generalised forces (ankle, hip, knee)
//!   net     c_et  = ∫ |u_o (q̇1 - q̇2) + u_1 · q̇| dt / (m g d)                     (eq. 6.7)
//! ```
//!
//! over one period (heel strike to heel strike) of the cycle, with `m` the total mass,
//! `g` gravity and `d` the step length: the dimensionless cost of transport of Collins
//! and Ruina (2005, "A bipedal walking robot with efficient and human-like gait"), which
//! the thesis cites. The thesis prints eq. 6.7 without the `m g d`; its table's values
//! (0.02 to 0.08, the action cost equal to the offset) are the normalised ones. In the
//! knee-locked phase the shank moves with the thigh (`q̇3 = q̇2`), so `u_1 · q̇` is the
//! power of the locked leg's generalised force `u2 + u3`.
//!
//! **Why the action cost is the offset.** The offset walker on ground `γ` is the walker
//! of slope `γ + b` rotated by `b` (see [`crate::models::walker_actions`]): per step the
//! strikes dissipate what gravity does on slope `γ + b`, `m g d sin(γ + b)`, of which the
//! ground gives `m g d sin γ` and the action the rest, so its (signed) work per unit
//! weight and distance is `sin(γ + b) - sin γ ≈ b cos γ`. Where its power keeps one sign
//! the cost equals that work. The neural cost depends on the gait slope `γ + b` only,
//! for the same reason.
//!
//! The integrals use three-point Gauss–Legendre rules on four sub-intervals of every
//! accepted integrator step, on the integrator's dense output (the power is smooth inside
//! a phase and jumps only at the strikes, which end steps).
//!
//! ```no_run
//! use moit_core::cost::offset_cost;
//! use moit_core::models::KneedWalkerCpg;
//! use moit_core::scenario::Scenario;
//! use moit_core::sim::SimOptions;
//! let s = Scenario::builtin("kneed-walker-cpg").unwrap();
//! let m = KneedWalkerCpg::from_params(&s.params);
//! // Level ground, offset 0.03: the entrained gait of 0.03 rad walked on the level.
//! let c = offset_cost(&m, 0.0, 0.03, SimOptions::default()).unwrap();
//! assert!((c.action - 0.03).abs() < 1e-3);
//! ```

use crate::analysis::{AnalysisError, FixedPoint};
use crate::hybrid::Mode;
use crate::models::KneedWalker;
use crate::models::walker_actions::{entrained_gait, offset_entrained_gait, offset_gait};
use crate::models::walker_cpg::KneedWalkerCpg;
use crate::sim::{Observer, SimOptions, Simulation, StepView};
use crate::symmetry::Symmetric;

/// The cost of transport of one cycle, per controller (dimensionless: energy per unit
/// weight and distance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportCost {
    /// `∫|u_1 · q̇| dt / (m g d)`: the offset action's cost.
    pub action: f64,
    /// `∫|u_o (q̇1 - q̇2)| dt / (m g d)`: the CPG's cost.
    pub neural: f64,
    /// `∫|u_o (q̇1 - q̇2) + u_1 · q̇| dt / (m g d)`: both through one actuator (eq. 6.7).
    pub net: f64,
    /// `∫ u_1 · q̇ dt / (m g d)`: the action's signed work (`sin(γ + b) - sin γ`).
    pub action_work: f64,
    /// `∫ u_o (q̇1 - q̇2) dt / (m g d)`: the CPG's signed work.
    pub neural_work: f64,
    /// Step length `d` (m).
    pub step_length: f64,
    /// Period (s).
    pub period: f64,
    /// Largest modulus of the cycle's Floquet multipliers (of the step map).
    pub max_abs_multiplier: f64,
}

/// Gauss–Legendre nodes on `[-1, 1]` and weights, three points.
const GAUSS: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];
/// Sub-intervals of each integrator step.
const PIECES: usize = 4;

/// Accumulates the powers' integrals along a run.
struct Powers<'a> {
    sys: &'a Symmetric<KneedWalkerCpg>,
    /// `[|p_1|, |p_o|, |p_o + p_1|, p_1, p_o]` integrated.
    sums: [f64; 5],
}

impl Powers<'_> {
    /// `(p_1, p_o)`: the action's and the CPG's power at `(mode, x)`.
    fn powers(&self, mode: Mode, x: &[f64]) -> (f64, f64) {
        let w = if KneedWalker::is_knee_locked(mode) {
            [x[3], x[4], x[4]]
        } else {
            [x[3], x[4], x[5]]
        };
        let mut u1 = [0.0; 3];
        self.sys
            .action
            .symmetry_control(&self.sys.plant, mode, &x[..3], &mut u1);
        let p1 = u1.iter().zip(&w).map(|(u, v)| u * v).sum();
        let po = self.sys.plant.hip_torque(x) * (w[0] - w[1]);
        (p1, po)
    }
}

impl Observer for Powers<'_> {
    fn on_step(&mut self, step: &StepView<'_>, _x: &[f64]) {
        let (t0, t1) = (step.t0(), step.t1());
        let h = (t1 - t0) / PIECES as f64;
        let mut x = [0.0; 12];
        for k in 0..PIECES {
            let mid = t0 + (k as f64 + 0.5) * h;
            for (node, weight) in GAUSS {
                step.state_at(mid + 0.5 * h * node, &mut x);
                let (p1, po) = self.powers(step.mode(), &x);
                let w = 0.5 * h * weight;
                for (s, p) in
                    self.sums
                        .iter_mut()
                        .zip([p1.abs(), po.abs(), (p1 + po).abs(), p1, po])
                {
                    *s += w * p;
                }
            }
        }
    }
}

/// The cost of transport of the cycle of `system` through `cycle` (a fixed point of its
/// step map just after heel strike: [`offset_entrained_gait`]): one step from `cycle.x`
/// to the next heel strike.
pub fn cost_of_transport(
    system: &Symmetric<KneedWalkerCpg>,
    cycle: &FixedPoint,
    options: SimOptions,
) -> Result<TransportCost, AnalysisError> {
    let mut sim = Simulation::new(system, KneedWalker::KNEE_FREE, &cycle.x, options)?;
    let mut powers = Powers {
        sys: system,
        sums: [0.0; 5],
    };
    let period = sim
        .run_to_event(2.0 * cycle.period + 1.0, &mut powers, |m, g| {
            KneedWalker::is_heel_strike(m, g)
        })
        .map_err(AnalysisError::LeftDomain)?;
    let step_length = sim.state()[6] - cycle.x[6];
    let walker = system.plant.walker();
    let weight_distance = walker.total_mass() * walker.g * step_length;
    let [action, neural, net, action_work, neural_work] = powers.sums.map(|s| s / weight_distance);
    Ok(TransportCost {
        action,
        neural,
        net,
        action_work,
        neural_work,
        step_length,
        period,
        max_abs_multiplier: cycle.max_abs_multiplier(),
    })
}

/// The cost of transport of the entrained walker `system` (its body and CPG; its slope
/// is replaced) on ground `ground_slope` (rad, positive downhill) under the offset
/// `offset` (rad): the gait of slope `ground_slope + offset` rotated onto the ground
/// ([`offset_entrained_gait`]).
pub fn offset_cost(
    system: &KneedWalkerCpg,
    ground_slope: f64,
    offset: f64,
    options: SimOptions,
) -> Result<TransportCost, AnalysisError> {
    let (sys, cycle) = offset_entrained_gait(system, ground_slope, offset, options)?;
    cost_of_transport(&sys, &cycle, options)
}

/// One row of the thesis's table 6.1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisRow {
    /// The ground's gradient in the thesis's sign (negative downhill; moit's slope is
    /// `-gradient`).
    pub gradient: f64,
    /// The offset `r` (rad): moit's offset `b`, the gait of slope `-gradient + r`.
    pub offset: f64,
    /// The thesis's action cost.
    pub action: f64,
    /// The thesis's neural cost.
    pub neural: f64,
    /// The thesis's net cost.
    pub net: f64,
}

impl ThesisRow {
    /// moit's ground slope (positive downhill).
    pub fn slope(&self) -> f64 {
        -self.gradient
    }
}

const fn thesis_row(gradient: f64, offset: f64, action: f64, neural: f64, net: f64) -> ThesisRow {
    ThesisRow {
        gradient,
        offset,
        action,
        neural,
        net,
    }
}

/// Table 6.1 of the thesis (F. Liu, *Adaptive Motion Synthesis and Motor Invariant
/// Theory*, 6.5.2): cost of transport of the action, the CPG and both, for eight
/// gradient/offset pairs.
pub const TABLE_6_1: [ThesisRow; 8] = [
    thesis_row(-0.06, 0.0, 0.0, 0.021, 0.021),
    thesis_row(-0.03, 0.0, 0.0, 0.020, 0.020),
    thesis_row(-0.03, 0.03, 0.030, 0.021, 0.028),
    thesis_row(0.0, 0.0, 0.0, 0.029, 0.028),
    thesis_row(0.0, 0.03, 0.030, 0.020, 0.026),
    thesis_row(0.0, 0.06, 0.061, 0.021, 0.047),
    thesis_row(0.0, 0.08, 0.081, 0.021, 0.068),
    thesis_row(0.02, 0.08, 0.081, 0.021, 0.065),
];

/// moit's cost of transport for a row of [`TABLE_6_1`], on the walker and CPG of
/// `system`.
pub fn table_6_1_row(
    system: &KneedWalkerCpg,
    row: &ThesisRow,
    options: SimOptions,
) -> Result<TransportCost, AnalysisError> {
    offset_cost(system, row.slope(), row.offset, options)
}

/// moit's [`TABLE_6_1`], row by row (each gait slope `-gradient + offset` found once by
/// continuation and walked on every ground that needs it).
pub fn table_6_1(
    system: &KneedWalkerCpg,
    options: SimOptions,
) -> Vec<Result<TransportCost, AnalysisError>> {
    let mut gaits: Vec<(f64, Result<FixedPoint, AnalysisError>)> = Vec::new();
    TABLE_6_1
        .iter()
        .map(|row| {
            let gait_slope = row.slope() + row.offset;
            let i = match gaits
                .iter()
                .position(|(s, _)| (s - gait_slope).abs() < 1e-12)
            {
                Some(i) => i,
                None => {
                    gaits.push((gait_slope, entrained_gait(system, gait_slope, options)));
                    gaits.len() - 1
                }
            };
            let gait = gaits[i].1.as_ref().map_err(Clone::clone)?;
            let (sys, cycle) = offset_gait(system, row.slope(), row.offset, gait, options)?;
            cost_of_transport(&sys, &cycle, options)
        })
        .collect()
}
