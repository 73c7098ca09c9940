//! The app under `egui_kittest`, without a GPU: widgets are found by their labels through
//! AccessKit and time is injected by the harness (`step_dt`), so runs are deterministic.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use std::time::{Duration, Instant};

use moit_app::state::TICK;
use moit_app::{AppState, CycleStatus, MoitApp, RunStatus, default_scenario, egui};
use moit_core::models::ModelKind;
use moit_core::scenario::Scenario;

const FRAME: f32 = 1.0 / 60.0;

fn harness(app: MoitApp) -> Harness<'static, MoitApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 760.0))
        .with_step_dt(FRAME)
        .build_ui_state(|ui, app: &mut MoitApp| app.show(ui), app)
}

fn time(h: &Harness<'_, MoitApp>) -> f64 {
    h.state().state.time()
}

/// The model of the default scenario.
fn default_model() -> ModelKind {
    Scenario::builtin(default_scenario()).unwrap().model
}

/// Step the harness (frames of 1/60 s, so the UI keeps running) until the background
/// limit cycle is no longer being computed, or fail after `timeout`.
fn wait_for_cycle(h: &mut Harness<'_, MoitApp>, timeout: Duration) -> CycleStatus {
    let start = Instant::now();
    loop {
        h.step();
        let status = h.state().state.cycle_status().clone();
        if !matches!(status, CycleStatus::Computing) {
            return status;
        }
        assert!(
            start.elapsed() < timeout,
            "no limit cycle after {timeout:?} (t = {})",
            time(h)
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Advance a state by `frames` frames of 1/60 s.
fn run(state: &mut AppState, frames: usize) {
    for _ in 0..frames {
        state.advance(1.0 / 60.0);
    }
}

#[test]
fn app_opens_default_scenario_and_time_advances() {
    let mut h = harness(MoitApp::from_scenario(default_scenario()));
    assert_eq!(h.state().state.model_kind(), default_model());
    // The entrained kneed walker is the default as soon as the core has it.
    if moit_core::scenario::BUILTIN
        .iter()
        .any(|(n, _)| *n == "kneed-walker-cpg")
    {
        assert_eq!(default_scenario(), "kneed-walker-cpg");
    }
    assert!(h.state().state.error().is_none());
    let t0 = time(&h);
    h.run_steps(30);
    let t1 = time(&h);
    // 30 frames of 1/60 s at speed 1: half a second of simulated time, to a tick.
    assert!((t1 - t0 - 0.5).abs() <= 2.0 * TICK, "t0 = {t0}, t1 = {t1}");
    assert_eq!(h.state().state.status(), RunStatus::Running);
    assert!(h.state().state.samples().len() > 30);
    // The readout shows the time and the energy.
    h.get_by_label("Time");
    h.get_by_label("Energy");
    h.get_by_label_contains(" J");
}

#[test]
fn app_pause_freezes_time_and_step_advances_one_tick() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.run_steps(5);
    h.get_by_label("Pause").click();
    h.step();
    assert!(h.state().state.paused());
    let frozen = time(&h);
    h.run_steps(20);
    assert_eq!(time(&h), frozen, "time must not move while paused");
    // The button now reads "Resume".
    h.get_by_label("Resume");

    h.get_by_label("Step").click();
    h.step();
    let stepped = time(&h);
    assert!(
        (stepped - frozen - TICK).abs() < 1e-12,
        "{frozen} -> {stepped}"
    );
    h.run_steps(5);
    assert_eq!(time(&h), stepped, "still paused after a step");

    h.get_by_label("Resume").click();
    h.step();
    h.run_steps(10);
    assert!(time(&h) > stepped);
}

#[test]
fn app_keyboard_space_pauses_and_r_resets() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.run_steps(10);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().state.paused());
    h.key_press(egui::Key::R);
    h.step();
    assert_eq!(time(&h), 0.0);
    h.key_press(egui::Key::S);
    h.step();
    assert!((time(&h) - TICK).abs() < 1e-12);
}

#[test]
fn app_model_picker_switches_to_bouncing_ball() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.get_by_label("Model").click();
    h.run_steps(2);
    h.get_by_label("bouncing-ball").click();
    h.run_steps(2);
    let s = &h.state().state;
    assert_eq!(s.model_kind(), ModelKind::BouncingBall);
    assert_eq!(s.model().kind(), ModelKind::BouncingBall);
    assert!(s.error().is_none(), "{:?}", s.error());
    // The sliders follow the new model's table.
    h.get_by_role_and_label(Role::Slider, "restitution");

    // And through the state API.
    h.state_mut().state.set_model(ModelKind::MassSpring);
    h.run_steps(2);
    assert_eq!(h.state().state.model_kind(), ModelKind::MassSpring);
}

#[test]
fn app_parameter_slider_rebuilds_model_and_restarts() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.run_steps(30);
    assert!(time(&h) > 0.3);
    // A slider found by its label (key and unit), set through AccessKit.
    h.get_by_role_and_label(Role::Slider, "slope (rad)")
        .set_value_accesskit(0.1);
    h.step();
    let s = &h.state().state;
    assert_eq!(s.scenario().params.get("slope"), 0.1);
    assert!(s.error().is_none(), "{:?}", s.error());
    assert!(
        time(&h) <= 2.0 * TICK,
        "the run restarted: t = {}",
        time(&h)
    );

    // Through the state API: the rebuilt model's state follows the new parameters.
    let mut state = MoitApp::from_scenario("bouncing-ball").state;
    state.advance(0.05);
    assert!(state.time() > 0.0);
    state.set_param("restitution", 0.5).unwrap();
    assert_eq!(state.time(), 0.0);
    assert_eq!(state.scenario().params.get("restitution"), 0.5);
    // Out of range: an error, the run goes on unchanged.
    let err = state.set_param("restitution", 7.0).unwrap_err();
    assert!(err.contains("params.restitution"), "{err}");
    assert_eq!(state.error(), Some(err.as_str()));
    assert_eq!(state.scenario().params.get("restitution"), 0.5);
}

#[test]
fn app_wheel_alpha_change_keeps_a_valid_initial_state() {
    // Changing the spoke angle moves the stance range; the app must still restart.
    let mut state = MoitApp::from_scenario("rimless-wheel").state;
    state.set_param("alpha", 0.6).unwrap();
    assert_eq!(state.time(), 0.0);
    for _ in 0..30 {
        state.advance(1.0 / 60.0);
    }
    assert!(state.time() > 0.4, "t = {}", state.time());
    state.set_param("slope", 0.3).unwrap();
    assert!(state.error().is_none());
}

