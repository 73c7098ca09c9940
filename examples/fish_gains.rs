//! The search that chose the fish's CPG gains `h_i`, `h_o` (docs/fish.md): a grid over
//! both, the one-joint cycle found by Newton at each point, kept where it is stable with an
//! amplitude of 0.2-0.4 rad, ranked by the largest Floquet multiplier.
//!
//! ```text
//! cargo run --release --example fish_gains
//! ```

use moit::models::{Fish, ModelKind};

fn main() {
    let kind = ModelKind::Fish;
    let h_is = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.5];
    let h_os = [8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0];
    let dampings = [0.0];
    println!("damping,h_i,h_o,period,amplitude,multiplier");
    for &d in &dampings {
        for &h_i in &h_is {
            for &h_o in &h_os {
                let mut p = kind.default_params();
                p.set("damping", d).unwrap();
                p.set("h_i", h_i).unwrap();
                p.set("h_o", h_o).unwrap();
                let fish = Fish::from_params(&p).unwrap();
                match fish.joint_cycle() {
                    Ok(c) => println!(
                        "{d},{h_i},{h_o},{:.6},{:.4},{:.4}",
                        c.period, c.amplitude, c.multiplier
                    ),
                    Err(e) => println!("{d},{h_i},{h_o},,,{e}"),
                }
            }
        }
    }
}
