//! Thesis 5.2: cell-to-cell mapping on the reference portraits (SPEC-CH5-7-8 AC-MG-1..3): the four
//! basins, the damped double well, the focus inside a limit cycle.

use moit::cellmap::{CellMap, CellMapOptions, NodeKind};
use moit::graph_plan::{GraphAxis, GraphPlan, MapKind};
use moit::scenario::Scenario;

fn map_of(name: &str, axes: &[GraphAxis], map: MapKind, samples: usize) -> CellMap {
    let plan = GraphPlan::new(Scenario::builtin(name).unwrap(), axes, map).unwrap();
    let options = CellMapOptions {
        samples,
        ..CellMapOptions::default()
    };
    plan.label(CellMap::compute(&plan, plan.grid().clone(), &options))
}

#[test]
fn four_basins_are_the_quadrants_joined_in_a_four_cycle() {
    for n in [100, 101] {
        let axes = [
            GraphAxis::new("x", -2.0, 2.0, n),
            GraphAxis::new("y", -2.0, 2.0, n),
        ];
        let map = map_of("four-basins", &axes, MapKind::Time(1.0), 1);
        assert_eq!(map.nodes.len(), 4, "n = {n}");
        for node in &map.nodes {
            assert_eq!(node.kind, NodeKind::FixedPoint);
            let s = node.state.as_ref().unwrap();
            assert!((s[0].abs() - 1.0).abs() < 1e-5 && (s[1].abs() - 1.0).abs() < 1e-5);
            assert!(node.attractor_cells.iter().any(|&c| {
                let z = map.grid.centre(c);
                let w = map.grid.axes()[0].width();
                (z[0] - s[0]).abs() <= w && (z[1] - s[1]).abs() <= w
            }));
            if n == 100 {
                assert_eq!(node.cells, 2500);
            }
        }
        assert_eq!(map.edges.len(), 4);
        for e in &map.edges {
            let (a, b) = (
                map.nodes[e.a].state.clone().unwrap(),
                map.nodes[e.b].state.clone().unwrap(),
            );
            let differ =
                (a[0].signum() != b[0].signum()) as u8 + (a[1].signum() != b[1].signum()) as u8;
            assert_eq!(differ, 1, "no diagonal edges");
        }
    }
}

#[test]
fn the_damped_double_well_has_two_equal_spiral_basins() {
    let n = 200;
    let axes = [
        GraphAxis::new("q", -2.0, 2.0, n),
        GraphAxis::new("q_dot", -2.0, 2.0, n),
    ];
    let map = map_of("double-well", &axes, MapKind::Time(0.5), 1);
    assert_eq!(map.nodes.len(), 2);
    assert_eq!(map.edges.len(), 1);
    let (a, b) = (map.nodes[0].cells as f64, map.nodes[1].cells as f64);
    assert!((a - b).abs() / (a + b) < 0.01, "{a} vs {b}");
}

#[test]
fn the_focus_domain_is_the_disc_inside_the_unstable_cycle() {
    for n in [100, 101] {
        let axes = [
            GraphAxis::new("x", -2.0, 2.0, n),
            GraphAxis::new("y", -2.0, 2.0, n),
        ];
        let map = map_of("ring-cycle", &axes, MapKind::Time(1.0), 1);
        assert_eq!(map.nodes.len(), 2, "n = {n}");
        let focus = map.node_named("equilibrium").unwrap();
        let cycle = map.node_named("limit cycle").unwrap();
        let w = 4.0 / n as f64;
        let area = focus.cells as f64 * w * w;
        let ru2 = 1.0 - 0.5f64.sqrt();
        let exact = std::f64::consts::PI * ru2;
        assert!((area - exact).abs() / exact < 0.05);
        assert!(cycle.cell_period > 1);
        assert_eq!(map.edges.len(), 1);
    }
}

