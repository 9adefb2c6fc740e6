//! A planform from a closed contour of points (TOML `kind = "contour"`): a simple polygon
//! in the wing frame's span/chord plane, its exact polygon integrals by Green's theorem,
//! and, for a span-monotone contour, the piecewise-linear leading and trailing edges of the
//! blade-element strips.
//!
//! - this file: the description [`ContourPlanform`], its validation (count, finite values,
//!   `r >= 0`, no repeated point, non-zero area, no self-intersection, span-monotone) and the
//!   split of the boundary into the two edges;
//! - `integrals`: the closed forms, `int int r^p x^q dA` per edge (Green) and
//!   `int r^k c(r)^n dr` per linear piece (Bernstein).

mod integrals;

use serde::{Deserialize, Serialize};

use crate::MorphologyError;
use crate::error::finite;

/// The most points a contour may have: the self-intersection check compares every pair of
/// edges, `n (n - 3) / 2` segment tests (8.4 million at this limit, a few floating-point
/// operations each), so a larger input is rejected rather than allowed to take quadratic
/// time.
pub const MAX_CONTOUR_POINTS: usize = 4096;

/// A planform given by the closed contour of the right wing in F_R (TOML
/// `kind = "contour"`, `points = [[r, x], ...]`): `r` the span position along r_y from the
/// hinge (`r >= 0`; the wing may start at a root offset `r > 0`), `x` the chordwise
/// position along +r_x from the span axis (leading edge positive), metres. The polygon
/// closes itself (the last point joins the first; do not repeat it) and may run either way
/// round; the span l is the largest `r`.
///
/// Every moment is an exact polygon integral (Green's theorem per edge). The blade-element
/// strips need one chord per span position, so the contour must be span-monotone: every
/// line `r = const` meets the wing in one interval (the boundary runs out to the tip along
/// one edge and back along the other).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContourPlanform {
    /// The vertices `[r, x]` (m), at least 3 and at most [`MAX_CONTOUR_POINTS`].
    pub points: Vec<[f64; 2]>,
}

/// An edge as a function of span: piecewise linear through `(r_i, v_i)`, `r` non-decreasing
/// (a repeated `r` is a step), the first and last pieces of positive length.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PiecewiseLinear {
    r: Vec<f64>,
    v: Vec<f64>,
}

impl PiecewiseLinear {
    /// The piece of positive length holding `r` (clamped to the ends).
    fn piece(&self, r: f64) -> usize {
        self.r
            .partition_point(|&ri| ri <= r)
            .saturating_sub(1)
            .min(self.r.len() - 2)
    }

    /// The value at `r` on the line of the piece that holds `at`.
    fn line(&self, at: f64, r: f64) -> f64 {
        let i = self.piece(at);
        let (r0, r1) = (self.r[i], self.r[i + 1]);
        self.v[i] + (self.v[i + 1] - self.v[i]) * (r - r0) / (r1 - r0)
    }

    /// The value at `r` (linear interpolation; extrapolated by the end pieces).
    pub(crate) fn eval(&self, r: f64) -> f64 {
        self.line(r, r)
    }
}

/// A validated contour: the vertices counter-clockwise in the `(r, x)` plane (positive
/// signed area), the two edges, and the chord as linear pieces on the merged breakpoints.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Contour {
    vertices: Vec<[f64; 2]>,
    leading_edge: PiecewiseLinear,
    trailing_edge: PiecewiseLinear,
    /// `(r_a, r_b, c(r_a), c(r_b))` of each interval between consecutive breakpoints of
    /// either edge: the chord is linear on each.
    chord: Vec<[f64; 4]>,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The sign of the turn a -> b -> c: +1 left, -1 right, 0 collinear.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i8 {
    let t = cross(sub(b, a), sub(c, a));
    (t > 0.0) as i8 - (t < 0.0) as i8
}

