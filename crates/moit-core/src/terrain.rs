//! Terrain made of slope segments, and the kneed walker walking it with a look-ahead
//! offset controller (thesis 6.4.2, fig. 6.41-6.45).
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
//! use moit_core::terrain::{OffsetPolicy, Terrain, TerrainWalker};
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

use std::borrow::Cow;

use crate::Error;
use crate::compose::Coupling;
use crate::hybrid::{FlowConstants, HybridSystem, Jump, Mode, delegate_hybrid_methods};
use crate::models::{KNEED_WALKER_CPG_PARAMS, KneedWalker, KneedWalkerCpg};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};
use crate::sim::{Outcome, SimOptions, Simulation};

/// One straight piece of terrain.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Length along the surface (m, > 0).
    pub length: f64,
    /// Slope (rad, > 0 downhill in the walking direction, |slope| < π/4).
    pub slope: f64,
}

/// Terrain: slope segments end to end along the walking path.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// The segments, in walking order.
    pub segments: Vec<Segment>,
}

impl Terrain {
    /// A validated terrain (at least one segment; lengths positive and finite; slopes
    /// finite and below π/4 in magnitude).
    pub fn new(segments: Vec<Segment>) -> Result<Self, Error> {
        if segments.is_empty() {
            return Err(Error::Invalid {
                field: "terrain.segments".into(),
                message: "need at least one segment".into(),
            });
        }
        for (i, s) in segments.iter().enumerate() {
            if !(s.length.is_finite() && s.length > 0.0) {
                return Err(Error::OutOfRange {
                    field: format!("terrain.segments[{i}].length"),
                    value: s.length,
                    range: "(0, inf) m".into(),
                });
            }
            if !(s.slope.is_finite() && s.slope.abs() < std::f64::consts::FRAC_PI_4) {
                return Err(Error::OutOfRange {
                    field: format!("terrain.segments[{i}].slope"),
                    value: s.slope,
                    range: "(-pi/4, pi/4) rad".into(),
                });
            }
        }
        Ok(Self { segments })
    }

    /// One constant slope.
    pub fn constant(slope: f64, length: f64) -> Result<Self, Error> {
        Self::new(vec![Segment { length, slope }])
    }

    /// Piecewise constant slopes, each `length` long (thesis fig. 6.44: 0.08, 0.17, 0.28,
    /// 0.4 rad).
    pub fn steps(slopes: &[f64], length: f64) -> Result<Self, Error> {
        Self::new(
            slopes
                .iter()
                .map(|&slope| Segment { length, slope })
                .collect(),
        )
    }

    /// A continuously varying slope `slope(s)` sampled at the midpoints of `n` segments
    /// over `length` (thesis fig. 6.41-6.43).
    pub fn sampled(slope: impl Fn(f64) -> f64, length: f64, n: usize) -> Result<Self, Error> {
        let h = length / n.max(1) as f64;
        Self::new(
            (0..n.max(1))
                .map(|i| Segment {
                    length: h,
                    slope: slope((i as f64 + 0.5) * h),
                })
                .collect(),
        )
    }

    /// Total length (m).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// Index of the segment holding path distance `s` (the first before 0, the last past
    /// the end).
    pub fn segment_at(&self, s: f64) -> usize {
        let mut end = 0.0;
        for (i, seg) in self.segments.iter().enumerate() {
            end += seg.length;
            if s < end {
                return i;
            }
        }
        self.segments.len() - 1
    }

    /// Slope at path distance `s` (rad).
    pub fn slope_at(&self, s: f64) -> f64 {
        self.segments[self.segment_at(s)].slope
    }

    /// Mean slope over the path interval `[from, to]` (rad; the slope at `from` when the
    /// interval is empty).
    pub fn mean_slope(&self, from: f64, to: f64) -> f64 {
        if to <= from {
            return self.slope_at(from);
        }
        let (mut start, mut sum) = (0.0, 0.0);
        let last = self.segments.len() - 1;
        for (i, seg) in self.segments.iter().enumerate() {
            let lo = if i == 0 { f64::NEG_INFINITY } else { start };
            let hi = if i == last {
                f64::INFINITY
            } else {
                start + seg.length
            };
            let overlap = to.min(hi) - from.max(lo);
            if overlap > 0.0 {
                sum += overlap * seg.slope;
            }
            start += seg.length;
        }
        sum / (to - from)
    }

    /// The surface point at path distance `s` in world coordinates `(X, Y)`, Y up, the
    /// path starting at the origin (beyond either end the end segments continue).
    pub fn point_at(&self, s: f64) -> (f64, f64) {
        let (mut x, mut y, mut start) = (0.0, 0.0, 0.0);
        let last = self.segments.len() - 1;
        for (i, seg) in self.segments.iter().enumerate() {
            if s < start + seg.length || i == last || s < 0.0 {
                let d = s - start;
                return (x + d * seg.slope.cos(), y - d * seg.slope.sin());
            }
            x += seg.length * seg.slope.cos();
            y -= seg.length * seg.slope.sin();
            start += seg.length;
        }
        (x, y)
    }
}

