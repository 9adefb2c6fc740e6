//! The integration tests of the `danaus` facade, one test binary; the modules live in
//! `suite/`.

mod suite {
    mod aero_round_trip;
    mod cli_binary;
    mod cli_edges;
    mod cli_rundir;
    mod command_cli;
    mod control_cli;
    mod embedded_data;
    mod extended_flight;
    mod fixes;
    mod fly_smooth_cli;
    mod full_control;
    mod full_fly;
    mod fuzz_corpus;
    mod identify_cli;
    mod identify_thorax_cli;
    mod limits_files;
    mod limits_inputs;
    mod loads;
    mod loads_extended;
    mod loads_fixes;
    mod mocap_cli;
    mod power_trim;
    mod robustness;
    mod trim_integrator;
    mod wake_trim;
    mod wing_pairs_sim;
}
