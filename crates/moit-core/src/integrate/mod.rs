//! Explicit one-step integrators with dense output.
//!
//! moit owns its integrators because hybrid walkers need events located on the dense
//! output of every accepted step (see [`crate::sim`]); general ODE crates either detect a
//! guard a step late or do not expose the interpolant of the step they took.
//!
//! | method | order | step | dense output | use |
//! |---|---|---|---|---|
//! | [`Method::Rk4`] | 4 | fixed `dt` | cubic Hermite, order 3 (local error O(h⁴)) | real time, games: same cost every frame, deterministic |
//! | [`Method::Dopri5`] | 5(4) | adaptive | Dormand–Prince continuous extension, order 4 | analysis, sweeps (default) |
//! | [`Method::Dop853`] | 8(5,3) | adaptive | order-7 continuous extension | tight tolerances (rtol ≤ 1e-10); the walker scenarios (a kneed-walker step at 1e-10 costs 2.4× less than with Dopri5) |
//! | [`Method::Vern7`] | 7(6) | adaptive | order-6 interpolant (5 more stages) | rtol around 1e-8: a kneed-walker step at 1e-8 takes 182 evaluations inside a walk against Dop853's 212, and is twice as accurate (Verner 2010) |
//!
//! All four are deterministic: the same inputs give bit-identical results.

// Stage loops update several arrays in lockstep; index loops read better than zips here.
#![allow(clippy::needless_range_loop)]

mod dop853;
mod dopri5;
mod rk4;
mod stages;
mod vern7;

pub(crate) use dop853::Dop853;
pub(crate) use dopri5::Dopri5;
pub(crate) use rk4::Rk4;
pub(crate) use vern7::Vern7;

/// Which integrator a simulation uses, with its settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Method {
    /// Classic fixed-step Runge–Kutta of order 4 with step `dt` (seconds).
    Rk4 {
        /// Step size in seconds.
        dt: f64,
    },
    /// Adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner's DOPRI5).
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step allowed (seconds); bounds how far a guard may hide inside one step.
        h_max: f64,
    },
    /// Adaptive Dormand–Prince 8(5,3) (Hairer, Nørsett & Wanner's DOP853).
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step allowed (seconds).
        h_max: f64,
    },
    /// Adaptive Verner 7(6) ("most efficient" pair RKV76.IIa, Verner 2010).
    Vern7 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step allowed (seconds).
        h_max: f64,
    },
}

impl Default for Method {
    fn default() -> Self {
        Method::dopri5(1e-10)
    }
}

impl Method {
    /// Dopri5 with `rtol`, `atol = rtol`, `h_max = 0.05 s`.
    pub fn dopri5(rtol: f64) -> Self {
        Method::Dopri5 {
            rtol,
            atol: rtol,
            h_max: 0.05,
        }
    }
    /// Dop853 with `rtol`, `atol = rtol`, `h_max = 0.05 s`.
    pub fn dop853(rtol: f64) -> Self {
        Method::Dop853 {
            rtol,
            atol: rtol,
            h_max: 0.05,
        }
    }
    /// Vern7 with `rtol`, `atol = rtol`, `h_max = 0.05 s`.
    pub fn vern7(rtol: f64) -> Self {
        Method::Vern7 {
            rtol,
            atol: rtol,
            h_max: 0.05,
        }
    }
    /// Fixed-step RK4 with step `dt`.
    pub fn rk4(dt: f64) -> Self {
        Method::Rk4 { dt }
    }
    /// Order of the method (of the propagated solution).
    pub fn order(&self) -> u32 {
        match self {
            Method::Rk4 { .. } => 4,
            Method::Dopri5 { .. } => 5,
            Method::Dop853 { .. } => 8,
            Method::Vern7 { .. } => 7,
        }
    }
    /// Check the settings; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), crate::Error> {
        let bad = |field: &str, value: f64, range: &str| {
            Err(crate::Error::OutOfRange {
                field: format!("integrator.{field}"),
                value,
                range: range.to_string(),
            })
        };
        match *self {
            Method::Rk4 { dt } => {
                if !(dt.is_finite() && dt > 0.0 && dt <= 1.0) {
                    return bad("dt", dt, "(0, 1] s");
                }
            }
            Method::Dopri5 { rtol, atol, h_max }
            | Method::Dop853 { rtol, atol, h_max }
            | Method::Vern7 { rtol, atol, h_max } => {
                if !(rtol.is_finite() && (1e-15..=1e-1).contains(&rtol)) {
                    return bad("rtol", rtol, "[1e-15, 0.1]");
                }
                if !(atol.is_finite() && (1e-16..=1e-1).contains(&atol)) {
                    return bad("atol", atol, "[1e-16, 0.1]");
                }
                if !(h_max.is_finite() && h_max > 0.0 && h_max <= 10.0) {
                    return bad("h_max", h_max, "(0, 10] s");
                }
            }
        }
        Ok(())
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Method::Rk4 { dt } => write!(f, "rk4 (dt {dt} s)"),
            Method::Dopri5 { rtol, atol, h_max } => {
                write!(f, "dopri5 (rtol {rtol:e}, atol {atol:e}, h_max {h_max} s)")
            }
            Method::Dop853 { rtol, atol, h_max } => {
                write!(f, "dop853 (rtol {rtol:e}, atol {atol:e}, h_max {h_max} s)")
            }
            Method::Vern7 { rtol, atol, h_max } => {
                write!(f, "vern7 (rtol {rtol:e}, atol {atol:e}, h_max {h_max} s)")
            }
        }
    }
}

