//! Walking a number of steps and measuring the upper body: the heel-strike states and
//! times, the largest `|q_t|` of each step, `q_t` (and the arms) sampled on a uniform
//! grid, the dominant frequency of a sampled signal, and the two cycles the walk is
//! compared with (the damped coupled cycle, the torso-free one). Shared by the tests and
//! the 8.3 experiment.

use super::{KneedWalkerTorso, KneedWalkerTorsoCpg, N, QT};
use crate::analysis::{AnalysisError, FixedPoint, NewtonOptions, PoincareMap, Section};
use crate::hybrid::{HybridSystem, Mode};
use crate::models::Model;
use crate::sim::{Event, Observer, Outcome, SimOptions, Simulation, StepResult, StepView};

/// What [`walk`] saw.
#[derive(Debug, Clone, Default)]
pub struct Walk {
    /// The states just after each heel strike.
    pub strikes: Vec<Vec<f64>>,
    /// The times of the heel strikes (s).
    pub strike_times: Vec<f64>,
    /// The largest `|q_t|` of each step (step `k` ends at heel strike `k`).
    pub max_torso: Vec<f64>,
    /// Uniform samples `(t, q_t, q_a)` every `sample_dt`.
    pub samples: Vec<(f64, f64, f64)>,
    /// How the run ended (`None`: it reached the steps asked for).
    pub outcome: Option<Outcome>,
}

impl Walk {
    /// Mean step period (s) over the heel strikes from `from` on.
    pub fn mean_period(&self, from: usize) -> f64 {
        let t = &self.strike_times;
        if t.len() < from + 2 {
            return f64::NAN;
        }
        (t[t.len() - 1] - t[from]) / (t.len() - 1 - from) as f64
    }
    /// The largest `|q_t|` over steps `from..to` (clamped to the steps walked).
    pub fn max_torso_over(&self, from: usize, to: usize) -> f64 {
        let to = to.min(self.max_torso.len());
        self.max_torso[from.min(to)..to]
            .iter()
            .fold(0.0, |a, &b| a.max(b))
    }
    /// The dominant frequency (Hz, in 0.2-8 Hz) of `q_t` (or, with `arm`, of `q_a`)
    /// after heel strike `from`.
    pub fn frequency_after(&self, from: usize, arm: bool) -> f64 {
        let Some(&t0) = self.strike_times.get(from) else {
            return f64::NAN;
        };
        let s: Vec<(f64, f64)> = self
            .samples
            .iter()
            .filter(|s| s.0 > t0)
            .map(|s| (s.0, if arm { s.2 } else { s.1 }))
            .collect();
        dominant_frequency(&s, 0.2, 8.0)
    }
    /// Whether the walk fell.
    pub fn fell(&self) -> bool {
        self.outcome.as_ref().is_some_and(|o| o.code() == "fall")
    }
}

struct Recorder {
    dt: f64,
    next: f64,
    qt_max: f64,
    walk: Walk,
    buf: Vec<f64>,
    steps: usize,
    torso: usize,
}

impl Observer for Recorder {
    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        self.buf.resize(x.len(), 0.0);
        while self.next <= step.t1() {
            step.state_at(self.next, &mut self.buf);
            let (qt, qa) = (self.buf[self.torso], self.buf[self.torso + 1]);
            self.qt_max = self.qt_max.max(qt.abs());
            self.walk.samples.push((self.next, qt, qa));
            self.next += self.dt;
        }
        self.qt_max = self.qt_max.max(x[self.torso].abs());
    }
    fn on_event(&mut self, e: &Event<'_>) {
        if e.guard_name == "heel-strike" && e.mode_after.is_some() {
            self.walk.strikes.push(e.x_after.to_vec());
            self.walk.strike_times.push(e.t);
            self.walk.max_torso.push(self.qt_max);
            self.qt_max = 0.0;
        }
    }
}

