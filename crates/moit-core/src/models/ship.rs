//! The floating ship (thesis eq. 1.4, section 1.3.3, figs. 1.2–1.6).
//!
//! ```text
//!   J q̈ + d q̇ = τ_g(q) + τ_b(q) + τ_u
//!   τ_g + τ_b = -W · GM · sin q        (righting moment of a hull with metacentric height GM)
//!   E = ½ J q̇² + W · GM · (1 - cos q);  dE/dt = -d q̇² + q̇ τ_u
//! ```
//!
//! `q` is the heel (sway) angle, `W` the weight (= buoyancy), `GM` the metacentric
//! height: the distance from the centre of gravity up to the metacentre. The thesis's
//! "qualitative structure design criterion" (buoyancy acting above gravity) is `GM > 0`;
//! then the upright posture `q = 0` is the attractor and the capsized posture `q = π` the
//! repeller (a saddle of the linearisation), and with `d > 0` every flow that does not
//! start on the repeller's stable manifold ends at the attractor (mod 2π).
//! The sin-law righting moment is the small-hull "wall-sided" approximation (e.g. Rawson
//! & Tupper, *Basic Ship Theory*, ch. 4); any odd, 2π-periodic moment with one zero in
//! (0, 2π) has the same topology, which is the thesis's point.

use std::borrow::Cow;

use crate::hybrid::{HybridSystem, Invariants, Mode};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};

use super::{EnergySupport, Exactness, Ground, ModelInfo, ModelKind, Motion, Symmetries};

/// Parameter table of [`Ship`].
pub const SHIP_PARAMS: &[ParamSpec] = &[
    ParamSpec::new("J", "kg m^2", 1.0, 1e-3, 1e6, "roll inertia"),
    ParamSpec::new("d", "N m s/rad", 0.5, 0.0, 1e6, "roll damping"),
    ParamSpec::new("W", "N", 10.0, 1e-3, 1e7, "weight (equal to the buoyancy)"),
    ParamSpec::new(
        "GM",
        "m",
        0.1,
        -10.0,
        10.0,
        "metacentric height (> 0: upright is stable)",
    ),
];

/// `J q̈ + d q̇ = -W GM sin q + u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ship {
    /// Roll inertia.
    pub j: f64,
    /// Roll damping.
    pub d: f64,
    /// Weight.
    pub w: f64,
    /// Metacentric height.
    pub gm: f64,
}

impl Ship {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            j: p.get("J"),
            d: p.get("d"),
            w: p.get("W"),
            gm: p.get("GM"),
        }
    }
    /// The two equilibrium postures `(attractor, repeller)` in `[0, 2π)`.
    pub fn equilibria(&self) -> (f64, f64) {
        if self.gm > 0.0 {
            (0.0, std::f64::consts::PI)
        } else {
            (std::f64::consts::PI, 0.0)
        }
    }
    pub(crate) fn draw_at(q: f64) -> Drawing {
        let mut d = Drawing::default();
        d.line(v2(-3.0, 0.0), v2(3.0, 0.0), Role::Ground);
        // A hull taller than wide, rotating about its centre of gravity at the waterline.
        let (s, c) = q.sin_cos();
        let rot = |x: f64, y: f64| v2(c * x + s * y, -s * x + c * y);
        let corners = [(-0.5, -1.0), (0.5, -1.0), (0.5, 1.0), (-0.5, 1.0)];
        for i in 0..4 {
            let (a, b) = (corners[i], corners[(i + 1) % 4]);
            d.line(rot(a.0, a.1), rot(b.0, b.1), Role::Body);
        }
        d.line(rot(0.0, 1.0), rot(0.0, 1.8), Role::Accent); // mast
        d.disc(rot(0.0, -0.3), 0.08, Role::Accent); // centre of gravity
        d
    }
}

impl HybridSystem for Ship {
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
        "torque".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let tau = u.first().copied().unwrap_or(0.0);
        dx[0] = x[1];
        dx[1] = (tau - self.d * x[1] - self.w * self.gm * x[0].sin()) / self.j;
    }
}

impl Invariants for Ship {
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * self.j * x[1] * x[1] + self.w * self.gm * (1.0 - x[0].cos())
    }
}

impl crate::hybrid::Mechanical for Ship {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.w * self.gm * (1.0 - q[0].cos())
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[0] = self.w * self.gm * q[0].sin();
    }
    fn force_input(&self, _k: usize) -> Option<usize> {
        Some(0)
    }
}

/// The registry's entry for `ship`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "ship",
    title: "floating ship J q'' + d q' = -W GM sin q (thesis eq. 1.4, 1.3.3)",
    params: SHIP_PARAMS,
    dof: Some(1),
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[("ship", include_str!("../../scenarios/ship.toml"))],
    build: |p, _| Ok(Box::new(Ship::from_params(p))),
    initial: |_, _| (0, vec![2.5, 0.0]),
    cycle: super::without_cycle,
    symmetry: Symmetries::oscillator(
        "rad",
        1.0,
        Exactness::ExactWhenZero {
            key: "d",
            doc: "speed action eps (thesis 4.2 eq. 4.10): t -> t/eps, q' -> eps q', torque \
                  u = (1 - eps^2) grad V; exact only for d = 0: the roll damping is linear in q'",
        },
        EnergySupport::Controlled { posture: 1 },
    ),
};

mechanical_model!(
    Ship,
    kind = |_m| ModelKind::Ship,
    draw = |_m, _, x, _| Ship::draw_at(x[0]),
    {
        is_mechanical!();
    }
);
