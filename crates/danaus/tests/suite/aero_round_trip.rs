//! A scenario on a species with its own `[aero]` table resolves to the same aerodynamic
//! options whether it is used as built or written and read back: the written
//! `[dynamics.aero]` holds exactly the keys that override the species.

use std::path::Path;

use danaus::Scenario;
use danaus::aero::{AeroOptions, BermanWang, CoefficientModel};

fn hover() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/fruit_fly_hover.toml");
    Scenario::load(&path).unwrap()
}

/// `scenario` written as TOML and read back, relative paths against the same directory.
fn written_and_read(scenario: &Scenario) -> Scenario {
    let text = scenario.to_toml_string().unwrap();
    let mut back = Scenario::from_toml_str(&text, "written").unwrap();
    back.base_dir = scenario.base_dir.clone();
    back
}

fn resolved_aero(scenario: &Scenario) -> AeroOptions {
    scenario.resolve().unwrap().scenario.dynamics.aero
}

#[test]
fn build_write_read_resolve_is_the_identity_for_the_fruit_fly_hover() {
    // Built in code: the hover on the fruit fly with danaus-aero's defaults in
    // dynamics.aero (the species' [aero] differs from them: pitch axis 0.25, Berman-Wang).
    let mut built = hover();
    built.aero_keys = None;
    let as_built = resolved_aero(&built);
    assert_eq!(as_built.pitch_axis, 0.25);
    assert_eq!(
        as_built.coefficients,
        CoefficientModel::BermanWang(BermanWang::FRUIT_FLY)
    );
    assert_eq!(resolved_aero(&written_and_read(&built)), as_built);
    // A key changed in code overrides the species, before and after the round trip.
    built.dynamics.aero.nodes = 17;
    let changed = resolved_aero(&built);
    assert_eq!((changed.nodes, changed.pitch_axis), (17, 0.25));
    assert_eq!(resolved_aero(&written_and_read(&built)), changed);
    // A key the file writes wins even at danaus-aero's default value, and keeps winning.
    let mut file = hover();
    file.aero_keys = Some(toml::from_str("pitch_axis = 0.5").unwrap());
    file.dynamics.aero.pitch_axis = 0.5;
    let from_file = resolved_aero(&file);
    assert_eq!(from_file.pitch_axis, 0.5);
    assert_eq!(resolved_aero(&written_and_read(&file)), from_file);
    // The scenario as run (the resolved one a run writes) reads back to the same options.
    let resolved = built.resolve().unwrap().scenario;
    assert_eq!(resolved_aero(&written_and_read(&resolved)), changed);
}

#[test]
fn a_written_scenario_names_only_the_overriding_aero_keys() {
    let mut s = hover();
    let text = s.to_toml_string().unwrap();
    assert!(!text.contains("[dynamics.aero"), "{text}");
    s.dynamics.aero.nodes = 17;
    let text = s.to_toml_string().unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let aero = table["dynamics"]["aero"].as_table().unwrap();
    assert_eq!(aero.keys().collect::<Vec<_>>(), ["nodes"], "{text}");
    // Written in the struct's field order: the name before the tables.
    assert!(text.find("name =").unwrap() < text.find("[dynamics]").unwrap());
}
