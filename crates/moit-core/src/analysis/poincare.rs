//! The Poincaré map of a hybrid system: sections, the map over chosen free coordinates,
//! its finite-difference Jacobian, and the errors of the analysis tools.
//!
//! ```text
//!   section Σ:  after the jump of a chosen guard (an impact), or a plane x_i = c crossed
//!               in a direction
//!   map P:      y ∈ R^k (the free coordinates) ─embed→ x₀ ─flow to Σ→ x₁ ─project→ P(y)
//!   DP:         central differences, column c: (P(y + h e_c) - P(y - h e_c)) / 2h,
//!               h = fd_step · max(|y_c|, 1)
//! ```

use nalgebra::DMatrix;

use crate::Error;
use crate::hybrid::{
    Direction, GuardSpec, HybridSystem, Jump, Mode, Termination, TerminationKind,
    delegate_hybrid_methods,
};
use crate::sim::{Outcome, SimOptions, Simulation};

/// Where a Poincaré map samples the flow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// Just after each jump through guard `guard` of mode `mode`.
    Event {
        /// Mode whose guard defines the section.
        mode: Mode,
        /// Guard index.
        guard: usize,
    },
    /// When state component `index` crosses `value` in `direction`.
    Plane {
        /// State component.
        index: usize,
        /// Value of the plane.
        value: f64,
        /// Crossing direction (of `x[index] - value`).
        direction: Direction,
    },
}

/// Errors of the analysis tools.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The model fell (or otherwise ended) before returning to the section.
    #[error("the model {termination} before returning to the section (t = {t} s)")]
    Ended {
        /// Why.
        termination: Termination,
        /// When.
        t: f64,
    },
    /// No return to the section within the time limit.
    #[error("no return to the section within {t_limit} s")]
    NoReturn {
        /// The limit.
        t_limit: f64,
    },
    /// The run ended some other way (Zeno, integrator failure, limits).
    #[error("the map left its domain: {0}")]
    LeftDomain(Outcome),
    /// Newton's method did not converge.
    #[error("Newton did not converge in {iterations} iterations (residual {residual:.3e})")]
    NewtonFailed {
        /// Iterations made.
        iterations: usize,
        /// Final residual |P(y) - y|.
        residual: f64,
    },
    /// The Newton matrix DP - I is singular (a neutral direction in the free coordinates).
    #[error("DP - I is singular at y = {y:?}: remove neutral coordinates from the free set")]
    Singular {
        /// Where.
        y: Vec<f64>,
    },
    /// Bad setup (dimensions, indices, options).
    #[error(transparent)]
    Setup(#[from] Error),
}

impl AnalysisError {
    /// Whether the error is a fall of the model.
    pub fn is_fall(&self) -> bool {
        matches!(self, AnalysisError::Ended { termination, .. } if termination.kind == TerminationKind::Fall)
    }
}

/// A system with one extra guard (a plane section) that jumps to the same mode with the
/// same state, so a simulation can stop there.
struct WithPlane<'a, S: ?Sized> {
    inner: &'a S,
    index: usize,
    value: f64,
    guards: Vec<Vec<GuardSpec>>,
}

impl<S: HybridSystem + ?Sized> HybridSystem for WithPlane<'_, S> {
    delegate_hybrid_methods!(|s| s.inner =>
        dim, input_dim, state_name, mode_count, mode_name, flow, flow_constants,
        flow_prepared, check);
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        &self.guards[mode]
    }
    fn guard(&self, mode: Mode, index: usize, t: f64, x: &[f64], u: &[f64]) -> f64 {
        if index < self.guards[mode].len() - 1 {
            self.inner.guard(mode, index, t, x, u)
        } else {
            x[self.index] - self.value
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        if index < self.guards[mode].len() - 1 {
            self.inner.reset(mode, index, t, x, u, xp)
        } else {
            xp.copy_from_slice(x);
            Jump::To(mode)
        }
    }
}

/// One application of a Poincaré map.
#[derive(Debug, Clone, PartialEq)]
pub struct Return {
    /// Free coordinates at the return.
    pub y: Vec<f64>,
    /// Full state at the return.
    pub x: Vec<f64>,
    /// Mode at the return.
    pub mode: Mode,
    /// Time taken (the period, at a fixed point).
    pub time: f64,
}

/// A Poincaré map of a hybrid system on a section, over chosen free coordinates.
pub struct PoincareMap<S: HybridSystem> {
    system: S,
    section: Section,
    mode: Mode,
    base: Vec<f64>,
    /// The free coordinates (for the fixed-point and convergence code beside this file).
    pub(super) free: Vec<usize>,
    options: SimOptions,
    /// Longest time allowed for one return (seconds).
    pub t_limit: f64,
    /// Returns per application (2 for a period-two gait).
    pub returns: usize,
    /// Start time of each application (for systems whose flow depends on `t`; each
    /// return continues from the time the previous one reached).
    pub t0: f64,
    complete: Option<Completion>,
}

/// Completes an embedded state: sets the coordinates that depend on the free ones (a ball
/// after a bounce sits on the paddle, whose position is a function of the CPG's state; a
/// walker's feet are both on the ground just after heel strike).
pub type Completion = Box<dyn Fn(&mut [f64]) + Send + Sync>;

