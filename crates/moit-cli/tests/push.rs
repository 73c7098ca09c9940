//! `moit run --push`: the push and pull the app and the game API share (issue: "a
//! push/pull API that the app and CLI share"), at a chosen time.

mod common;

use common::{column, moit, num, read_csv, stdout};
use predicates::prelude::*;

/// A push forward and a pull on the entrained walker: both recovered (the run goes to its
/// end), marked in the trace with the state before and after, and the velocity change is
/// the one asked for (forward = the stance rate more negative).
#[test]
fn pushes_are_applied_marked_and_recovered() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("push.csv");
    let summary =
        stdout(moit("run kneed-walker-cpg --time 10 --push 6.0:-0.05 --push 2.0:0.1 -o").arg(&csv));
    assert!(summary.contains("time-up"), "{summary}");
    assert!(
        summary.contains("t = 2 s: q1_dot -0.1; t = 6 s: q1_dot +0.05"),
        "{summary}"
    );
    let (header, rows) = read_csv(&csv);
    let col = |name: &str| column(&header, name);
    let before = rows.iter().find(|r| &r[col("event")] == "push-").unwrap();
    let after = rows.iter().find(|r| &r[col("event")] == "push+").unwrap();
    assert_eq!(&before[0], "2.0");
    let v = |r: &csv::StringRecord, name: &str| num(r, col(name));
    assert!((v(after, "q1_dot") - v(before, "q1_dot") + 0.1).abs() < 1e-12);
    assert_eq!(v(after, "q1"), v(before, "q1"));
    // Without the pushes the trajectory differs after t = 2.
    let plain = stdout(&mut moit("run kneed-walker-cpg --time 10"));
    let final_line = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("final state"))
            .unwrap()
            .to_string()
    };
    assert_ne!(final_line(&plain), final_line(&summary));
}

/// The vector form adds to each coordinate; a one-dimensional model takes one value.
#[test]
fn vector_pushes_and_one_dof_models() {
    let s = stdout(&mut moit("run kneed-walker --time 1 --push 0.5:0,0.1,0"));
    assert!(s.contains("t = 0.5 s: q2_dot +0.1"), "{s}");
    let s = stdout(&mut moit("run mass-spring --time 3 --push 1:0.5"));
    assert!(s.contains("pushes") && s.contains("+0.5"), "{s}");
}

/// Bad pushes: exit code 2, one line naming the flag.
#[test]
fn bad_pushes_are_named_errors() {
    for (model, push, message) in [
        ("kneed-walker-cpg", "x", "--push x: expected T:SIZE"),
        ("kneed-walker-cpg", "1:abc", "'abc' is not a finite number"),
        (
            "kneed-walker-cpg",
            "-1:0.1",
            "time must be a finite number of seconds >= 0",
        ),
        ("kneed-walker-cpg", "200:0.1", "after the end of the run"),
        ("kneed-walker-cpg", "1:0.1,0", "expected 3 values, got 2"),
        ("ship", "1:0.1,0.2", "--push"),
    ] {
        moit("run")
            .args([model, "--push", push])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(message));
    }
}
