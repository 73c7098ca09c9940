//! The centre: the model's drawing in world coordinates (metres, Y up) on a metre grid,
//! with the ground, the foot prints, the fading trail, a legend of the legs and the
//! head-up text. The camera follows the drawing's focus; the wheel zooms.

use eframe::egui::{
    self, Align2, Color32, FontId, Painter, Pos2, Rect, Sense, Shape, Stroke, emath::RectTransform,
    pos2, vec2,
};
use moit_core::models::{Ground, ModelKind};
use moit_core::pose::{Drawing, Role};

use super::palette::{BACKGROUND, FADE_BANDS, NOW_COLOR, TRAJECTORY_RGB};

use crate::state::{AppState, RunStatus};

/// Depth (points) of the earth band drawn below a slope.
const EARTH_DEPTH: f32 = 40.0;

/// The camera's zoom, fitted to the drawing when a run (re)starts.
#[derive(Default)]
pub(super) struct Camera {
    /// Pixels per metre; `None` = fit to the drawing at the next frame.
    pixels_per_metre: Option<f32>,
    /// The run the camera was fitted to.
    fitted_to: Option<(u64, ModelKind)>,
}

impl Camera {
    /// Pixels per metre this frame: fitted to the drawing in `rect` after a (re)start,
    /// zoomed by the scroll wheel while the canvas is hovered.
    fn pixels_per_metre(
        &mut self,
        ui: &egui::Ui,
        state: &AppState,
        drawing: &Drawing,
        response: &egui::Response,
    ) -> f32 {
        let rect = response.rect;
        let run = (state.restarts(), state.model_kind());
        if self.fitted_to != Some(run) {
            self.pixels_per_metre = None;
            self.fitted_to = Some(run);
        }
        let ppm = *self.pixels_per_metre.get_or_insert_with(|| {
            let e = extent(drawing).max(0.25);
            (0.36 * rect.width().min(rect.height()) / e).clamp(5.0, 2000.0)
        });
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            let zoomed = (ppm * (scroll * 0.003).exp()).clamp(5.0, 2000.0);
            self.pixels_per_metre = Some(zoomed);
            zoomed
        } else {
            ppm
        }
    }
}

/// World (metres, Y up) to screen (points, Y down), centred on the focus.
struct WorldView {
    to_screen: RectTransform,
    /// The focus (world).
    focus: Pos2,
    /// Half the view's width and height (metres).
    hw: f32,
    hh: f32,
    ppm: f32,
}

impl WorldView {
    fn new(rect: Rect, ppm: f32, drawing: &Drawing) -> Self {
        let (hw, hh) = (0.5 * rect.width() / ppm, 0.5 * rect.height() / ppm);
        let f = drawing.focus;
        let world = Rect::from_min_max(pos2(f.x - hw, f.y + hh), pos2(f.x + hw, f.y - hh));
        Self {
            to_screen: RectTransform::from_to(world, rect),
            focus: pos2(f.x, f.y),
            hw,
            hh,
            ppm,
        }
    }

    /// The screen point of world point `(x, y)`.
    fn at(&self, x: f32, y: f32) -> Pos2 {
        self.to_screen * pos2(x, y)
    }
}

/// The colour and width (points) of a drawing's role, in every view.
pub(crate) fn role_style(role: Role) -> (Color32, f32) {
    match role {
        Role::Body => (Color32::from_rgb(215, 220, 230), 3.0),
        Role::Stance => (Color32::from_rgb(255, 150, 60), 4.5),
        Role::Swing => (Color32::from_rgb(90, 170, 255), 4.0),
        Role::Ground => (Color32::from_rgb(130, 175, 95), 3.0),
        Role::Accent => (Color32::from_rgb(200, 140, 255), 2.0),
    }
}

/// Largest distance of the drawing's non-ground primitives from its focus (metres).
fn extent(d: &Drawing) -> f32 {
    let from_focus = |(x, y): (f32, f32)| (x - d.focus.x).hypot(y - d.focus.y);
    let segs = d
        .segments
        .iter()
        .filter(|s| s.role != Role::Ground)
        .flat_map(|s| [from_focus((s.a.x, s.a.y)), from_focus((s.b.x, s.b.y))]);
    let discs = d
        .discs
        .iter()
        .map(|c| from_focus((c.center.x, c.center.y)) + c.radius);
    segs.chain(discs).fold(0.0_f32, f32::max)
}

