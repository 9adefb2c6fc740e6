//! Special functions needed by Ellington's beta-distribution planform: `ln Gamma` and
//! `ln B(a, b)`.

/// `ln Gamma(x)` for `x > 0`.
///
/// The argument is shifted up by the recurrence `Gamma(x + 1) = x Gamma(x)` until it is at
/// least 15, where Stirling's asymptotic series truncated after the `x^-11` term is accurate
/// to about 1e-16 relative.
pub fn ln_gamma(x: f64) -> f64 {
    debug_assert!(x > 0.0);
    let mut x = x;
    let mut shift = 0.0;
    while x < 15.0 {
        shift += x.ln();
        x += 1.0;
    }
    let inv = 1.0 / x;
    let inv2 = inv * inv;
    // Stirling: B_2k / (2k (2k - 1) x^(2k - 1)), k = 1..6.
    let series = inv
        * (1.0 / 12.0
            + inv2
                * (-1.0 / 360.0
                    + inv2
                        * (1.0 / 1260.0
                            + inv2
                                * (-1.0 / 1680.0
                                    + inv2 * (1.0 / 1188.0 + inv2 * (-691.0 / 360360.0))))));
    (x - 0.5) * x.ln() - x + 0.5 * (2.0 * std::f64::consts::PI).ln() + series - shift
}

/// `ln B(a, b) = ln Gamma(a) + ln Gamma(b) - ln Gamma(a + b)` for `a, b > 0`.
pub fn ln_beta(a: f64, b: f64) -> f64 {
    ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_at_integers_and_half_integers() {
        // Gamma(n) = (n - 1)!, Gamma(1/2) = sqrt(pi).
        let mut factorial = 1.0_f64;
        for n in 1..25 {
            if n > 1 {
                factorial *= (n - 1) as f64;
            }
            let err = (ln_gamma(n as f64) - factorial.ln()).abs();
            assert!(
                err < 1e-13 * factorial.ln().abs().max(1.0),
                "n = {n}: {err}"
            );
        }
        let half = ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln();
        assert!(half.abs() < 1e-14, "{half}");
        // Gamma(x + 1) = x Gamma(x) across the shift threshold.
        for &x in &[0.3, 1.7, 7.25, 14.5, 14.99, 15.01, 33.3] {
            let d = ln_gamma(x + 1.0) - ln_gamma(x) - f64::ln(x);
            assert!(d.abs() < 1e-13, "x = {x}: {d}");
        }
    }

    #[test]
    fn beta_matches_integer_closed_form() {
        // B(m, n) = (m - 1)! (n - 1)! / (m + n - 1)!
        let b = ln_beta(3.0, 4.0).exp();
        assert!((b - 2.0 * 6.0 / 720.0).abs() < 1e-15);
    }
}
