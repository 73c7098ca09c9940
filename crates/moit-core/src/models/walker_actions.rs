//! Group actions on the kneed walker (thesis 6.3, 6.4.1): offset (walking on another
//! slope), speed (time scaling), and the thesis's approximation of energy scaling.
//!
//! ```text
//!   walker:  M(q) q̈ + C(q, q̇) q̇ + N(q) = u,   q = [q1, q2, q3] angles from the vertical
//!
//!   offset b (all three angles):   u = N(q) - N(q - b)          (moit's Action::offset)
//!     thesis 6.3.1 prints u1 = N(q) - N(q + ε) with ε "the slope angle change": the same
//!     torque with ε = -b. moit's b is the rotation of the gait, b = γ_gait - γ_ground:
//!     a gait found on slope γ_gait is walked on the ground slope γ_ground = γ_gait - b.
//!   speed ε:                        u = (1 - ε²) N(q)             q̇ ↦ ε q̇, t ↦ t/ε
//! ```
//!
//! **Why the offset is exact on this walker.** `M` and `C` depend only on the differences
//! `q_i - q_j`, so they are invariant under a uniform offset of the three angles, and with
//! `u` above the controlled flow in `r = q - b` is the passive flow. A uniform offset is a
//! rigid rotation of the walker about its stance foot; the guards (the swing foot's height
//! above the ground line through the stance foot, the hip's height, the knee angle
//! `q2 - q3`) and the strike maps (functions of `q1 - q2`, and the leg swap
//! `q⁺ = [q2, q1, q1]`) are equivariant under it once the ground is rotated with it. So
//! the controlled walker on slope `γ_ground` *is* the passive walker on slope
//! `γ_ground + b`, seen in a rotated frame: its cycle is the passive cycle with every
//! angle shifted by `b`, with the same period, step length and multipliers
//! (tests/thesis_6_3_walker_actions.rs checks this to Newton's tolerance). Offsetting
//! `q1` alone would not be exact: the heel-strike geometry (`q1 + q2 = -2γ`) is not
//! equivariant under it. Only where the slope changes under the walker (terrain,
//! [`crate::terrain`]) is the offset an approximation: the state at a transition lies on
//! the old slope's cycle, off the new one, and the passive basin must absorb the change.
//!
//! **Actuation.** `u = [u1, u2, u3]` are generalised forces on the absolute angles
//! `q1` (stance leg), `q2` (swing thigh), `q3` (swing shank). Joint torques `τ_a` (ankle,
//! ground on stance leg), `τ_h` (hip, stance leg on thigh) and `τ_k` (knee, thigh on
//! shank) give `u = [τ_a + τ_h, -τ_h + τ_k, -τ_k]`, hence ([`joint_torques`])
//!
//! ```text
//!   τ_a = u1 + u2 + u3 (the total moment about the stance foot),  τ_h = -(u2 + u3),  τ_k = -u3
//! ```
//!
//! The offset torque has `τ_a = Σ_k N_k(q) - N_k(q - b) ≠ 0`: as thesis 6.3 notes, moving
//! `q1` needs an ankle torque at the stance foot, which this point-foot model provides
//! without a foot (no friction or centre-of-pressure limit is modelled; the peak ankle
//! torque along a cycle is what a real foot would have to supply). The speed action needs
//! `τ_a = (1 - ε²) Σ N_k`, an ankle torque too.
//!
//! **Energy scaling** (thesis 6.3, 6.3.1, 6.4.1) is not a symmetry of the walker: gravity
//! is linear (`f(ε) = ε²` posture scaling) but the strike geometry and the pendulum
//! lengths are fixed. The thesis approximates it by a *combined method*: take the passive
//! gait of another slope (a steeper slope gives a faster, longer, more energetic gait)
//! and offset it back onto the ground ([`energy_scaling`]). The result has the gait
//! energy asked for (the kinetic energy just after heel strike scaled by `ε²`), but its
//! shape is the other slope's gait, not the reference gait with `q̇ ↦ ε q̇`.
//!
//! **The entrained walker under the offset** (thesis 6.5.1 fig. 6.46(d), 6.5.2 table 6.1).
//! The CPG's input (the hip angle `q1 - q2`) and its output (a hip torque, `D = [1, -1, 0]`)
//! are invariant under a uniform offset too, so `Symmetric<KneedWalkerCpg>` on ground `γ`
//! with offset `b` is the entrained walker of slope `γ + b` in a rotated frame
//! ([`offset_entrained_gait`]). Its gait is found on slope `γ + b` by continuation
//! ([`entrained_gait`]: the slope walked from a stored gait in small steps, each Newton
//! solve started from the last fixed point, so that every solve starts near its answer
//! whatever the slope; the model's default start only interpolates the stored gaits of 0
//! and 0.0504 rad), then rotated by `b` and polished by Newton on the offset system
//! itself. (The start must be the gait's angles *plus* `b`: rotated the other way, by
//! `-b`, it is `2b` off the cycle, and for `b = 0.08` the walker falls.)

