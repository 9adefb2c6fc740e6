//! The integration tests of the `danaus` facade, one test binary; the modules live in
//! `suite/`.

mod suite {
    mod cli_binary;
    mod fuzz_corpus;
    mod mocap_cli;
}
