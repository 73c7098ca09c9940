//! `moit run`'s world frame for walkers (thesis 8.2.2 turning): the `wx, wy, wz, heading,
//! sway` columns, `--footprints`, the friction warning and `--strict`, and `moit plot`
//! of the path with the prints.

mod common;

use common::{column, error_line, moit_in, num, read_csv, stdout};
use moit_core::world::turning::circle_through;

#[test]
fn a_turning_walker_writes_world_columns_and_footprints_on_a_circle() {
    let dir = tempfile::tempdir().unwrap();
    let text = stdout(&mut moit_in(
        dir.path(),
        "run kneed-walker --set turn_rate=0.5 --time 12 -o t.csv --footprints f.csv",
    ));
    assert!(!text.contains("warning"), "{text}");
    let (header, rows) = read_csv(&dir.path().join("t.csv"));
    let (t, wx, wy, wz, psi, sway) = (
        column(&header, "t"),
        column(&header, "wx"),
        column(&header, "wy"),
        column(&header, "wz"),
        column(&header, "heading"),
        column(&header, "sway"),
    );
    for r in &rows {
        // The heading turns at the turn rate; no sway by default; the hip above ground
        // level near the start (the slope descends slowly).
        assert!((num(r, psi) - 0.5 * num(r, t)).abs() < 1e-12);
        assert_eq!(num(r, sway), 0.0);
        assert!(num(r, wz) > 0.0);
    }
    // The path bends left (towards +y) and comes round: 6 rad in 12 s on a circle of
    // about 1.7 m, back near the start line.
    let top = rows.iter().map(|r| num(r, wy)).fold(f64::MIN, f64::max);
    let last = rows.last().unwrap();
    assert!(top > 2.0, "{top}");
    assert!(num(last, wy) < 0.2 * top, "{} of {top}", num(last, wy));
    assert!(num(last, wx).is_finite());
    let (fh, prints) = read_csv(&dir.path().join("f.csv"));
    let (cx, cy, side) = (column(&fh, "cx"), column(&fh, "cy"), column(&fh, "side"));
    assert!(prints.len() > 15);
    assert_eq!(&prints[0][side], "left");
    assert_eq!(&prints[1][side], "right");
    // Settled prints: the circle through three, and each of the others on it (1 mm: the
    // scenario starts near, not on, the cycle).
    let p = |k: usize| [num(&prints[k], cx), num(&prints[k], cy)];
    let n = prints.len() - 1;
    let (c, r) = circle_through(p(5), p((5 + n) / 2), p(n)).unwrap();
    for k in 5..=n {
        let d = (p(k)[0] - c[0]).hypot(p(k)[1] - c[1]);
        assert!((d - r).abs() < 1e-3, "print {k}: {d} vs {r}");
    }
}

#[test]
fn plot_draws_the_path_and_the_prints() {
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "run kneed-walker --set turn_rate=1 --time 8 -o t.csv --footprints f.csv",
    ));
    let text = stdout(&mut moit_in(
        dir.path(),
        "plot t.csv f.csv --x wx --y wy -o path.svg",
    ));
    assert!(text.contains("2 traces"), "{text}");
    let svg = std::fs::read_to_string(dir.path().join("path.svg")).unwrap();
    assert!(svg.contains("wx") && svg.contains("wy"));
}

#[test]
fn strict_refuses_a_turn_the_friction_cannot_carry() {
    let dir = tempfile::tempdir().unwrap();
    let line = "run kneed-walker --set turn_rate=3 --set mu=0.05 --time 6";
    let text = stdout(&mut moit_in(dir.path(), line));
    let warning = text
        .lines()
        .find(|l| l.starts_with("warning"))
        .expect(&text);
    assert!(
        warning.contains("turn_rate") && warning.contains("largest"),
        "{warning}"
    );
    let (err, _) = error_line(&mut moit_in(
        dir.path(),
        &format!("{line} --strict -o t.csv"),
    ));
    assert!(
        err.contains("--strict") && err.contains("params.turn_rate"),
        "{err}"
    );
    assert!(err.contains("|turn_rate| <="), "{err}");
    assert!(!dir.path().join("t.csv").exists());
}

#[test]
fn footprints_of_a_model_that_does_not_walk_are_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (err, _) = error_line(&mut moit_in(
        dir.path(),
        "run rimless-wheel --footprints f.csv",
    ));
    assert!(
        err.contains("--footprints") && err.contains("does not walk"),
        "{err}"
    );
    // A non-walker's trace has no world columns.
    stdout(&mut moit_in(dir.path(), "run rimless-wheel -o w.csv"));
    let (header, _) = read_csv(&dir.path().join("w.csv"));
    assert!(!header.iter().any(|h| h == "wx"));
}
