//! The coloured cell map of `moit graph --png` (thesis fig 5.3): each node's domain in
//! its own colour, its attractor's cells in red, boundary cells darker, the sinks grey;
//! a 1-D map is a strip.

use std::path::Path;

use moit_core::cellmap::{CellMap, NodeKind};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{self, Figure, plot_error};

/// The colours of attractor domains, in node order (light, so red attractors show).
const DOMAINS: [RGBColor; 8] = [
    RGBColor(120, 170, 230),
    RGBColor(140, 210, 140),
    RGBColor(240, 200, 110),
    RGBColor(200, 150, 220),
    RGBColor(120, 210, 210),
    RGBColor(230, 160, 140),
    RGBColor(190, 190, 120),
    RGBColor(160, 160, 230),
];

/// The colour of a node's domain.
pub fn node_color(map: &CellMap, node: usize) -> RGBColor {
    match map.nodes[node].kind {
        NodeKind::Fall => RGBColor(90, 90, 90),
        NodeKind::Escape => RGBColor(150, 150, 150),
        NodeKind::Outside => RGBColor(200, 200, 200),
        NodeKind::Error => RGBColor(30, 30, 30),
        _ => {
            let attractors = map.nodes[..node]
                .iter()
                .filter(|n| n.kind.is_attractor())
                .count();
            DOMAINS[attractors % DOMAINS.len()]
        }
    }
}

struct Picture<'a> {
    map: &'a CellMap,
    title: String,
}

impl Figure for Picture<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let grid = &self.map.grid;
        let ax = grid.axes();
        let (x0, x1) = (ax[0].lo, ax[0].hi);
        let (y0, y1, ykey) = match ax.get(1) {
            Some(a) => (a.lo, a.hi, a.key.as_str()),
            None => (0.0, 1.0, ""),
        };
        let mut chart = figure::axes(
            root,
            (&self.title, 22),
            [&ax[0].key, ykey],
            (x0, x1),
            (y0, y1),
            false,
        )?;
        let periodic_red = RGBColor(210, 20, 20);
        chart
            .draw_series((0..grid.len()).map(|c| {
                let cell = &self.map.cells[c];
                let k = grid.coords(c);
                let (wx, lx) = (ax[0].width(), ax[0].lo + k[0] as f64 * ax[0].width());
                let (wy, ly) = match ax.get(1) {
                    Some(a) => (a.width(), a.lo + k[1] as f64 * a.width()),
                    None => (1.0, 0.0),
                };
                let base = node_color(self.map, cell.node as usize);
                let color = if self.map.nodes[cell.node as usize]
                    .attractor_cells
                    .binary_search(&c)
                    .is_ok()
                {
                    periodic_red
                } else if cell.boundary {
                    RGBColor(base.0 / 2, base.1 / 2, base.2 / 2)
                } else {
                    base
                };
                Rectangle::new([(lx, ly), (lx + wx, ly + wy)], color.filled())
            }))
            .map_err(plot_error)?;
        let entries = (self.map.nodes.iter().enumerate())
            .map(|(i, n)| {
                (
                    format!("{} ({} cells)", n.label, n.cells),
                    node_color(self.map, i),
                )
            })
            .collect();
        figure::legend(&mut chart, entries)
    }
}

/// Draw the map into `path` (PNG or SVG).
pub fn save(path: &Path, scenario: &str, map: &CellMap) -> anyhow::Result<()> {
    if map.grid.dim() > 2 {
        anyhow::bail!(
            "--png: a cell map of {} axes cannot be drawn (1 or 2)",
            map.grid.dim()
        );
    }
    let title = format!("motion graph cells: {scenario} (attractor cells red)");
    let size = if map.grid.dim() == 1 {
        (900, 300)
    } else {
        (900, 800)
    };
    figure::save(path, "--png", size, &Picture { map, title })
}
