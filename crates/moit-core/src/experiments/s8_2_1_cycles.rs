//! Thesis 8.2.1, figs. 8.3, 8.4 (AC-CS-1): "the three models are all capable of passive
//! walking and show limit cycles of similar shapes" (l.2317). The kneed walker (0.0504
//! rad), the compass gait (Goswami et al., 3°) and the arc-foot walker (R = 0.3 l, 3°;
//! the spec's choice): each one-step cycle's stance leg `(q1, q̇1)` over one step,
//! normalised to the unit square, and the Hausdorff distances between them ("similar" is
//! not quantified by the thesis: reported).

use super::Comparison;
use crate::Error;
use crate::models::out_of_plane::{LimitCycle, cycle_options, find_limit_cycle};
use crate::models::{Model, ModelKind};
use crate::params::Params;
use crate::scenario::Scenario;
use crate::sim::{RowKind, Simulation, Trace};

/// The three walkers: (label, kind, parameters).
fn walkers() -> Result<Vec<(&'static str, ModelKind, Params)>, Error> {
    let mut arc = ModelKind::ArcFootWalker.default_params();
    arc.set("R", 0.3)?;
    arc.set("slope", 3f64.to_radians())?;
    Ok(vec![
        (
            "kneed walker",
            ModelKind::KneedWalker,
            Scenario::builtin("kneed-walker")?.params,
        ),
        (
            "compass gait",
            ModelKind::CompassGait,
            Scenario::builtin("compass-gait")?.params,
        ),
        ("arc foot R = 0.3 l", ModelKind::ArcFootWalker, arc),
    ])
}

/// One cycle's `(q1, q̇1)` over a period, sampled every `dt`, and the cycle.
fn stance_loop(
    kind: ModelKind,
    p: &Params,
    dt: f64,
) -> Result<(Vec<(f64, f64)>, LimitCycle), Error> {
    let m: Box<dyn Model> = kind.build(p)?;
    let (mode, x) = kind.default_initial(p);
    let c = find_limit_cycle(m.as_ref(), mode, &x, "cycle")?;
    let dof = m.dof().unwrap_or(1);
    let mut sim = Simulation::new(m.as_ref(), c.mode, &c.state, cycle_options())?;
    let mut trace = Trace::sampled(&sim, dt);
    sim.run_until(c.period, &mut trace);
    // The samples only: a jump's two rows would draw the strike as a chord.
    let pts = trace
        .rows
        .iter()
        .filter(|r| matches!(r.kind, RowKind::Sample | RowKind::Start))
        .map(|r| (r.x[0], r.x[dof]))
        .collect();
    Ok((pts, c))
}

/// Each coordinate to `[0, 1]` over the loop.
fn normalised(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let span = |f: fn(&(f64, f64)) -> f64| {
        let lo = pts.iter().map(f).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        (lo, (hi - lo).max(1e-300))
    };
    let ((x0, dx), (y0, dy)) = (span(|p| p.0), span(|p| p.1));
    pts.iter()
        .map(|p| ((p.0 - x0) / dx, (p.1 - y0) / dy))
        .collect()
}

/// The symmetric Hausdorff distance between two point sets.
pub fn hausdorff(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    let one_way = |a: &[(f64, f64)], b: &[(f64, f64)]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| (p.0 - q.0).hypot(p.1 - q.1))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

/// A walker's label, its normalised `(q1, q̇1)` loop and its cycle.
pub type NormalisedCycle = (&'static str, Vec<(f64, f64)>, LimitCycle);

/// The three normalised loops, labelled.
pub fn normalised_cycles() -> Result<Vec<NormalisedCycle>, Error> {
    walkers()?
        .into_iter()
        .map(|(name, kind, p)| {
            let (pts, c) = stance_loop(kind, &p, 0.004)?;
            Ok((name, normalised(&pts), c))
        })
        .collect()
}

/// The normalised loops as CSV files `(file stem, q1_n,q1_dot_n text)`, one per walker,
/// for `moit plot a.csv b.csv c.csv --x q1_n --y q1_dot_n` (docs/img/8-2-1-cycles.png).
pub fn normalised_cycles_csv() -> Result<Vec<(String, String)>, Error> {
    Ok(normalised_cycles()?
        .iter()
        .map(|(name, pts, _)| {
            let stem = name.split(' ').take(2).collect::<Vec<_>>().join("-");
            let mut out = String::from("q1_n,q1_dot_n\n");
            for (x, y) in pts {
                out += &format!("{x:.6},{y:.6}\n");
            }
            (stem, out)
        })
        .collect())
}

/// The AC-CS-1 rows.
pub(super) fn rows() -> Result<Vec<Comparison>, Error> {
    let loops = normalised_cycles()?;
    let mut rows = Vec::new();
    for (name, _, c) in &loops {
        let max = c
            .multipliers
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max);
        rows.push(Comparison {
            quantity: format!("AC-CS-1: {name}: one-step cycle, |λ|max; period"),
            moit: format!("{max:.4}; {:.4} s ({} step)", c.period, c.steps),
            reference: "a stable passive cycle (figs. 8.3, 8.4)".into(),
            agrees: max < 1.0 && c.steps == 1,
        });
    }
    let mut cells = Vec::new();
    for i in 0..loops.len() {
        for j in i + 1..loops.len() {
            cells.push(format!(
                "{} / {}: {:.3}",
                loops[i].0,
                loops[j].0,
                hausdorff(&loops[i].1, &loops[j].1)
            ));
        }
    }
    rows.push(Comparison {
        quantity: "AC-CS-1: Hausdorff distance of the (q1, q̇1) loops normalised to the unit square"
            .into(),
        moit: cells.join("; "),
        reference: "\"limit cycles of similar shapes\" (l.2317): not quantified, reported".into(),
        agrees: true,
    });
    Ok(rows)
}
