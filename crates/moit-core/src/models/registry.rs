//! What each model says about itself ([`ModelInfo`]) and the `registry!` macro that turns
//! the one list in `models/mod.rs` into [`ModelKind`], [`ModelKind::ALL`], the dispatch
//! and the built-in scenarios. Nothing outside this file and the list matches on a
//! model: fronts and services ask the kind's [`ModelInfo`].

use super::group::{self, GroupValues, Symmetries};
use super::{Model, ModelKind};
use crate::Error;
use crate::analysis::CycleSpec;
use crate::hybrid::Mode;
use crate::params::{ParamSpec, Params};
use crate::terrain::Terrain;

/// The kind of motion a model's attractor is: what a front calls it while it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    /// An oscillator (a spring, a ship): a cycle in the phase plane, no ground.
    Oscillate,
    /// A wheel rolling down a slope.
    Roll,
    /// A ball bouncing on a paddle.
    Bounce,
    /// A legged walker: stance and swing legs, heel strikes.
    Walk,
    /// Standing in double support: a fixed-point attractor (thesis ch. 7).
    Stand,
    /// A body of many joints swimming (the fish, thesis 8.4).
    Swim,
}

impl Motion {
    /// The verb of a running model in a status line: `walking`, `rolling`, and `running`
    /// for the rest (an oscillator or a ball has no gait word that reads better).
    pub fn verb(self) -> &'static str {
        match self {
            Motion::Walk => "walking",
            Motion::Roll => "rolling",
            Motion::Stand => "standing",
            Motion::Swim => "swimming",
            Motion::Oscillate | Motion::Bounce => "running",
        }
    }
}

/// The ground a model moves on, for drawing and for scenario checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ground {
    /// No ground (springs, a ship, a ball whose paddle it draws itself).
    None,
    /// A plane slope whose angle is a parameter; the cycle measures distance along it.
    Slope,
    /// A [`Terrain`] of slope segments (scenario files' `[[terrain]]`).
    Terrain,
}

/// Builds a model from parameters on an optional terrain (`None`: its default).
pub type BuildFn = fn(&Params, Option<&Terrain>) -> Result<Box<dyn Model>, Error>;
/// A sensible initial `(mode, state)` for parameters on an optional terrain.
pub type InitialFn = fn(&Params, Option<&Terrain>) -> (Mode, Vec<f64>);

/// Everything the fronts and services need to know about one model, declared in the
/// model's own file and listed once in the registry.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// Kebab-case name used in scenario files and on the command line (the serde name of
    /// its [`ModelKind`]).
    pub name: &'static str,
    /// One-line description with its place in the thesis.
    pub title: &'static str,
    /// The parameter table.
    pub params: &'static [ParamSpec],
    /// Number of generalised coordinates of the `[q, q̇, extras…]` layout (`None`: no such
    /// layout).
    pub dof: Option<usize>,
    /// What its motion is called.
    pub motion: Motion,
    /// The ground it moves on.
    pub ground: Ground,
    /// Its built-in scenarios, `(name, TOML text)`, the first the one a front opens for
    /// the model (an empty list: the front builds it from defaults).
    pub scenarios: &'static [(&'static str, &'static str)],
    /// Build from parameters (which belong to this model).
    pub build: BuildFn,
    /// A sensible initial state for the parameters.
    pub initial: InitialFn,
    /// Where its limit cycle lives at default parameters (`None`: no cycle).
    pub cycle: fn() -> Option<CycleSpec>,
    /// Which group actions it has; the registry appends their parameters to its table
    /// ([`super::group`]).
    pub symmetry: Symmetries,
}

/// The [`ModelInfo::cycle`] of models without a limit cycle (not to be confused with
/// [`crate::cycle::no_cycle`], the error for asking one of them for its cycle).
pub fn without_cycle() -> Option<CycleSpec> {
    None
}

