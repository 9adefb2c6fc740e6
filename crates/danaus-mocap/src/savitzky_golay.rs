//! Savitzky-Golay smoothing differentiator for the thorax velocity and acceleration.
//!
//! At each sample a polynomial of degree `order` is fitted by least squares to `window`
//! consecutive samples and differentiated there. In the interior the window is centred; in
//! the first and last `window / 2` samples it is the first (last) `window` samples and the
//! polynomial is evaluated off-centre, so the ends keep the same polynomial exactness
//! (a polynomial of degree <= `order` is differentiated exactly everywhere).

use nalgebra::{DMatrix, DVector};

use crate::{MocapError, Result};

/// Window and degree of the filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SavitzkyGolay {
    /// Odd number of samples per fit.
    pub window: usize,
    /// Polynomial degree, below `window`.
    pub order: usize,
}

impl Default for SavitzkyGolay {
    /// Window 11 (55 ms at 200 Hz, a little over half a 10 Hz wingbeat), degree 4: keeps the
    /// wingbeat-frequency oscillation (at 10 Hz the velocity gain is 0.986 and the
    /// acceleration gain 0.991, see the design notes) while averaging marker noise over 11
    /// samples.
    fn default() -> Self {
        Self {
            window: 11,
            order: 4,
        }
    }
}

impl SavitzkyGolay {
    /// Checks `window` odd, `order < window`.
    ///
    /// # Errors
    /// [`MocapError::InvalidArgument`] naming `smoothing.window` or `smoothing.order`.
    pub fn validate(&self) -> Result<()> {
        if self.window.is_multiple_of(2) || self.window < 3 || self.order >= self.window {
            return Err(MocapError::InvalidArgument {
                name: "savitzky_golay".into(),
                reason: format!(
                    "window {} must be odd and >= 3 and order {} below it",
                    self.window, self.order
                ),
            });
        }
        Ok(())
    }

    /// Weights `w` with `y^(deriv)(offset) ~ sum_j w_j y_j / dt^deriv` over one window whose
    /// samples are at `0..window`; `offset` is the evaluation sample within the window.
    fn weights(&self, offset: usize, deriv: usize) -> Vec<f64> {
        let (w, p) = (self.window, self.order + 1);
        let v = DMatrix::from_fn(w, p, |i, j| (i as f64 - offset as f64).powi(j as i32));
        let normal = v.transpose() * &v;
        let chol = normal
            .cholesky()
            .expect("Vandermonde normal matrix is positive definite");
        let mut e = DVector::zeros(p);
        if deriv < p {
            e[deriv] = (1..=deriv).map(|k| k as f64).product::<f64>();
        }
        let c = chol.solve(&e);
        (&v * c).iter().copied().collect()
    }

    /// The `deriv`-th derivative (0 = smoothed value) of uniformly sampled `y` with spacing
    /// `dt`. Needs at least `window` samples.
    ///
    /// # Errors
    /// [`MocapError::InvalidArgument`] for invalid settings ([`SavitzkyGolay::validate`]) or
    /// fewer than `window` samples.
    pub fn apply(&self, y: &[f64], dt: f64, deriv: usize) -> Result<Vec<f64>> {
        self.validate()?;
        let n = y.len();
        if n < self.window {
            return Err(MocapError::InvalidArgument {
                name: "savitzky_golay".into(),
                reason: format!("{n} samples, fewer than the window {}", self.window),
            });
        }
        let half = self.window / 2;
        let table: Vec<Vec<f64>> = (0..self.window).map(|o| self.weights(o, deriv)).collect();
        let scale = dt.powi(deriv as i32);
        Ok((0..n)
            .map(|i| {
                let start = i.saturating_sub(half).min(n - self.window);
                let w = &table[i - start];
                w.iter()
                    .zip(&y[start..start + self.window])
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    / scale
            })
            .collect())
    }
}
