//! The integration tests of `danaus-morphology`, one test binary; the modules live in `suite/`.

mod suite {
    pub mod common;
    pub mod contour;
    mod contour_errors;
    mod contour_species;
    mod errors;
    mod fit;
    mod inertia;
    mod integrals;
    mod measured;
    mod scale;
    mod species;
    mod table1;
    mod toml;
}
