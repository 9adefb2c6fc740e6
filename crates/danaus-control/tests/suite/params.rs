//! The modulated kinematics: exact derivatives against Richardson-extrapolated central
//! differences, on the authors' Fourier laws and on a Berman-Wang law.

use danaus_control::{Modulated, NP, Parameter, Params};
use danaus_dynamics::JointMotion;
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, so3};
use danaus_test_support::{self as support, central_difference};

fn berman_wang() -> FlightKinematics {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/kinematics/berman_wang_example.toml"
    );
    FlightKinematics::load(std::path::Path::new(path)).expect("the example kinematics")
}

/// A parameter vector with every entry non-zero (a tenth of its upper bound, sign
/// alternating), so every modifier is exercised.
fn busy_params() -> Params {
    Params::from_fn(|i, _| {
        let hi = Parameter::ALL[i].default_bounds()[1];
        if i % 2 == 0 { 0.1 * hi } else { -0.1 * hi }
    })
}

/// The Richardson value `(4 D(h/2) - D(h)) / 3` of the central difference `D` of `f` at
/// `t`, and the error estimate `|D(h) - D(h/2)|` (three times the O(h^2) error of
/// `D(h/2)`, hence an upper bound of the extrapolated value's error for smooth `f`).
fn richardson(f: &dyn Fn(f64) -> Vec3, t: f64, h: f64) -> (Vec3, f64) {
    let d = |h: f64| central_difference(f, t, h);
    (support::richardson(d, h), (d(h) - d(h / 2.0)).norm())
}

fn check(k: &FlightKinematics) {
    let m = Modulated::new(k, busy_params());
    let h = 1e-4 * m.period();
    for i in 0..23 {
        let t = m.period() * (i as f64 / 23.0 + 0.013);
        for link in 0..3 {
            let motion = |t: f64| m.joint_motion(t)[link];
            let now = motion(t);
            // Omega = vee(Q^T Q_dot): the symmetric log difference is O(h^2) accurate.
            let (w, err_w) = richardson(
                &|s: f64| so3::log(&(now.attitude.transpose() * motion(s).attitude)),
                t,
                h,
            );
            // Rounding of log at angles h |Omega|: 1e-16 / h relative, times 10.
            let round = 1e-15 / h * (1.0 + now.angular_velocity.norm());
            assert!(
                (w - now.angular_velocity).norm() <= err_w + round,
                "{}: link {link} t {t}: Omega {:?} vs {:?} (estimate {err_w:.1e})",
                k.spec().description.as_deref().unwrap_or("?"),
                now.angular_velocity,
                w
            );
            let (a, err_a) = richardson(&|s: f64| motion(s).angular_velocity, t, h);
            let round = 1e-15 / h * (1.0 + now.angular_acceleration.norm());
            assert!(
                (a - now.angular_acceleration).norm() <= err_a + round,
                "link {link} t {t}: Omega_dot {:?} vs {:?} (estimate {err_a:.1e})",
                now.angular_acceleration,
                a
            );
        }
        let (w, err) = richardson(&|s: f64| m.thorax(s).angular_velocity, t, h);
        let now = m.thorax(t);
        assert!((w - now.angular_acceleration).norm() <= err + 1e-15 / h * (1.0 + w.norm()));
    }
}

#[test]
fn derivatives_are_exact_on_fourier_laws() {
    check(&FlightKinematics::monarch_paper());
}

#[test]
fn derivatives_are_exact_on_berman_wang_laws() {
    check(&berman_wang());
}

#[test]
fn frequency_scales_the_period_and_the_phase_shifts_the_abdomen() {
    let k = FlightKinematics::monarch_paper();
    let mut p = Params::zeros();
    p[Parameter::Frequency.index()] = 0.1;
    let m = Modulated::new(&k, p);
    assert!((m.period() - k.period() / 1.1).abs() < 1e-15);
    // One modulated period is one base period: the motion repeats.
    let a = m.joint_motion(0.01);
    let b = m.joint_motion(0.01 + m.period());
    assert!((a[0].attitude - b[0].attitude).norm() < 1e-12);
    // A phase of 2 pi is a whole period of the abdomen law.
    let mut p = Params::zeros();
    p[Parameter::AbdomenPhase.index()] = 2.0 * std::f64::consts::PI;
    let m = Modulated::new(&k, p);
    let d = m.abdomen_pitch(0.02).value
        - Modulated::new(&k, Params::zeros())
            .abdomen_pitch(0.02)
            .value;
    assert!(d.abs() < 1e-12);
    // The antisymmetric parameters act with opposite signs on the two wings.
    let mut p = Params::zeros();
    p[Parameter::MeanStrokeDifference.index()] = 0.1;
    let m = Modulated::new(&k, p);
    let base = Modulated::new(&k, Params::zeros());
    let r = m.wing_angles(danaus_lie::WingSide::Right, 0.03)[0].phi
        - base.wing_angles(danaus_lie::WingSide::Right, 0.03)[0].phi;
    let l = m.wing_angles(danaus_lie::WingSide::Left, 0.03)[0].phi
        - base.wing_angles(danaus_lie::WingSide::Left, 0.03)[0].phi;
    assert!((r - 0.05).abs() < 1e-14 && (l + 0.05).abs() < 1e-14);
    assert_eq!(NP, Parameter::ALL.len());
}
