//! Two planar flows with several attractors, the reference problems of cell mapping
//! (thesis 5.2.1 figs 5.3-5.4; SPEC-CH5-7-8 AC-MG-1 and AC-MG-3). Neither is mechanical:
//! they are phase portraits, drawn as a point in the plane.
//!
//! ```text
//!   four-basins   x' = a x - x³,  y' = a y - y³
//!                 four stable nodes (±√a, ±√a), saddles on the axes, a source at 0;
//!                 the basins are the open quadrants (the axes are invariant)
//!   ring-cycle    r' = r (mu + k3 r² - k5 r⁴),  θ' = omega   (polar normal form; keys mu, k3, k5)
//!                 defaults mu = -0.5, k3 = 2, k5 = 1: a stable focus at 0, an unstable
//!                 cycle at r_u² = 1 - √0.5 (r_u = 0.5412), a stable cycle at
//!                 r_s² = 1 + √0.5 (r_s = 1.3066): a "stance and walk" in one portrait
//! ```
//! In Cartesian form `x' = x g(r²) - omega y`, `y' = y g(r²) + omega x`, with
//! `g(s) = mu + c3 s - c5 s²`.

use std::borrow::Cow;

use crate::hybrid::{HybridSystem, Mode};
use crate::params::ParamSpec;
use crate::pose::{Drawing, Role, v2};

use super::{Ground, ModelInfo, ModelKind, Motion, Symmetries};

/// Parameter table of [`FourBasins`].
pub const FOUR_BASINS_PARAMS: &[ParamSpec] = &[ParamSpec::new(
    "a",
    "1/s",
    1.0,
    0.01,
    10.0,
    "linear growth rate: the attractors sit at (±√a, ±√a)",
)];

/// `x' = a x - x³, y' = a y - y³`: four basins, the quadrants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBasins {
    /// Linear growth rate.
    pub a: f64,
}

impl HybridSystem for FourBasins {
    fn dim(&self) -> usize {
        2
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["x", "y"][i].into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = self.a * x[0] - x[0].powi(3);
        dx[1] = self.a * x[1] - x[1].powi(3);
    }
}

/// Parameter table of [`RingCycle`].
pub const RING_CYCLE_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "mu",
        "1/s",
        -0.5,
        -2.0,
        2.0,
        "linear radial rate (< 0: the origin is stable)",
    ),
    ParamSpec::new("k3", "1/s", 2.0, 0.0, 10.0, "cubic radial rate"),
    ParamSpec::new(
        "k5",
        "1/s",
        1.0,
        0.01,
        10.0,
        "quintic radial rate (> 0: bounded)",
    ),
    ParamSpec::new("omega", "rad/s", 1.0, -10.0, 10.0, "angular rate"),
];

/// The polar normal form `r' = r (mu + c3 r² - c5 r⁴)`, `θ' = omega`, in Cartesian form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingCycle {
    /// Linear radial rate.
    pub mu: f64,
    /// Cubic radial rate.
    pub c3: f64,
    /// Quintic radial rate.
    pub c5: f64,
    /// Angular rate.
    pub omega: f64,
}

impl RingCycle {
    /// The radii of the cycles (`r² = (c3 ± √(c3² + 4 mu c5)) / 2 c5`): unstable, stable.
    pub fn radii(&self) -> Option<(f64, f64)> {
        let disc = self.c3 * self.c3 + 4.0 * self.mu * self.c5;
        if disc < 0.0 {
            return None;
        }
        let lo = (self.c3 - disc.sqrt()) / (2.0 * self.c5);
        let hi = (self.c3 + disc.sqrt()) / (2.0 * self.c5);
        (lo > 0.0).then(|| (lo.sqrt(), hi.sqrt()))
    }
}

impl HybridSystem for RingCycle {
    fn dim(&self) -> usize {
        2
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["x", "y"][i].into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        let s = x[0] * x[0] + x[1] * x[1];
        let g = self.mu + self.c3 * s - self.c5 * s * s;
        dx[0] = x[0] * g - self.omega * x[1];
        dx[1] = x[1] * g + self.omega * x[0];
    }
}

/// A point in the plane with its axes.
fn draw_point(x: &[f64]) -> Drawing {
    let mut d = Drawing::default();
    d.line(v2(-2.0, 0.0), v2(2.0, 0.0), Role::Ground);
    d.line(v2(0.0, -2.0), v2(0.0, 2.0), Role::Ground);
    d.disc(v2(x[0], x[1]), 0.08, Role::Body);
    d
}

/// The registry's entry for `four-basins`.
pub(crate) const FOUR_BASINS_INFO: ModelInfo = ModelInfo {
    name: "four-basins",
    title: "four basins x' = x - x^3, y' = y - y^3 (thesis fig 5.3 analog)",
    params: FOUR_BASINS_PARAMS,
    dof: None,
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[(
        "four-basins",
        include_str!("../../scenarios/four-basins.toml"),
    )],
    build: |p, _| Ok(Box::new(FourBasins { a: p.get("a") })),
    initial: |_, _| (0, vec![0.3, -0.2]),
    cycle: super::without_cycle,
    // The flow is autonomous: a time shift is exact (and the only action: neither is
    // mechanical, so the speed and energy actions have no potential to act through).
    symmetry: Symmetries {
        time_shift: true,
        ..Symmetries::NONE
    },
};

/// The registry's entry for `ring-cycle`.
pub(crate) const RING_CYCLE_INFO: ModelInfo = ModelInfo {
    name: "ring-cycle",
    title: "a stable focus inside a stable limit cycle (polar normal form)",
    params: RING_CYCLE_PARAMS,
    dof: None,
    motion: Motion::Oscillate,
    ground: Ground::None,
    scenarios: &[(
        "ring-cycle",
        include_str!("../../scenarios/ring-cycle.toml"),
    )],
    build: |p, _| {
        Ok(Box::new(RingCycle {
            mu: p.get("mu"),
            c3: p.get("k3"),
            c5: p.get("k5"),
            omega: p.get("omega"),
        }))
    },
    initial: |_, _| (0, vec![0.6, 0.0]),
    cycle: super::without_cycle,
    // The flow is autonomous: a time shift is exact (and the only action: neither is
    // mechanical, so the speed and energy actions have no potential to act through).
    symmetry: Symmetries {
        time_shift: true,
        ..Symmetries::NONE
    },
};

impl super::Model for FourBasins {
    fn kind(&self) -> ModelKind {
        ModelKind::FourBasins
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        draw_point(x)
    }
}

impl super::Model for RingCycle {
    fn kind(&self) -> ModelKind {
        ModelKind::RingCycle
    }
    fn draw(&self, _mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        draw_point(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ring_radii_are_the_closed_form() {
        let r = RingCycle {
            mu: -0.5,
            c3: 2.0,
            c5: 1.0,
            omega: 1.0,
        };
        let (u, s) = r.radii().unwrap();
        assert!((u - (1.0 - 0.5f64.sqrt()).sqrt()).abs() < 1e-12);
        assert!((s - (1.0 + 0.5f64.sqrt()).sqrt()).abs() < 1e-12);
    }
}
