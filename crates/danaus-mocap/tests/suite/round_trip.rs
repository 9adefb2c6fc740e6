//! Round trips: known kinematics -> synthetic markers -> pipeline -> the same stroke plane,
//! angles and Fourier coefficients.

use danaus_kinematics::{AngleLaw, FlightKinematics, KinematicsSpec, WingKinematics};
use danaus_lie::WingSide;
use danaus_mocap::kinematics_fit::{FitOrders, fit_kinematics};
use danaus_mocap::pipeline::{PipelineOptions, process_trial};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{MarkerSet, parse_vicon_csv, write_vicon_csv};

fn fourier(a0: f64, an: &[f64], bn: &[f64], harmonic: u32) -> AngleLaw {
    AngleLaw::Fourier {
        a0_deg: a0,
        an_deg: an.to_vec(),
        bn_deg: bn.to_vec(),
        harmonic,
        fitted_frequency_hz: None,
    }
}

/// Kinematics whose least-squares stroke plane is exactly the true one when sampled at
/// 20 samples per wingbeat over whole wingbeats: phi has odd harmonics only (it changes
/// sign over half a wingbeat) and psi runs at 2 f (it repeats every half wingbeat), so
/// the cross terms sum_t sin(phi) sin(2 psi) cancel in pairs half a wingbeat apart.
fn exact_kinematics() -> FlightKinematics {
    let spec = KinematicsSpec {
        frequency_hz: 10.0,
        stroke_plane_angle_deg: 25.4292,
        abdomen_mode: Default::default(),
        description: None,
        right_wing: WingKinematics {
            phi: fourier(0.0, &[58.0, 0.0, 0.4], &[-6.5, 0.0, -2.0], 1),
            theta: fourier(
                -6.0,
                &[24.0, -4.5, 8.0, -0.6, -0.6],
                &[30.6, 4.6, -3.8, 2.0, -1.7],
                1,
            ),
            psi: fourier(-2.0, &[-2.06], &[-2.6], 2),
        },
        left_wing: None,
        thorax_pitch: fourier(18.6, &[1.2], &[8.2], 1),
        abdomen_pitch: fourier(17.3, &[-13.2], &[-3.9], 1),
    };
    FlightKinematics::new(spec).unwrap()
}

fn exact_spec() -> SyntheticSpec {
    SyntheticSpec {
        kinematics: exact_kinematics(),
        n_frames: 100,
        ..SyntheticSpec::monarch()
    }
}

fn orders_phi3() -> FitOrders {
    FitOrders {
        phi: 3,
        ..FitOrders::default()
    }
}

