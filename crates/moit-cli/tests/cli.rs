//! End-to-end tests of the `moit` binary: listings, `moit run` traces (with a physics
//! check on the bouncing ball's CSV), and the one-line errors with exit code 2 that leave
//! no output file behind.

use std::path::Path;

use assert_cmd::Command;
use moit_core::ModelKind;
use predicates::prelude::*;

fn moit() -> Command {
    Command::cargo_bin("moit").expect("the moit binary is built")
}

/// The CSV as (header, rows).
fn read_csv(path: &Path) -> (Vec<String>, Vec<csv::StringRecord>) {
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

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn num(row: &csv::StringRecord, i: usize) -> f64 {
    row[i].parse().expect("a number")
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn models_lists_every_model_with_its_title() {
    let out = moit().arg("models").assert().success().get_output().clone();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.lines().any(|l| l.starts_with("rimless-wheel ")),
        "{text}"
    );
    assert!(
        text.lines().any(|l| l.starts_with("bouncing-ball ")),
        "{text}"
    );
    for kind in ModelKind::ALL {
        assert!(
            text.contains(kind.title()),
            "{} missing:\n{text}",
            kind.name()
        );
    }
    assert_eq!(text.lines().count(), ModelKind::ALL.len());
}

#[test]
fn params_shows_alpha_with_its_unit_and_range() {
    let out = moit()
        .args(["params", "rimless-wheel"])
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    let header = text.lines().find(|l| l.starts_with("key")).expect("header");
    for col in ["unit", "default", "range", "restarts", "doc"] {
        assert!(header.contains(col), "{header}");
    }
    let alpha = text
        .lines()
        .find(|l| l.starts_with("alpha "))
        .expect("alpha row");
    let fields: Vec<&str> = alpha.split_whitespace().collect();
    assert_eq!(fields[1], "rad", "{alpha}");
    assert!(alpha.contains("[0.05, 1.2]"), "{alpha}");
    // Columns are aligned: the unit of every row starts where the header's does.
    let unit_col = header.find("unit").unwrap();
    for line in text.lines().skip_while(|l| !l.starts_with("key")).skip(1) {
        assert_ne!(line.as_bytes()[unit_col], b' ', "misaligned: {line}");
        assert_eq!(line.as_bytes()[unit_col - 1], b' ', "misaligned: {line}");
    }
}

#[test]
fn params_of_an_unknown_model_lists_the_known_ones() {
    moit()
        .args(["params", "rimless-whel"])
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with(
            "error: unknown model 'rimless-whel'",
        ))
        .stderr(predicate::str::contains("rimless-wheel"));
}

#[test]
fn scenarios_lists_the_builtins() {
    let out = moit()
        .arg("scenarios")
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    for (name, _) in moit_core::scenario::BUILTIN {
        assert!(text.lines().any(|l| l.starts_with(name)), "{name}:\n{text}");
    }
    assert!(text.contains("Bouncing ball on a fixed paddle"), "{text}");
}

/// The ball drops from 5 m with g = 9.81 (scenarios/bouncing-ball.toml): the first impact
/// is at sqrt(2 h / g), and free flight conserves energy up to it.
#[test]
fn run_bouncing_ball_writes_a_trace_with_jumps_and_reports_zeno() {
    let dir = tempfile::tempdir().unwrap();
    let out = moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball", "-o", "trace.csv"])
        .assert()
        .success()
        .get_output()
        .clone();
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(summary.contains("zeno"), "{summary}");
    assert!(summary.contains("Zeno: events accumulate"), "{summary}");
    assert!(summary.contains("trace.csv"), "{summary}");
    assert!(summary.contains("mean interval"), "{summary}");
    assert_eq!(files_in(dir.path()), ["trace.csv"], "no temp file left");

    let text = std::fs::read_to_string(dir.path().join("trace.csv")).unwrap();
    assert_eq!(text.lines().next(), Some("t,mode,q,q_dot,energy,event"));
    let (header, rows) = read_csv(&dir.path().join("trace.csv"));
    let (t, e, ev) = (
        column(&header, "t"),
        column(&header, "energy"),
        column(&header, "event"),
    );
    assert_eq!(&rows[0][ev], "start");
    assert!(rows.iter().any(|r| &r[ev] == "bounce+"));
    let first = rows
        .iter()
        .find(|r| &r[ev] == "bounce-")
        .expect("a bounce- row");
    let t1 = (2.0 * 5.0 / 9.81_f64).sqrt();
    assert!(
        (num(first, t) - t1).abs() < 1e-9,
        "first impact at {}",
        &first[t]
    );
    let e0 = num(&rows[0], e);
    assert!(
        (num(first, e) - e0).abs() < 1e-8,
        "energy {} vs {e0}",
        &first[e]
    );
    // Every jump is recorded twice, before and after, at the same time.
    let before = rows.iter().filter(|r| &r[ev] == "bounce-").count();
    let after = rows.iter().filter(|r| &r[ev] == "bounce+").count();
    assert_eq!(before, after);
    assert!(before > 10, "{before} bounces");
}

