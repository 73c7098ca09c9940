//! Thesis 6.2.2 (fig. 6.28-6.29): the unbalanced mass ratio `α_b` = left/right leg mass.
//! "When α_b is increased, two legs swing differently and the limit cycle is split into
//! two. Bigger α_b results in a cripple-like gait." The entrained walker of
//! `scenarios/kneed-walker-cpg-slope.toml` (the same CPG throughout; also on level
//! ground) and the passive walker, with legs of unequal mass (the legs' summed mass, each
//! leg's thigh/shank ratio and the mass positions kept), walk a stable period-two gait:
//! the fixed point of the two-step map (Newton, continued in `α_b` from the balanced
//! gait), whose two steps differ more the bigger `α_b` is.

use moit::analysis::{FixedPoint, NewtonOptions};
use moit::hybrid::HybridSystem;
use moit::integrate::Method;
use moit::models::walker_cpg::{STEP_MAP_FREE, unbalance_ratio, with_unbalance_ratio};
use moit::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;
use moit::sim::{SimOptions, Simulation};

fn opts() -> SimOptions {
    SimOptions {
        t_max: 5.0,
        ..SimOptions::with_method(Method::dop853(1e-10))
    }
}

fn newton() -> NewtonOptions {
    NewtonOptions {
        tol: 1e-8,
        ..NewtonOptions::default()
    }
}

/// The entrained walker of `scenarios/kneed-walker-cpg-slope.toml` (0.0504 rad).
fn base() -> KneedWalkerCpg {
    let s = Scenario::builtin("kneed-walker-cpg-slope").unwrap();
    let mut defaults = ModelKind::KneedWalkerCpg.default_params();
    defaults.set("slope", 0.0504).unwrap();
    assert_eq!(s.params, defaults);
    let m = KneedWalkerCpg::from_params(&s.params);
    assert_eq!(unbalance_ratio(m.walker()), 1.0, "balanced by default");
    m
}

/// One gait: the two-step fixed point and its two steps (left leg in stance, then the
/// right one).
struct Gait {
    alpha_b: f64,
    fp: FixedPoint,
    /// Step lengths along the ground (m).
    lengths: [f64; 2],
    /// Step durations (s).
    durations: [f64; 2],
    /// The walker's six angles and rates just after the first heel strike (right leg
    /// in stance).
    mid: Vec<f64>,
}

impl Gait {
    fn period(&self) -> f64 {
        self.durations[0] + self.durations[1]
    }
    fn speed(&self) -> f64 {
        (self.lengths[0] + self.lengths[1]) / self.period()
    }
    fn length_split(&self) -> f64 {
        self.lengths[0] - self.lengths[1]
    }
    fn duration_split(&self) -> f64 {
        self.durations[0] - self.durations[1]
    }
}

/// Walk the two steps of the gait from `x0` (just after a heel strike, left leg in
/// stance): lengths, durations, the state after the first and after the second strike.
fn two_steps<S: HybridSystem>(
    s: &S,
    alpha_b: f64,
    x0: &[f64],
) -> ([f64; 2], [f64; 2], Vec<f64>, Vec<f64>) {
    let mut sim = Simulation::new(s, KneedWalker::KNEE_FREE, x0, opts()).unwrap();
    let (mut lengths, mut durations, mut mid) = ([0.0; 2], [0.0; 2], Vec::new());
    let (mut t_prev, mut x_prev) = (0.0, x0[6]);
    for k in 0..2 {
        let t = sim
            .run_to_event(10.0, &mut (), KneedWalker::is_heel_strike)
            .unwrap();
        lengths[k] = sim.state()[6] - x_prev;
        durations[k] = t - t_prev;
        (t_prev, x_prev) = (t, sim.state()[6]);
        // The stance leg alternates; with equal legs it is not tracked.
        let right = k == 0 && alpha_b != 1.0;
        assert_eq!(KneedWalker::is_right_stance(sim.mode()), right, "step {k}");
        if k == 0 {
            mid = sim.state().to_vec();
        }
    }
    (lengths, durations, mid, sim.state().to_vec())
}

fn table(title: &str, rows: &[Gait]) {
    println!(
        "{title}\n{:>7} {:>9} {:>19} {:>19} {:>8} {:>10}",
        "alpha_b", "period", "steps L, R (m)", "durations (s)", "speed", "|mult|max"
    );
    for g in rows {
        println!(
            "{:>7} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>9.5} {:>8.5} {:>10.4}",
            g.alpha_b,
            g.period(),
            g.lengths[0],
            g.lengths[1],
            g.durations[0],
            g.durations[1],
            g.speed(),
            g.fp.max_abs_multiplier()
        );
    }
}

