//! The transform method on the rimless wheel (thesis 5.2.2, "Transform Method",
//! fig. 5.7): an offset action applied for a while moves the phase portrait so that the
//! current state lies in the other primitive's basin, then is removed.
//!
//! ```text
//!   wheel      θ̈ = (g/l) sin θ + u,  strikes at θ = γ ± α  (models/rimless_wheel.rs)
//!   pulse      u = (g/l)(sin(θ + b) - sin θ)   for the pulse, then u = 0
//!              (thesis 4.9 with V = (g/l) cos θ: the portrait moved by -b, i.e. the flow
//!              of the slope γ + b; the strikes stay at γ ± α, the ground does not move)
//!   rest       on two spokes: θ = γ - α, θ̇ = 0, leaning on the rear spoke
//!   leaves it  when θ̈ > 0 there: sin(γ - α + b) > 0, i.e. b > α - γ (0.3127 at the defaults)
//!   rolling    post-strike θ̇ → θ̇* = cot(2α) √(4 (g/l) sin α sin γ) = 1.0955
//!   vaulting   a post-strike θ̇ below θ̇_min = √(2 (g/l)(1 - cos(α - γ))) = 0.9754 cannot
//!              carry the wheel over the upright spoke: it rocks back and comes to rest
//! ```
//!
//! Forward (rest → roll): from rest, `b = 0.4` for `T_b` seconds, then removed; the wheel
//! must then roll on to its cycle. Without the pulse it never moves, and
//! [`OffsetPulse::minimal_duration`] bisects the shortest `T_b`. Reverse (roll → rest):
//! from the cycle, `b = -0.3` (the flow of an uphill slope) until the first strike after
//! which `θ̇ < θ̇_min`, then removed: the wheel comes to rest.
//!
//! **Rest is a state the hybrid model cannot integrate from**: at `θ = γ - α` the
//! backward-strike guard is at zero and gravity pulls it through, so a simulation started
//! there would not strike (a guard at zero fires only when the flow first carries it to
//! its safe side). **[choice]** A wheel at rest stays at rest, with no integration, while
//! the flow at the rest posture pushes it onto its rear spoke (`θ̈ ≤ 0`: the ground holds
//! it); when `θ̈ > 0` it rolls off the rear spoke and is integrated from there (the guard
//! is then armed). A run that ends in a pile-up of strikes ([`crate::sim::Outcome::Zeno`])
//! has come to rest on two spokes.
//!
//! **[choice]** The pulse is [`Symmetric`] with `Action::offset(-b)` on the plain wheel:
//! the potential-shaping torque of [`crate::symmetry`] and the plant's own strikes. The
//! registry's `offset` group parameter ([`crate::models::group`]) is not used: it is
//! `q ↦ q + b` with the ground turned with it (`OffsetKind::RotateGround`, slope
//! `γ + b`), an exact symmetry that moves the basins together with the state, so it
//! cannot carry a state into another basin, and its range is ±0.15 rad. Here the ground
//! stays and the portrait moves by `-b` (the registry's sign convention, reversed so that
//! `b > 0` is downhill as in the thesis's form). The torque shapes the plain-gravity
//! potential, so on a wheel with its own speed control `eps ≠ 0` the pulsed flow is only
//! close to that of slope `γ + b`. **[choice]** The reverse pulse is removed
//! at the first strike, in either direction, whose post-jump `θ̇` (signed) is below
//! `θ̇_min`. **[choice]** The bisection assumes one threshold between "rests" and "rolls"
//! (the pulse's torque only adds energy while the wheel rolls forward, `u θ̇ > 0`); the
//! bracket it returns was simulated at both ends.

use crate::Error;
use crate::hybrid::{HybridSystem, Mode};
use crate::models::RimlessWheel;
use crate::sim::{Outcome, SimOptions, Simulation};
use crate::symmetry::{Action, Symmetric};

/// A run that is never ended by its clock: strikes and time limits bound it.
const NO_END: f64 = 1e7;

/// The longest the wheel may take between two strikes (s) before a run is given up.
const STRIKE_LIMIT: f64 = 60.0;

/// Forward strike and backward strike: the wheel's guards 0 and 1.
const FORWARD: usize = 0;
const BACKWARD: usize = 1;

/// Where the wheel starts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum PulseStart {
    /// At rest on two spokes: `θ = γ - α`, `θ̇ = 0`.
    Rest,
    /// Just after a forward strike with this speed (rad/s).
    PostStrike(f64),
}

