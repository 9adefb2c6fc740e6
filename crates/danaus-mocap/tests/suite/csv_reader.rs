//! The VICON CSV reader: layout variants and bad input, each a typed error naming the line.

use danaus_mocap::pipeline::{PipelineOptions, process_trial};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{MarkerSet, MocapError, Vec3, parse_vicon_csv, write_vicon_csv};
use proptest::prelude::*;

const SMALL: &str = "Trajectories,,,,,,,,\r\n\
200,Hz,,,,,,,\r\n\
,,T1,,,T2,,,\r\n\
Frame,Sub Frame,X,Y,Z,X,Y,Z\r\n\
,,mm,mm,mm,mm,mm,mm\r\n\
1,0,1.5,2,3,4,5,6\r\n\
2,0,1.25,2,3,,,\r\n\
3,0,1,2,3,4,5,6.5\r\n";

#[test]
fn reads_the_basic_layout_with_a_gap() {
    let t = parse_vicon_csv(SMALL, "small.csv").unwrap();
    assert_eq!(t.markers, ["T1", "T2"]);
    assert_eq!((t.rate, t.first_frame, t.n_frames()), (200.0, 1, 3));
    assert_eq!(t.positions[0][0], Some(Vec3::new(1.5e-3, 2e-3, 3e-3)));
    assert_eq!(t.positions[1][1], None);
    assert!((t.positions[1][2].unwrap() - Vec3::new(4e-3, 5e-3, 6.5e-3)).amax() < 1e-15);
    assert!(t.warnings.is_empty());
}

#[test]
fn reads_the_layout_variants() {
    // Rate without Hz, Subject: prefixes, metres, LF endings, no trailing empty cells.
    let text = "Trajectories\n200\n,,Monarch:T1,,,Monarch:T2\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,m,m,m,m,m,m\n7,0,1,2,3,4,5,6\n";
    let t = parse_vicon_csv(text, "v.csv").unwrap();
    assert_eq!(t.markers, ["T1", "T2"]);
    assert_eq!(t.subject.as_deref(), Some("Monarch"));
    assert_eq!(t.positions[1][0], Some(Vec3::new(4.0, 5.0, 6.0)));
    // "200 Hz", semicolons with decimal commas, a BOM.
    let text = "\u{feff}Trajectories;;\n200 Hz;;\n;;T1;;\nFrame;Sub Frame;X;Y;Z\n;;mm;mm;mm\n1;0;1,5;2;3\n";
    let t = parse_vicon_csv(text, "semi.csv").unwrap();
    assert_eq!(t.positions[0][0], Some(Vec3::new(1.5e-3, 2e-3, 3e-3)));
    // Other sections before and after are skipped.
    let text = format!(
        "Devices\n1000,Hz\n,,Force plate\nFrame,Sub Frame,Fx\n,,N\n1,0,0.1\n1,1,0.2\n\n{SMALL}\nModel Outputs\n200,Hz\n,,Angle\nFrame,Sub Frame,X\n,,deg\n1,0,5\n"
    );
    let t = parse_vicon_csv(&text, "sections.csv").unwrap();
    assert_eq!(t.markers, ["T1", "T2"]);
    assert_eq!(t.n_frames(), 3);
}

#[test]
fn drops_a_trailing_partial_line_with_a_warning() {
    let text = format!("{SMALL}4,0,1,2");
    let t = parse_vicon_csv(&text, "cut.csv").unwrap();
    assert_eq!(t.n_frames(), 3);
    assert_eq!(t.warnings.len(), 1);
    assert!(t.warnings[0].contains("line 9"), "{}", t.warnings[0]);
}

#[test]
fn missing_frames_become_gaps() {
    let text = SMALL.replace("3,0,1,2,3,4,5,6.5", "5,0,1,2,3,4,5,6.5");
    let t = parse_vicon_csv(&text, "skip.csv").unwrap();
    assert_eq!(t.n_frames(), 5);
    assert!(t.positions[0][2].is_none() && t.positions[0][3].is_none());
    assert_eq!(t.warnings.len(), 1);
}

#[test]
fn absurd_frame_numbers_are_errors_not_allocations() {
    let text = SMALL.replace("3,0,1,2,3,4,5,6.5", "9000000000,0,1,2,3,4,5,6.5");
    assert!(matches!(
        parse_vicon_csv(&text, "jump.csv"),
        Err(MocapError::Format { line: 8, .. })
    ));
    let text = SMALL.replace("3,0,1,2,3,4,5,6.5", "9223372036854775807,0,1,2,3,4,5,6.5");
    assert!(matches!(
        parse_vicon_csv(&text, "big.csv"),
        Err(MocapError::NonNumeric {
            line: 8,
            column: 1,
            ..
        })
    ));
}