#[test]
fn app_bad_scenario_path_shows_error_and_keeps_running() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("foo.toml");
    std::fs::write(&path, "model = 'rimless-wheel'\n[params]\nalpah = 0.3\n").unwrap();
    let path = path.to_string_lossy().into_owned();

    let mut h = harness(MoitApp::from_scenario(&path));
    let message = h
        .state()
        .state
        .error()
        .map(str::to_owned)
        .expect("an error");
    assert!(message.starts_with("could not open"), "{message}");
    assert!(message.contains("params.alpah: unknown key"), "{message}");
    h.get_by_label_contains("could not open");
    h.get_by_label_contains("alpah");
    // The default scenario runs instead.
    assert_eq!(h.state().state.model_kind(), default_model());
    let t0 = time(&h);
    h.run_steps(10);
    assert!(time(&h) > t0);

    // Dismiss clears it.
    h.get_by_label("Dismiss").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("could not open").is_none());
}

#[test]
fn app_load_and_save_from_the_side_panel() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("saved.toml");
    let mut h = harness(MoitApp::from_scenario("bouncing-ball"));
    h.state_mut().state.set_param("restitution", 0.6).unwrap();
    h.state_mut().scenario_path = saved.to_string_lossy().into_owned();
    h.step();
    h.get_by_label("Save scenario").click();
    h.run_steps(2);
    assert!(
        h.state().state.error().is_none(),
        "{:?}",
        h.state().state.error()
    );
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.contains("restitution = 0.6"), "{text}");

    // Load a missing file: an error, and the current run goes on.
    h.state_mut().scenario_path = dir
        .path()
        .join("missing.toml")
        .to_string_lossy()
        .into_owned();
    h.step();
    h.get_by_label("Load scenario…").click();
    h.run_steps(2);
    h.get_by_label_contains("could not open");
    assert_eq!(h.state().state.model_kind(), ModelKind::BouncingBall);
    assert!(time(&h) > 0.0);

    // Load the saved file back.
    h.state_mut().state.set_model(ModelKind::Duffing);
    h.state_mut().scenario_path = saved.to_string_lossy().into_owned();
    h.step();
    h.get_by_label("Load scenario…").click();
    h.run_steps(2);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(s.model_kind(), ModelKind::BouncingBall);
    assert_eq!(s.scenario().params.get("restitution"), 0.6);
}

#[test]
fn app_ball_comes_to_rest_with_zeno_and_stays_responsive() {
    let mut app = MoitApp::from_scenario("bouncing-ball");
    app.state.speed = 8.0;
    let mut h = harness(app);
    // 9.1 s of simulated time at 8x: about 70 frames.
    for _ in 0..200 {
        h.step();
        if h.state().state.status() == RunStatus::Ended {
            break;
        }
    }
    let s = &h.state().state;
    assert_eq!(s.status(), RunStatus::Ended, "t = {}", s.time());
    assert!(s.status_text().starts_with("Zeno"), "{}", s.status_text());
    assert!(!s.events().is_empty());
    h.get_by_label_contains("Zeno");
    // Ended runs ask for no more frames; Reset restarts.
    h.run();
    h.get_by_label("Reset").click();
    h.step();
    assert_eq!(h.state().state.status(), RunStatus::Running);
    assert!(time(&h) < 0.1);
}

#[test]
fn app_widgets_are_accessible() {
    let h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.check_accessibility();
}

#[test]
fn app_settings_round_trip_with_defaults() {
    let app = MoitApp::from_scenario("ship");
    let settings = app.settings();
    assert_eq!(settings.scenario, "ship");
    // Older settings without some fields still load (serde(default)).
    let restored: moit_app::Settings = settings_with("speed", 2.0);
    assert_eq!(restored.speed, 2.0);
    assert_eq!(restored.scenario, default_scenario());
    assert_eq!(restored.push_size, moit_app::state::DEFAULT_PUSH);
    let app = MoitApp::with_settings(None, restored);
    assert_eq!(app.state.speed, 2.0);
}

/// Settings with only `key = value` set, through the same serde path eframe uses (RON
/// there; TOML here, which the workspace already has).
fn settings_with(key: &str, value: f64) -> moit_app::Settings {
    toml::from_str(&format!("{key} = {value}")).unwrap()
}

#[test]
fn app_limit_cycle_arrives_from_the_background_and_follows_parameters() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    // The job runs on its own thread: the first frames do not wait for it.
    let t0 = Instant::now();
    h.run_steps(3);
    assert!(t0.elapsed() < Duration::from_secs(5));
    assert!(time(&h) > 0.0);
    let status = wait_for_cycle(&mut h, Duration::from_secs(240));
    let CycleStatus::Ready(cycle) = status else {
        panic!("no cycle: {status:?}");
    };
    // tests/kneed_walker.rs: period 0.5643 s, step 0.4727 m.
    assert!(
        (cycle.cycle.period() - 0.5643).abs() < 1e-3,
        "{}",
        cycle.cycle.period()
    );
    assert!(cycle.cycle.is_stable());
    assert!(cycle.orbit.len() > 100);
    // The orbit is one period from the fixed point, through a knee strike (two pieces).
    let last = cycle.orbit.last().unwrap();
    assert!((last.t - cycle.cycle.period()).abs() < 1e-6, "{}", last.t);
    assert!(last.piece >= 1);
    h.get_by_label_contains("limit cycle: T = 0.564");

    // A parameter change asks for the new cycle; it arrives too, and differs.
    h.state_mut().state.set_param("slope", 0.06).unwrap();
    assert!(matches!(
        h.state().state.cycle_status(),
        CycleStatus::Computing
    ));
    let CycleStatus::Ready(steeper) = wait_for_cycle(&mut h, Duration::from_secs(240)) else {
        panic!("no cycle at slope 0.06");
    };
    assert!((steeper.cycle.period() - cycle.cycle.period()).abs() > 1e-4);

    // Models without a cycle say so.
    h.state_mut().state.set_model(ModelKind::MassSpring);
    assert!(matches!(
        h.state().state.cycle_status(),
        CycleStatus::NotApplicable
    ));
}

