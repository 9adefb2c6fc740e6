//! C3D, the motion-capture binary format (c3d.org): a minimal reader and writer for 3D
//! point data behind the crate's own [`Trial`] interface.
//!
//! Why not c3dio: it folds the sign of the residual word into its camera mask, so the
//! "negative residual = gap" rule of the format cannot be applied reliably through it; the
//! point part of the format is small enough to read directly. (c3dio reads our files in the
//! tests, as an independent check of the writer.)
//!
//! Supported: Intel (84), DEC (85) and SGI/MIPS (86) processor types; float data (negative
//! scale) and integer data (16-bit, multiplied by the scale); `POINT:LABELS` (and
//! `LABELS2`), `POINT:RATE`, `POINT:UNITS`, `POINT:SCALE`, `POINT:USED` and
//! `POINT:DATA_START` (the writer adds `POINT:FRAMES`); analog samples interleaved with the points are skipped. A point
//! whose fourth (residual) word is negative is a gap. Coordinates are converted to metres
//! from `POINT:UNITS` (mm if absent).

use std::path::Path;

use crate::{LengthUnit, MocapError, Result, Trial, Vec3};

const BLOCK: usize = 512;

/// Byte order and float format of a C3D file (parameter-section byte 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Processor {
    /// Intel: little-endian, IEEE floats (84).
    Intel,
    /// DEC: little-endian integers, VAX F floats (85).
    Dec,
    /// SGI/MIPS: big-endian, IEEE floats (86).
    Mips,
}

/// Storage of the 3D point samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointFormat {
    /// 32-bit floats in `POINT:UNITS` (negative `POINT:SCALE`).
    Float,
    /// 16-bit integers times `POINT:SCALE`.
    Integer,
}

struct Bytes<'a> {
    data: &'a [u8],
    processor: Processor,
    source: &'a str,
}

impl Bytes<'_> {
    fn err(&self, offset: usize, reason: impl Into<String>) -> MocapError {
        MocapError::Format {
            source_name: self.source.to_string(),
            line: offset,
            reason: format!("byte {offset}: {}", reason.into()),
        }
    }

    fn slice(&self, offset: usize, len: usize) -> Result<&[u8]> {
        offset
            .checked_add(len)
            .and_then(|end| self.data.get(offset..end))
            .ok_or_else(|| MocapError::Truncated {
                source_name: self.source.to_string(),
                line: offset,
                expected: format!("{len} more bytes at byte {offset}"),
            })
    }

    fn u8(&self, offset: usize) -> Result<u8> {
        Ok(self.slice(offset, 1)?[0])
    }

    fn i16(&self, offset: usize) -> Result<i16> {
        let b: [u8; 2] = self.slice(offset, 2)?.try_into().expect("2 bytes");
        Ok(match self.processor {
            Processor::Mips => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        })
    }

    fn u16(&self, offset: usize) -> Result<u16> {
        Ok(self.i16(offset)? as u16)
    }

    fn f32(&self, offset: usize) -> Result<f32> {
        let b: [u8; 4] = self.slice(offset, 4)?.try_into().expect("4 bytes");
        Ok(match self.processor {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Mips => f32::from_be_bytes(b),
            Processor::Dec => {
                // VAX F: the 16-bit halves are swapped relative to IEEE little-endian and
                // the exponent bias is 2 larger (a factor 4).
                if b[1] == 0 && b[0] == 0 {
                    0.0
                } else {
                    f32::from_bits(u32::from_le_bytes([b[2], b[3], b[0], b[1]])) / 4.0
                }
            }
        })
    }
}

/// One parameter: its type code, dimensions and raw data.
struct Parameter {
    kind: i8,
    dims: Vec<usize>,
    data: Vec<u8>,
}

/// Reads a C3D file into a trial.
///
/// # Errors
/// As [`crate::input::read_file`], otherwise as [`parse_c3d`].
pub fn read_c3d(path: &Path) -> Result<Trial> {
    let bytes = crate::input::read_file(path, crate::input::MAX_FILE_BYTES)?;
    parse_c3d(&bytes, &path.display().to_string())
}

