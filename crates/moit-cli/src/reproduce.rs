//! `moit reproduce`: re-run the thesis experiments implemented so far
//! ([`moit_core::experiments`]) and write, into `--out DIR`, one trace CSV and one phase
//! plot per experiment that has a trace and a Markdown report comparing moit's numbers
//! with the thesis's (tables such as 6.1 of section 6.5.2 are rows of the report).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use moit_core::experiments::{self, SECTIONS};

use crate::figure;
use crate::output::AtomicFile;

/// Arguments of `moit reproduce`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  \
                        moit reproduce\n  \
                        moit reproduce --section 6.5.2 --out table-6-1 --no-plots")]
pub struct ReproduceArgs {
    /// Directory for the CSVs, plots and `report.md` (created if missing).
    #[arg(long, value_name = "DIR", default_value = "reproduce")]
    pub out: PathBuf,
    /// Only these sections (e.g. `--section 3.4 --section 6.1`); default: all.
    #[arg(long, value_name = "SECTION")]
    pub section: Vec<String>,
    /// Skip the plots (CSVs and the report only).
    #[arg(long)]
    pub no_plots: bool,
}

/// Run `moit reproduce`.
pub fn execute(args: &ReproduceArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let sections: Vec<&str> = if args.section.is_empty() {
        SECTIONS.to_vec()
    } else {
        args.section.iter().map(String::as_str).collect()
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("--out {}: cannot create the directory", args.out.display()))?;
    let mut report = String::from(experiments::REPORT_HEADER);
    let mut failures = 0;
    for section in sections {
        let e = experiments::run(section)?;
        report.push_str(&e.markdown());
        failures += e.rows.iter().filter(|r| !r.agrees).count();
        if let Some((name, trace, x, y)) = &e.trace {
            let csv = args.out.join(format!("{}-{name}.csv", e.section));
            AtomicFile::create(&csv)?.commit(|w| trace.write_csv(w, None))?;
            report.push_str(&format!(
                "\nTrace: `{}`",
                csv.file_name().unwrap_or_default().to_string_lossy()
            ));
            if !args.no_plots {
                let png = args.out.join(format!("{}-{name}.png", e.section));
                let plot = figure::trace_plot(std::slice::from_ref(&csv), x, y)?;
                figure::save(&png, "-o", (900, 600), &plot)?;
                report.push_str(&format!(
                    ", phase plot ({y} vs {x}): ![{name}]({})",
                    png.file_name().unwrap_or_default().to_string_lossy()
                ));
            }
            report.push('\n');
        }
        writeln!(out, "{}: {} comparisons", e.section, e.rows.len())?;
    }
    let path = args.out.join("report.md");
    AtomicFile::create(&path)?.commit(|w| w.write_all(report.as_bytes()))?;
    writeln!(out, "report: {} ({failures} disagreements)", path.display())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_pipe_in_a_cell_does_not_split_the_row() {
        use moit_core::experiments::{Comparison, Experiment};
        let e = Experiment {
            section: "0",
            claim: "a claim",
            rows: vec![Comparison {
                quantity: "|λ|max".into(),
                moit: "0.876".into(),
                reference: "below 1".into(),
                agrees: false,
            }],
            trace: None,
        };
        let md = e.markdown();
        let row = md.lines().last().unwrap();
        assert!(row.ends_with("| **no** |"), "{row}");
        assert!(row.contains("\\|λ\\|max"), "{row}");
        // Four cells: five unescaped separators.
        let separators = row
            .char_indices()
            .filter(|&(i, c)| c == '|' && (i == 0 || !row[..i].ends_with('\\')))
            .count();
        assert_eq!(separators, 5, "{row}");
    }
}
