//! Parameter tables: every model parameter is data with a key, a unit, a default, an
//! allowed range, a doc string and whether changing it restarts a run.
//!
//! The app builds its sliders from these tables, the CLI checks `--set key=value` with
//! them, and scenario files are validated against them.
//!
//! ```
//! use moit_core::params::{ParamSpec, Params};
//!
//! const TABLE: &[ParamSpec] = &[ParamSpec::new("k", "N/m", 1.0, 0.01, 100.0, "stiffness")];
//! let mut p = Params::defaults("demo", TABLE);
//! p.set("k", 4.0).unwrap();
//! assert_eq!(p.get("k"), 4.0);
//! let err = p.set("k", -1.0).unwrap_err().to_string();
//! assert_eq!(err, "params.k = -1: out of range, allowed [0.01, 100] N/m");
//! ```

use crate::Error;

/// One entry of a model's parameter table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Key in scenario files and on the command line (thesis notation: `slope`, `m_h`).
    pub key: &'static str,
    /// Unit (`"rad"`, `"kg"`, `"m/s^2"`, `"1"` for dimensionless).
    pub unit: &'static str,
    /// Default value.
    pub default: f64,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// What the parameter means.
    pub doc: &'static str,
    /// Whether changing it live requires restarting the run (true) or can apply to the
    /// running simulation (false).
    pub restarts: bool,
    /// The panel it belongs to in a front (the app's side panel groups sliders by it).
    pub group: ParamGroup,
    /// For a choice among named options: their names, the value being the index
    /// (`region = geometric` is `region = 1`); empty for a number.
    pub choices: &'static [&'static str],
}

/// What a parameter is about: the fronts group their controls by it, so a new model's
/// table places its sliders with no front-end edit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamGroup {
    /// The body: masses, lengths, the slope it stands on, gravity (the default).
    Body,
    /// A live control law's gains and targets (any live parameter not in another group).
    Control,
    /// The central pattern generator's constants and gains.
    Cpg,
    /// The terrain and how the walker reads it.
    Terrain,
    /// A Lie-group action's parameter (offset, speed, energy, time shift).
    Action,
    /// Out of the sagittal plane: foot actuation, lateral sway, turning (thesis 8.2).
    World,
}

impl ParamGroup {
    /// Every group, in the order fronts show them.
    pub const ALL: [ParamGroup; 6] = [
        ParamGroup::Control,
        ParamGroup::Action,
        ParamGroup::World,
        ParamGroup::Cpg,
        ParamGroup::Body,
        ParamGroup::Terrain,
    ];

    /// The group's heading in a front.
    pub fn title(self) -> &'static str {
        match self {
            ParamGroup::Body => "Body and slope",
            ParamGroup::Control => "Control (live)",
            ParamGroup::Cpg => "CPG",
            ParamGroup::Terrain => "Terrain",
            ParamGroup::Action => "Group actions",
            ParamGroup::World => "Out of plane: feet, sway, turning",
        }
    }
}

impl ParamSpec {
    /// A parameter whose change restarts the run.
    pub const fn new(
        key: &'static str,
        unit: &'static str,
        default: f64,
        min: f64,
        max: f64,
        doc: &'static str,
    ) -> Self {
        Self {
            key,
            unit,
            default,
            min,
            max,
            doc,
            restarts: true,
            group: ParamGroup::Body,
            choices: &[],
        }
    }

    /// A choice among named options (`names[i]` is the value `i`), the first the default.
    pub const fn choice(
        key: &'static str,
        names: &'static [&'static str],
        doc: &'static str,
    ) -> Self {
        let mut spec = Self::new(key, "choice", 0.0, 0.0, (names.len() - 1) as f64, doc);
        spec.choices = names;
        spec
    }

    /// The name of a choice's value (`None` for a number, or a value between names).
    pub fn choice_name(&self, value: f64) -> Option<&'static str> {
        if value.fract() != 0.0 || value < 0.0 {
            return None;
        }
        self.choices.get(value as usize).copied()
    }

    /// The same parameter, applied live (no restart). A live body parameter is a control
    /// ([`ParamGroup::Control`]); other groups stay.
    pub const fn live(mut self) -> Self {
        self.restarts = false;
        if matches!(self.group, ParamGroup::Body) {
            self.group = ParamGroup::Control;
        }
        self
    }

    /// The same parameter with another default (a coupled model's CPG, tuned for it).
    pub const fn with_default(mut self, default: f64) -> Self {
        self.default = default;
        self
    }

    /// The same parameter in `group`.
    pub const fn in_group(mut self, group: ParamGroup) -> Self {
        self.group = group;
        self
    }

    /// `"[min, max] unit"`.
    pub fn range_text(&self) -> String {
        if !self.choices.is_empty() {
            let names: Vec<String> = self
                .choices
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{n} ({i})"))
                .collect();
            names.join(" | ")
        } else if self.unit == "on/off" {
            format!("[{}, {}] (0 off, 1 on)", self.min, self.max)
        } else if self.unit == "1" || self.unit.is_empty() {
            format!("[{}, {}]", self.min, self.max)
        } else {
            format!("[{}, {}] {}", self.min, self.max, self.unit)
        }
    }

    /// Check one value against the range; the error names `params.<key>`.
    pub fn check(&self, value: f64) -> Result<(), Error> {
        if !value.is_finite() {
            return Err(Error::NotFinite {
                field: format!("params.{}", self.key),
            });
        }
        if value < self.min
            || value > self.max
            || (!self.choices.is_empty() && value.fract() != 0.0)
        {
            return Err(Error::OutOfRange {
                field: format!("params.{}", self.key),
                value,
                range: self.range_text(),
            });
        }
        Ok(())
    }
}

