//! Closed forms of turning (thesis 8.2.2, SPEC §3.2 AC-TU-2/3), and the circle through
//! three points that measures them.
//!
//! ```text
//!   centreline prints: chords of length s, each turned by ω T from the last
//!     ⇒ a regular polygon inscribed in a circle of radius R = s / (2 sin(ω T/2))
//!   side prints P = F + σ w n(ψ_landing): the heading at landing is the chord's direction,
//!     which makes the angle ω T/2 with the tangent at F, so n makes ω T/2 with the inward
//!     radius u_in:  |P − C|² = R² + w² − 2 σ_in R w cos(ω T/2)
//!     (σ_in = +1 for the print on the turn's inner side: the left when ω > 0)
//!   friction: the centripetal acceleration of a path of speed v and yaw rate ω is v ω,
//!     carried by the foot: needs μ ≥ v ω / g  ⇒  |ω| ≤ μ g / v
//! ```
//!
//! ```
//! use moit_core::world::turning::{circle_through, side_radius, turn_radius};
//!
//! let (s, omega, t) = (0.3, 0.5, 0.6);
//! let r = turn_radius(s, omega, t);
//! assert!((r - 0.3 / (2.0 * (0.15f64).sin())).abs() < 1e-15);
//! // Three prints of the polygon lie on that circle.
//! let p = |k: f64| {
//!     let a = k * omega * t;
//!     [r * a.sin(), r * (1.0 - a.cos())]
//! };
//! let (_, measured) = circle_through(p(0.0), p(1.0), p(2.0)).unwrap();
//! assert!((measured - r).abs() < 1e-12);
//! assert!(side_radius(r, 0.1, omega, t, true) < r);
//! ```

/// The radius of the circle of the centreline prints of a periodic gait (step `s` m,
/// period `t` s per step, turn rate `omega` rad/s): `s / (2 sin(ω T/2))`, infinite for a
/// straight walk, negative for a right turn (ω < 0).
pub fn turn_radius(s: f64, omega: f64, t: f64) -> f64 {
    s / (2.0 * (0.5 * omega * t).sin())
}

/// The radius of the circle of the side prints `w` beside the centreline (`inner`: the
/// print on the turn's inner side), for centreline radius `r` (its magnitude is used).
pub fn side_radius(r: f64, w: f64, omega: f64, t: f64, inner: bool) -> f64 {
    let sigma = if inner { 1.0 } else { -1.0 };
    let r = r.abs();
    (r * r + w * w - 2.0 * sigma * r * w * (0.5 * omega * t).cos()).sqrt()
}

/// The friction coefficient a turn at `omega` (rad/s) needs at mean speed `v` (m/s)
/// under gravity `g`: `|v ω| / g`.
pub fn needed_friction(v: f64, omega: f64, g: f64) -> f64 {
    (v * omega).abs() / g
}

/// The largest turn rate (rad/s) friction `mu` allows at mean speed `v`: `μ g / |v|`.
pub fn largest_turn_rate(v: f64, mu: f64, g: f64) -> f64 {
    mu * g / v.abs()
}

/// The circle through three points of the plane: its centre and radius; `None` when
/// they are (numerically) on a line.
pub fn circle_through(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<([f64; 2], f64)> {
    // Centre relative to a: solve 2 (b − a)·p = |b − a|², 2 (c − a)·p = |c − a|².
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let det = 2.0 * (bx * cy - by * cx);
    let scale = (bx * bx + by * by).max(cx * cx + cy * cy);
    if det.abs() <= 1e-14 * scale {
        return None;
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let px = (cy * b2 - by * c2) / det;
    let py = (bx * c2 - cx * b2) / det;
    Some(([a[0] + px, a[1] + py], px.hypot(py)))
}
