//! The fish's swim view (thesis 8.4) under `egui_kittest`, no GPU: the fish opens in the
//! top-down view with its joints' plots; the arrows steer it through the offset and speed
//! actions (clamped to their ranges); the head's trail grows as it swims forward; the
//! selector picks the four joints the plots show.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use moit_app::state::SWIM_TRAIL;
use moit_app::{MoitApp, OFFSET_STEP, RunStatus, SWIM_SPEED_STEP, egui};

fn harness(app: MoitApp) -> Harness<'static, MoitApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 760.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut MoitApp| app.show(ui), app)
}

fn fish() -> Harness<'static, MoitApp> {
    harness(MoitApp::from_scenario("fish"))
}

fn param(h: &Harness<'_, MoitApp>, key: &str) -> f64 {
    h.state().state.scenario().params.get(key)
}

fn press(h: &mut Harness<'_, MoitApp>, key: egui::Key) {
    h.key_press(key);
    h.step();
}

#[test]
fn the_fish_opens_in_the_swim_view_with_its_joints_and_action_sliders() {
    let mut h = fish();
    h.run_steps(20);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(s.status(), RunStatus::Running);
    let joints = s.fish().expect("a fish").joints();
    let drawn = h.state().swim.drawn;
    assert!(drawn.frames >= 19, "{drawn:?}");
    assert_eq!(drawn.spine, joints + 2, "head, every joint, tail");
    assert!(drawn.grid >= 4, "{drawn:?}");
    assert_eq!(drawn.joints, [0, 2, 4, 6], "the default four joints");
    for label in [
        "Joints: phase plot (thesis fig. 8.18)",
        "Joint angles q_i(t), the last 2 s (fig. 8.19)",
        "Swim speed v",
        "Curvature κ",
        "Heading ψ",
        "Swum",
        "steer: Left/Right: turn (offset), Up/Down: speed",
    ] {
        h.get_by_label(label);
    }
    // The four actions steered together, together near the top of the side panel.
    let sliders = [
        "offset (rad)",
        "speed",
        "energy",
        "lag: time shift between joints (periods)",
    ];
    let tops: Vec<f32> = sliders
        .iter()
        .map(|l| h.get_by_role_and_label(Role::Slider, l).rect().top())
        .collect();
    for w in tops.windows(2) {
        assert!(w[0] < w[1], "in this order: {tops:?}");
    }
    assert!(tops[3] - tops[0] < 120.0, "one after the other: {tops:?}");
    assert!(
        tops[3] < 700.0,
        "above the fold of a 760-point window: {tops:?}"
    );
    // The legend names the plotted joints, in both plots.
    assert_eq!(h.query_all_by_label("q4").count(), 2);
    assert_eq!(h.query_all_by_label("q1").count(), 0);

    // Another model: the usual canvas and plots, no swim view.
    h.state_mut()
        .state
        .set_model(moit_core::models::ModelKind::RimlessWheel);
    let frames = h.state().swim.drawn.frames;
    h.run_steps(5);
    assert_eq!(h.state().swim.drawn.frames, frames);
    assert!(h.query_by_label("Swim speed v").is_none());
    h.get_by_label("Phase portrait");
}

#[test]
fn arrows_steer_the_offset_and_the_speed_within_their_ranges() {
    let mut h = fish();
    h.run_steps(5);
    let restarts = h.state().state.restarts();
    // Left turns left: a positive offset.
    press(&mut h, egui::Key::ArrowLeft);
    assert_eq!(param(&h, "offset"), OFFSET_STEP);
    press(&mut h, egui::Key::ArrowLeft);
    press(&mut h, egui::Key::ArrowRight);
    press(&mut h, egui::Key::ArrowRight);
    press(&mut h, egui::Key::ArrowRight);
    assert_eq!(param(&h, "offset"), -OFFSET_STEP);
    press(&mut h, egui::Key::ArrowUp);
    assert_eq!(param(&h, "speed"), 1.0 + SWIM_SPEED_STEP);
    press(&mut h, egui::Key::ArrowDown);
    press(&mut h, egui::Key::ArrowDown);
    assert_eq!(param(&h, "speed"), 1.0 - SWIM_SPEED_STEP);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(s.restarts(), restarts, "the actions apply live");
    assert_eq!(s.status(), RunStatus::Running);

    // At the ends of the ranges the keys stop there, with no error.
    h.state_mut().state.set_param("offset", 0.3).unwrap();
    h.state_mut().state.set_param("speed", 2.95).unwrap();
    press(&mut h, egui::Key::ArrowLeft);
    press(&mut h, egui::Key::ArrowUp);
    assert_eq!(param(&h, "offset"), 0.3);
    assert_eq!(param(&h, "speed"), 3.0, "clamped to the table's 3");
    press(&mut h, egui::Key::ArrowUp);
    assert_eq!(param(&h, "speed"), 3.0);
    assert!(h.state().state.error().is_none());
}

