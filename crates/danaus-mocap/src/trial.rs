//! The trial model: marker labels, sampling rate, frame numbers and positions (metres, lab
//! frame) with gaps as `None`, so no NaN ever stands for a missing sample.

use crate::{MocapError, Result, Vec3};

/// The largest coordinate magnitude accepted (m). Capture volumes are metres across; a
/// kilometre leaves room for any lab origin while keeping every sum of squares in the
/// pipeline (wing-plane scatter, stroke-plane fit) about 1e290 below `f64::MAX`.
pub const MAX_COORDINATE: f64 = 1e3;

/// The lowest sampling rate accepted (Hz). A trial samples a wingbeat of about 10 Hz
/// (Monarch) many times per period; 1 Hz leaves room for any slow recording of a body's
/// path while refusing a rate such as `1e-300` Hz, which is a misread.
pub const MIN_RATE: f64 = 1.0;

/// The highest sampling rate accepted (Hz). Motion-capture cameras record at up to a few
/// kHz (and high-speed video at tens of kHz); 100 kHz refuses a rate such as `1e30` Hz.
pub const MAX_RATE: f64 = 1e5;

/// The most frames a trial may span, from its first to its last frame number (gaps
/// included): 500 000, 41 minutes at 200 Hz, where one wingbeat trial lasts seconds.
/// With [`MAX_SAMPLES`] it bounds the memory of reading and processing a trial (the
/// pipeline keeps about 1 KB per frame, 0.5 GB at this limit).
pub const MAX_FRAMES: usize = 500_000;

/// The most marker samples (markers times frames, gaps included) a trial may hold:
/// 6 million, 12 markers for [`MAX_FRAMES`] frames (each sample takes 32 bytes, and the
/// pipeline holds two copies: 0.4 GB).
pub const MAX_SAMPLES: usize = 6_000_000;

/// Checks a trial's size against [`MAX_FRAMES`] and [`MAX_SAMPLES`] before anything of
/// that size is allocated.
///
/// # Errors
/// [`MocapError::TooLarge`] naming `source_name` and the limit.
pub fn check_size(source_name: &str, frames: u64, markers: u64) -> Result<()> {
    let too_large = |what: &str, limit: usize| MocapError::TooLarge {
        source_name: source_name.to_string(),
        what: what.to_string(),
        limit,
    };
    if frames > MAX_FRAMES as u64 {
        return Err(too_large(
            &format!("frames ({frames} from the first to the last frame number)"),
            MAX_FRAMES,
        ));
    }
    if frames.saturating_mul(markers) > MAX_SAMPLES as u64 {
        return Err(too_large(
            &format!("marker samples ({markers} markers x {frames} frames)"),
            MAX_SAMPLES,
        ));
    }
    Ok(())
}

/// Checks a sampling rate (Hz) against [`MIN_RATE`]..=[`MAX_RATE`].
///
/// # Errors
/// [`MocapError::Format`] (line 0) naming `source_name`, the rate and the range.
pub fn check_rate(source_name: &str, rate: f64) -> Result<()> {
    if !(MIN_RATE..=MAX_RATE).contains(&rate) {
        return Err(MocapError::Format {
            source_name: source_name.to_string(),
            line: 0,
            reason: format!(
                "sampling rate {rate} Hz is outside {MIN_RATE}..={MAX_RATE} Hz (trial::MIN_RATE, MAX_RATE)"
            ),
        });
    }
    Ok(())
}

/// Length unit of a coordinate column, as the file's units row names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres (`mm`), the VICON default.
    Millimetre,
    /// Centimetres (`cm`).
    Centimetre,
    /// Metres (`m`).
    Metre,
}

impl LengthUnit {
    /// Parses a units cell (`mm`, `cm`, `m`, case-insensitive, surrounding blanks ignored).
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim().to_ascii_lowercase().as_str() {
            "mm" => Some(Self::Millimetre),
            "cm" => Some(Self::Centimetre),
            "m" => Some(Self::Metre),
            _ => None,
        }
    }

    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            Self::Millimetre => 1e-3,
            Self::Centimetre => 1e-2,
            Self::Metre => 1.0,
        }
    }
}

