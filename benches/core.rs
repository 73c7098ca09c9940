//! Core benchmarks (criterion): RHS evaluation, 1 s of mass-spring at rtol 1e-8, one
//! rimless-wheel step with its event, Dopri5 vs Dop853 at tight tolerances, and a crowd
//! of 1,000 wheels stepped for one 60 Hz frame with RK4, and 0.1 s of every model in the
//! registry.
//!
//! `cargo bench --bench core` runs them; docs/performance.md quotes them.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use moit::HybridSystem;
use moit::integrate::Method;
use moit::models::{BouncingBall, Duffing, MassSpring, RimlessWheel};
use moit::sim::{SimOptions, Simulation};

fn wheel() -> RimlessWheel {
    RimlessWheel {
        alpha: std::f64::consts::PI / 8.0,
        slope: 0.08,
        l: 1.0,
        g: 9.81,
        eps: 0.0,
    }
}

fn rhs(c: &mut Criterion) {
    let mut g = c.benchmark_group("rhs");
    let mut dx = [0.0; 3];
    let spring = MassSpring { m: 1.0, k: 1.0 };
    g.bench_function("mass-spring", |b| {
        b.iter(|| spring.flow(0, 0.0, black_box(&[0.3, 0.1]), &[0.0], &mut dx[..2]))
    });
    let duffing = Duffing {
        alpha: 1.0,
        beta: 1.0,
        delta: 0.0,
    };
    g.bench_function("duffing", |b| {
        b.iter(|| duffing.flow(0, 0.0, black_box(&[0.3, 0.1]), &[0.0], &mut dx[..2]))
    });
    let w = wheel();
    g.bench_function("rimless-wheel", |b| {
        b.iter(|| w.flow(0, 0.0, black_box(&[0.1, 1.0, 0.0]), &[], &mut dx))
    });
    let boxed: Box<dyn moit::Model> = Box::new(wheel());
    g.bench_function("rimless-wheel (dyn Model)", |b| {
        b.iter(|| boxed.flow(0, 0.0, black_box(&[0.1, 1.0, 0.0]), &[], &mut dx))
    });
    g.finish();
}

fn integrate(c: &mut Criterion) {
    let mut g = c.benchmark_group("integrate");
    let spring = MassSpring { m: 1.0, k: 1.0 };
    for (name, method) in [
        (
            "mass-spring 1 s dopri5 rtol 1e-8",
            Method::Dopri5 {
                rtol: 1e-8,
                atol: 1e-8,
                h_max: 1.0,
            },
        ),
        (
            "mass-spring 1 s dop853 rtol 1e-8",
            Method::Dop853 {
                rtol: 1e-8,
                atol: 1e-8,
                h_max: 1.0,
            },
        ),
        ("mass-spring 1 s rk4 dt 1e-3", Method::rk4(1e-3)),
    ] {
        let opts = SimOptions::with_method(method);
        let mut sim = Simulation::new(&spring, 0, &[1.0, 0.0], opts).unwrap();
        sim.run_until(1.0, &mut ());
        eprintln!(
            "{name}: {} steps, {} rhs evaluations",
            sim.steps(),
            sim.rhs_evals()
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&spring, 0, black_box(&[1.0, 0.0]), opts).unwrap();
                sim.run_until(1.0, &mut ());
                black_box(sim.state()[0])
            })
        });
    }
    // Tight tolerances: the case for the 8th-order method (same accuracy, fewer steps).
    let duffing = Duffing {
        alpha: 1.0,
        beta: 1.0,
        delta: 0.0,
    };
    for (name, method) in [
        (
            "duffing 10 s dopri5 rtol 1e-12",
            Method::Dopri5 {
                rtol: 1e-12,
                atol: 1e-12,
                h_max: 1.0,
            },
        ),
        (
            "duffing 10 s dop853 rtol 1e-12",
            Method::Dop853 {
                rtol: 1e-12,
                atol: 1e-12,
                h_max: 1.0,
            },
        ),
    ] {
        let opts = SimOptions::with_method(method);
        let mut sim = Simulation::new(&duffing, 0, &[1.0, 0.0], opts).unwrap();
        sim.run_until(10.0, &mut ());
        let e = (moit::Invariants::energy(&duffing, 0, sim.state()) - 0.75).abs();
        eprintln!(
            "{name}: {} steps, {} rhs evaluations, energy error {e:.1e}",
            sim.steps(),
            sim.rhs_evals()
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&duffing, 0, black_box(&[1.0, 0.0]), opts).unwrap();
                sim.run_until(10.0, &mut ());
                black_box(sim.state()[0])
            })
        });
    }
    g.finish();
}

