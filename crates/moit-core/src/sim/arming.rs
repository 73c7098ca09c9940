//! Arming the guards: a guard fires only from its safe side, so where a mode starts (after
//! a jump or an edit) and after every plain step each guard is armed with its safe side or
//! disarmed until it is seen strictly there.

use crate::hybrid::{Direction, HybridSystem};

use super::Simulation;

impl<S: HybridSystem> Simulation<S> {
    /// Re-evaluate the derivative and the guards at the current state (after a jump or
    /// an edit). `fired` is the guard whose reset put the state here; `same_mode` says
    /// the guard indices still mean the same guards as before, so a guard that was armed
    /// and is now at or past zero (it crossed at the same instant) becomes pending.
    pub(super) fn start_mode(&mut self, fired: Option<usize>, same_mode: bool) {
        let sys = &self.system;
        sys.flow(self.mode, self.t, &self.x, &self.u, &mut self.f0);
        self.rhs_evals += 1;
        let guards = sys.guards(self.mode);
        // Time step of the central difference that gives the guards' rate of change:
        // small against the motion, independent of the clock's magnitude.
        let eps = 1e-7;
        let zero_tol = self.options.zero_tol;
        self.pending = None;
        for (j, spec) in guards.iter().enumerate() {
            let was = if same_mode { self.armed[j] } else { 0.0 };
            let g = sys.guard(self.mode, j, self.t, &self.x, &self.u);
            self.g_start[j] = g;
            let want = |v: f64| match spec.direction {
                Direction::Falling => 1.0,
                Direction::Rising => -1.0,
                Direction::Either => v.signum(),
            };
            let rate = |xe: &mut [f64], xp: &mut [f64]| {
                for i in 0..xe.len() {
                    xe[i] = self.x[i] + eps * self.f0[i];
                    xp[i] = self.x[i] - eps * self.f0[i];
                }
                (sys.guard(self.mode, j, self.t + eps, xe, &self.u)
                    - sys.guard(self.mode, j, self.t - eps, xp, &self.u))
                    / (2.0 * eps)
            };
            if was != 0.0 && fired != Some(j) && was * g <= zero_tol {
                // Armed before and now at or past zero without having fired: it crossed
                // together with the jump (two feet, two balls) or by an edit.
                if was * g < -zero_tol || was * rate(&mut self.xe, &mut self.xp) <= 0.0 {
                    if self.pending.is_none() {
                        self.pending = Some(j);
                    }
                    self.armed[j] = was;
                    continue;
                }
            }
            self.armed[j] = if g.abs() <= zero_tol {
                // At zero (just put there by a reset): armed only if the flow carries it
                // to the safe side, judged by dg/dt along the flow (a central difference,
                // so a tiny excursion such as the last bounces of a ball is not missed,
                // and a guard moving to its firing side does not fire at once).
                let r = rate(&mut self.xe, &mut self.xp);
                let side = want(r);
                if side * r > 0.0 { side } else { 0.0 }
            } else if want(g) * g > 0.0 {
                want(g)
            } else {
                // Already past its threshold: cannot fire until seen on the safe side.
                0.0
            };
        }
    }

    /// After a plain step to the current state: carry the guard values event location took
    /// at the step's end over as the next step's start values when `ends_agree` (the step
    /// ended there to the bit), and arm a disarmed guard once it is seen strictly on its
    /// safe side.
    #[inline]
    pub(super) fn arm_after_step(&mut self, ends_agree: bool) {
        let mode = self.mode;
        let zero_tol = self.options.zero_tol;
        for (j, spec) in self.system.guards(mode).iter().enumerate() {
            self.g_start[j] = if ends_agree { self.g_end[j] } else { f64::NAN };
            if self.armed[j] != 0.0 {
                continue;
            }
            let g = if !self.g_start[j].is_nan() {
                self.g_start[j]
            } else {
                self.system.guard(mode, j, self.t, &self.x, &self.u)
            };
            let want = match spec.direction {
                Direction::Falling => 1.0,
                Direction::Rising => -1.0,
                Direction::Either => g.signum(),
            };
            if g.abs() > zero_tol && want * g > 0.0 {
                self.armed[j] = want;
            }
        }
    }
}
