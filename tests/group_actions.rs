//! The group parameters (thesis ch. 4, 5.1.2, 6.3) as every model's live parameters:
//! a scenario with an action is the action applied to the unactioned run (to 1e-9 over 20
//! periods or steps), the speed action divides the cycle's period by exactly `ε` and keeps
//! its multipliers, the parameters compose by the group law, the CPG's adjoint carries the
//! ball's entrained bounce from an apex of 5 to 15, and bad values are refused by name.

use moit::Error;
use moit::integrate::Method;
use moit::metrics::{MetricsOptions, scenario_cycle};
use moit::models::ModelKind;
use moit::params::ParamGroup;
use moit::scenario::Scenario;
use moit::sim::{RowKind, SimOptions, Trace};
use moit::symmetry::Action;

fn tight(t_max: f64) -> SimOptions {
    SimOptions {
        t_max,
        ..SimOptions::with_method(Method::dop853(1e-12))
    }
}

fn scenario(name: &str, t_max: f64) -> Scenario {
    let mut s = Scenario::builtin(name)
        .or_else(|_| ModelKind::from_name(name).map(Scenario::for_model))
        .unwrap();
    s.sim = tight(t_max);
    s
}

fn with(base: &Scenario, sets: &[&str]) -> Scenario {
    let mut s = base.clone();
    for a in sets {
        s.set(a).unwrap();
    }
    s
}

/// Largest difference between `g(x(t))` of the unactioned run and the actioned run at
/// `g(t) = t/s + τ`, over samples every `dt` up to `t_end`, and the events of both runs.
fn conjugacy(reference: &Scenario, acted: &Scenario, t_end: f64, dt: f64) -> (f64, usize, usize) {
    let from = reference.model.group_action(&reference.params).unwrap();
    let to = acted.model.group_action(&acted.params).unwrap();
    let g = to.compose(&from.inverse());
    let mut sim = reference.simulation().unwrap();
    let mut trace = Trace::sampled(&sim, dt);
    sim.run_until(t_end, &mut trace);
    assert!(
        sim.outcome().is_none(),
        "{}: {:?}",
        reference.name,
        sim.outcome()
    );
    let mut other = acted.simulation().unwrap();
    // Clocks (a walker's `step_time`, time since the last strike) are not coordinates:
    // the action does not map them.
    let model = reference.build().unwrap();
    let compared: Vec<usize> = (0..model.dim())
        .filter(|&i| !model.state_name(i).ends_with("time"))
        .collect();
    let mut worst: f64 = 0.0;
    let mut gx = vec![0.0; trace.rows[0].x.len()];
    for row in trace
        .rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::Sample | RowKind::Start))
    {
        other.run_until(g.apply_time(row.t), &mut ());
        assert!(other.outcome().is_none(), "{:?}", other.outcome());
        g.apply_state(&row.x, &mut gx);
        let err = compared
            .iter()
            .map(|&i| (gx[i] - other.state()[i]).abs())
            .fold(0.0, f64::max);
        worst = worst.max(err);
    }
    (worst, sim.events(), other.events())
}

fn assert_conjugate(name: &str, sets: &[&str], t_end: f64) {
    let reference = scenario(name, 1e4);
    let acted = with(&reference, sets);
    let (err, events, acted_events) = conjugacy(&reference, &acted, t_end, 0.01);
    println!("{name} {sets:?}: conjugacy error {err:.3e}, {events} events");
    // The entrained walker's Matsuoka flow has kinks (`[s]⁺`) that are not events: the two
    // runs step across them differently, which bounds their agreement at ~1e-7 for any
    // tolerance (measured: 6.4e-8 at dop853 1e-12); the passive models reach 1e-10.
    let tol = if name.contains("cpg") { 2e-7 } else { 1e-9 };
    assert!(err < tol, "{name} {sets:?}: conjugacy error {err:e}");
    assert_eq!(events, acted_events, "{name} {sets:?}");
}

