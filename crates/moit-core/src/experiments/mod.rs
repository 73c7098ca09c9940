//! The thesis's experiments as data: each runs the built-in scenarios and analysis tools
//! and returns moit's numbers beside the thesis's (or the literature's) claims, with a
//! trace to plot. `moit reproduce` writes them out; the integration tests named after the
//! sections (`tests/thesis_*.rs`) assert them.
//!
//! ```
//! let e = moit_core::experiments::run("1.3.5").unwrap();
//! assert!(e.rows.iter().all(|r| r.agrees));
//! ```
//!
//! Each thesis section is a file of its own (`s6_2_1_entrainment.rs` for section 6.2.1)
//! whose `run` returns its [`Experiment`], and one line of the `sections!` list below:
//! the section's id, its title and its file. That line declares the file's module and
//! adds a [`Section`] to [`REGISTRY`], in the order [`SECTIONS`], `moit reproduce` and
//! the app's window list them; [`run`] looks the id up there. No front lists the
//! sections itself.
//!
//! # Adding an experiment
//!
//! A new file, `s7_1_example.rs` beside this one, with a `run`:
//!
//! ```
//! use moit_core::Error;
//! use moit_core::experiments::{Comparison, Experiment, Section};
//!
//! /// Thesis 7.1: what the section claims, computed.
//! fn run() -> Result<Experiment, Error> {
//!     let moit = 2.0_f64.sqrt();
//!     Ok(Experiment {
//!         section: "7.1",
//!         claim: "the example's number is sqrt 2",
//!         rows: vec![Comparison {
//!             quantity: "sqrt 2".into(),
//!             moit: format!("{moit:.6}"),
//!             reference: "1.414214".into(),
//!             agrees: (moit - 1.414_214).abs() < 1e-6,
//!         }],
//!         trace: None,
//!     })
//! }
//!
//! // The line `"7.1", "an example" => s7_1_example;` in the `sections!` list declares
//! // `mod s7_1_example;` and adds this entry to REGISTRY:
//! let entry = Section { id: "7.1", title: "an example", run };
//! let e = (entry.run)().unwrap();
//! assert!(e.markdown().starts_with("\n## 7.1 — the example's number is sqrt 2"));
//! ```
//!
//! In the file, `run` is `pub(super)` and the shared helpers of this module (`row`,
//! `trace_of`, `settled_apex`, `analysis_error`) come in by `use super::...`.

use crate::Error;
use crate::analysis::AnalysisError;
use crate::scenario::Scenario;
use crate::sim::{EventLog, Simulation, Trace};

mod basin;
// AC-TR-1 and AC-TR-2's rows, which section 5.2's experiment lists after AC-MG-1..6.
mod s5_2_transitions;
mod s8_2_1_cycles;
mod s8_2_1_foot_actuation;
// The turning rows, which section 8.2.2 lists after the sway rows.
mod s8_2_2_turning;

pub use basin::{stance_rate_basin, velocity_basin, velocity_basin_of};
pub use s7_2_stance_control::largest_standing_speed;
pub use s8_2_1_cycles::{NormalisedCycle, hausdorff, normalised_cycles, normalised_cycles_csv};

/// One line per thesis section: `"id", "title" => file;`. Declares the file's module and
/// adds its `run` to [`REGISTRY`], in this order.
macro_rules! sections {
    ($($id:literal, $title:literal => $file:ident;)*) => {
        $(mod $file;)*

        /// Every experiment, in the thesis's order: the one table [`run`], [`SECTIONS`],
        /// `moit reproduce` and the app's window go by.
        pub const REGISTRY: &[Section] = &[$(Section {
            id: $id,
            title: $title,
            run: $file::run,
        }),*];
    };
}

