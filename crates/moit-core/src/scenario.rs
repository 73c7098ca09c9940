//! Scenario files: a model, its parameters, an initial state and simulation settings, in
//! TOML. The app and the CLI read the same files.
//!
//! ```toml
//! model = "rimless-wheel"          # a name from `moit models`
//! title = "Rimless wheel rolling down a slope"
//! initial_mode = "rolling"         # optional, a mode name (default: the first mode)
//!
//! [params]                         # keys from the model's table; missing keys: defaults
//! alpha = 0.3927
//! slope = 0.08
//!
//! [initial]                        # state names; missing components: the model's default
//! theta = -0.3127
//! theta_dot = 1.5
//!
//! [sim]                            # optional; see SimOptions
//! t_max = 20.0
//! integrator = { method = "dopri5", rtol = 1e-10, atol = 1e-10, h_max = 0.05 }
//! ```
//!
//! A model that walks a terrain (`kneed-walker-terrain`) takes its slope segments in
//! walking order (missing: [`Terrain::hills`]):
//!
//! ```toml
//! [[terrain]]
//! length = 3.0     # m along the surface
//! slope = 0.4      # rad, > 0 downhill
//! [[terrain]]
//! length = 3.0
//! slope = 0.28
//! ```
//!
//! A walker's sway (thesis 8.2.2) may be given as a `[sway]` table (`mode`, `alpha0`, `kp`,
//! `kd`, `clearance`, `compensate`: [`crate::models::out_of_plane::SwayTable`]).
//!
//! Unknown keys anywhere are errors, and so are values outside a parameter's range:
//!
//! ```
//! use moit_core::scenario::Scenario;
//! let err = Scenario::from_toml_str("model = 'rimless-wheel'\n[params]\nalpah = 0.3\n", "demo")
//!     .unwrap_err()
//!     .to_string();
//! assert!(err.starts_with("params.alpah: unknown key (allowed: alpha, slope, l, g, eps, offset"), "{err}");
//! ```

use std::collections::BTreeMap;

use crate::Error;
use crate::hybrid::Mode;
use crate::models::group::{self, GroupValues};
use crate::models::{Model, ModelKind};
use crate::params::{ParamGroup, ParamSpec, Params};
use crate::sim::{SimOptions, Simulation};
use crate::terrain::{Segment, Terrain};
use crate::transition::plan::Planned;

/// The built-in scenarios: `(name, TOML text)`, every model's
/// ([`crate::models::ModelInfo`] `scenarios`, in registry order). These are the files under
/// `crates/moit-core/scenarios/` (also reachable as `scenarios/` at the repository root).
pub const BUILTIN: &[(&str, &str)] = crate::models::SCENARIOS;

/// The scenario the app opens with no arguments.
pub const DEFAULT_SCENARIO: &str = "kneed-walker-cpg";

#[derive(Debug, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    model: String,
    #[serde(default)]
    title: Option<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    initial_mode: Option<String>,
    #[serde(default)]
    params: BTreeMap<String, crate::params::ParamValue>,
    /// The group parameters (`offset`, `speed`, `energy`, `time_shift`, `adjoint`): the
    /// same keys as in `[params]`, kept apart for readers.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    action: BTreeMap<String, f64>,
    #[serde(default)]
    initial: BTreeMap<String, f64>,
    #[serde(default)]
    sim: Option<SimOptions>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    terrain: Option<Vec<Segment>>,
    /// Planned transitions, in `moit run --transition`'s syntax (`"stop@6"`, `"go@16"`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    transitions: Vec<String>,
    /// The motion graph's default box.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    graph: Option<GraphBox>,
    /// A walker's sway in words; written back as its `[params]` keys.
    #[serde(default, skip_serializing)]
    sway: Option<crate::models::out_of_plane::SwayTable>,
}

