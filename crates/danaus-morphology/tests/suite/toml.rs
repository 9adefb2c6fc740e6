//! TOML load and save.

use danaus_morphology::{BetaPlanform, Insect, InsectSpec, PlanformSpec};

#[test]
fn monarch_round_trips_through_toml_text() {
    let m = Insect::monarch();
    let text = m.to_toml_string();
    let back = Insect::from_toml_str(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.mass_model(), m.mass_model());
    // Through serde directly as well.
    let via_serde: Insect = toml::from_str(&text).unwrap();
    assert_eq!(via_serde, m);
}

#[test]
fn save_and_load_a_beta_winged_insect() {
    let mut spec: InsectSpec = Insect::monarch().to_spec();
    spec.name = "beta Monarch".to_string();
    spec.wing.planform = PlanformSpec::Beta(BetaPlanform {
        span: 0.061,
        area: 1.2751e-3,
        r1: 0.49761,
        r2: 0.54332,
        leading_edge_fraction: 0.3,
    });
    let insect = Insect::from_spec(&spec).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("beta.toml");
    insect.save(&path).unwrap();
    let back = Insect::load(&path).unwrap();
    assert_eq!(back, insect);
    assert_eq!(back.to_spec(), spec);
    // Only the target file is left behind (the temporary was renamed over it).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // The leading-edge fraction defaults when absent.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("leading_edge_fraction = 0.3\n", "");
    let back = Insect::from_toml_str(&text).unwrap();
    let r = 0.02;
    assert!((back.wing().leading_edge(r) - 0.5 * back.wing().chord(r)).abs() < 1e-15);
}

#[test]
fn embedded_monarch_is_the_crate_file_and_the_species_copy_is_byte_identical() {
    // The one Monarch file is the crate's own `monarch.toml` (packaged with the crate);
    // the workspace's `data/species/monarch.toml` sits beside the other species for the
    // command line and must be the same bytes.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let own = std::fs::read_to_string(dir.join("monarch.toml")).unwrap();
    assert_eq!(own, Insect::monarch_toml());
    let copy = dir.join("../../data/species/monarch.toml");
    match std::fs::read(&copy) {
        Ok(bytes) => assert_eq!(bytes, own.as_bytes(), "{} differs", copy.display()),
        // Only outside the workspace (the crate packaged alone) is there no copy.
        Err(_) => assert!(
            !dir.join("../../Cargo.toml").exists(),
            "{} missing",
            copy.display()
        ),
    }
    let m = Insect::monarch();
    assert_eq!(m.air_density, 1.225);
    assert_eq!(m.gravity, 9.81);
    assert_eq!(m.mass_model().gravity, 9.81);
}
