//! Resistive-force-theory (RFT) water for a planar swimming chain: drag only, no inertia.
//!
//! # The body
//!
//! A chain of `n + 1` rigid links of equal length `l` (`n` joints, body length
//! `L = (n + 1) l`). Link 0 is the head; joint `i` sits between links `i` and `i + 1` and
//! `q_i` is the counter-clockwise bend of link `i + 1` relative to link `i`. With the
//! relative link angles `a_0 = 0`, `a_k = Σ_{i<k} q_i`, the body frame is the centre of
//! mass `(x, y)` (the mean of the link centres: the links weigh the same) and the mean
//! absolute link angle `psi`, so link `k` points along `θ_k = psi + a_k - mean(a)`. Its
//! unit tangent `t_k = (cos θ_k, sin θ_k)` points forward (towards the head), its normal is
//! `n_k = z × t_k`, and the centre of link `k + 1` lies `l/2 (t_k + t_{k+1})` behind the
//! centre of link `k`.
//!
//! # The water
//!
//! Each element of a link feels a drag per unit length proportional to its velocity but
//! anisotropic, `f = -(c_axial (v·t) t + c_lateral (v·n) n)`: the local, linear drag law of
//! resistive force theory (Gray & Hancock 1955, *J. Exp. Biol.* 32, 802-814). For a slender
//! filament the ratio `c_lateral / c_axial` tends to 2 (Gray & Hancock 1955; Lighthill
//! 1976, *SIAM Review* 18, 161-230); the tests use 3, inside the range 2 to 50 that models
//! of snakes and fish in granular and viscous media use. Integrated over a link of centre
//! velocity `v_k` and angular rate `w_k`, the drag is the force
//! `F_k = -l (c_axial (v_k·t_k) t_k + c_lateral (v_k·n_k) n_k)` and the torque about the
//! link's centre `-c_lateral l³ w_k / 12` (the lateral drag of the rotation, integrated
//! over `s ∈ [-l/2, l/2]`).
//!
//! # Why the balance is solved, not integrated
//!
//! At low Reynolds number the body has no inertia: at every instant the total drag force
//! and the total drag torque about the centre of mass vanish. Given the shape `q`, its
//! rate `q̇` and the heading `psi`, link `k` moves at
//! `v_k = (vx, vy) + psi_dot z × r_k + u_k` (its centre `r_k` relative to the centre of
//! mass and `u_k`, the velocity the shape change alone gives it) and turns at
//! `w_k = psi_dot + ȧ_k - mean(ȧ)`. The drag is linear in the velocities, so the balance
//! is a 3×3 linear system for the body velocity `(vx, vy, psi_dot)`, solved afresh at
//! every flow evaluation. A model with mass `m` per link would instead integrate a stiff
//! body whose velocity relaxes to this balance with the time constant `m / (c_lateral l)`:
//! explicit integrators would need steps below that time constant to stay stable. Solving
//! the balance exactly is the zero-inertia limit of that relaxation, so the position and
//! heading `(x, y, psi)` follow a smooth first-order flow that is stable at any step the
//! prescribed shape allows. The system matrix is the body's resistance matrix, symmetric
//! and positive semidefinite; it is singular only in a degenerate case (no axial drag and a
//! straight body, which could then slide freely along itself), where the minimum-norm
//! solution is taken: it still balances the drag exactly, because the right-hand side of a
//! positive-semidefinite resistance matrix always lies in its range.
//!
//! Because the drag is linear in the velocities and there is no inertia, the body velocity
//! is linear in `q̇` (Stokes flow): the path a stroke traces does not depend on how fast it
//! is played, and a reciprocal stroke goes nowhere (Purcell 1977, "Life at low Reynolds
//! number", *Am. J. Phys.* 45, 3-11). With isotropic drag the force balance reads
//! `Σ v_k = 0`, which is `(vx, vy) = 0`: only anisotropy lets the body swim.
//!
//! # Measured
//!
//! For 8 joints, `c_lateral / c_axial = 3` and the wave `q_i = A sin(ω t - i 2π/8)`
//! travelling from head to tail, the body swims head first (the tests check each number):
//!
//! - at `A = 0.3` rad it advances 0.0869 body lengths per period;
//! - at small amplitude the advance per period is `K A²` body lengths with `K ≈ 1.17`
//!   (measured at `A = 0.05`);
//! - adding a constant bend `b > 0` to every joint (the tail curled counter-clockwise
//!   relative to the head) turns the swimmer clockwise, `mean(psi_dot) < 0`: each link
//!   swims roughly along its own tangent, so the head follows the arc the body lies on, and
//!   going from the tail towards the head that arc turns clockwise.

