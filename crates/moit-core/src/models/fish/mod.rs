//! The fish: `joints` spring joints, one Matsuoka CPG each, differentiated only by a time
//! shift (thesis 8.4, l.2504-2543, figs. 8.15-8.22).
//!
//! ```text
//!   joint i   q̈_i = -K q_i - d q̇_i + y_i           y_i = h_o ([s1_i]⁺ - [s2_i]⁺)
//!   CPG i     Matsuoka (τ1, τ2, c, h_i) with input q̇_i (offset-invariant, as the ball's)
//!   world     kinematic (thesis 8.4.1): ṗ = v (cos ψ, sin ψ), ψ̇ = v κ,
//!             κ = c_kappa Σ q_i, v = c_v Σ q̇_i²;  or water: resistive-force theory
//!   state     [q_0 … q_{n-1}, q̇_0 … q̇_{n-1}, x, y, psi, s1_0, l1_0, s2_0, l2_0, …]
//!   start     joint i on the one-joint cycle, i · lag · T late (T its period)
//! ```
//!
//! The system *is* a [`Coupled`] body ([`FishBody`]) and CPG [`Network`]: no physics is
//! written here. Every joint with its CPG is the same 6-state system, so the joints share
//! one limit cycle ([`Fish::joint_cycle`]); the lag puts joint `i` at `q_0(t - i lag T)`,
//! a travelling wave from the head to the tail. Changing `lag` while swimming
//! ([`Fish::relag`], what a live change of the parameter does) moves each joint along its
//! own cycle: the time shift is a group action on each joint (thesis 4.1.4).
//!
//! **The printed model and the choices** (`../shared/SPEC-CH5-7-8.md` §3.4): eq. 8.5's
//! `q̈ = K q` is unstable, read as the spring `q̈ = -K q`; the thesis's "8 links" and "8 CPG"
//! read as 8 joint DOFs (9 segments); its `K` (stiffness and curvature) and `c` (two
//! constants) are named `stiffness`, `c_kappa`, `c_v`. The coupling is not given: the CPG's
//! input is the joint rate (the thesis's own recipe, 5.1, and offset-invariant, so the
//! offset action needs no CPG change), its output a joint torque.
//!
//! **Group actions on all joints** (registry: `offset`, `speed`, `energy`, `time_shift`,
//! and the CPG adjoint): offset `b` is the torque `K b` on every joint (the cycle moves by
//! `b`, the kinematic path turns into a circle of radius `1 / (joints c_kappa b)`); speed
//! `ε` the torque `(1 - ε²) K q` and the CPG's `τ → τ/ε`, `h_i → h_i/ε`, `h_o → ε² h_o`
//! (period `T/ε`; the kinematic `v` grows as `ε²`); energy `ε` needs no torque (a linear
//! joint), the CPG's `h_i → h_i/ε`, `h_o → ε h_o` (amplitude `× ε`).

mod body;
mod cycles;
mod info;
pub mod water;

pub use body::{DIVERGED, FishBody, World};
pub(crate) use info::INFO;
pub use info::{FISH_PARAMS, MAX_JOINTS, WORLDS};

use std::sync::OnceLock;

use crate::Error;
use crate::analysis::{NewtonOptions, PoincareMap, Section};
use crate::compose::{Coupled, Coupling};
use crate::cpg::{Matsuoka, Network, advance_system};
use crate::hybrid::{Direction, HybridSystem, Invariants, Mode};
use crate::params::Params;
use crate::pose::{Drawing, Role, v2};
use crate::sim::SimOptions;

/// The fish's coupling: CPG `i` reads joint `i`'s rate, its output is joint `i`'s torque.
/// It keeps the cells (their output maps), not the network's links: `JointDrive::of` the
/// network it drives, so the two cannot disagree.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDrive {
    cells: Vec<Matsuoka>,
}

impl JointDrive {
    /// The drive of `network`'s cells.
    pub fn of(network: &Network) -> Self {
        Self {
            cells: network.cells().to_vec(),
        }
    }
}

