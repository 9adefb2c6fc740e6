//! The TOML format: round trips, defaults, and typed errors for bad input.

use danaus_kinematics::{
    AbdomenMode, Angle, AngleLaw, FlightKinematics, KinematicsError, KinematicsSpec,
};

const MINIMAL: &str = r#"
frequency_hz = 12.0
stroke_plane_angle_deg = 10.0

[right_wing.phi]
law = "berman_wang_flapping"
amplitude_deg = 60.0
shape_k = 0.7

[right_wing.theta]
law = "berman_wang_pitch"
amplitude_deg = 40.0
shape_c = 3.0
phase_deg = 90.0

[right_wing.psi]
law = "berman_wang_deviation"
amplitude_deg = 5.0
"#;

fn with(replace: &str, by: &str) -> String {
    assert!(MINIMAL.contains(replace), "test setup: {replace}");
    MINIMAL.replacen(replace, by, 1)
}

#[test]
fn monarch_round_trip_is_exact() {
    let k = FlightKinematics::monarch_paper();
    let text = k.to_toml_string();
    let back = FlightKinematics::from_toml_str(&text).unwrap();
    assert_eq!(back, k);
    assert_eq!(back.to_toml_string(), text);
    // The psi harmonic and the documentation-only fitted frequencies survive.
    match &back.spec().right_wing.psi {
        AngleLaw::Fourier {
            harmonic,
            fitted_frequency_hz,
            ..
        } => {
            assert_eq!(*harmonic, 2);
            assert_eq!(*fitted_frequency_hz, Some(20.2767));
        }
        other => panic!("psi should be a Fourier law, got {other:?}"),
    }
}

#[test]
fn every_law_kind_and_asymmetry_round_trips_through_a_file() {
    let k = FlightKinematics::from_toml_str(MINIMAL)
        .unwrap()
        .with_law(Angle::LeftPhi, AngleLaw::Constant { value_deg: 3.5 })
        .unwrap()
        .with_law(
            Angle::ThoraxPitch,
            AngleLaw::Sinusoid {
                amplitude_deg: 8.0,
                phase_deg: 12.0,
                offset_deg: 18.0,
                harmonic: 1,
            },
        )
        .unwrap()
        .with_law(
            Angle::AbdomenPitch,
            AngleLaw::Fourier {
                a0_deg: 17.0,
                an_deg: vec![-13.0],
                bn_deg: vec![-3.9],
                harmonic: 1,
                fitted_frequency_hz: None,
            },
        )
        .unwrap()
        .with_abdomen(AbdomenMode::Opposite);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("k.toml");
    k.save(&path).unwrap();
    let back = FlightKinematics::load(&path).unwrap();
    assert_eq!(back, k);
    assert!(!back.is_symmetric());
    assert_eq!(back.abdomen_mode(), AbdomenMode::Opposite);
    // Serde embedding: FlightKinematics (de)serialises as its spec.
    let spec: KinematicsSpec = toml::from_str(&k.to_toml_string()).unwrap();
    assert_eq!(&spec, k.spec());
}

#[test]
fn defaults_fill_in() {
    let k = FlightKinematics::from_toml_str(MINIMAL).unwrap();
    assert!(k.is_symmetric());
    assert_eq!(k.abdomen_mode(), AbdomenMode::Measured);
    assert_eq!(k.angle(Angle::ThoraxPitch, 0.3).value, 0.0);
    assert_eq!(k.abdomen(0.1).attitude, danaus_kinematics::Mat3::identity());
    match &k.spec().right_wing.psi {
        AngleLaw::BermanWangDeviation { harmonic, .. } => assert_eq!(*harmonic, 2),
        other => panic!("{other:?}"),
    }
}

fn field_of(text: &str) -> String {
    match FlightKinematics::from_toml_str(text) {
        Ok(_) => panic!("accepted bad input:\n{text}"),
        Err(e) => {
            assert!(!e.to_string().is_empty());
            e.field()
                .map(str::to_string)
                .unwrap_or_else(|| format!("<{e}>"))
        }
    }
}

