//! Decides whether the tests that need the recorded trial run (`cfg(danaus_shared)`).
//!
//! The trial is looked for at `<workspace>/../shared/data/vicon/monarch_trial_196.csv`
//! (`DANAUS_SHARED_DIR` replaces `<workspace>/../shared`). Present, or
//! `DANAUS_REQUIRE_SHARED=1`: the cfg is set and those tests run (and fail when the file is
//! missing). Absent: they are reported as ignored, with the reason. The path reaches the
//! tests as `DANAUS_TRIAL_196`.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(danaus_shared)");
    println!("cargo::rerun-if-env-changed=DANAUS_REQUIRE_SHARED");
    println!("cargo::rerun-if-env-changed=DANAUS_SHARED_DIR");
    println!("cargo::rerun-if-changed=build.rs");
    let shared = match std::env::var_os("DANAUS_SHARED_DIR") {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default())
            .join("../../../shared"),
    };
    let trial = shared.join("data/vicon/monarch_trial_196.csv");
    let required = std::env::var("DANAUS_REQUIRE_SHARED").as_deref() == Ok("1");
    // Watching a file that does not exist would rerun this script (and rebuild the crate)
    // on every build, so an absent trial is only noticed through the variables above or
    // a change of this file.
    if trial.exists() {
        println!("cargo::rerun-if-changed={}", trial.display());
    }
    if trial.exists() || required {
        println!("cargo::rustc-cfg=danaus_shared");
    }
    println!("cargo::rustc-env=DANAUS_TRIAL_196={}", trial.display());
}