fn events(c: &mut Criterion) {
    let mut g = c.benchmark_group("events");
    let w = wheel();
    let x0 = w.post_strike_state(w.steady_speed().unwrap());
    let opts = SimOptions::with_method(Method::dopri5(1e-10));
    g.bench_function("rimless-wheel one step (to its strike) dopri5 1e-10", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&w, 0, black_box(&x0), opts).unwrap();
            black_box(sim.run_to_event(10.0, &mut (), |_, g| g == 0).unwrap())
        })
    });
    let ball = BouncingBall {
        g: 9.81,
        restitution: 0.8,
    };
    let mut opts = SimOptions::with_method(Method::dopri5(1e-10));
    opts.t_max = 100.0;
    g.bench_function("bouncing-ball drop from 5 m to rest (Zeno)", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&ball, 0, black_box(&[5.0, 0.0]), opts).unwrap();
            black_box(sim.run(&mut ()))
        })
    });
    g.finish();
}

fn crowd(c: &mut Criterion) {
    // A game's frame: 1,000 wheels, each advanced 1/60 s with RK4 at dt = 1/600 s.
    let w = wheel();
    let opts = SimOptions::with_method(Method::rk4(1.0 / 600.0));
    let speeds: Vec<f64> = (0..1000).map(|i| 1.0 + 0.001 * i as f64).collect();
    let mut sims: Vec<_> = speeds
        .iter()
        .map(|&s| Simulation::new(&w, 0, &w.post_strike_state(s), opts).unwrap())
        .collect();
    let mut frame = 0u64;
    c.bench_function("crowd: 1000 rimless wheels, one 60 Hz frame, rk4", |b| {
        b.iter(|| {
            frame += 1;
            let t = frame as f64 / 60.0;
            for sim in sims.iter_mut() {
                sim.run_until(t, &mut ());
            }
            black_box(sims[0].state()[0])
        })
    });
}

fn cpg_and_actions(c: &mut Criterion) {
    use moit::actions::{Action, conjugacy_error};
    use moit::cpg::Matsuoka;
    use moit::models::{BallCpg, MassSpring};
    let mut g = c.benchmark_group("cpg");
    let osc = Matsuoka::default();
    let mut dx = [0.0; 4];
    g.bench_function("matsuoka rhs", |b| {
        b.iter(|| osc.flow(0, 0.0, black_box(&[0.3, 0.1, -0.2, 0.05]), &[0.1], &mut dx))
    });
    let opts = SimOptions::with_method(Method::rk4(1e-3));
    g.bench_function("matsuoka 1000 rk4 steps (1 s)", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&osc, 0, black_box(&osc.start_state()), opts).unwrap();
            sim.run_until(1.0, &mut ());
            black_box(sim.state()[0])
        })
    });
    // One bounce cycle of the CPG-coupled ball (thesis 3.4 parameters), after settling.
    let scenario = moit::scenario::Scenario::builtin("ball-cpg").unwrap();
    let model = BallCpg::from_params(&scenario.params);
    let mut sim = Simulation::new(&model, 0, &scenario.initial, scenario.sim).unwrap();
    sim.run_until(60.0, &mut ());
    let settled = sim.state().to_vec();
    let opts = SimOptions::with_method(Method::dopri5(1e-10));
    g.bench_function("ball+cpg one bounce cycle dopri5 1e-10", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(&model, 0, black_box(&settled), opts).unwrap();
            black_box(sim.run_to_event(10.0, &mut (), |_, _| true).ok())
        })
    });
    let spring = MassSpring { m: 1.0, k: 1.0 };
    let a = Action::time_scaling(1, 1.5);
    let opts = SimOptions::with_method(Method::dopri5(1e-10));
    g.bench_function("conjugacy check, 1 s of mass-spring, 100 samples", |b| {
        b.iter(|| black_box(conjugacy_error(&spring, &a, 0, &[1.0, 0.0], 1.0, 0.01, opts).unwrap()))
    });
    g.finish();
}