impl Coupling for JointDrive {
    fn oscillator_input(&self, _t: f64, plant: &[f64], u_o: &mut [f64]) {
        let n = u_o.len();
        u_o.copy_from_slice(&plant[n..2 * n]);
    }
    fn plant_input(&self, _t: f64, _plant: &[f64], osc: &[f64], u_p: &mut [f64]) {
        for ((u, cell), x) in u_p.iter_mut().zip(&self.cells).zip(osc.chunks_exact(4)) {
            *u = cell.output(x);
        }
    }
}

/// The coupled body and network.
pub type FishSystem = Coupled<FishBody, Network, JointDrive>;

/// The shared one-joint cycle: a state on it (`[q, q̇, s1, l1, s2, l2]`, at the section
/// `q = 0` rising), its period and its largest Floquet multiplier.
#[derive(Debug, Clone, PartialEq)]
pub struct JointCycle {
    /// State at the section.
    pub state: [f64; 6],
    /// Period (s).
    pub period: f64,
    /// Largest multiplier modulus of the section map.
    pub multiplier: f64,
    /// Amplitude `max |q|` over a period.
    pub amplitude: f64,
}

/// The fish model.
#[derive(Debug, Clone)]
pub struct Fish {
    /// The coupled system; every trait method delegates here.
    pub system: FishSystem,
    /// The lag between neighbouring joints, in periods.
    pub lag: f64,
    cycle: OnceLock<Result<JointCycle, String>>,
}

crate::hybrid::delegate_hybrid_system!([] Fish, |s| s.system);

impl Fish {
    /// The fish of a body and one cell, copied to every joint.
    pub fn new(body: FishBody, cell: Matsuoka, lag: f64) -> Result<Self, Error> {
        let network = Network::uniform(cell, body.joints)?;
        Self::with_network(body, network, lag)
    }

    /// The fish of a body and a network (one cell per joint).
    pub fn with_network(body: FishBody, network: Network, lag: f64) -> Result<Self, Error> {
        if network.len() != body.joints {
            return Err(Error::Invalid {
                field: "network".into(),
                message: format!("{} cells for {} joints", network.len(), body.joints),
            });
        }
        let drive = JointDrive::of(&network);
        Ok(Self {
            system: Coupled::new(body, network, drive)?,
            lag,
            cycle: OnceLock::new(),
        })
    }

    /// The body.
    pub fn body(&self) -> &FishBody {
        &self.system.plant
    }

    /// The CPG network.
    pub fn network(&self) -> &Network {
        &self.system.oscillator
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.body().joints
    }

    /// Index of CPG `i`'s first state.
    fn cpg_index(&self, i: usize) -> usize {
        self.body().dim() + 4 * i
    }

    /// Joint `i`'s 6 states `[q, q̇, s1, l1, s2, l2]` from the fish's state.
    pub fn joint_state(&self, x: &[f64], i: usize) -> [f64; 6] {
        let (n, c) = (self.joints(), self.cpg_index(i));
        [x[i], x[n + i], x[c], x[c + 1], x[c + 2], x[c + 3]]
    }

    /// Write joint `i`'s 6 states into the fish's state.
    pub fn set_joint_state(&self, x: &mut [f64], i: usize, s: &[f64; 6]) {
        let (n, c) = (self.joints(), self.cpg_index(i));
        x[i] = s[0];
        x[n + i] = s[1];
        x[c..c + 4].copy_from_slice(&s[2..]);
    }

    /// One joint with its CPG alone (cell `i`): the system every joint is.
    pub fn joint_system(&self, i: usize) -> Result<FishSystem, Error> {
        let body = FishBody {
            joints: 1,
            world: World::None,
            ..self.body().clone()
        };
        let cell = self.network().cells()[i];
        let network = Network::uniform(cell, 1)?;
        let drive = JointDrive::of(&network);
        Coupled::new(body, network, drive)
    }

