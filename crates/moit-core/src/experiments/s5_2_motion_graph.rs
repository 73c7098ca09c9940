//! Thesis 5.2: the dynamic motion graph by cell-to-cell mapping (SPEC-CH5-7-8 section 1,
//! AC-MG-1..6) and the transitions between its nodes (AC-TR-1..2, in
//! `s5_2_transitions.rs`).
//!
//! ```text
//!   MG-1  x' = x - x³, y' = y - y³, [-2,2]², T = 1, n = 100 and 101: 4 nodes at (±1, ±1),
//!         domains of 2500 cells (n = 100), a 4-cycle without diagonals
//!   MG-2  q'' + 0.25 q' - q + q³ = 0, [-2,2]², 200², T = 0.5: 2 nodes, 1 edge, equal
//!         domains within 1 %, >= 98 % of cells as direct integration to t = 100 says
//!   MG-3  r' = r(-0.5 + 2r² - r⁴): the focus's domain pi r_u² (r_u = 0.5412) within 5 %,
//!         the cycle a ring of cells of period > 1, one edge
//!   MG-4  rimless wheel, theta_dot+ in [0, 3.5], 700 cells: rest | roll at 0.9754,
//!         roll | escape at 2.745, theta_dot* = 1.0955 in an attractor cell,
//!         min_push(rest -> roll) = 0.9754 (± 1 cell)
//!   MG-4b the same with eps = 0.5: rest | roll and theta_dot* × √1.5, lift-off at
//!         sqrt((g/l)((3 + 2 eps) cos(gamma + alpha) - 2 (1 + eps) cos(gamma - alpha)))
//!   MG-5  simplest walker, (theta, theta_dot) after a strike: {gait, fall}, the fixed
//!         point (0.20031, -0.19983) in an attractor cell, >= 97 % of cells as direct
//!         iteration of their centres says
//!   MG-6  stance: {stance, fall}; under the speed action eps its domain is stretched
//!         × eps along q_dot (each q column's extent, ± 1 cell)
//! ```
//! **[choice]** The box of MG-5 is [0.17, 0.23] × [-0.23, -0.17]: the simplest walker's
//! basin is a thin sliver (Schwab & Wisse 2001) that a box of the spec's whole stance
//! range misses at 40 cells per axis. Its agreement is measured against direct iteration
//! of the same map from the cells' centres (100 returns, within 1e-6 of the gait), which
//! is what `moit basin` measures at its grid points.

use crate::Error;
use crate::cellmap::{CellMap, CellMapOptions, CellSystem, Image, NodeKind};
use crate::graph_plan::{GraphAxis, GraphPlan, MapKind};
use crate::scenario::Scenario;

use super::{Comparison, Experiment, row};

/// A built-in scenario with parameters set.
fn scenario(name: &str, sets: &[(&str, f64)]) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin(name)?;
    if !sets.is_empty() {
        let mut p = s.params.clone();
        for (k, v) in sets {
            p.set(k, *v)?;
        }
        s.set_params(p)?;
    }
    Ok(s)
}

/// The labelled simple cell map of a scenario.
fn graph(name: &str, sets: &[(&str, f64)], axes: &[GraphAxis], map: MapKind) -> Result<(GraphPlan, CellMap), Error> {
    let plan = GraphPlan::new(scenario(name, sets)?, axes, map)?;
    let cells = plan.run(&CellMapOptions::default());
    Ok((plan, cells))
}

fn check(quantity: impl Into<String>, moit: String, reference: &str, agrees: bool) -> Comparison {
    Comparison {
        quantity: quantity.into(),
        moit,
        reference: reference.into(),
        agrees,
    }
}

