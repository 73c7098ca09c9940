//! Untextured shapes drawn with a one-line fragment shader, for software renderers.
//!
//! egui's fragment shader samples the font texture for every pixel, solid shapes too, and
//! carries a second, "predictable" filtering path (four texel loads with integer
//! wrap-around arithmetic) behind a uniform branch. Under Mesa's lavapipe it was most of
//! a frame: at 1280x760, 25 of the process's ~30 ms of CPU a frame went to the shader for
//! about 200 000 covered pixels (which part of the shader costs was not isolated:
//! `LP_PERF=no_tex` changed nothing). The plugin that [`install`] adds hands each run of
//! consecutive untextured shapes (everything but text, images and egui's pre-rasterised
//! discs) to a paint callback that draws their triangles with a shader that only writes
//! the vertex colour, blended as egui blends; the order of what is drawn is kept. The
//! frame then takes ~10.5 ms of CPU, 6 of them in shaders.
//!
//! Limits (the app's settings meet them; change them and this needs work): the pipeline
//! is built for eframe's defaults, one sample per pixel and no depth buffer, and the
//! shader writes gamma-space colours as egui does for a non-sRGB surface (lavapipe's is
//! Bgra8Unorm). Runs are put back in place of `Shape::Noop` markers, so a layer with a
//! transform after tessellation (egui's `Scene`), whose shapes pass through unchanged,
//! must not hold top-level `Noop`s; the app has no such layer.

use std::sync::{Arc, OnceLock};

use eframe::egui::{
    self, Context, FullOutput, Rect, Shape,
    epaint::{ClippedShape, Mesh, TessellationOptions, Tessellator, WHITE_UV, emath::TSTransform},
};
use eframe::egui_wgpu::{self, wgpu};
use wgpu::util::DeviceExt;

/// Whether egui's tessellation of `shape` draws only untextured triangles (white texel
/// of the font atlas), so that the one-line shader can draw it.
pub fn is_solid(shape: &Shape) -> bool {
    match shape {
        Shape::Noop => true,
        Shape::Vec(shapes) => shapes.iter().all(is_solid),
        Shape::LineSegment { .. } | Shape::Path(_) | Shape::Band(_) => true,
        Shape::QuadraticBezier(_) | Shape::CubicBezier(_) | Shape::Ellipse(_) => true,
        Shape::Rect(r) => r.brush.is_none(),
        Shape::Mesh(m) => {
            m.texture_id == egui::TextureId::default()
                && m.vertices.iter().all(|v| v.uv == WHITE_UV)
        }
        // Circles are drawn from pre-rasterised discs in the font atlas.
        Shape::Circle(_) | Shape::Text(_) | Shape::Callback(_) => false,
    }
}

/// Replace each run of consecutive solid shapes with the same clip rectangle in `shapes`
/// by one shape that `paint` makes from the run's tessellation (in points); other shapes
/// stay where they are. Returns the new list.
pub fn solid_runs(
    shapes: Vec<ClippedShape>,
    pixels_per_point: f32,
    options: &TessellationOptions,
    mut paint: impl FnMut(Rect, Mesh) -> Shape,
) -> Vec<ClippedShape> {
    let mut tessellator = Tessellator::new(pixels_per_point, *options, [1, 1], Vec::new());
    let mut out: Vec<ClippedShape> = Vec::with_capacity(shapes.len());
    let mut run: Option<(Rect, Mesh)> = None;
    let mut flush = |run: &mut Option<(Rect, Mesh)>, out: &mut Vec<ClippedShape>| {
        if let Some((clip_rect, mesh)) = run.take()
            && !mesh.indices.is_empty()
        {
            out.push(ClippedShape {
                clip_rect,
                shape: paint(clip_rect, mesh),
                transform_after_tessellation: TSTransform::IDENTITY,
            });
        }
    };
    for clipped in shapes {
        let plain = clipped.transform_after_tessellation == TSTransform::IDENTITY;
        if !plain || !is_solid(&clipped.shape) {
            flush(&mut run, &mut out);
            out.push(clipped);
            continue;
        }
        if run
            .as_ref()
            .is_some_and(|(clip, _)| *clip != clipped.clip_rect)
        {
            flush(&mut run, &mut out);
        }
        let (_, mesh) = run.get_or_insert_with(|| (clipped.clip_rect, Mesh::default()));
        tessellator.set_clip_rect(clipped.clip_rect);
        tessellator.tessellate_shape(clipped.shape, mesh);
    }
    flush(&mut run, &mut out);
    out
}

/// The plugin [`install`] adds: [`solid_runs`] into [`SolidRun`] callbacks.
struct SolidShapes;

