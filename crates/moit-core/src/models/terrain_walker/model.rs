//! The registry model `kneed-walker-terrain`: the entrained walker on a terrain, its
//! parameter table, its registry entry and `impl Model`, and the largest slope change a
//! walker survives at a corner.

use super::{OffsetPolicy, TerrainPlant, TerrainWalker};
use crate::Error;
use crate::hybrid::{Invariants, Mode};
use crate::models::kneed_walker::kneed_pushed;
use crate::models::{
    Ground, KNEED_WALKER_CPG_PARAMS, KneedWalker, KneedWalkerCpg, Model, ModelInfo, ModelKind,
    Motion,
};
use crate::params::{ParamSpec, Params};
use crate::pose::Drawing;
use crate::sim::SimOptions;
use crate::terrain::Terrain;

/// Parameter table of the `kneed-walker-terrain` model: the entrained walker's
/// ([`crate::models::KNEED_WALKER_CPG_PARAMS`]; its `slope` is replaced by the terrain's)
/// and the look-ahead offset controller's (applied from the next heel strike, so live).
pub const KNEED_WALKER_TERRAIN_PARAMS: &[ParamSpec] = &{
    // The entrained walker's table without `slope` (the terrain gives it), in its order,
    // then the controller's: derived, so a parameter added to the walker lands here too.
    const WALKER: &[ParamSpec] = KNEED_WALKER_CPG_PARAMS;
    const N: usize = WALKER.len() - 1 + CONTROLLER_PARAMS.len();
    let mut out = [CONTROLLER_PARAMS[0]; N];
    let (mut i, mut n) = (0, 0);
    while i < WALKER.len() {
        if !matches!(WALKER[i].key.as_bytes(), b"slope") {
            out[n] = WALKER[i];
            n += 1;
        }
        i += 1;
    }
    let mut k = 0;
    while k < CONTROLLER_PARAMS.len() {
        out[n] = CONTROLLER_PARAMS[k];
        n += 1;
        k += 1;
    }
    out
};

/// The look-ahead and capture controller's parameters (the tail of
/// [`KNEED_WALKER_TERRAIN_PARAMS`]).
const CONTROLLER_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "look_ahead",
        "on/off",
        1.0,
        0.0,
        1.0,
        "offset controller: 1 = look ahead (offset = gait_slope - slope ahead), 0 = off",
    )
    .live(),
    ParamSpec::new(
        "gait_slope",
        "rad",
        DEFAULT_GAIT_SLOPE,
        -0.02,
        0.1,
        "slope whose entrained gait is walked everywhere (the offset rotates it)",
    )
    .live(),
    ParamSpec::new(
        "look_ahead_distance",
        "m",
        0.0,
        0.0,
        5.0,
        "how far past the new stance foot the controller averages the slope (0: that step's)",
    )
    .live(),
    ParamSpec::new(
        "capture",
        "on/off",
        0.0,
        0.0,
        1.0,
        "with look_ahead on: 1 = capture the post-strike state (offset = q1 - gait's q1 + gain (q1_dot - gait's)) instead of looking at the terrain",
    ),
    ParamSpec::new(
        "capture_rate_gain",
        "s",
        DEFAULT_CAPTURE_RATE_GAIN,
        0.0,
        1.0,
        "capture: offset per unit of stance rate error (a faster start gets a shallower effective slope)",
    ),
    ParamSpec::new(
        "capture_max_change",
        "rad",
        DEFAULT_CAPTURE_MAX_CHANGE,
        0.0,
        0.78,
        "capture: largest change of the offset from one step to the next",
    ),
];

/// Default `capture_rate_gain` (s): between gains (0.2 and 0.4 s) with which the
/// entrained walker also crosses the thesis's terrain in both orders (tests/
/// thesis_6_4_terrain_cpg.rs).
pub const DEFAULT_CAPTURE_RATE_GAIN: f64 = 0.3;

/// Default `capture_max_change` (rad): above the largest change the capture takes on the
/// thesis's terrain (0.236 rad, the first step after the 0.28 to 0.4 rad corner), so the
/// bound only stops a runaway offset.
pub const DEFAULT_CAPTURE_MAX_CHANGE: f64 = 0.3;

