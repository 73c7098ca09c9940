//! Tests of the resistive-force water (the parent module's docs list what they check).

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
fn swim(water: &Water, shape: Shape, period: f64, periods: usize, steps: usize) -> ([f64; 3], f64) {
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
