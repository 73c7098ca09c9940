//! Thesis 6.5.2 (table 6.1): the cost of transport (eq. 6.7, per unit weight and
//! distance) of the offset action, the CPG and both through one actuator. The action cost
//! grows linearly with the offset, the neural cost stays about constant.

use super::{Comparison, Experiment};
use crate::Error;
use crate::cost::TABLE_6_1;
use crate::scenario::Scenario;

/// Thesis 6.5.2, table 6.1: a row per line of the table and the two claims.
pub(super) fn run() -> Result<Experiment, Error> {
    let s = Scenario::builtin("kneed-walker-cpg")?;
    let plant = crate::models::KneedWalkerCpg::from_params(&s.params);
    let costs = crate::cost::table_6_1(&plant, s.sim);
    let mut rows = Vec::new();
    let (mut fit, mut neural) = (Vec::new(), Vec::new());
    for (t, c) in TABLE_6_1.iter().zip(&costs) {
        let quantity = format!(
            "gradient {:+.2}, offset {:.2}: action / neural / net cost",
            t.gradient, t.offset
        );
        let reference = format!("{:.3} / {:.3} / {:.3}", t.action, t.neural, t.net);
        rows.push(match c {
            Ok(c) => {
                fit.push((t.offset, c.action));
                neural.push(c.neural);
                Comparison {
                    quantity,
                    moit: format!(
                        "{:.4} / {:.4} / {:.4} (gait of slope {:.2}: step {:.4} m, period {:.4} s, |λ|max {:.3})",
                        c.action,
                        c.neural,
                        c.net,
                        t.slope() + t.offset,
                        c.step_length,
                        c.period,
                        c.max_abs_multiplier
                    ),
                    reference,
                    // The thesis's claims: the action cost is the offset (to its rounding),
                    // the neural cost of the same size everywhere.
                    agrees: (c.action - t.action).abs() <= 0.002
                        && (c.neural / t.neural).abs() < 1.6
                        && (c.neural / t.neural).abs() > 1.0 / 1.6,
                }
            }
            Err(e) => Comparison {
                quantity,
                moit: format!("no stable cycle: {e}"),
                reference,
                agrees: false,
            },
        });
    }
    rows.push(linear_fit_row(&fit));
    rows.push(neural_row(&neural));
    Ok(Experiment {
        section: "6.5.2",
        claim: "cost of transport (eq. 6.7, per unit weight and distance) of the offset action, the CPG and both through one actuator, for the gradients (the thesis's sign: negative downhill) and offsets of table 6.1: the action cost grows linearly with the offset, the neural cost stays about constant",
        rows,
        trace: None,
    })
}

/// The claim that the action cost grows linearly with the offset: least squares
/// `action = a r + c` over the rows' `(offset, action)`.
fn linear_fit_row(fit: &[(f64, f64)]) -> Comparison {
    let m = fit.len() as f64;
    let (sx, sy) = fit.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (sxx, sxy) = fit
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x * x, b + x * y));
    let slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    let intercept = (sy - slope * sx) / m;
    let residual = fit
        .iter()
        .map(|(x, y)| (y - slope * x - intercept).abs())
        .fold(0.0, f64::max);
    Comparison {
        quantity:
            "action cost against the offset: least-squares slope / intercept / largest residual"
                .into(),
        moit: format!("{slope:.4} / {intercept:.5} / {residual:.5}"),
        reference: "increases linearly with the offset (the table's: 1.014 / -0.0001 / 0.0003)"
            .into(),
        agrees: fit.len() == TABLE_6_1.len() && (slope - 1.0).abs() < 0.05 && residual < 0.002,
    }
}

/// The claim that the neural cost stays about constant over the rows.
fn neural_row(neural: &[f64]) -> Comparison {
    let (lo, hi) = neural
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
    Comparison {
        quantity: "neural cost over the rows: min / max (max / min)".into(),
        moit: format!("{lo:.4} / {hi:.4} ({:.2})", hi / lo),
        reference: "relatively constant (the table's: 0.020 / 0.029 (1.45))".into(),
        agrees: neural.len() == TABLE_6_1.len() && hi / lo < 1.5,
    }
}