#[test]
fn noise_free_round_trip_recovers_plane_angles_and_coefficients() {
    let spec = exact_spec();
    let trial = generate_trial(&spec).unwrap();
    let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    let k = &spec.kinematics;
    let tol = 1e-9;
    assert!(
        (out.stroke_plane.beta - k.stroke_plane_angle()).abs() < tol,
        "beta {}",
        out.stroke_plane.beta
    );
    assert!(
        (out.stroke_plane.yaw_offset - spec.yaw_offset).abs() < tol,
        "yaw {}",
        out.stroke_plane.yaw_offset
    );
    assert!(out.stroke_plane.corrected_normal().y.abs() < tol);
    for f in &out.frames {
        let [truth, _, _] = k.wing_angles(WingSide::Right, f.time);
        for (got, side) in [(f.right, "right"), (f.left, "left"), (f.mean, "mean")] {
            let e = (got.to_vector() - truth.to_vector()).amax();
            assert!(e < tol, "frame {} {side}: error {e:e}", f.frame);
        }
        let tb = k.thorax(f.time).attitude;
        assert!((f.r - tb).amax() < tol);
        assert!((f.theta_b - danaus_mocap::geometry::pitch_of(&tb)).abs() < tol);
        assert!((f.q_a - k.abdomen(f.time).attitude).amax() < tol);
        assert!((f.q_r - k.right_wing(f.time).attitude).amax() < tol);
        assert!((f.q_l - k.left_wing(f.time).attitude).amax() < tol);
    }
    // Thorax path: x(0) = 0 and the analytic velocity 1 m/s forward, 0.3 m/s up plus the bob.
    assert!(out.frames[0].x.norm() < 1e-12);

    let fit = fit_kinematics(&out, &orders_phi3()).unwrap();
    assert!((fit.frequency - 10.0).abs() < 1e-9, "f = {}", fit.frequency);
    let spec_k = k.spec();
    let want = [
        &spec_k.right_wing.phi,
        &spec_k.right_wing.theta,
        &spec_k.right_wing.psi,
        &spec_k.thorax_pitch,
        &spec_k.abdomen_pitch,
    ];
    for (got, want) in fit.fits().iter().zip(want) {
        let AngleLaw::Fourier {
            a0_deg,
            an_deg,
            bn_deg,
            ..
        } = want
        else {
            unreachable!()
        };
        assert!(
            (got.series.a0 - a0_deg).abs() < 1e-7,
            "{} a0 {} vs {a0_deg}",
            got.name,
            got.series.a0
        );
        for (g, w) in got
            .series
            .an
            .iter()
            .zip(an_deg)
            .chain(got.series.bn.iter().zip(bn_deg))
        {
            assert!((g - w).abs() < 1e-7, "{}: {g} vs {w}", got.name);
        }
        assert!(got.r_squared > 1.0 - 1e-12);
    }
    // The TOML loads back in danaus-kinematics and evaluates to the same angles.
    let toml = fit.to_toml_string().unwrap();
    let back = FlightKinematics::from_toml_str(&toml).unwrap();
    for f in out.frames.iter().step_by(7) {
        let a = back.wing_angles(WingSide::Right, f.time)[0].to_vector();
        let b = k.wing_angles(WingSide::Right, f.time)[0].to_vector();
        assert!((a - b).amax() < 1e-9);
        assert!((back.thorax(f.time).attitude - k.thorax(f.time).attitude).amax() < 1e-9);
    }
}

