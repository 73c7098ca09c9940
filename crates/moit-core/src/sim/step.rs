//! One step of a run, as a pipeline of stages (what ends the run before a step, the first
//! step size, attempts until one is accepted, the next step size, event location, then
//! the event or the plain step's end), and the runs built on steps.

use crate::hybrid::{FlowConstants, HybridSystem, Mode};
use crate::integrate::{Method, initial_step};

use super::{Observer, Outcome, Simulation, StepResult, StepView};

/// The step-size control of the run's integrator.
#[derive(Clone, Copy)]
struct Control {
    rtol: f64,
    atol: f64,
    h_max: f64,
    /// The step of a fixed-step method (RK4); `None` for the adaptive ones.
    fixed: Option<f64>,
}

impl Control {
    #[inline]
    fn of(method: &Method) -> Self {
        let (rtol, atol, h_max, fixed) = match *method {
            Method::Rk4 { dt } => (0.0, 0.0, dt, Some(dt)),
            Method::Dopri5 { rtol, atol, h_max }
            | Method::Dop853 { rtol, atol, h_max }
            | Method::Vern7 { rtol, atol, h_max } => (rtol, atol, h_max, None),
        };
        Self {
            rtol,
            atol,
            h_max,
            fixed,
        }
    }
}

/// The step just accepted.
#[derive(Clone, Copy)]
struct Accepted {
    /// Its size.
    h: f64,
    /// Whether it was cut short to end at `t_stop`.
    clipped: bool,
    /// Its error norm.
    err: f64,
    /// Whether an attempt before it was rejected.
    rejected: bool,
}

impl<S: HybridSystem> Simulation<S> {
    /// Take one accepted step, stopping exactly at `t_stop` if it is reached, and at the
    /// first event inside the step.
    pub fn step<O: Observer + ?Sized>(&mut self, t_stop: f64, obs: &mut O) -> StepResult {
        if let Some(done) = self.before_step(t_stop, obs) {
            return done;
        }
        let ctl = Control::of(&self.options.integrator);
        // The flow's parameter products, once for all of this step's stages.
        let kc = self.system.flow_constants(self.mode);
        if self.h <= 0.0 {
            self.h = self.first_step_size(&kc, ctl);
        }
        let step = match self.attempt_until_accepted(&kc, ctl, t_stop) {
            Ok(step) => step,
            Err(failed) => return failed,
        };
        self.accept(step, ctl);
        let event = self.locate_event(step.h);
        if let Some(failed) = self.fail_on_nan_guard() {
            return failed;
        }
        match event {
            Some((theta, j)) => self.apply_event(theta, j, step.h, obs),
            None => self.end_plain_step(t_stop, step, obs),
        }
    }

    /// What a call to [`Self::step`] does instead of a step: report the end of a finished
    /// run, fire a pending guard, stop at `t_stop` when it is reached, or end the run at
    /// the step limit.
    #[inline]
    fn before_step<O: Observer + ?Sized>(
        &mut self,
        t_stop: f64,
        obs: &mut O,
    ) -> Option<StepResult> {
        if let Some(o) = &self.finished {
            return Some(StepResult::Finished(o.clone()));
        }
        if let Some(j) = self.pending.take() {
            self.xe.copy_from_slice(&self.x);
            return Some(self.jump(self.t, j, obs));
        }
        let span = t_stop - self.t;
        if span <= 4.0 * f64::EPSILON * self.t.abs().max(1.0) {
            return Some(StepResult::Reached(self.t));
        }
        if self.steps >= self.options.max_steps {
            return Some(self.finish(Outcome::StepLimit { t: self.t }));
        }
        None
    }

