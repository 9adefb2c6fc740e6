//! The cross-crate tests of the workspace, one test binary; the modules live in `suite/`.
//! Those that need the recorded trial are gated by `cfg(danaus_shared)` (see `build.rs`).

mod suite {
    mod analysis_cli;
    mod cli_errors;
    mod end_to_end;
    mod features;
    mod mcap_readback;
    mod mocap_outputs;
    mod recorded_trial;
    mod reference_63;
    mod scenario_toml;
}