/// How the terrain walker chooses the offset `b` of each step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "policy", rename_all = "kebab-case", deny_unknown_fields)]
pub enum OffsetPolicy {
    /// No control: the passive walker.
    Passive,
    /// The same offset on every step (rad).
    Fixed {
        /// Offset `b` (rad).
        offset: f64,
    },
    /// Thesis 6.4.2: at every heel strike, `b = gait_slope - mean slope over
    /// [x_foot, x_foot + distance]` (`distance = 0`: the slope of the step that starts).
    LookAhead {
        /// Slope of the passive gait walked everywhere (rad).
        gait_slope: f64,
        /// How far ahead of the new stance foot the controller averages the slope (m).
        /// With a few step lengths, a slope change is spread over several steps, each
        /// moving the state by a fraction of it.
        distance: f64,
    },
    /// The capture controller (thesis 6.4.2: "basin of attraction of the walking limit
    /// cycle is transformed to capture the current state"): at every heel strike the
    /// offset is the rotation that puts the gait's post-strike stance angle on the
    /// state's, `b = q1⁺ - stance_angle`, corrected by the stance rate error,
    /// `+ rate_gain (q̇1⁺ - stance_rate)`, and kept within `max_change` of the last
    /// step's offset. It reads the state, not the terrain: on a constant slope `γ` the
    /// gait rotated by `gait_slope - γ` is its fixed point; after a corner the walker's
    /// own step on the new ground shows the change in `q1⁺` and the offset follows it
    /// (see the module docs).
    Capture {
        /// Slope of the gait walked everywhere (rad): where [`TerrainWalker::start`]
        /// puts the walker (`b = gait_slope - slope`).
        gait_slope: f64,
        /// The gait's `q1` just after a heel strike, in its own frame (rad).
        stance_angle: f64,
        /// The gait's `q̇1` just after a heel strike (rad/s).
        stance_rate: f64,
        /// Offset per unit of stance rate error (s): a step that starts faster than the
        /// gait (`q̇1⁺ < stance_rate`) gets a shallower effective slope.
        rate_gain: f64,
        /// Largest change of the offset from one step to the next (rad).
        max_change: f64,
    },
}

impl OffsetPolicy {
    /// The offset for a step whose stance foot is at `x_foot`.
    pub fn offset(&self, terrain: &Terrain, x_foot: f64) -> f64 {
        match *self {
            OffsetPolicy::Passive => 0.0,
            OffsetPolicy::Fixed { offset } => offset,
            OffsetPolicy::LookAhead {
                gait_slope,
                distance,
            } => gait_slope - terrain.mean_slope(x_foot, x_foot + distance),
            OffsetPolicy::Capture { gait_slope, .. } => gait_slope - terrain.slope_at(x_foot),
        }
    }

    /// The offset for the step that starts just after a heel strike, from the
    /// post-strike state `x` (`[q1, q2, q3, q̇1, q̇2, q̇3, x_foot, ..]`) and the offset
    /// `previous` of the step that ended (every policy but [`OffsetPolicy::Capture`]
    /// reads only the stance foot's position `x[6]`).
    pub fn next_offset(&self, terrain: &Terrain, x: &[f64], previous: f64) -> f64 {
        match *self {
            OffsetPolicy::Capture {
                stance_angle,
                stance_rate,
                rate_gain,
                max_change,
                ..
            } => {
                let capture = x[0] - stance_angle + rate_gain * (x[3] - stance_rate);
                if !capture.is_finite() {
                    return previous; // nothing to capture: the offset stays put
                }
                // clamp would panic on a negative or NaN bound; min/max do not, and a
                // negative or NaN bound is read as 0 (the offset then stays put).
                let m = max_change.max(0.0);
                capture.min(previous + m).max(previous - m)
            }
            _ => self.offset(terrain, x[6]),
        }
    }

    /// The capture policy around the gait `gait` of `gait_slope` (its state just after a
    /// heel strike, in its own frame: `gait[0] = q1`, `gait[3] = q̇1`).
    pub fn capture(gait: &[f64], gait_slope: f64, rate_gain: f64, max_change: f64) -> Self {
        OffsetPolicy::Capture {
            gait_slope,
            stance_angle: gait.first().copied().unwrap_or(0.0),
            stance_rate: gait.get(3).copied().unwrap_or(0.0),
            rate_gain,
            max_change,
        }
    }

    /// The slope of the gait the policy rotates (`None` for the passive and fixed ones).
    pub fn gait_slope(&self) -> Option<f64> {
        match *self {
            OffsetPolicy::LookAhead { gait_slope, .. }
            | OffsetPolicy::Capture { gait_slope, .. } => Some(gait_slope),
            OffsetPolicy::Passive | OffsetPolicy::Fixed { .. } => None,
        }
    }
}