    /// The one-joint limit cycle (of cell 0), found once per process for each body and
    /// cell (a school of like fish shares one search): 40 returns to the section `q = 0`
    /// rising from the CPG's start state, then Newton.
    pub fn joint_cycle(&self) -> Result<&JointCycle, Error> {
        self.cycle
            .get_or_init(|| {
                let Some(&cell) = self.network().cells().first() else {
                    return Err("a fish without joints".to_string());
                };
                let key = cycles::Key {
                    stiffness: self.body().stiffness,
                    damping: self.body().damping,
                    body_length: self.body().body_length,
                    cell,
                };
                cycles::cycle(key, || self.find_joint_cycle().map_err(|e| e.to_string()))
            })
            .as_ref()
            .map_err(|message| Error::Invalid {
                field: "fish".into(),
                message: format!("no joint cycle: {message}"),
            })
    }

    fn find_joint_cycle(&self) -> Result<JointCycle, Error> {
        let sys = self.joint_system(0)?;
        let z = sys.oscillator.cells()[0].start_state();
        let base = [0.0, 0.0, z[0], z[1], z[2], z[3]];
        let section = Section::Plane {
            index: 0,
            value: 0.0,
            direction: Direction::Rising,
        };
        let options = joint_options();
        let map = PoincareMap::new(sys.clone(), section, 0, &base, &[1, 2, 3, 4, 5], options)
            .map_err(analysis_error)?;
        let mut y = vec![base[1], z[0], z[1], z[2], z[3]];
        for _ in 0..40 {
            y = map.apply(&y).map_err(analysis_error)?.y;
        }
        let fp = map
            .fixed_point(&y, &NewtonOptions::default())
            .map_err(analysis_error)?;
        let state: [f64; 6] = fp.x[..6].try_into().expect("six states");
        let multiplier = fp.multipliers.first().map_or(0.0, |(re, im)| re.hypot(*im));
        let amplitude = joint_amplitude(&sys, &state, fp.period)?;
        Ok(JointCycle {
            state,
            period: fp.period,
            multiplier,
            amplitude,
        })
    }

    /// The start: joint `i` on the joint cycle `i · lag · T` late (a state of the cycle
    /// advanced by `T - (i lag T mod T)`), the world at the origin heading along +x.
    pub fn start_state(&self) -> Result<Vec<f64>, Error> {
        let cycle = self.joint_cycle()?.clone();
        let mut x = vec![0.0; self.dim()];
        for i in 0..self.joints() {
            let mut s = cycle.state;
            let late = (i as f64 * self.lag).fract() * cycle.period;
            let ahead = (cycle.period - late) % cycle.period;
            advance_system(&self.joint_system(i)?, &mut s, ahead, joint_options())?;
            self.set_joint_state(&mut x, i, &s);
        }
        Ok(x)
    }

    /// Change the lag of a swimming fish to `lag` (the time-shift action on each joint):
    /// joint `i` moves along its own cycle by `i (old - new) T` (mod `T`), so that a fish on
    /// the cycle with `q_i(t) = q_0(t - i old T)` goes on with `q_i(t) = q_0(t - i new T)`.
    pub fn relag(&self, x: &mut [f64], lag: f64) -> Result<(), Error> {
        let period = self.joint_cycle()?.period;
        for i in 1..self.joints() {
            let shift = (i as f64 * (self.lag - lag)).rem_euclid(1.0) * period;
            let mut s = self.joint_state(x, i);
            advance_system(&self.joint_system(i)?, &mut s, shift, joint_options())?;
            self.set_joint_state(x, i, &s);
        }
        Ok(())
    }

    /// Speed `v` and curvature `κ` of the path at state `x`.
    pub fn speed_and_curvature(&self, x: &[f64]) -> (f64, f64) {
        self.body().speed_and_curvature(x)
    }