/// The period-two gait of `system` (a walker with ratio `alpha_b`) by Newton on its
/// two-step map `map` from `guess`; checks that walking two steps from it returns.
fn gait<S: HybridSystem>(
    system: &S,
    alpha_b: f64,
    map: &moit::analysis::PoincareMap<&S>,
    free: &[usize],
    guess: &[f64],
) -> Gait {
    let fp = map
        .fixed_point(guess, &newton())
        .unwrap_or_else(|e| panic!("alpha_b = {alpha_b}: {e}"));
    let (lengths, durations, mid, end) = two_steps(system, alpha_b, &fp.x);
    for (&i, y) in free.iter().zip(&fp.y) {
        assert!(
            (end[i] - y).abs() < 1e-6,
            "alpha_b = {alpha_b}: not a cycle"
        );
    }
    Gait {
        alpha_b,
        fp,
        lengths,
        durations,
        mid: mid[..6].to_vec(),
    }
}

/// The entrained walker's period-two gaits for `alphas` (from 1 up), each by Newton on the
/// two-step map from the previous one's fixed point.
fn entrained_gaits(m: &KneedWalkerCpg, start: &[f64], alphas: &[f64]) -> Vec<Gait> {
    let mut guess = start.to_vec();
    alphas
        .iter()
        .map(|&a| {
            let c = m.with_walker(with_unbalance_ratio(m.walker(), a));
            let (_, x0) = c.default_initial();
            let map = c.two_step_map(&x0, opts()).unwrap();
            let g = gait(&c, a, &map, &STEP_MAP_FREE, &guess);
            guess = g.fp.y.clone();
            g
        })
        .collect()
}

/// The passive walker's period-two gaits on its default slope (0.0504 rad).
fn passive_gaits(alphas: &[f64]) -> Vec<Gait> {
    let w = KneedWalker::default();
    let mut guess = KneedWalker::PASSIVE_FIXED_POINT.to_vec();
    alphas
        .iter()
        .map(|&a| {
            let v = with_unbalance_ratio(&w, a);
            let (_, x0) = v.default_initial();
            let map = v.two_step_map(&x0, opts()).unwrap();
            let g = gait(&v, a, &map, &[0, 1, 2, 3, 4, 5], &guess);
            guess = g.fp.y.clone();
            g
        })
        .collect()
}

