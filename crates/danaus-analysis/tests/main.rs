//! The integration tests of `danaus-analysis`, one test binary; the modules live in
//! `suite/`.

mod suite {
    mod full;
    mod identify;
    mod identify_fit;
    mod identify_thorax;
    mod linear;
    mod monarch;
    mod orbits;
    mod sweep;
}
