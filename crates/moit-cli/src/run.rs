//! `moit run SCENARIO`: simulate a scenario, print a summary, optionally write the trace.
//!
//! The scenario, the parameter checks, the simulation, the outcome and the CSV format all
//! come from moit-core; this module maps flags onto the scenario's settings and formats
//! the result.
//!
//! ```text
//!   --set k=v      Scenario::set           (validated against the model's table)
//!   --time T       sim.t_max               (validated by SimOptions::validate)
//!   --events N     sim.max_events
//!   --sample DT    Trace::sampled(DT)      (default Trace::every_step; no -o: events only)
//!   -o FILE|-      Trace::write_csv, to a temp file renamed on success, or to stdout
//!   --push T:DV    moit_core::models::push at time T (the trace marks it `push-`/`push+`)
//!   walkers        the trace gains wx, wy, wz, heading, sway (moit_core::world; crate::world)
//!   fish           the trace gains v, kappa (Fish::speed_and_curvature; crate::world)
//!   --footprints F the footprints as CSV; --strict: a turn needing more friction than
//!                  mu is an error (without it, a warning in the summary)
//! ```

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use moit_core::integrate::Method;
use moit_core::models::stance::support_and_action;
use moit_core::prelude::*;
use moit_core::sim::{Row, RowKind};

use crate::common::ScenarioArgs;
use crate::output::{AtomicFile, Target, g6};
use crate::push::velocity_change;
pub use crate::push::{PushAt, parse_push};
use crate::table::Table;

/// The energy column's function, as [`Trace::write_csv`] takes it.
type EnergyFn<'a> = &'a dyn Fn(Mode, &[f64]) -> Option<f64>;

/// Arguments of `moit run`.
#[derive(Debug, Args)]
#[command(
    after_help = "The summary goes to stdout, or to stderr when the trace goes to \
                        stdout (-o -).\n\nExamples:\n  \
                        moit run bouncing-ball -o ball.csv\n  \
                        moit run rimless-wheel --set slope=0.1 --events 40 -o wheel.csv\n  \
                        moit run kneed-walker-cpg --push 2.0:0.1 --push 6.0:-0.05 -o push.csv\n  \
                        moit run ship --time 10 --sample 0.01 -o -"
)]
pub struct RunArgs {
    /// The scenario and its `--set`s.
    #[command(flatten)]
    pub scenario: ScenarioArgs,

    /// End time in seconds [default: the scenario's sim.t_max].
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub time: Option<f64>,

    /// Stop after N events (sets sim.max_events). The run still ends at the end time if
    /// that comes first.
    #[arg(long, value_name = "N")]
    pub events: Option<usize>,

    /// Record uniform samples every DT seconds [default: the end of every integration
    /// step]. The states just before and just after every jump are always recorded.
    #[arg(long, value_name = "DT", allow_negative_numbers = true)]
    pub sample: Option<f64>,

