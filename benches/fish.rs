//! The fish crowd (issue 20, thesis 8.4): 1,000 eight-joint fish ([`Swimmer`], RK4 on a
//! fixed substep) advanced by one 60 Hz frame, beside the walker crowd of
//! `benches/walkers.rs`; the same with each fish's world pose refilled, and a school
//! turning under the offset action (the potential-shaping torque on every evaluation).
//!
//! Before timing, the substep is chosen: the distance swum in 10 s on coarser substeps
//! against 1/4000 s (printed), the bench at the coarsest within 1%.
//!
//! `cargo bench --bench fish` runs them; docs/performance.md quotes them.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use moit::scenario::Scenario;
use moit::swimmer::{SwimPose, Swimmer};

/// Fish `i` of `n`: the built-in scenario with the lag spread over ±2% (a school whose
/// members differ).
fn fish(i: usize, n: usize, substep: f64) -> Swimmer {
    let mut s = Scenario::builtin("fish").unwrap();
    let spread = if n < 2 {
        0.0
    } else {
        2.0 * i as f64 / (n - 1) as f64 - 1.0
    };
    s.set(&format!("lag={}", 0.125 * (1.0 + 0.02 * spread)))
        .unwrap();
    Swimmer::new(&s, substep).unwrap()
}

/// Distance swum (m) in `seconds` on `substep`.
fn distance(substep: f64, seconds: f64) -> f64 {
    let mut f = fish(0, 1, substep);
    for _ in 0..(seconds * 60.0).round() as usize {
        f.step(1.0 / 60.0);
    }
    let p = f.position();
    p[0].hypot(p[1])
}

/// The coarsest substep whose 10 s distance is within 1% of the 1/4000 s one.
fn choose_substep() -> f64 {
    let reference = distance(1.0 / 4000.0, 10.0);
    let mut chosen = 1.0 / 1000.0;
    for per_second in [1000.0, 480.0, 240.0, 120.0, 60.0] {
        let d = distance(1.0 / per_second, 10.0);
        let dev = (d - reference).abs() / reference;
        eprintln!(
            "fish: substep 1/{per_second} s: {d:.6} m in 10 s, {:.4}% from 1/4000 s ({reference:.6} m)",
            100.0 * dev
        );
        if dev < 0.01 && d.is_finite() {
            chosen = 1.0 / per_second;
        }
    }
    eprintln!("fish: the crowd bench uses substep {chosen:.6} s");
    chosen
}

fn crowd(c: &mut Criterion) {
    let substep = choose_substep();
    let n = 1000;
    let mut school: Vec<Swimmer> = (0..n).map(|i| fish(i, n, substep)).collect();
    let mut g = c.benchmark_group("crowd");
    g.bench_function("1000 fish, one 60 Hz frame, rk4", |b| {
        b.iter(|| {
            for f in school.iter_mut() {
                f.step(1.0 / 60.0);
            }
            black_box(school[0].time())
        })
    });
    let mut pose = SwimPose::default();
    g.bench_function("1000 fish, one 60 Hz frame and pose_into", |b| {
        b.iter(|| {
            for f in school.iter_mut() {
                f.step(1.0 / 60.0);
                f.pose_into(&mut pose);
            }
            black_box(pose.heading)
        })
    });
    let mut turning: Vec<Swimmer> = (0..n)
        .map(|i| {
            let mut f = fish(i, n, substep);
            f.steer(0.03).unwrap();
            f
        })
        .collect();
    g.bench_function("1000 fish turning (offset 0.03), one 60 Hz frame", |b| {
        b.iter(|| {
            for f in turning.iter_mut() {
                f.step(1.0 / 60.0);
            }
            black_box(turning[0].time())
        })
    });
    g.finish();
    let swimming = school.iter().filter(|f| f.outcome().is_none()).count();
    eprintln!(
        "fish crowd: {swimming} of {n} still swimming after {:.1} s",
        school[0].time()
    );
}

criterion_group!(benches, crowd);
criterion_main!(benches);
