//! Thesis 8.3.1 (l.2474-2498, figs. 8.13-8.14; SPEC-CH5-7-8.md §3.3, AC-TO-1..5): the
//! torso's inverted pendulum made a pendulum by potential shaping, the clamped limit, the
//! fall below k = 1, the gain sweep and the entrainment on the CPG walker, the undamped
//! wobble, the passive arms, and the staggered two-block integrator of the branch
//! decomposition (l.2469). The physics is the model's (`kneed_walker_torso::gait`,
//! `invariants`, `staggered_run`); tests/thesis_8_3_torso.rs asserts the same numbers.

use super::{Comparison, Experiment, report, trace_of};
use crate::Error;
use crate::integrate::Method;
use crate::models::kneed_walker_torso::gait::{TORSO_FREE, coupled_cycle, torso_free_cycle, walk};
use crate::models::kneed_walker_torso::invariants::energy_and_momenta;
use crate::models::kneed_walker_torso::{rk4_run, staggered_run};
use crate::models::{KneedWalkerTorso, KneedWalkerTorsoCpg, ModelKind};
use crate::params::Params;
use crate::scenario::Scenario;
use crate::sim::{EventLog, SimOptions, Simulation};

const SECTION: &str = "8.3";

/// The tests' tolerances: the invariants are checked to 1e-10..1e-12.
fn tight() -> SimOptions {
    SimOptions {
        t_max: 100.0,
        ..SimOptions::with_method(Method::dop853(1e-12))
    }
}

fn params(name: &str, set: &[(&str, f64)]) -> Result<Params, Error> {
    let mut p = ModelKind::from_name(name)?.default_params();
    for (k, v) in set {
        p.set(k, *v)?;
    }
    Ok(p)
}

fn torso(set: &[(&str, f64)]) -> Result<KneedWalkerTorso, Error> {
    KneedWalkerTorso::from_params(&params("kneed-walker-torso", set)?)
}

/// The CPG walker with `set`, its torso damped at `zeta` of critical.
fn cpg(set: &[(&str, f64)], zeta: f64) -> Result<KneedWalkerTorsoCpg, Error> {
    let mut p = params("kneed-walker-torso-cpg", set)?;
    let w = KneedWalkerTorsoCpg::from_params(&p)?;
    p.set("d_tor", zeta * w.walker().torso_critical_damping())?;
    KneedWalkerTorsoCpg::from_params(&p)
}

fn ac_to_1() -> Result<Comparison, Error> {
    let w = torso(&[("torso_reaction", 1.0), ("d_tor", 0.0), ("d_arm", 0.0), ("k_tor", 5.0)])?;
    let (mode, mut x) = w.default_initial();
    x[KneedWalkerTorso::Q_T] = 0.05;
    let c = energy_and_momenta(w, mode, &x, 4, tight())?;
    let lose = c.energies.iter().all(|(b, a)| a < b);
    Ok(report(
        "AC-TO-1: torso_reaction = none, k 5, q_t 0.05, 4 strikes: shaped energy drift in the swing phases; largest jump of the kept momenta; strikes lose energy",
        format!("{:.1e} J; {:.1e} kg m²/s; {lose} ({} strikes)", c.drift, c.worst_jump, c.energies.len()),
        "u = −k m l g sin q_t (l.2490) is the force of the potential −k m l g cos q_t: the shaped energy kept in the swing phases (1e-10); the momenta kept across the strikes (1e-12) (spec AC-TO-1)",
        c.energies.len() == 4 && c.drift < 1e-10 && c.worst_jump < 1e-12 && lose,
    ))
}

fn ac_to_2() -> Result<Comparison, Error> {
    let w = torso(&[("torso_reaction", 1.0), ("torso_clamp", 1.0)])?;
    let kw = w.clamped_equivalent();
    let (m0, x0) = kw.default_initial();
    let xt = w.post_heel_strike_state(x0[0], x0[3], x0[4]);
    let a = walk(w, KneedWalkerTorso::KNEE_FREE, &xt, 5, 0.05, tight());
    let mut sim = Simulation::new(kw, m0, &x0, tight())?;
    let mut log = EventLog::default();
    sim.run_until(3.5, &mut log);
    let heel: Vec<_> = log.events.iter().filter(|e| e.guard_name == "heel-strike").collect();
    let mut worst = if a.strikes.len() == 5 && heel.len() >= 5 { 0.0f64 } else { f64::INFINITY };
    for (k, (s, e)) in a.strikes.iter().zip(&heel).enumerate() {
        let h = &e.x_after;
        let d = [s[0] - h[0], s[1] - h[1], s[6] - h[3], s[7] - h[4], s[12] - h[6], a.strike_times[k] - e.t];
        worst = d.iter().fold(worst, |m, v| m.max(v.abs()));
    }
    Ok(report(
        "AC-TO-2: torso clamped: 5 heel strikes against the kneed walker with m_h + m_tor + 2 m_arm (angles, rates, foot, times)",
        format!("{worst:.1e}"),
        "\"if the torso is kept still, lower body walking will not be effected\" (l.2480), with the torso's mass on the hip: equal (1e-9)",
        worst < 1e-9,
    ))
}

