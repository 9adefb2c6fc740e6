//! Format detection from content, and the C3D writer/reader round trip as a property.

use danaus_mocap::c3d::{PointFormat, parse_c3d, write_c3d};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{
    MocapError, Trial, TrialFormat, Vec3, parse_trial, read_trial, write_vicon_csv,
};
use proptest::prelude::*;

#[test]
fn read_trial_tells_the_formats_apart_by_content() {
    let mut spec = SyntheticSpec::monarch();
    spec.n_frames = 8;
    let trial = generate_trial(&spec).unwrap();
    let csv = write_vicon_csv(&trial);
    let c3d = write_c3d(&trial, PointFormat::Float).unwrap();
    assert_eq!(
        TrialFormat::detect(csv.as_bytes()),
        Some(TrialFormat::ViconCsv)
    );
    assert_eq!(TrialFormat::detect(&c3d), Some(TrialFormat::C3d));
    assert_eq!(
        TrialFormat::detect(b"PK\x03\x04rest"),
        Some(TrialFormat::Xlsx)
    );
    // A text whose second byte is the C3D key 'P' is still a text.
    assert_eq!(
        TrialFormat::detect(b"XPos,Y\n1,2\n"),
        Some(TrialFormat::ViconCsv)
    );
    assert_eq!(TrialFormat::detect(b"\x7fELF\x02\x01\x01\x00"), None);
    assert_eq!(TrialFormat::detect(b""), None);
    assert!(matches!(
        parse_trial(b"\x00\x01\x02", "junk.bin"),
        Err(MocapError::Format { line: 0, .. })
    ));
    // Content decides; a disagreeing extension is a warning.
    let dir = tempfile::tempdir().unwrap();
    let wrong = dir.path().join("trial.csv");
    std::fs::write(&wrong, &c3d).unwrap();
    let back = read_trial(&wrong).unwrap();
    assert_eq!(back.markers, trial.markers);
    assert!(
        back.warnings.iter().any(|w| w.contains(".csv")),
        "{:?}",
        back.warnings
    );
    let right = dir.path().join("trial.C3D");
    std::fs::write(&right, &c3d).unwrap();
    assert!(read_trial(&right).unwrap().warnings.is_empty());
    let none = dir.path().join("trial.txt");
    std::fs::write(&none, csv).unwrap();
    assert_eq!(read_trial(&none).unwrap().n_frames(), 8);
}

/// Random trials within the integer format's range (+-327 mm at 0.01 mm): 1-6 markers,
/// 1-12 frames, gaps, any first frame and rate.
fn trial_strategy() -> impl Strategy<Value = Trial> {
    (
        1usize..7,
        1usize..13,
        1i64..60_000,
        prop::sample::select(vec![50.0, 100.0, 200.0, 1000.0]),
        any::<u64>(),
    )
        .prop_map(|(markers, frames, first, rate, seed)| {
            let mut x = seed;
            let mut next = move || {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut coordinate = move || 0.6 * (next() - 0.5);
            let positions = (0..markers)
                .map(|_| {
                    (0..frames)
                        .map(|_| {
                            let present = coordinate() > -0.06;
                            present.then(|| Vec3::new(coordinate(), coordinate(), coordinate()))
                        })
                        .collect()
                })
                .collect();
            let names = (0..markers).map(|m| format!("M{m}")).collect();
            Trial::new("p", rate, first, names, positions).unwrap()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Float: f32 millimetres of coordinates up to 0.3 m, relative 6e-8, so 2e-8 m; the
    /// bound 1e-7 m. Integer: half of the 0.01 mm step, 5e-6 m (plus rounding).
    #[test]
    fn c3d_writer_and_reader_round_trip(trial in trial_strategy()) {
        for (format, tol) in [(PointFormat::Float, 1e-7), (PointFormat::Integer, 5e-6 + 1e-12)] {
            let back = parse_c3d(&write_c3d(&trial, format).unwrap(), "p.c3d").unwrap();
            prop_assert_eq!(&back.markers, &trial.markers);
            prop_assert_eq!(back.first_frame, trial.first_frame);
            prop_assert_eq!(back.n_frames(), trial.n_frames());
            prop_assert!((back.rate - trial.rate).abs() < 1e-9 * trial.rate);
            for (a, b) in back.positions.iter().flatten().zip(trial.positions.iter().flatten()) {
                match (a, b) {
                    (Some(a), Some(b)) => prop_assert!((a - b).amax() <= tol, "{:?} {:?}", a, b),
                    (None, None) => {}
                    _ => prop_assert!(false, "gap mismatch"),
                }
            }
        }
    }

    /// Any byte changed and any cut of a valid file: a trial or a typed error, no panic.
    #[test]
    fn c3d_reader_never_panics_on_mangled_input(
        trial in trial_strategy(),
        at in any::<prop::sample::Index>(),
        byte in any::<u8>(),
        cut in any::<prop::sample::Index>(),
    ) {
        let mut bytes = write_c3d(&trial, PointFormat::Float).unwrap();
        let i = at.index(bytes.len());
        bytes[i] = byte;
        let _ = parse_c3d(&bytes, "m.c3d");
        let _ = parse_c3d(&bytes[..cut.index(bytes.len())], "m.c3d");
    }
}
