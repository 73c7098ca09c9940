//! Measurements on foot-actuated and swayed walkers, shared by the thesis tests and the
//! experiments (8.2.1, 8.2.2): which starts walk, the ranges they make, and the energy
//! the foot actuation injects per step beside what the strikes take.

use super::limit;
use crate::Error;
use crate::analysis::Section;
use crate::hybrid::Mode;
use crate::models::Model;
use crate::sim::{Event, Observer, SimOptions, Simulation};

/// One step of a walker: what its heel strike took, what foot actuation gave back, how
/// far it went, and the state just after it.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Time of the strike (s).
    pub t: f64,
    /// Energy the strike's impact took, before any blend (J, ≥ 0).
    pub collision_loss: f64,
    /// Energy foot actuation injected at the strike (J; 0 without).
    pub foot_input: f64,
    /// The state just after the strike (and the blend).
    pub state: Vec<f64>,
}

struct Steps<'a> {
    model: &'a dyn Model,
    steps: Vec<Step>,
}

impl Observer for Steps<'_> {
    fn on_event(&mut self, e: &Event<'_>) {
        let Some(spec) = self.model.cycle_spec() else {
            return;
        };
        let Some(mode_after) = e.mode_after else {
            return;
        };
        if !limit::is_heel_strike(self.model, &spec, e.mode_before, e.guard) {
            return;
        }
        let foot_input = self
            .model
            .foot_actuation_energy(e.mode_before, e.guard, e.x_before, e.x_after)
            .unwrap_or(0.0);
        let before = self.model.energy(e.mode_before, e.x_before).unwrap_or(0.0);
        let after = self.model.energy(mode_after, e.x_after).unwrap_or(0.0);
        self.steps.push(Step {
            t: e.t,
            collision_loss: before - (after - foot_input),
            foot_input,
            state: e.x_after.to_vec(),
        });
    }
    fn uses_dense_output(&self) -> bool {
        false
    }
}

/// Run `model` from `(mode, x)` for up to `steps` heel strikes (or `t_limit` seconds):
/// the steps it took, and whether it took them all (no fall).
pub fn walk(
    model: &dyn Model,
    mode: Mode,
    x: &[f64],
    steps: usize,
    t_limit: f64,
    sim: SimOptions,
) -> Result<(Vec<Step>, bool), Error> {
    let spec = model.cycle_spec().ok_or_else(|| Error::Invalid {
        field: format!("model '{}'", model.kind()),
        message: "has no heel strike to count steps by".into(),
    })?;
    let Section::Event {
        mode: sm,
        guard: sg,
    } = spec.section
    else {
        return Err(Error::Invalid {
            field: format!("model '{}'", model.kind()),
            message: "its cycle's section is not a strike".into(),
        });
    };
    let mut sim = Simulation::new(model, mode, x, sim)?;
    let mut obs = Steps {
        model,
        steps: Vec::new(),
    };
    let mut ok = true;
    while obs.steps.len() < steps {
        let limit = sim.time() + t_limit;
        let strike =
            |m: Mode, g: usize| (m == sm && g == sg) || limit::is_heel_strike(model, &spec, m, g);
        if sim.run_to_event(limit, &mut obs, strike).is_err() {
            ok = false;
            break;
        }
    }
    Ok((obs.steps, ok))
}

/// The cycle's post-strike state with the first velocity (`q̇1`, index `dof`) scaled by
/// `k`: the starts of the thesis's velocity range (AC-FA-4).
pub fn scaled_start(cycle_state: &[f64], dof: usize, k: f64) -> Vec<f64> {
    let mut x = cycle_state.to_vec();
    x[dof] *= k;
    x
}

/// The runs of consecutive `true` in `ok` over the increasing grid `ks`, as intervals
/// `[first, last]` of grid points.
pub fn intervals(ks: &[f64], ok: &[bool]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut open: Option<f64> = None;
    for (i, (&k, &good)) in ks.iter().zip(ok).enumerate() {
        match (good, open) {
            (true, None) => open = Some(k),
            (false, Some(a)) => {
                out.push((a, ks[i - 1]));
                open = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(&b)) = (open, ks.last()) {
        out.push((a, b));
    }
    out
}

/// Intervals as text: `[0.80, 1.25] ∪ [1.30, 1.35]` (`∅` for none).
pub fn intervals_text(iv: &[(f64, f64)]) -> String {
    if iv.is_empty() {
        return "∅".into();
    }
    iv.iter()
        .map(|(a, b)| format!("[{a:.3}, {b:.3}]"))
        .collect::<Vec<_>>()
        .join(" ∪ ")
}