#[test]
fn every_model_lists_its_actions_live_and_at_the_identity() {
    for &kind in ModelKind::ALL {
        let keys: Vec<_> = kind
            .params()
            .iter()
            .filter(|s| s.group == ParamGroup::Action)
            .collect();
        assert!(!keys.is_empty(), "{kind} has no action");
        for s in &keys {
            assert!(!s.restarts, "{kind}.{} must be live", s.key);
            assert!(s.check(s.default).is_ok());
        }
        // The model's own table comes first, unchanged.
        let own = kind.info().params;
        assert_eq!(&kind.params()[..own.len()], own, "{kind}");
        // At the identity the model is the unwrapped one: the same flow, bit for bit.
        let p = kind.default_params();
        let g = kind.group_action(&p).unwrap();
        assert_eq!(g, Action::identity(kind.info().dof.unwrap_or(0)), "{kind}");
    }
    let walker: Vec<_> = ModelKind::KneedWalker
        .params()
        .iter()
        .filter(|s| s.group == ParamGroup::Action)
        .map(|s| s.key)
        .collect();
    assert_eq!(walker, ["offset", "speed", "energy", "time_shift"]);
    let cpg: Vec<_> = ModelKind::BouncingBallCpg
        .params()
        .iter()
        .filter(|s| s.group == ParamGroup::Action)
        .map(|s| s.key)
        .collect();
    assert_eq!(cpg, ["energy", "time_shift", "adjoint"]);
}

#[test]
fn oscillators_under_actions_are_the_transformed_runs() {
    // 20 periods of the mass-spring (2 pi) and of the Duffing oscillator (< 2 pi).
    let t = 20.0 * std::f64::consts::TAU;
    for sets in [
        &["speed=1.7"][..],
        &["offset=0.4"],
        &["energy=1.5"],
        &["time_shift=0.3"],
        &["speed=0.6", "energy=1.3", "offset=-0.25", "time_shift=1.1"],
    ] {
        assert_conjugate("mass-spring", sets, t);
        assert_conjugate("duffing", sets, t);
    }
    // The linear damped spring's energy scaling is natural (it decays, no cycle), and so
    // is the ball's in gravity (`q ↦ ε² q`) until its bounces pile up.
    assert_conjugate("damped-spring", &["energy=2"], 30.0);
    assert_conjugate("bouncing-ball", &["energy=1.5"], 3.0);
    // The damped ship: the offset and the controlled energy scaling stay exact with its
    // damping (linear in q', which both leave linear); its speed would not.
    assert_conjugate("ship", &["offset=0.2"], 40.0);
    assert_conjugate("ship", &["energy=0.7", "time_shift=0.4"], 40.0);
    let ship = Scenario::builtin("ship").unwrap();
    let fast = with(&ship, &["speed=1.3"]);
    assert!(
        !fast.model.group_action_is_exact(&fast.params),
        "d > 0: approximate"
    );
}

#[test]
fn at_the_identity_the_model_is_the_one_without_actions_bit_for_bit() {
    // The registry's table (with the actions at their defaults) against the model's own
    // table (no action keys at all): the same trajectory, bit for bit.
    for name in [
        "kneed-walker",
        "kneed-walker-cpg",
        "mass-spring",
        "ball-cpg",
    ] {
        let s = Scenario::builtin(name).unwrap();
        let own = moit::params::Params::defaults(s.model.name(), s.model.info().params);
        let mut a = s.simulation().unwrap();
        let b = s.model.build(&own).unwrap();
        let mut b = moit::sim::Simulation::new(b, s.initial_mode, &s.initial, s.sim).unwrap();
        a.run_until(3.0, &mut ());
        b.run_until(3.0, &mut ());
        assert_eq!(a.state(), b.state(), "{name}");
    }
}