/// Parses the bytes of a C3D file; errors give the byte offset in the `line` field.
///
/// # Errors
/// [`MocapError::Format`] naming the byte offset for a file that is not C3D, is
/// truncated, or has parameters out of range; or as [`Trial::new`].
pub fn parse_c3d(data: &[u8], source_name: &str) -> Result<Trial> {
    let mut b = Bytes {
        data,
        processor: Processor::Intel,
        source: source_name,
    };
    if b.u8(1)? != 0x50 {
        return Err(b.err(1, "not a C3D file (the header key byte is not 0x50)"));
    }
    let param_block = b.u8(0)? as usize;
    if param_block == 0 {
        return Err(b.err(0, "parameter section block number is 0"));
    }
    let p0 = (param_block - 1) * BLOCK;
    b.processor = match b.u8(p0 + 3)? {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        other => return Err(b.err(p0 + 3, format!("unknown processor type {other}"))),
    };
    let n_param_blocks = b.u8(p0 + 2)? as usize;
    // Header words.
    let mut n_points = b.u16(2)? as usize;
    let analog_per_frame = b.u16(4)? as usize;
    let first_frame = b.u16(6)? as i64;
    let last_frame = b.u16(8)? as i64;
    let mut scale = b.f32(12)?;
    let mut data_start = b.u16(16)? as usize;
    let mut rate = b.f32(20)?;

    // Parameter section.
    let end = p0 + n_param_blocks.max(1) * BLOCK;
    let params = parse_parameters(&b, p0 + 4, end.min(data.len()))?;
    let get = |group: &str, name: &str| {
        params
            .iter()
            .find(|(g, n, _)| g == group && n == name)
            .map(|x| &x.2)
    };
    let first_float = |p: &Parameter| -> Option<f32> {
        (p.kind == 4 && p.data.len() >= 4).then(|| {
            let sub = Bytes {
                data: &p.data,
                processor: b.processor,
                source: source_name,
            };
            sub.f32(0).unwrap_or(f32::NAN)
        })
    };
    let first_int = |p: &Parameter| -> Option<i64> {
        (p.kind == 2 && p.data.len() >= 2).then(|| {
            let sub = Bytes {
                data: &p.data,
                processor: b.processor,
                source: source_name,
            };
            sub.u16(0).map_or(0, |v| v as i64)
        })
    };
    if let Some(v) = get("POINT", "RATE").and_then(first_float) {
        rate = v;
    }
    if let Some(v) = get("POINT", "SCALE").and_then(first_float) {
        scale = v;
    }
    if let Some(v) = get("POINT", "USED").and_then(first_int) {
        n_points = v as usize;
    }
    if let Some(v) = get("POINT", "DATA_START").and_then(first_int) {
        data_start = v as usize;
    }
    let mut labels = Vec::new();
    for name in ["LABELS", "LABELS2"] {
        if let Some(p) = get("POINT", name) {
            labels.extend(strings(p));
        }
    }
    if labels.len() < n_points {
        return Err(b.err(
            p0,
            format!("{} point labels for {n_points} points", labels.len()),
        ));
    }
    labels.truncate(n_points);
    // `Subject:Marker` labels: one subject per trial, as the CSV reader requires.
    let mut subject: Option<String> = None;
    let mut names = Vec::with_capacity(labels.len());
    for label in labels {
        let (sub, name) = match label.rsplit_once(':') {
            Some((s, n)) => (Some(s.trim().to_string()), n.trim().to_string()),
            None => (None, label),
        };
        match (&subject, sub) {
            (Some(first), Some(other)) if *first != other => {
                return Err(b.err(
                    p0,
                    format!(
                        "POINT:LABELS has markers of two subjects, {first:?} and {other:?} (at {other}:{name}); export one subject per file"
                    ),
                ));
            }
            (None, Some(other)) => subject = Some(other),
            _ => {}
        }
        names.push(name);
    }
    let labels = names;
    let unit = match get("POINT", "UNITS").map(strings) {
        Some(u) if !u.is_empty() => LengthUnit::parse(&u[0])
            .ok_or_else(|| b.err(p0, format!("POINT:UNITS {:?} is not mm, cm or m", u[0])))?,
        _ => LengthUnit::Millimetre,
    };
    let format = if scale < 0.0 {
        PointFormat::Float
    } else {
        PointFormat::Integer
    };
    if !(crate::trial::MIN_RATE..=crate::trial::MAX_RATE).contains(&(rate as f64)) {
        return Err(b.err(
            20,
            format!(
                "point rate {rate} Hz is outside {}..={} Hz (trial::MIN_RATE, MAX_RATE)",
                crate::trial::MIN_RATE,
                crate::trial::MAX_RATE
            ),
        ));
    }
    if data_start == 0 {
        return Err(b.err(16, "data section block number is 0"));
    }
    let n_frames = (last_frame - first_frame + 1).max(0) as usize;
    let word = match format {
        PointFormat::Float => 4,
        PointFormat::Integer => 2,
    };
    let frame_bytes = n_points * 4 * word + analog_per_frame * word;
    let base = (data_start - 1) * BLOCK;
    let needed = base + n_frames * frame_bytes;
    if data.len() < needed {
        return Err(MocapError::Truncated {
            source_name: source_name.to_string(),
            line: data.len(),
            expected: format!("{n_frames} frames of {n_points} points ({needed} bytes in all)"),
        });
    }
    crate::trial::check_size(source_name, n_frames as u64, n_points as u64)?;
    let mut positions = vec![Vec::with_capacity(n_frames); n_points];
    let metres = unit.to_metres();
    let abs_scale = scale.abs() as f64;
    for k in 0..n_frames {
        let frame0 = base + k * frame_bytes;
        for (m, column) in positions.iter_mut().enumerate() {
            let at = frame0 + m * 4 * word;
            let (xyz, residual) = match format {
                PointFormat::Float => (
                    [
                        b.f32(at)? as f64,
                        b.f32(at + 4)? as f64,
                        b.f32(at + 8)? as f64,
                    ],
                    b.f32(at + 12)? as f64,
                ),
                PointFormat::Integer => (
                    [
                        b.i16(at)? as f64 * abs_scale,
                        b.i16(at + 2)? as f64 * abs_scale,
                        b.i16(at + 4)? as f64 * abs_scale,
                    ],
                    b.i16(at + 6)? as f64,
                ),
            };
            if residual < 0.0 {
                column.push(None);
            } else if xyz.iter().all(|c| c.is_finite()) {
                column.push(Some(Vec3::from(xyz) * metres));
            } else {
                return Err(b.err(
                    at,
                    format!(
                        "point {} frame {}: non-finite coordinate",
                        labels[m],
                        first_frame + k as i64
                    ),
                ));
            }
        }
    }
    let mut trial = Trial::new(source_name, rate as f64, first_frame, labels, positions)?;
    trial.subject = subject;
    Ok(trial)
}

