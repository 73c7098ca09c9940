//! A ball bouncing on a paddle (thesis eq. 3.7, sections 3.4, 4.3, 5.1.3).
//!
//! ```text
//!   flight:  q̈ = -g                                   while q > p
//!   bounce:  when q - p falls through 0:  q̇⁺ - ṗ = -e (q̇⁻ - ṗ),  q⁺ = p
//! ```
//!
//! `p` and `ṗ` (paddle position and velocity) are the system's two **inputs**, so a CPG or
//! a script can drive the paddle; with no input the paddle rests at 0. The thesis writes
//! the restitution as `ε ∈ (-1, 0)`; here `e = -ε ∈ [0, 1]`.
//!
//! Closed forms on a fixed paddle, dropped from rest at height `h₀`:
//! `v₁ = √(2 g h₀)`, first impact `t₁ = √(2 h₀ / g)`, apex after bounce k `h_k = e^{2k} h₀`,
//! impacts `t_{k+1} = t_k + 2 e^k v₁ / g`, and they accumulate at
//! `t∞ = t₁ + (2 v₁ / g) e / (1 - e)` — the Zeno time, where the run ends.

use std::borrow::Cow;

use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

use super::{EnergySupport, Ground, ModelInfo, ModelKind, Motion, Symmetries};

/// Parameter table of [`BouncingBall`].
pub const BOUNCING_BALL_PARAMS: &[ParamSpec] = &[BALL_G, BALL_RESTITUTION];

/// `g` of [`BOUNCING_BALL_PARAMS`] (named so coupled models take it by name).
pub const BALL_G: ParamSpec = ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity");
/// `restitution` of [`BOUNCING_BALL_PARAMS`].
pub const BALL_RESTITUTION: ParamSpec = ParamSpec::new(
    "restitution",
    "1",
    0.8,
    0.0,
    1.0,
    "coefficient of restitution e = -epsilon of thesis eq. 3.7",
);

/// The ball, with the paddle as input `[p, ṗ]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BouncingBall {
    /// Gravity.
    pub g: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
}

const GUARDS: [GuardSpec; 1] = [GuardSpec::falling("bounce")];

impl BouncingBall {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            g: p.get("g"),
            restitution: p.get("restitution"),
        }
    }

    /// Impact times and apex heights after each bounce for a drop from rest at `h0`
    /// onto a fixed paddle at 0: `(t_k, h_k)` for `k = 1..=n`.
    pub fn closed_form_bounces(&self, h0: f64, n: usize) -> Vec<(f64, f64)> {
        let v1 = (2.0 * self.g * h0).sqrt();
        let mut t = (2.0 * h0 / self.g).sqrt();
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let e_k = self.restitution.powi(k as i32 + 1);
            out.push((t, e_k * e_k * h0));
            t += 2.0 * e_k * v1 / self.g;
        }
        out
    }

    /// Time at which the bounces accumulate (the ball comes to rest), drop from `h0`.
    pub fn accumulation_time(&self, h0: f64) -> f64 {
        let v1 = (2.0 * self.g * h0).sqrt();
        let e = self.restitution;
        (2.0 * h0 / self.g).sqrt() + 2.0 * v1 / self.g * e / (1.0 - e)
    }

    pub(crate) fn draw_at(x: &[f64], u: &[f64]) -> Drawing {
        let p = u.first().copied().unwrap_or(0.0);
        let mut d = Drawing::default();
        d.line(v2(-1.0, p), v2(1.0, p), Role::Ground);
        d.disc(v2(0.0, x[0] + 0.15), 0.15, Role::Body);
        d.focus = v2(0.0, 2.5);
        d
    }
}

impl HybridSystem for BouncingBall {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        2
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q", "q_dot"][i].into()
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        ["paddle_q", "paddle_q_dot"][i].into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "flight".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g;
    }
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &GUARDS
    }
    fn guard(&self, _mode: Mode, _index: usize, _t: f64, x: &[f64], u: &[f64]) -> f64 {
        x[0] - u.first().copied().unwrap_or(0.0)
    }
    fn reset(
        &self,
        mode: Mode,
        _index: usize,
        _t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        let p = u.first().copied().unwrap_or(0.0);
        let pv = u.get(1).copied().unwrap_or(0.0);
        let rel = -self.restitution * (x[1] - pv);
        xp[0] = p;
        xp[1] = pv + rel;
        if rel <= 1e-12 {
            return Jump::Terminal(Termination::rest("the ball rests on the paddle"));
        }
        Jump::To(mode)
    }
    fn check(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64]) -> Option<Termination> {
        // Bounces are located on the dense output, so this only fires if a bounce was
        // missed; it keeps such a run bounded and says what happened.
        let p = u.first().copied().unwrap_or(0.0);
        (x[0] < p - 1e-9).then(|| Termination::fall("the ball passed through the paddle"))
    }
}

impl Invariants for BouncingBall {
    /// Energy per unit mass: `½ q̇² + g q`.
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + self.g * x[0]
    }
}

impl crate::hybrid::Mechanical for BouncingBall {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.g * q[0]
    }
    fn potential_gradient(&self, _mode: Mode, _q: &[f64], out: &mut [f64]) {
        out[0] = self.g;
    }
    /// The ball has no actuator: its inputs drive the paddle.
    fn force_input(&self, _k: usize) -> Option<usize> {
        None
    }
}

/// The registry's entry for `bouncing-ball`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "bouncing-ball",
    title: "ball bouncing on a paddle (thesis eq. 3.7, 3.4)",
    params: BOUNCING_BALL_PARAMS,
    dof: Some(1),
    motion: Motion::Bounce,
    ground: Ground::None,
    scenarios: &[
        (
            "bouncing-ball",
            include_str!("../../scenarios/bouncing-ball.toml"),
        ),
        (
            "bouncing-ball-drop-10",
            include_str!("../../scenarios/bouncing-ball-drop-10.toml"),
        ),
    ],
    build: |p, _| Ok(Box::new(BouncingBall::from_params(p))),
    initial: |_, _| (0, vec![5.0, 0.0]),
    cycle: super::without_cycle,
    symmetry: Symmetries {
        energy: Some(EnergySupport::Natural { posture: 2 }),
        ..Symmetries::NONE
    },
};

mechanical_model!(
    BouncingBall,
    kind = |_m| ModelKind::BouncingBall,
    draw = |_m, _, x, u| BouncingBall::draw_at(x, u),
    {
        is_mechanical!();
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), crate::Error> {
            if x[0] < 0.0 {
                return Err(crate::Error::OutOfRange {
                    field: "initial.q".into(),
                    value: x[0],
                    range: "[0, inf) m (above the paddle at 0)".into(),
                });
            }
            Ok(())
        }
    }
);
