//! The rimless wheel (thesis section 1.3.5, figs. 1.9–1.12).
//!
//! ```text
//!   rolling:  θ̈ = (1 + ε)(g/l) sin θ + u            θ: stance spoke from vertical, + downhill
//!                                                    u: hub torque per unit inertia (input)
//!                                                    ε: speed control (parameter `eps`)
//!   forward strike   when θ rises to  γ + α:  θ⁺ = θ - 2α,  θ̇⁺ = cos(2α) θ̇⁻
//!   backward strike  when θ falls to  γ - α:  θ⁺ = θ + 2α,  θ̇⁺ = cos(2α) θ̇⁻
//!   lift-off         when cos θ - (l/g) θ̇² falls to 0  (the normal force vanishes)
//!   rolling energy:  ½ θ̇² + (1 + ε)(g/l) cos θ  is conserved between strikes
//!   steady rolling:  θ̇* = cot(2α) √(4 (1 + ε)(g/l) sin α sin γ)   (just after a strike)
//!   return-map slope at θ̇*:  dθ̇⁺ₙ₊₁/dθ̇⁺ₙ = cos²(2α)
//! ```
//!
//! Here `α` is **half** the angle between spokes and `γ` the slope, as in Tedrake,
//! *Underactuated Robotics*, ch. "Simple models of walking and running", and Coleman's
//! rimless-wheel analysis. The thesis writes the angle between spokes as α (so its
//! impact law reads `θ̇⁺ = cos(α) θ̇⁻`) and prints the rolling equation once with
//! `sin(θ - γ)` and once with `sin(θ + γ)`; measuring θ from the vertical removes the
//! slope from the flow and puts it in the guards, which is the form used here.
//!
//! **Speed control** (thesis 1.3.5, "the quantitative approach"): the hub torque
//! `u = ε (g/l) sin θ` (the thesis prints `ε g/L sin(θ + γ)`, its rolling term, with θ
//! measured from the slope's normal) is built in as the parameter `eps`; being a control,
//! it can change during a run (a live parameter). It scales gravity in the flow by
//! `1 + ε`, which is the time scaling by `s = √(1 + ε)` of [`crate::symmetry`] (there
//! `u = (s² - 1) g/l sin θ`): the strikes are equivariant, so the controlled limit cycle is
//! the uncontrolled one stretched vertically, `θ̇ ↦ √(1 + ε) θ̇`, run `√(1 + ε)` times
//! faster, with the same multiplier. To pass the cycle through a state `(θ, θ̇)` in the
//! stance range, take the speed `θ̇'` of the current cycle at the same `θ` and set
//! `1 + ε = (θ̇ / θ̇')²` ([`RimlessWheel::eps_through`]; the thesis's
//! `ε = (θ̇/θ̇')² - 1` from ε = 0). The control is a torque, not part of the potential:
//! [`crate::hybrid::Mechanical`] and [`Invariants`] keep plain gravity, so the energy
//! changes along a controlled roll, and an action realised by
//! [`crate::symmetry::Symmetric`] on a wheel with `ε ≠ 0` adds its torque to this one
//! (time scaling by `s` then gives `θ̈ = (s² + ε)(g/l) sin θ`). A couple does not change the
//! normal force, so lift-off keeps the plain `g`: a wheel sped up enough leaves the
//! ground where the uncontrolled one would not.
//!
//! The wheel has four fates (thesis 1.3.5), all reachable; see [`WheelFate`]:
//! roll down at a steady speed (the limit cycle), speed up until it leaves the ground,
//! stop balanced on one spoke (the unstable upright equilibrium), and stop on two spokes
//! (strikes pile up: a Zeno outcome). State `x_contact` is the distance of the contact
//! point along the slope (it changes only at strikes).

use std::borrow::Cow;
use std::f64::consts::PI;

use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mode, Termination};
use crate::params::{ParamSpec, Params};
use crate::pose::{Drawing, Role, v2};
use crate::sim::Outcome;

use super::{
    Exactness, Ground, ModelInfo, ModelKind, Motion, OffsetKind, OffsetSupport, Symmetries,
};
use crate::analysis::CycleSpec;

