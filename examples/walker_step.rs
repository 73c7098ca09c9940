//! One passive kneed-walker step (from just after heel strike on the passive gait to the
//! next heel strike), repeated: the harness behind docs/performance.md's instruction counts.
//!
//! ```text
//! cargo build --release --example walker_step
//! target/release/examples/walker_step [dopri5|dop853|vern7] [RTOL] [REPEATS] [fresh|walk] [H_MAX] [GUARD_SAMPLES] [GUARD_SPACING]
//! valgrind --tool=callgrind target/release/examples/walker_step dop853 1e-8 1000
//! ```
//!
//! Prints the mean wall time of a step (the criterion bench `walkers` is the measurement
//! of record), the integrator's step and evaluation counts, and the state after the step.
//! `fresh` (the default) starts a new simulation for every step, as the bench's
//! `kneed-walker step` does; `walk` takes `REPEATS` steps in one simulation (the step size
//! carries over from step to step, as in any walk), as the bench's `…, inside a walk` does.

use std::hint::black_box;

use moit::integrate::Method;
use moit::models::KneedWalker;
use moit::sim::{SimOptions, Simulation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let method = args.next().unwrap_or_else(|| "dop853".into());
    let rtol: f64 = args.next().map_or(Ok(1e-8), |s| s.parse())?;
    let repeats: usize = args.next().map_or(Ok(1000), |s| s.parse())?;
    let walk = match args.next().as_deref() {
        None | Some("fresh") => false,
        Some("walk") => true,
        Some(other) => return Err(format!("mode '{other}': expected fresh or walk").into()),
    };
    let method = match method.as_str() {
        "dopri5" => Method::dopri5(rtol),
        "dop853" => Method::dop853(rtol),
        "vern7" => Method::vern7(rtol),
        other => {
            return Err(format!("method '{other}': expected dopri5, dop853 or vern7").into());
        }
    };
    // An optional largest step (s), for both methods (default: the library's 0.05 s).
    let method = match (method, args.next().map(|s| s.parse::<f64>()).transpose()?) {
        (Method::Dop853 { rtol, atol, .. }, Some(h_max)) => Method::Dop853 { rtol, atol, h_max },
        (Method::Vern7 { rtol, atol, .. }, Some(h_max)) => Method::Vern7 { rtol, atol, h_max },
        (Method::Dopri5 { rtol, atol, .. }, Some(h_max)) => Method::Dopri5 { rtol, atol, h_max },
        (m, _) => m,
    };
    let mut opts = SimOptions::with_method(method);
    // An optional largest number of interior guard samples per step (default: the
    // library's 2) and spacing between samples (s; default 1/60, 0: the largest number in
    // every step).
    if let Some(n) = args.next() {
        opts.guard_samples = n.parse()?;
    }
    if let Some(s) = args.next() {
        opts.guard_spacing = s.parse()?;
    }
    opts.validate()?;
    let w = KneedWalker::default();
    let c = KneedWalker::PASSIVE_FIXED_POINT;
    let x0 = w.post_heel_strike_state(c[0], c[3], c[4]);
    let start = std::time::Instant::now();
    let mut last = None;
    if walk {
        let mut sim = Simulation::new(&w, KneedWalker::KNEE_FREE, black_box(&x0), opts)?;
        let mut t = 0.0;
        for _ in 0..repeats.max(1) {
            let t_next = sim
                .run_to_event(t + 10.0, &mut (), KneedWalker::is_heel_strike)
                .map_err(|o| format!("the step did not end in a heel strike: {o}"))?;
            last = Some((
                t_next - t,
                sim.steps(),
                sim.rhs_evals(),
                sim.state()[..6].to_vec(),
            ));
            t = t_next;
        }
    }
    for _ in 0..if walk { 0 } else { repeats.max(1) } {
        let mut sim = Simulation::new(&w, KneedWalker::KNEE_FREE, black_box(&x0), opts)?;
        let t = sim
            .run_to_event(10.0, &mut (), KneedWalker::is_heel_strike)
            .map_err(|o| format!("the step did not end in a heel strike: {o}"))?;
        last = Some((t, sim.steps(), sim.rhs_evals(), sim.state()[..6].to_vec()));
    }
    let per_step = start.elapsed().as_secs_f64() / repeats.max(1) as f64;
    if let Some((t, steps, rhs, x)) = last {
        let (steps, rhs) = if walk {
            (
                steps as f64 / repeats.max(1) as f64,
                rhs as f64 / repeats.max(1) as f64,
            )
        } else {
            (steps as f64, rhs as f64)
        };
        println!(
            "{method}: {:.2} µs a step; {steps} steps, {rhs} evaluations, period {t:.12} s, \
             state {x:.10?}",
            per_step * 1e6
        );
    }
    Ok(())
}
