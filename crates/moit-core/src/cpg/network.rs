//! A network of Matsuoka oscillators: one per joint of a many-joint body (thesis 8.4).
//!
//! ```text
//!   oscillator i:  the Matsuoka flow of cell i with input
//!                  u_i = e_i + Σ_j w_ij ( cos φ_ij y_j - sin φ_ij ẏ_j / ω )
//!   y_j = h_o,j ([s1_j]⁺ - [s2_j]⁺)      the output of cell j
//!   e_i                                  the external input (the network's input i)
//!   state  [s1, l1, s2, l2] per cell, cell after cell (4 N)
//! ```
//!
//! **The coupling** is optional ([`Network::with_links`]): `w_ij` says how strongly cell
//! `j` drives cell `i`, and the phase bias `φ_ij` delays what cell `i` sees by `φ_ij / ω`
//! seconds of cell `j`'s output. The delay is taken to first harmonic order,
//! `y(t - φ/ω) ≈ cos φ y(t) - sin φ ẏ(t)/ω` (exact for a sinusoid of angular frequency `ω`),
//! so no delay line enters the state; `ẏ_j` is the output's rate along cell `j`'s own flow
//! with its external input (the coupled part of its input is left out, which keeps the
//! rate explicit: one extra pass over the cells, and only when links are set).
//!
//! **The time shift** is the network's group action (thesis 4.1.4, 8.4): cells with the
//! same parameters and no links share one limit cycle, and a cell's phase on it is moved
//! by flowing that cell alone ([`Network::advance`]). The fish's joints are differentiated
//! by nothing else (`models::Fish`, which advances a joint with its spring).
//!
//! ```
//! use moit_core::cpg::{Matsuoka, Network};
//! use moit_core::hybrid::HybridSystem;
//!
//! let net = Network::uniform(Matsuoka::default(), 8).unwrap();
//! assert_eq!((net.dim(), net.input_dim(), net.len()), (32, 8, 8));
//! assert_eq!(net.state_name(4), "s1_1".to_string());
//! // Linked in a ring, each cell driven by its neighbour a quarter period late:
//! let ring = net.clone().with_links(8, |i, j| {
//!     if (i + 7) % 8 == j { (0.5, std::f64::consts::FRAC_PI_2) } else { (0.0, 0.0) }
//! }, 2.0 * std::f64::consts::PI).unwrap();
//! assert!(ring.links().is_some());
//! ```

use std::borrow::Cow;

use super::Matsuoka;
use crate::Error;
use crate::hybrid::{HybridSystem, Mode};
use crate::sim::{SimOptions, Simulation};

/// The couplings of a [`Network`]: weights and phase biases, row `i` (the driven cell),
/// column `j` (the driving one), row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Links {
    /// `w_ij` at `i * n + j`.
    pub weights: Vec<f64>,
    /// `φ_ij` (rad) at `i * n + j`.
    pub phase_bias: Vec<f64>,
    /// The angular frequency `ω` (rad/s) a phase bias is converted to a delay with.
    pub omega: f64,
}

/// `N` Matsuoka oscillators with their own inputs and outputs, optionally linked.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    cells: Vec<Matsuoka>,
    links: Option<Links>,
}

impl Network {
    /// `n` cells with the same parameters and no links (the thesis's fish: "the 8 CPG have
    /// the same parameters, but have different initial positions"). `n ≥ 1`.
    pub fn uniform(cell: Matsuoka, n: usize) -> Result<Self, Error> {
        Self::new(vec![cell; n])
    }

    /// The cells as given, no links.
    pub fn new(cells: Vec<Matsuoka>) -> Result<Self, Error> {
        if cells.is_empty() {
            return Err(Error::OutOfRange {
                field: "network.cells".into(),
                value: 0.0,
                range: "[1, inf) cells".into(),
            });
        }
        Ok(Self { cells, links: None })
    }