/// The centre panel, layer by layer (later ones on top).
pub(super) fn canvas(ui: &mut egui::Ui, state: &AppState, camera: &mut Camera) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::hover());
    let rect = response.rect;
    let drawing = state.drawing();
    let ppm = camera.pixels_per_metre(ui, state, &drawing, &response);
    let view = WorldView::new(rect, ppm, &drawing);
    if !ui.visuals().dark_mode {
        // In dark mode the window is cleared to this colour already (see `panel_frame`).
        painter.rect_filled(rect, 0.0, BACKGROUND);
    }
    grid(&painter, &view);
    ground(
        &painter,
        &view,
        &drawing,
        state.model_kind().info().ground == Ground::Slope,
    );
    footprints(&painter, &view, state);
    trail(&painter, &view, state);
    body(&painter, &view, &drawing);
    legs_legend(&painter, rect, &drawing);
    head_up(&painter, rect, state, ppm);
}

/// A metre grid fixed in the world, so motion shows while the camera follows.
fn grid(painter: &Painter, view: &WorldView) {
    let (f, hw, hh, ppm) = (view.focus, view.hw, view.hh, view.ppm);
    let grid = if ppm > 60.0 {
        0.5
    } else if ppm > 15.0 {
        1.0
    } else {
        5.0
    };
    let grid_stroke = Stroke::new(1.0, Color32::from_rgb(36, 40, 50));
    let mut gx = ((f.x - hw) / grid).floor() * grid;
    while gx <= f.x + hw {
        painter.line_segment([view.at(gx, f.y - hh), view.at(gx, f.y + hh)], grid_stroke);
        gx += grid;
    }
    let mut gy = ((f.y - hh) / grid).floor() * grid;
    while gy <= f.y + hh {
        painter.line_segment([view.at(f.x - hw, gy), view.at(f.x + hw, gy)], grid_stroke);
        gy += grid;
    }
}

/// The ground: for models on a slope (`slope`: the registry entry's [`Ground::Slope`]) the ground
/// segments are lines through the whole view, with the earth below them filled.
fn ground(painter: &Painter, view: &WorldView, drawing: &Drawing, slope: bool) {
    let f = drawing.focus;
    let reach = 2.0 * (view.hw + view.hh);
    for s in drawing.segments.iter().filter(|s| s.role == Role::Ground) {
        let (color, width) = role_style(s.role);
        let (a, b) = if slope && (s.b - s.a).length() > 0.0 {
            let d = (s.b - s.a).normalize();
            let behind = d.dot(s.a - f) + reach;
            let ahead = reach - d.dot(s.b - f);
            (s.a - d * behind, s.b + d * ahead)
        } else {
            (s.a, s.b)
        };
        let (a, b) = (view.at(a.x, a.y), view.at(b.x, b.y));
        if slope {
            // A band, not the whole half-plane below: a fill costs its every pixel.
            let below = vec2(0.0, EARTH_DEPTH / view.ppm);
            let pts = vec![a, b, b + below * view.ppm, a + below * view.ppm];
            painter.add(Shape::convex_polygon(
                pts,
                Color32::from_rgb(30, 38, 30),
                Stroke::NONE,
            ));
        }
        painter.line_segment([a, b], Stroke::new(width, color));
    }
}

/// Foot prints, older ones fainter.
fn footprints(painter: &Painter, view: &WorldView, state: &AppState) {
    let (stance, _) = role_style(Role::Stance);
    let prints = state.footprints();
    let np = prints.len().max(1) as f32;
    for (i, p) in prints.iter().enumerate() {
        let alpha = (60.0 + 195.0 * (i as f32 + 1.0) / np) as u8;
        let c = Color32::from_rgba_unmultiplied(stance.r(), stance.g(), stance.b(), alpha);
        let centre = view.at(p[0], p[1]);
        painter.line_segment(
            [centre - vec2(5.0, 0.0), centre + vec2(5.0, 0.0)],
            Stroke::new(3.0, c),
        );
    }
}