/// Whether `p`, collinear with segment `ab`, lies on it (ends included).
fn on_segment(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    (0..2).all(|k| a[k].min(b[k]) <= p[k] && p[k] <= a[k].max(b[k]))
}

/// Whether the closed segments `p1 p2` and `q1 q2` share a point.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    if (0..2).any(|k| p1[k].max(p2[k]) < q1[k].min(q2[k]) || q1[k].max(q2[k]) < p1[k].min(p2[k])) {
        return false;
    }
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    (d1 * d2 < 0 && d3 * d4 < 0)
        || (d1 == 0 && on_segment(q1, q2, p1))
        || (d2 == 0 && on_segment(q1, q2, p2))
        || (d3 == 0 && on_segment(p1, p2, q1))
        || (d4 == 0 && on_segment(p1, p2, q2))
}

/// Checks count, finiteness, `r >= 0` and repeated points.
fn check_points(points: &[[f64; 2]]) -> Result<(), MorphologyError> {
    let n = points.len();
    if !(3..=MAX_CONTOUR_POINTS).contains(&n) {
        return Err(MorphologyError::PointCount {
            field: "points".to_string(),
            points: n,
            min: 3,
            max: MAX_CONTOUR_POINTS,
        });
    }
    for (i, p) in points.iter().enumerate() {
        finite(&format!("points[{i}][0]"), p[0])?;
        finite(&format!("points[{i}][1]"), p[1])?;
        if p[0] < 0.0 {
            return Err(MorphologyError::OutOfRange {
                field: format!("points[{i}][0]"),
                value: p[0],
                reason: "span positions start at the hinge, r >= 0".to_string(),
            });
        }
    }
    for i in 0..n {
        let previous = (i + n - 1) % n;
        if points[i] == points[previous] {
            return Err(MorphologyError::RepeatedPoint {
                field: "points".to_string(),
                index: i,
                previous,
            });
        }
    }
    Ok(())
}

/// Rejects a contour whose points all lie on one line (no enclosed area), then any two
/// edges that meet other than at the vertex two neighbours share, and neighbours that fold
/// back onto each other. O(n^2).
fn check_simple(points: &[[f64; 2]]) -> Result<(), MorphologyError> {
    let n = points.len();
    let p0 = points[0];
    let far = points
        .iter()
        .copied()
        .max_by(|a, b| dot(sub(*a, p0), sub(*a, p0)).total_cmp(&dot(sub(*b, p0), sub(*b, p0))))
        .unwrap_or(p0);
    let d = sub(far, p0);
    // Collinear to rounding: every point within 1e-12 |d| of the line through p0 and far.
    if points
        .iter()
        .all(|&p| cross(d, sub(p, p0)).abs() <= 1e-12 * dot(d, d))
    {
        return Err(MorphologyError::NonPositive {
            field: "points (enclosed area)".to_string(),
            value: 0.5 * signed_double_area(points).abs(),
        });
    }
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    for i in 0..n {
        // Neighbours i and i + 1 share points[i + 1]; they overlap iff they fold back.
        let j = (i + 1) % n;
        let (a, b) = edge(i);
        let (_, c) = edge(j);
        if cross(sub(b, a), sub(c, b)) == 0.0 && dot(sub(b, a), sub(c, b)) < 0.0 {
            return Err(MorphologyError::SelfIntersection {
                field: "points".to_string(),
                edge: i.min(j),
                other: i.max(j),
            });
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = edge(j);
            if segments_meet(a, b, c, d) {
                return Err(MorphologyError::SelfIntersection {
                    field: "points".to_string(),
                    edge: i,
                    other: j,
                });
            }
        }
    }
    Ok(())
}

/// Twice the signed area, `sum_i (p_i - p_0) x (p_{i+1} - p_0)` (shoelace about the first
/// point, which keeps the products small).
fn signed_double_area(points: &[[f64; 2]]) -> f64 {
    let p0 = points[0];
    points
        .windows(2)
        .map(|w| cross(sub(w[0], p0), sub(w[1], p0)))
        .sum()
}