#[test]
fn run_without_output_prints_only_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball"])
        .assert()
        .success()
        .get_output()
        .clone();
    let summary = String::from_utf8(out.stdout).unwrap();
    for label in [
        "scenario",
        "model",
        "parameters",
        "outcome",
        "final time",
        "steps",
        "events",
        "rhs evals",
        "final state",
        "energy",
    ] {
        assert!(
            summary.lines().any(|l| l.starts_with(label)),
            "{label}:\n{summary}"
        );
    }
    assert!(summary.contains("restitution = 0.8"), "{summary}");
    assert!(summary.lines().count() <= 24, "one screen:\n{summary}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn run_to_stdout_puts_the_csv_on_stdout_and_the_summary_on_stderr() {
    let out = moit()
        .args(["run", "bouncing-ball", "--time", "2", "-o", "-"])
        .assert()
        .success()
        .get_output()
        .clone();
    let csv = String::from_utf8(out.stdout).unwrap();
    let summary = String::from_utf8(out.stderr).unwrap();
    assert_eq!(csv.lines().next(), Some("t,mode,q,q_dot,energy,event"));
    assert!(csv.contains("bounce-"));
    assert!(summary.contains("time-up"), "{summary}");
    assert!(!csv.contains("outcome"));
}

#[test]
fn run_events_stops_after_n_events() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball", "--events", "5", "-o", "b.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains("event-limit"));
    let (header, rows) = read_csv(&dir.path().join("b.csv"));
    let ev = column(&header, "event");
    assert_eq!(rows.iter().filter(|r| &r[ev] == "bounce-").count(), 5);
    assert_eq!(
        rows.last().map(|r| r[ev].to_string()).as_deref(),
        Some("bounce+")
    );
}

#[test]
fn run_sample_records_uniform_samples_and_every_jump() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball", "--time", "3", "--sample", "0.25"])
        .args(["-o", "s.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains("time-up"));
    let (header, rows) = read_csv(&dir.path().join("s.csv"));
    let (t, ev) = (column(&header, "t"), column(&header, "event"));
    let samples: Vec<f64> = rows
        .iter()
        .filter(|r| r[ev].is_empty())
        .map(|r| num(r, t))
        .collect();
    assert!(samples.len() >= 10, "{samples:?}");
    for (k, s) in samples.iter().enumerate() {
        assert!(
            (s - 0.25 * (k + 1) as f64).abs() < 1e-9,
            "sample {k} at {s}"
        );
    }
    // Impacts at 1.0096 s and 2.6251 s, each with a row before and after.
    assert_eq!(rows.iter().filter(|r| &r[ev] == "bounce-").count(), 2);
    assert_eq!(rows.iter().filter(|r| &r[ev] == "bounce+").count(), 2);
}

/// A rimless-wheel scenario whose initial state (just after a strike, theta = slope -
/// alpha) fits `slope`.
fn wheel_scenario(dir: &Path, slope: f64) -> std::path::PathBuf {
    let alpha = std::f64::consts::FRAC_PI_8;
    let path = dir.join("wheel.toml");
    let text = format!(
        "model = \"rimless-wheel\"\n[params]\nalpha = {alpha}\nslope = {slope}\n\
         [initial]\ntheta = {}\ntheta_dot = 1.5\n[sim]\nt_max = 60.0\n",
        slope - alpha
    );
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn run_rimless_wheel_with_set_and_events() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = wheel_scenario(dir.path(), 0.1);
    let out = moit()
        .current_dir(dir.path())
        .arg("run")
        .arg(&scenario)
        .args(["--set", "slope=0.1", "--events", "40", "-o", "t.csv"])
        .assert()
        .success()
        .get_output()
        .clone();
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(summary.contains("slope = 0.1 rad"), "{summary}");
    assert!(summary.contains("event-limit"), "{summary}");
    let (header, rows) = read_csv(&dir.path().join("t.csv"));
    assert_eq!(
        header,
        [
            "t",
            "mode",
            "theta",
            "theta_dot",
            "x_contact",
            "energy",
            "event"
        ]
    );
    let ev = column(&header, "event");
    let strikes = rows.iter().filter(|r| r[ev].ends_with('-')).count();
    assert_eq!(strikes, 40);
}

/// The built-in wheel leaves theta out, so it follows the slope (slope - alpha, just
/// after a strike) and `--set slope=0.1` gives a valid start.
#[test]
fn run_builtin_rimless_wheel_with_set_slope() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .current_dir(dir.path())
        .args([
            "run",
            "rimless-wheel",
            "--set",
            "slope=0.1",
            "--events",
            "40",
        ])
        .args(["-o", "t.csv"])
        .assert()
        .success();
    assert!(dir.path().join("t.csv").exists());
}