    /// Write the trace as CSV to FILE, or to stdout with `-o -` [default: no trace, only
    /// the summary]. Columns: t, mode, the state names, energy, event (`start`, `guard-`
    /// just before a jump, `guard+` just after).
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Push at time T (repeatable): `T:SIZE` pushes forward by SIZE (a negative SIZE
    /// pulls; for a walker, SIZE rad/s on the stance leg's rate in the direction that
    /// moves the hip forward), `T:DV1,DV2,...` adds that velocity change, one entry per
    /// coordinate. The same push as the app's buttons and the game API's.
    #[arg(long, value_name = "T:DV", allow_hyphen_values = true)]
    pub push: Vec<String>,

    /// Stop or start a walker (repeatable, performed in order): `stop@T` stands at the
    /// first heel strike after T s, `go@T` walks again at the first mid-stance moving
    /// forward after T, with settings after commas (`stop@6,schedule=none,eps_speed=1.3`,
    /// `go@16,rule=support-leg,pace=0.9,ramp=0.02`; thesis 7.3). The trace then has one
    /// layout for both primitives: t, primitive, mode, support, action, hip_x, hip_y,
    /// hip_vx, q1, q1_dot, kinetic_energy, event.
    #[arg(long, value_name = "REQUEST@T[,K=V...]")]
    pub transition: Vec<String>,

    /// Write a walker's footprints as CSV to FILE (t, side, wx, wy, wz, heading, cx, cy,
    /// event): one per heel strike and the start's stance foot; `moit plot TRACE.csv
    /// FILE --x wx --y wy` draws the path and the prints (thesis 8.2.2).
    #[arg(long, value_name = "FILE")]
    pub footprints: Option<PathBuf>,

    /// Make the friction warning an error: a walker's turn (turn_rate) that needs more
    /// friction than mu (v*omega/g > mu) fails the run (exit 2), naming the largest
    /// turn rate allowed.
    #[arg(long)]
    pub strict: bool,
}

/// Apply one push to the running simulation and mark it in the trace.
fn apply_push(
    sim: &mut Simulation<Box<dyn Model>>,
    trace: &mut Trace,
    push: &PushAt,
    text: &str,
) -> anyhow::Result<String> {
    let mode = sim.mode();
    let dv = velocity_change(sim, push);
    let before = sim.state().to_vec();
    moit_core::models::push(sim, &dv).with_context(|| format!("--push {text}"))?;
    let t = sim.time();
    let after = sim.state().to_vec();
    trace.rows.push(Row {
        t,
        mode,
        x: before,
        kind: RowKind::BeforeJump("push"),
    });
    trace.rows.push(Row {
        t,
        mode,
        x: after,
        kind: RowKind::AfterJump("push"),
    });
    let names: Vec<String> = dv
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(k, v)| {
            let dof = dv.len();
            format!("{} {v:+}", sim.system().state_name(dof + k))
        })
        .collect();
    Ok(format!("t = {} s: {}", g6(t), names.join(", ")))
}

/// Apply the flags after `--set` to a loaded scenario; errors name the flag and the field.
pub fn apply_overrides(scenario: &mut Scenario, args: &RunArgs) -> anyhow::Result<()> {
    if let Some(t) = args.time {
        scenario.sim.t_max = t;
        scenario
            .sim
            .validate()
            .with_context(|| format!("--time {t}"))?;
    }
    if let Some(n) = args.events {
        scenario.sim.max_events = n;
        scenario
            .sim
            .validate()
            .with_context(|| format!("--events {n}"))?;
    }
    if let Some(dt) = args.sample
        && !(dt.is_finite() && dt > 0.0)
    {
        bail!("--sample {dt}: the sampling interval must be a positive number of seconds");
    }
    Ok(())
}

