//! The group actions (offset, speed, energy, time shift, the CPG's adjoint) in the app: the
//! composed action of the current values, the reference limit cycle (every action at the
//! identity) and its image under the action, the predicted cycle, against the measured one.
//!
//! Everything physical is the core's: [`ModelKind::group_action`] composes the element,
//! [`ModelKind::group_action_is_exact`] says whether the prediction is exact, and the
//! prediction is the reference orbit mapped sample by sample, with no simulation.
//!
//! The reference cycle is computed in the background like the current one
//! ([`crate::cycle`]), and again only when the reference scenario changes (a non-action
//! parameter, the terrain, another scenario): moving an action's slider only maps it
//! anew. While every action is at the identity the reference *is* the current cycle, so
//! no second job runs for it.
//!
//! [`ModelKind::group_action`]: moit_core::models::ModelKind::group_action
//! [`ModelKind::group_action_is_exact`]: moit_core::models::ModelKind::group_action_is_exact

use moit_core::models::group::{self, GroupValues};
use moit_core::params::{ParamGroup, ParamSpec};
use moit_core::scenario::Scenario;
use moit_core::symmetry::Action;

use super::AppState;
use crate::cycle::{CycleStatus, LimitCycle};
use crate::series::Sample;

/// The step of a nudge is rounded to this grid, so that repeated key presses land on the
/// values one would type (1.05, not 1.0500000000000003).
const NUDGE_GRID: f64 = 1e9;

/// `scenario` with every group parameter at its default (the identity): the motion the
/// actions transform.
pub fn reference_scenario(scenario: &Scenario) -> Scenario {
    let mut reference = scenario.clone();
    // The initial state follows (x0, not g(x0)); if it cannot, the cycle search says so.
    let _ = reference.set_params(group::at_identity(&scenario.params));
    reference
}

fn action_specs(scenario: &Scenario) -> Vec<ParamSpec> {
    scenario
        .params
        .specs()
        .iter()
        .filter(|s| s.group == ParamGroup::Action)
        .copied()
        .collect()
}

/// The reference cycle mapped by the current action, and how it compares with the
/// measured cycle of the actioned scenario.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The action `g` of the current values.
    pub action: Action,
    /// Whether `g` is exact here (else the gap to the measured cycle is the approximation's).
    pub exact: bool,
    /// The reference cycle's period `T_ref`.
    pub reference_period: f64,
    /// `T_ref / s`.
    pub period: f64,
    /// `g` of the reference orbit, sample by sample (times mapped too).
    pub orbit: Vec<Sample>,
    /// The measured period (the actioned scenario's cycle), once known.
    pub measured_period: Option<f64>,
    /// Max-norm distance over the measured cycle's free coordinates between `g(x*_ref)`
    /// and the measured fixed point, once both are known.
    pub conjugacy_error: Option<f64>,
}

impl AppState {
    /// The group parameters of the current model, in table order.
    pub fn action_specs(&self) -> Vec<ParamSpec> {
        action_specs(&self.scenario)
    }

    /// The composed action `g` of the current group parameters (the core's error if the
    /// values do not compose).
    pub fn group_action(&self) -> Result<Action, String> {
        self.model_kind()
            .group_action(&self.scenario.params)
            .map_err(|e| e.to_string())
    }

    /// Whether the action of the current values is exact (the core's
    /// `group_action_is_exact`).
    pub fn group_action_is_exact(&self) -> bool {
        self.model_kind()
            .group_action_is_exact(&self.scenario.params)
    }

    /// Whether every group parameter is at its default.
    pub fn actions_at_identity(&self) -> bool {
        GroupValues::of(&self.scenario.params).is_identity()
    }