impl Contour {
    /// Validates a contour and splits it into its edges.
    ///
    /// # Errors
    /// [`MorphologyError::PointCount`], [`MorphologyError::NotFinite`] (`points[i][j]`),
    /// [`MorphologyError::OutOfRange`] (`points[i][0] < 0`),
    /// [`MorphologyError::RepeatedPoint`], [`MorphologyError::NonPositive`] (all points on
    /// one line: no enclosed area), [`MorphologyError::SelfIntersection`] (edge indices)
    /// or [`MorphologyError::NotSpanMonotone`] (the vertex index).
    pub(crate) fn new(points: &[[f64; 2]]) -> Result<Self, MorphologyError> {
        check_points(points)?;
        check_simple(points)?;
        let n = points.len();
        // Counter-clockwise in (r, x): along the trailing edge (least x) r increases.
        let reversed = signed_double_area(points) < 0.0;
        let mut vertices = points.to_vec();
        if reversed {
            vertices.reverse();
        }
        let original = |k: usize| if reversed { n - 1 - k } else { k };
        let sign = |e: usize| {
            let dr = vertices[(e + 1) % n][0] - vertices[e][0];
            (dr > 0.0) as i8 - (dr < 0.0) as i8
        };
        // The trailing edge is the run of edges with r increasing (steps dr = 0 inside it
        // allowed), the leading edge the run with r decreasing; anything else is a third
        // run. Start at an edge of increasing r whose last non-vertical predecessor
        // decreases.
        let last_nonzero_before = |e: usize| {
            (1..n)
                .map(|k| sign((e + n - k) % n))
                .find(|&s| s != 0)
                .unwrap_or(0)
        };
        let start = (0..n)
            .find(|&e| sign(e) > 0 && last_nonzero_before(e) < 0)
            .ok_or_else(|| MorphologyError::NonPositive {
                field: "points (enclosed area)".to_string(),
                value: 0.0,
            })?;
        let (mut last_up, mut first_down, mut last_down) = (start, None, None);
        for k in 1..n {
            let e = (start + k) % n;
            match (sign(e), first_down) {
                (1, None) => last_up = e,
                (-1, None) => {
                    first_down = Some(e);
                    last_down = Some(e);
                }
                (-1, Some(_)) => last_down = Some(e),
                (1, Some(_)) => {
                    return Err(MorphologyError::NotSpanMonotone {
                        field: "points".to_string(),
                        index: original(e),
                        r: vertices[e][0],
                    });
                }
                _ => {}
            }
        }
        let (Some(first_down), Some(last_down)) = (first_down, last_down) else {
            unreachable!("a closed contour with an edge of increasing r has one of decreasing r")
        };
        let chain = |from: usize, to_edge: usize| {
            let count = (to_edge + n - from) % n + 2;
            let (r, v): (Vec<f64>, Vec<f64>) = (0..count)
                .map(|k| {
                    let p = vertices[(from + k) % n];
                    (p[0], p[1])
                })
                .unzip();
            PiecewiseLinear { r, v }
        };
        let trailing_edge = chain(start, last_up);
        let mut leading_edge = chain(first_down, last_down);
        leading_edge.r.reverse();
        leading_edge.v.reverse();
        let mut breaks: Vec<f64> = leading_edge
            .r
            .iter()
            .chain(&trailing_edge.r)
            .copied()
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let chord = breaks
            .windows(2)
            .map(|w| {
                let (a, b, m) = (w[0], w[1], 0.5 * (w[0] + w[1]));
                let c = |r| leading_edge.line(m, r) - trailing_edge.line(m, r);
                [a, b, c(a), c(b)]
            })
            .collect();
        Ok(Contour {
            vertices,
            leading_edge,
            trailing_edge,
            chord,
        })
    }

    /// The span l: the largest r.
    pub(crate) fn span(&self) -> f64 {
        self.leading_edge.r[self.leading_edge.r.len() - 1]
    }

