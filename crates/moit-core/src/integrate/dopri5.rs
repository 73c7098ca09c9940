//! Dormand–Prince 5(4) with its fourth-order continuous extension.
//!
//! Coefficients from J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta
//! formulae", J. Comp. Appl. Math. 6 (1980); dense output from Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I*, 2nd ed., II.6 (the `CONTD5` coefficients).

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Stages of the last attempt and the dense-output coefficients of the last step for
/// which [`Dopri5::build_dense`] ran.
#[derive(Debug, Clone)]
pub(crate) struct Dopri5 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    tmp: Vec<f64>,
    r1: Vec<f64>,
    r2: Vec<f64>,
    r3: Vec<f64>,
    r4: Vec<f64>,
    r5: Vec<f64>,
}

impl Dopri5 {
    pub(crate) fn new(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            k2: z.clone(),
            k3: z.clone(),
            k4: z.clone(),
            k5: z.clone(),
            k6: z.clone(),
            tmp: z.clone(),
            r1: z.clone(),
            r2: z.clone(),
            r3: z.clone(),
            r4: z.clone(),
            r5: z,
        }
    }

    /// One attempted step; `f1` receives the FSAL stage `k7 = f(t + h, x1)`. Returns the
    /// weighted RMS error norm ([`super::error_norm`], fused into the loop that forms the
    /// error estimate). The dense output is not touched: the driver calls
    /// [`Self::build_dense`] for the steps it keeps and needs to interpolate.
    ///
    /// Every buffer is re-sliced to the state's length `n` first, so the stage loops run
    /// without bounds checks (the arithmetic, and so every bit of the result, is the
    /// plain loops' over `0..n`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn attempt<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        k1: &[f64],
        h: f64,
        x1: &mut [f64],
        k7: &mut [f64],
        rtol: f64,
        atol: f64,
    ) -> f64 {
        let n = x.len();
        let (x, k1, x1, k7) = (&x[..n], &k1[..n], &mut x1[..n], &mut k7[..n]);
        let Self {
            k2,
            k3,
            k4,
            k5,
            k6,
            tmp,
            ..
        } = self;
        let (k2, k3, k4, k5, k6, tmp) = (
            &mut k2[..n],
            &mut k3[..n],
            &mut k4[..n],
            &mut k5[..n],
            &mut k6[..n],
            &mut tmp[..n],
        );
        for i in 0..n {
            tmp[i] = x[i] + h * A21 * k1[i];
        }
        f(t + C2 * h, tmp, k2);
        stage(tmp, x, h, [A31, A32], [k1, k2]);
        f(t + C3 * h, tmp, k3);
        stage(tmp, x, h, [A41, A42, A43], [k1, k2, k3]);
        f(t + C4 * h, tmp, k4);
        stage(tmp, x, h, [A51, A52, A53, A54], [k1, k2, k3, k4]);
        f(t + C5 * h, tmp, k5);
        stage(tmp, x, h, [A61, A62, A63, A64, A65], [k1, k2, k3, k4, k5]);
        f(t + h, tmp, k6);
        stage(x1, x, h, [A71, A73, A74, A75, A76], [k1, k3, k4, k5, k6]);
        f(t + h, x1, k7);
        // The error estimate and its norm in one pass (the terms and their order are
        // those of `error_norm`, so the norm is bit-identical to it).
        let e = [E1, E3, E4, E5, E6, E7];
        let ks = [k1, &*k3, &*k4, &*k5, &*k6, &*k7];
        let mut sum = 0.0;
        let mut i = 0;
        while i + 1 < n {
            let s = pair(i, &e, &ks);
            let r0 = h * s[0] / (atol + rtol * x[i].abs().max(x1[i].abs()));
            let r1 = h * s[1] / (atol + rtol * x[i + 1].abs().max(x1[i + 1].abs()));
            sum += r0 * r0;
            sum += r1 * r1;
            i += 2;
        }
        if i < n {
            let s = one(i, &e, &ks);
            let r = h * s / (atol + rtol * x[i].abs().max(x1[i].abs()));
            sum += r * r;
        }
        (sum / n.max(1) as f64).sqrt()
    }

    /// The dense-output coefficients of the last attempted step from `(x, k1)` at its
    /// start, `(x1, k7)` at its end and its stages (HNW `CONTD5`): a step the driver keeps
    /// and needs to interpolate (guards to sample, an observer that asks for states
    /// inside the step).
    pub(crate) fn build_dense(&mut self, x: &[f64], k1: &[f64], x1: &[f64], k7: &[f64], h: f64) {
        let n = x.len();
        let (x, k1, x1, k7) = (&x[..n], &k1[..n], &x1[..n], &k7[..n]);
        let (k3, k4, k5, k6) = (&self.k3[..n], &self.k4[..n], &self.k5[..n], &self.k6[..n]);
        let (r1, r2, r3, r4, r5) = (
            &mut self.r1[..n],
            &mut self.r2[..n],
            &mut self.r3[..n],
            &mut self.r4[..n],
            &mut self.r5[..n],
        );
        // x(t0 + θh) = r1 + θ(r2 + (1-θ)(r3 + θ(r4 + (1-θ) r5))).
        for i in 0..n {
            let ydiff = x1[i] - x[i];
            let bspl = h * k1[i] - ydiff;
            r1[i] = x[i];
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k7[i] - bspl;
        }
        let d = [D1, D3, D4, D5, D6, D7];
        let ks = [k1, k3, k4, k5, k6, k7];
        let mut i = 0;
        while i + 1 < n {
            let s = pair(i, &d, &ks);
            r5[i] = h * s[0];
            r5[i + 1] = h * s[1];
            i += 2;
        }
        if i < n {
            r5[i] = h * one(i, &d, &ks);
        }
    }

    pub(crate) fn dense(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let n = out.len().min(self.r1.len());
        let (out, r1, r2, r3, r4, r5) = (
            &mut out[..n],
            &self.r1[..n],
            &self.r2[..n],
            &self.r3[..n],
            &self.r4[..n],
            &self.r5[..n],
        );
        for i in 0..n {
            out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])));
        }
    }
}

