//! Thesis 7.2 (fig. 7.5-7.10, 7.12): motor invariant control of the stance: the speed
//! action stretches the portrait and the basin along `q̇`, fast convergence shrinks the
//! wobble by alternating the speed and energy actions at the events `q̇ = 0` and `q = 0`,
//! a CPG entrains the stance without enlarging its support region, and bending the knees
//! (a lower hip) restores the support a straight-legged heel strike lacks
//! (../shared/SPEC-CH5-7-8.md §2.4, AC-ST-3 and AC-ST-5..9).

use moit::analysis::PoincareMap;
use moit::experiments::largest_standing_speed;
use moit::integrate::Method;
use moit::models::{Model, ModelKind, Stance};
use moit::scenario::Scenario;
use moit::sim::{EventLog, Outcome, SimOptions, Simulation};

const V0: f64 = 1.09;

fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let mut s = Scenario::builtin(name).unwrap();
    for a in sets {
        s.set(a).unwrap();
    }
    s
}

fn opts(t_max: f64) -> SimOptions {
    let mut o = SimOptions::with_method(Method::dop853(1e-12));
    o.t_max = t_max;
    o
}

/// A run of `s`'s model from `x` (the mode from the state), mapped by nothing: `x` is
/// the actioned system's own state.
fn run_from(s: &Scenario, x: &[f64], t_max: f64) -> (Outcome, Simulation<Box<dyn Model>>) {
    let model = s.build().unwrap();
    let mode = model.mode_at(0, x);
    let mut sim = Simulation::new(model, mode, x, opts(t_max)).unwrap();
    let o = sim.run(&mut ());
    (o, sim)
}

fn stance_of(s: &Scenario) -> Stance {
    *s.build().unwrap().as_stance().unwrap()
}

/// AC-ST-3 (fig. 7.5): the speed action 1.6 makes the period `2π/(ε ω0)` = 1.236 s and
/// the basin's semi-axis along `q̇` `ε ω0 q_s`; along `q` it is unchanged.
#[test]
fn the_speed_action_stretches_the_basin_along_the_velocity() {
    let s = scenario("stance", &["speed=1.6"]);
    let m = stance_of(&s);
    let eps = 1.6;
    let period = 2.0 * std::f64::consts::PI / (eps * m.omega0);
    assert!((period - 1.236).abs() < 1e-3, "{period}");
    let x0 = [0.1, 0.4];
    let (_, sim) = run_from(&s, &x0, period);
    assert!((sim.state()[0] - x0[0]).abs() < 1e-9 && (sim.state()[1] - x0[1]).abs() < 1e-9);
    let (_, half) = run_from(&s, &x0, 0.5 * period);
    assert!((half.state()[0] + x0[0]).abs() < 1e-9, "{:?}", half.state());
    let edge_v = eps * m.omega0 * m.q_s();
    assert_eq!(
        run_from(&s, &[0.0, edge_v * (1.0 - 1e-9)], 5.0).0.code(),
        "time-up"
    );
    assert_eq!(
        run_from(&s, &[0.0, edge_v * (1.0 + 1e-9)], 5.0).0.code(),
        "fall"
    );
    let edge_q = m.q_s();
    assert_eq!(
        run_from(&s, &[edge_q * (1.0 - 1e-9), 0.0], 5.0).0.code(),
        "time-up"
    );
    assert_eq!(
        run_from(&s, &[edge_q * (1.0 + 1e-9), 0.0], 5.0).0.code(),
        "fall"
    );
}

/// AC-ST-5 (fig. 7.9 "wobbles endlessly"): with ε_s = 1.6 > ε_min = 1.198 the heel-strike
/// state stands for 50 periods at the constant amplitude `v0/(ε_s ω0)` = 0.2144 m; with
/// 1.1 it falls.
#[test]
fn the_speed_action_keeps_the_heel_strike_standing_at_constant_amplitude() {
    let s = scenario("stance", &["speed=1.6"]);
    let m = stance_of(&s);
    let period = 2.0 * std::f64::consts::PI / (1.6 * m.omega0);
    let model = s.build().unwrap();
    let mut sim = Simulation::new(model, 0, &[0.0, V0], opts(50.0 * period)).unwrap();
    let mut log = EventLog::default();
    assert_eq!(sim.run(&mut log).code(), "time-up");
    // Every entry into single support is at q_ds; the turn in between is the amplitude:
    // the energy (scaled) is constant, so is the amplitude v0/(ε ω0).
    let amplitude = V0 / (1.6 * m.omega0);
    assert!((amplitude - 0.2144).abs() < 1e-4);
    // The turns are at (k + ½) half periods, all 100 of them at the same amplitude.
    let mut probe = Simulation::new(s.build().unwrap(), 0, &[0.0, V0], opts(60.0)).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..100 {
        probe.run_until((k as f64 + 0.5) * 0.5 * period, &mut ());
        worst = worst.max((probe.state()[0].abs() - amplitude).abs());
        assert!(
            probe.state()[1].abs() < 1e-8,
            "turn {k}: {:?}",
            probe.state()
        );
    }
    assert!(worst < 1e-9, "{worst}");
    let slow = scenario("stance", &["speed=1.1"]);
    assert_eq!(run_from(&slow, &[0.0, V0], 10.0).0.code(), "fall");
    assert!(1.1 < m.least_speed_action(V0) && m.least_speed_action(V0) < 1.6);
}

