//! `moit run fish` (thesis 8.4): the trace's `v, kappa` columns after its own, the path
//! for `moit plot` (drawn round with `--equal`), a sweep over the offset, and a bad `lag`
//! named with its range.

mod common;

use common::{column, error_line, moit_in, num, read_csv, stdout};

#[test]
fn a_fish_run_writes_speed_and_curvature_columns() {
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "run fish --set offset=0.05 --time 3 --sample 0.05 -o f.csv",
    ));
    let (header, rows) = read_csv(&dir.path().join("f.csv"));
    let n = 8;
    // The trace's own columns first (…, event), then the world law's.
    assert_eq!(&header[header.len() - 3..], ["event", "v", "kappa"]);
    let (v, kappa) = (column(&header, "v"), column(&header, "kappa"));
    let q: Vec<usize> = (0..n).map(|i| column(&header, &format!("q{i}"))).collect();
    let qd: Vec<usize> = (0..n)
        .map(|i| column(&header, &format!("q{i}_dot")))
        .collect();
    assert!(rows.len() > 50);
    for r in &rows {
        // v = c_v Σ q̇² with c_v = 0.032; κ = c_kappa Σ q = 8 · 0.05 on the offset cycle.
        let sum_sq: f64 = qd.iter().map(|&i| num(r, i).powi(2)).sum();
        assert!((num(r, v) - 0.032 * sum_sq).abs() < 1e-12 * (1.0 + num(r, v)));
        let sum: f64 = q.iter().map(|&i| num(r, i)).sum();
        assert!((num(r, kappa) - sum).abs() < 1e-12);
        assert!((num(r, kappa) - 0.4).abs() < 1e-6, "{}", num(r, kappa));
    }
    // The head's path for `moit plot`.
    let text = stdout(&mut moit_in(
        dir.path(),
        "plot f.csv --x x --y y -o path.png",
    ));
    assert!(dir.path().join("path.png").exists(), "{text}");
}

/// The drawn extent (width, height in pixels) of the longest polyline in an SVG plot.
fn drawn_extent(svg: &str) -> (f64, f64) {
    let points = svg
        .split("points=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap_or(""))
        .max_by_key(|p| p.len())
        .expect("a polyline");
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for pair in points.split_whitespace() {
        let (x, y) = pair.split_once(',').unwrap();
        let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    (x1 - x0, y1 - y0)
}

/// `moit plot --equal`: one full turn of the offset fish's 2.5 m circle is drawn as wide
/// as it is tall; without the flag the 1024x768 image stretches it.
#[test]
fn plot_equal_draws_the_swim_circle_round() {
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "run fish --set offset=0.05 --time 16 --sample 0.05 -o f.csv",
    ));
    let text = stdout(&mut moit_in(
        dir.path(),
        "plot f.csv --x x --y y --equal -o round.svg",
    ));
    assert!(text.contains("equal axes"), "{text}");
    stdout(&mut moit_in(
        dir.path(),
        "plot f.csv --x x --y y -o stretched.svg",
    ));
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    let (w, h) = drawn_extent(&read("round.svg"));
    assert!((w / h - 1.0).abs() < 0.01, "equal axes: {w} x {h} px");
    let (w, h) = drawn_extent(&read("stretched.svg"));
    assert!((w / h - 1.0).abs() > 0.1, "fitted axes: {w} x {h} px");
}

#[test]
fn a_sweep_over_the_offset_runs_every_point() {
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "sweep fish --vary offset=-0.05:0.05:5 -o turns.csv",
    ));
    let (header, rows) = read_csv(&dir.path().join("turns.csv"));
    assert_eq!(rows.len(), 5, "{header:?}");
    let offset = column(&header, "offset");
    let got: Vec<f64> = rows.iter().map(|r| num(r, offset)).collect();
    for (g, e) in got.iter().zip([-0.05, -0.025, 0.0, 0.025, 0.05]) {
        assert!((g - e).abs() < 1e-12, "{got:?}");
    }
    // Each point's stroke, speed and turn over the run's second half: the joint cycle's
    // period 0.6216 s and speed 0.9945 m/s (docs/fish.md) whatever the offset, and the
    // world law's turn psi' = v kappa with kappa = 8 c_kappa b on the offset cycle.
    let [period, speed, turn, stroke] =
        ["period", "speed", "turn_rate", "step_length"].map(|k| column(&header, k));
    for (r, b) in rows.iter().zip(&got) {
        let (v, w) = (num(r, speed), num(r, turn));
        assert!((num(r, period) - 0.6216).abs() < 1e-4, "{r:?}");
        assert!((v - 0.9945).abs() < 1e-3, "{r:?}");
        assert!(
            (w - v * 8.0 * b).abs() < 1e-6,
            "b {b}: turn {w} vs {}",
            v * 8.0 * b
        );
        assert!((num(r, stroke) - v * num(r, period)).abs() < 1e-12);
    }
}

/// The speed action in a sweep: the stroke's period / eps and the speed x eps^2 (the
/// kinematic law); in water an offset turns the fish the other way, at the rate
/// docs/fish.md reports (-0.0620 rad/s at b = 0.05).
#[test]
fn a_sweep_reports_the_speed_actions_stroke_and_the_waters_turn() {
    let dir = tempfile::tempdir().unwrap();
    stdout(&mut moit_in(
        dir.path(),
        "sweep fish --vary speed=1:1.5:2 -o fast.csv",
    ));
    let (header, rows) = read_csv(&dir.path().join("fast.csv"));
    let [period, speed] = ["period", "speed"].map(|k| column(&header, k));
    let ratio = |c: usize| num(&rows[1], c) / num(&rows[0], c);
    assert!(
        (ratio(period) - 1.0 / 1.5).abs() < 1e-6,
        "{}",
        ratio(period)
    );
    assert!((ratio(speed) - 2.25).abs() < 1e-5, "{}", ratio(speed));
    stdout(&mut moit_in(
        dir.path(),
        "sweep fish --set world=water --vary offset=0.05:0.05:1 -o water.csv",
    ));
    let (header, rows) = read_csv(&dir.path().join("water.csv"));
    let turn = num(&rows[0], column(&header, "turn_rate"));
    assert!((turn + 0.0620).abs() < 5e-4, "water turn {turn}");
}

#[test]
fn a_lag_of_one_period_is_refused_with_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let (line, _) = error_line(&mut moit_in(dir.path(), "run fish --set lag=1"));
    assert!(
        line.contains("params.lag") && line.contains("[0, 1)"),
        "{line}"
    );
}