/// `moit run`.
pub fn execute(args: &RunArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<()> {
    let mut scenario = args.scenario.load()?;
    apply_overrides(&mut scenario, args)?;
    if !args.transition.is_empty() || !scenario.transitions.is_empty() {
        let journey = crate::journey::JourneyArgs {
            transitions: &args.transition,
            pushes: &args.push,
            sample: args.sample,
            output: args.output.as_deref(),
        };
        return crate::journey::execute(scenario, &journey, out, err);
    }
    let mut sim = simulation(&scenario, &args.scenario.set)?;

    let target = Target::from_arg(args.output.as_deref());
    // Created before the run so that an unwritable destination fails at once.
    let file = match &target {
        Target::File(path) => Some(AtomicFile::create(path)?),
        Target::None | Target::Stdout => None,
    };
    let mut trace = match (&target, args.sample) {
        (Target::None, _) => Trace::events_only(&sim),
        (_, Some(dt)) => Trace::sampled(&sim, dt),
        (_, None) => Trace::every_step(&sim),
    };
    let pushes = planned_pushes(&sim, &args.push)?;
    let start = (sim.mode(), sim.state().to_vec());
    let (outcome, pushed) = run_with_pushes(&mut sim, &mut trace, &pushes)?;
    trace.close(&sim);
    // A walker's world frame (thesis 8.2.2): its columns, footprints and friction check.
    let world = scenario
        .params
        .try_get(moit_core::models::out_of_plane::TURN_RATE)
        .is_ok()
        .then(|| moit_core::world::world_columns(&**sim.system(), &scenario.params, &trace));
    let warning = world.as_ref().and_then(|w| w.tracker.friction_warning());
    if let (true, Some(text)) = (args.strict, &warning) {
        bail!("--strict: {text}");
    }
    if let Some(path) = &args.footprints {
        let Some(world) = &world else {
            bail!(
                "--footprints {}: model '{}' does not walk (no footprints)",
                path.display(),
                scenario.model
            );
        };
        AtomicFile::create(path)?.commit(|w| crate::world::write_footprints(world, w))?;
    }
    let speed = moit_core::models::group::GroupValues::of(&scenario.params).speed;
    let extra = extra_columns(world.as_ref(), &sim, &trace);
    let trace_line = write_trace(
        &sim,
        &trace,
        (start.0, &start.1, speed),
        (&target, file),
        (extra.as_ref(), out),
    )?;

    let summary = Summary {
        scenario: &scenario,
        sim: &sim,
        outcome: &outcome,
        trace: &trace,
        start: (start.0, &start.1),
        trace_line,
        pushes: pushed,
        warning,
    };
    let text = summary.render();
    let dest: &mut dyn Write = if target == Target::Stdout { err } else { out };
    dest.write_all(text.as_bytes())?;
    dest.flush()?;
    Ok(())
}

/// The scenario's simulation; a state that the `--set`s made invalid says so.
fn simulation(scenario: &Scenario, sets: &[String]) -> anyhow::Result<Simulation<Box<dyn Model>>> {
    match scenario.simulation() {
        Ok(sim) => Ok(sim),
        Err(e @ moit_core::Error::OutOfRange { .. }) if !sets.is_empty() => {
            let sets = sets.join(" --set ");
            Err(anyhow::Error::new(e).context(format!(
                "the scenario's initial state does not fit the parameters of --set {sets}"
            )))
        }
        Err(e) => Err(e.into()),
    }
}

/// The `--push`es in time order, each with its text, checked against the run's end and
/// against the model (a dry run at the start) before anything runs.
fn planned_pushes<'a>(
    sim: &Simulation<Box<dyn Model>>,
    texts: &'a [String],
) -> anyhow::Result<Vec<(PushAt, &'a str)>> {
    let mut pushes = texts
        .iter()
        .map(|p| parse_push(p).map(|at| (at, p.as_str())))
        .collect::<anyhow::Result<Vec<_>>>()?;
    pushes.sort_by(|a, b| a.0.t.total_cmp(&b.0.t));
    let t_max = sim.options().t_max;
    if let Some((_, text)) = pushes.iter().find(|(p, _)| p.t > t_max) {
        bail!("--push {text}: after the end of the run (t_max = {t_max} s)");
    }
    for (p, text) in &pushes {
        sim.system()
            .pushed(sim.mode(), sim.state(), &velocity_change(sim, p))
            .with_context(|| format!("--push {text}"))?;
    }
    Ok(pushes)
}

/// Run to the end, applying the pushes on the way: the outcome and one line per push.
fn run_with_pushes(
    sim: &mut Simulation<Box<dyn Model>>,
    trace: &mut Trace,
    pushes: &[(PushAt, &str)],
) -> anyhow::Result<(Outcome, Vec<String>)> {
    let mut ended = None;
    let mut pushed = Vec::new();
    for (p, text) in pushes {
        if let Some(o) = sim.run_until(p.t, trace) {
            ended = Some(o);
            break;
        }
        pushed.push(apply_push(sim, trace, p, text)?);
    }
    if pushed.len() < pushes.len() {
        pushed.push(format!(
            "{} not applied (the run ended first)",
            pushes.len() - pushed.len()
        ));
    }
    let outcome = match ended {
        Some(o) => o,
        None => sim.run(trace),
    };
    Ok((outcome, pushed))
}