/// A system whose first eight state components are the kneed walker's
/// `[q1, q2, q3, q̇1, q̇2, q̇3, x_foot, step_time]` and whose modes, guards and resets are
/// the walker's: the passive [`KneedWalker`] and the entrained [`KneedWalkerCpg`]. The
/// terrain walker evaluates the walker's guards and resets on each step's slope.
pub trait TerrainPlant: HybridSystem {
    /// The kneed walker inside (its `slope` is replaced by each step's).
    fn walker(&self) -> &KneedWalker;
    /// The walker's joint torques at `(t, x)` when the system's own input is `u_ext`
    /// (what the walker's guards, resets and checks see).
    fn walker_input(&self, t: f64, x: &[f64], u_ext: &[f64], u: &mut [f64; 3]);
}

impl TerrainPlant for KneedWalker {
    fn walker(&self) -> &KneedWalker {
        self
    }
    fn walker_input(&self, _t: f64, _x: &[f64], u_ext: &[f64], u: &mut [f64; 3]) {
        for (a, b) in u.iter_mut().zip(u_ext) {
            *a = *b;
        }
    }
}

impl TerrainPlant for KneedWalkerCpg {
    fn walker(&self) -> &KneedWalker {
        KneedWalkerCpg::walker(self)
    }
    fn walker_input(&self, t: f64, x: &[f64], u_ext: &[f64], u: &mut [f64; 3]) {
        let s = &self.system;
        s.coupling.plant_input(
            t,
            &x[..8],
            &x[KneedWalkerCpg::OSC..KneedWalkerCpg::OSC + 4],
            u,
        );
        for (a, b) in u.iter_mut().zip(u_ext) {
            *a += *b;
        }
    }
}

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

/// Parameter table of the `kneed-walker-terrain` model: the entrained walker's
/// ([`crate::models::KNEED_WALKER_CPG_PARAMS`]; its `slope` is replaced by the terrain's)
/// and the look-ahead offset controller's (applied from the next heel strike, so live).
pub const KNEED_WALKER_TERRAIN_PARAMS: &[ParamSpec] = &[
    KNEED_WALKER_CPG_PARAMS[0],
    KNEED_WALKER_CPG_PARAMS[1],
    KNEED_WALKER_CPG_PARAMS[2],
    KNEED_WALKER_CPG_PARAMS[3],
    KNEED_WALKER_CPG_PARAMS[4],
    KNEED_WALKER_CPG_PARAMS[5],
    KNEED_WALKER_CPG_PARAMS[6],
    KNEED_WALKER_CPG_PARAMS[8],
    KNEED_WALKER_CPG_PARAMS[9],
    KNEED_WALKER_CPG_PARAMS[10],
    KNEED_WALKER_CPG_PARAMS[11],
    KNEED_WALKER_CPG_PARAMS[12],
    KNEED_WALKER_CPG_PARAMS[13],
    KNEED_WALKER_CPG_PARAMS[14],
    KNEED_WALKER_CPG_PARAMS[15],
    KNEED_WALKER_CPG_PARAMS[16],
    KNEED_WALKER_CPG_PARAMS[17],
    KNEED_WALKER_CPG_PARAMS[18],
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

impl Terrain {
    /// The default terrain of the `kneed-walker-terrain` model: 2 m segments over two
    /// hills, from Chen's slope down to level, up 0.06 rad and down 0.09 rad, changes of
    /// 0.03 rad between segments (which the entrained walker absorbs and the passive
    /// one, whose basin takes 0.027 rad towards steeper, does not).
    pub fn hills() -> Self {
        let slopes = [
            0.0504, 0.03, 0.0, -0.03, -0.06, -0.03, 0.0, 0.03, 0.06, 0.09, 0.06, 0.03, 0.0,
        ];
        Self {
            segments: slopes
                .iter()
                .map(|&slope| Segment { length: 2.0, slope })
                .collect(),
        }
    }
}

impl Terrain {
    /// Named terrains for fronts to offer (the app's terrain editor): the default hills,
    /// the thesis's non-smooth terrain (fig. 6.44, 3 m each), a continuously varying
    /// slope (fig. 6.41: `0.1 sin(2π s / 10 m)` in 0.5 m segments) and level ground.
    pub fn presets() -> Vec<(&'static str, Terrain)> {
        let tau = 2.0 * std::f64::consts::PI;
        let level = Segment {
            length: 10.0,
            slope: 0.0,
        };
        let mut presets = vec![("hills", Self::hills())];
        if let Ok(t) = Self::steps(&[0.4, 0.28, 0.17, 0.08], 3.0) {
            presets.push(("thesis fig. 6.44: 0.4, 0.28, 0.17, 0.08 rad", t));
        }
        if let Ok(t) = Self::sampled(|s| 0.1 * (tau * s / 10.0).sin(), 30.0, 60) {
            presets.push(("varying: 0.1 sin(2 pi s / 10 m)", t));
        }
        presets.push((
            "level",
            Self {
                segments: vec![level],
            },
        ));
        presets
    }
}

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
