//! The integration tests of `danaus-control`, one test binary; the modules live in `suite/`.

mod suite {
    mod abdomen;
    mod closed_loop;
    mod environment;
    mod estimation;
    mod fixture;
    mod full;
    mod manoeuvre;
    mod one_loop;
    mod params;
    mod power;
    mod power_trim;
    mod sensitivity;
    mod steady;
    mod study;
    mod trim;
    mod turn;
    mod update;
    mod wake_trim;
}