    /// Link the cells: `link(i, j) = (w_ij, φ_ij)` for the `n × n` pairs (`n` must be the
    /// number of cells), a phase bias turned into a delay at angular frequency `omega`.
    pub fn with_links(
        mut self,
        n: usize,
        link: impl Fn(usize, usize) -> (f64, f64),
        omega: f64,
    ) -> Result<Self, Error> {
        if n != self.cells.len() {
            return Err(Error::Invalid {
                field: "network.links".into(),
                message: format!("{n} x {n} links for {} cells", self.cells.len()),
            });
        }
        if !(omega.is_finite() && omega > 0.0) {
            return Err(Error::OutOfRange {
                field: "network.omega".into(),
                value: omega,
                range: "(0, inf) rad/s".into(),
            });
        }
        let mut weights = Vec::with_capacity(n * n);
        let mut phase_bias = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let (w, phi) = link(i, j);
                if !(w.is_finite() && phi.is_finite()) {
                    return Err(Error::Invalid {
                        field: format!("network.links[{i}][{j}]"),
                        message: format!("weight {w} and phase bias {phi} must be finite"),
                    });
                }
                weights.push(w);
                phase_bias.push(phi);
            }
        }
        let any = weights.iter().any(|w| *w != 0.0);
        self.links = any.then_some(Links {
            weights,
            phase_bias,
            omega,
        });
        Ok(self)
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there are no cells (never: a network has at least one).
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The cells.
    pub fn cells(&self) -> &[Matsuoka] {
        &self.cells
    }

    /// The links, if any weight is non-zero.
    pub fn links(&self) -> Option<&Links> {
        self.links.as_ref()
    }

    /// The same network with every cell replaced by `f(cell)` (an adjoint transformation,
    /// a gain change), the links kept.
    pub fn map_cells(
        &self,
        f: impl Fn(&Matsuoka) -> Result<Matsuoka, Error>,
    ) -> Result<Self, Error> {
        let cells = self.cells.iter().map(f).collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            cells,
            links: self.links.clone(),
        })
    }

    /// The output `y_i` of cell `i` at network state `x`.
    pub fn output(&self, x: &[f64], i: usize) -> f64 {
        self.cells[i].output(&x[4 * i..4 * i + 4])
    }

    /// Move cell `i` along its own flow by `seconds ≥ 0` with external input `input(t)`
    /// held by the caller's model (here: none, a free cell): the time-shift action on one
    /// cell. The cell runs alone, so this is exact for unlinked cells without input.
    pub fn advance(
        &self,
        x: &mut [f64],
        i: usize,
        seconds: f64,
        options: SimOptions,
    ) -> Result<(), Error> {
        let cell = &self.cells[i];
        let block = &mut x[4 * i..4 * i + 4];
        advance_system(cell, block, seconds, options)
    }

    /// The summed link input of cell `i`, from the outputs `y` and rates `y_rate`.
    fn link_input(&self, links: &Links, i: usize, y: &[f64], y_rate: &[f64]) -> f64 {
        let n = self.cells.len();
        let row = i * n..(i + 1) * n;
        let w = &links.weights[row.clone()];
        let phi = &links.phase_bias[row];
        let mut sum = 0.0;
        for j in 0..n {
            if w[j] != 0.0 {
                sum += w[j] * (phi[j].cos() * y[j] - phi[j].sin() * y_rate[j] / links.omega);
            }
        }
        sum
    }
}

/// Flow `system` (one mode, no input) from `x` for `seconds ≥ 0`, in place: a time shift
/// of an autonomous block along its own solution.
pub fn advance_system<S: HybridSystem>(
    system: &S,
    x: &mut [f64],
    seconds: f64,
    options: SimOptions,
) -> Result<(), Error> {
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(Error::OutOfRange {
            field: "time shift".into(),
            value: seconds,
            range: "[0, inf) s (a delay is an advance by the period minus it)".into(),
        });
    }
    if seconds == 0.0 {
        return Ok(());
    }
    let mut sim = Simulation::new(system, 0, x, options)?;
    sim.run_until(seconds, &mut ());
    if sim.time() < seconds {
        return Err(Error::Invalid {
            field: "time shift".into(),
            message: format!("the block stopped at {} s of {seconds} s", sim.time()),
        });
    }
    x.copy_from_slice(sim.state());
    Ok(())
}

impl HybridSystem for Network {
    fn dim(&self) -> usize {
        4 * self.cells.len()
    }
    fn input_dim(&self) -> usize {
        self.cells.len()
    }
    fn state_name(&self, i: usize) -> Cow<'static, str> {
        format!("{}_{}", ["s1", "l1", "s2", "l2"][i % 4], i / 4).into()
    }
    fn input_name(&self, i: usize) -> Cow<'static, str> {
        format!("u_i_{i}").into()
    }
    fn mode_name(&self, _mode: Mode) -> Cow<'static, str> {
        "oscillating".into()
    }
    fn flow(&self, mode: Mode, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let n = self.cells.len();
        for (i, cell) in self.cells.iter().enumerate() {
            let b = 4 * i..4 * i + 4;
            let e = u.get(i).copied().unwrap_or(0.0);
            cell.flow(mode, t, &x[b.clone()], &[e], &mut dx[b]);
        }
        let Some(links) = &self.links else {
            return;
        };
        // Outputs and their rates along the unlinked flow just formed; then each linked
        // cell's flow again with its link input added to the external one (the cell's
        // gain h_i applies to both).
        crate::compose::with_scratch(n, |y| {
            crate::compose::with_scratch(n, |y_rate| {
                for (i, cell) in self.cells.iter().enumerate() {
                    let (s, d) = (&x[4 * i..4 * i + 4], &dx[4 * i..4 * i + 4]);
                    y[i] = cell.output(s);
                    let d1 = if s[0] > 0.0 { d[0] } else { 0.0 };
                    let d2 = if s[2] > 0.0 { d[2] } else { 0.0 };
                    y_rate[i] = cell.h_o * (d1 - d2);
                }
                for (i, cell) in self.cells.iter().enumerate() {
                    let link = self.link_input(links, i, y, y_rate);
                    if link == 0.0 {
                        continue;
                    }
                    let b = 4 * i..4 * i + 4;
                    let e = u.get(i).copied().unwrap_or(0.0);
                    cell.flow(mode, t, &x[b.clone()], &[e + link], &mut dx[b]);
                }
            })
        });
    }
}