/// Default `gait_slope`: the slope of Chen's passive gait, whose entrained version has
/// the widest basin of the gaits tried (0.03, 0.0504, 0.07 rad on the hills terrain).
pub const DEFAULT_GAIT_SLOPE: f64 = 0.0504;

impl TerrainWalker<KneedWalkerCpg> {
    /// The `kneed-walker-terrain` model from a validated parameter set of
    /// [`KNEED_WALKER_TERRAIN_PARAMS`] and a terrain.
    pub fn from_params(p: &Params, terrain: Terrain) -> Self {
        let mut cpg = Params::defaults("kneed-walker-cpg", KNEED_WALKER_CPG_PARAMS);
        for spec in KNEED_WALKER_CPG_PARAMS {
            // The same table entries (but the slope), so the values are in range.
            if let Ok(v) = p.try_get(spec.key) {
                let _ = cpg.set(spec.key, v);
            }
        }
        let walker = KneedWalkerCpg::from_params(&cpg);
        let gait_slope = p.get("gait_slope");
        let policy = if p.get("look_ahead") < 0.5 {
            OffsetPolicy::Passive
        } else if p.get("capture") >= 0.5 {
            OffsetPolicy::capture(
                &Self::entrained_gait(&walker, gait_slope),
                gait_slope,
                p.get("capture_rate_gain"),
                p.get("capture_max_change"),
            )
        } else {
            OffsetPolicy::LookAhead {
                gait_slope,
                distance: p.get("look_ahead_distance"),
            }
        };
        Self::new(walker, terrain, policy)
    }

    /// The entrained cycle of `walker` on `gait_slope` just after a heel strike (its
    /// full state), found by Newton on the step map from the stored fixed points
    /// ([`KneedWalkerCpg::default_initial`], interpolated in the slope); that guess when
    /// the search fails (with the default gains it succeeds from 0 to 0.1 rad; below 0
    /// the extrapolated guess falls before the section).
    pub fn entrained_gait(walker: &KneedWalkerCpg, gait_slope: f64) -> Vec<f64> {
        let on_gait = walker.with_walker(KneedWalker {
            slope: gait_slope,
            ..*walker.walker()
        });
        let (_, guess) = on_gait.default_initial();
        // Tight enough that the map's rounding noise stays below Newton's 1e-10 residual
        // (at rtol 1e-9 the search stalls near 2e-9 on every slope and the guess was kept).
        let options = SimOptions {
            t_max: 1e4,
            ..SimOptions::with_method(crate::integrate::Method::dop853(1e-11))
        };
        let free = crate::models::walker_cpg::STEP_MAP_FREE;
        let y: Vec<f64> = free.iter().map(|&i| guess[i]).collect();
        on_gait
            .step_map(&guess, options)
            .and_then(|m| m.fixed_point(&y, &crate::analysis::NewtonOptions::default()))
            .map(|fp| fp.x)
            .unwrap_or(guess)
    }

    /// A start on the entrained gait of the policy's gait slope (the terrain's slope at
    /// 0 without the controller), rotated onto the terrain at path distance 0.
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let gait_slope = self.policy.gait_slope().unwrap_or(match self.policy {
            OffsetPolicy::Fixed { offset } => self.terrain.slope_at(0.0) + offset,
            _ => self.terrain.slope_at(0.0),
        });
        let on_gait = self.walker.with_walker(KneedWalker {
            slope: gait_slope,
            ..*self.walker.walker()
        });
        let (mode, gait) = on_gait.default_initial();
        (mode, self.start(&gait, 0.0))
    }
}

/// The largest slope change (rad, to 1 mrad) at a corner that `walker` survives with the
/// look-ahead offset of `gait_slope`, starting on `gait` (its cycle just after a heel
/// strike on that slope, see [`TerrainWalker::start`]): two segments of 2.5 m, the second
/// `sign · d` steeper (`sign = 1`) or shallower (`-1`) than `gait_slope`, walked for 36
/// steps; bisection on `d` in `[0, 0.3]`. A measure of the basin the offset leaves the
/// walker at a slope change (thesis 6.4.2: "the basins of attraction provided by
/// entrainment is already big enough").
pub fn largest_slope_change<S: TerrainPlant + Clone>(
    walker: &S,
    gait: &[f64],
    gait_slope: f64,
    sign: f64,
    options: SimOptions,
) -> f64 {
    let policy = OffsetPolicy::LookAhead {
        gait_slope,
        distance: 0.0,
    };
    largest_slope_change_with(walker, gait, policy, sign, 0.3, options)
}

