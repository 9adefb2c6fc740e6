//! The one retraction / difference / flattening of `State<K, M>` on `SO(3)^K x R^M`,
//! tested as a Lie group is (in the manner of sophus-rs, which runs one property suite
//! over every group): the same generic checks over the shapes the models use, `(0, 6)`
//! for (63), `(1, 9)` for (62), `(1, 11)` for (62) with the abdomen feedback, `(4, 18)`
//! for (57), and a `(2, 3)` with more attitudes than vector components.
//!
//! Bounds. Rotations come from `so3::exp` (entries within a few ulp, `|R^T R - I| <=
//! 4 eps`); `State::retract` rounds once at the size of `R` and once at that of the
//! correction; `so3::log` is accurate to `2 eps |w|` and its conditioning at angle `t` is
//! `|J_r^{-1}(t)| <= (t/2) / sin(t/2)`, below 1.6 for `t <= 2.5`. A coordinate therefore
//! carries at most about `(4 + 2 * 2.5) * 1.6 * 3 eps ~ 1e-14` after a round trip; the
//! vector part, `(v + d) - v` with `|v|, |d| <= 10`, rounds at `eps * 20 = 4.4e-15`. The
//! suites use `3e-14`.

// The checks address attitudes and flat coordinates by index.
#![allow(clippy::needless_range_loop)]

use danaus_dynamics::integrate::{State, Tangent};
use danaus_lie::{Vec3, so3};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// The round-trip bound derived in the module documentation.
const ROUND_TRIP: f64 = 3e-14;

/// A state whose attitudes are `exp` of the first `3K` entries of `xs` and whose vector
/// part is the rest.
fn state<const K: usize, const M: usize>(xs: &[f64]) -> State<K, M> {
    let mut y = State::<K, M>::identity();
    for k in 0..K {
        y.rotations[k] = so3::exp(&Vec3::new(xs[3 * k], xs[3 * k + 1], xs[3 * k + 2]));
    }
    y.vector = SVector::<f64, M>::from_fn(|i, _| xs[3 * K + i]);
    y
}

/// A tangent vector from `M + 3K` numbers in flat order.
fn tangent<const K: usize, const M: usize>(us: &[f64]) -> Tangent<K, M> {
    Tangent::from_flat(&us[..M + 3 * K])
}

fn check_identities<const K: usize, const M: usize>(
    xs: &[f64],
    us: &[f64],
) -> Result<(), TestCaseError> {
    let y = state::<K, M>(xs);
    let u = tangent::<K, M>(us);
    // retract(x, 0) = x, bit for bit.
    prop_assert_eq!(y.retract(&Tangent::zero()), y);
    // flatten and unflatten are inverse, and flat(j) addresses the same numbers.
    let flat = u.to_flat();
    prop_assert_eq!(flat.len(), Tangent::<K, M>::DIM);
    prop_assert_eq!(Tangent::<K, M>::from_flat(flat.as_slice()), u);
    for (j, v) in u.vector.iter().enumerate() {
        prop_assert_eq!(flat[j], *v);
    }
    for (k, w) in u.rotations.iter().enumerate() {
        for (a, x) in w.iter().enumerate() {
            prop_assert_eq!(flat[M + 3 * k + a], *x);
        }
    }
    // difference(x, x) = 0 to the rotations' own orthogonality (4 eps per entry).
    prop_assert!(y.difference(&y).max_abs() < 1e-15);
    Ok(())
}

