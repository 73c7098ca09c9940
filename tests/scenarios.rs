//! Every shipped scenario loads and runs; bad scenario files give named errors.

use moit::scenario::{BUILTIN, Scenario};
use moit::sim::{EventLog, Outcome};

#[test]
fn every_shipped_scenario_loads_and_runs() {
    // The files under scenarios/ are exactly the built-ins (nothing shipped untested).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut names: Vec<String> = BUILTIN.iter().map(|(n, _)| n.to_string()).collect();
    names.sort();
    assert_eq!(files, names);
    for name in &names {
        let from_file = Scenario::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        let builtin = Scenario::builtin(name).unwrap();
        assert_eq!(from_file.params, builtin.params);
        let mut sim = builtin.simulation().unwrap();
        let outcome = sim.run(&mut EventLog::default());
        assert!(
            matches!(outcome, Outcome::TimeUp { .. } | Outcome::Zeno { .. }),
            "{name}: {outcome}"
        );
        assert!(sim.time() > 0.0);
        // Round trip through TOML.
        let again = Scenario::from_toml_str(&builtin.to_toml(), name).unwrap();
        assert_eq!(again.params, builtin.params);
        assert_eq!(again.initial, builtin.initial);
        assert_eq!(again.sim, builtin.sim);
    }
}

#[test]
fn the_builtin_ball_comes_to_rest_and_the_wheel_rolls() {
    let mut sim = Scenario::builtin("bouncing-ball")
        .unwrap()
        .simulation()
        .unwrap();
    match sim.run(&mut ()) {
        Outcome::Zeno { t_accumulation, .. } => {
            // sqrt(2h/g) (1 + 2e/(1-e)) for h = 5, e = 0.8 (as the file's comment says).
            let exact = (2.0f64 * 5.0 / 9.81).sqrt() * (1.0 + 2.0 * 0.8 / 0.2);
            assert!(
                (t_accumulation - exact).abs() < 1e-8,
                "{t_accumulation} vs {exact}"
            );
        }
        other => panic!("{other}"),
    }
}

