//! Attitudes and their rates: Omega against finite differences of Q(t), mirror symmetry,
//! the abdomen modes and the modifiers on whole flights.

use danaus_kinematics::{
    AbdomenMode, Angle, AngleLaw, AttitudeMotion, FlightKinematics, Mat3, Vec3, WingSide,
};
use danaus_lie::so3::Axis;
use danaus_lie::{so3, wing};

type Motion<'a> = Box<dyn Fn(f64) -> AttitudeMotion + 'a>;

fn motions(k: &FlightKinematics) -> [(&'static str, Motion<'_>); 4] {
    [
        ("right wing", Box::new(|t| k.right_wing(t))),
        ("left wing", Box::new(|t| k.left_wing(t))),
        ("abdomen", Box::new(|t| k.abdomen(t))),
        ("thorax", Box::new(|t| k.thorax(t))),
    ]
}

/// Asymmetric kinematics with every law kind, so left != right.
fn asymmetric() -> FlightKinematics {
    let k = FlightKinematics::monarch_paper();
    k.with_law(
        Angle::LeftPhi,
        AngleLaw::BermanWangFlapping {
            amplitude_deg: 55.0,
            shape_k: 0.8,
            phase_deg: 20.0,
            offset_deg: 4.0,
        },
    )
    .unwrap()
    .with_law(
        Angle::LeftTheta,
        AngleLaw::BermanWangPitch {
            amplitude_deg: 35.0,
            shape_c: 2.5,
            phase_deg: 95.0,
            offset_deg: -3.0,
        },
    )
    .unwrap()
    .with_law(
        Angle::LeftPsi,
        AngleLaw::BermanWangDeviation {
            amplitude_deg: 8.0,
            harmonic: 2,
            phase_deg: 15.0,
            offset_deg: 0.0,
        },
    )
    .unwrap()
}

#[test]
fn omega_is_vee_of_q_transpose_q_dot_and_its_derivative_matches() {
    for k in [FlightKinematics::monarch_paper(), asymmetric()] {
        let period = k.period();
        let h = 1e-6 * period;
        for (name, m) in motions(&k) {
            let (mut w_scale, mut a_scale) = (1e-12_f64, 1e-12_f64);
            for i in 0..60 {
                let s = m((i as f64 + 0.3) / 60.0 * period);
                w_scale = w_scale.max(s.angular_velocity.norm());
                a_scale = a_scale.max(s.angular_acceleration.norm());
            }
            for i in 0..60 {
                let t = (i as f64 + 0.3) / 60.0 * period;
                let (p, c, n) = (m(t + h), m(t), m(t - h));
                so3::check_rotation(&c.attitude, 1e-12).unwrap();
                let q_dot = (p.attitude - n.attitude) / (2.0 * h);
                let omega_fd = so3::vee(&(c.attitude.transpose() * q_dot));
                assert!(
                    (omega_fd - c.angular_velocity).norm() <= 1e-6 * w_scale,
                    "{name} at t = {t}: {omega_fd} vs {}",
                    c.angular_velocity
                );
                let acc_fd = (p.angular_velocity - n.angular_velocity) / (2.0 * h);
                assert!(
                    (acc_fd - c.angular_acceleration).norm() <= 1e-6 * a_scale,
                    "{name} at t = {t}: {acc_fd} vs {}",
                    c.angular_acceleration
                );
            }
        }
    }
}

