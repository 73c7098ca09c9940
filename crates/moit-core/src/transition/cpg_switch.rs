//! Switching the CPG controller where two entrained basins overlap (thesis 5.2.2,
//! "Entrainment Overlap", fig. 5.6).
//!
//! Two scenarios of one model differ only in their parameters (for the ball on its
//! CPG-driven paddle: `ball-cpg`, apex 5, and its adjoint `ball-cpg-height-15`, ε² = 3,
//! apex 15). A [`CpgSwitch`] runs the first until its motion has settled on its cycle,
//! then at a chosen phase of that cycle swaps the model's parameters for the second's and
//! keeps the whole state (the ball's and the CPG's), and watches whether the motion
//! settles on the second cycle:
//!
//! ```text
//!   settle   run A through `settle` crossings of its cycle's section (the ball: a bounce);
//!            T = the time between the last two, m_A = m(x⁺) at the last
//!   switch   at t_s + φ T (φ ∈ [0, 1)): the model rebuilt from B's parameters, the
//!            state x(t_s + φ T) and the mode kept, the clock kept
//!   judge    m(x⁺) after each of the next `within` crossings (default 40);
//!            reached  ⇔  |m - m*| ≤ tol from some crossing k on, through the last one;
//!            `crossings` = k (1-based)
//!   m(x)     the default measure is the ball's apex q + q̇²/(2 g) (g the parameter)
//! ```
//!
//! The thesis expects the switch to succeed wherever the state lies in the overlap
//! `O = B(A'₁) ∩ B(A'₂)`; a phase where it does not is reported as a failure, with the
//! measures it went through, never retried or tuned.
//!
//! **[choice]** Phases are measured from the section (just after a bounce), as fractions
//! of A's settled period. **[choice]** The switch is refused, and reported as a failure,
//! when B's model does not accept the kept state ([`crate::models::Model::check_state`]):
//! for the ball, the position-driven paddle jumps with its output gain (`h_o ↦ 3 h_o`), so
//! just after a bounce the new paddle is above the ball, which the hybrid model cannot
//! start from. **[choice]** The target defaults to B's own settled measure (B run from
//! its scenario's initial state through `settle` crossings) within 0.01; AC-TR-1 sets
//! 15 ± 0.01.

use crate::Error;
use crate::analysis::Section;
use crate::hybrid::Mode;
use crate::models::Model;
use crate::params::Params;
use crate::scenario::Scenario;
use crate::sim::{Outcome, Simulation};

/// A run that is never ended by its clock: the crossings bound it.
const NO_END: f64 = 1e7;

/// How long a crossing may take, in settled periods, before the run is given up.
const CROSSING_PERIODS: f64 = 20.0;

/// What is compared at the section: a number from the parameters and the post-jump state.
pub type SectionMeasure = fn(&Params, &[f64]) -> f64;

/// The apex of a ball's flight from its state `[q, q̇, ..]`: `q + q̇²/(2 g)`, with `g`
/// the parameter `g` (NaN for a model without one).
pub fn ball_apex(params: &Params, x: &[f64]) -> f64 {
    let g = params.try_get("g").unwrap_or(f64::NAN);
    x[0] + x[1] * x[1] / (2.0 * g)
}

/// Switch scenario A's parameters to scenario B's (one model) at a phase of A's settled
/// cycle, the state kept, and judge whether the motion settles on B's cycle. See the
/// module docs for the procedure.
///
/// ```
/// use moit_core::transition::CpgSwitch;
///
/// let s = CpgSwitch::builtin("ball-cpg", "ball-cpg-height-15")
///     .unwrap()
///     .settle(15)
///     .within(12)
///     .target(15.0, 0.05);
/// let r = &s.sweep(&[0.5]).unwrap()[0];
/// // Half a period after a bounce the ball is at its apex, 5 m up.
/// assert!((r.state[0] - 5.0).abs() < 0.05, "{r:?}");
/// assert_eq!(r.measures.len(), 12);
/// ```
#[derive(Debug, Clone)]
pub struct CpgSwitch {
    from: Scenario,
    to: Scenario,
    phase: f64,
    settle: usize,
    within: usize,
    target: Option<(f64, f64)>,
    measure: SectionMeasure,
}

/// One switch: where it happened and what the motion did after it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CpgSwitchReport {
    /// Scenario A (switched from).
    pub from: String,
    /// Scenario B (switched to).
    pub to: String,
    /// The phase of A's cycle at the switch, in `[0, 1)`.
    pub phase: f64,
    /// When the switch happened (s, on A's clock, kept).
    pub t_switch: f64,
    /// A's settled period `T` (s).
    pub period: f64,
    /// A's settled measure (the apex for the ball).
    pub before: f64,
    /// The measure B's cycle should reach.
    pub target: f64,
    /// Within this.
    pub tolerance: f64,
    /// The full state at the switch (A's, kept for B).
    pub state: Vec<f64>,
    /// The measure after each section crossing after the switch.
    pub measures: Vec<f64>,
    /// Whether the measure reached the target and stayed there through the last crossing.
    pub reached: bool,
    /// The crossing (1-based) from which every measure is within the tolerance.
    pub crossings: Option<usize>,
    /// Why the run after the switch is incomplete (a refused switch, a run that ended), if
    /// it is.
    pub note: Option<String>,
}

