//! The strikes: the knee strike keeps `Sᵀ M q̇` (the momenta of the merged chain); the
//! heel strike is solved in extended coordinates (the old stance foot free, the impulse
//! at the new foot only), which keeps every angular momentum the module docs list.

use super::chain::solve;
use super::{KneedWalkerTorso, N};

/// Extended system size: two foot coordinates, up to six angles, two multipliers.
const E: usize = N + 4;

impl KneedWalkerTorso {
    /// The angle rates (six, locked layout: `q̇3 = q̇2`) just after a knee strike from the
    /// knee-free state `x`.
    pub fn knee_strike_rates(&self, x: &[f64]) -> [f64; N] {
        let free = self.reduced(Self::KNEE_FREE);
        let th = free.lay.angles(&x[..N]);
        let w = free.lay.angles(&x[N..2 * N]);
        let m = free.mass_matrix(&th);
        // Momenta of the knee-free chain, on the six angles, then summed as the locked
        // chain merges them.
        let mut p = [0.0; N];
        for a in 0..free.lay.n {
            for b in 0..free.lay.n {
                p[a] += m[a][b] * w[b];
            }
        }
        let locked = self.reduced(Self::KNEE_LOCKED);
        let pr = locked.lay.reduce(&free.lay.expand(&p));
        let mut q = [0.0; N];
        q.copy_from_slice(&x[..N]);
        q[2] = q[1];
        let ml = locked.mass_matrix(&locked.lay.angles(&q));
        let mut out = locked.lay.expand(&solve(ml, pr, locked.lay.n));
        out[2] = out[1];
        out
    }

    /// The angle rates (six, old labels) just after a heel strike at the knee-locked
    /// state `x`, before the legs are relabelled, and the old stance foot's velocity.
    pub fn heel_strike_rates(&self, x: &[f64]) -> ([f64; N], (f64, f64)) {
        let r = self.reduced(Self::KNEE_LOCKED);
        let lay = r.lay;
        let n = lay.n;
        let (q, qd) = self.angles_and_rates(Self::KNEE_LOCKED, x);
        let th = lay.angles(&q);
        let w = lay.angles(&qd);
        // Extended mass matrix on (x_F, y_F, θ): masses at F + Σ c_a e(θ_a).
        let mut me = [[0.0; E]; E];
        let mut total = 0.0;
        for (m, _, c) in self.masses() {
            total += m;
            let c = lay.reduce(&c);
            for a in 0..n {
                let (s, co) = th[a].sin_cos();
                // d/dθ e(θ) = (−cos θ, −sin θ).
                me[0][2 + a] += m * c[a] * -co;
                me[1][2 + a] += m * c[a] * -s;
            }
        }
        me[0][0] = total;
        me[1][1] = total;
        let mr = r.mass_matrix(&th);
        for a in 0..n {
            me[2 + a][0] = me[0][2 + a];
            me[2 + a][1] = me[1][2 + a];
            for b in 0..n {
                me[2 + a][2 + b] = mr[a][b];
            }
        }
        // Right side M_e ż⁻ with the old stance foot still.
        let mut rhs = [0.0; E];
        for i in 0..n + 2 {
            for a in 0..n {
                rhs[i] += me[i][2 + a] * w[a];
            }
        }
        // The new foot's velocity Jacobian J_P = [I2, c_P e'(θ)]; the system
        // [[M_e, −J_Pᵀ], [J_P, 0]] [ż⁺; Λ] = [M_e ż⁻; 0].
        let cp = lay.reduce(&self.swing_foot_coeffs());
        let mut big = [[0.0; E]; E];
        for i in 0..n + 2 {
            big[i][..n + 2].copy_from_slice(&me[i][..n + 2]);
        }
        let mut jp = [[0.0; E]; 2];
        jp[0][0] = 1.0;
        jp[1][1] = 1.0;
        for a in 0..n {
            let (s, co) = th[a].sin_cos();
            jp[0][2 + a] = -cp[a] * co;
            jp[1][2 + a] = -cp[a] * s;
        }
        for k in 0..2 {
            for i in 0..n + 2 {
                big[n + 2 + k][i] = jp[k][i];
                big[i][n + 2 + k] = -jp[k][i];
            }
        }
        let z = solve(big, rhs, n + 4);
        let mut wr = [0.0; N];
        wr[..n].copy_from_slice(&z[2..n + 2]);
        let mut out = lay.expand(&wr);
        out[2] = out[1];
        (out, (z[0], z[1]))
    }

    /// The state just after a heel strike at the knee-locked state `x` whose swing foot is
    /// `s` ahead along the slope: rates from [`Self::heel_strike_rates`], the legs
    /// relabelled (`q⁺ = [q2, q1, q1, ...]`), the foot advanced, the step clock reset.
    pub fn heel_strike_state(&self, x: &[f64], s: f64, xp: &mut [f64]) {
        let (w, _) = self.heel_strike_rates(x);
        xp.copy_from_slice(&x[..Self::DIM]);
        xp[0] = x[1];
        xp[1] = x[0];
        xp[2] = x[0];
        xp[N] = w[1];
        xp[N + 1] = w[0];
        xp[N + 2] = w[0];
        xp[N + 3..2 * N].copy_from_slice(&w[3..N]);
        xp[Self::X_FOOT] = x[Self::X_FOOT] + s;
        xp[Self::STEP_TIME] = 0.0;
    }
}
