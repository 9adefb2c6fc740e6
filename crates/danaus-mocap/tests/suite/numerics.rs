//! The numerical building blocks: Savitzky-Golay, the natural spline, Fourier fits,
//! geometry and the stroke-plane fit, each against closed forms.

use danaus_lie::{WingAngles, WingSide, so3};
use danaus_mocap::fourier::{
    FourierSeries, SeriesSpec, fit_common_frequency, fit_fixed_frequency, periodogram_peak,
};
use danaus_mocap::gaps::NaturalSpline;
use danaus_mocap::geometry::{
    ThoraxFrame, no_roll_frame, pitch_of, relative_pitch_of, wing_attitude,
};
use danaus_mocap::savitzky_golay::SavitzkyGolay;
use danaus_mocap::stroke_plane::{StrokePlane, fit_stroke_plane};
use danaus_mocap::{MocapError, Vec3};
use std::f64::consts::PI;

#[test]
fn savitzky_golay_is_exact_for_polynomials_up_to_its_order_at_the_ends_too() {
    let sg = SavitzkyGolay {
        window: 11,
        order: 4,
    };
    let dt = 0.005;
    let c = [0.3, -1.2, 4.0, -7.5, 11.0];
    let p = |t: f64, d: usize| -> f64 {
        (d..5)
            .map(|k| {
                c[k] * (k - d + 1..=k).map(|j| j as f64).product::<f64>() * t.powi((k - d) as i32)
            })
            .sum()
    };
    let t: Vec<f64> = (0..40).map(|i| i as f64 * dt).collect();
    let y: Vec<f64> = t.iter().map(|&x| p(x, 0)).collect();
    for d in 0..3 {
        let got = sg.apply(&y, dt, d).unwrap();
        for (i, g) in got.iter().enumerate() {
            let want = p(t[i], d);
            assert!(
                (g - want).abs() < 1e-7 * (1.0 + want.abs()),
                "deriv {d} sample {i}: {g} vs {want}"
            );
        }
    }
}

/// The interior gains of the default filter (window 11, degree 4) at the 10 Hz wingbeat
/// sampled at 200 Hz, measured on an exact sinusoid: velocity 0.986, acceleration 0.991
/// (documented in docs/equations/danaus-mocap.md); the test holds them within 2% and 1.5%.
#[test]
fn savitzky_golay_default_gain_at_the_wingbeat() {
    let sg = SavitzkyGolay::default();
    let dt = 1.0 / 200.0;
    let n = 201;
    let f = 10.0;
    let w = 2.0 * PI * f;
    let y: Vec<f64> = (0..n).map(|i| (w * i as f64 * dt + 0.7).cos()).collect();
    let acc = sg.apply(&y, dt, 2).unwrap();
    let vel = sg.apply(&y, dt, 1).unwrap();
    let mid = n / 2;
    let t = mid as f64 * dt;
    let gain_a = acc[mid] / (-w * w * (w * t + 0.7).cos());
    let gain_v = vel[mid] / (-w * (w * t + 0.7).sin());
    eprintln!("gain at 10 Hz: velocity {gain_v}, acceleration {gain_a}");
    assert!((gain_v - 1.0).abs() < 0.02);
    assert!((gain_a - 1.0).abs() < 0.015);
    assert!(
        SavitzkyGolay {
            window: 10,
            order: 3
        }
        .validate()
        .is_err()
    );
    assert!(
        SavitzkyGolay {
            window: 5,
            order: 5
        }
        .validate()
        .is_err()
    );
    assert!(sg.apply(&y[..5], dt, 1).is_err());
}

#[test]
fn natural_spline_interpolates_knots_reproduces_lines_and_fills_a_sine_gap() {
    let t: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let line: Vec<f64> = t.iter().map(|x| 2.0 - 0.5 * x).collect();
    let s = NaturalSpline::new(t.clone(), line);
    for x in [0.0, 3.3, 7.5, 18.9] {
        assert!((s.eval(x) - (2.0 - 0.5 * x)).abs() < 1e-12);
    }
    // A 10 Hz sine at 200 Hz with samples 40..=44 missing: the cubic-spline error on an
    // interval of length H is at most (5/384) H^4 max|y''''| (clamped-spline bound; the
    // natural ends are 40 samples away and their effect decays by ~0.27 per knot).
    let w = 2.0 * PI * 10.0 / 200.0;
    let known: Vec<f64> = (0..100)
        .filter(|k| !(40..45).contains(k))
        .map(|k| k as f64)
        .collect();
    let y: Vec<f64> = known.iter().map(|&k| (w * k).sin()).collect();
    let s = NaturalSpline::new(known, y);
    let h: f64 = 6.0;
    let bound = 5.0 / 384.0 * h.powi(4) * w.powi(4);
    for k in 40..45 {
        let e = (s.eval(k as f64) - (w * k as f64).sin()).abs();
        assert!(e < bound, "sample {k}: {e} > {bound}");
    }
}

