//! Limit-cycle analysis: Poincaré maps, fixed points, Floquet multipliers, convergence,
//! basins of attraction, and the linearisation of equilibria.
//!
//! ```text
//!   section Σ:  after the jump of a chosen guard (an impact), or a plane x_i = c crossed
//!               in a direction
//!   map P:      y ∈ R^k (the free coordinates) ─embed→ x₀ ─flow to Σ→ x₁ ─project→ P(y)
//!   fixed point y* = P(y*) by damped Newton on F(y) = P(y) - y, with the
//!               finite-difference Jacobian DP (central differences)
//!   Floquet multipliers: eigenvalues of DP(y*); the cycle is stable when all |λ| < 1
//! ```
//!
//! The free coordinates are the state components the map acts on; the others are fixed
//! at the values of the base state (coordinates determined by the section, such as the
//! stance angle after a strike, or neutral ones such as the distance walked, which would
//! otherwise add a trivial multiplier 1 and make Newton singular).
//!
//! ```
//! use moit_core::analysis::{NewtonOptions, PoincareMap, Section};
//! use moit_core::models::RimlessWheel;
//! use moit_core::sim::SimOptions;
//!
//! let wheel = RimlessWheel { alpha: std::f64::consts::PI / 8.0, slope: 0.08, ..RimlessWheel::default() };
//! let base = wheel.post_strike_state(1.0);
//! let map = PoincareMap::new(&wheel, Section::Event { mode: 0, guard: 0 }, 0, &base, &[1],
//!     SimOptions::default()).unwrap();
//! let fp = map.fixed_point(&[1.0], &NewtonOptions::default()).unwrap();
//! assert!((fp.y[0] - wheel.steady_speed().unwrap()).abs() < 1e-8);
//! assert!((fp.multipliers[0].0 - wheel.return_map_slope()).abs() < 1e-5);
//! ```

use nalgebra::{DMatrix, DVector};

mod cycle_spec;
pub use cycle_spec::CycleSpec;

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

/// Settings of the damped Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Converged when `max |P(y) - y| <` this.
    pub tol: f64,
    /// Largest number of Newton iterations.
    pub max_iterations: usize,
    /// Relative finite-difference step for the Jacobian.
    pub fd_step: f64,
    /// Largest number of step halvings per iteration.
    pub max_halvings: usize,
}

impl NewtonOptions {
    /// Check the settings; the error names the field and the allowed range.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field: &str, value: f64, range: &str| {
            Err(Error::OutOfRange {
                field: format!("newton.{field}"),
                value,
                range: range.into(),
            })
        };
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return bad("tol", self.tol, "(0, inf)");
        }
        if !(self.fd_step.is_finite() && self.fd_step > 0.0 && self.fd_step < 1.0) {
            return bad("fd_step", self.fd_step, "(0, 1)");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "[1, inf)");
        }
        Ok(())
    }
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iterations: 50,
            fd_step: 1e-5,
            max_halvings: 12,
        }
    }
}

/// A fixed point of a Poincaré map and its stability.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedPoint {
    /// Free coordinates of the fixed point.
    pub y: Vec<f64>,
    /// Full state at the fixed point.
    pub x: Vec<f64>,
    /// Return time (the period of the cycle).
    pub period: f64,
    /// Jacobian DP of the map at the fixed point (row major, k × k).
    pub jacobian: Vec<f64>,
    /// Floquet multipliers `(re, im)`, largest modulus first.
    pub multipliers: Vec<(f64, f64)>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final residual `max |P(y) - y|`.
    pub residual: f64,
}

impl FixedPoint {
    /// Largest modulus of the multipliers (NaN if any multiplier is NaN).
    pub fn max_abs_multiplier(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|(re, im)| re.hypot(*im))
            .fold(0.0, |a, m| {
                if m.is_nan() || a.is_nan() {
                    f64::NAN
                } else {
                    a.max(m)
                }
            })
    }
    /// Whether the cycle is (linearly) stable: every multiplier inside the unit circle.
    pub fn is_stable(&self) -> bool {
        self.max_abs_multiplier() < 1.0
    }
}

