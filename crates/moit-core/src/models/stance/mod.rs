//! The stance primitive (thesis ch. 7, 7.1-7.2): standing in double support, a fixed-point
//! attractor, as a point mass at constant hip height over two feet.
//!
//! ```text
//!   state    [q, q̇]   q = hip x − (x_front + x_rear)/2 (m, + forward); feet at ±d/2
//!   q_ds     half-width of double support:  proportional  d/2
//!                                           geometric     clamp(min(d/2, √(L² − h²) − d/2), 0)
//!   q_s      support half-width q_ds + l_f (the foot's half-length)
//!   modes    ds        |q| ≤ q_ds:        q̈ = −ω0² q + u
//!            ss-front  q_ds < q ≤ q_s:    q̈ = −ω_ss² (q − q_ds) − ω0² q_ds + u
//!            ss-rear   −q_s ≤ q < −q_ds:  q̈ = −ω_ss² (q + q_ds) + ω0² q_ds + u
//!            |q| > q_s: the run ends, Fall("left the support region") (thesis: "walk or fall")
//!   V(q)     ½ ω0² q²  in ds;  ½ ω0² q_ds² + ω0² q_ds (|q| − q_ds) + ½ ω_ss² (|q| − q_ds)²  beyond
//!   E        ½ q̇² + V(q) (J/kg), conserved with u = 0;  u is a force per unit mass (m/s²);
//!            a leg torque τ enters as u = τ / (m h)
//! ```
//!
//! **What the thesis prints and what moit reads** (`../shared/SPEC-CH5-7-8.md` §2.1):
//! - the passive double-support line `q̈ = g/L (q − y_r) + g/L (q − y_l)` counts gravity
//!   twice **[typo]**; eq. 7.1 with `w_l + w_r = 1` is the linear inverted pendulum
//!   `q̈ = g/L (q − p)` about the centre of pressure `p = w_l y_l + w_r y_r`;
//! - eq. 7.2's `(y/L) τ` is not an acceleration **[typo]**: read `q̈ = g/L (q − y_s) + τ/(mL)`;
//! - the passive pendulum is a saddle, yet fig. 7.3 is a centre ("similar to a mass spring
//!   system. It will vibrate endlessly"): the "original system" already has the linear
//!   torque law of l.2163. **[choice]** moit models that closed loop directly: a spring of
//!   frequency `ω0` (default `√(g/h)`, the pendulum's own rate) in double support, a spring
//!   of frequency `ω_ss` on one foot (the force continuous at `±q_ds` for any `ω_ss`, as
//!   fig. 7.2's change of slope), and the end of the stance beyond the foot.
//! - "The support region is proportional to the distance between the supporting legs"
//!   (l.2184) is the default rule; the *geometric* rule (7.3.1's knee bending) asks that
//!   both straight legs reach their feet: with the legs straight at heel strike
//!   (`h = √(L² − d²/4)`) it leaves no double support at all, and lowering the hip to
//!   `√(L² − d²)` restores `q_ds = d/2`.
//!
//! **Closed forms** (default rule, `ω_ss = ω0`, `u = 0`): `q(t) = q0 cos ω0 t + (v0/ω0) sin ω0 t`,
//! the basin is the ellipse `q² + (q̇/ω0)² < q_s²`; from `(0, v0)` with `v0 > ω0 q_s` the
//! stance ends at `t = asin(ω0 q_s / v0)/ω0`.
//!
//! **Group actions.** The model is [`Mechanical`], so the registry's `speed` action
//! (`u = (1 − ε²) ∇V`, pure time scaling, exact for any `V`) stretches the portrait and
//! the basin along `q̇` by `ε` (fig. 7.5): the basin becomes `q² + (q̇/(ε ω0))² < q_s²`.
//! Its `energy` action is natural (`q ↦ ε q`, `q̇ ↦ ε q̇`, no torque: `V` is quadratic in
//! double support); it maps the portrait exactly only while the scaled orbit stays where
//! `V` is quadratic, since the support boundary does not scale.
//!
//! **Fast convergence** (7.2.2, fig. 7.7): `schedule = fast` wraps the model in
//! [`crate::supervisor::FastConvergence`]: the speed action `eps_speed` on the outward
//! quarters, the energy action `eps_energy` on the inward ones, switched at the events
//! `q̇ = 0` and `q = 0`. Each half swing multiplies the centre speed by
//! `eps_energy / eps_speed`.
//!
//! ```
//! use moit_core::models::ModelKind;
//! use moit_core::scenario::Scenario;
//!
//! // From the kneed walker's heel-strike speed 1.09 m/s the stance falls at once ...
//! let mut s = Scenario::builtin("stance").unwrap();
//! s.set_initial("q_dot", 1.09).unwrap();
//! let out = s.simulation().unwrap().run(&mut ());
//! assert_eq!(out.code(), "fall");
//! // ... and with the speed action 1.6 it wobbles endlessly (fig. 7.9). The scenario's
//! // initial state is the unactioned reference's, mapped by the action (q̇ ↦ 1.6 q̇).
//! s.set("speed=1.6").unwrap();
//! s.set_initial("q_dot", 1.09 / 1.6).unwrap();
//! let sim = s.simulation().unwrap();
//! assert!((sim.state()[1] - 1.09).abs() < 1e-12);
//! let mut sim = sim;
//! assert_eq!(sim.run(&mut ()).code(), "time-up");
//! ```