use nalgebra::Matrix3;

use crate::Error;

/// The largest number of joints a [`Water`] supports: the work arrays of every evaluation
/// live on the stack, sized for this many joints, so no call allocates.
pub const MAX_JOINTS: usize = 32;

/// Links of the largest chain.
const MAX_LINKS: usize = MAX_JOINTS + 1;

/// The RFT water around a planar chain of `joints + 1` equal links (see the module docs).
///
/// ```
/// use moit_core::models::fish::water::Water;
///
/// // 8 joints, a body 1 m long, lateral drag three times the axial drag.
/// let water = Water::new(8, 1.0, 1.0, 3.0).unwrap();
/// let q = [0.1, 0.2, 0.1, -0.1, -0.2, -0.1, 0.1, 0.2];
/// let q_dot = [0.3, 0.0, -0.3, -0.4, 0.0, 0.3, 0.4, 0.0];
/// let [vx, vy, psi_dot] = water.body_velocity(&q, &q_dot, 0.0);
/// assert!(vx.is_finite() && vy.is_finite() && psi_dot.is_finite());
/// // A shape that does not change does not move.
/// assert_eq!(water.body_velocity(&q, &[0.0; 8], 0.0), [0.0; 3]);
/// assert!(water.power(&q, &q_dot, 0.0) > 0.0);
/// let mut spine = Vec::new();
/// water.spine(&q, 0.0, 0.0, 0.0, &mut spine);
/// assert_eq!(spine.len(), 8 + 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// Number of joints `n` (`1..=MAX_JOINTS`); the chain has `n + 1` links.
    pub joints: usize,
    /// Length of one link `l` (m): the body length over `joints + 1`.
    pub link: f64,
    /// Axial drag coefficient per unit length (N s/m²).
    pub c_axial: f64,
    /// Lateral drag coefficient per unit length (N s/m²).
    pub c_lateral: f64,
}

/// Positions and shape-induced velocities of the links, in world axes, relative to the
/// centre of mass: the stack work arrays of one evaluation.
#[derive(Clone, Copy)]
struct Links {
    /// Number of links `n + 1`.
    count: usize,
    /// Unit tangents `t_k`, pointing towards the head.
    tangent: [[f64; 2]; MAX_LINKS],
    /// Link centres `r_k` relative to the centre of mass.
    centre: [[f64; 2]; MAX_LINKS],
    /// Velocities `u_k` of the centres from the shape change alone (at zero body velocity).
    shape_velocity: [[f64; 2]; MAX_LINKS],
    /// Angular rates `ȧ_k - mean(ȧ)` from the shape change alone.
    shape_rate: [f64; MAX_LINKS],
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// `z × a`: `a` turned a quarter turn counter-clockwise.
fn perp(a: [f64; 2]) -> [f64; 2] {
    [-a[1], a[0]]
}

/// `a × b`, the z component.
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Subtract the mean of the first `count` entries from each of them.
fn centre_on_mean(points: &mut [[f64; 2]], count: usize) {
    let mut mean = [0.0; 2];
    for p in &points[..count] {
        mean[0] += p[0];
        mean[1] += p[1];
    }
    mean[0] /= count as f64;
    mean[1] /= count as f64;
    for p in &mut points[..count] {
        p[0] -= mean[0];
        p[1] -= mean[1];
    }
}

/// Relative link angles `a_k - mean(a)` (`a_0 = 0`, `a_k = Σ_{i<k} q_i`) of `q.len() + 1`
/// links.
fn centred_angles(q: &[f64]) -> [f64; MAX_LINKS] {
    let count = q.len() + 1;
    let mut a = [0.0; MAX_LINKS];
    for (k, qk) in q.iter().enumerate() {
        a[k + 1] = a[k] + qk;
    }
    let mean = a[..count].iter().sum::<f64>() / count as f64;
    for ak in &mut a[..count] {
        *ak -= mean;
    }
    a
}

/// Solve the symmetric positive-semidefinite 3×3 system `m x = b`: by Cholesky when it is
/// well conditioned, else by the minimum-norm pseudo-inverse (the singular case of the
/// module docs). The caller scales the unknowns to one unit so the test is meaningful.
fn solve_psd(m: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let tol = 1e-12 * (m[0][0] + m[1][1] + m[2][2]);
    let l11 = m[0][0];
    if l11 > tol {
        let l11 = l11.sqrt();
        let l21 = m[1][0] / l11;
        let l31 = m[2][0] / l11;
        let d2 = m[1][1] - l21 * l21;
        if d2 > tol {
            let l22 = d2.sqrt();
            let l32 = (m[2][1] - l31 * l21) / l22;
            let d3 = m[2][2] - l31 * l31 - l32 * l32;
            if d3 > tol {
                let l33 = d3.sqrt();
                let y0 = b[0] / l11;
                let y1 = (b[1] - l21 * y0) / l22;
                let y2 = (b[2] - l31 * y0 - l32 * y1) / l33;
                let x2 = y2 / l33;
                let x1 = (y1 - l32 * x2) / l22;
                let x0 = (y0 - l21 * x1 - l31 * x2) / l11;
                return [x0, x1, x2];
            }
        }
    }
    let eigen = Matrix3::from_fn(|i, j| m[i][j]).symmetric_eigen();
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |a, &e| a.max(e));
    let mut x = [0.0; 3];
    for (i, &lambda) in eigen.eigenvalues.iter().enumerate() {
        if lambda > 1e-12 * largest {
            let v = eigen.eigenvectors.column(i);
            let along = (v[0] * b[0] + v[1] * b[1] + v[2] * b[2]) / lambda;
            for (xj, vj) in x.iter_mut().zip(v.iter()) {
                *xj += along * vj;
            }
        }
    }
    x
}

