//! The thesis's experiments as data: each runs the built-in scenarios and analysis tools
//! and returns moit's numbers beside the thesis's (or the literature's) claims, with a
//! trace to plot. `moit reproduce` writes them out; the integration tests named after the
//! sections (`tests/thesis_*.rs`) assert them.
//!
//! ```
//! let e = moit_core::experiments::run("1.3.5").unwrap();
//! assert!(e.rows.iter().all(|r| r.agrees));
//! ```

use crate::Error;
use crate::analysis::AnalysisError;
use crate::analysis::{Convergence, EquilibriumKind, PoincareMap, classify_equilibrium};
use crate::cost::TABLE_6_1;
use crate::metrics::{
    Cycle, GaitRecovery, MetricsOptions, RecoveryTolerance, gait_recovery, scenario_cycle,
};
use crate::models::{BallCpg, BouncingBall, RimlessWheel, Ship};
use crate::scenario::Scenario;
use crate::sim::SimOptions;
use crate::sim::{EventLog, Simulation, Trace};
use crate::symmetry::{Action, conjugacy_error};

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// What is compared.
    pub quantity: String,
    /// moit's value.
    pub moit: String,
    /// The thesis's (or the cited source's) value or claim.
    pub reference: String,
    /// Whether they agree within the stated tolerance.
    pub agrees: bool,
}

/// The result of one experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Thesis section (`3.4`).
    pub section: &'static str,
    /// What the thesis claims.
    pub claim: &'static str,
    /// The comparisons.
    pub rows: Vec<Comparison>,
    /// A representative trace `(name, trace, x column, y column)` for a phase plot.
    pub trace: Option<(String, Trace, String, String)>,
}

/// The first lines of a Markdown report of experiments (`moit reproduce`'s `report.md`,
/// the app's saved report); each experiment then adds [`Experiment::markdown`].
pub const REPORT_HEADER: &str = "# moit reproduce\n\nmoit's numbers beside the thesis's (F. Liu, \
    *Adaptive Motion Synthesis and Motor Invariant Theory*) and the literature it cites.\n";

impl Experiment {
    /// The experiment as a Markdown section: a heading with the claim and a table of the
    /// comparisons (`|` in a cell escaped), disagreements in bold.
    ///
    /// ```
    /// let e = moit_core::experiments::run("1.3.5").unwrap();
    /// let md = e.markdown();
    /// assert!(md.starts_with("\n## 1.3.5 — "));
    /// assert_eq!(md.lines().filter(|l| l.ends_with("| yes |")).count(), 3);
    /// ```
    pub fn markdown(&self) -> String {
        // A Markdown table cell: `|` (as in `|λ|max`) escaped so it does not end the cell.
        let cell = |text: &str| text.replace('|', "\\|");
        let mut md = format!("\n## {} — {}\n\n", self.section, self.claim);
        md.push_str("| quantity | moit | thesis / source | agrees |\n|---|---|---|---|\n");
        for r in &self.rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                cell(&r.quantity),
                cell(&r.moit),
                cell(&r.reference),
                if r.agrees { "yes" } else { "**no**" }
            ));
        }
        md
    }
}

/// The sections [`run`] knows, in order.
pub const SECTIONS: &[&str] = &[
    "1.3.3", "1.3.5", "3.4", "4.3", "5.1.3", "6.1", "6.2.1", "6.2.2", "6.3", "6.4.2", "6.5.1",
    "6.5.2", "8.2.1",
];

/// The basin of fig. 6.46: the range of factors `k` on the cycle's post-strike stance
/// velocity (`q1_dot` for the kneed walkers) whose starts converge back to the scenario's
/// cycle, from `n` factors in `[lo, hi]`: `(k_min, k_max, count)`, or `None` when the
/// scenario has no stable cycle (see [`stance_rate_basin`] for why). See
/// [`velocity_basin_of`].
pub fn velocity_basin(
    scenario: &Scenario,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, f64, usize)> {
    stance_rate_basin(scenario, lo, hi, n).ok().flatten()
}

/// [`velocity_basin`] with the reason when there is none: the scenario's model has no
/// cycle, no rate among the cycle's free coordinates, no cycle found from the scenario's
/// initial state, or an unstable one. `Ok(None)`: no start returns (`[lo, hi]` misses 1).
///
/// ```
/// use moit_core::experiments::stance_rate_basin;
/// use moit_core::scenario::Scenario;
/// let walker = Scenario::builtin("kneed-walker").unwrap();
/// let (k_min, k_max, count) = stance_rate_basin(&walker, 0.5, 1.5, 21).unwrap().unwrap();
/// assert!(k_min < 1.0 && 1.0 < k_max && count > 2);
/// let ball = Scenario::builtin("bouncing-ball").unwrap();
/// assert!(stance_rate_basin(&ball, 0.5, 1.5, 21).unwrap_err().contains("no limit cycle"));
/// ```
pub fn stance_rate_basin(
    scenario: &Scenario,
    lo: f64,
    hi: f64,
    n: usize,
) -> Result<Option<(f64, f64, usize)>, String> {
    let model = scenario.build().map_err(|e| e.to_string())?;
    let spec = model
        .cycle_spec()
        .ok_or_else(|| crate::metrics::no_cycle(scenario.model).to_string())?;
    if rate_index(model.as_ref(), &spec).is_none() {
        return Err(format!(
            "{}: no rate among the cycle's free coordinates to scale",
            scenario.model.name()
        ));
    }
    let cycle = scenario_cycle(scenario, &basin_options())
        .map_err(|e| format!("no limit cycle found: {e}"))?;
    if !cycle.is_stable() {
        return Err(format!(
            "the limit cycle is unstable (largest |multiplier| {:.3}): no basin",
            cycle.max_abs_multiplier()
        ));
    }
    Ok(velocity_basin_of(
        model.as_ref(),
        &spec,
        &cycle.state,
        &cycle.fixed_point.y,
        scenario.sim,
        lo,
        hi,
        n,
    ))
}

/// The coordinate [`velocity_basin_of`] scales: the first of the cycle's free coordinates
/// that is a rate (its name ends in `_dot`): a walker's stance rate just after heel strike
/// (`q1_dot`), the rimless wheel's `theta_dot`.
fn rate_index<S: crate::HybridSystem>(
    system: S,
    spec: &crate::metrics::CycleSpec,
) -> Option<usize> {
    spec.free
        .iter()
        .copied()
        .find(|&i| i < system.dim() && system.state_name(i).ends_with("_dot"))
}

/// Convergence to `1e-6` within 120 steps: what [`velocity_basin`] counts as in the basin.
fn basin_options() -> MetricsOptions {
    MetricsOptions {
        max_returns: 120,
        ..MetricsOptions::default()
    }
}