#[test]
fn app_rapid_parameter_changes_run_one_cycle_job_at_a_time() {
    let mut state = MoitApp::from_scenario("rimless-wheel").state;
    for k in 0..20 {
        state.set_param("slope", 0.05 + 0.001 * k as f64).unwrap();
    }
    let start = Instant::now();
    while matches!(state.cycle_status(), CycleStatus::Computing) {
        state.poll_cycle();
        assert!(start.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(2));
    }
    let c = state.limit_cycle().expect("a cycle");
    // The cycle is that of the last slope: theta just after a strike is slope - alpha.
    let alpha = state.scenario().params.get("alpha");
    assert!(
        (c.cycle.state[0] - (0.069 - alpha)).abs() < 1e-9,
        "{:?}",
        c.cycle.state
    );
}

#[test]
fn app_walker_reports_convergence_to_the_cycle() {
    let mut app = MoitApp::from_scenario("rimless-wheel");
    app.state.speed = 4.0;
    let mut h = harness(app);
    wait_for_cycle(&mut h, Duration::from_secs(60));
    assert!(h.state().state.limit_cycle().is_some());
    for _ in 0..600 {
        h.step();
        if h.state().state.converged() {
            break;
        }
    }
    let s = &h.state().state;
    assert!(s.converged(), "{} at t = {}", s.status_text(), s.time());
    assert!(
        s.status_text().starts_with("converged"),
        "{}",
        s.status_text()
    );
    h.get_by_label_contains("Status: converged");
}

#[test]
fn app_walker_falls_and_says_why() {
    let mut state = MoitApp::from_scenario("kneed-walker").state;
    state.push_size = 3.0;
    // A hard pull stops the walker: it falls back.
    run(&mut state, 10);
    state.push(-1.0).unwrap();
    state.speed = 8.0;
    for _ in 0..300 {
        state.advance(1.0 / 60.0);
        if state.status() == RunStatus::Ended {
            break;
        }
    }
    assert_eq!(state.status(), RunStatus::Ended, "t = {}", state.time());
    assert!(
        state.status_text().starts_with("fell: "),
        "{}",
        state.status_text()
    );
    // No pushing a fallen walker.
    let err = state.push(1.0).unwrap_err();
    assert!(err.contains("reset first"), "{err}");
}

#[test]
fn app_push_and_pull_buttons_and_keys_change_the_stance_leg_rate() {
    // A taller window: at 760 points the side panel scrolls and Push is below its fold
    // (kittest clicks where a widget is, on screen or not).
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 960.0))
        .with_step_dt(FRAME)
        .build_ui_state(
            |ui, app: &mut MoitApp| app.show(ui),
            MoitApp::from_scenario("kneed-walker"),
        );
    h.run_steps(3);
    h.get_by_label("Pause").click();
    h.step();
    let s = &h.state().state;
    let size = s.push_size;
    let dof = s.model().dof().unwrap();
    // The stance angle q1 grows backwards (the hip moves to -x): forward is -q1_dot.
    assert_eq!(s.forward_sign(), -1.0);
    let v0 = s.sim().state()[dof];

    h.get_by_label("Push").click();
    h.step();
    let v1 = h.state().state.sim().state()[dof];
    assert!((v1 - (v0 - size)).abs() < 1e-12, "{v0} -> {v1}");
    assert_eq!(h.state().state.events().back().unwrap().guard, "push");

    h.key_press(egui::Key::L);
    h.step();
    let v2 = h.state().state.sim().state()[dof];
    assert!((v2 - v0).abs() < 1e-12, "{v0} -> {v2}");
    h.key_press(egui::Key::P);
    h.step();
    assert!((h.state().state.sim().state()[dof] - v1).abs() < 1e-12);
    h.get_by_label_contains("push: q1_dot");

    // The size slider.
    h.get_by_role_and_label(Role::Slider, "Push size")
        .set_value_accesskit(0.1);
    h.step();
    assert_eq!(h.state().state.push_size, 0.1);

    // For the wheel, forward is +theta_dot.
    let mut wheel = MoitApp::from_scenario("rimless-wheel").state;
    let w0 = wheel.sim().state()[1];
    wheel.push(1.0).unwrap();
    assert!((wheel.sim().state()[1] - w0 - wheel.push_size).abs() < 1e-12);
}

#[test]
fn app_live_parameter_keeps_the_run_and_restarting_one_resets_it() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.run_steps(60);
    let (t0, events0) = (time(&h), h.state().state.event_count());
    assert!(events0 > 0);
    let samples0 = h.state().state.samples().len();
    // eps is live in the wheel's table: the run goes on from the same state.
    h.get_by_label("Control (live)");
    h.get_by_role_and_label(Role::Slider, "eps")
        .set_value_accesskit(0.5);
    h.step();
    let s = &h.state().state;
    assert_eq!(s.scenario().params.get("eps"), 0.5);
    assert!(s.error().is_none(), "{:?}", s.error());
    assert!(time(&h) >= t0, "{t0} -> {}", time(&h));
    assert!(s.event_count() >= events0);
    assert!(s.samples().len() > samples0, "history kept");
    // Through the state API: the same time and state, the new model.
    let before = (s.time(), s.sim().state().to_vec());
    h.state_mut().state.set_param("eps", 0.2).unwrap();
    let s = &h.state().state;
    assert_eq!((s.time(), s.sim().state().to_vec()), before);
    assert_eq!(s.scenario().params.get("eps"), 0.2);
    // slope restarts.
    h.state_mut().state.set_param("slope", 0.1).unwrap();
    assert_eq!(time(&h), 0.0);
    assert_eq!(h.state().state.event_count(), 0);

    // CPG parameters get their own group; h_i is live in the walker-CPG table.
    let mut h = harness(MoitApp::from_scenario("kneed-walker-cpg"));
    h.run_steps(30);
    h.get_by_label("CPG");
    let t0 = time(&h);
    h.get_by_role_and_label(Role::Slider, "h_i")
        .set_value_accesskit(0.31);
    h.step();
    assert_eq!(h.state().state.scenario().params.get("h_i"), 0.31);
    assert!(time(&h) >= t0);
    h.get_by_role_and_label(Role::Slider, "tau1 (s)");
}

