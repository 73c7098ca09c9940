//! End-to-end tests of the `moit` binary: listings, `moit run` traces (with a physics
//! check on the bouncing ball's CSV), and the one-line errors with exit code 2 that leave
//! no output file behind.

mod common;

use std::path::Path;

use assert_cmd::Command;
use common::{column, error_line, files_in, moit, moit_in, num, read, read_csv, stdout};
use moit_core::ModelKind;
use predicates::prelude::*;

#[test]
fn models_lists_every_model_with_its_title() {
    let text = stdout(&mut moit("models"));
    for prefix in ["rimless-wheel ", "bouncing-ball "] {
        assert!(text.lines().any(|l| l.starts_with(prefix)), "{text}");
    }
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
    let text = stdout(&mut moit("params rimless-wheel"));
    let header = text.lines().find(|l| l.starts_with("key")).expect("header");
    for col in ["unit", "default", "range", "restarts", "doc"] {
        assert!(header.contains(col), "{header}");
    }
    let alpha = text
        .lines()
        .find(|l| l.starts_with("alpha "))
        .expect("alpha row");
    let fields: Vec<&str> = alpha.split_whitespace().collect();
    // key, group ("Body and slope": three words), unit
    assert_eq!(fields[4], "rad", "{alpha}");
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
    moit("params rimless-whel")
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with(
            "error: unknown model 'rimless-whel'",
        ))
        .stderr(predicate::str::contains("rimless-wheel"));
}

#[test]
fn scenarios_lists_the_builtins() {
    let text = stdout(&mut moit("scenarios"));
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
    let summary = stdout(&mut moit_in(dir.path(), "run bouncing-ball -o trace.csv"));
    assert_eq!(files_in(dir.path()), ["trace.csv"], "no temp file left");
    for part in [
        "zeno",
        "Zeno: events accumulate",
        "trace.csv",
        "mean interval",
    ] {
        assert!(summary.contains(part), "{part}:\n{summary}");
    }

    let text = read(dir.path(), "trace.csv");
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
    let summary = stdout(&mut moit_in(dir.path(), "run bouncing-ball"));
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
    let out = moit("run bouncing-ball --time 2 -o -")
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
    moit_in(dir.path(), "run bouncing-ball --events 5 -o b.csv")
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
    moit_in(
        dir.path(),
        "run bouncing-ball --time 3 --sample 0.25 -o s.csv",
    )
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
    let summary = stdout(
        moit_in(dir.path(), "run")
            .arg(&scenario)
            .args("--set slope=0.1 --events 40 -o t.csv".split_whitespace()),
    );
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
    moit_in(
        dir.path(),
        "run rimless-wheel --set slope=0.1 --events 40 -o t.csv",
    )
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
    moit_in(dir.path(), "run w.toml --set slope=0.1 -o t.csv")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--set slope=0.1"))
        .stderr(predicate::str::contains("initial.theta"));
    assert_eq!(files_in(dir.path()), ["w.toml"]);
}

/// Runs `cmd` in `dir` (plus `-o out.csv`), expects exit code 2, one line `error: ...` on
/// stderr containing every `needle`, no summary, and no file left behind but the scenario
/// files.
fn assert_error(dir: &Path, cmd: &mut Command, needles: &[&str]) {
    let (stderr, stdout) = error_line(cmd.current_dir(dir).args(["-o", "out.csv"]));
    for needle in needles {
        assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
    }
    assert!(stdout.is_empty(), "no summary on error");
    let left: Vec<String> = files_in(dir)
        .into_iter()
        .filter(|f| !f.ends_with(".toml"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// [`assert_error`] for each `(arguments, needles)` case.
fn assert_errors(dir: &Path, cases: &[(&str, &[&str])]) {
    for (line, needles) in cases {
        assert_error(dir, &mut moit(line), needles);
    }
}

/// [`assert_error`] for `moit run FILE`, where the scenario file `name` in `dir` holds `text`.
fn assert_scenario_error(dir: &Path, name: &str, text: &str, needles: &[&str]) {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    assert_error(dir, moit("run").arg(&path), needles);
}

#[test]
fn unknown_scenario_is_an_error_listing_the_builtins() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &mut moit("run bouncing-bal"),
        &["bouncing-bal", "bouncing-ball", "rimless-wheel"],
    );
}

#[test]
fn unknown_parameter_key_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        dir.path(),
        &mut moit("run rimless-wheel --set alpah=1"),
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
        &mut moit("run rimless-wheel --set alpha=5"),
        &["params.alpha", "= 5", &alpha.range_text()],
    );
}