/// The basin of fig. 6.46 for any system with a cycle on `spec`'s section (a walker under
/// an action, which has no scenario): starts `state` (the cycle's state just after the
/// section, distance coordinate 0) with its stance rate (the first free `_dot`
/// coordinate: `q1_dot`, index 3, for the kneed walkers) scaled by `n` factors `k` in
/// `[lo, hi]`, each mapped on `spec.free` until within `1e-6` of `y_star` (120 steps at
/// most): `(k_min, k_max, count)` of those that converge, `None` when none does (or the
/// cycle has no free rate).
#[allow(clippy::too_many_arguments)]
pub fn velocity_basin_of<S: crate::HybridSystem>(
    system: S,
    spec: &crate::metrics::CycleSpec,
    state: &[f64],
    y_star: &[f64],
    sim: crate::sim::SimOptions,
    lo: f64,
    hi: f64,
    n: usize,
) -> Option<(f64, f64, usize)> {
    let opts = basin_options();
    let rate = rate_index(&system, spec).filter(|&i| i < state.len())?;
    let converged: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64)
        .filter(|k| {
            let mut x0 = state.to_vec();
            x0[rate] *= k;
            let Ok(map) = PoincareMap::new(&system, spec.section, spec.mode, &x0, &spec.free, sim)
            else {
                return false;
            };
            let y0: Vec<f64> = spec.free.iter().map(|&i| x0[i]).collect();
            matches!(
                map.convergence(&y0, y_star, opts.tol, opts.max_returns),
                Convergence::Converged { .. }
            )
        })
        .collect();
    Some((*converged.first()?, *converged.last()?, converged.len()))
}

fn with_slope(name: &str, slope: f64) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin(name)?;
    s.set(&format!("slope={slope}"))?;
    Ok(s)
}

fn row(quantity: impl Into<String>, moit: f64, reference: f64, tol: f64) -> Comparison {
    Comparison {
        quantity: quantity.into(),
        moit: format!("{moit:.6}"),
        reference: format!("{reference:.6}"),
        agrees: (moit - reference).abs() <= tol * reference.abs().max(1.0),
    }
}

fn trace_of(scenario: &Scenario, t_end: f64, dt: f64) -> Result<Trace, Error> {
    let mut sim = scenario.simulation()?;
    let mut trace = Trace::sampled(&sim, dt);
    sim.run_until(t_end, &mut trace);
    trace.close(&sim);
    Ok(trace)
}

/// The apex of the last bounce of a ball run for `t_end` seconds (above 0).
fn settled_apex<S: crate::HybridSystem>(mut sim: Simulation<S>, t_end: f64, g: f64) -> f64 {
    let mut log = EventLog::default();
    sim.run_until(t_end, &mut log);
    log.events
        .last()
        .map(|e| e.x_after[0] + e.x_after[1].powi(2) / (2.0 * g))
        .unwrap_or(f64::NAN)
}

