//! Thesis 8.3 (mechanical coupling, torso and arms; SPEC §3.3): the torso walker against
//! its sympy derivation, the invariants of its flows and strikes (AC-TO-1), the clamped
//! limit (AC-TO-2), the torso's fall (AC-TO-3), the gain sweep on the CPG walker
//! (AC-TO-4), the undamped wobble (AC-TO-5), the arms at the step frequency, and the
//! staggered two-block integrator's order. The momenta are computed here from the point
//! masses, independently of the model's impact maps.

use moit::hybrid::Invariants;
use moit::integrate::Method;
use moit::models::kneed_walker_torso::gait::{Walk, dominant_frequency, walk};
use moit::models::kneed_walker_torso::{Part, PointMass, StaggeredResult, rk4_run, staggered_run};
use moit::models::{KneedWalkerTorso, KneedWalkerTorsoCpg, ModelKind};
use moit::params::Params;
use moit::sim::{EventLog, SimOptions, Simulation};

const FREE: usize = KneedWalkerTorso::KNEE_FREE;

fn tight() -> SimOptions {
    SimOptions {
        t_max: 100.0,
        ..SimOptions::with_method(Method::dop853(1e-12))
    }
}

fn params(name: &str, set: &[&str]) -> Params {
    let mut p = ModelKind::from_name(name).unwrap().default_params();
    for s in set {
        p.set_text(s).unwrap();
    }
    p
}

fn torso(set: &[&str]) -> KneedWalkerTorso {
    KneedWalkerTorso::from_params(&params("kneed-walker-torso", set)).unwrap()
}

/// `Σ m (r − P) × v` over the masses `keep` selects.
fn momentum(masses: &[PointMass], about: (f64, f64), keep: impl Fn(Part) -> bool) -> f64 {
    masses
        .iter()
        .filter(|m| keep(m.part))
        .map(|m| m.m * ((m.pos.0 - about.0) * m.vel.1 - (m.pos.1 - about.1) * m.vel.0))
        .sum()
}

fn hip(masses: &[PointMass]) -> (f64, f64) {
    masses.iter().find(|m| m.part == Part::Hip).unwrap().pos
}

fn is_upper(p: Part) -> bool {
    matches!(p, Part::Torso | Part::Arm(_))
}

#[test]
fn the_flow_matches_the_sympy_derivation() {
    // python3 tools/kneed_walker_torso.py --table (defaults, k_tor = 20, d_arm = 0.01,
    // the torso torque reacting on the stance leg).
    let w = torso(&["d_tor=0"]);
    let mut x = [0.0; 14];
    x[..6].copy_from_slice(&[0.2, -0.3, -0.4, 0.05, -0.1, 0.15]);
    x[6..12].copy_from_slice(&[-1.1, 0.3, -0.2, 0.4, -0.5, 0.25]);
    let a = w.accelerations(FREE, &x, &[]);
    let sympy = [
        12.575791434219596,
        40.94986494146703,
        -54.815403894717385,
        -71.6390881748548,
        -31.606687029889024,
        -40.903812959979824,
    ];
    for i in 0..6 {
        assert!(
            (a[i] - sympy[i]).abs() < 1e-12 * (1.0 + sympy[i].abs()),
            "{i}: {}",
            a[i]
        );
    }
    let m = w.mass_matrix(&x);
    let row = [
        1.88484375,
        -0.16454673035444492,
        -0.005158347593185489,
        0.1779787940284876,
        -0.011941706114070076,
        -0.01248437825493708,
    ];
    for j in 0..6 {
        assert!((m[0][j] - row[j]).abs() < 1e-13, "M1{j}");
    }
    // Eq. 8.3: the torso's terms in the stance row hold only with the torso (and arms)
    // in the hip mass: M11 = the kneed walker's M11 + (m_tor + 2 m_arm) L².
    let kw = w.legs.mass_matrix(&x[..3]);
    let l = w.legs.leg_length();
    assert!((m[0][0] - kw[(0, 0)] - (w.m_tor + 2.0 * w.m_arm) * l * l).abs() < 1e-14);
}

/// Energies at the ends of each swing phase and the states around the strikes.
#[derive(Default)]
struct Phases {
    log: EventLog,
    energies: Vec<(f64, f64)>,
}

