//! The Duffing oscillator (thesis eq. 3.3, section 3.1.3).
//!
//! ```text
//!   q̈ + δ q̇ + α q + β q³ = u        (thesis 3.3: α = β = 1, δ = 0)
//!   E = ½ q̇² + ½ α q² + ¼ β q⁴      conserved when δ = 0, u = 0
//! ```
//!
//! With `α, β > 0` it is topologically conjugate to the mass–spring (closed orbits
//! around one centre) although the orbits are not circles and the period depends on the
//! amplitude (the thesis's example of conjugate but quantitatively different systems).

use std::borrow::Cow;

use crate::hybrid::{HybridSystem, Invariants, Mode};
use crate::params::{ParamSpec, Params};

use super::{
    EnergySupport, Exactness, Ground, MassSpring, ModelInfo, ModelKind, Motion, Symmetries,
};

/// Parameter table of [`Duffing`].
pub const DUFFING_PARAMS: &[ParamSpec] = &[
    ParamSpec::new("alpha", "1/s^2", 1.0, -10.0, 100.0, "linear stiffness"),
    ParamSpec::new("beta", "1/(m^2 s^2)", 1.0, 0.0, 100.0, "cubic stiffness"),
    ParamSpec::new("delta", "1/s", 0.0, 0.0, 10.0, "damping"),
];

/// `q̈ + δ q̇ + α q + β q³ = u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Duffing {
    /// Linear stiffness.
    pub alpha: f64,
    /// Cubic stiffness.
    pub beta: f64,
    /// Damping.
    pub delta: f64,
}

impl Duffing {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            alpha: p.get("alpha"),
            beta: p.get("beta"),
            delta: p.get("delta"),
        }
    }
}

impl HybridSystem for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q", "q_dot"][i].into()
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "force".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let force = u.first().copied().unwrap_or(0.0);
        let q = x[0];
        dx[0] = x[1];
        dx[1] = force - self.delta * x[1] - self.alpha * q - self.beta * q * q * q;
    }
}

impl Invariants for Duffing {
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        let q = x[0];
        0.5 * x[1] * x[1] + 0.5 * self.alpha * q * q + 0.25 * self.beta * q.powi(4)
    }
}

impl crate::hybrid::Mechanical for Duffing {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        0.5 * self.alpha * q[0] * q[0] + 0.25 * self.beta * q[0].powi(4)
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[0] = self.alpha * q[0] + self.beta * q[0].powi(3);
    }
    fn force_input(&self, _k: usize) -> Option<usize> {
        Some(0)
    }
}

/// The registry's entry for `duffing`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "duffing",
    title: "Duffing oscillator q'' + q + q^3 = 0 (thesis eq. 3.3)",
    params: DUFFING_PARAMS,
    dof: Some(1),
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[
        ("duffing", include_str!("../../scenarios/duffing.toml")),
        (
            "double-well",
            include_str!("../../scenarios/double-well.toml"),
        ),
    ],
    build: |p, _| Ok(Box::new(Duffing::from_params(p))),
    initial: |_, _| (0, vec![1.0, 0.0]),
    cycle: super::without_cycle,
    symmetry: Symmetries::oscillator(
        "m",
        10.0,
        Exactness::ExactWhenZero {
            key: "delta",
            doc: "speed action eps (thesis 4.2 eq. 4.10): t -> t/eps, q' -> eps q', torque \
                  u = (1 - eps^2) grad V; exact for delta = 0 (the default): damping is linear in q'",
        },
        EnergySupport::Controlled { posture: 1 },
    ),
};

mechanical_model!(
    Duffing,
    kind = |_m| ModelKind::Duffing,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0]),
    {
        is_mechanical!();
    }
);
