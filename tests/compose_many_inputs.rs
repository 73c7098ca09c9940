//! The wrappers take any number of inputs: a body of 20 joints (more than the 16 a
//! wrapper keeps on the stack) under a control law, coupled to a 20-input oscillator,
//! under a controlled symmetry and under the fast-convergence supervisor moves as the
//! closed form says.

use std::borrow::Cow;

use moit::compose::{Controlled, Coupled, Coupling};
use moit::hybrid::{HybridSystem, Mechanical, Mode};
use moit::integrate::Method;
use moit::sim::{SimOptions, Simulation};
use moit::supervisor::FastConvergence;
use moit::symmetry::{Action, Symmetric};

/// More joints than the wrappers keep on the stack, so the heap path runs.
const JOINTS: usize = 20;

fn tight() -> SimOptions {
    SimOptions::with_method(Method::dop853(1e-12))
}

/// `n` independent unit springs `q̈_k = -q_k + u_k`: state `[q, q̇]`, one force a joint.
struct Springs(usize);

impl HybridSystem for Springs {
    fn dim(&self) -> usize {
        2 * self.0
    }
    fn input_dim(&self) -> usize {
        self.0
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        format!("x{i}").into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.0;
        for k in 0..n {
            dx[k] = x[n + k];
            dx[n + k] = -x[k] + u[k];
        }
    }
}

impl Mechanical for Springs {
    fn dof(&self) -> usize {
        self.0
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        q.iter().map(|q| 0.5 * q * q).sum()
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(q);
    }
    fn force_input(&self, k: usize) -> Option<usize> {
        (k < self.0).then_some(k)
    }
}

/// `n` integrators `ż_k = u_k`: an oscillator with as many inputs as the body.
struct Integrators(usize);

impl HybridSystem for Integrators {
    fn dim(&self) -> usize {
        self.0
    }
    fn input_dim(&self) -> usize {
        self.0
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        format!("z{i}").into()
    }
    fn flow(&self, _mode: Mode, _t: f64, _x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx.copy_from_slice(u);
    }
}

/// `q̈ + c q̇ + ω² q = 0` (underdamped) from `(q0, v0)`: `(q, q̇)` at `t`.
fn damped(omega2: f64, c: f64, q0: f64, v0: f64, t: f64) -> (f64, f64) {
    let a = 0.5 * c;
    let wd = (omega2 - a * a).sqrt();
    let (s, co) = (wd * t).sin_cos();
    let e = (-a * t).exp();
    (
        e * (q0 * co + (v0 + a * q0) / wd * s),
        e * (v0 * co - (a * v0 + omega2 * q0) / wd * s),
    )
}

/// Joint `k`'s damping, stiffness and start: all different, so a mixed-up input shows.
fn joint(k: usize) -> (f64, f64, f64, f64) {
    let k = k as f64;
    (
        0.1 + 0.02 * k,
        1.0 + 0.1 * k,
        1.0 - 0.04 * k,
        0.3 - 0.05 * k,
    )
}

fn start(n: usize) -> Vec<f64> {
    let mut x = vec![0.0; 2 * n];
    for k in 0..n {
        let (_, _, q0, v0) = joint(k);
        x[k] = q0;
        x[n + k] = v0;
    }
    x
}

fn assert_close(what: &str, got: f64, want: f64) {
    assert!((got - want).abs() < 1e-8, "{what}: {got} against {want}");
}

#[test]
fn twenty_springs_under_a_damping_law_are_twenty_damped_springs() {
    let n = JOINTS;
    let law = move |_m: Mode, _t: f64, x: &[f64], u: &mut [f64]| {
        assert_eq!(u.len(), n);
        for (k, u) in u.iter_mut().enumerate() {
            *u = -joint(k).0 * x[n + k];
        }
    };
    let controlled = Controlled::new(Springs(n), law).unwrap();
    assert_eq!(controlled.input_dim(), 0);
    let mut sim = Simulation::new(&controlled, 0, &start(n), tight()).unwrap();
    sim.run_until(10.0, &mut ());
    let x = sim.state();
    for k in 0..n {
        let (c, _, q0, v0) = joint(k);
        let (q, v) = damped(1.0, c, q0, v0, sim.time());
        assert_close(&format!("q{k}"), x[k], q);
        assert_close(&format!("v{k}"), x[n + k], v);
    }
}