#[test]
fn round_trip_through_the_csv_writer_and_reader() {
    let spec = exact_spec();
    let trial = generate_trial(&spec).unwrap();
    let text = write_vicon_csv(&trial);
    let back = parse_vicon_csv(&text, "written.csv").unwrap();
    assert_eq!(back.markers, trial.markers);
    assert_eq!(back.first_frame, trial.first_frame);
    for (a, b) in back
        .positions
        .iter()
        .flatten()
        .zip(trial.positions.iter().flatten())
    {
        // 6 decimals of a millimetre.
        assert!((a.unwrap() - b.unwrap()).amax() < 1e-9);
    }
    let out = process_trial(&back, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    assert!((out.stroke_plane.beta - spec.kinematics.stroke_plane_angle()).abs() < 1e-6);
}

/// With marker noise of standard deviation sigma = 0.1 mm, the error budget is dominated
/// by the thorax axis: `T1 - T2` (2h = 7.3 mm apart) has a direction error of standard
/// deviation `sqrt(2) sigma / 2h = 0.019 rad` per frame, which enters every relative
/// attitude `Q = R^T W`; the wing axes (markers 21-49 mm from the root) add about
/// `sigma / 20 mm = 0.005 rad`. So each per-frame angle carries `s ~ 0.02 rad` of noise.
/// A least-squares Fourier coefficient over N = 100 samples then has standard deviation
/// `s sqrt(2 / N) = 0.0028 rad` (A0: `s / sqrt(N) = 0.002 rad`); the frequency
/// (Cramer-Rao for a sinusoid of amplitude A ~ 1 rad over T = 0.5 s) `sqrt(12) s /
/// (2 pi A T sqrt(N)) = 0.0022 Hz`; the stroke-plane normal, fitted to 200 directions whose
/// errors are ~s, `s / sqrt(100) = 0.002 rad`. The test allows 5 standard deviations.
#[test]
fn noisy_round_trip_stays_within_derived_tolerances() {
    let sigma = 1e-4;
    let spec = SyntheticSpec {
        noise: sigma,
        ..exact_spec()
    };
    let h = spec.placement.thorax_half_spacing;
    let s = (2.0f64.sqrt() * sigma / (2.0 * h)).hypot(sigma / 0.02);
    let n = spec.n_frames as f64;
    let trial = generate_trial(&spec).unwrap();
    let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    let k = &spec.kinematics;
    let plane_tol = 5.0 * s / n.sqrt();
    assert!((out.stroke_plane.beta - k.stroke_plane_angle()).abs() < plane_tol);
    assert!((out.stroke_plane.yaw_offset - spec.yaw_offset).abs() < plane_tol);
    let mut worst: f64 = 0.0;
    for f in &out.frames {
        let [truth, _, _] = k.wing_angles(WingSide::Right, f.time);
        worst = worst.max((f.mean.to_vector() - truth.to_vector()).amax());
    }
    // Per-frame: 5 s bounds the largest of ~300 samples of a Gaussian of deviation s.
    assert!(
        worst < 5.0 * s,
        "worst per-frame angle error {worst} > {}",
        5.0 * s
    );
    assert!(worst > 0.0);

    let fit = fit_kinematics(&out, &orders_phi3()).unwrap();
    let f_tol = 5.0 * 12f64.sqrt() * s / (2.0 * std::f64::consts::PI * 1.0 * 0.5 * n.sqrt());
    assert!(
        (fit.frequency - 10.0).abs() < f_tol,
        "f {} tol {f_tol}",
        fit.frequency
    );
    let coef_tol = (5.0 * s * (2.0 / n).sqrt()).to_degrees();
    let spec_k = k.spec();
    for (got, want) in [
        (&fit.phi, &spec_k.right_wing.phi),
        (&fit.theta, &spec_k.right_wing.theta),
    ] {
        let AngleLaw::Fourier {
            a0_deg,
            an_deg,
            bn_deg,
            ..
        } = want
        else {
            unreachable!()
        };
        assert!((got.series.a0 - a0_deg).abs() < coef_tol);
        for (g, w) in got
            .series
            .an
            .iter()
            .zip(an_deg)
            .chain(got.series.bn.iter().zip(bn_deg))
        {
            // The frequency error adds w * 2 pi q T df to each harmonic; it is below tol/3.
            assert!(
                (g - w).abs() < coef_tol,
                "{}: {g} vs {w} (tol {coef_tol})",
                got.name
            );
        }
    }
}

#[test]
fn short_gaps_are_filled_and_long_gaps_of_required_markers_are_errors() {
    use danaus_mocap::MocapError;
    use danaus_mocap::synthetic::SyntheticGap;
    let mut spec = exact_spec();
    spec.gaps = vec![
        SyntheticGap {
            marker: "RW2".into(),
            start: 30,
            len: 3,
        },
        SyntheticGap {
            marker: "LHW1".into(),
            start: 10,
            len: 40,
        },
    ];
    let trial = generate_trial(&spec).unwrap();
    let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    let gaps = &out.gaps.gaps;
    assert_eq!(gaps.len(), 2);
    assert!(
        gaps.iter()
            .any(|g| g.marker == "RW2" && g.filled && g.first_frame == 78 && g.last_frame == 80)
    );
    assert!(
        gaps.iter()
            .any(|g| g.marker == "LHW1" && !g.filled && g.len() == 40)
    );
    // The filled wing marker is close to the truth: angles within 0.02 rad at the gap.
    let k = &spec.kinematics;
    for f in &out.frames[29..34] {
        let truth = k.wing_angles(WingSide::Right, f.time)[0].to_vector();
        assert!((f.right.to_vector() - truth).amax() < 0.02);
    }
    spec.gaps = vec![SyntheticGap {
        marker: "T1".into(),
        start: 20,
        len: 30,
    }];
    let trial = generate_trial(&spec).unwrap();
    match process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()) {
        Err(MocapError::UnfilledGap {
            marker,
            first_frame,
            last_frame,
        }) => {
            assert_eq!((marker.as_str(), first_frame, last_frame), ("T1", 68, 97));
        }
        other => panic!("expected UnfilledGap, got {other:?}"),
    }
}

