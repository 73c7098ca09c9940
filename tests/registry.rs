//! The model registry (`models/mod.rs`'s `registry!` list) is the one list of models:
//! every kind's `ModelInfo` agrees with what the model it builds says about itself, its
//! scenarios are its own, and every kind builds, starts and runs from its registry entry
//! alone. A new model is covered here with no edit.

use moit::models::{Ground, ModelKind, Motion};
use moit::params::{ParamGroup, Params};
use moit::pose::Role;
use moit::scenario::{BUILTIN, Scenario};
use moit::sim::{EventLog, SimOptions, Simulation};

#[test]
fn each_kind_is_named_once_and_serde_agrees_with_its_info() {
    for &kind in ModelKind::ALL {
        let info = kind.info();
        let serde_name = toml::Value::try_from(kind).unwrap();
        assert_eq!(serde_name.as_str(), Some(info.name), "{kind:?}");
        assert_eq!(ModelKind::from_name(info.name).unwrap(), kind);
        assert_eq!(
            ModelKind::ALL
                .iter()
                .filter(|k| k.name() == info.name)
                .count(),
            1
        );
        assert!(!info.title.is_empty() && !info.params.is_empty(), "{kind}");
        // Keys are unique, defaults inside their ranges.
        for (i, p) in info.params.iter().enumerate() {
            assert!(p.check(p.default).is_ok(), "{kind}: {}", p.key);
            assert!(
                info.params[..i].iter().all(|q| q.key != p.key),
                "{kind}: {}",
                p.key
            );
        }
    }
}

#[test]
fn every_kind_builds_starts_and_runs_from_its_entry() {
    for &kind in ModelKind::ALL {
        let info = kind.info();
        let params = kind.default_params();
        let model = kind.build(&params).unwrap();
        assert_eq!(model.kind(), kind);
        let (mode, x) = kind.default_initial(&params);
        model.check_state(mode, &x).unwrap();
        assert_eq!(x.len(), model.dim(), "{kind}");
        // dof from the one place, and it is the state's: `[q, q̇, extras…]`, the rates
        // named after their coordinates.
        assert_eq!(model.dof(), info.dof, "{kind}");
        if let Some(dof) = info.dof {
            assert!(2 * dof <= x.len(), "{kind}");
            for k in 0..dof {
                let (q, rate) = (model.state_name(k), model.state_name(dof + k));
                assert_eq!(
                    rate,
                    format!("{q}_dot"),
                    "{kind}: state {k} and {}",
                    dof + k
                );
            }
        }
        // The cycle it declares is on its own modes and coordinates.
        if let Some(spec) = model.cycle_spec() {
            assert!(spec.mode < model.mode_count(), "{kind}");
            assert!(spec.free.iter().all(|&i| i < model.dim()), "{kind}");
            assert!(spec.distance.is_none_or(|d| d < model.dim()), "{kind}");
        }
        // Motion and ground agree with the drawing and the terrain.
        let drawing = model.draw(mode, &x, &vec![0.0; model.input_dim()]);
        let has_swing_leg = drawing.segments.iter().any(|s| s.role == Role::Swing);
        assert_eq!(info.motion == Motion::Walk, has_swing_leg, "{kind}");
        assert_eq!(
            info.ground == Ground::Terrain,
            model.terrain().is_some(),
            "{kind}"
        );
        assert_eq!(kind.walks_terrain(), model.terrain().is_some(), "{kind}");
        if info.ground == Ground::Slope {
            assert!(params.specs().iter().any(|p| p.key == "slope"), "{kind}");
        }
        let options = SimOptions {
            t_max: 0.5,
            ..SimOptions::default()
        };
        let mut sim = Simulation::new(model.as_ref(), mode, &x, options).unwrap();
        sim.run(&mut EventLog::default());
        assert!(sim.time() > 0.0, "{kind}");
    }
}

#[test]
fn every_builtin_scenario_belongs_to_the_entry_that_lists_it() {
    let mut listed = 0;
    for &kind in ModelKind::ALL {
        for (name, text) in kind.info().scenarios {
            let s = Scenario::from_toml_str(text, name).unwrap();
            assert_eq!(s.model, kind, "{name}");
            assert!(BUILTIN.iter().any(|(n, _)| n == name), "{name}");
            listed += 1;
        }
        // A front opens a kind with no scenario from its defaults.
        let s = Scenario::for_model(kind);
        assert_eq!(s.model, kind);
    }
    assert_eq!(listed, BUILTIN.len());
}

#[test]
fn parameter_groups_place_the_cpg_and_live_controls() {
    for &kind in ModelKind::ALL {
        let params: Params = kind.default_params();
        for p in params.specs() {
            let cpg_key = moit::cpg::MATSUOKA_PARAMS.iter().any(|m| m.key == p.key);
            assert_eq!(p.group == ParamGroup::Cpg, cpg_key, "{kind}: {}", p.key);
            if p.group == ParamGroup::Body {
                assert!(p.restarts, "{kind}: {} is live but a body parameter", p.key);
            }
        }
    }
}