/// AC-MG-1: the four basins.
fn four_basins(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    for n in [100, 101] {
        let axes = [GraphAxis::new("x", -2.0, 2.0, n), GraphAxis::new("y", -2.0, 2.0, n)];
        let (_, map) = graph("four-basins", &[], &axes, MapKind::Time(1.0))?;
        let at_corners = map.nodes.iter().all(|node| {
            node.kind == NodeKind::FixedPoint
                && node.state.as_ref().is_some_and(|s| s.iter().all(|v| (v.abs() - 1.0).abs() < 1e-5))
                && node.state.as_ref().and_then(|s| map.grid.cell_of(s)).is_some_and(|c| node.attractor_cells.contains(&c))
        });
        rows.push(check(
            format!("MG-1 n = {n}: nodes, fixed points in attractor cells at (±1, ±1)"),
            format!("{} nodes, {}", map.nodes.len(), if at_corners { "all at (±1, ±1)" } else { "not all at (±1, ±1)" }),
            "4 nodes, all at (±1, ±1)",
            map.nodes.len() == 4 && at_corners,
        ));
        let sizes: Vec<usize> = map.nodes.iter().map(|n| n.cells).collect();
        if n == 100 {
            rows.push(check("MG-1 n = 100: domain sizes (the quadrants)", format!("{sizes:?}"), "[2500, 2500, 2500, 2500]", sizes == [2500; 4]));
        }
        let diagonal = map.edges.iter().any(|e| {
            let (a, b) = (map.nodes[e.a].state.clone().unwrap_or_default(), map.nodes[e.b].state.clone().unwrap_or_default());
            a.iter().zip(&b).filter(|(u, v)| u.signum() != v.signum()).count() != 1
        });
        rows.push(check(
            format!("MG-1 n = {n}: edges (a 4-cycle, no diagonal)"),
            format!("{} edges{}", map.edges.len(), if diagonal { ", a diagonal" } else { "" }),
            "4 edges",
            map.edges.len() == 4 && !diagonal,
        ));
    }
    Ok(())
}

/// The end of direct integration from a state: the node whose attractor it reached.
fn direct_end(plan: &GraphPlan, map: &CellMap, point: &[f64], steps: usize) -> Option<usize> {
    let mut x = point.to_vec();
    for _ in 0..steps {
        match plan.image(&x) {
            Image::Point(y) => x = y,
            Image::Sink(s) => return map.nodes.iter().position(|n| n.kind.name() == s.name()),
        }
    }
    // Within two cells of a node's attractor state (a slow spiral is still closing in).
    map.nodes.iter().position(|n| {
        n.state.as_ref().is_some_and(|s| {
            s.iter()
                .zip(&x)
                .zip(map.grid.axes())
                .all(|((a, b), ax)| (a - b).abs() < 2.0 * ax.width())
        })
    })
}

/// The share of cells (every `stride`-th) whose node is where direct iteration ends, and
/// whether every disagreeing cell borders another domain.
fn agreement(plan: &GraphPlan, map: &CellMap, steps: usize, stride: usize) -> (f64, bool) {
    let (mut same, mut total, mut only_at_border) = (0, 0, true);
    for c in (0..map.grid.len()).step_by(stride) {
        total += 1;
        let end = direct_end(plan, map, &map.grid.centre(c), steps);
        if end == Some(map.cells[c].node as usize) {
            same += 1;
        } else {
            // Within two cells of another domain (a spiral basin's arms are thin).
            let node = map.cells[c].node;
            only_at_border &= map.grid.faces(c).any(|d| {
                map.cells[d].node != node || map.grid.faces(d).any(|e| map.cells[e].node != node)
            });
        }
    }
    (same as f64 / total.max(1) as f64, only_at_border)
}

/// AC-MG-2: the damped double well.
fn double_well(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let axes = [GraphAxis::new("q", -2.0, 2.0, 200), GraphAxis::new("q_dot", -2.0, 2.0, 200)];
    let (plan, map) = graph("double-well", &[], &axes, MapKind::Time(0.5))?;
    rows.push(check("MG-2: nodes and edges", format!("{} nodes, {} edges", map.nodes.len(), map.edges.len()), "2 nodes, 1 edge", map.nodes.len() == 2 && map.edges.len() == 1));
    if map.nodes.len() == 2 {
        let (a, b) = (map.nodes[0].cells as f64, map.nodes[1].cells as f64);
        rows.push(row("MG-2: relative difference of the two domains", (a - b).abs() / (a + b), 0.0, 0.01));
    }
    // t = 100 is 200 returns of the T = 0.5 map; every 7th cell (5715 of them).
    let (share, at_border) = agreement(&plan, &map, 200, 7);
    rows.push(check("MG-2: cells agreeing with direct integration to t = 100 (every 7th)", format!("{:.2} %{}", 100.0 * share, if at_border { ", misses within 2 cells of the border" } else { ", a miss inside" }), ">= 98 %, misses at the border", share >= 0.98 && at_border));
    Ok(())
}