#[test]
fn time_shifts_relabel_the_clock_and_keep_the_run_length() {
    let base = scenario("kneed-walker-cpg", 5.0);
    let shifted = with(&base, &["time_shift=1.5"]);
    let mut sim = shifted.simulation().unwrap();
    assert_eq!(sim.time(), 1.5);
    sim.run(&mut ());
    assert!(
        (sim.time() - 6.5).abs() < 1e-9,
        "5 s long from 1.5: {}",
        sim.time()
    );
    // A live speed change with a time shift set leaves the clock alone; a change of the
    // time shift moves it by the change.
    let mut live = base.simulation().unwrap();
    live.run_until(2.0, &mut ());
    let live =
        moit::models::group::live_change(base.model, &base.params, &shifted.params, None, &live)
            .unwrap();
    assert!((live.time() - 3.5).abs() < 1e-12);
    let faster = with(&shifted, &["speed=1.2"]);
    let live =
        moit::models::group::live_change(base.model, &shifted.params, &faster.params, None, &live)
            .unwrap();
    assert!((live.time() - 3.5).abs() < 1e-12, "{}", live.time());
    // The group element composes the two by the group law: t ↦ t/s + τ, not (t + τ)/s.
    let g = faster.model.group_action(&faster.params).unwrap();
    assert!((g.apply_time(2.4) - (2.4 / 1.2 + 1.5)).abs() < 1e-15);
    let back = g.inverse();
    assert!((back.apply_time(g.apply_time(0.7)) - 0.7).abs() < 1e-15);
}

#[test]
fn the_mass_spring_period_shrinks_by_one_over_speed() {
    let base = scenario("mass-spring", 1e3);
    for eps in [0.5, 1.3, 2.5] {
        let s = with(&base, &[&format!("speed={eps}")]);
        let mut sim = s.simulation().unwrap();
        let period = std::f64::consts::TAU / eps; // m = k = 1
        sim.run_until(20.0 * period, &mut ());
        let back = sim
            .state()
            .iter()
            .zip(&s.initial)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            back < 1e-9,
            "speed {eps}: after 20 periods {back:e} from the start"
        );
        // Half a period is the opposite turning point: the period is not shorter.
        let mut half = s.simulation().unwrap();
        half.run_until(0.5 * period, &mut ());
        assert!((half.state()[0] + s.initial[0]).abs() < 1e-9);
    }
}

#[test]
fn the_cpg_ball_under_energy_with_the_adjoint_is_the_transformed_run() {
    // 20 bounces of 2 s; energy^2 = 3 (the thesis's 5 -> 15) and a time shift.
    let eps = format!("energy={}", 3f64.sqrt());
    assert_conjugate("ball-cpg", &[&eps], 40.0);
    assert_conjugate("ball-cpg", &["energy=0.8", "time_shift=0.5"], 40.0);
    // Its bounce period is ε times the reference's (t ↦ ε t), the multipliers are kept.
    let base = scenario("ball-cpg", 400.0);
    let c0 = cycle(&base);
    let c = cycle(&with(&base, &[&eps]));
    println!(
        "ball-cpg energy^2 = 3: period {:.9} -> {:.9}, |lambda| {:?} -> {:?}",
        c0.period(),
        c.period(),
        moduli(&c0),
        moduli(&c)
    );
    assert!((c.period() / (3f64.sqrt() * c0.period()) - 1.0).abs() < 1e-9);
    for (a, b) in moduli(&c0).iter().zip(moduli(&c)) {
        assert!((a - b).abs() < 1e-3, "{a} -> {b}");
    }
}

#[test]
fn given_initial_components_are_mapped_with_the_rest() {
    let mut s = Scenario::builtin("mass-spring").unwrap();
    s.set("offset=0.5").unwrap();
    s.set_initial("q", 2.0).unwrap();
    assert_eq!(s.initial[0], 2.5);
    let text = "model = \"mass-spring\"\n[action]\noffset = 0.5\n[initial]\nq = 2.0\n";
    assert_eq!(
        Scenario::from_toml_str(text, "t").unwrap().initial,
        s.initial
    );
}

#[test]
fn the_arc_foot_offset_is_labelled_an_approximation_and_is_one() {
    let reference = scenario("arc-foot-walker", 1e4);
    let acted = with(&reference, &["offset=0.02"]);
    assert!(!acted.model.group_action_is_exact(&acted.params));
    let (err, _, _) = conjugacy(&reference, &acted, 10.0, 0.01);
    println!("arc-foot-walker offset 0.02: {err:.3e} from the rotated gait");
    assert!(err > 1e-6, "{err:e}");
    // Its speed action is exact.
    let fast = with(&reference, &["speed=1.2"]);
    assert!(fast.model.group_action_is_exact(&fast.params));
    let (err, _, _) = conjugacy(&reference, &fast, 10.0, 0.01);
    assert!(err < 1e-9, "{err:e}");
}