/// Columns after the trace's own: a walker's world frame, a fish's speed and curvature.
fn extra_columns(
    world: Option<&moit_core::world::WorldColumns>,
    sim: &Simulation<Box<dyn Model>>,
    trace: &Trace,
) -> Option<Extra> {
    match (world, sim.system().as_fish()) {
        (Some(world), _) => Some(Extra {
            names: &moit_core::world::WORLD_COLUMNS,
            rows: world.rows.iter().map(|r| r.to_vec()).collect(),
        }),
        (None, Some(fish)) => Some(Extra {
            names: &crate::world::FISH_COLUMNS,
            rows: crate::world::fish_rows(fish, trace),
        }),
        (None, None) => None,
    }
}

/// Columns written after the trace's own: their names and one row per trace row.
struct Extra {
    names: &'static [&'static str],
    rows: Vec<Vec<f64>>,
}

/// Write the trace to its target (the energy column when the model has an energy; a
/// stance's `region` and `action` columns; `start.2` is the group's speed action; the
/// `extra` columns after them); the summary's line about it.
fn write_trace(
    sim: &Simulation<Box<dyn Model>>,
    trace: &Trace,
    start: (Mode, &[f64], f64),
    (target, file): (&Target, Option<AtomicFile>),
    (extra, out): (Option<&Extra>, &mut dyn Write),
) -> anyhow::Result<Option<String>> {
    let model = sim.system();
    let has_energy = model.energy(start.0, start.1).is_some();
    let energy_fn = |mode: Mode, x: &[f64]| model.energy(mode, x);
    let energy = has_energy.then_some(&energy_fn as EnergyFn<'_>);
    // A stance's support phase and active action as columns of their own.
    let speed = start.2;
    let support = |m: Mode| support_and_action(&model.mode_name(m), speed).0.to_string();
    let action = |m: Mode| support_and_action(&model.mode_name(m), speed).1.to_string();
    let stance_labels: [(&str, &dyn Fn(Mode) -> String); 2] =
        [("region", &support), ("action", &action)];
    let labels: &[(&str, &dyn Fn(Mode) -> String)] = if model.as_stance().is_some() {
        &stance_labels
    } else {
        &[]
    };
    // A walker's world columns, a fish's path columns, go after the trace's own.
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        match extra {
            Some(extra) => {
                let mut csv = Vec::new();
                trace.write_csv_labelled(&mut csv, energy, labels)?;
                crate::world::append_columns(&csv, extra.names, &extra.rows, w)
            }
            None => trace.write_csv_labelled(w, energy, labels),
        }
    };
    Ok(match (target, file) {
        (Target::File(_), Some(file)) => {
            let shown = file.path().display().to_string();
            file.commit(|w| write(w))?;
            Some(format!("{shown} ({} rows)", trace.rows.len()))
        }
        (Target::Stdout, _) => {
            write(&mut *out)?;
            out.flush()?;
            Some(format!("stdout ({} rows)", trace.rows.len()))
        }
        _ => None,
    })
}

/// What `moit run` reports after a run.
struct Summary<'a> {
    scenario: &'a Scenario,
    sim: &'a Simulation<Box<dyn Model>>,
    outcome: &'a Outcome,
    trace: &'a Trace,
    start: (Mode, &'a [f64]),
    trace_line: Option<String>,
    pushes: Vec<String>,
    /// A walker's turn needing more friction than it has.
    warning: Option<String>,
}

