//! Thesis 8.2.2, turning (figs. 8.9, 8.10, l.2386-2404): "a turning means rotating the
//! sagittal plane ... by actuating the hip joint of the supporting leg" and "the dynamic
//! equations of 2D walker remain the same"; the centrifugal force "is compensated by the
//! friction of the foot" (../shared/SPEC-CH5-7-8.md §3.2, AC-TU-1..3). The world map is
//! [`crate::world`]'s.

use super::{Comparison, row};
use crate::Error;
use crate::models::out_of_plane::{MU, TURN_RATE};
use crate::scenario::Scenario;
use crate::sim::{Event, EventLog, Observer, StepView};
use crate::world::{WorldTracker, walk_circle};

/// Every accepted step's state and every event's time, as bits.
#[derive(Default)]
struct Bits(Vec<u64>);

impl Observer for Bits {
    fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        self.0.push(step.t1().to_bits());
        self.0.extend(x.iter().map(|v| v.to_bits()));
    }
    fn on_event(&mut self, e: &Event<'_>) {
        self.0.push(e.t.to_bits());
        self.0.extend(e.x_after.iter().map(|v| v.to_bits()));
    }
    fn uses_dense_output(&self) -> bool {
        false
    }
}

/// The bits of a 10 s run of `name` at `turn_rate`.
fn run_bits(name: &str, turn_rate: f64) -> Result<Vec<u64>, Error> {
    let mut s = Scenario::builtin(name)?;
    s.params.set(TURN_RATE, turn_rate)?;
    let mut sim = s.simulation()?;
    let mut bits = Bits::default();
    sim.run_until(10.0, &mut bits);
    Ok(bits.0)
}

/// AC-TU-1: the same bits for any turn rate.
fn bit_identical() -> Result<Vec<Comparison>, Error> {
    let mut rows = Vec::new();
    for name in ["kneed-walker", "kneed-walker-cpg"] {
        let base = run_bits(name, 0.0)?;
        let mut differ = 0;
        for omega in [0.8, -2.5] {
            let other = run_bits(name, omega)?;
            differ += base.len().abs_diff(other.len());
            differ += base.iter().zip(&other).filter(|(a, b)| a != b).count();
        }
        rows.push(Comparison {
            quantity: format!(
                "AC-TU-1: {name}, 10 s at turn_rate 0.8 and -2.5 against 0: words differing"
            ),
            moit: format!("{differ} of {}", 2 * base.len()),
            reference: "bit-identical (the 2-D dynamics do not see the turn)".into(),
            agrees: differ == 0,
        });
    }
    Ok(rows)
}

/// AC-TU-2: the prints of the kneed walker's cycle on the closed-form circles.
fn circles() -> Result<Vec<Comparison>, Error> {
    let walker = Scenario::builtin("kneed-walker")?;
    let mut rows = Vec::new();
    for omega in [0.3, -1.0] {
        let c = walk_circle(&walker, omega, 12)?;
        let tag = format!(
            "AC-TU-2: turn_rate {omega}, s = {:.6} m, T = {:.6} s",
            c.step, c.period
        );
        rows.push(row(
            format!("{tag}: radius of the centreline prints (m), s / (2 sin(omega T/2))"),
            c.radius_measured,
            c.radius,
            1e-9,
        ));
        rows.push(Comparison {
            quantity: format!("{tag}: 13 prints' largest distance off that circle (m)"),
            moit: format!("{:.1e}", c.spread),
            reference: "< 1e-9".into(),
            agrees: c.spread < 1e-9,
        });
        rows.push(Comparison {
            quantity: format!("{tag}: heading after n steps against n omega T (rad)"),
            moit: format!("{:.1e}", c.heading_error),
            reference: "< 1e-9".into(),
            agrees: c.heading_error < 1e-9,
        });
        let ((i0, i1), (o0, o1)) = c.side_measured;
        let (ri, ro) = c.side_radii;
        let off = (i0 - ri)
            .abs()
            .max((i1 - ri).abs())
            .max((o0 - ro).abs())
            .max((o1 - ro).abs());
        rows.push(Comparison {
            quantity: format!(
                "{tag}: side prints (w = 0.1) on sqrt(R^2 + w^2 -+ 2 R w cos(omega T/2)): \
                 inner {ri:.6}, outer {ro:.6} m; largest miss (m)"
            ),
            moit: format!("{off:.1e}"),
            reference: "< 1e-9".into(),
            agrees: off < 1e-9,
        });
    }
    Ok(rows)
}

/// AC-TU-3: the friction a turn needs, and the warning.
fn friction() -> Result<Vec<Comparison>, Error> {
    let s = Scenario::builtin("kneed-walker")?;
    let model = s.build()?;
    let mut sim = s.simulation()?;
    let (mode, x0) = (sim.mode(), sim.state().to_vec());
    let mut log = EventLog::default();
    sim.run_until(20.0, &mut log);
    // One run serves every turn rate: the 2-D run does not depend on it (AC-TU-1).
    let tracker = |omega: f64, mu: f64| -> Result<WorldTracker, Error> {
        let mut p = s.params.clone();
        p.set(TURN_RATE, omega)?;
        p.set(MU, mu)?;
        let mut t = WorldTracker::new(&*model, &p, 0.0, mode, &x0);
        for e in &log.events {
            t.on_event(&*model, e);
        }
        Ok(t)
    };
    let base = tracker(1.0, 0.8)?;
    let v = base.mean_speed().unwrap_or(f64::NAN);
    let g = s.params.try_get("g")?;
    let needs: Vec<String> = [0.5, 1.0, 2.0, 3.0]
        .iter()
        .map(|&w| {
            let need = tracker(w, 0.8).ok().and_then(|t| t.needed_friction());
            format!("{w}: {:.4}", need.unwrap_or(f64::NAN))
        })
        .collect();
    let mu = 0.03;
    let limit = mu * g / v;
    let below = tracker(0.99 * limit, mu)?.friction_warning();
    let above = tracker(1.01 * limit, mu)?.friction_warning();
    let names = above
        .as_deref()
        .is_some_and(|w| w.contains("turn_rate") && w.contains(&format!("{limit:.4}")));
    Ok(vec![
        row(
            format!("AC-TU-3: needed friction at turn_rate 1, v = {v:.6} m/s: v omega / g"),
            base.needed_friction().unwrap_or(f64::NAN),
            v / g,
            1e-12,
        ),
        Comparison {
            quantity: format!(
                "AC-TU-3: needed friction per turn rate (rad/s: mu), kneed walker; mu = 0.8 \
                 allows |turn_rate| <= {:.2} rad/s",
                0.8 * g / v
            ),
            moit: needs.join(", "),
            reference: "report (the thesis gives no numbers)".into(),
            agrees: true,
        },
        Comparison {
            quantity: format!(
                "AC-TU-3: mu = {mu}: warned at 1.01 and not at 0.99 of mu g / v = {limit:.4} \
                 rad/s, naming turn_rate and that bound"
            ),
            moit: format!("below: {}, above: {}", below.is_some(), above.is_some()),
            reference: "below: false, above: true".into(),
            agrees: below.is_none() && names,
        },
    ])
}

/// The rows of AC-TU-1..3 (the coordinator joins them with the sway's).
pub(super) fn rows() -> Result<Vec<Comparison>, Error> {
    let mut rows = bit_identical()?;
    rows.extend(circles()?);
    rows.extend(friction()?);
    Ok(rows)
}