#[test]
fn app_walker_leaves_foot_prints_forward_and_draws_both_legs() {
    let mut app = MoitApp::from_scenario("kneed-walker");
    app.state.speed = 4.0;
    let mut h = harness(app);
    h.run_steps(60);
    let s = &h.state().state;
    assert!(s.is_walker());
    let d = s.drawing();
    use moit_core::pose::Role as R;
    assert!(d.segments.iter().any(|g| g.role == R::Stance));
    assert!(d.segments.iter().any(|g| g.role == R::Swing));
    let prints: Vec<[f32; 2]> = s.footprints().iter().copied().collect();
    // About 7 steps in 4 s; knee strikes do not add prints.
    assert!(prints.len() >= 5, "{prints:?}");
    let heel_strikes = s
        .events()
        .iter()
        .filter(|e| e.guard == "heel-strike")
        .count();
    assert_eq!(prints.len(), heel_strikes + 1, "{prints:?}");
    for w in prints.windows(2) {
        let step = w[1][0] - w[0][0];
        assert!((0.3..0.6).contains(&step), "step {step}: {prints:?}");
        assert!(w[1][1] < w[0][1], "downhill");
    }
    // The camera follows the hip: the trail moves forward too.
    let trail = s.trail();
    assert!(trail.back().unwrap()[0] > trail.front().unwrap()[0] + 1.0);
}

#[test]
fn app_every_model_opens_runs_and_draws() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    for &kind in ModelKind::ALL {
        h.state_mut().state.set_model(kind);
        h.run_steps(10);
        let s = &h.state().state;
        assert_eq!(s.model_kind(), kind);
        assert!(s.error().is_none(), "{kind}: {:?}", s.error());
        assert!(time(&h) > 0.0, "{kind}");
        assert!(!s.drawing().segments.is_empty(), "{kind}");
        let (q, v) = s.phase_indices();
        assert!(q < s.model().dim() && v < s.model().dim());
        let walker = matches!(
            kind,
            ModelKind::CompassGait
                | ModelKind::ArcFootWalker
                | ModelKind::SimplestWalker
                | ModelKind::KneedWalker
                | ModelKind::KneedWalkerCpg
                | ModelKind::KneedWalkerTerrain
                | ModelKind::KneedWalkerTorso
                | ModelKind::KneedWalkerTorsoCpg
        );
        assert_eq!(s.is_walker(), walker, "{kind}");
    }
}

#[test]
fn app_phase_pair_and_time_series_channel_are_selectable() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    h.run_steps(5);
    assert_eq!(h.state().state.phase_indices(), (0, 3));
    h.get_by_label("Phase pair").click();
    h.run_steps(2);
    h.get_by_label("q2_dot vs q2").click();
    h.run_steps(2);
    assert_eq!(h.state().state.phase_indices(), (1, 4));

    // The series defaults to the phase coordinate; any state component can be chosen.
    assert_eq!(h.state().state.series_index(), 1);
    h.get_by_label("Series").click();
    h.run_steps(2);
    h.get_by_label("x_foot").click();
    h.run_steps(2);
    assert_eq!(h.state().state.series_index(), 6);

    // For CPG models the default channel is the CPG's output.
    for (name, output) in [
        ("ball-cpg", "CPG output: paddle (m)"),
        ("kneed-walker-cpg", "CPG output: hip torque (N m)"),
    ] {
        let mut state = MoitApp::from_scenario(name).state;
        run(&mut state, 30);
        let names = state.series_names();
        let c = state.series_index();
        assert_eq!(names[c], output, "{name}");
        let f = state.series(c);
        let values: Vec<f64> = state.samples().iter().filter_map(&f).collect();
        assert_eq!(values.len(), state.samples().len());
        assert!(values.iter().any(|v| v.abs() > 1e-6), "{name}: {values:?}");
    }
}

#[test]
fn app_exports_the_trace_as_csv() {
    let dir = tempfile::tempdir().unwrap();
    let stem = dir.path().join("walk").to_string_lossy().into_owned();
    let mut app = MoitApp::from_scenario("kneed-walker");
    app.export_path = stem.clone();
    let mut h = harness(app);
    h.run_steps(60);
    h.get_by_label("Export CSV").click();
    h.step();
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    let text = std::fs::read_to_string(format!("{stem}.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,mode,q1,q2,q3,q1_dot,q2_dot,q3_dot,x_foot,step_time,energy,event"
    );
    let rows: Vec<&str> = lines.collect();
    // 1 s at 120 samples per second, plus the jumps.
    assert!(rows.len() >= 120, "{}", rows.len());
    assert!(rows.iter().any(|r| r.ends_with(",knee-strike-")));
    assert!(rows.iter().any(|r| r.ends_with(",heel-strike+")));
    h.get_by_label_contains("exported");
}

#[test]
fn app_png_export_crops_the_phase_portrait() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("phase.png");
    let mut image = egui::ColorImage::filled([200, 100], egui::Color32::BLACK);
    image.pixels[100 * 200 / 2 + 150] = egui::Color32::RED;
    let region = egui::Rect::from_min_max(egui::pos2(50.0, 25.0), egui::pos2(90.0, 45.0));
    // 2 pixels per point: the region is 80 × 40 pixels from (100, 50).
    moit_app::export::write_png_region(&image, region, 2.0, &path).unwrap();
    let png = image::open(&path).unwrap().to_rgba8();
    assert_eq!(png.dimensions(), (80, 40));
    assert_eq!(png.get_pixel(50, 0).0, [255, 0, 0, 255]);
    let outside = egui::Rect::from_min_max(egui::pos2(500.0, 0.0), egui::pos2(600.0, 10.0));
    let err = moit_app::export::write_png_region(&image, outside, 1.0, &path).unwrap_err();
    assert!(err.contains("outside"), "{err}");

    // The button asks for a screenshot (written by the integration's callback); with an
    // empty path it says why instead.
    let mut app = MoitApp::from_scenario("rimless-wheel");
    app.export_path = "  ".into();
    let mut h = harness(app);
    h.run_steps(2);
    h.get_by_label("Export PNG").click();
    h.step();
    h.get_by_label_contains("no path given");
}

/// The terrain editor (issue: "a list of slope segments; the look-ahead offset
/// controller on or off"): shown for the terrain walker only; adding a segment, a preset
/// and the look-ahead switch change the scenario and restart the run; a bad segment
/// keeps the run and shows the core's message.
#[test]
fn terrain_editor_edits_segments_and_the_controller() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    h.run_steps(2);
    assert!(h.query_by_label("Add segment").is_none());
    let mut h = harness(MoitApp::from_scenario("kneed-walker-terrain"));
    h.run_steps(2);
    let n = h.state().state.terrain().unwrap().segments.len();
    let restarts = h.state().state.restarts();
    h.get_by_label("Add segment").click();
    h.run_steps(2);
    let state = &h.state().state;
    assert_eq!(state.terrain().unwrap().segments.len(), n + 1);
    assert_eq!(
        state.scenario().terrain.as_ref().unwrap().segments.len(),
        n + 1
    );
    assert!(state.restarts() > restarts);
    // The run walks the edited terrain.
    h.run_steps(30);
    assert!(time(&h) > 0.2 && h.state().state.status() != RunStatus::Ended);
    // The switch turns the controller off (a live parameter).
    assert_eq!(h.state().state.scenario().params.get("look_ahead"), 1.0);
    h.get_by_label("Look-ahead offset controller").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scenario().params.get("look_ahead"), 0.0);
    // A bad terrain from code: message kept, terrain unchanged, still running.
    let before = h.state().state.terrain().unwrap().clone();
    let bad = vec![moit_core::terrain::Segment {
        length: 1.0,
        slope: 2.0,
    }];
    let e = h.state_mut().state.set_terrain(bad).unwrap_err();
    assert!(e.contains("terrain.segments[0].slope"), "{e}");
    h.run_steps(2);
    assert_eq!(h.state().state.terrain().unwrap(), &before);
    assert!(h.state().state.error().is_some());
}

