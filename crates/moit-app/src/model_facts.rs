//! Facts about a model that the app guesses today from what the core gives it, each in
//! one small function. The core's model registry (`ModelInfo`, issue 15) will answer
//! every one of them; swap the bodies here for the registry's answer and nothing else in
//! the app changes.

use moit_core::cpg::MATSUOKA_PARAMS;
use moit_core::metrics::cycle_spec;
use moit_core::models::ModelKind;
use moit_core::params::ParamSpec;
use moit_core::pose::{Drawing, Role};

/// Whether the model is a legged walker: guessed from a swing leg in its drawing.
/// The registry's motion kind will answer it.
pub(crate) fn is_walker(drawing: &Drawing) -> bool {
    drawing.segments.iter().any(|s| s.role == Role::Swing)
}

/// The verb of the status line (`walking`, `rolling`, `running`), for the model `kind`
/// drawn as `drawing`: guessed from its legs ([`is_walker`]) and the rimless wheel's
/// kind. The registry's motion kind will answer it.
pub(crate) fn status_verb(kind: ModelKind, drawing: &Drawing) -> &'static str {
    if is_walker(drawing) {
        "walking"
    } else if kind == ModelKind::RimlessWheel {
        "rolling"
    } else {
        "running"
    }
}

/// Whether the model stands on a ground drawn as a slope through the whole view (the
/// wheel and the walkers): guessed from a distance coordinate in its cycle spec. The
/// registry's "has ground" will answer it.
pub(crate) fn has_ground(kind: ModelKind) -> bool {
    cycle_spec(kind).is_some_and(|c| c.distance.is_some())
}

/// The side panel's groups of parameter sliders, in the order they are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SliderGroup {
    /// The live parameters that are not the CPG's (group actions and controls such as
    /// the wheel's speed control `eps`).
    Control,
    /// The CPG's parameters.
    Cpg,
    /// The body and terrain parameters (they restart the run).
    Body,
}

impl SliderGroup {
    /// Every group, in the order the side panel shows them.
    pub(crate) const ALL: [SliderGroup; 3] =
        [SliderGroup::Control, SliderGroup::Cpg, SliderGroup::Body];

    /// The group's heading in the side panel.
    pub(crate) fn title(self) -> &'static str {
        match self {
            SliderGroup::Control => "Control (live)",
            SliderGroup::Cpg => "CPG",
            SliderGroup::Body => "Body and slope",
        }
    }
}

/// The slider group of parameter `spec`: guessed from the keys of the Matsuoka table
/// (the CPG's) and the spec's `restarts` (live ones are control). The registry's
/// parameter `group` field will answer it.
pub(crate) fn slider_group(spec: &ParamSpec) -> SliderGroup {
    if MATSUOKA_PARAMS.iter().any(|m| m.key == spec.key) {
        SliderGroup::Cpg
    } else if !spec.restarts {
        SliderGroup::Control
    } else {
        SliderGroup::Body
    }
}
