//! The Motion graph window under `egui_kittest` (no GPU): it opens from the top bar,
//! computes a small cell map on a background thread, shows the nodes, and its clicks
//! move the run; bad settings are shown as text.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::time::{Duration, Instant};

use moit_app::{MoitApp, egui};

fn harness(app: MoitApp) -> Harness<'static, MoitApp> {
    Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut MoitApp| app.show(ui), app)
}

/// Open the window (the top bar's toggle), with every axis at `n` cells.
fn open_with(h: &mut Harness<'_, MoitApp>, n: usize) {
    h.step();
    assert!(
        h.query_by_label("Compute").is_none(),
        "the window starts closed"
    );
    h.get_by_label("Motion graph").click();
    h.run_steps(2);
    for a in &mut h.state_mut().graph.settings.axes {
        a.n = n;
    }
}

/// Press Compute and step until the background computation is done.
fn compute(h: &mut Harness<'_, MoitApp>) {
    h.get_by_label("Compute").click();
    h.step();
    let start = Instant::now();
    while h.state().graph.busy() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no motion graph"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.run_steps(2);
    assert!(
        h.state().graph.message().is_none(),
        "{:?}",
        h.state().graph.message()
    );
}

#[test]
fn motion_graph_of_four_basins_has_four_nodes_and_a_click_jumps_to_one() {
    let mut h = harness(MoitApp::from_scenario("four-basins"));
    open_with(&mut h, 60);
    {
        let s = &h.state().graph.settings;
        assert_eq!(s.map, "time:1");
        let keys: Vec<&str> = s.axes.iter().map(|a| a.key.as_str()).collect();
        assert_eq!(keys, ["x", "y"]);
        assert!(s.axes.iter().all(|a| a.lo == -2.0 && a.hi == 2.0));
    }
    for a in &mut h.state_mut().graph.settings.axes {
        a.n = 20;
    }
    compute(&mut h);
    h.get_by_label_contains("4 nodes, 4 edges (400 cells, simple cell mapping");
    for k in 1..=4 {
        h.get_by_label(&format!("equilibrium {k}"));
    }
    // The run starts at (0.3, -0.2): the lower right quadrant's node.
    let result = h.state().graph.result().unwrap();
    let here = result.current_node(&h.state().state).unwrap();
    let label = result.map.nodes[here].label.clone();
    h.get_by_label(&format!("Current node: {label}"));
    // A click on another node's row: the run jumps to its attractor, (±1, ±1).
    let other = (here + 1) % 4;
    let other_label = result.map.nodes[other].label.clone();
    let target = result.map.nodes[other].state.clone().unwrap();
    h.get_by_label(&other_label).click();
    h.run_steps(2);
    let x = h.state().state.sim().state().to_vec();
    assert!(
        (x[0] - target[0]).abs() < 1e-3 && (x[1] - target[1]).abs() < 1e-3,
        "{x:?}"
    );
    h.get_by_label(&format!("Current node: {other_label}"));
    // Four-basins has no velocity axis: Switch to jumps to the neighbour's attractor.
    h.get_by_label("Switch to").click();
    h.run_steps(2);
    let targets = {
        let app = h.state();
        let result = app.graph.result().unwrap();
        result.switch_targets(other, &app.state)
    };
    assert_eq!(
        targets.len(),
        2,
        "each quadrant borders two others: {targets:?}"
    );
    assert!(targets.iter().all(|t| t.push.is_none()));
    h.get_by_label(&format!(
        "{}: jump to its attractor (no velocity-only push)",
        targets[0].label
    ))
    .click();
    h.run_steps(2);
    h.get_by_label(&format!("Current node: {}", targets[0].label));
}

#[test]
fn switch_to_pushes_the_double_well_into_the_other_well() {
    let mut h = harness(MoitApp::from_scenario("double-well"));
    open_with(&mut h, 20);
    assert_eq!(h.state().graph.settings.map, "time:0.5");
    compute(&mut h);
    h.get_by_label_contains("2 nodes, 1 edges");
    // Sit on the first well's equilibrium, then switch to the other well.
    h.get_by_label("equilibrium 1").click();
    h.run_steps(2);
    h.get_by_label("Current node: equilibrium 1");
    h.get_by_label("Switch to").click();
    h.run_steps(2);
    h.get_by_label_contains("equilibrium 2: push q_dot").click();
    h.run_steps(2);
    assert!(
        h.state().state.error().is_none(),
        "{:?}",
        h.state().state.error()
    );
    h.get_by_label("Current node: equilibrium 2");
}

#[test]
fn motion_graph_settings_errors_are_shown_not_panics() {
    let mut h = harness(MoitApp::from_scenario("four-basins"));
    open_with(&mut h, 10);
    // (The cells and samples fields are clamped by their widgets: 2-500 and 1-3.)
    let bad = [
        ("z", -2.0, "time:1", "'z' is not a state of this model"),
        ("x", -2.0, "section", "no Poincaré section"),
        ("x", -2.0, "time:-1", "time:T"),
        ("x", 3.0, "time:1", "needs lo < hi"),
    ];
    for (key, lo, map, message) in bad {
        {
            let s = &mut h.state_mut().graph.settings;
            s.axes[0].key = key.into();
            s.axes[0].lo = lo;
            s.map = map.into();
        }
        h.get_by_label("Compute").click();
        h.run_steps(2);
        assert!(!h.state().graph.busy(), "{key} {lo} {map}");
        h.get_by_label_contains(message);
    }
    // The validation itself refuses what the widgets cannot enter.
    let mut s = h.state().graph.settings.clone();
    s.axes[0] = moit_app::motion_graph::AxisSetting {
        key: "x".into(),
        lo: -2.0,
        hi: 2.0,
        n: 1,
    };
    let names = ["x".to_string(), "y".to_string()];
    let e = s.validate(&names, false).unwrap_err();
    assert!(e.contains("needs at least 2 cells"), "{e}");
    s.axes[0].n = 10;
    s.samples = 0;
    assert!(s.validate(&names, false).unwrap_err().contains("samples"));
}
