//! What the phase portrait shows of a stance (a `stance` scenario, or a walker that
//! stopped): its support bands and its basin under the speed action, and the action the
//! fast-convergence schedule applies in the current quarter.
//!
//! ```text
//!   |q| ≤ q_ds         double support (DS)
//!   q_ds < |q| ≤ q_s   single support on one foot (SS)
//!   |q| > q_s          the stance falls
//!   basin              q² + (q̇/(ε ω0))² < q_s²   (Stance::in_basin; ε the speed action)
//! ```
//!
//! The numbers are the core's (`Model::as_stance`, the parameters, the switcher's
//! switch); the app only draws them.

use moit_core::models::group::GroupValues;
use moit_core::transition::{Primitive, Request};

use super::AppState;

/// The action a stance applies now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StanceAction {
    /// No action: the plain spring.
    None,
    /// The speed action (the schedule's outward quarter, or the group's `speed`).
    Speed,
    /// The energy action (the schedule's inward quarter).
    Energy,
}

impl StanceAction {
    /// `none`, `speed` or `energy`.
    pub fn name(self) -> &'static str {
        match self {
            StanceAction::None => "none",
            StanceAction::Speed => "speed",
            StanceAction::Energy => "energy",
        }
    }

    /// The action a mode name says after its `/` (the schedule's modes: `ds/speed`).
    pub fn of_mode(name: &str) -> Option<Self> {
        match name.split_once('/')?.1 {
            "speed" => Some(StanceAction::Speed),
            "energy" => Some(StanceAction::Energy),
            _ => Some(StanceAction::None),
        }
    }
}

/// A stance's support bands, basin and action, for the phase portrait.
#[derive(Debug, Clone, PartialEq)]
pub struct StanceView {
    /// Half-width of double support (m).
    pub q_ds: f64,
    /// Support half-width (m): beyond it the stance falls.
    pub q_s: f64,
    /// Double-support frequency (rad/s).
    pub omega0: f64,
    /// The speed action the basin is stretched by (1: none).
    pub eps: f64,
    /// Whether the fast-convergence schedule runs (the action changes by quarters).
    pub schedule: bool,
    /// The schedule's energy action on the inward quarters, when known.
    pub eps_energy: Option<f64>,
    /// The action now.
    pub action: StanceAction,
    /// A stopped walker's stance was wound up for a walk: its actions are the
    /// switcher's, no longer the stop's `eps`.
    pub wound_up: bool,
}

impl StanceView {
    /// The basin's boundary `q² + (q̇/(ε ω0))² = q_s²` for the speed action `eps`, as
    /// `n` points round it (closed: the last is the first).
    pub fn basin(&self, eps: f64, n: usize) -> Vec<[f64; 2]> {
        let (a, b) = (self.q_s, eps * self.omega0 * self.q_s);
        (0..=n)
            .map(|k| {
                let th = std::f64::consts::TAU * k as f64 / n as f64;
                [a * th.cos(), b * th.sin()]
            })
            .collect()
    }
}

impl AppState {
    /// The stance's view, when the running model is a stance (`Model::as_stance`).
    pub fn stance_view(&self) -> Option<StanceView> {
        let model = self.model();
        let stance = model.as_stance()?;
        let mode_name = model.mode_name(self.sim().mode());
        let scheduled = StanceAction::of_mode(&mode_name);
        let standing = self.primitive() == Primitive::Stand;
        let (eps, eps_energy) = if standing {
            // A stopped walker: the speed action its stop chose (the switch says it).
            let eps = self
                .switches()
                .iter()
                .rev()
                .find(|s| s.request == Request::Stop)
                .map_or(1.0, |s| s.eps);
            (eps, None)
        } else {
            let p = &self.scenario().params;
            match scheduled {
                Some(_) => (
                    p.try_get("eps_speed").unwrap_or(1.0),
                    p.try_get("eps_energy").ok(),
                ),
                None => (GroupValues::of(p).speed, None),
            }
        };
        let action = match scheduled {
            Some(a) => a,
            None if eps != 1.0 => StanceAction::Speed,
            None => StanceAction::None,
        };
        Some(StanceView {
            q_ds: stance.q_ds(),
            q_s: stance.q_s(),
            omega0: stance.omega0,
            eps,
            schedule: scheduled.is_some(),
            eps_energy,
            action,
            wound_up: standing
                && self
                    .journey()
                    .iter()
                    .rev()
                    .take_while(|r| !r.event.starts_with("stop"))
                    .any(|r| r.event == "wind-up"),
        })
    }
}