pub mod draw;
mod info;

pub use draw::Placement;
pub(crate) use info::{CPG_INFO, INFO};
pub use info::{STANCE_CPG_PARAMS, STANCE_PARAMS, StanceCpg, StanceCpgSystem};

use std::borrow::Cow;

use crate::Error;
use crate::hybrid::{GuardSpec, HybridSystem, Invariants, Jump, Mechanical, Mode, Termination};
use crate::params::Params;

/// How the double-support half-width follows from the feet and the hip height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// `q_ds = d/2` (thesis l.2184: proportional to the distance between the feet).
    Proportional,
    /// Both straight legs reach their feet: `q_ds = clamp(min(d/2, √(L² − h²) − d/2), 0)`.
    Geometric,
}

/// The stance model: a point mass at hip height `h` over feet at `±d/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stance {
    /// Hip height (m).
    pub h: f64,
    /// Distance between the feet (m).
    pub d: f64,
    /// Half-length of a foot (m).
    pub foot: f64,
    /// Double-support frequency (rad/s).
    pub omega0: f64,
    /// Single-support frequency (rad/s).
    pub omega_ss: f64,
    /// The support-region rule.
    pub region: Region,
    /// Thigh length (m), for the drawing's knees and the geometric rule.
    pub l_t: f64,
    /// Shank length (m).
    pub l_s: f64,
    /// Gravity (m/s²).
    pub g: f64,
    /// Mass (kg): what turns a leg torque into an acceleration.
    pub m: f64,
    /// Viscous damping (1/s): `q̈ −= c q̇` (0 for the thesis's model).
    pub damping: f64,
}

/// Mode: double support.
pub const DS: Mode = 0;
/// Mode: on the front foot.
pub const SS_FRONT: Mode = 1;
/// Mode: on the rear foot.
pub const SS_REAR: Mode = 2;

// The turn (q̇ = 0) is a guard in every mode: an orbit that only grazes ±q_ds or ±q_s
// crosses it for too short a time for any guard sample to see, but its turn is a clean
// crossing, where the reset checks the support (a fall a moment late instead of a missed
// one; with point feet ±q_ds is the edge of the support).
const GUARDS_DS: [GuardSpec; 3] = [
    GuardSpec::rising("front-foot"),
    GuardSpec::falling("rear-foot"),
    GuardSpec {
        name: "turn",
        direction: crate::hybrid::Direction::Either,
    },
];
const GUARDS_FRONT: [GuardSpec; 3] = [
    GuardSpec::falling("double-support"),
    GuardSpec::rising("left-support"),
    GuardSpec::falling("turn"),
];
const GUARDS_REAR: [GuardSpec; 3] = [
    GuardSpec::rising("double-support"),
    GuardSpec::falling("left-support"),
    GuardSpec::rising("turn"),
];

/// The reason the stance ends.
pub const LEFT_SUPPORT: &str = "left the support region";

