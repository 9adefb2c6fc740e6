//! Fourier fits of the angle histories (paper section V.B):
//! `a(t) = A0 + sum_{q=1}^{N} [AN_q cos(2 pi q m f t) + BN_q sin(2 pi q m f t)]`,
//! with the wingbeat frequency `f` and a harmonic multiple `m` (1, or 2 for the deviation
//! angle, whose single harmonic is the wingbeat's second).
//!
//! The frequency is estimated by a periodogram (the peak of `|sum (y - mean) e^{-i 2 pi f t}|^2`
//! on a fine grid), then refined by nonlinear least squares jointly with the coefficients by
//! variable projection: for fixed `f` the coefficients are a linear least-squares problem, and
//! Gauss-Newton with Kaufman's Jacobian `J = -(I - P(f)) (dA/df) c(f)` and step halving
//! minimises the projected residual over `f` alone.

use nalgebra::{DMatrix, DVector};

use crate::{MocapError, Result};

/// A truncated Fourier series in the paper's form (angles in the unit of the data).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierSeries {
    /// Wingbeat frequency `f` (Hz).
    pub frequency: f64,
    /// Harmonic multiple `m`: harmonic `q` oscillates at `q m f`.
    pub multiple: f64,
    /// Constant term `A0`.
    pub a0: f64,
    /// Cosine coefficients `AN_1..AN_N`.
    pub an: Vec<f64>,
    /// Sine coefficients `BN_1..BN_N`.
    pub bn: Vec<f64>,
}

impl FourierSeries {
    /// Number of harmonics `N`.
    pub fn order(&self) -> usize {
        self.an.len()
    }

    /// The `deriv`-th time derivative at `t` (0 = value).
    pub fn eval(&self, t: f64, deriv: u32) -> f64 {
        let mut v = if deriv == 0 { self.a0 } else { 0.0 };
        for (q, (a, b)) in self.an.iter().zip(&self.bn).enumerate() {
            let w = 2.0 * std::f64::consts::PI * (q + 1) as f64 * self.multiple * self.frequency;
            let (s, c) = (w * t).sin_cos();
            // d^k/dt^k of (a cos + b sin) cycles through (a c + b s), w (b c - a s), ...
            let x = match deriv % 4 {
                0 => a * c + b * s,
                1 => b * c - a * s,
                2 => -(a * c + b * s),
                _ => a * s - b * c,
            };
            v += x * w.powi(deriv as i32);
        }
        v
    }
}

/// A fitted series with its goodness of fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierFit {
    /// Name of the series (`phi`, `theta`, ...).
    pub name: String,
    /// The fitted series.
    pub series: FourierSeries,
    /// Residuals `y - a(t)` per sample.
    pub residuals: Vec<f64>,
    /// Root-mean-square residual.
    pub rms_residual: f64,
    /// Coefficient of determination `1 - RSS / TSS`.
    pub r_squared: f64,
}

/// One series of a joint fit.
#[derive(Debug, Clone, Copy)]
pub struct SeriesSpec<'a> {
    /// Name, for reports and errors.
    pub name: &'a str,
    /// Samples at the common times.
    pub values: &'a [f64],
    /// Number of harmonics `N`.
    pub order: usize,
    /// Harmonic multiple `m` of the common frequency.
    pub multiple: f64,
}

fn design(t: &[f64], freq: f64, order: usize) -> DMatrix<f64> {
    DMatrix::from_fn(t.len(), 1 + 2 * order, |i, j| {
        if j == 0 {
            1.0
        } else {
            let q = j.div_ceil(2) as f64;
            let arg = 2.0 * std::f64::consts::PI * q * freq * t[i];
            if j % 2 == 1 { arg.cos() } else { arg.sin() }
        }
    })
}

/// d(design)/d(freq).
fn design_derivative(t: &[f64], freq: f64, order: usize) -> DMatrix<f64> {
    DMatrix::from_fn(t.len(), 1 + 2 * order, |i, j| {
        if j == 0 {
            0.0
        } else {
            let q = j.div_ceil(2) as f64;
            let k = 2.0 * std::f64::consts::PI * q * t[i];
            let arg = k * freq;
            if j % 2 == 1 {
                -k * arg.sin()
            } else {
                k * arg.cos()
            }
        }
    })
}

fn lstsq(a: &DMatrix<f64>, y: &DVector<f64>) -> Option<DVector<f64>> {
    let svd = a.clone().svd(true, true);
    let smax = svd.singular_values.max();
    if svd.singular_values.min() <= 1e-10 * smax {
        return None;
    }
    svd.solve(y, 0.0).ok()
}

fn check(t: &[f64], spec: &SeriesSpec) -> Result<()> {
    let fail = |reason: String| MocapError::Fit {
        source_name: String::new(),
        series: spec.name.to_string(),
        reason,
    };
    if spec.values.len() != t.len() {
        return Err(fail(format!(
            "{} values for {} times",
            spec.values.len(),
            t.len()
        )));
    }
    if t.len() < 2 * spec.order + 2 {
        return Err(fail(format!(
            "{} samples are too few for order {}",
            t.len(),
            spec.order
        )));
    }
    if let Some(i) = spec.values.iter().position(|v| !v.is_finite()) {
        return Err(fail(format!("sample {i} is not finite")));
    }
    Ok(())
}

