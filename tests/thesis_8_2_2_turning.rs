//! Thesis 8.2.2, turning (SPEC-CH5-7-8 §3.2, AC-TU-1..3): the sagittal plane yaws about
//! the stance foot, the 2-D run unchanged; the prints on the closed-form circles; the
//! friction warning; the 3-D pose's geometry; the game's characters walking circles.

use moit::game::Character;
use moit::models::out_of_plane::TURN_RATE;
use moit::pose::Role;
use moit::scenario::Scenario;
use moit::sim::{EventLog, RowKind, Trace};
use moit::world::turning::{circle_through, side_radius, turn_radius};
use moit::world::{Side, WorldPose, WorldTracker, walk_circle, world_columns};

fn walker(name: &str, turn_rate: f64) -> Scenario {
    let mut s = Scenario::builtin(name).unwrap();
    s.params.set(TURN_RATE, turn_rate).unwrap();
    s
}

/// Every recorded state's bits of a 10 s trace.
fn bits(s: &Scenario) -> Vec<u64> {
    let mut sim = s.simulation().unwrap();
    let mut trace = Trace::every_step(&sim);
    sim.run_until(10.0, &mut trace);
    trace
        .rows
        .iter()
        .flat_map(|r| std::iter::once(r.t).chain(r.x.iter().copied()))
        .map(f64::to_bits)
        .collect()
}

#[test]
fn ac_tu_1_the_2d_run_is_bit_identical_for_any_turn_rate() {
    for name in [
        "kneed-walker",
        "kneed-walker-cpg",
        "simplest-walker",
        "compass-gait",
    ] {
        let base = bits(&walker(name, 0.0));
        assert!(base.len() > 100, "{name}");
        for omega in [0.7, -3.0] {
            assert_eq!(
                base,
                bits(&walker(name, omega)),
                "{name} at turn_rate {omega}"
            );
        }
    }
}

#[test]
fn ac_tu_2_prints_lie_on_the_closed_form_circles() {
    let s = Scenario::builtin("kneed-walker").unwrap();
    for omega in [0.3, 1.0, -2.0] {
        let c = walk_circle(&s, omega, 15).unwrap();
        let r = turn_radius(c.step, omega, c.period).abs();
        assert!(
            (c.radius_measured - r).abs() < 1e-9,
            "{omega}: {} vs {r}",
            c.radius_measured
        );
        assert!(c.spread < 1e-9, "{omega}: {}", c.spread);
        assert!(c.heading_error < 1e-9, "{omega}: {}", c.heading_error);
        // Inner prints (the left for a left turn) on the smaller circle: the minus sign.
        let ((i0, i1), (o0, o1)) = c.side_measured;
        let (ri, ro) = c.side_radii;
        assert!(ri < r && r < ro, "{ri} {r} {ro}");
        for d in [i0, i1] {
            assert!((d - ri).abs() < 1e-9, "{omega} inner {d} vs {ri}");
        }
        for d in [o0, o1] {
            assert!((d - ro).abs() < 1e-9, "{omega} outer {d} vs {ro}");
        }
        // The sign derived in world::turning: + for the inner side would miss by 2 R w cos.
        let wrong = side_radius(r, 0.1, omega, c.period, false);
        assert!((i0 - wrong).abs() > 1e-3);
        // Left turn: prints circle counter-clockwise, heading grows.
        let p = c.tracker.footprints();
        assert_eq!(p[1].side, Side::Right);
        assert_eq!(p[2].side, Side::Left);
        assert!((p[15].psi - 15.0 * omega * c.period).abs() < 1e-9);
    }
}

#[test]
fn ac_tu_3_a_turn_needing_more_friction_than_mu_is_warned_of() {
    let c = walk_circle(&Scenario::builtin("kneed-walker").unwrap(), 1.0, 10).unwrap();
    let v = c.tracker.mean_speed().unwrap();
    // On the cycle the mean speed is the step over the period.
    assert!((v - c.step / c.period).abs() < 1e-9, "{v}");
    let need = c.tracker.needed_friction().unwrap();
    assert!((need - v * 1.0 / 9.81).abs() < 1e-12, "{need}");
    assert!(c.tracker.friction_warning().is_none()); // mu = 0.8
    // The same run with little friction: the turn needs more than it has.
    let s = walker("kneed-walker", 1.0);
    let model = s.build().unwrap();
    let mut sim = s.simulation().unwrap();
    let (mode, x0) = (sim.mode(), sim.state().to_vec());
    let mut log = EventLog::default();
    sim.run_until(10.0, &mut log);
    let mut p = s.params.clone();
    p.set("mu", 0.5 * need).unwrap();
    let mut t = WorldTracker::new(&*model, &p, 0.0, mode, &x0);
    for e in &log.events {
        t.on_event(&*model, e);
    }
    let w = t.friction_warning().unwrap();
    assert!(
        w.contains("params.turn_rate") && w.contains("largest turn rate"),
        "{w}"
    );
    let limit = t.largest_turn_rate().unwrap();
    assert!((limit - 0.5 * need * 9.81 / t.mean_speed().unwrap()).abs() < 1e-12);
}

