//! The swim view (the fish, thesis 8.4): the centre seen from above, in world metres with
//! equal aspect, following the fish. The spine is the core's `Fish::spine` (head, joints,
//! tail), the head marked with its heading; behind it the head's path of the last 20 s
//! (the state's [`AppState::swim_path`]), fading with age, on a metre grid with the world's
//! axes. The head-up text has the readout (speed, curvature, heading, distance swum) and
//! the keys: Left and Right turn (the offset action), Up and Down the speed action. The
//! wheel zooms; a restart fits the view to a few body lengths again.

use eframe::egui::{
    self, Align2, Color32, FontId, Painter, Pos2, Rect, Sense, Shape, Stroke, emath::RectTransform,
    pos2, vec2,
};
use moit_core::pose::Role;

use super::canvas::role_style;
use super::palette::{BACKGROUND, FADE_BANDS, NOW_COLOR, TRAJECTORY_RGB};
use crate::state::{AppState, RunStatus, SwimReadout};

/// Body lengths across the view's shorter side when it is fitted.
const FIT_BODY_LENGTHS: f32 = 7.0;
/// Zoom range (pixels per metre).
const PPM_RANGE: (f32, f32) = (2.0, 4000.0);
/// Grid spacings to pick from (metres): the first at least [`GRID_MIN_PX`] apart.
const GRID_STEPS: [f32; 9] = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0];
const GRID_MIN_PX: f32 = 45.0;
/// The keys' hint.
pub(crate) const KEYS_HINT: &str = "Left/Right: turn (offset), Up/Down: speed";

/// The swim view's camera and what its last frame drew.
#[derive(Debug, Clone, Default)]
pub struct SwimView {
    /// Pixels per metre; `None`: fit at the next frame.
    ppm: Option<f32>,
    /// The run the zoom was fitted to.
    fitted_to: Option<u64>,
    /// The spine of this frame (reused).
    spine: Vec<[f64; 2]>,
    /// What the last frame drew (for tests).
    pub drawn: SwimDrawn,
}

/// What the swim view and its plots drew in the last frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SwimDrawn {
    /// Frames the swim view was drawn in (0: never shown).
    pub frames: u64,
    /// Points of the spine's polyline (the fish's joints + 2).
    pub spine: usize,
    /// Points of the trail's polylines (merged closer than a point on screen).
    pub trail: usize,
    /// Grid lines.
    pub grid: usize,
    /// The joints the phase plot and the time series showed.
    pub joints: [usize; 4],
}

/// World (metres, Y up) to screen (points, Y down), centred on the fish.
struct Frame {
    to_screen: RectTransform,
    /// The world rectangle in view (min: left bottom).
    world: Rect,
    ppm: f32,
}

impl Frame {
    fn new(rect: Rect, ppm: f32, centre: [f64; 2]) -> Self {
        let (hw, hh) = (0.5 * rect.width() / ppm, 0.5 * rect.height() / ppm);
        let (cx, cy) = (centre[0] as f32, centre[1] as f32);
        let from = Rect::from_min_max(pos2(cx - hw, cy + hh), pos2(cx + hw, cy - hh));
        Self {
            to_screen: RectTransform::from_to(from, rect),
            world: Rect::from_min_max(pos2(cx - hw, cy - hh), pos2(cx + hw, cy + hh)),
            ppm,
        }
    }

    fn at(&self, p: [f64; 2]) -> Pos2 {
        self.to_screen * pos2(p[0] as f32, p[1] as f32)
    }
}

/// The centre panel for a fish.
pub(super) fn swim_view(ui: &mut egui::Ui, state: &AppState, view: &mut SwimView) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::hover());
    let rect = response.rect;
    let Some(fish) = state.fish() else {
        return;
    };
    state.spine(&mut view.spine);
    let body_length = fish.body().body_length as f32;
    let ppm = zoom(ui, state, view, &response, body_length);
    let centre = middle(&view.spine);
    let frame = Frame::new(rect, ppm, centre);
    if !ui.visuals().dark_mode {
        // In dark mode the window is cleared to this colour already (see `panel_frame`).
        painter.rect_filled(rect, 0.0, BACKGROUND);
    }
    let grid = grid(&painter, &frame);
    let trail = trail(&painter, &frame, state);
    let readout = state.swim_readout();
    spine(&painter, &frame, &view.spine, readout, body_length);
    head_up(&painter, rect, state, readout, ppm);
    view.drawn.frames += 1;
    view.drawn.spine = view.spine.len();
    view.drawn.trail = trail;
    view.drawn.grid = grid;
}