#[test]
fn app_runs_a_thesis_experiment_in_its_window_and_shows_the_comparison() {
    use moit_app::experiments::{ExperimentStatus, Experiments};
    let dir = tempfile::tempdir().unwrap();
    let mut app = MoitApp::from_scenario(default_scenario());
    app.export_path = dir.path().join("run").to_string_lossy().into_owned();
    let mut h = harness(app);
    h.step();
    assert!(
        h.query_by_label("Run all").is_none(),
        "the window starts closed"
    );
    h.get_by_label("Experiments").click();
    h.run_steps(2);
    h.get_by_label("Run all");
    // Pick the rimless wheel's section and run it; the walker keeps running meanwhile.
    h.get_by_label("1.3.5").click();
    h.run_steps(2);
    h.get_by_label("Run 1.3.5").click();
    h.step();
    let i = Experiments::index("1.3.5").unwrap();
    // The frame that handled the click returned before the run's result was collected
    // (a frame polls before it draws the window): the run is on another thread.
    assert!(h.state().experiments.busy());
    let start = Instant::now();
    while matches!(
        h.state().experiments.status(i),
        Some(ExperimentStatus::Running)
    ) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "1.3.5 never finished"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.run_steps(2);
    let Some(ExperimentStatus::Done(Ok(e))) = h.state().experiments.status(i) else {
        panic!("{:?}", h.state().experiments.status(i));
    };
    assert!(e.rows.iter().all(|r| r.agrees));
    // The table: the wheel's Floquet multiplier against cos²(2α), agreeing.
    h.get_by_label_contains("Floquet multiplier vs cos^2(2a)");
    assert_eq!(
        h.query_all_by_label("0.500000").count(),
        2,
        "moit's and the thesis's"
    );
    assert_eq!(h.query_all_by_label("yes").count(), 3);
    h.get_by_label(&format!(
        "1 of {} sections run (3 comparisons, 0 disagreements)",
        moit_core::experiments::SECTIONS.len()
    ));
    h.get_by_label("Run 1.3.5 again");
    // Save the report next to the exports: the section's table, as `moit reproduce` has it.
    h.get_by_label("Save report").click();
    h.run_steps(2);
    h.get_by_label_contains("saved the report to");
    let md = std::fs::read_to_string(dir.path().join("run-experiments.md")).unwrap();
    assert!(md.contains("## 1.3.5 — ") && md.contains("| Floquet multiplier vs cos^2(2a) |"));
    // The basin of the running gait (the entrained walker on level ground).
    h.get_by_label("Basin of the running gait").click();
    h.step();
    let start = Instant::now();
    while h.state().experiments.busy() {
        assert!(start.elapsed() < Duration::from_secs(300), "no basin");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.run_steps(2);
    // The entrained walker on level ground: docs/experiments.md's numbers.
    h.get_by_label_contains("back on the cycle for k from 0.90 to 1.50 (13 of 21 starts");
    assert!(
        h.query_by_label_contains("for earlier parameters")
            .is_none()
    );
    // New parameters: the result says whose it is.
    h.state_mut().state.set_param("slope", 0.01).unwrap();
    h.run_steps(2);
    h.get_by_label_contains("for earlier parameters: compute again");
    // Closing the window keeps the result.
    h.get_by_label("Experiments").click();
    h.run_steps(2);
    assert!(h.query_by_label("Run all").is_none());
    assert!(matches!(
        h.state().experiments.status(i),
        Some(ExperimentStatus::Done(Ok(_)))
    ));
}

#[test]
fn app_cycle_line_shows_the_fixed_point_and_every_multiplier_on_hover() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    let CycleStatus::Ready(c) = wait_for_cycle(&mut h, Duration::from_secs(120)) else {
        panic!("no limit cycle for the passive walker");
    };
    assert!(h.query_by_label("Floquet multipliers").is_none());
    h.get_by_label_contains("limit cycle: T =").hover();
    // egui shows a tooltip once the pointer has rested for its delay (0.5 s).
    h.run_steps(60);
    h.get_by_label("Floquet multipliers");
    let shown = h.query_all_by_label_contains("(modulus ").count();
    assert_eq!(shown, c.cycle.fixed_point.multipliers.len());
    assert!(shown >= 3);
    // The passive gait on 0.0504 rad: period 0.564328 s, q1* = 0.188185.
    h.get_by_label("0.564328 s");
    h.get_by_label("q1");
    h.get_by_label_contains("0.18818");
}

/// The text of the first label containing `needle`.
fn label_text(h: &Harness<'_, MoitApp>, needle: &str) -> String {
    let node = h.get_by_label_contains(needle);
    let node = node.accesskit_node();
    node.label().or_else(|| node.value()).unwrap_or_default()
}

/// The number after `prefix` in `text`, up to the next space.
fn number_after(text: &str, prefix: &str) -> f64 {
    let rest = &text[text
        .find(prefix)
        .unwrap_or_else(|| panic!("{prefix:?} in {text:?}"))
        + prefix.len()..];
    rest.split_whitespace().next().unwrap().parse().unwrap()
}

