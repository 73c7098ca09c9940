//! Event location: the guards sampled on the step's dense output (or first on the cheap
//! Hermite interpolant of its ends), each bracket refined by Illinois regula falsi, the
//! earliest root kept.

use crate::hybrid::{Direction, HybridSystem};
use crate::integrate::Method;
#[cfg(doc)]
use crate::integrate::Stepper;

use super::Simulation;

/// How close to zero, against its variation over the step, a guard may come at an
/// interior sample of the cheap Hermite interpolant before the step is sampled again on
/// the method's dense output (see `Simulation::scan_guards`): the least factor, used on
/// steps that are short against the motion (`Simulation::close_call_factor` raises it, to
/// 1 at most, on long ones).
///
/// The two interpolants agree at the step's ends and differ inside by the cubic
/// Hermite's error, `h⁴ θ²(1-θ)² x⁗ / 24`, at most `h⁴ x⁗ / 384`. A guard grazing zero
/// varies over the step by at least about `g̈ h² / 8` (least when its minimum is at the
/// step's middle), so the interpolants' difference in `g` is below its variation by a
/// factor of about `(h/T)² / 48` for motion on the time scale `T`: under 1/16 with a
/// margin of 3 while `h < T`; the factor used grows as `(h/T)²` from `h = T/4` and is 1
/// from `h ≈ T` on (Dop853 takes `h/T` of 0.1-0.4 on the walkers at rtol 1e-8, up to
/// about 3 on a unit spring at rtol 1e-2; this module's unit test checks that the cheap
/// pass finds exactly the events the dense output finds there). A guard that only
/// starts or ends at zero (just reset, or about to fire in the next step) is not a close
/// call on a short step with up to two samples: its interior samples are a fixed share
/// of its variation (`θ²` for one leaving zero with zero rate: 1/9 at the first of two
/// samples), above 1/16.
pub(super) const CLOSE_CALL: f64 = 1.0 / 16.0;

/// How the guards are sampled over the step being located: its interior samples, their
/// spacing in `θ`, and the tolerance for "at zero".
#[derive(Clone, Copy)]
struct Sampling {
    samples: usize,
    dtheta: f64,
    zero_tol: f64,
}

/// What sampling one guard over the step found.
struct GuardScan {
    /// The guard's safe side at the end of sampling (0 while still disarmed).
    side: f64,
    /// The first bracket, `(a, side · g(a) if known, b, side · g(b))`.
    bracket: Option<(f64, Option<f64>, f64, f64)>,
    /// For the cheap pass's closeness test: the least |g| at an interior sample, and the
    /// least and the greatest g seen (infinite on the dense pass).
    near: f64,
    lo: f64,
    hi: f64,
}

impl<S: HybridSystem> Simulation<S> {
    /// Guard value at `theta` of the current step, from the dense output.
    #[inline]
    fn guard_at(&mut self, j: usize, theta: f64, h: f64) -> f64 {
        if theta >= 1.0 {
            return self
                .system
                .guard(self.mode, j, self.t + h, &self.x1, &self.u);
        }
        self.ensure_dense();
        self.stepper.dense(theta, &mut self.xe);
        self.system
            .guard(self.mode, j, self.t + theta * h, &self.xe, &self.u)
    }

    /// Guard value at sample `s` (of `samples + 1`, the last being the step's end) of the
    /// current step: the dense output at an interior sample is evaluated once per step and
    /// shared by the mode's guards.
    /// With `cheap`, interior samples read the cubic Hermite interpolant of the step's
    /// ends instead (see [`Stepper::samples_from_ends`]).
    #[inline(always)]
    fn guard_at_sample(&mut self, j: usize, s: usize, samples: usize, h: f64, cheap: bool) -> f64 {
        let theta = self.sample_theta[s - 1];
        if s > samples {
            let g = self.guard_at(j, theta, h);
            self.g_end[j] = g;
            return g;
        }
        if !cheap {
            self.ensure_dense();
        }
        let n = self.x.len();
        let row = &mut self.sample_x[(s - 1) * n..s * n];
        if self.sample_filled & (1 << (s - 1)) == 0 {
            if cheap {
                crate::integrate::hermite(theta, h, &self.x, &self.f0, &self.x1, &self.f1, row);
            } else {
                self.stepper.dense(theta, row);
            }
            self.sample_filled |= 1 << (s - 1);
        }
        self.system
            .guard(self.mode, j, self.t + theta * h, row, &self.u)
    }

    /// Find the earliest guard crossing in the step just attempted: `(theta, guard)`.
    pub(super) fn locate_event(&mut self, h: f64) -> Option<(f64, usize)> {
        let n_guards = self.system.guards(self.mode).len();
        if n_guards == 0 {
            return None;
        }
        self.sample_filled = 0;
        self.set_step_samples(h);
        if self.step_samples > 0
            && self.cheap_pass
            && self.stepper.samples_from_ends()
            && !self.dense_ready
        {
            self.close_call = f64::NAN; // computed when a guard first needs it
            // Sample the free interpolant first; only a step where it brackets a
            // crossing pays for the method's dense output, sampled again from scratch.
            let found = self.scan_guards(h, true, false).is_some();
            // A NaN on the Hermite interpolant is not the method's: the dense pass decides.
            let nan = self.guard_nan.take().is_some();
            if !found && !nan {
                return None;
            }
            self.sample_filled = 0;
        }
        self.scan_guards(h, false, true)
    }