impl Stance {
    /// From a validated parameter set; the error names the field when the geometric
    /// rule's hip is above the leg.
    pub fn from_params(p: &Params) -> Result<Self, Error> {
        let h = p.get("h");
        let omega0 = match p.get("omega0") {
            0.0 => (p.get("g") / h).sqrt(),
            w => w,
        };
        let region = if p.get("region") == 0.0 {
            Region::Proportional
        } else {
            Region::Geometric
        };
        let s = Self {
            h,
            d: p.get("d"),
            foot: p.get("foot"),
            omega0,
            omega_ss: match p.get("omega_ss") {
                0.0 => omega0,
                w => w,
            },
            region,
            l_t: p.get("l_t"),
            l_s: p.get("l_s"),
            g: p.get("g"),
            m: p.get("m"),
            damping: p.get("damping"),
        };
        s.validate()?;
        Ok(s)
    }

    /// Check the geometry: the geometric rule needs the hip below the straight leg.
    pub fn validate(&self) -> Result<(), Error> {
        let leg = self.leg();
        if self.region == Region::Geometric && self.h > leg {
            return Err(Error::OutOfRange {
                field: "params.h".into(),
                value: self.h,
                range: format!(
                    "(0, {leg}] m: with region = geometric the hip must be within the leg's reach (l_t + l_s)"
                ),
            });
        }
        Ok(())
    }

    /// Leg length `l_t + l_s` (m).
    pub fn leg(&self) -> f64 {
        self.l_t + self.l_s
    }

    /// Half-width of double support `q_ds` (m).
    pub fn q_ds(&self) -> f64 {
        match self.region {
            Region::Proportional => 0.5 * self.d,
            Region::Geometric => {
                let reach = (self.leg().powi(2) - self.h * self.h).max(0.0).sqrt();
                (0.5 * self.d).min(reach - 0.5 * self.d).max(0.0)
            }
        }
    }

    /// Support half-width `q_s = q_ds + foot` (m): beyond it the stance ends.
    pub fn q_s(&self) -> f64 {
        self.q_ds() + self.foot
    }

    /// The restoring acceleration at `q` (with no input).
    pub fn acceleration(&self, q: f64) -> f64 {
        -self.gradient(q)
    }

    fn gradient(&self, q: f64) -> f64 {
        let q_ds = self.q_ds();
        let w0 = self.omega0 * self.omega0;
        if q.abs() <= q_ds {
            w0 * q
        } else {
            let ws = self.omega_ss * self.omega_ss;
            q.signum() * (w0 * q_ds + ws * (q.abs() - q_ds))
        }
    }

    fn potential_at(&self, q: f64) -> f64 {
        let q_ds = self.q_ds();
        let w0 = self.omega0 * self.omega0;
        if q.abs() <= q_ds {
            0.5 * w0 * q * q
        } else {
            let e = q.abs() - q_ds;
            0.5 * w0 * q_ds * q_ds + w0 * q_ds * e + 0.5 * self.omega_ss * self.omega_ss * e * e
        }
    }

    /// The support phase of a state: [`DS`], [`SS_FRONT`] or [`SS_REAR`] (on a boundary,
    /// the side the velocity moves it to).
    pub fn mode_of(&self, x: &[f64]) -> Mode {
        let (q, v) = (x[0], x[1]);
        let q_ds = self.q_ds();
        if q > q_ds || (q == q_ds && v > 0.0) {
            SS_FRONT
        } else if q < -q_ds || (q == -q_ds && v < 0.0) {
            SS_REAR
        } else {
            DS
        }
    }

    /// Whether `(q, q̇)` lies inside the basin ellipse `q² + (q̇/(ε ω0))² < q_s²` of the
    /// undamped model under the speed action `eps` (exact for `ω_ss = ω0`).
    pub fn in_basin(&self, q: f64, q_dot: f64, eps: f64) -> bool {
        let w = eps * self.omega0;
        q * q + (q_dot / w).powi(2) < self.q_s().powi(2)
    }

    /// The smallest speed action that keeps a start `(0, v0)` standing:
    /// `v0 / (ω0 q_s)` (at least 1).
    pub fn least_speed_action(&self, v0: f64) -> f64 {
        (v0.abs() / (self.omega0 * self.q_s())).max(1.0)
    }
}