#[test]
fn a_set_that_breaks_the_initial_state_says_so() {
    // A file that fixes theta explicitly: a steeper slope puts it outside the stance range.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("w.toml"),
        "model = 'rimless-wheel'\n[initial]\ntheta = -0.31\ntheta_dot = 1.5\n",
    )
    .unwrap();
    moit()
        .current_dir(dir.path())
        .args(["run", "w.toml", "--set", "slope=0.1", "-o", "t.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--set slope=0.1"))
        .stderr(predicate::str::contains("initial.theta"));
    assert_eq!(files_in(dir.path()), ["w.toml"]);
}

/// Runs `moit` in an empty directory with `args` (plus `-o out.csv`), expects exit code 2,
/// one line `error: ...` on stderr containing every `needle`, and no file left behind.
fn assert_error(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = moit()
        .current_dir(dir)
        .args(args)
        .args(["-o", "out.csv"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
    }
    assert!(out.stdout.is_empty(), "no summary on error");
    let left: Vec<String> = files_in(dir)
        .into_iter()
        .filter(|f| !f.ends_with(".toml"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn unknown_scenario_is_an_error_listing_the_builtins() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &["run", "bouncing-bal"],
        &["bouncing-bal", "bouncing-ball", "rimless-wheel"],
    );
}

#[test]
fn unknown_parameter_key_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &["run", "rimless-wheel", "--set", "alpah=1"],
        &["params.alpah", "unknown key", "alpha"],
    );
}

#[test]
fn out_of_range_parameter_names_the_value_and_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let alpha = ModelKind::RimlessWheel
        .params()
        .iter()
        .find(|s| s.key == "alpha")
        .unwrap();
    assert_error(
        dir.path(),
        &["run", "rimless-wheel", "--set", "alpha=5"],
        &["params.alpha", "= 5", &alpha.range_text()],
    );
}

#[test]
fn malformed_set_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &["run", "rimless-wheel", "--set", "alpha"],
        &["--set alpha", "key=value"],
    );
    assert_error(
        dir.path(),
        &["run", "rimless-wheel", "--set", "alpha=wide"],
        &["params.alpha", "'wide' is not a number"],
    );
}

#[test]
fn scenario_file_with_an_unknown_key_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("typo.toml");
    std::fs::write(&path, "model = \"rimless-wheel\"\n[params]\nalpah = 0.3\n").unwrap();
    let p = path.to_str().unwrap();
    assert_error(dir.path(), &["run", p], &["typo.toml", "params.alpah"]);

    std::fs::write(&path, "model = \"rimless-wheel\"\n[sim]\ntmax = 3.0\n").unwrap();
    assert_error(dir.path(), &["run", p], &["typo.toml", "tmax", "t_max"]);
}

#[test]
fn scenario_file_with_an_unknown_model_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.toml");
    std::fs::write(&path, "model = \"rimless-whel\"\n").unwrap();
    assert_error(
        dir.path(),
        &["run", path.to_str().unwrap()],
        &["rimless-whel", "rimless-wheel"],
    );
}

#[test]
fn bad_toml_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "model = \"rimless-wheel\"\n[params\nalpha = 0.3\n").unwrap();
    assert_error(
        dir.path(),
        &["run", path.to_str().unwrap()],
        &["bad.toml", "line"],
    );
}

#[test]
fn bad_time_events_and_sample_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &["run", "bouncing-ball", "--time", "-1"],
        &["--time", "sim.t_max"],
    );
    assert_error(
        dir.path(),
        &["run", "bouncing-ball", "--events", "0"],
        &["--events", "sim.max_events"],
    );
    assert_error(
        dir.path(),
        &["run", "bouncing-ball", "--sample", "0"],
        &["--sample"],
    );
}

#[test]
fn unwritable_output_is_an_error_and_creates_nothing() {
    let out = moit()
        .args(["run", "bouncing-ball", "-o", "/nonexistent/dir/x.csv"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(stderr.contains("/nonexistent/dir/x.csv"), "{stderr}");
    assert!(!Path::new("/nonexistent/dir").exists());

    let dir = tempfile::tempdir().unwrap();
    moit()
        .args(["run", "bouncing-ball", "-o"])
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is a directory"));
}

#[test]
fn an_existing_file_is_replaced_only_by_a_successful_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.csv");
    std::fs::write(&path, "keep me\n").unwrap();
    moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball", "--set", "g=0", "-o", "trace.csv"])
        .assert()
        .code(2);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "keep me\n");
    moit()
        .current_dir(dir.path())
        .args(["run", "bouncing-ball", "--time", "1", "-o", "trace.csv"])
        .assert()
        .success();
    assert!(
        std::fs::read_to_string(&path)
            .unwrap()
            .starts_with("t,mode,q,")
    );
    assert_eq!(files_in(dir.path()), ["trace.csv"]);
}

#[test]
fn usage_errors_exit_with_2_and_help_explains_the_flags() {
    moit().arg("run").assert().code(2);
    moit().arg("frobnicate").assert().code(2);
    moit()
        .args(["run", "bouncing-ball", "--time", "soon"])
        .assert()
        .code(2);
    moit()
        .args(["run", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains("--set <KEY=VALUE>"))
        .stdout(predicate::str::contains("--sample <DT>"))
        .stdout(predicate::str::contains("-o, --output <FILE>"));
    moit()
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("scenarios"))
        .stdout(predicate::str::contains("params"));
}

