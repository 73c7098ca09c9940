//! Mass–spring (thesis eq. 1.5, section 1.3.4) and the damped spring of fig. 3.4.
//!
//! ```text
//!   m q̈ + k q = u                 (mass-spring; thesis 1.5 is m = k = 1: q̈ + q = 0)
//!   m q̈ + c q̇ + k q = u           (damped spring, fig. 3.4: damping turns the family of
//!                                   periodic orbits into one fixed-point attractor)
//!   E = ½ (m q̇² + k q²)           conserved when c = 0, u = 0; dE/dt = -c q̇² otherwise
//! ```
//!
//! Closed forms used by the tests: `q(t) = q0 cos ωt + (v0/ω) sin ωt`, `ω = √(k/m)`; for
//! `c² < 4mk`, `q(t) = e^{-ζω t}(q0 cos ω_d t + (v0 + ζω q0)/ω_d sin ω_d t)` with
//! `ζ = c / (2√(mk))`, `ω_d = ω√(1-ζ²)`.

use std::borrow::Cow;

use crate::hybrid::{HybridSystem, Invariants, Mode};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

use super::{EnergySupport, Exactness, Ground, ModelInfo, ModelKind, Motion, Symmetries};

/// Parameter table of [`MassSpring`].
pub const MASS_SPRING_PARAMS: &[ParamSpec] = &[
    ParamSpec::new("m", "kg", 1.0, 1e-3, 1e3, "mass"),
    ParamSpec::new("k", "N/m", 1.0, 1e-3, 1e4, "spring stiffness"),
];

/// Parameter table of [`DampedSpring`].
pub const DAMPED_SPRING_PARAMS: &[ParamSpec] = &[
    ParamSpec::new("m", "kg", 1.0, 1e-3, 1e3, "mass"),
    ParamSpec::new("k", "N/m", 1.0, 1e-3, 1e4, "spring stiffness"),
    ParamSpec::new("c", "N s/m", 0.2, 0.0, 1e3, "viscous damping"),
];

/// The undamped mass–spring `m q̈ + k q = u` (one input: a force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSpring {
    /// Mass (kg).
    pub m: f64,
    /// Stiffness (N/m).
    pub k: f64,
}

impl MassSpring {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            m: p.get("m"),
            k: p.get("k"),
        }
    }
    /// Natural angular frequency `√(k/m)` (rad/s).
    pub fn omega(&self) -> f64 {
        (self.k / self.m).sqrt()
    }
    /// Exact solution from `(q0, v0)` at time `t`.
    pub fn exact(&self, q0: f64, v0: f64, t: f64) -> [f64; 2] {
        let w = self.omega();
        let (s, c) = (w * t).sin_cos();
        [q0 * c + v0 / w * s, -q0 * w * s + v0 * c]
    }
    pub(crate) fn draw_at(q: f64) -> Drawing {
        let mut d = Drawing::default();
        let wall = -2.0;
        d.line(v2(wall, -0.5), v2(wall, 0.5), Role::Ground);
        d.line(v2(wall, -0.3), v2(3.0, -0.3), Role::Ground);
        // Zigzag spring from the wall to the mass.
        let n = 12;
        let end = q - 0.2;
        let mut prev = v2(wall, 0.0);
        for i in 1..=n {
            let x = wall + (end - wall) * i as f64 / n as f64;
            let y = if i == n {
                0.0
            } else if i % 2 == 0 {
                -0.1
            } else {
                0.1
            };
            let p = v2(x, y);
            d.line(prev, p, Role::Accent);
            prev = p;
        }
        d.disc(v2(q, 0.0), 0.2, Role::Body);
        d.focus = v2(0.0, 0.0);
        d
    }
}

const Q_NAMES: [&str; 2] = ["q", "q_dot"];

impl HybridSystem for MassSpring {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        Q_NAMES[i].into()
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "force".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let force = u.first().copied().unwrap_or(0.0);
        dx[0] = x[1];
        dx[1] = (force - self.k * x[0]) / self.m;
    }
}

