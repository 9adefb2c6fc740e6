//! Per-pair aerodynamic options in a species file: a `[[wing_pairs]]` entry's own
//! `[wing_pairs.aero]` table (pitch axis, coefficients, nodes, twist) over the insect's
//! options, for that pair's model only.

use std::path::PathBuf;

use danaus_aero::{AeroError, AeroOptions, BermanWang, CoefficientModel, QuasiSteadyModel};
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::Insect;

use super::common::trajectory;

fn dragonfly(extra: &str) -> Result<Insect, danaus_morphology::MorphologyError> {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/species/dragonfly_like.toml");
    let text = std::fs::read_to_string(path).unwrap();
    // The hind pair is the file's last table: its own aero table follows it.
    Insect::from_toml_str(&(text + extra))
}

#[test]
fn a_pair_reads_its_own_options_over_the_insects() {
    let insect = dragonfly(
        "\n[wing_pairs.aero]\npitch_axis = 0.3\nnodes = 8\ntwist_deg = -12.0\n\
         [wing_pairs.aero.coefficients]\nmodel = \"berman-wang\"\n",
    )
    .unwrap();
    let base = AeroOptions {
        added_mass: true,
        ..AeroOptions::default()
    };
    let models = QuasiSteadyModel::for_wing_pairs(&insect, &base).unwrap();
    assert_eq!(models.len(), 2);
    // The fore pair: the insect's options untouched.
    assert_eq!(models[0].options(), &base);
    let hind = models[1].options();
    let want = AeroOptions {
        pitch_axis: 0.3,
        nodes: 8,
        twist_deg: -12.0,
        coefficients: CoefficientModel::BermanWang(BermanWang::default()),
        ..base.clone()
    };
    assert_eq!(hind, &want);
    // The hind model is the model of its planform with those options, load for load.
    let pairs = insect.wing_pairs();
    let direct = QuasiSteadyModel::new(&pairs[1].planform, insect.air_density, want).unwrap();
    let (thorax, wing) = trajectory(WingSide::Left, 0.003);
    assert_eq!(
        models[1].wing_load(&thorax, &wing, &Vec3::zeros()),
        direct.wing_load(&thorax, &wing, &Vec3::zeros())
    );
    // The table survives a TOML round trip of the insect.
    let again = Insect::from_toml_str(&insect.to_toml_string()).unwrap();
    assert_eq!(again.wing_pairs()[1].aero, pairs[1].aero);
}

#[test]
fn a_bad_pair_option_names_the_pair() {
    let insect = dragonfly("\n[wing_pairs.aero]\npitch_axes = 0.3\n").unwrap();
    let e = QuasiSteadyModel::for_wing_pairs(&insect, &AeroOptions::default()).unwrap_err();
    assert!(matches!(e, AeroError::Species(_)), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("wing_pairs[0].aero") && text.contains("pitch_axes"),
        "{text}"
    );
    let insect = dragonfly("\n[wing_pairs.aero]\npitch_axis = 2.0\n").unwrap();
    let e = QuasiSteadyModel::for_wing_pairs(&insect, &AeroOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            AeroError::InvalidOption {
                field: "pitch_axis",
                ..
            }
        ),
        "{e}"
    );
}
