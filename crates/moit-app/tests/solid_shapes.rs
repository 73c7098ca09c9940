//! The solid-shape path for software renderers (`moit_app::solid`), without a GPU: a
//! frame of the default window is split into runs of untextured shapes (for the one-line
//! shader) and the rest (text and discs, for egui's), and nothing is lost or reordered.

use egui::epaint::{ClippedShape, Primitive, emath::TSTransform};
use egui::{Color32, Mesh, Rect, Shape, Stroke, pos2, vec2};
use egui_kittest::Harness;
use moit_app::solid::{is_solid, solid_runs, vertex_bytes};
use moit_app::{MoitApp, default_scenario, egui};

/// Triangles of egui's own tessellation of `shapes`.
fn triangles(ctx: &egui::Context, shapes: Vec<ClippedShape>) -> usize {
    ctx.tessellate(shapes, ctx.pixels_per_point())
        .iter()
        .map(|p| match &p.primitive {
            Primitive::Mesh(m) => m.indices.len() / 3,
            Primitive::Callback(_) => 0,
        })
        .sum()
}

#[test]
fn a_frame_goes_mostly_to_the_solid_shader_and_keeps_every_triangle_in_order() {
    let mut h = Harness::builder()
        .with_size(vec2(1280.0, 760.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(
            |ui, app: &mut MoitApp| app.show(ui),
            MoitApp::from_scenario(default_scenario()),
        );
    h.ctx.tessellation_options_mut(|o| o.feathering = false);
    h.run_steps(300);
    let shapes = h.output().shapes.clone();
    let all = triangles(&h.ctx, shapes.clone());
    let options = h.ctx.tessellation_options(|o| *o);
    let mut runs: Vec<Mesh> = Vec::new();
    let out = solid_runs(shapes.clone(), 1.0, &options, |_, mesh| {
        runs.push(mesh);
        // `Noop` marks where the run is drawn.
        Shape::Noop
    });
    let solid: usize = runs.iter().map(|m| m.indices.len() / 3).sum();
    let rest: Vec<ClippedShape> = out
        .iter()
        .filter(|c| !matches!(c.shape, Shape::Noop))
        .cloned()
        .collect();
    let textured = triangles(&h.ctx, rest.clone());
    // Every triangle is drawn once, by one shader or the other.
    assert_eq!(solid + textured, all, "{solid} solid + {textured} textured");
    // What stays with egui's shader is text, discs and images only.
    assert!(rest.iter().all(|c| !is_solid(&c.shape)));
    assert!(
        rest.iter().any(|c| matches!(c.shape, Shape::Text(_))),
        "the labels stay"
    );
    // Two thirds: the side panel's text grew with the out-of-plane sliders (74% solid).
    assert!(
        3 * solid > 2 * all,
        "only {solid} of {all} triangles drawn solid"
    );
    // The order is kept: the shapes that stay come in their original order.
    let original: Vec<String> = shapes
        .iter()
        .filter(|c| !is_solid(&c.shape))
        .map(|c| format!("{:?}", c.clip_rect))
        .collect();
    let kept: Vec<String> = rest.iter().map(|c| format!("{:?}", c.clip_rect)).collect();
    assert_eq!(original, kept);
    // More than one run: text sits between widget backgrounds.
    assert!(runs.len() > 5, "{} runs", runs.len());
}

#[test]
fn runs_break_at_text_and_at_a_new_clip_rectangle() {
    let a = Rect::from_min_max(pos2(0.0, 0.0), pos2(100.0, 100.0));
    let b = Rect::from_min_max(pos2(50.0, 0.0), pos2(100.0, 100.0));
    let clipped = |clip_rect, shape| ClippedShape {
        clip_rect,
        shape,
        transform_after_tessellation: TSTransform::IDENTITY,
    };
    let line = |y: f32| {
        Shape::line_segment(
            [pos2(0.0, y), pos2(90.0, y)],
            Stroke::new(1.0, Color32::RED),
        )
    };
    let ctx = egui::Context::default();
    // Fonts are loaded by the first pass.
    ctx.run_ui(Default::default(), |_| {})
        .textures_delta
        .clear();
    let galley =
        ctx.fonts_mut(|f| f.layout_no_wrap("x".into(), egui::FontId::default(), Color32::WHITE));
    let text = Shape::galley(pos2(1.0, 1.0), galley, Color32::WHITE);
    let shapes = vec![
        clipped(a, line(1.5)),
        clipped(a, Shape::rect_filled(a, 2.0, Color32::BLUE)),
        clipped(a, text),
        clipped(a, line(10.5)),
        clipped(b, line(20.5)),
        clipped(
            b,
            Shape::circle_filled(pos2(60.0, 50.0), 4.0, Color32::GREEN),
        ),
    ];
    let mut seen = Vec::new();
    let options = egui::epaint::TessellationOptions {
        feathering: false,
        ..Default::default()
    };
    let out = solid_runs(shapes, 1.0, &options, |clip, mesh| {
        seen.push((clip, mesh.indices.len() / 3));
        Shape::Noop
    });
    let kinds: Vec<&str> = out
        .iter()
        .map(|c| match c.shape {
            Shape::Noop => "run",
            Shape::Text(_) => "text",
            Shape::Circle(_) => "circle",
            _ => "other",
        })
        .collect();
    assert_eq!(kinds, ["run", "text", "run", "run", "circle"]);
    assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), [a, a, b]);
    // A line is a quad; the rect's triangles join the first run.
    assert!(
        seen[0].1 > 2 && seen[1].1 == 2 && seen[2].1 == 2,
        "{seen:?}"
    );
    // A textured mesh is not solid; an untextured one is.
    let mut textured = Mesh::default();
    textured.add_rect_with_uv(
        a,
        Rect::from_min_max(pos2(0.1, 0.1), pos2(0.2, 0.2)),
        Color32::WHITE,
    );
    assert!(!is_solid(&Shape::mesh(textured)));
    let mut plain = Mesh::default();
    plain.add_colored_rect(a, Color32::WHITE);
    assert!(is_solid(&Shape::mesh(plain)));
}

#[test]
fn vertices_land_in_the_viewport_clip_space_with_their_colour() {
    let mut mesh = Mesh::default();
    let rect = Rect::from_min_max(pos2(10.0, 20.0), pos2(110.0, 70.0));
    mesh.add_colored_rect(rect, Color32::from_rgba_premultiplied(10, 20, 30, 40));
    let bytes = vertex_bytes(&mesh, rect);
    assert_eq!(bytes.len(), 4 * 12);
    let f = |i: usize| f32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let corners: Vec<(f32, f32)> = (0..4).map(|k| (f(12 * k), f(12 * k + 4))).collect();
    // The rectangle's corners are the viewport's: x from -1 to 1, y from 1 (top) to -1.
    for (x, y) in &corners {
        assert!(
            (x.abs() - 1.0).abs() < 1e-6 && (y.abs() - 1.0).abs() < 1e-6,
            "{corners:?}"
        );
    }
    let top_left = mesh
        .vertices
        .iter()
        .position(|v| v.pos == rect.min)
        .unwrap_or(99);
    assert_eq!(corners[top_left], (-1.0, 1.0));
    assert_eq!(&bytes[8..12], &[10, 20, 30, 40]);
}
