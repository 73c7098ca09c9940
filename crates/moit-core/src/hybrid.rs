//! The hybrid-system abstraction every model, oscillator and wrapper implements.
//!
//! A hybrid system has a finite set of *modes*. In each mode the continuous state
//! `x ∈ R^n` follows a flow `ẋ = f_m(t, x, u)`, where `u` is an input vector (empty for
//! autonomous systems). Each mode has signed scalar *guards* `g_{m,i}(t, x, u)` with a
//! crossing [`Direction`]; when a guard crosses zero in its direction the *reset*
//! `x⁺ = Δ_{m,i}(x⁻)` is applied and the system jumps to a new mode, or ends with a
//! [`Termination`] (a fall, a rest, a lift-off).
//!
//! ```text
//!   mode m:   ẋ = f_m(t, x, u)                 while every g_{m,i}(t, x, u) is on its safe side
//!   event:    g_{m,i} crosses 0 in direction d_{m,i}  ⇒  (m⁺, x⁺) = Δ_{m,i}(t, x⁻, u)
//! ```
//!
//! The state dimension is the same in every mode: a mode with fewer degrees of freedom
//! (a locked knee) keeps the extra coordinates slaved to the others. This keeps wrappers
//! such as a coupled oscillator or a control law simple: they extend or transform one
//! state vector without knowing the modes.
//!
//! The trait is object safe, so the app and the CLI can hold `Box<dyn Model>`; wrappers are
//! generic over `S: HybridSystem + ?Sized` so they compose without dynamic dispatch.
//!
//! Conventions follow Drake's witness functions (see `../shared/STYLE.md`): a
//! [`Direction::Falling`] guard fires when it goes from `> 0` to `<= 0` inside a step, and
//! a guard that *starts* at zero (right after the reset that put it there) does not fire
//! until it has been seen strictly on its safe side.

use std::borrow::Cow;

/// Index of a mode of a hybrid system (`0..mode_count`).
pub type Mode = usize;

/// The sign change that makes a guard fire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Fires when the guard goes from `> 0` to `<= 0` (the usual "contact" guard).
    Falling,
    /// Fires when the guard goes from `< 0` to `>= 0`.
    Rising,
    /// Fires on a sign change either way.
    Either,
}

/// Static description of one guard of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GuardSpec {
    /// Short name, used in traces and event markers (`"heel-strike"`, `"bounce"`).
    pub name: &'static str,
    /// Which crossing fires the guard.
    pub direction: Direction,
}

impl GuardSpec {
    /// A guard that fires when its value falls through zero.
    pub const fn falling(name: &'static str) -> Self {
        Self {
            name,
            direction: Direction::Falling,
        }
    }
    /// A guard that fires when its value rises through zero.
    pub const fn rising(name: &'static str) -> Self {
        Self {
            name,
            direction: Direction::Rising,
        }
    }
}

/// What kind of terminal outcome a model reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TerminationKind {
    /// The system fell (a walker's hip hit the ground, a leg passed horizontal, ...).
    Fall,
    /// The system came to rest in a posture it cannot leave by itself.
    Rest,
    /// The system left the domain where the model is valid (a wheel leaving the ground).
    Escape,
}

/// A terminal outcome declared by a model: the run ends here, and this is why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Termination {
    /// Fall, rest or escape.
    pub kind: TerminationKind,
    /// A short, human-readable reason ("stands still on two spokes").
    pub reason: Cow<'static, str>,
}

impl Termination {
    /// A fall with a reason.
    pub fn fall(reason: impl Into<Cow<'static, str>>) -> Self {
        Self {
            kind: TerminationKind::Fall,
            reason: reason.into(),
        }
    }
    /// A rest with a reason.
    pub fn rest(reason: impl Into<Cow<'static, str>>) -> Self {
        Self {
            kind: TerminationKind::Rest,
            reason: reason.into(),
        }
    }
    /// An escape from the model's domain of validity, with a reason.
    pub fn escape(reason: impl Into<Cow<'static, str>>) -> Self {
        Self {
            kind: TerminationKind::Escape,
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            TerminationKind::Fall => "fell",
            TerminationKind::Rest => "at rest",
            TerminationKind::Escape => "left the model's domain",
        };
        write!(f, "{kind}: {}", self.reason)
    }
}

/// The result of applying a reset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Jump {
    /// Continue in this mode with the state written to `x_plus`.
    To(Mode),
    /// End the run.
    Terminal(Termination),
}