/// A scenario's motion-graph box (`[graph]` in its file): what `moit graph` and the app's
/// *Motion graph* window map when not told otherwise (`moit_core::graph_plan`).
///
/// ```toml
/// [graph]
/// map = "time:1"                       # or "section"
/// axes = ["x=-2:2:60", "y=-2:2:60"]    # KEY=A:B:N, 1 to 3 state keys
/// samples = 1                          # per axis and cell (1: simple cell mapping)
/// ```
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct GraphBox {
    /// `section` (the model's Poincaré section) or `time:T` (the flow for T s).
    pub map: String,
    /// The axes, `KEY=A:B:N` each.
    pub axes: Vec<String>,
    /// Samples per axis and cell (1: simple cell mapping; up to 16).
    #[serde(default = "one_sample")]
    pub samples: usize,
}

fn one_sample() -> usize {
    1
}

/// One axis of a [`GraphBox`]: a state key over `[lo, hi]` in `n` cells.
pub type BoxAxis = (String, f64, f64, usize);

impl GraphBox {
    /// Parse `KEY=A:B:N` (`field` names it in errors): `A < B` finite, `N >= 2`.
    pub fn parse_axis(field: &str, text: &str) -> Result<BoxAxis, Error> {
        let bad = |why: &str| Error::Invalid {
            field: field.into(),
            message: format!("'{text}': {why} (expected KEY=A:B:N, e.g. x=-2:2:60)"),
        };
        let (key, range) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [a, b, n] = parts[..] else {
            return Err(bad("need A:B:N"));
        };
        let (a, b): (f64, f64) = match (a.trim().parse(), b.trim().parse()) {
            (Ok(a), Ok(b)) => (a, b),
            _ => return Err(bad("A and B must be numbers")),
        };
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N must be a whole number"))?;
        if !(a.is_finite() && b.is_finite()) || a >= b {
            return Err(bad("the box has zero or negative width: need A < B"));
        }
        if n < 2 {
            return Err(bad("N must be at least 2"));
        }
        Ok((key.trim().to_string(), a, b, n))
    }

    /// The axes, parsed (checked when the scenario was read).
    pub fn parsed_axes(&self) -> Result<Vec<BoxAxis>, Error> {
        self.axes
            .iter()
            .enumerate()
            .map(|(i, t)| Self::parse_axis(&format!("graph.axes[{i}]"), t))
            .collect()
    }

    /// Check the box against the model's state names.
    fn check(&self, names: &[String]) -> Result<(), Error> {
        if self.axes.is_empty() || self.axes.len() > 3 {
            return Err(Error::Invalid {
                field: "graph.axes".into(),
                message: format!("needs 1 to 3 axes, got {}", self.axes.len()),
            });
        }
        for (i, (key, ..)) in self.parsed_axes()?.iter().enumerate() {
            if !names.contains(key) {
                return Err(Error::UnknownKey {
                    field: format!("graph.axes[{i}] {key}"),
                    allowed: names.join(", "),
                });
            }
        }
        let time_ok = self
            .map
            .strip_prefix("time:")
            .and_then(|t| t.trim().parse::<f64>().ok())
            .is_some_and(|t| t.is_finite() && t > 0.0);
        if self.map != "section" && !time_ok {
            return Err(Error::Invalid {
                field: "graph.map".into(),
                message: format!(
                    "'{}': expected `section` or `time:T` with T > 0 s",
                    self.map
                ),
            });
        }
        if !(1..=16).contains(&self.samples) {
            return Err(Error::OutOfRange {
                field: "graph.samples".into(),
                value: self.samples as f64,
                range: "[1, 16]".into(),
            });
        }
        Ok(())
    }
}

