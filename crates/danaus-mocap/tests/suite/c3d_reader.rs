//! The C3D reader and writer: round trips in float and integer format, gaps as negative
//! residuals, an independent read of our files by c3dio, byte-level checks of the layout
//! against the format description, and truncated or foreign input.

use danaus_mocap::c3d::{PointFormat, parse_c3d, write_c3d};
use danaus_mocap::synthetic::{SyntheticGap, SyntheticSpec, generate_trial};
use danaus_mocap::{MocapError, Trial};

fn trial() -> Trial {
    let mut spec = SyntheticSpec::monarch();
    spec.n_frames = 30;
    spec.lab_origin = danaus_mocap::Vec3::new(0.05, -0.02, 0.1);
    spec.gaps = vec![SyntheticGap {
        marker: "RW3".into(),
        start: 4,
        len: 3,
    }];
    generate_trial(&spec).unwrap()
}

fn compare(a: &Trial, b: &Trial, tol: f64) {
    assert_eq!(a.markers, b.markers);
    assert_eq!((a.first_frame, a.n_frames()), (b.first_frame, b.n_frames()));
    assert!((a.rate - b.rate).abs() < 1e-9);
    for (x, y) in a
        .positions
        .iter()
        .flatten()
        .zip(b.positions.iter().flatten())
    {
        match (x, y) {
            (Some(x), Some(y)) => assert!((x - y).amax() <= tol, "{x:?} vs {y:?}"),
            (None, None) => {}
            _ => panic!("gap mismatch"),
        }
    }
}

#[test]
fn float_and_integer_round_trips_keep_labels_rate_and_gaps() {
    let t = trial();
    // f32 millimetres: relative 6e-8 of coordinates up to ~0.2 m.
    let back = parse_c3d(&write_c3d(&t, PointFormat::Float).unwrap(), "f.c3d").unwrap();
    compare(&back, &t, 1e-7);
    assert_eq!(back.marker("RW3").unwrap()[5], None);
    // Integers of 0.01 mm: half a step of error.
    let back = parse_c3d(&write_c3d(&t, PointFormat::Integer).unwrap(), "i.c3d").unwrap();
    compare(&back, &t, 0.5e-5 + 1e-12);
}

#[test]
fn the_written_layout_follows_the_format_description() {
    let t = trial();
    let bytes = write_c3d(&t, PointFormat::Float).unwrap();
    assert_eq!(bytes.len() % 512, 0);
    assert_eq!((bytes[0], bytes[1]), (2, 0x50));
    assert_eq!(
        u16::from_le_bytes([bytes[2], bytes[3]]) as usize,
        t.markers.len()
    );
    assert_eq!(u16::from_le_bytes([bytes[6], bytes[7]]), 48);
    assert_eq!(u16::from_le_bytes([bytes[8], bytes[9]]), 48 + 29);
    assert!(f32::from_le_bytes(bytes[12..16].try_into().unwrap()) < 0.0);
    assert_eq!(f32::from_le_bytes(bytes[20..24].try_into().unwrap()), 200.0);
    assert_eq!(bytes[512 + 1], 0x50);
    assert_eq!(bytes[512 + 3], 84);
    // First point of the first frame: T1's x in mm as f32.
    let start = (u16::from_le_bytes([bytes[16], bytes[17]]) as usize - 1) * 512;
    let x = f32::from_le_bytes(bytes[start..start + 4].try_into().unwrap());
    assert!((x as f64 - t.positions[0][0].unwrap().x * 1e3).abs() < 1e-4);
}

#[test]
fn c3dio_reads_our_files_the_same_way() {
    let t = trial();
    for format in [PointFormat::Float, PointFormat::Integer] {
        let bytes = write_c3d(&t, format).unwrap();
        let other = c3dio::C3d::from_bytes(&bytes).expect("c3dio parses the file");
        assert_eq!(other.points.labels, t.markers);
        assert_eq!(other.points.frame_rate, 200.0);
        let (rows, cols) = (other.points.points.rows(), other.points.points.cols());
        assert_eq!((rows, cols), (t.n_frames(), t.markers.len()));
        for k in 0..rows {
            for m in 0..cols {
                let p = other.points.points[(k, m)];
                if let Some(v) = t.positions[m][k] {
                    for a in 0..3 {
                        assert!(
                            (p.point[a] as f64 - v[a] * 1e3).abs() < 2e-2,
                            "{format:?} frame {k} marker {m}"
                        );
                    }
                } else {
                    assert!(
                        p.residual < 0.0,
                        "{format:?}: gap read with residual {}",
                        p.residual
                    );
                }
            }
        }
    }
}