/// Turns the one list of models into the enum, [`ModelKind::ALL`], [`ModelKind::info`]
/// and the built-in scenarios: `Variant => path::TO_INFO,` per model, with its doc.
macro_rules! registry {
    ($($(#[$doc:meta])* $variant:ident => $info:path,)+) => {
        /// Every model of moit: one line each in `models/mod.rs`'s `registry!`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        #[serde(rename_all = "kebab-case")]
        pub enum ModelKind {
            $($(#[$doc])* $variant,)+
        }

        impl ModelKind {
            /// All models, in the order fronts list them.
            pub const ALL: &'static [ModelKind] = &[$(ModelKind::$variant,)+];

            /// What the model says about itself.
            pub fn info(self) -> &'static ModelInfo {
                match self {
                    $(ModelKind::$variant => &$info,)+
                }
            }

            /// The parameter table: the model's own ([`ModelInfo::params`]) followed by
            /// its group actions' ([`super::group`]) and, for walkers, the out-of-plane
            /// parameters ([`super::out_of_plane`]), built at compile time.
            pub fn params(self) -> &'static [$crate::params::ParamSpec] {
                match self {
                    $(ModelKind::$variant => {
                        const N: usize = $info.params.len() + $info.symmetry.count()
                            + $crate::models::out_of_plane::count(&$info);
                        static TABLE: [$crate::params::ParamSpec; N] = $crate::models::group::table::<N>(&$info);
                        &TABLE
                    })+
                }
            }
        }

        /// Every model's built-in scenarios, in registry order.
        pub(crate) const SCENARIOS: &[(&str, &str)] = &{
            const N: usize = 0 $(+ $info.scenarios.len())+;
            let mut out = [("", ""); N];
            let mut n = 0;
            $(
                let list = $info.scenarios;
                let mut i = 0;
                while i < list.len() {
                    out[n] = list[i];
                    n += 1;
                    i += 1;
                }
            )+
            out
        };
    };
}
pub(crate) use registry;

impl ModelKind {
    /// Kebab-case name used in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// One-line description with its place in the thesis.
    pub fn title(self) -> &'static str {
        self.info().title
    }

    /// Parameters at their defaults.
    pub fn default_params(self) -> Params {
        Params::defaults(self.name(), self.params())
    }

    /// Whether the model walks a [`Terrain`] (given by scenario files' `[[terrain]]`).
    pub fn walks_terrain(self) -> bool {
        self.info().ground == Ground::Terrain
    }

    /// A sensible initial `(mode, state)` for these parameters (on the model's default
    /// terrain, for a model that walks one).
    pub fn default_initial(self, params: &Params) -> (Mode, Vec<f64>) {
        self.default_initial_on(params, None)
    }

    /// [`ModelKind::default_initial`] on `terrain` (`None`: the default terrain; ignored
    /// by models that walk none).
    pub fn default_initial_on(
        self,
        params: &Params,
        terrain: Option<&Terrain>,
    ) -> (Mode, Vec<f64>) {
        let (mode, mut x) = (self.info().initial)(params, terrain);
        // The states foot actuation and sway append (none at their defaults).
        x.extend(super::out_of_plane::initial_extras(params));
        (mode, x)
    }

    /// Look a model up by name; the error lists the known names.
    pub fn from_name(name: &str) -> Result<Self, Error> {
        Self::ALL
            .iter()
            .copied()
            .find(|k| k.name() == name)
            .ok_or_else(|| Error::UnknownModel {
                name: name.to_string(),
                known: Self::names(|_| true),
            })
    }

    /// The names of the models that `keep`, comma-separated.
    fn names(keep: impl Fn(ModelKind) -> bool) -> String {
        Self::ALL
            .iter()
            .filter(|k| keep(**k))
            .map(|k| k.name())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Build the model from parameters (which must belong to this model), on its default
    /// terrain if it walks one.
    pub fn build(self, params: &Params) -> Result<Box<dyn Model>, Error> {
        self.build_on(params, None)
    }

    /// Build the model on `terrain` (`None`: the default, [`Terrain::hills`]). A terrain
    /// given to a model that walks none is an error.
    pub fn build_on(
        self,
        params: &Params,
        terrain: Option<&Terrain>,
    ) -> Result<Box<dyn Model>, Error> {
        if terrain.is_some() && !self.walks_terrain() {
            return Err(Error::Invalid {
                field: "terrain".into(),
                message: format!(
                    "'{}' walks no terrain (models that do: {})",
                    self.name(),
                    Self::names(ModelKind::walks_terrain)
                ),
            });
        }
        if params.model() != self.name() {
            return Err(Error::Invalid {
                field: "params".into(),
                message: format!(
                    "parameters of '{}' given to '{}'",
                    params.model(),
                    self.name()
                ),
            });
        }
        let model = if GroupValues::of(params).plant_is_identity() {
            (self.info().build)(params, terrain)?
        } else {
            group::build(self.info(), params, terrain)?
        };
        super::out_of_plane::wrap(self.info(), params, model)
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
