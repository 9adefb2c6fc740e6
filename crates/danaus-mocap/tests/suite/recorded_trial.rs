//! The recorded Monarch flight (trial 196) against the paper and the authors' fits
//! (`docs/equations/danaus-mocap.md`). Needs the recorded trial
//! `<workspace>/../shared/data/vicon/monarch_trial_196.csv` (or `DANAUS_SHARED_DIR`);
//! without it these tests are ignored (see `build.rs`).

use std::path::PathBuf;

use danaus_mocap::fourier::{FourierSeries, SeriesSpec, fit_fixed_frequency};
use danaus_mocap::geometry::{LabVertical, ThoraxFrame};
use danaus_mocap::kinematics_fit::{FitOrders, fit_kinematics};
use danaus_mocap::pipeline::{PipelineOptions, ProcessedTrial, StrokePlaneChoice, process_trial};
use danaus_mocap::stroke_plane::{StrokePlane, fit_stroke_plane};
use danaus_mocap::{MarkerSet, Trial, Vec3, read_vicon_csv};

/// The recorded trial at the path `build.rs` found (`DANAUS_TRIAL_196`).
fn recorded() -> Trial {
    let path = PathBuf::from(env!("DANAUS_TRIAL_196"));
    read_vicon_csv(&path).unwrap_or_else(|e| panic!("the recorded trial: {e}"))
}

fn processed(trial: &Trial) -> ProcessedTrial {
    let options = PipelineOptions {
        total_mass: Some(1.485e-4 + 1.092e-4 + 2.0 * 2.51e-5),
        ..PipelineOptions::default()
    };
    process_trial(trial, &MarkerSet::monarch(), &options).expect("the recorded trial processes")
}

fn series(f: f64, a0: f64, an: &[f64], bn: &[f64]) -> FourierSeries {
    FourierSeries {
        frequency: f,
        multiple: 1.0,
        a0,
        an: an.to_vec(),
        bn: bn.to_vec(),
    }
}

fn rms_between(a: &FourierSeries, b: &FourierSeries, t: &[f64]) -> f64 {
    (t.iter()
        .map(|&x| (a.eval(x, 0) - b.eval(x, 0)).powi(2))
        .sum::<f64>()
        / t.len() as f64)
        .sqrt()
}

#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn recorded_trial_reads_as_documented() {
    let trial = recorded();
    assert_eq!(trial.n_frames(), 99);
    assert_eq!(trial.first_frame, 48);
    assert_eq!(trial.rate, 200.0);
    assert_eq!(trial.markers.len(), 12);
    assert_eq!(trial.gap_count(), 0);
    assert!(trial.warnings.is_empty(), "{:?}", trial.warnings);
    // First cell of the data: LW1 X = 568.051 mm.
    assert!((trial.marker("LW1").unwrap()[0].unwrap().x - 0.568051).abs() < 1e-12);
}

