//! Replays the cargo-fuzz corpus (`<workspace>/fuzz/corpus/`) on stable: every input must
//! give a trial or a typed error, never a panic. The seeds must parse.

use std::path::PathBuf;

fn corpus(name: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(name);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        eprintln!(
            "SKIPPED: fuzz corpus {} not found (crate used outside the workspace)",
            dir.display()
        );
        return Vec::new();
    };
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn vicon_csv_corpus_never_panics_and_seeds_parse() {
    for (path, bytes) in corpus("vicon_csv") {
        let result = danaus_mocap::parse_vicon_csv(&String::from_utf8_lossy(&bytes), "corpus");
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".csv") {
            let trial = result.unwrap_or_else(|e| panic!("seed {name}: {e}"));
            assert!(trial.n_frames() >= 1);
            if name == "sections_partial.csv" {
                assert_eq!(trial.n_frames(), 3);
                assert_eq!(trial.warnings.len(), 2, "{:?}", trial.warnings);
            }
        }
    }
}

#[test]
fn c3d_corpus_never_panics_and_seeds_parse() {
    for (path, bytes) in corpus("c3d") {
        let result = danaus_mocap::parse_c3d(&bytes, "corpus");
        if path.extension().is_some_and(|e| e == "c3d") {
            let trial = result.unwrap();
            assert_eq!(trial.markers.len(), 12);
            assert_eq!(trial.marker("RW3").unwrap()[1], None);
        }
    }
}

#[test]
fn xlsx_corpus_never_panics_and_seeds_parse() {
    for (path, bytes) in corpus("xlsx") {
        let result = danaus_mocap::parse_vicon_xlsx(&bytes, "corpus", None);
        let _ = danaus_mocap::parse_trial(&bytes, "corpus");
        if path.extension().is_some_and(|e| e == "xlsx") {
            let trial = result.unwrap_or_else(|e| panic!("seed {}: {e}", path.display()));
            // The seed is vicon_csv/basic.csv as a workbook.
            assert_eq!(trial.markers, ["T1", "T2"]);
            assert_eq!(trial.n_frames(), 3);
        }
    }
}
