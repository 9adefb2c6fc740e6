//! Helpers shared by the integration tests: proptest strategies for axes and angles, and
//! finite-difference tools.
#![allow(dead_code)]

use danaus_lie::{Mat3, Vec3, so3};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A random unit vector (uniform enough for testing: a normalised point of the cube,
/// kept away from the origin).
pub fn unit_axis() -> impl Strategy<Value = Vec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("away from the origin", |(x, y, z)| {
            x * x + y * y + z * z > 0.01
        })
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

/// Angles in [0, pi]: exactly 0 and pi, tiny angles 1e-15..1e-3 (log-uniform), angles a
/// hair below pi (pi - 1e-15 .. pi - 1e-3, log-uniform in the gap) and the bulk.
pub fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        1 => Just(PI),
        3 => (-15.0f64..-3.0).prop_map(|e| 10f64.powf(e)),
        3 => (-15.0f64..-3.0).prop_map(|e| PI - 10f64.powf(e)),
        4 => 0.0f64..PI,
    ]
}

/// A rotation vector with |w| in [0, pi] drawn from [`angle`].
pub fn rotation_vector() -> impl Strategy<Value = Vec3> {
    (unit_axis(), angle()).prop_map(|(n, t)| n * t)
}

/// A random rotation matrix.
pub fn rotation() -> impl Strategy<Value = Mat3> {
    rotation_vector().prop_map(|w| so3::exp(&w))
}

/// The body-frame angular velocity of a curve of rotations by central differences of the
/// group: `(log(R(t)^T R(t+h)) - log(R(t)^T R(t-h))) / (2h)`, error O(h^2).
pub fn body_velocity_fd(r: impl Fn(f64) -> Mat3, t: f64, h: f64) -> Vec3 {
    let r0 = r(t);
    let plus = so3::log(&(r0.transpose() * r(t + h)));
    let minus = so3::log(&(r0.transpose() * r(t - h)));
    (plus - minus) / (2.0 * h)
}

pub use danaus_test_support::{max_abs, richardson};