/// Fading trail: one polyline per age band (not a shape per segment), points closer
/// than a point to the last one kept merged.
fn trail(painter: &Painter, view: &WorldView, state: &AppState) {
    let mut trail: Vec<Pos2> = Vec::with_capacity(state.trail().len());
    for p in state.trail() {
        let q = view.at(p[0], p[1]);
        if trail.last().is_none_or(|last| last.distance(q) >= 1.0) {
            trail.push(q);
        }
    }
    let [r, g, b] = TRAJECTORY_RGB;
    let segments = trail.len().saturating_sub(1);
    let band_len = segments.div_ceil(FADE_BANDS).max(1);
    let bands = segments.div_ceil(band_len).max(1);
    for (band, start) in (0..segments).step_by(band_len).enumerate() {
        let end = (start + band_len).min(segments);
        let alpha = (200 * (band + 1) / bands) as u8;
        painter.add(Shape::line(
            trail[start..=end].to_vec(),
            Stroke::new(2.0, Color32::from_rgba_unmultiplied(r, g, b, alpha)),
        ));
    }
}

/// The model itself: every segment but the ground's, then the discs.
fn body(painter: &Painter, view: &WorldView, drawing: &Drawing) {
    for s in drawing.segments.iter().filter(|s| s.role != Role::Ground) {
        let (color, width) = role_style(s.role);
        painter.line_segment(
            [view.at(s.a.x, s.a.y), view.at(s.b.x, s.b.y)],
            Stroke::new(width, color),
        );
    }
    for d in &drawing.discs {
        let (color, _) = role_style(d.role);
        painter.circle_filled(
            view.at(d.center.x, d.center.y),
            (d.radius * view.ppm).max(2.0),
            color,
        );
    }
}

/// Which colour is which leg (for drawings with a swing leg).
fn legs_legend(painter: &Painter, rect: Rect, drawing: &Drawing) {
    if !drawing.segments.iter().any(|s| s.role == Role::Swing) {
        return;
    }
    let mut y = rect.top() + 40.0;
    for (role, name) in [(Role::Stance, "stance leg"), (Role::Swing, "swing leg")] {
        let (color, width) = role_style(role);
        let x = rect.left() + 12.0;
        painter.line_segment([pos2(x, y), pos2(x + 22.0, y)], Stroke::new(width, color));
        painter.text(
            pos2(x + 30.0, y),
            Align2::LEFT_CENTER,
            name,
            FontId::proportional(13.0),
            Color32::from_gray(190),
        );
        y += 18.0;
    }
}

/// Head-up text: the model, time and speed; the status when paused or ended; the zoom.
fn head_up(painter: &Painter, rect: Rect, state: &AppState, ppm: f32) {
    let font = FontId::proportional(15.0);
    let text_color = Color32::from_gray(200);
    painter.text(
        rect.left_top() + vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        format!(
            "{}   t = {:.2} s   ×{:.2}",
            state.model_kind().name(),
            state.time(),
            state.speed
        ),
        font.clone(),
        text_color,
    );
    // A walker says whether it walks or stands (and what it waits for) while running.
    let primitive = state
        .can_switch()
        .then(|| super::stop_walk::primitive_text(state));
    let status = match state.status() {
        RunStatus::Running => primitive.map(|p| (p, Color32::from_gray(200))),
        RunStatus::Paused => Some(("paused".to_string(), NOW_COLOR)),
        RunStatus::Ended => Some((state.status_text(), NOW_COLOR)),
    };
    if let Some((status, color)) = status {
        let galley = painter.layout(
            status,
            FontId::proportional(17.0),
            color,
            (rect.width() - 40.0).max(40.0),
        );
        let pos = rect.center_bottom() - vec2(0.5 * galley.size().x, galley.size().y + 28.0);
        painter.galley(pos, galley, color);
    }
    painter.text(
        rect.right_bottom() - vec2(10.0, 8.0),
        Align2::RIGHT_BOTTOM,
        format!("{ppm:.0} px/m (scroll to zoom)"),
        FontId::proportional(12.0),
        Color32::from_gray(120),
    );
}
