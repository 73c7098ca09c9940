//! Fixed points of a Poincaré map by damped Newton, with their Floquet multipliers.
//!
//! ```text
//!   F(y) = P(y) - y,   solve (DP(y) - I) δ = -F(y),   y ← y + λ δ
//!   λ = 1, 1/2, 1/4, ... (at most max_halvings times) until max |F| decreases and the
//!   map is defined there; converged when max |F(y)| < tol
//!   multipliers: eig DP(y*) at the fixed point
//! ```

use nalgebra::{DMatrix, DVector};

use crate::Error;
use crate::hybrid::HybridSystem;

use super::floquet::multipliers_of;
use super::poincare::{AnalysisError, PoincareMap, Return};

/// Settings of the damped Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when `max |P(y) - y| <` this.
    pub tol: f64,
    /// Largest number of Newton iterations.
    pub max_iterations: usize,
    /// Relative finite-difference step for the Jacobian.
    pub fd_step: f64,
    /// Largest number of step halvings per iteration.
    pub max_halvings: usize,
}

impl NewtonOptions {
    /// Check the settings; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field: &str, value: f64, range: &str| {
            Err(Error::OutOfRange {
                field: format!("newton.{field}"),
                value,
                range: range.into(),
            })
        };
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return bad("tol", self.tol, "(0, inf)");
        }
        if !(self.fd_step.is_finite() && self.fd_step > 0.0 && self.fd_step < 1.0) {
            return bad("fd_step", self.fd_step, "(0, 1)");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "[1, inf)");
        }
        Ok(())
    }
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iterations: 50,
            fd_step: 1e-5,
            max_halvings: 12,
        }
    }
}

/// A fixed point of a Poincaré map and its stability.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint {
    /// Free coordinates of the fixed point.
    pub y: Vec<f64>,
    /// Full state at the fixed point.
    pub x: Vec<f64>,
    /// Return time (the period of the cycle).
    pub period: f64,
    /// Jacobian DP of the map at the fixed point (row major, k × k).
    pub jacobian: Vec<f64>,
    /// Floquet multipliers `(re, im)`, largest modulus first.
    pub multipliers: Vec<(f64, f64)>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final residual `max |P(y) - y|`.
    pub residual: f64,
}

impl FixedPoint {
    /// Largest modulus of the multipliers (NaN if any multiplier is NaN).
    pub fn max_abs_multiplier(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|(re, im)| re.hypot(*im))
            .fold(0.0, |a, m| {
                if m.is_nan() || a.is_nan() {
                    f64::NAN
                } else {
                    a.max(m)
                }
            })
    }
    /// Whether the cycle is (linearly) stable: every multiplier inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.max_abs_multiplier() < 1.0
    }
}

impl<S: HybridSystem> PoincareMap<S> {
    /// Find a fixed point from `guess` by damped Newton and compute its multipliers.
    pub fn fixed_point(
        &self,
        guess: &[f64],
        opts: &NewtonOptions,
    ) -> Result<FixedPoint, AnalysisError> {
        opts.validate()?;
        let k = guess.len();
        if k != self.free.len() {
            return Err(Error::Dimension {
                field: "Newton guess".into(),
                expected: self.free.len(),
                got: k,
            }
            .into());
        }
        let mut y = guess.to_vec();
        let mut ret = self.apply(&y)?;
        let mut res = residual(&ret, &y);
        let mut iterations = 0;
        while res >= opts.tol {
            if iterations >= opts.max_iterations {
                return Err(AnalysisError::NewtonFailed {
                    iterations,
                    residual: res,
                });
            }
            iterations += 1;
            (y, ret, res) =
                self.newton_step(&y, &ret, res, opts)?
                    .ok_or(AnalysisError::NewtonFailed {
                        iterations,
                        residual: res,
                    })?;
        }
        let dp = self.jacobian(&y, opts.fd_step)?;
        if dp.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::Singular { y });
        }
        let multipliers = multipliers_of(&dp);
        let jacobian = (0..k)
            .flat_map(|r| (0..k).map(move |c| (r, c)))
            .map(|(r, c)| dp[(r, c)])
            .collect();
        Ok(FixedPoint {
            y,
            x: ret.x,
            period: ret.time,
            jacobian,
            multipliers,
            iterations,
            residual: res,
        })
    }

    /// One damped Newton step from `y` (whose return is `ret`, residual `res`): the new
    /// point, its return and residual, or `None` when no step length lowers the residual.
    fn newton_step(
        &self,
        y: &[f64],
        ret: &Return,
        res: f64,
        opts: &NewtonOptions,
    ) -> Result<Option<(Vec<f64>, Return, f64)>, AnalysisError> {
        let k = y.len();
        let dp = self.jacobian(y, opts.fd_step)?;
        let a = dp - DMatrix::identity(k, k);
        let f = DVector::from_iterator(k, ret.y.iter().zip(y).map(|(p, q)| p - q));
        let delta = a
            .lu()
            .solve(&(-f))
            .filter(|d| d.iter().all(|v| v.is_finite()))
            .ok_or_else(|| AnalysisError::Singular { y: y.to_vec() })?;
        // Damping: halve the step until the residual decreases and the map is defined.
        let mut lambda = 1.0;
        for _ in 0..=opts.max_halvings {
            let trial: Vec<f64> = y
                .iter()
                .zip(delta.iter())
                .map(|(a, d)| a + lambda * d)
                .collect();
            if let Ok(r) = self.apply(&trial) {
                let rt = residual(&r, &trial);
                if rt < res {
                    return Ok(Some((trial, r, rt)));
                }
            }
            lambda *= 0.5;
        }
        Ok(None)
    }
}

/// The residual `max |P(y) - y|` of a return from `y`.
fn residual(r: &Return, y: &[f64]) -> f64 {
    r.y.iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}
