//! Fuzz the scenario reader: any text must give a scenario or a typed error, never a panic;
//! a scenario that names no file (embedded morphology, embedded or inline kinematics) must
//! then resolve or fail with a typed error, within the scenario's size limits. The same
//! body is replayed on the corpus by `crates/danaus/tests/fuzz_corpus.rs`.
#![no_main]

use danaus::{KinematicsSource, MorphologySource, Scenario};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = Scenario::from_toml_str(text, "fuzz.toml") else {
        return;
    };
    let embedded = matches!(scenario.morphology, MorphologySource::Monarch)
        && matches!(
            scenario.kinematics,
            KinematicsSource::MonarchPaper | KinematicsSource::Inline(_)
        );
    if embedded && let Ok(resolved) = scenario.resolve() {
        assert!(resolved.frequency().is_finite() && resolved.frequency() > 0.0);
        assert!(resolved.output_times().len() <= danaus::scenario::MAX_OUTPUT_SAMPLES + 1);
    }
});