/// The zoom: fitted to [`FIT_BODY_LENGTHS`] after a (re)start, then the wheel's.
fn zoom(
    ui: &egui::Ui,
    state: &AppState,
    view: &mut SwimView,
    response: &egui::Response,
    body_length: f32,
) -> f32 {
    if view.fitted_to != Some(state.restarts()) {
        view.fitted_to = Some(state.restarts());
        view.ppm = None;
    }
    let rect = response.rect;
    let ppm = *view.ppm.get_or_insert_with(|| {
        let span = FIT_BODY_LENGTHS * body_length.max(1e-3);
        (rect.width().min(rect.height()) / span).clamp(PPM_RANGE.0, PPM_RANGE.1)
    });
    if !response.hovered() {
        return ppm;
    }
    let scroll = ui.input(|i| i.smooth_scroll_delta.y);
    let zoomed = (ppm * (scroll * 0.003).exp()).clamp(PPM_RANGE.0, PPM_RANGE.1);
    view.ppm = Some(zoomed);
    zoomed
}

/// The middle of the spine (the view's centre), the origin without one.
fn middle(spine: &[[f64; 2]]) -> [f64; 2] {
    let (lo, hi) = spine.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    if spine.is_empty() {
        [0.0, 0.0]
    } else {
        [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])]
    }
}

/// A grid fixed in the world, labelled in metres, with the world's axes brighter; returns
/// the lines drawn.
fn grid(painter: &Painter, frame: &Frame) -> usize {
    let step = GRID_STEPS
        .into_iter()
        .find(|g| g * frame.ppm >= GRID_MIN_PX)
        .unwrap_or(GRID_STEPS[GRID_STEPS.len() - 1]);
    let w = frame.world;
    let line = Stroke::new(1.0, Color32::from_rgb(36, 40, 50));
    let axis = Stroke::new(1.5, Color32::from_rgb(70, 78, 96));
    let label = |painter: &Painter, pos: Pos2, align: Align2, v: f32| {
        painter.text(
            pos,
            align,
            format!("{v} m"),
            FontId::proportional(10.0),
            Color32::from_gray(110),
        );
    };
    let mut lines = 0;
    let mut gx = (w.min.x / step).ceil() * step;
    while gx <= w.max.x {
        let v = round_to(gx, step);
        let stroke = if v == 0.0 { axis } else { line };
        let (a, b) = (
            frame.at([gx.into(), w.min.y.into()]),
            frame.at([gx.into(), w.max.y.into()]),
        );
        painter.line_segment([a, b], stroke);
        label(painter, a + vec2(3.0, -4.0), Align2::LEFT_BOTTOM, v);
        lines += 1;
        gx += step;
    }
    let mut gy = (w.min.y / step).ceil() * step;
    while gy <= w.max.y {
        let v = round_to(gy, step);
        let stroke = if v == 0.0 { axis } else { line };
        let (a, b) = (
            frame.at([w.min.x.into(), gy.into()]),
            frame.at([w.max.x.into(), gy.into()]),
        );
        painter.line_segment([a, b], stroke);
        label(painter, a + vec2(4.0, -2.0), Align2::LEFT_BOTTOM, v);
        lines += 1;
        gy += step;
    }
    lines
}

/// `v` on the grid of `step` (so labels read 1.5, not 1.4999999).
fn round_to(v: f32, step: f32) -> f32 {
    let r = (v / step).round() * step;
    (r * 1000.0).round() / 1000.0 + 0.0
}

/// The head's path, one polyline per age band (oldest faintest); returns its points.
fn trail(painter: &Painter, frame: &Frame, state: &AppState) -> usize {
    let path = state.swim_path();
    let mut points: Vec<Pos2> = Vec::with_capacity(path.len());
    for p in path {
        let q = frame.at(*p);
        if points.last().is_none_or(|last| last.distance(q) >= 1.0) {
            points.push(q);
        }
    }
    let [r, g, b] = TRAJECTORY_RGB;
    let segments = points.len().saturating_sub(1);
    let band_len = segments.div_ceil(FADE_BANDS).max(1);
    let bands = segments.div_ceil(band_len).max(1);
    for (band, start) in (0..segments).step_by(band_len).enumerate() {
        let end = (start + band_len).min(segments);
        let alpha = (40 + 180 * (band + 1) / bands) as u8;
        painter.add(Shape::line(
            points[start..=end].to_vec(),
            Stroke::new(2.0, Color32::from_rgba_unmultiplied(r, g, b, alpha)),
        ));
    }
    points.len()
}