    /// Set every group parameter back to its default, in one live change.
    pub fn reset_group_actions(&mut self) -> Result<(), String> {
        let changes: Vec<(&'static str, f64)> = self
            .action_specs()
            .iter()
            .map(|s| (s.key, s.default))
            .collect();
        self.set_params(&changes)
    }

    /// Add `delta` to parameter `key` (a key press); `Ok(false)` when the model has no
    /// such parameter. Out of range: the core's error, kept for display, and the value
    /// stays.
    pub fn nudge_param(&mut self, key: &str, delta: f64) -> Result<bool, String> {
        let Ok(value) = self.scenario.params.try_get(key) else {
            return Ok(false);
        };
        let next = ((value + delta) * NUDGE_GRID).round() / NUDGE_GRID;
        self.set_param(key, next).map(|()| true)
    }

    /// Add `delta` to parameter `key` as [`AppState::nudge_param`] does, but clamped to
    /// the range of its table entry (the swim view's steering: a key held at the end of
    /// the range stays there, with no error). `Ok(false)` when the model has no such
    /// parameter or the value is already at the end of the range.
    pub fn nudge_param_clamped(&mut self, key: &str, delta: f64) -> Result<bool, String> {
        let Ok(value) = self.scenario.params.try_get(key) else {
            return Ok(false);
        };
        let specs = self.scenario.params.specs();
        let Some(spec) = specs.iter().find(|s| s.key == key) else {
            return Ok(false);
        };
        let next = ((value + delta) * NUDGE_GRID).round() / NUDGE_GRID;
        let next = next.clamp(spec.min, spec.max);
        if next == value {
            return Ok(false);
        }
        self.set_param(key, next).map(|()| true)
    }

    /// The reference cycle (every action at the identity): not applicable, computing,
    /// ready or failed.
    pub fn reference_cycle_status(&self) -> &CycleStatus {
        if self.reference_shared {
            self.cycle.status()
        } else {
            self.reference.status()
        }
    }

    /// The reference cycle, once known.
    pub fn reference_cycle(&self) -> Option<&LimitCycle> {
        match self.reference_cycle_status() {
            CycleStatus::Ready(c) => Some(c),
            _ => None,
        }
    }

    /// The predicted cycle `g · C_ref`, once the reference cycle is known.
    pub fn prediction(&self) -> Option<Prediction> {
        let reference = self.reference_cycle()?;
        let action = self.group_action().ok()?;
        let map = |x: &[f64]| {
            let mut out = x.to_vec();
            action.apply_state(x, &mut out);
            out
        };
        let orbit = reference
            .orbit
            .iter()
            .map(|s| Sample {
                t: action.apply_time(s.t),
                mode: s.mode,
                x: map(&s.x),
                u: s.u.clone(),
                piece: s.piece,
            })
            .collect();
        let measured = self.limit_cycle();
        let reference_period = reference.cycle.period();
        Some(Prediction {
            exact: self.group_action_is_exact(),
            reference_period,
            period: reference_period / action.time_scale,
            orbit,
            measured_period: measured.map(|c| c.cycle.period()),
            conjugacy_error: measured.and_then(|c| c.distance(&map(&reference.cycle.state))),
            action,
        })
    }

    /// Ask for the cycles of the current scenario: its own, and the reference's when the
    /// reference scenario changed (see the module docs).
    pub(super) fn request_cycles(&mut self) {
        let reference = reference_scenario(&self.scenario);
        if self.actions_at_identity() {
            // The reference is the current cycle itself: no job of its own.
            self.reference_shared = true;
            self.reference.set(CycleStatus::NotApplicable);
        } else if self.reference_of.as_ref() != Some(&reference) {
            self.reference_shared = false;
            self.reference.request(&reference);
        } else if self.reference_shared {
            // The actions leave the identity: the current cycle, the reference's until
            // now, becomes the reference's own (or is computed again if not yet found).
            self.reference_shared = false;
            match self.cycle.status() {
                CycleStatus::Computing => self.reference.request(&reference),
                status => self.reference.set(status.clone()),
            }
        }
        self.reference_of = Some(reference);
        self.cycle.request(&self.scenario);
    }
}