/// The integrators record the body (`ż = q̇`, started at `z = q`), and the body's input
/// reads them back: `u = -c q̇ + (1 - ω²) z`, so `q̈ = -ω² q - c q̇` only if every one of
/// the oscillator's 20 inputs and the plant's 20 reach the right joint.
struct Recorder(usize);

impl Coupling for Recorder {
    fn oscillator_input(&self, _t: f64, plant: &[f64], u_o: &mut [f64]) {
        assert_eq!(u_o.len(), self.0);
        u_o.copy_from_slice(&plant[self.0..]);
    }
    fn plant_input(&self, _t: f64, plant: &[f64], osc: &[f64], u_p: &mut [f64]) {
        assert_eq!(u_p.len(), self.0);
        for (k, u) in u_p.iter_mut().enumerate() {
            let (c, omega2, _, _) = joint(k);
            *u = -c * plant[self.0 + k] + (1.0 - omega2) * osc[k];
        }
    }
}

#[test]
fn twenty_springs_coupled_to_twenty_integrators_follow_the_closed_form() {
    let n = JOINTS;
    let coupled = Coupled::new(Springs(n), Integrators(n), Recorder(n)).unwrap();
    assert_eq!((coupled.dim(), coupled.input_dim()), (3 * n, n));
    let mut x0 = start(n);
    x0.extend_from_within(..n);
    let mut sim = Simulation::new(&coupled, 0, &x0, tight()).unwrap();
    sim.run_until(10.0, &mut ());
    let x = sim.state();
    for k in 0..n {
        let (c, omega2, q0, v0) = joint(k);
        let (q, v) = damped(omega2, c, q0, v0, sim.time());
        assert_close(&format!("q{k}"), x[k], q);
        assert_close(&format!("v{k}"), x[n + k], v);
        assert_close(&format!("z{k}"), x[2 * n + k], q);
    }
}

#[test]
fn twenty_springs_under_a_scaled_offset_symmetry_oscillate_about_the_offset() {
    // u = ∇V(q) - a s² ∇V((q - b)/a) = q - s² (q - b): q̈ = -s² (q - b), whatever `a`.
    let n = JOINTS;
    let s = 1.3;
    let action = Action {
        scale: 1.5,
        offset: (0..n).map(|k| 0.01 * k as f64).collect(),
        time_scale: s,
        time_shift: 0.0,
    };
    let sym = Symmetric::new(Springs(n), action.clone()).unwrap();
    let mut sim = Simulation::new(&sym, 0, &start(n), tight()).unwrap();
    sim.run_until(5.0, &mut ());
    let (x, t) = (sim.state(), sim.time());
    for k in 0..n {
        let (_, _, q0, v0) = joint(k);
        let b = action.offset[k];
        let q = b + (q0 - b) * (s * t).cos() + v0 / s * (s * t).sin();
        let v = -(q0 - b) * s * (s * t).sin() + v0 * (s * t).cos();
        assert_close(&format!("q{k}"), x[k], q);
        assert_close(&format!("v{k}"), x[n + k], v);
    }
}

#[test]
fn fast_convergence_on_joint_seven_of_twenty_halves_its_speed_and_leaves_the_rest() {
    // Out at speed 1.6 to the turn, back at 0.8: through the centre at half the speed
    // (the supervisor's doc example, on one joint of twenty).
    let n = JOINTS;
    let joint_k = 7;
    let fc = FastConvergence::new(Springs(n), joint_k, 1.6, 0.8).unwrap();
    let mut x0 = start(n);
    (x0[joint_k], x0[n + joint_k]) = (0.0, 1.0);
    let mode = fc.mode_for(0, &x0);
    let mut sim = Simulation::new(fc, mode, &x0, tight()).unwrap();
    for _ in 0..2 {
        sim.run_to_event(100.0, &mut (), |_, _| true).unwrap();
    }
    let (x, t) = (sim.state(), sim.time());
    assert_close("q7", x[joint_k], 0.0);
    assert_close("v7", x[n + joint_k], -0.5);
    for k in (0..n).filter(|&k| k != joint_k) {
        let (q, v) = damped(1.0, 0.0, x0[k], x0[n + k], t);
        assert_close(&format!("q{k}"), x[k], q);
        assert_close(&format!("v{k}"), x[n + k], v);
    }
}