#[test]
fn z_down_labs_and_hindwing_planes_give_the_same_kinematics() {
    use danaus_mocap::geometry::LabVertical;
    let spec = exact_spec();
    let trial = generate_trial(&spec).unwrap();
    let reference =
        process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    // The same markers in a z-down lab (a half turn about x).
    let mut flipped = trial.clone();
    for p in flipped.positions.iter_mut().flatten().flatten() {
        p.y = -p.y;
        p.z = -p.z;
    }
    let options = PipelineOptions {
        vertical: LabVertical::ZDown,
        ..PipelineOptions::default()
    };
    let out = process_trial(&flipped, &MarkerSet::monarch(), &options).unwrap();
    // Hindwing markers lie in the wing plane of the generator: using them changes nothing.
    let with_hind = MarkerSet {
        hindwings_in_wing_plane: true,
        ..MarkerSet::monarch()
    };
    let hind = process_trial(&trial, &with_hind, &PipelineOptions::default()).unwrap();
    for other in [&out, &hind] {
        assert!((other.stroke_plane.beta - reference.stroke_plane.beta).abs() < 1e-10);
        for (a, b) in other.frames.iter().zip(&reference.frames) {
            assert!((a.mean.to_vector() - b.mean.to_vector()).amax() < 1e-10);
            assert!((a.x - b.x).amax() < 1e-12);
        }
    }
    // Wrong vertical: the thorax now flies upside down and the angles differ.
    let wrong = process_trial(&flipped, &MarkerSet::monarch(), &PipelineOptions::default());
    if let Ok(w) = wrong {
        let d = (w.frames[10].mean.to_vector() - reference.frames[10].mean.to_vector()).amax();
        assert!(d > 1e-3);
    }
}

const CASES: u32 = 24;

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(CASES))]

    /// Any stroke plane, yaw offset, heading and wing motion within the model's range
    /// comes back exactly (two wingbeats of 20 samples, the exact-plane kinematics).
    #[test]
    fn random_kinematics_round_trip_exactly(
        beta in -40.0f64..40.0,
        yaw in -15.0f64..15.0,
        heading in -3.1f64..3.1,
        phi1 in 20.0f64..70.0,
        phi3 in -5.0f64..5.0,
        th in proptest::array::uniform4(-30.0f64..30.0),
        psi in proptest::array::uniform3(-5.0f64..5.0),
        pitch in proptest::array::uniform3(-20.0f64..40.0),
    ) {
        let spec = KinematicsSpec {
            frequency_hz: 10.0,
            stroke_plane_angle_deg: beta,
            abdomen_mode: Default::default(),
            description: None,
            right_wing: WingKinematics {
                phi: fourier(0.0, &[phi1, 0.0, phi3], &[phi3, 0.0, -phi3], 1),
                theta: fourier(th[0], &[th[1], th[2]], &[th[3], 0.5], 1),
                psi: fourier(psi[0], &[psi[1]], &[psi[2]], 2),
            },
            left_wing: None,
            // |theta_B + theta_A| stays below 62 deg: the no-roll frames need a non-vertical axis.
            thorax_pitch: fourier(pitch[0] / 2.0, &[pitch[1] / 4.0], &[pitch[2] / 4.0], 1),
            abdomen_pitch: fourier(pitch[1] / 2.0, &[pitch[2] / 4.0], &[5.0], 1),
        };
        let k = FlightKinematics::new(spec).unwrap();
        let synth = SyntheticSpec {
            kinematics: k.clone(),
            n_frames: 40,
            yaw_offset: yaw.to_radians(),
            lab_heading: heading,
            ..SyntheticSpec::monarch()
        };
        let trial = generate_trial(&synth).unwrap();
        let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
        proptest::prop_assert!((out.stroke_plane.beta - k.stroke_plane_angle()).abs() < 1e-9);
        proptest::prop_assert!((out.stroke_plane.yaw_offset - synth.yaw_offset).abs() < 1e-9);
        for f in &out.frames {
            let truth = k.wing_angles(WingSide::Right, f.time)[0].to_vector();
            proptest::prop_assert!((f.right.to_vector() - truth).amax() < 1e-9);
            proptest::prop_assert!((f.left.to_vector() - truth).amax() < 1e-9);
            proptest::prop_assert!((f.q_a - k.abdomen(f.time).attitude).amax() < 1e-9);
        }
    }
}
