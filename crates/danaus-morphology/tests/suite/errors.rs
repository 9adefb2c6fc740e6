//! Bad input: typed errors that name the field.

use danaus_morphology::{Insect, MorphologyError, WingPlanform};

fn monarch_with(replace: &str, with: &str) -> Result<Insect, MorphologyError> {
    let text = Insect::monarch_toml();
    assert!(
        text.contains(replace),
        "test setup: {replace:?} not in monarch.toml"
    );
    Insect::from_toml_str(&text.replacen(replace, with, 1))
}

#[test]
fn non_positive_mass_and_length_name_the_field() {
    let e = monarch_with("mass = 1.485e-4", "mass = 0.0").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NonPositive { ref field, .. } if field == "thorax.mass"),
        "{e}"
    );
    assert!(e.to_string().contains("thorax.mass"));
    let e = monarch_with("length = 1.738e-2", "length = -1.738e-2").unwrap_err();
    assert_eq!(e.field(), Some("abdomen.length"), "{e}");
    let e = monarch_with("width = 3.710e-3", "width = -0.0").unwrap_err();
    assert_eq!(e.field(), Some("abdomen.width"), "{e}");
    let e = monarch_with("mass = 2.5100e-5", "mass = -1e-5").unwrap_err();
    assert_eq!(e.field(), Some("wing.mass"), "{e}");
    let e = monarch_with("air_density = 1.225", "air_density = 0.0").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NonPositive { ref field, .. } if field == "air_density"),
        "{e}"
    );
    let e = monarch_with("gravity = 9.81", "gravity = 0.0").unwrap_err();
    assert_eq!(e.field(), Some("gravity"), "{e}");
}

#[test]
fn nan_and_infinity_are_rejected_by_name() {
    let e = monarch_with("mass = 1.485e-4", "mass = nan").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotFinite { ref field, .. } if field == "thorax.mass"),
        "{e}"
    );
    let e = monarch_with("width = 5.680e-3", "width = inf").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotFinite { ref field, .. } if field == "thorax.width"),
        "{e}"
    );
    let e = monarch_with("0.0, 0.004475,", "0.0, nan,").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotFinite { ref field, .. } if field == "wing.planform.r[1]"),
        "{e}"
    );
    let e = monarch_with("0.000329, 0.002329", "0.000329, -inf").unwrap_err();
    assert_eq!(e.field(), Some("wing.planform.leading_edge[1]"), "{e}");
    let e = WingPlanform::from_beta(f64::NAN, 1.0, 0.5, 0.55).unwrap_err();
    assert_eq!(e.field(), Some("span"));
}

#[test]
fn non_monotonic_span_samples() {
    let e = monarch_with("0.013425, 0.0179", "0.013425, 0.0134").unwrap_err();
    match e {
        MorphologyError::NonMonotonic {
            ref field, index, ..
        } => {
            assert_eq!(field, "wing.planform.r");
            assert_eq!(index, 4);
        }
        other => panic!("{other}"),
    }
    // A repeated position is not increasing either.
    let e = WingPlanform::from_samples(&[0.0, 1.0, 1.0, 2.0], &[1.0; 4], &[0.0; 4], 2).unwrap_err();
    assert!(
        matches!(e, MorphologyError::NonMonotonic { index: 2, .. }),
        "{e}"
    );
    let e = WingPlanform::from_samples(&[-0.1, 1.0, 2.0], &[1.0; 3], &[0.0; 3], 1).unwrap_err();
    assert_eq!(e.field(), Some("r[0]"));
}

#[test]
fn too_few_samples_for_the_order() {
    let e = monarch_with("order = 6", "order = 15").unwrap_err();
    match e {
        MorphologyError::TooFewSamples {
            ref field,
            samples,
            order,
            needed,
        } => {
            assert_eq!(field, "wing.planform.r");
            assert_eq!((samples, order, needed), (15, 15, 16));
        }
        other => panic!("{other}"),
    }
    let e = WingPlanform::from_samples(&[0.0, 0.5, 1.0], &[1.0; 3], &[0.0; 3], 3).unwrap_err();
    assert!(
        matches!(e, MorphologyError::TooFewSamples { needed: 4, .. }),
        "{e}"
    );
    // Columns of different lengths.
    let e = WingPlanform::from_samples(&[0.0, 0.5, 1.0], &[1.0; 2], &[0.0; 3], 1).unwrap_err();
    assert!(
        matches!(e, MorphologyError::LengthMismatch { ref field, .. } if field == "leading_edge"),
        "{e}"
    );
    // Exactly order + 1 samples interpolate.
    assert!(WingPlanform::from_samples(&[0.0, 0.5, 1.0], &[1.0; 3], &[0.0; 3], 2).is_ok());
}

