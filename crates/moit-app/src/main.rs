//! `moit-app [SCENARIO]`: the moit window. SCENARIO is a built-in scenario name or a
//! `.toml` path; without it the last scenario used (or the default) opens.
//!
//! Environment: `MOIT_APP_FRAME_LOG=1` logs the renderer, then every 2 s the mean, p50 and
//! p95 frame time, `ui()` time, eframe's CPU time and the process's CPU time per frame to
//! stderr; `MOIT_APP_NO_VSYNC=1` presents without vsync; `MOIT_APP_WINDOW=WxH` sets the
//! window's size in points (both for measuring); `MOIT_APP_FEATHERING=0|1` forces egui's
//! anti-aliasing off or on (default: off on a software renderer, on otherwise);
//! `MOIT_APP_DITHERING=1` turns egui's dithering on (default off);
//! `MOIT_APP_SOLID_SHADER=0|1` forces `moit_app::solid` (untextured shapes drawn with a
//! one-line shader) off or on (default: on with a software renderer, off otherwise);
//! `MOIT_APP_OPEN=motion-graph` opens the *Motion graph* window computing its defaults,
//! `MOIT_APP_OPEN=world-3d` the world views (3-D, top-down, frontal).

use moit_app::{MoitApp, egui};

fn main() -> eframe::Result {
    let arg = std::env::args().nth(1);
    if matches!(arg.as_deref(), Some("-h" | "--help")) {
        let names: Vec<&str> = moit_core::scenario::BUILTIN
            .iter()
            .map(|(n, _)| *n)
            .collect();
        println!(
            "usage: moit-app [SCENARIO]\n\nSCENARIO: a built-in scenario ({}) or a .toml path\n(default: the last one used, else {})",
            names.join(", "),
            moit_core::scenario::DEFAULT_SCENARIO
        );
        return Ok(());
    }
    let mut wgpu_options = eframe::egui_wgpu::WgpuConfiguration::default();
    if std::env::var("MOIT_APP_NO_VSYNC").as_deref() == Ok("1") {
        // For measuring: present without waiting for a vertical blank.
        wgpu_options.surface.present_mode = eframe::wgpu::PresentMode::AutoNoVsync;
    }
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        wgpu_options,
        // Dithering adds per-pixel noise against banding in smooth gradients, which the
        // app does not draw; under software rendering it costs ~5% of a frame's CPU.
        dithering: std::env::var("MOIT_APP_DITHERING").as_deref() == Ok("1"),
        viewport: egui::ViewportBuilder::default()
            .with_title("moit")
            .with_inner_size(window_size())
            .with_min_inner_size([800.0, 480.0]),
        ..Default::default()
    };
    eframe::run_native(
        "moit",
        options,
        Box::new(move |cc| Ok(Box::new(MoitApp::new(cc, arg)))),
    )
}

/// The window's size in points: `MOIT_APP_WINDOW=WxH` (for measuring), else 1280x760.
fn window_size() -> [f32; 2] {
    std::env::var("MOIT_APP_WINDOW")
        .ok()
        .and_then(|v| {
            let (w, h) = v.split_once('x')?;
            Some([w.trim().parse().ok()?, h.trim().parse().ok()?])
        })
        .filter(|[w, h]: &[f32; 2]| w.is_finite() && h.is_finite())
        .map_or([1280.0, 760.0], |[w, h]| [w.max(800.0), h.max(480.0)])
}
