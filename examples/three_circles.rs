//! Three game characters walking circles (thesis 8.2.2, turning): the same CPG walker at
//! three turn rates, stepped as a game would (`game::Character`, 60 Hz frames, RK4 on a
//! 1/600 s substep), each placed in the world by its `world_pose_into` with no geometry
//! of the game's own. The circles of their footprints against the closed form
//! `R = s / (2 sin(ω T/2))`, and the friction each turn needs.
//!
//! `cargo run --release --example three_circles` (the test
//! `three_game_characters_walk_circles_of_the_closed_form_radii` in
//! tests/thesis_8_2_2_turning.rs checks the same radii).

use moit::game::Character;
use moit::scenario::Scenario;
use moit::world::WorldPose;
use moit::world::turning::{circle_through, turn_radius};

fn main() -> Result<(), moit::Error> {
    let rates = [0.25, 0.5, 1.0];
    let mut crowd = Vec::new();
    for w in rates {
        let mut s = Scenario::builtin("kneed-walker-cpg")?;
        s.set(&format!("turn_rate={w}"))?;
        crowd.push(Character::new(&s, 1.0 / 600.0)?);
    }
    let mut pose = WorldPose::default();
    for _frame in 0..60 * 60 {
        for c in crowd.iter_mut() {
            c.step(1.0 / 60.0);
            // A game hands pose.joints (position, rotation per bone) to its skeleton.
            c.world_pose_into(&mut pose);
        }
    }
    println!("turn rate  step s    period T   R closed   R measured  needed mu");
    for (c, w) in crowd.iter().zip(rates) {
        // The prints after 20 s, the gait settled.
        let p: Vec<_> = c.footprints().iter().filter(|f| f.t > 20.0).collect();
        let n = p.len() - 1;
        let xy = |k: usize| [p[k].centre[0], p[k].centre[1]];
        let step = (0..n)
            .map(|k| (xy(k + 1)[0] - xy(k)[0]).hypot(xy(k + 1)[1] - xy(k)[1]))
            .sum::<f64>()
            / n as f64;
        let period = (p[n].t - p[0].t) / n as f64;
        let closed = turn_radius(step, w, period);
        let measured = circle_through(xy(0), xy(n / 3), xy(2 * n / 3)).map_or(f64::NAN, |c| c.1);
        let need = c.world().needed_friction().unwrap_or(f64::NAN);
        println!("{w:9.2}  {step:.6}  {period:.6}  {closed:.6}  {measured:.6}    {need:.4}");
    }
    Ok(())
}
