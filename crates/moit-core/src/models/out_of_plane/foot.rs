//! Foot actuation (thesis 8.2.1, eq. 8.1): after each heel strike the velocities move a
//! share `r` of the way to the limit cycle's.
//!
//! ```text
//!   q̇ᶠ = (1 − r) q̇ + r q̇*          q̇* the velocities just after the strike on the cycle
//!   q̇ᶠ − q̇* = (1 − r)(q̇ − q̇*)       the distance to the cycle scaled by 1 − r
//! ```
//!
//! `q̇*` is the post-strike fixed point of the *same* walker (its group actions included),
//! found when the wrapper is built; the positions are not blended (the strike's geometry
//! fixes them) and a locked knee stays locked (`q̇3 = q̇2` on both sides of the blend).
//! Not physics: the blend is an impulsive change of velocity with no force behind it;
//! [`Model::foot_actuation_energy`] reports the energy it injects at each strike.

use super::limit::{self, LimitCycle};
use crate::Error;
use crate::analysis::CycleSpec;
use crate::hybrid::{HybridSystem, Jump, Mode, Termination};
use crate::models::{Model, ModelKind};
use crate::pose::Drawing;

/// A walker with foot actuation `r` (thesis eq. 8.1).
pub struct FootActuated {
    inner: Box<dyn Model>,
    spec: CycleSpec,
    r: f64,
    dof: usize,
    cycle: LimitCycle,
}

impl std::fmt::Debug for FootActuated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FootActuated({}, r = {})", self.inner.kind(), self.r)
    }
}

impl FootActuated {
    /// Wrap `inner` (a walker with a cycle, started at `(mode, x0)` to find it) with
    /// blend `r ∈ [0, 1]`. Errors name `params.foot_r`: out of range, no cycle spec, no
    /// velocity layout, or a cycle that was not found.
    pub fn new(inner: Box<dyn Model>, r: f64, mode: Mode, x0: &[f64]) -> Result<Self, Error> {
        let field = format!("params.{}", super::FOOT_R);
        if !(0.0..=1.0).contains(&r) {
            return Err(Error::OutOfRange {
                field,
                value: r,
                range: "[0, 1]".into(),
            });
        }
        let dof = inner.dof().ok_or_else(|| Error::Invalid {
            field: field.clone(),
            message: format!("'{}' has no velocities to blend", inner.kind()),
        })?;
        let cycle = limit::find(inner.as_ref(), mode, x0, super::FOOT_R)?;
        let spec = inner.cycle_spec().ok_or_else(|| Error::Invalid {
            field,
            message: format!("'{}' has no limit cycle", inner.kind()),
        })?;
        Ok(Self {
            inner,
            spec,
            r,
            dof,
            cycle,
        })
    }

    /// The blend `r`.
    pub fn ratio(&self) -> f64 {
        self.r
    }

    /// The cycle the blend aims at (of the unactuated walker, which is also the
    /// actuated one's: on it the blend is the identity).
    pub fn cycle(&self) -> &LimitCycle {
        &self.cycle
    }

    /// The target velocities `q̇*` after the heel strike from `(mode, guard)`.
    pub fn target(&self, mode: Mode, guard: usize) -> &[f64] {
        let x = self
            .cycle
            .strikes
            .iter()
            .find(|(m, g, _)| *m == mode && *g == guard)
            .map_or(&self.cycle.state, |(_, _, x)| x);
        &x[self.dof..2 * self.dof]
    }

    /// Eq. 8.1 on the velocities of `x` (a post-strike state from `(mode, guard)`).
    pub fn blend(&self, mode: Mode, guard: usize, x: &mut [f64]) {
        let target = self.target(mode, guard);
        let r = self.r;
        for (v, t) in x[self.dof..2 * self.dof].iter_mut().zip(target) {
            *v = (1.0 - r) * *v + r * t;
        }
    }

    fn strikes_heel(&self, mode: Mode, guard: usize) -> bool {
        limit::is_heel_strike(self.inner.as_ref(), &self.spec, mode, guard)
    }
}

impl HybridSystem for FootActuated {
    crate::hybrid::delegate_hybrid_methods!(|s| s.inner =>
        dim, input_dim, state_name, input_name, mode_count, mode_name, flow_constants,
        flow, flow_prepared, guards, guard);
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        let jump = self.inner.reset(mode, index, t, x, u, xp);
        if matches!(jump, Jump::To(_)) && self.strikes_heel(mode, index) {
            self.blend(mode, index, xp);
        }
        jump
    }
    fn check(&self, mode: Mode, t: f64, x: &[f64], u: &[f64]) -> Option<Termination> {
        self.inner.check(mode, t, x, u)
    }
}

impl Model for FootActuated {
    fn kind(&self) -> ModelKind {
        self.inner.kind()
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        self.inner.energy(mode, x)
    }
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing {
        self.inner.draw(mode, x, u)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.inner.check_state(mode, x)
    }
    fn dof(&self) -> Option<usize> {
        Some(self.dof)
    }
    fn mechanical(&self) -> Option<&dyn crate::hybrid::Mechanical> {
        self.inner.mechanical()
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        self.inner.cpg_output(x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.inner.phase_pairs()
    }
    fn terrain(&self) -> Option<&crate::terrain::Terrain> {
        self.inner.terrain()
    }
    fn cycle_spec(&self) -> Option<CycleSpec> {
        self.inner.cycle_spec()
    }
    fn pushed(&self, mode: Mode, x: &[f64], dv: &[f64]) -> Result<Vec<f64>, Error> {
        self.inner.pushed(mode, x, dv)
    }
    fn mode_at(&self, mode: Mode, x: &[f64]) -> Mode {
        self.inner.mode_at(mode, x)
    }
    fn complete_section(&self, x: &mut [f64]) {
        self.inner.complete_section(x)
    }
    fn as_stance(&self) -> Option<&crate::models::Stance> {
        self.inner.as_stance()
    }
    fn biped(&self) -> Option<&dyn crate::models::Biped> {
        self.inner.biped()
    }
    fn sway_angle(&self, mode: Mode, x: &[f64]) -> f64 {
        self.inner.sway_angle(mode, x)
    }
    fn foot_actuation_energy(
        &self,
        mode_before: Mode,
        guard: usize,
        x_before: &[f64],
        x_after: &[f64],
    ) -> Option<f64> {
        if !self.strikes_heel(mode_before, guard) {
            return None;
        }
        let (m, plain) = limit::plain_reset(self.inner.as_ref(), mode_before, guard, x_before)?;
        Some(self.inner.energy(m, x_after)? - self.inner.energy(m, &plain)?)
    }
}
