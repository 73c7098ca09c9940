//! `moit run fish` (thesis 8.4): the trace's `v, kappa` columns after its own, the path
//! for `moit plot`, a sweep over the offset, and a bad `lag` named with its range.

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
