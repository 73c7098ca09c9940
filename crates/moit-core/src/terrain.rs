//! Terrain geometry: slope segments laid end to end along a walking path (thesis 6.4.2,
//! fig. 6.41-6.45), validated, sampled from a slope profile, and the named presets the
//! fronts offer. The walker that crosses it is [`crate::models::TerrainWalker`].
//!
//! ```text
//!   terrain: segments (length ℓ_i along the surface, slope γ_i > 0 downhill) laid end to
//!            end from path distance 0; slope_at(s) is the slope of the segment holding s
//!            (the first before 0, the last past the end)
//! ```

use crate::Error;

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
