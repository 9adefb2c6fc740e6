//! The 3-2-1 Euler angles and the pitch about `e2`: round trips through the rotation they
//! parameterise, the pitch formula against the arcsine form away from gimbal lock, and
//! the mirror symmetry `roll -> -roll, yaw -> -yaw` of the `b_x`-`b_z` plane.

use danaus_lie::euler::{euler_321, from_euler_321, pitch_about_e2};
use danaus_lie::so3::{self, Axis};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Each entry of a product of three elementary rotations carries at most about
/// `4 eps` of rounding (two multiply-adds of terms of size <= 1 per factor), and an
/// angle `atan2(y, x)` moves by at most `|d(x, y)| / |(x, y)|`: with `|(x, y)| =
/// cos(pitch) >= cos(1.45) = 0.12` for roll and yaw, `6 eps / 0.12 < 1.2e-14`.
const ROUND_TRIP: f64 = 1.2e-14;

proptest! {
    #[test]
    fn euler_321_inverts_the_composition(
        roll in -PI + 1e-9..PI,
        pitch in -1.45f64..1.45,
        yaw in -PI + 1e-9..PI,
    ) {
        let [r, p, y] = euler_321(&from_euler_321(roll, pitch, yaw));
        let wrap = |a: f64| (a + PI).rem_euclid(2.0 * PI) - PI;
        prop_assert!(wrap(r - roll).abs() < ROUND_TRIP, "roll {r} vs {roll}");
        prop_assert!((p - pitch).abs() < ROUND_TRIP, "pitch {p} vs {pitch}");
        prop_assert!(wrap(y - yaw).abs() < ROUND_TRIP, "yaw {y} vs {yaw}");
    }

    /// The pitch from the arctangent equals `asin(-R_31)` away from +-pi/2 (where the
    /// arcsine's conditioning `1 / cos(pitch) <= 8.4` keeps its error near `4 eps`):
    /// the two forms agree to `(4 + 4 * 8.4) eps < 1e-14`.
    #[test]
    fn pitch_agrees_with_the_arcsine_form(
        roll in -PI..PI,
        pitch in -1.45f64..1.45,
        yaw in -PI..PI,
    ) {
        let r = from_euler_321(roll, pitch, yaw);
        let asin = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
        prop_assert!((euler_321(&r)[1] - asin).abs() < 1e-14);
    }

    /// Mirroring in the `b_x`-`b_z` plane (`M R M`, `M = diag(1, -1, 1)`) flips roll and
    /// yaw and keeps pitch; the entries only change sign, so the angles are exact negatives.
    #[test]
    fn mirror_flips_roll_and_yaw(roll in -3.0f64..3.0, pitch in -1.4f64..1.4, yaw in -3.0f64..3.0) {
        let m = danaus_lie::Mat3::from_diagonal(&danaus_lie::Vec3::new(1.0, -1.0, 1.0));
        let r = from_euler_321(roll, pitch, yaw);
        let [a, b, c] = euler_321(&r);
        let [am, bm, cm] = euler_321(&(m * r * m));
        prop_assert_eq!(am, -a);
        prop_assert_eq!(bm, b);
        prop_assert_eq!(cm, -c);
    }

    /// `pitch_about_e2` inverts `exp(theta e2^)` over the whole turn, and equals the 3-2-1
    /// pitch of a rotation without roll and yaw (both read `sin`, `cos` of the same angle).
    #[test]
    fn pitch_about_e2_inverts_the_axis_rotation(theta in -PI + 1e-9..PI) {
        let q = so3::exp_axis(Axis::Y, theta);
        prop_assert!((pitch_about_e2(&q) - theta).abs() < 2.0 * f64::EPSILON * theta.abs().max(1.0));
        if theta.abs() < FRAC_PI_2 {
            prop_assert!((euler_321(&q)[1] - theta).abs() < 4.0 * f64::EPSILON);
        }
    }
}

#[test]
fn gimbal_lock_pitch_is_exact_and_finite() {
    for s in [-1.0, 1.0] {
        let r = from_euler_321(0.3, s * FRAC_PI_2, -0.2);
        let e = euler_321(&r);
        assert!(e.iter().all(|a| a.is_finite()));
        // cos(pi/2) rounds to 6e-17: the pitch is pi/2 to within that angle.
        assert!((e[1] - s * FRAC_PI_2).abs() < 1e-15, "{e:?}");
    }
}
