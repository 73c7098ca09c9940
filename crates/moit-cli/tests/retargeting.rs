//! Retargeting from the command line (thesis 6.2.2): the ratios `alpha_m`, `alpha_l` and
//! `alpha_b` are parameter-table keys, so `moit sweep` reports period, step length and
//! speed per value; the numbers are those of tests/thesis_6_2_2_retargeting.rs and
//! tests/thesis_6_2_2_unbalanced.rs.

mod common;

use common::{column, moit, read_csv};

/// `(key value, period, step_length, outcome)` rows of a one-key sweep on the entrained
/// walker on 0.0504 rad.
fn sweep(vary: &str) -> Vec<(f64, f64, f64, String)> {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.csv");
    moit("sweep kneed-walker-cpg-slope --threads 2 --vary")
        .arg(vary)
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    let (header, rows) = read_csv(&out);
    let col = |n: &str| column(&header, n);
    let (p, s, o) = (col("period"), col("step_length"), col("outcome"));
    rows.iter()
        .map(|rec| {
            // A fallen point has no period or step length.
            let f = |i: usize| rec[i].parse::<f64>().unwrap_or(f64::NAN);
            (f(1), f(p), f(s), rec[o].to_string())
        })
        .collect()
}

#[test]
fn ratio_sweeps_reach_the_retargeted_gaits() {
    let m = sweep("alpha_m=5:14:2");
    assert_eq!(m[0].3, "converged");
    assert!(
        (m[0].1 - 0.52769).abs() < 1e-4 && (m[0].2 - 0.41652).abs() < 1e-4,
        "{m:?}"
    );
    assert!(
        (m[1].1 - 0.55698).abs() < 1e-4 && (m[1].2 - 0.47369).abs() < 1e-4,
        "{m:?}"
    );
    let l = sweep("alpha_l=0.7:1.3:2");
    assert!(
        (l[0].2 - 0.44779).abs() < 1e-4 && (l[1].2 - 0.45905).abs() < 1e-4,
        "{l:?}"
    );
    // Unbalanced legs: the cycle is two steps (a left and a right one).
    let b = sweep("alpha_b=1.2:1.2:1");
    assert_eq!(b[0].3, "converged");
    assert!((b[0].1 - 1.08808).abs() < 1e-4, "{b:?}");
    assert!((b[0].2 - (0.48254 + 0.41862)).abs() < 1e-4, "{b:?}");
}
