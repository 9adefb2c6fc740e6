//! The integration tests of `danaus-dynamics`, one test binary; the modules live in
//! `suite/`. The binary's global allocator counts each thread's allocations, for the
//! allocation-free proofs of `no_alloc` and `integrator_alloc`.

#[global_allocator]
static GLOBAL: danaus_test_support::CountingAllocator = danaus_test_support::CountingAllocator;

mod suite {
    mod chordwise;
    pub mod common;
    mod coupling;
    mod inertia;
    mod integrator_alloc;
    mod integrator_conservation;
    mod integrator_convergence;
    mod integrator_errors;
    pub mod integrator_problems;
    mod models;
    mod models_consistency;
    mod no_alloc;
    mod state_manifold;
    mod step_limits;
    mod tethered;
    mod variational;
    mod wake;
    mod wake_models;
    mod wing_pairs;
    mod wing_pairs_physics;
}
