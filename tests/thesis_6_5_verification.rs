//! Thesis 6.5.1, fig. 6.46: the basin of attraction against the initial angular velocity
//! of the stance leg just after heel strike. The passive walker is stable on 0.06 rad and
//! has no stable one-step gait on 0.03 rad (moit's stable range is 0.0318–0.1062 rad);
//! the CPG at the hip makes the walker stable there, with a basin of measurable width.
//! Panel (d), the CPG plus the offset 0.03 on 0.03 rad ("the step size is adjusted to
//! compensate for the change in slope angle"), is read as the entrained walker on 0.03
//! rad under the offset that gives it the entrained gait of 0.06 rad: exactly the CPG
//! walker of 0.06 rad rotated, so its basin in factors of `q1_dot` is that one's, and
//! wider than the CPG's on 0.03 rad. (Table 6.1: tests/thesis_6_5_2_cost_of_transport.rs.)

use moit::experiments::velocity_basin_of;
use moit::metrics::cycle_spec;
use moit::models::walker_actions::offset_entrained_gait;
use moit::models::{KneedWalkerCpg, ModelKind};
use moit::scenario::Scenario;

fn basin(scenario: &Scenario, lo: f64, hi: f64, n: usize) -> Option<(f64, f64, usize)> {
    moit::experiments::velocity_basin(scenario, lo, hi, n)
}

fn with_slope(name: &str, slope: f64) -> Scenario {
    let mut s = Scenario::builtin(name).unwrap();
    s.set(&format!("slope={slope}")).unwrap();
    s
}

#[test]
fn the_cpg_widens_the_basin_where_the_passive_walker_has_none() {
    let (lo, hi, n) = (0.5, 1.5, 21);
    let passive_06 = basin(&with_slope("kneed-walker", 0.06), lo, hi, n).expect("stable at 0.06");
    eprintln!(
        "passive, slope 0.06: k in [{:.3}, {:.3}] ({} of {n})",
        passive_06.0, passive_06.1, passive_06.2
    );
    assert!(passive_06.0 < 1.0 && passive_06.1 > 1.0);

    let passive_03 = basin(&with_slope("kneed-walker", 0.03), lo, hi, n);
    eprintln!("passive, slope 0.03: {passive_03:?}");
    assert!(
        passive_03.is_none(),
        "no stable passive one-step gait on 0.03 rad"
    );

    let cpg_03 =
        basin(&with_slope("kneed-walker-cpg", 0.03), lo, hi, n).expect("entrained at 0.03");
    eprintln!(
        "CPG, slope 0.03: k in [{:.3}, {:.3}] ({} of {n})",
        cpg_03.0, cpg_03.1, cpg_03.2
    );
    assert!(
        cpg_03.0 < 1.0 && cpg_03.1 > 1.0 && cpg_03.2 >= 3,
        "{cpg_03:?}"
    );

    let cpg_06 =
        basin(&with_slope("kneed-walker-cpg", 0.06), lo, hi, n).expect("entrained at 0.06");
    eprintln!(
        "CPG, slope 0.06: k in [{:.3}, {:.3}] ({} of {n})",
        cpg_06.0, cpg_06.1, cpg_06.2
    );
    // Measurably larger than the passive basin on the same slope.
    assert!(
        cpg_06.2 > passive_06.2,
        "CPG {cpg_06:?} vs passive {passive_06:?}"
    );
}

#[test]
fn fig_6_46_d_the_offset_widens_the_entrained_basin_further() {
    let (lo, hi, n) = (0.5, 1.5, 21);
    let s = Scenario::builtin("kneed-walker-cpg").unwrap();
    let plant = KneedWalkerCpg::from_params(&s.params);
    let (sys, fp) = offset_entrained_gait(&plant, 0.03, 0.03, s.sim).unwrap();
    let spec = cycle_spec(ModelKind::KneedWalkerCpg).unwrap();
    let d = velocity_basin_of(&sys, &spec, &fp.x, &fp.y, s.sim, lo, hi, n).expect("a basin");
    let c03 = basin(&with_slope("kneed-walker-cpg", 0.03), lo, hi, n).unwrap();
    let c03_dot = moit::metrics::scenario_cycle(
        &with_slope("kneed-walker-cpg", 0.03),
        &moit::metrics::MetricsOptions::default(),
    )
    .unwrap()
    .state[3];
    eprintln!(
        "CPG + offset 0.03 on 0.03 rad: k in [{:.3}, {:.3}] ({} of {n}), q1_dot* = {:.4}; CPG on 0.03: {c03:?}, q1_dot* = {c03_dot:.4}",
        d.0, d.1, d.2, fp.x[3]
    );
    // On the 0.03 rad ground: the swing foot on the ground line after heel strike.
    assert!((fp.x[0] + fp.x[1] + 2.0 * 0.03).abs() < 1e-9);
    // Wider in factors of q1_dot, and wider still in rad/s (the gait is faster).
    assert!(d.2 > c03.2, "{d:?} vs {c03:?}");
    assert!(
        (d.1 - d.0) * fp.x[3].abs() > 1.2 * (c03.1 - c03.0) * c03_dot.abs(),
        "{d:?} vs {c03:?}"
    );
    // The CPG walker of 0.06 rad rotated (the offset is exact): the same basin.
    let c06 = basin(&with_slope("kneed-walker-cpg", 0.06), lo, hi, n).unwrap();
    assert_eq!((d.0, d.1, d.2), c06, "{d:?} vs {c06:?}");
}
