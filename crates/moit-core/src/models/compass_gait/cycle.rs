//! The compass gait's walking cycle: the state just after a heel strike, Goswami et al.'s
//! cycle, and the cycle of any walker near it by continuation.

use super::CompassGait;

impl CompassGait {
    /// State just after a heel strike with half inter-leg angle `alpha` (> 0), stance and
    /// swing rates `q1_dot`, `q2_dot`, stance contact at `x_foot`: on the strike surface
    /// `q1 = alpha - γ`, `q2 = -alpha - γ` (stance leg leaning back, swing foot behind).
    pub fn post_strike_state(&self, alpha: f64, q1_dot: f64, q2_dot: f64) -> [f64; 5] {
        [alpha - self.slope, -alpha - self.slope, q1_dot, q2_dot, 0.0]
    }

    /// The period-one cycle of [`CompassGait::goswami`] just after heel strike, as moit's
    /// Poincaré map finds it (`tests/walkers_compass.rs`; it matches Goswami et al.'s
    /// published cycle, 0.2187, 0.3234, 1.0918, 0.3772 in magnitude): a good start for
    /// walkers near these parameters. Period 0.7347 s, step 0.5354 m.
    pub const GOSWAMI_CYCLE: [f64; 5] = [
        0.218_668_802_939_063,
        -0.323_388_558_058_726,
        -1.091_826_677_489_818,
        -0.377_181_558_402_947,
        0.0,
    ];

    /// The period-one walking cycle of this walker just after heel strike, found by
    /// continuation from [`CompassGait::goswami`]'s cycle ([`CompassGait::GOSWAMI_CYCLE`]):
    /// every parameter moves linearly to this walker's in `steps` stages, each stage's
    /// fixed point (Poincaré map on the heel strike, free `q1, q2, q̇1, q̇2`) starting the
    /// next. Fails (a fall, no convergence) where the family of cycles ends.
    pub fn limit_cycle(
        &self,
        steps: usize,
    ) -> Result<crate::analysis::FixedPoint, crate::analysis::AnalysisError> {
        use crate::analysis::{NewtonOptions, PoincareMap, Section};
        use crate::integrate::Method;
        use crate::sim::SimOptions;
        let from = Self::goswami();
        let lerp = |a: f64, b: f64, s: f64| a + (b - a) * s;
        let mut guess = Self::GOSWAMI_CYCLE;
        let steps = steps.max(1);
        let mut last = None;
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let w = Self {
                m_h: lerp(from.m_h, self.m_h, s),
                m: lerp(from.m, self.m, s),
                a: lerp(from.a, self.a, s),
                b: lerp(from.b, self.b, s),
                r: lerp(from.r, self.r, s),
                slope: lerp(from.slope, self.slope, s),
                g: lerp(from.g, self.g, s),
                arc_foot: self.arc_foot,
            };
            let map = PoincareMap::new(
                &w,
                Section::Event {
                    mode: 0,
                    guard: Self::HEEL_STRIKE,
                },
                0,
                &guess,
                &[0, 1, 2, 3],
                SimOptions::with_method(Method::dop853(1e-10)),
            )?;
            let fp = map.fixed_point(&guess[..4], &NewtonOptions::default())?;
            guess = [fp.y[0], fp.y[1], fp.y[2], fp.y[3], 0.0];
            last = Some(fp);
        }
        last.ok_or(crate::analysis::AnalysisError::NoReturn { t_limit: 0.0 })
    }

    /// A start on this walker's cycle (just after heel strike, `x_foot = 0`) when
    /// [`CompassGait::limit_cycle`] finds one, else [`CompassGait::GOSWAMI_CYCLE`].
    pub fn walking_start(&self) -> [f64; 5] {
        match self.limit_cycle(8) {
            Ok(fp) => [fp.y[0], fp.y[1], fp.y[2], fp.y[3], 0.0],
            Err(_) => Self::GOSWAMI_CYCLE,
        }
    }
}
