//! How the terrain walker chooses each step's offset ([`OffsetPolicy`]), and the plants it
//! can carry ([`TerrainPlant`]).

use crate::compose::Coupling;
use crate::hybrid::HybridSystem;
use crate::models::{KneedWalker, KneedWalkerCpg};
use crate::terrain::Terrain;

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
