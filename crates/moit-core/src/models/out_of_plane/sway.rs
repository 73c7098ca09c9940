//! Lateral sway (thesis 8.2.2, eq. 8.2): the sagittal plane tilted by `α` about the walking
//! direction, gravity in it `g cos α`.
//!
//! ```text
//!   M q̈ + C q̇ + cos α N(q) = 0            eq. 8.2, N' = cos α N
//!   realised as the force  u_sway = (1 − cos α) N(q)   on  M q̈ + C q̇ + N = u
//!   = the speed action u = (1 − ε²) N with ε² = cos α   (the thesis prints ε² − 1 = cos α)
//!   compensation  u_comp = (cos α − 1) N(q)              exact for any α(t): N is linear in g
//!
//!   constant   α
//!   sine       β = α0 sin(π τ / T)       τ the time since the heel strike, T the step period
//!   pd         β̈ = (g/h) sin β − k_p (β − α0) − k_d β̇    coronal inverted pendulum (Kuo 1999:
//!                                                       unstable by itself), k_p > g/h
//!   α = σ β    β the sway towards the stance side, σ = ±1 the stance side (+1 left),
//!              flipped at every heel strike with β, β̇ (α stays continuous)
//!   clearance  the heel-strike guard sees the swing foot's 3-D height h cos β + w sin β
//!              (w the hip half-width; leaning towards the stance side lifts the swing foot):
//!              the strike fires on the lower of it and the sagittal height h, the early
//!              heel collision of fig. 8.8
//! ```
//!
//! The appended states: `sway_side` σ (with clearance, or in the sine and PD modes),
//! `sway_clock` τ (sine), `sway`, `sway_dot` β, β̇ (PD).

use super::limit;
use crate::Error;
use crate::analysis::CycleSpec;
use crate::compose::with_scratch;
use crate::hybrid::{FlowConstants, HybridSystem, Jump, Mode, Termination};
use crate::models::{Model, ModelKind};
use crate::pose::Drawing;
use std::borrow::Cow;

/// How the sway angle moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SwayMotion {
    /// A constant tilt `α` (rad).
    Constant(f64),
    /// `β = α0 sin(π τ / T)`, one sway cycle per two steps of period `T`.
    Sine {
        /// Amplitude (rad).
        alpha0: f64,
        /// The step period `T` (s).
        step_period: f64,
    },
    /// The PD-stabilised coronal pendulum tracking `α0` towards the stance side.
    Pd {
        /// Reference lean (rad).
        alpha0: f64,
        /// Stiffness `k_p` (1/s²).
        kp: f64,
        /// Damping `k_d` (1/s).
        kd: f64,
        /// `g / h` (1/s²), h the leg length.
        g_over_h: f64,
    },
}

impl SwayMotion {
    /// The appended states' initial values (σ last: the left leg in stance).
    pub fn extras(&self, clearance: bool) -> Vec<f64> {
        match self {
            SwayMotion::Constant(_) if clearance => vec![1.0],
            SwayMotion::Constant(_) => vec![],
            SwayMotion::Sine { .. } => vec![0.0, 1.0],
            SwayMotion::Pd { .. } => vec![0.0, 0.0, 1.0],
        }
    }
}

/// A walker on a plane tilted by the sway angle (thesis eq. 8.2).
pub struct Swayed {
    inner: Box<dyn Model>,
    n: usize,
    dof: usize,
    motion: SwayMotion,
    compensate: bool,
    clearance: Option<f64>,
    extras: usize,
}

impl std::fmt::Debug for Swayed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Swayed({}, {:?})", self.inner.kind(), self.motion)
    }
}

fn invalid(key: &str, message: String) -> Error {
    Error::Invalid {
        field: format!("params.{key}"),
        message,
    }
}