/// The paper prints the normal as [-0.8948, -0.1222, 0.4294] and says the plane is
/// "rotated by -7.77 deg ... the right wing tip is ahead of the left wing tip" and is
/// corrected by exp(+7.77 deg e3^). In F_B (y toward the right wing) the text's rotation
/// needs n_y > 0; the printed y component has the other sign (the mirror image of the
/// flight gives it, test `mirror_image_gives_the_printed_sign_pattern`), so the comparison
/// mirrors it. With the orthonormal frame no construction the paper's text allows comes within 0.2 deg
/// (docs/equations/danaus-mocap.md, `examples/stroke_plane_variants.rs`). The pipeline
/// reaches: the normal 0.705 deg from the paper's, yaw -7.070 deg (paper -7.77), beta
/// 25.731 deg (paper 25.42). The bounds are against the paper, not against our own output:
/// 1.0 / 1.0 / 0.5 deg, about 1.5x our differences, well inside the ~1 deg by which the
/// plane moves with the choice of frame window (`no_frame_window_reaches_the_papers_yaw`).
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn stroke_plane_matches_the_paper() {
    let trial = recorded();
    let out = processed(&trial);
    let sp = out.stroke_plane;
    let paper = Vec3::new(-0.8948, 0.1222, 0.4294).normalize();
    let angle = sp.normal.dot(&paper).clamp(-1.0, 1.0).acos().to_degrees();
    let (yaw, beta) = (sp.yaw_offset.to_degrees(), sp.beta.to_degrees());
    eprintln!(
        "normal {:?}, {angle:.4} deg from the paper's (y mirrored); yaw {yaw:.4} deg; beta {beta:.4} deg",
        sp.normal.as_slice(),
    );
    assert!(sp.normal.x < 0.0 && sp.normal.y > 0.0 && sp.normal.z > 0.0);
    assert!(angle < 1.0, "normal {angle} deg from the paper's");
    assert!((yaw - -7.77).abs() < 1.0, "yaw offset {yaw} deg");
    assert!((beta - 25.42).abs() < 0.5, "beta {beta} deg");
    // The corrected normal lies in the b_x-b_z plane and beta is its angle there.
    let c = sp.corrected_normal();
    assert!(c.y.abs() < 1e-12);
    assert!(((c.z).atan2(-c.x) - sp.beta).abs() < 1e-12);
    // The yaw correction is what makes the wings symmetric: it equalises the mean
    // deviation of the two wings (9.3 deg apart without it, at the same beta).
    let asym = |p: &ProcessedTrial| {
        (p.frames
            .iter()
            .map(|f| f.right.psi - f.left.psi)
            .sum::<f64>()
            / p.frames.len() as f64)
            .abs()
    };
    let uncorrected = process_trial(
        &trial,
        &MarkerSet::monarch(),
        &PipelineOptions {
            stroke_plane: StrokePlaneChoice::Given(StrokePlane::from_angles(sp.beta, 0.0)),
            ..PipelineOptions::default()
        },
    )
    .unwrap();
    eprintln!(
        "mean psi_R - psi_L: {:.3} deg corrected, {:.3} deg uncorrected",
        asym(&out).to_degrees(),
        asym(&uncorrected).to_degrees()
    );
    assert!(asym(&out).to_degrees() < 0.1);
    assert!(asym(&uncorrected).to_degrees() > 5.0);
}

