//! The kneed walker walking a [`Terrain`] of slope segments with a look-ahead offset
//! controller (thesis 6.4.2, fig. 6.41-6.45).
//!
//! ```text
//!   terrain: segments (length ℓ_i along the surface, slope γ_i > 0 downhill) laid end to
//!            end from path distance 0; slope_at(s) is the slope of the segment holding s
//!            (the first before 0, the last past the end)
//!
//!   walker state [q1, q2, q3, q̇1, q̇2, q̇3, x_foot, step_time, (CPG state), γ, b]:
//!     γ = the ground slope of this step = slope_at(x_foot) at the stance foot
//!     b = the offset of this step (the controller's choice at the heel strike)
//!   flow:    the kneed walker's, with u += N(q) - N(q - b)   (uniform offset, exact on a
//!            constant slope: crate::models::walker_actions)
//!   guards:  the kneed walker's on the ground line of slope γ through the stance foot
//!   heel strike: the kneed walker's reset (x_foot += step), then
//!            γ⁺ = slope_at(x_foot⁺),  b⁺ = policy(terrain, x_foot⁺)
//!   look-ahead policy: b⁺ = γ_gait - mean slope over [x_foot⁺, x_foot⁺ + d]
//!                     (d = 0: the slope of the step just starting)
//!   capture policy:    b⁺ = q1⁺ - q1* + k (q̇1⁺ - q̇1*), within Δ of the last b
//!                     (q1*, q̇1*: the gait's post-strike stance angle and rate)
//! ```
//!
//! **The ground model is per step**: the swing foot lands on the line of slope `γ` through
//! the stance foot, the slope under the stance foot at the heel strike that began the
//! step (a segment boundary is felt one step late, never in mid-swing). The walker is the
//! unchanged [`KneedWalker`] evaluated with the step's slope (its slope enters only the
//! guards, the hip-height check and the leg placement; gravity `N(q)` is in world angles).
//! `x_foot` is the distance walked along the path (the sum of step lengths along each
//! step's ground line).
//!
//! **The controller** (thesis 6.4.2): "the offset action remains constant when the slope
//! is constant. During slope transitions, the controller looks ahead and sets offset
//! parameter according to the slope of next step". On a constant slope the walker is
//! exactly the passive gait of `γ_gait` rotated by `b = γ_gait - γ`. At a transition the
//! post-strike state lies on the old slope's rotated cycle, which is off the new one by
//! the slope change (in all three angles); the passive basin absorbs it within a few steps
//! or the walker falls. The thesis relies on its CPG's larger basin here: the walker is
//! any [`TerrainPlant`], the passive [`KneedWalker`] or the entrained [`KneedWalkerCpg`]
//! (the registry model `kneed-walker-terrain`, eq. 6.6: `D u_o + u_1`). The largest
//! slope change at a corner each survives (gait of 0.0504 rad; tests/
//! thesis_6_4_terrain_cpg.rs): passive 0.026 rad towards steeper and 0.078 towards
//! shallower, entrained 0.052 and 0.127. The entrained walker crosses the thesis's
//! 0.4, 0.28, 0.17, 0.08 rad; in the other order (changes of 0.09-0.12 rad towards
//! steeper) it falls at the first corner.
//!
//! **The capture controller** ([`OffsetPolicy::Capture`]; the thesis: "basin of
//! attraction of the walking limit cycle is transformed to capture the current state
//! ... More complex control method can be designed"). The offset is a rotation of the
//! virtual vertical (gravity enters as `N(q - b)`), so it can be chosen from the state
//! rather than from the terrain: at each heel strike `b⁺ = q1⁺ - q1*` puts the gait's
//! post-strike stance angle on the state's (the rotated cycle nearest the state in the
//! stance angle), and `+ k (q̇1⁺ - q̇1*)` trims the energy (a stance leg faster than the
//! gait's gets a shallower effective slope `γ + b`, which feeds less energy per step).
//! On a constant slope the rotated gait is its fixed point (`b = γ_gait - γ`). Why not
//! the look-ahead's jump or a slow ramp: with the walker on the old rotated cycle, the
//! look-ahead jumps the virtual vertical by the slope change (0.09 rad is outside the
//! entrained basin of 0.052), and keeping the old offset puts the walker on an
//! effective slope 0.09-0.12 rad steeper than its gait, where the entrained walker has
//! no gait beyond about 0.1 rad (it falls on the second step; ramps of 0.0025-0.03 rad
//! per step, with look-ahead distances up to 3 m, fell as well when the controller was
//! designed: these ramp runs are not repeated by the tests). The capture lets the
//! first step on the new slope happen at the old offset, reads its outcome in `q1⁺`
//! and then rotates by about twice the slope change in one step (0.18-0.24 rad on the
//! thesis's terrain). With `k = 0.3 s` (the walker crosses in both orders at 0.2, 0.3
//! and 0.4 s, and not with `k = 0` towards steeper: tests/thesis_6_4_terrain_cpg.rs)
//! the entrained walker takes single corners of 0.159 rad towards steeper and 0.194
//! towards shallower, and crosses the thesis's terrain in both orders; the passive
//! walker takes 0.129 and 0.127 but falls on the thesis's terrain towards steeper (at
//! 0.3 s in `moit reproduce`'s 6.4.2 rows; at every gain from 0 to 1 s tried when the
//! controller was designed). After a corner the step length is within 5% in 2-5 strikes,
//! the state within 1e-3 of the rotated cycle in 14-22 (the tail is the gait's own slowest
//! multiplier, about 0.75).
//!
//! ```
//! use moit_core::models::{KneedWalkerCpg, ModelKind};
//! use moit_core::scenario::Scenario;
//! use moit_core::models::terrain_walker::{OffsetPolicy, TerrainWalker};
//! use moit_core::terrain::Terrain;
//!
//! // The registry model on the thesis's non-smooth terrain, from its scenario file.
//! let s = Scenario::builtin("kneed-walker-terrain-steps").unwrap();
//! let tw = TerrainWalker::new(
//!     KneedWalkerCpg::from_params(&ModelKind::KneedWalkerCpg.default_params()),
//!     s.terrain.clone().unwrap(),
//!     OffsetPolicy::LookAhead { gait_slope: 0.0504, distance: 0.0 },
//! );
//! let walk = tw.walk(&s.initial, 30, s.sim).unwrap();
//! assert!(!walk.fell());
//! assert!(walk.steps[29].x_foot > 6.0); // past the second corner
//!
//! // The other order (each change steeper) with the capture controller, selected by the
//! // registry model's `capture` parameter.
//! let mut s = s.clone();
//! s.set("capture=1").unwrap();
//! let mut steeper = s.terrain.clone().unwrap();
//! steeper.segments.reverse();
//! let tw = TerrainWalker::<KneedWalkerCpg>::from_params(&s.params, steeper);
//! assert!(matches!(tw.policy, OffsetPolicy::Capture { .. }));
//! let (_, x0) = tw.default_initial();
//! let walk = tw.walk(&x0, 30, s.sim).unwrap();
//! assert!(!walk.fell());
//! assert!(walk.steps[29].x_foot > 9.0); // on the 0.4 rad segment
//! ```