/// Step until neither the current nor the reference cycle is being computed.
fn wait_for_both_cycles(h: &mut Harness<'_, MoitApp>, timeout: Duration) {
    let start = Instant::now();
    loop {
        h.step();
        let s = &h.state().state;
        let computing = |c: &CycleStatus| matches!(c, CycleStatus::Computing);
        if !computing(s.cycle_status()) && !computing(s.reference_cycle_status()) {
            return;
        }
        assert!(start.elapsed() < timeout, "no cycles after {timeout:?}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Issue 16: the speed slider of the group panel maps the run live, and the phase
/// portrait's panel shows the predicted period `T_ref / s` (the reference cycle mapped by
/// the action, no simulation) beside the measured one: equal, the speed action being
/// exact on the kneed walker.
#[test]
fn app_group_panel_speed_predicts_the_measured_period() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    h.get_by_label("Group actions");
    h.get_by_label("Reset to identity");
    let CycleStatus::Ready(reference) = wait_for_cycle(&mut h, Duration::from_secs(240)) else {
        panic!("no cycle for the passive walker");
    };
    assert!(h.query_by_label_contains("predicted period").is_none());
    let t0 = time(&h);
    h.get_by_role_and_label(Role::Slider, "speed")
        .set_value_accesskit(1.25);
    h.step();
    let s = &h.state().state;
    assert_eq!(s.scenario().params.get("speed"), 1.25);
    assert!(s.error().is_none(), "{:?}", s.error());
    assert!(time(&h) >= t0, "live: the run goes on");
    // The reference is the cycle found at the identity: nothing to compute again.
    let kept = s.reference_cycle().expect("the reference cycle is kept");
    assert_eq!(kept.cycle.period(), reference.cycle.period());
    h.get_by_label_contains("g: scale a = 1.0000, offset b = 0.0000 rad, time scale s = 1.2500");
    h.get_by_label_contains("g^-1: scale a = 1.0000, offset b = 0.0000 rad, time scale s = 0.8000");
    h.get_by_label("exact: a symmetry here");
    wait_for_both_cycles(&mut h, Duration::from_secs(240));
    h.run_steps(2);
    let predicted = number_after(&label_text(&h, "predicted period"), "T_ref / s = ");
    let measured = number_after(&label_text(&h, "measured period"), "T = ");
    println!("speed 1.25: predicted T = {predicted:.9} s, measured T = {measured:.9} s");
    assert!((predicted - reference.cycle.period() / 1.25).abs() < 1e-9);
    assert!(
        (predicted - measured).abs() <= 1e-6 * measured,
        "predicted {predicted}, measured {measured}"
    );
    let conjugacy = label_text(&h, "conjugacy error");
    assert!(conjugacy.contains("(exact: should be ~0)"), "{conjugacy}");
    let e = number_after(&conjugacy, "= ");
    println!("{conjugacy}");
    assert!(e < 1e-5, "{conjugacy}");
    let p = h.state().state.prediction().unwrap();
    assert_eq!(p.orbit.len(), reference.orbit.len());
    println!(
        "kneed-walker: T_ref = {:.12} s, T_ref / 1.25 = {:.12} s, measured {:.12} s",
        p.reference_period,
        p.period,
        p.measured_period.unwrap()
    );
    // The predicted cycle is drawn, in the legend under its own name.
    assert!(h.query_by_label("predicted (g · cycle)").is_some());

    // Back to the identity: one change, the prediction goes.
    h.get_by_label("Reset to identity").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scenario().params.get("speed"), 1.0);
    assert!(h.state().state.actions_at_identity());
    assert!(h.query_by_label_contains("predicted period").is_none());

    // The default scenario, the entrained walker: the CPG is transformed by the adjoint,
    // and the speed action is exact there too.
    let mut h = harness(MoitApp::from_scenario(default_scenario()));
    wait_for_cycle(&mut h, Duration::from_secs(240));
    h.state_mut().state.set_param("speed", 1.25).unwrap();
    wait_for_both_cycles(&mut h, Duration::from_secs(240));
    h.run_steps(2);
    let p = h.state().state.prediction().expect("a prediction");
    let measured = p.measured_period.expect("a measured cycle");
    println!(
        "{}: T_ref = {:.12} s, T_ref / 1.25 = {:.12} s, measured {measured:.12} s, conjugacy {:.2e}",
        default_scenario(),
        p.reference_period,
        p.period,
        p.conjugacy_error.unwrap()
    );
    assert!(p.exact);
    assert!((p.period - measured).abs() <= 1e-6 * measured);
    h.get_by_label_contains("(exact: should be ~0)");
}

/// The keys nudge the speed (Up/Down) and the offset (Right/Left); an out-of-range value
/// keeps the previous one and shows the core's message.
#[test]
fn app_group_keys_nudge_and_bad_values_keep_the_previous_one() {
    let mut h = harness(MoitApp::from_scenario("rimless-wheel"));
    h.run_steps(5);
    let key = |h: &mut Harness<'_, MoitApp>, k| {
        h.key_press(k);
        h.step();
    };
    let get = |h: &Harness<'_, MoitApp>, k| h.state().state.scenario().params.get(k);
    key(&mut h, egui::Key::ArrowUp);
    assert_eq!(get(&h, "speed"), 1.05);
    key(&mut h, egui::Key::ArrowUp);
    key(&mut h, egui::Key::ArrowDown);
    assert_eq!(get(&h, "speed"), 1.05);
    key(&mut h, egui::Key::ArrowRight);
    assert_eq!(get(&h, "offset"), 0.01);
    key(&mut h, egui::Key::ArrowLeft);
    key(&mut h, egui::Key::ArrowLeft);
    assert_eq!(get(&h, "offset"), -0.01);
    assert!(
        h.state().state.error().is_none(),
        "{:?}",
        h.state().state.error()
    );
    assert_eq!(h.state().state.status(), RunStatus::Running);

    // Out of range from a key: the value stays, the core's error shows.
    // (The wheel's speed stops at 1.8: sped up further it would leave the ground.)
    h.state_mut().state.set_param("speed", 1.8).unwrap();
    key(&mut h, egui::Key::ArrowUp);
    assert_eq!(get(&h, "speed"), 1.8);
    let err = h.state().state.error().expect("an error").to_string();
    assert!(
        err.contains("params.speed") && err.contains("[0.2, 1.8]"),
        "{err}"
    );
    h.get_by_label_contains("params.speed");
    // And from the state API.
    let err = h.state_mut().state.set_param("speed", 0.1).unwrap_err();
    assert!(err.contains("params.speed"), "{err}");
    assert_eq!(get(&h, "speed"), 1.8);

    // A model without an offset ignores Left and Right.
    h.state_mut().state.set_model(ModelKind::BouncingBall);
    h.step();
    let has_offset = h
        .state()
        .state
        .action_specs()
        .iter()
        .any(|s| s.key == "offset");
    assert!(!has_offset, "the bouncing ball has no offset action");
    let before = h.state().state.scenario().params.clone();
    key(&mut h, egui::Key::ArrowRight);
    assert!(h.state().state.error().is_none());
    assert_eq!(h.state().state.scenario().params, before);
}

