//! The limit cycle a wrapper needs when it is built: foot actuation blends towards the
//! cycle's post-strike velocities, the sine sway is timed by its step period. Found here
//! with the analysis floor directly (damped Newton on the model's own Poincaré map; the
//! services of [`crate::cycle`] sit a floor above the models).

use crate::Error;
use crate::analysis::{CycleSpec, NewtonOptions, PoincareMap, Section};
use crate::hybrid::{HybridSystem, Jump, Mode};
use crate::models::{Model, ModelInfo, ModelKind};
use crate::params::Params;
use crate::sim::{Event, Observer, SimOptions, Simulation};

/// The simulation options the wrappers find cycles with: the kneed walkers' scenario integrator
/// (Dop853 at 1e-10), so the fixed point is good to about 1e-9.
pub fn options() -> SimOptions {
    SimOptions {
        integrator: crate::integrate::Method::Dop853 {
            rtol: 1e-10,
            atol: 1e-10,
            h_max: 0.05,
        },
        t_max: 30.0,
        ..SimOptions::default()
    }
}

/// A walker's limit cycle as the wrappers use it.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitCycle {
    /// The mode at the section (just after the strike).
    pub mode: Mode,
    /// The full state just after the section's strike (distance 0).
    pub state: Vec<f64>,
    /// The return time of the section (one or two steps).
    pub period: f64,
    /// Heel strikes in one period.
    pub steps: usize,
    /// The post-strike states of each heel strike of one period, keyed by the mode and
    /// guard before the strike (one entry for equal legs, two for unbalanced ones).
    pub strikes: Vec<(Mode, usize, Vec<f64>)>,
    /// The distance travelled in one period (m), for walkers that measure it.
    pub step_length: Option<f64>,
    /// The map's multipliers at the fixed point `(re, im)`.
    pub multipliers: Vec<(f64, f64)>,
}

impl LimitCycle {
    /// The duration of one step.
    pub fn step_period(&self) -> f64 {
        self.period / self.steps.max(1) as f64
    }
}

/// Whether `(mode, guard)` of `model` is a heel strike: the biped's answer, else the
/// cycle's section event.
pub(crate) fn is_heel_strike(
    model: &dyn Model,
    spec: &CycleSpec,
    mode: Mode,
    guard: usize,
) -> bool {
    match model.biped() {
        Some(b) => b.is_heel_strike(mode, guard),
        None => {
            matches!(spec.section, Section::Event { mode: m, guard: g } if m == mode && g == guard)
        }
    }
}

/// The initial state of the walker `info` for `params` (the group actions' mapped
/// reference), padded with `extras`.
pub(crate) fn initial_state(
    info: &ModelInfo,
    params: &Params,
    extras: &[f64],
) -> Result<(Mode, Vec<f64>), Error> {
    let kind = ModelKind::from_name(info.name)?;
    let mode = (info.initial)(params, None).0;
    let mut x = crate::models::group::initial(kind, params, None, &|_| {})?;
    x.extend_from_slice(extras);
    Ok((mode, x))
}

fn not_found(field: &str, name: &str, why: impl std::fmt::Display) -> Error {
    Error::Invalid {
        field: format!("params.{field}"),
        message: format!("needs the limit cycle of '{name}', which was not found: {why}"),
    }
}

