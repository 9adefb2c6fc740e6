//! The integration tests of `danaus-kinematics`, one test binary; the modules live in `suite/`.

mod suite {
    mod berman_wang;
    mod files;
    mod flight;
    mod laws;
    mod no_alloc;
    mod toml_format;
}
