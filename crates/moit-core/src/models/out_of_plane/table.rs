//! A scenario's `[sway]` table: the lateral sway (thesis 8.2.2) in words, mapped onto the
//! walker's out-of-plane parameters.
//!
//! ```toml
//! [sway]
//! mode = "pd"          # constant | sine | pd          -> sway_mode
//! alpha0 = 0.05        # rad, the angle or amplitude    -> sway
//! kp = 40.0            # 1/s^2, > g/h (pd)              -> sway_kp
//! kd = 8.0             # 1/s (pd)                       -> sway_kd
//! clearance = true     # 3-D strike guard               -> sway_clearance
//! compensate = false   # the speed action cancelling it -> sway_comp
//! ```
//!
//! Every key is optional; a key also given in `[params]` is an error, and errors name
//! `sway.KEY`.

use super::{SWAY, SWAY_CLEARANCE, SWAY_COMP, SWAY_KD, SWAY_KP, SWAY_MODE, SWAY_MODES};
use crate::Error;
use crate::params::Params;

/// The `[sway]` table of a scenario file.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SwayTable {
    /// `constant`, `sine` or `pd`.
    #[serde(default)]
    pub mode: Option<String>,
    /// The sway angle (constant) or amplitude (sine, pd), rad.
    #[serde(default)]
    pub alpha0: Option<f64>,
    /// PD stiffness (1/s²).
    #[serde(default)]
    pub kp: Option<f64>,
    /// PD damping (1/s).
    #[serde(default)]
    pub kd: Option<f64>,
    /// The 3-D clearance of the strike guard.
    #[serde(default)]
    pub clearance: Option<bool>,
    /// The compensating speed action.
    #[serde(default)]
    pub compensate: Option<bool>,
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

impl SwayTable {
    /// `(table key, parameter key, value)` of the keys given.
    fn entries(&self) -> Result<Vec<(&'static str, &'static str, f64)>, Error> {
        let mut out = Vec::new();
        if let Some(m) = &self.mode {
            let i = SWAY_MODES
                .iter()
                .position(|s| s == m)
                .ok_or_else(|| Error::Invalid {
                    field: "sway.mode".into(),
                    message: format!(
                        "'{m}' is not a sway mode (allowed: {})",
                        SWAY_MODES.join(", ")
                    ),
                })?;
            out.push(("mode", SWAY_MODE, i as f64));
        }
        let numbers = [
            ("alpha0", SWAY, self.alpha0),
            ("kp", SWAY_KP, self.kp),
            ("kd", SWAY_KD, self.kd),
        ];
        out.extend(
            numbers
                .into_iter()
                .filter_map(|(t, k, v)| v.map(|v| (t, k, v))),
        );
        let flags = [
            ("clearance", SWAY_CLEARANCE, self.clearance),
            ("compensate", SWAY_COMP, self.compensate),
        ];
        out.extend(
            flags
                .into_iter()
                .filter_map(|(t, k, v)| v.map(|v| (t, k, flag(v)))),
        );
        Ok(out)
    }

    /// Set the parameters the table gives; `given` are the keys of `[params]` (a key in
    /// both is an error). Errors name `sway.KEY` and the allowed range.
    pub fn apply(&self, params: &mut Params, given: &dyn Fn(&str) -> bool) -> Result<(), Error> {
        for (table_key, key, value) in self.entries()? {
            let field = format!("sway.{table_key}");
            if given(key) {
                return Err(Error::Invalid {
                    field,
                    message: format!("also given in [params] as {key}: give it once"),
                });
            }
            params.set(key, value).map_err(|e| match e {
                Error::OutOfRange { value, range, .. } => Error::OutOfRange {
                    field: field.clone(),
                    value,
                    range,
                },
                Error::UnknownKey { .. } => Error::Invalid {
                    field: field.clone(),
                    message: format!("'{}' does not walk, and only walkers sway", params.model()),
                },
                Error::NotFinite { .. } => Error::NotFinite {
                    field: field.clone(),
                },
                other => other,
            })?;
        }
        Ok(())
    }
}
