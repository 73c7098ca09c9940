//! Lie-group actions on mechanical systems and their controlled symmetries (thesis 4.1,
//! 4.2, eq. 4.7–4.11).
//!
//! The four actions of the thesis are elements of one affine group acting on `(t, q, q̇)`:
//!
//! ```text
//!   g = (a, b, s, τ):   q ↦ a q + b,   t ↦ t / s + τ,   q̇ ↦ a s q̇
//!   lift Tg:            (q̇, q̈) ↦ (a s q̇, a s² q̈)
//!   composition:        (a2,b2,s2,τ2)∘(a1,b1,s1,τ1) = (a2 a1, a2 b1 + b2, s1 s2, τ1/s2 + τ2)
//!   inverse:            (a,b,s,τ)⁻¹ = (1/a, -b/a, 1/s, -s τ)
//!
//!   offset ε          (1, ε, 1, 0)        q ↦ q + ε                        (4.7, 4.8)
//!   time scaling ε    (1, 0, ε, 0)        t ↦ t/ε, q̇ ↦ ε q̇  (ε× faster)
//!   energy scaling ε  (f(ε), 0, ε/f(ε), 0)  q ↦ f(ε) q, q̇ ↦ ε q̇, E ↦ ε² E  (4.11)
//!                     f(ε) = ε for a quadratic potential, ε² for a linear one (gravity)
//!   time offset ε     (1, 0, 1, ε)        t ↦ t + ε
//! ```
//!
//! **Controlled symmetry by potential shaping** (4.2). For `M q̈ + ∇V(q) = u` with constant
//! `M`, the trajectory `q̃(t̃) = a q(t) + b`, `t̃ = t/s`, solves the controlled system
//! `M q̃'' + ∇V(q̃) = u` exactly when
//!
//! ```text
//!   u(q) = ∇V(q) - a s² ∇V((q - b) / a)
//! ```
//!
//! which gives the thesis's closed forms: offset `u = ∇V(q) - ∇V(q - ε)` (4.9; the thesis
//! prints `∇V(q) - ∇V(q̃)` with `q̃ = q + ε`, which shifts by `-ε`: here an offset of `ε`
//! moves the portrait by `+ε`, so for the mass–spring `u = ε` as in the thesis's example),
//! time scaling `u = (1 - ε²) ∇V(q)` (4.10), and energy scaling `u = 0` wherever `V` is
//! homogeneous of the matching degree (a symmetry of the conservative field). Time scaling
//! stays exact for Lagrangian systems with configuration-dependent `M(q)` and Coriolis
//! terms (they are quadratic in `q̇`); offsets and posture scaling are exact only when
//! `M` does not depend on the shifted coordinates. A time offset is a time scaling applied
//! for a while and then undone ([`time_offset_schedule`]).

use crate::Error;
use crate::compose::with_scratch;
use crate::hybrid::{HybridSystem, Mode, delegate_hybrid_methods};
use crate::sim::{SimOptions, Simulation, Trace};

/// Re-exported from [`crate::hybrid`], where it lives beside [`crate::hybrid::Invariants`].
pub use crate::hybrid::Mechanical;

/// An element of the affine symmetry group: `q ↦ a q + b`, `t ↦ t/s + τ`, `q̇ ↦ a s q̇`.
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// Posture scale `a` (non-zero).
    pub scale: f64,
    /// Offset `b`, one entry per coordinate.
    pub offset: Vec<f64>,
    /// Time scale `s` (> 0): the transformed motion runs `s` times faster.
    pub time_scale: f64,
    /// Time shift `τ`.
    pub time_shift: f64,
}

impl Action {
    /// The identity on `dof` coordinates.
    pub fn identity(dof: usize) -> Self {
        Self {
            scale: 1.0,
            offset: vec![0.0; dof],
            time_scale: 1.0,
            time_shift: 0.0,
        }
    }
    /// Offset every coordinate by the entries of `eps`.
    pub fn offset(eps: &[f64]) -> Self {
        Self {
            offset: eps.to_vec(),
            ..Self::identity(eps.len())
        }
    }
    /// Time scaling by `eps` (speed ×eps).
    pub fn time_scaling(dof: usize, eps: f64) -> Self {
        Self {
            time_scale: eps,
            ..Self::identity(dof)
        }
    }
    /// Energy scaling `E ↦ ε² E` with posture factor `f = f(ε)`: `q ↦ f q`, `q̇ ↦ ε q̇`.
    pub fn energy_scaling(dof: usize, eps: f64, f: f64) -> Self {
        Self {
            scale: f,
            time_scale: eps / f,
            ..Self::identity(dof)
        }
    }
    /// Time offset by `eps` seconds.
    pub fn time_offset(dof: usize, eps: f64) -> Self {
        Self {
            time_shift: eps,
            ..Self::identity(dof)
        }
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.offset.len()
    }

