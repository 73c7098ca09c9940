//! Unit tests of event location: guard spacing, the cheap Hermite pass, the lazy dense
//! output.

use std::borrow::Cow;

use super::{EventLog, SimOptions, Simulation, Trace};
use crate::hybrid::{GuardSpec, HybridSystem, Mode};
use crate::integrate::Method;
use crate::models::{BouncingBall, MassSpring};

/// A unit spring (`q = cos t` from `(1, 0)`) with a guard falling through `-depth`
/// (grazing the troughs at `-1`) and one rising through 0.3 (as the integration
/// tests' `SpringWithGuards`, here for the private `cheap_pass` switch).
struct Grazing {
    depth: f64,
}

const GRAZING_GUARDS: [GuardSpec; 2] = [GuardSpec::falling("down"), GuardSpec::rising("up")];

impl HybridSystem for Grazing {
    fn dim(&self) -> usize {
        2
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q", "v"][i].into()
    }
    fn flow(&self, m: Mode, t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        MassSpring { m: 1.0, k: 1.0 }.flow(m, t, x, &[0.0], dx)
    }
    fn guards(&self, _m: Mode) -> &[GuardSpec] {
        &GRAZING_GUARDS
    }
    fn guard(&self, _m: Mode, i: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        if i == 0 {
            x[0] + self.depth
        } else {
            x[0] - 0.3
        }
    }
    // The trait's default reset: the state and the mode stay.
}

/// `guard_spacing` gives a step of length `h` `⌊h / spacing⌋` interior samples, at
/// most `guard_samples`: samples (and the step's ends) at most `spacing` apart wherever
/// `guard_samples` allows it, at most one sample more than that needs, evenly spaced,
/// the last at the step's end; spacing 0 always takes `guard_samples`.
#[test]
fn guard_spacing_gives_each_step_the_samples_it_needs() {
    for (most, spacing) in [(2, 1.0 / 60.0), (8, 0.1), (64, 0.013), (3, 0.0), (0, 0.01)] {
        let opts = SimOptions {
            guard_samples: most,
            guard_spacing: spacing,
            ..SimOptions::default()
        };
        let mut sim = Simulation::new(Grazing { depth: 0.5 }, 0, &[1.0, 0.0], opts).unwrap();
        for h in [1e-4, 0.01, 1.0 / 60.0, 0.03, 0.05, 0.2, 3.0, 0.03, 1e-4] {
            sim.set_step_samples(h);
            let m = sim.step_samples;
            let case = format!("h {h}, spacing {spacing}, at most {most}: {m} samples");
            assert!(m <= most, "{case}");
            if spacing == 0.0 {
                assert_eq!(m, most, "{case}");
            } else {
                let gap = h / (m + 1) as f64;
                assert!(m == most || gap <= spacing, "{case}: gap {gap}");
                // Exactly the documented count: no more samples than the spacing needs
                // (at most one beyond `⌈h / spacing⌉ - 1`).
                assert_eq!(m, ((h / spacing) as usize).min(most), "{case}");
            }
            let theta = &sim.sample_theta[..=m];
            for (s, &th) in theta.iter().enumerate() {
                assert_eq!(th, (s + 1) as f64 / (m + 1) as f64, "{case}");
            }
            assert_eq!(theta[m], 1.0, "{case}");
        }
    }
    // The kneed walker's Vern7 steps at rtol 1e-8 (about 0.03 s knee-free, 0.05 s
    // knee-locked) take one and two samples at the default spacing.
    let mut sim = Simulation::new(
        Grazing { depth: 0.5 },
        0,
        &[1.0, 0.0],
        SimOptions::default(),
    )
    .unwrap();
    sim.set_step_samples(0.03);
    assert_eq!(sim.step_samples, 1);
    sim.set_step_samples(0.05);
    assert_eq!(sim.step_samples, 2);
}

/// The spacing bounds in time how long a guard's excursion past zero can stay
/// unseen: q = cos t spends 2 acos(0.999) = 0.089 s below -0.999 at each trough, and
/// Dop853 at rtol 1e-5 takes steps of about a second. Two samples a step miss
/// troughs, and so do up to 64 samples a step held 0.5 s apart; samples at most
/// 0.04 s apart (up to 64 a step) find all 16 in 100 s, each near its time.
#[test]
fn guard_spacing_bounds_how_long_a_crossing_can_hide() {
    let method = Method::Dop853 {
        rtol: 1e-5,
        atol: 1e-5,
        h_max: 10.0,
    };
    let run = |guard_samples: usize, guard_spacing: f64| {
        let opts = SimOptions {
            guard_samples,
            guard_spacing,
            max_events: 1000,
            ..SimOptions::with_method(method)
        };
        let mut sim = Simulation::new(Grazing { depth: 0.999 }, 0, &[1.0, 0.0], opts).unwrap();
        let mut log = EventLog::default();
        assert!(sim.run_until(100.0, &mut log).is_none());
        let troughs: Vec<f64> = log
            .events
            .iter()
            .filter(|e| e.guard == 0)
            .map(|e| e.t)
            .collect();
        (troughs, sim.steps())
    };
    let (sparse, steps) = run(2, 0.0);
    assert!(
        steps < 200,
        "{steps} steps: not the long steps this test needs"
    );
    assert!(
        sparse.len() < 16,
        "two samples a step found {} troughs",
        sparse.len()
    );
    // The spacing, not the cap, decides: samples 0.5 s apart miss troughs too.
    let (coarse, _) = run(64, 0.5);
    assert!(
        coarse.len() < 16,
        "samples 0.5 s apart found {} troughs",
        coarse.len()
    );
    let (spaced, _) = run(64, 0.04);
    assert_eq!(spaced.len(), 16);
    let first = std::f64::consts::PI - 0.999f64.acos();
    for (k, t) in spaced.iter().enumerate() {
        let want = first + 2.0 * std::f64::consts::PI * k as f64;
        // A shallow crossing (q's slope there is 0.045) after up to 100 s of phase
        // drift at rtol 1e-5: 1e-3 in t and growing (as in tests/integrators.rs).
        assert!((t - want).abs() < 1e-2, "trough {k} at {t}, want {want}");
    }
}