/// AC-MG-3: the focus inside the limit cycle.
fn ring(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let exact = std::f64::consts::PI * (1.0 - 0.5f64.sqrt());
    for n in [100, 101] {
        let axes = [GraphAxis::new("x", -2.0, 2.0, n), GraphAxis::new("y", -2.0, 2.0, n)];
        let (_, map) = graph("ring-cycle", &[], &axes, MapKind::Time(1.0))?;
        let focus = map.nodes.iter().find(|k| k.kind == NodeKind::FixedPoint);
        let cycle = map.nodes.iter().find(|k| k.kind == NodeKind::Ring);
        let w = 4.0 / n as f64;
        rows.push(check(
            format!("MG-3 n = {n}: nodes (fixed point, ring of period > 1), edges"),
            format!("{} nodes ({}), {} edges", map.nodes.len(), map.nodes.iter().map(|k| format!("{} p{}", k.kind.name(), k.cell_period)).collect::<Vec<_>>().join(", "), map.edges.len()),
            "2 nodes (fixed point, ring p > 1), 1 edge",
            map.nodes.len() == 2 && focus.is_some() && cycle.is_some_and(|c| c.cell_period > 1) && map.edges.len() == 1,
        ));
        if let Some(f) = focus {
            rows.push(row(format!("MG-3 n = {n}: the focus's domain area (pi r_u²)"), f.cells as f64 * w * w, exact, 0.05));
        }
    }
    Ok(())
}

/// The rimless wheel's nodes and boundaries at `eps` (AC-MG-4, 4b).
fn wheel(rows: &mut Vec<Comparison>, eps: f64) -> Result<(), Error> {
    let axes = [GraphAxis::new("theta_dot", 0.0, 3.5, 700)];
    let (_, map) = graph("rimless-wheel", &[("eps", eps)], &axes, MapKind::Section)?;
    let tag = if eps == 0.0 { "MG-4".to_string() } else { format!("MG-4b eps = {eps}") };
    let labels: Vec<&str> = map.nodes.iter().map(|n| n.label.as_str()).collect();
    let edges: Vec<(usize, usize)> = map.edges.iter().map(|e| (e.a, e.b)).collect();
    rows.push(check(format!("{tag}: nodes, edges"), format!("{labels:?}, {edges:?}"), "[roll, rest, escape], roll-rest, roll-escape", labels == ["roll", "rest", "escape"] && edges == [(0, 1), (0, 2)]));
    if labels != ["roll", "rest", "escape"] {
        return Ok(());
    }
    let (alpha, gamma, g) = (std::f64::consts::PI / 8.0, 0.08, 9.81);
    let s = (1.0 + eps).sqrt();
    let w = 0.005;
    let min = s * (2.0 * g * (1.0 - (alpha - gamma).cos())).sqrt();
    let lift = (g * ((3.0 + 2.0 * eps) * (gamma + alpha).cos() - 2.0 * (1.0 + eps) * (gamma - alpha).cos())).sqrt();
    let edge_rest = map.nodes[1].cells as f64 * w;
    let edge_lift = 3.5 - map.nodes[2].cells as f64 * w;
    rows.push(row(format!("{tag}: rest | roll boundary (± 1 cell)"), edge_rest, min, w / min.max(1.0)));
    rows.push(row(format!("{tag}: roll | escape boundary (± 1 cell)"), edge_lift, lift, w / lift.max(1.0)));
    let roll = &map.nodes[0];
    let star = roll.state.as_ref().map_or(f64::NAN, |x| x[0]);
    let in_cell = map.grid.cell_of(&[s * 1.0955]).is_some_and(|c| roll.attractor_cells.contains(&c));
    rows.push(row(format!("{tag}: theta_dot* of the roll node"), star, s * 1.095_46, 1e-4));
    rows.push(check(format!("{tag}: theta_dot* in an attractor cell"), in_cell.to_string(), "true", in_cell));
    let push = map.edge_between(0, 1).and_then(|e| e.min_push_back).unwrap_or(f64::NAN);
    rows.push(row(format!("{tag}: min_push(rest -> roll) (± 1 cell)"), push, min, w / min.max(1.0)));
    Ok(())
}