/// [`largest_slope_change`] under any policy rotating a gait, bisecting on `d` in
/// `[0, up_to]` (the corner is `sign · d` away from the policy's gait slope; 0 for a
/// policy without one; within 1e-3 of `up_to` when the walker survives that too).
pub fn largest_slope_change_with<S: TerrainPlant + Clone>(
    walker: &S,
    gait: &[f64],
    policy: OffsetPolicy,
    sign: f64,
    up_to: f64,
    options: SimOptions,
) -> f64 {
    let Some(gait_slope) = policy.gait_slope() else {
        return 0.0;
    };
    crate::analysis::bisect(0.0, up_to, 1e-3, |d| {
        Terrain::steps(&[gait_slope, gait_slope + sign * d], 2.5)
            .map(|t| {
                let tw = TerrainWalker::new(walker.clone(), t, policy);
                tw.crosses(&tw.start(gait, 0.0), 36, options)
            })
            .unwrap_or(false)
    })
}

/// The registry's entry for `kneed-walker-terrain` (its steps depend on where on the
/// terrain the walker is: no one cycle).
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "kneed-walker-terrain",
    title: "entrained kneed walker on terrain, look-ahead offset controller (thesis 6.4.2)",
    params: KNEED_WALKER_TERRAIN_PARAMS,
    dof: Some(3),
    motion: Motion::Walk,
    ground: Ground::Terrain,
    scenarios: &[
        (
            "kneed-walker-terrain",
            include_str!("../../../scenarios/kneed-walker-terrain.toml"),
        ),
        (
            "kneed-walker-terrain-steps",
            include_str!("../../../scenarios/kneed-walker-terrain-steps.toml"),
        ),
        (
            "kneed-walker-terrain-steps-up",
            include_str!("../../../scenarios/kneed-walker-terrain-steps-up.toml"),
        ),
    ],
    build: |p, terrain| {
        let terrain = terrain.cloned().unwrap_or_else(Terrain::hills);
        Ok(Box::new(TerrainWalker::<KneedWalkerCpg>::from_params(
            p, terrain,
        )))
    },
    initial: |p, terrain| {
        let terrain = terrain.cloned().unwrap_or_else(Terrain::hills);
        TerrainWalker::<KneedWalkerCpg>::from_params(p, terrain).default_initial()
    },
    cycle: crate::models::without_cycle,
    symmetry: crate::models::Symmetries::TIME_SHIFT,
};

impl Model for TerrainWalker<KneedWalkerCpg> {
    fn pushed(&self, mode: Mode, x: &[f64], delta_velocity: &[f64]) -> Result<Vec<f64>, Error> {
        kneed_pushed(self, mode, x, delta_velocity)
    }
    fn kind(&self) -> ModelKind {
        ModelKind::KneedWalkerTerrain
    }
    fn cpg_output(&self, x: &[f64]) -> Option<(&'static str, f64)> {
        Some(("CPG output: hip torque (N m)", self.walker.hip_torque(x)))
    }
    /// The walker's energy (the CPG has none; the potential is in world angles).
    fn energy(&self, mode: Mode, x: &[f64]) -> Option<f64> {
        Some(Invariants::energy(self.walker.walker(), mode, &x[..8]))
    }
    fn draw(&self, mode: Mode, x: &[f64], _u: &[f64]) -> Drawing {
        self.draw_at(mode, x)
    }
    fn check_state(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        self.check_initial(mode, x)
    }
    fn phase_pairs(&self) -> Vec<(usize, usize)> {
        self.walker.walker().phase_pairs()
    }
    fn terrain(&self) -> Option<&Terrain> {
        Some(&self.terrain)
    }
}