/// Run the experiment of a section (see [`SECTIONS`]).
pub fn run(section: &str) -> Result<Experiment, Error> {
    let analysis = |e: crate::analysis::AnalysisError| Error::Invalid {
        field: format!("experiment {section}"),
        message: e.to_string(),
    };
    let opts = MetricsOptions::default();
    Ok(match section {
        "1.3.3" => {
            let s = Scenario::builtin("ship")?;
            let ship = Ship::from_params(&s.params);
            let kind0 = classify_equilibrium(&ship, 0, &[0.0, 0.0], &[0.0]);
            let kind_pi = classify_equilibrium(&ship, 0, &[std::f64::consts::PI, 0.0], &[0.0]);
            let trace = trace_of(&s, 40.0, 0.02)?;
            let last = trace.rows.last().map(|r| r.x[0]).unwrap_or(f64::NAN);
            Experiment {
                section: "1.3.3",
                claim: "the ship has one attractive and one repelling posture; flows go from the repeller to the attractor",
                rows: vec![
                    Comparison {
                        quantity: "upright posture q = 0".into(),
                        moit: format!("{kind0:?}"),
                        reference: "attractive".into(),
                        agrees: kind0 == EquilibriumKind::Attractor,
                    },
                    Comparison {
                        quantity: "capsized posture q = pi".into(),
                        moit: format!("{kind_pi:?}"),
                        reference: "repelling".into(),
                        agrees: kind_pi == EquilibriumKind::Saddle,
                    },
                    row("heel after 40 s from q = 3 rad", last, 0.0, 1e-3),
                ],
                trace: Some(("ship".into(), trace, "q".into(), "q_dot".into())),
            }
        }
        "1.3.5" => {
            let s = Scenario::builtin("rimless-wheel")?;
            let w = RimlessWheel::from_params(&s.params);
            let c = scenario_cycle(&s, &opts).map_err(analysis)?;
            let sc = Scenario::builtin("rimless-wheel-controlled")?;
            let cc = scenario_cycle(&sc, &opts).map_err(analysis)?;
            let wc = RimlessWheel::from_params(&sc.params);
            Experiment {
                section: "1.3.5",
                claim: "the rimless wheel rolls on a limit cycle; u = eps g/L sin(theta) stretches it by sqrt(1 + eps)",
                rows: vec![
                    row(
                        "post-strike speed (rad/s) vs cot(2a) sqrt(4 g/l sin a sin g)",
                        c.fixed_point.y[0],
                        w.steady_speed().unwrap_or(f64::NAN),
                        1e-8,
                    ),
                    row(
                        "Floquet multiplier vs cos^2(2a)",
                        c.fixed_point.multipliers[0].0,
                        w.return_map_slope(),
                        1e-5,
                    ),
                    row(
                        "controlled speed / passive speed vs sqrt(1 + eps)",
                        cc.fixed_point.y[0] / c.fixed_point.y[0],
                        (1.0 + wc.eps).sqrt(),
                        1e-7,
                    ),
                ],
                trace: Some((
                    "rimless-wheel".into(),
                    trace_of(&s, 10.0, 0.005)?,
                    "theta".into(),
                    "theta_dot".into(),
                )),
            }
        }
        "3.4" => {
            let s = Scenario::builtin("ball-cpg")?;
            let model = BallCpg::from_params(&s.params);
            let g = s.params.get("g");
            let mut rows = Vec::new();
            for h in [2.0, 5.0, 8.0, 12.0] {
                let sim = Simulation::new(&model, 0, &model.drop_state(h), s.sim)?;
                rows.push(row(
                    format!("settled apex, dropped from {h}"),
                    settled_apex(sim, 90.0, g),
                    5.0,
                    1e-3,
                ));
            }
            let c = scenario_cycle(&s, &opts).map_err(analysis)?;
            rows.push(Comparison {
                quantity: "largest Floquet multiplier of the bounce map".into(),
                moit: format!("{:.4}", c.max_abs_multiplier()),
                reference: "< 1 (a stable limit cycle)".into(),
                agrees: c.is_stable(),
            });
            Experiment {
                section: "3.4",
                claim: "a CPG driving the paddle holds the ball at an apex of 5 from any drop height",
                rows,
                trace: Some((
                    "ball-cpg".into(),
                    trace_of(&s, 60.0, 0.01)?,
                    "q".into(),
                    "q_dot".into(),
                )),
            }
        }
        "4.3" => {
            let s = Scenario::builtin("bouncing-ball")?;
            let ball = BouncingBall::from_params(&s.params);
            let eps = 2f64.sqrt();
            let mut o = s.sim;
            o.integrator = crate::integrate::Method::dop853(1e-12);
            let (err, _) = conjugacy_error(
                &ball,
                &Action::energy_scaling(1, eps, 2.0),
                0,
                &[5.0, 0.0],
                8.0,
                0.02,
                o,
            )?;
            Experiment {
                section: "4.3",
                claim: "g_e = [eps^2 q, eps q_dot], eps = sqrt 2, maps the drop from 5 onto the drop from 10 (t -> eps t)",
                rows: vec![Comparison {
                    quantity: "max |g_e(x_5(t)) - x_10(eps t)| over 8 s".into(),
                    moit: format!("{err:.2e}"),
                    reference: "0 (a symmetry)".into(),
                    agrees: err < 1e-7,
                }],
                trace: Some((
                    "bouncing-ball-drop-10".into(),
                    trace_of(&Scenario::builtin("bouncing-ball-drop-10")?, 10.0, 0.005)?,
                    "q".into(),
                    "q_dot".into(),
                )),
            }
        }
        "5.1.3" => {
            let s = Scenario::builtin("ball-cpg-height-15")?;
            let model = BallCpg::from_params(&s.params);
            let g = s.params.get("g");
            let sim = Simulation::new(&model, 0, &s.initial, s.sim)?;
            let apex = settled_apex(sim, 150.0, g);
            let c = scenario_cycle(&s, &opts).map_err(analysis)?;
            Experiment {
                section: "5.1.3",
                claim: "the adjoint-transformed CPG (eps^2 = 3) holds an apex of 15 with the same topology",
                rows: vec![
                    row("settled apex", apex, 15.0, 1e-3),
                    Comparison {
                        quantity: "largest Floquet multiplier".into(),
                        moit: format!("{:.4}", c.max_abs_multiplier()),
                        reference: "< 1, as at apex 5".into(),
                        agrees: c.is_stable(),
                    },
                ],
                trace: Some((
                    "ball-cpg-height-15".into(),
                    trace_of(&s, 60.0, 0.01)?,
                    "q".into(),
                    "q_dot".into(),
                )),
            }
        }
        "6.1" => {
            let s = Scenario::builtin("kneed-walker")?;
            let c = scenario_cycle(&s, &opts).map_err(analysis)?;
            // Chen 2007 ("Passive dynamic walking with knees: a point foot model"), slope 0.0504,
            // computed with a coarse fixed-step integrator: see tests/kneed_walker.rs.
            let chen = [0.1877, -0.2884, -1.1014, -0.0399];
            let names = ["q1", "q2", "q1_dot", "q2_dot"];
            let idx = [0, 1, 3, 4];
            let mut rows: Vec<Comparison> = names
                .iter()
                .zip(idx)
                .zip(chen)
                .map(|((n, i), v)| row(format!("{n} after heel strike"), c.state[i], v, 0.02))
                .collect();
            rows.push(Comparison {
                quantity: "largest Floquet multiplier".into(),
                moit: format!("{:.4}", c.max_abs_multiplier()),
                reference: "stable (Chen: 0.41, |-0.21 ± 0.35i| = 0.41)".into(),
                agrees: c.is_stable(),
            });
            rows.push(Comparison {
                quantity: "period / step length / speed".into(),
                moit: format!(
                    "{:.4} s / {:.4} m / {:.4} m/s",
                    c.period(),
                    c.step_length.unwrap_or(f64::NAN),
                    c.speed.unwrap_or(f64::NAN)
                ),
                reference: "~0.56 s (Chen, read off a figure)".into(),
                agrees: (c.period() - 0.56).abs() < 0.02,
            });
            Experiment {
                section: "6.1",
                claim: "the passive walker with knees has a stable gait down a slope of 0.0504 rad",
                rows,
                trace: Some((
                    "kneed-walker".into(),
                    trace_of(&s, 6.0, 0.002)?,
                    "q1".into(),
                    "q1_dot".into(),
                )),
            }
        }
        "6.2.1" => entrainment(&opts).map_err(analysis)?,
        "6.2.2" => retargeting()?,
        "6.3" => walker_actions().map_err(analysis)?,
        "6.5.1" => basins()?,
        "6.5.2" => cost_table()?,
        "6.4.2" => terrain_experiment()?,
        "8.2.1" => {
            let s = Scenario::builtin("simplest-walker")?;
            let c = scenario_cycle(&s, &opts).map_err(analysis)?;
            // Garcia, Chatterjee, Ruina & Coleman 1998, slope 0.009, the stable long-period gait.
            Experiment {
                section: "8.2.1",
                claim: "compass-gait walkers share the kneed walker's limit-cycle shape (simplest walker: Garcia et al. 1998)",
                rows: vec![
                    row(
                        "theta* (simplest walker, slope 0.009)",
                        c.state[0],
                        0.200_310_900_5,
                        1e-6,
                    ),
                    row("theta_dot*", c.state[2], -0.199_832_473, 1e-6),
                    Comparison {
                        quantity: "largest Floquet multiplier".into(),
                        moit: format!("{:.4}", c.max_abs_multiplier()),
                        reference: "0.589 (|-0.191 ± 0.556i|)".into(),
                        agrees: (c.max_abs_multiplier() - 0.589).abs() < 0.01,
                    },
                ],
                trace: Some((
                    "simplest-walker".into(),
                    trace_of(&s, 40.0, 0.01)?,
                    "theta".into(),
                    "theta_dot".into(),
                )),
            }
        }
        other => {
            return Err(Error::UnknownKey {
                field: format!("section '{other}'"),
                allowed: SECTIONS.join(", "),
            });
        }
    })
}

/// A push (`dv < 0`) or a pull on `q1_dot` of the cycle `c` of scenario `s`, `at` seconds
/// after a heel strike, and how the gait recovers ([`gait_recovery`]).
fn push_recovery(s: &Scenario, c: &Cycle, dv: f64, at: f64) -> Result<GaitRecovery, AnalysisError> {
    let model = s.build()?;
    let spec = model
        .cycle_spec()
        .ok_or_else(|| crate::metrics::no_cycle(s.model))?;
    let tol = RecoveryTolerance::default();
    let o = SimOptions {
        t_max: 1e4,
        ..s.sim
    };
    let mut sim = Simulation::new(model.as_ref(), spec.mode, &c.state, o)?;
    if let Some(outcome) = sim.run_until(at, &mut ()) {
        return Err(AnalysisError::LeftDomain(outcome));
    }
    crate::models::push(&mut sim, &[dv, 0.0, 0.0])?;
    Ok(gait_recovery(
        &mut sim,
        &spec,
        &c.fixed_point.y,
        c.step_length.unwrap_or(f64::NAN),
        c.period(),
        at,
        &tol,
    ))
}

