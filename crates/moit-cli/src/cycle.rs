//! `moit cycle SCENARIO [--set k=v] [--json]`: the limit cycle reached from the
//! scenario's initial state: fixed point on the model's section, period, Floquet
//! multipliers and the stability verdict. The analysis is [`crate::metrics`]'s
//! (moit-core); this module formats it.
//!
//! ```text
//!   --json   one object: {"model", "section", "state": {name: value}, "period",
//!            "multipliers": [[re, im], ...], "max_abs_multiplier", "stable",
//!            "step_length", "speed", "cost_of_transport"}   (null where none)
//! ```

use std::io::Write;

use anyhow::Context;
use clap::Args;
use serde_json::{Map, Value, json};

use crate::common::ScenarioArgs;
use crate::metrics::{self, Cycle, MetricsOptions};
use crate::output::g6;
use crate::table::Table;

/// Arguments of `moit cycle`.
#[derive(Debug, Args)]
#[command(
    after_help = "The search for the cycle starts from the scenario's initial state.\n\n\
                        Examples:\n  \
                        moit cycle rimless-wheel\n  \
                        moit cycle rimless-wheel --set slope=0.1 --json"
)]
pub struct CycleArgs {
    /// The scenario (its initial state is the start of the search) and its `--set`s.
    #[command(flatten)]
    pub scenario: ScenarioArgs,

    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The cycle as the JSON object of the output contract.
pub fn to_json(model: &str, c: &Cycle) -> Value {
    let state: Map<String, Value> = c
        .state_names
        .iter()
        .zip(&c.state)
        .map(|(n, v)| (n.clone(), json!(v)))
        .collect();
    let multipliers: Vec<Value> = c
        .fixed_point
        .multipliers
        .iter()
        .map(|(re, im)| json!([re, im]))
        .collect();
    json!({
        "model": model,
        "section": c.section,
        "state": state,
        "period": c.period(),
        "multipliers": multipliers,
        "max_abs_multiplier": c.max_abs_multiplier(),
        "stable": c.is_stable(),
        "step_length": c.step_length,
        "speed": c.speed,
        "cost_of_transport": c.cost_of_transport,
    })
}

/// `moit cycle`.
pub fn execute(args: &CycleArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let scenario = args.scenario.load()?;
    let model = scenario.model.name();
    if metrics::cycle_spec(scenario.model).is_none() {
        return Err(metrics::no_cycle(scenario.model).into());
    }
    let cycle = metrics::scenario_cycle(&scenario, &MetricsOptions::default())
        .with_context(|| format!("no limit cycle found from the initial state of {model}"))?;
    if args.json {
        writeln!(out, "{}", to_json(model, &cycle))?;
        return Ok(());
    }
    let mut t = Table::headless();
    t.row(["model", model]);
    t.row(["section", &cycle.section]);
    let state = cycle
        .state_names
        .iter()
        .zip(&cycle.state)
        .map(|(n, v)| format!("{n} = {}", g6(*v)))
        .collect::<Vec<_>>()
        .join(", ");
    t.row(["fixed point".to_string(), state]);
    t.row(["period".to_string(), format!("{} s", g6(cycle.period()))]);
    let mults = cycle
        .fixed_point
        .multipliers
        .iter()
        .map(|(re, im)| {
            if *im == 0.0 {
                g6(*re)
            } else {
                format!(
                    "{} {} {}i",
                    g6(*re),
                    if *im < 0.0 { "-" } else { "+" },
                    g6(im.abs())
                )
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    t.row(["multipliers".to_string(), mults]);
    let rho = cycle.max_abs_multiplier();
    t.row([
        "stability".to_string(),
        if cycle.is_stable() {
            format!("stable (max |multiplier| {} < 1)", g6(rho))
        } else {
            format!("unstable (max |multiplier| {} >= 1)", g6(rho))
        },
    ]);
    if let (Some(d), Some(v)) = (cycle.step_length, cycle.speed) {
        t.row([
            "step".to_string(),
            format!("length {}, speed {}", g6(d), g6(v)),
        ]);
    }
    if let Some(c) = cycle.cost_of_transport {
        t.row(["cost of transport".to_string(), g6(c)]);
    }
    t.row([
        "newton".to_string(),
        format!(
            "{} iterations, residual {:.1e}",
            cycle.fixed_point.iterations, cycle.fixed_point.residual
        ),
    ]);
    out.write_all(t.render().as_bytes())?;
    Ok(())
}