/// Linear least-squares fit of one series at a fixed frequency `f` (harmonics of `m f`).
///
/// # Errors
/// [`MocapError::Fit`] naming the series for non-finite samples, fewer samples than
/// coefficients or a singular least-squares system.
pub fn fit_fixed_frequency(t: &[f64], spec: &SeriesSpec, frequency: f64) -> Result<FourierFit> {
    check(t, spec)?;
    let a = design(t, spec.multiple * frequency, spec.order);
    let y = DVector::from_column_slice(spec.values);
    let c = lstsq(&a, &y).ok_or_else(|| MocapError::Fit {
        source_name: String::new(),
        series: spec.name.to_string(),
        reason: format!("the design matrix is singular at f = {frequency} Hz"),
    })?;
    let r = &y - &a * &c;
    let mean = y.mean();
    let tss: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let rss = r.norm_squared();
    Ok(FourierFit {
        name: spec.name.to_string(),
        series: FourierSeries {
            frequency,
            multiple: spec.multiple,
            a0: c[0],
            an: (0..spec.order).map(|q| c[1 + 2 * q]).collect(),
            bn: (0..spec.order).map(|q| c[2 + 2 * q]).collect(),
        },
        rms_residual: (rss / t.len() as f64).sqrt(),
        r_squared: if tss > 0.0 { 1.0 - rss / tss } else { 1.0 },
        residuals: r.iter().copied().collect(),
    })
}

/// The frequency (Hz) in `[f_min, f_max]` that maximises the periodogram of `y`, on a grid
/// of `f_min + k (f_max - f_min) / 2000`.
///
/// # Errors
/// [`MocapError::InvalidArgument`] for too few samples, mismatched lengths or a frequency
/// band that is not positive and increasing.
pub fn periodogram_peak(t: &[f64], y: &[f64], f_min: f64, f_max: f64) -> Result<f64> {
    if t.len() != y.len() || t.len() < 4 || !(f_min > 0.0 && f_max > f_min) {
        return Err(MocapError::InvalidArgument {
            name: "periodogram".into(),
            reason: format!("{} samples, band [{f_min}, {f_max}] Hz", t.len()),
        });
    }
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let steps = 2000;
    let mut best = (f_min, -1.0);
    for k in 0..=steps {
        let f = f_min + (f_max - f_min) * k as f64 / steps as f64;
        let (mut c, mut s) = (0.0, 0.0);
        for (ti, yi) in t.iter().zip(y) {
            let (sn, cs) = (2.0 * std::f64::consts::PI * f * ti).sin_cos();
            c += (yi - mean) * cs;
            s += (yi - mean) * sn;
        }
        let p = c * c + s * s;
        if p > best.1 {
            best = (f, p);
        }
    }
    Ok(best.0)
}

/// Residual sum of squares of all series at common frequency `f`, with the stacked residual
/// and Kaufman Jacobian column.
fn projected(t: &[f64], specs: &[SeriesSpec], f: f64) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let mut r_all = Vec::new();
    let mut j_all = Vec::new();
    for spec in specs {
        let a = design(t, spec.multiple * f, spec.order);
        let y = DVector::from_column_slice(spec.values);
        let c = lstsq(&a, &y)?;
        let r = &y - &a * &c;
        let g = design_derivative(t, spec.multiple * f, spec.order) * &c * spec.multiple;
        let pg = &a * lstsq(&a, &g)?;
        let j = -(g - pg);
        r_all.extend(r.iter());
        j_all.extend(j.iter());
    }
    let rss = r_all.iter().map(|v| v * v).sum();
    Some((rss, r_all, j_all))
}

/// Nonlinear least squares for one frequency `f` shared by all `specs` (series `s` uses
/// harmonics of `m_s f`) jointly with every coefficient, started from `f0` (variable
/// projection, Gauss-Newton with step halving). Returns `f` and the fits at `f`.
///
/// # Errors
/// [`MocapError::Fit`] naming the series for bad samples, a singular system at `f0` or
/// an iteration that leaves the admissible frequencies.
pub fn fit_common_frequency(
    t: &[f64],
    specs: &[SeriesSpec],
    f0: f64,
) -> Result<(f64, Vec<FourierFit>)> {
    for spec in specs {
        check(t, spec)?;
    }
    let name = specs.iter().map(|s| s.name).collect::<Vec<_>>().join("+");
    let fail = |reason: String| MocapError::Fit {
        source_name: String::new(),
        series: name.clone(),
        reason,
    };
    let mut f = f0;
    let (mut rss, mut r, mut j) =
        projected(t, specs, f).ok_or_else(|| fail(format!("singular at f0 = {f0}")))?;
    let mut converged = false;
    for _ in 0..100 {
        let jtj: f64 = j.iter().map(|v| v * v).sum();
        let jtr: f64 = j.iter().zip(&r).map(|(a, b)| a * b).sum();
        if jtj.is_nan() || jtj <= 0.0 {
            return Err(fail(
                "zero Jacobian: the data do not depend on the frequency".into(),
            ));
        }
        let step = -jtr / jtj;
        let mut lambda = 1.0;
        let mut accepted = false;
        while lambda > 1e-6 {
            let trial = f + lambda * step;
            if trial > 0.0
                && let Some((rss_t, r_t, j_t)) = projected(t, specs, trial)
                && rss_t <= rss
            {
                f = trial;
                rss = rss_t;
                r = r_t;
                j = j_t;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted || (lambda * step).abs() <= 1e-13 * f.abs() {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(fail(format!(
            "no convergence from f0 = {f0} Hz (last f = {f} Hz)"
        )));
    }
    let fits = specs
        .iter()
        .map(|s| fit_fixed_frequency(t, s, f))
        .collect::<Result<Vec<_>>>()?;
    Ok((f, fits))
}
