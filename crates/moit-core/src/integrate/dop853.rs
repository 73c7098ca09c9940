//! Dormand–Prince 8(5,3) with its seventh-order continuous extension.
//!
//! The method is the explicit Runge–Kutta pair of P. J. Prince and J. R. Dormand, "High
//! order embedded Runge–Kutta formulae", J. Comp. Appl. Math. 7 (1981), in the form of
//! Hairer, Nørsett & Wanner's `DOP853` (*Solving Ordinary Differential Equations I*, 2nd
//! ed., Springer 1993, II.5 and II.6): twelve stages give the eighth-order solution, a
//! thirteenth (FSAL) stage `f(t + h, x1)` is reused as the first stage of the next step, and
//! three more stages (14–16) feed the order-7 dense output (`CONTD8`). The coefficients are
//! the ones distributed with Hairer's `DOP853` code, written here with 1-based stage
//! numbers as in the book; this implementation is written from scratch around them.
//!
//! **Error estimate.** As in `DOP853`, the fifth-order estimate `err5 = h·Σ eᵢkᵢ` and the
//! third-order estimate `err3 = h·(Σ bᵢkᵢ − Σ b̂ᵢkᵢ)` are combined into
//! `err = err5² / sqrt(err5² + 0.01·err3²)`, both measured with the weighted RMS norm
//! [`super::error_norm`] (`sk = atol + rtol·max(|x|, |x1|)`). For small `h` this behaves like
//! the eighth-order error `O(h⁸)`, hence the controller exponent `1/8`.
//!
//! **Lazy dense output.** The three extra stages of the continuous extension are only
//! needed on steps the driver keeps and interpolates. The unit tests' `Dop853::attempt`
//! evaluates them and builds the interpolant only when the norm is `<= 1` (the driver
//! accepts a step exactly then); a rejected attempt costs 11 evaluations (stages 2–12: the
//! error estimates do not need the FSAL stage 13, so it is skipped), an accepted one 15. The driver itself uses [`Dop853::attempt_step`], which never builds it, and calls
//! [`Dop853::build_dense`] on a kept step only when something interpolates it (a crossing
//! to locate, an observer that asks for states inside the step). Guards are sampled inside
//! a step on the free cubic Hermite interpolant of its ends first, and only a step where
//! those samples bracket a crossing or come close to one builds the dense output and is
//! sampled again on it (see `Simulation`'s event location), so a step with nothing near
//! a guard costs 12.
//! After a rejected attempt [`Dop853::dense`] still describes the last step it was built
//! for. (A NaN norm counts as rejected.)
//!
//! **Arithmetic.** The stages are stored per component and the tableau rows are unrolled,
//! as for Vern7 (`integrate::stages`, with the measurements); the additions are in the
//! published order (bit-identical to the row-driven loop it replaced).

// The tableau, with the published digits, is in `tableau.rs`.
mod tableau;

use super::stages::{Stages, each_row, with_len};
use tableau::{B, BHH, D, DENSE_ROWS, ER, STEP_ROWS};

/// Stages of the last attempt and the dense-output coefficients of the last accepted step.
#[derive(Debug, Clone)]
pub(crate) struct Dop853 {
    /// The stages (stage 13 is the FSAL derivative), stored per component.
    s: Stages,
    err5: Vec<f64>,
    err3: Vec<f64>,
    /// Interpolant `r[0] + θ(r[1] + θ'(r[2] + θ(r[3] + θ'(r[4] + θ(r[5] + θ'(r[6] + θ r[7]))))))`
    /// with `θ' = 1 − θ` (HNW `CONTD8`).
    r: [Vec<f64>; 8],
}

