//! `danaus mocap` through the binary: every trial format (the files written here with
//! danaus-mocap's writers), every library warning on stderr, `--strict`, and each flag.

use danaus_test_support::xlsx;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use danaus::mocap_pipeline::c3d::{PointFormat, write_c3d};
use danaus::mocap_pipeline::synthetic::{SyntheticSpec, generate_trial};
use danaus::mocap_pipeline::{MarkerSet, Trial, write_vicon_csv};

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

/// The synthetic Monarch (the authors' kinematics, 99 frames from VICON frame 48, 200 Hz).
fn trial() -> Trial {
    generate_trial(&SyntheticSpec::monarch()).unwrap()
}

/// Runs `danaus mocap <trial> --out <dir>/out --no-figures <extra>`.
fn mocap(trial: &Path, out: &Path, extra: &[&str]) -> Output {
    danaus()
        .arg("mocap")
        .arg(trial)
        .arg("--out")
        .arg(out)
        .arg("--no-figures")
        .args(extra)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn ok(o: &Output) {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
}

/// A failure under the error contract: exit 1, one `error:` line that names `what`.
fn fails_naming(o: &Output, what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: ") && err.contains(what),
        "{what}: {err}"
    );
}

/// The data rows of `frames.csv` (the header is the one line starting with a letter).
fn frame_rows(out: &Path) -> usize {
    let text = std::fs::read_to_string(out.join("frames.csv")).unwrap();
    text.lines()
        .filter(|l| l.starts_with(|c: char| c.is_ascii_digit() || c == '-'))
        .count()
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// The same trial as CSV, XLSX and C3D (float points) gives the same fitted kinematics,
/// byte for byte: the three readers read to the same trial (danaus-mocap's round-trip
/// tests) and `danaus mocap` takes the format from the content.
#[test]
fn csv_xlsx_and_c3d_trials_fit_to_the_same_kinematics() {
    let dir = tempfile::tempdir().unwrap();
    let t = trial();
    let csv_text = write_vicon_csv(&t);
    let csv = write(dir.path(), "t196.csv", csv_text.as_bytes());
    let xlsx = write(dir.path(), "t196.xlsx", &xlsx::xlsx_from_csv(&csv_text));
    // The C3D is written from the trial as the CSV reads it back (6-decimal millimetres),
    // so that all three files hold the same numbers.
    let from_csv = danaus::mocap_pipeline::parse_vicon_csv(&csv_text, "t196.csv").unwrap();
    let c3d = write(
        dir.path(),
        "t196.c3d",
        &write_c3d(&from_csv, PointFormat::Float).unwrap(),
    );
    let mut fitted = Vec::new();
    for (k, path) in [&csv, &xlsx, &c3d].into_iter().enumerate() {
        let out = dir.path().join(format!("out{k}"));
        let o = mocap(path, &out, &[]);
        ok(&o);
        assert!(stderr(&o).is_empty(), "{path:?}: {}", stderr(&o));
        assert_eq!(frame_rows(&out), 99, "{path:?}");
        fitted.push(std::fs::read_to_string(out.join("kinematics.toml")).unwrap());
    }
    // Identical but for the description, which names the file.
    let numbers = |text: &str| {
        text.lines()
            .filter(|l| !l.starts_with("description"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(numbers(&fitted[0]), numbers(&fitted[1]), "xlsx against csv");
    // C3D stores f32 coordinates (about 1e-7 relative), so its fit agrees with the CSV's
    // to the frequency's 1e-6 relative, not byte for byte.
    let f = |text: &str| {
        danaus::kinematics::FlightKinematics::from_toml_str(text)
            .unwrap()
            .frequency()
    };
    let ratio = f(&fitted[2]) / f(&fitted[0]);
    assert!((ratio - 1.0).abs() < 1e-6, "{ratio}");
    // The synthetic trial encodes the authors' 10.2247 Hz (0.05 Hz: danaus-mocap's bound
    // for the fit of 99 frames).
    assert!((f(&fitted[0]) - 10.2247).abs() < 0.05, "{}", f(&fitted[0]));
}

/// A library warning reaches the user as one `warning:` line and the run succeeds;
/// `--strict` turns it into an error of one line and writes nothing. The warning here is
/// the reader's: a C3D file named `.csv`.
#[test]
fn a_library_warning_is_printed_and_strict_makes_it_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let lying = write(
        dir.path(),
        "lying.csv",
        &write_c3d(&trial(), PointFormat::Float).unwrap(),
    );
    let out = dir.path().join("out");
    let o = mocap(&lying, &out, &[]);
    ok(&o);
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("warning: ") && err.contains("extension is .csv"),
        "{err}"
    );
    // Quiet silences stdout, never a warning.
    let o = mocap(&lying, &dir.path().join("quiet"), &["--quiet"]);
    ok(&o);
    assert!(o.stdout.is_empty());
    assert_eq!(stderr(&o), err);
    let strict = dir.path().join("strict");
    let o = mocap(&lying, &strict, &["--strict"]);
    fails_naming(&o, "extension is .csv");
    assert!(!strict.exists(), "nothing may be written under --strict");
}

/// A fit-quality warning (a motionless insect: no flapping) is printed, and is an error
/// under `--strict`.
#[test]
fn a_fit_quality_warning_is_printed_and_strict_makes_it_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = trial();
    // Every marker frozen at its first frame: the wings do not flap.
    for column in &mut t.positions {
        let first = column[0];
        column.iter_mut().for_each(|p| *p = first);
    }
    let still = write(dir.path(), "still.csv", write_vicon_csv(&t).as_bytes());
    let o = mocap(&still, &dir.path().join("out"), &[]);
    let err = stderr(&o);
    if o.status.success() {
        assert!(
            err.lines().count() >= 1 && err.lines().all(|l| l.starts_with("warning: ")),
            "{err}"
        );
        let strict = dir.path().join("strict");
        let o = mocap(&still, &strict, &["--strict"]);
        fails_naming(&o, "strict");
        assert!(!strict.exists());
    } else {
        // A motionless trial may also be rejected outright; then as one error line.
        fails_naming(&o, "still.csv");
    }
}

/// `--frames` keeps the VICON frames it names (`A..B` excludes B, `A..=B` includes it) and
/// a range outside the trial's frames 48..=146 is one error line naming them.
#[test]
fn frames_selects_the_vicon_frames() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write(dir.path(), "t.csv", write_vicon_csv(&trial()).as_bytes());
    let out = dir.path().join("a");
    ok(&mocap(&csv, &out, &["--frames", "60..130"]));
    assert_eq!(frame_rows(&out), 70);
    let out = dir.path().join("b");
    ok(&mocap(&csv, &out, &["--frames", "60..=130"]));
    assert_eq!(frame_rows(&out), 71);
    for (bad, named) in [
        ("40..100", "48..=146"),
        ("100..200", "48..=146"),
        ("90..90", "empty"),
        ("a..b", "not an integer"),
        ("90", "A..B"),
    ] {
        let out = dir.path().join("bad");
        fails_naming(&mocap(&csv, &out, &["--frames", bad]), named);
        assert!(!out.exists(), "{bad}");
    }
}