/// Parameter table of [`RimlessWheel`].
pub const RIMLESS_WHEEL_PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "alpha",
        "rad",
        PI / 8.0,
        0.05,
        1.2,
        "half the angle between spokes (pi/n for n spokes)",
    ),
    ParamSpec::new(
        "slope",
        "rad",
        0.08,
        -0.5,
        0.8,
        "slope angle gamma (> 0: downhill)",
    ),
    ParamSpec::new("l", "m", 1.0, 0.01, 100.0, "spoke length"),
    ParamSpec::new("g", "m/s^2", 9.81, 0.1, 100.0, "gravity"),
    ParamSpec::new(
        "eps",
        "1",
        0.0,
        -0.9,
        3.0,
        "speed control u = eps g/l sin(theta) (thesis 1.3.5): stretches the limit cycle vertically by sqrt(1+eps)",
    )
    .live(),
];

/// A rimless wheel rolling on a slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimlessWheel {
    /// Half the angle between spokes (rad).
    pub alpha: f64,
    /// Slope γ (rad).
    pub slope: f64,
    /// Spoke length (m).
    pub l: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Speed control `u = ε (g/l) sin θ` (thesis 1.3.5); 0 for the passive wheel.
    pub eps: f64,
}

/// The table defaults: eight spokes (`α = π/8`), slope 0.08 rad, `l = 1 m`, `g = 9.81`,
/// no control.
impl Default for RimlessWheel {
    fn default() -> Self {
        Self::from_params(&Params::defaults("rimless-wheel", RIMLESS_WHEEL_PARAMS))
    }
}

/// Gauss–Legendre nodes and weights on [-1, 1], 16 points (exact for degree 31).
const GAUSS_LEGENDRE_16: [(f64, f64); 16] = [
    (-0.989_400_934_991_649_9, 0.027_152_459_411_754_095),
    (-0.944_575_023_073_232_6, 0.062_253_523_938_647_894),
    (-0.865_631_202_387_831_8, 0.095_158_511_682_492_78),
    (-0.755_404_408_355_003, 0.124_628_971_255_533_87),
    (-0.617_876_244_402_643_8, 0.149_595_988_816_576_73),
    (-0.458_016_777_657_227_4, 0.169_156_519_395_002_54),
    (-0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (-0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_54),
    (0.617_876_244_402_643_8, 0.149_595_988_816_576_73),
    (0.755_404_408_355_003, 0.124_628_971_255_533_87),
    (0.865_631_202_387_831_8, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_894),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_095),
];

/// How a run of the rimless wheel ended (thesis 1.3.5's four outcomes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelFate {
    /// Rolling downhill with the post-strike speed converged to the limit cycle.
    SteadyRolling,
    /// Still rolling but not converged within the run.
    Rolling,
    /// Sped up until the normal force vanished (the wheel leaves the ground).
    SpeedsUp,
    /// Balanced on one spoke at the upright equilibrium.
    RestOnOneSpoke,
    /// Strikes piled up: at rest on two spokes.
    RestOnTwoSpokes,
    /// Anything else (a failed integration).
    Other,
}

const GUARDS: [GuardSpec; 3] = [
    GuardSpec::rising("forward-strike"),
    GuardSpec::falling("backward-strike"),
    GuardSpec::falling("lift-off"),
];

impl RimlessWheel {
    /// From a validated parameter set.
    pub fn from_params(p: &Params) -> Self {
        Self {
            alpha: p.get("alpha"),
            slope: p.get("slope"),
            l: p.get("l"),
            g: p.get("g"),
            eps: p.get("eps"),
        }
    }

    /// The gravity the rolling flow sees per unit spoke length, `(1 + ε) g / l` (1/s²).
    pub fn effective_gravity(&self) -> f64 {
        (1.0 + self.eps) * self.g / self.l
    }

    /// Closed-form post-strike speed of steady rolling (Tedrake, with gravity scaled by
    /// `1 + ε`): the fixed point of [`Self::return_map`], for `γ > 0`, `ε > -1`. The wheel
    /// rolls steadily at it only if it also vaults over the stance spoke,
    /// `θ̇* > ` [`Self::vault_speed`] ([`Self::rolls_steadily`]); on shallow slopes it does
    /// not, and every roll ends at rest.
    pub fn steady_speed(&self) -> Option<f64> {
        if self.slope <= 0.0 || self.eps <= -1.0 {
            return None;
        }
        let two_a = 2.0 * self.alpha;
        Some(
            (4.0 * self.effective_gravity() * self.alpha.sin() * self.slope.sin()).sqrt()
                / two_a.tan(),
        )
    }

    /// Slowest post-strike speed that carries the wheel over the upright spoke:
    /// `√(2 (1 + ε)(g/l)(1 - cos(γ - α)))` when the stance starts behind the vertical
    /// (`γ < α`), else 0.
    pub fn vault_speed(&self) -> f64 {
        let start = self.slope - self.alpha;
        if start >= 0.0 {
            return 0.0;
        }
        (2.0 * self.effective_gravity() * (1.0 - start.cos())).sqrt()
    }