/// A hybrid dynamical system: modes, a flow per mode, guards and resets.
///
/// Implementations are immutable descriptions: the state lives in the simulator, so one
/// system value can drive many simulations at once (a sweep, a crowd of characters).
///
/// ```
/// use moit_core::hybrid::{HybridSystem, Mode};
///
/// /// q̈ = -q, one mode, no guards.
/// struct Oscillator;
/// impl HybridSystem for Oscillator {
///     fn dim(&self) -> usize { 2 }
///     fn state_name(&self, i: usize) -> std::borrow::Cow<'static, str> {
///         ["q", "q_dot"][i].into()
///     }
///     fn flow(&self, _m: Mode, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
///         dx[0] = x[1];
///         dx[1] = -x[0];
///     }
/// }
/// let mut dx = [0.0; 2];
/// Oscillator.flow(0, 0.0, &[1.0, 0.0], &[], &mut dx);
/// assert_eq!(dx, [0.0, -1.0]);
/// ```
pub trait HybridSystem {
    /// Dimension of the continuous state (the same in every mode).
    fn dim(&self) -> usize;

    /// Number of inputs the flow, guards and resets read (0 for autonomous systems).
    fn input_dim(&self) -> usize {
        0
    }

    /// Name of state component `i` (`"q1"`, `"q1_dot"`), used for traces and scenarios.
    fn state_name(&self, i: usize) -> Cow<'static, str>;

    /// Name of input component `i`.
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        format!("u{i}").into()
    }

    /// Number of modes.
    fn mode_count(&self) -> usize {
        1
    }

    /// Name of a mode (`"knee-free"`, `"flight"`).
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "flow".into()
    }

    /// The flow of `mode`: write `ẋ = f(t, x, u)` into `dx`.
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]);

    /// Numbers the flow of `mode` forms from the system's parameters alone (products of
    /// masses and lengths, say), for the simulator to form once per integration step
    /// instead of once per stage; they are handed back to [`Self::flow_prepared`]. The
    /// default forms none.
    fn flow_constants(&self, _mode: Mode) -> FlowConstants {
        FlowConstants::default()
    }

    /// [`Self::flow`] with `k = self.flow_constants(mode)` formed beforehand. It must
    /// write the same `dx` as `flow`, bit for bit (the simulator calls this one, tests and
    /// tools call `flow`). The default ignores `k` and calls `flow`.
    fn flow_prepared(
        &self,
        mode: Mode,
        _k: &FlowConstants,
        t: f64,
        x: &[f64],
        u: &[f64],
        dx: &mut [f64],
    ) {
        self.flow(mode, t, x, u, dx)
    }

    /// The guards of `mode` (empty by default).
    fn guards(&self, _mode: Mode) -> &[GuardSpec] {
        &[]
    }

    /// Value of guard `index` of `mode`. Must be continuous in `t` and `x` and cross zero
    /// cleanly (a squared distance only touches zero and is a bad guard).
    fn guard(&self, _mode: Mode, _index: usize, _t: f64, _x: &[f64], _u: &[f64]) -> f64 {
        1.0
    }

    /// Apply the reset of guard `index` of `mode` to `x_minus`, writing `x_plus`.
    /// The default keeps the state and the mode.
    fn reset(
        &self,
        mode: Mode,
        _index: usize,
        _t: f64,
        x_minus: &[f64],
        _u: &[f64],
        x_plus: &mut [f64],
    ) -> Jump {
        x_plus.copy_from_slice(x_minus);
        Jump::To(mode)
    }

    /// Called after every accepted integration step: a model may end the run here when it
    /// has settled somewhere no guard describes (an inverted pendulum balanced exactly).
    fn check(&self, _mode: Mode, _t: f64, _x: &[f64], _u: &[f64]) -> Option<Termination> {
        None
    }
}

/// What a flow forms from the parameters of a system and a mode alone
/// ([`HybridSystem::flow_constants`]): up to [`FlowConstants::LEN`] numbers, in an order
/// the system chooses. A fixed array, so that forming them allocates nothing and the trait
/// stays usable as `dyn HybridSystem`.
///
/// An optional per-step cache, not a limit on a system's size: it is for a system whose
/// parameters are public fields that may change between steps (the kneed walker packs 9
/// products here), so nothing can be cached in the system itself. A system with more
/// constants (a body of many joints, whose mass-matrix products grow with the square of
/// its joints, so no fixed length would do) forms them once when it is built, keeps
/// them in its own fields, and leaves this at its default. `LEN` stays 16: 32 costs the
/// walkers 0.1-0.2 % more instructions (callgrind; docs/performance.md, "Inputs without a
/// ceiling") and helps no model, and no fixed length would lift the ceiling a body of many
/// joints meets.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlowConstants(pub [f64; FlowConstants::LEN]);

impl FlowConstants {
    /// How many numbers there is room for (see [`FlowConstants`] for a system that needs
    /// more).
    pub const LEN: usize = 16;
}