#[test]
fn ac_to_1_shaped_energy_and_momenta_without_the_reaction() {
    let w = torso(&["torso_reaction=none", "d_tor=0", "d_arm=0", "k_tor=5"]);
    let (mode, mut x) = w.default_initial();
    x[3] = 0.05;
    let mut sim = Simulation::new(w, mode, &x, tight()).unwrap();
    let mut obs = Phases::default();
    let e0 = w.energy(mode, &x);
    let mut worst: f64 = 0.0;
    let mut e_start = e0;
    let mut events = 0;
    while events < 4 {
        sim.run_until(sim.time() + 0.01, &mut obs.log);
        if obs.log.events.len() > events {
            let ev = &obs.log.events[events];
            let before = w.energy(ev.mode_before, &ev.x_before);
            worst = worst.max((before - e_start).abs());
            e_start = w.energy(ev.mode_after.unwrap(), &ev.x_after);
            obs.energies.push((before, e_start));
            events += 1;
        } else {
            let now = w.energy(sim.mode(), sim.state());
            worst = worst.max((now - e_start).abs());
        }
    }
    assert!(
        worst < 1e-10,
        "shaped energy drift in the swing phases: {worst:e}"
    );
    // The strikes lose energy (inelastic), and keep the momenta.
    for (k, ev) in obs.log.events.iter().enumerate() {
        let (b, a) = obs.energies[k];
        assert!(a < b, "a strike loses energy");
        let mb = w.point_masses(ev.mode_before, &ev.x_before);
        let ma = w.point_masses(ev.mode_after.unwrap(), &ev.x_after);
        let (hb, ha) = (hip(&mb), hip(&ma));
        let shoulder = |ms: &[PointMass]| {
            let h = hip(ms);
            let t = ms.iter().find(|m| m.part == Part::Torso).unwrap().pos;
            let r = w.l_sh / w.l_tor;
            (h.0 + r * (t.0 - h.0), h.1 + r * (t.1 - h.1))
        };
        let tol = 1e-12;
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < tol, "{} {what}: {a} vs {b}", ev.guard_name)
        };
        close(
            momentum(&mb, hb, is_upper),
            momentum(&ma, ha, is_upper),
            "upper body about the hip",
        );
        for arm in [0, 1] {
            let keep = |p| p == Part::Arm(arm);
            close(
                momentum(&mb, shoulder(&mb), keep),
                momentum(&ma, shoulder(&ma), keep),
                "arm about the shoulder",
            );
        }
        // The torso alone: l q̇_t + L q̇1 cos(q1 − q_t) is continuous where the upper
        // body's momentum is (the arms add their own terms; here the shoulder's).
        if ev.guard_name == "knee-strike" {
            let foot = w.stance_foot(&ev.x_before);
            close(
                momentum(&mb, foot, |_| true),
                momentum(&ma, foot, |_| true),
                "whole",
            );
            close(
                momentum(&mb, hb, |p| p == Part::SwingLeg),
                momentum(&ma, ha, |p| p == Part::SwingLeg),
                "swing leg about the hip",
            );
        } else {
            let contact = w.stance_foot(&ev.x_after);
            close(
                momentum(&mb, contact, |_| true),
                momentum(&ma, contact, |_| true),
                "whole about the new contact",
            );
            close(
                momentum(&mb, hb, |p| p == Part::StanceLeg),
                momentum(&ma, ha, |p| p == Part::SwingLeg),
                "old stance leg about the hip",
            );
        }
    }
}

#[test]
fn ac_to_2_the_clamped_torso_is_the_kneed_walker_with_a_heavier_hip() {
    let w = torso(&["torso_reaction=none", "torso_clamp=clamped"]);
    let kw = w.clamped_equivalent();
    assert_eq!(kw.m_h, w.legs.m_h + w.m_tor + 2.0 * w.m_arm);
    let (m0, x0) = kw.default_initial();
    let xt = w.post_heel_strike_state(x0[0], x0[3], x0[4]);
    let a = walk(w, FREE, &xt, 5, 0.05, tight());
    let mut sim = Simulation::new(kw, m0, &x0, tight()).unwrap();
    let mut log = EventLog::default();
    sim.run_until(3.5, &mut log);
    let b: Vec<&[f64]> = log.after("heel-strike").collect();
    assert!(a.strikes.len() == 5 && b.len() >= 5);
    for k in 0..5 {
        let (s, h) = (&a.strikes[k], b[k]);
        let d = [
            s[0] - h[0],
            s[1] - h[1],
            s[6] - h[3],
            s[7] - h[4],
            s[12] - h[6],
        ];
        let worst = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(worst < 1e-9, "step {k}: {d:?}");
        assert!(
            (a.strike_times[k]
                - log
                    .events
                    .iter()
                    .filter(|e| e.guard_name == "heel-strike")
                    .nth(k)
                    .unwrap()
                    .t)
                .abs()
                < 1e-9
        );
    }
}