mod model;
mod policy;

pub(crate) use model::INFO;
pub use model::{
    DEFAULT_CAPTURE_MAX_CHANGE, DEFAULT_CAPTURE_RATE_GAIN, DEFAULT_GAIT_SLOPE,
    KNEED_WALKER_TERRAIN_PARAMS, largest_slope_change, largest_slope_change_with,
};
pub use policy::{OffsetPolicy, TerrainPlant};

use std::borrow::Cow;

use crate::Error;
use crate::hybrid::{FlowConstants, HybridSystem, Jump, Mode, delegate_hybrid_methods};
use crate::models::KneedWalker;
use crate::pose::{Drawing, Role, v2};
use crate::sim::{Outcome, SimOptions, Simulation};
use crate::terrain::Terrain;

/// The kneed walker (passive, or entrained by its CPG: any [`TerrainPlant`]) on a
/// [`Terrain`] under an [`OffsetPolicy`] (see the module docs). The state is the plant's
/// followed by the step's slope and offset ([`TerrainWalker::slope_index`]).
#[derive(Debug, Clone)]
pub struct TerrainWalker<S = KneedWalker> {
    /// The walker (its `slope` is ignored: each step uses the terrain's).
    pub walker: S,
    /// The terrain.
    pub terrain: Terrain,
    /// The offset controller.
    pub policy: OffsetPolicy,
}

/// Index of the step's ground slope in the passive [`TerrainWalker`]'s state (in general
/// [`TerrainWalker::slope_index`]).
pub const SLOPE: usize = 8;
/// Index of the step's offset in the passive [`TerrainWalker`]'s state (in general
/// [`TerrainWalker::offset_index`]).
pub const OFFSET: usize = 9;

/// One step of a terrain walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Stance foot's path distance at the start of the step (m).
    pub x_foot: f64,
    /// Ground slope of the step (rad).
    pub slope: f64,
    /// Offset of the step (rad).
    pub offset: f64,
    /// Step length along the step's ground line (m).
    pub length: f64,
    /// Step duration (s).
    pub duration: f64,
    /// `q1` just after the heel strike that ends the step (rad).
    pub q1_after: f64,
    /// `q̇1` just after it (rad/s).
    pub q1_dot_after: f64,
}