/// Validated parameter values of one model, in table order.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    model: &'static str,
    specs: &'static [ParamSpec],
    values: Vec<f64>,
}

impl Params {
    /// All parameters at their defaults.
    pub fn defaults(model: &'static str, specs: &'static [ParamSpec]) -> Self {
        Self {
            model,
            specs,
            values: specs.iter().map(|s| s.default).collect(),
        }
    }

    /// The table.
    pub fn specs(&self) -> &'static [ParamSpec] {
        self.specs
    }

    /// The model these parameters belong to.
    pub fn model(&self) -> &'static str {
        self.model
    }

    /// Values in table order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    fn index(&self, key: &str) -> Result<usize, Error> {
        self.specs
            .iter()
            .position(|s| s.key == key)
            .ok_or_else(|| Error::UnknownKey {
                field: format!("params.{key}"),
                allowed: self.allowed(),
            })
    }

    /// The keys of the table, comma separated (for error messages).
    pub fn allowed(&self) -> String {
        self.specs
            .iter()
            .map(|s| s.key)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Value of `key`. Panics if the key is not in the table: models call this with their
    /// own constant keys; user input goes through [`Params::try_get`] or [`Params::set`].
    pub fn get(&self, key: &str) -> f64 {
        match self.try_get(key) {
            Ok(v) => v,
            Err(e) => panic!("{} has no parameter: {e}", self.model),
        }
    }

    /// Value of `key`, or an error naming the key and the allowed ones.
    pub fn try_get(&self, key: &str) -> Result<f64, Error> {
        self.index(key).map(|i| self.values[i])
    }

    /// Set `key` to `value` after checking it against the table.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), Error> {
        let i = self.index(key)?;
        self.specs[i].check(value)?;
        self.values[i] = value;
        Ok(())
    }

    /// Set `key` without the range check, for values derived inside the crate (a
    /// walker's ground slope under an offset, checked by its own rule). Panics on a key
    /// not in the table, as [`Params::get`].
    pub(crate) fn set_unchecked(&mut self, key: &str, value: f64) {
        match self.index(key) {
            Ok(i) => self.values[i] = value,
            Err(e) => panic!("{} has no parameter: {e}", self.model),
        }
    }

    /// Apply a scenario file's value: a number, or a choice's name.
    pub fn set_value(&mut self, key: &str, value: &ParamValue) -> Result<(), Error> {
        match value {
            ParamValue::Number(v) => self.set(key, *v),
            ParamValue::Name(n) => self.set_text(&format!("{key}={n}")),
        }
    }

    /// Parse and apply `key=value`.
    pub fn set_text(&mut self, assignment: &str) -> Result<(), Error> {
        let (key, value) = assignment.split_once('=').ok_or_else(|| Error::Invalid {
            field: assignment.to_string(),
            message: "expected key=value".into(),
        })?;
        let key = key.trim();
        let i = self.index(key)?;
        let spec = &self.specs[i];
        if let Some(k) = spec.choices.iter().position(|n| *n == value.trim()) {
            return self.set(key, k as f64);
        }
        let value: f64 = value.trim().parse().map_err(|_| Error::Invalid {
            field: format!("params.{key}"),
            message: if spec.choices.is_empty() {
                format!(
                    "'{}' is not a number (allowed {})",
                    value.trim(),
                    spec.range_text()
                )
            } else {
                format!("'{}' is not one of {}", value.trim(), spec.range_text())
            },
        })?;
        self.set(key, value)
    }

    /// `(key, value)` pairs in table order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.specs
            .iter()
            .zip(&self.values)
            .map(|(s, v)| (s.key, *v))
    }
}

/// A `[params]` value: a number, or a choice parameter's name (`sway_mode = "pd"`,
/// `torso_reaction = "none"`), which reads better and survives a reordering of the names.
#[derive(Debug, serde::Deserialize, serde::Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A number.
    Number(f64),
    /// A choice's name.
    Name(String),
}

impl ParamValue {
    /// A choice's value written as its name, any other as its number.
    pub fn of(spec: &ParamSpec, value: f64) -> Self {
        match spec.choice_name(value) {
            Some(n) => Self::Name(n.to_string()),
            None => Self::Number(value),
        }
    }
}