// ---- cycle ---------------------------------------------------------------------------

/// Tedrake's closed form of the rimless wheel (crates/moit-core/src/models/rimless_wheel.rs):
/// post-strike speed ω* = cot(2α) √(4 g/l sin α sin γ), one multiplier cos²(2α).
#[test]
fn cycle_json_matches_the_rimless_wheel_closed_form() {
    let out = moit()
        .args(["cycle", "rimless-wheel", "--set", "slope=0.1", "--json"])
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 1, "one object: {text}");
    let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    let (alpha, slope, g, l) = (std::f64::consts::FRAC_PI_8, 0.1_f64, 9.81, 1.0);
    let w = (4.0 * g / l * alpha.sin() * slope.sin()).sqrt() / (2.0 * alpha).tan();
    assert_eq!(v["model"], "rimless-wheel");
    assert_eq!(v["section"], "after forward-strike");
    let state = v["state"].as_object().unwrap();
    assert_eq!(
        state.keys().collect::<Vec<_>>(),
        ["theta", "theta_dot", "x_contact"]
    );
    assert!(
        (state["theta_dot"].as_f64().unwrap() - w).abs() < 1e-8,
        "{text}"
    );
    assert!((state["theta"].as_f64().unwrap() - (slope - alpha)).abs() < 1e-12);
    let m = v["multipliers"].as_array().unwrap();
    assert_eq!(m.len(), 1);
    let lambda = (2.0 * alpha).cos().powi(2);
    assert!((m[0][0].as_f64().unwrap() - lambda).abs() < 1e-6, "{text}");
    assert_eq!(m[0][1].as_f64(), Some(0.0));
    assert!((v["max_abs_multiplier"].as_f64().unwrap() - lambda).abs() < 1e-6);
    assert_eq!(v["stable"], true);
    assert!(v["period"].as_f64().unwrap() > 0.0);
    assert!((v["step_length"].as_f64().unwrap() - 2.0 * l * alpha.sin()).abs() < 1e-9);
    assert!((v["cost_of_transport"].as_f64().unwrap() - slope.sin()).abs() < 1e-6);
}

#[test]
fn cycle_prints_a_table_with_the_verdict() {
    let out = moit()
        .args(["cycle", "rimless-wheel"])
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    for label in [
        "section",
        "fixed point",
        "period",
        "multipliers",
        "stability",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(label)),
            "{label}:\n{text}"
        );
    }
    assert!(text.contains("stable (max |multiplier| 0.5 < 1)"), "{text}");
}

#[test]
fn cycle_of_a_model_without_one_is_an_error() {
    let out = moit()
        .args(["cycle", "bouncing-ball", "--json"])
        .assert()
        .code(2)
        .get_output()
        .clone();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: model 'bouncing-ball'"),
        "{stderr}"
    );
    assert!(stderr.contains("rimless-wheel"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn cycle_that_is_not_reached_is_an_error() {
    // On level ground the wheel stops on two spokes: there is no cycle.
    moit()
        .args(["cycle", "rimless-wheel", "--set", "slope=0"])
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with("error: no limit cycle found"));
}

// ---- sweep, shard, merge, resume -----------------------------------------------------

/// A 2-D sweep with falls and converged points (14 points).
const GRID: [&str; 4] = [
    "--vary",
    "slope=0.02:0.16:7",
    "--vary",
    "theta_dot=0.8:2.5:2",
];

fn sweep(dir: &Path, out: &str, extra: &[&str]) -> String {
    let o = moit()
        .current_dir(dir)
        .args(["sweep", "rimless-wheel"])
        .args(GRID)
        .args(["-o", out])
        .args(extra)
        .assert()
        .success()
        .get_output()
        .clone();
    String::from_utf8(o.stdout).unwrap()
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn sweep_writes_one_row_per_point_with_the_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let summary = sweep(dir.path(), "s.csv", &[]);
    assert!(summary.contains("s.csv: 14 rows"), "{summary}");
    assert_eq!(files_in(dir.path()), ["s.csv"], "no .part left");
    let (header, rows) = read_csv(&dir.path().join("s.csv"));
    assert_eq!(
        header,
        [
            "index",
            "slope",
            "theta_dot",
            "outcome",
            "converged",
            "steps_to_converge",
            "period",
            "step_length",
            "speed",
            "max_abs_multiplier",
            "cost_of_transport",
            "fall_reason"
        ]
    );
    assert_eq!(rows.len(), 14);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0].parse::<usize>().unwrap(), i);
    }
    // The last --vary varies fastest.
    assert_eq!((&rows[0][1], &rows[0][2]), ("0.02", "0.8"));
    assert_eq!((&rows[1][1], &rows[1][2]), ("0.02", "2.5"));
    assert_eq!((&rows[13][1], &rows[13][2]), ("0.16", "2.5"));
    let converged: Vec<_> = rows.iter().filter(|r| &r[3] == "converged").collect();
    assert!(converged.len() >= 5, "{rows:?}");
    // Fast starts on steep slopes leave the ground.
    assert!(rows.iter().any(|r| &r[3] == "escape"), "{rows:?}");
    for r in &converged {
        assert_eq!(&r[4], "true");
        let slope: f64 = r[1].parse().unwrap();
        let cot: f64 = r[10].parse().unwrap();
        assert!((cot - slope.sin()).abs() < 1e-6, "{r:?}");
        assert!((num(r, 9) - 0.5).abs() < 1e-6, "cos^2(2 alpha): {r:?}");
        assert!((num(r, 7) / num(r, 6) - num(r, 8)).abs() < 1e-12);
    }
    // Slow starts on shallow slopes stop on two spokes, with the reason.
    let stopped = rows.iter().find(|r| &r[3] == "zeno").expect("a zeno row");
    assert_eq!(&stopped[4], "false");
    assert!(stopped[11].contains("Zeno"), "{stopped:?}");
    assert!(stopped[6].is_empty(), "no period for a stop");
}