/// When the offset is removed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum PulseEnd {
    /// After this long (s).
    After(f64),
    /// At the first strike after which `θ̇` is below this (rad/s).
    SlowerThan(f64),
}

/// How the wheel ended up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum PulseFate {
    /// At rest on two spokes: it never moved, or its strikes piled up (Zeno).
    Rest,
    /// Rolling on the cycle: the last post-strike speed within the tolerance of `θ̇*`.
    Rolling,
    /// Still rolling after the strikes judged, not yet within the tolerance.
    Moving,
    /// Balanced on one spoke (the upright equilibrium).
    Balanced,
    /// It left the ground (the normal force vanished), during or after the pulse.
    LeftGround,
    /// The run failed or found no strike within its time limit.
    Failed,
}

/// An offset pulse on a rimless wheel: a builder, [`OffsetPulse::run`] and
/// [`OffsetPulse::minimal_duration`]. See the module docs.
///
/// ```
/// use moit_core::models::RimlessWheel;
/// use moit_core::transition::{OffsetPulse, PulseFate};
///
/// let wheel = RimlessWheel::default();
/// // Without a pulse the wheel stays on its two spokes.
/// let still = OffsetPulse::new(wheel).run().unwrap();
/// assert_eq!(still.fate, PulseFate::Rest);
/// assert!(!still.moved);
/// // A pulse b = 0.4 for a second starts it rolling.
/// let r = OffsetPulse::new(wheel).offset(0.4).for_duration(1.0).run().unwrap();
/// assert_eq!(r.fate, PulseFate::Rolling, "{r:?}");
/// assert!(r.error.unwrap() < 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct OffsetPulse {
    wheel: RimlessWheel,
    offset: f64,
    start: PulseStart,
    end: PulseEnd,
    strikes: usize,
    tolerance: f64,
    options: SimOptions,
}

/// What a pulse did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OffsetPulseReport {
    /// The offset `b` (rad).
    pub offset: f64,
    /// Whether the wheel left its starting posture during the pulse (false: the ground
    /// held it at rest).
    pub moved: bool,
    /// When the offset was removed (s); `None` if the run ended first.
    pub t_removed: Option<f64>,
    /// The state `[θ, θ̇, x_contact]` when it was removed.
    pub removed_at: Vec<f64>,
    /// Strikes (either direction) while the offset was on.
    pub strikes_during: usize,
    /// Post-strike speeds of the forward strikes after the removal (rad/s).
    pub post_strike: Vec<f64>,
    /// The wheel's steady post-strike speed `θ̇*` (NaN if it has none).
    pub steady_speed: f64,
    /// `|θ̇⁺ - θ̇*|` at the last forward strike after the removal.
    pub error: Option<f64>,
    /// How it ended up.
    pub fate: PulseFate,
    /// When the run ended (s): the rest's accumulation time, the last strike judged.
    pub t_end: f64,
    /// How the run ended, in words.
    pub note: String,
}

/// A bisected minimal pulse duration: a pulse of `fails` seconds leaves the wheel at
/// rest, one of `works` seconds starts it rolling.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PulseBisection {
    /// The longest duration simulated that does not start the wheel rolling (s).
    pub fails: f64,
    /// The shortest duration simulated that does (s): the minimal `T_b`.
    pub works: f64,
    /// Pulses simulated.
    pub runs: usize,
}

impl OffsetPulse {
    /// A pulse on `wheel` starting at rest, `b = 0`, removed at once; 60 forward strikes
    /// judged after it against `θ̇*` within 1e-6 rad/s; tight integration (rtol 1e-12).
    pub fn new(wheel: RimlessWheel) -> Self {
        let options = SimOptions {
            integrator: crate::integrate::Method::Dop853 {
                rtol: 1e-12,
                atol: 1e-12,
                h_max: 0.05,
            },
            t_max: NO_END,
            ..SimOptions::default()
        };
        Self {
            wheel,
            offset: 0.0,
            start: PulseStart::Rest,
            end: PulseEnd::After(0.0),
            strikes: 60,
            tolerance: 1e-6,
            options,
        }
    }

    /// The offset `b` (rad; > 0 downhill).
    pub fn offset(mut self, b: f64) -> Self {
        self.offset = b;
        self
    }