/// `moit basin`'s verdict (converged to the cycle) at every cell centre of a 2-D map.
fn basin_at_centres(map: &CellMap, scenario: &Scenario) -> Result<Vec<bool>, Error> {
    use crate::basin_plan::{Axis, BasinPlan, Target};
    let model = scenario.build()?;
    let names: Vec<String> = (0..model.dim()).map(|i| model.state_name(i).into_owned()).collect();
    let axis = |a: &crate::cellmap::CellAxis| {
        let i = names.iter().position(|n| *n == a.key).unwrap_or(0);
        Axis {
            target: Target::State(i, a.key.clone()),
            start: a.centre(0),
            stop: a.centre(a.n - 1),
            count: a.n,
        }
    };
    let ax = map.grid.axes();
    let plan = BasinPlan::new(scenario.clone(), axis(&ax[0]), axis(&ax[1]), crate::metrics::MetricsOptions::default())
        .map_err(|e| Error::Invalid { field: "MG-5 basin".into(), message: e.to_string() })?;
    Ok((0..plan.len()).map(|i| plan.cell(i).metrics.converged).collect())
}

/// AC-MG-5: the simplest walker's gait and fall.
fn simplest(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let axes = [GraphAxis::new("theta", 0.17, 0.23, 40), GraphAxis::new("theta_dot", -0.23, -0.17, 40)];
    let (plan, map) = graph("simplest-walker", &[], &axes, MapKind::Section)?;
    let labels: Vec<&str> = map.nodes.iter().map(|n| n.label.as_str()).collect();
    rows.push(check("MG-5: nodes", format!("{labels:?}"), "[gait, fall]", labels == ["gait", "fall"]));
    let fixed = [0.200_31, -0.199_83];
    let in_cell = map.grid.cell_of(&fixed).is_some_and(|c| map.nodes[0].attractor_cells.contains(&c));
    rows.push(check("MG-5: (0.20031, -0.19983) in an attractor cell of the gait", in_cell.to_string(), "true", in_cell));
    let (share, _) = agreement(&plan, &map, 100, 1);
    rows.push(check("MG-5: cells agreeing with direct iteration of their centres", format!("{:.2} %", 100.0 * share), ">= 97 %", share >= 0.97));
    // moit basin on the same grid: its points at the cells' centres.
    let basin = basin_at_centres(&map, plan.scenario())?;
    let same = (0..map.grid.len())
        .filter(|&c| basin[c] == (map.cells[c].node as usize == 0))
        .count();
    let share = same as f64 / map.grid.len() as f64;
    rows.push(check("MG-5: cells agreeing with moit basin at their centres (gait = converged)", format!("{:.2} %", 100.0 * share), ">= 97 %", share >= 0.97));
    Ok(())
}

/// The simplest walker's gait at `slope`, found from `start` (continuation).
fn gait_at(slope: f64, start: &[f64]) -> Result<crate::cycle::Cycle, Error> {
    let s = scenario("simplest-walker", &[("slope", slope)])?;
    let model = s.build()?;
    let spec = model.cycle_spec().ok_or_else(|| Error::Invalid {
        field: "simplest-walker".into(),
        message: "no cycle spec".into(),
    })?;
    let options = crate::metrics::MetricsOptions::default();
    crate::cycle::find_cycle(model.as_ref(), &spec, spec.mode, start, s.sim, None, &options)
        .map_err(|e| Error::Invalid { field: format!("gait at slope {slope}"), message: e.to_string() })
}

/// AC-MG-5's second half: past the first period doubling (|λ| = 1, bisected on the
/// slope along the continued gait) the gait node is a period-2 gait of cell period 2.
fn period_doubling(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let mut stable = (0.009, gait_at(0.009, &scenario("simplest-walker", &[])?.initial)?);
    let mut unstable = None;
    while unstable.is_none() && stable.0 < 0.03 {
        let next = stable.0 + 0.001;
        let c = gait_at(next, &stable.1.state)?;
        if c.max_abs_multiplier() < 1.0 {
            stable = (next, c);
        } else {
            unstable = Some(next);
        }
    }
    let Some(mut bad) = unstable else {
        rows.push(check("MG-5: a period doubling of the gait below slope 0.03", "none found".into(), "one", false));
        return Ok(());
    };
    while bad - stable.0 > 1e-6 {
        let mid = 0.5 * (stable.0 + bad);
        let c = gait_at(mid, &stable.1.state)?;
        if c.max_abs_multiplier() < 1.0 {
            stable = (mid, c);
        } else {
            bad = mid;
        }
    }
    let pd = 0.5 * (stable.0 + bad);
    rows.push(check("MG-5: first period doubling of the gait (|λ| = 1), slope", format!("{pd:.6}"), "bisected (Garcia et al. 1998: about 0.015)", (0.012..0.02).contains(&pd)));
    let past = pd + 0.0005;
    let y = &stable.1.fixed_point.y;
    let (t, td) = (y[0], y[2]);
    let axes = [GraphAxis::new("theta", t - 0.015, t + 0.015, 60), GraphAxis::new("theta_dot", td - 0.015, td + 0.015, 60)];
    let (_, map) = graph("simplest-walker", &[("slope", past)], &axes, MapKind::Section)?;
    let gait = map.nodes.iter().find(|n| n.kind.is_attractor());
    rows.push(check(
        format!("MG-5: slope {past:.5} (past it): the gait node's label and cell period"),
        gait.map_or("no gait".into(), |g| format!("{}, cell period {}", g.label, g.cell_period)),
        "period-2 gait, cell period 2",
        gait.is_some_and(|g| g.label == "period-2 gait" && g.cell_period == 2),
    ));
    Ok(())
}