#[test]
fn bad_values_name_their_field() {
    let cases = [
        (
            "frequency_hz = 12.0",
            "frequency_hz = -12.0",
            "frequency_hz",
        ),
        ("frequency_hz = 12.0", "frequency_hz = 0.0", "frequency_hz"),
        ("frequency_hz = 12.0", "frequency_hz = nan", "frequency_hz"),
        (
            "stroke_plane_angle_deg = 10.0",
            "stroke_plane_angle_deg = inf",
            "stroke_plane_angle_deg",
        ),
        ("shape_k = 0.7", "shape_k = 0.0", "right_wing.phi.shape_k"),
        ("shape_k = 0.7", "shape_k = 1.5", "right_wing.phi.shape_k"),
        ("shape_k = 0.7", "shape_k = -0.2", "right_wing.phi.shape_k"),
        ("shape_k = 0.7", "shape_k = nan", "right_wing.phi.shape_k"),
        (
            "shape_c = 3.0",
            "shape_c = -1.0",
            "right_wing.theta.shape_c",
        ),
        (
            "phase_deg = 90.0",
            "phase_deg = -inf",
            "right_wing.theta.phase_deg",
        ),
        (
            "amplitude_deg = 5.0",
            "amplitude_deg = 5.0\nharmonic = 0",
            "right_wing.psi.harmonic",
        ),
    ];
    for (from, to, field) in cases {
        assert_eq!(field_of(&with(from, to)), field, "{to}");
    }
    let fourier = |body: &str| format!("{MINIMAL}\n[abdomen_pitch]\nlaw = \"fourier\"\n{body}\n");
    assert_eq!(
        field_of(&fourier(
            "a0_deg = 1.0\nan_deg = [1.0, nan]\nbn_deg = [0.0, 0.0]"
        )),
        "abdomen_pitch.an_deg[1]"
    );
    assert_eq!(
        field_of(&fourier(
            "a0_deg = 1.0\nan_deg = [1.0, 2.0]\nbn_deg = [0.0]"
        )),
        "abdomen_pitch"
    );
    assert_eq!(
        field_of(&fourier("a0_deg = 1.0\nfitted_frequency_hz = -3.0")),
        "abdomen_pitch.fitted_frequency_hz"
    );
    // The left wing is validated too.
    let left = format!(
        "{MINIMAL}\n[left_wing.phi]\nlaw = \"constant\"\nvalue_deg = inf\n[left_wing.theta]\nlaw = \"constant\"\nvalue_deg = 0.0\n[left_wing.psi]\nlaw = \"constant\"\nvalue_deg = 0.0\n"
    );
    assert_eq!(field_of(&left), "left_wing.phi.value_deg");
}

fn parse_error(text: &str) -> String {
    match FlightKinematics::from_toml_str(text) {
        Err(KinematicsError::Parse { origin, message }) => {
            assert_eq!(origin, "<string>");
            message
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn unknown_missing_and_mistyped_keys_are_parse_errors() {
    let m = parse_error(&with(
        "frequency_hz = 12.0",
        "frequency_hz = 12.0\nfrequncy = 3",
    ));
    assert!(m.contains("frequncy"), "{m}");
    let m = parse_error(&with("shape_k = 0.7", "shape_k = 0.7\nshape_q = 1.0"));
    assert!(m.contains("shape_q"), "{m}");
    let m = parse_error(&with("law = \"berman_wang_pitch\"", "law = \"tanh\""));
    assert!(m.contains("tanh"), "{m}");
    let m = parse_error(&with("shape_k = 0.7\n", ""));
    assert!(m.contains("shape_k"), "{m}");
    let m = parse_error(&with("frequency_hz = 12.0", "frequency_hz = \"fast\""));
    assert!(m.contains("frequency_hz") || m.contains("line"), "{m}");
    parse_error(&with("[right_wing.psi]", "[right_wing.chi]"));
    parse_error("this is not toml = = =");
    // Integers are accepted where floats are expected.
    FlightKinematics::from_toml_str(&with("frequency_hz = 12.0", "frequency_hz = 12")).unwrap();
}

#[test]
fn file_errors_carry_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.toml");
    assert!(matches!(
        FlightKinematics::load(&missing),
        Err(KinematicsError::Io { path, .. }) if path == missing
    ));
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, with("shape_k = 0.7", "shape_k = 2.0")).unwrap();
    match FlightKinematics::load(&bad) {
        Err(e @ KinematicsError::InFile { .. }) => {
            assert_eq!(e.field(), Some("right_wing.phi.shape_k"));
            assert!(e.to_string().contains("bad.toml"));
        }
        other => panic!("{other:?}"),
    }
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "frequency_hz = [").unwrap();
    match FlightKinematics::load(&broken) {
        Err(KinematicsError::Parse { origin, .. }) => assert!(origin.contains("broken.toml")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_shipped_data_file_loads_and_the_embedded_one_matches_its_file() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/kinematics");
    if !dir.is_dir() {
        // Only in a packaged crate, which ships the embedded file but not the workspace data.
        eprintln!(
            "SKIPPED: workspace data directory {} not found",
            dir.display()
        );
        return;
    }
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let k = FlightKinematics::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(k.right_wing(0.01).attitude.determinant() > 0.999);
            n += 1;
        }
    }
    assert!(n >= 2, "found {n} kinematics files in {}", dir.display());
    let file = FlightKinematics::load(&dir.join("monarch_paper.toml")).unwrap();
    assert_eq!(file, FlightKinematics::monarch_paper());
}
