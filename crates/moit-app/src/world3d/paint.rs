//! A [`Scene`] drawn through a [`Camera`] with egui's painter: the ground grid first,
//! then the footprints, the path (with its shadow on the ground), and the character's
//! segments and discs sorted back to front by their depth from the camera.

use eframe::egui::{Color32, Painter, Pos2, Shape, Stroke, pos2};
use moit_core::glam::{Vec2, Vec3};
use moit_core::pose::Role;

use super::camera::Camera;
use super::{Scene, Side};
use crate::ui::{TRAJECTORY_RGB, role_style};

/// Length and width of a drawn footprint (metres).
const PRINT_SIZE: (f32, f32) = (0.09, 0.04);
/// Pieces of each grid line (each faded by its distance from the grid's centre).
const GRID_PIECES: usize = 8;
/// Most grid lines each way (the step grows to keep within it).
const GRID_LINES: i32 = 12;

/// How many shapes of each kind a view handed to the painter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Grid pieces.
    pub grid: usize,
    /// Footprints.
    pub footprints: usize,
    /// Points of the path.
    pub path: usize,
    /// The character's segments.
    pub segments: usize,
    /// The character's discs.
    pub discs: usize,
}

/// What a view draws besides the character.
#[derive(Debug, Clone, Copy)]
pub struct Layers {
    /// Half the side of the ground grid (metres); 0: none.
    pub grid_reach: f32,
    /// The grid's centre on the ground (None: under the focus).
    pub grid_centre: Option<Vec2>,
    /// The footprints.
    pub footprints: bool,
    /// The hip's path, and its shadow on the ground.
    pub path: bool,
    /// An arrow along the heading.
    pub heading: bool,
}

fn pos(v: Vec2) -> Pos2 {
    pos2(v.x, v.y)
}

/// `color` with alpha `a` (0..=1).
fn faded(color: Color32, a: f32) -> Color32 {
    let a = (a.clamp(0.0, 1.0) * 255.0) as u8;
    Color32::from_rgba_unmultiplied(color.r(), color.g(), color.b(), a)
}

/// Draw `scene` through `camera` with `layers`; what was drawn.
pub fn paint(painter: &Painter, camera: &Camera, scene: &Scene, layers: Layers) -> Counts {
    let mut counts = Counts::default();
    if layers.grid_reach > 0.0 {
        let centre = layers.grid_centre.unwrap_or(scene.focus.truncate());
        counts.grid = grid(painter, camera, scene, centre, layers.grid_reach);
    }
    for s in scene.segments.iter().filter(|s| s.role == Role::Ground) {
        let (color, width) = role_style(s.role);
        if let Some((ends, _)) = camera.project_segment(s.a, s.b) {
            painter.line_segment(ends.map(pos), Stroke::new(width, color));
        }
    }
    if layers.footprints {
        counts.footprints = footprints(painter, camera, scene);
    }
    if layers.path {
        counts.path = path(painter, camera, scene);
    }
    if layers.heading {
        heading_arrow(painter, camera, scene);
    }
    let (segments, discs) = character(painter, camera, scene);
    counts.segments = segments;
    counts.discs = discs;
    counts
}

/// Grid step (metres) for a view showing `ppm` points per metre at the focus.
pub fn grid_step(ppm: f32) -> f32 {
    if ppm > 120.0 {
        0.25
    } else if ppm > 40.0 {
        0.5
    } else if ppm > 12.0 {
        1.0
    } else {
        5.0
    }
}

/// A square grid on the ground plane around `centre`, fixed in the world (motion shows
/// while the cameras follow), fading with the distance from the centre; at most
/// [`GRID_LINES`] lines each way of [`GRID_PIECES`] pieces each.
fn grid(painter: &Painter, camera: &Camera, scene: &Scene, centre: Vec2, reach: f32) -> usize {
    let depth = camera.to_camera(scene.focus).z;
    let mut step = grid_step(camera.scale_at(1.0, depth));
    while reach / step > GRID_LINES as f32 {
        step *= 2.0;
    }
    let lines = (reach / step).ceil() as i32;
    let (cx, cy) = (
        (centre.x / step).round() * step,
        (centre.y / step).round() * step,
    );
    let z = scene.ground;
    let base = Color32::from_rgb(70, 78, 96);
    let half = lines as f32 * step;
    let piece = 2.0 * half / GRID_PIECES as f32;
    let mut drawn = 0;
    for k in -lines..=lines {
        let offset = k as f32 * step;
        for i in 0..GRID_PIECES {
            let s0 = -half + i as f32 * piece;
            for (a, b) in [
                (
                    Vec3::new(cx + offset, cy + s0, z),
                    Vec3::new(cx + offset, cy + s0 + piece, z),
                ),
                (
                    Vec3::new(cx + s0, cy + offset, z),
                    Vec3::new(cx + s0 + piece, cy + offset, z),
                ),
            ] {
                let mid = 0.5 * (a + b);
                let d = (mid.truncate() - centre).length() / (1.2 * reach);
                if d >= 1.0 {
                    continue;
                }
                if let Some((ends, _)) = camera.project_segment(a, b) {
                    let stroke = Stroke::new(1.0, faded(base, 1.0 - d * d));
                    painter.line_segment(ends.map(pos), stroke);
                    drawn += 1;
                }
            }
        }
    }
    drawn
}