use crate::Error;
use crate::analysis::{AnalysisError, FixedPoint, NewtonOptions, PoincareMap, Section};
use crate::hybrid::{HybridSystem, Mode};
use crate::models::KneedWalker;
use crate::models::walker_cpg::{KneedWalkerCpg, STEP_MAP_FREE};
use crate::sim::{EventLog, Outcome, SimOptions, Simulation};
use crate::symmetry::{Action, Symmetric};

/// The uniform offset `b = γ_gait - γ_ground` of the three angles that carries the gait of
/// slope `gait_slope` onto the ground slope `ground_slope`.
pub fn slope_offset(gait_slope: f64, ground_slope: f64) -> Action {
    let b = gait_slope - ground_slope;
    Action::offset(&[b, b, b])
}

/// The walker on `ground_slope` under the offset that gives it the passive gait of
/// `gait_slope` (see the module docs: exact).
pub fn offset_walker(
    walker: KneedWalker,
    gait_slope: f64,
    ground_slope: f64,
) -> Result<Symmetric<KneedWalker>, Error> {
    Symmetric::new(
        KneedWalker {
            slope: ground_slope,
            ..walker
        },
        slope_offset(gait_slope, ground_slope),
    )
}

/// The walker under the speed action `u = (1 - ε²) N(q)` (exact: the cycle is the
/// passive one with velocities ×`eps` and period /`eps`).
pub fn speed_walker(walker: KneedWalker, eps: f64) -> Result<Symmetric<KneedWalker>, Error> {
    Symmetric::new(walker, Action::time_scaling(3, eps))
}

/// Joint torques `[ankle, hip, knee]` from the generalised forces `u = [u1, u2, u3]` on
/// the absolute angles: `τ_a = u1 + u2 + u3`, `τ_h = -(u2 + u3)`, `τ_k = -u3`.
pub fn joint_torques(u: &[f64]) -> [f64; 3] {
    [u[0] + u[1] + u[2], -(u[1] + u[2]), -u[2]]
}

/// The post-heel-strike state `[q1, q2, q3, q̇1, q̇2, q̇3, x_foot, step_time]` of a walker on
/// `slope` with stance angle `q1`, stance rate `q1_dot` and swing rate `swing_dot` (the
/// swing leg on the slope: `q2 = q3 = -2 slope - q1`).
pub fn post_strike_state(slope: f64, q1: f64, q1_dot: f64, swing_dot: f64) -> [f64; 8] {
    let q2 = -2.0 * slope - q1;
    [q1, q2, q2, q1_dot, swing_dot, swing_dot, 0.0, 0.0]
}

/// Walk `walker` (on its own slope) from the post-strike state with stance angle `q1`,
/// stance rate `q1_dot` and swing rate `swing_dot` until the run ends (a fall, or
/// `options.t_max`): the outcome and the heel strikes before it. How thesis 6.3 shows the
/// passive walker cannot walk level ground or uphill from the downhill gait's rates.
pub fn walk_until_it_ends(
    walker: &KneedWalker,
    q1: f64,
    q1_dot: f64,
    swing_dot: f64,
    options: SimOptions,
) -> Result<(Outcome, usize), Error> {
    let x0 = post_strike_state(walker.slope, q1, q1_dot, swing_dot);
    let mut sim = Simulation::new(walker, KneedWalker::KNEE_FREE, &x0, options)?;
    let mut log = EventLog::default();
    let outcome = sim.run(&mut log);
    let strikes = log
        .events
        .iter()
        .filter(|e| KneedWalker::is_heel_strike(e.mode_before, e.guard))
        .count();
    Ok((outcome, strikes))
}