#[test]
fn sweep_is_bit_identical_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), "t1.csv", &["--threads", "1"]);
    sweep(dir.path(), "t2.csv", &["--threads", "2"]);
    sweep(dir.path(), "t3.csv", &["--threads", "3"]);
    let one = read(dir.path(), "t1.csv");
    assert_eq!(one, read(dir.path(), "t2.csv"));
    assert_eq!(one, read(dir.path(), "t3.csv"));
}

#[test]
fn shards_merged_are_exactly_the_unsharded_rows() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), "all.csv", &[]);
    let summary = sweep(dir.path(), "a.csv", &["--shard", "1/2", "--threads", "1"]);
    assert!(summary.contains("7 rows"), "{summary}");
    sweep(dir.path(), "b.csv", &["--shard", "2/2"]);
    let (_, rows) = read_csv(&dir.path().join("b.csv"));
    assert!(rows.iter().all(|r| r[0].parse::<usize>().unwrap() % 2 == 1));
    moit()
        .current_dir(dir.path())
        .args(["merge", "b.csv", "a.csv", "-o", "merged.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains("14 rows"));
    assert_eq!(read(dir.path(), "merged.csv"), read(dir.path(), "all.csv"));
    // Three shards (one of them sharing rows with the full file) merge the same.
    for k in 1..=3 {
        sweep(
            dir.path(),
            &format!("p{k}.csv"),
            &["--shard", &format!("{k}/3")],
        );
    }
    moit()
        .current_dir(dir.path())
        .args([
            "merge", "p3.csv", "p1.csv", "p2.csv", "a.csv", "-o", "m3.csv",
        ])
        .assert()
        .success();
    assert_eq!(read(dir.path(), "m3.csv"), read(dir.path(), "all.csv"));
}

#[test]
fn resume_after_a_cut_mid_line_gives_exactly_the_unsharded_rows() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), "all.csv", &[]);
    let full = read(dir.path(), "all.csv");
    // Cut a copy in the middle of its 9th line (a partial row).
    let cut = full.match_indices('\n').nth(8).unwrap().0 + 7;
    std::fs::write(dir.path().join("r.csv"), &full[..cut]).unwrap();
    let summary = sweep(dir.path(), "r.csv", &["--resume"]);
    assert!(summary.contains("(6 computed, 8 kept"), "{summary}");
    assert_eq!(read(dir.path(), "r.csv"), full);
    // An interrupted run leaves r.csv.part: --resume continues that one.
    std::fs::remove_file(dir.path().join("r.csv")).unwrap();
    std::fs::write(dir.path().join("r.csv.part"), &full[..40]).unwrap();
    sweep(dir.path(), "r.csv", &["--resume", "--threads", "1"]);
    assert_eq!(read(dir.path(), "r.csv"), full);
    assert!(!dir.path().join("r.csv.part").exists());
    // Resuming a complete file computes nothing.
    let summary = sweep(dir.path(), "r.csv", &["--resume"]);
    assert!(summary.contains("(0 computed, 14 kept"), "{summary}");
    assert_eq!(read(dir.path(), "r.csv"), full);
    // A resumed shard is the shard's rows.
    sweep(dir.path(), "s.csv", &["--shard", "2/3"]);
    let shard = read(dir.path(), "s.csv");
    std::fs::write(dir.path().join("s.csv"), &shard[..shard.len() - 30]).unwrap();
    sweep(dir.path(), "s.csv", &["--shard", "2/3", "--resume"]);
    assert_eq!(read(dir.path(), "s.csv"), shard);
}

