//! `moit run WALKER --transition stop@T --transition go@T`: a run that stops a walker into
//! the stance and starts it again ([`moit_core::transition::Switcher`]), with one CSV
//! layout for both primitives ([`moit_core::transition::JourneyRow`]).

use std::io::Write;

use anyhow::{Context, bail};
use moit_core::scenario::Scenario;
use moit_core::transition::{Planned, Switcher, write_rows_csv};

use crate::output::{AtomicFile, Target, g6};
use crate::push::{parse_push, velocity_change};
use crate::table::Table;

/// The flags of `moit run` a journey reads.
pub struct JourneyArgs<'a> {
    /// `--transition`s.
    pub transitions: &'a [String],
    /// `--push`es.
    pub pushes: &'a [String],
    /// `--sample DT`.
    pub sample: Option<f64>,
    /// `-o FILE|-`.
    pub output: Option<&'a std::path::Path>,
}

/// Run `scenario` through a switcher with the `--transition`s (after the scenario's own
/// `transitions`), the pushes on the way; write the rows and print the summary.
pub fn execute(
    mut scenario: Scenario,
    args: &JourneyArgs<'_>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> anyhow::Result<()> {
    for text in args.transitions {
        let p = Planned::parse(text).with_context(|| format!("--transition {text}"))?;
        scenario.transitions.push(p);
    }
    let model = scenario.build()?;
    if model.biped().is_none() {
        bail!(
            "--transition: model '{}' has no legs: only walkers (kneed-walker, kneed-walker-cpg) stop and start",
            scenario.model.name()
        );
    }
    let target = Target::from_arg(args.output);
    let file = match &target {
        Target::File(path) => Some(AtomicFile::create(path)?),
        Target::None | Target::Stdout => None,
    };
    let mut sw = Switcher::new(&scenario)?;
    if target != Target::None {
        sw.record(args.sample);
    }
    let pushed = run_pushes(&mut sw, args.pushes)?;
    let outcome = sw.run(&mut ());
    let rows_line = match (&target, file) {
        (Target::File(_), Some(file)) => {
            let shown = file.path().display().to_string();
            file.commit(|w| write_rows_csv(w, sw.rows()))?;
            format!("{shown} ({} rows)", sw.rows().len())
        }
        (Target::Stdout, _) => {
            write_rows_csv(&mut *out, sw.rows())?;
            format!("stdout ({} rows)", sw.rows().len())
        }
        _ => "not written (use -o FILE or -o -)".into(),
    };
    let text = summary(&scenario, &sw, &outcome, &pushed, rows_line);
    let dest: &mut dyn Write = if target == Target::Stdout { err } else { out };
    dest.write_all(text.as_bytes())?;
    dest.flush()?;
    Ok(())
}

/// Run to each `--push` in time order and apply it (one entry: a push forward of that
/// size); a line per push done.
fn run_pushes(sw: &mut Switcher, texts: &[String]) -> anyhow::Result<Vec<String>> {
    let mut pushes = texts
        .iter()
        .map(|p| parse_push(p).map(|at| (at, p.as_str())))
        .collect::<anyhow::Result<Vec<_>>>()?;
    pushes.sort_by(|a, b| a.0.t.total_cmp(&b.0.t));
    let mut pushed = Vec::new();
    for (p, text) in &pushes {
        if sw.run_until(p.t, &mut ()).is_some() {
            break;
        }
        let dv = velocity_change(sw.sim(), p);
        sw.push(&dv).with_context(|| format!("--push {text}"))?;
        pushed.push(format!(
            "t = {} s ({})",
            g6(sw.time()),
            sw.primitive().name()
        ));
    }
    Ok(pushed)
}

/// The summary: the switches with what each kept and dropped, the refusals, the outcome.
fn summary(
    scenario: &Scenario,
    sw: &Switcher,
    outcome: &moit_core::sim::Outcome,
    pushed: &[String],
    rows_line: String,
) -> String {
    let mut t = Table::headless();
    t.row([
        "scenario".into(),
        format!("{}: {}", scenario.name, scenario.title),
    ]);
    t.row([
        "transitions".into(),
        scenario
            .transitions
            .iter()
            .map(Planned::to_text)
            .collect::<Vec<_>>()
            .join(", "),
    ]);
    for s in sw.switches() {
        t.row([
            format!("{} at {} s", s.request.name(), g6(s.t)),
            format!(
                "{}; hip ({}, {}) m at {} m/s; kinetic energy {} J -> {} J{}",
                s.detail,
                g6(s.hip_after.0),
                g6(s.hip_after.1),
                g6(s.hip_after.2),
                g6(s.kinetic_energy.0),
                g6(s.kinetic_energy.1),
                if s.vertical_energy > 0.0 {
                    format!(
                        " (the hip's vertical motion carried {} J)",
                        g6(s.vertical_energy)
                    )
                } else {
                    String::new()
                }
            ),
        ]);
    }
    for m in sw.messages() {
        t.row(["refused".into(), m.clone()]);
    }
    let waiting: Vec<String> = sw.waiting().map(Planned::to_text).collect();
    if !waiting.is_empty() {
        t.row(["not performed".into(), waiting.join(", ")]);
    }
    if !pushed.is_empty() {
        t.row(["pushes".into(), pushed.join("; ")]);
    }
    t.row([
        "outcome".into(),
        format!(
            "{} ({}), {}",
            outcome.code(),
            outcome,
            sw.primitive().name()
        ),
    ]);
    t.row(["trace".into(), rows_line]);
    t.render()
}
