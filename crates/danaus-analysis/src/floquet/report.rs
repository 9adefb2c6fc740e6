//! The report of a Floquet analysis: multipliers ([`Complex`]), Newton history, convergence
//! samples, [`Verdict`], and the eigen-decomposition of the monodromy matrix (faer).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::*;
use crate::error::{AnalysisError, Result};

/// A complex number (a Floquet multiplier or an eigenvector entry).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i im`.
    pub fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// The modulus `|z|`.
    pub fn modulus(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// The argument in `(-pi, pi]`.
    pub fn argument(self) -> f64 {
        self.im.atan2(self.re)
    }
}

impl std::fmt::Display for Complex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.im >= 0.0 {
            write!(f, "{:.6} + {:.6}i", self.re, self.im)
        } else {
            write!(f, "{:.6} - {:.6}i", self.re, -self.im)
        }
    }
}

/// One Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NewtonStep {
    /// Iteration number (0: the initial condition).
    pub iteration: usize,
    /// `|P(p) - p|_2` at the iterate.
    pub residual: f64,
    /// The damping `lambda` of the step that led here (1: a full Newton step; 0 for the
    /// initial condition).
    pub step_length: f64,
}

/// One Poincare sample of the forward simulation from the initial condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceSample {
    /// The wingbeat `k` (the sample at `t0 + k T`).
    pub wingbeat: usize,
    /// `|P^k(p0) - p*|_2` (reduced coordinates).
    pub distance: f64,
    /// `distance_k / distance_(k-1)` (NaN for `k = 0`).
    pub ratio: f64,
}

/// The stability verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every multiplier strictly inside the unit circle: the orbit is asymptotically
    /// stable.
    Stable,
    /// Some multiplier outside the unit circle (or on it).
    Unstable,
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Stable => "stable",
            Verdict::Unstable => "unstable",
        })
    }
}

/// The result of a Floquet analysis. Everything a command line prints or plots.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FloquetReport {
    /// A short description of the system (e.g. "Monarch, position model (63)").
    pub system: String,
    /// The period `T` (s).
    pub period: f64,
    /// The coordinate labels of the reduced state (length `n`).
    pub labels: Vec<String>,
    /// The reduced coordinates of the fixed point relative to the identity attitude:
    /// vector components as they are, attitudes as `log(R*)` (rad).
    pub fixed_point: Vec<f64>,
    /// The reduced coordinates of Newton's starting point, likewise.
    pub initial_point: Vec<f64>,
    /// Where Newton started (`"initial condition"` or the retry used).
    pub start: String,
    /// Newton's history.
    pub newton: Vec<NewtonStep>,
    /// The final residual `|P(p*) - p*|_2`.
    pub residual: f64,
    /// The method of [`Self::monodromy`].
    pub method: MonodromyMethod,
    /// The monodromy matrix `n x n`, row-major.
    pub monodromy: Vec<Vec<f64>>,
    /// The largest absolute entry of the difference to the other method's monodromy, when
    /// computed.
    pub cross_check_difference: Option<f64>,
    /// The other method's monodromy matrix, when computed (row-major).
    pub cross_check_monodromy: Option<Vec<Vec<f64>>>,
    /// The Floquet multipliers, by decreasing modulus (all `n`, symmetry ones included).
    pub multipliers: Vec<Complex>,
    /// The multipliers of symmetry directions (the heading of model (62): yawing the whole
    /// orbit about the vertical gives another orbit), equal to 1 up to the numerics; they
    /// are left out of the verdict.
    pub symmetry_multipliers: Vec<Complex>,
    /// Largest modulus.
    pub max_modulus: f64,
    /// The verdict: stable iff `max |mu| < 1`.
    pub verdict: Verdict,
    /// `-1 / ln |mu_max|` in wingbeats: the e-folding time of the slowest mode (positive:
    /// decay, negative: growth).
    pub decay_time_wingbeats: f64,
    /// The eigenvector of the largest multiplier, labelled by coordinate, scaled so its
    /// largest entry is 1.
    pub slowest_mode: Vec<(String, Complex)>,
    /// The forward simulation from the initial condition sampled once per wingbeat.
    pub convergence: Vec<ConvergenceSample>,
    /// `(distance_last / distance_first)^(1 / span)` over the second half of the
    /// convergence samples whose distance is above the integration noise: the measured
    /// contraction per wingbeat, to compare with [`Self::max_modulus`].
    pub measured_rate: Option<f64>,
    /// Wall time of the analysis (s).
    pub seconds: f64,
    /// Notes on how the system was set up, printed under the title (for the full model
    /// (57): the torque spline and its estimated error).
    #[serde(default)]
    pub notes: Vec<String>,
}

