//! Shared test fixtures: planforms, a smooth state trajectory, a tiny deterministic RNG.
#![allow(dead_code)]

use danaus_aero::{ThoraxState, WingState};
use danaus_lie::{Mat3, Vec3, WingAngles, WingSide, so3, wing};
use danaus_morphology::{Insect, WingPlanform};

pub const RHO: f64 = 1.225;

pub fn monarch_wing() -> WingPlanform {
    Insect::monarch().wing().clone()
}

/// A smooth, non-polynomial chord on [0, l] (for geometric-convergence tests).
pub fn smooth_chord(l: f64) -> impl Fn(f64) -> f64 {
    move |r: f64| 0.02 * (0.3 + (std::f64::consts::PI * r / l).sin()) * (0.5 * r / l).exp()
}

pub use danaus_test_support::Rng;

/// A random rotation `exp(w)`, `w` uniform in the cube of half-side 3.
pub fn random_rotation(rng: &mut Rng) -> Mat3 {
    so3::exp(&rng.vec3(3.0))
}

/// Smooth Euler-angle laws (value, rate, acceleration) for a body or a wing.
pub fn angle_law(t: f64, amp: [f64; 3], freq: [f64; 3], phase: [f64; 3]) -> [WingAngles; 3] {
    let mut a = [[0.0; 3]; 3];
    for k in 0..3 {
        let w = freq[k];
        let (s, c) = (w * t + phase[k]).sin_cos();
        a[0][k] = amp[k] * s + 0.1 * k as f64;
        a[1][k] = amp[k] * w * c;
        a[2][k] = -amp[k] * w * w * s;
    }
    a.map(|v| WingAngles::new(v[0], v[1], v[2]))
}

/// The `k`-th state of a sweep along [`trajectory`] at steps of `dt` seconds, the right
/// wing at even `k` and the left at odd.
pub fn alternating(k: usize, dt: f64) -> (ThoraxState, WingState) {
    let side = if k.is_multiple_of(2) {
        WingSide::Right
    } else {
        WingSide::Left
    };
    trajectory(side, dt * k as f64)
}

/// A smooth thorax + wing trajectory with exact rates: the thorax attitude follows the
/// 1-3-2 angle map of eq. (3) with beta = 0 (whose eq. (5) gives its body angular
/// velocity), the wing eqs. (3)/(6) with eqs. (5)/(8).
pub fn trajectory(side: WingSide, t: f64) -> (ThoraxState, WingState) {
    let body = angle_law(t, [0.4, 0.3, 0.2], [3.0, 5.0, 2.0], [0.1, 0.7, -0.3]);
    let attitude = wing::attitude(WingSide::Right, 0.0, &body[0]);
    let angular_velocity = wing::angular_velocity(WingSide::Right, &body[0], &body[1]);
    let angular_acceleration =
        wing::angular_acceleration(WingSide::Right, &body[0], &body[1], &body[2]);
    // x_dot(t) = (1 + 0.3 sin 4t, 0.2 cos 3t, -0.3 + 0.5 t^2)
    let velocity = Vec3::new(
        1.0 + 0.3 * (4.0 * t).sin(),
        0.2 * (3.0 * t).cos(),
        -0.3 + 0.5 * t * t,
    );
    let acceleration = Vec3::new(1.2 * (4.0 * t).cos(), -0.6 * (3.0 * t).sin(), t);
    let thorax = ThoraxState {
        attitude,
        velocity,
        angular_velocity,
        acceleration,
        angular_acceleration,
    };
    let w = angle_law(t, [1.0, 0.7, 0.15], [64.0, 64.0, 128.0], [0.0, 1.2, 0.4]);
    let sign = if side == WingSide::Right { 1.0 } else { -1.0 };
    let wing_state = WingState {
        side,
        root: Vec3::new(0.001, sign * 0.004, -0.0015),
        attitude: wing::attitude(side, 0.44, &w[0]),
        angular_velocity: wing::angular_velocity(side, &w[0], &w[1]),
        angular_acceleration: wing::angular_acceleration(side, &w[0], &w[1], &w[2]),
    };
    (thorax, wing_state)
}

pub fn close(a: &Vec3, b: &Vec3, tol: f64) -> bool {
    (a - b).norm() <= tol
}

/// `int_0^l r^k c(r)^n dr` of the Monarch planform by a composite 8 x 24-point
/// Gauss-Legendre rule (independent of the model's rule), cross-checked against the
/// planform's exact polynomial integral (which carries ~1e-10 relative round-off from the
/// monomial-basis powers).
pub fn monarch_integral(k: i32, n: i32) -> f64 {
    let p = monarch_wing();
    let (x, w) = danaus_aero::gauss_legendre(24).unwrap();
    let h = p.span() / 8.0;
    let mut sum = 0.0;
    for panel in 0..8 {
        for (xi, wi) in x.iter().zip(&w) {
            let r = h * (panel as f64 + 0.5 * (xi + 1.0));
            sum += 0.5 * h * wi * r.powi(k) * p.chord(r).powi(n);
        }
    }
    let exact = p.chord_integral(k as u32, n as u32);
    assert!((sum - exact).abs() < 1e-8 * exact.abs(), "{sum} vs {exact}");
    sum
}

/// The thorax position `x(t)` whose derivative is the velocity of [`trajectory`].
pub fn trajectory_position(t: f64) -> Vec3 {
    Vec3::new(
        t - 0.075 * (4.0 * t).cos(),
        0.2 / 3.0 * (3.0 * t).sin(),
        -0.3 * t + t * t * t / 6.0,
    )
}
