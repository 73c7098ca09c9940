//! The water (resistive-force theory): being written; a still body until it lands.

use crate::Error;

/// Resistive-force water on a chain of links.
#[derive(Debug, Clone, PartialEq)]
pub struct Water {
    /// Link length (m).
    pub link: f64,
    /// Axial drag per unit length.
    pub c_axial: f64,
    /// Lateral drag per unit length.
    pub c_lateral: f64,
}

impl Water {
    /// The water of a chain of `joints + 1` links.
    pub fn new(joints: usize, body_length: f64, c_axial: f64, c_lateral: f64) -> Result<Self, Error> {
        Ok(Self { link: body_length / (joints + 1) as f64, c_axial, c_lateral })
    }
    /// The body's velocity.
    pub fn body_velocity(&self, _q: &[f64], _q_dot: &[f64], _psi: f64) -> [f64; 3] {
        [0.0; 3]
    }
    /// The spine.
    pub fn spine(&self, _q: &[f64], x: f64, y: f64, _psi: f64, out: &mut Vec<[f64; 2]>) {
        out.clear();
        out.push([x, y]);
    }
}