#[test]
fn the_rimless_wheel_rests_rolls_or_lifts_off() {
    let axes = [GraphAxis::new("theta_dot", 0.0, 3.5, 700)];
    let map = map_of("rimless-wheel", &axes, MapKind::Section, 1);
    let labels: Vec<&str> = map.nodes.iter().map(|n| n.label.as_str()).collect();
    assert_eq!(labels, ["roll", "rest", "escape"]);
    let w = 0.005;
    // rest | roll at theta_dot_min = sqrt(2 g/l (1 - cos(alpha - gamma))).
    let (alpha, gamma, g) = (std::f64::consts::PI / 8.0, 0.08, 9.81);
    let min = (2.0 * g * (1.0 - (alpha - gamma).cos())).sqrt();
    let liftoff = (g * (3.0 * (gamma + alpha).cos() - 2.0 * (gamma - alpha).cos())).sqrt();
    let roll = &map.nodes[0];
    let rest_edge = map.edges.iter().find(|e| e.a == 0 && e.b == 1).unwrap();
    assert!(
        (rest_edge.min_push_back.unwrap() - min).abs() <= w,
        "{rest_edge:?}"
    );
    assert!(((map.nodes[1].cells as f64) * w - min).abs() <= w);
    assert!(((map.nodes[2].cells as f64) * w - (3.5 - liftoff)).abs() <= w);
    let star = roll.state.as_ref().unwrap()[0];
    assert!(
        (star - 1.0955).abs() < 1e-3
            && roll
                .attractor_cells
                .iter()
                .any(|&c| map.grid.axes()[0].index_of(star) == Some(c))
    );
    assert!(map.edges.iter().any(|e| (e.a, e.b) == (0, 2)));
    assert!(
        !map.edges.iter().any(|e| (e.a, e.b) == (1, 2)),
        "rest and escape do not border"
    );
}

#[test]
fn the_generalised_mapping_splits_the_border_cells() {
    // x' = x - x^3 on [-2, 2] at T = 1 with 4 samples per cell: 2 attractors; the border
    // at 0 is a cell edge at an even count, so no cell is split; at an odd count the
    // middle cell is split half and half.
    for (n, split) in [(40, 0), (41, 1)] {
        let axes = [
            GraphAxis::new("x", -2.0, 2.0, n),
            GraphAxis::new("y", 0.5, 1.5, 2),
        ];
        let map = map_of("four-basins", &axes, MapKind::Time(1.0), 4);
        let attractors = map.nodes.iter().filter(|k| k.kind.is_attractor()).count();
        assert_eq!(attractors, 2, "n = {n}");
        let boundary = map.cells.iter().filter(|c| c.boundary).count();
        assert_eq!(boundary, 2 * split, "n = {n}");
        if split == 1 {
            let e = &map.edges[0];
            assert_eq!(e.boundary_cells, 2);
            assert!((e.tipping.unwrap() - 0.5).abs() < 1e-9, "{e:?}");
        }
    }
}

#[test]
fn paths_follow_the_edges_and_stop_at_terminal_nodes() {
    let axes = [GraphAxis::new("theta_dot", 0.0, 3.5, 70)];
    let graph = map_of("rimless-wheel", &axes, MapKind::Section, 1).graph();
    let (roll, rest, escape) = (
        graph.node("roll").unwrap(),
        graph.node("rest").unwrap(),
        graph.node("escape").unwrap(),
    );
    assert_eq!(graph.path(rest, escape), Some(vec![rest, roll, escape]));
    assert_eq!(
        graph.path(escape, rest),
        None,
        "nothing leaves a terminal node"
    );
    assert!(graph.to_dot().contains("n0 -- n1"));
}

#[test]
fn every_builtin_scenario_with_a_section_maps_and_names_its_nodes() {
    // One axis along the section's first velocity, around the scenario's start: a cell
    // map runs (failed cells are `error` sinks, never an abort) and its nodes have names.
    for (name, _) in moit::scenario::BUILTIN {
        let s = Scenario::builtin(name).unwrap();
        let model = s.build().unwrap();
        let Some(spec) = model.cycle_spec() else {
            continue;
        };
        let dof = model.dof().unwrap_or(1);
        let Some(&i) = spec
            .free
            .iter()
            .find(|&&i| i >= dof && i < 2 * dof)
            .or(spec.free.first())
        else {
            continue;
        };
        let key = model.state_name(i).into_owned();
        let v = s.initial[i];
        let half = 0.2 * v.abs().max(0.1);
        let plan = GraphPlan::new(
            s.clone(),
            &[GraphAxis::new(&key, v - half, v + half, 6)],
            MapKind::Section,
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let map = plan.run(&CellMapOptions::default());
        assert!(!map.nodes.is_empty(), "{name}");
        assert_eq!(
            map.nodes.iter().map(|n| n.cells).sum::<usize>(),
            6,
            "{name}"
        );
        assert!(map.nodes.iter().all(|n| !n.label.is_empty()), "{name}");
    }
}