#[test]
fn the_fish_swims_forward_and_its_trail_grows() {
    let mut h = fish();
    h.run_steps(2);
    let start = *h.state().state.swim_path().back().unwrap();
    let len = h.state().state.swim_path().len();
    h.run_steps(180);
    let s = &h.state().state;
    let path = s.swim_path();
    assert!(path.len() > len + 300, "{} -> {}", len, path.len());
    assert!(path.len() <= SWIM_TRAIL);
    let head = *path.back().unwrap();
    assert!(
        head[0] > start[0] + 1.0,
        "3 s at about 1 m/s: {start:?} -> {head:?}"
    );
    assert!(head[1].abs() < 0.2, "straight on: {head:?}");
    let r = s.swim_readout().unwrap();
    assert!(r.speed > 0.1, "{r:?}");
    assert!(r.distance >= head[0] - start[0], "{r:?}");
    let drawn = h.state().swim.drawn;
    assert!(drawn.trail > 10, "{drawn:?}");
    // A restart starts the trail and the distance again.
    h.state_mut().state.reset();
    h.run_steps(1);
    let s = &h.state().state;
    assert!(s.swim_path().len() < 10);
    assert!(s.swim_readout().unwrap().distance < 0.1);
}

#[test]
fn a_left_offset_curves_the_path_left() {
    let mut h = fish();
    h.run_steps(2);
    for _ in 0..5 {
        press(&mut h, egui::Key::ArrowLeft);
    }
    assert!((param(&h, "offset") - 5.0 * OFFSET_STEP).abs() < 1e-12);
    let heading = h.state().state.swim_readout().unwrap().heading;
    h.run_steps(240);
    let r = h.state().state.swim_readout().unwrap();
    assert!(r.curvature > 0.0, "{r:?}");
    assert!(r.heading > heading + 0.3, "turned left: {heading} -> {r:?}");
    let head = *h.state().state.swim_path().back().unwrap();
    assert!(head[1] > 0.1, "left of the start: {head:?}");
}

#[test]
fn the_selector_picks_the_plotted_joints() {
    let mut h = fish();
    h.run_steps(3);
    h.get_by_value("joint 2").click();
    h.run_steps(2);
    h.get_by_label("joint 3").click();
    h.run_steps(2);
    assert_eq!(h.state().state.swim_joints(), [0, 3, 4, 6]);
    assert_eq!(h.state().swim.drawn.joints, [0, 3, 4, 6]);
    assert_eq!(h.query_all_by_label("q3").count(), 2, "in both legends");
    assert_eq!(h.query_all_by_label("q2").count(), 0);
    // A fish with fewer joints: the slots stay within them.
    h.state_mut().state.set_param("joints", 4.0).unwrap();
    h.run_steps(3);
    assert_eq!(h.state().state.swim_joints(), [0, 3, 3, 3]);
    assert_eq!(h.state().swim.drawn.spine, 6);
}

#[test]
fn the_fish_turn_scenario_circles_left() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/fish-turn.toml");
    let mut h = harness(MoitApp::from_scenario(path));
    h.run_steps(2);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(param(&h, "offset"), 0.05);
    h.run_steps(120);
    let r = h.state().state.swim_readout().unwrap();
    assert!(r.heading > 0.2, "{r:?}");
    assert_eq!(h.state().state.status(), RunStatus::Running);
}
