//! Walker benchmarks (criterion, issue 4): the kneed walker's flow; one passive kneed-walker step (from the fixed
//! point just after heel strike to the next heel strike) with Dopri5, Dop853 and Vern7 at
//! rtol 1e-8 and 1e-10; the fixed point and its Floquet multipliers by Newton from a nearby
//! guess; 1,000 kneed walkers advanced by one 60 Hz frame with `game::Character` on RK4.
//!
//! Targets (2-core machine class): a step in 10 µs or less at rtol 1e-8, the fixed point
//! in 5 ms or less, 1,000 walkers per frame in 8 ms or less on one core.
//!
//! `cargo bench --bench walkers` runs them; docs/performance.md quotes them.

use std::borrow::Cow;
use std::cell::Cell;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use moit::analysis::{NewtonOptions, PoincareMap, Section};
use moit::game::Character;
use moit::hybrid::{FlowConstants, GuardSpec, HybridSystem, Jump, Mode, Termination};
use moit::integrate::Method;
use moit::models::{KneedWalker, ModelKind};
use moit::scenario::Scenario;
use moit::sim::{SimOptions, Simulation};

const LOCKED: Mode = KneedWalker::KNEE_LOCKED;
const HEEL: usize = KneedWalker::HEEL_STRIKE;

/// The state just after heel strike on the passive gait.
fn start(w: &KneedWalker) -> [f64; 8] {
    let c = KneedWalker::PASSIVE_FIXED_POINT;
    w.post_heel_strike_state(c[0], c[3], c[4])
}

fn step_methods() -> [(&'static str, Method); 6] {
    [
        ("dopri5 rtol 1e-8", Method::dopri5(1e-8)),
        ("dopri5 rtol 1e-10", Method::dopri5(1e-10)),
        ("dop853 rtol 1e-8", Method::dop853(1e-8)),
        ("dop853 rtol 1e-10", Method::dop853(1e-10)),
        ("vern7 rtol 1e-8", Method::vern7(1e-8)),
        ("vern7 rtol 1e-10", Method::vern7(1e-10)),
    ]
}

/// One step from `x0`: the state just after the next heel strike and its time.
fn step_once<'a>(
    w: &'a KneedWalker,
    x0: &[f64],
    opts: SimOptions,
) -> (Simulation<&'a KneedWalker>, f64) {
    let mut sim = Simulation::new(w, KneedWalker::KNEE_FREE, x0, opts).unwrap();
    let t = sim
        .run_to_event(10.0, &mut (), KneedWalker::is_heel_strike)
        .unwrap();
    (sim, t)
}

/// The settings are the library's (`Method::dopri5(rtol)` / `dop853(rtol)`: `atol = rtol`,
/// `h_max = 0.05 s`; default guard sampling). `h_max` never binds for Dopri5 (its largest
/// step here is about 0.022 s at 1e-8); it caps four knee-locked steps of Dop853 at 1e-8.
/// Each step's error is printed against a Dop853 rtol 1e-13 reference step.
fn one_step(c: &mut Criterion) {
    let w = KneedWalker::default();
    let x0 = start(&w);
    let (reference, t_ref) = step_once(&w, &x0, SimOptions::with_method(Method::dop853(1e-13)));
    let mut g = c.benchmark_group("kneed-walker step");
    for (name, method) in step_methods() {
        let opts = SimOptions::with_method(method);
        let (sim, t) = step_once(&w, &x0, opts);
        let err = (0..6)
            .map(|i| (sim.state()[i] - KneedWalker::PASSIVE_FIXED_POINT[i]).abs())
            .fold(0.0, f64::max);
        let err_ref = (0..6)
            .map(|i| (sim.state()[i] - reference.state()[i]).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "kneed-walker step {name}: {} steps, {} rhs evaluations, {} events, period {t:.9} s, \
             |P(y*) - y*| {err:.1e}; against the rtol 1e-13 step: state {err_ref:.1e}, \
             period {:.1e} s",
            sim.steps(),
            sim.rhs_evals(),
            sim.events(),
            (t - t_ref).abs(),
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim =
                    Simulation::new(&w, KneedWalker::KNEE_FREE, black_box(&x0), opts).unwrap();
                black_box(
                    sim.run_to_event(10.0, &mut (), KneedWalker::is_heel_strike)
                        .unwrap(),
                )
            })
        });
    }
    // A step inside a walk: one simulation walks on from step to step, so the step size
    // carries over from the previous step (as in every walk, sweep and game) instead of
    // starting from Hairer's initial estimate. The gait is the fixed point, so every
    // step is the same step; the walk restarts at t = 0 every ~180 steps (100 s), because
    // the event time's rounding tolerance (4 ulp of `t`) grows with `t` (one fresh start
    // in 180 moves the mean by under 1%).
    // The same step with other guard sampling than the default (at most 2 interior
    // samples a step, at least 1/60 s apart: 1 in the ~0.03 s knee-free steps, 2 in the
    // 0.05 s knee-locked ones): 2 in every step (`guard_spacing` 0, the default before
    // the spacing), and none (the guards' signs at each step's end only, so a guard that
    // crosses and comes back within one step may be missed).
    let walks = [
        ("dop853 rtol 1e-8", Method::dop853(1e-8), None),
        ("vern7 rtol 1e-8", Method::vern7(1e-8), None),
        ("vern7 rtol 1e-8", Method::vern7(1e-8), Some((2, 0.0))),
        ("vern7 rtol 1e-8", Method::vern7(1e-8), Some((0, 0.0))),
    ];
    for (name, method, sampling) in walks {
        let mut opts = SimOptions::with_method(method);
        let name = match sampling {
            None => name.to_string(),
            Some((samples, spacing)) => {
                opts.guard_samples = samples;
                opts.guard_spacing = spacing;
                format!("{name}, guard samples {samples} every step")
            }
        };
        let walk = || Simulation::new(&w, KneedWalker::KNEE_FREE, &x0, opts).unwrap();
        let (mut sim, mut t) = (walk(), 0.0);
        let n = 100;
        for _ in 0..n {
            t = sim
                .run_to_event(t + 10.0, &mut (), KneedWalker::is_heel_strike)
                .unwrap();
        }
        eprintln!(
            "kneed-walker step {name}, inside a walk: {:.2} steps, {:.1} rhs evaluations a step",
            sim.steps() as f64 / n as f64,
            sim.rhs_evals() as f64 / n as f64
        );
        g.bench_function(format!("{name}, inside a walk"), |b| {
            b.iter(|| {
                if t > 100.0 {
                    (sim, t) = (walk(), 0.0);
                }
                t = sim
                    .run_to_event(t + 10.0, &mut (), KneedWalker::is_heel_strike)
                    .unwrap();
                black_box(t)
            })
        });
    }
    g.finish();
}