/// The result of [`TerrainWalker::walk`].
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// The completed steps.
    pub steps: Vec<StepRecord>,
    /// Why the walk ended (`None`: the requested number of steps was taken).
    pub outcome: Option<Outcome>,
    /// The state at the end.
    pub end: Vec<f64>,
}

impl Walk {
    /// Whether the walker fell (or otherwise failed) before taking the requested steps.
    pub fn fell(&self) -> bool {
        self.outcome.is_some()
    }
}

impl<S: TerrainPlant> TerrainWalker<S> {
    /// The terrain walker of `walker` on `terrain` under `policy`.
    pub fn new(walker: S, terrain: Terrain, policy: OffsetPolicy) -> Self {
        Self {
            walker,
            terrain,
            policy,
        }
    }

    /// Index of the step's ground slope in the state (after the plant's components).
    pub fn slope_index(&self) -> usize {
        self.walker.dim()
    }

    /// Index of the step's offset in the state.
    pub fn offset_index(&self) -> usize {
        self.walker.dim() + 1
    }

    /// The walker with this step's slope.
    fn at(&self, x: &[f64]) -> KneedWalker {
        KneedWalker {
            slope: x[self.slope_index()],
            ..*self.walker.walker()
        }
    }

    fn walker_input(&self, t: f64, x: &[f64], u: &[f64]) -> [f64; 3] {
        let mut v = [0.0; 3];
        self.walker.walker_input(t, x, u, &mut v);
        v
    }

    /// The walker with this step's slope, its part of the state and its torques, for
    /// [`delegate_hybrid_methods`]'s `via`.
    fn with_walker<R>(
        &self,
        _mode: Mode,
        t: f64,
        x: &[f64],
        u: &[f64],
        f: impl FnOnce(&KneedWalker, &[f64], &[f64]) -> R,
    ) -> R {
        let v = self.walker_input(t, x, u);
        f(&self.at(x), &x[..8], &v)
    }

    /// The start of a walk from a gait `gait` just after a heel strike (the plant's
    /// state, or at least its `[q1, q2, q3, q̇1, q̇2, q̇3]`; components past `step_time`,
    /// such as the CPG's, are copied) with the stance foot at path distance `x_foot`: the
    /// stance angle rotated by the policy's offset there, the rates kept, the swing leg
    /// on the local ground.
    pub fn start(&self, gait: &[f64], x_foot: f64) -> Vec<f64> {
        let n = self.walker.dim();
        let slope = self.terrain.slope_at(x_foot);
        let b = self.policy.offset(&self.terrain, x_foot);
        let mut x = vec![0.0; n + 2];
        let k = gait.len().min(n);
        x[..k].copy_from_slice(&gait[..k]);
        // The gait's stance angle rotated by b; the swing leg on the step's ground
        // (q2 = -2 slope - q1: the gait's own q2 + b when b matches the slope).
        x[0] = gait[0] + b;
        x[1] = -2.0 * slope - x[0];
        x[2] = x[1];
        x[5] = x[4];
        x[6] = x_foot;
        x[7] = 0.0;
        x[n] = slope;
        x[n + 1] = b;
        x
    }

    /// Walk `steps` heel strikes from `x0` (mode knee-free), or until the walker falls.
    pub fn walk(&self, x0: &[f64], steps: usize, options: SimOptions) -> Result<Walk, Error> {
        let mut sim = Simulation::new(self, KneedWalker::KNEE_FREE, x0, options)?;
        let (si, oi) = (self.slope_index(), self.offset_index());
        let mut records = Vec::with_capacity(steps);
        let mut t_prev = 0.0;
        let mut before = x0.to_vec();
        while records.len() < steps {
            let t_limit = sim.time() + self.walker.walker().max_step_time + 1.0;
            match sim.run_to_event(t_limit, &mut (), KneedWalker::is_heel_strike) {
                Ok(t) => {
                    let x = sim.state();
                    records.push(StepRecord {
                        x_foot: before[6],
                        slope: before[si],
                        offset: before[oi],
                        length: x[6] - before[6],
                        duration: t - t_prev,
                        q1_after: x[0],
                        q1_dot_after: x[3],
                    });
                    t_prev = t;
                    before = x.to_vec();
                }
                Err(outcome) => {
                    return Ok(Walk {
                        steps: records,
                        outcome: Some(outcome),
                        end: sim.state().to_vec(),
                    });
                }
            }
        }
        Ok(Walk {
            steps: records,
            outcome: None,
            end: sim.state().to_vec(),
        })
    }

