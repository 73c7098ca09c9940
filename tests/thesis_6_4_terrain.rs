//! Thesis 6.4 (the combined method, fig. 6.37-6.45): step size on level ground from the
//! gaits of other slopes plus an offset; terrain made of slope segments walked with the
//! look-ahead offset controller, continuous varying slopes and the non-smooth terrain of
//! 0.08, 0.17, 0.28, 0.4 rad.
//!
//! Here the terrain walker is the *passive* kneed walker plus the offset; the thesis also
//! couples its CPG, for a larger basin: that is tests/thesis_6_4_terrain_cpg.rs. On a constant slope the offset walker is
//! exactly the rotated passive gait; at a slope change the state is off the new cycle by
//! the change, and the passive basin absorbs a change of up to 0.027 rad towards steeper
//! downhill and 0.078 rad towards shallower/uphill (gait of 0.0504 rad; 0.034 and 0.119
//! rad for the gait of 0.07 rad: bisection with 40 steps after the change).

use moit::integrate::Method;
use moit::models::KneedWalker;
use moit::models::walker_actions::{offset_walker, walker_fixed_point};
use moit::sim::SimOptions;
use moit::terrain::{OffsetPolicy, Segment, Terrain, TerrainWalker};

fn opts() -> SimOptions {
    SimOptions {
        t_max: 1e4,
        ..SimOptions::with_method(Method::dop853(1e-9))
    }
}

/// The passive gait of `slope` (post-strike `[q1, q2, q3, q̇1, q̇2, q̇3]`), by continuation
/// from the reference gait of 0.0504 rad.
fn gait(slope: f64) -> Vec<f64> {
    let mut g = KneedWalker::PASSIVE_FIXED_POINT.to_vec();
    let n = ((slope - 0.0504).abs() / 0.005).ceil().max(1.0) as usize;
    for k in 1..=n {
        let s = 0.0504 + (slope - 0.0504) * k as f64 / n as f64;
        let w = KneedWalker {
            slope: s,
            ..KneedWalker::default()
        };
        g = walker_fixed_point(w, s, &g, opts())
            .expect("a passive gait")
            .y;
    }
    g
}

fn walker(terrain: Terrain, policy: OffsetPolicy) -> TerrainWalker {
    TerrainWalker {
        walker: KneedWalker::default(),
        terrain,
        policy,
    }
}

fn look_ahead(gait_slope: f64) -> OffsetPolicy {
    OffsetPolicy::LookAhead {
        gait_slope,
        distance: 0.0,
    }
}

#[test]
fn terrain_geometry() {
    let t = Terrain::steps(&[0.1, -0.2], 2.0).unwrap();
    assert_eq!(t.length(), 4.0);
    assert_eq!(t.slope_at(-1.0), 0.1);
    assert_eq!(t.slope_at(1.99), 0.1);
    assert_eq!(t.slope_at(2.0), -0.2);
    assert_eq!(t.slope_at(9.0), -0.2);
    assert!((t.mean_slope(1.0, 3.0) + 0.05).abs() < 1e-15);
    let (x, y) = t.point_at(3.0);
    assert!((x - (2.0 * 0.1f64.cos() + 0.2f64.cos())).abs() < 1e-12);
    assert!((y - (-2.0 * 0.1f64.sin() + 0.2f64.sin())).abs() < 1e-12);
    assert!(Terrain::new(vec![]).is_err());
    let e = Terrain::new(vec![Segment {
        length: 0.0,
        slope: 0.0,
    }])
    .unwrap_err();
    assert!(e.to_string().contains("terrain.segments[0].length"), "{e}");
}