#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn frequency_and_coefficients_match_the_authors() {
    let trial = recorded();
    let out = processed(&trial);
    let fit = fit_kinematics(&out, &FitOrders::default()).unwrap();
    let t = out.times();
    eprintln!("{}", danaus_mocap::summary_table(&out, Some(&fit)));
    assert!((fit.frequency - 10.2).abs() < 0.1);
    assert!(
        (fit.frequency - 10.2247).abs() < 0.01,
        "f = {}",
        fit.frequency
    );
    // Every series' own frequency against the authors' table.
    for (got, want) in fit
        .own_frequency
        .iter()
        .zip([10.2247, 10.1838, 20.2767, 10.2213, 10.1756])
    {
        assert!((got - want).abs() < 0.01, "own frequency {got} vs {want}");
    }
    // The authors' phi at f = 10.2247 Hz; compare curves over the trial and coefficients.
    let authors_phi = series(
        10.2247,
        -0.83724,
        &[
            59.7558745992612,
            -0.137466978762473,
            0.137978226025185,
            0.433746159939459,
            -0.074830919096204,
        ],
        &[
            -6.55441083419535,
            6.435543953825,
            -2.05072909120033,
            0.221239708063663,
            0.0575790280561444,
        ],
    );
    let d_phi = rms_between(&fit.phi.series, &authors_phi, &t);
    eprintln!("phi curve difference {d_phi:.3} deg rms");
    assert!(d_phi < 0.5);
    for (g, w) in fit
        .phi
        .series
        .an
        .iter()
        .zip(&authors_phi.an)
        .chain(fit.phi.series.bn.iter().zip(&authors_phi.bn))
    {
        assert!((g - w).abs() < 0.6, "phi coefficient {g} vs {w}");
    }
    // The authors fitted theta at its own frequency 10.1838 Hz: refit ours there.
    let authors_theta = series(
        10.1838,
        -5.9583,
        &[
            24.0863053541935,
            -4.46860932682531,
            8.04218451917262,
            -0.601926108817941,
            -0.642171907559121,
        ],
        &[
            30.5848624271628,
            4.64142325712464,
            -3.83504323967398,
            2.01570854870463,
            -1.70930433046515,
        ],
    );
    let theta: Vec<f64> = out.series(|f| f.mean.theta.to_degrees());
    let spec = SeriesSpec {
        name: "theta",
        values: &theta,
        order: 5,
        multiple: 1.0,
    };
    let ours = fit_fixed_frequency(&t, &spec, 10.1838).unwrap();
    let d_theta = rms_between(&ours.series, &authors_theta, &t);
    eprintln!("theta curve difference at 10.1838 Hz {d_theta:.3} deg rms");
    assert!(d_theta < 0.2);
    assert!((ours.series.a0 - authors_theta.a0).abs() < 0.1);
    for (g, w) in ours
        .series
        .an
        .iter()
        .zip(&authors_theta.an)
        .chain(ours.series.bn.iter().zip(&authors_theta.bn))
    {
        assert!((g - w).abs() < 0.1, "theta coefficient {g} vs {w}");
    }
    // Deviation, thorax and abdomen pitch refitted at the authors' own frequencies.
    // (name, samples, authors' f, A0, AN, BN, tolerance), degrees.
    type Case = (&'static str, Vec<f64>, f64, f64, f64, f64, f64);
    let cases: [Case; 3] = [
        (
            "psi",
            out.series(|f| f.mean.psi.to_degrees()),
            20.2767,
            -1.9753,
            -2.063160749463,
            -2.60158935092774,
            0.1,
        ),
        (
            "theta_B",
            out.series(|f| f.theta_b.to_degrees()),
            10.2213,
            18.6094,
            1.1952126587572,
            8.21314837914776,
            0.2,
        ),
        (
            "theta_A",
            out.series(|f| f.theta_a.to_degrees()),
            10.1756,
            17.3417,
            -13.2134053462198,
            -3.91351009294982,
            0.6,
        ),
    ];
    for (name, values, f, a0, an, bn, tol) in cases {
        let spec = SeriesSpec {
            name,
            values: &values,
            order: 1,
            multiple: 1.0,
        };
        let s = fit_fixed_frequency(&t, &spec, f).unwrap().series;
        eprintln!(
            "{name} at {f} Hz: {:.4} {:.4} {:.4} (authors {a0} {an:.4} {bn:.4})",
            s.a0, s.an[0], s.bn[0]
        );
        assert!(
            (s.a0 - a0).abs() < tol && (s.an[0] - an).abs() < tol && (s.bn[0] - bn).abs() < tol,
            "{name}"
        );
    }
    // The fit is a loadable kinematics file.
    let k =
        danaus_kinematics::FlightKinematics::from_toml_str(&fit.to_toml_string().unwrap()).unwrap();
    assert!((k.frequency() - fit.frequency).abs() < 1e-12);
}

#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn measured_force_balances_weight_on_average() {
    let trial = recorded();
    let out = processed(&trial);
    let m = 1.485e-4 + 1.092e-4 + 2.0 * 2.51e-5;
    // Over whole wingbeats the mean acceleration is small next to g, so the mean measured
    // force is close to the weight, pointing up (-e3).
    let n = out.frames.len() as f64;
    let mean: Vec3 = out.frames.iter().map(|f| f.force.unwrap()).sum::<Vec3>() / n;
    eprintln!(
        "mean measured force {:?} N, weight {} N",
        mean.as_slice(),
        m * 9.81
    );
    assert!(mean.z < 0.0);
    assert!((mean.z + m * 9.81).abs() < 0.3 * m * 9.81);
    // Mean velocity is the displacement over the duration (SG derivative of a path).
    let v_mean: Vec3 = out.frames.iter().map(|f| f.velocity).sum::<Vec3>() / n;
    let disp = (out.frames.last().unwrap().x - out.frames[0].x) / out.frames.last().unwrap().time;
    assert!(
        (v_mean - disp).norm() < 0.05 * disp.norm(),
        "{v_mean:?} vs {disp:?}"
    );
}

