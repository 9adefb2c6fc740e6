use std::path::PathBuf;

use thiserror::Error;

/// Errors of the morphology model: every variant names the offending field (a dotted TOML
/// path such as `wing.planform.r[3]` when the data came from a file) and the cause.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MorphologyError {
    /// A mass, length, density or similar quantity that must be positive is not.
    #[error("{field}: must be positive, got {value}")]
    NonPositive {
        /// The field.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A table the morphology carries for another layer (`[aero]`) does not read as that
    /// layer's type.
    #[error("[{section}]: {message}")]
    Section {
        /// The table's key (`aero`).
        section: String,
        /// The deserializer's message (key and cause).
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("{field}: must be finite, got {value}")]
    NotFinite {
        /// The field.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A value lies outside its admissible range.
    #[error("{field}: {reason} (got {value})")]
    OutOfRange {
        /// The field.
        field: String,
        /// The value found.
        value: f64,
        /// What the admissible range is.
        reason: String,
    },
    /// Spanwise sample positions do not increase strictly.
    #[error(
        "{field}: span positions must increase strictly, but r[{index}] = {value} follows {previous}"
    )]
    NonMonotonic {
        /// The field.
        field: String,
        /// Index of the first offending sample.
        index: usize,
        /// The sample before it.
        previous: f64,
        /// The offending sample.
        value: f64,
    },
    /// Two sample columns have different lengths.
    #[error("{field}: has {found} samples but r has {expected}")]
    LengthMismatch {
        /// The field.
        field: String,
        /// Number of span positions.
        expected: usize,
        /// Number of values in this column.
        found: usize,
    },
    /// Fewer samples than a polynomial of the requested order needs.
    #[error(
        "{field}: {samples} samples cannot determine a polynomial of order {order} (needs at least {needed})"
    )]
    TooFewSamples {
        /// The field.
        field: String,
        /// Samples given.
        samples: usize,
        /// Requested polynomial order.
        order: usize,
        /// Samples needed (`order + 1`).
        needed: usize,
    },
    /// The least-squares problem is rank deficient (repeated abscissae).
    #[error("{field}: the least-squares fit of order {order} is rank deficient")]
    RankDeficient {
        /// The field.
        field: String,
        /// Requested polynomial order.
        order: usize,
    },
    /// The chord `c = c_LE - c_TE` is negative somewhere inside the span.
    #[error("{field}: the chord c_LE - c_TE is negative ({chord} m) at r = {r} m inside the span")]
    NegativeChord {
        /// The field.
        field: String,
        /// Span position (m).
        r: f64,
        /// Chord there (m).
        chord: f64,
    },
    /// A closed contour has fewer points than a polygon needs or more than the
    /// self-intersection check accepts.
    #[error("{field}: a closed contour needs {min} to {max} points, got {points}")]
    PointCount {
        /// The field (`points`).
        field: String,
        /// Points given.
        points: usize,
        /// The fewest points accepted (3).
        min: usize,
        /// The most points accepted.
        max: usize,
    },
    /// A point of a closed contour repeats its predecessor (an edge of zero length; the
    /// contour is closed implicitly, so the first point is not repeated at the end).
    #[error(
        "{field}: points[{index}] repeats points[{previous}] (an edge of zero length; the contour closes itself, do not repeat the first point)"
    )]
    RepeatedPoint {
        /// The field (`points`).
        field: String,
        /// Index of the repeated point.
        index: usize,
        /// Index of the point it repeats.
        previous: usize,
    },
    /// Two edges of a closed contour cross, touch or overlap (edge `i` runs from
    /// `points[i]` to `points[i + 1]`, the last back to `points[0]`).
    #[error(
        "{field}: the contour intersects itself: edge {edge} (from points[{edge}]) meets edge {other} (from points[{other}])"
    )]
    SelfIntersection {
        /// The field (`points`).
        field: String,
        /// The first edge.
        edge: usize,
        /// The edge it meets.
        other: usize,
    },
    /// A line of constant span position meets the contour in more than one interval, so
    /// the chord c(r) of the blade-element strips is not defined.
    #[error(
        "{field}: the contour is not span-monotone: at points[{index}] (r = {r} m) the span position turns back a second time, so a line r = const crosses the wing more than once"
    )]
    NotSpanMonotone {
        /// The field (`points`).
        field: String,
        /// The vertex where the span direction reverses a second time.
        index: usize,
        /// Its span position (m).
        r: f64,
    },
    /// A TOML document could not be parsed (syntax, type, missing or unknown key).
    #[error("{}: {message}", path.as_ref().map(|p| p.display().to_string()).unwrap_or_else(|| "<toml>".to_string()))]
    Toml {
        /// The file, if it came from one.
        path: Option<PathBuf>,
        /// The parser's message, which carries the line, column and key.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system message.
        message: String,
    },
}