    /// The root offset: the smallest r.
    pub(crate) fn root(&self) -> f64 {
        self.leading_edge.r[0]
    }

    /// The breakpoints of the chord, root to tip: every vertex's `r`, merged.
    pub(crate) fn breakpoints(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.chord.iter().map(|p| p[0]).collect();
        out.push(self.span());
        out
    }

    /// The leading edge c_LE(r) for `r` in `[root, l]`.
    pub(crate) fn leading_edge(&self, r: f64) -> f64 {
        self.leading_edge.eval(r)
    }

    /// The trailing edge c_TE(r) for `r` in `[root, l]`.
    pub(crate) fn trailing_edge(&self, r: f64) -> f64 {
        self.trailing_edge.eval(r)
    }

    /// The region moment `int int_W r^p x^q dA`, exact (Green's theorem per edge,
    /// [`integrals::region_moment`]).
    pub(crate) fn region_moment(&self, p: u32, q: u32) -> f64 {
        integrals::region_moment(&self.vertices, p, q)
    }

    /// `int_root^l r^k c(r)^n dr`, exact (a closed form per linear piece of the chord,
    /// [`integrals::linear_piece_integral`]).
    pub(crate) fn chord_power_integral(&self, k: u32, n: u32) -> f64 {
        self.chord
            .iter()
            .map(|&[a, b, c0, c1]| integrals::linear_piece_integral(a, b, c0, c1, k, n))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An irregular span-monotone heptagon with a root offset, a vertical step in its
    /// trailing edge and a vertical tip edge.
    fn heptagon() -> Contour {
        Contour::new(&[
            [0.004, -0.003],
            [0.02, -0.012],
            [0.02, -0.016],
            [0.05, -0.004],
            [0.05, 0.006],
            [0.031, 0.011],
            [0.004, 0.002],
        ])
        .unwrap()
    }

    #[test]
    fn green_and_the_chord_pieces_give_the_same_moments() {
        // Two independent closed forms of int r^k c dr: the region moment by Green's
        // theorem over the edges, and the Bernstein form over the chord's linear pieces.
        let c = heptagon();
        for k in 0..6 {
            let (green, pieces) = (c.region_moment(k, 0), c.chord_power_integral(k, 1));
            assert!(
                (green - pieces).abs() <= 1e-14 * green,
                "k {k}: {green} {pieces}"
            );
        }
        // int r^k (c_LE^2 - c_TE^2) / 2 dr = int int r^k x dA, from the edges directly.
        let (le, te) = (&c.leading_edge, &c.trailing_edge);
        let mut breaks: Vec<f64> = le.r.iter().chain(&te.r).copied().collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let half_squares: f64 = breaks
            .windows(2)
            .map(|w| {
                let m = 0.5 * (w[0] + w[1]);
                // Simpson is exact for the quadratic (c_LE^2 - c_TE^2) on a piece.
                let f = |r: f64| 0.5 * (le.line(m, r).powi(2) - te.line(m, r).powi(2));
                (w[1] - w[0]) / 6.0 * (f(w[0]) + 4.0 * f(m) + f(w[1]))
            })
            .sum();
        let green = c.region_moment(0, 1);
        assert!(
            (green - half_squares).abs() <= 1e-14 * green.abs(),
            "{green} {half_squares}"
        );
    }

    #[test]
    fn the_edges_follow_the_boundary() {
        let c = heptagon();
        assert_eq!((c.root(), c.span()), (0.004, 0.05));
        assert_eq!(c.leading_edge(0.031), 0.011);
        assert!((c.trailing_edge(0.012) - (-0.0075)).abs() < 1e-17);
        // The step at r = 0.02: the trailing edge jumps from -0.012 to -0.016.
        assert_eq!(c.trailing_edge(0.02), -0.016);
        assert!(c.trailing_edge(0.02 - 1e-12) > -0.0121);
    }
}