/// A time shift moves the clock, also backwards: the history starts again at the new
/// time, and the run goes on from the same state.
#[test]
fn app_time_shift_moves_the_clock_and_restarts_the_history() {
    let mut state = MoitApp::from_scenario("rimless-wheel").state;
    run(&mut state, 60);
    let (t0, x0) = (state.time(), state.sim().state().to_vec());
    state.set_param("time_shift", -0.5).unwrap();
    assert!(
        (state.time() - (t0 - 0.5)).abs() < 1e-12,
        "{t0} -> {}",
        state.time()
    );
    assert_eq!(state.sim().state(), &x0[..]);
    assert_eq!(state.samples().len(), 1, "the history starts again");
    run(&mut state, 30);
    let times: Vec<f64> = state.samples().iter().map(|s| s.t).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
    assert!(state.trace().rows.iter().all(|r| r.t >= t0 - 0.5 - 1e-12));
    assert_eq!(state.status(), RunStatus::Running);
}

/// The walkers' energy action is the thesis's approximation: the panel says so. On the
/// CPG walker the adjoint is a switch.
#[test]
fn app_group_panel_labels_approximations_and_has_the_adjoint_switch() {
    let mut h = harness(MoitApp::from_scenario("kneed-walker"));
    h.step();
    h.state_mut().state.set_param("energy", 1.1).unwrap();
    h.step();
    assert!(!h.state().state.group_action_is_exact());
    h.get_by_label_contains("approximation: the run may differ");

    let mut h = harness(MoitApp::from_scenario("kneed-walker-cpg"));
    h.step();
    h.get_by_label("adjoint: transform the CPG too").click();
    h.step();
    assert_eq!(h.state().state.scenario().params.get("adjoint"), 0.0);
    // With the plant at the identity, "plant only" is still exact.
    assert!(h.state().state.group_action_is_exact());
    h.state_mut().state.set_param("speed", 1.2).unwrap();
    h.step();
    assert!(!h.state().state.group_action_is_exact());
}

/// Step the harness until `done` holds of the state, or fail after `frames` frames.
fn step_until(
    h: &mut Harness<'_, MoitApp>,
    frames: usize,
    what: &str,
    done: impl Fn(&AppState) -> bool,
) {
    for _ in 0..frames {
        if done(&h.state().state) {
            return;
        }
        h.step();
    }
    let s = &h.state().state;
    panic!(
        "not {what} after {frames} frames (t = {}, status {}, messages {:?})",
        s.time(),
        s.status_text(),
        s.transition_messages()
    );
}

fn disabled(h: &Harness<'_, MoitApp>, label: &str) -> bool {
    h.get_by_label(label).accesskit_node().is_disabled()
}

#[test]
fn app_walker_stops_with_the_button_and_walks_again() {
    use moit_core::transition::{Primitive, Request};
    let mut h = harness(MoitApp::from_scenario("kneed-walker-cpg"));
    h.state_mut().state.speed = 4.0;
    h.state_mut().state.stop_at_t_max = false;
    h.run_steps(10);
    assert!(h.state().state.can_switch());
    assert!(!disabled(&h, "Stop"));
    assert!(disabled(&h, "Walk"), "walk only while standing");
    let walker_dim = h.state().state.sim().state().len();
    h.get_by_label("Stop").click();
    step_until(&mut h, 5, "asked to stop", |s| {
        s.waiting() == Some(Request::Stop)
    });
    // Asked to stop: the support-leg plot appears.
    h.step();
    h.get_by_label("Support leg");
    step_until(&mut h, 300, "standing", |s| {
        s.primitive() == Primitive::Stand
    });
    h.run_steps(30);
    {
        let s = &h.state().state;
        assert!(s.outcome().is_none(), "{:?}", s.outcome());
        assert_eq!(s.switches().len(), 1);
        assert_eq!(s.switches()[0].request, Request::Stop);
        // The stance's layout; the plots that assume one started again at the switch.
        assert_eq!(s.sim().state().len(), 2);
        assert!(s.samples().iter().all(|x| x.x.len() == 2));
        assert!(s.stance_view().is_some(), "the stance's portrait");
        assert!(
            s.status_text().starts_with("standing"),
            "{}",
            s.status_text()
        );
        // The journey has both primitives and the switch, in one layout.
        let j = s.journey();
        assert!(j.iter().any(|r| r.primitive == Primitive::Walk));
        assert!(j.iter().any(|r| r.event == "stop+"));
        // No push on the stance: the button is off and a key press only says why.
        assert!(!s.can_push());
    }
    assert!(disabled(&h, "Push"));
    assert!(disabled(&h, "Stop"));
    h.key_press(egui::Key::P);
    h.step();
    let error = h.state().state.error().unwrap_or_default().to_string();
    assert!(error.contains("standing"), "{error}");
    assert!(!disabled(&h, "Walk"));
    h.get_by_label("Walk").click();
    h.step();
    step_until(&mut h, 1500, "walking again", |s| {
        s.primitive() == Primitive::Walk && s.switches().len() == 2
    });
    h.run_steps(60);
    let s = &h.state().state;
    assert!(s.outcome().is_none(), "{:?}", s.outcome());
    assert_eq!(s.primitive(), Primitive::Walk);
    assert!(
        s.transition_messages().is_empty(),
        "{:?}",
        s.transition_messages()
    );
    assert_eq!(s.sim().state().len(), walker_dim);
    assert!(s.journey().iter().any(|r| r.event == "go+"));
    // Walking again, a push works (the walker's model rebuilt under the switcher).
    let dof = s.model().dof().unwrap();
    let v0 = s.sim().state()[dof];
    h.state_mut().state.set_paused(true);
    h.state_mut().state.push(1.0).unwrap();
    let s = &h.state().state;
    assert!((s.sim().state()[dof] - v0 + s.push_size).abs() < 1e-12);
}

