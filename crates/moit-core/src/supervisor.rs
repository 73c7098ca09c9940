//! Supervisors: controllers that switch between group actions at events of the motion.
//!
//! [`FastConvergence`] is thesis 7.2.2's fast-convergence control (fig. 7.7): "the speed
//! action is first applied ... for 1/4 period. When the state reach the pos that the speed
//! is zero, the energy scaling is applied for next 1/4 period ... then the speed action
//! ..., and so on." moit switches at the events themselves, not by timers:
//!
//! ```text
//!   outward quarter (q q̇ > 0, moving away from the rest posture):  the speed action ε_s,
//!       u = (1 − ε_s²) ∂V/∂q_k     until q̇_k = 0  (guard "turn")
//!   inward quarter  (q q̇ < 0):  the energy action ε_e realised as potential shaping,
//!       u = (1 − ε_e²) ∂V/∂q_k     until q_k = 0  (guard "centre")
//! ```
//!
//! **[choice]** The thesis's energy action on the inward quarter is realised as the same
//! potential shaping with `ε_e < 1` (a softer spring). Started at rest at the turn, the
//! quarter is then the uncontrolled one slowed by `ε_e`: it reaches `q = 0` with the
//! uncontrolled speed times `ε_e` (the energy scaling `g_e(ε_e)` of the arrival, energy
//! `× ε_e²`). The outward quarter under `ε_s` from centre speed `v` turns at the amplitude
//! the uncontrolled motion has from `v / ε_s`. So for a spring of frequency `ω0` each half
//! swing multiplies the centre speed by `ε_e / ε_s`, and the k-th turn is at
//! `A_k = v0 (ε_e/ε_s)^(k−1) / (ε_s ω0)`.
//!
//! The supervisor is generic: any [`Mechanical`] plant whose rest posture is `q_k = 0`
//! (a stance, a spring, a pendulum) gets it with no code of its own. A plant mode that
//! locates the turn itself (a guard named `turn`, as the stance's single support has to
//! catch a fall that only grazes its edge) shares it: the supervisor switches there. Its modes are the
//! plant's, each split in two (`<plant mode>/speed`, `<plant mode>/energy`): the name says
//! which action is active.
//!
//! ```
//! use moit_core::models::MassSpring;
//! use moit_core::sim::{SimOptions, Simulation};
//! use moit_core::supervisor::FastConvergence;
//!
//! let spring = MassSpring { m: 1.0, k: 1.0 };
//! let fc = FastConvergence::new(spring, 0, 1.6, 0.8).unwrap();
//! let mode = fc.mode_for(0, &[0.0, 1.0]);
//! let mut sim = Simulation::new(fc, mode, &[0.0, 1.0], SimOptions::default()).unwrap();
//! // Two quarters: out to the turn, back to the centre at half the speed.
//! for _ in 0..2 {
//!     sim.run_to_event(100.0, &mut (), |_, _| true).unwrap();
//! }
//! assert!((sim.state()[1] + 0.5).abs() < 1e-9);
//! ```

use std::borrow::Cow;

use crate::Error;
use crate::compose::with_scratch;
use crate::hybrid::{
    Direction, FlowConstants, GuardSpec, HybridSystem, Jump, Mechanical, Mode, Termination,
};

/// Which action a [`FastConvergence`] mode applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quarter {
    /// Moving away from rest: the speed action.
    Outward,
    /// Moving back to rest: the energy action.
    Inward,
}

/// Thesis 7.2.2's fast convergence on coordinate `k` of a mechanical plant (see the
/// module docs).
#[derive(Debug, Clone)]
pub struct FastConvergence<S> {
    /// The plant.
    pub plant: S,
    /// The coordinate whose rest posture is 0.
    pub coordinate: usize,
    /// The speed action on the outward quarters.
    pub eps_speed: f64,
    /// The energy action on the inward quarters.
    pub eps_energy: f64,
    guards: Vec<Vec<GuardSpec>>,
    /// Per plant mode, the index of the plant's own guard named "turn", if it has one:
    /// the supervisor switches at it instead of adding its own.
    plant_turn: Vec<Option<usize>>,
}

const TURN: GuardSpec = GuardSpec {
    name: "turn",
    direction: Direction::Either,
};
const CENTRE: GuardSpec = GuardSpec {
    name: "centre",
    direction: Direction::Either,
};

impl<S: Mechanical> FastConvergence<S> {
    /// Supervise `plant` on `coordinate` with the two actions (each in `(0, 10]`).
    pub fn new(
        plant: S,
        coordinate: usize,
        eps_speed: f64,
        eps_energy: f64,
    ) -> Result<Self, Error> {
        for (field, v) in [("eps_speed", eps_speed), ("eps_energy", eps_energy)] {
            if !(v.is_finite() && v > 0.0 && v <= 10.0) {
                return Err(Error::OutOfRange {
                    field: format!("params.{field}"),
                    value: v,
                    range: "(0, 10]".into(),
                });
            }
        }
        if coordinate >= plant.dof() {
            return Err(Error::OutOfRange {
                field: "supervisor.coordinate".into(),
                value: coordinate as f64,
                range: format!("[0, {}]", plant.dof().saturating_sub(1)),
            });
        }
        let plant_turn: Vec<Option<usize>> = (0..plant.mode_count())
            .map(|m| plant.guards(m).iter().position(|g| g.name == TURN.name))
            .collect();
        let guards = (0..2 * plant.mode_count())
            .map(|mode| {
                let mut g = plant.guards(mode / 2).to_vec();
                if mode % 2 == 1 {
                    g.push(CENTRE);
                } else if plant_turn[mode / 2].is_none() {
                    g.push(TURN);
                }
                g
            })
            .collect();
        Ok(Self {
            plant,
            coordinate,
            eps_speed,
            eps_energy,
            guards,
            plant_turn,
        })
    }

