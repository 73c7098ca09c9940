//! What persists between runs (eframe storage): [`Settings`], kept apart from the runtime
//! state (`serde(default)`: a field missing from older storage takes its default).

use super::{AppState, DEFAULT_PUSH, PUSH_RANGE, SPEED_RANGE, default_scenario};

/// Settings kept between runs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The last scenario opened: a built-in name or a path.
    pub scenario: String,
    /// Playback speed.
    pub speed: f64,
    /// End runs at the scenario's `t_max`.
    pub stop_at_t_max: bool,
    /// Path in the "Scenario file" field.
    pub scenario_path: String,
    /// Size of a push or pull.
    pub push_size: f64,
    /// Where "Export" writes: `<this>.csv` (the trace) and `<this>-phase.png`.
    pub export_path: String,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scenario: default_scenario().to_string(),
            speed: 1.0,
            stop_at_t_max: true,
            scenario_path: "scenario.toml".to_string(),
            push_size: DEFAULT_PUSH,
            export_path: "moit-export".to_string(),
        }
    }
}

impl Settings {
    /// Apply the playback settings to `state`: the speed and push size clamped to their
    /// ranges (a speed that is not finite is 1, a push size that is not finite is left
    /// alone), and whether to stop at `t_max`.
    pub fn apply(&self, state: &mut AppState) {
        state.speed = if self.speed.is_finite() {
            self.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end())
        } else {
            1.0
        };
        state.stop_at_t_max = self.stop_at_t_max;
        if self.push_size.is_finite() {
            state.push_size = self.push_size.clamp(*PUSH_RANGE.start(), *PUSH_RANGE.end());
        }
    }

    /// The settings of `state` now, with the two text fields of the window.
    pub fn of(state: &AppState, scenario_path: &str, export_path: &str) -> Self {
        Self {
            scenario: state.source().to_string(),
            speed: state.speed,
            stop_at_t_max: state.stop_at_t_max,
            scenario_path: scenario_path.to_string(),
            push_size: state.push_size,
            export_path: export_path.to_string(),
        }
    }
}