    /// Whether the limit cycle of steady rolling exists: the closed-form steady speed
    /// exists, vaults over the upright spoke, and the wheel stays on the ground along the
    /// step (`cos θ > (l/g) θ̇²`; linear in `cos θ` along a roll, so checked at both ends
    /// of the stance).
    pub fn rolls_steadily(&self) -> bool {
        let Some(v0) = self.steady_speed() else {
            return false;
        };
        let (start, end) = (self.slope - self.alpha, self.slope + self.alpha);
        let on_ground = |theta: f64, v: f64| theta.cos() - self.l / self.g * v * v > 0.0;
        v0 > self.vault_speed()
            && on_ground(start, v0)
            && self
                .rolling_speed(end, v0)
                .is_some_and(|v| on_ground(end, v))
    }

    /// Speed at stance angle `theta` of a roll that started just after a strike
    /// (at `γ - α`) with speed `post_strike_speed`, from the rolling energy
    /// `½ θ̇² + (1 + ε)(g/l) cos θ`; `None` if the wheel cannot reach `theta` (it rolls
    /// back first). `theta` should be in the stance range `[γ - α, γ + α]`.
    pub fn rolling_speed(&self, theta: f64, post_strike_speed: f64) -> Option<f64> {
        let start = self.slope - self.alpha;
        let v2 = post_strike_speed * post_strike_speed
            + 2.0 * self.effective_gravity() * (start.cos() - theta.cos());
        // Every angle between the start and theta must be passed with positive speed: the
        // smallest speed on the way is at the angle nearest the upright θ = 0.
        let top = if start < 0.0 && theta > 0.0 {
            0.0
        } else {
            theta
        };
        let v2_top = post_strike_speed * post_strike_speed
            + 2.0 * self.effective_gravity() * (start.cos() - top.cos());
        (post_strike_speed > 0.0 && v2 > 0.0 && v2_top > 0.0).then(|| v2.sqrt())
    }

    /// Duration of one steady step (strike to strike) by quadrature of
    /// `dt = dθ / θ̇(θ)` over the stance range, with `θ̇(θ)` from [`Self::rolling_speed`]
    /// at the steady speed (Gauss–Legendre, 16 points on each of 64 panels); `None` if the
    /// wheel cannot roll steadily.
    pub fn steady_step_time(&self) -> Option<f64> {
        if !self.rolls_steadily() {
            return None;
        }
        let v0 = self.steady_speed()?;
        let (a, b) = (self.slope - self.alpha, self.slope + self.alpha);
        let panels = 64;
        let h = (b - a) / panels as f64;
        let mut total = 0.0;
        for p in 0..panels {
            let mid = a + (p as f64 + 0.5) * h;
            for (x, w) in GAUSS_LEGENDRE_16 {
                let speed = self.rolling_speed(mid + 0.5 * h * x, v0)?;
                total += 0.5 * h * w / speed;
            }
        }
        Some(total)
    }

    /// The speed control `ε` whose limit cycle passes through `(theta, theta_dot)`
    /// (thesis 1.3.5): with `θ̇'` the speed of this wheel's cycle at `theta`,
    /// `1 + ε_new = (1 + ε)(θ̇/θ̇')²` — for the passive wheel the thesis's
    /// `ε = (θ̇/θ̇')² - 1`. `None` if this wheel has no steady cycle or `theta` is outside
    /// the stance range. (The new cycle exists: it is this one stretched; it stays on the
    /// ground only while `cos θ ≥ (l/g) θ̇²` along it.)
    pub fn eps_through(&self, theta: f64, theta_dot: f64) -> Option<f64> {
        if !self.rolls_steadily()
            || theta < self.slope - self.alpha
            || theta > self.slope + self.alpha
        {
            return None;
        }
        let on_cycle = self.rolling_speed(theta, self.steady_speed()?)?;
        Some((1.0 + self.eps) * (theta_dot / on_cycle).powi(2) - 1.0)
    }

    /// Slope of the strike-to-strike return map at the fixed point, `cos²(2α)`.
    pub fn return_map_slope(&self) -> f64 {
        (2.0 * self.alpha).cos().powi(2)
    }