impl FloquetReport {
    /// A plain-text table: fixed point, Newton history, multipliers, verdict, slowest mode
    /// and convergence.
    pub fn render_table(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "Floquet analysis: {}", self.system);
        for n in &self.notes {
            let _ = writeln!(s, "  {n}");
        }
        let _ = writeln!(
            s,
            "period T = {:.6} s, dimension n = {}",
            self.period,
            self.labels.len()
        );
        let _ = writeln!(s, "\nfixed point (Newton's start: {}):", self.start);
        for (i, l) in self.labels.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:<10} {:>14.8} ({:>10.5})",
                l, self.fixed_point[i], self.initial_point[i]
            );
        }
        let _ = writeln!(s, "\nNewton shooting:");
        let _ = writeln!(s, "  {:>4} {:>14} {:>8}", "iter", "|P(p) - p|", "step");
        for n in &self.newton {
            let _ = writeln!(
                s,
                "  {:>4} {:>14.4e} {:>8.4}",
                n.iteration, n.residual, n.step_length
            );
        }
        let _ = writeln!(s, "\nFloquet multipliers ({:?} monodromy):", self.method);
        let _ = writeln!(
            s,
            "  {:>3} {:>12} {:>12} {:>10} {:>10}",
            "#", "re", "im", "|mu|", "arg deg"
        );
        for (i, m) in self.multipliers.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:>3} {:>12.6} {:>12.6} {:>10.6} {:>10.3}",
                i + 1,
                m.re,
                m.im,
                m.modulus(),
                m.argument().to_degrees()
            );
        }
        for m in &self.symmetry_multipliers {
            let _ = writeln!(
                s,
                "  symmetry (heading) multiplier {m}: left out of the verdict"
            );
        }
        if let Some(d) = self.cross_check_difference {
            let _ = writeln!(s, "  monodromy cross-check: max |difference| = {d:.3e}");
        }
        let _ = writeln!(
            s,
            "\nverdict: {} (max |mu| = {:.6}); e-folding time of the slowest mode: {:.3} wingbeats{}",
            self.verdict,
            self.max_modulus,
            self.decay_time_wingbeats.abs(),
            if self.decay_time_wingbeats > 0.0 {
                " (decay)"
            } else {
                " (growth)"
            }
        );
        let _ = writeln!(s, "slowest mode shape:");
        for (l, c) in &self.slowest_mode {
            let _ = writeln!(s, "  {l:<10} {c}");
        }
        if !self.convergence.is_empty() {
            let _ = writeln!(s, "\nforward simulation from the initial condition:");
            let _ = writeln!(
                s,
                "  {:>8} {:>14} {:>10}",
                "wingbeat", "|p_k - p*|", "ratio"
            );
            for c in &self.convergence {
                let _ = writeln!(
                    s,
                    "  {:>8} {:>14.4e} {:>10.5}",
                    c.wingbeat, c.distance, c.ratio
                );
            }
            if let Some(r) = self.measured_rate {
                let _ = writeln!(
                    s,
                    "  measured contraction per wingbeat: {r:.5} (max |mu| = {:.5})",
                    self.max_modulus
                );
            }
        }
        let _ = writeln!(s, "\nwall time {:.2} s", self.seconds);
        s
    }
}

pub(crate) fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// The eigenvalues and eigenvectors of a real square matrix (faer), by decreasing modulus.
///
/// # Errors
/// faer's failure, or a non-finite entry.
pub fn eigen(a: &DMatrix<f64>) -> Result<Vec<(Complex, Vec<Complex>)>> {
    let n = a.nrows();
    if a.iter().any(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "monodromy matrix".into(),
        });
    }
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
    let e = faer::linalg::solvers::Eigen::new_from_real(m.as_ref()).map_err(|e| {
        AnalysisError::Eigen {
            n,
            reason: format!("{e:?}"),
        }
    })?;
    let s = e.S();
    let u = e.U();
    let mut out: Vec<(Complex, Vec<Complex>)> = (0..n)
        .map(|j| {
            let l = s.column_vector()[j];
            let v = (0..n)
                .map(|i| Complex::new(u[(i, j)].re, u[(i, j)].im))
                .collect();
            (Complex::new(l.re, l.im), v)
        })
        .collect();
    out.sort_by(|x, y| {
        y.0.modulus()
            .total_cmp(&x.0.modulus())
            .then(y.0.im.total_cmp(&x.0.im))
    });
    Ok(out)
}

/// Scales a complex vector so that its largest entry is `1 + 0i`.
pub(crate) fn normalise_mode(v: &[Complex]) -> Vec<Complex> {
    let k = (0..v.len())
        .max_by(|&a, &b| v[a].modulus().total_cmp(&v[b].modulus()))
        .unwrap_or(0);
    let p = v.get(k).copied().unwrap_or(Complex::new(1.0, 0.0));
    let d = p.re * p.re + p.im * p.im;
    if d == 0.0 {
        return v.to_vec();
    }
    v.iter()
        .map(|z| {
            Complex::new(
                (z.re * p.re + z.im * p.im) / d,
                (z.im * p.re - z.re * p.im) / d,
            )
        })
        .collect()
}