#[test]
fn the_3d_pose_keeps_the_lengths_and_puts_the_feet_beside_the_centreline() {
    let s = walker("kneed-walker", 0.6);
    let model = s.build().unwrap();
    let mut sim = s.simulation().unwrap();
    let mut log = EventLog::default();
    let mut tracker = WorldTracker::new(&*model, &s.params, 0.0, sim.mode(), sim.state());
    sim.run_until(3.3, &mut log);
    for e in &log.events {
        tracker.on_event(&*model, e);
    }
    let (mode, x, u) = (sim.mode(), sim.state(), sim.input());
    let d = model.draw(mode, x, u);
    let pose = tracker.pose(&*model, sim.time(), mode, x, u);
    let legs: Vec<_> = d
        .segments
        .iter()
        .filter(|s| s.role != Role::Ground)
        .collect();
    for (s2, s3) in legs.iter().zip(&pose.segments) {
        assert_eq!(s2.role, s3.role);
        let (l2, l3) = ((s2.b - s2.a).length(), (s3.b - s3.a).length());
        assert!((l2 - l3).abs() < 1e-5, "{l2} {l3}");
    }
    // The stance leg on the last print's side: its foot w from the centreline print.
    let last = *tracker.footprints().last().unwrap();
    let foot = pose
        .segments
        .iter()
        .find(|s| s.role == Role::Stance)
        .unwrap()
        .a;
    let c = glam_vec(last.centre);
    let lateral = (foot - c).truncate().length();
    assert!((lateral - 0.1).abs() < 1e-4, "{lateral}");
    // Each bone's rotation turns its local +z onto it.
    for j in pose.joints.iter().filter(|j| j.name != "pelvis") {
        let seg = pose
            .segments
            .iter()
            .find(|s| (s.a - j.position).length() < 1e-6)
            .unwrap();
        let dir = (seg.b - seg.a).normalize();
        assert!(
            (j.rotation * moit::glam::Vec3::Z - dir).length() < 1e-5,
            "{}",
            j.name
        );
    }
    assert!((pose.heading as f64 - 0.6 * sim.time()).abs() < 1e-5);
}