#[test]
fn walkers_under_actions_are_the_transformed_runs() {
    // 20 steps of each: the reference periods (s).
    for (name, period) in [
        ("rimless-wheel", 1.0345),
        ("compass-gait", 0.7343),
        ("kneed-walker", 0.5643),
        ("kneed-walker-cpg", 0.5060),
    ] {
        for sets in [
            &["speed=1.3"][..],
            &["offset=0.04"],
            &["speed=0.8", "offset=-0.03", "time_shift=0.2"],
        ] {
            assert_conjugate(name, sets, 20.0 * period);
        }
    }
}

fn cycle(s: &Scenario) -> moit::metrics::Cycle {
    let opts = MetricsOptions {
        tol: 1e-11,
        ..MetricsOptions::default()
    };
    scenario_cycle(s, &opts).unwrap_or_else(|e| panic!("{}: {e}", s.name))
}

fn moduli(c: &moit::metrics::Cycle) -> Vec<f64> {
    c.fixed_point
        .multipliers
        .iter()
        .map(|(re, im)| re.hypot(*im))
        .collect()
}

#[test]
fn speed_divides_the_period_and_keeps_the_multipliers() {
    for name in [
        "rimless-wheel",
        "compass-gait",
        "kneed-walker",
        "kneed-walker-cpg",
    ] {
        let base = scenario(name, 60.0);
        let c0 = cycle(&base);
        for eps in [0.7, 1.4] {
            let s = with(&base, &[&format!("speed={eps}")]);
            let c = cycle(&s);
            let ratio = c.period() * eps / c0.period();
            println!(
                "{name} speed {eps}: period {:.9} -> {:.9}, |lambda| {:?} -> {:?}",
                c0.period(),
                c.period(),
                moduli(&c0),
                moduli(&c)
            );
            assert!((ratio - 1.0).abs() < 1e-9, "{name}: period ratio {ratio}");
            // The multipliers come from a finite-difference Jacobian of the step map:
            // to ~1e-8 for the smooth passive flows, ~1e-4 through the CPG's kinks.
            let tol = if name.ends_with("-cpg") { 1e-3 } else { 1e-7 };
            for (a, b) in moduli(&c0).iter().zip(moduli(&c)) {
                assert!((a - b).abs() < tol, "{name}: multiplier {a} -> {b}");
            }
            // The fixed point is the reference's mapped by the action.
            let g = s.model.group_action(&s.params).unwrap();
            let mut gx = c0.state.clone();
            g.apply_state(&c0.state, &mut gx);
            let d = gx
                .iter()
                .zip(&c.state)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-8, "{name} speed {eps}: fixed point {d:e} from g(x*)");
        }
    }
}

#[test]
fn the_walker_offset_walks_uphill_with_the_same_gait() {
    // Thesis fig. 6.36: an offset of 0.08 rad walks the 0.0504 rad gait up a 0.0296 rad
    // slope; period and step are the passive gait's.
    let base = scenario("kneed-walker", 60.0);
    let c0 = cycle(&base);
    let s = with(&base, &["offset=0.08"]);
    let c = cycle(&s);
    assert!((c.period() - c0.period()).abs() < 1e-9);
    assert!((c.step_length.unwrap() - c0.step_length.unwrap()).abs() < 1e-8);
    for (a, b) in moduli(&c0).iter().zip(moduli(&c)) {
        assert!((a - b).abs() < 1e-6);
    }
    // Every angle is the reference's plus 0.08.
    for k in 0..3 {
        assert!((c.state[k] - c0.state[k] - 0.08).abs() < 1e-8);
    }
}

