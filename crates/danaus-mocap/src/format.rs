//! Which reader a trial file needs, decided from its content (the extension only
//! confirms): a C3D header, the zip signature of an .xlsx workbook, or a CSV text.

use std::path::Path;

use crate::{MocapError, Result, Trial, parse_c3d, parse_vicon_csv, parse_vicon_xlsx};

/// The trial file formats danaus-mocap reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialFormat {
    /// VICON Nexus Trajectories CSV ([`crate::vicon_csv`]).
    ViconCsv,
    /// The same table as an Excel workbook ([`crate::xlsx`], first sheet).
    Xlsx,
    /// C3D point data ([`crate::c3d`]).
    C3d,
}

impl TrialFormat {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::ViconCsv => "csv",
            Self::Xlsx => "xlsx",
            Self::C3d => "c3d",
        }
    }

    /// The format whose signature `bytes` start with, if any.
    ///
    /// - xlsx: a zip archive, `PK\x03\x04`;
    /// - C3D: the header key `0x50` in byte 2, and binary content (a control byte other
    ///   than tab, CR, LF) within the 512-byte header, so a text whose second letter is
    ///   `P` is not taken for C3D;
    /// - CSV: text, no control byte other than tab, CR, LF in the first 8 KiB.
    pub fn detect(bytes: &[u8]) -> Option<Self> {
        let binary = |b: &u8| *b < 0x20 && !matches!(*b, b'\t' | b'\r' | b'\n');
        if bytes.starts_with(b"PK\x03\x04") {
            Some(Self::Xlsx)
        } else if bytes.len() >= 2
            && bytes[1] == 0x50
            && bytes[..bytes.len().min(512)].iter().any(binary)
        {
            Some(Self::C3d)
        } else if !bytes.is_empty() && !bytes[..bytes.len().min(8192)].iter().any(binary) {
            Some(Self::ViconCsv)
        } else {
            None
        }
    }
}

/// Parses a trial of the format its content shows ([`TrialFormat::detect`]).
///
/// # Errors
/// [`MocapError::Format`] (line 0) for content of no known format, otherwise the chosen
/// reader's errors.
pub fn parse_trial(bytes: &[u8], source_name: &str) -> Result<(TrialFormat, Trial)> {
    let format = TrialFormat::detect(bytes).ok_or_else(|| MocapError::Format {
        source_name: source_name.to_string(),
        line: 0,
        reason: "not a trial: neither a C3D header, an .xlsx (zip) archive nor a CSV text".into(),
    })?;
    let trial = match format {
        TrialFormat::ViconCsv => parse_vicon_csv(&String::from_utf8_lossy(bytes), source_name)?,
        TrialFormat::Xlsx => parse_vicon_xlsx(bytes, source_name, None)?,
        TrialFormat::C3d => parse_c3d(bytes, source_name)?,
    };
    Ok((format, trial))
}

/// Reads a trial file of any of the three formats, decided from its content; an extension
/// that disagrees with the content is recorded in [`Trial::warnings`].
///
/// ```
/// use danaus_mocap::c3d::{PointFormat, write_c3d};
/// use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
///
/// let trial = generate_trial(&SyntheticSpec::monarch())?;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("trial_196.c3d");
/// std::fs::write(&path, write_c3d(&trial, PointFormat::Float)?).unwrap();
/// let back = danaus_mocap::read_trial(&path)?; // a C3D file: found by its header
/// assert_eq!((back.markers.len(), back.n_frames()), (12, 99));
/// assert!(back.warnings.is_empty());
/// # Ok::<(), danaus_mocap::MocapError>(())
/// ```
///
/// # Errors
/// As [`crate::input::read_file`] ([`MocapError::Io`], [`MocapError::NotAFile`] for a
/// directory, device or FIFO, [`MocapError::TooLarge`] past
/// [`crate::input::MAX_FILE_BYTES`]), otherwise as [`parse_trial`].
pub fn read_trial(path: &Path) -> Result<Trial> {
    let bytes = crate::input::read_file(path, crate::input::MAX_FILE_BYTES)?;
    let (format, mut trial) = parse_trial(&bytes, &path.display().to_string())?;
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if let Some(ext) = extension
        && ext != format.extension()
    {
        trial.warnings.push(format!(
            "the extension is .{ext} but the content is {}; read as {}",
            format.extension(),
            format.extension()
        ));
    }
    Ok(trial)
}