#[test]
fn malformed_set_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    assert_errors(
        dir.path(),
        &[
            (
                "run rimless-wheel --set alpha",
                &["--set alpha", "key=value"],
            ),
            (
                "run rimless-wheel --set alpha=wide",
                &["params.alpha", "'wide' is not a number"],
            ),
        ],
    );
}

#[test]
fn scenario_file_with_an_unknown_key_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let text = "model = \"rimless-wheel\"\n[params]\nalpah = 0.3\n";
    assert_scenario_error(d, "typo.toml", text, &["typo.toml", "params.alpah"]);
    let text = "model = \"rimless-wheel\"\n[sim]\ntmax = 3.0\n";
    assert_scenario_error(d, "typo.toml", text, &["typo.toml", "tmax", "t_max"]);
}

#[test]
fn scenario_file_with_an_unknown_model_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let text = "model = \"rimless-whel\"\n";
    assert_scenario_error(
        dir.path(),
        "m.toml",
        text,
        &["rimless-whel", "rimless-wheel"],
    );
}

#[test]
fn bad_toml_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let text = "model = \"rimless-wheel\"\n[params\nalpha = 0.3\n";
    assert_scenario_error(dir.path(), "bad.toml", text, &["bad.toml", "line"]);
}

#[test]
fn bad_time_events_and_sample_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    assert_errors(
        dir.path(),
        &[
            ("run bouncing-ball --time -1", &["--time", "sim.t_max"]),
            (
                "run bouncing-ball --events 0",
                &["--events", "sim.max_events"],
            ),
            ("run bouncing-ball --sample 0", &["--sample"]),
        ],
    );
}

#[test]
fn unwritable_output_is_an_error_and_creates_nothing() {
    let (stderr, _) = error_line(&mut moit("run bouncing-ball -o /nonexistent/dir/x.csv"));
    assert!(stderr.contains("/nonexistent/dir/x.csv"), "{stderr}");
    assert!(!Path::new("/nonexistent/dir").exists());

    let dir = tempfile::tempdir().unwrap();
    moit("run bouncing-ball -o")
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
    moit_in(dir.path(), "run bouncing-ball --set g=0 -o trace.csv")
        .assert()
        .code(2);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "keep me\n");
    moit_in(dir.path(), "run bouncing-ball --time 1 -o trace.csv")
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
    for line in ["run", "frobnicate", "run bouncing-ball --time soon"] {
        moit(line).assert().code(2);
    }
    moit("run --help")
        .assert()
        .success()
        .stdout(predicate::str::contains("--set <KEY=VALUE>"))
        .stdout(predicate::str::contains("--sample <DT>"))
        .stdout(predicate::str::contains("-o, --output <FILE>"));
    moit("--help")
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
    let text = stdout(&mut moit("cycle rimless-wheel --set slope=0.1 --json"));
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
    let text = stdout(&mut moit("cycle rimless-wheel"));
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
    let (stderr, stdout) = error_line(&mut moit("cycle bouncing-ball --json"));
    assert!(
        stderr.starts_with("error: model 'bouncing-ball'"),
        "{stderr}"
    );
    assert!(stderr.contains("rimless-wheel"), "{stderr}");
    assert!(stdout.is_empty());
}