/// One recorded (or synthetic) trial: `positions[m][k]` is marker `m` in frame `k`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Where the trial came from (file name), for error messages.
    pub source: String,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// VICON frame number of the first sample; sample `k` is frame `first_frame + k`.
    pub first_frame: i64,
    /// Marker labels with any `Subject:` prefix removed, in file order, unique.
    pub markers: Vec<String>,
    /// The subject name from a `Subject:Marker` prefix, if the file had one.
    pub subject: Option<String>,
    /// Marker positions in metres in the lab (capture-volume) frame; `None` is a gap.
    pub positions: Vec<Vec<Option<Vec3>>>,
    /// Non-fatal oddities met while reading (e.g. a dropped trailing partial line). They are
    /// carried into [`crate::ProcessedTrial::warnings`]; `PipelineOptions::strict` turns
    /// them into errors.
    pub warnings: Vec<String>,
}

impl Trial {
    /// Builds a trial and checks its invariants: a rate within [`MIN_RATE`]..=[`MAX_RATE`],
    /// unique non-empty labels, one position column per marker of equal length, at most
    /// [`MAX_FRAMES`] frames and [`MAX_SAMPLES`] samples, finite coordinates within
    /// [`MAX_COORDINATE`].
    ///
    /// # Errors
    /// [`MocapError::Format`] (line 0) naming the broken invariant,
    /// [`MocapError::TooLarge`], or [`MocapError::DuplicateMarker`].
    pub fn new(
        source: impl Into<String>,
        rate: f64,
        first_frame: i64,
        markers: Vec<String>,
        positions: Vec<Vec<Option<Vec3>>>,
    ) -> Result<Self> {
        let source = source.into();
        let bad = |reason: String| MocapError::Format {
            source_name: source.clone(),
            line: 0,
            reason,
        };
        check_rate(&source, rate)?;
        if markers.len() != positions.len() {
            return Err(bad(format!(
                "{} marker labels but {} position columns",
                markers.len(),
                positions.len()
            )));
        }
        let mut seen = std::collections::HashSet::with_capacity(markers.len());
        for (i, name) in markers.iter().enumerate() {
            if name.is_empty() {
                return Err(bad(format!("marker {} has an empty label", i + 1)));
            }
            if !seen.insert(name.as_str()) {
                return Err(MocapError::DuplicateMarker {
                    source_name: source.clone(),
                    line: 0,
                    name: name.clone(),
                });
            }
        }
        let n = positions.first().map_or(0, Vec::len);
        check_size(&source, n as u64, markers.len() as u64)?;
        for (name, column) in markers.iter().zip(&positions) {
            if column.len() != n {
                return Err(bad(format!(
                    "marker {name} has {} frames, expected {n}",
                    column.len()
                )));
            }
            if let Some(k) = column
                .iter()
                .position(|p| p.is_some_and(|v| !v.iter().all(|c| c.abs() <= MAX_COORDINATE)))
            {
                return Err(bad(format!(
                    "marker {name} frame {}: coordinate {:?} m is not finite or beyond {} m",
                    first_frame + k as i64,
                    column[k].map(|v| [v.x, v.y, v.z]),
                    MAX_COORDINATE
                )));
            }
        }
        Ok(Self {
            source,
            rate,
            first_frame,
            markers,
            subject: None,
            positions,
            warnings: Vec::new(),
        })
    }

    /// Number of frames (samples).
    pub fn n_frames(&self) -> usize {
        self.positions.first().map_or(0, Vec::len)
    }

    /// Index of a marker label, if present.
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m == name)
    }

    /// The position column of a marker, if present.
    pub fn marker(&self, name: &str) -> Option<&[Option<Vec3>]> {
        self.marker_index(name)
            .map(|i| self.positions[i].as_slice())
    }

    /// Time of sample `k` (s), zero at the first sample.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 / self.rate
    }

    /// VICON frame number of sample `k`.
    pub fn frame_number(&self, k: usize) -> i64 {
        self.first_frame + k as i64
    }

    /// Number of gap samples over all markers.
    pub fn gap_count(&self) -> usize {
        self.positions
            .iter()
            .flatten()
            .filter(|p| p.is_none())
            .count()
    }
}