sections! {
    "1.3.3", "the ship's two postures" => s1_3_3_ship;
    "1.3.5", "the rimless wheel's limit cycle" => s1_3_5_rimless_wheel;
    "3.4", "a CPG holds the ball's apex" => s3_4_ball_cpg;
    "4.3", "energy scaling of the bouncing ball" => s4_3_ball_energy_scaling;
    "5.1.3", "height control by the adjoint-transformed CPG" => s5_1_3_ball_height_control;
    "5.2", "the motion graph by cell mapping; transitions between primitives" => s5_2_motion_graph;
    "6.1", "passive walking with knees" => s6_1_kneed_walker;
    "6.2.1", "entrainment: level ground, pushes and pulls" => s6_2_1_entrainment;
    "6.2.2", "retargeting to other bodies and slopes" => s6_2_2_retargeting;
    "6.3", "the offset and speed actions" => s6_3_walker_actions;
    "6.4.2", "terrain of varying slopes" => s6_4_2_terrain;
    "6.5.1", "basins against the initial velocity (fig. 6.46)" => s6_5_1_basins;
    "6.5.2", "cost of transport (table 6.1)" => s6_5_2_cost_of_transport;
    "7.1", "the stance primitive and its basin" => s7_1_stance;
    "7.2", "speed, energy and fast convergence on the stance; its CPG; the knees" => s7_2_stance_control;
    "7.3", "walk to stance and back" => s7_3_transitions;
    "8.2.1", "the simplest walker (Garcia et al. 1998); foot actuation; the three walkers' cycles" => s8_2_1_simplest_walker;
    "8.2.2", "lateral sway and turning" => s8_2_2_sway;
    "8.3", "a torso and arms: the inverted pendulum made a pendulum" => s8_3_torso;
    "8.4", "the fish: one CPG per joint, told apart by a time shift" => s8_4_fish;
    "8.4.1", "the fish's world space: the thesis's law and a water model" => s8_4_1_water;
}

/// One thesis section's experiment in [`REGISTRY`]: what the fronts list and how to run it.
#[derive(Debug, Clone, Copy)]
pub struct Section {
    /// Thesis section (`"6.2.1"`): the key of [`run`].
    pub id: &'static str,
    /// A few words on what the section shows, for a list of the sections.
    pub title: &'static str,
    /// Runs the experiment.
    pub run: fn() -> Result<Experiment, Error>,
}

/// The sections [`run`] knows, in order: the ids of [`REGISTRY`].
pub const SECTIONS: &[&str] = &SECTION_IDS;

/// [`SECTIONS`] as an array, filled from [`REGISTRY`] at compile time.
const SECTION_IDS: [&str; REGISTRY.len()] = section_ids();

/// The first `N` ids of [`REGISTRY`].
const fn section_ids<const N: usize>() -> [&'static str; N] {
    let mut ids = [""; N];
    let mut i = 0;
    while i < N {
        ids[i] = REGISTRY[i].id;
        i += 1;
    }
    ids
}

/// The entry of section `id` (`"6.2.1"`) in [`REGISTRY`], `None` for a section moit does
/// not reproduce.
///
/// ```
/// let s = moit_core::experiments::section("1.3.5").unwrap();
/// assert_eq!((s.run)().unwrap().section, "1.3.5");
/// assert!(moit_core::experiments::section("9.9").is_none());
/// ```
pub fn section(id: &str) -> Option<&'static Section> {
    REGISTRY.iter().find(|s| s.id == id)
}

/// Run the experiment of a section (see [`SECTIONS`]).
pub fn run(section: &str) -> Result<Experiment, Error> {
    let entry = self::section(section).ok_or_else(|| Error::UnknownKey {
        field: format!("section '{section}'"),
        allowed: SECTIONS.join(", "),
    })?;
    (entry.run)()
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// What is compared.
    pub quantity: String,
    /// moit's value.
    pub moit: String,
    /// The thesis's (or the cited source's) value or claim.
    pub reference: String,
    /// Whether they agree within the stated tolerance.
    pub agrees: bool,
}

/// The result of one experiment.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Thesis section (`3.4`).
    pub section: &'static str,
    /// What the thesis claims.
    pub claim: &'static str,
    /// The comparisons.
    pub rows: Vec<Comparison>,
    /// A representative trace `(name, trace, x column, y column)` for a phase plot.
    pub trace: Option<(String, Trace, String, String)>,
}

