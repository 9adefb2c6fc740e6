//! The integration tests of `danaus-aero`, one test binary; the modules live in `suite/`.

mod suite {
    mod added_mass;
    mod affine;
    mod as_run;
    mod body_aero;
    mod chord_physics;
    mod chordwise;
    pub mod common;
    mod induced;
    mod lifting_line;
    mod monarch;
    mod no_alloc;
    mod pair_options;
    mod physics;
    mod planform_span;
    mod profiles;
    mod signed;
    mod species;
    mod twist;
}
