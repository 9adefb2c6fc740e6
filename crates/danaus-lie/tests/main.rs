//! The integration tests of `danaus-lie`, one test binary; the modules live in `suite/`.

mod suite {
    pub mod common;
    mod euler;
    mod so3_algebra;
    mod so3_exp_log;
    mod so3_jacobians;
    mod so3_orthonormalize;
    mod wing;
}
