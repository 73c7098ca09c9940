//! The observer a [`super::Switcher`] steps with.

use super::rows;
use crate::sim::{Event, Observer, StepView};

/// The observer a [`Switcher`] steps with: passes everything on, keeps the journey's raw
/// states, and locates mid-stance (`q` rising through 0) on the step's dense output.
pub(super) struct Watch<'a, O: ?Sized> {
    pub inner: &'a mut O,
    pub raw: Option<&'a mut rows::Recorder>,
    /// The levels `q` rising through is watched for.
    pub levels: Vec<f64>,
    /// The first crossing in the step: its time, the level's index and the state.
    pub found: Option<(f64, usize, Vec<f64>)>,
}

impl<O: Observer + ?Sized> Observer for Watch<'_, O> {
    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        self.inner.on_step(step, x);
        if let Some(r) = self.raw.as_deref_mut() {
            r.on_step(step, x);
        }
        if !self.levels.is_empty() && self.found.is_none() {
            let mut a = vec![0.0; x.len()];
            step.state_at(step.t0(), &mut a);
            for (k, &c) in self.levels.iter().enumerate() {
                if a[0] < c && x[0] >= c {
                    let (t, y) = locate_centre(step, a.len(), c);
                    // The earlier crossing first; at a tie, the gait's level.
                    if self.found.as_ref().is_none_or(|f| t < f.0) {
                        self.found = Some((t, k, y));
                    }
                }
            }
        }
    }
    fn on_event(&mut self, event: &Event<'_>) {
        self.inner.on_event(event);
        if let Some(r) = self.raw.as_deref_mut() {
            r.on_event(event);
        }
    }
    fn uses_dense_output(&self) -> bool {
        !self.levels.is_empty()
            || self.raw.as_ref().is_some_and(|r| r.every.is_some())
            || self.inner.uses_dense_output()
    }
}

/// Where `q` crosses `c` in the step, by bisection on the dense output (to the last bit).
fn locate_centre(step: &StepView<'_>, n: usize, c: f64) -> (f64, Vec<f64>) {
    let (mut lo, mut hi) = (step.t0(), step.t1());
    let mut x = vec![0.0; n];
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        step.state_at(mid, &mut x);
        if x[0] < c {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    step.state_at(hi, &mut x);
    (hi, x)
}