/// Walk `steps` heel strikes of `system` (the torso walker or its CPG walker: `q_t` at
/// index 3) from `(mode, x0)`, sampling every `sample_dt` s.
pub fn walk<S: HybridSystem>(
    system: S,
    mode: Mode,
    x0: &[f64],
    steps: usize,
    sample_dt: f64,
    options: SimOptions,
) -> Walk {
    let mut rec = Recorder {
        dt: sample_dt,
        next: 0.0,
        qt_max: 0.0,
        walk: Walk::default(),
        buf: Vec::new(),
        steps,
        torso: QT,
    };
    let t_max = options.t_max;
    let mut sim = match Simulation::new(system, mode, x0, options) {
        Ok(s) => s,
        Err(_) => return rec.walk,
    };
    while rec.walk.strikes.len() < rec.steps {
        match sim.step(t_max, &mut rec) {
            StepResult::Reached(t) => {
                rec.walk.outcome = Some(Outcome::TimeUp { t });
                break;
            }
            StepResult::Finished(o) => {
                rec.walk.outcome = Some(o);
                break;
            }
            StepResult::Step(_) | StepResult::Event { .. } => {}
        }
    }
    rec.walk
}

/// The dominant frequency (Hz) of the samples `(t, v)` between `f_lo` and `f_hi`: the
/// peak of `|Σ (v − v̄) e^{−2πi f t}|` on a fine grid, refined by a parabola.
pub fn dominant_frequency(samples: &[(f64, f64)], f_lo: f64, f_hi: f64) -> f64 {
    let n = samples.len().max(1) as f64;
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / n;
    let power = |f: f64| {
        let w = 2.0 * std::f64::consts::PI * f;
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, v) in samples {
            let (s, c) = (w * t).sin_cos();
            re += (v - mean) * c;
            im -= (v - mean) * s;
        }
        re * re + im * im
    };
    let k = 2000;
    let df = (f_hi - f_lo) / k as f64;
    let mut best = (f_lo, -1.0);
    for i in 0..=k {
        let f = f_lo + i as f64 * df;
        let p = power(f);
        if p > best.1 {
            best = (f, p);
        }
    }
    let (f0, p0) = best;
    let (pm, pp) = (power(f0 - df), power(f0 + df));
    let denom = pm - 2.0 * p0 + pp;
    if denom.abs() > 0.0 {
        f0 + 0.5 * df * (pm - pp) / denom
    } else {
        f0
    }
}

impl KneedWalkerTorso {
    /// The upper-body angles `(q_t, q_a)` and rates of a state (for phase plots).
    pub fn upper_body(x: &[f64]) -> [f64; 4] {
        [x[QT], x[QT + 1], x[N + QT], x[N + QT + 1]]
    }
}

/// The period-one cycle of the CPG walker `m` on the heel-strike section, by Newton from
/// its default start on the coordinates its cycle spec frees (`|λ|max < 1` needs `d_tor`
/// > 0: undamped, the torso's own oscillation is neutral).
pub fn coupled_cycle(
    m: &KneedWalkerTorsoCpg,
    options: SimOptions,
) -> Result<FixedPoint, AnalysisError> {
    let (mode, x) = m.default_initial();
    let free = m.cycle_spec().map(|s| s.free).unwrap_or_default();
    cycle_on(m, mode, &x, &free, options, 1e-8)
}

/// The legs' and the CPG's coordinates: the torso-free cycle's unknowns.
pub const TORSO_FREE: [usize; 10] = [0, 1, 2, 6, 7, 8, 14, 15, 16, 17];

/// The torso-free cycle: `m` with its upper body clamped upright (`torso_clamp =
/// clamped`), by Newton on [`TORSO_FREE`]; the full state just after heel strike.
pub fn torso_free_cycle(
    m: &KneedWalkerTorsoCpg,
    options: SimOptions,
) -> Result<(Vec<f64>, FixedPoint), AnalysisError> {
    let (mode, x) = m.default_initial();
    let fp = cycle_on(m, mode, &x, &TORSO_FREE, options, 1e-9)?;
    let mut x0 = x;
    for (k, &i) in TORSO_FREE.iter().enumerate() {
        x0[i] = fp.y[k];
    }
    Ok((x0, fp))
}

fn cycle_on(
    m: &KneedWalkerTorsoCpg,
    mode: Mode,
    x: &[f64],
    free: &[usize],
    options: SimOptions,
    tol: f64,
) -> Result<FixedPoint, AnalysisError> {
    let section = Section::Event {
        mode: KneedWalkerTorso::KNEE_LOCKED,
        guard: KneedWalkerTorso::HEEL_STRIKE,
    };
    let map = PoincareMap::new(m, section, mode, x, free, options)?;
    let guess: Vec<f64> = free.iter().map(|&i| x[i]).collect();
    map.fixed_point(
        &guess,
        &NewtonOptions {
            tol,
            ..NewtonOptions::default()
        },
    )
}