/// `--marker-set`: a trial whose thorax-front marker is called `Head` fails with the
/// Monarch marker set (naming the missing `T1`) and succeeds with a marker-set TOML that
/// names it; a marker set that does not parse is an error naming its file.
#[test]
fn marker_set_names_the_markers() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = trial();
    let k = t.markers.iter().position(|m| m == "T1").unwrap();
    t.markers[k] = "Head".into();
    let csv = write(dir.path(), "head.csv", write_vicon_csv(&t).as_bytes());
    let out = dir.path().join("out");
    fails_naming(&mocap(&csv, &out, &[]), "T1");
    assert!(!out.exists());
    let set = MarkerSet {
        thorax_front: "Head".into(),
        ..MarkerSet::monarch()
    };
    let set_file = write(dir.path(), "head_set.toml", set.to_toml_string().as_bytes());
    let o = mocap(&csv, &out, &["--marker-set", set_file.to_str().unwrap()]);
    ok(&o);
    assert_eq!(frame_rows(&out), 99);
    let bad = write(dir.path(), "bad_set.toml", b"thorax_front = 3\n");
    let o = mocap(
        &csv,
        &dir.path().join("o2"),
        &["--marker-set", bad.to_str().unwrap()],
    );
    fails_naming(&o, "bad_set.toml");
}

/// `--thorax-frame authors|orthonormal` both run on a clean trial, and change the
/// processing (the authors' frame is not a rotation, so the per-frame table differs); any
/// other value is a usage error of one line.
#[test]
fn thorax_frame_chooses_the_frame() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write(dir.path(), "t.csv", write_vicon_csv(&trial()).as_bytes());
    let mut tables = Vec::new();
    for frame in ["orthonormal", "authors"] {
        let out = dir.path().join(frame);
        ok(&mocap(&csv, &out, &["--thorax-frame", frame]));
        tables.push(std::fs::read_to_string(out.join("frames.csv")).unwrap());
    }
    let default = dir.path().join("default");
    ok(&mocap(&csv, &default, &[]));
    assert_eq!(
        std::fs::read_to_string(default.join("frames.csv")).unwrap(),
        tables[0],
        "orthonormal is the default"
    );
    assert_ne!(tables[0], tables[1]);
    fails_naming(
        &mocap(&csv, &dir.path().join("x"), &["--thorax-frame", "rotated"]),
        "--thorax-frame",
    );
}

/// The Fourier-order flags set the number of harmonics of each fitted series in
/// `kinematics.toml` (the paper's 5, 5, 1, 1, 1 by default), and `--psi-harmonic` the
/// deviation's multiplier.
#[test]
fn fourier_orders_set_the_harmonics_of_the_fits() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write(dir.path(), "t.csv", write_vicon_csv(&trial()).as_bytes());
    let harmonics = |out: &Path| {
        let text = std::fs::read_to_string(out.join("kinematics.toml")).unwrap();
        let spec: toml::Table = toml::from_str(&text).unwrap();
        let wing = &spec["right_wing"];
        let n = |angle: &str| wing[angle]["an_deg"].as_array().unwrap().len();
        let h = wing["psi"]
            .get("harmonic")
            .map_or(1, |h| h.as_integer().unwrap());
        (n("phi"), n("theta"), n("psi"), h)
    };
    let default = dir.path().join("default");
    ok(&mocap(&csv, &default, &[]));
    assert_eq!(harmonics(&default), (5, 5, 1, 2));
    let out = dir.path().join("orders");
    ok(&mocap(
        &csv,
        &out,
        &[
            "--phi-order",
            "3",
            "--theta-order",
            "4",
            "--psi-order",
            "2",
            "--psi-harmonic",
            "1",
            "--thorax-pitch-order",
            "2",
            "--abdomen-pitch-order",
            "2",
        ],
    ));
    assert_eq!(harmonics(&out), (3, 4, 2, 1));
    // An order the 99 frames cannot determine is an error, not a fit.
    let o = mocap(&csv, &dir.path().join("huge"), &["--phi-order", "1000"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(stderr(&o).lines().count(), 1);
}