/// How an initial condition behaves under repeated application of the map.
#[derive(Debug, Clone, PartialEq)]
pub enum Convergence {
    /// Within tolerance of the fixed point after this many returns.
    Converged {
        /// Returns needed.
        steps: usize,
    },
    /// The map failed (a fall, no return) after this many returns.
    Failed {
        /// Returns completed before the failure.
        steps: usize,
        /// Why.
        error: AnalysisError,
    },
    /// Still not within tolerance after the allowed number of returns.
    NotConverged {
        /// Distance to the fixed point at the end.
        distance: f64,
    },
}

impl Convergence {
    /// Short code: `converged`, `fall`, `failed`, `not-converged`.
    pub fn code(&self) -> &'static str {
        match self {
            Convergence::Converged { .. } => "converged",
            Convergence::Failed { error, .. } if error.is_fall() => "fall",
            Convergence::Failed { .. } => "failed",
            Convergence::NotConverged { .. } => "not-converged",
        }
    }
}

/// A Poincaré map of a hybrid system on a section, over chosen free coordinates.
pub struct PoincareMap<S: HybridSystem> {
    system: S,
    section: Section,
    mode: Mode,
    base: Vec<f64>,
    free: Vec<usize>,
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

    /// Find a fixed point from `guess` by damped Newton and compute its multipliers.
    pub fn fixed_point(
        &self,
        guess: &[f64],
        opts: &NewtonOptions,
    ) -> Result<FixedPoint, AnalysisError> {
        opts.validate()?;
        let k = guess.len();
        if k != self.free.len() {
            return Err(Error::Dimension {
                field: "Newton guess".into(),
                expected: self.free.len(),
                got: k,
            }
            .into());
        }
        let mut y = guess.to_vec();
        let mut ret = self.apply(&y)?;
        let residual = |r: &Return, y: &[f64]| {
            r.y.iter()
                .zip(y)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let mut res = residual(&ret, &y);
        let mut iterations = 0;
        while res >= opts.tol {
            if iterations >= opts.max_iterations {
                return Err(AnalysisError::NewtonFailed {
                    iterations,
                    residual: res,
                });
            }
            iterations += 1;
            let dp = self.jacobian(&y, opts.fd_step)?;
            let a = dp - DMatrix::identity(k, k);
            let f = DVector::from_iterator(k, ret.y.iter().zip(&y).map(|(p, q)| p - q));
            let delta = a
                .lu()
                .solve(&(-f))
                .filter(|d| d.iter().all(|v| v.is_finite()))
                .ok_or_else(|| AnalysisError::Singular { y: y.clone() })?;
            // Damping: halve the step until the residual decreases and the map is defined.
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..=opts.max_halvings {
                let trial: Vec<f64> = y
                    .iter()
                    .zip(delta.iter())
                    .map(|(a, d)| a + lambda * d)
                    .collect();
                if let Ok(r) = self.apply(&trial) {
                    let rt = residual(&r, &trial);
                    if rt < res {
                        y = trial;
                        ret = r;
                        res = rt;
                        accepted = true;
                        break;
                    }
                }
                lambda *= 0.5;
            }
            if !accepted {
                return Err(AnalysisError::NewtonFailed {
                    iterations,
                    residual: res,
                });
            }
        }
        let dp = self.jacobian(&y, opts.fd_step)?;
        if dp.iter().any(|v| !v.is_finite()) {
            return Err(AnalysisError::Singular { y });
        }
        let multipliers = multipliers_of(&dp);
        let jacobian = (0..k)
            .flat_map(|r| (0..k).map(move |c| (r, c)))
            .map(|(r, c)| dp[(r, c)])
            .collect();
        Ok(FixedPoint {
            y,
            x: ret.x,
            period: ret.time,
            jacobian,
            multipliers,
            iterations,
            residual: res,
        })
    }

    /// Apply the map from `y0` until within `tol` (max norm) of `y_star`.
    pub fn convergence(
        &self,
        y0: &[f64],
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> Convergence {
        let dist = |y: &[f64]| {
            y.iter()
                .zip(y_star)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        if y0.len() != self.free.len() || y_star.len() != self.free.len() {
            return Convergence::Failed {
                steps: 0,
                error: Error::Dimension {
                    field: "convergence start or target".into(),
                    expected: self.free.len(),
                    got: y0.len().min(y_star.len()),
                }
                .into(),
            };
        }
        let mut y = y0.to_vec();
        if dist(&y) < tol {
            return Convergence::Converged { steps: 0 };
        }
        for step in 1..=max_steps {
            match self.apply(&y) {
                Ok(r) => y = r.y,
                Err(error) => {
                    return Convergence::Failed {
                        steps: step - 1,
                        error,
                    };
                }
            }
            if dist(&y) < tol {
                return Convergence::Converged { steps: step };
            }
        }
        Convergence::NotConverged { distance: dist(&y) }
    }

    /// Basin of attraction over a grid of two free coordinates (indices into `y`),
    /// the others held at `y_star`. Cells are in row-major order (y index outer).
    pub fn basin(
        &self,
        grid: &BasinGrid,
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> Vec<BasinCell> {
        (0..grid.len())
            .map(|i| self.basin_cell(grid, i, y_star, tol, max_steps))
            .collect()
    }

    /// One cell of [`PoincareMap::basin`] (for fronts that run cells in parallel).
    pub fn basin_cell(
        &self,
        grid: &BasinGrid,
        cell: usize,
        y_star: &[f64],
        tol: f64,
        max_steps: usize,
    ) -> BasinCell {
        let (a, b) = grid.point(cell);
        let mut y0 = y_star.to_vec();
        if grid.x_index >= y0.len() || grid.y_index >= y0.len() {
            return BasinCell {
                x: a,
                y: b,
                result: Convergence::Failed {
                    steps: 0,
                    error: Error::Invalid {
                        field: "basin grid".into(),
                        message: format!(
                            "x_index {} and y_index {} must be below the number of free coordinates {}",
                            grid.x_index,
                            grid.y_index,
                            y0.len()
                        ),
                    }
                    .into(),
                },
            };
        }
        y0[grid.x_index] = a;
        y0[grid.y_index] = b;
        BasinCell {
            x: a,
            y: b,
            result: self.convergence(&y0, y_star, tol, max_steps),
        }
    }
}

/// A 2-D grid of initial conditions over two free coordinates.
///
/// A start exactly on a guard moving into it does not fire that guard (the zero-start
/// rule of [`crate::sim`]); keep grid edges strictly inside the region bounded by guards
/// (e.g. a wheel's stance range) so edge cells see the physics of their neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinGrid {
    /// Index (into the free coordinates) varied along x.
    pub x_index: usize,
    /// Range along x (inclusive).
    pub x_range: (f64, f64),
    /// Points along x.
    pub nx: usize,
    /// Index varied along y.
    pub y_index: usize,
    /// Range along y (inclusive).
    pub y_range: (f64, f64),
    /// Points along y.
    pub ny: usize,
}

impl BasinGrid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }
    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Coordinates of cell `i`.
    pub fn point(&self, i: usize) -> (f64, f64) {
        let lerp = |r: (f64, f64), n: usize, k: usize| {
            if n <= 1 {
                r.0
            } else {
                r.0 + (r.1 - r.0) * k as f64 / (n - 1) as f64
            }
        };
        (
            lerp(self.x_range, self.nx, i % self.nx.max(1)),
            lerp(self.y_range, self.ny, i / self.nx.max(1)),
        )
    }
}

/// One cell of a basin computation.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinCell {
    /// First coordinate.
    pub x: f64,
    /// Second coordinate.
    pub y: f64,
    /// What happened from there.
    pub result: Convergence,
}

