//! The derived Monarch against every figure of the paper's Table 1.

use danaus_morphology::{Insect, table1_comparison};

#[test]
fn every_table1_figure_within_1e_3() {
    let rows = table1_comparison(&Insect::monarch());
    let mut compared = 0;
    for r in &rows {
        if let (Some(d), Some(e), Some(rd)) = (r.danaus, r.expected, r.relative_difference) {
            assert!(d.is_finite());
            assert!(
                rd.abs() < 1e-3,
                "{} ({}): Danaus {d:e}, expected {e:e}, rel {rd:e} [{}]",
                r.name,
                r.symbol,
                r.note
            );
            assert!(((d - e) / e.abs() - rd).abs() < 1e-15);
            compared += 1;
        }
    }
    // 31 Table 1 entries minus r_tot (undefined), plus the corrected S3/S2 row.
    assert_eq!(compared, 31, "rows compared");
    // Only the errata rows may test against anything but the printed figure.
    for r in &rows {
        if r.table1.is_some() && r.expected.is_some() && r.symbol != "nu_Ry" {
            assert_eq!(
                r.expected, r.table1,
                "{} must be tested against Table 1 as printed",
                r.symbol
            );
        }
    }
    // Every printed Table 1 entry appears.
    assert_eq!(rows.iter().filter(|r| r.table1.is_some()).count(), 31);
}

/// Erratum 7: the paper's own formula gives nu_Ry = r1 l, twice what Table 1 prints.
/// Erratum 1: Table 1's r_cp = l r3 / r2 lies beyond the tip; S3/S2 lies inside.
#[test]
fn errata_rows_are_what_the_reference_facts_say() {
    let rows = table1_comparison(&Insect::monarch());
    let get = |sym: &str| rows.iter().find(|r| r.symbol == sym).unwrap().clone();
    let nu_y = get("nu_Ry");
    let ratio = nu_y.danaus.unwrap() / nu_y.table1.unwrap();
    assert!((ratio - 2.0).abs() < 2e-3, "nu_Ry / Table 1 = {ratio}");
    let l = get("l").danaus.unwrap();
    let r_cp = get("l r3/r2").danaus.unwrap();
    assert!(
        r_cp > l,
        "Table 1's r_cp {r_cp} should lie beyond the tip {l}"
    );
    let cp = get("S3/S2").danaus.unwrap();
    assert!(
        cp > 0.0 && cp < l && (cp - 4.04e-2).abs() < 1e-4,
        "S3/S2 = {cp}"
    );
    // The undefined r_tot is reported, not invented.
    let r_tot = get("r_tot");
    assert!(r_tot.danaus.is_none() && r_tot.table1.is_some());
}

/// The symmetric (non-errata) identities of Table 1 itself: J_Rzz = J_Rxx + J_Ryy,
/// c_bar = S / l, AR = l^2 / S, J_Byy = J_Bzz.
#[test]
fn table1_internal_identities() {
    let m = Insect::monarch();
    let w = m.wing();
    let j = m.mass_model().right_wing.inertia;
    assert!((j[(2, 2)] - j[(0, 0)] - j[(1, 1)]).abs() < 1e-12 * j[(2, 2)]);
    assert!((w.mean_chord() - w.area() / w.span()).abs() < 1e-15);
    assert!((w.aspect_ratio() - w.span().powi(2) / w.area()).abs() < 1e-12);
    let jb = m.mass_model().thorax_inertia;
    assert_eq!(jb[(1, 1)], jb[(2, 2)]);
}

#[test]
fn table1_wing_mass_centre_is_half_the_thin_plate_value() {
    use danaus_morphology::WingMassCentre;
    let plate = Insect::monarch();
    let as_run = Insect::monarch().with_wing_mass_centre(WingMassCentre::Table1);
    let (p, a) = (plate.right_wing(), as_run.right_wing());
    // Exactly half in y; x, mass, joint and inertia untouched.
    assert_eq!(a.centre_of_mass.y, 0.5 * p.centre_of_mass.y);
    assert_eq!(
        (a.centre_of_mass.x, a.centre_of_mass.z),
        (p.centre_of_mass.x, p.centre_of_mass.z)
    );
    assert_eq!((a.mass, a.joint, a.inertia), (p.mass, p.joint, p.inertia));
    // The left wing is still the mirror image.
    assert_eq!(as_run.left_wing().centre_of_mass.y, -a.centre_of_mass.y);
    // Table 1 prints 1.5176e-2 m; the thin plate's r1 l of the fitted planform is twice that
    // to the table's own 1e-3 agreement.
    assert!((a.centre_of_mass.y - 1.5176e-2).abs() < 1e-3 * 1.5176e-2);
    // The comparison table then checks the row against the printed value.
    let rows = table1_comparison(&as_run);
    let row = rows.iter().find(|r| r.symbol == "nu_Ry").unwrap();
    assert!(row.relative_difference.unwrap().abs() < 1e-3);
    // TOML: the key appears only when it is not the default, and round-trips.
    assert!(!plate.to_toml_string().contains("mass_centre"));
    let text = as_run.to_toml_string();
    assert!(text.contains("mass_centre = \"table1\""));
    assert_eq!(Insect::from_toml_str(&text).unwrap(), as_run);
    assert!(Insect::from_toml_str(&text.replace("\"table1\"", "\"table-1\"")).is_err());
}