    /// Lay out the guard samples of a step of length `h` (see
    /// [`SimOptions::guard_spacing`]): `⌊h / spacing⌋` interior samples, at most
    /// `guard_samples`. Truncation rather than `⌈h / spacing⌉ - 1` costs at most one
    /// sample more and no rounding call.
    pub(super) fn set_step_samples(&mut self, h: f64) {
        let most = self.options.guard_samples;
        let spacing = self.options.guard_spacing;
        let m = if spacing > 0.0 {
            // `as` saturates: a NaN or huge ratio gives 0 or usize::MAX, both clamped.
            ((h.abs() / spacing) as usize).min(most)
        } else {
            most
        };
        if m != self.step_samples {
            self.step_samples = m;
            let per = (m + 1) as f64;
            for (s, theta) in self.sample_theta.iter_mut().take(m + 1).enumerate() {
                *theta = (s + 1) as f64 / per;
            }
        }
    }

    /// [`Self::close_call_factor`] of the step being located, computed once.
    fn step_close_call(&mut self) -> f64 {
        if self.close_call.is_nan() {
            self.close_call = self.close_call_factor();
        }
        self.close_call
    }

    /// The close-call factor of the step just accepted (see [`CLOSE_CALL`]): `ρ²` between
    /// 1/16 and 1, with `ρ = ‖f(t + h) - f(t)‖ / max(‖f(t)‖, ‖f(t + h)‖)` in the error
    /// norm's weights. `ρ` measures `h/T` from the step's ends (`2 sin(h/2T)` on a
    /// rotation of period `2πT`), so up to `h ≈ T` the factor stays some 48 times above
    /// the interpolants' estimated difference, `(h/T)² / 48` of the guard's variation;
    /// beyond, at 1, the margin shrinks as `48 / (h/T)²` (about 4 at the unit spring's
    /// 3.4 s steps at rtol 1e-2). Below `ρ = 1/4` the floor 1/16 holds. A heuristic, not a
    /// bound: the unit test `the_cheap_pass_finds_what_the_dense_output_finds` measures
    /// it.
    fn close_call_factor(&self) -> f64 {
        let (rtol, atol) = match self.options.integrator {
            Method::Dopri5 { rtol, atol, .. }
            | Method::Dop853 { rtol, atol, .. }
            | Method::Vern7 { rtol, atol, .. } => (rtol, atol),
            Method::Rk4 { .. } => return 1.0,
        };
        let n = self.x.len();
        let (x0, x1, f0, f1) = (&self.x[..n], &self.x1[..n], &self.f0[..n], &self.f1[..n]);
        let (mut d, mut a, mut b) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let w = 1.0 / crate::integrate::error_scale(x0[i], x1[i], rtol, atol);
            let (p, q) = (f0[i] * w, f1[i] * w);
            d += (q - p) * (q - p);
            a += p * p;
            b += q * q;
        }
        let rho2 = d / a.max(b).max(f64::MIN_POSITIVE);
        // NaN (a non-finite derivative) takes the most conservative factor, 1.
        if rho2.is_nan() {
            1.0
        } else {
            rho2.clamp(CLOSE_CALL, 1.0)
        }
    }

    /// Sample every guard of the mode over the current step (`cheap`: interior samples
    /// from the ends' Hermite interpolant) and, with `refine`, locate the earliest
    /// crossing; without, return the first bracket's end as soon as one is found.
    ///
    /// The cheap pass is conservative: the Hermite interpolant is off the method's own
    /// by `O(h⁴)` inside the step, so a guard that grazes zero could be on its safe side
    /// at an interior sample of one and past zero on the other. It therefore also
    /// reports a guard that comes closer to zero at an interior sample than the step's
    /// close-call factor (at least [`CLOSE_CALL`], see [`Self::close_call_factor`]) times
    /// its variation over the step's start, samples and end
    /// (`min |g_interior| <= factor · (max g - min g) + zero_tol`), and the dense pass then
    /// samples that step again. The step's ends are the same points on both
    /// interpolants, so a guard at zero there (one just reset, or about to fire in the
    /// next step) is not by itself a close call.
    // Inlined into its two call sites, so `cheap` and `refine` are constants there.
    #[inline(always)]
    fn scan_guards(&mut self, h: f64, cheap: bool, refine: bool) -> Option<(f64, usize)> {
        let n_guards = self.system.guards(self.mode).len();
        let samples = self.step_samples;
        let plan = Sampling {
            samples,
            dtheta: 1.0 / (samples + 1) as f64,
            zero_tol: self.options.zero_tol,
        };
        let zero_tol = plan.zero_tol;
        let mut best: Option<(f64, usize)> = None;
        for j in 0..n_guards {
            self.g_end[j] = f64::NAN;
            // A guard that evaluated to NaN ends the scan (`guard_nan` names it).
            let GuardScan {
                side,
                bracket,
                near,
                lo,
                hi,
            } = self.sample_guard(j, h, cheap, best, plan)?;
            // The factor is at most 1: most guards are decided without computing it.
            if cheap
                && near <= (hi - lo) + zero_tol
                && near <= self.step_close_call() * (hi - lo) + zero_tol
            {
                return Some((1.0, j)); // too close a call for the cheap interpolant
            }
            if let Some((a, fa, b, fb)) = bracket {
                if !refine {
                    return Some((b, j));
                }
                let root = self.refine(j, side, (a, fa), (b, fb), h);
                if best.is_none_or(|(bt, _)| root < bt) {
                    best = Some((root, j));
                }
            }
        }
        best
    }

    /// Sample guard `j` at the step's samples in order, up to its first bracket (or to
    /// where it can no longer beat `best`, the earliest event found so far); `None` when
    /// it evaluated to NaN (then `guard_nan` names it).
    #[inline(always)]
    fn sample_guard(
        &mut self,
        j: usize,
        h: f64,
        cheap: bool,
        best: Option<(f64, usize)>,
        plan: Sampling,
    ) -> Option<GuardScan> {
        let Sampling {
            samples,
            dtheta,
            zero_tol,
        } = plan;
        let mode = self.mode;
        let direction = self.system.guards(mode)[j].direction;
        let mut side = self.armed[j];
        // (theta, side · g) of the last point seen on the safe side; the start of an
        // armed guard's step is safe by definition and its value is not known here.
        let mut safe: Option<(f64, Option<f64>)> =
            if side != 0.0 { Some((0.0, None)) } else { None };
        let mut bracket: Option<(f64, Option<f64>, f64, f64)> = None;
        // The cheap pass's closeness test: least |g| and the range of g seen.
        let (mut near, mut lo, mut hi) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        if cheap {
            let g0 = match self.g_start[j] {
                g if !g.is_nan() => g,
                _ => self.system.guard(mode, j, self.t, &self.x, &self.u),
            };
            (lo, hi) = (g0, g0);
        }
        for s in 1..=samples + 1 {
            let theta = self.sample_theta[s - 1];
            if best.is_some_and(|(b, _)| theta > b + dtheta) {
                break; // cannot beat the earliest event found so far
            }
            let g = self.guard_at_sample(j, s, samples, h, cheap);
            if g.is_nan() {
                self.guard_nan = Some(j);
                return None;
            }
            if cheap {
                (lo, hi) = (lo.min(g), hi.max(g));
                if s <= samples {
                    near = near.min(g.abs());
                }
            }
            if side == 0.0 {
                if g.abs() > zero_tol {
                    let want = match direction {
                        Direction::Falling => 1.0,
                        Direction::Rising => -1.0,
                        Direction::Either => g.signum(),
                    };
                    if want * g > 0.0 {
                        side = want;
                        safe = Some((theta, Some(want * g)));
                        continue;
                    }
                }
                continue;
            }
            if side * g <= 0.0 {
                let (a, fa) = safe.unwrap_or((0.0, None));
                bracket = Some((a, fa, theta, side * g));
                break;
            }
            safe = Some((theta, Some(side * g)));
        }
        Some(GuardScan {
            side,
            bracket,
            near,
            lo,
            hi,
        })
    }

    /// Illinois regula falsi on `side · g(θ)` in `[a, b]` where it is `> 0` at `a` and
    /// `<= 0` at `b`; returns a `θ` at or just past the crossing. The values at the ends
    /// come from the sampling that found the bracket (`fa` is evaluated here when the
    /// bracket starts at the step's start, where sampling did not look).
    fn refine(
        &mut self,
        j: usize,
        side: f64,
        (mut a, fa): (f64, Option<f64>),
        (mut b, mut fb): (f64, f64),
        h: f64,
    ) -> f64 {
        let tol_t = self
            .options
            .event_tol
            .max(4.0 * f64::EPSILON * self.t.abs().max(1.0));
        let tol = tol_t / h;
        let mut fa = match fa {
            Some(v) => v,
            None => side * self.guard_at(j, a, h),
        };
        if fa <= 0.0 {
            // The safe point was the start where the guard was exactly zero.
            fa = f64::MIN_POSITIVE;
        }
        let mut last_side = 0i8;
        for _ in 0..200 {
            if b - a <= tol {
                break;
            }
            let mut c = b - fb * (b - a) / (fb - fa);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            // Keep the root bracket shrinking even when regula falsi stalls.
            let w = b - a;
            if c - a < 1e-3 * w {
                c = a + 1e-3 * w;
            } else if b - c < 1e-3 * w {
                c = b - 1e-3 * w;
            }
            let fc = side * self.guard_at(j, c, h);
            if fc == 0.0 {
                b = c;
                break;
            }
            if fc <= 0.0 {
                b = c;
                fb = fc;
                if last_side == -1 {
                    fa *= 0.5;
                }
                last_side = -1;
            } else {
                a = c;
                fa = fc;
                if last_side == 1 {
                    fb *= 0.5;
                }
                last_side = 1;
            }
        }
        b
    }
}