/// Fig. 6.37-6.40: gaits of different step sizes on level ground. The passive gaits of
/// 0.04, 0.0504, 0.07 and 0.09 rad, each offset by its slope onto level ground, are
/// stable cycles with the step lengths of those slopes (0.4371, 0.4727, 0.5281, 0.5753 m;
/// periods 0.5499, 0.5643, 0.5851, 0.6036 s; |λ| 0.743, 0.655, 0.538, 0.410), and the
/// terrain walker takes 40 steps on level ground with each fixed offset, every step that
/// long.
#[test]
fn s6_4_1_step_size_on_level_ground() {
    let mut last = 0.0;
    for slope in [0.04, 0.0504, 0.07, 0.09] {
        let g = gait(slope);
        let sys = offset_walker(KneedWalker::default(), slope, 0.0).unwrap();
        let mut guess = g.clone();
        for q in &mut guess[..3] {
            *q += slope;
        }
        let c = walker_fixed_point(&sys, 0.0, &guess, opts()).unwrap();
        let step = c.x[6];
        println!(
            "gait of {slope}: level-ground step {step:.6} m, period {:.6} s, speed {:.6} m/s, |λ| {:.4}",
            c.period,
            step / c.period,
            c.max_abs_multiplier()
        );
        assert!(c.is_stable());
        assert!(step > last + 0.02, "{step} after {last}");
        last = step;
        let tw = walker(
            Terrain::constant(0.0, 100.0).unwrap(),
            OffsetPolicy::Fixed { offset: slope },
        );
        let walk = tw.walk(&tw.start(&g, 0.0), 40, opts()).unwrap();
        assert!(!walk.fell(), "{:?}", walk.outcome);
        let worst = walk
            .steps
            .iter()
            .map(|s| (s.length - step).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "step lengths off by {worst}");
    }
}

/// Fig. 6.34 vs 6.36: on a constant uphill slope of 0.1 rad the look-ahead walker takes 40
/// steps of the passive gait's length (0.472657 m) where the passive walker falls at once.
#[test]
fn s6_4_2_constant_uphill_with_look_ahead() {
    let g = gait(0.0504);
    let t = Terrain::constant(-0.1, 100.0).unwrap();
    let tw = walker(t.clone(), look_ahead(0.0504));
    let walk = tw.walk(&tw.start(&g, 0.0), 40, opts()).unwrap();
    assert!(!walk.fell(), "{:?}", walk.outcome);
    for s in &walk.steps {
        assert!((s.length - 0.472_656_786).abs() < 1e-6, "{}", s.length);
        assert!((s.offset - 0.1504).abs() < 1e-15);
    }
    let passive = walker(t, OffsetPolicy::Passive);
    let walk = passive.walk(&passive.start(&g, 0.0), 40, opts()).unwrap();
    println!(
        "passive on -0.1: {} steps, {:?}",
        walk.steps.len(),
        walk.outcome
    );
    assert!(walk.fell() && walk.steps.len() <= 1);
}

/// Fig. 6.41-6.43: continuously varying slope `0.02 + 0.2 sin(2π s / 20 m)` (from 0.22 rad
/// downhill to 0.18 rad uphill), in 400 segments of 0.1 m: the look-ahead walker (gait of
/// 0.0504 rad) walks 80 steps (about 38 m) and the passive walker falls within 4 steps;
/// `0.02 + 0.1 sin(2π s / 10 m)` needs the gait of 0.07 rad (the gait of 0.0504 falls after
/// 8 steps, where the slope steepens fastest).
#[test]
fn s6_4_2_continuously_varying_slopes() {
    let tau = 2.0 * std::f64::consts::PI;
    for (amp, wave, gait_slope) in [(0.2, 20.0, 0.0504), (0.1, 10.0, 0.07)] {
        let t = Terrain::sampled(|s| 0.02 + amp * (tau * s / wave).sin(), 40.0, 400).unwrap();
        let g = gait(gait_slope);
        let tw = walker(t.clone(), look_ahead(gait_slope));
        let walk = tw.walk(&tw.start(&g, 0.0), 80, opts()).unwrap();
        let (lo, hi) = walk.steps.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
            (lo.min(s.slope), hi.max(s.slope))
        });
        println!(
            "amp {amp} wave {wave} gait {gait_slope}: {} steps to x = {:.2} m over slopes [{lo:.3}, {hi:.3}], {:?}",
            walk.steps.len(),
            walk.end[6],
            walk.outcome
        );
        assert!(!walk.fell(), "{:?}", walk.outcome);
        assert!(walk.end[6] > 35.0);
        assert!(lo < -0.05 && hi > 0.09, "[{lo}, {hi}]");
        let passive = walker(t, OffsetPolicy::Passive);
        let pw = passive.walk(&passive.start(&g, 0.0), 80, opts()).unwrap();
        assert!(pw.fell() && pw.steps.len() <= 4, "{}", pw.steps.len());
    }
    let t = Terrain::sampled(|s| 0.02 + 0.1 * (tau * s / 10.0).sin(), 40.0, 400).unwrap();
    let tw = walker(t, look_ahead(0.0504));
    let walk = tw.walk(&tw.start(&gait(0.0504), 0.0), 80, opts()).unwrap();
    assert!(walk.fell() && walk.steps.len() == 8, "{}", walk.steps.len());
}