    /// Remove the offset after `t` seconds.
    pub fn for_duration(mut self, t: f64) -> Self {
        self.end = PulseEnd::After(t);
        self
    }

    /// Remove the offset at the first strike after which `θ̇ < speed`.
    pub fn until_slower_than(mut self, speed: f64) -> Self {
        self.end = PulseEnd::SlowerThan(speed);
        self
    }

    /// Start just after a forward strike at `speed` instead of at rest.
    pub fn from_post_strike(mut self, speed: f64) -> Self {
        self.start = PulseStart::PostStrike(speed);
        self
    }

    /// Judge `n` forward strikes after the removal, `θ̇⁺` against `θ̇*` within `tolerance`.
    pub fn judge(mut self, n: usize, tolerance: f64) -> Self {
        self.strikes = n.max(1);
        self.tolerance = tolerance;
        self
    }

    /// The integrator (and the other run settings; `t_max` is ignored).
    pub fn options(mut self, options: SimOptions) -> Self {
        self.options = SimOptions {
            t_max: NO_END,
            ..options
        };
        self
    }

    /// The wheel's rest state on two spokes, `[γ - α, 0, 0]`.
    pub fn rest_state(&self) -> [f64; 3] {
        self.wheel.post_strike_state(0.0)
    }

    /// The wheel under the pulse.
    pub fn pulsed(&self) -> Result<Symmetric<RimlessWheel>, Error> {
        Symmetric::new(self.wheel, Action::offset(&[-self.offset]))
    }

    /// Run the pulse and what follows it.
    pub fn run(&self) -> Result<OffsetPulseReport, Error> {
        let pulsed = self.pulsed()?;
        let mut report = OffsetPulseReport {
            offset: self.offset,
            moved: false,
            t_removed: None,
            removed_at: Vec::new(),
            strikes_during: 0,
            post_strike: Vec::new(),
            steady_speed: self.wheel.steady_speed().unwrap_or(f64::NAN),
            error: None,
            fate: PulseFate::Failed,
            t_end: 0.0,
            note: String::new(),
        };
        let Some((t, mode, x)) = self.pulse(&pulsed, &mut report)? else {
            return Ok(report);
        };
        report.t_removed = Some(t);
        report.removed_at = x.clone();
        if !report.moved && holds_at_rest(&self.wheel, &x) {
            report.fate = PulseFate::Rest;
            report.t_end = t;
            report.note = "never left its two spokes: the ground holds it".into();
            return Ok(report);
        }
        self.after(t, mode, &x, &mut report)?;
        Ok(report)
    }

    /// The pulse: the time, mode and state at the removal, or `None` when the run ended
    /// first (the report then says how).
    fn pulse(
        &self,
        pulsed: &Symmetric<RimlessWheel>,
        report: &mut OffsetPulseReport,
    ) -> Result<Option<(f64, Mode, Vec<f64>)>, Error> {
        let x0 = match self.start {
            PulseStart::Rest => self.rest_state(),
            PulseStart::PostStrike(v) => self.wheel.post_strike_state(v),
        };
        if self.start == PulseStart::Rest && holds_at_rest(pulsed, &x0) {
            // The pulse pushes the wheel onto its rear spoke: it stays where it is.
            let t = match self.end {
                PulseEnd::After(t) => t,
                PulseEnd::SlowerThan(_) => 0.0,
            };
            return Ok(Some((t, 0, x0.to_vec())));
        }
        report.moved = true;
        let mut sim = Simulation::new(pulsed, 0, &x0, self.options)?;
        let ended = match self.end {
            PulseEnd::After(t) => loop {
                match sim.step(t, &mut ()) {
                    crate::sim::StepResult::Reached(_) => break None,
                    crate::sim::StepResult::Finished(o) => break Some(o),
                    crate::sim::StepResult::Event { .. } => report.strikes_during += 1,
                    crate::sim::StepResult::Step(_) => {}
                }
            },
            PulseEnd::SlowerThan(v) => loop {
                let limit = sim.time() + STRIKE_LIMIT;
                match sim.run_to_event(limit, &mut (), |_, g| g == FORWARD || g == BACKWARD) {
                    Ok(_) => {
                        report.strikes_during += 1;
                        if sim.state()[1] < v {
                            break None;
                        }
                    }
                    Err(o) => break Some(o),
                }
            },
        };
        match ended {
            None => Ok(Some((sim.time(), sim.mode(), sim.state().to_vec()))),
            Some(o) => {
                self.ended(&o, "during the pulse", report);
                Ok(None)
            }
        }
    }

