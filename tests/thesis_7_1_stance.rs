//! Thesis 7.1 (fig. 7.2-7.4): the stance primitive. A point mass at hip height `h` over
//! feet `d` apart: a spring of `ω0 = √(g/h)` in double support, the end of the stance
//! beyond the support half-width `q_s = d/2 + l_f` (../shared/SPEC-CH5-7-8.md §2, AC-ST-1,
//! AC-ST-2, AC-ST-4). Reference numbers: the kneed walker's heel strike on the 0.0504
//! slope, `h = 0.9717`, `d = 0.4727`, `l_f = 0.05`, `v0 = 1.09 m/s`.

use moit::basin_plan::{Axis, BasinPlan, Target};
use moit::hybrid::Invariants;
use moit::integrate::Method;
use moit::metrics::MetricsOptions;
use moit::models::stance::{DS, SS_FRONT, SS_REAR};
use moit::models::{Model, ModelKind, Stance};
use moit::scenario::Scenario;
use moit::sim::{Outcome, SimOptions, Simulation};

const V0: f64 = 1.09;

fn stance(sets: &[&str]) -> Scenario {
    let mut s = Scenario::builtin("stance").unwrap();
    for a in sets {
        s.set(a).unwrap();
    }
    s
}

fn model_of(s: &Scenario) -> Stance {
    *s.build().unwrap().as_stance().unwrap()
}

fn opts(t_max: f64) -> SimOptions {
    let mut o = SimOptions::with_method(Method::dop853(1e-12));
    o.t_max = t_max;
    o
}

/// Run a stance from `(q, q̇)` for `t_max` seconds.
fn run(s: &Scenario, q: f64, v: f64, t_max: f64) -> (Outcome, Simulation<Box<dyn Model>>) {
    let model = s.build().unwrap();
    let mode = model.mode_at(0, &[q, v]);
    let mut sim = Simulation::new(model, mode, &[q, v], opts(t_max)).unwrap();
    let o = sim.run(&mut ());
    (o, sim)
}

#[test]
fn the_reference_stance_has_the_specs_numbers() {
    let m = model_of(&stance(&[]));
    assert!((m.omega0 - 3.1774).abs() < 1e-4, "{}", m.omega0);
    assert!((m.q_s() - 0.28635).abs() < 1e-12);
    assert!((m.omega0 * m.q_s() - 0.9098).abs() < 1e-4);
    assert!((m.least_speed_action(V0) - 1.198).abs() < 1e-3);
    // The modes follow the state.
    assert_eq!(m.mode_of(&[0.0, 1.0]), DS);
    assert_eq!(m.mode_of(&[0.25, 0.0]), SS_FRONT);
    assert_eq!(m.mode_of(&[-0.25, 0.0]), SS_REAR);
}

/// AC-ST-1 (fig. 7.3): inside the ellipse the energy stays to 1e-10 for 50 periods and the
/// motion is the closed form; outside it the stance ends within half a period.
#[test]
fn inside_the_ellipse_energy_is_kept_and_outside_it_falls_within_half_a_period() {
    let s = stance(&[]);
    let m = model_of(&s);
    let period = 2.0 * std::f64::consts::PI / m.omega0;
    for (q, v) in [
        (0.0, 0.5),
        (0.1, -0.6),
        (-0.2, 0.3),
        (0.27, 0.0),
        (0.0, 0.9),
    ] {
        assert!(m.in_basin(q, v, 1.0));
        let (o, sim) = run(&s, q, v, 50.0 * period);
        assert_eq!(o.code(), "time-up", "({q}, {v}): {o}");
        let e0 = Invariants::energy(&m, 0, &[q, v]);
        let e1 = Invariants::energy(&m, 0, sim.state());
        assert!((e1 - e0).abs() < 1e-10, "({q}, {v}): {e0} -> {e1}");
        // 50 whole periods: back where it started.
        assert!((sim.state()[0] - q).abs() < 1e-8 && (sim.state()[1] - v).abs() < 1e-8);
    }
    for (q, v) in [
        (0.0, 0.95),
        (0.2, 0.7),
        (-0.28, -0.2),
        (0.0, -2.0),
        (0.3, 0.0),
    ] {
        assert!(!m.in_basin(q, v, 1.0));
        let (o, _) = run(&s, q, v, 10.0);
        let Outcome::Terminated { t, termination } = &o else {
            panic!("({q}, {v}): {o}");
        };
        assert_eq!(termination.reason, "left the support region");
        assert!(*t <= 0.5 * period + 1e-9, "({q}, {v}) fell at {t}");
    }
}

