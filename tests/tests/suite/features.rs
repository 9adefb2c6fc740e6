//! The facade's features, from its dependency tree (`cargo tree`, no build): without its
//! default features `danaus` is the library alone, with neither plotters, png, mcap, clap
//! nor indicatif among its normal dependencies; `figures` brings plotters and png only,
//! `mcap` brings mcap only. (That each of these builds is `.ci/run`'s
//! `cargo check -p danaus --no-default-features [--features ...]`.)

use std::process::Command;

/// The names of the normal dependencies of `danaus` without its default features, with
/// `features`.
fn dependencies(features: &[&str]) -> Vec<String> {
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.toml");
    let mut cargo = Command::new(env!("CARGO"));
    cargo.args([
        "tree",
        "--manifest-path",
        manifest,
        "--offline",
        "-p",
        "danaus",
    ]);
    cargo.args(["-e", "normal", "--prefix", "none", "--no-default-features"]);
    if !features.is_empty() {
        cargo.args(["--features", &features.join(",")]);
    }
    let out = cargo.output().expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn each_feature_brings_only_its_own_dependencies() {
    let has = |deps: &[String], name: &str| deps.iter().any(|d| d == name);
    let lib = dependencies(&[]);
    assert!(has(&lib, "danaus-dynamics"), "the tree lists the crates");
    for dep in ["plotters", "png", "mcap", "clap", "indicatif"] {
        assert!(!has(&lib, dep), "{dep} without any feature");
    }
    let figures = dependencies(&["figures"]);
    assert!(has(&figures, "plotters") && has(&figures, "png"));
    assert!(!has(&figures, "mcap") && !has(&figures, "clap"));
    let mcap = dependencies(&["mcap"]);
    assert!(has(&mcap, "mcap"));
    assert!(!has(&mcap, "plotters") && !has(&mcap, "png") && !has(&mcap, "clap"));
}
