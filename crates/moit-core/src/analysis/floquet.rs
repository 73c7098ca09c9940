//! Floquet multipliers (the eigenvalues of a map's Jacobian) and the linearisation of
//! equilibria.
//!
//! ```text
//!   multipliers:  eig DP(y*), largest modulus first; a cycle is stable when all |λ| < 1
//!   equilibrium:  J = ∂f/∂x by central differences (h = 1e-6 · max(|x_c|, 1));
//!                 Re λ < 0 for all λ: attractor, > 0 for all: repeller, both: saddle
//! ```

use nalgebra::DMatrix;

use crate::hybrid::{HybridSystem, Mode};

/// Eigenvalues `(re, im)` of a square matrix, largest modulus first (empty for a
/// matrix that is not square).
pub fn multipliers_of(m: &DMatrix<f64>) -> Vec<(f64, f64)> {
    if !m.is_square() {
        return Vec::new();
    }
    let mut eig: Vec<(f64, f64)> = m
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    eig.sort_by(|a, b| {
        b.0.hypot(b.1)
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    });
    eig
}

/// Jacobian of the flow `∂f/∂x` at `(mode, x)` with input `u`, by central differences.
pub fn linearize<S: HybridSystem + ?Sized>(
    system: &S,
    mode: Mode,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> DMatrix<f64> {
    let n = x.len();
    let mut j = DMatrix::zeros(n, n);
    let mut xp = x.to_vec();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        let h = 1e-6 * x[c].abs().max(1.0);
        xp[c] = x[c] + h;
        system.flow(mode, t, &xp, u, &mut fp);
        xp[c] = x[c] - h;
        system.flow(mode, t, &xp, u, &mut fm);
        xp[c] = x[c];
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// Qualitative type of an equilibrium from the eigenvalues of its linearisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EquilibriumKind {
    /// All eigenvalues in the open left half plane.
    Attractor,
    /// All eigenvalues in the open right half plane.
    Repeller,
    /// Eigenvalues on both sides.
    Saddle,
    /// Some eigenvalue on the imaginary axis (a centre, or degenerate).
    Marginal,
}

/// Classify an equilibrium of `system` at `x` (the flow should vanish there).
pub fn classify_equilibrium<S: HybridSystem + ?Sized>(
    system: &S,
    mode: Mode,
    x: &[f64],
    u: &[f64],
) -> EquilibriumKind {
    let eig = multipliers_of(&linearize(system, mode, 0.0, x, u));
    let eps = 1e-7;
    let neg = eig.iter().filter(|e| e.0 < -eps).count();
    let pos = eig.iter().filter(|e| e.0 > eps).count();
    match (neg, pos) {
        (n, 0) if n == eig.len() => EquilibriumKind::Attractor,
        (0, p) if p == eig.len() => EquilibriumKind::Repeller,
        (n, p) if n > 0 && p > 0 && n + p == eig.len() => EquilibriumKind::Saddle,
        _ => EquilibriumKind::Marginal,
    }
}
