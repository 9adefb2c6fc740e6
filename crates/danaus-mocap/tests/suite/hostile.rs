//! Hostile but realistic input (issue 24): bounded memory and time on every reader, and no
//! silent misread. Each test is a row of docs/reliability.md; the synthetic Monarch trial
//! (99 frames, the recorded trial's layout) stands in for the recorded one.

use std::io::{Read, Write};
use std::time::Instant;

use danaus_mocap::c3d::{PointFormat, parse_c3d, write_c3d};
use danaus_mocap::input::read_file;
use danaus_mocap::kinematics_fit::{FitOrders, fit_kinematics};
use danaus_mocap::synthetic::{SyntheticGap, SyntheticSpec, generate_trial};
use danaus_mocap::trial::{MAX_FRAMES, MAX_RATE, MAX_SAMPLES, MIN_RATE};
use danaus_mocap::xlsx::{XlsxLimits, parse_vicon_xlsx_with};
use danaus_mocap::{
    MarkerSet, MocapError, PipelineOptions, Trial, parse_vicon_csv, parse_vicon_xlsx,
    process_trial, read_trial, write_vicon_csv,
};
use danaus_test_support::xlsx::{xlsx_from_csv, xlsx_with_extra};

fn monarch() -> Trial {
    generate_trial(&SyntheticSpec::monarch()).unwrap()
}

fn monarch_csv() -> String {
    write_vicon_csv(&monarch()).replace("\r\n", "\n")
}

/// A table of `markers` markers `M0..` whose rows carry the frame numbers `frames`.
fn table(markers: usize, frames: &[i64]) -> String {
    let mut s = String::from("Trajectories\n200,Hz\n,");
    for m in 0..markers {
        s.push_str(&format!(",M{m},,"));
    }
    s.push_str("\nFrame,Sub Frame");
    s.push_str(&",X,Y,Z".repeat(markers));
    s.push_str("\n,");
    s.push_str(&",mm".repeat(3 * markers));
    s.push('\n');
    for f in frames {
        s.push_str(&format!("{f},0"));
        s.push_str(&",1,2,3".repeat(markers));
        s.push('\n');
    }
    s
}

/// The 29.8 KB file whose frame numbers jump by 100 000 a row (7.26 GB before): the span
/// is checked against `trial::MAX_FRAMES` and `MAX_SAMPLES` before a gap is allocated,
/// naming the line. At the limit the trial still reads.
#[test]
fn frame_spans_beyond_the_limits_are_refused_before_allocating() {
    let jumps: Vec<i64> = (0..300).map(|k| 1 + 100_000 * k).collect();
    let start = Instant::now();
    // 12 markers: the sixth row (line 11, frame 500 001) passes MAX_FRAMES.
    let err = parse_vicon_csv(&table(12, &jumps), "jumps.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::TooLarge { ref source_name, limit, .. } if limit == MAX_FRAMES && source_name.ends_with("line 11")),
        "{err}"
    );
    // 30 markers: the third row (line 8, 200 001 frames) passes MAX_SAMPLES.
    let err = parse_vicon_csv(&table(30, &jumps), "wide.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::TooLarge { ref source_name, limit, .. } if limit == MAX_SAMPLES && source_name.ends_with("line 8")),
        "{err}"
    );
    // Refused within the limits: no gigabytes were filled.
    eprintln!("refused in {:.3} s", start.elapsed().as_secs_f64());
    // Two markers: the frame limit itself, exactly.
    let mut frames: Vec<i64> = (0..5).map(|k| 1 + 100_000 * k).collect();
    frames.push(MAX_FRAMES as i64);
    let trial = parse_vicon_csv(&table(2, &frames), "edge.csv").unwrap();
    assert_eq!(trial.n_frames(), MAX_FRAMES);
    frames.push(MAX_FRAMES as i64 + 1);
    let err = parse_vicon_csv(&table(2, &frames), "over.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::TooLarge { limit, .. } if limit == MAX_FRAMES),
        "{err}"
    );
    // C3D: the same bound before its columns are reserved.
    let c3d = write_c3d(&monarch(), PointFormat::Float).unwrap();
    assert!(parse_c3d(&c3d, "t.c3d").is_ok());
}