/// Every model of the registry, from its first built-in scenario (or its defaults): 0.1 s
/// of simulated time with the scenario's own integrator. A new model is benchmarked here
/// with no edit.
fn registry(c: &mut Criterion) {
    let mut g = c.benchmark_group("registry: 0.1 s of each model");
    for &kind in moit::ModelKind::ALL {
        let scenario = kind
            .info()
            .scenarios
            .first()
            .and_then(|(name, _)| moit::scenario::Scenario::builtin(name).ok())
            .unwrap_or_else(|| moit::scenario::Scenario::for_model(kind));
        let Ok(model) = scenario.build() else {
            continue;
        };
        g.bench_function(kind.name(), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(
                    model.as_ref(),
                    scenario.initial_mode,
                    black_box(&scenario.initial),
                    scenario.sim,
                )
                .unwrap();
                sim.run_until(0.1, &mut ());
                black_box(sim.state()[0])
            })
        });
    }
    g.finish();
}

/// The motion graph of the simplest walker's post-strike map on a 200 x 200 grid: the
/// build (Hsu's unravelling, merging and labelling, edges) from the 40,000 cells' images,
/// and one cell's image beside one `moit basin` cell at the same point.
fn cellmap(c: &mut Criterion) {
    use moit::basin_plan::{Axis, BasinPlan, Target};
    use moit::cellmap::{self, CellMap, CellMapOptions};
    use moit::graph_plan::{GraphAxis, GraphPlan, MapKind};
    use moit::metrics::MetricsOptions;
    use moit::scenario::Scenario;

    let walker = Scenario::builtin("simplest-walker").unwrap();
    let axes = [
        GraphAxis::new("theta", 0.17, 0.23, 200),
        GraphAxis::new("theta_dot", -0.23, -0.17, 200),
    ];
    let plan = GraphPlan::new(walker.clone(), &axes, MapKind::Section).unwrap();
    let options = CellMapOptions::default();
    let grid = plan.grid().clone();
    let images: Vec<u32> = (0..grid.len())
        .flat_map(|k| cellmap::evaluate(&plan, &grid, &options, k))
        .collect();
    let mut g = c.benchmark_group("cellmap");
    g.sample_size(10);
    g.bench_function("build 200x200 simplest-walker", |b| {
        b.iter(|| {
            black_box(
                CellMap::build(&plan, grid.clone(), &options, &images)
                    .nodes
                    .len(),
            )
        })
    });
    let cell = grid.cell_of(&[0.195, -0.205]).unwrap();
    g.bench_function("image of one cell", |b| {
        b.iter(|| black_box(cellmap::evaluate(&plan, &grid, &options, cell)))
    });
    let axis = |i: usize, key: &str, lo: f64, hi: f64| Axis {
        target: Target::State(i, key.into()),
        start: lo,
        stop: hi,
        count: 200,
    };
    let basin = BasinPlan::new(
        walker,
        axis(0, "theta", 0.17, 0.23),
        axis(2, "theta_dot", -0.23, -0.17),
        MetricsOptions::default(),
    )
    .unwrap();
    g.bench_function("basin cell at the same point", |b| {
        b.iter(|| black_box(basin.cell(cell)))
    });
    g.finish();
}

criterion_group!(
    benches,
    cellmap,
    rhs,
    integrate,
    events,
    crowd,
    cpg_and_actions,
    registry
);
criterion_main!(benches);
