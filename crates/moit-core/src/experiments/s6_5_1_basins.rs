//! Thesis 6.5.1 (fig. 6.46): the basin against the initial angular velocity. The passive
//! walker is stable on 0.06 rad and much less so on 0.03; the CPG enlarges the basin, and
//! the offset action of 0.03 rad (the entrained gait of 0.06 rad rotated onto 0.03)
//! enlarges it further.

use super::basin::{basin_options, velocity_basin, velocity_basin_of};
use super::{Comparison, Experiment};
use crate::Error;
use crate::metrics::scenario_cycle;
use crate::scenario::Scenario;

/// A basin of fig. 6.46: the cycle's post-strike `q1_dot` and the factors on it that
/// converge ([`velocity_basin_of`]).
struct Basin {
    q1_dot: f64,
    range: Option<(f64, f64, usize)>,
}

impl Basin {
    /// Width in factors of `q1_dot` (0 without a basin).
    fn width(&self) -> f64 {
        self.range.map_or(0.0, |(a, z, _)| z - a)
    }
    /// The basin as a table cell, its factors out of `n` and the rates they span.
    fn text(&self, n: usize) -> String {
        match self.range {
            Some((a, z, count)) => format!(
                "k in [{a:.2}, {z:.2}] ({count} of {n}): q1_dot from {:.3} to {:.3} rad/s, width {:.2} (x q1_dot* = {:.3} rad/s)",
                a * self.q1_dot,
                z * self.q1_dot,
                z - a,
                (z - a) * self.q1_dot.abs()
            ),
            None => "no stable gait".into(),
        }
    }
}

/// The grid of fig. 6.46's factors: 21 in [0.5, 1.5].
const BASIN_GRID: (f64, f64, usize) = (0.5, 1.5, 21);

/// The built-in scenario `name` on the slope `slope`.
fn with_slope(name: &str, slope: f64) -> Result<Scenario, Error> {
    let mut s = Scenario::builtin(name)?;
    s.set(&format!("slope={slope}"))?;
    Ok(s)
}

/// The basin of fig. 6.46 of the built-in scenario `name` on the slope `slope`.
fn scenario_basin(name: &str, slope: f64) -> Result<Basin, Error> {
    let s = with_slope(name, slope)?;
    let (lo, hi, n) = BASIN_GRID;
    let q1_dot = scenario_cycle(&s, &basin_options())
        .ok()
        .filter(|c| c.is_stable())
        .map_or(f64::NAN, |c| c.state[3]);
    Ok(Basin {
        q1_dot,
        range: velocity_basin(&s, lo, hi, n),
    })
}

/// Thesis 6.5.1, fig. 6.46: the four panels and the CPG on 0.06 rad.
pub(super) fn run() -> Result<Experiment, Error> {
    let (lo, hi, n) = BASIN_GRID;
    let p06 = scenario_basin("kneed-walker", 0.06)?;
    let p03 = scenario_basin("kneed-walker", 0.03)?;
    let c03 = scenario_basin("kneed-walker-cpg", 0.03)?;
    let c06 = scenario_basin("kneed-walker-cpg", 0.06)?;
    // (d): the entrained walker on 0.03 rad with the offset 0.03, i.e. the entrained gait
    // of 0.06 rad rotated onto the 0.03 rad ground ("the step size is adjusted to
    // compensate for the change in slope angle").
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let plant = crate::models::KneedWalkerCpg::from_params(&s.params);
    let spec =
        crate::metrics::cycle_spec(s.model).ok_or_else(|| crate::metrics::no_cycle(s.model))?;
    let d03 = match crate::models::walker_actions::offset_entrained_gait(&plant, 0.03, 0.03, s.sim)
    {
        Ok((sys, fp)) => Basin {
            q1_dot: fp.x[3],
            range: velocity_basin_of(&sys, &spec, &fp.x, &fp.y, s.sim, lo, hi, n),
        },
        Err(_) => Basin {
            q1_dot: f64::NAN,
            range: None,
        },
    };
    let count = |b: &Basin| b.range.map_or(0, |r| r.2);
    let rows = vec![
        Comparison {
            quantity: "(a) passive, slope 0.06".into(),
            moit: p06.text(n),
            reference: "stable".into(),
            agrees: count(&p06) > 0,
        },
        Comparison {
            quantity: "(b) passive, slope 0.03".into(),
            moit: p03.text(n),
            reference: "considerably less stable".into(),
            agrees: count(&p03) < count(&p06),
        },
        Comparison {
            quantity: "(c) CPG, slope 0.03".into(),
            moit: c03.text(n),
            reference: "greatly improved".into(),
            agrees: count(&c03) > count(&p03),
        },
        Comparison {
            quantity:
                "(d) CPG + offset 0.03, slope 0.03 (the entrained gait of 0.06 rotated onto 0.03)"
                    .into(),
            moit: d03.text(n),
            reference: "improved further".into(),
            agrees: d03.width() > c03.width()
                && (d03.width() * d03.q1_dot.abs()) > (c03.width() * c03.q1_dot.abs()),
        },
        Comparison {
            quantity: "CPG, slope 0.06 (not a thesis panel)".into(),
            moit: c06.text(n),
            reference: "larger than passive (a)".into(),
            agrees: count(&c06) > count(&p06),
        },
    ];
    Ok(Experiment {
        section: "6.5.1",
        claim: "the basin against the initial angular velocity: passive stable on 0.06, much less on 0.03; the CPG enlarges it; the offset 0.03 enlarges it further",
        rows,
        trace: None,
    })
}
