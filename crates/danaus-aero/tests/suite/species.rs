//! The species files of `data/species/` carry their coefficient model and pitching axis in
//! an `[aero]` table that [`AeroOptions::for_insect`] reads.

use std::f64::consts::PI;
use std::path::PathBuf;

use danaus_aero::{AeroError, AeroOptions, BermanWang, CoefficientModel, QuasiSteadyModel};
use danaus_morphology::Insect;

fn species(file: &str) -> Insect {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/species")
        .join(file);
    Insect::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn species_files_select_their_berman_wang_coefficients() {
    for (file, coefficients) in [
        ("fruit_fly.toml", BermanWang::FRUIT_FLY),
        ("bumblebee.toml", BermanWang::BUMBLEBEE),
        ("hawkmoth.toml", BermanWang::HAWKMOTH),
    ] {
        let insect = species(file);
        let o = AeroOptions::for_insect(&insect).unwrap();
        assert_eq!(
            o.coefficients,
            CoefficientModel::BermanWang(coefficients),
            "{file}"
        );
        // Berman & Wang's C_R = pi enters as the circulation (C_R / 2) c^2 theta_dot, the
        // Sane-Dickinson C_rot = pi (0.75 - x0) at x0 = 1/4.
        assert_eq!(o.rotational_coefficient(), PI / 2.0, "{file}");
        // Everything else is the default model.
        assert_eq!(
            AeroOptions {
                coefficients: CoefficientModel::default(),
                pitch_axis: 0.5,
                ..o.clone()
            },
            AeroOptions::default()
        );
        QuasiSteadyModel::new(insect.wing(), insect.air_density, o).unwrap();
    }
    // The Monarch has no [aero] table: the paper's defaults.
    let monarch = species("monarch.toml");
    assert_eq!(
        AeroOptions::for_insect(&monarch).unwrap(),
        AeroOptions::default()
    );
}

#[test]
fn a_bad_aero_table_is_a_typed_error_naming_it() {
    let base = Insect::monarch_toml().to_owned();
    let unknown = Insect::from_toml_str(&(base.clone() + "\n[aero]\npitch_axle = 0.25\n")).unwrap();
    let err = AeroOptions::for_insect(&unknown).unwrap_err();
    assert!(matches!(err, AeroError::Species(_)), "{err:?}");
    let text = err.to_string();
    assert!(
        text.contains("[aero]") && text.contains("pitch_axle"),
        "{text}"
    );
    let out_of_range = Insect::from_toml_str(&(base + "\n[aero]\npitch_axis = 2.0\n")).unwrap();
    assert!(matches!(
        AeroOptions::for_insect(&out_of_range),
        Err(AeroError::InvalidOption {
            field: "pitch_axis",
            ..
        })
    ));
}
