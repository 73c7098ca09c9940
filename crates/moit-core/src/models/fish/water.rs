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
mod tests;