/// What every table below shows: at `α_b = 1` the two steps are the same (the period-two
/// cycle is the period-one gait walked twice); above, the gait is stable, the limit
/// cycle splits in two (the state after the first step, right leg in stance, is not the
/// state after the second), and the steps differ more the bigger `α_b`: the step on the
/// heavier (left) leg is longer and quicker.
fn assert_split_grows(rows: &[Gait]) {
    let balanced = &rows[0];
    assert_eq!(balanced.alpha_b, 1.0);
    assert!(
        balanced.length_split().abs() < 1e-7 && balanced.duration_split().abs() < 1e-7,
        "equal legs, equal steps: {:?} {:?}",
        balanced.lengths,
        balanced.durations
    );
    let gap = |g: &Gait| {
        g.mid
            .iter()
            .zip(&g.fp.y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(gap(balanced) < 1e-7, "one cycle: {}", gap(balanced));
    for g in rows {
        assert!(
            g.fp.is_stable(),
            "alpha_b = {}: {:?}",
            g.alpha_b,
            g.fp.multipliers
        );
    }
    for p in rows.windows(2) {
        let (a, b) = (&p[0], &p[1]);
        assert!(
            b.length_split() > a.length_split() + 1e-3,
            "alpha_b {} -> {}: step split {} -> {}",
            a.alpha_b,
            b.alpha_b,
            a.length_split(),
            b.length_split()
        );
        assert!(
            b.duration_split() < a.duration_split() - 1e-3,
            "alpha_b {} -> {}: duration split {} -> {}",
            a.alpha_b,
            b.alpha_b,
            a.duration_split(),
            b.duration_split()
        );
        assert!(gap(b) > gap(a) + 1e-3, "the cycle splits in two");
    }
}

#[test]
fn fig_6_28_unbalanced_entrained_walker_on_the_slope() {
    let m = base();
    let rows = entrained_gaits(
        &m,
        &KneedWalkerCpg::SLOPE_FIXED_POINT,
        &[1.0, 1.1, 1.2, 1.3],
    );
    table(
        "entrained walker, slope 0.0504, unbalanced ratio (thesis fig. 6.28)",
        &rows,
    );
    assert_split_grows(&rows);
    // The balanced gait walked twice is the stored entrained cycle (period 0.5480 s).
    for (a, b) in rows[0].fp.y.iter().zip(&KneedWalkerCpg::SLOPE_FIXED_POINT) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
    assert!((rows[0].period() - 2.0 * 0.5480).abs() < 1e-3);
    // Split lengths (m) at 1.1 and 1.3: 0.035 and 0.087 of a 0.455 m step.
    assert!(
        (rows[1].length_split() - 0.0351).abs() < 1e-3,
        "{}",
        rows[1].length_split()
    );
    assert!(
        (rows[3].length_split() - 0.0867).abs() < 1e-3,
        "{}",
        rows[3].length_split()
    );
}

#[test]
fn fig_6_29_unbalanced_entrained_walker_on_level_ground() {
    let m = KneedWalkerCpg::from_params(&ModelKind::KneedWalkerCpg.default_params());
    assert_eq!(m.walker().slope, 0.0);
    let rows = entrained_gaits(
        &m,
        &KneedWalkerCpg::LEVEL_FIXED_POINT,
        &[1.0, 1.1, 1.2, 1.3],
    );
    table("entrained walker, level ground, unbalanced ratio", &rows);
    assert_split_grows(&rows);
    // The slower, limping gait: the speed falls with the imbalance.
    for p in rows.windows(2) {
        assert!(p[1].speed() < p[0].speed());
    }
}

#[test]
fn the_entrained_gait_flips_beyond_alpha_b_1_35() {
    // Continued further on the slope, the period-two gait's largest multiplier falls
    // through -1 between 1.35 and 1.4 (a flip: the entrained walker's gait would double
    // again). The passive walker's gait stays stable to 1.6 at least (below).
    let m = base();
    let alphas = [1.0, 1.1, 1.2, 1.3, 1.35, 1.4];
    let rows = entrained_gaits(&m, &KneedWalkerCpg::SLOPE_FIXED_POINT, &alphas);
    let lead = |g: &Gait| g.fp.multipliers[0];
    let (a, b) = (lead(&rows[4]), lead(&rows[5]));
    assert!(
        a.0 > -1.0 && b.0 < -1.0 && a.1 == 0.0 && b.1 == 0.0,
        "{a:?} {b:?}"
    );
}

#[test]
fn passive_walker_walks_a_period_two_gait_on_chens_slope() {
    let rows = passive_gaits(&[1.0, 1.1, 1.2, 1.3]);
    table("passive walker, slope 0.0504, unbalanced ratio", &rows);
    assert_split_grows(&rows);
    // Two steps of the passive gait of tests/kneed_walker.rs (0.564328 s each).
    assert!((rows[0].period() - 2.0 * 0.564_328).abs() < 1e-5);
    let far = passive_gaits(&[1.0, 1.2, 1.4, 1.6]);
    assert!(far[3].fp.is_stable(), "{:?}", far[3].fp.multipliers);
}

#[test]
fn swapping_which_leg_is_heavier_swaps_the_steps() {
    // α_b and 1/α_b are the same walker with the legs' names exchanged: started on the
    // other leg, the 1/α_b gait walks the α_b gait's steps in the other order (a check
    // on which leg's masses each mode uses).
    let g = &passive_gaits(&[1.0, 1.1, 1.2])[2];
    let v = with_unbalance_ratio(&KneedWalker::default(), 1.0 / 1.2);
    let (_, x0) = v.default_initial();
    let map = v.two_step_map(&x0, opts()).unwrap();
    let h = gait(&v, 1.0 / 1.2, &map, &[0, 1, 2, 3, 4, 5], &g.mid);
    for (a, b) in h.fp.y.iter().zip(&g.mid) {
        assert!((a - b).abs() < 1e-7, "{a} vs {b}");
    }
    assert!((h.lengths[0] - g.lengths[1]).abs() < 1e-8);
    assert!((h.lengths[1] - g.lengths[0]).abs() < 1e-8);
    assert!((h.durations[0] - g.durations[1]).abs() < 1e-8);
}
