//! Gap filling: interior gaps up to a frame limit are filled by a natural cubic spline
//! through every present sample of the coordinate; longer gaps and gaps at either end of
//! the trial are left as gaps and reported by marker and frame range.

use crate::{Result, Trial, Vec3};

/// One run of missing samples of a marker.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Gap {
    /// The marker label.
    pub marker: String,
    /// First VICON frame number of the run.
    pub first_frame: i64,
    /// Last VICON frame number of the run (inclusive).
    pub last_frame: i64,
    /// Whether the spline filled it.
    pub filled: bool,
}

impl Gap {
    /// Number of missing frames.
    pub fn len(&self) -> usize {
        (self.last_frame - self.first_frame + 1) as usize
    }

    /// Always `false`: a gap has at least one frame (for clippy's `len_without_is_empty`).
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// Every gap met, filled or not, in marker then frame order.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct GapReport {
    /// The gaps.
    pub gaps: Vec<Gap>,
}

impl GapReport {
    /// The gaps that remain.
    pub fn unfilled(&self) -> impl Iterator<Item = &Gap> {
        self.gaps.iter().filter(|g| !g.filled)
    }
}

/// Runs of `None` in a column as half-open index ranges.
fn runs(column: &[Option<Vec3>]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < column.len() {
        if column[k].is_none() {
            let start = k;
            while k < column.len() && column[k].is_none() {
                k += 1;
            }
            out.push((start, k));
        } else {
            k += 1;
        }
    }
    out
}

/// Fills interior gaps of at most `max_gap` frames of every marker (needs at least two
/// present samples on each side overall, i.e. 4 samples for the spline) and returns the
/// report. Leaves longer gaps and leading or trailing gaps untouched.
///
/// # Errors
/// None for a trial that satisfies [`Trial::new`]'s invariants (the `Result` leaves room for
/// gap-filling methods that can fail).
pub fn fill_gaps(trial: &mut Trial, max_gap: usize) -> Result<GapReport> {
    let mut report = GapReport::default();
    let first_frame = trial.first_frame;
    for (m, column) in trial.positions.iter_mut().enumerate() {
        let gaps = runs(column);
        if gaps.is_empty() {
            continue;
        }
        let known: Vec<usize> = (0..column.len()).filter(|&k| column[k].is_some()).collect();
        let splines: Option<[NaturalSpline; 3]> = (known.len() >= 4).then(|| {
            let t: Vec<f64> = known.iter().map(|&k| k as f64).collect();
            [0, 1, 2].map(|a| {
                let y: Vec<f64> = known
                    .iter()
                    .map(|&k| column[k].expect("known")[a])
                    .collect();
                NaturalSpline::new(t.clone(), y)
            })
        });
        for (start, end) in gaps {
            let interior = start > 0 && end < column.len();
            let filled = interior && end - start <= max_gap && splines.is_some();
            if filled {
                let s = splines.as_ref().expect("checked");
                for (k, slot) in column.iter_mut().enumerate().take(end).skip(start) {
                    let t = k as f64;
                    *slot = Some(Vec3::new(s[0].eval(t), s[1].eval(t), s[2].eval(t)));
                }
            }
            report.gaps.push(Gap {
                marker: trial.markers[m].clone(),
                first_frame: first_frame + start as i64,
                last_frame: first_frame + end as i64 - 1,
                filled,
            });
        }
    }
    Ok(report)
}

/// A natural cubic spline (zero second derivative at both ends) through `(t_i, y_i)`,
/// `t` strictly increasing.
#[derive(Debug, Clone)]
pub struct NaturalSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl NaturalSpline {
    /// Builds the spline (Thomas algorithm on the tridiagonal system for the second
    /// derivatives). Needs at least two knots.
    pub fn new(t: Vec<f64>, y: Vec<f64>) -> Self {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Interior equations: h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1} = rhs_i.
            let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let mut diag = vec![0.0; n];
            let mut rhs = vec![0.0; n];
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
            }
            for i in 2..n - 1 {
                let w = h[i - 1] / diag[i - 1];
                diag[i] -= w * h[i - 1];
                rhs[i] -= w * rhs[i - 1];
            }
            for i in (1..n - 1).rev() {
                let upper = if i + 1 < n - 1 { h[i] * m[i + 1] } else { 0.0 };
                m[i] = (rhs[i] - upper) / diag[i];
            }
        }
        Self { t, y, m }
    }

    /// Value at `x` (clamped to the knot range's end intervals for extrapolation).
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.t.len();
        if n == 1 {
            return self.y[0];
        }
        let i = match self.t.partition_point(|&ti| ti <= x) {
            0 => 0,
            p if p >= n => n - 2,
            p => p - 1,
        };
        let h = self.t[i + 1] - self.t[i];
        let a = (self.t[i + 1] - x) / h;
        let b = (x - self.t[i]) / h;
        a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * self.m[i] + (b * b * b - b) * self.m[i + 1]) * h * h / 6.0
    }
}
