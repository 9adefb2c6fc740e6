//! Polynomials in a scaled variable `s = r / l in [0, 1]`, their least-squares fit to
//! samples, and exact integration of products over the span.

use nalgebra::{DMatrix, DVector};

use crate::MorphologyError;

/// A polynomial `p(s) = sum_j a_j s^j` in the non-dimensional span variable `s = r / l`.
///
/// Storing the coefficients in `s in [0, 1]` instead of in metres keeps the least-squares
/// problem well conditioned (the monomials of `r` in metres span twelve orders of magnitude
/// at order 6) and makes every spanwise integral an exact sum of `a_j / (j + k + 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Polynomial {
    /// Coefficients `a_0, a_1, ...` of increasing power of `s`.
    coefficients: Vec<f64>,
}

impl Polynomial {
    /// A polynomial from its coefficients in increasing power of `s`.
    pub fn new(coefficients: Vec<f64>) -> Self {
        let coefficients = if coefficients.is_empty() {
            vec![0.0]
        } else {
            coefficients
        };
        Polynomial { coefficients }
    }

    /// The coefficients `a_0, a_1, ...` in increasing power of `s`.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The degree (number of coefficients minus one).
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Evaluates `p(s)` by Horner's rule (no allocation).
    pub fn eval(&self, s: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, &a| acc * s + a)
    }

    /// Evaluates the derivative `dp/ds` (no allocation).
    pub fn eval_derivative(&self, s: f64) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .skip(1)
            .rev()
            .fold(0.0, |acc, (j, &a)| acc * s + j as f64 * a)
    }

    /// The product `p q`.
    pub fn mul(&self, other: &Polynomial) -> Polynomial {
        let mut c = vec![0.0; self.coefficients.len() + other.coefficients.len() - 1];
        for (i, &a) in self.coefficients.iter().enumerate() {
            for (j, &b) in other.coefficients.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Polynomial::new(c)
    }

    /// The linear combination `alpha p + gamma q`.
    pub fn combine(&self, alpha: f64, other: &Polynomial, gamma: f64) -> Polynomial {
        let n = self.coefficients.len().max(other.coefficients.len());
        let c = (0..n)
            .map(|j| {
                alpha * self.coefficients.get(j).copied().unwrap_or(0.0)
                    + gamma * other.coefficients.get(j).copied().unwrap_or(0.0)
            })
            .collect();
        Polynomial::new(c)
    }

    /// The power `p^n` (`p^0 = 1`).
    pub fn pow(&self, n: u32) -> Polynomial {
        let mut out = Polynomial::new(vec![1.0]);
        for _ in 0..n {
            out = out.mul(self);
        }
        out
    }

    /// The exact moment `int_0^1 s^k p(s) ds = sum_j a_j / (j + k + 1)`.
    pub fn moment(&self, k: u32) -> f64 {
        self.coefficients
            .iter()
            .enumerate()
            .map(|(j, &a)| a / (j as f64 + k as f64 + 1.0))
            .sum()
    }

    /// Least-squares fit of a polynomial of degree `order` to the points `(s_i, y_i)`,
    /// solved by a Householder QR factorisation of the Vandermonde matrix in `s`
    /// (never by the normal equations, which square its condition number).
    ///
    /// `field` names the data in the error if the problem is rank deficient.
    ///
    /// # Errors
    /// [`MorphologyError::TooFewSamples`] with fewer than `order + 1` points,
    /// [`MorphologyError::RankDeficient`] if the abscissae do not determine the polynomial.
    pub fn fit(
        s: &[f64],
        y: &[f64],
        order: usize,
        field: &str,
    ) -> Result<Polynomial, MorphologyError> {
        let n = s.len();
        let m = order + 1;
        if y.len() != n {
            return Err(MorphologyError::LengthMismatch {
                field: field.to_string(),
                expected: n,
                found: y.len(),
            });
        }
        if n < m {
            return Err(MorphologyError::TooFewSamples {
                field: field.to_string(),
                samples: n,
                order,
                needed: m,
            });
        }
        let a = DMatrix::from_fn(n, m, |i, j| s[i].powi(j as i32));
        let b = DVector::from_column_slice(y);
        let qr = a.qr();
        let r = qr.r();
        let scale = (0..m).map(|j| r[(j, j)].abs()).fold(0.0, f64::max);
        if (0..m).any(|j| r[(j, j)].abs() <= scale * 1e-13) {
            return Err(MorphologyError::RankDeficient {
                field: field.to_string(),
                order,
            });
        }
        let qtb = qr.q().transpose() * b;
        let x = r
            .solve_upper_triangular(&qtb)
            .ok_or_else(|| MorphologyError::RankDeficient {
                field: field.to_string(),
                order,
            })?;
        Ok(Polynomial::new(x.iter().copied().collect()))
    }
}