    /// Whether the walker takes `steps` steps from `x0` without falling (a failed start
    /// counts as a fall).
    pub fn crosses(&self, x0: &[f64], steps: usize, options: SimOptions) -> bool {
        self.walk(x0, steps, options).is_ok_and(|w| !w.fell())
    }

    /// The configuration in world coordinates: the walker drawn with its stance foot on
    /// the terrain at `x_foot`, and the terrain's segments near it.
    pub fn draw_at(&self, mode: Mode, x: &[f64]) -> Drawing {
        let w = self.at(x);
        let mut d = w.draw_at(mode, &x[..8]);
        let (sg, cg) = w.slope.sin_cos();
        let (fx, fy) = self.terrain.point_at(x[6]);
        let shift = v2(fx - x[6] * cg, fy + x[6] * sg);
        d.segments.retain(|s| s.role != Role::Ground);
        for s in &mut d.segments {
            s.a += shift;
            s.b += shift;
        }
        for c in &mut d.discs {
            c.center += shift;
        }
        d.focus += shift;
        // The ground from a few leg lengths behind to a few ahead, with every corner.
        let l = w.leg_length();
        let (from, to) = (x[6] - 4.0 * l, x[6] + 6.0 * l);
        let mut s = from;
        let mut start = 0.0;
        let mut corners = Vec::new();
        for seg in &self.terrain.segments {
            start += seg.length;
            if start > from && start < to {
                corners.push(start);
            }
        }
        for c in corners.into_iter().chain(std::iter::once(to)) {
            let (a, b) = (self.terrain.point_at(s), self.terrain.point_at(c));
            d.line(v2(a.0, a.1), v2(b.0, b.1), Role::Ground);
            s = c;
        }
        d
    }

    /// Check an initial state: its length, the walker's own check on the step's slope.
    pub fn check_initial(&self, mode: Mode, x: &[f64]) -> Result<(), Error> {
        let n = self.walker.dim() + 2;
        if x.len() != n {
            return Err(Error::Dimension {
                field: "initial".into(),
                expected: n,
                got: x.len(),
            });
        }
        self.at(x).check_initial(mode, &x[..8])
    }
}

impl<S: TerrainPlant> HybridSystem for TerrainWalker<S> {
    delegate_hybrid_methods!(|s| s.walker => input_name, mode_count, mode_name, guards);
    delegate_hybrid_methods!(via with_walker => guard, check);
    fn dim(&self) -> usize {
        self.walker.dim() + 2
    }
    fn input_dim(&self) -> usize {
        3
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        let n = self.walker.dim();
        if i == n {
            "slope".into()
        } else if i == n + 1 {
            "offset".into()
        } else {
            self.walker.state_name(i)
        }
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.flow_prepared(mode, &self.flow_constants(mode), t, x, u, dx)
    }
    fn flow_constants(&self, mode: Mode) -> FlowConstants {
        self.walker.flow_constants(mode)
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        let n = self.walker.dim();
        let b = x[n + 1];
        let mut v = [0.0; 3];
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = u.get(k).copied().unwrap_or(0.0);
        }
        if b != 0.0 {
            // The offset action u = N(q) - N(q - b) (crate::models::walker_actions);
            // gravity is in world angles, so it does not depend on the step's slope.
            let w = self.walker.walker();
            let g = w.gravity_in(mode, &x[..3]);
            let gb = w.gravity_in(mode, &[x[0] - b, x[1] - b, x[2] - b]);
            for k in 0..3 {
                v[k] += g[k] - gb[k];
            }
        }
        // The walker's flow does not read its slope either (only guards and resets do).
        self.walker
            .flow_prepared(mode, k, t, &x[..n], &v, &mut dx[..n]);
        dx[n] = 0.0;
        dx[n + 1] = 0.0;
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        // Everything past the walker's eight components (the CPG's state, the slope and
        // the offset) passes through the strike; the slope and offset are then set anew.
        xp.copy_from_slice(x);
        let jump = self.with_walker(mode, t, x, u, |w, x, v| {
            w.reset(mode, index, t, x, v, &mut xp[..8])
        });
        if KneedWalker::is_heel_strike(mode, index) && matches!(jump, Jump::To(_)) {
            let n = self.walker.dim();
            xp[n] = self.terrain.slope_at(xp[6]);
            xp[n + 1] = self.policy.next_offset(&self.terrain, xp, x[n + 1]);
        }
        jump
    }
}