impl Summary<'_> {
    /// The number of events; for an event-driven model, by guard and their mean interval.
    fn events_text(&self) -> String {
        let model: &dyn Model = self.sim.system().as_ref();
        let event_driven = (0..model.mode_count()).any(|m| !model.guards(m).is_empty());
        let mut events = self.sim.events().to_string();
        if event_driven {
            let mut by_guard: BTreeMap<&str, usize> = BTreeMap::new();
            for e in &self.trace.events {
                *by_guard.entry(e.guard_name).or_default() += 1;
            }
            if !by_guard.is_empty() {
                let parts: Vec<String> = by_guard.iter().map(|(g, n)| format!("{g} {n}")).collect();
                events.push_str(&format!(" ({})", parts.join(", ")));
            }
            match mean_interval(self.trace) {
                Some(dt) => events.push_str(&format!(", mean interval {} s", g6(dt))),
                None => events.push_str(", mean interval n/a (fewer than 2 events)"),
            }
        }
        events
    }

    fn render(&self) -> String {
        let s = self.scenario;
        let sim = self.sim;
        let model: &dyn Model = sim.system().as_ref();
        let mut t = Table::headless();

        t.row(["scenario".to_string(), format!("{}: {}", s.name, s.title)]);
        t.row([
            "model".to_string(),
            format!("{}: {}", s.model.name(), s.model.title()),
        ]);
        let params = s
            .params
            .specs()
            .iter()
            .zip(s.params.values())
            .map(|(spec, v)| match spec.unit {
                "" | "1" => format!("{} = {}", spec.key, v),
                unit => format!("{} = {} {}", spec.key, v, unit),
            })
            .collect::<Vec<_>>()
            .join(", ");
        t.row(["parameters".to_string(), params]);
        let o = sim.options();
        t.row([
            "settings".to_string(),
            format!(
                "{}, t_max {} s, max_events {}",
                method_text(&o.integrator),
                o.t_max,
                o.max_events
            ),
        ]);
        t.row([
            "outcome".to_string(),
            format!("{} ({})", self.outcome.code(), self.outcome),
        ]);
        t.row(["final time".to_string(), format!("{} s", g6(sim.time()))]);
        t.row(["steps".to_string(), sim.steps().to_string()]);
        t.row(["rhs evals".to_string(), sim.rhs_evals().to_string()]);

        let events = self.events_text();
        t.row(["events".to_string(), events]);
        if !self.pushes.is_empty() {
            t.row(["pushes".to_string(), self.pushes.join("; ")]);
        }

        t.row([
            "initial state".to_string(),
            state_text(model, self.start.0, self.start.1),
        ]);
        t.row([
            "final state".to_string(),
            state_text(model, sim.mode(), sim.state()),
        ]);
        let e0 = model.energy(self.start.0, self.start.1);
        let e1 = model.energy(sim.mode(), sim.state());
        if let (Some(e0), Some(e1)) = (e0, e1) {
            t.row([
                "energy".to_string(),
                format!("start {}, end {} (change {})", g6(e0), g6(e1), g6(e1 - e0)),
            ]);
        }
        if let Some(w) = &self.warning {
            t.row(["warning".to_string(), w.clone()]);
        }
        t.row([
            "trace".to_string(),
            self.trace_line
                .clone()
                .unwrap_or_else(|| "not written (use -o FILE or -o -)".into()),
        ]);
        t.render()
    }
}

/// Mean time between consecutive events, when there are at least two.
fn mean_interval(trace: &Trace) -> Option<f64> {
    let (first, last) = (trace.events.first()?, trace.events.last()?);
    let n = trace.events.len();
    (n >= 2).then(|| (last.t - first.t) / (n - 1) as f64)
}

fn state_text(model: &dyn Model, mode: Mode, x: &[f64]) -> String {
    let comps = x
        .iter()
        .enumerate()
        .map(|(i, v)| format!("{} = {}", model.state_name(i), g6(*v)))
        .collect::<Vec<_>>()
        .join(", ");
    format!("{} | {}", model.mode_name(mode), comps)
}

fn method_text(m: &Method) -> String {
    m.to_string()
}