impl<S: HybridSystem> PoincareMap<S> {
    /// A map that starts in `mode` from `base` (with the free coordinates replaced) and
    /// stops at the next crossing of `section`. `free` lists the state indices it acts on.
    pub fn new(
        system: S,
        section: Section,
        mode: Mode,
        base: &[f64],
        free: &[usize],
        options: SimOptions,
    ) -> Result<Self, AnalysisError> {
        let n = system.dim();
        if base.len() != n {
            return Err(Error::Dimension {
                field: "base state".into(),
                expected: n,
                got: base.len(),
            }
            .into());
        }
        if n == 0 || free.is_empty() || free.iter().any(|&i| i >= n) {
            return Err(Error::Invalid {
                field: "free coordinates".into(),
                message: format!(
                    "need at least one index, each in [0, {}]",
                    n.saturating_sub(1)
                ),
            }
            .into());
        }
        match section {
            Section::Event { mode: m, guard } => {
                if m >= system.mode_count() || guard >= system.guards(m).len() {
                    return Err(Error::Invalid {
                        field: "section".into(),
                        message: format!("mode {m} has no guard {guard}"),
                    }
                    .into());
                }
            }
            Section::Plane { index, .. } => {
                if index >= n {
                    return Err(Error::Invalid {
                        field: "section".into(),
                        message: format!("state index {index} out of [0, {}]", n.saturating_sub(1)),
                    }
                    .into());
                }
            }
        }
        options.validate()?;
        Ok(Self {
            system,
            section,
            mode,
            base: base.to_vec(),
            free: free.to_vec(),
            t_limit: options.t_max,
            options,
            returns: 1,
            t0: 0.0,
            complete: None,
        })
    }

    /// The free coordinates (state indices) the map acts on.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Set the coordinates that depend on the free ones after each embedding (see
    /// [`Completion`]); the base state gives the rest.
    pub fn with_completion(
        mut self,
        complete: impl Fn(&mut [f64]) + Send + Sync + 'static,
    ) -> Self {
        self.complete = Some(Box::new(complete));
        self
    }

    /// Embed free coordinates into a full state (extra entries of `y` are ignored,
    /// missing ones keep the base state's values).
    pub fn embed(&self, y: &[f64]) -> Vec<f64> {
        let mut x = self.base.clone();
        for (&i, v) in self.free.iter().zip(y) {
            x[i] = *v;
        }
        if let Some(complete) = &self.complete {
            complete(&mut x);
        }
        x
    }

    /// Apply the map once (or `returns` times).
    pub fn apply(&self, y: &[f64]) -> Result<Return, AnalysisError> {
        if y.len() != self.free.len() {
            return Err(Error::Dimension {
                field: "map argument".into(),
                expected: self.free.len(),
                got: y.len(),
            }
            .into());
        }
        if self.returns == 0 {
            return Err(Error::OutOfRange {
                field: "returns".into(),
                value: 0.0,
                range: "[1, inf)".into(),
            }
            .into());
        }
        let mut x = self.embed(y);
        let mut mode = self.mode;
        let mut time = 0.0;
        for _ in 0..self.returns {
            let (xr, mr, t) = self.one_return(self.t0 + time, mode, &x)?;
            // Returns in vanishing time are the map's view of a Zeno pile-up (a wheel
            // rocking to rest between two spokes): the map leaves its domain there.
            if t < self.options.zeno_interval {
                return Err(AnalysisError::LeftDomain(Outcome::Zeno {
                    t_last: time + t,
                    t_accumulation: time + t,
                    mode: mr,
                }));
            }
            x = xr;
            mode = mr;
            time += t;
        }
        let y = self.free.iter().map(|&i| x[i]).collect();
        Ok(Return { y, x, mode, time })
    }

    fn one_return(
        &self,
        t0: f64,
        mode: Mode,
        x0: &[f64],
    ) -> Result<(Vec<f64>, Mode, f64), AnalysisError> {
        let map_outcome = |o: Outcome| match o {
            Outcome::Terminated { t, termination } => AnalysisError::Ended { termination, t },
            Outcome::NoEvent { .. } | Outcome::TimeUp { .. } => AnalysisError::NoReturn {
                t_limit: self.t_limit,
            },
            other => AnalysisError::LeftDomain(other),
        };
        match self.section {
            Section::Event { mode: sm, guard } => {
                let mut sim = Simulation::new_at(&self.system, t0, mode, x0, self.options)?;
                let t = sim
                    .run_to_event(t0 + self.t_limit, &mut (), |m, g| m == sm && g == guard)
                    .map_err(map_outcome)?;
                Ok((sim.state().to_vec(), sim.mode(), t - t0))
            }
            Section::Plane {
                index,
                value,
                direction,
            } => {
                let guards = (0..self.system.mode_count())
                    .map(|m| {
                        let mut g = self.system.guards(m).to_vec();
                        g.push(GuardSpec {
                            name: "section",
                            direction,
                        });
                        g
                    })
                    .collect();
                let wrapped = WithPlane {
                    inner: &self.system,
                    index,
                    value,
                    guards,
                };
                let mut sim = Simulation::new_at(&wrapped, t0, mode, x0, self.options)?;
                let t = sim
                    .run_to_event(t0 + self.t_limit, &mut (), |m, g| {
                        g == wrapped.guards[m].len() - 1
                    })
                    .map_err(map_outcome)?;
                Ok((sim.state().to_vec(), sim.mode(), t - t0))
            }
        }
    }

    /// Finite-difference Jacobian of the map at `y` (central differences).
    pub fn jacobian(&self, y: &[f64], fd_step: f64) -> Result<DMatrix<f64>, AnalysisError> {
        let k = y.len();
        let mut j = DMatrix::zeros(k, k);
        let mut yp = y.to_vec();
        for c in 0..k {
            let h = fd_step * y[c].abs().max(1.0);
            yp[c] = y[c] + h;
            let plus = self.apply(&yp)?.y;
            yp[c] = y[c] - h;
            let minus = self.apply(&yp)?.y;
            yp[c] = y[c];
            for r in 0..k {
                j[(r, c)] = (plus[r] - minus[r]) / (2.0 * h);
            }
        }
        Ok(j)
    }
}
