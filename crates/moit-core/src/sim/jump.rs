//! Applying an event: the observer's view of the step up to it, the guard's reset, and
//! Zeno detection over the latest event times.

use crate::hybrid::{HybridSystem, Jump};

use super::{Event, Observer, Outcome, Simulation, StepResult, StepView};

impl<S: HybridSystem> Simulation<S> {
    /// End the step just accepted at the crossing of guard `j` at `theta` (of a step of
    /// length `h`): the observer sees the step up to the event, then the reset applies.
    pub(super) fn apply_event<O: Observer + ?Sized>(
        &mut self,
        theta: f64,
        j: usize,
        h: f64,
        obs: &mut O,
    ) -> StepResult {
        let mode = self.mode;
        let te = self.t + theta * h;
        if theta < 1.0 || obs.uses_dense_output() {
            self.ensure_dense();
        }
        if theta >= 1.0 {
            self.xe.copy_from_slice(&self.x1);
        } else {
            self.stepper.dense(theta, &mut self.xe);
        }
        {
            let view = StepView {
                t0: self.t,
                t1: te,
                h,
                mode,
                stepper: &self.stepper,
                ends_in_event: true,
            };
            obs.on_step(&view, &self.xe);
        }
        self.jump(te, j, obs)
    }

    /// Apply the reset of guard `j` at time `te` to the pre-jump state in `self.xe`.
    pub(super) fn jump<O: Observer + ?Sized>(
        &mut self,
        te: f64,
        j: usize,
        obs: &mut O,
    ) -> StepResult {
        let mode = self.mode;
        let jump = self
            .system
            .reset(mode, j, te, &self.xe, &self.u, &mut self.xp);
        let guard_name = self.system.guards(mode)[j].name;
        self.t = te;
        self.events += 1;
        match jump {
            Jump::Terminal(termination) => {
                obs.on_event(&Event {
                    t: te,
                    mode_before: mode,
                    mode_after: None,
                    guard: j,
                    guard_name,
                    x_before: &self.xe,
                    x_after: &self.xe,
                });
                std::mem::swap(&mut self.x, &mut self.xe);
                self.finish(Outcome::Terminated { t: te, termination })
            }
            Jump::To(next) => {
                if next >= self.system.mode_count() || self.xp.iter().any(|v| !v.is_finite()) {
                    std::mem::swap(&mut self.x, &mut self.xe);
                    return self.finish(Outcome::Failed {
                        t: te,
                        reason: format!(
                            "reset of guard '{guard_name}' gave an invalid mode or a non-finite state"
                        )
                        .into(),
                    });
                }
                obs.on_event(&Event {
                    t: te,
                    mode_before: mode,
                    mode_after: Some(next),
                    guard: j,
                    guard_name,
                    x_before: &self.xe,
                    x_after: &self.xp,
                });
                if next != mode {
                    self.mode_entered = true;
                    if self.h_mode[next] > 0.0 {
                        self.h = self.h_mode[next];
                    }
                }
                self.mode = next;
                std::mem::swap(&mut self.x, &mut self.xp);
                self.start_mode(Some(j), next == mode);
                if let Some(o) = self.zeno_check(te) {
                    return self.finish(o);
                }
                if let Some(term) = self.system.check(self.mode, self.t, &self.x, &self.u) {
                    return self.finish(Outcome::Terminated {
                        t: te,
                        termination: term,
                    });
                }
                if self.events >= self.options.max_events {
                    return self.finish(Outcome::EventLimit { t: te });
                }
                StepResult::Event {
                    t: te,
                    guard: j,
                    mode_before: mode,
                }
            }
        }
    }

    /// Zeno detection after an event at `te`: `zeno_count` consecutive intervals that are
    /// shorter than `zeno_interval` and shrinking (each below the interval two events
    /// back, so alternating guards count and simultaneous or evenly spaced events do
    /// not). The accumulation time extrapolates the geometric decay of pairs of
    /// intervals, `t∞ = t_k + P_k r / (1 - r)` with `P_k = Δ_k + Δ_{k-1}` and
    /// `r = P_k / P_{k-2}`, which is exact for one guard or two alternating ones.
    fn zeno_check(&mut self, te: f64) -> Option<Outcome> {
        if self.recent_events.len() == 5 {
            self.recent_events.remove(0);
        }
        self.recent_events.push(te);
        let t = &self.recent_events;
        let n = t.len();
        if n < 4 {
            return None;
        }
        let d = |k: usize| t[n - 1 - k] - t[n - 2 - k]; // d(0) = newest interval
        let dk = d(0);
        if dk <= 0.0 {
            return None; // simultaneous events neither count nor reset
        }
        // Shrinking: below the interval two events back (which also covers two guards
        // alternating); equal spacing (to rounding) is not a pile-up.
        if dk < self.options.zeno_interval && dk < (1.0 - 1e-6) * d(2) {
            self.short_intervals += 1;
        } else {
            self.short_intervals = 0;
        }
        if self.short_intervals < self.options.zeno_count {
            return None;
        }
        let t_acc = if n == 5 {
            let (pk, prev) = (d(0) + d(1), d(2) + d(3));
            let r = pk / prev;
            if r > 0.0 && r < 1.0 {
                te + pk * r / (1.0 - r)
            } else {
                te
            }
        } else {
            let r = dk / d(1);
            if r > 0.0 && r < 1.0 {
                te + dk * r / (1.0 - r)
            } else {
                te
            }
        };
        Some(Outcome::Zeno {
            t_last: te,
            t_accumulation: t_acc,
            mode: self.mode,
        })
    }
}
