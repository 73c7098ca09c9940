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

// The literals keep the published digits (30 significant) so they can be checked against
// the DOP853 source; the compiler rounds them to the nearest f64.
#![allow(clippy::excessive_precision)]

use super::stages::{Row, Stages, each_row, with_len};

/// Stages 2–12 of the step; stage 13 is the FSAL derivative `f(t + h, x1)`.
const STEP_ROWS: [Row; 11] = [
    // 2
    Row {
        c: 0.526001519587677318785587544488e-01,
        a: &[(1, 5.26001519587677318785587544488e-2)],
    },
    // 3
    Row {
        c: 0.789002279381515978178381316732e-01,
        a: &[
            (1, 1.97250569845378994544595329183e-2),
            (2, 5.91751709536136983633785987549e-2),
        ],
    },
    // 4
    Row {
        c: 0.118350341907227396726757197510e+00,
        a: &[
            (1, 2.95875854768068491816892993775e-2),
            (3, 8.87627564304205475450678981324e-2),
        ],
    },
    // 5
    Row {
        c: 0.281649658092772603273242802490e+00,
        a: &[
            (1, 2.41365134159266685502369798665e-1),
            (3, -8.84549479328286085344864962717e-1),
            (4, 9.24834003261792003115737966543e-1),
        ],
    },
    // 6
    Row {
        c: 0.333333333333333333333333333333e+00,
        a: &[
            (1, 3.7037037037037037037037037037e-2),
            (4, 1.70828608729473871279604482173e-1),
            (5, 1.25467687566822425016691814123e-1),
        ],
    },
    // 7
    Row {
        c: 0.25,
        a: &[
            (1, 3.7109375e-2),
            (4, 1.70252211019544039314978060272e-1),
            (5, 6.02165389804559606850219397283e-2),
            (6, -1.7578125e-2),
        ],
    },
    // 8
    Row {
        c: 0.307692307692307692307692307692e+00,
        a: &[
            (1, 3.70920001185047927108779319836e-2),
            (4, 1.70383925712239993810214054705e-1),
            (5, 1.07262030446373284651809199168e-1),
            (6, -1.53194377486244017527936158236e-2),
            (7, 8.27378916381402288758473766002e-3),
        ],
    },
    // 9
    Row {
        c: 0.651282051282051282051282051282e+00,
        a: &[
            (1, 6.24110958716075717114429577812e-1),
            (4, -3.36089262944694129406857109825e0),
            (5, -8.68219346841726006818189891453e-1),
            (6, 2.75920996994467083049415600797e1),
            (7, 2.01540675504778934086186788979e1),
            (8, -4.34898841810699588477366255144e1),
        ],
    },
    // 10
    Row {
        c: 0.6,
        a: &[
            (1, 4.77662536438264365890433908527e-1),
            (4, -2.48811461997166764192642586468e0),
            (5, -5.90290826836842996371446475743e-1),
            (6, 2.12300514481811942347288949897e1),
            (7, 1.52792336328824235832596922938e1),
            (8, -3.32882109689848629194453265587e1),
            (9, -2.03312017085086261358222928593e-2),
        ],
    },
    // 11
    Row {
        c: 0.857142857142857142857142857142e+00,
        a: &[
            (1, -9.3714243008598732571704021658e-1),
            (4, 5.18637242884406370830023853209e0),
            (5, 1.09143734899672957818500254654e0),
            (6, -8.14978701074692612513997267357e0),
            (7, -1.85200656599969598641566180701e1),
            (8, 2.27394870993505042818970056734e1),
            (9, 2.49360555267965238987089396762e0),
            (10, -3.0467644718982195003823669022e0),
        ],
    },
    // 12
    Row {
        c: 1.0,
        a: &[
            (1, 2.27331014751653820792359768449e0),
            (4, -1.05344954667372501984066689879e1),
            (5, -2.00087205822486249909675718444e0),
            (6, -1.79589318631187989172765950534e1),
            (7, 2.79488845294199600508499808837e1),
            (8, -2.85899827713502369474065508674e0),
            (9, -8.87285693353062954433549289258e0),
            (10, 1.23605671757943030647266201528e1),
            (11, 6.43392746015763530355970484046e-1),
        ],
    },
];

/// Stages 14–16 of the continuous extension.
const DENSE_ROWS: [Row; 3] = [
    // 14
    Row {
        c: 0.1,
        a: &[
            (1, 5.61675022830479523392909219681e-2),
            (7, 2.53500210216624811088794765333e-1),
            (8, -2.46239037470802489917441475441e-1),
            (9, -1.24191423263816360469010140626e-1),
            (10, 1.5329179827876569731206322685e-1),
            (11, 8.20105229563468988491666602057e-3),
            (12, 7.56789766054569976138603589584e-3),
            (13, -8.298e-3),
        ],
    },
    // 15
    Row {
        c: 0.2,
        a: &[
            (1, 3.18346481635021405060768473261e-2),
            (6, 2.83009096723667755288322961402e-2),
            (7, 5.35419883074385676223797384372e-2),
            (8, -5.49237485713909884646569340306e-2),
            (11, -1.08347328697249322858509316994e-4),
            (12, 3.82571090835658412954920192323e-4),
            (13, -3.40465008687404560802977114492e-4),
            (14, 1.41312443674632500278074618366e-1),
        ],
    },
    // 16
    Row {
        c: 0.777777777777777777777777777778e+00,
        a: &[
            (1, -4.28896301583791923408573538692e-1),
            (6, -4.69762141536116384314449447206e0),
            (7, 7.68342119606259904184240953878e0),
            (8, 4.06898981839711007970213554331e0),
            (9, 3.56727187455281109270669543021e-1),
            (13, -1.39902416515901462129418009734e-3),
            (14, 2.9475147891527723389556272149e0),
            (15, -9.15095847217987001081870187138e0),
        ],
    },
];