/// One retargeted gait as a row: period, step, speed and `|λ|max` against "a stable limit
/// cycle"; a cycle lost on the way (or unstable) disagrees.
fn gait_row(
    quantity: String,
    figure: &str,
    gait: Result<(f64, f64, crate::analysis::FixedPoint), String>,
) -> Comparison {
    let reference = format!("keeps a stable limit cycle ({figure})");
    match gait {
        Ok((period, step, fp)) => Comparison {
            quantity,
            moit: format!(
                "{period:.4} s / {step:.4} m / {:.4} m/s / {:.3}{}",
                step / period,
                fp.max_abs_multiplier(),
                if fp.is_stable() { "" } else { " (unstable)" }
            ),
            reference,
            agrees: fp.is_stable() && step > 0.05 && period > 0.2,
        },
        Err(e) => Comparison {
            quantity,
            moit: format!("no cycle: {e}"),
            reference,
            agrees: false,
        },
    }
}

/// Thesis 6.2.2 (fig. 6.20-6.33): the entrained walker of `kneed-walker-cpg-slope` (the
/// same CPG throughout) retargeted to other bodies and slopes. Each body's cycle is
/// followed from the default body's by continuation in the ratio (12 geometric steps;
/// [`crate::models::KneedWalkerCpg::continued_cycle`]); the unbalanced walker's
/// period-two gait by Newton on the two-step map, `α_b` raised in steps of 0.1.
fn retargeting() -> Result<Experiment, Error> {
    use crate::analysis::NewtonOptions;
    use crate::integrate::Method;
    use crate::models::walker_cpg::{with_length_ratio, with_mass_ratio, with_unbalance_ratio};
    use crate::models::{KneedWalker, KneedWalkerCpg};
    let s = Scenario::builtin("kneed-walker-cpg-slope")?;
    let m = KneedWalkerCpg::from_params(&s.params);
    let w = *m.walker();
    let sim = SimOptions {
        t_max: 5.0,
        ..SimOptions::with_method(Method::dop853(1e-10))
    };
    let newton = NewtonOptions {
        tol: 1e-7,
        ..NewtonOptions::default()
    };
    let start = KneedWalkerCpg::SLOPE_FIXED_POINT;
    let gait = |c: Result<crate::models::walker_cpg::EntrainedCycle, String>| {
        c.map(|c| (c.fixed_point.period, c.step_length, c.fixed_point))
    };
    let mut rows = Vec::new();
    let mut steps_by_mass = Vec::new();
    for a in [0.3, 5.0, 10.0, 14.0] {
        let c = m.continued_cycle(&start, 10.0, a, 12, sim, &newton, |r| {
            with_mass_ratio(&w, r)
        });
        if let Ok(c) = &c {
            steps_by_mass.push((a, c.step_length));
        }
        if a != 10.0 {
            rows.push(gait_row(
                format!("alpha_m = {a} (default 10): period / step / speed / |λ|max"),
                "fig. 6.20-6.23",
                gait(c),
            ));
        }
    }
    let heavier: Vec<f64> = steps_by_mass
        .iter()
        .filter(|(a, _)| *a >= 5.0)
        .map(|&(_, l)| l)
        .collect();
    rows.push(Comparison {
        quantity: "step length at alpha_m = 5, 10, 14".into(),
        moit: heavier
            .iter()
            .map(|l| format!("{l:.4}"))
            .collect::<Vec<_>>()
            .join(" / ")
            + " m",
        reference: "a heavier hip takes a bigger step (fig. 6.20-6.23)".into(),
        agrees: heavier.len() == 3 && heavier.windows(2).all(|p| p[0] < p[1]),
    });
    for a in [0.5, 0.7, 1.3] {
        let c = m.continued_cycle(&start, 1.0, a, 12, sim, &newton, |r| {
            with_length_ratio(&w, r)
        });
        rows.push(gait_row(
            format!("alpha_l = {a} (default 1): period / step / speed / |λ|max"),
            "fig. 6.24-6.27",
            gait(c),
        ));
    }
    let mut guess = start.to_vec();
    for a in [1.1, 1.2, 1.3] {
        let c = m.with_walker(with_unbalance_ratio(&w, a));
        let (_, x0) = c.default_initial();
        let g = c
            .two_step_map(&x0, sim)
            .and_then(|map| map.fixed_point(&guess, &newton))
            .map_err(|e| e.to_string());
        // The first of the two steps, walked from the fixed point again: the gait must split
        // into two different steps (a period-one gait walked twice would be no answer).
        let first = g.as_ref().ok().and_then(|fp| {
            let mut run = Simulation::new(&c, KneedWalker::KNEE_FREE, &fp.x, sim).ok()?;
            run.run_to_event(5.0, &mut (), KneedWalker::is_heel_strike)
                .ok()?;
            // From the return state, whose x_foot holds the two steps already.
            Some(run.state()[6] - fp.x[6])
        });
        let both = g.as_ref().ok().map(|fp| fp.x[6]);
        if let Ok(fp) = &g {
            guess.clone_from(&fp.y);
        }
        let mut row = gait_row(
            format!(
                "alpha_b = {a} (left/right leg mass; period-two gait): two steps' period / \
                 length / speed / |λ|max; the two steps"
            ),
            "two different steps, fig. 6.28",
            g.map(|fp| (fp.period, fp.x[6], fp)),
        );
        if let (Some(l1), Some(both)) = (first, both) {
            let split = l1 - (both - l1);
            row.moit += &format!("; {l1:.4} + {:.4} m", both - l1);
            row.agrees &= split.abs() > 1e-3;
        } else {
            row.agrees = false;
        }
        rows.push(row);
    }
    for slope in [0.0, 0.02, 0.08] {
        let c = m.with_walker(KneedWalker { slope, ..w });
        let (_, x0) = c.default_initial();
        let y: Vec<f64> = crate::models::walker_cpg::STEP_MAP_FREE
            .iter()
            .map(|&i| x0[i])
            .collect();
        let g = c
            .entrained_cycle(&y, sim, &newton)
            .map_err(|e| e.to_string());
        rows.push(gait_row(
            format!("slope {slope} rad (default 0.0504): period / step / speed / |λ|max"),
            "fig. 6.30-6.33",
            gait(g),
        ));
    }
    Ok(Experiment {
        section: "6.2.2",
        claim: "retargeting: the entrained walker keeps a stable limit cycle when its body \
                changes (mass distribution alpha_m, leg length ratio alpha_l, unbalanced legs \
                alpha_b) and on other slopes",
        rows,
        trace: None,
    })
}