#[test]
fn truncated_file_is_an_error_with_its_line() {
    let text: String = SMALL.lines().take(4).map(|l| format!("{l}\n")).collect();
    match parse_vicon_csv(&text, "trunc.csv") {
        Err(MocapError::Truncated { line, expected, .. }) => {
            assert_eq!(line, 5);
            assert!(expected.contains("units"));
        }
        other => panic!("{other:?}"),
    }
    let text: String = SMALL.lines().take(5).map(|l| format!("{l}\n")).collect();
    assert!(matches!(
        parse_vicon_csv(&text, "t.csv"),
        Err(MocapError::Truncated { line: 6, .. })
    ));
    assert!(matches!(
        parse_vicon_csv("Trajectories\n", "t.csv"),
        Err(MocapError::Truncated { line: 2, .. })
    ));
}

#[test]
fn wrong_column_count_is_an_error_with_its_line() {
    let text = SMALL.replace("2,0,1.25,2,3,,,", "2,0,1.25,2,3,,,,9");
    match parse_vicon_csv(&text, "wide.csv") {
        Err(MocapError::ColumnCount {
            line,
            expected,
            found,
            ..
        }) => assert_eq!((line, expected, found), (7, 8, 9)),
        other => panic!("{other:?}"),
    }
    let text = SMALL.replace("2,0,1.25,2,3,,,", "2,0,1.25,2");
    match parse_vicon_csv(&text, "short.csv") {
        Err(MocapError::ColumnCount {
            line,
            expected,
            found,
            ..
        }) => assert_eq!((line, expected, found), (7, 8, 4)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_numeric_cell_is_an_error_naming_line_column_and_field() {
    let text = SMALL.replace("3,0,1,2,3,4,5,6.5", "3,0,1,2,3,4,x5,6.5");
    match parse_vicon_csv(&text, "nan.csv") {
        Err(MocapError::NonNumeric {
            line,
            column,
            field,
            text,
            ..
        }) => {
            assert_eq!(
                (line, column, field.as_str(), text.as_str()),
                (8, 7, "T2 Y", "x5")
            );
        }
        other => panic!("{other:?}"),
    }
    let text = SMALL.replace("3,0,1,2,3,4,5,6.5", "3,0,1,2,3,4,NaN,6.5");
    assert!(matches!(
        parse_vicon_csv(&text, "nan.csv"),
        Err(MocapError::NonNumeric { line: 8, .. })
    ));
    let text = SMALL.replace("3,0,1,2,3", "three,0,1,2,3");
    assert!(matches!(
        parse_vicon_csv(&text, "f.csv"),
        Err(MocapError::NonNumeric {
            line: 8,
            column: 1,
            ..
        })
    ));
}

/// A header of 100 000 markers took 9.4 s when duplicates were searched pairwise; this
/// reader is linear in every step (a profile shows only allocation, hashing and
/// splitting). Ratios of timings proved too noisy on a shared machine, so the test reads
/// 300 000 markers once with a bound that lies an order of magnitude from both sides: the
/// pairwise reader would take about 9.4 s x 3^2 = 85 s, this one takes 0.6-1.5 s (0.2-0.4
/// s for 100 000); the bound is 20 s.
#[test]
fn a_large_header_is_read_in_linear_time() {
    let n = 300_000;
    let mut names = String::from(",");
    let mut header = String::from("Frame,Sub Frame");
    let mut row = String::from("1,0");
    for m in 0..n {
        names.push_str(&format!(",M{m},,"));
        header.push_str(",X,Y,Z");
        row.push_str(",1,2,3");
    }
    let text = format!("Trajectories\n200,Hz\n{names}\n{header}\n{row}\n");
    let start = std::time::Instant::now();
    let t = parse_vicon_csv(&text, "wide.csv").unwrap();
    let elapsed = start.elapsed().as_secs_f64();
    assert_eq!((t.markers.len(), t.n_frames()), (n, 1));
    eprintln!("{n} markers read in {elapsed:.3} s");
    assert!(elapsed < 20.0, "{elapsed} s");
}

#[test]
fn duplicate_marker_names_are_an_error() {
    let text = SMALL.replace(",,T1,,,T2,,,", ",,T1,,,Monarch:T1,,,");
    match parse_vicon_csv(&text, "dup.csv") {
        Err(MocapError::DuplicateMarker { line, name, .. }) => {
            assert_eq!((line, name.as_str()), (3, "T1"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_required_marker_is_an_error() {
    let t = parse_vicon_csv(SMALL, "small.csv").unwrap();
    match process_trial(&t, &MarkerSet::monarch(), &PipelineOptions::default()) {
        Err(MocapError::MissingMarker { name, role, .. }) => {
            assert_eq!((name.as_str(), role.as_str()), ("A1", "abdomen"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn collinear_wing_markers_are_a_degenerate_plane_in_their_frame() {
    let mut trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
    let k = 17;
    let at = |name: &str, trial: &danaus_mocap::Trial| trial.marker(name).unwrap()[k].unwrap();
    let root = (at("T1", &trial) + at("T2", &trial)) / 2.0;
    let tip = at("RW2", &trial);
    for (name, s) in [("RW1", 0.3), ("RW3", 0.6)] {
        let m = trial.marker_index(name).unwrap();
        trial.positions[m][k] = Some(root + s * (tip - root));
    }
    match process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()) {
        Err(MocapError::DegeneratePlane { frame, wing, .. }) => {
            assert_eq!((frame, wing.as_str()), (48 + 17, "right"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_units_and_sub_frames_are_errors() {
    let text = SMALL.replace(",,mm,mm,mm,mm,mm,mm", ",,mm,mm,mm,in,mm,mm");
    assert!(matches!(
        parse_vicon_csv(&text, "u.csv"),
        Err(MocapError::Format { line: 5, .. })
    ));
    let text = SMALL.replace("2,0,1.25", "2,1,1.25");
    assert!(matches!(
        parse_vicon_csv(&text, "s.csv"),
        Err(MocapError::Format { line: 7, .. })
    ));
    let text = SMALL.replace("3,0,1,2,3", "1,0,1,2,3");
    assert!(matches!(
        parse_vicon_csv(&text, "o.csv"),
        Err(MocapError::Format { line: 8, .. })
    ));
    assert!(matches!(
        parse_vicon_csv("Devices\n1,Hz\n", "d.csv"),
        Err(MocapError::Format { .. })
    ));
}

#[test]
fn marker_set_toml_round_trips_and_rejects_bad_sets() {
    let set = MarkerSet::monarch();
    assert_eq!(
        MarkerSet::from_toml_str(&set.to_toml_string()).unwrap(),
        set
    );
    let text = "thorax_front = \"T1\"\nthorax_back = \"T2\"\nabdomen = [\"A1\", \"A2\"]\nright_wing = [\"RW1\", \"RW2\"]\nleft_wing = [\"LW1\", \"LW2\"]\n";
    let s = MarkerSet::from_toml_str(text).unwrap();
    assert!(s.right_hindwing.is_empty());
    let bad = text.replace("[\"LW1\", \"LW2\"]", "[\"LW1\", \"RW2\"]");
    assert!(matches!(
        MarkerSet::from_toml_str(&bad),
        Err(MocapError::MarkerSet(_))
    ));
    let bad = text.replace("[\"A1\", \"A2\"]", "[\"A1\"]");
    assert!(matches!(
        MarkerSet::from_toml_str(&bad),
        Err(MocapError::MarkerSet(_))
    ));
    assert!(matches!(
        MarkerSet::from_toml_str("thorax = 1"),
        Err(MocapError::MarkerSet(_))
    ));
}

fn trial_strategy() -> impl Strategy<Value = danaus_mocap::Trial> {
    (1usize..4, 1usize..12, any::<u64>()).prop_map(|(markers, frames, seed)| {
        let mut x = seed;
        let mut next = move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let positions = (0..markers)
            .map(|_| {
                (0..frames)
                    .map(|_| {
                        (next() > 0.2).then(|| Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5))
                    })
                    .collect()
            })
            .collect();
        let names = (0..markers).map(|m| format!("M{m}")).collect();
        danaus_mocap::Trial::new("p", 100.0, 3, names, positions).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn writer_and_reader_round_trip(trial in trial_strategy()) {
        let back = parse_vicon_csv(&write_vicon_csv(&trial), "p.csv").unwrap();
        prop_assert_eq!(&back.markers, &trial.markers);
        for (a, b) in back.positions.iter().flatten().zip(trial.positions.iter().flatten()) {
            match (a, b) {
                (Some(a), Some(b)) => prop_assert!((a - b).amax() < 1e-9),
                (None, None) => {}
                _ => prop_assert!(false, "gap mismatch"),
            }
        }
    }

    #[test]
    fn reader_never_panics_on_mangled_input(cut in 0usize..400, junk in "[,;0-9a-zA-Z:. \n-]{0,40}") {
        let mut text = SMALL.to_string();
        let cut = cut.min(text.len());
        text.insert_str(cut, &junk);
        let _ = parse_vicon_csv(&text, "m.csv");
        let _ = parse_vicon_csv(&text[..cut], "m.csv");
    }
}