/// The kneed walker's flow with its step's constants (`flow_prepared`), knee free and
/// knee locked, on independent inputs; and knee free with each input the last output
/// (a chain, as the stages of a Runge–Kutta step are): the flow's latency, which is what
/// bounds a step.
fn flow(c: &mut Criterion) {
    let w = KneedWalker::default();
    let x0 = start(&w);
    let mut g = c.benchmark_group("kneed-walker flow");
    for (name, mode) in [
        ("knee free", KneedWalker::KNEE_FREE),
        ("knee locked", KneedWalker::KNEE_LOCKED),
    ] {
        let k = w.flow_constants(mode);
        let mut dx = [0.0; 8];
        g.bench_function(name, |b| {
            b.iter(|| {
                w.flow_prepared(mode, &k, 0.0, black_box(&x0), &[0.0; 3], &mut dx);
                black_box(dx[3])
            })
        });
    }
    let mode = KneedWalker::KNEE_FREE;
    let k = w.flow_constants(mode);
    let (mut x, mut dx) = (x0, [0.0; 8]);
    g.bench_function("knee free, chained", |b| {
        b.iter(|| {
            w.flow_prepared(mode, &k, 0.0, &x, &[0.0; 3], &mut dx);
            // The next input depends on this output (a stage-sized nudge that stays put).
            for i in 0..8 {
                x[i] = x0[i] + 1e-9 * dx[i];
            }
        })
    });
    g.finish();
}

/// The kneed walker, counting completed steps (heel-strike resets), so the bench can say
/// how many evaluations of the step map Newton needs.
struct Counting<'a> {
    inner: &'a KneedWalker,
    heel_strikes: Cell<usize>,
}

impl HybridSystem for Counting<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn input_dim(&self) -> usize {
        self.inner.input_dim()
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        self.inner.state_name(i)
    }
    fn mode_count(&self) -> usize {
        self.inner.mode_count()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.inner.flow(mode, t, x, u, dx)
    }
    fn flow_constants(&self, mode: Mode) -> FlowConstants {
        self.inner.flow_constants(mode)
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        self.inner.flow_prepared(mode, k, t, x, u, dx)
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        self.inner.guards(mode)
    }
    fn guard(&self, mode: Mode, index: usize, t: f64, x: &[f64], u: &[f64]) -> f64 {
        self.inner.guard(mode, index, t, x, u)
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        if KneedWalker::is_heel_strike(mode, index) {
            self.heel_strikes.set(self.heel_strikes.get() + 1);
        }
        self.inner.reset(mode, index, t, x, u, xp)
    }
    fn check(&self, mode: Mode, t: f64, x: &[f64], u: &[f64]) -> Option<Termination> {
        self.inner.check(mode, t, x, u)
    }
}