/// The fixed point of the step map (just after heel strike, on the six angles and rates)
/// of any system with the kneed walker's modes, state layout and heel-strike guard
/// (the walker, or the walker under an action), on ground `slope`, from `guess`
/// `[q1, q2, q3, q̇1, q̇2, q̇3]` (only `q1`, `q̇1`, `q̇2` are read; the swing leg is placed on
/// the slope).
pub fn walker_fixed_point<S: HybridSystem>(
    system: S,
    slope: f64,
    guess: &[f64],
    options: SimOptions,
) -> Result<FixedPoint, AnalysisError> {
    let mut base = post_strike_state(slope, guess[0], guess[3], guess[4]).to_vec();
    base.resize(system.dim(), 0.0);
    let map = PoincareMap::new(
        system,
        Section::Event {
            mode: KneedWalker::KNEE_LOCKED,
            guard: KneedWalker::HEEL_STRIKE,
        },
        KneedWalker::KNEE_FREE,
        &base,
        &[0, 1, 2, 3, 4, 5],
        options,
    )?;
    map.fixed_point(&base[..6], &NewtonOptions::default())
}

/// Kinetic energy `½ q̇ᵀ M q̇` of a walker state (J) in `mode`.
pub fn kinetic_energy(walker: &KneedWalker, mode: Mode, x: &[f64]) -> f64 {
    let (q, qd) = if KneedWalker::is_knee_locked(mode) {
        ([x[0], x[1], x[1]], [x[3], x[4], x[4]])
    } else {
        ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
    };
    let v = nalgebra::Vector3::from(qd);
    0.5 * v.dot(&(walker.mass_matrix_in(mode, &q) * v))
}

/// The thesis's approximate energy scaling of a gait (6.3.1, 6.4.1): a slope and an offset.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyScaled {
    /// The slope whose passive gait has the scaled energy (rad).
    pub gait_slope: f64,
    /// The offset `b = gait_slope - ground_slope` that puts it on the ground (rad).
    pub offset: f64,
    /// The passive gait on `gait_slope` (angles as on that slope; add `offset` to the
    /// angles for the gait on the ground).
    pub gait: FixedPoint,
    /// Its kinetic energy just after heel strike (J).
    pub kinetic_energy: f64,
}

