//! Replays the cargo-fuzz corpus of the scenario target (`<workspace>/fuzz/corpus/
//! scenario_toml/`) on stable, with the body of `fuzz/fuzz_targets/scenario_toml.rs`:
//! every input gives a scenario or a typed error, never a panic, and a scenario naming no
//! file resolves or fails with a typed error. The shipped scenarios among the seeds must
//! parse and resolve.

use std::path::PathBuf;

use danaus::{KinematicsSource, MorphologySource, Scenario};

/// The fuzz target's body; `Some(resolved?)` when the scenario parsed and names no file.
fn fuzz_one(data: &[u8]) -> Option<Option<bool>> {
    let text = std::str::from_utf8(data).ok()?;
    let scenario = Scenario::from_toml_str(text, "fuzz.toml").ok()?;
    let embedded = matches!(scenario.morphology, MorphologySource::Monarch)
        && matches!(
            scenario.kinematics,
            KinematicsSource::MonarchPaper | KinematicsSource::Inline(_)
        );
    if !embedded {
        return Some(None);
    }
    Some(Some(match scenario.resolve() {
        Ok(resolved) => {
            assert!(resolved.frequency().is_finite() && resolved.frequency() > 0.0);
            assert!(resolved.output_times().len() <= danaus::scenario::MAX_OUTPUT_SAMPLES + 1);
            true
        }
        Err(e) => {
            // A typed error of one line.
            assert!(!e.to_string().contains('\n'), "{e}");
            false
        }
    }))
}

#[test]
fn scenario_corpus_never_panics_and_shipped_seeds_resolve() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/scenario_toml");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        eprintln!(
            "SKIPPED: fuzz corpus {} not found (crate used outside the workspace)",
            dir.display()
        );
        return;
    };
    let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    for p in &files {
        let outcome = fuzz_one(&std::fs::read(p).unwrap());
        let name = p.file_name().unwrap().to_string_lossy();
        if name.starts_with("seed-monarch") || name == "seed-empty.toml" {
            assert_eq!(outcome, Some(Some(true)), "{name} must parse and resolve");
        }
        if name.contains("out-of-limit") || name == "seed-bad-model.toml" {
            assert_eq!(outcome, None, "{name} must be rejected when read");
        }
    }
}