#[test]
fn cycle_that_is_not_reached_is_an_error() {
    // On level ground the wheel stops on two spokes: there is no cycle.
    moit("cycle rimless-wheel --set slope=0")
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with("error: no limit cycle found"));
}

// ---- sweep, shard, merge, resume -----------------------------------------------------

/// The speed action (issue 16) is a parameter of `cycle` and `sweep`: the period divides
/// by the speed, exactly.
#[test]
fn the_speed_action_is_a_parameter_of_cycle_and_sweep() {
    let period = |extra: &str| {
        let text = stdout(&mut moit(&format!("cycle kneed-walker {extra} --json")));
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        v["period"].as_f64().unwrap()
    };
    let p0 = period("");
    let p = period("--set speed=1.3");
    assert!((p * 1.3 / p0 - 1.0).abs() < 1e-8, "{p0} {p}");
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "sweep kneed-walker --vary speed=0.8:1.4:4 -o s.csv",
    ));
    let (header, rows) = read_csv(&dir.path().join("s.csv"));
    assert_eq!(
        header[1], "params.speed",
        "the action beside the walking speed"
    );
    let (s, t) = (column(&header, "params.speed"), column(&header, "period"));
    assert_eq!(rows.len(), 4);
    for row in &rows {
        let (eps, period) = (num(row, s), num(row, t));
        assert!((period * eps / p0 - 1.0).abs() < 1e-6, "{row:?}");
    }
    // Out of range: the key and the range, exit 2.
    let (stderr, _) = error_line(&mut moit("cycle kneed-walker --set speed=0"));
    assert!(
        stderr.contains("params.speed") && stderr.contains("[0.2, 3]"),
        "{stderr}"
    );
}

/// A 2-D sweep with falls and converged points (14 points).
const GRID: &str = "--vary slope=0.02:0.16:7 --vary theta_dot=0.8:2.5:2";

/// The [`GRID`] sweep of the rimless wheel in `dir`, written to `out`, with the `extra`
/// arguments; returns the summary.
fn sweep(dir: &Path, out: &str, extra: &str) -> String {
    stdout(
        moit_in(dir, "sweep rimless-wheel")
            .args(GRID.split_whitespace())
            .args(["-o", out])
            .args(extra.split_whitespace()),
    )
}

#[test]
fn sweep_writes_one_row_per_point_with_the_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let summary = sweep(dir.path(), "s.csv", "");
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
            "turn_rate",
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
    assert!(stopped[12].contains("Zeno"), "{stopped:?}");
    assert!(stopped[6].is_empty(), "no period for a stop");
    // A wheel has no turn rate (only a body in the plane without a cycle does).
    assert!(rows.iter().all(|r| r[11].is_empty()), "{rows:?}");
}

#[test]
fn sweep_is_bit_identical_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    for threads in 1..=3 {
        sweep(
            dir.path(),
            &format!("t{threads}.csv"),
            &format!("--threads {threads}"),
        );
    }
    let one = read(dir.path(), "t1.csv");
    assert_eq!(one, read(dir.path(), "t2.csv"));
    assert_eq!(one, read(dir.path(), "t3.csv"));
}

#[test]
fn shards_merged_are_exactly_the_unsharded_rows() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), "all.csv", "");
    let summary = sweep(dir.path(), "a.csv", "--shard 1/2 --threads 1");
    assert!(summary.contains("7 rows"), "{summary}");
    sweep(dir.path(), "b.csv", "--shard 2/2");
    let (_, rows) = read_csv(&dir.path().join("b.csv"));
    assert!(rows.iter().all(|r| r[0].parse::<usize>().unwrap() % 2 == 1));
    moit_in(dir.path(), "merge b.csv a.csv -o merged.csv")
        .assert()
        .success()
        .stdout(predicate::str::contains("14 rows"));
    assert_eq!(read(dir.path(), "merged.csv"), read(dir.path(), "all.csv"));
    // Three shards (one of them sharing rows with the full file) merge the same.
    for k in 1..=3 {
        sweep(dir.path(), &format!("p{k}.csv"), &format!("--shard {k}/3"));
    }
    moit_in(dir.path(), "merge p3.csv p1.csv p2.csv a.csv -o m3.csv")
        .assert()
        .success();
    assert_eq!(read(dir.path(), "m3.csv"), read(dir.path(), "all.csv"));
}