fn ac_to_3() -> Result<Comparison, Error> {
    let w = torso(&[("k_tor", 0.5), ("d_tor", 0.0)])?;
    let (mode, mut x) = w.default_initial();
    x[KneedWalkerTorso::Q_T] = 0.05;
    x[KneedWalkerTorso::Q_T + 6] = 0.0;
    let out = Simulation::new(w, mode, &x, tight())?.run(&mut ());
    let held = walk(torso(&[("k_tor", 1.5), ("d_tor", 0.0)])?, mode, &x, 2, 0.05, tight());
    let torso_held = held.outcome.as_ref().is_none_or(|o| !o.to_string().contains("torso"));
    let fell = out.code() == "fall" && out.to_string().contains("torso");
    Ok(report(
        "AC-TO-3: k 0.5 from q_t 0.05 at rest; k 1.5 from the same start, 2 steps",
        format!("{out}; k 1.5: {}", if torso_held { "the torso holds" } else { "the torso falls" }),
        "k > 1 turns the inverted pendulum into a pendulum (l.2492): below 1 the torso falls (Fall(\"torso\"))",
        fell && torso_held,
    ))
}

/// Fig. 8.13's gains (spec AC-TO-4).
const GAINS: [f64; 7] = [1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0];

/// The gain sweep at 20 % of critical damping over `steps` steps: the sway against k,
/// its decrease above 2 k_res, and q_t's frequency against the steps'.
fn ac_to_4_sweep(steps: usize) -> Result<Vec<Comparison>, Error> {
    let k_res = {
        let fp = coupled_cycle(&cpg(&[], 0.2)?, tight()).map_err(super::analysis_error(SECTION))?;
        cpg(&[], 0.2)?.walker().resonant_gain(fp.period)
    };
    let half = steps / 2;
    let mut text = Vec::new();
    let (mut last, mut decreasing, mut freq) = (f64::INFINITY, true, Vec::new());
    for k in GAINS {
        let m = cpg(&[("k_tor", k)], 0.2)?;
        let (mode, x) = m.default_initial();
        let wk = walk(&m, mode, &x, steps, 0.005, tight());
        let n = wk.strikes.len();
        let amp = wk.max_torso_over(half, steps);
        if k > 2.0 * k_res {
            decreasing &= n == steps && amp < last && amp < 0.05;
            last = amp;
            let t = wk.mean_period(half);
            freq.push((k, wk.frequency_after(half, false) * t));
        }
        text.push(match &wk.outcome {
            // Below 2 k_res the sway is large and the walk falls (reported, not asserted).
            Some(o) => format!("k {k}: fell at step {} ({})", n + 1, o.to_string().split(" (t =").next().unwrap_or("")),
            None => format!("k {k}: {n}, {amp:.4}"),
        });
    }
    let worst = freq.iter().map(|(_, r)| (r - 1.0).abs()).fold(0.0, f64::max);
    Ok(vec![
        report(
            format!("AC-TO-4 (fig. 8.13): CPG walker, d_tor 20 % of critical: steps walked of {steps}, max|q_t| over steps {half}-{steps}; decreasing for k > 2 k_res"),
            format!("{}; k_res {k_res:.3}: {}", text.join("; "), if decreasing { "decreasing, < 0.05" } else { "not decreasing" }),
            "\"A bigger k will make the sway motion smaller\" (l.2492); |q_t| ≤ 0.05 for k > 2 k_res (spec AC-TO-4)",
            decreasing,
        ),
        report(
            "AC-TO-4: q_t's dominant frequency × T_step for k > 2 k_res",
            freq.iter().map(|(k, r)| format!("k {k}: {r:.4}")).collect::<Vec<_>>().join("; "),
            "\"body sway and walking are synchronized\" (l.2494): 1 (5 %)",
            !freq.is_empty() && worst < 0.05,
        ),
    ])
}

fn ac_to_4_cycle() -> Result<Comparison, Error> {
    let m = cpg(&[], 0.2)?;
    let fp = coupled_cycle(&m, tight()).map_err(super::analysis_error(SECTION))?;
    let lam = fp.max_abs_multiplier();
    let k_res = m.walker().resonant_gain(fp.period);
    Ok(report(
        "AC-TO-4: the damped coupled cycle (k 20, d_tor 20 % of critical): |λ|max; period; k_res = 1 + (2π/T)² l_tor/g",
        format!("{lam:.4}; {:.5} s; {k_res:.3}", fp.period),
        "\"stable entrainment happens\" (l.2494): |λ|max < 1; k_res ≈ 4.8 at T = 0.56 s (spec §3.3)",
        lam < 1.0,
    ))
}

