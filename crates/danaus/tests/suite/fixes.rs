//! Follow-ups: the `danaus morphology` report for any species file; a scenario choosing
//! the embedded Monarch's wing mass centre.

use std::path::{Path, PathBuf};
use std::process::Command;

use danaus::Scenario;
use danaus::morphology::Insect;

fn species(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/species")
        .join(file)
}

fn morphology(file: &Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_danaus"))
        .arg("morphology")
        .arg(file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    String::from_utf8(o.stdout).unwrap()
}

/// The numbers after the unit column of the row whose symbol is `symbol`, one per column.
fn row(text: &str, symbol: &str, columns: usize) -> Vec<f64> {
    let line = text
        .lines()
        .find(|l| l.split_whitespace().any(|w| w == symbol))
        .unwrap_or_else(|| panic!("no row {symbol} in\n{text}"));
    let words: Vec<_> = line.split_whitespace().collect();
    words[words.len() - columns..]
        .iter()
        .map(|w| w.parse().unwrap())
        .collect()
}

/// `report::sci` prints values below 1e-2 (S_k, masses here) with 5 significant digits and
/// values in [1, 1e4) (v~) with 5 decimals: either is within half a unit of its last
/// digit, at most 5e-5 relative.
fn close(printed: f64, exact: f64) -> bool {
    (printed - exact).abs() <= 5e-5 * exact.abs()
}

#[test]
fn morphology_prints_every_pair_of_the_four_winged_species() {
    let path = species("dragonfly_like.toml");
    let insect = Insect::load(&path).unwrap();
    let pairs = insect.wing_pairs();
    assert_eq!(pairs.len(), 2);
    let text = morphology(&path);
    let header = text
        .lines()
        .find(|l| l.starts_with("quantity") && l.contains("symbol") && l.contains("wing"))
        .unwrap();
    let names: Vec<_> = header.split_whitespace().skip(3).collect();
    assert_eq!(names, ["wing", "hind"], "{text}");
    let s2 = row(&text, "S_2", pairs.len());
    let s1 = row(&text, "S_1", pairs.len());
    let v = row(&text, "v~", pairs.len());
    for (k, p) in pairs.iter().enumerate() {
        let q = p.planform.parameters();
        assert!(close(s2[k], q.area_moments[1]), "{} S_2", p.name);
        assert!(close(s1[k], q.area_moments[0]), "{} S_1", p.name);
        assert!(close(v[k], q.virtual_mass), "{} v~", p.name);
    }
    // The two planforms differ, so a column repeated from the first pair would show.
    assert!(!close(s2[1], s2[0]));
    let m_tot = row(&text, "m_tot", 1)[0];
    assert!(close(m_tot, insect.total_mass()));
    assert!(m_tot > insect.mass_model().total_mass());
    assert!(
        text.contains("Not compared with the paper's Table 1"),
        "{text}"
    );
    assert!(!text.contains("beside the paper's Table 1"), "{text}");
}

#[test]
fn morphology_compares_only_the_monarch_with_table_1() {
    let monarch = morphology(&species("monarch.toml"));
    assert!(monarch.contains("beside the paper's Table 1"), "{monarch}");
    assert!(!monarch.contains("Not compared"), "{monarch}");
    for other in ["bumblebee.toml", "fruit_fly.toml", "hawkmoth.toml"] {
        let text = morphology(&species(other));
        assert!(
            text.contains("Not compared with the paper's Table 1"),
            "{other}"
        );
        let insect = Insect::load(&species(other)).unwrap();
        let s2 = row(&text, "S_2", 1)[0];
        assert!(
            close(s2, insect.wing().parameters().area_moments[1]),
            "{other}"
        );
    }
}

fn scenario_file(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/scenarios")
        .join(file)
}

/// The as-run scenario selects Table 1's wing mass centre itself: `nu_Ry` is half the thin
/// plate's `r~_1 l` (section V.A, erratum 7), and the as-written scenario keeps the plate.
#[test]
fn the_as_run_scenario_resolves_with_table_1_wing_mass_centre() {
    use danaus::morphology::WingMassCentre;
    let as_run = Scenario::load(&scenario_file("monarch_paper_asrun.toml"))
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(
        as_run.scenario.wing_mass_centre,
        Some(WingMassCentre::Table1)
    );
    assert_eq!(as_run.insect.wing_mass_centre(), WingMassCentre::Table1);
    let written = Scenario::load(&scenario_file("monarch_paper_x.toml"))
        .unwrap()
        .resolve()
        .unwrap();
    assert_eq!(written.insect.wing_mass_centre(), WingMassCentre::ThinPlate);
    let plate = written.insect.right_wing().centre_of_mass;
    let table1 = as_run.insect.right_wing().centre_of_mass;
    assert_eq!(table1.y, 0.5 * plate.y);
    assert_eq!(table1.x, plate.x);
    let w = written.insect.wing();
    assert!((plate.y - w.parameters().r[0] * w.span()).abs() < 1e-12 * w.span());
    // The key survives the scenario's TOML round trip.
    let text = as_run.scenario.to_toml_string().unwrap();
    let back = Scenario::from_toml_str(&text, "round trip").unwrap();
    assert_eq!(back.wing_mass_centre, Some(WingMassCentre::Table1));
}

#[test]
fn wing_mass_centre_with_a_morphology_file_is_an_error_naming_the_key() {
    let text = "morphology = { file = \"insect.toml\" }\nwing_mass_centre = \"table1\"\n";
    let e = Scenario::from_toml_str(text, "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("s.toml") && e.contains("wing_mass_centre"),
        "{e}"
    );
    let e = Scenario::from_toml_str("wing_mass_centre = \"half\"\n", "t.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.toml") && e.contains("half"), "{e}");
}
