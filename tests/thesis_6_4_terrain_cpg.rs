//! Thesis 6.4.2 with the CPG (eq. 6.6: `M q̈ + C q̇ + N = D u_o + u_1`): the entrained kneed
//! walker on terrain with the look-ahead offset controller, the registry model
//! `kneed-walker-terrain`. The thesis: "the basins of attraction provided by entrainment
//! is already big enough". Checked here: on a constant slope the model is exactly the
//! entrained gait rotated by the offset; the largest slope change it absorbs is larger
//! than the passive walker's (both directions); it crosses the thesis's non-smooth
//! terrain from 0.4 down to 0.08 rad and moit's default hills, which the passive walker
//! with the same controller does not. The capture controller (`OffsetPolicy::Capture`,
//! the thesis's "basin of attraction ... transformed to capture the current state")
//! crosses it in both orders, where the look-ahead alone falls at the first steeper
//! corner.

use moit::integrate::Method;
use moit::models::walker_actions::walker_fixed_point;
use moit::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;
use moit::sim::SimOptions;
use moit::terrain::{
    DEFAULT_CAPTURE_MAX_CHANGE, DEFAULT_CAPTURE_RATE_GAIN, OffsetPolicy, Segment, Terrain,
    TerrainPlant, TerrainWalker, largest_slope_change_with,
};

fn opts() -> SimOptions {
    SimOptions {
        t_max: 1e4,
        ..SimOptions::with_method(Method::dop853(1e-9))
    }
}

fn cpg() -> KneedWalkerCpg {
    KneedWalkerCpg::from_params(&ModelKind::KneedWalkerCpg.default_params())
}

/// The entrained cycle of `slope` just after heel strike (full 12-component state).
fn cpg_gait(slope: f64) -> Vec<f64> {
    let mut s = Scenario::builtin("kneed-walker-cpg").unwrap();
    s.set(&format!("slope={slope}")).unwrap();
    moit::metrics::scenario_cycle(&s, &moit::metrics::MetricsOptions::default())
        .unwrap()
        .state
}

/// The passive cycle of 0.0504 rad (`[q, q̇]` after heel strike).
fn passive_gait() -> Vec<f64> {
    let w = KneedWalker {
        slope: 0.0504,
        ..KneedWalker::default()
    };
    walker_fixed_point(w, 0.0504, &KneedWalker::PASSIVE_FIXED_POINT, opts())
        .unwrap()
        .y
}

fn look_ahead() -> OffsetPolicy {
    OffsetPolicy::LookAhead {
        gait_slope: 0.0504,
        distance: 0.0,
    }
}

/// Whether `walker` takes `steps` steps on `terrain` from `gait`.
fn crosses<S: TerrainPlant>(walker: S, gait: &[f64], terrain: Terrain, steps: usize) -> bool {
    let tw = TerrainWalker::new(walker, terrain, look_ahead());
    tw.crosses(&tw.start(gait, 0.0), steps, opts())
}