/// Energy and other conserved or monitored quantities, apart from the dynamics so that
/// tests and the app can ask for them without every system having to provide them.
pub trait Invariants {
    /// Total mechanical energy (kinetic + potential) in `mode` at state `x`.
    fn energy(&self, mode: Mode, x: &[f64]) -> f64;
}

/// Write methods of [`HybridSystem`] inside an `impl HybridSystem for Wrapper` block, so
/// that a wrapper spells out only what it changes and the rest cannot drift apart:
///
/// ```text
///   delegate_hybrid_methods!(|s| inner => dim, guards, ...);
///       each named method forwards unchanged to `inner`, an expression of `s: &Self`
///   delegate_hybrid_methods!(via with => flow, flow_prepared, guard, reset, check);
///       each named method (of these five, the ones that read a state) calls the wrapper's
///       own
///       `fn with<R>(&self, mode, t, x, u, f: impl FnOnce(&Inner, &[f64], &[f64]) -> R) -> R`,
///       which hands `f` the inner system, the inner system's part of the state and the
///       input the inner system sees (a control law's, a coupling's, plus `u`)
/// ```
///
/// The methods not named keep the trait's defaults (a closed input has `input_dim` 0).
macro_rules! delegate_hybrid_methods {
    (|$s:ident| $inner:expr => $($method:ident),+ $(,)?) => {
        $($crate::hybrid::delegate_hybrid_methods!(@fn $method [to |$s| $inner]);)+
    };
    (via $with:ident => $($method:ident),+ $(,)?) => {
        $($crate::hybrid::delegate_hybrid_methods!(@fn $method [via $with]);)+
    };
    // The methods that read no state: forwarded only.
    (@fn dim [to |$s:ident| $inner:expr]) => {
        fn dim(&self) -> usize {
            let $s = self;
            $inner.dim()
        }
    };
    (@fn input_dim [to |$s:ident| $inner:expr]) => {
        fn input_dim(&self) -> usize {
            let $s = self;
            $inner.input_dim()
        }
    };
    (@fn state_name [to |$s:ident| $inner:expr]) => {
        fn state_name(&self, i: usize) -> std::borrow::Cow<'static, str> {
            let $s = self;
            $inner.state_name(i)
        }
    };
    (@fn input_name [to |$s:ident| $inner:expr]) => {
        fn input_name(&self, i: usize) -> std::borrow::Cow<'static, str> {
            let $s = self;
            $inner.input_name(i)
        }
    };
    (@fn mode_count [to |$s:ident| $inner:expr]) => {
        fn mode_count(&self) -> usize {
            let $s = self;
            $inner.mode_count()
        }
    };
    (@fn mode_name [to |$s:ident| $inner:expr]) => {
        fn mode_name(&self, mode: $crate::hybrid::Mode) -> std::borrow::Cow<'static, str> {
            let $s = self;
            $inner.mode_name(mode)
        }
    };
    (@fn flow_constants [to |$s:ident| $inner:expr]) => {
        fn flow_constants(&self, mode: $crate::hybrid::Mode) -> $crate::hybrid::FlowConstants {
            let $s = self;
            $inner.flow_constants(mode)
        }
    };
    (@fn flow_prepared $how:tt) => {
        fn flow_prepared(
            &self,
            mode: $crate::hybrid::Mode,
            k: &$crate::hybrid::FlowConstants,
            t: f64,
            x: &[f64],
            u: &[f64],
            dx: &mut [f64],
        ) {
            $crate::hybrid::delegate_hybrid_methods!(@call $how self, mode, t, x, u =>
                flow_prepared(mode, k, t, x, u, dx))
        }
    };
    (@fn guards [to |$s:ident| $inner:expr]) => {
        fn guards(&self, mode: $crate::hybrid::Mode) -> &[$crate::hybrid::GuardSpec] {
            let $s = self;
            $inner.guards(mode)
        }
    };
    // The methods of a state and an input: forwarded, or routed through the helper.
    (@fn flow $how:tt) => {
        fn flow(&self, mode: $crate::hybrid::Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
            $crate::hybrid::delegate_hybrid_methods!(@call $how self, mode, t, x, u =>
                flow(mode, t, x, u, dx))
        }
    };
    (@fn guard $how:tt) => {
        fn guard(&self, mode: $crate::hybrid::Mode, index: usize, t: f64, x: &[f64], u: &[f64]) -> f64 {
            $crate::hybrid::delegate_hybrid_methods!(@call $how self, mode, t, x, u =>
                guard(mode, index, t, x, u))
        }
    };
    (@fn reset $how:tt) => {
        fn reset(
            &self,
            mode: $crate::hybrid::Mode,
            index: usize,
            t: f64,
            x: &[f64],
            u: &[f64],
            x_plus: &mut [f64],
        ) -> $crate::hybrid::Jump {
            $crate::hybrid::delegate_hybrid_methods!(@call $how self, mode, t, x, u =>
                reset(mode, index, t, x, u, x_plus))
        }
    };
    (@fn check $how:tt) => {
        fn check(
            &self,
            mode: $crate::hybrid::Mode,
            t: f64,
            x: &[f64],
            u: &[f64],
        ) -> Option<$crate::hybrid::Termination> {
            $crate::hybrid::delegate_hybrid_methods!(@call $how self, mode, t, x, u =>
                check(mode, t, x, u))
        }
    };
    (@call [to |$s:ident| $inner:expr] $me:ident, $mode:ident, $t:ident, $x:ident, $u:ident =>
        $method:ident($($arg:ident),*)) => {{
        let $s = $me;
        $inner.$method($($arg),*)
    }};
    (@call [via $with:ident] $me:ident, $mode:ident, $t:ident, $x:ident, $u:ident =>
        $method:ident($($arg:ident),*)) => {
        $me.$with($mode, $t, $x, $u, |inner, $x, $u| inner.$method($($arg),*))
    };
}
pub(crate) use delegate_hybrid_methods;

