//! Input that must never be silently wrong: each test is a row of docs/reliability.md.

use rand::SeedableRng;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;

use danaus_mocap::kinematics_fit::{FitOrders, MIN_PHI_R_SQUARED, fit_kinematics};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{
    MarkerSet, MocapError, PipelineOptions, Trial, Vec3, parse_vicon_csv, process_trial,
    write_vicon_csv,
};

const SMALL: &str = "Trajectories\n200,Hz\n,,T1,,,T2,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n1,0,1,2,3,4,5,6\n2,0,1,2,3,4,5,6\n3,0,1,2,3,4,5,6\n";

fn monarch_csv() -> String {
    write_vicon_csv(&generate_trial(&SyntheticSpec::monarch()).unwrap())
}

fn strict() -> PipelineOptions {
    PipelineOptions {
        strict: true,
        ..PipelineOptions::default()
    }
}

#[test]
fn a_blank_line_inside_the_data_rows_is_an_error_naming_it() {
    let text = SMALL.replace("2,0,", "\n2,0,");
    let err = parse_vicon_csv(&text, "blank.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::Format { line: 7, ref reason, .. } if reason.contains("line 8")),
        "{err}"
    );
    // The recorded trial's size: 99 frames, a blank line after frame 50 must not give 50.
    let csv = monarch_csv();
    let mut lines: Vec<&str> = csv.split("\r\n").collect();
    lines.insert(5 + 50, "");
    let err = parse_vicon_csv(&lines.join("\r\n"), "blank99.csv").unwrap_err();
    assert!(matches!(err, MocapError::Format { line: 56, .. }), "{err}");
    // Blank lines that end the file, or separate the next section, end the table.
    let t = parse_vicon_csv(&format!("{SMALL}\n\n"), "end.csv").unwrap();
    assert_eq!(t.n_frames(), 3);
    let t = parse_vicon_csv(&format!("{SMALL}\nDevices\n1000,Hz\n"), "next.csv").unwrap();
    assert_eq!(t.n_frames(), 3);
}

#[test]
fn a_second_trajectories_section_or_a_second_subject_is_an_error() {
    let err = parse_vicon_csv(&format!("{SMALL}\n{SMALL}"), "two.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::Format { line: 10, ref reason, .. } if reason.contains("second")),
        "{err}"
    );
    let text = SMALL.replace(",,T1,,,T2,,", ",,Ana:T1,,,Bob:T2,,");
    let err = parse_vicon_csv(&text, "subjects.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::Format { line: 3, ref reason, .. } if reason.contains("\"Ana\"") && reason.contains("\"Bob\"")),
        "{err}"
    );
    // One subject throughout is fine.
    let text = SMALL.replace(",,T1,,,T2,,", ",,Ana:T1,,,Ana:T2,,");
    assert_eq!(
        parse_vicon_csv(&text, "one.csv")
            .unwrap()
            .subject
            .as_deref(),
        Some("Ana")
    );
}

#[test]
fn an_overflowing_cell_is_out_of_range_naming_the_cell() {
    let text = SMALL.replace("2,0,1,2,3,4,5,6", "2,0,1,2,3,4,1e300,6");
    let err = parse_vicon_csv(&text, "big.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::OutOfRange { line: 7, column: 7, ref field, .. } if field == "T2 Y"),
        "{err}"
    );
    // The same bound holds for trials built in code (C3D, synthetic).
    let big = vec![vec![Some(Vec3::new(0.0, 2e3, 0.0))]];
    assert!(Trial::new("code", 100.0, 1, vec!["T1".into()], big).is_err());
}

#[test]
fn a_units_row_off_by_a_factor_is_an_implausible_scale() {
    let csv = monarch_csv();
    let units_line = csv.split("\r\n").nth(4).unwrap().to_string();
    for (unit, factor) in [("m", 1e3), ("cm", 1e1)] {
        let wrong = units_line.replace("mm", unit);
        let trial = parse_vicon_csv(&csv.replace(&units_line, &wrong), "units.csv").unwrap();
        let err =
            process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap_err();
        let MocapError::ImplausibleScale { spacing, .. } = err else {
            panic!("{unit}: {err}");
        };
        // The synthetic Monarch's T1-T2 distance is 7.3 mm.
        assert!(
            (spacing - 7.315e-3 * factor).abs() < 1e-6 * factor,
            "{spacing}"
        );
    }
    let trial = parse_vicon_csv(&csv, "right.csv").unwrap();
    assert!(process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).is_ok());
}

#[test]
fn reader_warnings_reach_the_processed_trial_and_strict_makes_them_errors() {
    let csv = monarch_csv();
    let cut = &csv[..csv.len() - 40];
    let trial = parse_vicon_csv(cut, "cut.csv").unwrap();
    assert_eq!(trial.n_frames(), 98);
    let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    assert_eq!(out.warnings, trial.warnings);
    assert!(out.warnings[0].contains("line 104"), "{:?}", out.warnings);
    // The summary (summary.txt of `danaus mocap`) lists them too.
    let summary = danaus_mocap::summary_table(&out, None);
    assert!(
        summary.contains("warning") && summary.contains("line 104"),
        "{summary}"
    );
    let err = process_trial(&trial, &MarkerSet::monarch(), &strict()).unwrap_err();
    assert!(
        matches!(err, MocapError::Strict { ref warning, .. } if warning.contains("partial")),
        "{err}"
    );
}

/// A trial whose frames are taken in the order `order(k)`.
fn reorder(trial: &Trial, order: impl Fn(usize) -> usize) -> Trial {
    let mut out = trial.clone();
    for (m, column) in out.positions.iter_mut().enumerate() {
        for (k, p) in column.iter_mut().enumerate() {
            *p = trial.positions[m][order(k)];
        }
    }
    out
}

#[test]
fn motionless_and_noise_trials_are_flagged_not_fitted_silently() {
    let trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
    let fitted = |t: &Trial, options: &PipelineOptions| {
        let out = process_trial(t, &MarkerSet::monarch(), options)?;
        fit_kinematics(&out, &FitOrders::default())
    };
    let good = fitted(&trial, &strict()).unwrap();
    assert!(good.warnings.is_empty());
    // Motionless: every frame is the first.
    let still = reorder(&trial, |_| 0);
    let fit = fitted(&still, &PipelineOptions::default()).unwrap();
    assert!(fit.warnings[0].contains("amplitude"), "{:?}", fit.warnings);
    assert!(matches!(
        fitted(&still, &strict()),
        Err(MocapError::Strict { .. })
    ));
    // Noise: the frames in a random order (seeded), so no wingbeat is left.
    let mut order: Vec<usize> = (0..trial.n_frames()).collect();
    order.shuffle(&mut StdRng::seed_from_u64(196));
    let scrambled = reorder(&trial, |k| order[k]);
    let fit = fitted(&scrambled, &PipelineOptions::default()).unwrap();
    assert!(
        fit.phi.r_squared < MIN_PHI_R_SQUARED,
        "{}",
        fit.phi.r_squared
    );
    assert!(fit.warnings[0].contains("R^2"), "{:?}", fit.warnings);
    assert!(matches!(
        fitted(&scrambled, &strict()),
        Err(MocapError::Strict { .. })
    ));
}