/// Thesis 6.3 (fig. 6.34-6.36): the passive walker falls on level ground and uphill; the
/// offset action `u = N(q) - N(q - b)` walks the passive gait of 0.0504 rad there
/// (rotated by `b`: the same period, step and multipliers); the speed action
/// `u = (1 - ε²) N(q)` walks it `ε` times faster with the same steps.
fn walker_actions() -> Result<Experiment, AnalysisError> {
    use crate::integrate::Method;
    use crate::models::KneedWalker;
    use crate::models::walker_actions::{
        offset_walker, speed_walker, walk_until_it_ends, walker_fixed_point,
    };
    const GAIT_SLOPE: f64 = 0.0504;
    let sim = SimOptions {
        t_max: 20.0,
        ..SimOptions::with_method(Method::dop853(1e-11))
    };
    let w = KneedWalker::default();
    let fp = walker_fixed_point(w, GAIT_SLOPE, &KneedWalker::PASSIVE_FIXED_POINT, sim)?;
    let step = |fp: &crate::analysis::FixedPoint| fp.x[6];
    let mut rows = Vec::new();
    for slope in [0.0, -0.02] {
        let w = KneedWalker { slope, ..w };
        let (outcome, steps) = walk_until_it_ends(&w, fp.y[0], fp.y[3], fp.y[4], sim)?;
        rows.push(Comparison {
            quantity: format!(
                "passive walker on {slope} rad from the 0.0504 rad gait's post-strike rates"
            ),
            moit: format!("{outcome} after {steps} steps"),
            reference: "cannot walk there: falls (6.3)".into(),
            agrees: outcome.code() == "fall",
        });
    }
    // The transformed gait is the passive one: period, step and multipliers (the offset
    // rotates it rigidly; the speed action rescales time, which leaves the step map's
    // multipliers alone).
    let same = |c: &crate::analysis::FixedPoint, period: f64, length: f64| {
        c.is_stable()
            && (c.period - period).abs() < 1e-7
            && (step(c) - length).abs() < 1e-7
            && (c.max_abs_multiplier() - fp.max_abs_multiplier()).abs() < 1e-4
    };
    // A transformed gait's row: `moit` from its fixed point, agreeing when it is the
    // passive gait (period `period`); one Newton cannot find disagrees, and the section
    // goes on.
    let transformed =
        |quantity: String,
         reference: String,
         found: Result<crate::analysis::FixedPoint, AnalysisError>,
         period: f64,
         moit: &dyn Fn(&crate::analysis::FixedPoint) -> String| {
            match found {
                Ok(c) => Comparison {
                    quantity,
                    moit: moit(&c),
                    reference,
                    agrees: same(&c, period, step(&fp)),
                },
                Err(e) => Comparison {
                    quantity,
                    moit: format!("no cycle: {e}"),
                    reference,
                    agrees: false,
                },
            }
        };
    for ground in [0.0, -0.05, -0.1] {
        let b = GAIT_SLOPE - ground;
        let sys = offset_walker(w, GAIT_SLOPE, ground)?;
        let mut guess = fp.y.clone();
        for q in &mut guess[..3] {
            *q += b;
        }
        let quantity = format!("offset b = {b:.4} on {ground} rad: period / step / |λ|max");
        let reference = format!(
            "walks the passive gait: {:.6} s / {:.6} m / {:.4} (fig. 6.34, 6.36)",
            fp.period,
            step(&fp),
            fp.max_abs_multiplier()
        );
        rows.push(transformed(
            quantity,
            reference,
            walker_fixed_point(&sys, ground, &guess, sim),
            fp.period,
            &|c| {
                format!(
                    "{:.6} s / {:.6} m / {:.4}",
                    c.period,
                    step(c),
                    c.max_abs_multiplier()
                )
            },
        ));
    }
    for eps in [0.8, 1.2] {
        let sys = speed_walker(w, eps)?;
        let mut guess = fp.y.clone();
        for v in &mut guess[3..] {
            *v *= eps;
        }
        let quantity = format!("speed action eps = {eps}: period / step / speed");
        let reference = format!(
            "the passive gait eps times faster: {:.6} s / {:.6} m / {:.4} m/s (fig. 6.35)",
            fp.period / eps,
            step(&fp),
            eps * step(&fp) / fp.period
        );
        rows.push(transformed(
            quantity,
            reference,
            walker_fixed_point(&sys, GAIT_SLOPE, &guess, sim),
            fp.period / eps,
            &|c| {
                format!(
                    "{:.6} s / {:.6} m / {:.4} m/s",
                    c.period,
                    step(c),
                    step(c) / c.period
                )
            },
        ));
    }
    Ok(Experiment {
        section: "6.3",
        claim: "the offset action walks the passive gait up slopes and on level ground, where \
                the passive walker falls; the speed action changes the walking speed and keeps \
                the gait's shape",
        rows,
        trace: None,
    })
}

