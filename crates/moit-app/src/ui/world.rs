//! The centre with the world views open (the top bar's *3-D world*): the 2-D canvas
//! beside the 3-D view on top (drag to orbit, scroll to zoom, double-click for the
//! default orbit; the camera follows the walker's focus), the top-down view (the path,
//! the footprints and the heading) and the frontal view (the sway) below. The drawing
//! itself is [`crate::world3d::paint`].

use eframe::egui::{self, Align2, Color32, FontId, Painter, Rect, Sense, Stroke, UiBuilder, vec2};
use moit_core::glam::{Vec2, Vec3};

use super::canvas;
use crate::state::AppState;
use crate::world3d::camera::{Camera, Orbit};
use crate::world3d::paint::{self, Counts, Layers};
use crate::world3d::{Scene, WorldView};

/// Vertical field of view of the 3-D view (rad).
const FOV: f32 = 0.9;
/// Half the side of the 3-D view's ground grid (metres).
const GRID_REACH: f32 = 6.0;
/// Gap between the views (points).
const GAP: f32 = 4.0;

/// The centre panel with the world views: the 2-D canvas and the 3-D view on top, the
/// top-down and frontal views below.
pub(super) fn world_views(
    ui: &mut egui::Ui,
    state: &AppState,
    camera_2d: &mut canvas::Camera,
    view: &mut WorldView,
) {
    let rect = ui.available_rect_before_wrap();
    let top_h = (rect.height() * 0.58).max(120.0);
    let half_w = 0.5 * (rect.width() - GAP);
    let top = Rect::from_min_size(rect.min, vec2(rect.width(), top_h));
    let bottom = Rect::from_min_max(rect.min + vec2(0.0, top_h + GAP), rect.max);
    let left = |r: Rect| Rect::from_min_size(r.min, vec2(half_w, r.height()));
    let right = |r: Rect| Rect::from_min_max(r.min + vec2(half_w + GAP, 0.0), r.max);
    ui.scope_builder(UiBuilder::new().max_rect(left(top)), |ui| {
        canvas::canvas(ui, state, camera_2d);
    });
    let scene = Scene::of(state);
    view.drawn.perspective = perspective(ui, right(top), &scene, &mut view.orbit);
    view.drawn.top = top_down(ui, left(bottom), &scene);
    view.drawn.front = frontal(ui, right(bottom), &scene);
}

/// A view's frame and title.
fn frame(painter: &Painter, rect: Rect, title: &str, hint: &str) {
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::from_gray(60)),
        egui::StrokeKind::Inside,
    );
    painter.text(
        rect.left_top() + vec2(8.0, 6.0),
        Align2::LEFT_TOP,
        title,
        FontId::proportional(14.0),
        Color32::from_gray(210),
    );
    if !hint.is_empty() {
        painter.text(
            rect.right_bottom() - vec2(8.0, 6.0),
            Align2::RIGHT_BOTTOM,
            hint,
            FontId::proportional(11.0),
            Color32::from_gray(120),
        );
    }
}

fn center(rect: Rect) -> Vec2 {
    Vec2::new(rect.center().x, rect.center().y)
}

/// The 3-D view: the orbit camera about the focus, moved by the pointer.
fn perspective(ui: &mut egui::Ui, rect: Rect, scene: &Scene, orbit: &mut Orbit) -> Counts {
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    if response.dragged() {
        let d = response.drag_delta();
        *orbit = orbit.dragged(Vec2::new(d.x, d.y));
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            *orbit = orbit.zoomed(scroll);
        }
    }
    if response.double_clicked() {
        *orbit = Orbit::default();
    }
    let painter = ui.painter_at(rect);
    let camera = Camera::orbiting(orbit, scene.focus, FOV, rect.height(), center(rect));
    let layers = Layers {
        grid_reach: GRID_REACH,
        grid_centre: None,
        footprints: true,
        path: true,
        heading: false,
    };
    let counts = paint::paint(&painter, &camera, scene, layers);
    frame(
        &painter,
        rect,
        "3-D",
        "drag to orbit, scroll to zoom, double-click to reset",
    );
    counts
}

/// The top-down view: a map of the path and the footprints, fitted to them, with the
/// heading.
fn top_down(ui: &mut egui::Ui, rect: Rect, scene: &Scene) -> Counts {
    let painter = ui.painter_at(rect);
    let points = scene
        .path
        .iter()
        .copied()
        .chain(scene.footprints.iter().map(|p| p.position))
        .chain([scene.focus]);
    let (lo, hi) = points.fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p.truncate()), hi.max(p.truncate())),
    );
    let mid = 0.5 * (lo + hi);
    let span = (hi - lo).max(Vec2::splat(1.0)) + Vec2::splat(0.6);
    let ppm = (rect.width() / span.x)
        .min(rect.height() / span.y)
        .clamp(5.0, 400.0);
    let target = Vec3::new(mid.x, mid.y, scene.ground);
    let camera = Camera::orthographic(target, Vec3::NEG_Z, ppm, center(rect));
    let reach = 0.5 * rect.size().length() / ppm;
    let counts = paint::paint(
        &painter,
        &camera,
        scene,
        Layers {
            grid_reach: reach,
            grid_centre: Some(mid),
            footprints: true,
            path: true,
            heading: true,
        },
    );
    let heading = crate::world3d::camera::wrap_angle(scene.heading).to_degrees();
    frame(
        &painter,
        rect,
        &format!("top-down   heading {heading:.0}°"),
        &format!("{ppm:.0} px/m"),
    );
    counts
}

/// The frontal view: looking along the heading at the walker, the sway its tilt.
fn frontal(ui: &mut egui::Ui, rect: Rect, scene: &Scene) -> Counts {
    let painter = ui.painter_at(rect);
    let ppm = (0.4 * rect.width().min(rect.height()) / scene.extent().max(0.25)).clamp(5.0, 2000.0);
    let target = Vec3::new(
        scene.focus.x,
        scene.focus.y,
        0.5 * (scene.focus.z + scene.ground),
    );
    let camera = Camera::orthographic(target, scene.heading_dir(), ppm, center(rect));
    // A plumb line from the hip: the sway tilts the walker away from it.
    let base = Vec3::new(scene.focus.x, scene.focus.y, scene.ground);
    let top = base + (scene.focus.z - scene.ground + 0.2) * Vec3::Z;
    if let Some((ends, _)) = camera.project_segment(base, top) {
        let plumb = Stroke::new(1.0, Color32::from_gray(90));
        painter.line_segment(ends.map(|v| egui::pos2(v.x, v.y)), plumb);
    }
    let counts = paint::paint(
        &painter,
        &camera,
        scene,
        Layers {
            grid_reach: 1.5,
            grid_centre: None,
            footprints: false,
            path: false,
            heading: false,
        },
    );
    frame(
        &painter,
        rect,
        &format!("frontal   sway α = {:+.3} rad", scene.sway),
        "looking along the heading",
    );
    counts
}