#[test]
fn app_walk_stop_scenario_stands_exports_its_journey_and_keeps_counting() {
    use moit_core::transition::Primitive;
    let mut state = AppState::open("walk-stop");
    assert!(state.error().is_none(), "{:?}", state.error());
    run(&mut state, 150);
    assert_eq!(state.primitive(), Primitive::Walk, "the stop waits for 3 s");
    let events_walking = state.event_count();
    run(&mut state, 150);
    assert_eq!(state.primitive(), Primitive::Stand);
    assert!(
        state.event_count() >= events_walking,
        "the count carries on"
    );
    assert!(state.switches()[0].t >= 3.0);
    // A live change while standing keeps the stance and says when it applies.
    let t = state.time();
    state.set_param("h_o", 0.45).unwrap();
    assert_eq!(state.primitive(), Primitive::Stand);
    assert_eq!(state.time(), t);
    assert!(state.notice().unwrap_or_default().contains("walks again"));
    assert_eq!(state.switcher().unwrap().walker().params.get("h_o"), 0.45);
    // The export: the stance's trace, and the journey beside it.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv").to_string_lossy().into_owned();
    state.export_csv(&csv).unwrap();
    let journey = std::fs::read_to_string(AppState::journey_path(&csv)).unwrap();
    assert!(journey.starts_with("t,primitive,"), "{journey:.80}");
    assert!(journey.contains(",stand,") && journey.contains(",walk,"));
    let trace = std::fs::read_to_string(&csv).unwrap();
    assert!(
        trace.lines().next().unwrap().contains("q_dot"),
        "the stance's columns"
    );
}

#[test]
fn app_stance_portrait_has_the_bands_the_basin_and_the_quarters() {
    use moit_app::state::StanceAction;
    let mut h = harness(MoitApp::from_scenario("stance-fast"));
    h.run_steps(2);
    let view = h.state().state.stance_view().expect("a stance");
    // d = 0.4727, foot = 0.05: q_ds = d/2, q_s = d/2 + foot (thesis 7.1).
    assert!((view.q_ds - 0.23635).abs() < 1e-12);
    assert!((view.q_s - 0.28635).abs() < 1e-12);
    assert!(view.schedule);
    assert_eq!((view.eps, view.eps_energy), (1.6, Some(0.8)));
    // The drawn ellipse is the core's basin boundary: inside just within, outside beyond.
    let stance = *h.state().state.model().as_stance().unwrap();
    for p in view.basin(view.eps, 40) {
        assert!(stance.in_basin(0.999 * p[0], 0.999 * p[1], view.eps));
        assert!(!stance.in_basin(1.001 * p[0], 1.001 * p[1], view.eps));
    }
    h.get_by_label_contains("q_s = 0.2863 m");
    // The active action alternates by quarters (the supervisor's modes).
    let mut seen = Vec::new();
    for _ in 0..90 {
        h.step();
        let a = h.state().state.stance_view().unwrap().action;
        if seen.last() != Some(&a) {
            seen.push(a);
        }
    }
    assert!(
        seen.starts_with(&[StanceAction::Speed, StanceAction::Energy]),
        "{seen:?}"
    );
    h.get_by_label_contains("now: ");
    // The energy is per unit mass.
    h.get_by_label_contains(" J/kg");
}

#[test]
fn app_choice_parameters_are_combo_boxes_and_the_stance_toggles_work() {
    use moit_core::models::group::SPEED;
    let mut h = harness(MoitApp::from_scenario("stance"));
    h.run_steps(2);
    // `region` and `schedule` are choices: combo boxes, not sliders.
    assert!(h.query_by_role_and_label(Role::Slider, "region").is_none());
    h.get_by_role_and_label(Role::ComboBox, "region");
    h.get_by_label("schedule").click();
    h.run_steps(2);
    h.get_by_label("fast").click();
    h.run_steps(2);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(s.scenario().params.get("schedule"), 1.0);
    let mode = s.model().mode_name(s.sim().mode()).into_owned();
    assert!(mode.contains('/'), "the supervisor's mode: {mode}");
    assert!(
        disabled(&h, "speed action"),
        "the schedule applies eps_speed itself"
    );

    // Fast convergence off, then the speed action on: speed = eps_speed.
    h.get_by_label("fast convergence").click();
    h.run_steps(2);
    assert_eq!(h.state().state.scenario().params.get("schedule"), 0.0);
    h.get_by_label("speed action").click();
    h.run_steps(2);
    let s = &h.state().state;
    assert_eq!(s.scenario().params.get(SPEED), 1.6);
    assert_eq!(s.stance_view().unwrap().eps, 1.6);
    // Fast convergence on again puts the group's speed back to 1 (the schedule's rule).
    h.get_by_label("fast convergence").click();
    h.run_steps(2);
    let s = &h.state().state;
    assert!(s.error().is_none(), "{:?}", s.error());
    assert_eq!(s.scenario().params.get(SPEED), 1.0);

    // CPG: the entrained stance, and back.
    h.get_by_label("CPG entrainment").click();
    h.run_steps(2);
    assert_eq!(h.state().state.model_kind(), ModelKind::StanceCpg);
    assert!(disabled(&h, "fast convergence"));
    h.get_by_label("CPG entrainment").click();
    h.run_steps(2);
    assert_eq!(h.state().state.model_kind(), ModelKind::Stance);
}

#[test]
fn app_stop_off_a_walker_is_refused_with_the_reason_and_the_run_goes_on() {
    let mut state = AppState::open("rimless-wheel");
    assert!(!state.can_switch());
    let err = state.request_stop().unwrap_err();
    assert!(err.contains("no legs"), "{err}");
    assert_eq!(state.error(), Some(err.as_str()));
    run(&mut state, 10);
    assert_eq!(state.status(), RunStatus::Running);
    // A walker can stop but not walk while it walks.
    let mut walker = AppState::open("kneed-walker");
    let err = walker.request_walk().unwrap_err();
    assert!(err.contains("only while standing"), "{err}");
    walker.request_stop().unwrap();
    assert!(walker.request_stop().unwrap_err().contains("waiting"));
}

/// The Walk button goes within a few stance periods of the press, whatever the app's
/// tick (the core's `Switcher::run_until` handles a mid-stance crossing found in the step
/// that reaches its end time: with the app's 1/120 s ticks that is almost every step).
#[test]
fn app_walk_goes_within_a_few_stance_periods() {
    use moit_core::transition::Primitive;
    let mut state = AppState::open("kneed-walker-cpg");
    state.stop_at_t_max = false;
    run(&mut state, 60);
    state.request_stop().unwrap();
    run(&mut state, 120);
    assert_eq!(state.primitive(), Primitive::Stand);
    state.request_walk().unwrap();
    let asked = state.time();
    // The Switcher alone, stepped to the same times in 0.5 s chunks, walks 5.7 s later.
    while state.primitive() == Primitive::Stand && state.time() < asked + 10.0 {
        run(&mut state, 30);
    }
    assert_eq!(state.primitive(), Primitive::Walk, "t = {}", state.time());
}
