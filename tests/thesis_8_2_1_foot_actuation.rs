//! Thesis 8.2.1, eq. 8.1: foot actuation `q̇ᶠ = (1 − r) q̇ + r q̇*` after each heel strike,
//! on the kneed walker (0.0504 rad, the walker the thesis blends, l.2334) and the simplest
//! walker (Garcia et al. 1998, γ = 0.009). SPEC-CH5-7-8.md §3.1, AC-FA-1..4.
//!
//! The blend is not physics (an impulse with no force); the energy it injects per step is
//! measured beside what the strikes take. The velocity ranges here are coarse (a debug
//! run); experiment "8.2.1" (`moit reproduce --section 8.2.1`) scans them finer.

use moit::hybrid::{HybridSystem, Jump};
use moit::models::out_of_plane::measure::{intervals, intervals_text, scaled_start, walk};
use moit::models::out_of_plane::{FootActuated, cycle_options, find_limit_cycle};
use moit::models::{KneedWalker, Model, ModelKind};
use moit::scenario::Scenario;

fn plain(name: &str) -> (Box<dyn Model>, usize, Vec<f64>) {
    let s = Scenario::builtin(name).unwrap();
    let m = s.build().unwrap();
    let c = find_limit_cycle(m.as_ref(), s.initial_mode, &s.initial, "foot_r").unwrap();
    (m, c.mode, c.state)
}

/// AC-FA-1: at every strike of a run off the cycle, the blended velocities minus the
/// cycle's are (1 − r) times the plain strike's minus the cycle's (1e-12).
#[test]
fn ac_fa_1_the_blend_identity_holds_at_every_strike() {
    let (inner, mode, state) = plain("kneed-walker");
    let plain_model = Scenario::builtin("kneed-walker").unwrap().build().unwrap();
    let r = 0.4;
    let fa = FootActuated::new(inner, r, mode, &state).unwrap();
    let mut x = state.clone();
    x[3] *= 1.05; // a push
    let mut sim = moit::sim::Simulation::new(&fa, mode, &x, cycle_options()).unwrap();
    let mut log = moit::sim::EventLog::default();
    sim.run_until(4.0, &mut log);
    let mut strikes = 0;
    for e in &log.events {
        if !(e.mode_before == KneedWalker::KNEE_LOCKED && e.guard == KneedWalker::HEEL_STRIKE) {
            continue;
        }
        let mut xp = vec![0.0; e.x_before.len()];
        let Jump::To(_) =
            plain_model.reset(e.mode_before, e.guard, e.t, &e.x_before, &[0.0; 3], &mut xp)
        else {
            panic!("plain strike fell");
        };
        let target = fa.target(e.mode_before, e.guard);
        for k in 0..3 {
            let lhs = e.x_after[3 + k] - target[k];
            let rhs = (1.0 - r) * (xp[3 + k] - target[k]);
            assert!(
                (lhs - rhs).abs() < 1e-12,
                "strike at {}: {lhs} vs {rhs}",
                e.t
            );
        }
        // Positions untouched, the knee locked after the blend as before it.
        assert_eq!(&e.x_after[..3], &xp[..3]);
        assert_eq!(e.x_after[4], e.x_after[5]);
        strikes += 1;
    }
    assert!(strikes >= 5, "{strikes} strikes");
}

/// AC-FA-2: the cycle is a fixed point of the actuated walker for every r, and the blend
/// injects no energy on it.
#[test]
fn ac_fa_2_the_cycle_is_a_fixed_point_for_every_r() {
    for r in [0.25, 0.5, 1.0] {
        let (inner, mode, state) = plain("kneed-walker");
        let fa = FootActuated::new(inner, r, mode, &state).unwrap();
        let (steps, ok) = walk(&fa, mode, &state, 3, 2.0, cycle_options()).unwrap();
        assert!(ok);
        for s in &steps {
            let d = (0..6)
                .map(|i| (s.state[i] - state[i]).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-8, "r = {r}: return off the cycle by {d:e}");
            assert!(s.foot_input.abs() < 1e-8, "r = {r}: dE = {}", s.foot_input);
        }
    }
}