fn err(text: &str) -> String {
    Scenario::from_toml_str(text, "bad")
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_scenario_files_give_named_errors() {
    let known: Vec<&str> = moit::ModelKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(
        err("model = 'rimless-whel'"),
        format!(
            "unknown model 'rimless-whel' (known models: {})",
            known.join(", ")
        )
    );
    assert!(known.starts_with(&[
        "mass-spring",
        "damped-spring",
        "duffing",
        "ship",
        "rimless-wheel",
        "bouncing-ball"
    ]));
    assert_eq!(
        err("model = 'rimless-wheel'\n[params]\nalpah = 0.3"),
        "params.alpah: unknown key (allowed: alpha, slope, l, g, eps, offset, speed, time_shift)"
    );
    assert_eq!(
        err("model = 'rimless-wheel'\n[params]\nalpha = 2.0"),
        "params.alpha = 2: out of range, allowed [0.05, 1.2] rad"
    );
    assert_eq!(
        err("model = 'mass-spring'\n[initial]\nx = 1.0"),
        "initial.x: unknown key (allowed: q, q_dot)"
    );
    assert_eq!(
        err("model = 'rimless-wheel'\n[initial]\ntheta = 1.0"),
        "initial.theta = 1: out of range, allowed [slope - alpha, slope + alpha] = [-0.312699, 0.472699] rad"
    );
    assert_eq!(
        err("model = 'bouncing-ball'\n[initial]\nq = -1.0"),
        "initial.q = -1: out of range, allowed [0, inf) m (above the paddle at 0)"
    );
    assert_eq!(
        err("model = 'mass-spring'\ninitial_mode = 'flying'"),
        "initial_mode 'flying': unknown key (allowed: flow)"
    );
    assert_eq!(
        err("model = 'mass-spring'\n[sim]\nt_max = -1.0"),
        "sim.t_max = -1: out of range, allowed (0, 1e7] s"
    );
    assert_eq!(
        err("model = 'mass-spring'\n[sim]\nintegrator = { method = 'rk4', dt = 0.0 }"),
        "integrator.dt = 0: out of range, allowed (0, 1] s"
    );
    // Shape errors come from the TOML parser, with the key and the line.
    let e = err("model = 'mass-spring'\ncolour = 'red'");
    assert!(
        e.starts_with("scenario bad: unknown field `colour`") && e.contains("line 2"),
        "{e}"
    );
    // A word where a number goes names the key and its range; a choice takes its name.
    let e = err("model = 'mass-spring'\n[params]\nm = 'heavy'");
    assert_eq!(
        e,
        "params.m: 'heavy' is not a number (allowed [0.001, 1000] kg)"
    );
    let e = err("model = 'kneed-walker-torso'\n[params]\ntorso_reaction = 'hip'");
    assert!(
        e.starts_with("params.torso_reaction: 'hip' is not one of"),
        "{e}"
    );
    let e = err("model = 'mass-spring'\n[sim]\nintegrator = { method = 'euler' }");
    assert!(e.contains("unknown variant `euler`"), "{e}");
    let e = err("this is not toml");
    assert!(e.starts_with("scenario bad:"), "{e}");
    let e = Scenario::from_file(std::path::Path::new("/nonexistent/x.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("scenario /nonexistent/x.toml:"), "{e}");
}

#[test]
fn overrides_are_checked_against_the_table() {
    let mut s = Scenario::builtin("rimless-wheel").unwrap();
    s.set("slope=0.1").unwrap();
    assert_eq!(s.params.get("slope"), 0.1);
    // The stance angle after a strike is not given in the file: it follows the slope.
    let alpha = s.params.get("alpha");
    assert_eq!(s.initial[0], 0.1 - alpha);
    assert_eq!(s.initial[1], 1.5, "theta_dot is given explicitly and stays");
    s.simulation().unwrap();
    assert_eq!(
        s.set("slope=abc").unwrap_err().to_string(),
        "params.slope: 'abc' is not a number (allowed [-0.5, 0.8] rad)"
    );
    assert_eq!(
        s.set("slope").unwrap_err().to_string(),
        "slope: expected key=value"
    );
    // The group parameters are keys of every table (the wheel has no energy action).
    assert_eq!(
        s.set("energy=1").unwrap_err().to_string(),
        "params.energy: unknown key (allowed: alpha, slope, l, g, eps, offset, speed, time_shift)"
    );
}

/// `[[terrain]]` tables: read, validated with named errors, written back, and only for a
/// model that walks a terrain.
#[test]
fn terrain_in_scenario_files() {
    let text = "model = 'kneed-walker-terrain'\n[[terrain]]\nlength = 2.0\nslope = 0.1\n[[terrain]]\nlength = 1.0\nslope = -0.05\n";
    let s = Scenario::from_toml_str(text, "t").unwrap();
    let t = s.terrain.clone().unwrap();
    assert_eq!(t.segments.len(), 2);
    assert_eq!((t.segments[1].length, t.segments[1].slope), (1.0, -0.05));
    // The start stands on the first segment: the swing leg on its ground line.
    assert!((s.initial[0] + s.initial[1] + 2.0 * 0.1).abs() < 1e-12);
    let back = Scenario::from_toml_str(&s.to_toml(), "t").unwrap();
    assert_eq!(back.terrain, s.terrain);
    assert_eq!(back.initial, s.initial);
    // Without [[terrain]]: the default hills, and no terrain written back.
    let d = Scenario::from_toml_str("model = 'kneed-walker-terrain'\n", "d").unwrap();
    assert!(d.terrain.is_none() && !d.to_toml().contains("[[terrain]]"));
    assert_eq!(
        d.build().unwrap().terrain(),
        Some(&moit::terrain::Terrain::hills())
    );
    let e = err("model = 'kneed-walker-terrain'\n[[terrain]]\nlength = 2.0\nslope = 1.0\n");
    assert!(
        e.contains("terrain.segments[0].slope") && e.contains("(-pi/4, pi/4)"),
        "{e}"
    );
    let e = err("model = 'kneed-walker-terrain'\n[[terrain]]\nlength = -2.0\nslope = 0.0\n");
    assert!(e.contains("terrain.segments[0].length"), "{e}");
    let e = err("model = 'kneed-walker-terrain'\n[[terrain]]\nlength = 2.0\nslop = 0.0\n");
    assert!(e.contains("slop"), "{e}");
    let e = err("model = 'kneed-walker'\n[[terrain]]\nlength = 2.0\nslope = 0.0\n");
    assert!(
        e.contains("terrain") && e.contains("kneed-walker-terrain"),
        "{e}"
    );
    // set_terrain re-derives the start; a model without terrain refuses one.
    let mut s2 = d.clone();
    s2.set_terrain(Some(moit::terrain::Terrain::constant(-0.2, 10.0).unwrap()))
        .unwrap();
    assert!((s2.initial[0] + s2.initial[1] - 0.4).abs() < 1e-12);
    let mut w = Scenario::builtin("kneed-walker").unwrap();
    assert!(
        w.set_terrain(Some(moit::terrain::Terrain::hills()))
            .is_err()
    );
}

#[test]
fn a_scenario_can_ask_for_vern7() {
    // The kneed walker's scenario with its integrator swapped for Vern7 at 1e-8 walks the
    // same gait: its events come at the scenario's own (Dop853 1e-10) times to 1e-7 s.
    let text = Scenario::builtin("kneed-walker")
        .unwrap()
        .to_toml()
        .replace(
            "method = \"dop853\"\nrtol = 0.0000000001\natol = 0.0000000001",
            "method = \"vern7\"\nrtol = 1e-8\natol = 1e-8",
        );
    assert!(text.contains("vern7"), "{text}");
    let s = Scenario::from_toml_str(&text, "kneed-walker-vern7").unwrap();
    assert_eq!(s.sim.integrator, moit::integrate::Method::vern7(1e-8));
    let events = |s: &Scenario| {
        let mut sim = s.simulation().unwrap();
        let mut log = EventLog::default();
        let outcome = sim.run_until(5.0, &mut log);
        assert!(outcome.is_none(), "{outcome:?}");
        log.events.iter().map(|e| e.t).collect::<Vec<_>>()
    };
    let (want, got) = (
        events(&Scenario::builtin("kneed-walker").unwrap()),
        events(&s),
    );
    assert!(want.len() >= 16, "{} events", want.len());
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-7, "event at {g}, want {w}");
    }
}
