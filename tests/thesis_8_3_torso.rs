//! Thesis 8.3 (mechanical coupling, torso and arms; SPEC §3.3): the torso walker against
//! its sympy derivation, the invariants of its flows and strikes (AC-TO-1), the clamped
//! limit (AC-TO-2), the torso's fall (AC-TO-3), the gain sweep on the CPG walker
//! (AC-TO-4), the undamped wobble (AC-TO-5), the arms at the step frequency, and the
//! staggered two-block integrator's order. The momenta are computed here from the point
//! masses (`invariants`), independently of the model's impact maps.

use moit::integrate::Method;
use moit::models::kneed_walker_torso::gait::{
    TORSO_FREE, Walk, coupled_cycle, torso_free_cycle, walk,
};
use moit::models::kneed_walker_torso::invariants::energy_and_momenta;
use moit::models::kneed_walker_torso::{StaggeredResult, rk4_run, staggered_run};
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

#[test]
fn ac_to_1_shaped_energy_and_momenta_without_the_reaction() {
    let w = torso(&["torso_reaction=none", "d_tor=0", "d_arm=0", "k_tor=5"]);
    let (mode, mut x) = w.default_initial();
    x[3] = 0.05;
    let c = energy_and_momenta(w, mode, &x, 4, tight()).unwrap();
    assert_eq!(c.energies.len(), 4);
    assert!(
        c.drift < 1e-10,
        "shaped energy drift in the swing phases: {:e}",
        c.drift
    );
    // The strikes lose energy (inelastic), and keep the momenta.
    for (k, ev) in c.log.events.iter().enumerate() {
        let (b, a) = c.energies[k];
        assert!(a < b, "a strike loses energy");
        let jumps = w.strike_momentum_jumps(ev);
        assert_eq!(jumps.len(), 5);
        for (what, j) in jumps {
            assert!(j.abs() < 1e-12, "{} {what}: {j:e}", ev.guard_name);
        }
    }
    // The momenta are measured from the point masses: a rate changed by 1e-6 after the
    // strike shows as a jump.
    let mut ev = c.log.events[1].clone();
    ev.x_after[9] += 1e-6;
    let worst = w
        .strike_momentum_jumps(&ev)
        .iter()
        .fold(0.0_f64, |m, (_, j)| m.max(j.abs()));
    assert!(worst > 1e-9, "{worst:e}");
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
    for (k, (s, h)) in a.strikes.iter().zip(&b).enumerate().take(5) {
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
        let f = wk.frequency_after(50, false);
        assert!(
            (f * t - 1.0).abs() < 0.05,
            "k {k}: q_t at {f} Hz, steps at {}",
            1.0 / t
        );
    }
}

#[test]
fn ac_to_4_the_damped_coupled_cycle_is_stable() {
    let m = cpg(&[], 0.2);
    let fp = coupled_cycle(&m, tight()).unwrap();
    assert!(fp.max_abs_multiplier() < 1.0, "{:?}", fp.multipliers);
    assert!((fp.period - 0.50903).abs() < 1e-4, "{}", fp.period);
    let k_res = m.walker().resonant_gain(fp.period);
    assert!((k_res - 5.659).abs() < 0.01, "{k_res}");
}

#[test]
fn ac_to_5_undamped_the_gait_wobbles_and_the_arms_swing_with_the_steps() {
    let (x0, fp) = torso_free_cycle(&cpg(&["torso_clamp=clamped"], 0.0), tight()).unwrap();
    assert!(fp.max_abs_multiplier() < 1.0);
    let free = TORSO_FREE;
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
    let f = wk.frequency_after(50, true);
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
