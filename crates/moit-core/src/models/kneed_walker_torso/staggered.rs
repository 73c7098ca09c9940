//! The thesis's branch decomposition (8.3, eq. before fig. 8.12) as an integrator: the
//! legs block `(q1, q2, q3)` and the upper-body block `(q_t, q_a, q_b)`, each advanced
//! over a step with the other's state and acceleration held as inputs (the coupling
//! terms `M_LU q̈_U`, `K_LU sin(θ_L − θ_U) θ̇_U²` and their mirror images), the legs
//! first, then the upper body with the legs' new values. Holding the inputs over a step
//! makes it first order: tests/thesis_8_3_torso.rs halves `dt` and sees the error halve
//! against [`rk4_run`] of the exact coupled flow.
//!
//! ```
//! use moit_core::models::KneedWalkerTorso;
//! use moit_core::models::kneed_walker_torso::{rk4_run, staggered_run};
//! let w = KneedWalkerTorso::default();
//! let (mode, mut x) = w.default_initial();
//! x[3] = 0.05;
//! let exact = rk4_run(&w, mode, &x, 0.1, 1e-4);
//! let e1 = staggered_run(&w, mode, &x, 0.1, 0.004).distance(&exact);
//! let e2 = staggered_run(&w, mode, &x, 0.1, 0.002).distance(&exact);
//! assert!(e2 < e1 && e1 / e2 > 1.5, "{e1} {e2}");
//! ```

use super::chain::solve;
use super::{KneedWalkerTorso, N};
use crate::hybrid::{HybridSystem, Mode};

/// The end state of a run of [`staggered_run`] or [`rk4_run`].
#[derive(Debug, Clone, PartialEq)]
pub struct StaggeredResult {
    /// The state at the end (the walker's layout).
    pub x: Vec<f64>,
}

impl StaggeredResult {
    /// The largest difference of the angles and rates from `other`'s.
    pub fn distance(&self, other: &StaggeredResult) -> f64 {
        self.x[..2 * N]
            .iter()
            .zip(&other.x[..2 * N])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }
}

/// The exact coupled flow of `mode` from `x0` for `t_end` s, classic Runge-Kutta with
/// step `dt` (no events: pick a window inside one phase).
pub fn rk4_run(
    w: &KneedWalkerTorso,
    mode: Mode,
    x0: &[f64],
    t_end: f64,
    dt: f64,
) -> StaggeredResult {
    let steps = (t_end / dt).round().max(1.0) as usize;
    let h = t_end / steps as f64;
    let mut x = x0.to_vec();
    let f = |x: &[f64]| {
        let mut dx = vec![0.0; x.len()];
        w.flow(mode, 0.0, x, &[], &mut dx);
        dx
    };
    for _ in 0..steps {
        x = rk4(&x, h, &f);
    }
    StaggeredResult { x }
}

/// The staggered two-block integration of `mode` from `x0` for `t_end` s with step `dt`
/// (see the module docs); each block's own step is classic Runge-Kutta.
pub fn staggered_run(
    w: &KneedWalkerTorso,
    mode: Mode,
    x0: &[f64],
    t_end: f64,
    dt: f64,
) -> StaggeredResult {
    let steps = (t_end / dt).round().max(1.0) as usize;
    let h = t_end / steps as f64;
    let mut x = x0.to_vec();
    let legs: Vec<usize> = (0..3).collect();
    let upper: Vec<usize> = (3..N).collect();
    let mut acc = w.accelerations(mode, &x, &[]);
    for _ in 0..steps {
        for block in [&legs, &upper] {
            let held = x.clone();
            let held_acc = acc;
            let f = |y: &[f64]| {
                let mut full = held.clone();
                for (k, &j) in block.iter().enumerate() {
                    full[j] = y[k];
                    full[N + j] = y[block.len() + k];
                }
                let a = block_accelerations(w, mode, &full, block, &held_acc);
                let mut dy = vec![0.0; 2 * block.len()];
                for (k, &j) in block.iter().enumerate() {
                    dy[k] = full[N + j];
                    dy[block.len() + k] = a[j];
                }
                dy
            };
            let mut y: Vec<f64> = block.iter().map(|&j| x[j]).collect();
            y.extend(block.iter().map(|&j| x[N + j]));
            let y = rk4(&y, h, &f);
            for (k, &j) in block.iter().enumerate() {
                x[j] = y[k];
                x[N + j] = y[block.len() + k];
            }
            // The block's new acceleration, the other block's input for its step.
            let a = block_accelerations(w, mode, &x, block, &held_acc);
            for &j in block {
                acc[j] = a[j];
            }
        }
        if KneedWalkerTorso::is_knee_locked(mode) {
            x[2] = x[1];
            x[N + 2] = x[N + 1];
        }
        x[KneedWalkerTorso::STEP_TIME] += h;
    }
    StaggeredResult { x }
}

/// The accelerations of the angles in `block` at `x`, the other angles' accelerations
/// `other` taken as given: `M_BB q̈_B = (f − h + g G sin θ)_B − M_BO q̈_O`.
fn block_accelerations(
    w: &KneedWalkerTorso,
    mode: Mode,
    x: &[f64],
    block: &[usize],
    other: &[f64; N],
) -> [f64; N] {
    let r = w.reduced(mode);
    let lay = r.lay;
    let th = lay.angles(&x[..N]);
    let wd = lay.angles(&x[N..2 * N]);
    let f = lay.reduce(&w.generalised_forces(x, &[]));
    let m = r.mass_matrix(&th);
    let h = r.coriolis(&th, &wd);
    let ao = lay.angles(other);
    // The block's reduced coordinates (a locked shank's merged into its thigh).
    let mut ins = [false; N];
    for &j in block {
        if lay.map[j] < N {
            ins[lay.map[j]] = true;
        }
    }
    let idx: Vec<usize> = (0..lay.n).filter(|&a| ins[a]).collect();
    let mut mb = [[0.0; N]; N];
    let mut b = [0.0; N];
    for (p, &a) in idx.iter().enumerate() {
        b[p] = f[a] - h[a] + w.legs.g * r.gg[a] * th[a].sin();
        for c in 0..lay.n {
            if !ins[c] {
                b[p] -= m[a][c] * ao[c];
            }
        }
        for (s, &c) in idx.iter().enumerate() {
            mb[p][s] = m[a][c];
        }
    }
    let sol = solve(mb, b, idx.len());
    let mut red = [0.0; N];
    for (p, &a) in idx.iter().enumerate() {
        red[a] = sol[p];
    }
    let full = lay.expand(&red);
    let mut out = *other;
    for &j in block {
        out[j] = full[j];
    }
    out
}

fn rk4(y: &[f64], h: f64, f: &impl Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, d)| x + s * d).collect()
    };
    let k1 = f(y);
    let k2 = f(&add(y, &k1, 0.5 * h));
    let k3 = f(&add(y, &k2, 0.5 * h));
    let k4 = f(&add(y, &k3, h));
    (0..y.len())
        .map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}
