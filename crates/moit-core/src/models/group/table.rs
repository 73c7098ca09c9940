//! The group parameters' specs: what the registry appends to each model's table.

use super::{ADJOINT, ENERGY, EnergySupport, OFFSET, OffsetKind, SPEED, TIME_SHIFT};
use crate::models::ModelInfo;
use crate::params::{ParamGroup, ParamSpec};

const SPEED_EXACT: &str = "speed action eps (thesis 4.2 eq. 4.10, 6.3.1): t -> t/eps, q' -> eps q', \
     torque u = (1 - eps^2) grad V; exact (guards see q only, resets are linear in q')";
const OFFSET_POTENTIAL: &str = "offset action b (thesis 4.2 eq. 4.7-4.9): q -> q + b, torque \
     u = grad V(q) - grad V(q - b); exact (constant mass, no guard)";
const OFFSET_GROUND: &str = "offset action b (thesis 6.3.1, fig. 6.36): every angle + b, torque \
     u = N(q) - N(q - b), the ground tilted with it: the same gait on another slope; exact";
const ENERGY_NATURAL: &str = "energy action eps (thesis 4.3 eq. 4.11): E -> eps^2 E, q -> f q, \
     q' -> eps q' (f = eps for a quadratic potential, eps^2 for gravity); a symmetry of the \
     field, no torque; exact";
const ENERGY_CONTROLLED: &str = "energy action eps (thesis 4.3 eq. 4.11): q -> eps q, q' -> eps q' \
     by the torque u = grad V(q) - eps grad V(q/eps); exact for the motion (E scales by \
     eps^2 in the quadratic part)";
const ENERGY_GAIT: &str = "energy action eps, the thesis's approximation (6.3, 6.4.1): the \
     passive gait of slope eps^2 slope, offset back onto this ground; energy about eps^2 E";
const TIME_SHIFT_DOC: &str = "time shift tau (thesis 4.1.4): t -> t + tau, the motion runs tau s \
     late; no torque; exact";
const ADJOINT_DOC: &str = "the CPG's adjoint transformation (thesis 5.1.2): 1 transforms the \
     CPG with the plant (tau -> tau/s, gains rescaled) so the entrained cycle moves with it, \
     0 transforms the plant only";

/// The model's table followed by its action parameters (what [`ModelKind::params`]
/// returns), then a walker's out-of-plane parameters; `N` is `info.params.len() +
/// info.symmetry.count() + out_of_plane::count(info)`.
pub(crate) const fn table<const N: usize>(info: &ModelInfo) -> [ParamSpec; N] {
    let mut out = [ParamSpec::new("", "", 0.0, 0.0, 0.0, ""); N];
    let mut n = 0;
    while n < info.params.len() {
        out[n] = info.params[n];
        n += 1;
    }
    let s = &info.symmetry;
    if let Some(o) = &s.offset {
        let doc = o.exactness.doc_or(match o.kind {
            OffsetKind::Potential => OFFSET_POTENTIAL,
            OffsetKind::RotateGround { .. } => OFFSET_GROUND,
        });
        out[n] = action(ParamSpec::new(OFFSET, o.unit, 0.0, o.min, o.max, doc));
        n += 1;
    }
    if let Some(e) = &s.speed {
        let doc = e.doc_or(SPEED_EXACT);
        out[n] = action(ParamSpec::new(SPEED, "1", 1.0, 0.2, s.speed_max, doc));
        n += 1;
    }
    if let Some(e) = &s.energy {
        let doc = match e {
            EnergySupport::Natural { .. } => ENERGY_NATURAL,
            EnergySupport::Controlled { .. } => ENERGY_CONTROLLED,
            EnergySupport::GaitSlope => ENERGY_GAIT,
        };
        // The walkers' passive gaits span about half to twice the reference slope.
        let (lo, hi) = match e {
            EnergySupport::GaitSlope => (0.8, 1.4),
            _ => (0.2, 3.0),
        };
        out[n] = action(ParamSpec::new(ENERGY, "1", 1.0, lo, hi, doc));
        n += 1;
    }
    if s.time_shift {
        out[n] = action(ParamSpec::new(
            TIME_SHIFT,
            "s",
            0.0,
            -10.0,
            10.0,
            TIME_SHIFT_DOC,
        ));
        n += 1;
    }
    if s.adjoint.is_some() {
        out[n] = action(ParamSpec::new(
            ADJOINT,
            "on/off",
            1.0,
            0.0,
            1.0,
            ADJOINT_DOC,
        ));
        n += 1;
    }
    if let super::super::Motion::Walk = info.motion {
        let extra = super::super::out_of_plane::OUT_OF_PLANE_PARAMS;
        let mut i = 0;
        while i < extra.len() {
            out[n] = extra[i];
            n += 1;
            i += 1;
        }
    }
    assert!(n == N, "table length is params + actions + out-of-plane");
    out
}

/// A group parameter: live, in the Action group.
const fn action(spec: ParamSpec) -> ParamSpec {
    spec.live().in_group(ParamGroup::Action)
}