impl Dop853 {
    pub(crate) fn new(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            s: Stages::new(n),
            err5: z.clone(),
            err3: z.clone(),
            r: std::array::from_fn(|_| z.clone()),
        }
    }

    /// One attempted step of size `h` from `(t, x)` with `k1 = f(t, x)`. Writes the
    /// eighth-order solution to `x1` and, when the norm is `<= 1`, `k_last = f(t + h, x1)`
    /// (FSAL: the caller reuses it as the next `k1`). Returns the combined 5th/3rd-order error norm of `DOP853`
    /// (`<= 1` means accept). When the norm is `<= 1` the step is taken as accepted and the
    /// three extra stages of the dense output are evaluated here (see the module docs).
    /// The tests' one-call step; the driver uses [`Self::attempt_step`].
    #[cfg(test)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn attempt<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        k1: &[f64],
        h: f64,
        x1: &mut [f64],
        k_last: &mut [f64],
        rtol: f64,
        atol: f64,
    ) -> f64 {
        let norm = self.attempt_step(f, t, x, k1, h, x1, k_last, rtol, atol);
        // NaN compares false, so a non-finite step never builds a dense output.
        if norm <= 1.0 {
            self.build_dense(f, t, x, x1, k1, k_last, h);
        }
        norm
    }

    /// [`Self::attempt`] without the dense output: stages 2–12, the solution, the error
    /// norm and, for an accepted attempt, `k_last` (stage 13).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn attempt_step<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        k1: &[f64],
        h: f64,
        x1: &mut [f64],
        k_last: &mut [f64],
        rtol: f64,
        atol: f64,
    ) -> f64 {
        with_len!(self.s.n, |n| {
            self.s.store_n(n, 1, k1);
            each_row!(STEP_ROWS, row, S, [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10], {
                self.s.eval_n(n, f, t, x, h, S + 2, row);
            });
            self.s.sum_into(n, &B, x1);
            self.s.sum_into(n, &BHH, &mut self.err3);
            self.s.sum_into(n, &ER, &mut self.err5);
            let (x, x1) = (&x[..n], &mut x1[..n]);
            let err3 = &mut self.err3[..n];
            for i in 0..n {
                let bk = x1[i];
                x1[i] = x[i] + h * bk;
                // Unscaled by h here; the norm is homogeneous, so |h| is applied once below.
                err3[i] = bk - err3[i];
            }
            let (e5, e3) = super::error_norm2(&self.err5[..n], &self.err3[..n], x, x1, rtol, atol);
            let deno = (e5 * e5 + 0.01 * e3 * e3).sqrt();
            let norm = if deno > 0.0 {
                h.abs() * e5 * e5 / deno
            } else {
                0.0
            };
            // The estimates do not use f(t + h, x1): a rejected attempt skips it (NaN rejects).
            if norm <= 1.0 {
                f(t + h, x1, k_last);
            }
            norm
        })
    }

    /// Stages 14–16 and the coefficients of the order-7 interpolant (HNW `DOP853`) of the
    /// last attempted step, from `(t, x, k1)` at its start and `(x1, k13)` at its end.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn build_dense<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        x1: &[f64],
        k1: &[f64],
        k13: &[f64],
        h: f64,
    ) {
        with_len!(self.s.n, |n| {
            self.s.store_n(n, 13, k13);
            each_row!(DENSE_ROWS, row, S, [0, 1, 2], {
                self.s.eval_n(n, f, t, x, h, S + 14, row);
            });
            let (x, x1, k1, k13) = (&x[..n], &x1[..n], &k1[..n], &k13[..n]);
            for i in 0..n {
                let ydiff = x1[i] - x[i];
                let bspl = h * k1[i] - ydiff;
                self.r[0][i] = x[i];
                self.r[1][i] = ydiff;
                self.r[2][i] = bspl;
                self.r[3][i] = ydiff - h * k13[i] - bspl;
            }
            for (r, d) in self.r[4..].iter_mut().zip(&D) {
                self.s.sum_into(n, d, r);
                for ri in &mut r[..n] {
                    *ri *= h;
                }
            }
        })
    }

    /// Dense output at `t + θ·h` of the last accepted step, `θ ∈ [0, 1]`, order 7.
    pub(crate) fn dense(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let r = &self.r;
        for (i, o) in out.iter_mut().enumerate() {
            let tail = r[4][i] + theta * (r[5][i] + t1 * (r[6][i] + theta * r[7][i]));
            *o = r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * tail)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::stages::test_problems::{gauss, kepler, observed_orders};
    use super::*;

    /// Fixed-step driver: `steps` steps of size `h` from `(t0, x0)`, tolerances so loose
    /// that every attempt counts as accepted. Returns the final state.
    fn fixed<F: FnMut(f64, &[f64], &mut [f64])>(
        mut f: F,
        t0: f64,
        x0: &[f64],
        h: f64,
        steps: usize,
    ) -> Vec<f64> {
        let n = x0.len();
        let mut s = Dop853::new(n);
        let (mut x, mut k1) = (x0.to_vec(), vec![0.0; n]);
        let (mut x1, mut k2) = (vec![0.0; n], vec![0.0; n]);
        f(t0, &x, &mut k1);
        for step in 0..steps {
            let t = t0 + step as f64 * h;
            let norm = s.attempt(&mut f, t, &x, &k1, h, &mut x1, &mut k2, 1e30, 1e30);
            assert!(norm <= 1.0);
            std::mem::swap(&mut x, &mut x1);
            std::mem::swap(&mut k1, &mut k2);
        }
        x
    }

    #[test]
    fn tableau_is_consistent() {
        for row in STEP_ROWS.iter().chain(DENSE_ROWS.iter()) {
            let s: f64 = row.a.iter().map(|&(_, a)| a).sum();
            assert!((s - row.c).abs() < 1e-14, "row sum {s} vs c {}", row.c);
        }
        // Quadrature conditions Σ bᵢ cᵢ^(q-1) = 1/q up to order 8.
        let c = |j: usize| match j {
            1 => 0.0,
            2..=12 => STEP_ROWS[j - 2].c,
            13 => 1.0,
            _ => DENSE_ROWS[j - 14].c,
        };
        for q in 1..=8 {
            let s: f64 = B.iter().map(|&(j, b)| b * c(j).powi(q - 1)).sum();
            assert!((s - 1.0 / q as f64).abs() < 1e-13, "q = {q}: {s}");
        }
        let s3: f64 = BHH.iter().map(|&(_, b)| b).sum();
        let s5: f64 = ER.iter().map(|&(_, e)| e).sum();
        assert!((s3 - 1.0).abs() < 1e-15 && s5.abs() < 1e-14, "{s3} {s5}");
    }

    #[test]
    fn global_error_is_eighth_order() {
        let hs = [0.25, 0.125, 0.0625];
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let x = fixed(gauss, 0.0, &[1.0], h, (2.0 / h).round() as usize);
                (x[0] - (-4.0f64).exp()).abs()
            })
            .collect();
        let p = observed_orders(&errs);
        eprintln!("gauss errs {errs:?} orders {p:?}");
        for p in p {
            assert!((7.5..8.5).contains(&p), "observed order {p}");
        }

        // Kepler (nonlinear: exercises all order conditions), one period 2π, e = 0.2.
        let e = 0.2f64;
        let x0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
        let period = 2.0 * std::f64::consts::PI;
        let ns = [32usize, 64, 128];
        let errs: Vec<f64> = ns
            .iter()
            .map(|&m| {
                let x = fixed(kepler, 0.0, &x0, period / m as f64, m);
                x.iter()
                    .zip(&x0)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let p = observed_orders(&errs);
        eprintln!("kepler errs {errs:?} orders {p:?}");
        for p in p {
            assert!((7.5..8.5).contains(&p), "observed order {p}");
        }
    }

    /// Max over θ of the dense-output error of one step of size `h` from the exact
    /// solution of y' = -2ty at t0.
    fn dense_error(t0: f64, h: f64) -> f64 {
        let mut s = Dop853::new(1);
        let x = [(-t0 * t0).exp()];
        let mut k1 = [0.0];
        gauss(t0, &x, &mut k1);
        let (mut x1, mut k13) = ([0.0], [0.0]);
        s.attempt(&mut gauss, t0, &x, &k1, h, &mut x1, &mut k13, 1e30, 1e30);
        let mut out = [0.0];
        (1..50)
            .map(|m| {
                let theta = m as f64 / 50.0;
                s.dense(theta, &mut out);
                let t = t0 + theta * h;
                (out[0] - (-t * t).exp()).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn dense_output_is_seventh_order() {
        let hs = [0.4, 0.2, 0.1];
        let errs: Vec<f64> = hs.iter().map(|&h| dense_error(0.7, h)).collect();
        let p = observed_orders(&errs);
        eprintln!("dense errs {errs:?} orders {p:?}");
        for p in p {
            // Local error O(h⁸) of an order-7 interpolant.
            assert!(p > 7.5, "observed dense local order {p}");
        }
    }

    #[test]
    fn dense_is_exact_for_degree_seven_polynomials() {
        // x' = 7t⁶, x = t⁷: an order-7 interpolant reproduces it exactly (off t = 0).
        let mut f = |t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = 7.0 * t.powi(6);
        let mut s = Dop853::new(1);
        let (t0, h) = (0.5f64, 0.7);
        let x = [t0.powi(7)];
        let mut k1 = [0.0];
        f(t0, &x, &mut k1);
        let (mut x1, mut k13) = ([0.0], [0.0]);
        s.attempt(&mut f, t0, &x, &k1, h, &mut x1, &mut k13, 1e30, 1e30);
        let mut out = [0.0];
        for m in 0..=20 {
            let theta = m as f64 / 20.0;
            s.dense(theta, &mut out);
            let exact = (t0 + theta * h).powi(7);
            assert!(
                (out[0] - exact).abs() < 1e-13,
                "θ = {theta}: {}",
                out[0] - exact
            );
        }
    }

    #[test]
    fn error_estimate_small_when_exact_and_grows_with_h() {
        // x' = 3t², exact for every embedded formula: only roundoff remains.
        let mut f = |t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = 3.0 * t * t;
        let mut s = Dop853::new(1);
        let (mut x1, mut k13) = ([0.0], [0.0]);
        let norm = s.attempt(
            &mut f,
            1.0,
            &[1.0],
            &[3.0],
            0.5,
            &mut x1,
            &mut k13,
            1e-8,
            1e-8,
        );
        assert!(norm < 1e-5, "polynomial norm {norm}");
        assert!((x1[0] - 1.5f64.powi(3)).abs() < 1e-14);

        // y' = y: the norm grows like h⁸ and ends up rejecting.
        let mut g = |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = x[0];
        let norms: Vec<f64> = [0.05, 0.1, 0.2, 0.4, 0.8, 1.6]
            .iter()
            .map(|&h| {
                s.attempt(
                    &mut g,
                    0.0,
                    &[1.0],
                    &[1.0],
                    h,
                    &mut x1,
                    &mut k13,
                    1e-12,
                    1e-12,
                )
            })
            .collect();
        eprintln!("norms {norms:?}");
        for w in norms.windows(2) {
            assert!(w[1] > 16.0 * w[0], "{norms:?}");
        }
        assert!(norms[0] < 1.0 && *norms.last().unwrap() > 1.0, "{norms:?}");
    }

    #[test]
    fn dense_endpoints_and_fsal() {
        let e = 0.5f64;
        let x = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
        let mut k1 = [0.0; 4];
        kepler(0.0, &x, &mut k1);
        let mut s = Dop853::new(4);
        let (mut x1, mut k13) = ([0.0; 4], [0.0; 4]);
        let norm = s.attempt(
            &mut kepler,
            0.0,
            &x,
            &k1,
            0.1,
            &mut x1,
            &mut k13,
            1e-6,
            1e-6,
        );
        assert!(norm <= 1.0, "{norm}");
        let mut out = [0.0; 4];
        s.dense(0.0, &mut out);
        for i in 0..4 {
            assert!(
                (out[i] - x[i]).abs() <= 1e-15 * (1.0 + x[i].abs()),
                "{out:?}"
            );
        }
        s.dense(1.0, &mut out);
        for i in 0..4 {
            assert!(
                (out[i] - x1[i]).abs() <= 4e-15 * (1.0 + x1[i].abs()),
                "{out:?} {x1:?}"
            );
        }
        let mut fx1 = [0.0; 4];
        kepler(0.1, &x1, &mut fx1);
        assert_eq!(fx1, k13);
    }

    #[test]
    fn dense_stages_only_on_accepted_steps() {
        let mut count = 0usize;
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            count += 1;
            dx[0] = x[0];
        };
        let mut s = Dop853::new(1);
        let (mut x1, mut k13) = ([0.0], [0.0]);
        let norm = s.attempt(
            &mut f,
            0.0,
            &[1.0],
            &[1.0],
            0.1,
            &mut x1,
            &mut k13,
            1e-6,
            1e-6,
        );
        assert!(norm <= 1.0);
        let mut before = [0.0];
        s.dense(0.5, &mut before);
        let norm = s.attempt(
            &mut f,
            0.1,
            &x1,
            &k13,
            5.0,
            &mut [0.0],
            &mut [0.0],
            1e-6,
            1e-6,
        );
        assert!(norm > 1.0);
        assert_eq!(count, 15 + 11);
        let mut after = [0.0];
        s.dense(0.5, &mut after);
        assert_eq!(
            before, after,
            "a rejected attempt must not touch the dense output"
        );
        assert!((after[0] - 0.05f64.exp()).abs() < 1e-13);
    }
}
