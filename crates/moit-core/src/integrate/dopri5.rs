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

/// Stages and the dense-output coefficients of the last attempted step.
#[derive(Debug, Clone)]
pub(crate) struct Dopri5 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    tmp: Vec<f64>,
    err: Vec<f64>,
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
            err: z.clone(),
            r1: z.clone(),
            r2: z.clone(),
            r3: z.clone(),
            r4: z.clone(),
            r5: z,
        }
    }

    /// One attempted step; `f1` receives the FSAL stage `k7 = f(t + h, x1)`.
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
            err,
            r1,
            r2,
            r3,
            r4,
            r5,
        } = self;
        let (k2, k3, k4, k5, k6) = (
            &mut k2[..n],
            &mut k3[..n],
            &mut k4[..n],
            &mut k5[..n],
            &mut k6[..n],
        );
        let (tmp, err) = (&mut tmp[..n], &mut err[..n]);
        let (r1, r2, r3, r4, r5) = (
            &mut r1[..n],
            &mut r2[..n],
            &mut r3[..n],
            &mut r4[..n],
            &mut r5[..n],
        );
        for i in 0..n {
            tmp[i] = x[i] + h * A21 * k1[i];
        }
        f(t + C2 * h, tmp, k2);
        for i in 0..n {
            tmp[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        f(t + C3 * h, tmp, k3);
        for i in 0..n {
            tmp[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        f(t + C4 * h, tmp, k4);
        for i in 0..n {
            tmp[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        f(t + C5 * h, tmp, k5);
        for i in 0..n {
            tmp[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        f(t + h, tmp, k6);
        for i in 0..n {
            x1[i] =
                x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        f(t + h, x1, k7);
        for i in 0..n {
            err[i] =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        // Dense output (HNW CONTD5): x(t0 + θh) = r1 + θ(r2 + (1-θ)(r3 + θ(r4 + (1-θ) r5))).
        for i in 0..n {
            let ydiff = x1[i] - x[i];
            let bspl = h * k1[i] - ydiff;
            r1[i] = x[i];
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k7[i] - bspl;
            r5[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        super::error_norm(err, x, x1, rtol, atol)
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