/// A scenario file's `transitions` (`moit run --transition`'s syntax), checked against
/// the model: only a walker stops and starts.
fn parse_transitions(
    texts: &[String],
    model: ModelKind,
    system: &dyn Model,
) -> Result<Vec<Planned>, Error> {
    let transitions = texts
        .iter()
        .enumerate()
        .map(|(i, t)| {
            Planned::parse(t).map_err(|e| Error::Invalid {
                field: format!("transitions[{i}]"),
                message: e.to_string(),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !transitions.is_empty() && system.biped().is_none() {
        return Err(Error::Invalid {
            field: "transitions".into(),
            message: format!(
                "model '{}' has no legs: only walkers stop and start",
                model.name()
            ),
        });
    }
    Ok(transitions)
}

/// Apply a scenario file's `[action]` table (the model's group parameters only) and its
/// `[sway]` table.
fn set_tables(params: &mut Params, raw: &RawScenario) -> Result<(), Error> {
    for (k, v) in &raw.action {
        let is_action = |s: &&ParamSpec| s.group == ParamGroup::Action;
        if !params.specs().iter().filter(is_action).any(|s| s.key == k) {
            return Err(Error::UnknownKey {
                field: format!("action.{k}"),
                allowed: params
                    .specs()
                    .iter()
                    .filter(is_action)
                    .map(|s| s.key)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        params.set(k, *v)?;
    }
    match &raw.sway {
        Some(sway) => sway.apply(params, &|k| raw.params.contains_key(k)),
        None => Ok(()),
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name (file stem or built-in name).
    pub name: String,
    /// Title for display.
    pub title: String,
    /// Longer description.
    pub description: String,
    /// The model.
    pub model: ModelKind,
    /// Its parameters (validated against the table).
    pub params: Params,
    /// Initial mode.
    pub initial_mode: Mode,
    /// Initial state: the model's default for these parameters, overridden by the
    /// components the scenario gives explicitly.
    pub initial: Vec<f64>,
    /// The initial components given explicitly (by name); the others follow the
    /// parameters (a wheel's stance angle after a strike depends on its slope).
    pub initial_given: BTreeMap<String, f64>,
    /// Simulation settings.
    pub sim: SimOptions,
    /// The terrain, for a model that walks one (`None`: its default); scenario files
    /// give it as `[[terrain]]` tables of `length` (m) and `slope` (rad, > 0 downhill).
    pub terrain: Option<Terrain>,
    /// Planned transitions between walking and standing (a walker's scenario:
    /// `transitions = ["stop@6", "go@16"]`, [`crate::transition::Switcher`]).
    pub transitions: Vec<Planned>,
    /// The motion graph's default box (`[graph]`), when the scenario gives one.
    pub graph: Option<GraphBox>,
}

impl Scenario {
    /// The default scenario of a model: default parameters and initial state.
    pub fn for_model(model: ModelKind) -> Self {
        let params = model.default_params();
        let (initial_mode, initial) = model.default_initial(&params);
        Self {
            name: model.name().to_string(),
            title: model.title().to_string(),
            description: String::new(),
            model,
            params,
            initial_mode,
            initial,
            initial_given: BTreeMap::new(),
            sim: SimOptions::default(),
            terrain: None,
            transitions: Vec::new(),
            graph: None,
        }
    }

    /// A built-in scenario by name; the error lists the known names.
    pub fn builtin(name: &str) -> Result<Self, Error> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| Error::UnknownKey {
                    field: format!("scenario '{name}'"),
                    allowed: BUILTIN
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
        Self::from_toml_str(text, name)
    }

    /// Read a scenario file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario {
            source_name: path.display().to_string(),
            message: e.to_string(),
        })?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        Self::from_toml_str(&text, &name).map_err(|e| match e {
            Error::Scenario { message, .. } => Error::Scenario {
                source_name: path.display().to_string(),
                message,
            },
            other => other,
        })
    }

    /// A built-in name or a file path.
    pub fn load(name_or_path: &str) -> Result<Self, Error> {
        let path = std::path::Path::new(name_or_path);
        if BUILTIN.iter().any(|(n, _)| *n == name_or_path) {
            Self::builtin(name_or_path)
        } else if !path.exists() && path.extension().is_none() {
            // Not a file and not a built-in: say which names exist.
            Self::builtin(name_or_path)
        } else {
            Self::from_file(path)
        }
    }

    /// Parse and validate TOML text; `name` is used in messages.
    pub fn from_toml_str(text: &str, name: &str) -> Result<Self, Error> {
        let raw: RawScenario = toml::from_str(text).map_err(|e| Error::Scenario {
            source_name: name.to_string(),
            message: e.message().to_string()
                + &e.span()
                    .map(|s| {
                        let start = s.start.min(text.len());
                        let line = text[..start].matches('\n').count() + 1;
                        format!(" (line {line})")
                    })
                    .unwrap_or_default(),
        })?;
        let model = ModelKind::from_name(&raw.model)?;
        let mut params = model.default_params();
        for (k, v) in &raw.params {
            params.set_value(k, v)?;
        }
        if let Some(k) = raw.action.keys().find(|k| raw.params.contains_key(*k)) {
            return Err(Error::Invalid {
                field: format!("action.{k}"),
                message: "also given in [params]: give it once".into(),
            });
        }
        set_tables(&mut params, &raw)?;
        let terrain = raw.terrain.map(Terrain::new).transpose()?;
        let system = model.build_on(&params, terrain.as_ref())?;
        let (default_mode, _) = model.default_initial_on(&params, terrain.as_ref());
        let initial_mode = match &raw.initial_mode {
            None => default_mode,
            Some(m) => (0..system.mode_count())
                .find(|&i| system.mode_name(i) == m.as_str())
                .ok_or_else(|| Error::UnknownKey {
                    field: format!("initial_mode '{m}'"),
                    allowed: (0..system.mode_count())
                        .map(|i| system.mode_name(i).into_owned())
                        .collect::<Vec<_>>()
                        .join(", "),
                })?,
        };
        let names: Vec<String> = (0..system.dim())
            .map(|i| system.state_name(i).into_owned())
            .collect();
        for (k, v) in &raw.initial {
            if !names.contains(k) {
                return Err(Error::UnknownKey {
                    field: format!("initial.{k}"),
                    allowed: names.join(", "),
                });
            }
            if !v.is_finite() {
                return Err(Error::NotFinite {
                    field: format!("initial.{k}"),
                });
            }
        }
        let initial = Self::initial_state(model, &params, terrain.as_ref(), &raw.initial)?;
        // A model whose mode follows from the state (the stance's support phase) starts
        // in the state's.
        let initial_mode = system.mode_at(initial_mode, &initial);
        system.check_state(initial_mode, &initial)?;
        let sim = raw.sim.unwrap_or_default();
        sim.validate()?;
        let transitions = parse_transitions(&raw.transitions, model, system.as_ref())?;
        if let Some(g) = &raw.graph {
            g.check(&names)?;
        }
        Ok(Self {
            name: name.to_string(),
            title: raw.title.unwrap_or_else(|| model.title().to_string()),
            description: raw.description.unwrap_or_default(),
            model,
            params,
            initial_mode,
            initial,
            initial_given: raw.initial,
            sim,
            terrain,
            transitions,
            graph: raw.graph,
        })
    }

    /// The model's default initial state for `params`, with `given` components replaced.
    fn initial_state(
        model: ModelKind,
        params: &Params,
        terrain: Option<&Terrain>,
        given: &BTreeMap<String, f64>,
    ) -> Result<Vec<f64>, Error> {
        let system = model.build_on(params, terrain)?;
        // The reference initial state with the given components, mapped by the group
        // action (the identity when no action is set).
        let mut initial = group::initial(model, params, terrain, &|x: &mut Vec<f64>| {
            for (i, x) in x.iter_mut().enumerate() {
                if let Some(v) = given.get(system.state_name(i).as_ref()) {
                    *x = *v;
                }
            }
        })?;
        // The states the sway appends (its clock, side or pendulum), after the action.
        for v in crate::models::out_of_plane::initial_extras(params) {
            let name = system.state_name(initial.len());
            initial.push(given.get(name.as_ref()).copied().unwrap_or(v));
        }
        Ok(initial)
    }

    /// Write the scenario as TOML (what `from_toml_str` reads back).
    pub fn to_toml(&self) -> String {
        let system = self.build().ok();
        let raw = RawScenario {
            model: self.model.name().to_string(),
            title: Some(self.title.clone()),
            description: (!self.description.is_empty()).then(|| self.description.clone()),
            initial_mode: system
                .as_ref()
                .map(|s| s.mode_name(self.initial_mode).into_owned()),
            params: self
                .params
                .specs()
                .iter()
                .zip(self.params.values())
                .filter(|(s, _)| s.group != ParamGroup::Action)
                .map(|(s, v)| (s.key.to_string(), crate::params::ParamValue::of(s, *v)))
                .collect(),
            action: self
                .params
                .specs()
                .iter()
                .zip(self.params.values())
                .filter(|(s, v)| s.group == ParamGroup::Action && **v != s.default)
                .map(|(s, v)| (s.key.to_string(), *v))
                .collect(),
            initial: self.initial_given.clone(),
            sim: Some(self.sim),
            terrain: self.terrain.as_ref().map(|t| t.segments.clone()),
            transitions: self.transitions.iter().map(Planned::to_text).collect(),
            graph: self.graph.clone(),
            sway: None,
        };
        toml::to_string(&raw).unwrap_or_default()
    }

    /// Apply `key=value` to the parameters (a CLI `--set`, an app slider). Initial
    /// components the scenario does not give explicitly follow the new parameters.
    pub fn set(&mut self, assignment: &str) -> Result<(), Error> {
        let mut params = self.params.clone();
        params.set_text(assignment)?;
        self.set_params(params)
    }

    /// Replace the parameters (validated values of this model) and re-derive the
    /// initial components that are not given explicitly.
    pub fn set_params(&mut self, params: Params) -> Result<(), Error> {
        let initial = Self::initial_state(
            self.model,
            &params,
            self.terrain.as_ref(),
            &self.initial_given,
        )?;
        self.params = params;
        self.initial = initial;
        self.settle_mode();
        Ok(())
    }

    /// The initial mode of a model whose mode follows from the state ([`Model::mode_at`]).
    fn settle_mode(&mut self) {
        if let Ok(system) = self.build() {
            self.initial_mode = system.mode_at(self.initial_mode, &self.initial);
        }
    }

    /// Set an initial component explicitly by state name.
    pub fn set_initial(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let system = self.build()?;
        let names: Vec<String> = (0..system.dim())
            .map(|i| system.state_name(i).into_owned())
            .collect();
        let i = names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::UnknownKey {
                field: format!("initial.{name}"),
                allowed: names.join(", "),
            })?;
        if !value.is_finite() {
            return Err(Error::NotFinite {
                field: format!("initial.{name}"),
            });
        }
        let mut given = self.initial_given.clone();
        given.insert(name.to_string(), value);
        // Given components are the reference's: the group action maps them with the rest.
        let initial = Self::initial_state(self.model, &self.params, self.terrain.as_ref(), &given)?;
        debug_assert!(i < initial.len());
        self.initial_given = given;
        self.initial = initial;
        self.settle_mode();
        Ok(())
    }

    /// Replace the terrain (validated; `None`: the model's default) and re-derive the
    /// initial components that are not given explicitly. An error for a model that walks
    /// no terrain.
    pub fn set_terrain(&mut self, terrain: Option<Terrain>) -> Result<(), Error> {
        let initial = Self::initial_state(
            self.model,
            &self.params,
            terrain.as_ref(),
            &self.initial_given,
        )?;
        self.terrain = terrain;
        self.initial = initial;
        Ok(())
    }

    /// Build the model (on the scenario's terrain, if it has one).
    pub fn build(&self) -> Result<Box<dyn Model>, Error> {
        self.model.build_on(&self.params, self.terrain.as_ref())
    }

    /// Build the model and a simulation at the initial state, from time 0, or from the
    /// time shift `τ` when the scenario sets one (so the run is the unshifted one, `τ`
    /// seconds late: `x̃(t) = x(t - τ)`).
    pub fn simulation(&self) -> Result<Simulation<Box<dyn Model>>, Error> {
        let system = self.build()?;
        system.check_state(self.initial_mode, &self.initial)?;
        let t0 = GroupValues::of(&self.params).time_shift;
        // `t_max` is the run's length: it ends `t_max` after its (shifted) start.
        let mut options = self.sim;
        options.t_max += t0;
        Simulation::new_at(system, t0, self.initial_mode, &self.initial, options)
    }
}