/// A real interruption: SIGKILL in the middle of a sweep, then --resume.
#[test]
fn resume_after_kill_9_appends_only_the_missing_rows() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["sweep", "rimless-wheel", "--vary", "slope=0.05:0.2:1200"];
    moit()
        .current_dir(dir.path())
        .args(args)
        .args(["-o", "ref.csv", "--threads", "2"])
        .assert()
        .success();
    let full = read(dir.path(), "ref.csv");
    let bin = assert_cmd::cargo::cargo_bin("moit");
    let mut child = std::process::Command::new(bin)
        .current_dir(dir.path())
        .args(args)
        .args(["-o", "k.csv", "--threads", "2"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let part = dir.path().join("k.csv.part");
    let start = std::time::Instant::now();
    while std::fs::read_to_string(&part).map_or(0, |t| t.lines().count()) < 40
        && start.elapsed().as_secs() < 60
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    if dir.path().join("k.csv").exists() {
        eprintln!("the sweep finished before the kill: nothing to resume");
        return;
    }
    let kept = std::fs::read_to_string(&part).unwrap();
    assert!(
        full.starts_with(&kept[..kept.rfind('\n').unwrap()]),
        "a prefix"
    );
    let out = moit()
        .current_dir(dir.path())
        .args(args)
        .args(["-o", "k.csv", "--resume"])
        .assert()
        .success()
        .get_output()
        .clone();
    eprintln!("{}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(read(dir.path(), "k.csv"), full);
}

#[test]
fn sweep_over_a_list_of_points() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("points.csv"),
        "slope,alpha\n0.1,0.3\n0.05,0.4\n",
    )
    .unwrap();
    moit()
        .current_dir(dir.path())
        .args([
            "sweep",
            "rimless-wheel",
            "--list",
            "points.csv",
            "-o",
            "l.csv",
        ])
        .assert()
        .success();
    let (header, rows) = read_csv(&dir.path().join("l.csv"));
    assert_eq!(&header[..3], ["index", "slope", "alpha"]);
    assert_eq!(rows.len(), 2);
    assert_eq!((&rows[1][1], &rows[1][2]), ("0.05", "0.4"));
    assert_eq!(&rows[0][3], "converged");
    let lambda = (2.0f64 * 0.3).cos().powi(2);
    assert!((num(&rows[0], 9) - lambda).abs() < 1e-6, "{:?}", rows[0]);
}

#[test]
fn sweep_errors_name_the_flag_and_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let args = |v: &str| {
        ["sweep", "rimless-wheel", "--vary", v]
            .map(str::to_string)
            .to_vec()
    };
    let call = |a: Vec<String>, needles: &[&str]| {
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        assert_error(d, &a, needles);
    };
    call(
        args("slope=0:0.1"),
        &["--vary slope=0:0.1", "KEY=START:STOP:COUNT"],
    );
    call(
        args("slope=0:0.1:0"),
        &["--vary slope=0:0.1:0", "COUNT must be at least 1"],
    );
    call(args("slope=0:a:3"), &["STOP 'a'", "not a finite number"]);
    call(
        args("slop=0:0.1:3"),
        &["--vary slop", "unknown key", "slope", "theta_dot"],
    );
    call(
        args("slope=0:2:3"),
        &["--vary slope=0:2:3", "params.slope = 2", "[-0.5, 0.8] rad"],
    );
    let mut shard = args("slope=0:0.1:3");
    shard.extend(["--shard".into(), "3/2".into()]);
    call(shard, &["--shard 3/2", "1 <= K <= N"]);
    let mut threads = args("slope=0:0.1:3");
    threads.extend(["--threads".into(), "0".into()]);
    call(threads, &["--threads 0", "at least 1"]);
    assert_error(d, &["sweep", "rimless-wheel"], &["--vary", "--list"]);
    assert_error(
        d,
        &["sweep", "rimless-wheel", "--list", "nope.csv"],
        &["--list nope.csv"],
    );
    // A clap usage error: --vary and --list together.
    moit()
        .current_dir(d)
        .args([
            "sweep",
            "rimless-wheel",
            "--vary",
            "slope=0:0.1:3",
            "--list",
            "p.csv",
        ])
        .args(["-o", "x.csv"])
        .assert()
        .code(2);
    // Unwritable output: nothing computed, nothing left.
    moit()
        .args(["sweep", "rimless-wheel", "--vary", "slope=0:0.1:3"])
        .args(["-o", "/nonexistent/dir/s.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("/nonexistent/dir/s.csv"));
    assert!(files_in(d).is_empty(), "{:?}", files_in(d));
}

#[test]
fn resume_refuses_a_file_of_another_sweep_and_a_stale_part_needs_resume() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, "s.csv", &[]);
    let before = read(d, "s.csv");
    // Another grid, same header: the rows do not match.
    moit()
        .current_dir(d)
        .args(["sweep", "rimless-wheel", "--vary", "slope=0.01:0.16:7"])
        .args(["--vary", "theta_dot=0.8:2.5:2", "-o", "s.csv", "--resume"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is not point 0 of this sweep"));
    // Other keys: the header does not match.
    moit()
        .current_dir(d)
        .args(["sweep", "rimless-wheel", "--vary", "alpha=0.3:0.4:2"])
        .args(["-o", "s.csv", "--resume"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("header"));
    assert_eq!(read(d, "s.csv"), before, "untouched");
    std::fs::write(d.join("s.csv.part"), &before[..100]).unwrap();
    moit()
        .current_dir(d)
        .args(["sweep", "rimless-wheel"])
        .args(GRID)
        .args(["-o", "s.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--resume"));
}

#[test]
fn merge_refuses_mismatched_partial_and_incomplete_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, "a.csv", &["--shard", "1/2"]);
    let merge = |files: &[&str], needle: &str| {
        let out = moit()
            .current_dir(d)
            .arg("merge")
            .args(files)
            .args(["-o", "m.csv"])
            .assert()
            .code(2)
            .get_output()
            .clone();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
        assert!(!d.join("m.csv").exists());
    };
    merge(&["a.csv"], "index 1 is in none of the files");
    moit()
        .current_dir(d)
        .args(["merge", "a.csv", "--partial", "-o", "m.csv"])
        .assert()
        .success();
    std::fs::remove_file(d.join("m.csv")).unwrap();
    let a = read(d, "a.csv");
    sweep(d, "all.csv", &[]);
    let all = read(d, "all.csv");
    std::fs::write(d.join("cut.csv"), &all[..all.len() - 5]).unwrap();
    merge(&["cut.csv"], "partial row");
    std::fs::write(d.join("other.csv"), a.replacen("slope", "alpha", 1)).unwrap();
    merge(&["a.csv", "other.csv"], "header differs");
    let changed = all.replacen(",converged,true,", ",fall,true,", 1);
    assert_ne!(changed, all);
    std::fs::write(d.join("changed.csv"), changed).unwrap();
    merge(&["all.csv", "changed.csv"], "differs between");
    std::fs::write(d.join("x.csv.part"), &a).unwrap();
    merge(&["x.csv.part"], "unfinished sweep");
}