#[test]
fn ac_to_3_a_gain_below_one_lets_the_torso_fall() {
    let w = torso(&["k_tor=0.5", "d_tor=0"]);
    let (mode, mut x) = w.default_initial();
    x[3] = 0.05;
    x[9] = 0.0;
    let out = Simulation::new(w, mode, &x, tight()).unwrap().run(&mut ());
    assert_eq!(out.code(), "fall", "{out}");
    assert!(out.to_string().contains("torso"), "{out}");
    // And k = 1.5 holds it over the same time.
    let w = torso(&["k_tor=1.5", "d_tor=0"]);
    let a = walk(w, mode, &x, 2, 0.05, tight());
    assert!(
        a.outcome
            .as_ref()
            .is_none_or(|o| !o.to_string().contains("torso"))
    );
}

fn cpg(set: &[&str], zeta: f64) -> KneedWalkerTorsoCpg {
    let mut p = params("kneed-walker-torso-cpg", set);
    let w = KneedWalkerTorsoCpg::from_params(&p).unwrap();
    p.set("d_tor", zeta * w.walker().torso_critical_damping())
        .unwrap();
    KneedWalkerTorsoCpg::from_params(&p).unwrap()
}

fn cpg_walk(m: &KneedWalkerTorsoCpg, steps: usize) -> Walk {
    let (mode, x) = m.default_initial();
    walk(m, mode, &x, steps, 0.005, tight())
}

fn freq_after(wk: &Walk, from: usize, arm: bool) -> f64 {
    let t0 = wk.strike_times[from];
    let s: Vec<(f64, f64)> = wk
        .samples
        .iter()
        .filter(|s| s.0 > t0)
        .map(|s| (s.0, if arm { s.2 } else { s.1 }))
        .collect();
    dominant_frequency(&s, 0.2, 8.0)
}

#[test]
fn ac_to_4_large_gains_sway_less_and_entrain_to_the_steps() {
    let mut last = f64::INFINITY;
    for k in [10.0, 20.0, 50.0] {
        let m = cpg(&[&format!("k_tor={k}")], 0.2);
        let wk = cpg_walk(&m, 100);
        assert!(wk.outcome.is_none(), "k {k}: {:?}", wk.outcome);
        let amp = wk.max_torso_over(50, 100);
        let t = wk.mean_period(50);
        let k_res = m.walker().resonant_gain(t);
        assert!(
            k > k_res && amp < last && amp < 0.05,
            "k {k}: {amp} (k_res {k_res})"
        );
        last = amp;
        let f = freq_after(&wk, 50, false);
        assert!(
            (f * t - 1.0).abs() < 0.05,
            "k {k}: q_t at {f} Hz, steps at {}",
            1.0 / t
        );
    }
}

#[test]
fn ac_to_4_the_damped_coupled_cycle_is_stable() {
    use moit::analysis::{NewtonOptions, PoincareMap, Section};
    let m = cpg(&[], 0.2);
    let (mode, x) = m.default_initial();
    let spec = moit::models::Model::cycle_spec(&m).unwrap();
    let map = PoincareMap::new(
        &m,
        Section::Event { mode: 1, guard: 0 },
        mode,
        &x,
        &spec.free,
        tight(),
    )
    .unwrap();
    let guess: Vec<f64> = spec.free.iter().map(|&i| x[i]).collect();
    let fp = map
        .fixed_point(
            &guess,
            &NewtonOptions {
                tol: 1e-8,
                ..NewtonOptions::default()
            },
        )
        .unwrap();
    assert!(fp.max_abs_multiplier() < 1.0, "{:?}", fp.multipliers);
    assert!((fp.period - 0.50903).abs() < 1e-4, "{}", fp.period);
    let k_res = m.walker().resonant_gain(fp.period);
    assert!((k_res - 5.659).abs() < 0.01, "{k_res}");
}

