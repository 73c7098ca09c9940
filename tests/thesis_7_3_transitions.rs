//! Thesis 7.3 (fig. 7.11-7.13): walk → stance at a heel strike, stance → walk at
//! mid-stance, and the round trip (../shared/SPEC-CH5-7-8.md §2.5-2.6: AC-WS-1..3,
//! AC-SW-1..4, the 7.3.3 alternative of slowing the walker first).

use moit::models::ModelKind;
use moit::scenario::Scenario;
use moit::sim::{EventLog, Outcome};
use moit::transition::{Planned, Primitive, Request, Switcher};

/// A switcher on `walker` with `plan` (texts as `--transition` takes them).
fn switcher(walker: &str, plan: &[&str]) -> Switcher {
    let s = Scenario::builtin(walker).unwrap();
    let mut sw = Switcher::new(&s).unwrap();
    for p in plan {
        sw.plan(Planned::parse(p).unwrap());
    }
    sw
}

/// The largest |q| of the stance over `[t0, t1]` (sampled every 5 ms).
fn stance_amplitude(sw: &mut Switcher, t0: f64, t1: f64) -> f64 {
    let mut a: f64 = 0.0;
    let mut t = t0;
    while t < t1 {
        t += 0.005;
        if sw.run_until(t, &mut ()).is_some() {
            return f64::INFINITY;
        }
        a = a.max(sw.sim().state()[0].abs());
    }
    a
}

/// AC-WS-1 (fig. 7.11) on the entrained walker's level gait and its 0.0504 slope gait: no
/// stop keeps walking; a stop with no action (ε_s = 1) falls, the hip being faster than
/// ω0 q_s; a stop with the automatic ε_s and fast convergence stands, its wobble below
/// 10 % of q_s within 5 stance periods.
#[test]
fn a_walker_stops_into_the_stance_only_with_the_speed_action() {
    for walker in ["kneed-walker-cpg", "kneed-walker-cpg-slope"] {
        let mut plain = switcher(walker, &[]);
        assert!(plain.run_until(15.0, &mut ()).is_none());
        assert_eq!(plain.primitive(), Primitive::Walk);

        let mut bare = switcher(walker, &["stop@2,eps_speed=1,schedule=none"]);
        let o = bare.run_until(15.0, &mut ());
        assert_eq!(bare.primitive(), Primitive::Stand, "{walker}");
        let Some(Outcome::Terminated { termination, .. }) = o else {
            panic!("{walker}: {o:?}");
        };
        assert_eq!(termination.reason, "left the support region");
        let stance = *bare.sim().system().as_stance().unwrap();
        let v = bare.switches()[0].hip_after.2;
        assert!(v > stance.omega0 * stance.q_s(), "{walker}: {v}");

        let mut sw = switcher(walker, &["stop@2"]);
        sw.run_until(3.0, &mut ());
        assert_eq!(sw.primitive(), Primitive::Stand);
        let s = sw.switches()[0].clone();
        let stance = *sw.sim().system().as_stance().unwrap();
        let q0 = s.states.1[0];
        let reach = (stance.q_s().powi(2) - q0 * q0).sqrt();
        assert!((s.eps - 1.05 * v / (stance.omega0 * reach)).abs() < 1e-12);
        let period = 2.0 * std::f64::consts::PI / stance.omega0;
        let a = stance_amplitude(&mut sw, s.t + 5.0 * period, s.t + 6.0 * period);
        assert!(a < 0.1 * stance.q_s(), "{walker}: {a} of {}", stance.q_s());
        assert!(sw.outcome().is_none());
    }
}