impl Swayed {
    /// Sway `inner` (a mechanical walker whose every coordinate takes a force); with
    /// `compensate` the speed action `u = (cos α − 1) N` cancels it; `clearance` the hip
    /// half-width `w` of the 3-D strike guard. Errors name the parameter.
    pub fn new(
        inner: Box<dyn Model>,
        motion: SwayMotion,
        compensate: bool,
        clearance: Option<f64>,
    ) -> Result<Self, Error> {
        let name = inner.kind().name();
        let dof = inner
            .dof()
            .ok_or_else(|| invalid(super::SWAY, format!("'{name}' has no coordinates to sway")))?;
        let mech = inner.mechanical().ok_or_else(|| {
            invalid(
                super::SWAY,
                format!("'{name}' has no potential N(q) to scale by cos(sway)"),
            )
        })?;
        if (0..dof).any(|k| mech.force_input(k).is_none()) {
            return Err(invalid(
                super::SWAY,
                format!("'{name}' takes no force on every coordinate"),
            ));
        }
        let amplitude = match motion {
            SwayMotion::Constant(a) => a,
            SwayMotion::Sine { alpha0, .. } | SwayMotion::Pd { alpha0, .. } => alpha0,
        };
        if amplitude.is_nan() || amplitude.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::OutOfRange {
                field: format!("params.{}", super::SWAY),
                value: amplitude,
                range: "(-pi/2, pi/2) rad (the table allows [-1.5, 1.5])".into(),
            });
        }
        if let SwayMotion::Pd {
            kp, kd, g_over_h, ..
        } = motion
        {
            if kp.is_nan() || kp <= g_over_h {
                return Err(Error::OutOfRange {
                    field: format!("params.{}", super::SWAY_KP),
                    value: kp,
                    range: format!(
                        "(g/h, inf) = ({g_over_h:.4}, inf) 1/s^2: k_p <= g/h leaves the coronal pendulum unstable"
                    ),
                });
            }
            if kd.is_nan() || kd < 0.0 {
                return Err(Error::OutOfRange {
                    field: format!("params.{}", super::SWAY_KD),
                    value: kd,
                    range: "[0, inf) 1/s".into(),
                });
            }
        }
        if clearance.is_some() && inner.biped().is_none() {
            return Err(invalid(
                super::SWAY_CLEARANCE,
                format!("'{name}' reports no feet (Biped) for the 3-D clearance"),
            ));
        }
        let n = inner.dim();
        let extras = motion.extras(clearance.is_some()).len();
        Ok(Self {
            inner,
            n,
            dof,
            motion,
            compensate,
            clearance,
            extras,
        })
    }

    /// The sway's motion.
    pub fn motion(&self) -> SwayMotion {
        self.motion
    }

    fn side(&self, x: &[f64]) -> f64 {
        if self.extras == 0 {
            1.0
        } else {
            x[self.n + self.extras - 1]
        }
    }

    /// The sway towards the stance side `β` at `x`.
    pub fn lean(&self, x: &[f64]) -> f64 {
        match self.motion {
            SwayMotion::Constant(a) => self.side(x) * a,
            SwayMotion::Sine {
                alpha0,
                step_period,
            } => alpha0 * (std::f64::consts::PI * x[self.n] / step_period).sin(),
            SwayMotion::Pd { .. } => x[self.n],
        }
    }

    /// The world sway angle `α` (positive towards the left).
    pub fn alpha(&self, x: &[f64]) -> f64 {
        match self.motion {
            SwayMotion::Constant(a) => a,
            _ => self.side(x) * self.lean(x),
        }
    }

    /// `f` of the inputs with the sway's force (and its compensation) added.
    fn with_inputs<R>(&self, mode: Mode, x: &[f64], u: &[f64], f: impl FnOnce(&[f64]) -> R) -> R {
        let m = self.inner.input_dim();
        with_scratch(m, |v| {
            let given = m.min(u.len());
            v[..given].copy_from_slice(&u[..given]);
            if let Some(mech) = self.inner.mechanical() {
                let c = self.lean(x).cos();
                with_scratch(self.dof, |grad| {
                    mech.potential_gradient(mode, &x[..self.dof], grad);
                    for (k, gk) in grad.iter().enumerate() {
                        if let Some(i) = mech.force_input(k) {
                            v[i] += (1.0 - c) * gk;
                            if self.compensate {
                                v[i] += (c - 1.0) * gk;
                            }
                        }
                    }
                });
            }
            f(v)
        })
    }

    fn is_heel_strike(&self, mode: Mode, guard: usize) -> bool {
        self.inner
            .biped()
            .is_some_and(|b| b.is_heel_strike(mode, guard))
            || self
                .inner
                .cycle_spec()
                .is_some_and(|s| limit::is_heel_strike(self.inner.as_ref(), &s, mode, guard))
    }

    /// The clearance guard: the lower of the sagittal and the 3-D swing-foot heights, or
    /// the foot behind the stance foot.
    fn clearance_guard(&self, w: f64, mode: Mode, x: &[f64]) -> Option<f64> {
        let s = self.inner.biped()?.support(mode, &x[..self.n]);
        let (sg, cg) = s.slope.sin_cos();
        let d = (
            s.swing_foot.0 - s.stance_foot.0,
            s.swing_foot.1 - s.stance_foot.1,
        );
        let along = d.0 * cg - d.1 * sg;
        let h = d.0 * sg + d.1 * cg;
        let (sb, cb) = self.lean(x).sin_cos();
        Some(h.min(h * cb + w * sb).max(-along))
    }
}

