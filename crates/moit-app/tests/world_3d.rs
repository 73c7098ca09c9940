//! The world views (3-D, top-down, frontal; thesis 8.2) under `egui_kittest`, no GPU:
//! they open from the top bar and draw the walker, its footprints and its path; a drag
//! orbits the camera; the out-of-plane parameters have their panel (a checkbox for each
//! switch, a combo for the sway's mode) and a value the model refuses is shown while the
//! run goes on.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

use moit_app::{MoitApp, RunStatus, egui};

fn harness(app: MoitApp) -> Harness<'static, MoitApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 760.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut MoitApp| app.show(ui), app)
}

fn walker() -> Harness<'static, MoitApp> {
    let mut app = MoitApp::from_scenario("kneed-walker-cpg");
    app.world.open = false;
    app.state.speed = 4.0;
    harness(app)
}

#[test]
fn world_views_open_from_the_top_bar_and_draw_the_walker() {
    let mut h = walker();
    h.run_steps(3);
    assert_eq!(
        h.state().world.drawn,
        Default::default(),
        "closed: nothing drawn"
    );
    h.get_by_label("3-D world").click();
    h.run_steps(90);
    assert!(h.state().world.open);
    let drawn = h.state().world.drawn;
    let p = drawn.perspective;
    assert!(p.grid > 50, "{p:?}");
    assert!(
        p.segments >= 4 && p.discs >= 1,
        "both legs and the hip: {p:?}"
    );
    assert!(p.footprints >= 3, "a few steps in 6 s: {p:?}");
    assert!(p.path >= 10, "{p:?}");
    let top = drawn.top;
    assert!(
        top.footprints >= 3 && top.path >= 10 && top.grid > 0,
        "{top:?}"
    );
    let front = drawn.front;
    assert!(front.segments >= 4 && front.footprints == 0, "{front:?}");
    assert_eq!(h.state().state.status(), RunStatus::Running);
    // Closed again: the 2-D canvas alone.
    h.get_by_label("3-D world").click();
    h.run_steps(2);
    assert!(!h.state().world.open);
}

#[test]
fn dragging_the_3d_view_orbits_and_scrolling_zooms() {
    let mut h = walker();
    h.state_mut().world.open = true;
    h.run_steps(3);
    let before = h.state().world.orbit;
    // The 3-D view is the central panel's top right quarter: between the side panel
    // (300 points) and the plots (440), below the top bar.
    let at = egui::pos2(720.0, 200.0);
    h.hover_at(at);
    h.drag_at(at);
    h.run_steps(1);
    h.hover_at(at + egui::vec2(60.0, 30.0));
    h.run_steps(1);
    h.drop_at(at + egui::vec2(60.0, 30.0));
    h.run_steps(1);
    let after = h.state().world.orbit;
    assert!(after.yaw != before.yaw, "{before:?} -> {after:?}");
    assert!(after.pitch > before.pitch, "dragging down raises the eye");
    h.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 120.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Unknown,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(20);
    assert!(
        h.state().world.orbit.distance < after.distance,
        "scroll up: closer"
    );
}

#[test]
fn out_of_plane_panel_has_checkboxes_and_a_combo() {
    let mut h = walker();
    h.run_steps(2);
    h.get_by_label("Out of plane: feet, sway, turning");
    for key in ["sway_comp", "sway_clearance"] {
        let node = h.get_by_label(key);
        assert_eq!(node.accesskit_node().role(), Role::CheckBox, "{key}");
    }
    for label in ["sway_mode", "turn_rate (rad/s)", "foot_r", "hip_width (m)"] {
        assert!(h.query_all_by_label(label).count() >= 1, "{label}");
    }
    h.get_by_label("sway_comp").click();
    h.run_steps(2);
    let s = &h.state().state;
    match s.error() {
        // Until the model sways, the core refuses the switch: shown, the run goes on.
        Some(message) => assert!(!message.is_empty()),
        None => assert_eq!(s.scenario().params.get("sway_comp"), 1.0),
    }
    assert_eq!(s.status(), RunStatus::Running);
}

#[test]
fn a_refused_out_of_plane_value_is_shown_and_the_run_goes_on() {
    let mut h = walker();
    h.run_steps(2);
    let t0 = h.state().state.time();
    let result = h.state_mut().state.set_param("foot_r", 0.5);
    h.run_steps(30);
    let s = &h.state().state;
    assert!(s.time() > t0 + 1.0, "the run went on");
    match result {
        Err(message) => {
            assert_eq!(s.error(), Some(message.as_str()));
            h.get_by_label(&message);
        }
        Ok(()) => assert_eq!(s.scenario().params.get("foot_r"), 0.5),
    }
}

#[test]
fn a_live_turn_rate_keeps_the_world_path_continuous_and_a_restart_resets_it() {
    let mut h = walker();
    h.run_steps(60);
    let restarts = h.state().state.restarts();
    let t_change = h.state().state.time();
    let before = h.state().state.world_path().len();
    h.state_mut().state.set_param("turn_rate", 0.6).unwrap();
    assert_eq!(
        h.state().state.restarts(),
        restarts,
        "turn_rate applies live"
    );
    h.run_steps(120);
    let s = &h.state().state;
    let path: Vec<_> = s.world_path().iter().copied().collect();
    assert!(path.len() > before, "the path went on");
    for w in path.windows(2) {
        assert!(
            (w[1] - w[0]).length() < 0.05,
            "the hip's world path jumps: {} -> {}",
            w[0],
            w[1]
        );
    }
    let tracker = s.world_tracker().unwrap();
    let heading = tracker.heading(s.time());
    assert!(
        (heading - 0.6 * (s.time() - t_change)).abs() < 1e-9,
        "heading {heading} from t = {t_change}"
    );
    assert!(
        path.last().unwrap().y > 0.2,
        "turned left: {:?}",
        path.last()
    );
    let prints = tracker.footprints().len();
    assert!(prints > 5);
    h.state_mut().state.reset();
    h.run_steps(1);
    let s = &h.state().state;
    assert!(s.world_tracker().unwrap().footprints().len() < prints);
    assert!(s.world_path().len() < 10);
    assert!(
        s.world_path().front().unwrap().truncate().length() < 0.5,
        "back at the origin"
    );
}

#[test]
fn a_turn_needing_more_friction_than_the_feet_have_is_warned_of() {
    let mut h = walker();
    h.state_mut()
        .state
        .set_params(&[("turn_rate", 1.0), ("mu", 0.0)])
        .unwrap();
    h.run_steps(150);
    let warning = h
        .state()
        .state
        .friction_warning()
        .expect("a warning after two steps");
    assert!(warning.contains("turn_rate"), "{warning}");
    h.get_by_label(&format!("Friction: {warning}"));
    assert_eq!(h.state().state.status(), RunStatus::Running);
}