fn check_round_trips<const K: usize, const M: usize>(
    xs: &[f64],
    us: &[f64],
) -> Result<(), TestCaseError> {
    let y = state::<K, M>(xs);
    let u = tangent::<K, M>(us);
    let z = y.retract(&u);
    // difference(x, retract(x, d)) = d ...
    let back = y.difference(&z);
    prop_assert!(
        (back - u).max_abs() < ROUND_TRIP,
        "{:e}",
        (back - u).max_abs()
    );
    // ... and retract(x, difference(x, z)) = z.
    let again = y.retract(&y.difference(&z));
    for k in 0..K {
        prop_assert!((again.rotations[k] - z.rotations[k]).amax() < ROUND_TRIP);
    }
    prop_assert!((again.vector - z.vector).amax() < ROUND_TRIP);
    // difference(z, x) = -difference(x, z): log(R^T) = -log(R).
    prop_assert!((z.difference(&y) + back).max_abs() < ROUND_TRIP);
    // The retraction stays on the group (it rounds like one product).
    prop_assert!(z.orthogonality_error() < 1e-14);
    // It is the group exponential R exp(u): retract along one direction composes,
    // retract(retract(x, s u), t u) = retract(x, (s + t) u).
    let (s, t) = (0.3, 0.45);
    let two = y.retract(&(u * s)).retract(&(u * t));
    let one = y.retract(&(u * (s + t)));
    prop_assert!(one.difference(&two).max_abs() < ROUND_TRIP);
    Ok(())
}

/// The derivative of the retraction at 0 is the identity: along flat coordinate `j`,
/// `(retract(x, h e_j) - retract(x, -h e_j)) / 2h` is `R hat(e_a)` for an attitude and
/// `e_j` for the vector part. Measured in the ambient matrices, independently of
/// `difference`. Truncation: `(exp(hA) - exp(-hA)) / 2h = A + h^2 A^3 / 6`, entries
/// `<= h^2 / 6 = 1.7e-11` at `h = 1e-5`; rounding `~ 2 eps / h = 4.4e-11`: bound `1e-10`.
fn check_derivative<const K: usize, const M: usize>(xs: &[f64]) -> Result<(), TestCaseError> {
    let y = state::<K, M>(xs);
    let h = 1e-5;
    for j in 0..Tangent::<K, M>::DIM {
        let mut e = vec![0.0; Tangent::<K, M>::DIM];
        e[j] = h;
        let plus = y.retract(&Tangent::from_flat(&e));
        e[j] = -h;
        let minus = y.retract(&Tangent::from_flat(&e));
        for k in 0..K {
            let d = (plus.rotations[k] - minus.rotations[k]) / (2.0 * h);
            let want = if j >= M && (j - M) / 3 == k {
                let mut axis = Vec3::zeros();
                axis[(j - M) % 3] = 1.0;
                y.rotations[k] * so3::hat(&axis)
            } else {
                danaus_lie::Mat3::zeros()
            };
            prop_assert!((d - want).amax() < 1e-10, "j = {}, k = {}", j, k);
        }
        let dv = (plus.vector - minus.vector) / (2.0 * h);
        for (i, d) in dv.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            // The vector part's quotient rounds at eps (1 + |v|) / h <= 2.4e-10.
            prop_assert!((d - want).abs() < 3e-10, "j = {}, i = {}", j, i);
        }
    }
    Ok(())
}

/// Attitude rotation vectors up to 2.5 rad (below half a turn, where `log` inverts
/// `exp`), vector components up to 10, tangent steps the same.
fn numbers(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.4f64..1.4, n)
}

macro_rules! manifold_suite {
    ($name:ident, $k:literal, $m:literal) => {
        mod $name {
            use super::*;
            const N: usize = $m + 3 * $k;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(64))]
                #[test]
                fn identities(xs in numbers(N), us in numbers(N)) {
                    check_identities::<$k, $m>(&xs, &us)?;
                }
                #[test]
                fn round_trips(xs in numbers(N), us in numbers(N)) {
                    // Spread the vector components to +-10; a rotation vector of
                    // three entries up to 1.4 has an angle below 2.5 rad.
                    let scale = |v: &[f64]| -> Vec<f64> {
                        v.iter().enumerate().map(|(i, x)| if i >= 3 * $k { 7.0 * x } else { *x }).collect()
                    };
                    check_round_trips::<$k, $m>(&scale(&xs), &us)?;
                }
                #[test]
                fn derivative_at_zero_is_the_identity(xs in numbers(N)) {
                    check_derivative::<$k, $m>(&xs)?;
                }
            }
        }
    };
}

manifold_suite!(thorax_63, 0, 6);
manifold_suite!(wings_62, 1, 9);
manifold_suite!(abdomen_feedback, 1, 11);
manifold_suite!(full_57, 4, 18);
manifold_suite!(two_attitudes, 2, 3);
