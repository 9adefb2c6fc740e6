//! The integrators allocate nothing on the heap while stepping: a counting global
//! allocator sees zero allocations during whole integrations that store no outputs.

use danaus_dynamics::integrate::{
    IntegratorOptions, LieOde, Method, RhsError, State, Tangent, integrate_observed,
};
use danaus_lie::{Mat3, Vec3, so3};
use danaus_test_support::allocations;
use nalgebra::SVector;

/// The number of allocations made by this thread while running `f` (the counting
/// allocator is the test binary's global allocator, see `tests/main.rs`).
fn count_allocations<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = allocations();
    let out = f();
    (out, allocations() - before)
}

/// A coupled problem of the full model's shape, K = 4, M = 21: four bodies spinning with
/// rates that are part of the vector state and a weak coupling through the attitudes.
struct FourBodies;

impl LieOde<4, 21> for FourBodies {
    fn eval(&self, _t: f64, y: &State<4, 21>) -> Result<Tangent<4, 21>, RhsError> {
        let mut f = Tangent::<4, 21>::zero();
        for k in 0..4 {
            let w = Vec3::new(
                y.vector[9 + 3 * k],
                y.vector[10 + 3 * k],
                y.vector[11 + 3 * k],
            );
            f.rotations[k] = w;
            let tilt = y.rotations[k].transpose() * Vec3::z();
            let dw = w.cross(&tilt) * 0.1;
            for j in 0..3 {
                f.vector[9 + 3 * k + j] = dw[j];
            }
        }
        for j in 0..3 {
            f.vector[j] = y.vector[3 + j];
            f.vector[3 + j] = -y.vector[j];
        }
        Ok(f)
    }
}

#[test]
fn no_heap_allocation_while_integrating() {
    let mut v = SVector::<f64, 21>::zeros();
    for i in 0..21 {
        v[i] = 0.1 * (i as f64 + 1.0).sin() * 5.0;
    }
    let rotations: [Mat3; 4] = [
        so3::exp(&Vec3::new(0.1, 0.2, 0.3)),
        so3::exp(&Vec3::new(-0.4, 0.0, 0.2)),
        Mat3::identity(),
        so3::exp(&Vec3::new(0.0, 1.0, 0.0)),
    ];
    let y0 = State::new(rotations, v);
    let times = [0.5, 1.0, 1.5, 2.0];
    // The counter works: a heap allocation is seen.
    let (boxed, n) = count_allocations(|| std::hint::black_box(Box::new(times)));
    assert_eq!(n, 1);
    drop(boxed);
    for options in [
        IntegratorOptions::adaptive(1e-9, 1e-12),
        IntegratorOptions::fixed(Method::Rkmk4, 1e-3),
        IntegratorOptions::fixed(Method::Dopri5Fixed, 1e-3),
        IntegratorOptions::fixed(Method::CrouchGrossman3, 1e-3),
    ] {
        let mut last = y0;
        let (stats, n) = count_allocations(|| {
            integrate_observed(
                &FourBodies,
                0.0,
                &y0,
                &times,
                &options,
                &mut |_t, y: &State<4, 21>| last = *y,
            )
        });
        let stats = stats.unwrap();
        assert!(stats.accepted_steps > 20, "{stats:?}");
        assert_eq!(n, 0, "{:?}: {n} allocations in {stats:?}", options.method);
        assert!(last.orthogonality_error() < 1e-13);
    }
}
