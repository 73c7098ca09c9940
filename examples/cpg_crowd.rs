//! A crowd of entrained walkers for instruction counts: `N` `kneed-walker-cpg` characters
//! (each a `Coupled` walker and CPG, the start's stance rate spread by ±0.5 %, RK4 on a
//! 1/1000 s substep, as the `crowd` bench's) stepped for `FRAMES` 60 Hz frames.
//!
//! ```text
//! cargo build --release --example cpg_crowd
//! valgrind --tool=callgrind target/release/examples/cpg_crowd 100 0
//! valgrind --tool=callgrind target/release/examples/cpg_crowd 100 60
//! ```
//!
//! The second count less the first (the setup) over `N × FRAMES` is the instructions of
//! one walker's frame: docs/performance.md compares it across a change. It prints the
//! summed foot positions, so two builds can be seen to compute the same numbers.

use moit::game::Character;
use moit::scenario::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(100), |s| s.parse())?;
    let frames: usize = args.next().map_or(Ok(60), |s| s.parse())?;
    let mut crowd = Vec::with_capacity(n);
    for i in 0..n {
        let mut s = Scenario::builtin("kneed-walker-cpg")?;
        s.initial[3] *= 1.0 + 0.005 * (2.0 * i as f64 / (n.max(2) - 1) as f64 - 1.0);
        crowd.push(Character::new(&s, 1.0 / 1000.0)?);
    }
    for _ in 0..frames {
        for c in crowd.iter_mut() {
            c.step(1.0 / 60.0);
        }
    }
    let x: f64 = crowd.iter().map(|c| c.simulation().state()[6]).sum();
    let t = crowd.first().map_or(0.0, |c| c.time());
    println!("{n} walkers, {frames} frames: summed x_foot {x:.12} m, t {t:.6} s");
    Ok(())
}
