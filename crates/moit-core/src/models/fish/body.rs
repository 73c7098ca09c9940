//! The fish's body: `n` spring joints and the world law that moves it (thesis eq. 8.5, 8.4.1).
//!
//! ```text
//!   joint i   q̈_i = -K q_i - d q̇_i + u_i             (eq. 8.5 read as a spring: the
//!                                                     printed q̈ = K q is unstable)
//!   kinematic ṗ = v (cos ψ, sin ψ),  ψ̇ = v κ,  κ = c_κ Σ q_i,  v = c_v Σ q̇_i²   (8.4.1)
//!   water     (ṗ, ψ̇) from the drag balance of the link chain (resistive-force theory,
//!             [`Water`]), p the centre of mass
//!   state     [q_0 … q_{n-1}, q̇_0 … q̇_{n-1}, x, y, psi]     inputs: the n joint torques
//! ```
//!
//! The joints do not feel the world (the thesis's split into a local space and a world
//! space, 8.4.1): the shape is the CPGs' and springs', the world law only moves the body.
//! That is what makes the group actions on the joints exact in both world modes.

use std::borrow::Cow;

use crate::hybrid::{HybridSystem, Invariants, Mechanical, Mode, Termination};

use super::water::Water;

/// How the body moves in the world.
#[derive(Debug, Clone, PartialEq)]
pub enum World {
    /// No world states (one joint alone: the cycle every joint shares).
    None,
    /// The thesis's law: `ψ̇ = v κ`, `κ = c_kappa Σ q`, `v = c_v Σ q̇²`; `(x, y)` is the head.
    Kinematic {
        /// `c_κ` (1/(m rad)).
        c_kappa: f64,
        /// `c_v` (m s/rad²).
        c_v: f64,
    },
    /// Resistive-force theory on the chain of links; `(x, y)` is the centre of mass.
    Water(Water),
}

/// Joints beyond which the run is ended as diverged (rad): a joint past half a turn.
pub const DIVERGED: f64 = std::f64::consts::PI;

/// `n` spring joints and a world law.
#[derive(Debug, Clone, PartialEq)]
pub struct FishBody {
    /// Number of joints.
    pub joints: usize,
    /// Stiffness `K` (1/s²: a unit joint inertia).
    pub stiffness: f64,
    /// Damping `d` (1/s).
    pub damping: f64,
    /// Body length (m): the links are `body_length / (joints + 1)` long.
    pub body_length: f64,
    /// The world law.
    pub world: World,
}

impl FishBody {
    /// Index of `x` (then `y`, `psi`) in the state, or `None` without a world.
    pub fn world_index(&self) -> Option<usize> {
        (self.world != World::None).then_some(2 * self.joints)
    }

    /// Speed `v` and path curvature `κ` at state `x` (the world law's; in water the centre
    /// of mass's speed and `ψ̇ / v`). `(0, 0)` without a world.
    pub fn speed_and_curvature(&self, x: &[f64]) -> (f64, f64) {
        let n = self.joints;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        match &self.world {
            World::None => (0.0, 0.0),
            World::Kinematic { c_kappa, c_v } => {
                let v = c_v * qd.iter().map(|w| w * w).sum::<f64>();
                (v, c_kappa * q.iter().sum::<f64>())
            }
            World::Water(w) => {
                let [vx, vy, psi_dot] = w.body_velocity(q, qd, x[2 * n + 2]);
                let v = vx.hypot(vy);
                (v, if v > 0.0 { psi_dot / v } else { 0.0 })
            }
        }
    }
}

impl HybridSystem for FishBody {
    fn dim(&self) -> usize {
        2 * self.joints + if self.world == World::None { 0 } else { 3 }
    }
    fn input_dim(&self) -> usize {
        self.joints
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        let n = self.joints;
        if i < n {
            format!("q{i}").into()
        } else if i < 2 * n {
            format!("q{}_dot", i - n).into()
        } else {
            ["x", "y", "psi"][i - 2 * n].into()
        }
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        format!("torque{i}").into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "swimming".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.joints;
        let (k, d) = (self.stiffness, self.damping);
        for i in 0..n {
            dx[i] = x[n + i];
            dx[n + i] = -k * x[i] - d * x[n + i] + u.get(i).copied().unwrap_or(0.0);
        }
        let w = 2 * n;
        match &self.world {
            World::None => {}
            World::Kinematic { .. } => {
                let (v, kappa) = self.speed_and_curvature(x);
                let psi = x[w + 2];
                dx[w] = v * psi.cos();
                dx[w + 1] = v * psi.sin();
                dx[w + 2] = v * kappa;
            }
            World::Water(water) => {
                let [vx, vy, psi_dot] = water.body_velocity(&x[..n], &x[n..w], x[w + 2]);
                dx[w] = vx;
                dx[w + 1] = vy;
                dx[w + 2] = psi_dot;
            }
        }
    }
    /// A joint past half a turn (a coupling that feeds the CPGs back until the run
    /// diverges) ends the run as an escape, before any state turns non-finite.
    fn check(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        let q = &x[..self.joints];
        // A NaN counts as diverged too.
        let bad = q.iter().position(|v| v.abs() >= DIVERGED || v.is_nan())?;
        Some(Termination::escape(format!(
            "diverged: joint {bad} at {:.3} rad, past ±π",
            q[bad]
        )))
    }
}

impl Mechanical for FishBody {
    fn dof(&self) -> usize {
        self.joints
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        0.5 * self.stiffness * q.iter().map(|v| v * v).sum::<f64>()
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(q) {
            *o = self.stiffness * v;
        }
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < self.joints).then_some(k)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}

impl Invariants for FishBody {
    /// The joints' spring energy per unit inertia, `½ Σ q̇² + ½ K Σ q²`.
    fn energy(&self, mode: Mode, x: &[f64]) -> f64 {
        let n = self.joints;
        0.5 * x[n..2 * n].iter().map(|v| v * v).sum::<f64>() + self.potential(mode, &x[..n])
    }
}