impl Water {
    /// A chain of `joints` joints and `joints + 1` equal links making a body
    /// `body_length` long, in water of axial and lateral drag `c_axial` and `c_lateral`
    /// (N s/m², per unit length of body).
    ///
    /// The errors name the parameter keys: `params.joints` outside `1..=MAX_JOINTS`,
    /// `params.body_length` not positive, `params.drag_axial` or `params.drag_lateral`
    /// negative (or not finite), or both drags zero (reported on `params.drag_lateral`).
    pub fn new(
        joints: usize,
        body_length: f64,
        c_axial: f64,
        c_lateral: f64,
    ) -> Result<Self, Error> {
        if joints == 0 || joints > MAX_JOINTS {
            return Err(Error::OutOfRange {
                field: "params.joints".into(),
                value: joints as f64,
                range: format!("[1, {MAX_JOINTS}]"),
            });
        }
        if !(body_length.is_finite() && body_length > 0.0) {
            return Err(Error::OutOfRange {
                field: "params.body_length".into(),
                value: body_length,
                range: "(0, inf) m".into(),
            });
        }
        for (key, value) in [("drag_axial", c_axial), ("drag_lateral", c_lateral)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::OutOfRange {
                    field: format!("params.{key}"),
                    value,
                    range: "[0, inf) N s/m^2".into(),
                });
            }
        }
        if c_axial == 0.0 && c_lateral == 0.0 {
            return Err(Error::OutOfRange {
                field: "params.drag_lateral".into(),
                value: c_lateral,
                range: "(0, inf) N s/m^2 when params.drag_axial is 0".into(),
            });
        }
        Ok(Self {
            joints,
            link: body_length / (joints + 1) as f64,
            c_axial,
            c_lateral,
        })
    }

    /// Body length `(joints + 1) l` (m).
    pub fn body_length(&self) -> f64 {
        self.link * (self.joints + 1) as f64
    }

    /// Panics unless `q` has `joints` entries and `joints` fits the work arrays.
    fn check(&self, q: &[f64]) {
        assert!(
            self.joints <= MAX_JOINTS && q.len() == self.joints,
            "fish water: expected {} joint values (at most {MAX_JOINTS}), got {}",
            self.joints,
            q.len()
        );
    }

    /// The tangents and the centres (relative to the centre of mass) of the links of
    /// shape `q` at heading `psi`; the shape rates are left zero.
    fn geometry(&self, q: &[f64], psi: f64) -> Links {
        self.check(q);
        let count = q.len() + 1;
        let a = centred_angles(q);
        let mut links = Links {
            count,
            tangent: [[0.0; 2]; MAX_LINKS],
            centre: [[0.0; 2]; MAX_LINKS],
            shape_velocity: [[0.0; 2]; MAX_LINKS],
            shape_rate: [0.0; MAX_LINKS],
        };
        let half = 0.5 * self.link;
        for (k, ak) in a[..count].iter().enumerate() {
            let (sin, cos) = (psi + ak).sin_cos();
            links.tangent[k] = [cos, sin];
            if k > 0 {
                let (p, t0, t1) = (links.centre[k - 1], links.tangent[k - 1], [cos, sin]);
                links.centre[k] = [p[0] - half * (t0[0] + t1[0]), p[1] - half * (t0[1] + t1[1])];
            }
        }
        centre_on_mean(&mut links.centre, count);
        links
    }

    /// [`Self::geometry`] with the shape-induced velocities of rate `q_dot`: the time
    /// derivative of the centres at fixed `(x, y, psi)`.
    fn links(&self, q: &[f64], q_dot: &[f64], psi: f64) -> Links {
        self.check(q_dot);
        let mut links = self.geometry(q, psi);
        let count = links.count;
        // ȧ_k - mean(ȧ) has the same recursion as the angles themselves.
        let rate = centred_angles(q_dot);
        links.shape_rate[..count].copy_from_slice(&rate[..count]);
        let half = 0.5 * self.link;
        for k in 1..count {
            // d/dt t_k = θ̇_k n_k, differentiating the centre recursion.
            let n0 = perp(links.tangent[k - 1]);
            let n1 = perp(links.tangent[k]);
            let (w0, w1) = (rate[k - 1], rate[k]);
            let p = links.shape_velocity[k - 1];
            links.shape_velocity[k] = [
                p[0] - half * (w0 * n0[0] + w1 * n1[0]),
                p[1] - half * (w0 * n0[1] + w1 * n1[1]),
            ];
        }
        centre_on_mean(&mut links.shape_velocity, count);
        links
    }

    /// The velocity of the centre of link `k` and its angular rate, at body velocity
    /// `body`.
    fn link_motion(links: &Links, k: usize, body: [f64; 3]) -> ([f64; 2], f64) {
        let turn = perp(links.centre[k]);
        let u = links.shape_velocity[k];
        let v = [
            body[0] + body[2] * turn[0] + u[0],
            body[1] + body[2] * turn[1] + u[1],
        ];
        (v, body[2] + links.shape_rate[k])
    }

    /// The drag force on a link of tangent `t` moving at `v`, and the drag torque about its
    /// centre turning at `w`.
    fn drag(&self, t: [f64; 2], v: [f64; 2], w: f64) -> ([f64; 2], f64) {
        let n = perp(t);
        let (along, across) = (self.c_axial * dot(v, t), self.c_lateral * dot(v, n));
        let force = [
            -self.link * (along * t[0] + across * n[0]),
            -self.link * (along * t[1] + across * n[1]),
        ];
        (force, -self.rotational_drag() * w)
    }

    /// Drag torque per unit angular rate of one link about its centre, `c_lateral l³/12`.
    fn rotational_drag(&self) -> f64 {
        self.c_lateral * self.link.powi(3) / 12.0
    }

    /// The body velocity that balances the drag on `links` (see the module docs).
    fn solve(&self, links: &Links) -> [f64; 3] {
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        let rot = self.rotational_drag() / self.link;
        for k in 0..links.count {
            // R = c_axial t tᵀ + c_lateral n nᵀ maps a velocity to minus the drag per
            // length; the generalized directions are x, y and the turn z × r_k.
            let t = links.tangent[k];
            let n = perp(t);
            let r_of = |v: [f64; 2]| {
                let (a, c) = (self.c_axial * dot(v, t), self.c_lateral * dot(v, n));
                [a * t[0] + c * n[0], a * t[1] + c * n[1]]
            };
            let turn = perp(links.centre[k]);
            let (rx, ry, rt) = (r_of([1.0, 0.0]), r_of([0.0, 1.0]), r_of(turn));
            let ru = r_of(links.shape_velocity[k]);
            m[0][0] += rx[0];
            m[0][1] += ry[0];
            m[1][1] += ry[1];
            m[0][2] += rt[0];
            m[1][2] += rt[1];
            m[2][2] += dot(turn, rt) + rot;
            b[0] -= ru[0];
            b[1] -= ru[1];
            b[2] -= dot(turn, ru) + rot * links.shape_rate[k];
        }
        // Scale the turn rate by the body length so the three unknowns share a unit and
        // the conditioning test of `solve_psd` compares like with like (the common
        // factor `l` of the drag cancels and is left out).
        let scale = self.body_length();
        let ms = [
            [m[0][0], m[0][1], m[0][2] / scale],
            [m[0][1], m[1][1], m[1][2] / scale],
            [m[0][2] / scale, m[1][2] / scale, m[2][2] / (scale * scale)],
        ];
        let y = solve_psd(ms, [b[0], b[1], b[2] / scale]);
        [y[0], y[1], y[2] / scale]
    }

    /// The velocity `(vx, vy, psi_dot)` of the body frame (centre of mass and mean link
    /// angle) in the world, given the shape `q`, its rate `q_dot` (each `joints` long) and
    /// the heading `psi`. It is linear in `q_dot`, zero when `q_dot` is zero, and
    /// independent of the position.
    ///
    /// # Panics
    ///
    /// If `q` or `q_dot` does not have `joints` entries.
    pub fn body_velocity(&self, q: &[f64], q_dot: &[f64], psi: f64) -> [f64; 3] {
        self.solve(&self.links(q, q_dot, psi))
    }

    /// The spine in world coordinates for the centre of mass `(x, y)` and heading `psi`:
    /// the head tip, then each joint from head to tail, then the tail tip (`joints + 2`
    /// points, replacing the contents of `out`). For drawing.
    ///
    /// # Panics
    ///
    /// If `q` does not have `joints` entries.
    pub fn spine(&self, q: &[f64], x: f64, y: f64, psi: f64, out: &mut Vec<[f64; 2]>) {
        let links = self.geometry(q, psi);
        let half = 0.5 * self.link;
        out.clear();
        let (r, t) = (links.centre[0], links.tangent[0]);
        out.push([x + r[0] + half * t[0], y + r[1] + half * t[1]]);
        // The rear end of each link: the joints, then the tail tip.
        for k in 0..links.count {
            let (r, t) = (links.centre[k], links.tangent[k]);
            out.push([x + r[0] - half * t[0], y + r[1] - half * t[1]]);
        }
    }

    /// The torque the water exerts about each joint `i` (into `out`, `joints` long): the
    /// drag on links `i + 1..=n` taken about joint `i`, at the body velocity
    /// [`Self::body_velocity`] finds. With no inertia the joint's motor must apply the
    /// opposite torque to the tail side, so `-Σ out_i q̇_i` is the power the joints put
    /// in, which equals [`Self::power`].
    ///
    /// # Panics
    ///
    /// If `q`, `q_dot` or `out` does not have `joints` entries.
    pub fn joint_loads(&self, q: &[f64], q_dot: &[f64], psi: f64, out: &mut [f64]) {
        self.check(out);
        let links = self.links(q, q_dot, psi);
        let body = self.solve(&links);
        let half = 0.5 * self.link;
        // Accumulate from the tail: the force and the torque about the centre of mass of
        // the links behind joint i, then move the torque to the joint.
        let (mut force, mut torque) = ([0.0; 2], 0.0);
        for i in (0..self.joints).rev() {
            let k = i + 1;
            let (v, w) = Self::link_motion(&links, k, body);
            let (f, own) = self.drag(links.tangent[k], v, w);
            force = [force[0] + f[0], force[1] + f[1]];
            torque += cross(links.centre[k], f) + own;
            let (r, t) = (links.centre[i], links.tangent[i]);
            let joint = [r[0] - half * t[0], r[1] - half * t[1]];
            out[i] = torque - cross(joint, force);
        }
    }

    /// Power dissipated into the water (W, never negative): `Σ_k -(F_k·v_k + τ_k w_k)` at
    /// the body velocity [`Self::body_velocity`] finds, summed as the squares it equals so
    /// rounding cannot make it negative.
    ///
    /// # Panics
    ///
    /// If `q` or `q_dot` does not have `joints` entries.
    pub fn power(&self, q: &[f64], q_dot: &[f64], psi: f64) -> f64 {
        let links = self.links(q, q_dot, psi);
        let body = self.solve(&links);
        let mut power = 0.0;
        for k in 0..links.count {
            let (v, w) = Self::link_motion(&links, k, body);
            let t = links.tangent[k];
            let (along, across) = (dot(v, t), dot(v, perp(t)));
            power += self.link * (self.c_axial * along * along + self.c_lateral * across * across)
                + self.rotational_drag() * w * w;
        }
        power
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;

    /// 8 joints, a body 1 m long, unit axial drag and `ratio` times that laterally.
    fn fish(ratio: f64) -> Water {
        Water::new(8, 1.0, 1.0, ratio).unwrap()
    }

    /// A prescribed shape: writes `q(t)` and `q̇(t)`.
    type Shape<'a> = &'a dyn Fn(f64, &mut [f64], &mut [f64]);

    /// The travelling wave `q_i = amp sin(omega t - i phase) + offset` and its rate.
    fn wave(amp: f64, omega: f64, phase: f64, offset: f64) -> impl Fn(f64, &mut [f64], &mut [f64]) {
        move |t, q, q_dot| {
            for i in 0..q.len() {
                let arg = omega * t - i as f64 * phase;
                q[i] = amp * arg.sin() + offset;
                q_dot[i] = amp * omega * arg.cos();
            }
        }
    }

    /// RK4 of the body frame `(x, y, psi)` from the origin over `periods` periods of
    /// `period`, `steps` steps a period: the final frame and the mean heading.
    fn swim(
        water: &Water,
        shape: Shape,
        period: f64,
        periods: usize,
        steps: usize,
    ) -> ([f64; 3], f64) {
        let n = water.joints;
        let (mut q, mut q_dot) = (vec![0.0; n], vec![0.0; n]);
        let mut flow = |t: f64, s: [f64; 3]| {
            shape(t, &mut q, &mut q_dot);
            water.body_velocity(&q, &q_dot, s[2])
        };
        let h = period / steps as f64;
        let (mut s, mut psi_sum) = ([0.0; 3], 0.0);
        let add =
            |s: [f64; 3], k: [f64; 3], c: f64| [s[0] + c * k[0], s[1] + c * k[1], s[2] + c * k[2]];
        for step in 0..periods * steps {
            let t = step as f64 * h;
            psi_sum += s[2];
            let k1 = flow(t, s);
            let k2 = flow(t + h / 2.0, add(s, k1, h / 2.0));
            let k3 = flow(t + h / 2.0, add(s, k2, h / 2.0));
            let k4 = flow(t + h, add(s, k3, h));
            for j in 0..3 {
                s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        (s, psi_sum / (periods * steps) as f64)
    }

    /// The displacement per period along the mean heading, in body lengths, of `wave`.
    fn advance(water: &Water, amp: f64, omega: f64, phase: f64) -> f64 {
        let period = TAU / omega;
        let (s, mean_psi) = swim(water, &wave(amp, omega, phase, 0.0), period, 1, 2000);
        (s[0] * mean_psi.cos() + s[1] * mean_psi.sin()) / water.body_length()
    }

    /// A small deterministic generator of uniform numbers in `[-1, 1)`.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
        fn fill(&mut self, scale: f64, out: &mut [f64]) {
            for x in out {
                *x = scale * self.next();
            }
        }
    }

    fn norm3(v: [f64; 3]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    /// The drag force and torque about the centre of mass summed over the links, and the
    /// sum of their magnitudes (the scale to compare the sums with).
    fn net_drag(water: &Water, q: &[f64], q_dot: &[f64], psi: f64) -> ([f64; 3], f64) {
        let links = water.links(q, q_dot, psi);
        let body = water.solve(&links);
        let (mut net, mut scale) = ([0.0; 3], 0.0);
        for k in 0..links.count {
            let (v, w) = Water::link_motion(&links, k, body);
            let (f, own) = water.drag(links.tangent[k], v, w);
            let torque = cross(links.centre[k], f) + own;
            net = [net[0] + f[0], net[1] + f[1], net[2] + torque];
            scale += f[0].abs() + f[1].abs() + torque.abs() / water.body_length();
        }
        (net, scale)
    }

    #[test]
    fn constructor_names_the_offending_key() {
        let field = |r: Result<Water, Error>| match r {
            Err(Error::OutOfRange { field, .. }) => field,
            other => panic!("expected OutOfRange, got {other:?}"),
        };
        assert_eq!(field(Water::new(0, 1.0, 1.0, 3.0)), "params.joints");
        assert_eq!(
            field(Water::new(MAX_JOINTS + 1, 1.0, 1.0, 3.0)),
            "params.joints"
        );
        assert_eq!(field(Water::new(8, 0.0, 1.0, 3.0)), "params.body_length");
        assert_eq!(
            field(Water::new(8, f64::NAN, 1.0, 3.0)),
            "params.body_length"
        );
        assert_eq!(field(Water::new(8, 1.0, -1.0, 3.0)), "params.drag_axial");
        assert_eq!(
            field(Water::new(8, 1.0, 1.0, f64::INFINITY)),
            "params.drag_lateral"
        );
        assert_eq!(field(Water::new(8, 1.0, 0.0, 0.0)), "params.drag_lateral");
        let water = Water::new(MAX_JOINTS, 3.3, 0.0, 2.0).unwrap();
        assert!((water.link - 0.1).abs() < 1e-15);
        assert_eq!(water.body_length(), 3.3);
    }

    #[test]
    fn spine_is_a_chain_of_equal_links_about_the_centre_of_mass() {
        let water = fish(3.0);
        let q = [0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 0.0, 0.6];
        let (x, y, psi) = (2.0, -1.0, 0.7);
        let mut spine = Vec::new();
        water.spine(&q, x, y, psi, &mut spine);
        assert_eq!(spine.len(), q.len() + 2);
        let mut centre = [0.0; 2];
        for k in 0..=q.len() {
            let (a, b) = (spine[k], spine[k + 1]);
            assert!(((a[0] - b[0]).hypot(a[1] - b[1]) - water.link).abs() < 1e-14);
            centre = [
                centre[0] + (a[0] + b[0]) / 2.0,
                centre[1] + (a[1] + b[1]) / 2.0,
            ];
        }
        let count = (q.len() + 1) as f64;
        assert!((centre[0] / count - x).abs() < 1e-14 && (centre[1] / count - y).abs() < 1e-14);
        // The head link points along psi + a_0 - mean(a); joint 0 bends link 1 by q_0.
        let angle = |k: usize| (spine[k][1] - spine[k + 1][1]).atan2(spine[k][0] - spine[k + 1][0]);
        let a = centred_angles(&q);
        assert!((angle(0) - (psi + a[0])).abs() < 1e-12);
        assert!((angle(1) - angle(0) - q[0]).abs() < 1e-12);
    }

    #[test]
    fn a_fixed_shape_does_not_move() {
        let water = fish(3.0);
        let mut rng = Rng(7);
        let mut q = [0.0; 8];
        for _ in 0..20 {
            rng.fill(1.5, &mut q);
            let psi = 3.0 * rng.next();
            assert_eq!(water.body_velocity(&q, &[0.0; 8], psi), [0.0; 3]);
        }
    }

    #[test]
    fn body_velocity_is_linear_in_the_shape_rate() {
        let water = fish(3.0);
        let mut rng = Rng(11);
        let (mut q, mut q_dot) = ([0.0; 8], [0.0; 8]);
        for _ in 0..20 {
            rng.fill(1.0, &mut q);
            rng.fill(2.0, &mut q_dot);
            let psi = 3.0 * rng.next();
            let base = water.body_velocity(&q, &q_dot, psi);
            assert!(norm3(base) > 1e-3);
            for k in [2.5, -0.7, 1e3] {
                let scaled = q_dot.map(|v| k * v);
                let got = water.body_velocity(&q, &scaled, psi);
                let err = norm3([
                    got[0] - k * base[0],
                    got[1] - k * base[1],
                    got[2] - k * base[2],
                ]);
                assert!(
                    err <= 1e-12 * k.abs() * norm3(base),
                    "k = {k}: {got:?} vs {base:?}"
                );
            }
        }
    }

    #[test]
    fn turning_the_heading_turns_the_velocity() {
        let water = fish(3.0);
        let mut rng = Rng(13);
        let (mut q, mut q_dot) = ([0.0; 8], [0.0; 8]);
        for _ in 0..20 {
            rng.fill(1.0, &mut q);
            rng.fill(2.0, &mut q_dot);
            let (psi, turn) = (3.0 * rng.next(), 3.0 * rng.next());
            let a = water.body_velocity(&q, &q_dot, psi);
            let b = water.body_velocity(&q, &q_dot, psi + turn);
            let (s, c) = turn.sin_cos();
            let rotated = [c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]];
            let err = norm3([b[0] - rotated[0], b[1] - rotated[1], b[2] - rotated[2]]);
            assert!(err <= 1e-12 * norm3(a), "{a:?} turned by {turn}: {b:?}");
        }
    }

    #[test]
    fn drag_balances_at_the_solution() {
        let mut rng = Rng(17);
        let (mut q, mut q_dot) = ([0.0; 8], [0.0; 8]);
        for ratio in [1.0, 3.0, 50.0] {
            let water = fish(ratio);
            for _ in 0..20 {
                rng.fill(1.2, &mut q);
                rng.fill(2.0, &mut q_dot);
                let (net, scale) = net_drag(&water, &q, &q_dot, 3.0 * rng.next());
                assert!(scale > 1e-3);
                assert!(
                    norm3(net) < 1e-12 * scale,
                    "ratio {ratio}: net {net:?}, scale {scale}"
                );
            }
        }
    }

    #[test]
    fn no_axial_drag_on_a_straight_body_still_balances() {
        // The resistance matrix is singular here (the body may slide along itself): the
        // minimum-norm solution must still balance the drag and stay finite.
        let water = Water::new(8, 1.0, 0.0, 3.0).unwrap();
        let q = [0.0; 8];
        let q_dot = [0.5, -0.2, 0.3, 0.1, -0.4, 0.2, 0.0, 0.6];
        for psi in [0.0, 0.4, 2.0] {
            let body = water.body_velocity(&q, &q_dot, psi);
            assert!(body.iter().all(|v| v.is_finite()));
            // No velocity along the body: nothing would resist it, nothing drives it.
            assert!((body[0] * psi.cos() + body[1] * psi.sin()).abs() < 1e-12);
            let (net, scale) = net_drag(&water, &q, &q_dot, psi);
            assert!(scale > 1e-3 && norm3(net) < 1e-12 * scale, "net {net:?}");
        }
    }

    #[test]
    fn power_is_dissipated_and_matches_the_joint_loads() {
        let water = fish(3.0);
        let mut rng = Rng(19);
        let (mut q, mut q_dot, mut loads) = ([0.0; 8], [0.0; 8], [0.0; 8]);
        for _ in 0..50 {
            rng.fill(1.2, &mut q);
            rng.fill(2.0, &mut q_dot);
            let psi = 3.0 * rng.next();
            let power = water.power(&q, &q_dot, psi);
            assert!(power > 0.0);
            // The motors oppose the water's torque on each tail part: their power is the
            // power the water dissipates (the body frame does no work at zero net drag).
            water.joint_loads(&q, &q_dot, psi, &mut loads);
            let input: f64 = -loads.iter().zip(&q_dot).map(|(l, w)| l * w).sum::<f64>();
            assert!((input - power).abs() < 1e-12 * power, "{input} vs {power}");
        }
        assert_eq!(water.power(&q, &[0.0; 8], 0.0), 0.0);
    }

    #[test]
    fn isotropic_drag_cannot_swim() {
        let water = fish(1.0);
        let omega = 2.0;
        let (s, _) = swim(
            &water,
            &wave(0.5, omega, TAU / 8.0, 0.0),
            TAU / omega,
            2,
            2000,
        );
        assert!(s[0].hypot(s[1]) < 1e-6 * water.body_length(), "{s:?}");
    }

    #[test]
    fn a_reciprocal_stroke_goes_nowhere() {
        // Same phase at every joint, uneven amplitudes: the shape runs back and forth
        // along one path (Purcell 1977).
        let water = fish(3.0);
        let omega = 3.0;
        let stroke = |t: f64, q: &mut [f64], q_dot: &mut [f64]| {
            for i in 0..q.len() {
                let amp = 0.5 * (1.0 + i as f64) / q.len() as f64;
                q[i] = amp * (omega * t).sin() + 0.1;
                q_dot[i] = amp * omega * (omega * t).cos();
            }
        };
        let (s, _) = swim(&water, &stroke, TAU / omega, 1, 2000);
        assert!(s[0].hypot(s[1]) < 1e-9 * water.body_length(), "{s:?}");
        assert!(s[2].abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn a_wave_from_head_to_tail_swims_head_first() {
        let water = fish(3.0);
        let phase = TAU / 8.0;
        let forward = advance(&water, 0.3, 2.0, phase);
        // The number in the module docs.
        assert!((forward - 0.0869).abs() < 1e-4, "{forward}");
        assert!(advance(&water, 0.3, 2.0, -phase) < -0.9 * forward);
    }

    #[test]
    fn the_advance_grows_like_the_amplitude_squared() {
        let water = fish(3.0);
        let phase = TAU / 8.0;
        let (full, half) = (
            advance(&water, 0.1, 2.0, phase),
            advance(&water, 0.05, 2.0, phase),
        );
        assert!(
            full > 0.0 && (full / half / 4.0 - 1.0).abs() < 0.05,
            "{full} / {half}"
        );
        // The constant in the module docs.
        let k = half / (0.05 * 0.05);
        assert!((k - 1.17).abs() < 0.005, "{k}");
    }

    #[test]
    fn speed_is_proportional_to_the_beat_rate() {
        let water = fish(3.0);
        let phase = TAU / 8.0;
        let speed = |omega: f64| advance(&water, 0.3, omega, phase) * omega / TAU;
        let (slow, fast) = (speed(1.5), speed(3.0));
        assert!(
            slow > 0.0 && (fast / slow - 2.0).abs() < 2e-9,
            "{slow} {fast}"
        );
    }

    #[test]
    fn a_symmetric_wave_swims_straight_and_a_bend_turns_it() {
        let water = fish(3.0);
        let (omega, phase) = (2.0, TAU / 8.0);
        let period = TAU / omega;
        // q(t + T/2) = -q(t): the second half period mirrors the first.
        let (s, _) = swim(&water, &wave(0.3, omega, phase, 0.0), period, 1, 2000);
        assert!((s[2] / period).abs() < 1e-9, "{s:?}");
        // A bend b > 0 at every joint turns the swimmer clockwise (module docs).
        let (bent, _) = swim(&water, &wave(0.3, omega, phase, 0.05), period, 1, 2000);
        let (other, _) = swim(&water, &wave(0.3, omega, phase, -0.05), period, 1, 2000);
        assert!(bent[2] / period < -1e-4, "{bent:?}");
        assert!((other[2] + bent[2]).abs() < 1e-9, "{other:?} vs {bent:?}");
    }
}