/// Thesis 6.2.1: the passive walker on level ground, the entrained one, pushes and pulls.
fn entrainment(opts: &MetricsOptions) -> Result<Experiment, AnalysisError> {
    let mut passive = Scenario::builtin("kneed-walker")?;
    passive.set("slope=0")?;
    let mut sim = passive.simulation()?;
    let outcome = sim.run(&mut ());
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let c = scenario_cycle(&s, opts)?;
    let mut rows = vec![
        Comparison {
            quantity: "passive walker on level ground".into(),
            moit: outcome.to_string(),
            reference: "stops or falls".into(),
            agrees: matches!(outcome.code(), "fall" | "rest" | "zeno"),
        },
        Comparison {
            quantity: "entrained walker on level ground: period / step / |λ|max".into(),
            moit: format!(
                "{:.4} s / {:.4} m / {:.3}",
                c.period(),
                c.step_length.unwrap_or(f64::NAN),
                c.max_abs_multiplier()
            ),
            reference: "a stable cycle with a smaller step than on the slope (0.4727 m)".into(),
            agrees: c.is_stable() && c.step_length.is_some_and(|l| l < 0.4727),
        },
    ];
    let tol = RecoveryTolerance::default();
    let mut strides = Vec::new();
    for (what, dv, at) in PUSHES.iter().map(|&(w, dv, f)| (w, dv, f * c.period())) {
        let r = push_recovery(&s, &c, dv, at)?;
        let after = |n: Option<usize>| {
            n.map_or(format!("not within {} steps", tol.horizon), |n| {
                format!("{n}")
            })
        };
        let moit = match &r.failure {
            Some(why) => format!("fell: {why}"),
            None => format!(
                "first step {:.3} m ({:+.0}%); steps off the cycle's period (2%): {}, off its step length (5%): {}; within {:.0e} of the cycle after {} steps",
                r.step_lengths.first().copied().unwrap_or(f64::NAN),
                100.0
                    * (r.step_lengths.first().copied().unwrap_or(f64::NAN)
                        / c.step_length.unwrap_or(f64::NAN)
                        - 1.0),
                after(r.period_after),
                after(r.step_after),
                tol.state,
                after(r.converged_after),
            ),
        };
        strides.push(r.step_after);
        rows.push(Comparison {
            quantity: format!("{what} dq1_dot = {dv:+} rad/s, {at:.3} s after heel strike: walks on, rhythm back"),
            moit,
            reference: format!(
                "recovered: no fall, the period within {:.0}% of the cycle's after at most {FEW_STEPS} steps (thesis: \"converges to the limit cycle within next a few period\")",
                100.0 * tol.period
            ),
            agrees: r.failure.is_none() && r.period_after.is_some_and(|n| n <= FEW_STEPS),
        });
    }
    let worst = strides
        .iter()
        .map(|n| n.unwrap_or(usize::MAX))
        .max()
        .unwrap_or(0);
    rows.push(Comparison {
        quantity: format!(
            "steps until the step length stays within {:.0}% of the cycle's, worst of the pushes and pulls above",
            100.0 * tol.step_length
        ),
        moit: format!(
            "{} steps (the level gait's slow speed mode, |λ| = {:.3}: a step's excess over the cycle's shrinks by about that factor per step)",
            if worst == usize::MAX { format!("more than {}", tol.horizon) } else { worst.to_string() },
            c.max_abs_multiplier()
        ),
        reference: format!("a few (at most {FEW_STEPS}) for a push; \"several steps\" for a pull"),
        agrees: worst <= FEW_STEPS,
    });
    // The same pushes and pulls on the entrained gait of the thesis's slope (0.0504 rad,
    // the "normal stable gait" the thesis's characters start from), where the slowest
    // mode is faster (|λ|max 0.53 against the level gait's 0.88).
    let slope = Scenario::builtin("kneed-walker-cpg-slope")?;
    let cs = scenario_cycle(&slope, opts)?;
    for (what, dv, at) in PUSHES.iter().map(|&(w, dv, f)| (w, dv, f * cs.period())) {
        let r = push_recovery(&slope, &cs, dv, at)?;
        let n =
            |n: Option<usize>| n.map_or(format!("more than {}", tol.horizon), |n| n.to_string());
        rows.push(Comparison {
            quantity: format!(
                "slope gait (0.0504 rad): {what} dq1_dot = {dv:+} rad/s, {at:.3} s after heel strike: rhythm and stride back"
            ),
            moit: match &r.failure {
                Some(why) => format!("fell: {why}"),
                None => format!(
                    "steps off the period (2%): {}, off the step length (5%): {}; within {:.0e} of the cycle after {} steps",
                    n(r.period_after),
                    n(r.step_after),
                    tol.state,
                    n(r.converged_after)
                ),
            },
            reference: format!(
                "within a few (at most {FEW_STEPS}) steps (\"converges to the limit cycle within next a few period\")"
            ),
            agrees: r.failure.is_none()
                && r.period_after.is_some_and(|n| n <= FEW_STEPS)
                && r.step_after.is_some_and(|n| n <= FEW_STEPS),
        });
    }
    // Fig. 6.16-6.19: a big or a small first step. The level cycle's post-strike angles
    // and rates scaled by k (the feet stay on the ground, the CPG starts on its cycle),
    // then the step map until back within 1e-3 of the cycle (tests/thesis_6_2_1_entrainment.rs
    // bisects the smallest start recovered: 0.4 x).
    let walker = crate::models::KneedWalkerCpg::from_params(&s.params);
    let (_, base) = walker.default_initial();
    let map = walker.step_map(&base, s.sim)?;
    let y_star = &c.fixed_point.y;
    for (what, k) in [("big", 3.0), ("small", 0.7)] {
        let mut y0 = y_star.clone();
        for v in &mut y0[..6] {
            *v *= k;
        }
        let first = map.apply(&y0).map(|r| r.x[6]);
        let back = map.convergence(&y0, y_star, 1e-3, 120);
        let cycle_step = c.step_length.unwrap_or(f64::NAN);
        rows.push(Comparison {
            quantity: format!(
                "a {what} first step: the level cycle's post-strike angles and rates x {k}"
            ),
            moit: match (&first, &back) {
                (Ok(l), Convergence::Converged { steps }) => format!(
                    "first step {l:.3} m ({:.2} x the cycle's {cycle_step:.3} m); within 1e-3 of the cycle after {steps} steps",
                    l / cycle_step
                ),
                (Err(e), _) => format!("no first step: {e}"),
                (_, other) => format!("not recovered: {other:?}"),
            },
            reference: "recovered: back to the same cycle (fig. 6.16-6.19)".into(),
            agrees: first.is_ok() && matches!(back, Convergence::Converged { steps } if steps <= 50),
        });
    }
    Ok(Experiment {
        section: "6.2.1",
        claim: "on level ground the passive walker stops or falls; with the CPG at the hip it settles to a smaller stable cycle; the entrained walker recovers from pushes and pulls within a few steps (level gait and slope gait), and from a big or a small first step",
        rows,
        trace: Some((
            "kneed-walker-cpg".into(),
            trace_of(&s, 10.0, 0.002)?,
            "q1".into(),
            "q1_dot".into(),
        )),
    })
}

/// "A few steps" of thesis 6.2.1, for the pushes' `agrees`.
const FEW_STEPS: usize = 5;

/// The pushes and pulls of experiment 6.2.1: `(what, Δq̇1 in rad/s, when as a fraction
/// of the period after heel strike)`. A push forward speeds the stance leg's forward
/// rotation (`Δq̇1 < 0`; the level cycle's `q̇1` after heel strike is -0.393 rad/s).
/// Thesis 6.2.1 pushes "at the end of the first step": just after its heel strike here.
const PUSHES: [(&str, f64, f64); 6] = [
    ("push", -0.1, 0.0),
    ("push", -0.2, 0.0),
    ("pull", 0.02, 0.0),
    ("pull", 0.04, 0.0),
    ("push", -0.1, 0.5),
    ("pull", 0.04, 0.5),
];

/// A basin of fig. 6.46: the cycle's post-strike `q1_dot` and the factors on it that
/// converge ([`velocity_basin_of`]).
struct Basin {
    q1_dot: f64,
    range: Option<(f64, f64, usize)>,
}

impl Basin {
    /// Width in factors of `q1_dot` (0 without a basin).
    fn width(&self) -> f64 {
        self.range.map_or(0.0, |(a, z, _)| z - a)
    }
    fn text(&self, n: usize) -> String {
        match self.range {
            Some((a, z, count)) => format!(
                "k in [{a:.2}, {z:.2}] ({count} of {n}): q1_dot from {:.3} to {:.3} rad/s, width {:.2} (x q1_dot* = {:.3} rad/s)",
                a * self.q1_dot,
                z * self.q1_dot,
                z - a,
                (z - a) * self.q1_dot.abs()
            ),
            None => "no stable gait".into(),
        }
    }
}

/// The grid of fig. 6.46's factors: 21 in [0.5, 1.5].
const BASIN_GRID: (f64, f64, usize) = (0.5, 1.5, 21);