    /// Closed-form return map of the post-strike speed for forward rolling:
    /// `θ̇ₙ₊₁ = cos(2α) √(θ̇ₙ² + 4 (1 + ε)(g/l) sin α sin γ)` (when the wheel makes it over).
    pub fn return_map(&self, speed: f64) -> f64 {
        (2.0 * self.alpha).cos()
            * (speed * speed + 4.0 * self.effective_gravity() * self.alpha.sin() * self.slope.sin())
                .sqrt()
    }

    /// Step length along the slope, `2 l sin α`.
    pub fn step_length(&self) -> f64 {
        2.0 * self.l * self.alpha.sin()
    }

    /// Post-strike state at the start of a step with speed `speed`.
    pub fn post_strike_state(&self, speed: f64) -> [f64; 3] {
        [self.slope - self.alpha, speed, 0.0]
    }

    /// Classify how a run ended; `last_speeds` are the post-strike speeds of the last
    /// two forward strikes (for the steady-rolling test).
    pub fn fate(&self, outcome: &Outcome, last_speeds: &[f64]) -> WheelFate {
        match outcome {
            Outcome::Zeno { .. } => WheelFate::RestOnTwoSpokes,
            Outcome::Terminated { termination, .. } => match termination.kind {
                crate::hybrid::TerminationKind::Escape => WheelFate::SpeedsUp,
                crate::hybrid::TerminationKind::Rest => WheelFate::RestOnOneSpoke,
                crate::hybrid::TerminationKind::Fall => WheelFate::Other,
            },
            Outcome::TimeUp { .. } | Outcome::EventLimit { .. } | Outcome::StepLimit { .. } => {
                match (last_speeds, self.steady_speed()) {
                    ([.., a, b], Some(w))
                        if (b - w).abs() < 1e-6 * w && (a - w).abs() < 1e-5 * w =>
                    {
                        WheelFate::SteadyRolling
                    }
                    _ => WheelFate::Rolling,
                }
            }
            _ => WheelFate::Other,
        }
    }

    pub(crate) fn draw_at(&self, x: &[f64]) -> Drawing {
        let mut d = Drawing::default();
        let (sg, cg) = self.slope.sin_cos();
        let s = x[2];
        let contact = (s * cg, -s * sg);
        // The slope, drawn well ahead and behind.
        d.line(
            v2(contact.0 - 4.0 * cg, contact.1 + 4.0 * sg),
            v2(contact.0 + 6.0 * cg, contact.1 - 6.0 * sg),
            Role::Ground,
        );
        let theta = x[0];
        let hub = (
            contact.0 + self.l * theta.sin(),
            contact.1 + self.l * theta.cos(),
        );
        let n = (PI / self.alpha).round().max(2.0) as usize;
        for k in 0..n {
            let a = theta + 2.0 * self.alpha * k as f64;
            let tip = (hub.0 - self.l * a.sin(), hub.1 - self.l * a.cos());
            let role = if k == 0 { Role::Stance } else { Role::Body };
            d.line(v2(hub.0, hub.1), v2(tip.0, tip.1), role);
        }
        d.disc(v2(hub.0, hub.1), 0.06 * self.l as f32, Role::Body);
        d.focus = v2(hub.0, hub.1);
        d
    }
}

impl HybridSystem for RimlessWheel {
    fn dim(&self) -> usize {
        3
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["theta", "theta_dot", "x_contact"][i].into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "rolling".into()
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "torque".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.effective_gravity() * x[0].sin() + u.first().copied().unwrap_or(0.0);
        dx[2] = 0.0;
    }
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &GUARDS
    }
    fn guard(&self, _mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        match index {
            0 => x[0] - (self.slope + self.alpha),
            1 => x[0] - (self.slope - self.alpha),
            _ => x[0].cos() - self.l / self.g * x[1] * x[1],
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        _t: f64,
        x: &[f64],
        _u: &[f64],
        xp: &mut [f64],
    ) -> Jump {
        let c = (2.0 * self.alpha).cos();
        match index {
            0 => {
                xp[0] = x[0] - 2.0 * self.alpha;
                xp[1] = c * x[1];
                xp[2] = x[2] + self.step_length();
            }
            1 => {
                xp[0] = x[0] + 2.0 * self.alpha;
                xp[1] = c * x[1];
                xp[2] = x[2] - self.step_length();
            }
            _ => {
                return Jump::Terminal(Termination::escape(
                    "sped up until the normal force vanished (the wheel leaves the ground)",
                ));
            }
        }
        Jump::To(mode)
    }
    fn check(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        // Balanced on one spoke: the upright equilibrium θ = 0 (inside the stance range).
        let inside = self.slope - self.alpha < 0.0 && self.slope + self.alpha > 0.0;
        let tol = 1e-6;
        if inside && x[0].abs() < tol && x[1].abs() < tol * (self.g / self.l).sqrt() {
            return Some(Termination::rest("balanced on one spoke"));
        }
        None
    }
}