/// A stance mode's support phase (`ds` or `ss`) and active action (`speed`, `energy`
/// or `none`), from its name (`ds`, `ss-front`, or under the supervisor `ds/speed`,
/// `ss-rear/energy`); `speed` is the group's speed action, the action of a stance
/// without a schedule when it is not 1.
pub fn support_and_action(mode_name: &str, speed: f64) -> (&'static str, &'static str) {
    let (phase, action) = match mode_name.split_once('/') {
        Some((p, a)) => (p, Some(a)),
        None => (mode_name, None),
    };
    let support = if phase == "ds" { "ds" } else { "ss" };
    let action = match action {
        Some("speed") => "speed",
        Some(_) => "energy",
        None if speed != 1.0 => "speed",
        None => "none",
    };
    (support, action)
}

const NAMES: [&str; 2] = ["q", "q_dot"];

impl HybridSystem for Stance {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        NAMES[i].into()
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "force per unit mass".into()
    }
    fn mode_count(&self) -> usize {
        3
    }
    fn mode_name(&self, mode: Mode) -> Cow<'static, str> {
        ["ds", "ss-front", "ss-rear"][mode].into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        // The force follows q, not the mode label, so a start given in the wrong mode
        // still moves right; the guards end the steps at the kinks ±q_ds.
        let force = u.first().copied().unwrap_or(0.0);
        dx[0] = x[1];
        dx[1] = self.acceleration(x[0]) - self.damping * x[1] + force;
    }
    fn guards(&self, mode: Mode) -> &[GuardSpec] {
        match mode {
            DS => &GUARDS_DS,
            SS_FRONT => &GUARDS_FRONT,
            _ => &GUARDS_REAR,
        }
    }
    fn guard(&self, mode: Mode, index: usize, _t: f64, x: &[f64], _u: &[f64]) -> f64 {
        let (q_ds, q_s) = (self.q_ds(), self.q_s());
        match (mode, index) {
            (_, 2) => x[1],
            (DS, 0) | (SS_FRONT, 0) => x[0] - q_ds,
            (DS, _) | (SS_REAR, 0) => x[0] + q_ds,
            (SS_FRONT, _) => x[0] - q_s,
            _ => x[0] + q_s,
        }
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        _t: f64,
        x_minus: &[f64],
        _u: &[f64],
        x_plus: &mut [f64],
    ) -> Jump {
        x_plus.copy_from_slice(x_minus);
        let q = x_minus[0];
        match (mode, index) {
            (_, 2) if q.abs() > self.q_s() => Jump::Terminal(Termination::fall(LEFT_SUPPORT)),
            (DS, 2) if q > self.q_ds() => Jump::To(SS_FRONT),
            (DS, 2) if q < -self.q_ds() => Jump::To(SS_REAR),
            (_, 2) => Jump::To(mode),
            (DS, 0) => Jump::To(SS_FRONT),
            (DS, _) => Jump::To(SS_REAR),
            (_, 0) => Jump::To(DS),
            _ => Jump::Terminal(Termination::fall(LEFT_SUPPORT)),
        }
    }
    fn check(&self, _mode: Mode, _t: f64, x: &[f64], _u: &[f64]) -> Option<Termination> {
        // A start outside the support region (a basin grid's cell) ends at once: its
        // guard started on the far side and never arms.
        (x[0].abs() > self.q_s()).then(|| Termination::fall(LEFT_SUPPORT))
    }
}

impl Invariants for Stance {
    fn energy(&self, _mode: Mode, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + self.potential_at(x[0])
    }
}

impl Mechanical for Stance {
    fn dof(&self) -> usize {
        1
    }
    fn potential(&self, _mode: Mode, q: &[f64]) -> f64 {
        self.potential_at(q[0])
    }
    fn potential_gradient(&self, _mode: Mode, q: &[f64], out: &mut [f64]) {
        out[0] = self.gradient(q[0]);
    }
    fn force_input(&self, _k: usize) -> Option<usize> {
        Some(0)
    }
    fn guards_read_forces(&self) -> bool {
        false
    }
}