/// Approximate energy scaling `E ↦ ε² E` of the passive gait of `reference_slope`, walked
/// on `ground_slope`: find (secant on the slope, Newton for each gait) the slope whose
/// passive gait has `ε²` times the reference gait's kinetic energy just after heel
/// strike, and the offset that carries it onto the ground. `reference` is the reference
/// gait's fixed point. Fails when no stable gait has that energy (the passive gaits exist
/// for slopes of about 0.032 to 0.106 rad with the default walker).
pub fn energy_scaling(
    walker: KneedWalker,
    reference_slope: f64,
    reference: &FixedPoint,
    ground_slope: f64,
    eps: f64,
    options: SimOptions,
) -> Result<EnergyScaled, AnalysisError> {
    if !(eps.is_finite() && eps > 0.0) {
        return Err(Error::OutOfRange {
            field: "energy scaling eps".into(),
            value: eps,
            range: "(0, inf)".into(),
        }
        .into());
    }
    let at = |slope: f64| KneedWalker { slope, ..walker };
    let w0 = at(reference_slope);
    let target = eps * eps * kinetic_energy(&w0, KneedWalker::KNEE_FREE, &reference.y);
    let mut guess = reference.y.clone();
    let mut gait_at = |slope: f64| -> Result<(FixedPoint, f64), AnalysisError> {
        let w = at(slope);
        let fp = walker_fixed_point(w, slope, &guess, options)?;
        guess.clone_from(&fp.y);
        let ke = kinetic_energy(&w, KneedWalker::KNEE_FREE, &fp.y);
        Ok((fp, ke))
    };
    // Continuation in the slope (steps of at most 0.004 rad, each gait from the last)
    // until the target is bracketed, then secant steps inside the bracket.
    let (mut s0, mut k0) = (reference_slope, target / (eps * eps));
    let dir = if target > k0 { 1.0 } else { -1.0 };
    let (mut s1, mut fp1, mut k1) = (s0, reference.clone(), k0);
    let mut bracketed = (k1 - target) * dir >= 0.0;
    for _ in 0..60 {
        if bracketed {
            break;
        }
        (s0, k0) = (s1, k1);
        s1 += 0.004 * dir;
        (fp1, k1) = gait_at(s1)?;
        bracketed = (k1 - target) * dir >= 0.0;
    }
    if !bracketed {
        return Err(Error::Invalid {
            field: "energy scaling eps".into(),
            message: format!("no passive gait with {eps}^2 times the reference energy"),
        }
        .into());
    }
    let (mut lo, mut k_lo, mut hi, mut k_hi) = (s0, k0, s1, k1);
    let (mut best_s, mut best_fp, mut best_k) = (s1, fp1, k1);
    for _ in 0..40 {
        if (best_k / target - 1.0).abs() < 1e-11 {
            break;
        }
        let s = lo + (hi - lo) * (target - k_lo) / (k_hi - k_lo);
        let (fp, k) = gait_at(s)?;
        if (k - target) * dir >= 0.0 {
            (hi, k_hi) = (s, k);
        } else {
            (lo, k_lo) = (s, k);
        }
        (best_s, best_fp, best_k) = (s, fp, k);
    }
    let (s1, fp1, k1) = (best_s, best_fp, best_k);
    Ok(EnergyScaled {
        gait_slope: s1,
        offset: s1 - ground_slope,
        gait: fp1,
        kinetic_energy: k1,
    })
}

/// Largest slope step of [`entrained_gait`]'s continuation (rad).
pub const CONTINUATION_STEP: f64 = 0.01;

/// Newton's settings for the entrained gaits: `1e-8`, above the step map's integration
/// noise with the default Dopri5 at `1e-10` (a few `1e-9`).
fn gait_newton() -> NewtonOptions {
    NewtonOptions {
        tol: 1e-8,
        ..NewtonOptions::default()
    }
}