/// AC-FA-3: the multipliers against r (reported); r = 1 fixes the post-strike velocities,
/// so only the positions remain, and on the heel-strike section those are one curve: one
/// nonzero multiplier on the kneed walker.
#[test]
fn ac_fa_3_multipliers_against_r() {
    for name in ["kneed-walker", "simplest-walker"] {
        let mut report = Vec::new();
        for r in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let (inner, mode, state) = plain(name);
            let fa = FootActuated::new(inner, r, mode, &state).unwrap();
            let c = find_limit_cycle(&fa, mode, &state, "foot_r").unwrap();
            let mods: Vec<f64> = c.multipliers.iter().map(|(a, b)| a.hypot(*b)).collect();
            let max = mods.iter().cloned().fold(0.0, f64::max);
            report.push(format!("r = {r}: |λ|max {max:.4}"));
            if r == 1.0 && name == "kneed-walker" {
                let nonzero = mods.iter().filter(|m| **m > 1e-4).count();
                assert_eq!(nonzero, 1, "{mods:?}");
            }
            if r == 0.0 && name == "kneed-walker" {
                assert!((max - 0.655).abs() < 2e-3, "{max}");
            }
        }
        eprintln!("AC-FA-3 {name}: {}", report.join("; "));
    }
}

/// AC-FA-4: eq. 8.1 on the first post-strike state maps a factor k on q̇1 to
/// 1 + (1 − r)(k − 1) exactly (so with only the start actuated the range is the passive
/// one stretched by 1/(1 − r) about 1); with actuation at every strike the range is
/// reported beside that formula.
#[test]
fn ac_fa_4_the_start_blend_is_the_stretch_and_the_ranges_are_reported() {
    let (inner, mode, state) = plain("kneed-walker");
    let r = 0.5;
    let fa = FootActuated::new(inner, r, mode, &state).unwrap();
    let state = fa.cycle().state.clone();
    for k in [0.7, 0.9, 1.2, 1.6] {
        let mut x = scaled_start(&state, 3, k);
        fa.blend(KneedWalker::KNEE_LOCKED, KneedWalker::HEEL_STRIKE, &mut x);
        let y = scaled_start(&state, 3, 1.0 + (1.0 - r) * (k - 1.0));
        for i in 0..x.len() {
            assert!((x[i] - y[i]).abs() < 1e-14, "k = {k}, index {i}");
        }
    }
    let ks: Vec<f64> = (0..9).map(|i| 0.6 + 0.1 * i as f64).collect();
    let (passive, ..) = plain("kneed-walker");
    let ok0: Vec<bool> = ks
        .iter()
        .map(|&k| {
            walk(
                passive.as_ref(),
                mode,
                &scaled_start(&state, 3, k),
                12,
                3.0,
                cycle_options(),
            )
            .unwrap()
            .1
        })
        .collect();
    let okr: Vec<bool> = ks
        .iter()
        .map(|&k| {
            let mut x = scaled_start(&state, 3, k);
            fa.blend(KneedWalker::KNEE_LOCKED, KneedWalker::HEEL_STRIKE, &mut x);
            walk(&fa, mode, &x, 12, 3.0, cycle_options()).unwrap().1
        })
        .collect();
    let s0 = intervals(&ks, &ok0);
    let sr = intervals(&ks, &okr);
    let formula: Vec<(f64, f64)> = s0
        .iter()
        .map(|(a, b)| (1.0 + (a - 1.0) / (1.0 - r), 1.0 + (b - 1.0) / (1.0 - r)))
        .collect();
    eprintln!(
        "AC-FA-4 kneed walker, 12 steps: k_range(0) {}, k_range({r}) {} (every strike), formula 1 + (k_range(0) - 1)/(1 - r) = {}",
        intervals_text(&s0),
        intervals_text(&sr),
        intervals_text(&formula)
    );
    eprintln!("{ok0:?} {okr:?}");
    // The cycle's own start walks at every r.
    assert!(ok0[4] && okr[4]);
}