/// `out[i] = x[i] + h·(a[0]·k[0][i] + a[1]·k[1][i] + …)` (summed left to right, as the
/// written-out stage formulas are), two components at a time: the pair's loads all come
/// before its stores, so the compiler can pack each pair into one vector operation even
/// though it cannot prove the buffers apart (a plain loop over the state would only
/// vectorise for long states, behind run-time overlap checks).
#[inline(always)]
fn stage<const K: usize>(out: &mut [f64], x: &[f64], h: f64, a: [f64; K], k: [&[f64]; K]) {
    let n = out.len();
    let x = &x[..n];
    let k = k.map(|k| &k[..n]);
    let mut i = 0;
    while i + 1 < n {
        let s = pair(i, &a, &k);
        let v = [x[i] + h * s[0], x[i + 1] + h * s[1]];
        out[i] = v[0];
        out[i + 1] = v[1];
        i += 2;
    }
    if i < n {
        out[i] = x[i] + h * one(i, &a, &k);
    }
}

/// `a[0]·k[0][j] + a[1]·k[1][j] + …` for `j = i, i + 1`, summed left to right.
#[inline(always)]
fn pair<const K: usize>(i: usize, a: &[f64; K], k: &[&[f64]; K]) -> [f64; 2] {
    let mut s = [a[0] * k[0][i], a[0] * k[0][i + 1]];
    for m in 1..K {
        s[0] += a[m] * k[m][i];
        s[1] += a[m] * k[m][i + 1];
    }
    s
}

/// `a[0]·k[0][i] + a[1]·k[1][i] + …`, summed left to right.
#[inline(always)]
fn one<const K: usize>(i: usize, a: &[f64; K], k: &[&[f64]; K]) -> f64 {
    let mut s = a[0] * k[0][i];
    for m in 1..K {
        s += a[m] * k[m][i];
    }
    s
}