/// Character-array parameter as strings (one per column of the first dimension).
fn strings(p: &Parameter) -> Vec<String> {
    if p.kind != -1 {
        return Vec::new();
    }
    let len = p.dims.first().copied().unwrap_or(p.data.len()).max(1);
    p.data
        .chunks(len)
        .map(|c| {
            String::from_utf8_lossy(c)
                .trim_end_matches(['\0', ' '])
                .trim()
                .to_string()
        })
        .collect()
}

/// Walks the group and parameter records from `start` to `end`.
fn parse_parameters(
    b: &Bytes,
    start: usize,
    end: usize,
) -> Result<Vec<(String, String, Parameter)>> {
    let mut groups: Vec<(i16, String)> = Vec::new();
    let mut params: Vec<(i16, String, Parameter)> = Vec::new();
    let mut at = start;
    while at + 2 <= end {
        let name_len = (b.u8(at)? as i8).unsigned_abs() as usize;
        let id = b.u8(at + 1)? as i8 as i16;
        if name_len == 0 || id == 0 {
            break;
        }
        let name = String::from_utf8_lossy(b.slice(at + 2, name_len)?).to_ascii_uppercase();
        let offset_at = at + 2 + name_len;
        let next = b.i16(offset_at)?;
        let body = offset_at + 2;
        if id < 0 {
            groups.push((-id, name));
        } else {
            let kind = b.u8(body)? as i8;
            if !matches!(kind, -1 | 1 | 2 | 4) {
                return Err(b.err(body, format!("parameter {name}: unknown type {kind}")));
            }
            let n_dims = b.u8(body + 1)? as usize;
            let dims: Vec<usize> = (0..n_dims)
                .map(|d| b.u8(body + 2 + d).map(|v| v as usize))
                .collect::<Result<_>>()?;
            // A scalar has no dimensions (the empty product is 1).
            let size = dims
                .iter()
                .try_fold(1usize, |a, &d| a.checked_mul(d))
                .and_then(|c| c.checked_mul(kind.unsigned_abs() as usize))
                .ok_or_else(|| b.err(body, format!("parameter {name}: dimensions overflow")))?;
            let data = b.slice(body + 2 + n_dims, size)?.to_vec();
            params.push((id, name, Parameter { kind, dims, data }));
        }
        if next <= 0 {
            break;
        }
        at = offset_at + next as usize;
    }
    Ok(params
        .into_iter()
        .filter_map(|(id, name, p)| {
            let group = groups.iter().find(|(g, _)| *g == id)?.1.clone();
            Some((group, name, p))
        })
        .collect())
}