fn scenario_basin(name: &str, slope: f64) -> Result<Basin, Error> {
    let s = with_slope(name, slope)?;
    let (lo, hi, n) = BASIN_GRID;
    let q1_dot = scenario_cycle(&s, &basin_options())
        .ok()
        .filter(|c| c.is_stable())
        .map_or(f64::NAN, |c| c.state[3]);
    Ok(Basin {
        q1_dot,
        range: velocity_basin(&s, lo, hi, n),
    })
}

/// Thesis 6.5.1, fig. 6.46.
fn basins() -> Result<Experiment, Error> {
    let (lo, hi, n) = BASIN_GRID;
    let p06 = scenario_basin("kneed-walker", 0.06)?;
    let p03 = scenario_basin("kneed-walker", 0.03)?;
    let c03 = scenario_basin("kneed-walker-cpg", 0.03)?;
    let c06 = scenario_basin("kneed-walker-cpg", 0.06)?;
    // (d): the entrained walker on 0.03 rad with the offset 0.03, i.e. the entrained gait
    // of 0.06 rad rotated onto the 0.03 rad ground ("the step size is adjusted to
    // compensate for the change in slope angle").
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let plant = crate::models::KneedWalkerCpg::from_params(&s.params);
    let spec =
        crate::metrics::cycle_spec(s.model).ok_or_else(|| crate::metrics::no_cycle(s.model))?;
    let d03 = match crate::models::walker_actions::offset_entrained_gait(&plant, 0.03, 0.03, s.sim)
    {
        Ok((sys, fp)) => Basin {
            q1_dot: fp.x[3],
            range: velocity_basin_of(&sys, &spec, &fp.x, &fp.y, s.sim, lo, hi, n),
        },
        Err(_) => Basin {
            q1_dot: f64::NAN,
            range: None,
        },
    };
    let count = |b: &Basin| b.range.map_or(0, |r| r.2);
    let rows = vec![
        Comparison {
            quantity: "(a) passive, slope 0.06".into(),
            moit: p06.text(n),
            reference: "stable".into(),
            agrees: count(&p06) > 0,
        },
        Comparison {
            quantity: "(b) passive, slope 0.03".into(),
            moit: p03.text(n),
            reference: "considerably less stable".into(),
            agrees: count(&p03) < count(&p06),
        },
        Comparison {
            quantity: "(c) CPG, slope 0.03".into(),
            moit: c03.text(n),
            reference: "greatly improved".into(),
            agrees: count(&c03) > count(&p03),
        },
        Comparison {
            quantity:
                "(d) CPG + offset 0.03, slope 0.03 (the entrained gait of 0.06 rotated onto 0.03)"
                    .into(),
            moit: d03.text(n),
            reference: "improved further".into(),
            agrees: d03.width() > c03.width()
                && (d03.width() * d03.q1_dot.abs()) > (c03.width() * c03.q1_dot.abs()),
        },
        Comparison {
            quantity: "CPG, slope 0.06 (not a thesis panel)".into(),
            moit: c06.text(n),
            reference: "larger than passive (a)".into(),
            agrees: count(&c06) > count(&p06),
        },
    ];
    Ok(Experiment {
        section: "6.5.1",
        claim: "the basin against the initial angular velocity: passive stable on 0.06, much less on 0.03; the CPG enlarges it; the offset 0.03 enlarges it further",
        rows,
        trace: None,
    })
}

/// Thesis 6.5.2, table 6.1.
fn cost_table() -> Result<Experiment, Error> {
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let plant = crate::models::KneedWalkerCpg::from_params(&s.params);
    let costs = crate::cost::table_6_1(&plant, s.sim);
    let mut rows = Vec::new();
    let (mut fit, mut neural) = (Vec::new(), Vec::new());
    for (t, c) in TABLE_6_1.iter().zip(&costs) {
        let quantity = format!(
            "gradient {:+.2}, offset {:.2}: action / neural / net cost",
            t.gradient, t.offset
        );
        let reference = format!("{:.3} / {:.3} / {:.3}", t.action, t.neural, t.net);
        rows.push(match c {
            Ok(c) => {
                fit.push((t.offset, c.action));
                neural.push(c.neural);
                Comparison {
                    quantity,
                    moit: format!(
                        "{:.4} / {:.4} / {:.4} (gait of slope {:.2}: step {:.4} m, period {:.4} s, |λ|max {:.3})",
                        c.action,
                        c.neural,
                        c.net,
                        t.slope() + t.offset,
                        c.step_length,
                        c.period,
                        c.max_abs_multiplier
                    ),
                    reference,
                    // The thesis's claims: the action cost is the offset (to its rounding),
                    // the neural cost of the same size everywhere.
                    agrees: (c.action - t.action).abs() <= 0.002
                        && (c.neural / t.neural).abs() < 1.6
                        && (c.neural / t.neural).abs() > 1.0 / 1.6,
                }
            }
            Err(e) => Comparison {
                quantity,
                moit: format!("no stable cycle: {e}"),
                reference,
                agrees: false,
            },
        });
    }
    // Least squares action = a r + c over the rows.
    let m = fit.len() as f64;
    let (sx, sy) = fit.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (sxx, sxy) = fit
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x * x, b + x * y));
    let slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    let intercept = (sy - slope * sx) / m;
    let residual = fit
        .iter()
        .map(|(x, y)| (y - slope * x - intercept).abs())
        .fold(0.0, f64::max);
    rows.push(Comparison {
        quantity:
            "action cost against the offset: least-squares slope / intercept / largest residual"
                .into(),
        moit: format!("{slope:.4} / {intercept:.5} / {residual:.5}"),
        reference: "increases linearly with the offset (the table's: 1.014 / -0.0001 / 0.0003)"
            .into(),
        agrees: fit.len() == TABLE_6_1.len() && (slope - 1.0).abs() < 0.05 && residual < 0.002,
    });
    let (lo, hi) = neural
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    rows.push(Comparison {
        quantity: "neural cost over the rows: min / max (max / min)".into(),
        moit: format!("{lo:.4} / {hi:.4} ({:.2})", hi / lo),
        reference: "relatively constant (the table's: 0.020 / 0.029 (1.45))".into(),
        agrees: neural.len() == TABLE_6_1.len() && hi / lo < 1.5,
    });
    Ok(Experiment {
        section: "6.5.2",
        claim: "cost of transport (eq. 6.7, per unit weight and distance) of the offset action, the CPG and both through one actuator, for the gradients (the thesis's sign: negative downhill) and offsets of table 6.1: the action cost grows linearly with the offset, the neural cost stays about constant",
        rows,
        trace: None,
    })
}

/// Walk `walker` over `terrain` under `policy` from its `gait` at path distance 0, 60 steps.
fn walk_terrain<S: crate::models::terrain_walker::TerrainPlant>(
    walker: S,
    terrain: &crate::terrain::Terrain,
    policy: crate::models::terrain_walker::OffsetPolicy,
    gait: &[f64],
    opts: SimOptions,
) -> Result<crate::models::terrain_walker::Walk, Error> {
    let tw = crate::models::terrain_walker::TerrainWalker::new(walker, terrain.clone(), policy);
    tw.walk(&tw.start(gait, 0.0), 60, opts)
}