// ---- basin and plot ------------------------------------------------------------------

#[test]
fn basin_maps_the_wheel_fates_and_draws_a_heat_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = moit()
        .current_dir(dir.path())
        .args(["basin", "rimless-wheel", "--x", "theta=-0.3:0.07:4"])
        .args([
            "--y",
            "theta_dot=0.2:2.5:5",
            "-o",
            "b.csv",
            "--png",
            "b.png",
        ])
        .assert()
        .success()
        .get_output()
        .clone();
    let summary = String::from_utf8(out.stdout).unwrap();
    assert!(summary.contains("b.csv: 20 cells"), "{summary}");
    let (header, rows) = read_csv(&dir.path().join("b.csv"));
    assert_eq!(
        header,
        [
            "index",
            "theta",
            "theta_dot",
            "outcome",
            "converged",
            "steps_to_converge",
            "fall_reason"
        ]
    );
    assert_eq!(rows.len(), 20);
    // moit-core's BasinGrid: x fastest, a + (b - a) k / (n - 1).
    let x1 = -0.3 + (0.07 - -0.3) * 1.0 / 3.0;
    assert_eq!((&rows[1][1], &rows[1][2]), (x1.to_string().as_str(), "0.2"));
    let outcomes: Vec<&str> = rows.iter().map(|r| &r[3]).collect();
    assert!(outcomes.contains(&"converged"), "{outcomes:?}");
    assert!(outcomes.contains(&"zeno"), "{outcomes:?}");
    let png = std::fs::read(dir.path().join("b.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(files_in(dir.path()), ["b.csv", "b.png"]);
    // Bit-identical for any thread count.
    moit()
        .current_dir(dir.path())
        .args(["basin", "rimless-wheel", "--x", "theta=-0.3:0.07:4"])
        .args([
            "--y",
            "theta_dot=0.2:2.5:5",
            "-o",
            "b1.csv",
            "--threads",
            "1",
        ])
        .assert()
        .success();
    assert_eq!(read(dir.path(), "b.csv"), read(dir.path(), "b1.csv"));
}

#[test]
fn basin_over_a_parameter_and_its_errors() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .current_dir(dir.path())
        .args(["basin", "rimless-wheel", "--x", "slope=0.02:0.2:3"])
        .args(["--y", "theta_dot=0.5:2:2", "-o", "p.csv"])
        .assert()
        .success();
    let (_, rows) = read_csv(&dir.path().join("p.csv"));
    assert_eq!(rows.len(), 6);
    std::fs::remove_file(dir.path().join("p.csv")).unwrap();
    let base = ["basin", "rimless-wheel", "--x", "theta=-0.3:0.07:4"];
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--y", "theta_dot=0:1"]);
    assert_error(
        dir.path(),
        &a,
        &["--y theta_dot=0:1", "KEY=START:STOP:COUNT"],
    );
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--y", "omega=0:1:3"]);
    assert_error(dir.path(), &a, &["--y omega", "unknown key"]);
    let mut a: Vec<&str> = base.to_vec();
    a.extend(["--y", "theta_dot=0:1:3", "--png", "b.gif"]);
    assert_error(dir.path(), &a, &["--png b.gif", ".png, .svg"]);
}