#[test]
fn symmetric_wings_are_mirror_images() {
    let k = FlightKinematics::monarch_paper();
    assert!(k.is_symmetric());
    let flip = Vec3::new(-1.0, 1.0, -1.0);
    for i in 0..40 {
        let t = i as f64 * 0.0031;
        let (r, l) = (k.right_wing(t), k.left_wing(t));
        assert!((l.attitude - wing::mirror(&r.attitude)).norm() < 1e-14);
        // Q_L = S Q_R S with S = diag(1,-1,1), det S = -1: Omega_L = -S Omega_R.
        assert!((l.angular_velocity - r.angular_velocity.component_mul(&flip)).norm() < 1e-11);
        assert!(
            (l.angular_acceleration - r.angular_acceleration.component_mul(&flip)).norm() < 1e-8
        );
        // The right tip is along r_y = Q_R e2; l_y points toward the right wing, so the
        // left tip is along -Q_L e2. The tips mirror in the b_x-b_z plane.
        let (tip_r, tip_l) = (r.attitude * Vec3::y(), -(l.attitude * Vec3::y()));
        assert!((tip_r[0] - tip_l[0]).abs() < 1e-14 && (tip_r[1] + tip_l[1]).abs() < 1e-14);
        assert!((tip_r[2] - tip_l[2]).abs() < 1e-14 && tip_r[1] > 0.0);
    }
    // Modifying one wing breaks the symmetry and leaves the other wing alone.
    let a = k.scale_amplitude(Angle::LeftPhi, 0.5).unwrap();
    assert!(!a.is_symmetric());
    assert_eq!(a.right_wing(0.01), k.right_wing(0.01));
    assert_ne!(a.left_wing(0.01), k.left_wing(0.01));
    // Modifying both keeps the symmetry.
    let b = k.scale_amplitude(Angle::Phi, 0.5).unwrap();
    assert!(b.is_symmetric());
    assert!(
        (b.left_wing(0.02).attitude - wing::mirror(&b.right_wing(0.02).attitude)).norm() < 1e-14
    );
}

#[test]
fn wing_attitude_is_the_euler_composition_of_eq_3() {
    let k = asymmetric();
    let beta = k.stroke_plane_angle();
    for side in [WingSide::Right, WingSide::Left] {
        let t = 0.017;
        let [a, _, _] = k.wing_angles(side, t);
        let s = if side == WingSide::Right { 1.0 } else { -1.0 };
        let q: Mat3 = so3::exp(&(Vec3::y() * beta))
            * so3::exp(&(Vec3::x() * s * a.phi))
            * so3::exp(&(Vec3::z() * -s * a.psi))
            * so3::exp(&(Vec3::y() * a.theta));
        let m = if side == WingSide::Right {
            k.right_wing(t)
        } else {
            k.left_wing(t)
        };
        assert!((m.attitude - q).norm() < 1e-14);
    }
}

#[test]
fn monarch_paper_kinematics_use_one_frequency() {
    let k = FlightKinematics::monarch_paper();
    assert!((k.frequency() - 10.2247).abs() < 1e-12);
    assert!((k.stroke_plane_angle() - 25.4292f64.to_radians()).abs() < 1e-15);
    let t_period = 1.0 / 10.2247;
    // Deviation at 2f: half-period periodic; the others only full-period.
    for t in [0.0, 0.011, 0.047] {
        let (a, b) = (
            k.angle(Angle::Psi, t),
            k.angle(Angle::Psi, t + 0.5 * t_period),
        );
        assert!((a.value - b.value).abs() < 1e-14);
        for angle in [
            Angle::Phi,
            Angle::Theta,
            Angle::ThoraxPitch,
            Angle::AbdomenPitch,
        ] {
            let (a, b) = (k.angle(angle, t), k.angle(angle, t + t_period));
            assert!((a.value - b.value).abs() < 1e-13, "{angle:?}");
        }
    }
    // Degrees in the file, radians out: phi(0) = A0 + sum AN.
    let phi0: f64 = -0.83724
        + 59.7558745992612
        + -0.137466978762473
        + 0.137978226025185
        + 0.433746159939459
        + -0.074830919096204;
    assert!((k.angle(Angle::Phi, 0.0).value - phi0.to_radians()).abs() < 1e-14);
    // Thorax pitch: R = exp(theta_B e2^), nose-up positive: the nose b_x gets -z (NED up).
    let r = k.thorax(0.0).attitude;
    let theta_b = (18.6094f64 + 1.1952126587572).to_radians();
    assert!(((r * Vec3::x())[2] + theta_b.sin()).abs() < 1e-14);
}