/// The walker's step map (heel strike to heel strike) over its six angles and rates.
fn step_map<S: HybridSystem>(walker: S, base: &[f64], opts: SimOptions) -> PoincareMap<S> {
    let section = Section::Event {
        mode: LOCKED,
        guard: HEEL,
    };
    let free = [0, 1, 2, 3, 4, 5];
    PoincareMap::new(walker, section, KneedWalker::KNEE_FREE, base, &free, opts).unwrap()
}

fn fixed_point(c: &mut Criterion) {
    let w = KneedWalker::default();
    let fp = KneedWalker::PASSIVE_FIXED_POINT;
    // A nearby guess: the stance angle (feet kept on the slope) and both rates off by ~1%.
    let guess = {
        let x = w.post_heel_strike_state(fp[0] + 2e-3, fp[3] - 1e-2, fp[4] + 1e-3);
        x[..6].to_vec()
    };
    let mut g = c.benchmark_group("kneed-walker fixed point");
    g.sample_size(20);
    for (name, method) in [
        (
            "newton + multipliers dopri5 rtol 1e-10",
            Method::dopri5(1e-10),
        ),
        (
            "newton + multipliers dop853 rtol 1e-10",
            Method::dop853(1e-10),
        ),
    ] {
        let opts = SimOptions::with_method(method);
        let base = start(&w);
        let counting = Counting {
            inner: &w,
            heel_strikes: Cell::new(0),
        };
        let map = step_map(&counting, &base, opts);
        let r = map.fixed_point(&guess, &NewtonOptions::default()).unwrap();
        let m = &r.multipliers;
        eprintln!(
            "kneed-walker fixed point {name}: {} Newton iterations, {} map evaluations, \
             residual {:.1e}, period {:.9} s, multipliers {:.5} ± {:.5}i, {:.5}",
            r.iterations,
            counting.heel_strikes.get(),
            r.residual,
            r.period,
            m[0].0,
            m[0].1.abs(),
            m[2].0
        );
        let map = step_map(&w, &base, opts);
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    map.fixed_point(black_box(&guess), &NewtonOptions::default())
                        .unwrap(),
                )
            })
        });
    }
    g.finish();
}

/// The entrained walker if the registry has it (its built-in scenario, else the
/// model's defaults), else the passive one.
fn crowd_scenario() -> (&'static str, Scenario) {
    const CPG: &str = "kneed-walker-cpg";
    if let Ok(s) = Scenario::builtin(CPG) {
        return (CPG, s);
    }
    match ModelKind::ALL.iter().find(|k| k.name() == CPG) {
        Some(&kind) => (kind.name(), Scenario::for_model(kind)),
        None => ("kneed-walker", Scenario::builtin("kneed-walker").unwrap()),
    }
}

/// Walker `i` of `n`: passive walkers get slopes spread over [0.045, 0.056] rad (all in
/// the stable range), entrained ones their default start with the stance rate spread.
fn walker(i: usize, n: usize, substep: f64) -> Character {
    let (name, mut s) = crowd_scenario();
    if name == "kneed-walker" {
        let slope = 0.045 + 0.011 * i as f64 / n.max(2).saturating_sub(1) as f64;
        s.set(&format!("slope={slope}")).unwrap();
        // The start follows the slope (the gait's fixed point, swing leg on this slope).
        let w = KneedWalker::from_params(&s.params);
        s.initial = w.default_initial().1;
    } else {
        // Entrained walkers: their default start with the stance rate spread by ±0.5%.
        s.initial[3] *= 1.0 + 0.005 * (2.0 * i as f64 / n.max(2).saturating_sub(1) as f64 - 1.0);
    }
    Character::new(&s, substep).unwrap()
}

/// Distance walked (m, `x_foot`) by walkers `0..n` of a spread of `n` in `seconds` on
/// this substep, `None` if one fell or stopped stepping (fewer than one step, two events,
/// per 0.8 s).
fn distances(substep: f64, seconds: f64, n: usize) -> Option<Vec<f64>> {
    (0..n)
        .map(|i| {
            let mut c = walker(i, n, substep);
            let frames = (seconds * 60.0).round() as usize;
            for _ in 0..frames {
                if c.step(1.0 / 60.0).is_some() {
                    return None;
                }
            }
            let sim = c.simulation();
            (sim.events() as f64 >= 2.0 * seconds / 0.8).then(|| sim.state()[6])
        })
        .collect()
}

