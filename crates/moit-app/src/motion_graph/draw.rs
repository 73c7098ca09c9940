//! The two pictures of a motion graph: the cell map (fig 5.3), one pixel of a texture
//! per cell, and the node-link drawing (fig 5.4). Both are painted (not plotted) so a
//! click maps straight back to a cell or a node.
//!
//! ```text
//!   cell map   a domain in its node's colour, its attractor's (periodic) cells red,
//!              boundary cells (generalised mapping) paler, sinks grey; y grows upward;
//!              a 1-D map is a strip
//!   graph      nodes at their attractor states in the box (sinks along the bottom),
//!              or on a circle when two would overlap; edges labelled with shared faces
//! ```

use eframe::egui::{self, Color32, ColorImage, Pos2, Rect, Sense, Stroke, TextureOptions, pos2};
use moit_core::cellmap::{CellKind, CellMap, NodeKind};

use super::GraphResult;

/// Attractors' colours, in order of their node ids.
const ATTRACTOR_COLORS: [Color32; 8] = [
    Color32::from_rgb(90, 150, 235),
    Color32::from_rgb(110, 200, 120),
    Color32::from_rgb(235, 170, 70),
    Color32::from_rgb(170, 130, 230),
    Color32::from_rgb(80, 200, 200),
    Color32::from_rgb(230, 210, 90),
    Color32::from_rgb(230, 120, 180),
    Color32::from_rgb(170, 130, 90),
];
/// An attractor's own cells.
const PERIODIC_COLOR: Color32 = Color32::from_rgb(215, 35, 35);
/// Where the run is.
const RUN_COLOR: Color32 = Color32::from_rgb(255, 240, 120);
/// Height of a 1-D map's strip (points).
const STRIP_HEIGHT: f32 = 48.0;

/// The colour of a node: attractors in turn from [`ATTRACTOR_COLORS`], sinks in greys.
pub(super) fn node_color(map: &CellMap, node: usize) -> Color32 {
    let Some(n) = map.nodes.get(node) else {
        return Color32::BLACK;
    };
    match n.kind {
        NodeKind::Fall => Color32::from_gray(70),
        NodeKind::Escape => Color32::from_gray(120),
        NodeKind::Outside => Color32::from_gray(170),
        NodeKind::Error => Color32::from_gray(35),
        _ => {
            let k = map.nodes[..node]
                .iter()
                .filter(|m| m.kind.is_attractor())
                .count();
            ATTRACTOR_COLORS[k % ATTRACTOR_COLORS.len()]
        }
    }
}

/// One pixel per cell (the first axis across, the second up).
fn cell_image(map: &CellMap) -> ColorImage {
    let axes = map.grid.axes();
    let (w, h) = (axes[0].n, axes.get(1).map_or(1, |a| a.n));
    let mut pixels = vec![Color32::BLACK; w * h];
    for (id, cell) in map.cells.iter().enumerate() {
        let c = map.grid.coords(id);
        let row = h - 1 - if h > 1 { c[1] } else { 0 };
        let base = node_color(map, cell.node as usize);
        pixels[row * w + c[0]] = if cell.kind == CellKind::Periodic {
            PERIODIC_COLOR
        } else if cell.boundary {
            base.lerp_to_gamma(Color32::WHITE, 0.55)
        } else {
            base
        };
    }
    ColorImage::new([w, h], pixels)
}

/// The rectangle of the box on screen: `size` wide, square for a 2-D map (a strip for
/// a 1-D one).
fn box_rect(ui: &mut egui::Ui, map: &CellMap, size: f32) -> (egui::Response, egui::Painter) {
    let height = if map.grid.dim() == 1 {
        STRIP_HEIGHT
    } else {
        size
    };
    ui.allocate_painter(egui::vec2(size, height), Sense::click())
}

/// A point of the box (box coordinates) on screen, and back.
fn to_screen(map: &CellMap, rect: Rect, p: &[f64]) -> Pos2 {
    let axes = map.grid.axes();
    let fx = (p[0] - axes[0].lo) / (axes[0].hi - axes[0].lo);
    let fy = match (axes.get(1), p.get(1)) {
        (Some(a), Some(v)) => (v - a.lo) / (a.hi - a.lo),
        _ => 0.5,
    };
    pos2(
        rect.left() + fx as f32 * rect.width(),
        rect.bottom() - fy as f32 * rect.height(),
    )
}

fn to_box(map: &CellMap, rect: Rect, pos: Pos2) -> Vec<f64> {
    let fx = f64::from((pos.x - rect.left()) / rect.width());
    let fy = f64::from((rect.bottom() - pos.y) / rect.height());
    map.grid
        .axes()
        .iter()
        .zip([fx, fy])
        .map(|(a, f)| a.lo + f.clamp(0.0, 1.0) * (a.hi - a.lo))
        .collect()
}