#[test]
fn plot_draws_png_and_svg_with_the_jumps_marked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    moit()
        .current_dir(d)
        .args(["run", "rimless-wheel", "--events", "12", "-o", "w.csv"])
        .assert()
        .success();
    moit()
        .current_dir(d)
        .args([
            "run",
            "rimless-wheel",
            "--set",
            "slope=0.12",
            "--events",
            "12",
        ])
        .args(["-o", "w2.csv"])
        .assert()
        .success();
    moit()
        .current_dir(d)
        .args([
            "plot",
            "w.csv",
            "w2.csv",
            "--x",
            "theta",
            "--y",
            "theta_dot",
        ])
        .args(["-o", "phase.png"])
        .assert()
        .success()
        .stdout(predicate::str::contains("2 traces (24 jumps marked)"));
    let png = std::fs::read(d.join("phase.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    moit()
        .current_dir(d)
        .args(["plot", "w.csv", "--x", "t", "--y", "theta", "-o", "t.svg"])
        .assert()
        .success();
    let svg = read(d, "t.svg");
    assert!(svg.starts_with("<svg"), "{}", &svg[..60]);
    assert!(svg.contains("theta vs t"), "the caption is drawn as text");
    assert!(svg.contains("<circle"), "jump markers");
    assert_eq!(files_in(d), ["phase.png", "t.svg", "w.csv", "w2.csv"]);
}

#[test]
fn plot_errors_list_the_columns_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    moit()
        .current_dir(d)
        .args(["run", "rimless-wheel", "--events", "3", "-o", "w.csv"])
        .assert()
        .success();
    let err = |args: &[&str], needles: &[&str]| {
        let out = moit()
            .current_dir(d)
            .args(args)
            .assert()
            .code(2)
            .get_output()
            .clone();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        for n in needles {
            assert!(stderr.contains(n), "{n:?} not in {stderr}");
        }
    };
    err(
        &[
            "plot", "w.csv", "--x", "theta", "--y", "omega", "-o", "p.png",
        ],
        &["--y omega", "columns: t, mode, theta, theta_dot"],
    );
    err(
        &[
            "plot",
            "w.csv",
            "--x",
            "theta",
            "--y",
            "theta_dot",
            "-o",
            "p.jpg",
        ],
        &["-o p.jpg", ".png, .svg"],
    );
    err(
        &["plot", "nope.csv", "--x", "t", "--y", "q", "-o", "p.png"],
        &["nope.csv"],
    );
    err(
        &[
            "plot",
            "w.csv",
            "--x",
            "t",
            "--y",
            "theta",
            "-o",
            "/nonexistent/p.png",
        ],
        &["/nonexistent/p.png"],
    );
    assert_eq!(files_in(d), ["w.csv"]);
}

#[test]
fn reproduce_writes_the_report_csvs_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .args([
            "reproduce",
            "--section",
            "1.3.5",
            "--section",
            "4.3",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("(0 disagreements)"));
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains("## 1.3.5") && report.contains("## 4.3"),
        "{report}"
    );
    assert!(
        report.contains("| yes |") && !report.contains("**no**"),
        "{report}"
    );
    assert!(dir.path().join("1.3.5-rimless-wheel.csv").exists());
    assert!(dir.path().join("1.3.5-rimless-wheel.png").exists());
}

#[test]
fn reproduce_reports_table_6_1_and_the_basins_of_fig_6_46() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .args([
            "reproduce",
            "--section",
            "6.5.2",
            "--section",
            "6.5.1",
            "--no-plots",
            "--out",
        ])
        .arg(dir.path())
        .assert()
        .success()
        // Eight rows of table 6.1 and the two claims; four panels and the CPG on 0.06.
        .stdout(predicate::str::contains("6.5.2: 10 comparisons"))
        .stdout(predicate::str::contains("6.5.1: 5 comparisons"))
        .stdout(predicate::str::contains("(0 disagreements)"));
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains("## 6.5.2") && report.contains("## 6.5.1"),
        "{report}"
    );
    // The steep rows (the gait of 0.08 rad) are there, beside the thesis's numbers.
    assert!(
        report.contains("| gradient +0.02, offset 0.08: action / neural / net cost | 0.0800 / ")
            && report.contains("| 0.081 / 0.021 / 0.065 | yes |"),
        "{report}"
    );
    assert!(report.contains("(d) CPG + offset 0.03"), "{report}");
    assert!(!report.contains("**no**"), "{report}");
}

#[test]
fn reproduce_rejects_an_unknown_section() {
    let dir = tempfile::tempdir().unwrap();
    moit()
        .args(["reproduce", "--section", "9.9", "--out"])
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "section '9.9': unknown key (allowed: 1.3.3",
        ))
        .stderr(predicate::str::contains("6.5.1, 6.5.2, 8.2.1)"));
    assert!(!dir.path().join("report.md").exists());
}