/// AC-ST-6 (fig. 7.10 "shrinking amplitude"): fast convergence with ε_s = 1.6, ε_e = 0.8
/// halves the centre speed every half swing (to 1e-8) and the wobble is below 1 % of its
/// first amplitude after 7 half swings; the switches happen at the events.
#[test]
fn fast_convergence_halves_the_centre_speed_every_half_swing() {
    let s = scenario("stance-fast", &[]);
    let model = s.build().unwrap();
    let m = *model.as_stance().unwrap();
    let mut sim = Simulation::new(model, s.initial_mode, &s.initial, opts(10.0)).unwrap();
    let mut log = EventLog::default();
    assert_eq!(sim.run(&mut log).code(), "time-up");
    let centres: Vec<f64> = log.after("centre").map(|x| x[1].abs()).collect();
    let turns: Vec<f64> = log.after("turn").map(|x| x[0].abs()).collect();
    assert!(centres.len() >= 8, "{centres:?}");
    let mut v = V0;
    for c in &centres[..8] {
        v *= 0.5;
        assert!((c - v).abs() < 1e-8, "{c} vs {v}");
    }
    // A_k = v0 (ε_e/ε_s)^(k-1) / (ε_s ω0): the first 0.2144 m.
    for (k, a) in turns.iter().take(8).enumerate() {
        let closed = V0 * 0.5f64.powi(k as i32) / (1.6 * m.omega0);
        assert!((a - closed).abs() < 1e-8, "turn {k}: {a} vs {closed}");
    }
    assert!(turns[7] < 0.01 * turns[0]);
    // The outward quarter lasts π/(2 ε_s ω0) = 0.309 s, the inward one 0.618 s.
    let t0 = log.events[0].t;
    assert!((t0 - 0.5 * std::f64::consts::PI / (1.6 * m.omega0)).abs() < 1e-8);
    assert!((log.events[1].t - t0 - 0.5 * std::f64::consts::PI / (0.8 * m.omega0)).abs() < 1e-8);
}

/// AC-ST-7 (fig. 7.6): on the CPG-entrained stance the adjoint energy scaling 0.5 gives the
/// cycle scaled by 0.5 in `q` and `q̇` with the same period (the plant is linear in double
/// support, the damping included); the adjoint time scaling ε (exact without damping) runs
/// the same orbit ε times faster.
#[test]
fn the_adjoint_scales_the_entrained_stance() {
    let tight = |mut s: Scenario| {
        s.sim.integrator = Method::dop853(1e-13);
        s
    };
    let base = tight(scenario("stance-entrained", &[]));
    let half = tight(scenario("stance-entrained", &["energy=0.5", "adjoint=1"]));
    let (mut a, mut b) = (base.simulation().unwrap(), half.simulation().unwrap());
    let mut worst: f64 = 0.0;
    for k in 1..=400 {
        let t = 0.1 * k as f64;
        a.run_until(t, &mut ());
        b.run_until(t, &mut ());
        for i in 0..2 {
            worst = worst.max((b.state()[i] - 0.5 * a.state()[i]).abs());
        }
        for i in 2..6 {
            worst = worst.max((b.state()[i] - a.state()[i]).abs());
        }
    }
    assert!(worst < 1e-8, "{worst}");
    // Time scaling on the undamped entrained stance (it has no cycle, but the flow is
    // conjugate): x̃(t/ε) = (q, ε q̇, z)(t).
    let eps = 1.3;
    let free = tight(scenario("stance-entrained", &["damping=0"]));
    let fast = tight(scenario(
        "stance-entrained",
        &["damping=0", "speed=1.3", "adjoint=1"],
    ));
    let (mut a, mut b) = (free.simulation().unwrap(), fast.simulation().unwrap());
    let mut worst: f64 = 0.0;
    for k in 1..=30 {
        let t = 0.1 * k as f64;
        if a.run_until(t, &mut ()).is_some() || b.run_until(t / eps, &mut ()).is_some() {
            break;
        }
        worst = worst
            .max((b.state()[0] - a.state()[0]).abs())
            .max((b.state()[1] - eps * a.state()[1]).abs());
    }
    assert!(worst < 1e-8, "{worst}");
}