impl HybridSystem for Swayed {
    crate::hybrid::delegate_hybrid_methods!(|s| s.inner =>
        input_dim, input_name, mode_count, mode_name, flow_constants, guards);
    fn dim(&self) -> usize {
        self.n + self.extras
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        if i < self.n {
            return self.inner.state_name(i);
        }
        let names: &[&'static str] = match self.motion {
            SwayMotion::Constant(_) => &["sway_side"],
            SwayMotion::Sine { .. } => &["sway_clock", "sway_side"],
            SwayMotion::Pd { .. } => &["sway", "sway_dot", "sway_side"],
        };
        names.get(i - self.n).copied().unwrap_or("?").into()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let k = self.inner.flow_constants(mode);
        self.flow_prepared(mode, &k, t, x, u, dx)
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
        let n = self.n;
        self.with_inputs(mode, x, u, |v| {
            self.inner
                .flow_prepared(mode, k, t, &x[..n], v, &mut dx[..n])
        });
        dx[n..].fill(0.0);
        match self.motion {
            SwayMotion::Constant(_) => {}
            SwayMotion::Sine { .. } => dx[n] = 1.0,
            SwayMotion::Pd {
                alpha0,
                kp,
                kd,
                g_over_h,
            } => {
                dx[n] = x[n + 1];
                dx[n + 1] = g_over_h * x[n].sin() - kp * (x[n] - alpha0) - kd * x[n + 1];
            }
        }
    }
    fn guard(&self, mode: Mode, index: usize, t: f64, x: &[f64], u: &[f64]) -> f64 {
        if let Some(w) = self.clearance
            && self.is_heel_strike(mode, index)
            && let Some(g) = self.clearance_guard(w, mode, x)
        {
            return g;
        }
        self.inner.guard(mode, index, t, &x[..self.n], u)
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        let n = self.n;
        xp[n..].copy_from_slice(&x[n..]);
        let jump = self.inner.reset(mode, index, t, &x[..n], u, &mut xp[..n]);
        if matches!(jump, Jump::To(_)) && self.is_heel_strike(mode, index) && self.extras > 0 {
            // The other foot stands: σ flips, and the lean towards it with it.
            let last = n + self.extras - 1;
            xp[last] = -x[last];
            match self.motion {
                SwayMotion::Constant(_) => {}
                SwayMotion::Sine { .. } => xp[n] = 0.0,
                SwayMotion::Pd { .. } => {
                    xp[n] = -x[n];
                    xp[n + 1] = -x[n + 1];
                }
            }
        }
        jump
    }
    fn check(&self, mode: Mode, t: f64, x: &[f64], u: &[f64]) -> Option<Termination> {
        if self.lean(x).abs() >= std::f64::consts::FRAC_PI_2 {
            return Some(Termination::fall("the sway passed horizontal"));
        }
        self.inner.check(mode, t, &x[..self.n], u)
    }
}

impl Model for Swayed {
    fn kind(&self) -> ModelKind {
        self.inner.kind()
    }
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        let e = self.inner.energy(mode, &x[..self.n])?;
        if self.compensate {
            return Some(e);
        }
        let v = self.inner.mechanical()?.potential(mode, &x[..self.dof]);
        Some(e - (1.0 - self.lean(x).cos()) * v)
    }
    fn draw(&self, mode: Mode, x: &[f64], u: &[f64]) -> Drawing {
        self.inner.draw(mode, &x[..self.n], u)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        if x.len() != self.dim() {
            return Err(Error::Dimension {
                field: "initial".into(),
                expected: self.dim(),
                got: x.len(),
            });
        }
        self.inner.check_state(mode, &x[..self.n])
    }
    fn dof(&self) -> Option<usize> {
        Some(self.dof)
    }
    fn mechanical(&self) -> Option<&dyn crate::hybrid::Mechanical> {
        self.inner.mechanical()
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        self.inner.cpg_output(&x[..self.n])
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.inner.phase_pairs()
    }
    fn terrain(&self) -> Option<&crate::terrain::Terrain> {
        self.inner.terrain()
    }
    fn cycle_spec(&self) -> Option<CycleSpec> {
        let mut spec = self.inner.cycle_spec()?;
        if let SwayMotion::Pd { .. } = self.motion {
            spec.free.extend([self.n, self.n + 1]);
        }
        Some(spec)
    }
    fn pushed(&self, mode: Mode, x: &[f64], dv: &[f64]) -> Result<Vec<f64>, Error> {
        let mut y = self.inner.pushed(mode, &x[..self.n], dv)?;
        y.extend_from_slice(&x[self.n..]);
        Ok(y)
    }
    fn mode_at(&self, mode: Mode, x: &[f64]) -> Mode {
        self.inner.mode_at(mode, &x[..self.n])
    }
    fn complete_section(&self, x: &mut [f64]) {
        self.inner.complete_section(&mut x[..self.n])
    }
    fn biped(&self) -> Option<&dyn crate::models::Biped> {
        // The transitions build post-strike states of the inner layout.
        if self.extras == 0 {
            self.inner.biped()
        } else {
            None
        }
    }
    fn sway_angle(&self, _mode: Mode, x: &[f64]) -> f64 {
        self.alpha(x)
    }
    fn foot_actuation_energy(
        &self,
        mode_before: Mode,
        guard: usize,
        x_before: &[f64],
        x_after: &[f64],
    ) -> Option<f64> {
        self.inner.foot_actuation_energy(
            mode_before,
            guard,
            &x_before[..self.n],
            &x_after[..self.n],
        )
    }
}