/// Reading is linear in the number of frames: parse and process `n` and `4 n` frames.
/// Linear work takes 4 times as long, quadratic 16 times; the bound 8 is their geometric
/// mean, a factor 2 from each (the best of three runs damps the machine's noise).
#[test]
fn reading_and_processing_take_time_linear_in_the_frames() {
    let time = |n: usize| {
        let spec = SyntheticSpec {
            n_frames: n,
            forward_speed: 0.05,
            climb_rate: 0.0,
            noise: 1e-4,
            ..SyntheticSpec::monarch()
        };
        let csv = write_vicon_csv(&generate_trial(&spec).unwrap());
        (0..3)
            .map(|_| {
                let start = Instant::now();
                let trial = parse_vicon_csv(&csv, "long.csv").unwrap();
                process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (small, large) = (time(3_000), time(12_000));
    eprintln!("3000 frames {small:.4} s, 12000 frames {large:.4} s");
    assert!(large / small < 8.0, "{small} s then {large} s");
}

/// After a blank line only a section title (or nothing) may follow: a `98.0` frame, an
/// empty frame cell or a repeated header block is an error naming the lines, not a
/// 99-frame trial cut to 50.
#[test]
fn rows_after_a_blank_line_are_an_error_whatever_their_first_cell() {
    let csv = monarch_csv();
    let lines: Vec<&str> = csv.lines().collect();
    // lines[5 + k] is frame 48 + k; the blank line goes after frame 97 (line 55).
    let cut = 5 + 50;
    let row98 = lines[cut];
    for (what, next) in [
        ("98.0", row98.replacen("98,", "98.0,", 1)),
        ("empty frame", row98.replacen("98,", ",", 1)),
        ("header row", lines[3].to_string()),
        ("names row", lines[2].to_string()),
    ] {
        let mut edited: Vec<String> = lines[..cut].iter().map(|l| l.to_string()).collect();
        edited.push(String::new());
        edited.push(next);
        edited.extend(lines[cut + 1..].iter().map(|l| l.to_string()));
        let err = parse_vicon_csv(&(edited.join("\n") + "\n"), "b.csv").unwrap_err();
        assert!(
            matches!(err, MocapError::Format { line: 56, ref reason, .. } if reason.contains("line 57")),
            "{what}: {err}"
        );
    }
    // A whole header block after the blank line: a second section, named at its title.
    let mut edited: Vec<&str> = lines[..cut].to_vec();
    edited.push("");
    edited.extend(&lines[..5]);
    edited.extend(&lines[cut..]);
    let err = parse_vicon_csv(&(edited.join("\n") + "\n"), "b.csv").unwrap_err();
    assert!(
        matches!(err, MocapError::Format { line: 57, ref reason, .. } if reason.contains("second")),
        "{err}"
    );
}

/// The rate row's unit is read (Hz, kHz) or refused, and the rate lies in
/// `MIN_RATE..=MAX_RATE` (1 Hz to 100 kHz), in CSV and C3D alike.
#[test]
fn frame_rate_units_are_read_and_rates_bounded() {
    let csv = monarch_csv();
    let with = |rate_row: &str| csv.replacen("200,Hz", rate_row, 1);
    assert_eq!(parse_vicon_csv(&with("0.2,kHz"), "t").unwrap().rate, 200.0);
    assert_eq!(parse_vicon_csv(&with("0.2 kHz"), "t").unwrap().rate, 200.0);
    assert_eq!(parse_vicon_csv(&with("200"), "t").unwrap().rate, 200.0);
    assert_eq!(parse_vicon_csv(&with("2e2Hz"), "t").unwrap().rate, 200.0);
    for (row, why) in [
        ("200,kHz", "outside"),
        ("2e,Hz", "frame rate"),
        ("200,MHz", "unit"),
        ("200,fps", "unit"),
        ("1e-300,Hz", "outside"),
        ("200 Hz,Hz", "two units"),
    ] {
        let err = parse_vicon_csv(&with(row), "rate.csv").unwrap_err();
        assert!(err.to_string().contains(why), "{row}: {err}");
        assert!(err.to_string().contains("line 2"), "{row}: {err}");
    }
    // The bounds themselves.
    let at = |rate: f64| parse_vicon_csv(&with(&format!("{rate},Hz")), "t").map(|t| t.rate);
    assert_eq!(at(MIN_RATE).unwrap(), MIN_RATE);
    assert_eq!(at(MAX_RATE).unwrap(), MAX_RATE);
    assert!(at(MAX_RATE * 1.001).is_err() && at(MIN_RATE * 0.999).is_err());
    // C3D at 1e30 Hz: header word and POINT:RATE patched.
    let mut c3d = write_c3d(&monarch(), PointFormat::Float).unwrap();
    let (old, new) = (200f32.to_le_bytes(), 1e30f32.to_le_bytes());
    let mut patched = 0;
    for at in 0..c3d.len() - 4 {
        if c3d[at..at + 4] == old {
            c3d[at..at + 4].copy_from_slice(&new);
            patched += 1;
        }
    }
    assert!(patched >= 2);
    let err = parse_c3d(&c3d, "fast.c3d").unwrap_err();
    assert!(err.to_string().contains("outside"), "{err}");
}

/// One marker in another unit than its units row says (its coordinates a thousandth or a
/// tenth of the right ones) lies far from the body: `MocapError::Anatomy` naming it.
#[test]
fn one_marker_in_another_unit_is_an_anatomy_error_naming_it() {
    for (marker, factor) in [("LW1", 1e-3), ("A2", 1e-1), ("RHW1", 1e-3)] {
        let mut trial = monarch();
        let m = trial.marker_index(marker).unwrap();
        for p in trial.positions[m].iter_mut().flatten() {
            *p *= factor;
        }
        let trial = parse_vicon_csv(&write_vicon_csv(&trial), "units.csv").unwrap();
        let err =
            process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap_err();
        assert!(
            matches!(err, MocapError::Anatomy { ref role, .. } if role.contains(marker)),
            "{marker}: {err}"
        );
        assert!(err.to_string().starts_with("units.csv: "), "{err}");
    }
    // The untouched trial passes: its farthest marker (RW2 at 0.8 of the 61 mm span from
    // the hinge) lies within the 0.1 m reach.
    assert!(
        process_trial(
            &monarch(),
            &MarkerSet::monarch(),
            &PipelineOptions::default()
        )
        .is_ok()
    );
}

/// Swapped roles in a marker set contradict the body they imply: the left and right wings
/// (the wings on the wrong sides), or T1 and T2 (the abdomen ahead of the thorax).
#[test]
fn swapped_marker_roles_are_anatomy_errors() {
    let trial = monarch();
    let options = PipelineOptions::default();
    let mut wings = MarkerSet::monarch();
    std::mem::swap(&mut wings.right_wing, &mut wings.left_wing);
    std::mem::swap(&mut wings.right_hindwing, &mut wings.left_hindwing);
    let err = process_trial(&trial, &wings, &options).unwrap_err();
    assert!(
        matches!(err, MocapError::Anatomy { ref role, .. } if role == "right_wing/left_wing"),
        "{err}"
    );
    let mut thorax = MarkerSet::monarch();
    std::mem::swap(&mut thorax.thorax_front, &mut thorax.thorax_back);
    let err = process_trial(&trial, &thorax, &options).unwrap_err();
    assert!(
        matches!(err, MocapError::Anatomy { ref role, .. } if role == "thorax_front/thorax_back"),
        "{err}"
    );
    // The same with the authors' thorax frame.
    let authors = PipelineOptions {
        thorax_frame: danaus_mocap::ThoraxFrame::Authors,
        ..PipelineOptions::default()
    };
    assert!(matches!(
        process_trial(&trial, &wings, &authors),
        Err(MocapError::Anatomy { .. })
    ));
}

/// A filled gap is a warning naming the marker and the frames; `strict` makes it an error.
#[test]
fn filled_gaps_are_warnings_and_strict_errors() {
    let spec = SyntheticSpec {
        gaps: vec![SyntheticGap {
            marker: "T1".into(),
            start: 40,
            len: 10,
        }],
        ..SyntheticSpec::monarch()
    };
    let trial = generate_trial(&spec).unwrap();
    let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
    assert_eq!(out.warnings.len(), 1, "{:?}", out.warnings);
    assert!(
        out.warnings[0].contains("marker T1: frames 88..=97 (10 frames) missing, filled"),
        "{}",
        out.warnings[0]
    );
    let strict = PipelineOptions {
        strict: true,
        ..PipelineOptions::default()
    };
    let err = process_trial(&trial, &MarkerSet::monarch(), &strict).unwrap_err();
    assert!(
        matches!(err, MocapError::Strict { ref warning, .. } if warning.contains("T1")),
        "{err}"
    );
}

/// C3D labels of two subjects are refused as the CSV reader refuses them; one subject is
/// kept as the trial's subject.
#[test]
fn c3d_labels_of_two_subjects_are_an_error() {
    let mut trial = monarch();
    for (k, m) in trial.markers.iter_mut().enumerate() {
        *m = format!("{}:{m}", if k == 1 { "B" } else { "A" });
    }
    let c3d = write_c3d(&trial, PointFormat::Float).unwrap();
    let err = parse_c3d(&c3d, "two.c3d").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("\"A\"") && text.contains("\"B\""), "{text}");
    let mut one = monarch();
    for m in one.markers.iter_mut() {
        *m = format!("A:{m}");
    }
    let back = parse_c3d(&write_c3d(&one, PointFormat::Float).unwrap(), "one.c3d").unwrap();
    assert_eq!(back.subject.as_deref(), Some("A"));
    assert_eq!(back.markers, monarch().markers);
}

/// Errors of the pipeline and the fit name the trial.
#[test]
fn missing_markers_and_fit_errors_name_the_file() {
    let mut trial = parse_vicon_csv(&monarch_csv(), "trial_196.csv").unwrap();
    trial.markers[0] = "X1".into();
    let err =
        process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("trial_196.csv: required marker"),
        "{err}"
    );
    let bare = MocapError::Fit {
        source_name: String::new(),
        series: "phi".into(),
        reason: "no convergence".into(),
    };
    assert_eq!(bare.to_string(), "fit of phi: no convergence");
    assert_eq!(
        bare.in_source("t.csv").to_string(),
        "t.csv: fit of phi: no convergence"
    );
}

/// A harmonic at or above the Nyquist frequency cannot be fitted from the samples: the
/// deviation's `h f` at the fitted 10.22 Hz is below 100 Hz for `h = 9` (92 Hz) and above
/// for `h = 10` (102 Hz); `h = 1000000` fails before any fit.
#[test]
fn harmonics_above_nyquist_are_invalid_arguments() {
    let out = process_trial(
        &monarch(),
        &MarkerSet::monarch(),
        &PipelineOptions::default(),
    )
    .unwrap();
    let with = |h: u32| FitOrders {
        psi_harmonic: h,
        ..FitOrders::default()
    };
    assert!(fit_kinematics(&out, &with(9)).is_ok());
    for h in [10, 1_000_000] {
        let err = fit_kinematics(&out, &with(h)).unwrap_err();
        assert!(
            matches!(err, MocapError::InvalidArgument { ref name, ref reason } if name == "psi_harmonic" && reason.contains("Nyquist")),
            "{h}: {err}"
        );
    }
    // Before the fit: at the lowest admissible f (1.5 periods in 0.49 s, 3.06 Hz).
    assert!(with(1_000_000).validate(200.0, 0.49).is_err());
    assert!(with(2).validate(200.0, 0.49).is_ok());
}

/// Devices, FIFOs and directories are refused before they are read (a FIFO would block,
/// `/dev/zero` never end); a regular file is read up to the limit and refused past it.
#[test]
fn non_regular_files_are_refused_and_reads_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let kind = |path: &std::path::Path| match read_trial(path) {
        Err(MocapError::NotAFile { kind, .. }) => kind,
        other => panic!("{}: {other:?}", path.display()),
    };
    assert_eq!(kind(dir.path()), "directory");
    #[cfg(unix)]
    {
        assert_eq!(kind(std::path::Path::new("/dev/zero")), "character device");
        assert_eq!(
            kind(std::path::Path::new("/dev/urandom")),
            "character device"
        );
        let fifo = dir.path().join("fifo.csv");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            assert_eq!(kind(&fifo), "FIFO");
        }
    }
    let path = dir.path().join("t.csv");
    std::fs::write(&path, b"0123456789").unwrap();
    assert_eq!(read_file(&path, 10).unwrap().len(), 10);
    assert!(matches!(
        read_file(&path, 9),
        Err(MocapError::TooLarge { limit: 9, .. })
    ));
    // The readers read through it.
    std::fs::write(&path, monarch_csv()).unwrap();
    assert_eq!(read_trial(&path).unwrap().n_frames(), 99);
}

