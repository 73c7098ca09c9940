//! What the two high-order pairs (Dop853, Vern7) share: tableau rows with constant
//! coefficients and the stages stored per component.
//!
//! The stages are stored component-major (`k[i][j - 1]` is component `i` of stage `j`, a
//! fixed-size array per component) and the tableau rows are unrolled ([`each_row`]), so
//! after inlining each row's sum for one component is straight-line code with constant
//! coefficients and no bounds checks: one Dop853 attempt on the 8-dimensional kneed walker
//! went from ~9,000 instructions (a row-driven loop over `Vec<Vec<f64>>`) to ~2,700, with
//! the same additions in the same order. (Pairs of components per array, stages stored
//! stage by stage, and rows summed in partial sums all measured slower or no faster.)

/// Number of stages kept: 16 for both methods (Dop853: 12 + the FSAL stage 13 + 3 for the
/// dense output; Vern7: 10 + stage 11 = f(t + h, x1) + 5 for the interpolant).
pub(super) const STAGES: usize = 16;

/// One row of a tableau: node `c` and the nonzero `a_ij` as `(j, a_ij)`, `j` 1-based.
pub(super) struct Row {
    pub(super) c: f64,
    pub(super) a: &'static [(usize, f64)],
}

/// `Σ a·k_j` over the terms of one row for one component's stages `ki` (`ki[j - 1]` is
/// stage `j`), added in the row's order from 0 as in the published methods.
#[inline(always)]
pub(super) fn dot(ki: &[f64; STAGES], terms: &[(usize, f64)]) -> f64 {
    let mut s = 0.0;
    for &(j, a) in terms {
        s += a * ki[j - 1];
    }
    s
}

/// Run `$body` once per listed row index with `$row` bound to that constant row of
/// `$rows`: unrolled by hand, so after inlining each row's coefficients are constants
/// and [`dot`] becomes straight-line code.
macro_rules! each_row {
    ($rows:ident, $row:ident, $idx:ident, [$($r:literal),*], $body:block) => {
        $({
            const $idx: usize = $r;
            let $row: &$crate::integrate::stages::Row = &$rows[$r];
            $body
        })*
    };
}
pub(super) use each_row;

/// The stages of the last attempt and the two buffers a stage's evaluation uses.
#[derive(Debug, Clone)]
pub(super) struct Stages {
    /// State length.
    pub(super) n: usize,
    /// `k[i][j - 1]` is component `i` of stage `j`.
    pub(super) k: Vec<[f64; STAGES]>,
    /// The derivative a stage's evaluation writes, before it is spread into `k`.
    out: Vec<f64>,
    /// The state a stage is evaluated at.
    tmp: Vec<f64>,
}

impl Stages {
    pub(super) fn new(n: usize) -> Self {
        Self {
            n,
            k: vec![[0.0; STAGES]; n],
            out: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }

    /// Write the derivative `v` (length `n`) as stage `stage` (1-based).
    #[inline(always)]
    pub(super) fn store(&mut self, stage: usize, v: &[f64]) {
        let n = self.n;
        for (ki, &vi) in self.k[..n].iter_mut().zip(&v[..n]) {
            ki[stage - 1] = vi;
        }
    }

    /// Evaluate stage `stage` (1-based) of `row` from `(t, x)` with step `h`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn eval<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        h: f64,
        stage: usize,
        row: &Row,
    ) {
        let n = self.n;
        let (tmp, out, x, k) = (
            &mut self.tmp[..n],
            &mut self.out[..n],
            &x[..n],
            &self.k[..n],
        );
        for i in 0..n {
            tmp[i] = x[i] + h * dot(&k[i], row.a);
        }
        f(t + row.c * h, tmp, out);
        for (ki, &vi) in self.k[..n].iter_mut().zip(out.iter()) {
            ki[stage - 1] = vi;
        }
    }
}

/// Test problems both pairs' unit tests integrate, and the order estimate they read.
#[cfg(test)]
pub(super) mod test_problems {
    /// y' = -2 t y, y = exp(-t²).
    pub(in crate::integrate) fn gauss(t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -2.0 * t * x[0];
    }

    /// The Kepler problem (unit gravitational parameter), `x = [q1, q2, p1, p2]`.
    pub(in crate::integrate) fn kepler(_t: f64, x: &[f64], dx: &mut [f64]) {
        let r3 = (x[0] * x[0] + x[1] * x[1]).powf(1.5);
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = -x[0] / r3;
        dx[3] = -x[1] / r3;
    }

    /// Observed orders `log2(e_k / e_{k+1})` of errors at halved steps.
    pub(in crate::integrate) fn observed_orders(errs: &[f64]) -> Vec<f64> {
        errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
    }
}