fn glam_vec(p: [f64; 3]) -> moit::glam::Vec3 {
    moit::glam::Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

#[test]
fn the_swing_foot_lands_on_its_print() {
    let s = walker("kneed-walker", -1.5);
    let model = s.build().unwrap();
    let mut sim = s.simulation().unwrap();
    let mut tracker = WorldTracker::new(&*model, &s.params, 0.0, sim.mode(), sim.state());
    let mut log = EventLog::default();
    sim.run_until(6.0, &mut log);
    let mut landed = 0;
    for e in &log.events {
        let strike = model
            .biped()
            .unwrap()
            .is_heel_strike(e.mode_before, e.guard);
        let before = tracker.pose(&*model, e.t, e.mode_before, &e.x_before, &[]);
        tracker.on_event(&*model, e);
        if strike {
            let swing_foot = before
                .segments
                .iter()
                .rfind(|s| s.role == Role::Swing)
                .unwrap()
                .b;
            let print = tracker.footprints().last().unwrap().position;
            assert!((swing_foot - print).length() < 1e-4, "{swing_foot} {print}");
            landed += 1;
        }
    }
    assert!(landed >= 8);
}

#[test]
fn world_columns_follow_the_hip_and_the_heading() {
    let s = walker("kneed-walker", 0.5);
    let mut sim = s.simulation().unwrap();
    let mut trace = Trace::every_step(&sim);
    sim.run_until(8.0, &mut trace);
    trace.close(&sim);
    let model = s.build().unwrap();
    let w = world_columns(&*model, &s.params, &trace);
    assert_eq!(w.rows.len(), trace.rows.len());
    for (row, cols) in trace.rows.iter().zip(&w.rows) {
        assert!((cols[3] - 0.5 * row.t).abs() < 1e-12);
        assert_eq!(cols[4], 0.0);
    }
    // The hip's world position is continuous across each jump (the new stance's plane
    // takes over where the old one left it), not only its 2-D one.
    let mut jumps = 0;
    for (k, pair) in trace.rows.windows(2).enumerate() {
        if let (RowKind::BeforeJump(_), RowKind::AfterJump(_)) = (pair[0].kind, pair[1].kind) {
            let (a, b) = (w.rows[k], w.rows[k + 1]);
            let gap = (b[0] - a[0]).hypot(b[1] - a[1]).hypot(b[2] - a[2]);
            assert!(gap < 1e-9, "row {k}: {gap}");
            jumps += 1;
        }
    }
    assert!(jumps > 10);
    // Turning left: the path bends towards +y.
    assert!(w.rows.last().unwrap()[1] > 0.3);
}

/// Footprints `from..` of a character: the circle through three of them, and the
/// closed form from their mean step and strike interval.
fn radii(c: &Character, from: usize) -> (f64, f64) {
    let p = &c.footprints()[from..];
    let n = p.len() - 1;
    let xy = |k: usize| [p[k].centre[0], p[k].centre[1]];
    let step = (0..n)
        .map(|k| (xy(k + 1)[0] - xy(k)[0]).hypot(xy(k + 1)[1] - xy(k)[1]))
        .sum::<f64>()
        / n as f64;
    let period = (p[n].t - p[0].t) / n as f64;
    let (_, measured) = circle_through(xy(0), xy(n / 3), xy(2 * n / 3)).unwrap();
    (
        measured,
        turn_radius(step, c.world().turn_rate(), period).abs(),
    )
}

#[test]
fn three_game_characters_walk_circles_of_the_closed_form_radii() {
    let mut crowd: Vec<Character> = [0.25, 0.5, 1.0]
        .iter()
        .map(|w| Character::new(&walker("kneed-walker-cpg", *w), 1.0 / 600.0).unwrap())
        .collect();
    let mut pose = WorldPose::default();
    for _frame in 0..60 * 40 {
        for c in crowd.iter_mut() {
            c.step(1.0 / 60.0);
            c.world_pose_into(&mut pose);
        }
    }
    let mut last = f64::INFINITY;
    for c in &crowd {
        assert!(c.outcome().is_none());
        let settled = c.footprints().iter().position(|f| f.t > 20.0).unwrap();
        let (measured, closed) = radii(c, settled);
        assert!(
            (measured - closed).abs() < 1e-3 * closed,
            "{measured} vs {closed}"
        );
        // Faster turns, smaller circles.
        assert!(closed < last);
        last = closed;
    }
}

#[test]
fn a_character_keeps_its_heading_while_it_stands() {
    let mut c = Character::new(&walker("kneed-walker-cpg", 0.5), 1.0 / 600.0).unwrap();
    c.step(3.0);
    c.stop().unwrap();
    let mut pose = WorldPose::default();
    let mut focus = None::<moit::glam::Vec3>;
    let mut max_jump = 0.0f32;
    for _ in 0..5 * 60 {
        c.step(1.0 / 60.0);
        c.world_pose_into(&mut pose);
        if let Some(f) = focus {
            max_jump = max_jump.max((pose.focus - f).length());
        }
        focus = Some(pose.focus);
    }
    assert_eq!(c.primitive(), moit::transition::Primitive::Stand);
    let standing = c.heading();
    c.step(1.0);
    assert_eq!(c.heading(), standing);
    let prints = c.footprints().len();
    c.walk().unwrap();
    for _ in 0..10 * 60 {
        c.step(1.0 / 60.0);
        c.world_pose_into(&mut pose);
        if let Some(f) = focus {
            max_jump = max_jump.max((pose.focus - f).length());
        }
        focus = Some(pose.focus);
    }
    assert_eq!(c.primitive(), moit::transition::Primitive::Walk);
    assert!(c.heading() > standing + 0.5, "{} {standing}", c.heading());
    assert!(c.footprints().len() > prints + 5);
    // No teleport at the stop or the go: the hip moves at most ~a frame's travel.
    assert!(max_jump < 0.1, "{max_jump}");
}

#[test]
fn a_model_that_does_not_walk_is_drawn_in_the_xz_plane() {
    let s = Scenario::builtin("rimless-wheel").unwrap();
    let model = s.build().unwrap();
    let sim = s.simulation().unwrap();
    let t = WorldTracker::new(&*model, &s.params, 0.0, sim.mode(), sim.state());
    assert!(!t.is_walker() && t.footprints().is_empty());
    let d = model.draw(sim.mode(), sim.state(), sim.input());
    let p = t.pose(&*model, 0.0, sim.mode(), sim.state(), sim.input());
    assert_eq!(p.segments.len(), d.segments.len());
    for (a, b) in d.segments.iter().zip(&p.segments) {
        assert_eq!((b.a.x, b.a.y, b.a.z), (a.a.x, 0.0, a.a.y));
    }
}

#[test]
fn the_turning_rows_agree() {
    // Section 8.2.2 lists the sway rows first (one a known disagreement, tests/experiments.rs).
    let e = moit::experiments::run("8.2.2").unwrap();
    let turning: Vec<_> = e
        .rows
        .iter()
        .filter(|r| r.quantity.starts_with("AC-TU"))
        .collect();
    for r in &turning {
        assert!(r.agrees, "{}: {} vs {}", r.quantity, r.moit, r.reference);
    }
    assert!(turning.len() >= 11, "{}", turning.len());
}