#[test]
fn abdomen_modes() {
    let k = FlightKinematics::monarch_paper();
    assert_eq!(k.abdomen_mode(), AbdomenMode::Measured);
    let mean = k.mean(Angle::AbdomenPitch);
    assert!((mean - 17.3417f64.to_radians()).abs() < 1e-15);
    let fixed = k.with_abdomen(AbdomenMode::Fixed);
    let opposite = k.with_abdomen(AbdomenMode::Opposite);
    let mut swing = 0.0_f64;
    for i in 0..50 {
        let t = i as f64 * 0.002;
        let m = k.angle(Angle::AbdomenPitch, t);
        let f = fixed.abdomen(t);
        assert!((f.attitude - so3::exp_axis(Axis::Y, mean)).norm() < 1e-15);
        assert_eq!(f.angular_velocity, Vec3::zeros());
        assert_eq!(f.angular_acceleration, Vec3::zeros());
        let o = opposite.angle(Angle::AbdomenPitch, t);
        assert!((o.value - (2.0 * mean - m.value)).abs() < 1e-14);
        assert!((o.rate + m.rate).abs() < 1e-12);
        swing = swing.max((m.value - mean).abs());
        // The wings and thorax are untouched.
        assert_eq!(opposite.right_wing(t), k.right_wing(t));
        assert_eq!(fixed.thorax(t), k.thorax(t));
    }
    assert!(swing > 0.1, "the measured abdomen does oscillate");
    // Modes switch back: the measured law is kept.
    assert_eq!(opposite.with_abdomen(AbdomenMode::Measured), k);
    assert_eq!(
        fixed.mean(Angle::AbdomenPitch),
        opposite.mean(Angle::AbdomenPitch)
    );
}

#[test]
fn phase_shift_and_frequency_on_whole_flights() {
    let k = FlightKinematics::monarch_paper();
    let delta = 0.4;
    let dt = delta / (2.0 * std::f64::consts::PI * k.frequency());
    let s = k.shift_phase(Angle::Psi, delta).unwrap();
    for t in [0.0, 0.02, 0.05] {
        assert!((s.angle(Angle::Psi, t).value - k.angle(Angle::Psi, t + dt).value).abs() < 1e-14);
        assert_eq!(s.angle(Angle::Phi, t), k.angle(Angle::Phi, t));
    }
    let fast = k.with_frequency(2.0 * k.frequency()).unwrap();
    assert!(
        (fast.angle(Angle::Theta, 0.01).value - k.angle(Angle::Theta, 0.02).value).abs() < 1e-13
    );
    assert!(k.with_frequency(-1.0).is_err());
    assert!(k.scale_amplitude(Angle::Phi, f64::NAN).is_err());
    assert!(k.shift_phase(Angle::Phi, f64::INFINITY).is_err());
}

#[test]
fn names_parse_back() {
    for a in Angle::ALL {
        assert_eq!(a.name().parse::<Angle>().unwrap(), a);
        assert_eq!(a.to_string(), a.name());
    }
    assert!("wing.phi".parse::<Angle>().is_err());
    for (s, m) in [
        ("measured", AbdomenMode::Measured),
        ("fixed", AbdomenMode::Fixed),
        ("opposite", AbdomenMode::Opposite),
    ] {
        assert_eq!(s.parse::<AbdomenMode>().unwrap(), m);
    }
    assert!("still".parse::<AbdomenMode>().is_err());
}

#[test]
fn as_run_thorax_pitch_is_the_hand_tuned_fit() {
    // theta_B'(t) = 1.3 theta_B(t) - 0.3 A0 - 3 deg (A0 - 3 deg, AN and BN x 1.3), the
    // authors' simulation; every other angle exactly the fitted one.
    let fit = FlightKinematics::monarch_paper();
    let run = FlightKinematics::monarch_paper_as_run();
    assert_eq!(fit.frequency(), run.frequency());
    let a0 = 18.6094f64.to_radians();
    assert!((fit.mean(Angle::ThoraxPitch) - a0).abs() < 1e-15);
    assert!((run.mean(Angle::ThoraxPitch) - (a0 - 3f64.to_radians())).abs() < 1e-15);
    for i in 0..40 {
        let t = i as f64 * 0.0031;
        let (f, r) = (
            fit.angle(Angle::ThoraxPitch, t),
            run.angle(Angle::ThoraxPitch, t),
        );
        let want = 1.3 * f.value - 0.3 * a0 - 3f64.to_radians();
        assert!((r.value - want).abs() < 1e-14, "t={t}");
        assert!((r.rate - 1.3 * f.rate).abs() < 1e-12 * f.rate.abs().max(1.0));
        assert!(
            (r.acceleration - 1.3 * f.acceleration).abs() < 1e-10 * f.acceleration.abs().max(1.0)
        );
        for angle in Angle::ALL {
            if angle != Angle::ThoraxPitch {
                assert_eq!(fit.angle(angle, t), run.angle(angle, t), "{angle:?}");
            }
        }
    }
}