/// Per unit inertia `m l²`: `θ̈ = -∇V + u` with `V = (g/l) cos θ`, plain gravity: the
/// speed control `ε` is a torque, not part of the potential (with `ε ≠ 0` the flow is
/// `θ̈ = -(1 + ε)∇V + u`).
impl crate::hybrid::Mechanical for RimlessWheel {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.g / self.l * q[0].cos()
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[0] = -self.g / self.l * q[0].sin();
    }
    fn force_input(&self, _k: usize) -> Option<usize> {
        Some(0)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}

impl Invariants for RimlessWheel {
    /// Energy per unit mass and spoke length scale: `½ l² θ̇² + g l cos θ` plus the drop
    /// of the contact point down the slope (plain gravity: with `ε ≠ 0` the control does
    /// work and this changes along a roll).
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * self.l * self.l * x[1] * x[1] + self.g * self.l * x[0].cos()
            - self.g * x[2] * self.slope.sin()
    }
}

/// The registry's entry for `rimless-wheel`.
pub(crate) const INFO: ModelInfo = ModelInfo {
    name: "rimless-wheel",
    title: "rimless wheel on a slope (thesis 1.3.5)",
    params: RIMLESS_WHEEL_PARAMS,
    dof: Some(1),
    motion: Motion::Roll,
    ground: Ground::Slope,
    scenarios: &[
        (
            "rimless-wheel",
            include_str!("../../scenarios/rimless-wheel.toml"),
        ),
        (
            "rimless-wheel-controlled",
            include_str!("../../scenarios/rimless-wheel-controlled.toml"),
        ),
    ],
    build: |p, _| Ok(Box::new(RimlessWheel::from_params(p))),
    initial,
    cycle,
    symmetry: Symmetries {
        offset: Some(OffsetSupport {
            unit: "rad",
            min: -0.15,
            max: 0.15,
            kind: OffsetKind::RotateGround { sign: 1.0 },
            exactness: Exactness::ExactWhenZero {
                key: "eps",
                doc: "offset action b (thesis 6.3.1): theta + b, torque u = grad V(theta) - \
                      grad V(theta - b), the ground tilted with it: the same roll on another \
                      slope; exact for the wheel's own eps = 0 (its torque does not turn)",
            },
        }),
        speed: Some(Exactness::ExactWhenZero {
            key: "eps",
            doc: "speed action eps (thesis 4.2 eq. 4.10, 1.3.5): t -> t/eps, theta' -> eps theta', \
                  torque u = (1 - eps^2) grad V; exact for the wheel's own eps = 0 (its torque is \
                  not scaled); at most 1.8: near 1.9 the sped-up wheel would leave the ground \
                  at its defaults (lift-off sees plain g), which the passive one never does",
        }),
        speed_max: 1.8,
        time_shift: true,
        ..Symmetries::NONE
    },
};

/// Just after a strike, rolling a little faster than the steady speed.
fn initial(params: &Params, _: Option<&crate::terrain::Terrain>) -> (Mode, Vec<f64>) {
    let w = RimlessWheel::from_params(params);
    let speed = w.steady_speed().map_or(1.5, |s| (1.4 * s).max(1.0));
    (0, w.post_strike_state(speed).to_vec())
}

/// Just after a forward strike, free `theta_dot` (theta after a strike is
/// `slope - alpha`), distance `x_contact`.
fn cycle() -> Option<CycleSpec> {
    Some(CycleSpec::after_jump(0, 0, 0, vec![1], Some(2)))
}

mechanical_model!(
    RimlessWheel,
    kind = |_m| ModelKind::RimlessWheel,
    draw = |m, _, x, _| m.draw_at(x),
    {
        is_mechanical!();
        fn check_state(&self, _mode: Mode, x: &[f64]) -> Result<(), crate::Error> {
            let (lo, hi) = (self.slope - self.alpha, self.slope + self.alpha);
            if x[0] < lo || x[0] > hi {
                return Err(crate::Error::OutOfRange {
                    field: "initial.theta".into(),
                    value: x[0],
                    range: format!("[slope - alpha, slope + alpha] = [{lo:.6}, {hi:.6}] rad"),
                });
            }
            Ok(())
        }
    }
);