/// The spine: a polyline head to tail, a dot at each joint, the head a disc with a tick
/// along the heading.
fn spine(
    painter: &Painter,
    frame: &Frame,
    spine: &[[f64; 2]],
    readout: Option<SwimReadout>,
    body_length: f32,
) {
    let points: Vec<Pos2> = spine.iter().map(|p| frame.at(*p)).collect();
    let (body, _) = role_style(Role::Body);
    let (accent, _) = role_style(Role::Accent);
    let width = (0.035 * body_length * frame.ppm).clamp(2.0, 9.0);
    painter.add(Shape::line(points.clone(), Stroke::new(width, body)));
    let inner = points.len().saturating_sub(1);
    for p in points.iter().take(inner).skip(1) {
        painter.circle_filled(*p, 0.6 * width, Color32::from_rgb(120, 130, 150));
    }
    let Some(&head) = points.first() else {
        return;
    };
    let radius = (0.05 * body_length * frame.ppm).clamp(4.0, 14.0);
    if let Some(r) = readout {
        // Screen Y grows downward: the heading's sine flips.
        let dir = vec2(r.heading.cos() as f32, -(r.heading.sin() as f32));
        painter.line_segment(
            [head, head + dir * (radius + 12.0)],
            Stroke::new(2.0, NOW_COLOR),
        );
    }
    painter.circle_filled(head, radius, accent);
}

/// The head-up text: model, time and playback speed; the readout; the run's status when
/// paused or ended; the keys and the zoom.
fn head_up(
    painter: &Painter,
    rect: Rect,
    state: &AppState,
    readout: Option<SwimReadout>,
    ppm: f32,
) {
    let text = Color32::from_gray(200);
    let corner = rect.left_top() + vec2(10.0, 8.0);
    painter.text(
        corner,
        Align2::LEFT_TOP,
        format!(
            "{} (top-down)   t = {:.2} s   ×{:.2}",
            state.model_kind().name(),
            state.time(),
            state.speed
        ),
        FontId::proportional(15.0),
        text,
    );
    if let Some(r) = readout {
        for (k, line) in readout_text(&r).iter().enumerate() {
            painter.text(
                corner + vec2(0.0, 22.0 + 17.0 * k as f32),
                Align2::LEFT_TOP,
                line,
                FontId::monospace(13.0),
                text,
            );
        }
    }
    let status = match state.status() {
        RunStatus::Running => None,
        RunStatus::Paused => Some("paused".to_string()),
        RunStatus::Ended => Some(state.status_text()),
    };
    if let Some(status) = status {
        let galley = painter.layout(
            status,
            FontId::proportional(17.0),
            NOW_COLOR,
            (rect.width() - 40.0).max(40.0),
        );
        let pos = rect.center_bottom() - vec2(0.5 * galley.size().x, galley.size().y + 28.0);
        painter.galley(pos, galley, NOW_COLOR);
    }
    let small = FontId::proportional(12.0);
    let bottom = rect.left_bottom() + vec2(10.0, -8.0);
    painter.text(bottom, Align2::LEFT_BOTTOM, KEYS_HINT, small.clone(), text);
    painter.text(
        rect.right_bottom() - vec2(10.0, 8.0),
        Align2::RIGHT_BOTTOM,
        format!("{ppm:.0} px/m (scroll to zoom)"),
        small,
        Color32::from_gray(120),
    );
}

/// `v = 0.98 m/s   κ = +0.240 1/m` and `heading +35°   swum 12.3 m`.
pub(crate) fn readout_text(r: &SwimReadout) -> [String; 2] {
    [
        format!("v = {:.3} m/s   κ = {:+.3} 1/m", r.speed, r.curvature),
        format!(
            "heading {:+.0}°   swum {:.2} m",
            r.heading.to_degrees(),
            r.distance
        ),
    ]
}