/// On a constant slope of -0.2 rad (uphill) the entrained terrain walker is the entrained
/// gait of 0.0504 rad rotated by b = 0.2504: every step has the cycle's length and
/// duration, and q1 after each strike is the cycle's plus b.
#[test]
fn constant_slope_is_the_rotated_entrained_gait() {
    let g = cpg_gait(0.0504);
    let tw = TerrainWalker::new(cpg(), Terrain::constant(-0.2, 100.0).unwrap(), look_ahead());
    let walk = tw.walk(&tw.start(&g, 0.0), 10, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    // The cycle's step (its x_foot after one return, from the metrics' cycle).
    let mut s = Scenario::builtin("kneed-walker-cpg").unwrap();
    s.set("slope=0.0504").unwrap();
    let c = moit::metrics::scenario_cycle(&s, &moit::metrics::MetricsOptions::default()).unwrap();
    for st in &walk.steps {
        assert!((st.offset - 0.2504).abs() < 1e-15);
        assert!(
            (st.duration - c.period()).abs() < 1e-7,
            "{} vs {}",
            st.duration,
            c.period()
        );
        assert!(
            (st.q1_after - (g[0] + 0.2504)).abs() < 1e-7,
            "{}",
            st.q1_after
        );
    }
    let l = walk.steps[3].length;
    assert!((l - 0.4549).abs() < 1e-3, "{l}");
    assert!(walk.steps.iter().all(|st| (st.length - l).abs() < 1e-7));
}

fn largest_change<S: TerrainPlant + Clone>(walker: &S, gait: &[f64], sign: f64) -> f64 {
    moit::terrain::largest_slope_change(walker, gait, 0.0504, sign, opts())
}

/// The entrainment's larger basin, measured as the slope change at a corner that each
/// walker survives with the look-ahead offset: passive (gait of 0.0504 rad) 0.026 rad
/// towards steeper and 0.078 rad towards shallower; entrained 0.052 and 0.127 (this test
/// prints them and checks the entrained walker takes at least 1.5x the passive's).
#[test]
fn entrainment_absorbs_larger_slope_changes() {
    let (p, c) = (passive_gait(), cpg_gait(0.0504));
    let steeper = (
        largest_change(&KneedWalker::default(), &p, 1.0),
        largest_change(&cpg(), &c, 1.0),
    );
    let shallower = (
        largest_change(&KneedWalker::default(), &p, -1.0),
        largest_change(&cpg(), &c, -1.0),
    );
    println!(
        "steeper: passive {:.3}, entrained {:.3}",
        steeper.0, steeper.1
    );
    println!(
        "shallower: passive {:.3}, entrained {:.3}",
        shallower.0, shallower.1
    );
    assert!((steeper.0 - 0.027).abs() < 0.003, "{}", steeper.0);
    assert!(steeper.1 > 1.5 * steeper.0, "{steeper:?}");
    assert!(shallower.1 > 1.5 * shallower.0, "{shallower:?}");
}

/// Fig. 6.44: the thesis's slopes 0.4, 0.28, 0.17, 0.08 rad (3 m each; changes of 0.11
/// to 0.12 rad): the entrained walker with the look-ahead offset crosses all four and
/// settles back on its gait's step length on the last; the passive walker with the same
/// controller falls at the first corner. In the other order (each change steeper) both
/// fall at the first corner: the thesis's CPG crossed it, moit's does not with the
/// look-ahead alone (its steeper basin is 0.052 rad, see above); the capture controller
/// crosses it (`capture_crosses_the_steeper_order`).
#[test]
fn thesis_non_smooth_terrain_with_the_cpg() {
    let s = Scenario::builtin("kneed-walker-terrain-steps").unwrap();
    let model = s.build().unwrap();
    let terrain = model.terrain().unwrap().clone();
    assert_eq!(terrain.segments.len(), 4);
    let tw = TerrainWalker::new(cpg(), terrain.clone(), look_ahead());
    let walk = tw.walk(&s.initial, 60, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    assert!(walk.end[6] > 20.0, "{}", walk.end[6]);
    let last = walk.steps.last().unwrap();
    assert_eq!(terrain.segment_at(last.x_foot), 3);
    assert!((last.length - 0.4549).abs() < 5e-3, "{}", last.length);
    assert!(!crosses(
        KneedWalker::default(),
        &passive_gait(),
        terrain.clone(),
        60
    ));
    let mut reversed = terrain;
    reversed.segments.reverse();
    assert!(!crosses(cpg(), &cpg_gait(0.0504), reversed, 60));
}

/// moit's default terrain (two hills, changes of 0.03 rad every 2 m): the model's own
/// start crosses all of it; the passive walker with the same controller falls.
#[test]
fn default_hills() {
    let s = Scenario::builtin("kneed-walker-terrain").unwrap();
    assert_eq!(s.build().unwrap().terrain(), Some(&Terrain::hills()));
    let tw = TerrainWalker::new(cpg(), Terrain::hills(), look_ahead());
    let walk = tw.walk(&s.initial, 70, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    assert!(walk.end[6] > Terrain::hills().length(), "{}", walk.end[6]);
    assert!(!crosses(
        KneedWalker::default(),
        &passive_gait(),
        Terrain::hills(),
        70
    ));
}

/// The drawing stands the stance foot on the terrain (at `point_at(x_foot)`) and draws
/// the ground through the corners.
#[test]
fn drawing_follows_the_terrain() {
    let s = Scenario::builtin("kneed-walker-terrain").unwrap();
    let mut sim = s.simulation().unwrap();
    assert!(sim.run_until(5.0, &mut ()).is_none());
    let model = s.build().unwrap();
    let x = sim.state().to_vec();
    let d = model.draw(sim.mode(), &x, &[0.0; 3]);
    let (fx, fy) = Terrain::hills().point_at(x[6]);
    let stance = d
        .segments
        .iter()
        .find(|s| s.role == moit::pose::Role::Stance)
        .unwrap();
    assert!((stance.a.x - fx as f32).abs() < 1e-4 && (stance.a.y - fy as f32).abs() < 1e-4);
    let ground: Vec<_> = d
        .segments
        .iter()
        .filter(|s| s.role == moit::pose::Role::Ground)
        .collect();
    assert!(ground.len() >= 3, "{}", ground.len());
    for w in ground.windows(2) {
        assert!((w[0].b - w[1].a).length() < 1e-5);
    }
}

fn capture(gait: &[f64]) -> OffsetPolicy {
    OffsetPolicy::capture(
        gait,
        0.0504,
        DEFAULT_CAPTURE_RATE_GAIN,
        DEFAULT_CAPTURE_MAX_CHANGE,
    )
}

/// The post-strike states of a walk, one heel strike at a time (the full state after
/// each strike, the start first), until `steps` strikes or a fall.
fn strikes<S: TerrainPlant>(tw: &TerrainWalker<S>, x0: &[f64], steps: usize) -> Vec<Vec<f64>> {
    let mut states = vec![x0.to_vec()];
    for _ in 0..steps {
        let w = tw.walk(states.last().unwrap(), 1, opts()).unwrap();
        if w.fell() {
            break;
        }
        states.push(w.end);
    }
    states
}

/// Distance of a post-strike state from the gait `g` rotated by the look-ahead offset of
/// its step (`0.0504 - slope`): the largest error over the angles, the rates and (for the
/// entrained walker) the CPG state.
fn off_cycle<S: TerrainPlant>(tw: &TerrainWalker<S>, x: &[f64], g: &[f64]) -> f64 {
    let b = 0.0504 - x[tw.slope_index()];
    let angles = (0..3).map(|i| (x[i] - b - g[i]).abs());
    let rest = (3..6)
        .chain(8..tw.walker.dim())
        .map(|i| (x[i] - g[i]).abs());
    angles.chain(rest).fold(0.0, f64::max)
}

/// The thesis's order, 0.08, 0.17, 0.28, 0.4 rad (3 m each; changes of 0.09, 0.11 and
/// 0.12 rad towards steeper): the look-ahead alone falls at the first corner, the capture
/// controller crosses all four segments and ends on the gait rotated by the last
/// segment's offset. The offset never moves by more than its bound in a step; the
/// largest move (0.236 rad) is the first capture step after the last corner. The walk is
/// deterministic (the same bits twice).
#[test]
fn capture_crosses_the_steeper_order() {
    let g = cpg_gait(0.0504);
    let terrain = Terrain::steps(&[0.08, 0.17, 0.28, 0.4], 3.0).unwrap();
    assert!(!crosses(cpg(), &g, terrain.clone(), 60));
    let tw = TerrainWalker::new(cpg(), terrain.clone(), capture(&g));
    let walk = tw.walk(&tw.start(&g, 0.0), 60, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    assert!(walk.end[6] > 20.0, "{}", walk.end[6]);
    let largest_move = walk
        .steps
        .windows(2)
        .map(|w| (w[1].offset - w[0].offset).abs())
        .fold(0.0, f64::max);
    assert!(largest_move <= DEFAULT_CAPTURE_MAX_CHANGE + 1e-12);
    assert!((largest_move - 0.236).abs() < 2e-3, "{largest_move}");
    assert!(
        off_cycle(&tw, &walk.end, &g) < 1e-3,
        "{}",
        off_cycle(&tw, &walk.end, &g)
    );
    let (last, si, oi) = (&walk.end, tw.slope_index(), tw.offset_index());
    assert!(
        (last[oi] - (0.0504 - last[si])).abs() < 1e-4,
        "{}",
        last[oi]
    );
    // Deterministic: the same walk again, bit for bit.
    let again = tw.walk(&tw.start(&g, 0.0), 60, opts()).unwrap();
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&again.end), bits(&walk.end));
}

/// Each of the thesis's corners followed by a long segment (3 m on the old slope, 30 m
/// on the new, from the old segment's rotated gait): the strikes after the corner until
/// the step length stays within 5% of the gait's (0.4549 m) and the post-strike state
/// within 1e-3 of the rotated cycle. Towards steeper (0.08 to 0.17, 0.17 to 0.28, 0.28 to
/// 0.4 rad): 4, 4, 5 and 20, 21, 22 strikes; towards shallower (0.4 to 0.28, 0.28 to 0.17,
/// 0.17 to 0.08): 3, 3, 2 and 18, 17, 14. The step length is back fast; the state's tail
/// is the entrained gait's own slowest mode (about 0.75 per step).
#[test]
fn capture_settles_after_each_corner() {
    let g = cpg_gait(0.0504);
    let cases = [
        (0.08, 0.17, 4, 20),
        (0.17, 0.28, 4, 21),
        (0.28, 0.4, 5, 22),
        (0.4, 0.28, 3, 18),
        (0.28, 0.17, 3, 17),
        (0.17, 0.08, 2, 14),
    ];
    for (from, to, stride, state) in cases {
        let terrain = Terrain::new(vec![
            Segment {
                length: 3.0,
                slope: from,
            },
            Segment {
                length: 30.0,
                slope: to,
            },
        ])
        .unwrap();
        let tw = TerrainWalker::new(cpg(), terrain.clone(), capture(&g));
        let states = strikes(&tw, &tw.start(&g, 0.0), 45);
        assert_eq!(states.len(), 46, "{from} to {to}: fell");
        // on[0] is the first strike on the new segment (its step was still on the old).
        let first = states
            .iter()
            .position(|x| terrain.segment_at(x[6]) == 1)
            .unwrap();
        let on = &states[first - 1..];
        let settled = |ok: &dyn Fn(usize) -> bool| (1..on.len()).find(|&k| (k..on.len()).all(ok));
        let stride_at = settled(&|k| ((on[k][6] - on[k - 1][6]) / 0.4549 - 1.0).abs() < 0.05);
        let state_at = settled(&|k| off_cycle(&tw, &on[k], &g) < 1e-3);
        println!(
            "{from} to {to}: stride within 5% from strike {stride_at:?}, state within 1e-3 from {state_at:?}"
        );
        // Strikes counted from the first on the new segment (index 0).
        assert_eq!(stride_at.map(|k| k - 1), Some(stride), "{from} to {to}");
        assert_eq!(state_at.map(|k| k - 1), Some(state), "{from} to {to}");
    }
}

/// The thesis's other order (0.4 down to 0.08 rad): the capture controller crosses it
/// too and ends on the rotated gait.
#[test]
fn capture_crosses_the_shallower_order() {
    let g = cpg_gait(0.0504);
    let terrain = Terrain::steps(&[0.4, 0.28, 0.17, 0.08], 3.0).unwrap();
    let tw = TerrainWalker::new(cpg(), terrain, capture(&g));
    let states = strikes(&tw, &tw.start(&g, 0.0), 60);
    assert_eq!(states.len(), 61, "fell after {} steps", states.len() - 1);
    let last = states.last().unwrap();
    assert!(last[6] > 20.0, "{}", last[6]);
    assert!(
        off_cycle(&tw, last, &g) < 1e-3,
        "{}",
        off_cycle(&tw, last, &g)
    );
}

/// On a constant slope the capture controller's fixed point is the gait rotated by the
/// look-ahead offset: started there, it keeps that offset on every step (to 1e-7, the
/// precision of the cycle found by the metrics).
#[test]
fn capture_keeps_the_rotated_gait_on_a_constant_slope() {
    let g = cpg_gait(0.0504);
    let tw = TerrainWalker::new(cpg(), Terrain::constant(-0.1, 50.0).unwrap(), capture(&g));
    let walk = tw.walk(&tw.start(&g, 0.0), 8, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    for st in &walk.steps {
        assert!((st.offset - 0.1504).abs() < 1e-7, "{}", st.offset);
    }
}

/// The bound holds: with `max_change = 0.02` rad the offset moves by at most that per
/// step (and the walker, held near the old offset, falls at the first steeper corner:
/// the capture needs about twice the slope change in one step).
#[test]
fn capture_respects_its_bound() {
    let g = cpg_gait(0.0504);
    let policy = OffsetPolicy::capture(&g, 0.0504, DEFAULT_CAPTURE_RATE_GAIN, 0.02);
    let terrain = Terrain::steps(&[0.08, 0.17], 3.0).unwrap();
    let tw = TerrainWalker::new(cpg(), terrain, policy);
    let walk = tw.walk(&tw.start(&g, 0.0), 20, opts()).unwrap();
    assert!(walk.fell());
    for w in walk.steps.windows(2) {
        assert!((w[1].offset - w[0].offset).abs() <= 0.02 + 1e-12);
    }
    assert!(walk.steps.len() > 7, "{}", walk.steps.len());
}

/// The largest slope change at one corner the capture controller survives (gait of
/// 0.0504 rad, bisection to 1 mrad as for the look-ahead above): entrained 0.159 rad
/// towards steeper and 0.194 towards shallower (look-ahead: 0.052 and 0.127); passive
/// 0.129 and 0.127 (look-ahead: 0.026 and 0.078).
#[test]
fn capture_absorbs_larger_slope_changes() {
    let (p, c) = (passive_gait(), cpg_gait(0.0504));
    let change = |sign: f64| {
        (
            largest_slope_change_with(&KneedWalker::default(), &p, capture(&p), sign, 0.6, opts()),
            largest_slope_change_with(&cpg(), &c, capture(&c), sign, 0.6, opts()),
        )
    };
    let (st, sh) = (change(1.0), change(-1.0));
    println!(
        "capture: steeper passive {:.3} entrained {:.3}; shallower passive {:.3} entrained {:.3}",
        st.0, st.1, sh.0, sh.1
    );
    assert!(
        (st.1 - 0.159).abs() < 0.003 && (sh.1 - 0.194).abs() < 0.003,
        "{st:?} {sh:?}"
    );
    assert!(
        (st.0 - 0.129).abs() < 0.003 && (sh.0 - 0.127).abs() < 0.003,
        "{st:?} {sh:?}"
    );
}

/// The registry model selects the capture controller from its parameters (`capture = 1`,
/// with the gait found by Newton on the entrained step map) and then crosses the
/// steeper order from its own start.
#[test]
fn capture_from_params() {
    let mut s = Scenario::builtin("kneed-walker-terrain-steps").unwrap();
    s.set("capture=1").unwrap();
    s.terrain.as_mut().unwrap().segments.reverse();
    let tw = TerrainWalker::<KneedWalkerCpg>::from_params(&s.params, s.terrain.clone().unwrap());
    let OffsetPolicy::Capture {
        stance_angle,
        stance_rate,
        rate_gain,
        max_change,
        ..
    } = tw.policy
    else {
        panic!("{:?}", tw.policy);
    };
    let g = cpg_gait(0.0504);
    assert!((stance_angle - g[0]).abs() < 1e-7 && (stance_rate - g[3]).abs() < 1e-7);
    assert_eq!((rate_gain, max_change), (0.3, 0.3));
    let (_, x0) = tw.default_initial();
    assert!(tw.crosses(&x0, 60, opts()));
}

/// The built-in scenario of the steeper-going order selects the capture controller and,
/// run as the CLI and the app run it, walks past the last corner (9 m) without falling.
#[test]
fn the_steeper_going_scenario_crosses_with_capture() {
    let s = Scenario::builtin("kneed-walker-terrain-steps-up").unwrap();
    let t = s.terrain.as_ref().unwrap();
    let slopes: Vec<f64> = t.segments.iter().map(|g| g.slope).collect();
    assert_eq!(slopes, [0.08, 0.17, 0.28, 0.4]);
    let mut sim = s.simulation().unwrap();
    let outcome = sim.run(&mut ());
    assert!(
        matches!(outcome, moit::sim::Outcome::TimeUp { .. }),
        "{outcome}"
    );
    assert!(sim.state()[6] > 9.5, "walked {} m", sim.state()[6]);
}

/// The default rate gain (0.3 s) sits inside a range: at 0.2 s and 0.4 s the entrained
/// walker with the capture controller crosses the thesis's terrain in both orders too
/// (the module docs' claim), and without the rate term (gain 0) it does not cross the
/// steeper order.
#[test]
fn capture_crosses_for_a_range_of_rate_gains() {
    let g = cpg_gait(0.0504);
    let up = Terrain::steps(&[0.08, 0.17, 0.28, 0.4], 3.0).unwrap();
    let down = Terrain::steps(&[0.4, 0.28, 0.17, 0.08], 3.0).unwrap();
    let crosses_with = |gain: f64, terrain: &Terrain| {
        let policy = OffsetPolicy::capture(&g, 0.0504, gain, DEFAULT_CAPTURE_MAX_CHANGE);
        let tw = TerrainWalker::new(cpg(), terrain.clone(), policy);
        let walk = tw.walk(&tw.start(&g, 0.0), 60, opts()).unwrap();
        !walk.fell() && walk.end[6] > 20.0
    };
    for gain in [0.2, 0.4] {
        assert!(crosses_with(gain, &up), "gain {gain}, steeper order");
        assert!(crosses_with(gain, &down), "gain {gain}, shallower order");
    }
    assert!(!crosses_with(0.0, &up), "gain 0 crossed the steeper order");
}

/// The capture controller tracks the entrained gait of its own gait slope, found by
/// Newton, not the stored cycles' interpolation: one step from it on that slope comes
/// back to it (on 0.02 and 0.08 rad the interpolated guess is off by 0.03-0.04 rad in
/// q1, so this fails if the search gives up).
#[test]
fn the_capture_gait_is_the_entrained_cycle_of_its_slope() {
    let w = cpg();
    for slope in [0.02, 0.08] {
        let g = TerrainWalker::entrained_gait(&w, slope);
        let on = w.with_walker(KneedWalker {
            slope,
            ..*w.walker()
        });
        let map = on.step_map(&g, opts()).unwrap();
        let free = moit::models::walker_cpg::STEP_MAP_FREE;
        let y: Vec<f64> = free.iter().map(|&i| g[i]).collect();
        let back = map.apply(&y).unwrap();
        let err = back
            .y
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-6, "slope {slope}: |P(y) - y| = {err:.1e}");
    }
}