    /// The spine's world points, head first (`joints + 2` points: the head, each joint,
    /// the tail): links of [`FishBody::body_length`]` / (joints + 1)` at angles `ψ + a_k - mean(a)`,
    /// `a_k = Σ_{i<k} q_i`. In the kinematic world `(x, y)` is the head; in water the
    /// centre of mass.
    pub fn spine(&self, x: &[f64], out: &mut Vec<[f64; 2]>) {
        let body_length = self.body().body_length;
        let n = self.joints();
        let Some(w) = self.body().world_index() else {
            out.clear();
            return;
        };
        if let World::Water(water) = &self.body().world {
            water.spine(&x[..n], x[w], x[w + 1], x[w + 2], out);
            return;
        }
        let l = body_length / (n + 1) as f64;
        // a_0 = 0, a_k = Σ_{i<k} q_i: each link's angle relative to the head's.
        let angles = || {
            std::iter::once(0.0).chain(x[..n].iter().scan(0.0, |acc, q| {
                *acc += q;
                Some(*acc)
            }))
        };
        let mean = angles().sum::<f64>() / (n + 1) as f64;
        out.clear();
        let (mut px, mut py) = (x[w], x[w + 1]);
        out.push([px, py]);
        for a in angles() {
            let theta = x[w + 2] + a - mean;
            px -= l * theta.cos();
            py -= l * theta.sin();
            out.push([px, py]);
        }
    }
}

/// A live change of `lag` (from `from`'s to `to`'s): the joints moved along their cycle.
/// The shift is found on the reference fish (every group parameter at the identity) and
/// carried over by the group element `g_to` of `to`: the action maps the reference
/// joints' flow onto the actioned one, and a lag in periods is the same in both.
pub(crate) fn live_relag(
    from: &Params,
    to: &Params,
    g_to: &crate::symmetry::Action,
    x: &mut [f64],
) -> Result<(), Error> {
    let (old, new) = (from.get("lag"), to.get("lag"));
    if old == new {
        return Ok(());
    }
    let mut reference = crate::models::group::at_identity(to);
    reference.set_unchecked("lag", old);
    let fish = Fish::from_params(&reference)?;
    let mut y = x.to_vec();
    g_to.inverse().apply_state(x, &mut y);
    fish.relag(&mut y, new)?;
    g_to.apply_state(&y, x);
    Ok(())
}

fn analysis_error(e: crate::analysis::AnalysisError) -> Error {
    Error::Invalid {
        field: "fish.joint_cycle".into(),
        message: e.to_string(),
    }
}

/// Integrator settings of the one-joint system (cycle search and time shifts): tight,
/// so that the joints share the cycle to 1e-10.
fn joint_options() -> SimOptions {
    SimOptions {
        integrator: crate::integrate::Method::dop853(1e-12),
        t_max: 1e3,
        ..SimOptions::default()
    }
}

/// `max |q|` over one period from `state` (dense samples every T/2048, largest kept).
fn joint_amplitude(sys: &FishSystem, state: &[f64; 6], period: f64) -> Result<f64, Error> {
    let mut sim = crate::sim::Simulation::new(sys, 0, state, joint_options())?;
    let mut trace = crate::sim::Trace::sampled(&sim, period / 2048.0);
    sim.run_until(period, &mut trace);
    Ok(trace.rows.iter().map(|r| r.x[0].abs()).fold(0.0, f64::max))
}

crate::hybrid::delegate_mechanical!(Fish, |s| s.body());

impl Fish {
    /// The drawing: the spine seen from above, the head a disc, the camera on the head.
    pub(crate) fn draw_at(&self, x: &[f64]) -> Drawing {
        let body_length = self.body().body_length;
        let mut pts = Vec::new();
        self.spine(x, &mut pts);
        let mut d = Drawing::default();
        for p in pts.windows(2) {
            d.line(v2(p[0][0], p[0][1]), v2(p[1][0], p[1][1]), Role::Body);
        }
        if let Some(h) = pts.first() {
            d.disc(v2(h[0], h[1]), (0.03 * body_length) as f32, Role::Accent);
            d.focus = v2(h[0], h[1]);
        }
        d
    }

    /// The joints' spring energy (the CPGs have none).
    pub(crate) fn joint_energy(&self, mode: Mode, x: &[f64]) -> f64 {
        self.body().energy(mode, x)
    }
}