#[test]
fn resume_after_a_cut_mid_line_gives_exactly_the_unsharded_rows() {
    let dir = tempfile::tempdir().unwrap();
    sweep(dir.path(), "all.csv", "");
    let full = read(dir.path(), "all.csv");
    // Cut a copy in the middle of its 9th line (a partial row).
    let cut = full.match_indices('\n').nth(8).unwrap().0 + 7;
    std::fs::write(dir.path().join("r.csv"), &full[..cut]).unwrap();
    let summary = sweep(dir.path(), "r.csv", "--resume");
    assert!(summary.contains("(6 computed, 8 kept"), "{summary}");
    assert_eq!(read(dir.path(), "r.csv"), full);
    // An interrupted run leaves r.csv.part: --resume continues that one.
    std::fs::remove_file(dir.path().join("r.csv")).unwrap();
    std::fs::write(dir.path().join("r.csv.part"), &full[..40]).unwrap();
    sweep(dir.path(), "r.csv", "--resume --threads 1");
    assert_eq!(read(dir.path(), "r.csv"), full);
    assert!(!dir.path().join("r.csv.part").exists());
    // Resuming a complete file computes nothing.
    let summary = sweep(dir.path(), "r.csv", "--resume");
    assert!(summary.contains("(0 computed, 14 kept"), "{summary}");
    assert_eq!(read(dir.path(), "r.csv"), full);
    // A resumed shard is the shard's rows.
    sweep(dir.path(), "s.csv", "--shard 2/3");
    let shard = read(dir.path(), "s.csv");
    std::fs::write(dir.path().join("s.csv"), &shard[..shard.len() - 30]).unwrap();
    sweep(dir.path(), "s.csv", "--shard 2/3 --resume");
    assert_eq!(read(dir.path(), "s.csv"), shard);
}

/// A real interruption: SIGKILL in the middle of a sweep, then --resume.
#[test]
fn resume_after_kill_9_appends_only_the_missing_rows() {
    let dir = tempfile::tempdir().unwrap();
    let args = "sweep rimless-wheel --vary slope=0.05:0.2:1200";
    moit_in(dir.path(), args)
        .args(["-o", "ref.csv", "--threads", "2"])
        .assert()
        .success();
    let full = read(dir.path(), "ref.csv");
    let bin = assert_cmd::cargo::cargo_bin("moit");
    let mut child = std::process::Command::new(bin)
        .current_dir(dir.path())
        .args(args.split_whitespace())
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
    let summary = stdout(moit_in(dir.path(), args).args(["-o", "k.csv", "--resume"]));
    eprintln!("{summary}");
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
    moit_in(dir.path(), "sweep rimless-wheel --list points.csv -o l.csv")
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
    assert_errors(
        d,
        &[
            (
                "sweep rimless-wheel --vary slope=0:0.1",
                &["--vary slope=0:0.1", "KEY=START:STOP:COUNT"],
            ),
            (
                "sweep rimless-wheel --vary slope=0:0.1:0",
                &["--vary slope=0:0.1:0", "COUNT must be at least 1"],
            ),
            (
                "sweep rimless-wheel --vary slope=0:a:3",
                &["STOP 'a'", "not a finite number"],
            ),
            (
                "sweep rimless-wheel --vary slop=0:0.1:3",
                &["--vary slop", "unknown key", "slope", "theta_dot"],
            ),
            (
                "sweep rimless-wheel --vary slope=0:2:3",
                &["--vary slope=0:2:3", "params.slope = 2", "[-0.5, 0.8] rad"],
            ),
            (
                "sweep rimless-wheel --vary slope=0:0.1:3 --shard 3/2",
                &["--shard 3/2", "1 <= K <= N"],
            ),
            (
                "sweep rimless-wheel --vary slope=0:0.1:3 --threads 0",
                &["--threads 0", "at least 1"],
            ),
            ("sweep rimless-wheel", &["--vary", "--list"]),
            ("sweep rimless-wheel --list nope.csv", &["--list nope.csv"]),
        ],
    );
    // A clap usage error: --vary and --list together.
    moit_in(
        d,
        "sweep rimless-wheel --vary slope=0:0.1:3 --list p.csv -o x.csv",
    )
    .assert()
    .code(2);
    // Unwritable output: nothing computed, nothing left.
    moit("sweep rimless-wheel --vary slope=0:0.1:3 -o /nonexistent/dir/s.csv")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("/nonexistent/dir/s.csv"));
    assert!(files_in(d).is_empty(), "{:?}", files_in(d));
}