/// Weights of the eighth-order solution `x1 = x + h·Σ bᵢkᵢ`.
const B: [(usize, f64); 8] = [
    (1, 5.42937341165687622380535766363e-2),
    (6, 4.45031289275240888144113950566e0),
    (7, 1.89151789931450038304281599044e0),
    (8, -5.8012039600105847814672114227e0),
    (9, 3.1116436695781989440891606237e-1),
    (10, -1.52160949662516078556178806805e-1),
    (11, 2.01365400804030348374776537501e-1),
    (12, 4.47106157277725905176885569043e-2),
];

/// Weights `b̂` of the embedded third-order solution (`err3 = h·(Σ bᵢkᵢ − Σ b̂ᵢkᵢ)`).
const BHH: [(usize, f64); 3] = [
    (1, 0.244094488188976377952755905512e+00),
    (9, 0.733846688281611857341361741547e+00),
    (12, 0.220588235294117647058823529412e-01),
];

/// Coefficients of the fifth-order error estimate `err5 = h·Σ eᵢkᵢ`.
const ER: [(usize, f64); 8] = [
    (1, 0.1312004499419488073250102996e-01),
    (6, -0.1225156446376204440720569753e+01),
    (7, -0.4957589496572501915214079952e+00),
    (8, 0.1664377182454986536961530415e+01),
    (9, -0.3503288487499736816886487290e+00),
    (10, 0.3341791187130174790297318841e+00),
    (11, 0.8192320648511571246570742613e-01),
    (12, -0.2235530786388629525884427845e-01),
];

/// Dense-output coefficients `d4..d7` of `DOP853` (rows of `D`, each over stages
/// 1, 6–16); the interpolant's 5th..8th coefficient vectors are `h·Σ dᵢkᵢ`.
const D: [[(usize, f64); 12]; 4] = [
    [
        (1, -0.84289382761090128651353491142e+01),
        (6, 0.56671495351937776962531783590e+00),
        (7, -0.30689499459498916912797304727e+01),
        (8, 0.23846676565120698287728149680e+01),
        (9, 0.21170345824450282767155149946e+01),
        (10, -0.87139158377797299206789907490e+00),
        (11, 0.22404374302607882758541771650e+01),
        (12, 0.63157877876946881815570249290e+00),
        (13, -0.88990336451333310820698117400e-01),
        (14, 0.18148505520854727256656404962e+02),
        (15, -0.91946323924783554000451984436e+01),
        (16, -0.44360363875948939664310572000e+01),
    ],
    [
        (1, 0.10427508642579134603413151009e+02),
        (6, 0.24228349177525818288430175319e+03),
        (7, 0.16520045171727028198505394887e+03),
        (8, -0.37454675472269020279518312152e+03),
        (9, -0.22113666853125306036270938578e+02),
        (10, 0.77334326684722638389603898808e+01),
        (11, -0.30674084731089398182061213626e+02),
        (12, -0.93321305264302278729567221706e+01),
        (13, 0.15697238121770843886131091075e+02),
        (14, -0.31139403219565177677282850411e+02),
        (15, -0.93529243588444783865713862664e+01),
        (16, 0.35816841486394083752465898540e+02),
    ],
    [
        (1, 0.19985053242002433820987653617e+02),
        (6, -0.38703730874935176555105901742e+03),
        (7, -0.18917813819516756882830838328e+03),
        (8, 0.52780815920542364900561016686e+03),
        (9, -0.11573902539959630126141871134e+02),
        (10, 0.68812326946963000169666922661e+01),
        (11, -0.10006050966910838403183860980e+01),
        (12, 0.77771377980534432092869265740e+00),
        (13, -0.27782057523535084065932004339e+01),
        (14, -0.60196695231264120758267380846e+02),
        (15, 0.84320405506677161018159903784e+02),
        (16, 0.11992291136182789328035130030e+02),
    ],
    [
        (1, -0.25693933462703749003312586129e+02),
        (6, -0.15418974869023643374053993627e+03),
        (7, -0.23152937917604549567536039109e+03),
        (8, 0.35763911791061412378285349910e+03),
        (9, 0.93405324183624310003907691704e+02),
        (10, -0.37458323136451633156875139351e+02),
        (11, 0.10409964950896230045147246184e+03),
        (12, 0.29840293426660503123344363579e+02),
        (13, -0.43533456590011143754432175058e+02),
        (14, 0.96324553959188282948394950600e+02),
        (15, -0.39177261675615439165231486172e+02),
        (16, -0.14972683625798562581422125276e+03),
    ],
];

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
