//! The walker as one chain of point masses: each mass sits at `F + Σ_j c_j e(q_j)` with
//! `e(θ) = (−sin θ, cos θ)` and constant coefficients `c_j`, which gives the mass matrix,
//! the Coriolis and centrifugal vector and gravity in closed form (module docs). A
//! [`Layout`] merges coordinates (the locked knee: `q3 = q2`) or freezes them (the
//! clamped upper body); the reduced dynamics are those of the merged chain.

use super::{KneedWalkerTorso, N, Q1, QT, TorsoReaction};
use crate::hybrid::Mode;

/// Which body part a point mass belongs to (for momenta and drawing).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The stance leg's shank or thigh mass.
    StanceLeg,
    /// The hip mass.
    Hip,
    /// The swing leg's thigh or shank mass.
    SwingLeg,
    /// The torso's mass.
    Torso,
    /// An arm's mass (`q_a`: 0, `q_b`: 1).
    Arm(u8),
}

/// A point mass in world coordinates (m, m/s, Y up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// Mass (kg).
    pub m: f64,
    /// Position.
    pub pos: (f64, f64),
    /// Velocity.
    pub vel: (f64, f64),
    /// The body part.
    pub part: Part,
}

/// Number of point masses.
pub(crate) const MASSES: usize = 8;
const FROZEN: usize = usize::MAX;

/// How the six angles map to the coordinates a mode integrates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// Reduced index of each angle (`FROZEN`: held still).
    pub map: [usize; N],
    /// The angle each reduced coordinate reads.
    pub rep: [usize; N],
    /// Number of reduced coordinates.
    pub n: usize,
}

impl Layout {
    fn new(map: [usize; N]) -> Self {
        let mut rep = [0; N];
        let mut n = 0;
        for (j, &a) in map.iter().enumerate() {
            if a != FROZEN && a >= n {
                rep[a] = j;
                n = a + 1;
            }
        }
        Self { map, rep, n }
    }
    /// Reduce per-angle coefficients (or forces) by summing merged angles.
    pub fn reduce(&self, v: &[f64; N]) -> [f64; N] {
        let mut r = [0.0; N];
        for j in 0..N {
            if self.map[j] != FROZEN {
                r[self.map[j]] += v[j];
            }
        }
        r
    }
    /// Expand reduced values to the six angles (frozen angles get 0).
    pub fn expand(&self, r: &[f64; N]) -> [f64; N] {
        let mut v = [0.0; N];
        for j in 0..N {
            if self.map[j] != FROZEN {
                v[j] = r[self.map[j]];
            }
        }
        v
    }
    /// The reduced angles of the six.
    pub fn angles(&self, q: &[f64]) -> [f64; N] {
        let mut r = [0.0; N];
        for a in 0..self.n {
            r[a] = q[self.rep[a]];
        }
        r
    }
}

/// The reduced chain in one layout: `K_ab`, `G_a` (see the module docs).
pub(crate) struct Reduced {
    pub lay: Layout,
    pub k: [[f64; N]; N],
    pub gg: [f64; N],
}

impl Reduced {
    /// `M_ab = K_ab cos(θ_a − θ_b)`.
    pub fn mass_matrix(&self, th: &[f64; N]) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        for a in 0..self.lay.n {
            for b in 0..self.lay.n {
                m[a][b] = self.k[a][b] * (th[a] - th[b]).cos();
            }
        }
        m
    }
    /// `h_a = Σ_b K_ab sin(θ_a − θ_b) θ̇_b²`.
    pub fn coriolis(&self, th: &[f64; N], w: &[f64; N]) -> [f64; N] {
        let mut h = [0.0; N];
        for a in 0..self.lay.n {
            for b in 0..self.lay.n {
                h[a] += self.k[a][b] * (th[a] - th[b]).sin() * w[b] * w[b];
            }
        }
        h
    }
}