    /// Check the parameters; errors name the field.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.scale.is_finite() && self.scale != 0.0) {
            return Err(Error::OutOfRange {
                field: "action.scale".into(),
                value: self.scale,
                range: "finite and non-zero".into(),
            });
        }
        if !(self.time_scale.is_finite() && self.time_scale > 0.0) {
            return Err(Error::OutOfRange {
                field: "action.time_scale".into(),
                value: self.time_scale,
                range: "(0, inf)".into(),
            });
        }
        if let Some(v) = self.offset.iter().find(|v| !v.is_finite()) {
            return Err(Error::OutOfRange {
                field: "action.offset".into(),
                value: *v,
                range: "finite".into(),
            });
        }
        if !self.time_shift.is_finite() {
            return Err(Error::NotFinite {
                field: "action.time_shift".into(),
            });
        }
        Ok(())
    }

    /// `self ∘ other`: apply `other` first, then `self`.
    pub fn compose(&self, other: &Action) -> Action {
        Action {
            scale: self.scale * other.scale,
            offset: self
                .offset
                .iter()
                .zip(&other.offset)
                .map(|(b2, b1)| self.scale * b1 + b2)
                .collect(),
            time_scale: self.time_scale * other.time_scale,
            time_shift: other.time_shift / self.time_scale + self.time_shift,
        }
    }

    /// The inverse action.
    pub fn inverse(&self) -> Action {
        Action {
            scale: 1.0 / self.scale,
            offset: self.offset.iter().map(|b| -b / self.scale).collect(),
            time_scale: 1.0 / self.time_scale,
            time_shift: -self.time_shift * self.time_scale,
        }
    }

    /// The state map `g(x)` on `x = [q, q̇, extras…]` (extras are unchanged).
    pub fn apply_state(&self, x: &[f64], out: &mut [f64]) {
        let n = self.dof();
        out.copy_from_slice(x);
        for k in 0..n {
            out[k] = self.scale * x[k] + self.offset[k];
            out[n + k] = self.scale * self.time_scale * x[n + k];
        }
    }

    /// The time map `t ↦ t/s + τ`.
    pub fn apply_time(&self, t: f64) -> f64 {
        t / self.time_scale + self.time_shift
    }

    /// The lift `Tg` on a tangent vector `[q̇, q̈, …]`.
    pub fn lift(&self, dx: &[f64], out: &mut [f64]) {
        let n = self.dof();
        out.copy_from_slice(dx);
        let (a, s) = (self.scale, self.time_scale);
        for k in 0..n {
            out[k] = a * s * dx[k];
            out[n + k] = a * s * s * dx[n + k];
        }
    }

    /// The potential-shaping control `u(q) = ∇V(q) - a s² ∇V((q - b)/a)` that makes this
    /// action a symmetry of `system` (for constant `M`; exact for time scaling).
    pub fn symmetry_control<S: Mechanical + ?Sized>(
        &self,
        system: &S,
        mode: Mode,
        q: &[f64],
        out: &mut [f64],
    ) {
        let n = self.dof();
        if self.scale == 1.0 && self.offset.iter().all(|b| *b == 0.0) {
            // Pure time scaling: `u = (1 - s²) ∇V(q)` (eq. 4.10), one gradient instead of
            // two; a walker's gravity is trigonometric, and this runs in every flow,
            // guard and reset evaluation.
            system.potential_gradient(mode, q, out);
            let factor = 1.0 - self.time_scale * self.time_scale;
            for o in &mut out[..n] {
                *o *= factor;
            }
            return;
        }
        system.potential_gradient(mode, q, out);
        let factor = self.scale * self.time_scale * self.time_scale;
        with_scratch(n, |back| {
            for k in 0..n {
                back[k] = (q[k] - self.offset[k]) / self.scale;
            }
            with_scratch(n, |grad_back| {
                system.potential_gradient(mode, back, grad_back);
                for k in 0..n {
                    out[k] -= factor * grad_back[k];
                }
            })
        });
    }
}