/// Implement [`HybridSystem`] by delegating every method to an inner system:
/// `delegate_hybrid_system!([generics] Type, |s| inner)` where `inner` is an expression of
/// `s: &Self` giving the inner system (for newtype models around a composed system).
macro_rules! delegate_hybrid_system {
    ([$($generics:tt)*] $ty:ty, |$s:ident| $inner:expr) => {
        impl<$($generics)*> $crate::hybrid::HybridSystem for $ty {
            $crate::hybrid::delegate_hybrid_methods!(|$s| $inner =>
                dim, input_dim, state_name, input_name, mode_count, mode_name,
                flow, flow_constants, flow_prepared, guards, guard, reset, check);
        }
    };
}
pub(crate) use delegate_hybrid_system;

/// Implement [`Mechanical`] by delegating every method to an inner mechanical system:
/// `delegate_mechanical!(Type, |s| inner)` where `inner` is an expression of `s: &Self`
/// giving a `&impl Mechanical` (for a plant wrapped with its CPG: the wrapper's
/// coordinates, potential, actuated inputs and guards are the plant's).
macro_rules! delegate_mechanical {
    ($ty:ty, |$s:ident| $inner:expr) => {
        impl $crate::hybrid::Mechanical for $ty {
            fn dof(&self) -> usize {
                let $s = self;
                $crate::hybrid::Mechanical::dof($inner)
            }
            fn potential(&self, mode: $crate::hybrid::Mode, q: &[f64]) -> f64 {
                let $s = self;
                $crate::hybrid::Mechanical::potential($inner, mode, q)
            }
            fn potential_gradient(&self, mode: $crate::hybrid::Mode, q: &[f64], out: &mut [f64]) {
                let $s = self;
                $crate::hybrid::Mechanical::potential_gradient($inner, mode, q, out)
            }
            fn force_input(&self, k: usize) -> Option<usize> {
                let $s = self;
                $crate::hybrid::Mechanical::force_input($inner, k)
            }
            fn guards_read_forces(&self) -> bool {
                let $s = self;
                $crate::hybrid::Mechanical::guards_read_forces($inner)
            }
        }
    };
}
pub(crate) use delegate_mechanical;

delegate_hybrid_system!([S: HybridSystem + ?Sized] &S, |s| (**s));
delegate_hybrid_system!([S: HybridSystem + ?Sized] Box<S>, |s| (**s));

/// A mechanical system `M q̈ + (…) + ∇V(q) = u` whose state is `[q, q̇, extras…]`.
/// The group actions of [`crate::symmetry`] act on it.
pub trait Mechanical: HybridSystem {
    /// Number of generalised coordinates.
    fn dof(&self) -> usize;
    /// Potential energy `V(q)` (in the units the flow's forces use).
    fn potential(&self, mode: Mode, q: &[f64]) -> f64;
    /// Gradient `∇V(q)`.
    fn potential_gradient(&self, mode: Mode, q: &[f64], out: &mut [f64]);
    /// The input index through which a generalised force on coordinate `k` enters the
    /// flow (so that `u` adds to `M q̈`), or `None` if `k` is not actuated.
    fn force_input(&self, k: usize) -> Option<usize>;
    /// Whether the guards and `check` read the force inputs (a guard on a contact force
    /// would). `false` lets a controlled symmetry skip forming its torque for them: a
    /// walker's guards are geometry, and they are evaluated as often as its flow.
    fn guards_read_forces(&self) -> bool {
        true
    }
}