fn crowd(c: &mut Criterion) {
    let (name, _) = crowd_scenario();
    // Keeping the gait: no fall over 10 s and each walker's distance within 1% of the
    // one on a 1/4000 s substep.
    let n_check = 12;
    let reference = distances(1.0 / 4000.0, 10.0, n_check).expect("walks at 1/4000 s");
    let mut coarsest = None;
    for per_second in [1000.0, 600.0, 480.0, 240.0, 120.0, 60.0] {
        let h = 1.0 / per_second;
        let verdict = match distances(h, 10.0, n_check) {
            None => "falls".to_string(),
            Some(d) => {
                let dev = d
                    .iter()
                    .zip(&reference)
                    .map(|(a, b)| (a - b).abs() / b)
                    .fold(0.0, f64::max);
                if dev < 0.01 {
                    coarsest = Some(per_second);
                }
                let mean = d.iter().sum::<f64>() / d.len() as f64;
                format!(
                    "walks {mean:.3} m on average, each within {:.3}% of its 1/4000 s distance",
                    100.0 * dev
                )
            }
        };
        eprintln!("{name}: substep 1/{per_second} s over 10 s: {verdict}");
    }
    eprintln!(
        "{name}: coarsest substep keeping the gait (1%): {}; the crowd bench uses 1/1000 s",
        coarsest.map_or("none".into(), |p| format!("1/{p} s"))
    );
    let substep = 1.0 / 1000.0;
    let n = 1000;
    let mut walkers: Vec<Character> = (0..n).map(|i| walker(i, n, substep)).collect();
    let mut g = c.benchmark_group("crowd");
    g.bench_function(
        format!("1000 {name} walkers, one 60 Hz frame, rk4 1/1000 s"),
        |b| {
            b.iter(|| {
                for w in walkers.iter_mut() {
                    w.step(1.0 / 60.0);
                }
                black_box(walkers[0].time())
            })
        },
    );
    // The same frame with each walker's 3-D pose (thesis 8.2.2: turning at 0.5 rad/s,
    // its joints for a skeleton) refilled into one reusable buffer, as a game draws it.
    let mut turning: Vec<Character> = (0..n)
        .map(|i| {
            let mut w = walker(i, n, substep);
            w.set_param("turn_rate=0.5").unwrap();
            w
        })
        .collect();
    let mut pose = moit::world::WorldPose::default();
    g.bench_function(
        format!("1000 {name} walkers turning, one 60 Hz frame and world_pose_into"),
        |b| {
            b.iter(|| {
                for w in turning.iter_mut() {
                    w.step(1.0 / 60.0);
                    w.world_pose_into(&mut pose);
                }
                black_box(pose.focus)
            })
        },
    );
    // The same walkers as bare simulations (what `Character` wraps: its fixed substep,
    // its transitions between walking and standing): what the wrapping costs.
    let mut bare: Vec<_> = (0..n)
        .map(|i| {
            let c = walker(i, n, substep);
            let sim = c.simulation();
            let (mode, x, options) = (sim.mode(), sim.state().to_vec(), *sim.options());
            let model = crowd_scenario().1.build().unwrap();
            moit::sim::Simulation::new(model, mode, &x, options).unwrap()
        })
        .collect();
    g.bench_function(
        format!("1000 {name} walkers as bare Simulations, one 60 Hz frame, rk4 1/1000 s"),
        |b| {
            b.iter(|| {
                for s in bare.iter_mut() {
                    let t = s.time() + 1.0 / 60.0;
                    s.run_until(t, &mut ());
                }
                black_box(bare[0].time())
            })
        },
    );
    g.finish();
    let walking = walkers.iter().filter(|w| w.outcome().is_none()).count();
    eprintln!(
        "crowd: {walking} of {n} walkers still walking after {:.1} s of simulated time",
        walkers[0].time()
    );
}

/// The crowd under the speed action (issue 16): each walker's model is the entrained
/// walker wrapped in `Symmetric` with `speed = 1.2` (the potential-shaping torque on
/// every flow evaluation, the CPG transformed by the adjoint), against the plain crowd of
/// the same walkers at `speed = 1` (not wrapped). What a game pays for a live group
/// parameter: the ratio of the two.
fn crowd_acted(c: &mut Criterion) {
    let substep = 1.0 / 1000.0;
    let n = 1000;
    let mut g = c.benchmark_group("crowd, group action");
    for speed in [1.0, 1.2] {
        let mut walkers: Vec<Character> = (0..n)
            .map(|i| {
                let mut w = walker(i, n, substep);
                w.set_param(&format!("speed={speed}")).unwrap();
                w
            })
            .collect();
        g.bench_function(
            format!("1000 walkers at speed {speed}, one 60 Hz frame"),
            |b| {
                b.iter(|| {
                    for w in walkers.iter_mut() {
                        w.step(1.0 / 60.0);
                    }
                    black_box(walkers[0].time())
                })
            },
        );
        let walking = walkers.iter().filter(|w| w.outcome().is_none()).count();
        eprintln!("crowd at speed {speed}: {walking} of {n} still walking");
    }
    g.finish();
}

criterion_group!(benches, flow, one_step, fixed_point, crowd, crowd_acted);
criterion_main!(benches);
