//! The trial model: marker labels, sampling rate, frame numbers and positions (metres, lab
//! frame) with gaps as `None`, so no NaN ever stands for a missing sample.

use crate::{MocapError, Result, Vec3};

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
    /// Builds a trial and checks its invariants: a positive finite rate, unique non-empty
    /// labels, one position column per marker of equal length, finite coordinates within
    /// [`crate::vicon_csv::MAX_COORDINATE`].
    ///
    /// # Errors
    /// [`MocapError::Format`] (line 0) naming the broken invariant, or
    /// [`MocapError::DuplicateMarker`].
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
        if !(rate.is_finite() && rate > 0.0) {
            return Err(bad(format!("sampling rate {rate} is not positive")));
        }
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
        for (name, column) in markers.iter().zip(&positions) {
            if column.len() != n {
                return Err(bad(format!(
                    "marker {name} has {} frames, expected {n}",
                    column.len()
                )));
            }
            if let Some(k) = column.iter().position(|p| {
                p.is_some_and(|v| {
                    !v.iter()
                        .all(|c| c.abs() <= crate::vicon_csv::MAX_COORDINATE)
                })
            }) {
                return Err(bad(format!(
                    "marker {name} frame {}: coordinate {:?} m is not finite or beyond {} m",
                    first_frame + k as i64,
                    column[k].map(|v| [v.x, v.y, v.z]),
                    crate::vicon_csv::MAX_COORDINATE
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