/// The cell map, with the run's point; returns the point of the box clicked.
pub(super) fn cell_map(
    ui: &mut egui::Ui,
    texture: &mut Option<egui::TextureHandle>,
    result: &GraphResult,
    run: Option<&[f64]>,
    size: f32,
) -> Option<Vec<f64>> {
    let map = &result.map;
    let tex = texture.get_or_insert_with(|| {
        ui.ctx().load_texture(
            "motion-graph-cells",
            cell_image(map),
            TextureOptions::NEAREST,
        )
    });
    let (response, painter) = box_rect(ui, map, size);
    let rect = response.rect;
    let uv = Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0));
    painter.image(tex.id(), rect, uv, Color32::WHITE);
    if let Some(p) = run {
        painter.circle(
            to_screen(map, rect, p),
            4.0,
            RUN_COLOR,
            Stroke::new(1.0, Color32::BLACK),
        );
    }
    let axes = map.grid.axes();
    let font = egui::FontId::proportional(11.0);
    let text = ui.visuals().text_color();
    painter.text(
        rect.left_bottom(),
        egui::Align2::LEFT_TOP,
        format!("{} {}", axes[0].key, axes[0].lo),
        font.clone(),
        text,
    );
    painter.text(
        rect.right_bottom(),
        egui::Align2::RIGHT_TOP,
        format!("{}", axes[0].hi),
        font.clone(),
        text,
    );
    if let Some(a) = axes.get(1) {
        painter.text(
            rect.left_top(),
            egui::Align2::LEFT_BOTTOM,
            format!("{} {}", a.key, a.hi),
            font,
            text,
        );
    }
    let hover = response.hover_pos().map(|pos| to_box(map, rect, pos));
    let click = response
        .interact_pointer_pos()
        .filter(|_| response.clicked())
        .map(|pos| to_box(map, rect, pos));
    if let Some(c) = hover.as_ref().and_then(|p| map.grid.cell_of(p)) {
        {
            let cell = &map.cells[c];
            let label = map
                .nodes
                .get(cell.node as usize)
                .map_or("?", |n| n.label.as_str());
            response.on_hover_text(format!(
                "{label}: {} cell, {} steps (click: start a run here)",
                cell.kind.name(),
                cell.steps
            ));
        }
    }
    click
}

/// Where each node sits in `[0, 1]²` (y down): attractors at their states in the box,
/// sinks and stateless nodes along the bottom; on a circle if two come too close.
fn layout(map: &CellMap) -> Vec<Pos2> {
    let axes = map.grid.axes();
    let unit = |a: &moit_core::cellmap::CellAxis, v: f64| {
        ((v - a.lo) / (a.hi - a.lo)).clamp(0.0, 1.0) as f32
    };
    let bottom: Vec<usize> = (0..map.nodes.len())
        .filter(|&i| map.nodes[i].state.is_none() || !map.nodes[i].kind.is_attractor())
        .collect();
    let mut pos: Vec<Pos2> = map
        .nodes
        .iter()
        .enumerate()
        .map(
            |(i, n)| match (&n.state, bottom.iter().position(|&b| b == i)) {
                (Some(s), None) => {
                    let x = 0.1 + 0.8 * unit(&axes[0], s[0]);
                    let y = axes
                        .get(1)
                        .zip(s.get(1))
                        .map_or(0.4, |(a, v)| 0.75 - 0.65 * unit(a, *v));
                    pos2(x, y)
                }
                (_, k) => pos2(
                    (k.unwrap_or(0) as f32 + 1.0) / (bottom.len() as f32 + 1.0),
                    0.92,
                ),
            },
        )
        .collect();
    let crowded = (0..pos.len()).any(|i| (0..i).any(|j| pos[i].distance(pos[j]) < 0.12));
    if crowded {
        let n = pos.len().max(1) as f32;
        for (i, p) in pos.iter_mut().enumerate() {
            let a = std::f32::consts::TAU * i as f32 / n - std::f32::consts::FRAC_PI_2;
            *p = pos2(0.5 + 0.38 * a.cos(), 0.5 + 0.38 * a.sin());
        }
    }
    pos
}

/// The node-link drawing, the run's node ringed; returns the node clicked.
pub(super) fn node_link(
    ui: &mut egui::Ui,
    result: &GraphResult,
    current: Option<usize>,
    size: f32,
) -> Option<usize> {
    let map = &result.map;
    let (response, painter) = ui.allocate_painter(egui::vec2(size, size), Sense::click());
    let rect = response.rect;
    let at = |p: Pos2| rect.min + egui::vec2(p.x * rect.width(), p.y * rect.height());
    let pos: Vec<Pos2> = layout(map).into_iter().map(at).collect();
    let text = ui.visuals().text_color();
    let font = egui::FontId::proportional(11.0);
    for e in &map.edges {
        let (a, b) = (pos[e.a], pos[e.b]);
        painter.line_segment([a, b], Stroke::new(1.5, Color32::from_gray(150)));
        if e.shared_faces > 0 {
            painter.text(
                a.lerp(b, 0.5),
                egui::Align2::CENTER_CENTER,
                e.shared_faces.to_string(),
                font.clone(),
                text,
            );
        }
    }
    let total = map.cells.len().max(1) as f32;
    let radius = |i: usize| 7.0 + 16.0 * (map.nodes[i].cells as f32 / total).sqrt();
    for (i, n) in map.nodes.iter().enumerate() {
        let outline = if current == Some(i) {
            Stroke::new(3.0, RUN_COLOR)
        } else {
            Stroke::new(1.0, Color32::BLACK)
        };
        painter.circle(pos[i], radius(i), node_color(map, i), outline);
        let below = pos[i] + egui::vec2(0.0, radius(i) + 2.0);
        painter.text(
            below,
            egui::Align2::CENTER_TOP,
            format!("{} ({})", n.label, n.cells),
            font.clone(),
            text,
        );
    }
    let click = response
        .interact_pointer_pos()
        .filter(|_| response.clicked())?;
    (0..pos.len()).find(|&i| pos[i].distance(click) <= radius(i) + 3.0)
}
