//! The game-embedding API: fixed substeps, determinism, poses, pushes.

use moit::game::Character;
use moit::pose::Drawing;
use moit::scenario::Scenario;

fn wheel() -> Character {
    Character::new(&Scenario::builtin("rimless-wheel").unwrap(), 1.0 / 600.0).unwrap()
}

#[test]
fn frames_advance_in_whole_substeps_without_drift() {
    let mut c = wheel();
    for _ in 0..600 {
        c.step(1.0 / 60.0);
    }
    assert!((c.time() - 10.0).abs() < 1e-9, "{}", c.time());
    // Uneven frame times still land on the substep grid.
    let mut c = wheel();
    for k in 0..1000 {
        c.step(if k % 3 == 0 { 0.004 } else { 0.021 });
    }
    let t = c.time();
    assert!(((t * 600.0).round() - t * 600.0).abs() < 1e-6, "{t}");
    // A stalled frame is capped, not replayed.
    let mut c = wheel();
    c.step(100.0);
    assert!((c.time() - moit::game::MAX_SUBSTEPS_PER_FRAME as f64 / 600.0).abs() < 1e-9);
}

#[test]
fn the_same_frames_give_the_same_numbers() {
    let run = || {
        let mut c = wheel();
        for k in 0..300 {
            c.step(1.0 / 60.0 + 1e-4 * (k % 7) as f64);
        }
        c.simulation()
            .state()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn poses_follow_the_wheel_and_reuse_buffers() {
    let mut c = wheel();
    let mut pose = Drawing::default();
    c.pose_into(&mut pose);
    let (x0, n) = (pose.focus.x, pose.segments.len());
    assert!(n >= 8, "spokes and ground");
    for _ in 0..120 {
        c.step(1.0 / 60.0);
    }
    c.pose_into(&mut pose);
    assert_eq!(pose.segments.len(), n, "refilled, not appended");
    assert!(
        pose.focus.x > x0 + 0.5,
        "the hub rolled downhill: {} -> {}",
        x0,
        pose.focus.x
    );
}

#[test]
fn a_push_speeds_the_wheel_up_and_it_recovers() {
    let mut c = wheel();
    for _ in 0..1200 {
        c.step(1.0 / 60.0);
    }
    let v = c.simulation().state()[1];
    c.push(&[0.3]).unwrap();
    assert!((c.simulation().state()[1] - v - 0.3).abs() < 1e-12);
    for _ in 0..1800 {
        c.step(1.0 / 60.0);
    }
    assert!(c.outcome().is_none(), "still rolling: {:?}", c.outcome());
    assert_eq!(
        c.push(&[0.1, 0.2]).unwrap_err().to_string(),
        "push: expected 1 values, got 2"
    );
}

#[test]
fn action_parameters_change_live() {
    // The rimless wheel's speed control eps (thesis 1.3.5) turned on mid-run: the wheel
    // keeps its state and rolls faster afterwards; bad values are named errors.
    let mut c = wheel();
    for _ in 0..600 {
        c.step(1.0 / 60.0);
    }
    let (t, x) = (c.time(), c.simulation().state().to_vec());
    c.set_param("eps=0.3").unwrap();
    assert_eq!(c.time(), t);
    assert_eq!(c.simulation().state(), &x[..]);
    for _ in 0..600 {
        c.step(1.0 / 60.0);
    }
    assert!(c.outcome().is_none(), "{:?}", c.outcome());
    let err = c.set_param("eps=9").unwrap_err().to_string();
    assert!(err.starts_with("params.eps = 9: out of range"), "{err}");
}

/// One push for every front: in the knee-locked phase a push keeps the knee locked
/// (`q̇3 = q̇2`), a forward push speeds the hip forward, and the errors name the field.
#[test]
fn walker_push_keeps_the_locked_knee_and_goes_forward() {
    let s = Scenario::builtin("kneed-walker-cpg").unwrap();
    let mut c = Character::new(&s, 1e-3).unwrap();
    // Into the knee-locked phase of a step.
    let mut frames = 0;
    while c.simulation().mode() != moit::models::KneedWalker::KNEE_LOCKED {
        assert!(c.step(1.0 / 600.0).is_none());
        frames += 1;
        assert!(frames < 6000);
    }
    let forward = c.forward_push().unwrap();
    assert_eq!(forward, vec![-1.0, 0.0, 0.0]);
    c.push(&[0.0, 0.2, 0.0]).unwrap();
    let x = c.simulation().state();
    assert_eq!(x[5], x[4], "the shank moves with the thigh");
    let hip = c.pose().focus.x;
    let mut pushed = Character::new(&s, 1e-3).unwrap();
    let mut plain = Character::new(&s, 1e-3).unwrap();
    pushed.push(&[-0.1, 0.0, 0.0]).unwrap();
    for _ in 0..6 {
        pushed.step(1.0 / 60.0);
        plain.step(1.0 / 60.0);
    }
    assert!(pushed.pose().focus.x > plain.pose().focus.x + 1e-3);
    assert!(hip.is_finite());
    let e = c.push(&[0.1]).unwrap_err().to_string();
    assert!(e.contains("push"), "{e}");
    let e = c.push(&[f64::NAN, 0.0, 0.0]).unwrap_err().to_string();
    assert!(e.contains("push[0]"), "{e}");
}

/// A character on terrain keeps its terrain when a parameter changes live, and its pose
/// stands on the terrain.
#[test]
fn terrain_character_keeps_its_terrain() {
    let s = Scenario::builtin("kneed-walker-terrain-steps").unwrap();
    let mut c = Character::new(&s, 1e-3).unwrap();
    for _ in 0..120 {
        assert!(c.step(1.0 / 60.0).is_none());
    }
    c.set_param("gait_slope=0.04").unwrap();
    let t = c.simulation().system().terrain().unwrap().clone();
    assert_eq!(Some(&t), s.terrain.as_ref());
    let x = c.simulation().state().to_vec();
    let (fx, fy) = t.point_at(x[6]);
    let low = c
        .pose()
        .segments
        .iter()
        .filter(|g| g.role == moit::pose::Role::Stance)
        .flat_map(|g| [g.a, g.b])
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .unwrap();
    assert!((low.x - fx as f32).abs() < 1e-4 && (low.y - fy as f32).abs() < 1e-4);
}
