//! Thesis 6.4.2 (fig. 6.44): walking on terrain of varying slopes. The entrained walker
//! with the look-ahead offset crosses slopes of 0.08, 0.17, 0.28 and 0.4 rad, the passive
//! walker with the same controller fails; the slope change each survives at a corner; and
//! the capture controller (the offset from the post-strike state) on the same terrain in
//! both orders, entrained and passive.

use super::{Comparison, Experiment, analysis_error};
use crate::Error;
use crate::metrics::{MetricsOptions, scenario_cycle};
use crate::models::walker_actions::walker_fixed_point;
use crate::models::{KneedWalker, KneedWalkerCpg, ModelKind};
use crate::scenario::Scenario;
use crate::sim::{SimOptions, Trace};
use crate::models::terrain_walker::{
    DEFAULT_CAPTURE_MAX_CHANGE, DEFAULT_CAPTURE_RATE_GAIN, OffsetPolicy, Walk,
    largest_slope_change,
};
use crate::terrain::Terrain;

/// The slope whose gaits (entrained and passive) walk onto the terrain.
const GAIT_SLOPE: f64 = 0.0504;

/// The look-ahead offset controller for gaits of [`GAIT_SLOPE`].
const LOOK_AHEAD: OffsetPolicy = OffsetPolicy::LookAhead {
    gait_slope: GAIT_SLOPE,
    distance: 0.0,
};

/// The walkers of 6.4.2, their gaits of [`GAIT_SLOPE`] and the terrain in both orders.
struct Setup {
    opts: SimOptions,
    cpg: KneedWalkerCpg,
    /// The entrained walker's cycle state.
    entrained: Vec<f64>,
    /// The passive walker's fixed point.
    passive: Vec<f64>,
    /// The scenario's terrain: slopes 0.4, 0.28, 0.17, 0.08.
    terrain: Terrain,
    /// The same reversed, each change steeper.
    steeper: Terrain,
}

impl Setup {
    /// The gaits found (Dop853 at 1e-9) and the terrain of the scenario `s`.
    fn new(s: &Scenario) -> Result<Self, Error> {
        let analysis = analysis_error("6.4.2");
        let opts = SimOptions {
            t_max: 1e4,
            ..SimOptions::with_method(crate::integrate::Method::dop853(1e-9))
        };
        let cpg = KneedWalkerCpg::from_params(&ModelKind::KneedWalkerCpg.default_params());
        let mut gs = Scenario::builtin("kneed-walker-cpg")?;
        gs.set(&format!("slope={GAIT_SLOPE}"))?;
        let entrained = scenario_cycle(&gs, &MetricsOptions::default())
            .map_err(analysis)?
            .state;
        let w = KneedWalker {
            slope: GAIT_SLOPE,
            ..KneedWalker::default()
        };
        let passive = walker_fixed_point(w, GAIT_SLOPE, &KneedWalker::PASSIVE_FIXED_POINT, opts)
            .map_err(analysis)?
            .y;
        let terrain = s.terrain.clone().unwrap_or_else(Terrain::hills);
        let mut steeper = terrain.clone();
        steeper.segments.reverse();
        Ok(Self {
            opts,
            cpg,
            entrained,
            passive,
            terrain,
            steeper,
        })
    }

    /// The entrained walker over `t` under `p`.
    fn cpg_on(&self, t: &Terrain, p: OffsetPolicy) -> Result<Walk, Error> {
        walk_terrain(self.cpg.clone(), t, p, &self.entrained, self.opts)
    }

    /// The passive walker over `t` under `p`.
    fn passive_on(&self, t: &Terrain, p: OffsetPolicy) -> Result<Walk, Error> {
        walk_terrain(KneedWalker::default(), t, p, &self.passive, self.opts)
    }
}

/// Thesis 6.4.2 (fig. 6.44): the entrained walker with the look-ahead offset on the
/// non-smooth terrain, against the passive walker with the same controller, and the
/// slope change each survives at a corner; the capture controller (`OffsetPolicy::
/// Capture`) on the same terrain in both orders, entrained and passive.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("kneed-walker-terrain-steps")?;
    let setup = Setup::new(&s)?;
    let mut rows = walk_rows(&setup)?;
    rows.extend(change_rows(&setup));
    let mut sim = s.simulation()?;
    let mut trace = Trace::sampled(&sim, 0.01);
    sim.run_until(20.0, &mut trace);
    trace.close(&sim);
    Ok(Experiment {
        section: "6.4.2",
        claim: "with the CPG and the offset action the walker crosses terrain of varying slopes (0.08, 0.17, 0.28, 0.4 rad); without the CPG it fails",
        rows,
        trace: Some((
            "kneed-walker-terrain-steps".into(),
            trace,
            "q1".into(),
            "q1_dot".into(),
        )),
    })
}