/// Why no choice of frames rescues the paper's yaw: the default construction fitted over
/// every contiguous window of at least three wingbeats (59 frames at the authors' 10.2247
/// Hz) gives yaw offsets between -7.28 and -5.55 deg, never the paper's -7.77, while its
/// beta spans 24.34 to 26.93 deg, which contains the paper's 25.42 (so beta alone is within
/// the frame-to-frame variation, the yaw is not).
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn no_frame_window_reaches_the_papers_yaw() {
    let trial = recorded();
    let out = processed(&trial);
    let dirs: Vec<[Vec3; 2]> = out
        .frames
        .iter()
        .map(|f| {
            [
                f.q_r_measured.column(1).into_owned(),
                f.q_l_measured.column(1).into_owned(),
            ]
        })
        .collect();
    let min_len = (3.0 * out.rate / 10.2247_f64).ceil() as usize;
    assert_eq!(min_len, 59);
    let n = dirs.len();
    let (mut yaw_lo, mut yaw_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut beta_lo, mut beta_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut windows = 0;
    for a in 0..n {
        for b in a + min_len..=n {
            let sp = fit_stroke_plane(dirs[a..b].iter().flatten()).unwrap();
            yaw_lo = yaw_lo.min(sp.yaw_offset.to_degrees());
            yaw_hi = yaw_hi.max(sp.yaw_offset.to_degrees());
            beta_lo = beta_lo.min(sp.beta.to_degrees());
            beta_hi = beta_hi.max(sp.beta.to_degrees());
            windows += 1;
        }
    }
    eprintln!(
        "{windows} windows: yaw {yaw_lo:.3} .. {yaw_hi:.3} deg, beta {beta_lo:.3} .. {beta_hi:.3} deg"
    );
    assert_eq!(windows, 41 * 42 / 2);
    // The whole record is one of the windows.
    let whole = out.stroke_plane.yaw_offset.to_degrees();
    assert!(yaw_lo <= whole && whole <= yaw_hi);
    // The paper's yaw lies 0.4 deg or more beyond every window's; its beta inside.
    assert!(yaw_lo > -7.77 + 0.4, "lowest window yaw {yaw_lo} deg");
    assert!(beta_lo < 25.42 - 0.5 && 25.42 + 0.5 < beta_hi);
}

/// The printed normal's sign pattern `[-, -, +]` is what the mirror image of the flight
/// gives: negating only the lab `z` (a left-handed "NED") and processing as if `z` were
/// already down mirrors `F_B` in `y`, so the normal's `y` component and the yaw offset
/// change sign while `n_x`, `n_z` and beta stay (reflection equivariance of the pipeline).
/// The mirrored run only negates inputs, and IEEE arithmetic is sign-symmetric, so the
/// results agree bit for bit here; 1e-12 leaves room for an eigen-solver whose pivoting
/// depends on signs (the normal's rounding error is ~1e-16 times `|S|` over the gap of the
/// two smallest eigenvalues of the scatter `S`, 113.6 / 81.1 on this trial: ~1e-15).
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn mirror_image_gives_the_printed_sign_pattern() {
    let trial = recorded();
    let out = processed(&trial);
    let mut mirrored = trial.clone();
    for marker in mirrored.positions.iter_mut() {
        for p in marker.iter_mut().flatten() {
            p.z = -p.z;
        }
    }
    // A mirror image puts the right wing on the body's left: the role check would
    // (rightly) refuse it.
    let options = PipelineOptions {
        vertical: LabVertical::ZDown,
        check_roles: false,
        ..PipelineOptions::default()
    };
    let m = process_trial(&mirrored, &MarkerSet::monarch(), &options).unwrap();
    let (a, b) = (out.stroke_plane, m.stroke_plane);
    eprintln!(
        "mirror-image normal {:?}; differences from the mirrored normal {:e}, yaw {:e}, beta {:e}; scatter eigenvalues {:?}",
        b.normal.as_slice(),
        (b.normal - Vec3::new(a.normal.x, -a.normal.y, a.normal.z)).norm(),
        b.yaw_offset + a.yaw_offset,
        b.beta - a.beta,
        a.eigenvalues
    );
    assert!(b.normal.x < 0.0 && b.normal.y < 0.0 && b.normal.z > 0.0);
    let mirror = Vec3::new(a.normal.x, -a.normal.y, a.normal.z);
    assert!((b.normal - mirror).norm() < 1e-12);
    assert!((b.yaw_offset + a.yaw_offset).abs() < 1e-12);
    assert!((b.beta - a.beta).abs() < 1e-12);
}

/// The authors' processing (`ThoraxFrame::Authors`, docs/equations/danaus-mocap.md, "The
/// authors' processing") reproduces the paper's three stroke-plane numbers as the authors'
/// code gives them: yaw -7.774 deg and beta 25.635 deg from the first fit, beta 25.429 deg
/// from the second fit after the yaw correction (the paper prints -7.77 and 25.42; the
/// authors' kinematics carry 25.4292). The bound 0.01 deg is a tenth of the printed
/// values' last digit: it separates this construction from every other one tried (the
/// closest orthonormal variant misses by 0.04 deg or more, docs/equations/danaus-mocap.md).
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn authors_processing_reproduces_the_papers_stroke_plane() {
    let trial = recorded();
    let options = PipelineOptions {
        thorax_frame: ThoraxFrame::Authors,
        ..PipelineOptions::default()
    };
    let authors = process_trial(&trial, &MarkerSet::monarch(), &options).unwrap();
    let sp = authors.stroke_plane;
    let yaw = sp.yaw_offset.to_degrees();
    let first_beta = sp.first_fit_beta().to_degrees();
    // The second fit, literally: the yaw-corrected directions fitted again.
    let corrected: Vec<Vec3> = authors
        .frames
        .iter()
        .flat_map(|f| [f.q_r.column(1).into_owned(), -f.q_l.column(1).into_owned()])
        .collect();
    let second = fit_stroke_plane(&corrected).unwrap();
    eprintln!(
        "authors: yaw {yaw:.4} deg, first-fit beta {first_beta:.4} deg, second fit: yaw {:.2e} deg, beta {:.4} deg",
        second.yaw_offset.to_degrees(),
        second.beta.to_degrees()
    );
    assert!((yaw - -7.774).abs() < 0.01, "yaw {yaw} deg");
    assert!(
        (first_beta - 25.635).abs() < 0.01,
        "first-fit beta {first_beta} deg"
    );
    assert!((second.beta.to_degrees() - 25.429).abs() < 0.01);
    // The refit of rotated directions is the corrected plane: yaw 0 and the same beta, up
    // to the eigen-solver's rounding (~1e-15, see the mirror-image test).
    assert!(second.yaw_offset.abs() < 1e-12);
    assert!((second.beta - sp.beta).abs() < 1e-12);
    // The wing angles are extracted with the first fit's beta.
    assert_eq!(authors.angle_beta, sp.first_fit_beta());

    // The effect on the wing angles, against the orthonormal frame.
    let ours = processed(&trial);
    let max_abs = |get: &dyn Fn(usize) -> f64| {
        (0..ours.frames.len())
            .map(|k| get(k).to_degrees().abs())
            .fold(0.0, f64::max)
    };
    let d_right = max_abs(&|k| authors.frames[k].right.phi - ours.frames[k].right.phi);
    let d_left = max_abs(&|k| authors.frames[k].left.phi - ours.frames[k].left.phi);
    let d_mean = max_abs(&|k| authors.frames[k].mean.phi - ours.frames[k].mean.phi);
    let opposite = (0..ours.frames.len())
        .filter(|&k| {
            let r = authors.frames[k].right.phi - ours.frames[k].right.phi;
            let l = authors.frames[k].left.phi - ours.frames[k].left.phi;
            r * l < 0.0
        })
        .count();
    eprintln!(
        "phi, authors - orthonormal: right up to {d_right:.2} deg, left up to {d_left:.2} deg, mean up to {d_mean:.2} deg; opposite signs in {opposite} of {} frames",
        ours.frames.len()
    );
    // The authors' b_y = e2 ignores the thorax's yaw relative to the flight line, which
    // the orthonormal frame follows. A yaw of the body frame moves the two mirror-image
    // wings' flapping angles in opposite senses, so the per-wing shifts (measured: up to
    // 10.8 and 8.4 deg) largely cancel in the left/right mean (measured: under 2 deg).
    // The test holds the structure, not the measured values: opposite signs in nearly
    // every frame, and a mean shift well under half the per-wing one.
    assert!(opposite >= 90, "{opposite} frames with opposite shifts");
    assert!(d_mean < 0.5 * d_right.min(d_left));
}