impl MorphologyError {
    /// The same error with `prefix.` put in front of its field name (for errors raised by
    /// a sub-object while an enclosing one is being built). File errors are returned as is.
    pub fn in_field(self, prefix: &str) -> Self {
        let join = |f: String| {
            if f.is_empty() {
                prefix.to_string()
            } else {
                format!("{prefix}.{f}")
            }
        };
        use MorphologyError::*;
        match self {
            NonPositive { field, value } => NonPositive {
                field: join(field),
                value,
            },
            NotFinite { field, value } => NotFinite {
                field: join(field),
                value,
            },
            OutOfRange {
                field,
                value,
                reason,
            } => OutOfRange {
                field: join(field),
                value,
                reason,
            },
            NonMonotonic {
                field,
                index,
                previous,
                value,
            } => NonMonotonic {
                field: join(field),
                index,
                previous,
                value,
            },
            LengthMismatch {
                field,
                expected,
                found,
            } => LengthMismatch {
                field: join(field),
                expected,
                found,
            },
            TooFewSamples {
                field,
                samples,
                order,
                needed,
            } => TooFewSamples {
                field: join(field),
                samples,
                order,
                needed,
            },
            RankDeficient { field, order } => RankDeficient {
                field: join(field),
                order,
            },
            NegativeChord { field, r, chord } => NegativeChord {
                field: join(field),
                r,
                chord,
            },
            PointCount {
                field,
                points,
                min,
                max,
            } => PointCount {
                field: join(field),
                points,
                min,
                max,
            },
            RepeatedPoint {
                field,
                index,
                previous,
            } => RepeatedPoint {
                field: join(field),
                index,
                previous,
            },
            SelfIntersection { field, edge, other } => SelfIntersection {
                field: join(field),
                edge,
                other,
            },
            NotSpanMonotone { field, index, r } => NotSpanMonotone {
                field: join(field),
                index,
                r,
            },
            other @ (Toml { .. } | Io { .. } | Section { .. }) => other,
        }
    }

    /// The field the error names, if it names one.
    pub fn field(&self) -> Option<&str> {
        use MorphologyError::*;
        match self {
            NonPositive { field, .. }
            | NotFinite { field, .. }
            | OutOfRange { field, .. }
            | NonMonotonic { field, .. }
            | LengthMismatch { field, .. }
            | TooFewSamples { field, .. }
            | RankDeficient { field, .. }
            | NegativeChord { field, .. }
            | PointCount { field, .. }
            | RepeatedPoint { field, .. }
            | SelfIntersection { field, .. }
            | NotSpanMonotone { field, .. } => Some(field),
            Section { section, .. } => Some(section),
            Toml { .. } | Io { .. } => None,
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, MorphologyError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(MorphologyError::NonPositive {
            field: field.to_string(),
            value,
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, MorphologyError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MorphologyError::NotFinite {
            field: field.to_string(),
            value,
        })
    }
}