impl egui::Plugin for SolidShapes {
    fn debug_name(&self) -> &'static str {
        "moit solid shapes"
    }

    fn output_hook(&mut self, ctx: &Context, output: &mut FullOutput) {
        let options = ctx.tessellation_options(|o| *o);
        let ppp = output.pixels_per_point;
        let screen = ctx.content_rect();
        let shapes = std::mem::take(&mut output.shapes);
        // All runs of the frame go into one mesh (one upload); each callback draws its
        // range of indices. A run's place is marked with `Noop` until the mesh is whole
        // (top-level `Noop`s are solid, so none but the marks are left).
        let mut all = Mesh::default();
        let mut ranges: Vec<std::ops::Range<u32>> = Vec::new();
        let mut shapes = solid_runs(shapes, ppp, &options, |_, mesh| {
            let start = all.indices.len() as u32;
            all.append(mesh);
            ranges.push(start..all.indices.len() as u32);
            Shape::Noop
        });
        let frame = Arc::new(SolidFrame {
            rect: screen,
            mesh: all,
            buffers: OnceLock::new(),
        });
        let mut ranges = ranges.into_iter();
        for clipped in &mut shapes {
            if matches!(clipped.shape, Shape::Noop)
                && let Some(range) = ranges.next()
            {
                clipped.shape = Shape::Callback(egui_wgpu::Callback::new_paint_callback(
                    screen,
                    SolidRun {
                        frame: Arc::clone(&frame),
                        range,
                    },
                ));
            }
        }
        output.shapes = shapes;
    }
}

/// Set up the solid shapes for `render_state`'s target: the pipeline goes into the
/// renderer's callback resources and the plugin into `ctx`.
pub fn install(ctx: &Context, render_state: &egui_wgpu::RenderState) {
    let pipeline = SolidPipeline::new(&render_state.device, render_state.target_format);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(pipeline);
    ctx.add_plugin(SolidShapes);
}

/// The render pipeline of the solid shapes.
struct SolidPipeline(wgpu::RenderPipeline);

const SHADER: &str = r"
struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) position: vec2<f32>, @location(1) color: vec4<f32>) -> Out {
    return Out(vec4<f32>(position, 0.0, 1.0), color);
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    return in.color;
}
";

/// Bytes of one vertex: position in clip space (two f32), colour (four u8).
const VERTEX_BYTES: u64 = 12;

impl SolidPipeline {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("moit solid shapes"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("moit solid shapes"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("moit solid shapes"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: VERTEX_BYTES,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Unorm8x4],
                })],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                // egui's blending: premultiplied colours over the frame.
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState {
                        color: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::One,
                            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                            operation: wgpu::BlendOperation::Add,
                        },
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self(pipeline)
    }
}

/// The solid shapes of one frame: their triangles (points) in the clip space of `rect`,
/// the callbacks' viewport, and the GPU buffers, made by the first callback's `prepare`.
struct SolidFrame {
    rect: Rect,
    mesh: Mesh,
    buffers: OnceLock<SolidBuffers>,
}

/// One run of a [`SolidFrame`]: the indices `range` of its mesh.
struct SolidRun {
    frame: Arc<SolidFrame>,
    range: std::ops::Range<u32>,
}

/// The GPU buffers of a [`SolidFrame`].
struct SolidBuffers {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
}

/// The vertices of `mesh` as 12-byte records (two f32, four u8) in the clip space of the
/// viewport `rect` (points).
pub fn vertex_bytes(mesh: &Mesh, rect: Rect) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(mesh.vertices.len() * VERTEX_BYTES as usize);
    let size = rect.size().max(egui::vec2(1.0, 1.0));
    for v in &mesh.vertices {
        let x = 2.0 * (v.pos.x - rect.min.x) / size.x - 1.0;
        let y = 1.0 - 2.0 * (v.pos.y - rect.min.y) / size.y;
        bytes.extend_from_slice(&x.to_le_bytes());
        bytes.extend_from_slice(&y.to_le_bytes());
        bytes.extend_from_slice(&v.color.to_array());
    }
    bytes
}

impl egui_wgpu::CallbackTrait for SolidRun {
    fn prepare(
        &self,
        device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        _resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let frame = &*self.frame;
        frame.buffers.get_or_init(|| {
            let index_bytes: Vec<u8> = frame
                .mesh
                .indices
                .iter()
                .flat_map(|i| i.to_le_bytes())
                .collect();
            SolidBuffers {
                vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("moit solid vertices"),
                    contents: &vertex_bytes(&frame.mesh, frame.rect),
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("moit solid indices"),
                    contents: &index_bytes,
                    usage: wgpu::BufferUsages::INDEX,
                }),
            }
        });
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let (Some(SolidPipeline(pipeline)), Some(buffers)) =
            (resources.get::<SolidPipeline>(), self.frame.buffers.get())
        else {
            return;
        };
        render_pass.set_pipeline(pipeline);
        render_pass.set_vertex_buffer(0, buffers.vertices.slice(..));
        render_pass.set_index_buffer(buffers.indices.slice(..), wgpu::IndexFormat::Uint32);
        render_pass.draw_indexed(self.range.clone(), 0, 0..1);
    }
}