/// The undamped walk from the torso-free cycle with the torso released: its distance to
/// that cycle (AC-TO-5) and the arms' frequency.
fn ac_to_5_and_arms(steps: usize) -> Result<Vec<Comparison>, Error> {
    let (x0, _) = torso_free_cycle(&cpg(&[("torso_clamp", 1.0)], 0.0)?, tight())
        .map_err(super::analysis_error(SECTION))?;
    let m = cpg(&[], 0.0)?;
    let wk = walk(&m, KneedWalkerTorso::KNEE_FREE, &x0, steps, 0.005, tight());
    let half = steps / 2;
    let dist: Vec<f64> = wk
        .strikes
        .iter()
        .map(|s| TORSO_FREE.iter().map(|&i| (s[i] - x0[i]).abs()).fold(0.0, f64::max))
        .collect();
    let late = dist.get(half..).unwrap_or(&[]);
    let (lo, hi) = (late.iter().cloned().fold(f64::INFINITY, f64::min), dist.iter().cloned().fold(0.0, f64::max));
    let late_hi = late.iter().cloned().fold(0.0, f64::max);
    let amp = wk.max_torso_over(half, steps);
    let ok = wk.outcome.is_none() && hi < 0.5 && lo > 1e-3 && late_hi - lo > 1e-4 && amp < 0.05;
    let t = wk.mean_period(half);
    let f = wk.frequency_after(half, true);
    Ok(vec![
        report(
            format!("AC-TO-5 (fig. 8.14): d_tor 0, k 20, from the torso-free cycle: steps of {steps}; distance to it over all steps, over steps {half}-{steps}; max|q_t|"),
            format!("{}; ≤ {hi:.4}; {lo:.4} to {late_hi:.4}; {amp:.4}", wk.strikes.len()),
            "\"walking motion never converge to the limit cycle, but wobble around it\" (l.2494): bounded, not below 1e-3 (spec AC-TO-5)",
            ok,
        ),
        report(
            "arms (passive, d_arm 0.01): q_a's dominant frequency × T_step, same walk",
            format!("{:.4} (T_step {t:.5} s)", f * t),
            "arms \"following the same principle\" (l.2498): at the step frequency (5 %, spec §3.3)",
            wk.outcome.is_none() && (f * t - 1.0).abs() < 0.05,
        ),
    ])
}

fn staggered_order() -> Result<Comparison, Error> {
    let w = torso(&[("d_tor", 0.0)])?;
    let (mode, mut x) = w.default_initial();
    x[KneedWalkerTorso::Q_T] = 0.05;
    let exact = rk4_run(&w, mode, &x, 0.1, 1e-4);
    let errs: Vec<f64> = [0.004, 0.002, 0.001]
        .iter()
        .map(|&dt| staggered_run(&w, mode, &x, 0.1, dt).distance(&exact))
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    Ok(report(
        "staggered two-block integrator (legs, then upper body, the coupling held): error at dt 4, 2, 1 ms over 0.1 s against RK4 at 0.1 ms; observed order",
        format!("{:.2e}, {:.2e}, {:.2e}; {:.2}, {:.2}", errs[0], errs[1], errs[2], orders[0], orders[1]),
        "the branches simulated \"independently and coupling is treated as perturbation effects\" (l.2469): first order (1 ± 0.2)",
        orders.iter().all(|o| (o - 1.0).abs() < 0.2),
    ))
}

/// Thesis 8.3.1: the rows AC-TO-1..5, the arms, the staggered integrator; the trace is the
/// torso's phase plot on the CPG walker.
pub(super) fn run() -> Result<Experiment, Error> {
    // 100 steps, as the tests and the spec; the sweep's walks are the bulk of the time.
    let steps = 100;
    let mut rows = vec![ac_to_1()?, ac_to_2()?, ac_to_3()?];
    rows.extend(ac_to_4_sweep(steps)?);
    rows.push(ac_to_4_cycle()?);
    rows.extend(ac_to_5_and_arms(steps)?);
    rows.push(staggered_order()?);
    let s = Scenario::builtin("kneed-walker-torso-cpg")?;
    Ok(Experiment {
        section: SECTION,
        claim: "potential shaping u = −k m l g sin q_t turns the torso's inverted pendulum into a pendulum (k > 1); a bigger k sways less; \
                the torso entrains to the steps, and undamped the gait wobbles around its cycle (figs. 8.13, 8.14)",
        rows,
        trace: Some(("kneed-walker-torso-cpg".into(), trace_of(&s, 10.0, 0.01)?, "q_t".into(), "q_t_dot".into())),
    })
}