/// The `i`-th node and weight (`i < n`) of the `n`-point Gauss-Legendre rule on [0, 1],
/// which integrates every polynomial of degree `<= 2n - 1` exactly.
///
/// The node is the root of the Legendre polynomial P_n found by Newton's method from
/// Tricomi's initial guess, P_n and P_n' by the three-term recurrence; the weight is
/// `2 / ((1 - x^2) P_n'(x)^2)` mapped from [-1, 1]. No allocation.
pub fn gauss_legendre_node(n: usize, i: usize) -> (f64, f64) {
    debug_assert!(i < n);
    let nf = n as f64;
    let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
    let mut dp = 1.0;
    for _ in 0..100 {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let kf = k as f64;
            let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
            p0 = p1;
            p1 = p2;
        }
        let p = if n == 0 { 1.0 } else { p1 };
        let p_prev = if n <= 1 { 1.0 } else { p0 };
        dp = nf * (x * p - p_prev) / (x * x - 1.0);
        let dx = p / dp;
        x -= dx;
        if dx.abs() < 1e-16 {
            break;
        }
    }
    let w = 2.0 / ((1.0 - x * x) * dp * dp);
    (0.5 * (1.0 - x), 0.5 * w)
}

/// `int_0^1 f(s) ds` for a polynomial `f` of degree `<= degree`, exactly (up to rounding)
/// by the Gauss-Legendre rule of `degree / 2 + 1` points. Evaluating `f` at the nodes avoids
/// expanding products and powers into monomial coefficients, whose cancellation would lose
/// up to eight digits for the cube of the Monarch chord.
pub fn integrate_exact<F: Fn(f64) -> f64>(f: F, degree: usize) -> f64 {
    let n = degree / 2 + 1;
    (0..n)
        .map(|i| {
            let (s, w) = gauss_legendre_node(n, i);
            w * f(s)
        })
        .sum()
}

/// The most negative value of `p` on [0, 1], if it is negative: a fine grid locates the
/// local minima and a golden-section search refines each one.
pub(crate) fn negative_minimum(p: &Polynomial) -> Option<(f64, f64)> {
    const N: usize = 1024;
    let scale = (0..=N)
        .map(|i| p.eval(i as f64 / N as f64).abs())
        .fold(0.0, f64::max);
    let tolerance = 1e-12 * scale;
    let mut worst: Option<(f64, f64)> = None;
    let mut consider = |s: f64, v: f64| {
        if v < -tolerance && worst.is_none_or(|(_, w)| v < w) {
            worst = Some((s, v));
        }
    };
    consider(0.0, p.eval(0.0));
    consider(1.0, p.eval(1.0));
    for i in 1..N {
        let (a, b, c) = (
            p.eval((i - 1) as f64 / N as f64),
            p.eval(i as f64 / N as f64),
            p.eval((i + 1) as f64 / N as f64),
        );
        if b <= a && b <= c {
            let (mut lo, mut hi) = ((i - 1) as f64 / N as f64, (i + 1) as f64 / N as f64);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..60 {
                let x1 = hi - g * (hi - lo);
                let x2 = lo + g * (hi - lo);
                if p.eval(x1) < p.eval(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let s = 0.5 * (lo + hi);
            let (s, v) = if p.eval(s) <= b {
                (s, p.eval(s))
            } else {
                (i as f64 / N as f64, b)
            };
            consider(s, v);
        }
    }
    worst
}
