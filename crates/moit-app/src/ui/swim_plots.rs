//! The fish's plots (thesis 8.4) in the right panel: four chosen joints (a selector, by
//! default 0, 2, 4 and 6) in one phase plot `(q_i, q̇_i)`, overlapping because every joint
//! runs the same cycle (fig. 8.18), and their angles `q_i(t)` over the last seconds, each a
//! lag behind the one before (fig. 8.19). The lines are the state's recorded samples.

use std::collections::VecDeque;

use eframe::egui::{self, ComboBox, Rect, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points};

use super::palette::JOINT_COLORS;
use super::plot_lines::{plot_frame, x_axis};
use crate::series::{Sample, pieces};
use crate::state::AppState;

/// Seconds of history in the phase plot (a few joint periods).
const PHASE_WINDOW: f64 = 3.0;
/// Seconds of history in the time series.
const SERIES_WINDOW: f64 = 2.0;

/// The selector, the phase plot and the time series; returns the phase plot's rect (for
/// the PNG export) and the joints shown.
pub(super) fn swim_plots(ui: &mut egui::Ui, state: &mut AppState) -> (Rect, [usize; 4]) {
    let Some(n) = state.fish().map(|f| f.joints()) else {
        return (Rect::NOTHING, [0; 4]);
    };
    let joints = state.swim_joints();
    ui.label(RichText::new("Joints: phase plot (thesis fig. 8.18)").strong());
    selector(ui, state, joints, n);
    let lag = state.scenario().params.try_get("lag").unwrap_or(0.0);
    ui.label(
        RichText::new(format!(
            "one cycle for every joint; joint i runs i · lag = i · {lag:.3} periods behind joint 0"
        ))
        .small()
        .weak(),
    );
    let height = ((ui.available_height() - 60.0) * 0.55).max(120.0);
    let rect = phase_plot(ui, state, joints, n, height);
    ui.add_space(6.0);
    ui.label(
        RichText::new(format!(
            "Joint angles q_i(t), the last {SERIES_WINDOW:.0} s (fig. 8.19)"
        ))
        .strong(),
    );
    series_plot(ui, state, joints);
    (rect, joints)
}

/// Four combo boxes, one per plotted joint (shown as `joint i`).
fn selector(ui: &mut egui::Ui, state: &mut AppState, joints: [usize; 4], n: usize) {
    ui.horizontal(|ui| {
        ui.label("show");
        for (slot, &joint) in joints.iter().enumerate() {
            let mut picked = joint;
            ComboBox::from_id_salt(("swim-joint", slot))
                .selected_text(RichText::new(format!("joint {joint}")).color(JOINT_COLORS[slot]))
                .width(64.0)
                .show_ui(ui, |ui| {
                    for i in 0..n {
                        ui.selectable_value(&mut picked, i, format!("joint {i}"));
                    }
                });
            if picked != joint {
                state.set_swim_joint(slot, picked);
            }
        }
    });
}

/// The samples of the last `window` seconds.
fn recent(
    samples: &VecDeque<Sample>,
    now: f64,
    window: f64,
) -> std::collections::vec_deque::Iter<'_, Sample> {
    let start = samples.partition_point(|s| s.t < now - window);
    samples.range(start..)
}

/// Plot lines of `f` over the recent samples, in the joint's colour.
fn joint_lines(
    plot: &mut egui_plot::PlotUi<'_>,
    state: &AppState,
    window: f64,
    slot: usize,
    name: &str,
    f: impl Fn(&Sample) -> Option<[f64; 2]>,
) {
    let lines = pieces(recent(state.samples(), state.time(), window), f);
    for (k, line) in lines.into_iter().enumerate() {
        let points: Vec<[f64; 2]> = line.into_iter().map(|(_, p)| p).collect();
        plot.line(
            Line::new(name, PlotPoints::new(points))
                .color(JOINT_COLORS[slot])
                .width(2.0)
                .id((name, slot, k)),
        );
    }
}

/// `(q_i, q̇_i)` of the four joints, the current state of each marked.
fn phase_plot(
    ui: &mut egui::Ui,
    state: &AppState,
    joints: [usize; 4],
    n: usize,
    height: f32,
) -> Rect {
    let x = state.sim().state();
    let response = Plot::new("swim-phase")
        .show_background(false)
        .height(height)
        .custom_x_axes(vec![x_axis("q_i (rad)".into())])
        .y_axis_label("q_i_dot (rad/s)")
        .legend(Legend::default().position(egui_plot::Corner::RightBottom))
        .show(ui, |plot| {
            for (slot, &j) in joints.iter().enumerate() {
                let name = format!("q{j}");
                let pair = |s: &Sample| Some([*s.x.get(j)?, *s.x.get(n + j)?]);
                joint_lines(plot, state, PHASE_WINDOW, slot, &name, pair);
                if let (Some(&q), Some(&v)) = (x.get(j), x.get(n + j)) {
                    plot.points(
                        Points::new(name.clone(), PlotPoints::new(vec![[q, v]]))
                            .color(JOINT_COLORS[slot])
                            .radius(5.0)
                            .id(("swim-now", slot)),
                    );
                }
            }
        });
    plot_frame(ui, &response.transform);
    response.response.rect
}

/// `q_i(t)` of the four joints over the last [`SERIES_WINDOW`] seconds.
fn series_plot(ui: &mut egui::Ui, state: &AppState, joints: [usize; 4]) {
    let height = ui.available_height().max(100.0);
    let response = Plot::new("swim-series")
        .show_background(false)
        .height(height)
        .custom_x_axes(vec![x_axis("t (s)".into())])
        .y_axis_label("q_i (rad)")
        .legend(Legend::default().position(egui_plot::Corner::RightBottom))
        .show(ui, |plot| {
            for (slot, &j) in joints.iter().enumerate() {
                let name = format!("q{j}");
                let angle = |s: &Sample| Some([s.t, *s.x.get(j)?]);
                joint_lines(plot, state, SERIES_WINDOW, slot, &name, angle);
            }
        });
    plot_frame(ui, &response.transform);
}
