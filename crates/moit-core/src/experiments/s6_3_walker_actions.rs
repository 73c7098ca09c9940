//! Thesis 6.3 (fig. 6.34-6.36): the walker's actions. The passive walker falls on level
//! ground and uphill; the offset action `u = N(q) - N(q - b)` walks the passive gait of
//! 0.0504 rad there (rotated by `b`: the same period, step and multipliers); the speed
//! action `u = (1 - ε²) N(q)` walks it `ε` times faster with the same steps.

use super::{Comparison, Experiment, analysis_error};
use crate::Error;
use crate::analysis::{AnalysisError, FixedPoint};
use crate::integrate::Method;
use crate::models::KneedWalker;
use crate::models::walker_actions::{
    offset_walker, speed_walker, walk_until_it_ends, walker_fixed_point,
};
use crate::sim::SimOptions;

/// The slope of the passive gait the actions transform.
const GAIT_SLOPE: f64 = 0.0504;

/// Thesis 6.3, its analysis errors named after the section.
pub(super) fn run() -> Result<Experiment, Error> {
    walker_actions().map_err(analysis_error("6.3"))
}

/// Thesis 6.3 (fig. 6.34-6.36): the passive walker falls on level ground and uphill; the
/// offset action `u = N(q) - N(q - b)` walks the passive gait of 0.0504 rad there
/// (rotated by `b`: the same period, step and multipliers); the speed action
/// `u = (1 - ε²) N(q)` walks it `ε` times faster with the same steps.
fn walker_actions() -> Result<Experiment, AnalysisError> {
    let sim = SimOptions {
        t_max: 20.0,
        ..SimOptions::with_method(Method::dop853(1e-11))
    };
    let w = KneedWalker::default();
    let fp = walker_fixed_point(w, GAIT_SLOPE, &KneedWalker::PASSIVE_FIXED_POINT, sim)?;
    let mut rows = Vec::new();
    for slope in [0.0, -0.02] {
        let w = KneedWalker { slope, ..w };
        let (outcome, steps) = walk_until_it_ends(&w, fp.y[0], fp.y[3], fp.y[4], sim)?;
        rows.push(Comparison {
            quantity: format!(
                "passive walker on {slope} rad from the 0.0504 rad gait's post-strike rates"
            ),
            moit: format!("{outcome} after {steps} steps"),
            reference: "cannot walk there: falls (6.3)".into(),
            agrees: outcome.code() == "fall",
        });
    }
    rows.extend(offset_rows(w, &fp, sim)?);
    rows.extend(speed_rows(w, &fp, sim)?);
    Ok(Experiment {
        section: "6.3",
        claim: "the offset action walks the passive gait up slopes and on level ground, where \
                the passive walker falls; the speed action changes the walking speed and keeps \
                the gait's shape",
        rows,
        trace: None,
    })
}

/// The step length of a walker's fixed point (its `x_foot` after the step).
fn step(fp: &FixedPoint) -> f64 {
    fp.x[6]
}

/// Whether the transformed gait `c` is the passive one `fp`: period, step and multipliers
/// (the offset rotates it rigidly; the speed action rescales time, which leaves the step
/// map's multipliers alone).
fn same(c: &FixedPoint, fp: &FixedPoint, period: f64, length: f64) -> bool {
    c.is_stable()
        && (c.period - period).abs() < 1e-7
        && (step(c) - length).abs() < 1e-7
        && (c.max_abs_multiplier() - fp.max_abs_multiplier()).abs() < 1e-4
}

/// A transformed gait's row: `moit` from its fixed point, agreeing when it is the
/// passive gait `fp` (period `period`); one Newton cannot find disagrees, and the section
/// goes on.
fn transformed(
    quantity: String,
    reference: String,
    fp: &FixedPoint,
    found: Result<FixedPoint, AnalysisError>,
    period: f64,
    moit: &dyn Fn(&FixedPoint) -> String,
) -> Comparison {
    match found {
        Ok(c) => Comparison {
            quantity,
            moit: moit(&c),
            reference,
            agrees: same(&c, fp, period, step(fp)),
        },
        Err(e) => Comparison {
            quantity,
            moit: format!("no cycle: {e}"),
            reference,
            agrees: false,
        },
    }
}

/// The offset action on level ground and two uphill slopes (fig. 6.34, 6.36).
fn offset_rows(
    w: KneedWalker,
    fp: &FixedPoint,
    sim: SimOptions,
) -> Result<Vec<Comparison>, AnalysisError> {
    let mut rows = Vec::new();
    for ground in [0.0, -0.05, -0.1] {
        let b = GAIT_SLOPE - ground;
        let sys = offset_walker(w, GAIT_SLOPE, ground)?;
        let mut guess = fp.y.clone();
        for q in &mut guess[..3] {
            *q += b;
        }
        let quantity = format!("offset b = {b:.4} on {ground} rad: period / step / |λ|max");
        let reference = format!(
            "walks the passive gait: {:.6} s / {:.6} m / {:.4} (fig. 6.34, 6.36)",
            fp.period,
            step(fp),
            fp.max_abs_multiplier()
        );
        rows.push(transformed(
            quantity,
            reference,
            fp,
            walker_fixed_point(&sys, ground, &guess, sim),
            fp.period,
            &|c| {
                format!(
                    "{:.6} s / {:.6} m / {:.4}",
                    c.period,
                    step(c),
                    c.max_abs_multiplier()
                )
            },
        ));
    }
    Ok(rows)
}

/// The speed action slower and faster (fig. 6.35).
fn speed_rows(
    w: KneedWalker,
    fp: &FixedPoint,
    sim: SimOptions,
) -> Result<Vec<Comparison>, AnalysisError> {
    let mut rows = Vec::new();
    for eps in [0.8, 1.2] {
        let sys = speed_walker(w, eps)?;
        let mut guess = fp.y.clone();
        for v in &mut guess[3..] {
            *v *= eps;
        }
        let quantity = format!("speed action eps = {eps}: period / step / speed");
        let reference = format!(
            "the passive gait eps times faster: {:.6} s / {:.6} m / {:.4} m/s (fig. 6.35)",
            fp.period / eps,
            step(fp),
            eps * step(fp) / fp.period
        );
        rows.push(transformed(
            quantity,
            reference,
            fp,
            walker_fixed_point(&sys, GAIT_SLOPE, &guess, sim),
            fp.period / eps,
            &|c| {
                format!(
                    "{:.6} s / {:.6} m / {:.4} m/s",
                    c.period,
                    step(c),
                    step(c) / c.period
                )
            },
        ));
    }
    Ok(rows)
}