#[test]
fn group_law_two_speeds_compose_to_their_product() {
    let kind = ModelKind::KneedWalker;
    let mut p = kind.default_params();
    let at = |p: &mut moit::params::Params, eps: f64| {
        p.set("speed", eps).unwrap();
        kind.group_action(p).unwrap()
    };
    let g12 = at(&mut p, 1.2);
    let g15 = at(&mut p, 1.5);
    let g18 = at(&mut p, 1.8);
    let composed = g15.compose(&g12);
    assert!((composed.time_scale - g18.time_scale).abs() < 1e-15);
    assert_eq!(composed.offset, g18.offset);
    // An action and its inverse give the identity, both ways.
    p.set("offset", 0.05).unwrap();
    p.set("time_shift", 0.3).unwrap();
    let g = kind.group_action(&p).unwrap();
    for id in [g.compose(&g.inverse()), g.inverse().compose(&g)] {
        assert!((id.scale - 1.0).abs() < 1e-15 && (id.time_scale - 1.0).abs() < 1e-15);
        assert!(id.offset.iter().all(|b| b.abs() < 1e-15) && id.time_shift.abs() < 1e-15);
    }
    // In runs: speed 1.5 applied to the speed-1.2 run is the speed-1.8 run.
    let base = scenario("kneed-walker", 1e3);
    let (a, b) = (with(&base, &["speed=1.2"]), with(&base, &["speed=1.8"]));
    let (err, _, _) = conjugacy(&a, &b, 10.0, 0.01);
    assert!(err < 1e-9, "{err:e}");
}

/// The settled apex of a bouncing ball: the highest point over the last 10 s.
fn settled_apex(s: &Scenario, t: f64) -> f64 {
    let mut sim = s.simulation().unwrap();
    let mut trace = Trace::sampled(&sim, 0.001);
    sim.run_until(sim.time() + t, &mut trace);
    let end = sim.time();
    trace
        .rows
        .iter()
        .filter(|r| r.t > end - 10.0)
        .map(|r| r.x[0])
        .fold(f64::MIN, f64::max)
}

#[test]
fn the_adjoint_carries_the_ball_from_5_to_15_and_the_plant_alone_does_not() {
    let mut base = Scenario::builtin("ball-cpg").unwrap();
    base.sim.t_max = 1e4;
    let reference = settled_apex(&base, 120.0);
    assert!((reference - 5.0).abs() < 0.05, "{reference}");
    let eps = 3f64.sqrt();
    let adjoint = settled_apex(&with(&base, &[&format!("energy={eps}")]), 120.0);
    println!("apex: reference {reference:.4}, energy^2 = 3 with the adjoint {adjoint:.4}");
    assert!(
        (adjoint - 3.0 * reference).abs() < 1e-6 * reference,
        "{adjoint}"
    );
    // Plant only: the CPG keeps its period, so the ball falls back to its own height.
    let plant_only = settled_apex(
        &with(&base, &[&format!("energy={eps}"), "adjoint=0"]),
        200.0,
    );
    println!("plant only: apex {plant_only:.4}");
    assert!((plant_only - reference).abs() < 0.05, "{plant_only}");
}