#[test]
fn fourier_eval_derivatives_match_finite_differences() {
    let s = FourierSeries {
        frequency: 10.2,
        multiple: 2.0,
        a0: 0.3,
        an: vec![1.0, -0.4],
        bn: vec![0.2, 0.7],
    };
    let h = 1e-6;
    for t in [0.0, 0.013, 0.2] {
        for d in 0..3 {
            let fd = (s.eval(t + h, d) - s.eval(t - h, d)) / (2.0 * h);
            let an = s.eval(t, d + 1);
            assert!(
                (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                "d {d} t {t}: {fd} vs {an}"
            );
        }
    }
}

#[test]
fn fourier_fits_recover_frequency_and_coefficients_of_an_exact_series() {
    let truth = FourierSeries {
        frequency: 10.2247,
        multiple: 1.0,
        a0: -0.8,
        an: vec![59.8, -0.1, 0.14],
        bn: vec![-6.5, 6.4, -2.0],
    };
    let psi = FourierSeries {
        multiple: 2.0,
        a0: -2.0,
        an: vec![-2.1],
        bn: vec![-2.6],
        ..truth.clone()
    };
    let t: Vec<f64> = (0..99).map(|i| i as f64 / 200.0).collect();
    let y: Vec<f64> = t.iter().map(|&x| truth.eval(x, 0)).collect();
    let z: Vec<f64> = t.iter().map(|&x| psi.eval(x, 0)).collect();
    let f0 = periodogram_peak(&t, &y, 3.0, 50.0).unwrap();
    assert!((f0 - 10.2247).abs() < 0.3, "periodogram {f0}");
    let specs = [
        SeriesSpec {
            name: "phi",
            values: &y,
            order: 3,
            multiple: 1.0,
        },
        SeriesSpec {
            name: "psi",
            values: &z,
            order: 1,
            multiple: 2.0,
        },
    ];
    for start in [f0, 9.9, 10.6] {
        let (f, fits) = fit_common_frequency(&t, &specs, start).unwrap();
        assert!((f - 10.2247).abs() < 1e-9, "from {start}: {f}");
        for (fit, want) in fits.iter().zip([&truth, &psi]) {
            assert!((fit.series.a0 - want.a0).abs() < 1e-7);
            for (g, w) in fit
                .series
                .an
                .iter()
                .zip(&want.an)
                .chain(fit.series.bn.iter().zip(&want.bn))
            {
                assert!((g - w).abs() < 1e-7);
            }
            assert!(fit.r_squared > 1.0 - 1e-14 && fit.rms_residual < 1e-7);
        }
    }
    let few = SeriesSpec {
        name: "phi",
        values: &y[..5],
        order: 3,
        multiple: 1.0,
    };
    assert!(matches!(
        fit_fixed_frequency(&t[..5], &few, 10.0),
        Err(MocapError::Fit { .. })
    ));
}

#[test]
fn no_roll_frames_are_rotations_with_horizontal_second_axis() {
    for axis in [Vec3::new(1.0, 0.2, -0.4), Vec3::new(-0.3, 1.0, 0.5)] {
        let r = no_roll_frame(&axis, 0, "thorax").unwrap();
        assert!(so3::check_rotation(&r, 1e-12).is_ok());
        assert!(r[(2, 1)].abs() < 1e-15);
        assert!((r.column(0) - axis.normalize()).norm() < 1e-15);
    }
    let q = so3::exp_axis(danaus_lie::Axis::Z, 0.4) * so3::exp_axis(danaus_lie::Axis::Y, 0.3);
    assert!((pitch_of(&q) - 0.3).abs() < 1e-15);
    assert!((relative_pitch_of(&so3::exp_axis(danaus_lie::Axis::Y, -0.7)) + 0.7).abs() < 1e-15);
    assert!(matches!(
        no_roll_frame(&Vec3::z(), 5, "thorax"),
        Err(MocapError::DegenerateAxis { frame: 5, .. })
    ));
    assert!(matches!(
        no_roll_frame(&Vec3::zeros(), 6, "abdomen"),
        Err(MocapError::DegenerateAxis { frame: 6, .. })
    ));
}

/// The authors' frame is `[b_x, e2, b_x x e2]`: for an axis in the `e1`-`e3` plane (no yaw
/// relative to the flight line) it is the no-roll rotation exactly; a yawed axis leaves
/// `b_x . e2 = sin(yaw)` off the identity in `R^T R`.
#[test]
fn authors_frame_is_the_no_roll_frame_without_yaw_and_not_a_rotation_with_it() {
    let pitched = Vec3::new(0.9, 0.0, -0.4);
    let a = ThoraxFrame::Authors
        .body_frame(&pitched, 0, "thorax")
        .unwrap();
    let o = ThoraxFrame::Orthonormal
        .body_frame(&pitched, 0, "thorax")
        .unwrap();
    assert!((a - o).norm() < 1e-15);
    let yaw = 0.2_f64;
    let yawed = so3::exp_axis(danaus_lie::Axis::Z, yaw) * pitched;
    let a = ThoraxFrame::Authors
        .body_frame(&yawed, 0, "thorax")
        .unwrap();
    assert_eq!(a.column(1), Vec3::y());
    let b_x = yawed.normalize();
    assert!((a.column(2) - b_x.cross(&Vec3::y())).norm() < 1e-15);
    let gram = a.transpose() * a;
    assert!((gram[(0, 1)] - b_x.y).abs() < 1e-15);
    assert!(gram[(0, 1)].abs() > 0.1);
    assert!(matches!(
        ThoraxFrame::Authors.body_frame(&Vec3::y(), 7, "abdomen"),
        Err(MocapError::DegenerateAxis { frame: 7, .. })
    ));
    assert!(matches!(
        ThoraxFrame::Authors.body_frame(&Vec3::new(f64::INFINITY, 0.0, 0.0), 8, "thorax"),
        Err(MocapError::DegenerateAxis { frame: 8, .. })
    ));
    for kind in [ThoraxFrame::Orthonormal, ThoraxFrame::Authors] {
        assert_eq!(kind.name().parse::<ThoraxFrame>().unwrap(), kind);
    }
    assert!("Authors".parse::<ThoraxFrame>().is_err());
}

#[test]
fn wing_frames_invert_the_attitude_for_both_wings() {
    let markers = [
        Vec3::new(0.01, 0.02, 0.0),
        Vec3::new(0.0, 0.05, 0.0),
        Vec3::new(-0.014, 0.03, 0.0),
    ];
    let root = Vec3::new(0.1, -0.2, 0.05);
    let a = WingAngles::new(0.8, -0.5, 0.1);
    for side in [WingSide::Right, WingSide::Left] {
        let q =
            so3::exp_axis(danaus_lie::Axis::Z, 0.3) * danaus_lie::wing::attitude(side, 0.44, &a);
        let s = if side == WingSide::Right { 1.0 } else { -1.0 };
        let pts: Vec<Vec3> = markers
            .iter()
            .map(|m| root + q * Vec3::new(m.x, s * m.y, 0.0))
            .collect();
        let w = wing_attitude(ThoraxFrame::Orthonormal, side, &root, &pts, 0).unwrap();
        assert!((w - q).amax() < 1e-13, "{side:?}");
        // Reversing the marker order flips the normal: a different, still proper, frame.
        let rev: Vec<Vec3> = pts.iter().rev().copied().collect();
        let w2 = wing_attitude(ThoraxFrame::Orthonormal, side, &root, &rev, 0).unwrap();
        assert!((w2.column(2) + q.column(2)).norm() < 1e-12);
        assert!((w2.determinant() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn stroke_plane_fit_recovers_a_known_plane() {
    let (beta, yaw) = (0.44, -0.135);
    let want = StrokePlane::from_angles(beta, yaw);
    // Directions in the plane normal to s_x, i.e. exp(yaw e3) exp(beta e2) (0, cos a, sin a).
    let rot = so3::exp_axis(danaus_lie::Axis::Z, yaw) * so3::exp_axis(danaus_lie::Axis::Y, beta);
    let dirs: Vec<Vec3> = (0..50)
        .map(|i| rot * Vec3::new(0.0, (i as f64 * 0.3).cos(), (i as f64 * 0.3).sin()))
        .collect();
    let got = fit_stroke_plane(&dirs).unwrap();
    assert!((got.beta - beta).abs() < 1e-12 && (got.yaw_offset - yaw).abs() < 1e-12);
    assert!((got.normal - want.normal).norm() < 1e-12);
    assert!(got.corrected_normal().y.abs() < 1e-12);
    let line: Vec<Vec3> = (0..10).map(|_| Vec3::x()).collect();
    assert!(fit_stroke_plane(&line).is_err());
}

/// The authors' first-fit angle ignores the yaw: `tan(beta_1) = tan(beta) / cos(yaw)`
/// (the uncorrected normal's elevation is `beta`, its horizontal part shrinks by
/// `cos(yaw)`); without yaw it is `beta` itself.
#[test]
fn first_fit_beta_is_the_uncorrected_elevation() {
    for (beta, yaw) in [(25.4292_f64, -7.7740_f64), (10.0, 30.0), (-5.0, 12.0)] {
        let (b, y) = (beta.to_radians(), yaw.to_radians());
        let plane = StrokePlane::from_angles(b, y);
        let expected = (b.tan() / y.cos()).atan();
        assert!((plane.first_fit_beta() - expected).abs() < 1e-14);
        assert!((StrokePlane::from_angles(b, 0.0).first_fit_beta() - b).abs() < 1e-15);
    }
}
