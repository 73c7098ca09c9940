//! The measures of a run of a body that swims or walks in the plane without a limit cycle
//! of its whole state ([`crate::models::Model::planar_pose`]: the fish, whose joints keep
//! any lag, and whose heading turns without bound): its stroke period, the distance per
//! stroke, the speed along its path and its turn rate, over the run's second half (the
//! first is the approach to the gait).
//!
//! Sampled once a stroke, at the same phase (the falling zero crossings of the first
//! generalised velocity, located on the dense output): the body's sway within a stroke
//! then cancels, and the chord between two samples is corrected to the arc of the circle
//! its heading change describes (`chord · (Δψ/2) / sin(Δψ/2)`), so a steady turn's speed
//! is its arc length over time, not its chords'.

use crate::models::Model;
use crate::sim::{Observer, StepView};

/// Bisection steps for a crossing inside a step (the step's length over 2^40).
const BISECTIONS: usize = 40;

/// The measures of a planar run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarMeasures {
    /// Mean time between strokes (s).
    pub period: f64,
    /// Mean path length per stroke (m).
    pub stroke_length: f64,
    /// Mean speed along the path (m/s).
    pub speed: f64,
    /// Mean heading rate (rad/s, counter-clockwise positive).
    pub turn_rate: f64,
}

/// Collects the once-a-stroke samples of a run from time `from` on.
pub struct PlanarMeter<'a> {
    model: &'a dyn Model,
    from: f64,
    rate: usize,
    /// The first generalised velocity at the end of the last step.
    last_rate: Option<f64>,
    /// First and last sample (t, pose), the samples' count and the arc length between.
    first: Option<(f64, [f64; 3])>,
    last: Option<(f64, [f64; 3])>,
    samples: usize,
    arc: f64,
    buffer: Vec<f64>,
}

impl<'a> PlanarMeter<'a> {
    /// A meter for `model`'s runs, counting from `from` (s), or `None` if the model has
    /// no planar pose or no generalised velocity.
    pub fn new(model: &'a dyn Model, from: f64) -> Option<Self> {
        let dof = model.dof().filter(|d| *d > 0)?;
        let buffer = vec![0.0; model.dim()];
        // Whether the model has a pose at all (it reads indices only, not values).
        model.planar_pose(&buffer)?;
        Some(Self {
            model,
            from,
            rate: dof,
            last_rate: None,
            first: None,
            last: None,
            samples: 0,
            arc: 0.0,
            buffer,
        })
    }

    /// The measures, once at least two strokes were sampled.
    pub fn measures(&self) -> Option<PlanarMeasures> {
        let ((t0, p0), (t1, p1)) = (self.first?, self.last?);
        if self.samples < 2 || t1 <= t0 {
            return None;
        }
        let strokes = (self.samples - 1) as f64;
        let speed = self.arc / (t1 - t0);
        Some(PlanarMeasures {
            period: (t1 - t0) / strokes,
            stroke_length: self.arc / strokes,
            speed,
            turn_rate: (p1[2] - p0[2]) / (t1 - t0),
        })
    }

    fn sample(&mut self, t: f64, pose: [f64; 3]) {
        if let Some((_, p)) = self.last {
            let chord = (pose[0] - p[0]).hypot(pose[1] - p[1]);
            let half = 0.5 * (pose[2] - p[2]);
            // The arc of the circle through both samples with this heading change.
            let arc = if half.abs() < 1e-8 {
                chord
            } else {
                chord * half / half.sin()
            };
            self.arc += arc;
        }
        self.first.get_or_insert((t, pose));
        self.last = Some((t, pose));
        self.samples += 1;
    }

    /// The time in `[a, b]` where the rate falls through zero (it is `> 0` at `a` and
    /// `<= 0` at `b`), by bisection on the dense output, and the state there.
    fn crossing(&mut self, step: &StepView<'_>, mut a: f64, mut b: f64) -> f64 {
        for _ in 0..BISECTIONS {
            let m = 0.5 * (a + b);
            step.state_at(m, &mut self.buffer);
            if self.buffer[self.rate] > 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        step.state_at(b, &mut self.buffer);
        b
    }
}

impl Observer for PlanarMeter<'_> {
    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        let now = x[self.rate];
        let before = self.last_rate.replace(now);
        if step.t1() < self.from {
            return;
        }
        if let Some(before) = before
            && before > 0.0
            && now <= 0.0
        {
            let t = self.crossing(step, step.t0(), step.t1());
            if t >= self.from
                && let Some(pose) = self.model.planar_pose(&self.buffer)
            {
                self.sample(t, pose);
            }
        }
    }
}