impl CpgSwitchReport {
    /// One line: the phase, success or failure, the crossings it took, the last measure.
    pub fn summary(&self) -> String {
        let last = self.measures.last().copied().unwrap_or(f64::NAN);
        match (self.reached, &self.note) {
            (true, _) => format!(
                "phase {:.3}: reached {:.4} after {} crossings (last {last:.5})",
                self.phase,
                self.target,
                self.crossings.unwrap_or(0)
            ),
            (false, Some(why)) => format!("phase {:.3}: failed: {why}", self.phase),
            (false, None) => format!(
                "phase {:.3}: not within {} of {:.4} after {} crossings (last {last:.5})",
                self.phase,
                self.tolerance,
                self.target,
                self.measures.len()
            ),
        }
    }
}

/// A's motion settled on its cycle, just after a crossing of its section.
struct Settled {
    /// The time, mode and state there (a model behind `dyn Model` does not clone, so each
    /// phase restarts A's run from here).
    t: f64,
    mode: Mode,
    x: Vec<f64>,
    options: crate::sim::SimOptions,
    period: f64,
    measure: f64,
}

impl CpgSwitch {
    /// Switch from `from` to `to` (two scenarios of one model whose cycle has an event
    /// section); phase 0, 40 crossings to settle and 40 to judge, the target B's own.
    pub fn new(from: &Scenario, to: &Scenario) -> Result<Self, Error> {
        if from.model != to.model {
            return Err(Error::Invalid {
                field: "to.model".into(),
                message: format!(
                    "a parameter switch keeps the model: '{}' and '{}' differ",
                    from.model.info().name,
                    to.model.info().name
                ),
            });
        }
        Ok(Self {
            from: from.clone(),
            to: to.clone(),
            phase: 0.0,
            settle: 40,
            within: 40,
            target: None,
            measure: ball_apex,
        })
    }

    /// [`CpgSwitch::new`] on two built-in scenarios.
    pub fn builtin(from: &str, to: &str) -> Result<Self, Error> {
        Self::new(&Scenario::builtin(from)?, &Scenario::builtin(to)?)
    }

    /// Switch at `phase` (in `[0, 1)`) of A's settled period after a crossing.
    pub fn at_phase(mut self, phase: f64) -> Self {
        self.phase = phase;
        self
    }

    /// Settle A through `n` crossings of its section first (at least 2: the period is the
    /// time between the last two).
    pub fn settle(mut self, n: usize) -> Self {
        self.settle = n.max(2);
        self
    }

    /// Judge B's motion over `n` crossings after the switch.
    pub fn within(mut self, n: usize) -> Self {
        self.within = n.max(1);
        self
    }

    /// The measure B's cycle should reach, and the tolerance.
    pub fn target(mut self, value: f64, tolerance: f64) -> Self {
        self.target = Some((value, tolerance));
        self
    }

    /// What is compared at the section (default [`ball_apex`]).
    pub fn measure(mut self, measure: SectionMeasure) -> Self {
        self.measure = measure;
        self
    }

    /// The switch at the phase set by [`CpgSwitch::at_phase`].
    pub fn run(&self) -> Result<CpgSwitchReport, Error> {
        let mut reports = self.sweep(&[self.phase])?;
        Ok(reports.remove(0))
    }

    /// The switch at each of `phases` (each in `[0, 1)`), from one settled run of A.
    pub fn sweep(&self, phases: &[f64]) -> Result<Vec<CpgSwitchReport>, Error> {
        if let Some(p) = phases.iter().find(|p| !(0.0..1.0).contains(*p)) {
            return Err(Error::OutOfRange {
                field: "phase".into(),
                value: *p,
                range: "[0, 1) of the settled period".into(),
            });
        }
        let settled = self.settle_run(&self.from)?;
        let (target, tolerance) = match self.target {
            Some(t) => t,
            None => (self.settle_run(&self.to)?.measure, 0.01),
        };
        phases
            .iter()
            .map(|&phase| self.switch_at(&settled, phase, target, tolerance))
            .collect()
    }

    /// The section crossing this model's cycle is sampled at.
    fn section(&self) -> Result<(Mode, usize), Error> {
        match (self.from.model.info().cycle)().map(|c| c.section) {
            Some(Section::Event { mode, guard }) => Ok((mode, guard)),
            _ => Err(Error::Invalid {
                field: "from.model".into(),
                message: format!(
                    "'{}' has no cycle sampled at an event: no phase to switch at",
                    self.from.model.info().name
                ),
            }),
        }
    }