/// How long to apply time scaling `eps` (≠ 1) so that the phase advances by `shift`
/// seconds of the original motion before it is undone: `T = shift / (eps - 1)`.
pub fn time_offset_schedule(shift: f64, eps: f64) -> Result<f64, Error> {
    let d = eps - 1.0;
    let t = shift / d;
    if !(t.is_finite() && t >= 0.0) {
        return Err(Error::Invalid {
            field: "time offset".into(),
            message: format!(
                "shift {shift} s needs a time scale with the same sign as the shift (> 1 to advance, < 1 to delay); got {eps}"
            ),
        });
    }
    Ok(t)
}

/// A mechanical system under the controlled symmetry of an [`Action`]: its flow gets the
/// potential-shaping torque `u(q)` added to its force inputs. Guards and resets are the
/// plant's, so the result is conjugate to the plant when they are equivariant (a ball's
/// ground under energy scaling, a wheel's strike angles under time scaling).
#[derive(Debug, Clone)]
pub struct Symmetric<S> {
    /// The plant.
    pub plant: S,
    /// The action realised.
    pub action: Action,
}

impl<S: Mechanical> Symmetric<S> {
    /// Wrap `plant`; the action must have one offset per coordinate. Coordinates without
    /// a force input get no control, which is right where the action is a natural
    /// symmetry (energy scaling of a ball in gravity) and an approximation elsewhere.
    pub fn new(plant: S, action: Action) -> Result<Self, Error> {
        action.validate()?;
        if action.dof() != plant.dof() {
            return Err(Error::Dimension {
                field: "action.offset".into(),
                expected: plant.dof(),
                got: action.dof(),
            });
        }
        Ok(Self { plant, action })
    }

    /// The plant, the state and its input (`u_ext` plus the symmetry control), for
    /// [`delegate_hybrid_methods`]'s `via`.
    fn with_u<R>(
        &self,
        mode: Mode,
        _t: f64,
        x: &[f64],
        u_ext: &[f64],
        f: impl FnOnce(&S, &[f64], &[f64]) -> R,
    ) -> R {
        let n = self.plant.dof();
        with_scratch(self.plant.input_dim(), |u| {
            for (dst, src) in u.iter_mut().zip(u_ext) {
                *dst = *src;
            }
            with_scratch(n, |tau| {
                self.action
                    .symmetry_control(&self.plant, mode, &x[..n], tau);
                for (k, t) in tau.iter().enumerate() {
                    if let Some(i) = self.plant.force_input(k) {
                        u[i] += t;
                    }
                }
            });
            f(&self.plant, x, u)
        })
    }

    /// [`Symmetric::with_u`] for guards and `check`, skipping the torque when the plant's
    /// guards do not read forces ([`Mechanical::guards_read_forces`]).
    fn with_u_for_guards<R>(
        &self,
        mode: Mode,
        t: f64,
        x: &[f64],
        u_ext: &[f64],
        f: impl FnOnce(&S, &[f64], &[f64]) -> R,
    ) -> R {
        if self.plant.guards_read_forces() {
            self.with_u(mode, t, x, u_ext, f)
        } else {
            f(&self.plant, x, u_ext)
        }
    }

    /// The symmetry control at `(mode, x)`.
    pub fn control(&self, mode: Mode, x: &[f64]) -> Vec<f64> {
        let n = self.plant.dof();
        let mut tau = vec![0.0; n];
        self.action
            .symmetry_control(&self.plant, mode, &x[..n], &mut tau);
        tau
    }
}

impl<S: Mechanical> HybridSystem for Symmetric<S> {
    delegate_hybrid_methods!(|s| s.plant =>
        dim, input_dim, state_name, input_name, mode_count, mode_name, flow_constants,
        guards);
    delegate_hybrid_methods!(via with_u => flow, flow_prepared, reset);
    delegate_hybrid_methods!(via with_u_for_guards => guard, check);
}