/// The edge of the region where `holds` is true, by bisection: from `ok` (where it holds)
/// and `bad` (where it does not; on either side of `ok`), halve the bracket until it is at
/// most `tol` wide (or cannot be halved further) and return its `ok` end, the last value
/// seen to hold. `holds` is called at midpoints only, so the ends are taken on trust.
///
/// ```
/// use moit_core::analysis::bisect;
///
/// let root2 = bisect(0.0, 2.0, 1e-9, |x| x * x <= 2.0);
/// assert!(root2 <= std::f64::consts::SQRT_2 && std::f64::consts::SQRT_2 - root2 < 1e-9);
/// // The bracket may run downwards: the smallest x with x³ >= 8.
/// let two = bisect(3.0, 0.0, 1e-6, |x| x * x * x >= 8.0);
/// assert!(two >= 2.0 && two - 2.0 < 1e-6);
/// ```
pub fn bisect(mut ok: f64, mut bad: f64, tol: f64, mut holds: impl FnMut(f64) -> bool) -> f64 {
    while (bad - ok).abs() > tol {
        let mid = 0.5 * (ok + bad);
        if mid == ok || mid == bad {
            break;
        }
        if holds(mid) {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    ok
}

/// Eigenvalues `(re, im)` of a square matrix, largest modulus first (empty for a
/// matrix that is not square).
pub fn multipliers_of(m: &DMatrix<f64>) -> Vec<(f64, f64)> {
    if !m.is_square() {
        return Vec::new();
    }
    let mut eig: Vec<(f64, f64)> = m
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    eig.sort_by(|a, b| {
        b.0.hypot(b.1)
            .total_cmp(&a.0.hypot(a.1))
            .then(b.1.total_cmp(&a.1))
    });
    eig
}

/// Jacobian of the flow `∂f/∂x` at `(mode, x)` with input `u`, by central differences.
pub fn linearize<S: HybridSystem + ?Sized>(
    system: &S,
    mode: Mode,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> DMatrix<f64> {
    let n = x.len();
    let mut j = DMatrix::zeros(n, n);
    let mut xp = x.to_vec();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        let h = 1e-6 * x[c].abs().max(1.0);
        xp[c] = x[c] + h;
        system.flow(mode, t, &xp, u, &mut fp);
        xp[c] = x[c] - h;
        system.flow(mode, t, &xp, u, &mut fm);
        xp[c] = x[c];
        for r in 0..n {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// Qualitative type of an equilibrium from the eigenvalues of its linearisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EquilibriumKind {
    /// All eigenvalues in the open left half plane.
    Attractor,
    /// All eigenvalues in the open right half plane.
    Repeller,
    /// Eigenvalues on both sides.
    Saddle,
    /// Some eigenvalue on the imaginary axis (a centre, or degenerate).
    Marginal,
}

/// Classify an equilibrium of `system` at `x` (the flow should vanish there).
pub fn classify_equilibrium<S: HybridSystem + ?Sized>(
    system: &S,
    mode: Mode,
    x: &[f64],
    u: &[f64],
) -> EquilibriumKind {
    let eig = multipliers_of(&linearize(system, mode, 0.0, x, u));
    let eps = 1e-7;
    let neg = eig.iter().filter(|e| e.0 < -eps).count();
    let pos = eig.iter().filter(|e| e.0 > eps).count();
    match (neg, pos) {
        (n, 0) if n == eig.len() => EquilibriumKind::Attractor,
        (0, p) if p == eig.len() => EquilibriumKind::Repeller,
        (n, p) if n > 0 && p > 0 && n + p == eig.len() => EquilibriumKind::Saddle,
        _ => EquilibriumKind::Marginal,
    }
}