#[test]
fn chord_negative_inside_the_span() {
    // At a sample.
    let e = WingPlanform::from_samples(&[0.0, 0.01, 0.02], &[0.01, -0.002, 0.01], &[0.0; 3], 2)
        .unwrap_err();
    assert!(
        matches!(e, MorphologyError::NegativeChord { r, .. } if r == 0.01),
        "{e}"
    );
    // Between samples: every sample chord is positive, but the quadratic through
    // (0, 1), (1, 0.05), (2, 0.05), (3, 1) cm dips to -0.069 cm at r = 1.5 cm.
    let r = [0.0, 0.01, 0.02, 0.03];
    let le = [0.01, 0.0005, 0.0005, 0.01];
    let e = WingPlanform::from_samples(&r, &le, &[0.0; 4], 2).unwrap_err();
    match e {
        MorphologyError::NegativeChord {
            r,
            chord,
            ref field,
        } => {
            assert!((r - 0.015).abs() < 1e-6, "r = {r}");
            assert!((chord + 0.06875e-2).abs() < 1e-8, "chord = {chord}");
            assert!(field.contains("leading_edge - trailing_edge"), "{field}");
        }
        other => panic!("{other}"),
    }
    // Through TOML, the field is prefixed.
    let e = monarch_with("-0.001391, -0.004632", "0.001391, -0.004632").unwrap_err();
    assert!(matches!(e, MorphologyError::NegativeChord { .. }), "{e}");
    assert!(e.field().unwrap().starts_with("wing.planform."), "{e}");
}

#[test]
fn unknown_toml_keys_are_rejected() {
    for (replace, with, key) in [
        (
            "gravity = 9.81",
            "gravity = 9.81\ncolour = \"orange\"",
            "colour",
        ),
        ("mass = 1.485e-4", "mass = 1.485e-4\nvolume = 1.0", "volume"),
        ("mass = 2.5100e-5", "mass = 2.5100e-5\nspan = 0.06", "span"),
        ("order = 6", "order = 6\nsmoothing = 0.1", "smoothing"),
    ] {
        let e = monarch_with(replace, with).unwrap_err();
        match &e {
            MorphologyError::Toml { message, .. } => {
                assert!(message.contains(key), "{message}");
                assert!(message.contains("unknown"), "{message}");
            }
            other => panic!("{other}"),
        }
    }
    let e = monarch_with("kind = \"samples\"", "kind = \"spline\"").unwrap_err();
    assert!(matches!(e, MorphologyError::Toml { .. }), "{e}");
    let e = Insect::from_toml_str("name = \"x\"").unwrap_err();
    assert!(matches!(e, MorphologyError::Toml { .. }), "{e}");
}

#[test]
fn invalid_beta_parameters() {
    let e = WingPlanform::from_beta(0.06, -1e-3, 0.5, 0.55).unwrap_err();
    assert_eq!(e.field(), Some("area"));
    let e = WingPlanform::from_beta(0.06, 1e-3, 1.2, 0.55).unwrap_err();
    assert_eq!(e.field(), Some("r1"));
    // r2 <= r1 is impossible for a non-negative chord (Jensen); so is r2 >= sqrt(r1).
    let e = WingPlanform::from_beta(0.06, 1e-3, 0.5, 0.45).unwrap_err();
    assert_eq!(e.field(), Some("r2"), "{e}");
    let e = WingPlanform::from_beta(0.06, 1e-3, 0.5, 0.71).unwrap_err();
    assert_eq!(e.field(), Some("r2"), "{e}");
    // Near sqrt(r1) the beta shape parameters fall below 1 (infinite root chord).
    let e = WingPlanform::from_beta(0.06, 1e-3, 0.5, 0.65).unwrap_err();
    assert!(matches!(e, MorphologyError::OutOfRange { .. }), "{e}");
}

#[test]
fn load_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.toml");
    let e = Insect::load(&missing).unwrap_err();
    assert!(
        matches!(e, MorphologyError::Io { .. }) && e.to_string().contains("missing.toml"),
        "{e}"
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\nair_density = [").unwrap();
    let e = Insect::load(&bad).unwrap_err();
    assert!(e.to_string().contains("bad.toml"), "{e}");
    assert!(
        e.to_string().contains("line 2") || e.to_string().contains('2'),
        "{e}"
    );
}