/// The torso-free cycle: the CPG walker with its upper body clamped upright, by Newton
/// on the legs' and the CPG's coordinates.
fn torso_free_cycle() -> (KneedWalkerTorsoCpg, Vec<f64>, Vec<usize>) {
    use moit::analysis::{NewtonOptions, PoincareMap, Section};
    let m = cpg(&["torso_clamp=clamped"], 0.0);
    let (mode, x) = m.default_initial();
    let free: Vec<usize> = [0, 1, 2, 6, 7, 8, 14, 15, 16, 17].to_vec();
    let map = PoincareMap::new(
        &m,
        Section::Event { mode: 1, guard: 0 },
        mode,
        &x,
        &free,
        tight(),
    )
    .unwrap();
    let guess: Vec<f64> = free.iter().map(|&i| x[i]).collect();
    let fp = map
        .fixed_point(
            &guess,
            &NewtonOptions {
                tol: 1e-9,
                ..NewtonOptions::default()
            },
        )
        .unwrap();
    assert!(fp.max_abs_multiplier() < 1.0);
    let mut x0 = x.clone();
    for (k, &i) in free.iter().enumerate() {
        x0[i] = fp.y[k];
    }
    (m, x0, free)
}

#[test]
fn ac_to_5_undamped_the_gait_wobbles_and_the_arms_swing_with_the_steps() {
    let (_, x0, free) = torso_free_cycle();
    let m = cpg(&[], 0.0);
    // From the torso-free cycle with the torso released (upright, at rest).
    let wk = walk(&m, FREE, &x0, 100, 0.005, tight());
    assert!(wk.outcome.is_none(), "{:?}", wk.outcome);
    let dist: Vec<f64> = wk
        .strikes
        .iter()
        .map(|s| {
            free.iter()
                .map(|&i| (s[i] - x0[i]).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let late = dist[50..].iter().cloned().fold(f64::INFINITY, f64::min);
    let high = dist.iter().cloned().fold(0.0, f64::max);
    let late_high = dist[50..].iter().cloned().fold(0.0, f64::max);
    // Bounded, and it does not settle onto the cycle (the thesis: "never converge to the
    // limit cycle, but wobble around it"): about 0.28 away (the stance reaction shifts
    // the gait), wobbling by a few 1e-3 from step to step over steps 50-100.
    assert!(high < 0.5 && late > 1e-3, "distance {late:e} .. {high:e}");
    assert!(
        late_high - late > 1e-4,
        "the wobble died out: {late:e} .. {late_high:e}"
    );
    assert!(wk.max_torso_over(50, 100) < 0.05);
    // The arms: at the step frequency (5 %).
    let t = wk.mean_period(50);
    let f = freq_after(&wk, 50, true);
    assert!(
        (f * t - 1.0).abs() < 0.05,
        "arms at {f} Hz, steps at {}",
        1.0 / t
    );
}

#[test]
fn the_staggered_two_block_integrator_is_first_order() {
    let w = torso(&["d_tor=0"]);
    let (mode, mut x) = w.default_initial();
    x[3] = 0.05;
    let exact = rk4_run(&w, mode, &x, 0.1, 1e-4);
    let errs: Vec<f64> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| staggered_run(&w, mode, &x, 0.1, dt).distance(&exact))
        .collect();
    for k in 0..2 {
        let r = errs[k] / errs[k + 1];
        assert!((r - 2.0).abs() < 0.3, "error ratio {r} ({errs:?})");
    }
    // The exact reference is converged far below the staggered errors.
    let finer: StaggeredResult = rk4_run(&w, mode, &x, 0.1, 5e-5);
    assert!(finer.distance(&exact) < 1e-3 * errs[2]);
}

#[test]
fn bad_parameters_name_the_key() {
    let kind = ModelKind::from_name("kneed-walker-torso").unwrap();
    let mut p = kind.default_params();
    let e = p.set("k_tor", -1.0).unwrap_err().to_string();
    assert!(e.contains("k_tor") && e.contains('['), "{e}");
    p.set("l_tor", 1.2).unwrap();
    let e = kind.build(&p).err().unwrap().to_string();
    assert!(
        e.contains("params.l_tor") && e.contains("no longer than the legs"),
        "{e}"
    );
}

#[test]
fn the_drawing_has_a_torso_and_arms() {
    let w = KneedWalkerTorso::default();
    let (mode, x) = w.default_initial();
    let d = moit::models::Model::draw(&w, mode, &x, &[]);
    let kw = w
        .legs
        .draw_at(mode, &[x[0], x[1], x[2], x[6], x[7], x[8], x[12], 0.0]);
    assert_eq!(d.discs.len(), kw.discs.len() + 3);
    assert_eq!(d.segments.len(), kw.segments.len() + 3);
    assert!(moit::models::Model::phase_pairs(&w).contains(&(3, 9)));
}