/// Find `model`'s limit cycle from `(mode, x0)`: the first return to its section, damped
/// Newton on the map of its free coordinates (from the settled returns if Newton fails
/// from the first), then one period run to collect the strikes. Errors name
/// `params.{field}`, the parameter that needed the cycle.
///
/// ```
/// use moit_core::models::{ModelKind, out_of_plane::find_limit_cycle};
///
/// let kind = ModelKind::CompassGait;
/// let model = kind.build(&kind.default_params()).unwrap();
/// let (mode, x) = kind.default_initial(&kind.default_params());
/// let c = find_limit_cycle(model.as_ref(), mode, &x, "foot_r").unwrap();
/// assert_eq!(c.steps, 1);
/// assert!(c.period > 0.5);
/// ```
pub fn find(model: &dyn Model, mode: Mode, x0: &[f64], field: &str) -> Result<LimitCycle, Error> {
    let name = model.kind().name();
    let spec = model.cycle_spec().ok_or_else(|| Error::Invalid {
        field: format!("params.{field}"),
        message: format!("'{name}' has no limit cycle (no cycle spec) to act on"),
    })?;
    let sim = options();
    let all: Vec<usize> = (0..model.dim()).collect();
    let err = |e: crate::analysis::AnalysisError| not_found(field, name, e);
    let first = PoincareMap::new(model, spec.section, mode, x0, &all, sim)
        .map_err(err)?
        .apply(x0)
        .map_err(err)?;
    let mut base = first.x;
    if let Some(d) = spec.distance {
        base[d] = 0.0;
    }
    let map =
        PoincareMap::new(model, spec.section, first.mode, &base, &spec.free, sim).map_err(err)?;
    let y1: Vec<f64> = spec.free.iter().map(|&i| base[i]).collect();
    let newton = NewtonOptions::default();
    let fp = match map.fixed_point(&y1, &newton) {
        Ok(fp) => fp,
        Err(_) => {
            let mut y = y1;
            for _ in 0..60 {
                y = map.apply(&y).map_err(err)?.y;
            }
            // For maps whose integration noise sits above Newton's tolerance (an
            // entrained walker's), as `crate::cycle` does.
            let relaxed = NewtonOptions {
                tol: newton.tol.max(1e-8),
                ..newton
            };
            map.fixed_point(&y, &newton)
                .or_else(|_| map.fixed_point(&y, &relaxed))
                .map_err(err)?
        }
    };
    // A genuine post-strike state (the reset's output), so the constraints the strike
    // sets (a locked knee's q̇3 = q̇2) hold exactly, not to Newton's tolerance.
    let back = map.apply(&fp.y).map_err(err)?;
    let mut state = back.x;
    if let Some(d) = spec.distance {
        state[d] = 0.0;
    }
    let mut strikes = strikes_of(model, &spec, back.mode, &state, fp.period, sim)
        .map_err(|o| not_found(field, name, o))?;
    // The period ends at the section's strike: its target is the fixed point itself, not
    // the state one integration later (they differ by the map's noise, ~1e-10).
    let step_length = spec
        .distance
        .and_then(|d| strikes.last().map(|s| s.2[d] - state[d]));
    if let Some(last) = strikes.last_mut() {
        last.2 = state.clone();
    }
    Ok(LimitCycle {
        mode: back.mode,
        steps: strikes.len(),
        state,
        period: fp.period,
        strikes,
        step_length,
        multipliers: fp.multipliers,
    })
}

struct Strikes<'a> {
    model: &'a dyn Model,
    spec: &'a CycleSpec,
    seen: Vec<(Mode, usize, Vec<f64>)>,
}

impl Observer for Strikes<'_> {
    fn on_event(&mut self, e: &Event<'_>) {
        if e.mode_after.is_some() && is_heel_strike(self.model, self.spec, e.mode_before, e.guard) {
            self.seen.push((e.mode_before, e.guard, e.x_after.to_vec()));
        }
    }
    fn uses_dense_output(&self) -> bool {
        false
    }
}

fn strikes_of(
    model: &dyn Model,
    spec: &CycleSpec,
    mode: Mode,
    state: &[f64],
    period: f64,
    sim: SimOptions,
) -> Result<Vec<(Mode, usize, Vec<f64>)>, String> {
    let mut run = Simulation::new(model, mode, state, sim).map_err(|e| e.to_string())?;
    let mut obs = Strikes {
        model,
        spec,
        seen: Vec::new(),
    };
    let Section::Event {
        mode: sm,
        guard: sg,
    } = spec.section
    else {
        return Err("the cycle's section is not a strike".into());
    };
    run.run_to_event(1.5 * period + 1.0, &mut obs, |m, g| m == sm && g == sg)
        .map_err(|o| format!("{o:?}"))?;
    if obs.seen.is_empty() {
        return Err("no heel strike in one period".into());
    }
    Ok(obs.seen)
}

/// The plain reset of `model` at `(mode, guard)` from `x_before` (a walker's reset reads
/// neither the time nor the inputs): the post-strike state before any blend.
pub(crate) fn plain_reset(
    model: &dyn HybridSystem,
    mode: Mode,
    guard: usize,
    x_before: &[f64],
) -> Option<(Mode, Vec<f64>)> {
    let u = vec![0.0; model.input_dim()];
    let mut xp = vec![0.0; x_before.len()];
    match model.reset(mode, guard, 0.0, x_before, &u, &mut xp) {
        Jump::To(m) => Some((m, xp)),
        Jump::Terminal(_) => None,
    }
}