/// Two cells at one reference (C6 holding 568 and 1, once read as 5681) are an error
/// naming the cell.
#[test]
fn a_repeated_xlsx_cell_reference_is_an_error_naming_it() {
    let csv = monarch_csv();
    let err =
        parse_vicon_xlsx(&xlsx_with_extra(&csv, &[(5, 2, "1")]), "dup.xlsx", None).unwrap_err();
    assert!(
        matches!(err, MocapError::Format { line: 6, ref reason, .. } if reason.contains("cell C6 appears twice")),
        "{err}"
    );
}

/// The workbook with its parts rewritten by `edit` (name, content) -> new content, and
/// `extra` parts added, deflated.
fn rezip(bytes: &[u8], extra: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(true);
    for i in 0..archive.len() {
        let mut part = archive.by_index(i).unwrap();
        let name = part.name().unwrap().to_string();
        let mut content = Vec::new();
        part.read_to_end(&mut content).unwrap();
        out.start_file(name, options).unwrap();
        out.write_all(&content).unwrap();
    }
    for (name, content) in extra {
        out.start_file(*name, options).unwrap();
        out.write_all(content).unwrap();
    }
    out.finish().unwrap().into_inner()
}

/// The decompressed bytes, one text run (an inline string) and the shared-string table
/// are bounded while the archive is inflated, before calamine holds any of it.
#[test]
fn xlsx_inflated_bytes_strings_and_shared_strings_are_bounded() {
    let csv = monarch_csv();
    let plain = xlsx_from_csv(&csv);
    let too_large = |bytes: &[u8], limits: &XlsxLimits| match parse_vicon_xlsx_with(
        bytes,
        "bomb.xlsx",
        None,
        limits,
    ) {
        Err(MocapError::TooLarge { what, limit, .. }) => (what, limit),
        other => panic!("{other:?}"),
    };
    // The whole archive: a 4 MiB part of empty elements deflates to a few KB (a part
    // without markup is refused sooner, as one run of text).
    let bomb = rezip(&plain, &[("xl/filler.xml", b"<a/>".repeat(1 << 20))]);
    assert!(bomb.len() < 64 << 10);
    let limits = XlsxLimits {
        unzipped_bytes: 1 << 20,
        ..XlsxLimits::default()
    };
    let (what, limit) = too_large(&bomb, &limits);
    assert!(what.contains("inflated") && limit == 1 << 20, "{what}");
    // One inline string of 100 000 bytes, beyond the default 64 KiB run (a cell holds a
    // number or a label).
    let long = "A".repeat(100_000);
    let (what, limit) = too_large(
        &xlsx_with_extra(&csv, &[(200, 0, &long)]),
        &XlsxLimits::default(),
    );
    assert!(what.contains("sheet1.xml") && limit == 64 << 10, "{what}");
    // A million and one empty shared strings (13 MB of XML), beyond the default table.
    let mut sst =
        String::from(r#"<sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main">"#);
    let entries = XlsxLimits::default().shared_strings + 1;
    for _ in 0..entries {
        sst.push_str("<si><t/></si>");
    }
    sst.push_str("</sst>");
    let book = rezip(&plain, &[("xl/sharedStrings.xml", sst.into_bytes())]);
    let (what, limit) = too_large(&book, &XlsxLimits::default());
    assert!(
        what.contains("shared strings") && limit == entries - 1,
        "{what}"
    );
    // Closing tags are not counted: a table at the limit passes the count.
    let small = XlsxLimits {
        shared_strings: 3,
        ..XlsxLimits::default()
    };
    let sst = r#"<sst><si><t>a</t></si><x:si><t>b</t></x:si><si/></sst>"#;
    let book = rezip(&plain, &[("xl/sharedStrings.xml", sst.as_bytes().to_vec())]);
    assert!(parse_vicon_xlsx_with(&book, "ok.xlsx", None, &small).is_ok());
    let tiny = XlsxLimits {
        shared_strings: 2,
        ..XlsxLimits::default()
    };
    assert!(parse_vicon_xlsx_with(&book, "over.xlsx", None, &tiny).is_err());
}

/// The recorded trial's text with the coordinates of `marker` divided by `factor` (the
/// marker written in another unit than its units row says), written into `dir`.
#[cfg(danaus_shared)]
fn recorded_with(
    dir: &std::path::Path,
    name: &str,
    edit: impl Fn(&str) -> String,
) -> std::path::PathBuf {
    let text = std::fs::read_to_string(env!("DANAUS_TRIAL_196")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(&text)).unwrap();
    path
}

/// The issue's cases on a copy of the recorded trial (trial 196): LW1 in metres and A2 in
/// centimetres under the "mm" row, the wings swapped, and a blank line with `98.0` after
/// it; each an error naming the file, where they once gave a 31.3 deg flapping amplitude,
/// a 108.3 deg abdomen pitch, a 180.7 deg mean stroke and 50 of the 99 frames.
#[test]
#[cfg_attr(
    not(danaus_shared),
    ignore = "needs ../shared/data (the recorded trial)"
)]
fn the_recorded_trial_with_the_issues_edits_is_refused() {
    #[cfg(danaus_shared)]
    {
        let dir = tempfile::tempdir().unwrap();
        let scaled = |marker: &'static str, factor: f64| {
            move |text: &str| {
                let lines: Vec<&str> = text.lines().collect();
                let names: Vec<&str> = lines[2].split(',').collect();
                let col = names.iter().position(|c| *c == marker).unwrap();
                let mut out: Vec<String> = lines[..5].iter().map(|l| l.to_string()).collect();
                for line in &lines[5..] {
                    let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
                    for c in &mut cells[col..col + 3] {
                        *c = format!("{}", c.parse::<f64>().unwrap() / factor);
                    }
                    out.push(cells.join(","));
                }
                out.join("\n") + "\n"
            }
        };
        let options = PipelineOptions::default();
        for (marker, factor) in [("LW1", 1000.0), ("A2", 10.0)] {
            let path = recorded_with(dir.path(), "units.csv", scaled(marker, factor));
            let trial = read_trial(&path).unwrap();
            let err = process_trial(&trial, &MarkerSet::monarch(), &options).unwrap_err();
            assert!(
                matches!(err, MocapError::Anatomy { ref role, .. } if role.contains(marker)),
                "{err}"
            );
            assert!(err.to_string().contains("units.csv"), "{err}");
        }
        let trial = read_trial(&recorded_with(dir.path(), "plain.csv", str::to_string)).unwrap();
        let mut wings = MarkerSet::monarch();
        std::mem::swap(&mut wings.right_wing, &mut wings.left_wing);
        assert!(matches!(
            process_trial(&trial, &wings, &options),
            Err(MocapError::Anatomy { .. })
        ));
        assert!(process_trial(&trial, &MarkerSet::monarch(), &options).is_ok());
        let path = recorded_with(dir.path(), "blank.csv", |text| {
            let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
            lines[5 + 50] = lines[5 + 50].replacen("98,", "98.0,", 1);
            lines.insert(5 + 50, String::new());
            lines.join("\n") + "\n"
        });
        let err = read_trial(&path).unwrap_err();
        assert!(matches!(err, MocapError::Format { line: 56, .. }), "{err}");
    }
}