    /// The supervised mode for the plant's `mode` at state `x`: inward when `q̇_k = 0`
    /// or when moving towards `q_k = 0` from more than 1e-9 away, outward otherwise (a
    /// state at the centre up to rounding, as a stance entered at a heel strike, starts
    /// its outward quarter).
    pub fn mode_for(&self, mode: Mode, x: &[f64]) -> Mode {
        let (q, v) = self.qv(x);
        let inward = v == 0.0 || (q * v < 0.0 && q.abs() > 1e-9);
        2 * mode + inward as usize
    }

    /// The plant's mode and the quarter of a supervised mode.
    pub fn split(mode: Mode) -> (Mode, Quarter) {
        let quarter = if mode.is_multiple_of(2) {
            Quarter::Outward
        } else {
            Quarter::Inward
        };
        (mode / 2, quarter)
    }

    fn qv(&self, x: &[f64]) -> (f64, f64) {
        let k = self.coordinate;
        (x[k], x[self.plant.dof() + k])
    }

    /// The action's factor in `mode`.
    pub fn eps(&self, mode: Mode) -> f64 {
        match Self::split(mode).1 {
            Quarter::Outward => self.eps_speed,
            Quarter::Inward => self.eps_energy,
        }
    }

    /// The plant, its mode, the state and the input with the quarter's torque added.
    fn with_u<R>(
        &self,
        mode: Mode,
        _t: f64,
        x: &[f64],
        u_ext: &[f64],
        f: impl FnOnce(&S, Mode, &[f64], &[f64]) -> R,
    ) -> R {
        let n = self.plant.dof();
        let pm = mode / 2;
        with_scratch(self.plant.input_dim(), |u| {
            for (dst, src) in u.iter_mut().zip(u_ext) {
                *dst = *src;
            }
            let k = self.coordinate;
            if let Some(i) = self.plant.force_input(k) {
                let eps = self.eps(mode);
                let grad_k = with_scratch(n, |grad| {
                    self.plant.potential_gradient(pm, &x[..n], grad);
                    grad[k]
                });
                u[i] += (1.0 - eps * eps) * grad_k;
            }
            f(&self.plant, pm, x, u)
        })
    }
}

impl<S: Mechanical> HybridSystem for FastConvergence<S> {
    crate::hybrid::delegate_hybrid_methods!(|s| s.plant => dim, input_dim, state_name, input_name);
    fn mode_count(&self) -> usize {
        2 * self.plant.mode_count()
    }
    fn mode_name(&self, mode: Mode) -> Cow<'static, str> {
        let (pm, quarter) = Self::split(mode);
        let action = match quarter {
            Quarter::Outward => "speed",
            Quarter::Inward => "energy",
        };
        format!("{}/{action}", self.plant.mode_name(pm)).into()
    }
    fn flow_constants(&self, mode: Mode) -> FlowConstants {
        self.plant.flow_constants(mode / 2)
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.with_u(mode, t, x, u, |p, pm, x, u| p.flow(pm, t, x, u, dx))
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        self.with_u(mode, t, x, u, |p, pm, x, u| {
            p.flow_prepared(pm, k, t, x, u, dx)
        })
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        &self.guards[mode]
    }
    fn guard(&self, mode: Mode, index: usize, t: f64, x: &[f64], u: &[f64]) -> f64 {
        let n = self.plant.guards(mode / 2).len();
        if index < n {
            return self.with_u(mode, t, x, u, |p, pm, x, u| p.guard(pm, index, t, x, u));
        }
        let (q, v) = self.qv(x);
        match Self::split(mode).1 {
            Quarter::Outward => v,
            Quarter::Inward => q,
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        x_plus: &mut [f64],
    ) -> Jump {
        let n = self.plant.guards(mode / 2).len();
        if index < n {
            let mut quarter = mode % 2;
            // The plant's own turn ends the outward quarter.
            if quarter == 0 && self.plant_turn[mode / 2] == Some(index) {
                quarter = 1;
            }
            return match self.with_u(mode, t, x, u, |p, pm, x, u| {
                p.reset(pm, index, t, x, u, x_plus)
            }) {
                Jump::To(m) => Jump::To(2 * m + quarter),
                end => end,
            };
        }
        x_plus.copy_from_slice(x);
        // The quarter flips: a turn starts the inward quarter, the centre the outward one.
        Jump::To(mode ^ 1)
    }
    fn check(&self, mode: Mode, t: f64, x: &[f64], u: &[f64]) -> Option<Termination> {
        self.with_u(mode, t, x, u, |p, pm, x, u| p.check(pm, t, x, u))
    }
}
