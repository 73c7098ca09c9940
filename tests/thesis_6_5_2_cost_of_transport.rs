//! Thesis 6.5.2, eq. 6.7 and table 6.1: the cost of transport of the CPG (neural cost),
//! of the offset action (action cost) and of both through one actuator (net cost),
//! `c = ∫|ω u| dt / (m g d)` over one stable cycle, for ground gradients and offsets.
//! The thesis's claims checked: the action cost grows linearly with the offset, the
//! neural cost stays about constant. The offset acts on the entrained walker through
//! `Symmetric<KneedWalkerCpg>` (the CPG's hip torque and the action's torques add).

use moit::actions::{Action, Symmetric};
use moit::analysis::{NewtonOptions, PoincareMap, Section};
use moit::integrate::Method;
use moit::models::KneedWalker;
use moit::models::walker_cpg::{KneedWalkerCpg, STEP_MAP_FREE};
use moit::scenario::Scenario;
use moit::sim::{Observer, SimOptions, Simulation, StepView};

struct Cost<'a> {
    sys: &'a Symmetric<KneedWalkerCpg>,
    dt: f64,
    next: f64,
    neural: f64,
    action: f64,
    net: f64,
}

impl Observer for Cost<'_> {
    fn on_step(&mut self, step: &StepView<'_>, _x: &[f64]) {
        let mut x = [0.0; 12];
        while self.next < step.t1() {
            step.state_at(self.next, &mut x);
            let w = &x[3..6];
            let uo = self.sys.plant.hip_torque(&x);
            let p_neural = uo * (w[0] - w[1]);
            let u1 = self.sys.control(step.mode(), &x);
            let p_action: f64 = u1.iter().zip(w).map(|(u, v)| u * v).sum();
            self.neural += p_neural.abs() * self.dt;
            self.action += p_action.abs() * self.dt;
            self.net += (p_neural + p_action).abs() * self.dt;
            self.next += self.dt;
        }
    }
}

/// `(action, neural, net)` cost of transport on ground `gradient` with `offset`, or None.
fn cost(gradient: f64, offset: f64) -> Option<(f64, f64, f64)> {
    let mut gait = Scenario::builtin("kneed-walker-cpg").unwrap();
    gait.set(&format!("slope={}", gradient + offset)).unwrap();
    let mut ground = gait.clone();
    ground.set(&format!("slope={gradient}")).unwrap();
    let plant = KneedWalkerCpg::from_params(&ground.params);
    let sys = Symmetric::new(plant, Action::offset(&[offset; 3])).unwrap();
    let opts = SimOptions::with_method(Method::dopri5(1e-10));
    // The entrained gait of slope gradient + offset (its cycle), rotated onto the ground
    // by the offset.
    let gait_cycle =
        moit::metrics::scenario_cycle(&gait, &moit::metrics::MetricsOptions::default()).ok()?;
    let mut x0 = gait_cycle.state.clone();
    for q in &mut x0[..3] {
        *q -= offset;
    }
    let section = Section::Event {
        mode: KneedWalker::KNEE_LOCKED,
        guard: KneedWalker::HEEL_STRIKE,
    };
    let map = PoincareMap::new(
        &sys,
        section,
        KneedWalker::KNEE_FREE,
        &x0,
        &STEP_MAP_FREE,
        opts,
    )
    .ok()?;
    let mut y: Vec<f64> = STEP_MAP_FREE.iter().map(|&i| x0[i]).collect();
    for _ in 0..40 {
        match map.apply(&y) {
            Ok(r) => y = r.y,
            Err(e) => {
                eprintln!("  map failed: {e}");
                return None;
            }
        }
    }
    let newton = NewtonOptions {
        tol: 1e-8,
        ..NewtonOptions::default()
    };
    let fp = match map.fixed_point(&y, &newton) {
        Ok(fp) => fp,
        Err(e) => {
            eprintln!("  newton failed: {e}");
            return None;
        }
    };
    if !fp.is_stable() {
        return None;
    }
    let mut sim = Simulation::new(&sys, KneedWalker::KNEE_FREE, &fp.x, opts).unwrap();
    let mut c = Cost {
        sys: &sys,
        dt: 1e-4,
        next: 0.0,
        neural: 0.0,
        action: 0.0,
        net: 0.0,
    };
    sim.run_to_event(5.0, &mut c, KneedWalker::is_heel_strike)
        .ok()?;
    let d = sim.state()[6] - fp.x[6];
    let w = sys.plant.walker().total_mass() * sys.plant.walker().g * d;
    Some((c.action / w, c.neural / w, c.net / w))
}

#[test]
fn table_6_1_action_cost_grows_with_the_offset_and_the_neural_cost_stays() {
    // (gradient, offset) rows of table 6.1; moit's slope is positive downhill, the
    // thesis's gradient negative downhill.
    let rows = [
        (0.06, 0.0),
        (0.03, 0.0),
        (0.03, 0.03),
        (0.0, 0.03),
        (0.0, 0.06),
        (0.0, 0.08),
        (-0.02, 0.08),
    ];
    let mut table = Vec::new();
    for (g, r) in rows {
        let c = cost(g, r);
        match c {
            Some((a, n, net)) => eprintln!(
                "gradient {:+.3} offset {r:.3}: action {a:.4} neural {n:.4} net {net:.4}",
                -g
            ),
            None => eprintln!("gradient {:+.3} offset {r:.3}: no stable cycle", -g),
        }
        table.push((g, r, c));
    }
    let get = |g: f64, r: f64| {
        table
            .iter()
            .find(|t| t.0 == g && t.1 == r)
            .and_then(|t| t.2)
    };
    let (a0, _, _) = get(0.03, 0.0).expect("a cycle without offset");
    assert!(a0.abs() < 1e-12, "no offset, no action cost");
    let (a3, n3, _) = get(0.0, 0.03).expect("level ground with offset 0.03");
    let (a6, n6, _) = get(0.0, 0.06).expect("level ground with offset 0.06");
    let ratio = a6 / a3;
    assert!(
        (1.6..2.5).contains(&ratio),
        "action cost about linear in the offset: {a3} -> {a6} ({ratio})"
    );
    assert!(
        (n6 / n3 - 1.0).abs() < 0.5,
        "neural cost about constant: {n3} vs {n6}"
    );
}