/// The error norm's scale of one component over a step from `y0` to `y1` (Hairer's
/// `sk = atol + rtol·max(|y0|, |y1|)`).
#[inline(always)]
pub(crate) fn error_scale(y0: f64, y1: f64, rtol: f64, atol: f64) -> f64 {
    atol + rtol * y0.abs().max(y1.abs())
}

/// Weighted RMS norm used by the adaptive methods (Hairer's `sk = atol + rtol·max|y|`).
#[inline(always)]
pub(crate) fn error_norm(err: &[f64], y0: &[f64], y1: &[f64], rtol: f64, atol: f64) -> f64 {
    let n = err.len().max(1) as f64;
    let (y0, y1) = (&y0[..err.len()], &y1[..err.len()]);
    let mut sum = 0.0;
    for i in 0..err.len() {
        let sk = error_scale(y0[i], y1[i], rtol, atol);
        let r = err[i] / sk;
        sum += r * r;
    }
    (sum / n).sqrt()
}

/// [`error_norm`] of two error vectors against the same states, in one pass (the same
/// sums in the same order, so the same bits as two calls).
#[inline]
pub(crate) fn error_norm2(
    a: &[f64],
    b: &[f64],
    y0: &[f64],
    y1: &[f64],
    rtol: f64,
    atol: f64,
) -> (f64, f64) {
    let m = a.len().min(b.len());
    let n = m.max(1) as f64;
    let (a, b, y0, y1) = (&a[..m], &b[..m], &y0[..m], &y1[..m]);
    let (mut sa, mut sb) = (0.0, 0.0);
    for i in 0..m {
        let sk = error_scale(y0[i], y1[i], rtol, atol);
        let (ra, rb) = (a[i] / sk, b[i] / sk);
        sa += ra * ra;
        sb += rb * rb;
    }
    ((sa / n).sqrt(), (sb / n).sqrt())
}

/// Cubic Hermite interpolation at `t0 + theta·h` through `(x0, f0)` and `(x1, f1)`, the
/// ends of a step of size `h` and their derivatives (order 3, local error `O(h⁴)`): RK4's
/// dense output, and the cheap interpolant Dop853's guard samples read (see
/// [`Stepper::samples_from_ends`]).
pub(crate) fn hermite(
    theta: f64,
    h: f64,
    x0: &[f64],
    f0: &[f64],
    x1: &[f64],
    f1: &[f64],
    out: &mut [f64],
) {
    let s = theta;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    stages::with_len!(out.len().min(x0.len()), |n| {
        let (out, x0, f0, x1, f1) = (&mut out[..n], &x0[..n], &f0[..n], &x1[..n], &f1[..n]);
        for i in 0..n {
            out[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
        }
    })
}

/// Hairer's starting-step heuristic (HNW I, II.4): one explicit Euler probe.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<F: FnMut(f64, &[f64], &mut [f64])>(
    f: &mut F,
    t: f64,
    x: &[f64],
    f0: &[f64],
    order: u32,
    rtol: f64,
    atol: f64,
    h_max: f64,
    scratch: &mut [f64],
    f1: &mut [f64],
) -> f64 {
    let n = x.len().max(1) as f64;
    let (mut d0, mut d1) = (0.0, 0.0);
    for i in 0..x.len() {
        let sk = atol + rtol * x[i].abs();
        d0 += (x[i] / sk).powi(2);
        d1 += (f0[i] / sk).powi(2);
    }
    let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(h_max);
    for i in 0..x.len() {
        scratch[i] = x[i] + h0 * f0[i];
    }
    f(t + h0, scratch, f1);
    let mut d2 = 0.0;
    for i in 0..x.len() {
        let sk = atol + rtol * x[i].abs();
        d2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let d2 = (d2 / n).sqrt() / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (order as f64 + 1.0))
    };
    (100.0 * h0).min(h1).min(h_max)
}