/// Thesis 6.4.2 (fig. 6.44): the entrained walker with the look-ahead offset on the
/// non-smooth terrain, against the passive walker with the same controller, and the
/// slope change each survives at a corner; the capture controller (`OffsetPolicy::
/// Capture`) on the same terrain in both orders, entrained and passive.
fn terrain_experiment() -> Result<Experiment, Error> {
    use crate::models::terrain_walker::{
        DEFAULT_CAPTURE_MAX_CHANGE, DEFAULT_CAPTURE_RATE_GAIN, OffsetPolicy, largest_slope_change,
    };
    use crate::models::walker_actions::walker_fixed_point;
    use crate::models::{KneedWalker, KneedWalkerCpg, ModelKind};
    use crate::terrain::Terrain;

    let analysis = |e: AnalysisError| Error::Invalid {
        field: "experiment 6.4.2".into(),
        message: e.to_string(),
    };
    let s = Scenario::builtin("kneed-walker-terrain-steps")?;
    let opts = SimOptions {
        t_max: 1e4,
        ..SimOptions::with_method(crate::integrate::Method::dop853(1e-9))
    };
    let gait_slope = 0.0504;
    let policy = OffsetPolicy::LookAhead {
        gait_slope,
        distance: 0.0,
    };
    let cpg = KneedWalkerCpg::from_params(&ModelKind::KneedWalkerCpg.default_params());
    let mut gs = Scenario::builtin("kneed-walker-cpg")?;
    gs.set(&format!("slope={gait_slope}"))?;
    let entrained = scenario_cycle(&gs, &MetricsOptions::default())
        .map_err(analysis)?
        .state;
    let w = KneedWalker {
        slope: gait_slope,
        ..KneedWalker::default()
    };
    let passive = walker_fixed_point(w, gait_slope, &KneedWalker::PASSIVE_FIXED_POINT, opts)
        .map_err(analysis)?
        .y;
    let terrain = s.terrain.clone().unwrap_or_else(Terrain::hills);
    let walk_text = |walk: &crate::models::terrain_walker::Walk| match &walk.outcome {
        None => format!(
            "crossed: {} steps to x = {:.1} m",
            walk.steps.len(),
            walk.end[6]
        ),
        Some(o) => format!(
            "fell after {} steps at x = {:.2} m ({})",
            walk.steps.len(),
            walk.end[6],
            o.code()
        ),
    };
    let mut steeper = terrain.clone();
    steeper.segments.reverse();
    // The capture controller (the offset from the post-strike state) with the registry
    // model's defaults.
    let capture = |gait: &[f64]| {
        OffsetPolicy::capture(
            gait,
            gait_slope,
            DEFAULT_CAPTURE_RATE_GAIN,
            DEFAULT_CAPTURE_MAX_CHANGE,
        )
    };
    let cpg_on = |t: &Terrain, p| walk_terrain(cpg.clone(), t, p, &entrained, opts);
    let passive_on = |t: &Terrain, p| walk_terrain(KneedWalker::default(), t, p, &passive, opts);
    // (quantity, walk, the thesis's words, whether the thesis has it walk on)
    let walks = [
        (
            "entrained + look-ahead, slopes 0.4, 0.28, 0.17, 0.08 (3 m each)",
            cpg_on(&terrain, policy)?,
            "walks on (the state never escaped the basin)",
            true,
        ),
        (
            "passive + look-ahead, the same terrain",
            passive_on(&terrain, policy)?,
            "varying the slope results in walking failure",
            false,
        ),
        (
            "entrained + look-ahead, slopes 0.08, 0.17, 0.28, 0.4 (each change steeper)",
            cpg_on(&steeper, policy)?,
            "walks on (the basins of entrainment are big enough)",
            true,
        ),
        (
            "entrained + capture (offset from the post-strike state), slopes 0.08, 0.17, 0.28, 0.4",
            cpg_on(&steeper, capture(&entrained))?,
            "walks on (\"basin of attraction ... transformed to capture the current state\")",
            true,
        ),
        (
            "entrained + capture, slopes 0.4, 0.28, 0.17, 0.08",
            cpg_on(&terrain, capture(&entrained))?,
            "walks on",
            true,
        ),
        (
            "passive + capture, slopes 0.08, 0.17, 0.28, 0.4",
            passive_on(&steeper, capture(&passive))?,
            "varying the slope results in walking failure",
            false,
        ),
    ];
    let change = |sign: f64| {
        (
            largest_slope_change(&KneedWalker::default(), &passive, gait_slope, sign, opts),
            largest_slope_change(&cpg, &entrained, gait_slope, sign, opts),
        )
    };
    let (st, sh) = (change(1.0), change(-1.0));
    let capture_change = |sign: f64| {
        crate::models::terrain_walker::largest_slope_change_with(
            &cpg,
            &entrained,
            capture(&entrained),
            sign,
            0.6,
            opts,
        )
    };
    let (cst, csh) = (capture_change(1.0), capture_change(-1.0));
    let mut sim = s.simulation()?;
    let mut trace = Trace::sampled(&sim, 0.01);
    sim.run_until(20.0, &mut trace);
    trace.close(&sim);
    Ok(Experiment {
        section: "6.4.2",
        claim: "with the CPG and the offset action the walker crosses terrain of varying slopes (0.08, 0.17, 0.28, 0.4 rad); without the CPG it fails",
        rows: walks
            .iter()
            .map(|(quantity, walk, reference, walks_on)| Comparison {
                quantity: (*quantity).into(),
                moit: walk_text(walk),
                reference: (*reference).into(),
                agrees: walk.fell() != *walks_on,
            })
            .chain([
            Comparison {
                quantity: "largest slope change survived at a corner, towards steeper: passive / entrained".into(),
                moit: format!("{:.3} / {:.3} rad", st.0, st.1),
                reference: "entrainment's basin larger".into(),
                agrees: st.1 > 1.5 * st.0,
            },
            Comparison {
                quantity: "the same towards shallower: passive / entrained".into(),
                moit: format!("{:.3} / {:.3} rad", sh.0, sh.1),
                reference: "entrainment's basin larger".into(),
                agrees: sh.1 > 1.5 * sh.0,
            },
            Comparison {
                quantity: "largest slope change survived at a corner, entrained + capture: towards steeper / shallower".into(),
                moit: format!("{cst:.3} / {csh:.3} rad"),
                reference: "covers the terrain's changes (0.09-0.12 rad)".into(),
                agrees: cst.min(csh) > 0.12,
            },
            ])
            .collect(),
        trace: Some((
            "kneed-walker-terrain-steps".into(),
            trace,
            "q1".into(),
            "q1_dot".into(),
        )),
    })
}