/// AC-ST-1: a 41 × 41 basin grid of `moit basin`'s planner matches the ellipse
/// `q² + (q̇/ω0)² < q_s²` at every cell centre it does not pass through.
#[test]
fn the_basin_grid_is_the_ellipse() {
    let mut s = stance(&[]);
    s.sim.t_max = 1.1; // half a period is enough to fall
    let m = model_of(&s);
    let (qs, vs) = (m.q_s(), m.omega0 * m.q_s());
    let axis = |i: usize, name: &str, r: f64| Axis {
        target: Target::State(i, name.into()),
        start: -1.2 * r,
        stop: 1.2 * r,
        count: 41,
    };
    let plan = BasinPlan::new(
        s,
        axis(0, "q", qs),
        axis(1, "q_dot", vs),
        MetricsOptions::default(),
    )
    .unwrap();
    let (mut inside, mut outside) = (0, 0);
    for i in 0..plan.len() {
        let c = plan.cell(i);
        let r = ((c.x / qs).powi(2) + (c.y / vs).powi(2)).sqrt();
        if (r - 1.0).abs() < 1e-6 {
            continue;
        }
        let stands = c.metrics.outcome == "time-up";
        assert_eq!(
            stands,
            r < 1.0,
            "cell ({}, {}): r = {r}, {}",
            c.x,
            c.y,
            c.metrics.outcome
        );
        if stands {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    assert!(inside > 800 && outside > 500, "{inside} {outside}");
}

/// AC-ST-2 (fig. 7.4 "Topological Conjugacy"): feet and foot scaled by λ give the portrait
/// scaled by λ: the run from `(λ q, λ q̇)` is λ times the run from `(q, q̇)`.
#[test]
fn scaling_the_feet_scales_the_portrait() {
    let base = stance(&[]);
    let m = model_of(&base);
    for lambda in [0.5, 2.0] {
        let scaled = stance(&[
            &format!("d={}", lambda * 0.4727),
            &format!("foot={}", lambda * 0.05),
        ]);
        let ms = model_of(&scaled);
        assert!((ms.q_s() - lambda * m.q_s()).abs() < 1e-12);
        let (q0, v0) = (0.05, 0.7);
        let mut worst: f64 = 0.0;
        for k in 1..=20 {
            let t = 0.37 * k as f64;
            let (_, a) = run(&base, q0, v0, t);
            let (_, b) = run(&scaled, lambda * q0, lambda * v0, t);
            for i in 0..2 {
                worst = worst.max((b.state()[i] - lambda * a.state()[i]).abs());
            }
        }
        assert!(worst < 1e-9, "lambda {lambda}: {worst}");
        // The basin semi-axes scale by λ: just inside stands, just outside falls.
        let edge = lambda * m.omega0 * m.q_s();
        assert_eq!(
            run(&scaled, 0.0, edge * (1.0 - 1e-6), 3.0).0.code(),
            "time-up"
        );
        assert_eq!(run(&scaled, 0.0, edge * (1.0 + 1e-6), 3.0).0.code(), "fall");
    }
    // Scaling d alone scales q_s to λd/2 + l_f, not λ q_s.
    let d_only = model_of(&stance(&["d=0.9454"]));
    assert!((d_only.q_s() - (0.4727 + 0.05)).abs() < 1e-12);
}

/// AC-ST-4 (fig. 7.8 "fails"): from the walker's heel strike `(0, v0)` with no action the
/// stance ends at `asin(ω0 q_s / v0) / ω0 = 0.3108 s`.
#[test]
fn without_an_action_the_heel_strike_speed_falls_at_the_closed_form_time() {
    let s = stance(&[]);
    let m = model_of(&s);
    let (o, _) = run(&s, 0.0, V0, 5.0);
    let Outcome::Terminated { t, .. } = o else {
        panic!("{o}");
    };
    let closed = (m.omega0 * m.q_s() / V0).asin() / m.omega0;
    assert!((t - closed).abs() < 1e-6, "{t} vs {closed}");
    assert!((closed - 0.3108).abs() < 1e-4);
}

/// A different single-support stiffness keeps the force continuous at ±q_ds (fig. 7.2's
/// change of slope) and the energy conserved.
#[test]
fn single_support_of_another_stiffness_keeps_force_and_energy_continuous() {
    let s = stance(&["omega_ss=2.0"]);
    let m = model_of(&s);
    let q_ds = m.q_ds();
    let below = m.acceleration(q_ds - 1e-12);
    let above = m.acceleration(q_ds + 1e-12);
    assert!((below - above).abs() < 1e-9, "{below} {above}");
    let (o, sim) = run(&s, 0.0, 0.85, 20.0);
    assert_eq!(o.code(), "time-up", "{o}");
    let e = |x: &[f64]| Invariants::energy(&m, 0, x);
    assert!((e(sim.state()) - e(&[0.0, 0.85])).abs() < 1e-9);
}

/// Bad parameters name the field and the range.
#[test]
fn bad_stance_parameters_are_refused_with_the_field_and_range() {
    let mut p = ModelKind::Stance.default_params();
    for (key, value) in [("h", 0.0), ("d", -0.1), ("foot", -0.01)] {
        let e = p.set(key, value).unwrap_err().to_string();
        assert!(
            e.contains(&format!("params.{key}")) && e.contains("allowed"),
            "{e}"
        );
    }
    p.set_text("region=geometric").unwrap();
    p.set("h", 1.2).unwrap();
    let e = ModelKind::Stance.build(&p).err().unwrap().to_string();
    assert!(e.contains("params.h") && e.contains("leg"), "{e}");
    let e = p.set_text("region=round").unwrap_err().to_string();
    assert!(e.contains("proportional") && e.contains("geometric"), "{e}");
    // A start outside the support region ends at once, never a hang.
    let s = stance(&[]);
    let (o, _) = run(&s, 0.5, 0.0, 5.0);
    assert_eq!(o.code(), "fall");
}