/// The integrator of a running simulation: the method's stages and the dense output of
/// the last accepted step.
#[derive(Debug, Clone)]
pub(crate) enum Stepper {
    Rk4(Rk4),
    Dopri5(Dopri5),
    Dop853(Dop853),
    Vern7(Vern7),
}

impl Stepper {
    pub(crate) fn new(method: &Method, n: usize) -> Self {
        match *method {
            Method::Rk4 { .. } => Stepper::Rk4(Rk4::new(n)),
            Method::Dopri5 { .. } => Stepper::Dopri5(Dopri5::new(n)),
            Method::Dop853 { .. } => Stepper::Dop853(Dop853::new(n)),
            Method::Vern7 { .. } => Stepper::Vern7(Vern7::new(n)),
        }
    }

    /// Try a step of size `h` from `(t, x)` with `f0 = f(t, x)`; write the candidate to `x1`
    /// and its derivative to `f1`. Returns the weighted error norm (0 for fixed-step).
    /// Dopri5 forms its interpolant with every attempt (it costs no evaluation); RK4 and
    /// Dop853 leave theirs to [`Self::build_dense`], called for a kept step when
    /// something interpolates it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn attempt<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        f0: &[f64],
        h: f64,
        x1: &mut [f64],
        f1: &mut [f64],
        rtol: f64,
        atol: f64,
    ) -> f64 {
        match self {
            Stepper::Rk4(s) => {
                s.attempt(f, t, x, f0, h, x1, f1);
                0.0
            }
            Stepper::Dopri5(s) => s.attempt(f, t, x, f0, h, x1, f1, rtol, atol),
            Stepper::Dop853(s) => s.attempt_step(f, t, x, f0, h, x1, f1, rtol, atol),
            Stepper::Vern7(s) => s.attempt_step(f, t, x, f0, h, x1, f1, rtol, atol),
        }
    }

    /// Build the dense output of the step just attempted from `(t, x, f0)` to `(x1, f1)`
    /// with size `h` (Dop853 evaluates its three extra stages with `f` here; RK4 keeps the
    /// endpoints; Dopri5 has nothing left to do). Call it before [`Self::dense`], and only
    /// for the last attempt.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(crate) fn build_dense<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        f0: &[f64],
        h: f64,
        x1: &[f64],
        f1: &[f64],
    ) {
        match self {
            Stepper::Rk4(s) => s.build_dense(x, f0, x1, f1, h),
            // Dopri5 builds its interpolant with every attempt: it costs no evaluation.
            Stepper::Dopri5(_) => {}
            Stepper::Dop853(s) => s.build_dense(f, t, x, x1, f0, f1, h),
            Stepper::Vern7(s) => s.build_dense(f, t, x, x1, h),
        }
    }

    /// Dense output at `t0 + theta·h` of the last step [`Self::build_dense`] ran for,
    /// `theta ∈ [0, 1]`.
    pub(crate) fn dense(&self, theta: f64, out: &mut [f64]) {
        match self {
            Stepper::Rk4(s) => s.dense(theta, out),
            Stepper::Dopri5(s) => s.dense(theta, out),
            Stepper::Dop853(s) => s.dense(theta, out),
            Stepper::Vern7(s) => s.dense(theta, out),
        }
    }

    /// Whether guard samples inside a step should first read the cubic Hermite
    /// interpolant of the step's ends ([`hermite`], free) instead of the method's dense
    /// output: true for Dop853, whose dense output costs three more evaluations per step.
    /// The driver builds the real dense output and samples again for a step where the
    /// cheap samples bracket a crossing or come close to one (a guard near zero at an
    /// interior sample, against its variation over the step; see `sim::CLOSE_CALL`), so
    /// event times and states come from the method's
    /// own interpolant and grazing crossings are not lost to the interpolants'
    /// `O(h⁴)` difference.
    pub(crate) fn samples_from_ends(&self) -> bool {
        matches!(self, Stepper::Dop853(_) | Stepper::Vern7(_))
    }

    /// Exponent for the step-size controller: `1 / (q + 1)` with `q` the error order.
    pub(crate) fn controller_exponent(&self) -> f64 {
        match self {
            Stepper::Rk4(_) => 0.0,
            Stepper::Dopri5(_) => 0.2,
            Stepper::Dop853(_) => 0.125,
            Stepper::Vern7(_) => 1.0 / 7.0,
        }
    }
}
