//! `moit --help` and every subcommand's help match the commands that exist (issue 15:
//! the top-level help had gone stale). The subcommands come from clap
//! (`Cli::command().get_subcommands()`), not from a list kept here, so a new command is
//! covered without an edit.

mod common;

use clap::{CommandFactory, Parser};
use common::{moit, stdout};
use moit_cli::Cli;

/// The subcommands' names, from clap.
fn subcommands() -> Vec<String> {
    Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|name| name != "help")
        .collect()
}

/// The example command lines of an `after_help` text: every line that starts with
/// `moit `, split at `&&` and cut at a pipe (`moit run x -o - | head`).
fn example_lines(text: &str) -> Vec<String> {
    text.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("moit "))
        .flat_map(|l| l.split("&&").map(str::trim).collect::<Vec<_>>())
        .map(|l| l.split('|').next().unwrap_or_default().trim().to_string())
        .collect()
}

/// Every example line parses as a command line of `moit`.
fn assert_examples_parse(whose: &str, text: &str) -> Vec<String> {
    let lines = example_lines(text);
    for line in &lines {
        if let Err(e) = Cli::try_parse_from(line.split_whitespace()) {
            panic!("{whose}: the example `{line}` does not parse:\n{e}");
        }
    }
    lines
}

#[test]
fn there_are_subcommands() {
    let names = subcommands();
    for name in ["models", "run", "sweep", "basin", "reproduce"] {
        assert!(names.iter().any(|n| n == name), "{name} not in {names:?}");
    }
}

#[test]
fn top_level_help_names_every_subcommand_and_its_examples_parse() {
    let help = stdout(&mut moit("--help"));
    let cli = Cli::command();
    let after = cli
        .get_after_help()
        .map(|s| s.to_string())
        .unwrap_or_default();
    let examples = assert_examples_parse("moit --help", &after);
    for name in subcommands() {
        assert!(
            help.lines()
                .any(|l| l.trim_start().starts_with(&format!("{name} "))),
            "moit --help does not list {name}:\n{help}"
        );
        assert!(
            examples
                .iter()
                .any(|e| e.split_whitespace().nth(1) == Some(name.as_str())),
            "moit --help has no example of `moit {name}`:\n{after}"
        );
    }
    assert!(
        help.contains(after.lines().nth(1).unwrap_or("Examples").trim()),
        "the examples are printed:\n{help}"
    );
}

#[test]
fn every_subcommand_has_help_and_its_examples_parse() {
    let cli = Cli::command();
    for sub in cli.get_subcommands().filter(|c| c.get_name() != "help") {
        let name = sub.get_name();
        let help = stdout(&mut moit(&format!("{name} --help")));
        assert!(
            help.contains(&format!("Usage: moit {name}")),
            "moit {name} --help:\n{help}"
        );
        assert!(
            sub.get_about().is_some(),
            "moit {name} has no one-line description"
        );
        let after = sub
            .get_after_help()
            .map(|s| s.to_string())
            .unwrap_or_default();
        for line in assert_examples_parse(&format!("moit {name} --help"), &after) {
            assert!(
                line.split_whitespace().nth(1) == Some(name) || line.starts_with("moit run "),
                "moit {name} --help: the example `{line}` is of another command"
            );
        }
    }
}