/// The entrained gait (fixed point of [`KneedWalkerCpg::step_map`] on
/// [`STEP_MAP_FREE`], just after heel strike) of `system`'s walker and CPG on `slope`,
/// by continuation in the slope: from the stored gait nearest to `slope` (level ground
/// or 0.0504 rad, [`KneedWalkerCpg::default_initial`]), the slope moves towards `slope`
/// in steps of at most [`CONTINUATION_STEP`], each Newton solve started from the last
/// fixed point with the swing leg placed on the new slope; a step whose solve fails is
/// halved (down to 1/64 of the largest). Fails when a gait on the way is unstable or
/// cannot be continued (the step map's fold or a fall).
///
/// ```no_run
/// use moit_core::models::walker_actions::entrained_gait;
/// use moit_core::models::KneedWalkerCpg;
/// use moit_core::scenario::Scenario;
/// use moit_core::sim::SimOptions;
/// let s = Scenario::builtin("kneed-walker-cpg").unwrap();
/// let m = KneedWalkerCpg::from_params(&s.params);
/// let fp = entrained_gait(&m, 0.08, SimOptions::default()).unwrap();
/// assert!(fp.is_stable());
/// ```
pub fn entrained_gait(
    system: &KneedWalkerCpg,
    slope: f64,
    options: SimOptions,
) -> Result<FixedPoint, AnalysisError> {
    if !(slope.is_finite() && slope.abs() < 0.5) {
        return Err(Error::OutOfRange {
            field: "slope".into(),
            value: slope,
            range: "(-0.5, 0.5)".into(),
        }
        .into());
    }
    let at = |s: f64| {
        system.with_walker(KneedWalker {
            slope: s,
            ..*system.walker()
        })
    };
    // The stored gaits lie at 0 and 0.0504 rad: start from the nearer one.
    let start = if slope > 0.5 * 0.0504 { 0.0504 } else { 0.0 };
    let solve = |s: f64, guess: &[f64]| -> Result<FixedPoint, AnalysisError> {
        let m = at(s);
        let z = [guess[6], guess[7], guess[8], guess[9]];
        let base = m.post_heel_strike_state(guess[0], guess[3], guess[4], &z);
        let map = m.step_map(&base, options)?;
        let y: Vec<f64> = STEP_MAP_FREE.iter().map(|&i| base[i]).collect();
        let fp = map.fixed_point(&y, &gait_newton())?;
        if fp.is_stable() {
            Ok(fp)
        } else {
            Err(Error::Invalid {
                field: "slope".into(),
                message: format!(
                    "the entrained gait on slope {s} is unstable (|lambda|max = {:.4})",
                    fp.max_abs_multiplier()
                ),
            }
            .into())
        }
    };
    let (_, x0) = at(start).default_initial();
    let guess: Vec<f64> = STEP_MAP_FREE.iter().map(|&i| x0[i]).collect();
    let mut fp = solve(start, &guess)?;
    let mut s = start;
    let mut h = CONTINUATION_STEP;
    while s != slope {
        let next = if (slope - s).abs() <= h {
            slope
        } else {
            s + h * (slope - s).signum()
        };
        match solve(next, &fp.y) {
            Ok(f) => {
                fp = f;
                s = next;
                h = (2.0 * h).min(CONTINUATION_STEP);
            }
            Err(e) if h <= CONTINUATION_STEP / 64.0 => return Err(e),
            Err(_) => h *= 0.5,
        }
    }
    Ok(fp)
}

/// The entrained walker on `ground_slope` under the offset `b = offset` and its gait:
/// `system`'s walker put on the ground, wrapped in [`Symmetric`] with
/// [`Action::offset`]`([b, b, b])`, and the fixed point of its step map (on
/// [`STEP_MAP_FREE`]), which is the entrained gait of slope `ground_slope + offset`
/// ([`entrained_gait`]) with every angle shifted by `b` ([`offset_gait`]).
pub fn offset_entrained_gait(
    system: &KneedWalkerCpg,
    ground_slope: f64,
    offset: f64,
    options: SimOptions,
) -> Result<(Symmetric<KneedWalkerCpg>, FixedPoint), AnalysisError> {
    let gait = entrained_gait(system, ground_slope + offset, options)?;
    offset_gait(system, ground_slope, offset, &gait, options)
}

/// [`offset_entrained_gait`] from the entrained gait `gait` of slope
/// `ground_slope + offset` (found once, walked on several grounds): its angles shifted
/// by `b = offset`, polished by Newton on the offset system (see the module docs: the
/// shift is exact, so the polish moves it by the integrator's error only).
pub fn offset_gait(
    system: &KneedWalkerCpg,
    ground_slope: f64,
    offset: f64,
    gait: &FixedPoint,
    options: SimOptions,
) -> Result<(Symmetric<KneedWalkerCpg>, FixedPoint), AnalysisError> {
    let plant = system.with_walker(KneedWalker {
        slope: ground_slope,
        ..*system.walker()
    });
    let sys = Symmetric::new(plant, Action::offset(&[offset; 3]))?;
    let mut x0 = gait.x.clone();
    for q in &mut x0[..3] {
        *q += offset;
    }
    x0[6] = 0.0;
    x0[7] = 0.0;
    let y: Vec<f64> = STEP_MAP_FREE.iter().map(|&i| x0[i]).collect();
    let fp = PoincareMap::new(
        &sys,
        Section::Event {
            mode: KneedWalker::KNEE_LOCKED,
            guard: KneedWalker::HEEL_STRIKE,
        },
        KneedWalker::KNEE_FREE,
        &x0,
        &STEP_MAP_FREE,
        options,
    )?
    .fixed_point(&y, &gait_newton())?;
    Ok((sys, fp))
}
