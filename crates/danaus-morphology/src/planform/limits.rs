//! The admissible scale of a planform and the round-off allowance of its chord.

use crate::MorphologyError;

/// The largest length (m) a planform may have, span or chordwise extent: the moments of
/// area reach the fifth power of a length (`S_3 = int r^3 c dr ~ l^5`), which must stay a
/// normal floating-point number (below about `1e308`), so `1e60` (`1e300` at the fifth
/// power). A larger description (a contour scaled by `1e150`, whose inertia would
/// overflow to a NaN) is refused with [`MorphologyError::OutOfRange`] naming the key.
pub const MAX_LENGTH: f64 = 1e60;

/// The smallest span (m), for the same reason: `l^5` must stay above the normal range's
/// floor (about `2.2e-308`), so `1e-60` (`1e-300` at the fifth power).
pub const MIN_LENGTH: f64 = 1e-60;

/// The relative round-off allowance of a piecewise planform's chord: the edges are
/// interpolated separately (a linear or cubic piece each, a few roundings of values of
/// the size of the largest edge value `x_max`), so where the edges meet (a single-point
/// tip) `c_LE - c_TE` can come out as `-O(eps x_max)` instead of 0. A chord in
/// `[-CHORD_ROUND_OFF x_max, 0)` is that round-off and is returned as 0; anything more
/// negative is left for the construction checks to refuse. `16 eps`: the interpolation's
/// error bound `4 eps x_max` per edge (two roundings of the increment, one of the sum, one of the
/// product), twice for the two edges, with a factor of two to spare.
pub const CHORD_ROUND_OFF: f64 = 16.0 * f64::EPSILON;

/// Refuses a length outside `[min, MAX_LENGTH]` (see [`MAX_LENGTH`], [`MIN_LENGTH`]).
pub(super) fn check_length(field: &str, value: f64, min: f64) -> Result<(), MorphologyError> {
    if (min..=MAX_LENGTH).contains(&value) {
        Ok(())
    } else {
        Err(MorphologyError::OutOfRange {
            field: field.to_string(),
            value,
            reason: format!(
                "a planform's lengths must lie in [{min:e}, {MAX_LENGTH:e}] m, so that its moments \
                 up to S_3 ~ l^5 are normal floating-point numbers (no overflow to infinity or NaN, \
                 no underflow to zero)"
            ),
        })
    }
}

/// The largest magnitude in some columns (0 for none).
pub(super) fn largest(columns: &[&[f64]]) -> f64 {
    columns
        .iter()
        .flat_map(|c| c.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()))
}
