//! Thesis 6.4.2 with the CPG (eq. 6.6: `M q̈ + C q̇ + N = D u_o + u_1`): the entrained kneed
//! walker on terrain with the look-ahead offset controller, the registry model
//! `kneed-walker-terrain`. The thesis: "the basins of attraction provided by entrainment
//! is already big enough". Checked here: on a constant slope the model is exactly the
//! entrained gait rotated by the offset; the largest slope change it absorbs is larger
//! than the passive walker's (both directions); it crosses the thesis's non-smooth
//! terrain from 0.4 down to 0.08 rad and moit's default hills, which the passive walker
//! with the same controller does not.

use moit::integrate::Method;
use moit::models::walker_actions::walker_fixed_point;
use moit::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;
use moit::sim::SimOptions;
use moit::terrain::{OffsetPolicy, Terrain, TerrainPlant, TerrainWalker};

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
/// fall at the first corner: the thesis's CPG crossed it, moit's does not (its steeper
/// basin is 0.052 rad, see above).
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