/// The first lines of a Markdown report of experiments (`moit reproduce`'s `report.md`,
/// the app's saved report); each experiment then adds [`Experiment::markdown`].
pub const REPORT_HEADER: &str = "# moit reproduce\n\nmoit's numbers beside the thesis's (F. Liu, \
    *Adaptive Motion Synthesis and Motor Invariant Theory*) and the literature it cites.\n";

impl Experiment {
    /// The experiment as a Markdown section: a heading with the claim and a table of the
    /// comparisons (`|` in a cell escaped), disagreements in bold.
    ///
    /// ```
    /// let e = moit_core::experiments::run("1.3.5").unwrap();
    /// let md = e.markdown();
    /// assert!(md.starts_with("\n## 1.3.5 — "));
    /// assert_eq!(md.lines().filter(|l| l.ends_with("| yes |")).count(), 3);
    /// ```
    pub fn markdown(&self) -> String {
        // A Markdown table cell: `|` (as in `|λ|max`) escaped so it does not end the cell.
        let cell = |text: &str| text.replace('|', "\\|");
        let mut md = format!("\n## {} — {}\n\n", self.section, self.claim);
        md.push_str("| quantity | moit | thesis / source | agrees |\n|---|---|---|---|\n");
        for r in &self.rows {
            md.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                cell(&r.quantity),
                cell(&r.moit),
                cell(&r.reference),
                if r.agrees { "yes" } else { "**no**" }
            ));
        }
        md
    }
}

/// A row whose `moit` text and agreement the section computes itself (intervals, counts,
/// words), where [`row`] compares two numbers.
fn report(
    quantity: impl Into<String>,
    moit: String,
    reference: impl Into<String>,
    agrees: bool,
) -> Comparison {
    Comparison {
        quantity: quantity.into(),
        moit,
        reference: reference.into(),
        agrees,
    }
}

/// A numeric comparison: `moit` against `reference`, agreeing within `tol` relative to
/// the reference (absolute below 1).
fn row(quantity: impl Into<String>, moit: f64, reference: f64, tol: f64) -> Comparison {
    Comparison {
        quantity: quantity.into(),
        moit: format!("{moit:.6}"),
        reference: format!("{reference:.6}"),
        agrees: (moit - reference).abs() <= tol * reference.abs().max(1.0),
    }
}

/// A trace of `scenario` sampled every `dt` seconds up to `t_end`, for the phase plot.
fn trace_of(scenario: &Scenario, t_end: f64, dt: f64) -> Result<Trace, Error> {
    let mut sim = scenario.simulation()?;
    let mut trace = Trace::sampled(&sim, dt);
    sim.run_until(t_end, &mut trace);
    trace.close(&sim);
    Ok(trace)
}

/// The apex of the last bounce of a ball run for `t_end` seconds (above 0).
fn settled_apex<S: crate::HybridSystem>(mut sim: Simulation<S>, t_end: f64, g: f64) -> f64 {
    let mut log = EventLog::default();
    sim.run_until(t_end, &mut log);
    log.events
        .last()
        .map(|e| e.x_after[0] + e.x_after[1].powi(2) / (2.0 * g))
        .unwrap_or(f64::NAN)
}

/// An analysis error of experiment `section` as an [`Error`] that names the experiment.
fn analysis_error(section: &'static str) -> impl Fn(AnalysisError) -> Error + Copy {
    move |e| Error::Invalid {
        field: format!("experiment {section}"),
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_ids_are_unique_and_sections_follow_them() {
        assert_eq!(SECTIONS.len(), REGISTRY.len());
        for (i, s) in REGISTRY.iter().enumerate() {
            assert_eq!(SECTIONS[i], s.id);
            assert!(!s.title.is_empty(), "{}", s.id);
            assert_eq!(
                REGISTRY.iter().filter(|t| t.id == s.id).count(),
                1,
                "{}",
                s.id
            );
        }
    }

    #[test]
    fn an_unknown_section_lists_the_known_ones() {
        let e = run("9.9").unwrap_err().to_string();
        assert!(
            e.contains("section '9.9'") && e.contains("1.3.3, 1.3.5"),
            "{e}"
        );
    }
}