    /// The plain wheel after the removal, through `strikes` forward strikes.
    fn after(
        &self,
        t: f64,
        mode: Mode,
        x: &[f64],
        report: &mut OffsetPulseReport,
    ) -> Result<(), Error> {
        let mut sim = Simulation::new_at(self.wheel, t, mode, x, self.options)?;
        while report.post_strike.len() < self.strikes {
            let limit = sim.time() + STRIKE_LIMIT;
            let mut guard = BACKWARD;
            let strike = sim.run_to_event(limit, &mut (), |_, g| {
                guard = g;
                g == FORWARD || g == BACKWARD
            });
            match strike {
                Ok(_) if guard == FORWARD => report.post_strike.push(sim.state()[1]),
                Ok(_) => {}
                Err(o) => {
                    self.ended(&o, "after the pulse", report);
                    return Ok(());
                }
            }
        }
        let last = report.post_strike.last().copied().unwrap_or(f64::NAN);
        let error = (last - report.steady_speed).abs();
        report.error = Some(error);
        report.t_end = sim.time();
        if error <= self.tolerance {
            report.fate = PulseFate::Rolling;
            report.note = format!("rolling: post-strike speed {last:.9} rad/s");
        } else {
            report.fate = PulseFate::Moving;
            report.note = format!(
                "still {error:.3e} rad/s from the cycle after {} strikes",
                self.strikes
            );
        }
        Ok(())
    }

    /// Record a run that ended by itself.
    fn ended(&self, o: &Outcome, when: &str, report: &mut OffsetPulseReport) {
        let (fate, t) = match o {
            Outcome::Zeno { t_accumulation, .. } => (PulseFate::Rest, *t_accumulation),
            Outcome::Terminated { t, termination } => match termination.kind {
                crate::hybrid::TerminationKind::Rest => (PulseFate::Balanced, *t),
                crate::hybrid::TerminationKind::Escape => (PulseFate::LeftGround, *t),
                crate::hybrid::TerminationKind::Fall => (PulseFate::Failed, *t),
            },
            Outcome::TimeUp { t }
            | Outcome::StepLimit { t }
            | Outcome::EventLimit { t }
            | Outcome::NoEvent { t }
            | Outcome::Failed { t, .. } => (PulseFate::Failed, *t),
        };
        report.fate = fate;
        report.t_end = t;
        report.note = format!("{when}: {o}");
    }

    /// The shortest pulse (to within `tol` seconds) that starts the wheel rolling from
    /// rest, by bisection between 0 and the first of 0.05, 0.1, 0.2, … s (up to 25.6 s)
    /// that works. Errors if none does.
    pub fn minimal_duration(&self, tol: f64) -> Result<PulseBisection, Error> {
        let mut runs = 0;
        let mut rolls = |t: f64| -> Result<bool, Error> {
            runs += 1;
            let r = self.clone().for_duration(t).run()?;
            Ok(r.fate == PulseFate::Rolling)
        };
        let mut works = 0.05;
        while !rolls(works)? {
            works *= 2.0;
            if works > 25.6 {
                return Err(Error::Invalid {
                    field: "offset".into(),
                    message: format!(
                        "no pulse of b = {} up to 25.6 s starts the wheel rolling",
                        self.offset
                    ),
                });
            }
        }
        let mut fails = works / 2.0;
        if works == 0.05 && rolls(0.0)? {
            return Ok(PulseBisection {
                fails: 0.0,
                works: 0.0,
                runs,
            });
        }
        if works == 0.05 {
            fails = 0.0;
        }
        while works - fails > tol {
            let mid = 0.5 * (fails + works);
            if rolls(mid)? {
                works = mid;
            } else {
                fails = mid;
            }
        }
        Ok(PulseBisection { fails, works, runs })
    }
}

/// Whether `system`'s flow at the rest posture `x` (θ̇ = 0) pushes the wheel onto its
/// rear spoke (`θ̈ ≤ 0`), so the ground holds it.
fn holds_at_rest<S: HybridSystem>(system: &S, x: &[f64]) -> bool {
    let mut dx = [0.0; 3];
    system.flow(0, 0.0, x, &[0.0], &mut dx);
    x[1] == 0.0 && dx[1] <= 0.0
}
