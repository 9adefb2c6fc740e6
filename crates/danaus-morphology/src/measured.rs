//! A measured planform: the leading and trailing edges at span stations, joined by
//! shape-preserving piecewise cubics (monotone Hermite interpolation, Fritsch & Carlson
//! 1980, with the three-point end slopes of Fritsch & Butland), and the checks every
//! sampled planform shares.

use serde::{Deserialize, Serialize};

use crate::MorphologyError;
use crate::error::finite;
use crate::polynomial::{Polynomial, integrate_exact};

/// A planform measured at span stations and interpolated, not fitted (TOML
/// `kind = "measured"`): the edges pass through every sample and are monotone wherever the
/// samples are, so the chord keeps the measured shape (no overshoot near a sharp tip).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasuredPlanform {
    /// Span positions r (m), strictly increasing, `r[0] >= 0`, at least two; the last is
    /// the span l.
    pub r: Vec<f64>,
    /// Leading edge c_LE(r) (m), along +r_x.
    pub leading_edge: Vec<f64>,
    /// Trailing edge c_TE(r) (m), along +r_x (negative behind the span axis).
    pub trailing_edge: Vec<f64>,
}

/// Checks sampled edges: equal lengths, finite values, `r[0] >= 0`, `r` strictly
/// increasing, and `c_LE >= c_TE` at every sample.
pub(crate) fn check_samples(
    r: &[f64],
    leading_edge: &[f64],
    trailing_edge: &[f64],
) -> Result<(), MorphologyError> {
    let n = r.len();
    for (name, col) in [
        ("leading_edge", leading_edge),
        ("trailing_edge", trailing_edge),
    ] {
        if col.len() != n {
            return Err(MorphologyError::LengthMismatch {
                field: name.to_string(),
                expected: n,
                found: col.len(),
            });
        }
    }
    for (name, col) in [
        ("r", r),
        ("leading_edge", leading_edge),
        ("trailing_edge", trailing_edge),
    ] {
        for (i, &v) in col.iter().enumerate() {
            finite(&format!("{name}[{i}]"), v)?;
        }
    }
    if n > 0 && r[0] < 0.0 {
        return Err(MorphologyError::OutOfRange {
            field: "r[0]".to_string(),
            value: r[0],
            reason: "span positions start at the root, r >= 0".to_string(),
        });
    }
    for i in 1..n {
        if r[i] <= r[i - 1] {
            return Err(MorphologyError::NonMonotonic {
                field: "r".to_string(),
                index: i,
                previous: r[i - 1],
                value: r[i],
            });
        }
    }
    for i in 0..n {
        if leading_edge[i] < trailing_edge[i] {
            return Err(MorphologyError::NegativeChord {
                field: format!("leading_edge[{i}] - trailing_edge[{i}]"),
                r: r[i],
                chord: leading_edge[i] - trailing_edge[i],
            });
        }
    }
    Ok(())
}

/// A monotone piecewise-cubic Hermite interpolant through `(x_i, y_i)`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MonotoneCubic {
    x: Vec<f64>,
    /// Per segment, the cubic in the local variable `t = (x - x_i) / h_i in [0, 1]`.
    pieces: Vec<Polynomial>,
}

impl MonotoneCubic {
    /// The interpolant of validated samples (`x` strictly increasing, `n >= 2`).
    ///
    /// Slopes: zero where the secant slopes `delta` change sign or vanish, else their
    /// weighted harmonic mean `(w1 + w2) / (w1 / delta_{k-1} + w2 / delta_k)`,
    /// `w1 = 2 h_k + h_{k-1}`, `w2 = h_k + 2 h_{k-1}`; at the ends the three-point
    /// formula, limited to keep the shape. Linear data are reproduced exactly.
    pub(crate) fn new(x: &[f64], y: &[f64]) -> Self {
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
        let mut d = vec![0.0; n];
        if n == 2 {
            d = vec![delta[0]; 2];
        } else {
            for k in 1..n - 1 {
                let (a, b) = (delta[k - 1], delta[k]);
                if a * b > 0.0 {
                    let (w1, w2) = (2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]);
                    d[k] = (w1 + w2) / (w1 / a + w2 / b);
                }
            }
            let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
                let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
                if s * d0 <= 0.0 {
                    0.0
                } else if d0 * d1 < 0.0 && s.abs() > 3.0 * d0.abs() {
                    3.0 * d0
                } else {
                    s
                }
            };
            d[0] = end(h[0], h[1], delta[0], delta[1]);
            d[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
        }
        let pieces = (0..n - 1)
            .map(|k| {
                let (y0, y1, m0, m1) = (y[k], y[k + 1], h[k] * d[k], h[k] * d[k + 1]);
                // Hermite basis in monomials of t.
                Polynomial::new(vec![
                    y0,
                    m0,
                    -3.0 * y0 - 2.0 * m0 + 3.0 * y1 - m1,
                    2.0 * y0 + m0 - 2.0 * y1 + m1,
                ])
            })
            .collect();
        Self {
            x: x.to_vec(),
            pieces,
        }
    }

    /// The segment holding `r` (the last for `r` at or beyond the last station) and the
    /// local variable there.
    fn locate(&self, r: f64) -> (usize, f64) {
        let i = self
            .x
            .partition_point(|&xi| xi <= r)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        (i, (r - self.x[i]) / (self.x[i + 1] - self.x[i]))
    }

    /// The value at `r` (extrapolated by the end cubics outside the stations).
    pub(crate) fn eval(&self, r: f64) -> f64 {
        let (i, t) = self.locate(r);
        self.pieces[i].eval(t)
    }

    /// The first station.
    pub(crate) fn start(&self) -> f64 {
        self.x[0]
    }

    /// The stations.
    pub(crate) fn stations(&self) -> &[f64] {
        &self.x
    }

    /// The segments: start `x_i`, length `h_i`, the cubic in `t`.
    pub(crate) fn segments(&self) -> impl Iterator<Item = (f64, f64, &Polynomial)> {
        self.x
            .windows(2)
            .zip(&self.pieces)
            .map(|(w, p)| (w[0], w[1] - w[0], p))
    }
}

/// `int r^k f(le(r), te(r)) dr` over the stations of two interpolants on the same `x`,
/// `f` a polynomial of degree `n` in the edges: exact, by the Gauss rule of each segment's
/// degree `k + 3 n`.
pub(crate) fn integrate_segments(
    le: &MonotoneCubic,
    te: &MonotoneCubic,
    k: u32,
    n: u32,
    f: impl Fn(f64, f64) -> f64,
) -> f64 {
    le.segments()
        .zip(te.segments())
        .map(|((x0, h, p), (_, _, q))| {
            let g = |t: f64| (x0 + h * t).powi(k as i32) * f(p.eval(t), q.eval(t));
            h * integrate_exact(g, k as usize + 3 * n as usize)
        })
        .sum()
}
