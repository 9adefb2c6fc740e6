//! Emits `cfg(danaus_shared)` when the recorded trial beside the workspace exists or
//! `DANAUS_REQUIRE_SHARED=1`: the tests that need it are then compiled as ordinary tests
//! (they run, and fail if it is missing); otherwise they are `#[ignore]`d with the reason,
//! which the test summary shows.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(danaus_shared)");
    println!("cargo::rerun-if-env-changed=DANAUS_REQUIRE_SHARED");
    let shared = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default())
        .join("../../shared/data/vicon");
    let trial = shared.join("monarch_trial_196.csv");
    println!("cargo::rerun-if-changed={}", shared.display());
    let required = std::env::var("DANAUS_REQUIRE_SHARED").is_ok_and(|v| v == "1");
    if trial.exists() || required {
        println!("cargo::rustc-cfg=danaus_shared");
    }
}
