//! The gait's return maps and fixed points: the state just after a heel strike, the passive
//! gait's fixed point (and Chen 2007's), the step map and the two-step map of the
//! unbalanced walker.

use super::{KNEE_FREE, KneedWalker};
use crate::hybrid::{HybridSystem, Mode};

impl KneedWalker {
    /// The state just after a heel strike (knee straight, feet on the slope): the stance
    /// leg at `q1`, the swing leg at `q2 = q3 = -2γ - q1`, rates `q̇1`, `q̇2 = q̇3 = swing_dot`.
    pub fn post_heel_strike_state(&self, q1: f64, q1_dot: f64, swing_dot: f64) -> [f64; 8] {
        let q2 = -2.0 * self.slope - q1;
        [q1, q2, q2, q1_dot, swing_dot, swing_dot, 0.0, 0.0]
    }

    /// Chen 2007's printed fixed point just after heel strike (sec. 3.3, slope 0.0504 rad,
    /// default parameters): `q = [0.1877, -0.2884, -0.2884]`, `q̇ = [-1.1014, -0.0399, -0.0399]`.
    pub const CHEN_FIXED_POINT: [f64; 6] = [0.1877, -0.2884, -0.2884, -1.1014, -0.0399, -0.0399];

    /// moit's fixed point of the step map for the default parameters (slope 0.0504 rad),
    /// just after heel strike, `[q1, q2, q3, q̇1, q̇2, q̇3]`: period 0.564328 s, step
    /// length 0.472657 m, multipliers 0.3526 ± 0.5522i and 0.1438 (tests/kneed_walker.rs).
    pub const PASSIVE_FIXED_POINT: [f64; 6] = [
        0.188_185_460_253,
        -0.288_985_460_253,
        -0.288_985_460_253,
        -1.109_587_331_177,
        -0.057_148_106_338,
        -0.057_148_106_338,
    ];

    /// A sensible initial `(mode, state)`: the passive gait's fixed point just after heel
    /// strike (the stance angle and rates kept, the swing leg placed on the current slope).
    pub fn default_initial(&self) -> (Mode, Vec<f64>) {
        let c = Self::PASSIVE_FIXED_POINT;
        (
            KNEE_FREE,
            self.post_heel_strike_state(c[0], c[3], c[4]).to_vec(),
        )
    }

    /// The step-to-step map: from just after a heel strike (`base`, knee-free mode) to
    /// just after the next one, acting on the six angles and rates (`x_foot` and
    /// `step_time` are neutral and left out). Its image lies on the section
    /// `q1 + q2 = -2γ, q3 = q2, q̇3 = q̇2`, so three of its six multipliers vanish and the
    /// other three are those of the gait. With `α_b ≠ 1` the image is a state with the
    /// other leg in stance ([`Self::KNEE_FREE_RIGHT`]), so iterating this map is not the
    /// gait: use [`Self::two_step_map`].
    pub fn step_map(
        &self,
        base: &[f64],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<&Self>, crate::analysis::AnalysisError> {
        crate::analysis::PoincareMap::new(
            self,
            crate::analysis::Section::Event {
                mode: Self::KNEE_LOCKED,
                guard: Self::HEEL_STRIKE,
            },
            Self::KNEE_FREE,
            base,
            &[0, 1, 2, 3, 4, 5],
            options,
        )
    }

    /// The two-step map: from just after a heel strike with the left leg in stance (`base`,
    /// [`Self::KNEE_FREE`]) to just after the second heel strike, when the left leg stands
    /// again, on the same six coordinates as [`Self::step_map`]. Its fixed points are the
    /// period-two gaits of the unbalanced walker (`α_b ≠ 1`: the section is the heel
    /// strike in [`Self::KNEE_LOCKED_RIGHT`]); with equal legs it is the step map applied
    /// twice.
    pub fn two_step_map(
        &self,
        base: &[f64],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<&Self>, crate::analysis::AnalysisError> {
        Self::two_step_map_of(self, self.alpha_b, base, &[0, 1, 2, 3, 4, 5], options)
    }

    /// [`Self::two_step_map`] of a system built on a kneed walker with ratio `alpha_b`
    /// (the walker itself, the entrained walker), acting on `free`.
    pub(crate) fn two_step_map_of<S: HybridSystem>(
        system: S,
        alpha_b: f64,
        base: &[f64],
        free: &[usize],
        options: crate::sim::SimOptions,
    ) -> Result<crate::analysis::PoincareMap<S>, crate::analysis::AnalysisError> {
        let (mode, returns) = if alpha_b == 1.0 {
            (Self::KNEE_LOCKED, 2)
        } else {
            (Self::KNEE_LOCKED_RIGHT, 1)
        };
        let mut map = crate::analysis::PoincareMap::new(
            system,
            crate::analysis::Section::Event {
                mode,
                guard: Self::HEEL_STRIKE,
            },
            Self::KNEE_FREE,
            base,
            free,
            options,
        )?;
        map.returns = returns;
        Ok(map)
    }
}
