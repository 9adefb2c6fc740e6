//! The profiles of `AeroOptions`: `paper` is the default to the bit, `as-run` the authors'
//! aerodynamic choices (as the shipped as-run scenario writes them), `extended` turns on
//! the new physics, explicit keys override a profile, and a bad name is a one-line error.

use super::common::*;
use danaus_aero::{
    AeroError, AeroOptions, AeroProfile, BermanWang, CoefficientModel, LiftingLineSuction,
    ProfileDrag, QuasiSteadyModel,
};
use danaus_lie::{Vec3, WingSide};

#[test]
fn paper_is_the_default_to_the_bit() {
    let empty: AeroOptions = toml::from_str("").unwrap();
    let named: AeroOptions = toml::from_str("profile = \"paper\"").unwrap();
    assert_eq!(empty, AeroOptions::default());
    assert_eq!(named, AeroOptions::default());
    assert_eq!(AeroProfile::Paper.options(), AeroOptions::default());
    let a = QuasiSteadyModel::new(&monarch_wing(), RHO, AeroOptions::default()).unwrap();
    let b = QuasiSteadyModel::new(&monarch_wing(), RHO, named).unwrap();
    for k in 0..10 {
        let (thorax, wing) = trajectory(WingSide::Right, 0.004 * k as f64);
        let wind = Vec3::new(0.3, 0.0, 0.0);
        assert_eq!(
            a.wing_load(&thorax, &wing, &wind),
            b.wing_load(&thorax, &wing, &wind)
        );
    }
}

#[test]
fn as_run_is_the_shipped_as_run_scenario() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/scenarios/monarch_paper_asrun.toml"
    ))
    .unwrap();
    let scenario: toml::Table = toml::from_str(&text).unwrap();
    let mut aero = scenario["dynamics"]["aero"].as_table().unwrap().clone();
    let profile = AeroProfile::AsRun.options();
    // The file names its profile, and its other keys are the record of what that profile
    // sets: the file is the profile, and the keys alone over `paper` give the same options.
    let named_in_file: AeroOptions = toml::Value::Table(aero.clone()).try_into().unwrap();
    assert_eq!(named_in_file, profile);
    assert_eq!(aero.remove("profile").unwrap().as_str(), Some("as-run"));
    let from_file: AeroOptions = toml::Value::Table(aero).try_into().unwrap();
    assert_eq!(
        AeroOptions {
            profile: AeroProfile::Paper,
            ..profile.clone()
        },
        from_file
    );
    let named: AeroOptions = toml::from_str("profile = \"as-run\"").unwrap();
    assert_eq!(named, profile);
    named.validate().unwrap();
}

#[test]
fn extended_turns_the_new_physics_on_and_explicit_keys_win() {
    let e: AeroOptions = toml::from_str("profile = \"extended\"").unwrap();
    assert_eq!(e.profile, AeroProfile::Extended);
    assert!(e.induced.enabled && e.body.enabled);
    assert_eq!(
        e.coefficients,
        CoefficientModel::LiftingLine(LiftingLineSuction::default())
    );
    // The rest is the paper's.
    assert_eq!(
        (e.nodes, e.rotational_force, e.velocity),
        (
            AeroOptions::default().nodes,
            true,
            AeroOptions::default().velocity
        )
    );
    // A sub-table key by key, the coefficients whole.
    let o: AeroOptions = toml::from_str(
        "profile = \"extended\"\nnodes = 20\n[induced]\ninduced_power_factor = 1.1\n\
         [coefficients]\nmodel = \"berman-wang\"\n",
    )
    .unwrap();
    assert!(o.induced.enabled && o.body.enabled);
    assert_eq!((o.nodes, o.induced.induced_power_factor), (20, 1.1));
    assert_eq!(
        o.coefficients,
        CoefficientModel::BermanWang(BermanWang::FRUIT_FLY)
    );
    let off: AeroOptions =
        toml::from_str("profile = \"extended\"\n[body]\nenabled = false\n").unwrap();
    assert!(!off.body.enabled && off.induced.enabled);
    // Written and read back: the same options (every value written explicitly).
    for options in [e, o, off, AeroProfile::AsRun.options()] {
        let back: AeroOptions = toml::from_str(&toml::to_string(&options).unwrap()).unwrap();
        assert_eq!(back, options);
    }
}

#[test]
fn bad_profiles_and_new_fields_are_one_line_typed_errors() {
    let e = toml::from_str::<AeroOptions>("profile = \"fast\"").unwrap_err();
    let message = e.message().trim().to_owned();
    assert!(
        message.contains("`profile`") && message.contains("\"fast\""),
        "{message}"
    );
    assert!(!message.contains('\n'));
    let e = toml::from_str::<AeroOptions>("profile = 3").unwrap_err();
    assert!(e.message().contains("`profile`"), "{}", e.message());
    assert!(toml::from_str::<AeroOptions>("[induced]\nenable = true\n").is_err());
    assert!(toml::from_str::<AeroOptions>("[body]\nviscosity = 1e-5\n").is_err());
    assert!(toml::from_str::<AeroOptions>("nodez = 3").is_err());
    // The zero-lift drag of the lifting-line model by name; a misspelt one is refused.
    let plate: AeroOptions = toml::from_str(
        "[coefficients]\nmodel = \"lifting-line\"\nprofile_drag = \"laminar-plate\"\n",
    )
    .unwrap();
    match plate.coefficients {
        CoefficientModel::LiftingLine(c) => assert_eq!(c.profile_drag, ProfileDrag::LaminarPlate),
        other => panic!("{other:?}"),
    }
    assert!(
        toml::from_str::<AeroOptions>(
            "[coefficients]\nmodel = \"lifting-line\"\nprofile_drag = \"blasius\"\n"
        )
        .is_err()
    );
    assert_eq!(
        AeroProfile::from_name("Paper"),
        Err(AeroError::UnknownProfile {
            name: "Paper".into()
        })
    );
    for (text, field) in [
        (
            "[induced]\ninduced_power_factor = 0.5\n",
            "induced.induced_power_factor",
        ),
        ("[induced]\nmax_iterations = 0\n", "induced.max_iterations"),
        (
            "[body]\nkinematic_viscosity = 0.0\n",
            "body.kinematic_viscosity",
        ),
        (
            "[coefficients]\nmodel = \"lifting-line\"\naspect_ratio = -1.0\nreynolds = 100.0\n",
            "coefficients.aspect_ratio",
        ),
    ] {
        let o: AeroOptions = toml::from_str(text).unwrap();
        match o.validate() {
            Err(AeroError::InvalidOption { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{text}: {other:?}"),
        }
    }
    // Extended before its wing is resolved: the model refuses, naming the key.
    let e: AeroOptions = toml::from_str("profile = \"extended\"").unwrap();
    let err = e.validate().unwrap_err();
    assert!(matches!(
        err,
        AeroError::Unresolved {
            field: "coefficients.aspect_ratio",
            ..
        }
    ));
    e.resolved_for_wing(&monarch_wing(), 3000.0)
        .validate()
        .unwrap();
}