/// Walk `walker` over `terrain` under `policy` from its `gait` at path distance 0, 60 steps.
fn walk_terrain<S: crate::models::terrain_walker::TerrainPlant>(
    walker: S,
    terrain: &Terrain,
    policy: OffsetPolicy,
    gait: &[f64],
    opts: SimOptions,
) -> Result<Walk, Error> {
    let tw = crate::models::terrain_walker::TerrainWalker::new(walker, terrain.clone(), policy);
    tw.walk(&tw.start(gait, 0.0), 60, opts)
}

/// The capture controller (the offset from the post-strike state) with the registry
/// model's defaults.
fn capture(gait: &[f64]) -> OffsetPolicy {
    OffsetPolicy::capture(
        gait,
        GAIT_SLOPE,
        DEFAULT_CAPTURE_RATE_GAIN,
        DEFAULT_CAPTURE_MAX_CHANGE,
    )
}

/// A walk as a table cell: how far it got and, when it fell, how.
fn walk_text(walk: &Walk) -> String {
    match &walk.outcome {
        None => format!(
            "crossed: {} steps to x = {:.1} m",
            walk.steps.len(),
            walk.end[6]
        ),
        Some(o) => format!(
            "fell after {} steps at x = {:.2} m ({})",
            walk.steps.len(),
            walk.end[6],
            o.code()
        ),
    }
}

/// The six walks over the terrain, a row each: agreeing when a walk the thesis has walk
/// on does not fall, and one it has fail does.
fn walk_rows(setup: &Setup) -> Result<Vec<Comparison>, Error> {
    let Setup {
        entrained,
        passive,
        terrain,
        steeper,
        ..
    } = setup;
    // (quantity, walk, the thesis's words, whether the thesis has it walk on)
    let walks = [
        (
            "entrained + look-ahead, slopes 0.4, 0.28, 0.17, 0.08 (3 m each)",
            setup.cpg_on(terrain, LOOK_AHEAD)?,
            "walks on (the state never escaped the basin)",
            true,
        ),
        (
            "passive + look-ahead, the same terrain",
            setup.passive_on(terrain, LOOK_AHEAD)?,
            "varying the slope results in walking failure",
            false,
        ),
        (
            "entrained + look-ahead, slopes 0.08, 0.17, 0.28, 0.4 (each change steeper)",
            setup.cpg_on(steeper, LOOK_AHEAD)?,
            "walks on (the basins of entrainment are big enough)",
            true,
        ),
        (
            "entrained + capture (offset from the post-strike state), slopes 0.08, 0.17, 0.28, 0.4",
            setup.cpg_on(steeper, capture(entrained))?,
            "walks on (\"basin of attraction ... transformed to capture the current state\")",
            true,
        ),
        (
            "entrained + capture, slopes 0.4, 0.28, 0.17, 0.08",
            setup.cpg_on(terrain, capture(entrained))?,
            "walks on",
            true,
        ),
        (
            "passive + capture, slopes 0.08, 0.17, 0.28, 0.4",
            setup.passive_on(steeper, capture(passive))?,
            "varying the slope results in walking failure",
            false,
        ),
    ];
    Ok(walks
        .iter()
        .map(|(quantity, walk, reference, walks_on)| Comparison {
            quantity: (*quantity).into(),
            moit: walk_text(walk),
            reference: (*reference).into(),
            agrees: walk.fell() != *walks_on,
        })
        .collect())
}

/// The largest slope change survived at a corner, towards steeper and shallower: the
/// passive walker against the entrained one with the look-ahead offset, and the entrained
/// one with the capture controller.
fn change_rows(setup: &Setup) -> [Comparison; 3] {
    let (cpg, entrained, passive, opts) = (&setup.cpg, &setup.entrained, &setup.passive, setup.opts);
    let change = |sign: f64| {
        (
            largest_slope_change(&KneedWalker::default(), passive, GAIT_SLOPE, sign, opts),
            largest_slope_change(cpg, entrained, GAIT_SLOPE, sign, opts),
        )
    };
    let (st, sh) = (change(1.0), change(-1.0));
    let capture_change = |sign: f64| {
        crate::models::terrain_walker::largest_slope_change_with(cpg, entrained, capture(entrained), sign, 0.6, opts)
    };
    let (cst, csh) = (capture_change(1.0), capture_change(-1.0));
    [
        Comparison {
            quantity: "largest slope change survived at a corner, towards steeper: passive / entrained".into(),
            moit: format!("{:.3} / {:.3} rad", st.0, st.1),
            reference: "entrainment's basin larger".into(),
            agrees: st.1 > 1.5 * st.0,
        },
        Comparison {
            quantity: "the same towards shallower: passive / entrained".into(),
            moit: format!("{:.3} / {:.3} rad", sh.0, sh.1),
            reference: "entrainment's basin larger".into(),
            agrees: sh.1 > 1.5 * sh.0,
        },
        Comparison {
            quantity: "largest slope change survived at a corner, entrained + capture: towards steeper / shallower".into(),
            moit: format!("{cst:.3} / {csh:.3} rad"),
            reference: "covers the terrain's changes (0.09-0.12 rad)".into(),
            agrees: cst.min(csh) > 0.12,
        },
    ]
}