/// The conjugacy check: simulate `plant` from `x0` and the controlled system
/// [`Symmetric`] from `g(x0)`, and return the largest difference between `g(x(t))` and
/// `x̃(t/s)` over samples every `dt` up to `t_end` (and the number of samples compared).
pub fn conjugacy_error<S: Mechanical + Clone>(
    plant: &S,
    action: &Action,
    mode: Mode,
    x0: &[f64],
    t_end: f64,
    dt: f64,
    options: SimOptions,
) -> Result<(f64, usize), Error> {
    let mut original = Simulation::new(plant, mode, x0, options)?;
    let mut trace = Trace::sampled(&original, dt);
    original.run_until(t_end, &mut trace);
    let controlled = Symmetric::new(plant.clone(), action.clone())?;
    let mut gx0 = vec![0.0; x0.len()];
    action.apply_state(x0, &mut gx0);
    let mut sim = Simulation::new(&controlled, mode, &gx0, options)?;
    let mut worst: f64 = 0.0;
    let mut count = 0;
    let mut gx = vec![0.0; x0.len()];
    for row in trace.rows.iter().filter(|r| {
        matches!(
            r.kind,
            crate::sim::RowKind::Sample | crate::sim::RowKind::Start
        )
    }) {
        let t = row.t / action.time_scale;
        if sim.run_until(t, &mut ()).is_some() {
            break;
        }
        action.apply_state(&row.x, &mut gx);
        let err = gx
            .iter()
            .zip(sim.state())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        worst = worst.max(err);
        count += 1;
    }
    Ok((worst, count))
}

/// What a CPG's input measures in the plant (for the adjoint transformation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// A position (scales by `a`; offsets must be zero).
    Position,
    /// A velocity (scales by `a s`).
    Velocity,
}

/// The adjoint transformation of a CPG (thesis 5.1.2): given an action `g = (a, b, s, τ)`
/// on the plant, the oscillator and coupling that keep the coupled system conjugate, so
/// that the coupled trajectory from `(g x_p, z)` is `(g x_p(t), z(t))` at `t̃ = t/s`:
///
/// ```text
///   τ1, τ2 → τ/s                 the oscillator runs s times faster (thesis: τ → ε τ for
///                                the ball's energy scaling, where s = 1/ε)
///   h_i → h_i / a                the input measures a position   (q̃ = a q)
///   h_i → h_i / (a s)            the input measures a velocity   (q̃' = a s q̇)
///   h_o → a h_o, limits → a·limits   Position drive (a paddle: p̃ = a p; offsets zero)
///   h_o → a s h_o                Velocity drive (q̃' = a s q̇)
///   h_o → a s² h_o               Force drive (M q̃'' = a s² M q̈)
/// ```
pub fn adjoint(
    cpg: &crate::cpg::Matsuoka,
    coupling: &crate::cpg::CpgCoupling,
    action: &Action,
    measures: Measure,
) -> Result<(crate::cpg::Matsuoka, crate::cpg::CpgCoupling), Error> {
    use crate::cpg::Drive;
    action.validate()?;
    let (a, s) = (action.scale, action.time_scale);
    if measures == Measure::Position && action.offset.iter().any(|b| *b != 0.0) {
        return Err(Error::Invalid {
            field: "action.offset".into(),
            message:
                "a CPG input that measures a position is not offset-invariant; use a zero offset"
                    .into(),
        });
    }
    let mut osc = cpg.time_scaled(1.0 / s);
    osc.h_i = match measures {
        Measure::Position => cpg.h_i / a,
        Measure::Velocity => cpg.h_i / (a * s),
    };
    if coupling.drive == Drive::Position && action.offset.iter().any(|b| *b != 0.0) {
        return Err(Error::Invalid {
            field: "action.offset".into(),
            message: "a CPG output that drives a position has no offset term; use a zero offset"
                .into(),
        });
    }
    osc.h_o = match coupling.drive {
        Drive::Position => a * cpg.h_o,
        Drive::Velocity => a * s * cpg.h_o,
        Drive::Force => a * s * s * cpg.h_o,
    };
    let mut c = coupling.clone();
    c.cpg = osc;
    if coupling.drive == Drive::Position {
        c.limits = coupling.limits.map(|(lo, hi)| {
            let (x, y) = (a * lo, a * hi);
            (x.min(y), x.max(y))
        });
    }
    Ok((osc, c))
}
