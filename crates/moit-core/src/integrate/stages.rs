//! What the two high-order pairs (Dop853, Vern7) share: tableau rows with constant
//! coefficients and the stages stored stage by stage.
//!
//! The tableau rows are unrolled ([`each_row`]) and, for the walkers, the state's length
//! is a constant ([`with_len`]), so each row's sum is straight-line code with constant
//! coefficients and no bounds checks or loop counters, two components to an SSE2
//! register ([`Stages::sum_into`]), with every component's additions in the same order
//! as one scalar sum (other lengths sum component by component, the same additions). On the 8-component kneed walker a Vern7 attempt went from
//! ~2,300 instructions (stages stored per component, run-time length) to ~1,400; the
//! step's time on the 2-core CI machine did not move, because the stage sums run in
//! the shadow of the flow's dependency chain, but fewer instructions leave more of a
//! shared core to its other thread. (Earlier: a row-driven loop over `Vec<Vec<f64>>` took
//! ~9,000 for a Dop853 attempt; stages stored stage by stage with a run-time length were
//! 1.6× slower than per component.)

/// Number of stages kept: 16 for both methods (Dop853: 12 + the FSAL stage 13 + 3 for the
/// dense output; Vern7: 10 + stage 11 = f(t + h, x1) + 5 for the interpolant).
pub(super) const STAGES: usize = 16;

/// One row of a tableau: node `c` and the nonzero `a_ij` as `(j, a_ij)`, `j` 1-based.
pub(super) struct Row {
    pub(super) c: f64,
    pub(super) a: &'static [(usize, f64)],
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

/// Run `$body` with `$len` bound to the state's length `$n`, as a compile-time constant
/// for the walkers' state lengths (8: the kneed walker, 12: with its CPG, 14: on terrain)
/// and as the run-time value otherwise. Each arm is a copy of the body in every crate
/// that simulates (a clean CI build took 8 minutes longer with seven arms), so only the
/// lengths whose speed is measured get one; [`sum_rows`] pairs components for those
/// lengths only and sums the others component by component, as before. With a constant length every loop over the components unrolls and loses
/// its counter and bounds checks: for the kneed walker (8 components) that was 8% of a
/// step's instructions. The body is the same code for every length, so the results are
/// the same bits whichever arm runs.
macro_rules! with_len {
    ($n:expr, |$len:ident| $body:expr) => {
        match $n {
            8 => {
                let $len = 8;
                $body
            }
            12 => {
                let $len = 12;
                $body
            }
            14 => {
                let $len = 14;
                $body
            }
            n => {
                let $len = n;
                $body
            }
        }
    };
}
pub(super) use with_len;

/// The most components [`Stages::sum_into`] keeps in registers.
const PAIRED: usize = 16;

use crate::numerics::lanes::F2;

/// `out[i] = Σ a·k_j[i]` over `terms` (`(j, a)`, `j` 1-based), added in the terms'
/// order from 0 as in the published methods, so each component's sum is the same
/// additions whatever the layout. For the walkers' lengths the sums are kept two
/// components to a register ([`F2`](crate::numerics::lanes::F2)): with a constant `n` ([`with_len`]) a term
/// costs one packed load, multiply and add per two components. `k` holds the stages
/// stage by stage (`k[(j - 1) n + i]`).
#[inline(always)]
fn sum_rows(k: &[f64], n: usize, terms: &[(usize, f64)], out: &mut [f64]) {
    let (k, out) = (&k[..STAGES * n], &mut out[..n]);
    // Constant-folded in `with_len`'s arms; other lengths pay two compares a row.
    if n == 8 || n == 12 || n == 14 {
        let mut acc = [F2([0.0; 2]); PAIRED / 2];
        let mut last = 0.0;
        for &(j, a) in terms {
            let kj = &k[(j - 1) * n..j * n];
            let av = F2::splat(a);
            for p in 0..n / 2 {
                acc[p] = acc[p] + av * F2([kj[2 * p], kj[2 * p + 1]]);
            }
            if n % 2 == 1 {
                last += a * kj[n - 1];
            }
        }
        for p in 0..n / 2 {
            out[2 * p] = acc[p].0[0];
            out[2 * p + 1] = acc[p].0[1];
        }
        if n % 2 == 1 {
            out[n - 1] = last;
        }
    } else {
        // Component by component, the terms unrolled: the loop the old per-component
        // layout ran, reading each stage at its stride.
        for i in 0..n {
            let mut sum = 0.0;
            for &(j, a) in terms {
                sum += a * k[(j - 1) * n + i];
            }
            out[i] = sum;
        }
    }
}

/// The stages of the last attempt and the state a stage is evaluated at.
#[derive(Debug, Clone)]
pub(super) struct Stages {
    /// The state's length.
    pub(super) n: usize,
    /// `k[(j - 1) n + i]`: component `i` of stage `j`, stage by stage.
    k: Vec<f64>,
    /// The state a stage is evaluated at.
    tmp: Vec<f64>,
}

impl Stages {
    pub(super) fn new(n: usize) -> Self {
        Self {
            n,
            k: vec![0.0; STAGES * n],
            tmp: vec![0.0; n],
        }
    }

    /// Stage `stage` (1-based), all `n` components.
    #[inline(always)]
    fn stage_n(&mut self, n: usize, stage: usize) -> &mut [f64] {
        &mut self.k[(stage - 1) * n..stage * n]
    }

    /// Write the derivative `v` as stage `stage` (1-based), with the state's length
    /// `n` passed in (a constant where [`with_len`] made it one).
    #[inline(always)]
    pub(super) fn store_n(&mut self, n: usize, stage: usize, v: &[f64]) {
        debug_assert_eq!(n, self.n);
        self.stage_n(n, stage).copy_from_slice(&v[..n]);
    }

    /// `out[i] = Σ a·k_j[i]` over `terms` (`(j, a)`, `j` 1-based): see [`sum_rows`].
    #[inline(always)]
    pub(super) fn sum_into(&self, n: usize, terms: &[(usize, f64)], out: &mut [f64]) {
        sum_rows(&self.k, n, terms, out);
    }

    /// Evaluate stage `stage` (1-based) of `row` from `(t, x)` with step `h`, with the
    /// state's length `n` passed in (a constant where [`with_len`] made it one).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn eval_n<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        n: usize,
        f: &mut F,
        t: f64,
        x: &[f64],
        h: f64,
        stage: usize,
        row: &Row,
    ) {
        debug_assert_eq!(n, self.n);
        sum_rows(&self.k, n, row.a, &mut self.tmp);
        let (tmp, x) = (&mut self.tmp[..n], &x[..n]);
        for i in 0..n {
            tmp[i] = x[i] + h * tmp[i];
        }
        f(t + row.c * h, tmp, &mut self.k[(stage - 1) * n..stage * n]);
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