impl KneedWalkerTorso {
    /// The masses and their coefficients `c_j` on the six angles (stance foot at 0).
    pub(crate) fn masses(&self) -> [(f64, Part, [f64; N]); MASSES] {
        let w = &self.legs;
        let (l, lt, ls) = (w.leg_length(), w.thigh_length(), w.shank_length());
        [
            (w.m_s, Part::StanceLeg, [w.a1, 0.0, 0.0, 0.0, 0.0, 0.0]),
            (w.m_t, Part::StanceLeg, [ls + w.a2, 0.0, 0.0, 0.0, 0.0, 0.0]),
            (w.m_h, Part::Hip, [l, 0.0, 0.0, 0.0, 0.0, 0.0]),
            (w.m_t, Part::SwingLeg, [l, -w.b2, 0.0, 0.0, 0.0, 0.0]),
            (w.m_s, Part::SwingLeg, [l, -lt, -w.b1, 0.0, 0.0, 0.0]),
            (self.m_tor, Part::Torso, [l, 0.0, 0.0, self.l_tor, 0.0, 0.0]),
            (
                self.m_arm,
                Part::Arm(0),
                [l, 0.0, 0.0, self.l_sh, -self.l_arm, 0.0],
            ),
            (
                self.m_arm,
                Part::Arm(1),
                [l, 0.0, 0.0, self.l_sh, 0.0, -self.l_arm],
            ),
        ]
    }

    /// The swing foot's coefficients.
    pub(crate) fn swing_foot_coeffs(&self) -> [f64; N] {
        let w = &self.legs;
        [
            w.leg_length(),
            -w.thigh_length(),
            -w.shank_length(),
            0.0,
            0.0,
            0.0,
        ]
    }

    /// The layout of `mode` (knee merged when locked, upper body frozen when clamped).
    pub(crate) fn layout(&self, mode: Mode) -> Layout {
        let locked = Self::is_knee_locked(mode);
        let map = match (locked, self.clamped) {
            (false, false) => [0, 1, 2, 3, 4, 5],
            (true, false) => [0, 1, 1, 2, 3, 4],
            (false, true) => [0, 1, 2, FROZEN, FROZEN, FROZEN],
            (true, true) => [0, 1, 1, FROZEN, FROZEN, FROZEN],
        };
        Layout::new(map)
    }

    /// The reduced chain of `mode`.
    pub(crate) fn reduced(&self, mode: Mode) -> Reduced {
        let lay = self.layout(mode);
        let mut k = [[0.0; N]; N];
        let mut gg = [0.0; N];
        for (m, _, c) in self.masses() {
            let c = lay.reduce(&c);
            for a in 0..lay.n {
                gg[a] += m * c[a];
                for b in 0..lay.n {
                    k[a][b] += m * c[a] * c[b];
                }
            }
        }
        Reduced { lay, k, gg }
    }

    /// The generalised forces on the six angles at state `x` with inputs `u`: the torso's
    /// control and damping (with its reaction), the shoulder dampers, and `u`.
    pub fn generalised_forces(&self, x: &[f64], u: &[f64]) -> [f64; N] {
        let mut f = [0.0; N];
        for (j, fj) in f.iter_mut().enumerate() {
            *fj = u.get(j).copied().unwrap_or(0.0);
        }
        let tau = self.torso_torque(x);
        f[QT] += tau;
        if self.reaction == TorsoReaction::Stance {
            f[Q1] -= tau;
        }
        for arm in [4, 5] {
            let t = -self.d_arm * (x[N + arm] - x[N + QT]);
            f[arm] += t;
            f[QT] -= t;
        }
        f
    }

    /// The torso torque `u_t = −k m l g sin q_t − d q̇_t` (N·m).
    pub fn torso_torque(&self, x: &[f64]) -> f64 {
        -self.k_tor * self.m_tor * self.l_tor * self.legs.g * x[QT].sin() - self.d_tor * x[N + QT]
    }

    /// The angular accelerations `q̈` (six) in `mode` at state `x` with inputs `u`:
    /// `M_r θ̈ = f_r − h − N_r` on the reduced coordinates, expanded (a locked shank
    /// follows its thigh, a frozen angle does not move).
    pub fn accelerations(&self, mode: Mode, x: &[f64], u: &[f64]) -> [f64; N] {
        let r = self.reduced(mode);
        let lay = r.lay;
        let th = lay.angles(&x[..N]);
        let w = lay.angles(&x[N..2 * N]);
        let f = lay.reduce(&self.generalised_forces(x, u));
        let m = r.mass_matrix(&th);
        let h = r.coriolis(&th, &w);
        let mut b = [0.0; N];
        for a in 0..lay.n {
            b[a] = f[a] - h[a] + self.legs.g * r.gg[a] * th[a].sin();
        }
        let acc = solve(m, b, lay.n);
        lay.expand(&acc)
    }