/// Whatever the cheap Hermite pass (Dop853's and Vern7's) lets through unsampled, the
/// dense output's
/// own samples would not have found either: with and without the cheap pass, the
/// same events at the same times (to the bit), from rtol 1e-9 to 1e-2 (steps of up to
/// ~3.4 s on this spring, where the two interpolants differ most), for guards grazing
/// their trough by 0.1% to 20% of its depth, with few and many samples. With a
/// constant factor of 1/16 (no `close_call_factor`) 16 of these 144 runs lose
/// events. The cheap runs must also be cheaper, so the pass is not simply off.
#[test]
fn the_cheap_pass_finds_what_the_dense_output_finds() {
    let mut saved = 0u64;
    let methods = [
        |rtol| Method::Dop853 {
            rtol,
            atol: rtol,
            h_max: 10.0,
        },
        |rtol| Method::Vern7 {
            rtol,
            atol: rtol,
            h_max: 10.0,
        },
    ];
    for method in methods
        .iter()
        .flat_map(|m| [1e-2, 1e-3, 1e-4, 1e-5, 1e-7, 1e-9].map(m))
    {
        for depth in [0.8, 0.9, 0.97, 0.99, 0.995, 0.999] {
            for samples in [1, 2, 3, 8] {
                let opts = SimOptions {
                    guard_samples: samples,
                    t_max: 100.0,
                    max_events: 1000,
                    ..SimOptions::with_method(method)
                };
                let run = |cheap: bool| {
                    let mut sim = Simulation::new(Grazing { depth }, 0, &[1.0, 0.0], opts)
                        .expect("valid options");
                    sim.cheap_pass = cheap;
                    let mut log = EventLog::default();
                    assert!(sim.run_until(100.0, &mut log).is_none());
                    let events: Vec<(u64, usize)> = log
                        .events
                        .iter()
                        .map(|e| (e.t.to_bits(), e.guard))
                        .collect();
                    (events, sim.rhs_evals())
                };
                let ((cheap, n_cheap), (dense, n_dense)) = (run(true), run(false));
                assert!(!dense.is_empty());
                assert_eq!(cheap, dense, "{method}, depth {depth}, {samples} samples");
                assert!(n_cheap <= n_dense);
                saved += n_dense - n_cheap;
            }
        }
    }
    assert!(
        saved > 20_000,
        "the cheap pass saved only {saved} evaluations"
    );
}

/// The dense output is built only when something interpolates it; building it or not
/// must not change a single bit of the trajectory, and a Dop853 step with nothing to
/// interpolate saves exactly its three extra stages.
#[test]
fn lazy_dense_output_changes_cost_not_trajectory() {
    let spring = MassSpring { m: 1.0, k: 4.0 };
    let opts = SimOptions::with_method(Method::dop853(1e-10));
    let mut plain = Simulation::new(&spring, 0, &[1.0, 0.0], opts).unwrap();
    assert!(plain.run_until(3.0, &mut ()).is_none());
    let mut sampled = Simulation::new(&spring, 0, &[1.0, 0.0], opts).unwrap();
    let mut trace = Trace::sampled(&sampled, 0.01);
    assert!(sampled.run_until(3.0, &mut trace).is_none());
    assert_eq!(plain.steps(), sampled.steps());
    let bits = |s: &[f64]| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(plain.state()), bits(sampled.state()));
    assert_eq!(
        sampled.rhs_evals() - plain.rhs_evals(),
        3 * sampled.steps() as u64,
        "three dense-output stages per kept step, and only when sampled"
    );
    // The samples are the exact motion x = cos(2t) to the tolerance.
    for row in &trace.rows {
        assert!(
            (row.x[0] - (2.0 * row.t).cos()).abs() < 1e-8,
            "t = {}",
            row.t
        );
    }
}

/// With guards, events are located on the dense output whatever the observer: a
/// ball dropped from 5 m bounces first at t = sqrt(2 h / g), with or without a
/// sampled trace, to the same bit.
#[test]
fn events_do_not_depend_on_the_observer() {
    let ball = BouncingBall {
        g: 9.81,
        restitution: 0.8,
    };
    let opts = SimOptions::with_method(Method::dop853(1e-10));
    let first_bounce = |sampled: bool| {
        let mut sim = Simulation::new(&ball, 0, &[5.0, 0.0], opts).unwrap();
        let mut trace = Trace::sampled(&sim, 0.05);
        let t = if sampled {
            sim.run_to_event(10.0, &mut trace, |_, _| true)
        } else {
            sim.run_to_event(10.0, &mut (), |_, _| true)
        };
        (t.unwrap(), sim.state().to_vec())
    };
    let (t0, x0) = first_bounce(false);
    let (t1, x1) = first_bounce(true);
    assert!(
        (t0 - (2.0 * 5.0 / 9.81f64).sqrt()).abs() < 1e-12,
        "t = {t0}"
    );
    assert_eq!(t0.to_bits(), t1.to_bits());
    assert_eq!(x0, x1);
}