    /// Run `scenario` through `settle` crossings of the section.
    fn settle_run(&self, scenario: &Scenario) -> Result<Settled, Error> {
        let (mode, guard) = self.section()?;
        let mut endless = scenario.clone();
        endless.sim.t_max = NO_END;
        let mut sim = endless.simulation()?;
        let mut times = Vec::with_capacity(self.settle);
        for _ in 0..self.settle {
            let t = sim
                .run_to_event(NO_END, &mut (), |m, g| m == mode && g == guard)
                .map_err(|o| ended(scenario, &o))?;
            times.push(t);
        }
        let period = times[times.len() - 1] - times[times.len() - 2];
        let measure = (self.measure)(&scenario.params, sim.state());
        Ok(Settled {
            t: sim.time(),
            mode: sim.mode(),
            x: sim.state().to_vec(),
            options: *sim.options(),
            period,
            measure,
        })
    }

    /// Switch the settled run at `phase` and judge what follows.
    fn switch_at(
        &self,
        settled: &Settled,
        phase: f64,
        target: f64,
        tolerance: f64,
    ) -> Result<CpgSwitchReport, Error> {
        let (mode, guard) = self.section()?;
        let mut sim = Simulation::new_at(
            self.from.build()?,
            settled.t,
            settled.mode,
            &settled.x,
            settled.options,
        )?;
        let t_switch = settled.t + phase * settled.period;
        let mut report = CpgSwitchReport {
            from: self.from.name.clone(),
            to: self.to.name.clone(),
            phase,
            t_switch,
            period: settled.period,
            before: settled.measure,
            target,
            tolerance,
            state: Vec::new(),
            measures: Vec::new(),
            reached: false,
            crossings: None,
            note: None,
        };
        if let Some(o) = sim.run_until(t_switch, &mut ()) {
            report.note = Some(format!("{} ended before the switch: {o}", self.from.name));
            return Ok(report);
        }
        report.state = sim.state().to_vec();
        let mut sim = match switch_parameters(&sim, &self.to) {
            Ok(s) => s,
            Err(e) => {
                report.note = Some(format!("switch refused: {e}"));
                return Ok(report);
            }
        };
        let limit = CROSSING_PERIODS * settled.period;
        for _ in 0..self.within {
            let t_limit = sim.time() + limit;
            match sim.run_to_event(t_limit, &mut (), |m, g| m == mode && g == guard) {
                Ok(_) => report
                    .measures
                    .push((self.measure)(&self.to.params, sim.state())),
                Err(o) => {
                    report.note = Some(format!("{} ended after the switch: {o}", self.to.name));
                    return Ok(report);
                }
            }
        }
        let settled_from = report
            .measures
            .iter()
            .rposition(|m| (m - target).abs() > tolerance)
            .map_or(0, |k| k + 1);
        if settled_from < report.measures.len() {
            report.reached = true;
            report.crossings = Some(settled_from + 1);
        }
        Ok(report)
    }
}

/// The running `sim` with its model rebuilt from `to`'s parameters (and terrain), its
/// time, mode and whole state kept; the options are `sim`'s. This is the switch itself,
/// for a front that switches a run it is showing. Refused (an error) when `to` is a
/// scenario of another model or its model does not accept the state.
///
/// ```
/// use moit_core::scenario::Scenario;
/// use moit_core::transition::switch_parameters;
///
/// let high = Scenario::builtin("ball-cpg-height-15").unwrap();
/// let mut sim = high.simulation().unwrap();
/// sim.run_until(1.0, &mut ());
/// // The apex-5 CPG takes over mid-flight, the ball and CPG state as they are.
/// let low = switch_parameters(&sim, &Scenario::builtin("ball-cpg").unwrap()).unwrap();
/// assert_eq!((low.time(), low.state()), (sim.time(), sim.state()));
/// // Another model's parameters are refused.
/// assert!(switch_parameters(&sim, &Scenario::builtin("rimless-wheel").unwrap()).is_err());
/// ```
pub fn switch_parameters(
    sim: &Simulation<Box<dyn Model>>,
    to: &Scenario,
) -> Result<Simulation<Box<dyn Model>>, Error> {
    if sim.system().kind() != to.model {
        return Err(Error::Invalid {
            field: "to.model".into(),
            message: format!(
                "the run is a '{}', the scenario a '{}'",
                sim.system().kind().info().name,
                to.model.info().name
            ),
        });
    }
    let model = to.build()?;
    model.check_state(sim.mode(), sim.state())?;
    Simulation::new_at(model, sim.time(), sim.mode(), sim.state(), *sim.options())
}

/// A settling run that ended before its crossings.
fn ended(scenario: &Scenario, o: &Outcome) -> Error {
    Error::Invalid {
        field: format!("scenario '{}'", scenario.name),
        message: format!("ended before its motion settled: {o}"),
    }
}
