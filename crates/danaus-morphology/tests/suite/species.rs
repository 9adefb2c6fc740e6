//! The species files in `data/species/`: each loads, its derived span, mean chord, area and
//! total mass equal the published table (Berman & Wang 2007, Table 1) to the table's
//! rounding, and the elliptic planform's area moments equal their closed forms.

use std::f64::consts::PI;
use std::path::PathBuf;

use danaus_morphology::Insect;

fn species(file: &str) -> Insect {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/species")
        .join(file);
    Insect::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One row of the published table with the half unit of its last printed digit.
struct Row {
    file: &'static str,
    mass_mg: (f64, f64),
    span_mm: (f64, f64),
    mean_chord_mm: (f64, f64),
}

const ROWS: [Row; 3] = [
    Row {
        file: "fruit_fly.toml",
        mass_mg: (0.72, 0.005),
        span_mm: (2.02, 0.005),
        mean_chord_mm: (0.67, 0.005),
    },
    Row {
        file: "bumblebee.toml",
        mass_mg: (175.0, 0.5),
        span_mm: (13.2, 0.05),
        mean_chord_mm: (4.02, 0.005),
    },
    Row {
        file: "hawkmoth.toml",
        mass_mg: (1648.0, 0.5),
        span_mm: (51.9, 0.05),
        mean_chord_mm: (18.26, 0.005),
    },
];

#[test]
fn the_monarch_species_file_is_the_embedded_default() {
    assert_eq!(species("monarch.toml"), Insect::monarch());
}

#[test]
fn berman_wang_species_match_the_published_table_to_its_rounding() {
    for row in &ROWS {
        let insect = species(row.file);
        let wing = insect.wing();
        let within = |got: f64, (want, half_unit): (f64, f64), what: &str| {
            assert!(
                (got - want).abs() <= half_unit,
                "{}: {what} = {got}, table {want} +- {half_unit}",
                row.file
            );
        };
        within(wing.span() * 1e3, row.span_mm, "R (mm)");
        within(
            wing.mean_chord() * 1e3,
            row.mean_chord_mm,
            "mean chord (mm)",
        );
        // S = R c_bar: the rounding of both factors propagates to first order.
        let (r, dr) = row.span_mm;
        let (c, dc) = row.mean_chord_mm;
        within(wing.area() * 1e6, (r * c, r * dc + c * dr), "area (mm^2)");
        within(
            insect.mass_model().total_mass() * 1e6,
            row.mass_mg,
            "total mass (mg)",
        );
        // No root offset: the elliptic chord vanishes at the hinge and the tip.
        assert_eq!(wing.chord(0.0), 0.0, "{}", row.file);
        assert!(wing.chord(wing.span()).abs() < 1e-12 * wing.mean_chord());
        // Air: the ISA sea-level values; kinematic viscosity mu / rho ~ 1.46e-5 m^2/s.
        let nu = insect
            .kinematic_viscosity()
            .expect("species files give air_viscosity");
        assert!((nu - 1.789e-5 / 1.225).abs() < 1e-20);
        assert!(
            insect.aero_table().is_some(),
            "{} has an [aero] table",
            row.file
        );
        // A TOML round trip keeps everything, the [aero] table included.
        let back = Insect::from_toml_str(&insect.to_toml_string()).unwrap();
        assert_eq!(back, insect);
    }
}

#[test]
fn elliptic_planform_moments_equal_their_closed_forms() {
    // The ellipse with major axis l, hinged at one end: c(r) = c_max 2 sqrt(s (1 - s)),
    // s = r / l, c_max = 4 c_bar / pi. Its moments, by the substitution s = (1 - cos t) / 2:
    // S = pi c_max l / 4, S_1 = S l / 2, S_2 = 5 S l^2 / 16, S_3 = 7 S l^3 / 32, and
    // int c^2 dr = 2 c_max^2 l / 3.
    for row in &ROWS {
        let wing = species(row.file).wing().clone();
        let l = wing.span();
        let s = wing.area();
        let c_max = 4.0 * wing.mean_chord() / PI;
        // Bound: the beta-function path evaluates ln Gamma to ~1e-16 relative and
        // exponentiates differences of O(10), so a few 1e-15 relative; 1e-12 leaves margin.
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                ((got - want) / want).abs() < 1e-12,
                "{}: {what} = {got:e}, closed form {want:e}",
                row.file
            );
        };
        close(wing.chord(0.5 * l), c_max, "c(l/2)");
        close(wing.chord(0.25 * l), c_max * 3f64.sqrt() / 2.0, "c(l/4)");
        close(s, PI * c_max * l / 4.0, "S");
        close(wing.area_moment(1), s * l / 2.0, "S_1");
        close(wing.area_moment(2), 5.0 * s * l * l / 16.0, "S_2");
        close(wing.area_moment(3), 7.0 * s * l.powi(3) / 32.0, "S_3");
        close(
            wing.chord_integral(0, 2),
            2.0 * c_max * c_max * l / 3.0,
            "int c^2",
        );
        close(wing.radius_of_moment(2), 5f64.sqrt() / 4.0, "r~_2");
    }
}
