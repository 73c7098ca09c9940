//! Composition: a system under a control law is again a hybrid system.
//!
//! [`Controlled`] closes a plant's input with a feedback law `u = k(mode, t, x)`: the
//! result has no inputs, the plant's modes, guards and resets, and can be simulated,
//! analysed and wrapped again. [`Coupled`] joins a plant and an oscillator (any
//! one-mode system with inputs, such as a CPG) through a [`Coupling`]: the oscillator's
//! input is a function of the plant's state, the plant's input a function of both. The
//! coupled state is `[plant state, oscillator state]`, the modes, guards and resets are
//! the plant's (the oscillator's state passes through jumps unchanged), and the coupled
//! system's inputs are the plant's, added to what the coupling applies (so a controller,
//! such as a group action's torque, can act beside the oscillator).
//!
//! The wrappers take any number of inputs: the inputs they form in every evaluation stay
//! on the stack up to 16 (every walker) and go to the heap beyond (a many-jointed body).
//!
//! ```text
//!   ẋ_p = f_p(x_p, u_p),   u_p = D(x_p, x_o)          (the plant, driven by the oscillator)
//!   ẋ_o = f_o(x_o, u_o),   u_o = H(x_p)               (the oscillator, fed by the plant)
//! ```
//!
//! ```
//! use moit_core::compose::Controlled;
//! use moit_core::hybrid::HybridSystem;
//! use moit_core::models::MassSpring;
//!
//! // Viscous damping as a control law: u = -0.5 q̇ turns the spring into a damped one.
//! let damped = Controlled::new(MassSpring { m: 1.0, k: 1.0 }, |_m, _t, x: &[f64], u: &mut [f64]| {
//!     u[0] = -0.5 * x[1];
//! }).unwrap();
//! let mut dx = [0.0; 2];
//! damped.flow(0, 0.0, &[0.0, 1.0], &[], &mut dx);
//! assert_eq!(dx, [1.0, -0.5]);
//! ```

use std::borrow::Cow;

use crate::Error;
use crate::hybrid::{FlowConstants, HybridSystem, Jump, Mode, delegate_hybrid_methods};

/// How many numbers [`with_scratch`] keeps on the stack; more go to the heap. A walker
/// has 2-4 inputs, a fish or a 20-joint body more: both work, the small ones allocate
/// nothing.
pub(crate) const STACK_INPUTS: usize = 16;

/// Call `f` with `n` zeroed numbers of scratch space: an input or a gradient a wrapper
/// forms in every flow evaluation. Up to [`STACK_INPUTS`] live on the stack, so the
/// common small system pays no allocation; a larger one gets a `Vec`, so no system is
/// refused for its size.
#[inline(always)]
pub(crate) fn with_scratch<R>(n: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    let mut stack = [0.0; STACK_INPUTS];
    // An empty `Vec` does not allocate; one call of `f` for both cases keeps the closure
    // inlined once.
    let mut heap = Vec::new();
    let buf: &mut [f64] = if n <= STACK_INPUTS {
        &mut stack[..n]
    } else {
        heap.resize(n, 0.0);
        &mut heap
    };
    f(buf)
}

/// A feedback law writing the plant input `u` from the state.
pub trait ControlLaw {
    /// Write `u = k(mode, t, x)`.
    fn control(&self, mode: Mode, t: f64, x: &[f64], u: &mut [f64]);
}

impl<F: Fn(Mode, f64, &[f64], &mut [f64])> ControlLaw for F {
    fn control(&self, mode: Mode, t: f64, x: &[f64], u: &mut [f64]) {
        self(mode, t, x, u)
    }
}

/// A plant whose input is given by a control law.
#[derive(Debug, Clone)]
pub struct Controlled<S, L> {
    /// The controlled system.
    pub plant: S,
    /// The feedback law.
    pub law: L,
}

impl<S: HybridSystem, L: ControlLaw> Controlled<S, L> {
    /// Close `plant`'s input with `law`, of any number of inputs. Never fails today; a
    /// `Result` like the other wrappers' constructors, so that a check can join without
    /// changing every caller.
    pub fn new(plant: S, law: L) -> Result<Self, Error> {
        Ok(Self { plant, law })
    }

    /// The plant, the state and the law's input, for [`delegate_hybrid_methods`]'s `via`
    /// (the closed system has no input of its own, so `_u` is empty).
    fn with_u<R>(
        &self,
        mode: Mode,
        t: f64,
        x: &[f64],
        _u: &[f64],
        f: impl FnOnce(&S, &[f64], &[f64]) -> R,
    ) -> R {
        with_scratch(self.plant.input_dim(), |u| {
            self.law.control(mode, t, x, u);
            f(&self.plant, x, u)
        })
    }
}

impl<S: HybridSystem, L: ControlLaw> HybridSystem for Controlled<S, L> {
    delegate_hybrid_methods!(|s| s.plant =>
        dim, state_name, mode_count, mode_name, flow_constants, guards);
    delegate_hybrid_methods!(via with_u => flow, flow_prepared, guard, reset, check);
}