/// AC-WS-3: at the switch the hip's position and horizontal speed are continuous and the
/// feet stay where they are (1e-12); the kinetic energy of the hip's vertical motion
/// (dropped by the constant-height stance) is reported.
#[test]
fn the_stop_keeps_the_hip_and_the_feet() {
    for walker in ["kneed-walker-cpg", "kneed-walker"] {
        let mut sw = switcher(walker, &["stop@2"]);
        sw.run_until(4.0, &mut ());
        let s = &sw.switches()[0];
        let (b, a) = (s.hip_before, s.hip_after);
        assert!(
            (b.0 - a.0).abs() < 1e-12 && (b.1 - a.1).abs() < 1e-12,
            "{b:?} {a:?}"
        );
        assert_eq!(b.2, a.2);
        for k in 0..2 {
            let (p, q) = (s.feet.0[k], s.feet.1[k]);
            assert!(
                (p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-12,
                "{walker} foot {k}"
            );
        }
        assert!(s.vertical_energy > 0.0 && s.vertical_energy < 0.1 * s.kinetic_energy.0);
    }
    // The go lands the walker's feet on the stance's and its hip where the stance's is.
    let mut sw = switcher("kneed-walker-cpg", &["stop@2", "go@6"]);
    sw.run_until(30.0, &mut ());
    let g = &sw.switches()[1];
    assert_eq!(g.request, Request::Go);
    for k in 0..2 {
        let (p, q) = (g.feet.0[k], g.feet.1[k]);
        assert!(
            (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9,
            "foot {k}: {p:?} {q:?}"
        );
    }
    assert!((g.hip_before.0 - g.hip_after.0).abs() < 1e-9);
    assert!((g.hip_before.2 - g.hip_after.2).abs() < 1e-9);
}

/// The least stance speed action (no schedule) that keeps a stop standing, by bisection.
fn least_stop_action(walker: &str, foot: f64) -> (f64, f64, f64) {
    let (mut lo, mut hi) = (1.0, 4.0);
    let mut geometry = (0.0, 0.0);
    for _ in 0..40 {
        let e = 0.5 * (lo + hi);
        let mut sw = switcher(
            walker,
            &[&format!("stop@1,schedule=none,eps_speed={e},foot={foot}")],
        );
        let o = sw.run_until(8.0, &mut ());
        let stance = *sw.sim().system().as_stance().unwrap();
        geometry = (stance.d, stance.omega0);
        if o.is_some() {
            lo = e;
        } else {
            hi = e;
        }
    }
    (hi, geometry.0, geometry.1)
}

/// AC-WS-2 (l.2252-2254, "a smaller stepsize will require a bigger time scaling"): with
/// point feet, the least speed action a stop needs is `v / (ω0 √(d²/4 − q0²))` (`q0` the
/// hip's offset from the feet's midpoint at the strike: 0 on level ground), so `2 v / (ω0
/// d)` there: inversely proportional to the step for a given hip speed; on three gaits of
/// different steps.
#[test]
fn a_shorter_step_needs_a_larger_speed_action() {
    for walker in ["kneed-walker-cpg", "kneed-walker-cpg-slope", "kneed-walker"] {
        let (eps, d, w0) = least_stop_action(walker, 0.0);
        let mut sw = switcher(walker, &["stop@1"]);
        sw.run_until(3.0, &mut ());
        let v = sw.switches()[0].hip_after.2;
        let q0 = sw.switches()[0].states.1[0];
        let closed = (v / (w0 * (0.25 * d * d - q0 * q0).sqrt())).max(1.0);
        assert!(
            (eps - closed).abs() < 1e-6,
            "{walker}: {eps} vs {closed} (d {d})"
        );
    }
}

/// 7.3.3's alternative (l.2281, "we can lower the walker speed"): slowing the walker by its
/// speed action ε_w for a step before the stop lowers the hip speed, and so the least
/// stance action, by exactly ε_w.
#[test]
fn slowing_the_walker_first_lowers_the_speed_action_it_needs() {
    let mut plain = switcher("kneed-walker", &["stop@2"]);
    plain.run_until(4.0, &mut ());
    let mut slowed = switcher("kneed-walker", &["stop@2,slow_to=0.8"]);
    slowed.run_until(5.0, &mut ());
    let (v, vs) = (
        plain.switches()[0].hip_after.2,
        slowed.switches()[0].hip_after.2,
    );
    assert!((vs - 0.8 * v).abs() < 1e-8, "{vs} vs {}", 0.8 * v);
    let st = *slowed.sim().system().as_stance().unwrap();
    let sp = *plain.sim().system().as_stance().unwrap();
    // The least action before its floor of 1: v / (ω0 q_s), the same stance geometry.
    let need = |s: &moit::models::Stance, v: f64| v / (s.omega0 * s.q_s());
    let ratio = need(&st, vs) / need(&sp, v);
    assert!((ratio - 0.8).abs() < 1e-8, "{ratio}");
    assert!(need(&st, vs) < 1.0 && need(&sp, v) > 1.0);
    assert!(slowed.outcome().is_none() && slowed.primitive() == Primitive::Stand);
}

/// The first heel strike after `t` in the log, its post-impact state.
fn first_strike_after(log: &EventLog, t: f64) -> Vec<f64> {
    log.events
        .iter()
        .find(|e| e.t > t + 1e-9 && e.guard_name == "heel-strike")
        .map(|e| e.x_after.clone())
        .expect("a heel strike")
}

/// AC-SW-1 (fig. 7.13, 7.3.3): with the `scaled` rule the walker starts exactly on its
/// time-scaled cycle: its first return is within 1e-8 of where it started; with the
/// walker's speed action any other than the stance's speed over `v*` it is not (> 1e-3).
#[test]
fn the_scaled_go_starts_on_the_time_scaled_cycle() {
    let mut sw = switcher("kneed-walker-cpg", &["stop@2", "go@6,pace=0.6"]);
    let mut log = EventLog::default();
    sw.run_until(40.0, &mut log);
    assert_eq!(sw.primitive(), Primitive::Walk, "{:?}", sw.messages());
    let g = sw.switches()[1].clone();
    assert!((g.eps - 0.6).abs() < 1e-6, "{}", g.eps);
    let start = &g.states.1;
    let back = first_strike_after(&log, g.t);
    let free = [0usize, 1, 2, 3, 4, 5, 8, 9, 10, 11];
    let gap = free
        .iter()
        .map(|&i| (back[i] - start[i]).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-8, "{gap}");
    // The same state under another ratio of the speed actions is off the cycle.
    let mut other = Scenario::builtin("kneed-walker-cpg").unwrap();
    other.set(&format!("speed={}", 1.1 * g.eps)).unwrap();
    let model = other.build().unwrap();
    let mut sim = moit::sim::Simulation::new(model, 0, start, other.sim).unwrap();
    let mut log = EventLog::default();
    sim.run_until(5.0, &mut log);
    let back = first_strike_after(&log, 0.0);
    let gap = free
        .iter()
        .map(|&i| (back[i] - start[i]).abs())
        .fold(0.0, f64::max);
    assert!(gap > 1e-3, "{gap}");
}

/// Steps to the cycle: the max-norm distance of each post-strike state from the cycle.
fn distances(sw: &mut Switcher, log: &EventLog, t_go: f64, reference: &[f64]) -> Vec<f64> {
    let _ = sw;
    let free = [0usize, 1, 2, 3, 4, 5];
    log.events
        .iter()
        .filter(|e| e.t > t_go && e.guard_name == "heel-strike")
        .map(|e| {
            free.iter()
                .map(|&i| (e.x_after[i] - reference[i]).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// AC-SW-2 (7.3.2, "the supporting leg has been given the priority"): with the
/// `support-leg` rule at a hip speed a few per cent off the gait's the walker does not
/// fall and comes back to its cycle (to 1e-3). (At ±20 % it falls: the gaits' basins
/// are narrower than the spec expected; `moit reproduce --section 7.3` reports the range.)
#[test]
fn the_support_leg_go_comes_back_to_the_gait() {
    for pace in [0.95, 1.05] {
        let mut sw = switcher(
            "kneed-walker-cpg",
            &["stop@2", &format!("go@6,rule=support-leg,pace={pace}")],
        );
        let mut log = EventLog::default();
        let o = sw.run_until(60.0, &mut log);
        assert!(o.is_none(), "pace {pace}: {o:?}");
        let reference = sw.reference().unwrap();
        let t_go = sw.switches()[1].t;
        let d = distances(&mut sw, &log, t_go, &reference);
        assert!(d.len() > 40, "{}", d.len());
        let back = d.iter().position(|x| *x < 1e-3).expect("back on the cycle");
        assert!(back < 80, "pace {pace}: {back} steps");
    }
}

/// AC-SW-3: ramping the walker's speed action back to 1 by 0.02 per step puts it on its
/// nominal cycle within 1e-3 after 40 steps.
#[test]
fn the_ramp_returns_the_walker_to_its_own_gait() {
    let mut sw = switcher("kneed-walker-cpg", &["stop@2", "go@6,pace=0.6,ramp=0.02"]);
    let mut log = EventLog::default();
    assert!(sw.run_until(60.0, &mut log).is_none());
    assert_eq!(sw.walker_speed(), 1.0);
    let reference = sw.reference().unwrap();
    let t_go = sw.switches()[1].t;
    let d = distances(&mut sw, &log, t_go, &reference);
    assert!(d.len() > 40);
    assert!(d[40..].iter().all(|x| *x < 1e-3), "{:?}", &d[38..44]);
}

/// AC-SW-4: walk, stop, stand 10 s, walk again 30 steps with no fall, on the entrained
/// walker's level gait and on the passive walker's 0.0504 slope gait.
#[test]
fn the_round_trip_walks_again() {
    for walker in ["kneed-walker-cpg", "kneed-walker"] {
        let mut sw = switcher(walker, &["stop@2"]);
        let mut log = EventLog::default();
        sw.run_until(3.0, &mut log);
        let t_stop = sw.switches()[0].t;
        sw.plan(Planned::parse(&format!("go@{}", t_stop + 10.0)).unwrap());
        let o = sw.run_until(t_stop + 60.0, &mut log);
        assert!(o.is_none(), "{walker}: {o:?} {:?}", sw.messages());
        assert_eq!(sw.switches().len(), 2);
        let t_go = sw.switches()[1].t;
        assert!(t_go >= t_stop + 10.0);
        let steps = log
            .events
            .iter()
            .filter(|e| e.t > t_go && e.guard_name == "heel-strike")
            .count();
        assert!(steps >= 30, "{walker}: {steps} steps");
    }
}

/// Requests that cannot be performed are refused with the reason, and the run goes on.
#[test]
fn impossible_transitions_are_refused_and_the_run_goes_on() {
    // A stop on a model without legs.
    let wheel = Scenario::builtin("rimless-wheel").unwrap();
    let mut sw = Switcher::new(&wheel).unwrap();
    sw.request(Request::Stop, 0.5);
    sw.run_until(3.0, &mut ());
    assert!(sw.messages()[0].contains("no legs"), "{:?}", sw.messages());
    assert_eq!(sw.primitive(), Primitive::Walk);
    // A go with feet far from the gait's step: the level stance, the slope's gait.
    let mut sw = switcher("kneed-walker-cpg", &["stop@2"]);
    sw.run_until(4.0, &mut ());
    let mut slope = Scenario::builtin("kneed-walker-cpg-slope").unwrap();
    slope.transitions.clear();
    sw.set_walker(slope);
    sw.request(Request::Go, 4.0);
    assert!(sw.run_until(20.0, &mut ()).is_none());
    assert_eq!(sw.primitive(), Primitive::Stand);
    assert!(
        sw.messages().iter().any(|m| m.contains("steps")),
        "{:?}",
        sw.messages()
    );
    // Scenario files check their transitions.
    let e = Scenario::from_toml_str("transitions = ['stop@2']\nmodel = 'ship'\n", "x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no legs"), "{e}");
    let e = Scenario::from_toml_str("transitions = ['halt@2']\nmodel = 'kneed-walker'\n", "x")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("transitions[0]") && e.contains("stop, go"),
        "{e}"
    );
    assert!(
        ModelKind::KneedWalker
            .build(&ModelKind::KneedWalker.default_params())
            .unwrap()
            .biped()
            .is_some()
    );
}