impl Invariants for MassSpring {
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * (self.m * x[1] * x[1] + self.k * x[0] * x[0])
    }
}

impl crate::hybrid::Mechanical for MassSpring {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        0.5 * self.k * q[0] * q[0]
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[0] = self.k * q[0];
    }
    fn force_input(&self, _k: usize) -> Option<usize> {
        Some(0)
    }
}

/// The damped spring `m q̈ + c q̇ + k q = u` (fig. 3.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedSpring {
    /// The undamped part.
    pub spring: MassSpring,
    /// Viscous damping (N s/m).
    pub c: f64,
}

impl DampedSpring {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            spring: MassSpring {
                m: p.get("m"),
                k: p.get("k"),
            },
            c: p.get("c"),
        }
    }
    /// Exact solution for the underdamped case `c² < 4mk`; `None` otherwise.
    pub fn exact(&self, q0: f64, v0: f64, t: f64) -> Option<[f64; 2]> {
        let MassSpring { m, k } = self.spring;
        let w = (k / m).sqrt();
        let zeta = self.c / (2.0 * (m * k).sqrt());
        if zeta >= 1.0 {
            return None;
        }
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let a = zeta * w;
        let b = (v0 + a * q0) / wd;
        let (s, c) = (wd * t).sin_cos();
        let e = (-a * t).exp();
        let q = e * (q0 * c + b * s);
        let v = e * (-a * (q0 * c + b * s) + (-q0 * wd * s + b * wd * c));
        Some([q, v])
    }
}

impl HybridSystem for DampedSpring {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        Q_NAMES[i].into()
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "force".into()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.spring.flow(mode, t, x, u, dx);
        dx[1] -= self.c * x[1] / self.spring.m;
    }
}

impl Invariants for DampedSpring {
    fn energy(&self, mode: Mode, x: &[f64]) -> f64 {
        self.spring.energy(mode, x)
    }
}

/// The registry's entry for `mass-spring`.
pub(crate) const MASS_SPRING_INFO: ModelInfo = ModelInfo {
    name: "mass-spring",
    title: "mass-spring m q'' + k q = u (thesis eq. 1.5, 1.3.4)",
    params: MASS_SPRING_PARAMS,
    dof: Some(1),
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[(
        "mass-spring",
        include_str!("../../scenarios/mass-spring.toml"),
    )],
    build: |p, _| Ok(Box::new(MassSpring::from_params(p))),
    initial: |_, _| (0, vec![1.0, 0.0]),
    cycle: super::without_cycle,
    symmetry: Symmetries::oscillator(
        "m",
        10.0,
        Exactness::Exact,
        EnergySupport::Natural { posture: 1 },
    ),
};

/// The registry's entry for `damped-spring`.
pub(crate) const DAMPED_SPRING_INFO: ModelInfo = ModelInfo {
    name: "damped-spring",
    title: "damped spring m q'' + c q' + k q = u (thesis fig. 3.4)",
    params: DAMPED_SPRING_PARAMS,
    dof: Some(1),
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[(
        "damped-spring",
        include_str!("../../scenarios/damped-spring.toml"),
    )],
    build: |p, _| Ok(Box::new(DampedSpring::from_params(p))),
    initial: |_, _| (0, vec![1.0, 0.0]),
    cycle: super::without_cycle,
    symmetry: Symmetries {
        energy: Some(EnergySupport::Natural { posture: 1 }),
        ..Symmetries::NONE
    },
};

mechanical_model!(
    MassSpring,
    kind = |_m| ModelKind::MassSpring,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0]),
    {
        is_mechanical!();
    }
);
mechanical_model!(
    DampedSpring,
    kind = |_m| ModelKind::DampedSpring,
    draw = |_m, _, x, _| MassSpring::draw_at(x[0])
);