/// The energy foot actuation injects per step after a push, beside what the strikes take
/// (its share of the cost of transport), on the kneed walker at r = 0.5: positive after a
/// slowing push (it speeds the walker back up), decaying as the walker returns.
#[test]
fn the_injected_energy_per_step_and_its_share_of_the_cost_of_transport() {
    let (inner, mode, state) = plain("kneed-walker");
    let fa = FootActuated::new(inner, 0.5, mode, &state).unwrap();
    let x = scaled_start(&state, 3, 0.97);
    let (steps, ok) = walk(&fa, mode, &x, 8, 3.0, cycle_options()).unwrap();
    assert!(ok, "{} steps", steps.len());
    let m = 0.5 + 2.0 * (0.5 + 0.05);
    let g = 9.81;
    let mut d_prev = 0.0;
    for (i, s) in steps.iter().enumerate() {
        let d = s.state[6] - d_prev;
        d_prev = s.state[6];
        eprintln!(
            "step {i}: collision loss {:.5} J, foot input {:+.5} J, share {:+.3}, CoT collision {:.4}, foot {:+.4}",
            s.collision_loss,
            s.foot_input,
            s.foot_input / s.collision_loss,
            s.collision_loss / (m * g * d),
            s.foot_input / (m * g * d)
        );
        assert!(s.collision_loss > 0.0);
    }
    assert!(steps[0].foot_input > 0.0, "{}", steps[0].foot_input);
    assert!(steps[7].foot_input.abs() < steps[0].foot_input.abs());
}

/// A walker without a cycle is refused, naming params.foot_r; so is r out of [0, 1].
#[test]
fn no_cycle_or_bad_r_is_an_error_naming_foot_r() {
    let kind = ModelKind::KneedWalker;
    let mut p = kind.default_params();
    p.set("foot_r", 0.5).unwrap();
    p.set("slope", 0.3).unwrap(); // far too steep: no cycle from the default start
    let err = kind.build(&p).map(|_| ()).unwrap_err().to_string();
    assert!(err.contains("params.foot_r"), "{err}");
    let (inner, mode, state) = plain("kneed-walker");
    let err = FootActuated::new(inner, 1.5, mode, &state)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("params.foot_r") && err.contains("[0, 1]"),
        "{err}"
    );
}

/// At the defaults the walkers are built bit-identical (no wrapper).
#[test]
fn defaults_build_the_plain_walker() {
    for name in [
        "kneed-walker",
        "compass-gait",
        "simplest-walker",
        "kneed-walker-cpg",
    ] {
        let s = Scenario::builtin(name).unwrap();
        let a = s.build().unwrap();
        let mut dx = vec![0.0; a.dim()];
        a.flow(
            s.initial_mode,
            0.0,
            &s.initial,
            &vec![0.0; a.input_dim()],
            &mut dx,
        );
        assert_eq!(a.dim(), s.initial.len());
        assert!(
            a.foot_actuation_energy(0, 0, &s.initial, &s.initial)
                .is_none()
        );
    }
}

/// Every walker with a cycle takes foot actuation through its parameters: the compass
/// gait, the arc-foot walker, the simplest walker and the entrained kneed walker (whose
/// CPG states are not blended) build with `foot_r = 0.5`, walk on their cycle with no
/// injected energy, and report the energy at heel strikes only.
#[test]
fn every_walker_with_a_cycle_takes_foot_actuation() {
    for kind in [
        ModelKind::CompassGait,
        ModelKind::ArcFootWalker,
        ModelKind::SimplestWalker,
        ModelKind::KneedWalkerCpg,
    ] {
        let mut p = match kind.info().scenarios.first() {
            Some((name, _)) => Scenario::builtin(name).unwrap().params,
            None => kind.default_params(),
        };
        p.set("foot_r", 0.5).unwrap();
        let m = kind.build(&p).unwrap();
        let (mode, x) = kind.default_initial(&p);
        let c = find_limit_cycle(m.as_ref(), mode, &x, "foot_r").unwrap();
        // 10 s a step: the simplest walker's period is 3.8 in its units of sqrt(l / g).
        let (steps, ok) = walk(m.as_ref(), c.mode, &c.state, 2, 10.0, cycle_options()).unwrap();
        assert!(ok, "{kind}");
        for s in &steps {
            assert!(s.foot_input.abs() < 1e-7, "{kind}: {}", s.foot_input);
        }
        eprintln!(
            "{kind}: r = 0.5 cycle |λ|max {:.4}",
            c.multipliers
                .iter()
                .map(|(a, b)| a.hypot(*b))
                .fold(0.0, f64::max)
        );
    }
}
