//! Verner's "most efficient" 7(6) pair with its interpolant.
//!
//! The method is J. H. Verner's explicit Runge–Kutta pair RKV76.IIa ("Numerically
//! optimal Runge–Kutta pairs with interpolants", Numer. Algorithms 53 (2010) 383–396): ten
//! stages give a seventh-order solution and an embedded sixth-order one; stage 11 is
//! `f(t + h, x1)`, which the next step reuses as its first; five more stages (12–16) feed
//! the interpolant. The unit tests check every order condition by its rooted tree: the
//! solution meets all 85 to order 7, the embedded one all 37 to order 6, and the
//! interpolant, at every point of the step, all 37 to order 6 and 36 of the 48 of order 7
//! (so its local error is `O(h⁷)`, one order below the step's, as with Dopri5). The coefficients are the floating-point ones Verner
//! publishes (`RKV76.IIa.Efficient.00001675585.081206.CoeffsOnlyFLOAT`, his page at Simon
//! Fraser University), each rounded to the nearest `f64` and written in its shortest
//! round-trip form; the unit tests check the order conditions they must meet. This
//! implementation is written from scratch around them, in the shape of [`super::Dop853`]
//! (the stages and the tableau rows are `integrate::stages`, shared with it).
//!
//! **Why it is here.** At rtol around 1e-8 it needs fewer evaluations than Dop853 on the
//! walkers (the kneed walker's step: ~15% fewer, at the same accuracy) and its error
//! estimate is a plain difference of two solutions, `err = ‖h·Σ (bᵢ − b̂ᵢ)kᵢ‖`, so the
//! controller exponent is `1/7`. At rtol 1e-10 and tighter Dop853's higher order wins.
//!
//! **Cost.** An accepted attempt costs 10 evaluations (stages 2–11), a rejected one 9; the
//! interpolant 5 more, evaluated only on steps something interpolates (the driver samples
//! guards on the cheap Hermite interpolant first, as for Dop853).

// The tableau (generated, one literal per line) is in `tableau.rs`; index loops mirror
// dop853.rs.
mod tableau;

use super::stages::{Stages, each_row, with_len};
use tableau::{B, DENSE_ROWS, E, QI, STEP_ROWS};

/// Stages of the last attempt and the interpolant of the last step it was built for.
#[derive(Debug, Clone)]
pub(crate) struct Vern7 {
    /// The stages (stage 11 is `f(t + h, x1)`), stored per component.
    s: Stages,
    err: Vec<f64>,
    /// The interpolated step's start `x0`, its increment `d = x1 − x0` and
    /// `r[k] = h·Σ QI[k][i] kᵢ`: `x(t + θh) = x0 + θ(d + (1 − θ)(r[0] + θ(r[1] + … + θ r[5])))`.
    x0: Vec<f64>,
    d: Vec<f64>,
    r: [Vec<f64>; 6],
}