/// Footprints as small oriented rectangles on the ground, left and right in the legs'
/// colours, older ones fainter.
fn footprints(painter: &Painter, camera: &Camera, scene: &Scene) -> usize {
    let (left, _) = role_style(Role::Stance);
    let (right, _) = role_style(Role::Swing);
    let n = scene.footprints.len().max(1) as f32;
    let mut drawn = 0;
    for (i, p) in scene.footprints.iter().enumerate() {
        let (s, c) = p.heading.sin_cos();
        let along = 0.5 * PRINT_SIZE.0 * Vec3::new(c, s, 0.0);
        let across = 0.5 * PRINT_SIZE.1 * Vec3::new(-s, c, 0.0);
        let corners = [
            p.position - along - across,
            p.position + along - across,
            p.position + along + across,
            p.position - along + across,
        ];
        let points: Option<Vec<Pos2>> = corners
            .iter()
            .map(|&q| camera.project(q).map(|(v, _)| pos(v)))
            .collect();
        let Some(points) = points else {
            continue;
        };
        let color = match p.side {
            Side::Right => right,
            Side::Left | Side::Centre => left,
        };
        let alpha = 0.25 + 0.75 * (i as f32 + 1.0) / n;
        painter.add(Shape::convex_polygon(
            points,
            faded(color, alpha),
            Stroke::NONE,
        ));
        drawn += 1;
    }
    drawn
}

/// The hip's path, and its shadow on the ground (older parts fainter, in two bands).
fn path(painter: &Painter, camera: &Camera, scene: &Scene) -> usize {
    let [r, g, b] = TRAJECTORY_RGB;
    let color = Color32::from_rgb(r, g, b);
    let shadow = |p: Vec3| Vec3::new(p.x, p.y, scene.ground);
    let project = |p: Vec3| camera.project(p).map(|(v, _)| pos(v));
    let mut drawn = 0;
    for (lift, strength) in [(false, 0.35), (true, 1.0)] {
        let mut points: Vec<Pos2> = Vec::with_capacity(scene.path.len());
        for &p in &scene.path {
            let q = if lift { project(p) } else { project(shadow(p)) };
            if let Some(q) = q
                && points.last().is_none_or(|l| l.distance(q) >= 1.0)
            {
                points.push(q);
            }
        }
        let half = points.len() / 2;
        if points.len() >= 2 {
            painter.add(Shape::line(
                points[..=half].to_vec(),
                Stroke::new(2.0, faded(color, 0.45 * strength)),
            ));
            painter.add(Shape::line(
                points[half..].to_vec(),
                Stroke::new(2.0, faded(color, 0.9 * strength)),
            ));
        }
        drawn = points.len();
    }
    drawn
}

/// An arrow on the ground from under the focus along the heading.
fn heading_arrow(painter: &Painter, camera: &Camera, scene: &Scene) {
    let base = Vec3::new(scene.focus.x, scene.focus.y, scene.ground);
    let dir = scene.heading_dir();
    let side = Vec3::new(-dir.y, dir.x, 0.0);
    let tip = base + 0.4 * dir;
    let stroke = Stroke::new(2.0, Color32::from_rgb(255, 240, 120));
    for (a, b) in [
        (base, tip),
        (tip, tip - 0.1 * dir + 0.06 * side),
        (tip, tip - 0.1 * dir - 0.06 * side),
    ] {
        if let Some((ends, _)) = camera.project_segment(a, b) {
            painter.line_segment(ends.map(pos), stroke);
        }
    }
}

/// One of the character's primitives on screen, with its depth.
enum Item {
    Segment([Pos2; 2], Stroke),
    Disc(Pos2, f32, Color32),
}

/// The character's segments and discs, farthest first.
fn character(painter: &Painter, camera: &Camera, scene: &Scene) -> (usize, usize) {
    let mut items: Vec<(f32, Item)> = Vec::with_capacity(scene.segments.len() + scene.discs.len());
    for s in scene.segments.iter().filter(|s| s.role != Role::Ground) {
        let (color, width) = role_style(s.role);
        if let Some((ends, depth)) = camera.project_segment(s.a, s.b) {
            items.push((
                depth,
                Item::Segment(ends.map(pos), Stroke::new(width, color)),
            ));
        }
    }
    let segments = items.len();
    for d in &scene.discs {
        let (color, _) = role_style(d.role);
        if let Some((centre, depth)) = camera.project(d.center) {
            let radius = camera.scale_at(d.radius, depth).max(2.0);
            items.push((depth, Item::Disc(pos(centre), radius, color)));
        }
    }
    let discs = items.len() - segments;
    items.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, item) in items {
        match item {
            Item::Segment(ends, stroke) => {
                painter.line_segment(ends, stroke);
            }
            Item::Disc(centre, radius, color) => {
                painter.circle_filled(centre, radius, color);
            }
        }
    }
    (segments, discs)
}