    /// The full (knee-free layout) mass matrix `M(q)` on the six angles (frozen angles'
    /// rows zero when clamped).
    pub fn mass_matrix(&self, q: &[f64]) -> [[f64; N]; N] {
        let r = self.reduced(Self::KNEE_FREE);
        let m = r.mass_matrix(&r.lay.angles(q));
        let mut full = [[0.0; N]; N];
        for (row, &a) in full.iter_mut().zip(&r.lay.map) {
            for (cell, &b) in row.iter_mut().zip(&r.lay.map) {
                if a != FROZEN && b != FROZEN {
                    *cell = m[a][b];
                }
            }
        }
        full
    }

    /// Gravity's potential `V(q)` relative to the stance foot (J), without the shaping.
    pub fn gravity_potential(&self, q: &[f64]) -> f64 {
        let mut v = 0.0;
        for (m, _, c) in self.masses() {
            for j in 0..N {
                v += m * c[j] * q[j].cos();
            }
        }
        self.legs.g * v
    }

    /// The shaping potential `−k m_tor l_tor g cos q_t` (J) the control adds to the torso.
    pub fn shaping_potential(&self, q: &[f64]) -> f64 {
        -self.k_tor * self.m_tor * self.l_tor * self.legs.g * q[QT].cos()
    }

    /// Kinetic energy (J) in `mode`.
    pub fn kinetic_energy(&self, mode: Mode, x: &[f64]) -> f64 {
        let r = self.reduced(mode);
        let th = r.lay.angles(&x[..N]);
        let w = r.lay.angles(&x[N..2 * N]);
        let m = r.mass_matrix(&th);
        let mut t = 0.0;
        for a in 0..r.lay.n {
            for b in 0..r.lay.n {
                t += 0.5 * w[a] * m[a][b] * w[b];
            }
        }
        t
    }

    /// The point masses in world coordinates at `(mode, x)` (stance foot at `x_foot`
    /// along the slope).
    pub fn point_masses(&self, mode: Mode, x: &[f64]) -> Vec<PointMass> {
        let foot = self.stance_foot(x);
        let (q, qd) = self.angles_and_rates(mode, x);
        self.masses()
            .iter()
            .map(|&(m, part, c)| {
                let (pos, vel) = chain_point(&c, &q, &qd, foot);
                PointMass { m, pos, vel, part }
            })
            .collect()
    }

    /// The stance foot in world coordinates.
    pub fn stance_foot(&self, x: &[f64]) -> (f64, f64) {
        let (sg, cg) = self.legs.slope.sin_cos();
        (x[Self::X_FOOT] * cg, -x[Self::X_FOOT] * sg)
    }

    /// The six angles and rates with the locked knee's shank on its thigh.
    pub(crate) fn angles_and_rates(&self, mode: Mode, x: &[f64]) -> ([f64; N], [f64; N]) {
        let mut q = [0.0; N];
        let mut qd = [0.0; N];
        q.copy_from_slice(&x[..N]);
        qd.copy_from_slice(&x[N..2 * N]);
        if Self::is_knee_locked(mode) {
            q[2] = q[1];
            qd[2] = qd[1];
        }
        if self.clamped {
            qd[3..].fill(0.0);
        }
        (q, qd)
    }
}

/// Position and velocity of the point `from + Σ c_j e(q_j)`.
pub(crate) fn chain_point(
    c: &[f64; N],
    q: &[f64; N],
    qd: &[f64; N],
    from: (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let (mut p, mut v) = (from, (0.0, 0.0));
    for j in 0..N {
        let (s, co) = q[j].sin_cos();
        p.0 -= c[j] * s;
        p.1 += c[j] * co;
        v.0 -= c[j] * co * qd[j];
        v.1 -= c[j] * s * qd[j];
    }
    (p, v)
}

/// Solve the first `n` rows of `m x = b` (Gaussian elimination with partial pivoting).
pub(crate) fn solve<const S: usize>(mut m: [[f64; S]; S], mut b: [f64; S], n: usize) -> [f64; S] {
    for col in 0..n {
        let mut piv = col;
        for r in col + 1..n {
            if m[r][col].abs() > m[piv][col].abs() {
                piv = r;
            }
        }
        m.swap(col, piv);
        b.swap(col, piv);
        let d = m[col][col];
        for r in col + 1..n {
            let f = m[r][col] / d;
            if f != 0.0 {
                let pivot_row = m[col];
                for (x, p) in m[r][col..n].iter_mut().zip(&pivot_row[col..n]) {
                    *x -= f * p;
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0.0; S];
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= m[r][c] * x[c];
        }
        x[r] = s / m[r][r];
    }
    x
}