#[test]
fn resume_refuses_a_file_of_another_sweep_and_a_stale_part_needs_resume() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, "s.csv", "");
    let before = read(d, "s.csv");
    for (line, needle) in [
        // Another grid, same header: the rows do not match.
        (
            "--vary slope=0.01:0.16:7 --vary theta_dot=0.8:2.5:2",
            "is not point 0 of this sweep",
        ),
        // Other keys: the header does not match.
        ("--vary alpha=0.3:0.4:2", "header"),
    ] {
        moit_in(d, "sweep rimless-wheel")
            .args(line.split_whitespace())
            .args(["-o", "s.csv", "--resume"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(needle));
    }
    assert_eq!(read(d, "s.csv"), before, "untouched");
    std::fs::write(d.join("s.csv.part"), &before[..100]).unwrap();
    moit_in(d, "sweep rimless-wheel")
        .args(GRID.split_whitespace())
        .args(["-o", "s.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--resume"));
}

#[test]
fn merge_refuses_mismatched_partial_and_incomplete_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep(d, "a.csv", "--shard 1/2");
    let merge = |files: &str, needle: &str| {
        let (stderr, _) = error_line(&mut moit_in(d, &format!("merge {files} -o m.csv")));
        assert!(stderr.contains(needle), "{needle:?} not in {stderr}");
        assert!(!d.join("m.csv").exists());
    };
    merge("a.csv", "index 1 is in none of the files");
    moit_in(d, "merge a.csv --partial -o m.csv")
        .assert()
        .success();
    std::fs::remove_file(d.join("m.csv")).unwrap();
    let a = read(d, "a.csv");
    sweep(d, "all.csv", "");
    let all = read(d, "all.csv");
    std::fs::write(d.join("cut.csv"), &all[..all.len() - 5]).unwrap();
    merge("cut.csv", "partial row");
    std::fs::write(d.join("other.csv"), a.replacen("slope", "alpha", 1)).unwrap();
    merge("a.csv other.csv", "header differs");
    let changed = all.replacen(",converged,true,", ",fall,true,", 1);
    assert_ne!(changed, all);
    std::fs::write(d.join("changed.csv"), changed).unwrap();
    merge("all.csv changed.csv", "differs between");
    std::fs::write(d.join("x.csv.part"), &a).unwrap();
    merge("x.csv.part", "unfinished sweep");
}

// ---- basin and plot ------------------------------------------------------------------

#[test]
fn basin_maps_the_wheel_fates_and_draws_a_heat_map() {
    let dir = tempfile::tempdir().unwrap();
    let basin = "basin rimless-wheel --x theta=-0.3:0.07:4 --y theta_dot=0.2:2.5:5";
    let summary = stdout(moit_in(dir.path(), basin).args(["-o", "b.csv", "--png", "b.png"]));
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
    moit_in(dir.path(), basin)
        .args(["-o", "b1.csv", "--threads", "1"])
        .assert()
        .success();
    assert_eq!(read(dir.path(), "b.csv"), read(dir.path(), "b1.csv"));
}

