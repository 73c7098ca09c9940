//! Helpers shared by the end-to-end tests of the `moit` binary: running it, reading the
//! CSV files it writes, and checking its one-line errors.
// Each test binary uses only some of the helpers.
#![allow(dead_code)]

use std::path::Path;

use assert_cmd::Command;

/// `moit` with the words of `line` as its arguments (split at white space, so a path that
/// may hold a space goes in with `.arg`).
pub fn moit(line: &str) -> Command {
    let mut cmd = Command::cargo_bin("moit").expect("the moit binary is built");
    cmd.args(line.split_whitespace());
    cmd
}

/// [`moit`] run in `dir`.
pub fn moit_in(dir: &Path, line: &str) -> Command {
    let mut cmd = moit(line);
    cmd.current_dir(dir);
    cmd
}

/// Runs `cmd`, expects success and returns its standard output.
pub fn stdout(cmd: &mut Command) -> String {
    let out = cmd.assert().success().get_output().clone();
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Runs `cmd`, expects exit code 2 with one line `error: ...` on standard error, and
/// returns that line and the standard output.
pub fn error_line(cmd: &mut Command) -> (String, Vec<u8>) {
    let out = cmd.assert().code(2).get_output().clone();
    let stderr = String::from_utf8(out.stderr).expect("UTF-8 errors");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    (stderr, out.stdout)
}

/// The CSV file at `path` as (header, rows).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let mut reader = csv::Reader::from_path(path).expect("readable CSV");
    let header = reader
        .headers()
        .expect("a header")
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader.records().map(|r| r.expect("a valid row")).collect();
    (header, rows)
}

/// Index of column `name`.
pub fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Field `i` of `row` as a number.
pub fn num(row: &csv::StringRecord, i: usize) -> f64 {
    row[i].parse().expect("a number")
}

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The text of file `name` in `dir`.
pub fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).expect("readable file")
}