/// Fig. 6.44-6.45: the non-smooth terrain of 0.08, 0.17, 0.28, 0.4 rad (4 m each). Walked
/// uphill (-0.08, -0.17, -0.28, -0.4) or downhill from the steepest (0.4, 0.28, 0.17, 0.08),
/// each change (0.09, 0.11, 0.12 rad) makes the slope shallower, and the look-ahead walker
/// with the gait of 0.075 rad crosses all four segments (50 steps, about 27 m). The gaits
/// of 0.0504 (9 steps) and 0.09 rad (9-10 steps) fall at the first change. Walked downhill
/// from 0.08 to 0.4 (each change steeper) moit's passive-plus-offset walker falls at the
/// first change: those changes exceed its basin (0.034 rad at most); the thesis crosses
/// them with the CPG's larger basin.
#[test]
fn s6_4_2_non_smooth_terrain() {
    let slopes = [0.08, 0.17, 0.28, 0.4];
    let uphill: Vec<f64> = slopes.iter().map(|s| -s).collect();
    let reversed: Vec<f64> = slopes.iter().rev().copied().collect();
    let g = gait(0.075);
    for s in [&uphill, &reversed] {
        let tw = walker(Terrain::steps(s, 4.0).unwrap(), look_ahead(0.075));
        let walk = tw.walk(&tw.start(&g, 0.0), 50, opts()).unwrap();
        let per_segment: Vec<usize> = (0..4)
            .map(|i| {
                walk.steps
                    .iter()
                    .filter(|st| tw.terrain.segment_at(st.x_foot) == i)
                    .count()
            })
            .collect();
        println!(
            "{s:?}: {} steps to x = {:.2} m, steps per segment {per_segment:?}, {:?}",
            walk.steps.len(),
            walk.end[6],
            walk.outcome
        );
        assert!(!walk.fell(), "{:?}", walk.outcome);
        assert!(walk.end[6] > 16.0 && per_segment.iter().all(|n| *n >= 7));
        // The offsets used follow the slopes: b = 0.075 - slope on each segment.
        for st in &walk.steps {
            assert!((st.offset - (0.075 - st.slope)).abs() < 1e-15);
        }
    }
    for gs in [0.0504, 0.09] {
        let tw = walker(Terrain::steps(&uphill, 4.0).unwrap(), look_ahead(gs));
        let walk = tw.walk(&tw.start(&gait(gs), 0.0), 50, opts()).unwrap();
        assert!(walk.fell() && walk.end[6] < 5.0, "{gs}: {}", walk.end[6]);
    }
    let tw = walker(Terrain::steps(&slopes, 4.0).unwrap(), look_ahead(0.075));
    let walk = tw.walk(&tw.start(&g, 0.0), 50, opts()).unwrap();
    println!("{slopes:?}: {} steps, {:?}", walk.steps.len(), walk.outcome);
    assert!(walk.fell() && walk.end[6] < 5.0);
}