/// Writes a trial as an Intel C3D file with its point labels, rate and units (mm), gaps
/// as residual -1. Integer format uses the scale `0.01` mm (so coordinates must stay
/// within +-327 mm); float format stores the millimetres as `f32`.
///
/// # Errors
/// [`MocapError::Output`] for a trial the format cannot hold (no or more than 255
/// markers, frame numbers outside `1..=65535`, integer coordinates out of range, labels
/// too long).
pub fn write_c3d(trial: &Trial, format: PointFormat) -> Result<Vec<u8>> {
    let n = trial.markers.len();
    let frames = trial.n_frames();
    if n == 0
        || n > 255
        || frames == 0
        || trial.first_frame < 1
        || trial.first_frame + frames as i64 - 1 > u16::MAX as i64
    {
        return Err(MocapError::Output {
            what: "C3D".into(),
            reason: format!(
                "{n} points (1..=255), {frames} frames from {} (within 1..=65535)",
                trial.first_frame
            ),
        });
    }
    let scale: f32 = match format {
        PointFormat::Float => -0.01,
        PointFormat::Integer => 0.01,
    };
    // Parameter section.
    let mut p = vec![0x01, 0x50, 0, 84];
    let group = |p: &mut Vec<u8>, name: &str, id: i8| {
        p.push(name.len() as u8);
        p.push(id as u8);
        p.extend(name.as_bytes());
        p.extend(3i16.to_le_bytes()); // next record: past this offset word and the description length
        p.push(0);
    };
    let param = |p: &mut Vec<u8>, name: &str, kind: i8, dims: &[u8], data: &[u8]| {
        p.push(name.len() as u8);
        p.push(1);
        p.extend(name.as_bytes());
        let size = 2 + 2 + dims.len() + data.len() + 1;
        p.extend((size as i16).to_le_bytes());
        p.push(kind as u8);
        p.push(dims.len() as u8);
        p.extend(dims);
        p.extend(data);
        p.push(0);
    };
    group(&mut p, "POINT", -1);
    let label_len = trial
        .markers
        .iter()
        .map(String::len)
        .max()
        .unwrap_or(1)
        .clamp(1, 255);
    let mut labels = Vec::new();
    for m in &trial.markers {
        let mut bytes: Vec<u8> = m.bytes().take(label_len).collect();
        bytes.resize(label_len, b' ');
        labels.extend(bytes);
    }
    // Data starts after the header block and the parameter blocks.
    param(&mut p, "USED", 2, &[], &(n as u16).to_le_bytes());
    param(&mut p, "FRAMES", 2, &[], &(frames as u16).to_le_bytes());
    param(&mut p, "SCALE", 4, &[], &scale.to_le_bytes());
    param(&mut p, "RATE", 4, &[], &(trial.rate as f32).to_le_bytes());
    param(&mut p, "UNITS", -1, &[2], b"mm");
    param(&mut p, "LABELS", -1, &[label_len as u8, n as u8], &labels);
    // The DATA_START record still to come (21 bytes with the terminator) decides the size.
    let param_blocks = (p.len() + 2 + "DATA_START".len() + 2 + 2 + 2 + 1 + 2).div_ceil(BLOCK);
    let data_start = 2 + param_blocks;
    param(
        &mut p,
        "DATA_START",
        2,
        &[],
        &(data_start as u16).to_le_bytes(),
    );
    p.push(0); // end: a record with name length 0
    p.push(0);
    p[2] = param_blocks as u8;
    p.resize(param_blocks * BLOCK, 0);

    let mut header = vec![0u8; BLOCK];
    header[0] = 2;
    header[1] = 0x50;
    let put16 =
        |h: &mut Vec<u8>, at: usize, v: u16| h[at..at + 2].copy_from_slice(&v.to_le_bytes());
    put16(&mut header, 2, n as u16);
    put16(&mut header, 4, 0);
    put16(&mut header, 6, trial.first_frame as u16);
    put16(
        &mut header,
        8,
        (trial.first_frame + frames as i64 - 1) as u16,
    );
    put16(&mut header, 10, 0);
    header[12..16].copy_from_slice(&scale.to_le_bytes());
    put16(&mut header, 16, data_start as u16);
    put16(&mut header, 18, 0);
    header[20..24].copy_from_slice(&(trial.rate as f32).to_le_bytes());

    let mut out = header;
    out.extend(p);
    for k in 0..frames {
        for column in &trial.positions {
            match (column[k], format) {
                (Some(v), PointFormat::Float) => {
                    for c in v.iter() {
                        out.extend(((c * 1e3) as f32).to_le_bytes());
                    }
                    out.extend(0f32.to_le_bytes());
                }
                (Some(v), PointFormat::Integer) => {
                    for c in v.iter() {
                        let q = (c * 1e3 / scale as f64).round();
                        if q.abs() > i16::MAX as f64 {
                            return Err(MocapError::Output {
                                what: "C3D".into(),
                                reason: format!("coordinate {} m exceeds the integer range", c),
                            });
                        }
                        out.extend((q as i16).to_le_bytes());
                    }
                    out.extend(0i16.to_le_bytes());
                }
                (None, PointFormat::Float) => {
                    out.extend([0u8; 12]);
                    out.extend((-1f32).to_le_bytes());
                }
                (None, PointFormat::Integer) => {
                    out.extend([0u8; 6]);
                    out.extend((-1i16).to_le_bytes());
                }
            }
        }
    }
    out.resize(out.len().div_ceil(BLOCK) * BLOCK, 0);
    Ok(out)
}