/// The extent along q_dot of `node`'s domain, in cells, per q column.
fn extents(map: &CellMap, node: usize) -> Vec<usize> {
    let ax = map.grid.axes();
    (0..ax[0].n)
        .map(|i| (0..ax[1].n).filter(|&j| map.cells[map.grid.cell_at([i, j, 0])].node as usize == node).count())
        .collect()
}

/// AC-MG-6: the stance and its speed action.
fn stance(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let eps = 1.5;
    let box_of = |v: f64| [GraphAxis::new("q", -0.35, 0.35, 40), GraphAxis::new("q_dot", -v, v, 40)];
    let (_, plain) = graph("stance", &[], &box_of(1.5), MapKind::Time(1.0))?;
    // T / eps: the sped-up map is then conjugate to the plain one cell by cell (a centre
    // attracts nothing, so its cell map depends on T).
    let (_, fast) = graph("stance", &[("speed", eps)], &box_of(1.5 * eps), MapKind::Time(1.0 / eps))?;
    for (tag, map) in [("", &plain), (" under speed 1.5", &fast)] {
        let labels: Vec<&str> = map.nodes.iter().map(|n| n.label.as_str()).collect();
        rows.push(check(format!("MG-6: nodes{tag}"), format!("{labels:?}"), "[stance, fall]", labels == ["stance", "fall"]));
    }
    if plain.nodes.len() == 2 && fast.nodes.len() == 2 {
        let (a, b) = (extents(&plain, 0), extents(&fast, 0));
        let worst = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        rows.push(check("MG-6: q_dot extent per q column, plain box vs the box stretched × 1.5 (cells, ± 1 each end)", format!("worst difference {worst}"), "<= 2", worst <= 2));
    }
    Ok(())
}

/// AC-MG-6's second half: the stance joins the walker's graph, the gait and the stance
/// joined by the stop and go the journey `stance-go` performs.
fn joined(rows: &mut Vec<Comparison>) -> Result<(), Error> {
    let journey = Scenario::builtin("stance-go")?;
    let j = crate::transition::walk_stance_graph(&journey, 20.0, (0.35, 1.5, 30))?;
    let g = &j.graph;
    let labels: Vec<&str> = g.nodes.iter().map(|n| n.label.as_str()).collect();
    rows.push(check("MG-6: the walker's graph with the stance: nodes", format!("{labels:?}"), "[gait, stance, fall]", labels == ["gait", "stance", "fall"]));
    let edge = g.node("stance").and_then(|s| g.edge(0, s)).and_then(|e| e.transition.clone());
    rows.push(check(
        "MG-6: the gait -- stance edge, labelled by the transitions performed",
        edge.clone().unwrap_or_else(|| "none".into()),
        "stop (walk -> stance) / go (stance -> walk)",
        edge.as_deref() == Some("stop (walk -> stance) / go (stance -> walk)") && j.performed == ["stop", "go"],
    ));
    Ok(())
}

/// Thesis 5.2 as rows.
pub(super) fn run() -> Result<Experiment, Error> {
    let mut rows = Vec::new();
    four_basins(&mut rows)?;
    double_well(&mut rows)?;
    ring(&mut rows)?;
    wheel(&mut rows, 0.0)?;
    wheel(&mut rows, 0.5)?;
    simplest(&mut rows)?;
    period_doubling(&mut rows)?;
    stance(&mut rows)?;
    joined(&mut rows)?;
    rows.extend(super::s5_2_transitions::rows()?);
    Ok(Experiment {
        section: "5.2",
        claim: "cell mapping finds the motion primitives and the graph of their bordering basins",
        rows,
        trace: None,
    })
}