impl Vern7 {
    pub(crate) fn new(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            s: Stages::new(n),
            err: z.clone(),
            x0: z.clone(),
            d: z.clone(),
            r: std::array::from_fn(|_| z.clone()),
        }
    }

    /// One attempted step of size `h` from `(t, x)` with `k1 = f(t, x)`: stages 2–10, the
    /// seventh-order solution in `x1`, and the error norm of the difference to the
    /// sixth-order solution (`<= 1` means accept; NaN counts as rejected); for an accepted
    /// attempt also `k_last = f(t + h, x1)` (stage 11, the next step's first). The
    /// interpolant is left to [`Self::build_dense`].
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
            each_row!(STEP_ROWS, row, S, [0, 1, 2, 3, 4, 5, 6, 7, 8], {
                self.s.eval_n(n, f, t, x, h, S + 2, row);
            });
            self.s.sum_into(n, &B, x1);
            self.s.sum_into(n, &E, &mut self.err);
            let (xs, x1, err) = (&x[..n], &mut x1[..n], &mut self.err[..n]);
            for i in 0..n {
                x1[i] = xs[i] + h * x1[i];
                err[i] *= h;
            }
            let norm = super::error_norm(&self.err[..n], x, x1, rtol, atol);
            // The estimate does not use stage 11: a rejected attempt skips it (NaN rejects).
            if norm <= 1.0 {
                f(t + h, x1, k_last);
                self.s.store_n(n, 11, k_last);
            }
            norm
        })
    }

    /// Stages 12–16 and the interpolant of the last attempted step from `(t, x)` to `x1`
    /// (its stages 1–11 are still in `k`).
    pub(crate) fn build_dense<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        x1: &[f64],
        h: f64,
    ) {
        with_len!(self.s.n, |n| {
            each_row!(DENSE_ROWS, row, S, [0, 1, 2, 3, 4], {
                self.s.eval_n(n, f, t, x, h, S + 12, row);
            });
            let (x, x1) = (&x[..n], &x1[..n]);
            let (x0, d) = (&mut self.x0[..n], &mut self.d[..n]);
            for i in 0..n {
                x0[i] = x[i];
                d[i] = x1[i] - x[i];
            }
            for (k, r) in self.r.iter_mut().enumerate() {
                self.s.sum_into(n, QI[k], r);
                for ri in &mut r[..n] {
                    *ri *= h;
                }
            }
        })
    }

    /// The interpolant at `t + θ·h` of the last step [`Self::build_dense`] ran for,
    /// `θ ∈ [0, 1]` (order 6; exact at both ends).
    pub(crate) fn dense(&self, theta: f64, out: &mut [f64]) {
        with_len!(self.s.n.min(out.len()), |n| {
            let (x0, d, out) = (&self.x0[..n], &self.d[..n], &mut out[..n]);
            let r: [&[f64]; 6] = std::array::from_fn(|k| &self.r[k][..n]);
            let t1 = 1.0 - theta;
            for i in 0..n {
                let tail = r[0][i]
                    + theta
                        * (r[1][i]
                            + theta
                                * (r[2][i]
                                    + theta * (r[3][i] + theta * (r[4][i] + theta * r[5][i]))));
                out[i] = x0[i] + theta * (d[i] + t1 * tail);
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::stages::test_problems::{gauss, kepler, observed_orders};
    use super::*;

    /// One step with tolerances so loose that it counts as accepted, and its interpolant.
    fn one_step<F: FnMut(f64, &[f64], &mut [f64])>(
        f: &mut F,
        s: &mut Vern7,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let n = x.len();
        let mut k1 = vec![0.0; n];
        f(t, x, &mut k1);
        let (mut x1, mut k11) = (vec![0.0; n], vec![0.0; n]);
        let norm = s.attempt_step(f, t, x, &k1, h, &mut x1, &mut k11, 1e30, 1e30);
        assert!(norm <= 1.0);
        s.build_dense(f, t, x, &x1, h);
        (x1, k11)
    }

    /// Every rooted tree with up to `max` nodes, as the list of its root's subtrees
    /// (indices into the list, sorted so each multiset appears once), with its order.
    fn rooted_trees(max: usize) -> Vec<(Vec<usize>, usize)> {
        let mut trees: Vec<(Vec<usize>, usize)> = vec![(vec![], 1)];
        for order in 2..=max {
            // Children multisets with orders summing to order − 1, indices non-decreasing.
            fn extend(
                trees: &[(Vec<usize>, usize)],
                left: usize,
                from: usize,
                cur: &mut Vec<usize>,
                out: &mut Vec<Vec<usize>>,
            ) {
                if left == 0 {
                    out.push(cur.clone());
                    return;
                }
                for i in from..trees.len() {
                    if trees[i].1 <= left {
                        cur.push(i);
                        extend(trees, left - trees[i].1, i, cur, out);
                        cur.pop();
                    }
                }
            }
            let mut found = Vec::new();
            extend(&trees, order - 1, 0, &mut Vec::new(), &mut found);
            trees.extend(found.into_iter().map(|c| (c, order)));
        }
        trees
    }

    #[test]
    fn tableau_meets_the_butcher_order_conditions() {
        // Σ bᵢ Φᵢ(τ) = 1/γ(τ) for every rooted tree τ: with 1 + 1 + 2 + 4 + 9 + 20 + 48 =
        // 85 trees to order 7 for the solution, 37 to order 6 for the embedded one, and
        // θ^|τ|/γ(τ) for the interpolant at every θ. A digit wrong in any coefficient
        // breaks some of these.
        let trees = rooted_trees(7);
        assert_eq!(trees.len(), 85);
        let mut a = [[0.0f64; 16]; 16];
        for (r, row) in STEP_ROWS.iter().enumerate() {
            for &(j, v) in row.a {
                a[r + 1][j - 1] = v;
            }
        }
        for &(j, v) in &B {
            a[10][j - 1] = v; // stage 11 evaluates at the solution
        }
        for (r, row) in DENSE_ROWS.iter().enumerate() {
            for &(j, v) in row.a {
                a[r + 11][j - 1] = v;
            }
        }
        // Φᵢ(τ) per stage and γ(τ), tree by tree (subtrees come first in the list).
        let mut phi: Vec<[f64; 16]> = Vec::new();
        let mut gamma: Vec<f64> = Vec::new();
        for (children, order) in &trees {
            let mut p = [1.0; 16];
            let mut g = *order as f64;
            for &ch in children {
                for i in 0..16 {
                    p[i] *= (0..16).map(|j| a[i][j] * phi[ch][j]).sum::<f64>();
                }
                g *= gamma[ch];
            }
            phi.push(p);
            gamma.push(g);
        }
        let weights =
            |w: &dyn Fn(usize) -> f64, t: usize| (0..16).map(|i| w(i + 1) * phi[t][i]).sum::<f64>();
        let b = |j: usize| B.iter().find(|t| t.0 == j).map_or(0.0, |t| t.1);
        let e = |j: usize| E.iter().find(|t| t.0 == j).map_or(0.0, |t| t.1);
        let bh = |j: usize| b(j) - e(j);
        for (t, (_, order)) in trees.iter().enumerate() {
            let (got, want) = (weights(&b, t), 1.0 / gamma[t]);
            assert!(
                (got - want).abs() < 1e-13,
                "b, tree {t} (order {order}): {got} vs {want}"
            );
            if *order <= 6 {
                let got = weights(&bh, t);
                assert!((got - want).abs() < 1e-13, "b̂, tree {t}: {got} vs {want}");
            }
        }
        // The embedded solution is of order 6 exactly: some tree of order 7 fails.
        assert!(
            (0..85)
                .filter(|&t| trees[t].1 == 7)
                .any(|t| (weights(&bh, t) - 1.0 / gamma[t]).abs() > 1e-6)
        );
        for theta in [0.1f64, 0.37, 0.5, 0.81] {
            let bt = |j: usize| -> f64 {
                let q: f64 = (0..6)
                    .map(|k| {
                        QI[k].iter().find(|t| t.0 == j).map_or(0.0, |t| t.1) * theta.powi(k as i32)
                    })
                    .sum();
                theta * b(j) + theta * (1.0 - theta) * q
            };
            let mut seventh = 0;
            for (t, (_, order)) in trees.iter().enumerate() {
                let (got, want) = (weights(&bt, t), theta.powi(*order as i32) / gamma[t]);
                if *order <= 6 {
                    let msg = format!("θ {theta}, tree {t}: {got} vs {want}");
                    assert!((got - want).abs() < 1e-12, "{msg}");
                } else if (got - want).abs() < 1e-12 {
                    seventh += 1;
                }
            }
            // Order 6 uniformly; 36 of the 48 conditions of order 7 hold as well (the 12
            // others miss by 1e-9..1e-7 at every θ inside the step, in exact arithmetic too).
            assert_eq!(seventh, 36, "θ {theta}");
        }
    }

    #[test]
    fn global_error_is_seventh_order() {
        // Fixed steps on y' = -2ty over [0, 2] (y = exp(-t²)); the observed order is a
        // little above 7 at these steps.
        let mut gauss = gauss;
        let errs: Vec<f64> = [0.25, 0.125, 0.0625]
            .iter()
            .map(|&h| {
                let mut s = Vern7::new(1);
                let mut x = vec![1.0];
                for step in 0..(2.0 / h) as usize {
                    x = one_step(&mut gauss, &mut s, step as f64 * h, &x, h).0;
                }
                (x[0] - (-4.0f64).exp()).abs()
            })
            .collect();
        let p = observed_orders(&errs);
        eprintln!("errs {errs:?} orders {p:?}");
        for p in p {
            assert!((7.0..8.2).contains(&p), "observed order {p}");
        }
    }

    #[test]
    fn interpolant_converges_and_meets_the_ends() {
        // y' = -2ty, y = exp(-t²): the largest interpolation error over a step falls like
        // h⁸ here (a linear problem does not see the order-7 conditions the interpolant
        // misses; in general its local error is O(h⁷), order 6).
        let mut gauss = gauss;
        let errs: Vec<f64> = [0.4, 0.2, 0.1]
            .iter()
            .map(|&h| {
                let t0 = 0.7;
                let mut s = Vern7::new(1);
                one_step(&mut gauss, &mut s, t0, &[(-t0 * t0).exp()], h);
                let mut out = [0.0];
                (1..50)
                    .map(|m| {
                        let theta = m as f64 / 50.0;
                        s.dense(theta, &mut out);
                        let t = t0 + theta * h;
                        (out[0] - (-t * t).exp()).abs()
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let p = observed_orders(&errs);
        eprintln!("dense errs {errs:?} orders {p:?}");
        for p in p {
            assert!(p > 7.4, "observed dense local order {p}");
        }
        // The ends: the step's start and its solution; stage 11 is f(t + h, x1).
        let e = 0.5f64;
        let x = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
        let mut s = Vern7::new(4);
        let (x1, k11) = one_step(&mut kepler, &mut s, 0.0, &x, 0.1);
        let mut out = [0.0; 4];
        s.dense(0.0, &mut out);
        assert_eq!(out, x);
        s.dense(1.0, &mut out);
        for i in 0..4 {
            assert!(
                (out[i] - x1[i]).abs() <= f64::EPSILON * x1[i].abs(),
                "{out:?}"
            );
        }
        let mut fx1 = [0.0; 4];
        kepler(0.1, &x1, &mut fx1);
        assert_eq!(fx1.to_vec(), k11);
    }

    #[test]
    fn exact_for_degree_seven_polynomials_and_the_norm_grows_like_h7() {
        // x' = 7t⁶: the seventh-order solution and the interpolant are exact.
        let mut f = |t: f64, _x: &[f64], dx: &mut [f64]| dx[0] = 7.0 * t.powi(6);
        let mut s = Vern7::new(1);
        let (t0, h) = (0.5f64, 0.7);
        let (x1, _) = one_step(&mut f, &mut s, t0, &[t0.powi(7)], h);
        assert!((x1[0] - (t0 + h).powi(7)).abs() < 1e-13);
        let mut out = [0.0];
        for m in 0..=20 {
            let theta = m as f64 / 20.0;
            s.dense(theta, &mut out);
            let exact = (t0 + theta * h).powi(7);
            assert!((out[0] - exact).abs() < 1e-13, "θ = {theta}");
        }
        // y' = y: the norm grows like h⁷ (a factor near 128 per doubling) and rejects.
        let mut g = |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = x[0];
        let (mut x1, mut k11) = ([0.0], [0.0]);
        let norms: Vec<f64> = [0.05, 0.1, 0.2, 0.4, 0.8]
            .iter()
            .map(|&h| {
                s.attempt_step(
                    &mut g,
                    0.0,
                    &[1.0],
                    &[1.0],
                    h,
                    &mut x1,
                    &mut k11,
                    1e-12,
                    1e-12,
                )
            })
            .collect();
        for w in norms.windows(2) {
            assert!((90.0..140.0).contains(&(w[1] / w[0])), "{norms:?}");
        }
        assert!(norms[0] < 1.0 && *norms.last().unwrap() > 1.0, "{norms:?}");
    }

    #[test]
    fn a_rejected_attempt_leaves_the_interpolant_alone() {
        let mut count = 0usize;
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            count += 1;
            dx[0] = x[0];
        };
        let mut s = Vern7::new(1);
        let (x1, k11) = one_step(&mut f, &mut s, 0.0, &[1.0], 0.1);
        // One evaluation for k1 (by one_step), 10 for the attempt, 5 for the interpolant;
        // the rejected attempt skips stage 11.
        let mut before = [0.0];
        s.dense(0.5, &mut before);
        let norm = s.attempt_step(
            &mut f,
            0.1,
            &x1,
            &k11,
            5.0,
            &mut [0.0],
            &mut [0.0],
            1e-6,
            1e-6,
        );
        assert!(norm > 1.0);
        assert_eq!(count, 1 + 10 + 5 + 9);
        let mut after = [0.0];
        s.dense(0.5, &mut after);
        assert_eq!(before, after);
        assert!((after[0] - 0.05f64.exp()).abs() < 1e-13);
    }
}