/// AC-ST-8 (7.2.1): with the CPG a limit cycle forms and at least 95 % of a 20 × 20 grid
/// inside the support ellipse converges to it within 20 periods (1e-6); and entrainment
/// "does not boost the stability": the largest centre speed that does not fall, with the
/// CPG over without, is within [0.9, 1.1].
#[test]
fn entrainment_forms_a_cycle_but_does_not_enlarge_the_support_region() {
    let s = scenario("stance-entrained", &[]);
    let cycle = moit::cycle::scenario_cycle(&s, &moit::metrics::MetricsOptions::default()).unwrap();
    assert!(cycle.is_stable(), "{:?}", cycle.fixed_point.multipliers);
    let m = stance_of(&s);
    let period = cycle.period();
    assert!(
        (period - 2.0 * std::f64::consts::PI / m.omega0).abs() < 0.2,
        "{period}"
    );
    let z = s.initial[2..].to_vec();
    let (qs, vs) = (m.q_s(), m.omega0 * m.q_s());
    let (mut inside, mut converged) = (0, 0);
    for i in 0..20 {
        for j in 0..20 {
            let q = qs * (-1.0 + (i as f64 + 0.5) / 10.0);
            let v = vs * (-1.0 + (j as f64 + 0.5) / 10.0);
            if q * q / (qs * qs) + v * v / (vs * vs) >= 1.0 {
                continue;
            }
            inside += 1;
            let mut x = vec![q, v];
            x.extend_from_slice(&z);
            let (o, sim) = run_from(&s, &x, 20.0 * period);
            if o.code() != "time-up" {
                continue;
            }
            // On the cycle: the next crossing of q = 0 rising is the fixed point.
            let d = distance_to_cycle(&s, sim.state(), &cycle.state);
            if d < 1e-6 {
                converged += 1;
            }
        }
    }
    let share = converged as f64 / inside as f64;
    assert!(share >= 0.95, "{converged} of {inside}");
    let with = largest_standing_speed(&s).unwrap();
    let without = largest_standing_speed(&scenario("stance-entrained", &["h_o=0"])).unwrap();
    let ratio = with / without;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "with {with}, without {without}"
    );
}

/// From `x`, the next crossing of the cycle's section (`q = 0` rising) by the model's
/// Poincaré map, against the cycle's section state (max norm over the free coordinates).
fn distance_to_cycle(s: &Scenario, x: &[f64], cycle: &[f64]) -> f64 {
    let model = s.build().unwrap();
    let spec = model.cycle_spec().unwrap();
    let mode = model.mode_at(0, x);
    let map = PoincareMap::new(
        model.as_ref(),
        spec.section,
        mode,
        x,
        &spec.free,
        opts(100.0),
    )
    .unwrap();
    let y: Vec<f64> = spec.free.iter().map(|&i| x[i]).collect();
    match map.apply(&y) {
        Ok(r) => spec
            .free
            .iter()
            .map(|&i| (r.x[i] - cycle[i]).abs())
            .fold(0.0, f64::max),
        Err(_) => f64::INFINITY,
    }
}

/// AC-ST-9 (7.3.1, knee bending, geometric region): straight legs at heel strike leave
/// only the foot (`q_s = l_f`), so the heel-strike speed needs ε ≥ v0/(ω0 l_f); lowering
/// the hip to `h_b = √(L² − d²)` = 0.8812 restores `q_s = d/2 + l_f` and ε_min = 1.141. The
/// least speed action falls as the hip lowers.
#[test]
fn bending_the_knees_restores_the_support_region() {
    let h0 = (1.0f64 - 0.4727f64.powi(2) / 4.0).sqrt();
    let straight = scenario("stance", &["region=geometric", &format!("h={h0}")]);
    let m = stance_of(&straight);
    assert!(
        m.q_ds() < 1e-12 && (m.q_s() - 0.05).abs() < 1e-12,
        "{}",
        m.q_s()
    );
    let need = V0 / (m.omega0 * 0.05);
    assert!((m.least_speed_action(V0) - need).abs() < 1e-12 && need > 6.0);
    let hb = (1.0f64 - 0.4727f64.powi(2)).sqrt();
    assert!((hb - 0.8812).abs() < 1e-4);
    let bent = stance_of(&scenario(
        "stance",
        &["region=geometric", &format!("h={hb}")],
    ));
    assert!((bent.q_s() - 0.28635).abs() < 1e-9);
    assert!((bent.omega0 - 3.3365).abs() < 1e-4);
    assert!((bent.least_speed_action(V0) - 1.141).abs() < 1e-3);
    // Monotone: lower hip, less action needed.
    let mut last = f64::INFINITY;
    for k in 0..=10 {
        let h = h0 - (h0 - hb) * k as f64 / 10.0;
        let e = stance_of(&scenario(
            "stance",
            &["region=geometric", &format!("h={h}")],
        ))
        .least_speed_action(V0);
        assert!(e <= last + 1e-12, "h {h}: {e} after {last}");
        last = e;
    }
    // And it stands where the closed form says, under the speed action it needs.
    let s = scenario(
        "stance",
        &[
            "region=geometric",
            &format!("h={hb}"),
            &format!("speed={}", 1.05 * 1.141),
        ],
    );
    assert_eq!(run_from(&s, &[0.0, V0], 20.0).0.code(), "time-up");
    let _ = ModelKind::Stance;
}