#[test]
fn bad_actions_are_refused_by_name() {
    let mut s = Scenario::builtin("kneed-walker").unwrap();
    let message = |r: Result<(), Error>| match r {
        Ok(()) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    let e = message(s.set("speed=0"));
    assert!(e.contains("params.speed") && e.contains("[0.2, 3]"), "{e}");
    let e = message(s.set("energy=-1"));
    assert!(e.contains("params.energy"), "{e}");
    let e = message(s.set("offset=0.3"));
    assert!(
        e.contains("params.offset") && e.contains("[-0.15, 0.15] rad"),
        "{e}"
    );
    // The walker's energy walks the gait of slope energy^2 slope: beyond its slopes, no.
    let e = message(s.set("energy=3"));
    assert!(
        e.contains("params.energy") && e.contains("[0.8, 1.4]"),
        "{e}"
    );
    let mut steep = Scenario::builtin("kneed-walker").unwrap();
    steep.set("slope=0.4").unwrap();
    let e = message(steep.set("energy=1.3"));
    assert!(e.contains("params.energy") && e.contains("slope"), "{e}");
    // A model without an action refuses its key.
    let e = message(Scenario::builtin("bouncing-ball").unwrap().set("speed=1.2"));
    assert!(e.contains("params.speed") && e.contains("energy"), "{e}");
    // Scenario files: `[action]` takes the action keys only.
    let text = "model = \"mass-spring\"\n[action]\nspeed = 2.0\n";
    let s = Scenario::from_toml_str(text, "t").unwrap();
    assert_eq!(s.params.get("speed"), 2.0);
    let round = Scenario::from_toml_str(&s.to_toml(), "t").unwrap();
    assert_eq!(round.params, s.params);
    let twice = "model = \"mass-spring\"\n[params]\nspeed = 2.0\n[action]\nspeed = 1.5\n";
    let e = Scenario::from_toml_str(twice, "t").unwrap_err().to_string();
    assert!(e.contains("action.speed") && e.contains("once"), "{e}");
    // The adjoint is a switch: 0 or 1.
    let mut ball = Scenario::builtin("ball-cpg").unwrap();
    let e = message(ball.set("adjoint=0.3"));
    assert!(
        e.contains("params.adjoint") && e.contains("0 (the plant only) or 1"),
        "{e}"
    );
    // The wheel leaves the ground past 1.8 times its speed: the range says so.
    let e = message(Scenario::builtin("rimless-wheel").unwrap().set("speed=2"));
    assert!(
        e.contains("params.speed") && e.contains("[0.2, 1.8]"),
        "{e}"
    );
    let bad = "model = \"mass-spring\"\n[action]\nk = 2.0\n";
    let e = Scenario::from_toml_str(bad, "t").unwrap_err().to_string();
    assert!(e.contains("action.k") && e.contains("speed"), "{e}");
}

#[test]
fn the_game_api_sets_actions_live_and_keeps_running_on_bad_ones() {
    let s = Scenario::builtin("kneed-walker-cpg").unwrap();
    let mut c = moit::game::Character::new(&s, 0.01).unwrap();
    for _ in 0..100 {
        c.step(0.01);
    }
    let before = c.simulation().state()[3];
    c.set_param("speed=1.2").unwrap();
    // The state is mapped: the walker walks the faster gait at once.
    assert!((c.simulation().state()[3] - 1.2 * before).abs() < 1e-12);
    let t = c.time();
    let e = c.set_param("speed=0").unwrap_err().to_string();
    assert!(e.contains("params.speed"), "{e}");
    assert_eq!(c.time(), t);
    for _ in 0..300 {
        assert!(c.step(0.01).is_none(), "the walker falls at speed 1.2");
    }
    // A time shift delays the motion: the clock jumps, the state stays.
    let x = c.simulation().state().to_vec();
    c.set_param("time_shift=0.25").unwrap();
    assert!((c.time() - t - 3.0 - 0.25).abs() < 1e-9, "{}", c.time());
    assert_eq!(c.simulation().state(), &x[..]);
}

#[test]
fn a_live_speed_change_converges_onto_the_predicted_cycle() {
    // The app's picture: the run keeps its state when the slider moves, and settles on
    // g(C), the reference cycle mapped by the action.
    let base = scenario("kneed-walker-cpg", 200.0);
    let c0 = cycle(&base);
    let mut sim = base.simulation().unwrap();
    sim.run_until(5.0, &mut ());
    let acted = with(&base, &["speed=1.25"]);
    let mut live =
        moit::models::group::live_change(acted.model, &base.params, &acted.params, None, &sim)
            .unwrap();
    // Knocked off the cycle: it comes back to g(C).
    moit::models::push(&mut live, &[-0.05, 0.0, 0.0]).unwrap();
    let mut trace = Trace::events_only(&live);
    live.run_until(60.0, &mut trace);
    assert!(live.outcome().is_none());
    let g = acted.model.group_action(&acted.params).unwrap();
    let mut predicted = c0.state.clone();
    g.apply_state(&c0.state, &mut predicted);
    // The last heel strike's post-impact state is on the predicted cycle.
    let after = trace
        .rows
        .iter()
        .rev()
        .find(|r| matches!(r.kind, RowKind::AfterJump("heel-strike")))
        .expect("heel strikes");
    let d = (0..6)
        .map(|k| (after.x[k] - predicted[k]).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-6, "{d:e}");
}
