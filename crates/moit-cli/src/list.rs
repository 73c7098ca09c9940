//! The listing commands: `moit models`, `moit params MODEL`, `moit scenarios`. All the
//! content comes from moit-core's registry ([`ModelKind::ALL`], [`ModelKind::params`],
//! [`scenario::BUILTIN`]).

use std::io::Write;

use anyhow::Context;
use clap::Args;
use moit_core::ModelKind;
use moit_core::scenario::{self, Scenario};

use crate::table::Table;

/// Arguments of `moit params`.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  moit params kneed-walker-cpg")]
pub struct ParamsArgs {
    /// The model, by name (see `moit models`), e.g. rimless-wheel.
    pub model: String,
}

/// `moit models`: one line per model, name and title.
pub fn models(out: &mut dyn Write) -> anyhow::Result<()> {
    let mut t = Table::headless();
    for kind in ModelKind::ALL {
        t.row([kind.name(), kind.title()]);
    }
    out.write_all(t.render().as_bytes())?;
    Ok(())
}

/// `moit params MODEL`: the parameter table with aligned columns, the group actions'
/// parameters (offset, speed, energy, time shift: group "Group actions") last.
pub fn params(args: &ParamsArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let kind = ModelKind::from_name(&args.model)?;
    let mut t = Table::new([
        "key", "group", "unit", "default", "range", "restarts", "doc",
    ]);
    for spec in kind.params() {
        t.row([
            spec.key.to_string(),
            spec.group.title().to_string(),
            spec.unit.to_string(),
            spec.default.to_string(),
            format!("[{}, {}]", spec.min, spec.max),
            if spec.restarts { "yes" } else { "no (live)" }.to_string(),
            spec.doc.to_string(),
        ]);
    }
    writeln!(out, "{}: {}", kind.name(), kind.title())?;
    out.write_all(t.render().as_bytes())?;
    Ok(())
}

/// `moit scenarios`: built-in scenario names and titles.
pub fn scenarios(out: &mut dyn Write) -> anyhow::Result<()> {
    let mut t = Table::headless();
    for (name, _) in scenario::BUILTIN {
        let s = Scenario::builtin(name).with_context(|| format!("built-in scenario '{name}'"))?;
        t.row([name.to_string(), s.title]);
    }
    out.write_all(t.render().as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_table_is_aligned() {
        let mut out = Vec::new();
        params(
            &ParamsArgs {
                model: "bouncing-ball".into(),
            },
            &mut out,
        )
        .unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        // Title, header, one line per parameter; the unit column starts at the same place.
        assert_eq!(lines.len(), 2 + ModelKind::BouncingBall.params().len());
        let col = lines[1].find("unit").unwrap();
        assert_eq!(&lines[2][col..col + 5], "m/s^2");
    }

    #[test]
    fn params_lists_the_group_actions() {
        for kind in ModelKind::ALL {
            let mut out = Vec::new();
            let args = ParamsArgs {
                model: kind.name().into(),
            };
            params(&args, &mut out).unwrap();
            let text = String::from_utf8(out).unwrap();
            assert!(text.contains("Group actions"), "{kind}: {text}");
        }
        let mut out = Vec::new();
        let args = ParamsArgs {
            model: "kneed-walker".into(),
        };
        params(&args, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        for key in ["offset ", "speed ", "energy ", "time_shift "] {
            let line = text.lines().find(|l| l.starts_with(key)).unwrap();
            assert!(
                line.contains("Group actions") && line.contains("thesis"),
                "{line}"
            );
        }
        assert!(
            text.contains("approximation"),
            "the walker's energy is labelled"
        );
    }

    #[test]
    fn unknown_model_lists_the_known_ones() {
        let err = params(
            &ParamsArgs {
                model: "rimless-whel".into(),
            },
            &mut Vec::new(),
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("rimless-wheel"), "{err}");
    }
}
