//! What several commands share: the flags they repeat, as `clap::Args` structs each
//! command takes with `#[command(flatten)]`, and the helpers behind them.
//!
//! ```text
//!   ScenarioArgs   SCENARIO [--set KEY=VALUE ...]    run, cycle, sweep, basin
//!   MetricsArgs    --tol TOL --max-returns N         sweep, basin
//!   ThreadsArgs    --threads N                       sweep, basin
//!   OutputFile     -o, --output FILE (a CSV)         sweep, basin, merge
//! ```

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use moit_core::metrics::MetricsOptions;
use moit_core::scenario::{BUILTIN, Scenario};

/// The scenario a command starts from and the parameters it overrides.
#[derive(Debug, Clone, Args)]
pub struct ScenarioArgs {
    /// A built-in scenario (see `moit scenarios`) or the path of a scenario .toml file.
    #[arg(value_name = "SCENARIO")]
    pub scenario: String,

    /// Override a parameter, e.g. `--set slope=0.1` (repeatable). Keys and allowed ranges
    /// are in `moit params MODEL`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// The scenario with the `--set`s applied; errors name the flag and the field.
    pub fn load(&self) -> anyhow::Result<Scenario> {
        let mut scenario = load_scenario(&self.scenario)?;
        apply_sets(&mut scenario, &self.set)?;
        Ok(scenario)
    }
}

/// When the returns to the section count as converged.
#[derive(Debug, Clone, Args)]
pub struct MetricsArgs {
    /// Converged when the free coordinates are within TOL of the fixed point.
    #[arg(long, value_name = "TOL", default_value_t = MetricsOptions::default().tol)]
    pub tol: f64,

    /// Returns to the section before a point (a basin's cell) counts as not converged.
    #[arg(long, value_name = "N", default_value_t = MetricsOptions::default().max_returns)]
    pub max_returns: usize,
}

impl MetricsArgs {
    /// The metric settings, checked; the error names both flags.
    pub fn options(&self) -> anyhow::Result<MetricsOptions> {
        let options = MetricsOptions {
            tol: self.tol,
            max_returns: self.max_returns,
            ..MetricsOptions::default()
        };
        options
            .validate()
            .with_context(|| format!("--tol {} --max-returns {}", self.tol, self.max_returns))?;
        Ok(options)
    }
}

/// How many worker threads.
#[derive(Debug, Clone, Args)]
pub struct ThreadsArgs {
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

impl ThreadsArgs {
    /// The number of threads: at least 1, absent means all cores.
    pub fn count(&self) -> anyhow::Result<usize> {
        threads(self.threads)
    }
}

/// The CSV file a command writes (it appears only when complete).
#[derive(Debug, Clone, Args)]
pub struct OutputFile {
    /// The CSV file to write; it appears only when complete.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
}

/// Load a built-in scenario or a file; a name that is neither gets a message listing the
/// built-in scenarios.
pub fn load_scenario(name: &str) -> anyhow::Result<Scenario> {
    let builtin = BUILTIN.iter().any(|(n, _)| *n == name);
    if !builtin && !Path::new(name).exists() {
        let known = BUILTIN
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ");
        bail!(
            "scenario '{name}': no such built-in scenario or file (built-in: {known}; \
             or give the path of a .toml file)"
        );
    }
    match Scenario::load(name) {
        Ok(s) => Ok(s),
        // Parse errors already name the file; validation errors name only the field.
        Err(e @ moit_core::Error::Scenario { .. }) => Err(e.into()),
        Err(e) if builtin => Err(e.into()),
        Err(e) => Err(anyhow::Error::new(e).context(format!("scenario {name}"))),
    }
}

/// Apply `--set key=value` assignments; errors name the flag and the field.
pub fn apply_sets(scenario: &mut Scenario, sets: &[String]) -> anyhow::Result<()> {
    for assignment in sets {
        match scenario.set(assignment) {
            Ok(()) => {}
            // Malformed: core's message already repeats the text ("alpha: expected key=value").
            Err(e) if !assignment.contains('=') => bail!("--set {e}"),
            Err(e) => return Err(e).with_context(|| format!("--set {assignment}")),
        }
    }
    Ok(())
}

/// Check `--threads`: absent means all cores.
pub fn threads(arg: Option<usize>) -> anyhow::Result<usize> {
    match arg {
        Some(0) => bail!("--threads 0: the number of worker threads must be at least 1"),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}