#[test]
fn dec_and_mips_encodings_read_the_same_values() {
    let t = trial();
    let intel = write_c3d(&t, PointFormat::Float).unwrap();
    // Re-encode the whole file for SGI/MIPS (big-endian) and DEC (VAX F floats).
    let param = 512;
    let data = (u16::from_le_bytes([intel[16], intel[17]]) as usize - 1) * 512;
    let n_words = t.markers.len() * 4 * t.n_frames();
    let reencode =
        |f32_to: &dyn Fn(f32) -> [u8; 4], i16_to: &dyn Fn(i16) -> [u8; 2], proc_code: u8| {
            let mut b = intel.clone();
            for at in [2usize, 4, 6, 8, 10, 16, 18] {
                let v = i16::from_le_bytes([intel[at], intel[at + 1]]);
                b[at..at + 2].copy_from_slice(&i16_to(v));
            }
            for at in [12usize, 20] {
                let v = f32::from_le_bytes(intel[at..at + 4].try_into().unwrap());
                b[at..at + 4].copy_from_slice(&f32_to(v));
            }
            b[param + 3] = proc_code;
            // Parameter records: offsets and numeric data.
            let mut at = param + 4;
            loop {
                let name_len = intel[at] as usize;
                if name_len == 0 {
                    break;
                }
                let id = intel[at + 1] as i8;
                let off_at = at + 2 + name_len;
                let next = i16::from_le_bytes([intel[off_at], intel[off_at + 1]]);
                b[off_at..off_at + 2].copy_from_slice(&i16_to(next));
                if id > 0 {
                    let kind = intel[off_at + 2] as i8;
                    let nd = intel[off_at + 3] as usize;
                    let d0 = off_at + 4 + nd;
                    match kind {
                        2 => {
                            let v = i16::from_le_bytes([intel[d0], intel[d0 + 1]]);
                            b[d0..d0 + 2].copy_from_slice(&i16_to(v));
                        }
                        4 => {
                            let v = f32::from_le_bytes(intel[d0..d0 + 4].try_into().unwrap());
                            b[d0..d0 + 4].copy_from_slice(&f32_to(v));
                        }
                        _ => {}
                    }
                }
                at = off_at + next as usize;
            }
            for w in 0..n_words {
                let at = data + 4 * w;
                let v = f32::from_le_bytes(intel[at..at + 4].try_into().unwrap());
                b[at..at + 4].copy_from_slice(&f32_to(v));
            }
            b
        };
    let mips = reencode(&|v| v.to_be_bytes(), &|v| v.to_be_bytes(), 86);
    compare(
        &parse_c3d(&mips, "mips.c3d").unwrap(),
        &parse_c3d(&intel, "intel.c3d").unwrap(),
        0.0,
    );
    let vax = |v: f32| {
        if v == 0.0 {
            return [0u8; 4];
        }
        let b = (v * 4.0).to_le_bytes();
        [b[2], b[3], b[0], b[1]]
    };
    let dec = reencode(&vax, &|v| v.to_le_bytes(), 85);
    compare(
        &parse_c3d(&dec, "dec.c3d").unwrap(),
        &parse_c3d(&intel, "intel.c3d").unwrap(),
        0.0,
    );
}

#[test]
fn truncated_and_foreign_files_are_errors() {
    let bytes = write_c3d(&trial(), PointFormat::Float).unwrap();
    assert!(matches!(
        parse_c3d(&bytes[..bytes.len() / 2], "cut.c3d"),
        Err(MocapError::Truncated { .. })
    ));
    assert!(matches!(
        parse_c3d(&bytes[..100], "cut.c3d"),
        Err(MocapError::Truncated { .. })
    ));
    assert!(matches!(
        parse_c3d(b"Trajectories,,,", "csv.c3d"),
        Err(MocapError::Format { .. })
    ));
    let mut bad = bytes.clone();
    bad[512 + 3] = 99;
    assert!(matches!(
        parse_c3d(&bad, "p.c3d"),
        Err(MocapError::Format { .. })
    ));
    for cut in (0..bytes.len()).step_by(97) {
        let _ = parse_c3d(&bytes[..cut], "any.c3d");
    }
}