#[test]
fn basin_over_a_parameter_and_its_errors() {
    let dir = tempfile::tempdir().unwrap();
    moit_in(
        dir.path(),
        "basin rimless-wheel --x slope=0.02:0.2:3 --y theta_dot=0.5:2:2 -o p.csv",
    )
    .assert()
    .success();
    let (_, rows) = read_csv(&dir.path().join("p.csv"));
    assert_eq!(rows.len(), 6);
    std::fs::remove_file(dir.path().join("p.csv")).unwrap();
    let base = "basin rimless-wheel --x theta=-0.3:0.07:4";
    for (rest, needles) in [
        (
            "--y theta_dot=0:1",
            &["--y theta_dot=0:1", "KEY=START:STOP:COUNT"][..],
        ),
        ("--y omega=0:1:3", &["--y omega", "unknown key"]),
        (
            "--y theta_dot=0:1:3 --png b.gif",
            &["--png b.gif", ".png, .svg"],
        ),
    ] {
        assert_error(dir.path(), &mut moit(&format!("{base} {rest}")), needles);
    }
}

#[test]
fn plot_draws_png_and_svg_with_the_jumps_marked() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for line in [
        "run rimless-wheel --events 12 -o w.csv",
        "run rimless-wheel --set slope=0.12 --events 12 -o w2.csv",
    ] {
        moit_in(d, line).assert().success();
    }
    moit_in(d, "plot w.csv w2.csv --x theta --y theta_dot -o phase.png")
        .assert()
        .success()
        .stdout(predicate::str::contains("2 traces (24 jumps marked)"));
    let png = std::fs::read(d.join("phase.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    moit_in(d, "plot w.csv --x t --y theta -o t.svg")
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
    moit_in(d, "run rimless-wheel --events 3 -o w.csv")
        .assert()
        .success();
    for (line, needles) in [
        (
            "plot w.csv --x theta --y omega -o p.png",
            &["--y omega", "columns: t, mode, theta, theta_dot"][..],
        ),
        (
            "plot w.csv --x theta --y theta_dot -o p.jpg",
            &["-o p.jpg", ".png, .svg"],
        ),
        ("plot nope.csv --x t --y q -o p.png", &["nope.csv"]),
        (
            "plot w.csv --x t --y theta -o /nonexistent/p.png",
            &["/nonexistent/p.png"],
        ),
    ] {
        let (stderr, _) = error_line(&mut moit_in(d, line));
        for n in needles {
            assert!(stderr.contains(n), "{n:?} not in {stderr}");
        }
    }
    assert_eq!(files_in(d), ["w.csv"]);
}

#[test]
fn reproduce_writes_the_report_csvs_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    moit("reproduce --section 1.3.5 --section 4.3 --out")
        .arg(dir.path())
        .assert()
        .success()
        .stdout(predicate::str::contains("(0 disagreements)"));
    let report = read(dir.path(), "report.md");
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
    moit("reproduce --section 6.5.2 --section 6.5.1 --no-plots --out")
        .arg(dir.path())
        .assert()
        .success()
        // Eight rows of table 6.1 and the two claims; four panels and the CPG on 0.06.
        .stdout(predicate::str::contains("6.5.2: 10 comparisons"))
        .stdout(predicate::str::contains("6.5.1: 5 comparisons"))
        .stdout(predicate::str::contains("(0 disagreements)"));
    let report = read(dir.path(), "report.md");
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
    moit("reproduce --section 9.9 --out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "section '9.9': unknown key (allowed: 1.3.3",
        ))
        .stderr(predicate::str::contains(
            "6.5.1, 6.5.2, 7.1, 7.2, 7.3, 8.2.1, 8.2.2",
        ));
    assert!(!dir.path().join("report.md").exists());
}