    /// The size of a run's first step: RK4's fixed step, or the adaptive methods' estimate
    /// from the flow at the current state.
    #[inline]
    fn first_step_size(&mut self, kc: &FlowConstants, ctl: Control) -> f64 {
        if let Some(dt) = ctl.fixed {
            return dt;
        }
        let (sys, u, mode) = (&self.system, &self.u, self.mode);
        let order = self.options.integrator.order();
        let mut evals = 0u64;
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            evals += 1;
            sys.flow_prepared(mode, kc, t, x, u, dx)
        };
        let h = initial_step(
            &mut f,
            self.t,
            &self.x,
            &self.f0,
            order,
            ctl.rtol,
            ctl.atol,
            ctl.h_max,
            &mut self.xe,
            &mut self.f1,
        );
        self.rhs_evals += evals;
        h
    }

    /// Attempt steps from the current state until one is accepted: the proposed size
    /// (cut short to end at `t_stop`), shrunk by the controller after each rejection. The
    /// run fails on step-size underflow or a non-finite state.
    #[inline]
    fn attempt_until_accepted(
        &mut self,
        kc: &FlowConstants,
        ctl: Control,
        t_stop: f64,
    ) -> Result<Accepted, StepResult> {
        let span = t_stop - self.t;
        let mode = self.mode;
        let h_min = 16.0 * f64::EPSILON * self.t.abs().max(1.0);
        let mut h_try = self.h.min(ctl.h_max);
        let mut clipped = false;
        if h_try >= span {
            h_try = span;
            clipped = true;
        }
        let mut err;
        let mut rejected = false;
        loop {
            let (sys, u) = (&self.system, &self.u);
            let mut evals = 0u64;
            let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
                evals += 1;
                sys.flow_prepared(mode, kc, t, x, u, dx)
            };
            err = self.stepper.attempt(
                &mut f,
                self.t,
                &self.x,
                &self.f0,
                h_try,
                &mut self.x1,
                &mut self.f1,
                ctl.rtol,
                ctl.atol,
            );
            self.rhs_evals += evals;
            if ctl.fixed.is_some() || (err <= 1.0 && err.is_finite()) {
                break;
            }
            let fac = if err.is_finite() {
                (0.9 * err.powf(-self.stepper.controller_exponent())).clamp(0.2, 1.0)
            } else {
                0.2
            };
            h_try *= fac;
            clipped = false;
            rejected = true;
            if h_try < h_min {
                return Err(self.finish(Outcome::Failed {
                    t: self.t,
                    reason: "step size underflow".into(),
                }));
            }
        }
        if self.x1.iter().any(|v| !v.is_finite()) {
            return Err(self.finish(Outcome::Failed {
                t: self.t,
                reason: "the state became non-finite".into(),
            }));
        }
        Ok(Accepted {
            h: h_try,
            clipped,
            err,
            rejected,
        })
    }

    /// Count the accepted step and propose the next step's size; the first unclipped step
    /// since the mode was entered records its proposal for the mode's next visit.
    #[inline]
    fn accept(&mut self, step: Accepted, ctl: Control) {
        let Accepted {
            h: h_try,
            clipped,
            err,
            rejected,
        } = step;
        self.steps += 1;
        self.step_h = h_try;
        self.dense_ready = false;
        // Next step size proposal (a clipped final step keeps the previous proposal).
        if ctl.fixed.is_none() && !clipped {
            // No growth right after a rejection (Hairer's rule against reject cycles).
            let fac_max = if rejected { 1.0 } else { 10.0 };
            let fac = (0.9 * err.max(1e-10).powf(-self.stepper.controller_exponent()))
                .clamp(0.2, fac_max);
            self.h = (h_try * fac).min(ctl.h_max);
        } else if ctl.fixed.is_none() && clipped {
            self.h = self.h.max(h_try);
        }
        // A step clipped to `t_stop` proposes nothing: the first unclipped one does.
        if self.mode_entered && !clipped {
            self.mode_entered = false;
            self.h_mode[self.mode] = self.h;
        }
    }

    /// A guard that evaluated to NaN while the step was located fails the run, naming it.
    #[inline]
    fn fail_on_nan_guard(&mut self) -> Option<StepResult> {
        let j = self.guard_nan.take()?;
        let name = self.system.guards(self.mode)[j].name;
        Some(self.finish(Outcome::Failed {
            t: self.t,
            reason: format!("guard '{name}' evaluated to NaN").into(),
        }))
    }

    /// End a step in which no guard fired, at its end or at `t_stop` when it was cut short
    /// there: the observer sees it, the state moves on, the guards are armed, and the
    /// model may end the run.
    #[inline]
    fn end_plain_step<O: Observer + ?Sized>(
        &mut self,
        t_stop: f64,
        step: Accepted,
        obs: &mut O,
    ) -> StepResult {
        let mode = self.mode;
        let t1 = if step.clipped {
            t_stop
        } else {
            self.t + step.h
        };
        if obs.uses_dense_output() {
            self.ensure_dense();
        }
        {
            let view = StepView {
                t0: self.t,
                t1,
                h: step.h,
                mode,
                stepper: &self.stepper,
                ends_in_event: false,
            };
            obs.on_step(&view, &self.x1);
        }
        // Guard values event location took at the step's end hold at `t1` only
        // when `t1` is that end to the bit (a clipped step may round differently).
        let ends_agree = t1 == self.t + step.h;
        self.t = t1;
        std::mem::swap(&mut self.x, &mut self.x1);
        std::mem::swap(&mut self.f0, &mut self.f1);
        self.arm_after_step(ends_agree);
        if let Some(term) = self.system.check(mode, self.t, &self.x, &self.u) {
            return self.finish(Outcome::Terminated {
                t: self.t,
                termination: term,
            });
        }
        if step.clipped {
            StepResult::Reached(self.t)
        } else {
            StepResult::Step(self.t)
        }
    }

    /// Build the dense output of the step just accepted if it is not built yet (Dop853
    /// evaluates its three extra stages here).
    pub(super) fn ensure_dense(&mut self) {
        if self.dense_ready {
            return;
        }
        let (sys, u, mode) = (&self.system, &self.u, self.mode);
        let kc = sys.flow_constants(mode);
        let mut evals = 0u64;
        let mut f = |t: f64, x: &[f64], dx: &mut [f64]| {
            evals += 1;
            sys.flow_prepared(mode, &kc, t, x, u, dx)
        };
        self.stepper.build_dense(
            &mut f,
            self.t,
            &self.x,
            &self.f0,
            self.step_h,
            &self.x1,
            &self.f1,
        );
        self.rhs_evals += evals;
        self.dense_ready = true;
    }

    /// Integrate until `t_target`. Returns `None` if the run is still going at
    /// `t_target`, or the outcome if it ended before.
    pub fn run_until<O: Observer + ?Sized>(
        &mut self,
        t_target: f64,
        obs: &mut O,
    ) -> Option<Outcome> {
        loop {
            match self.step(t_target, obs) {
                StepResult::Reached(_) => return None,
                StepResult::Finished(o) => return Some(o),
                StepResult::Step(_) | StepResult::Event { .. } => {}
            }
        }
    }

    /// Run to `t_max` (or until the run ends by itself) and return why it ended.
    pub fn run<O: Observer + ?Sized>(&mut self, obs: &mut O) -> Outcome {
        let t_max = self.options.t_max;
        match self.run_until(t_max, obs) {
            Some(o) => o,
            None => self.finish_time_up(),
        }
    }

    fn finish_time_up(&mut self) -> Outcome {
        let o = Outcome::TimeUp { t: self.t };
        self.finished = Some(o.clone());
        o
    }

    /// Run until an event for which `accept(mode_before, guard)` is true, or until
    /// `t_limit`. Returns the event time; the simulation then holds the post-jump state.
    /// Ends with [`Outcome::NoEvent`] when `t_limit` passes first.
    pub fn run_to_event<O: Observer + ?Sized>(
        &mut self,
        t_limit: f64,
        obs: &mut O,
        mut accept: impl FnMut(Mode, usize) -> bool,
    ) -> Result<f64, Outcome> {
        loop {
            match self.step(t_limit, obs) {
                StepResult::Event {
                    t,
                    guard,
                    mode_before,
                } => {
                    if accept(mode_before, guard) {
                        return Ok(t);
                    }
                }
                StepResult::Reached(t) => return Err(Outcome::NoEvent { t }),
                StepResult::Finished(o) => return Err(o),
                StepResult::Step(_) => {}
            }
        }
    }
}