/// How a plant and an oscillator drive each other.
pub trait Coupling {
    /// The oscillator's input from the plant's state: `u_o = H(t, x_p)`.
    fn oscillator_input(&self, t: f64, plant: &[f64], u_o: &mut [f64]);
    /// The plant's input from both states: `u_p = D(t, x_p, x_o)`.
    fn plant_input(&self, t: f64, plant: &[f64], oscillator: &[f64], u_p: &mut [f64]);
}

/// A plant coupled to an oscillator; again a hybrid system, with no inputs.
#[derive(Debug, Clone)]
pub struct Coupled<P, O, C> {
    /// The mechanical system (its modes, guards and resets are the coupled system's).
    pub plant: P,
    /// The oscillator (one mode; its guards are ignored).
    pub oscillator: O,
    /// The coupling.
    pub coupling: C,
}

impl<P: HybridSystem, O: HybridSystem, C: Coupling> Coupled<P, O, C> {
    /// Couple `plant` and `oscillator`, of any number of inputs. Never fails today; a
    /// `Result` like the other wrappers' constructors, so that a check can join without
    /// changing every caller.
    pub fn new(plant: P, oscillator: O, coupling: C) -> Result<Self, Error> {
        Ok(Self {
            plant,
            oscillator,
            coupling,
        })
    }

    fn split<'a>(&self, x: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        x.split_at(self.plant.dim())
    }

    /// The plant's input: the coupling's, plus the coupled system's own input `u_ext`
    /// (which passes through to the plant, so a controller can act beside the CPG).
    fn with_up<R>(&self, t: f64, x: &[f64], u_ext: &[f64], f: impl FnOnce(&[f64]) -> R) -> R {
        let (xp, xo) = self.split(x);
        with_scratch(self.plant.input_dim(), |u| {
            self.coupling.plant_input(t, xp, xo, u);
            for (a, b) in u.iter_mut().zip(u_ext) {
                *a += b;
            }
            f(u)
        })
    }

    /// The plant, its part of the state and its input, for [`delegate_hybrid_methods`]'s
    /// `via`.
    fn with_plant<R>(
        &self,
        _mode: Mode,
        t: f64,
        x: &[f64],
        u_ext: &[f64],
        f: impl FnOnce(&P, &[f64], &[f64]) -> R,
    ) -> R {
        let (xp, _) = self.split(x);
        self.with_up(t, x, u_ext, |u| f(&self.plant, xp, u))
    }
}

impl<P: HybridSystem, O: HybridSystem, C: Coupling> HybridSystem for Coupled<P, O, C> {
    delegate_hybrid_methods!(|s| s.plant =>
        input_dim, input_name, mode_count, mode_name, flow_constants, guards);
    delegate_hybrid_methods!(via with_plant => guard, check);
    fn dim(&self) -> usize {
        self.plant.dim() + self.oscillator.dim()
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        let n = self.plant.dim();
        if i < n {
            self.plant.state_name(i)
        } else {
            format!("osc_{}", self.oscillator.state_name(i - n)).into()
        }
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u_ext: &[f64], dx: &mut [f64]) {
        self.flow_prepared(mode, &self.flow_constants(mode), t, x, u_ext, dx)
    }
    fn flow_prepared(
        &self,
        mode: Mode,
        k: &FlowConstants,
        t: f64,
        x: &[f64],
        u_ext: &[f64],
        dx: &mut [f64],
    ) {
        let n = self.plant.dim();
        let (xp, xo) = self.split(x);
        let (dxp, dxo) = dx.split_at_mut(n);
        self.with_up(t, x, u_ext, |u| {
            self.plant.flow_prepared(mode, k, t, xp, u, dxp)
        });
        with_scratch(self.oscillator.input_dim(), |uo| {
            self.coupling.oscillator_input(t, xp, uo);
            self.oscillator.flow(0, t, xo, uo, dxo);
        });
    }
    fn reset(
        &self,
        mode: Mode,
        index: usize,
        t: f64,
        x: &[f64],
        u_ext: &[f64],
        xp_out: &mut [f64],
    ) -> Jump {
        let n = self.plant.dim();
        let (xp, xo) = self.split(x);
        let (out_p, out_o) = xp_out.split_at_mut(n);
        out_o.copy_from_slice(xo);
        self.with_up(t, x, u_ext, |u| {
            self.plant.reset(mode, index, t, xp, u, out_p)
        })
    }
}

/// A sinusoid as a 2-state system: `q̈ = -ω² q + u` (a unit mass on a spring of stiffness
/// `ω²`, state `[q, q̇]`, input `[force]`). The source that drives an oscillator with a
/// sine ([`crate::cpg::Matsuoka::driven`]) without reaching up to the models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// `ω²` (rad²/s²).
    pub omega_squared: f64,
}

impl Sinusoid {
    /// The sinusoid of angular frequency `omega` (rad/s).
    pub fn new(omega: f64) -> Self {
        Self {
            omega_squared: omega * omega,
        }
    }
}

impl HybridSystem for Sinusoid {
    fn dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        1
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        ["q", "q_dot"][i].into()
    }
    fn input_name(&self, _i: usize) -> Cow<'static, str> {
        "force".into()
    }
    fn flow(&self, _mode: Mode, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let force = u.first().copied().unwrap_or(0.0);
        dx[0] = x[1];
        // The unit mass divides exactly: the same numbers as a mass-spring with m = 1.
        dx[1] = force - self.omega_squared * x[0];
    }
}
