//! Independent numerical quadrature for the tests (not the crate's polynomial algebra).
#![allow(dead_code)]

/// Adaptive Simpson quadrature of `f` over `[a, b]` to a tolerance `rel_tol` relative to
/// `int |f|` (estimated by a coarse Gauss rule); subdivision also stops where the local
/// correction falls to round-off.
pub fn simpson<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, rel_tol: f64) -> f64 {
    let tol = rel_tol * gauss5(&|x| f(x).abs(), a, b, 16).max(f64::MIN_POSITIVE);
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    simpson_step(f, a, b, fa, fm, fb, whole, tol, 40)
}

#[allow(clippy::too_many_arguments)]
fn simpson_step<F: Fn(f64) -> f64>(
    f: &F,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if depth == 0 || delta.abs() <= 15.0 * tol || delta.abs() <= 1e-15 * (left + right).abs() {
        left + right + delta / 15.0
    } else {
        simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
            + simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
    }
}

/// Composite 5-point Gauss-Legendre quadrature with `panels` equal panels (exact for
/// polynomials of degree <= 9 on each panel).
pub fn gauss5<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, panels: usize) -> f64 {
    // Nodes and weights on [-1, 1]: roots of P_5.
    let x = [
        0.0,
        (5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
        (5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
    ];
    let w = [
        128.0 / 225.0,
        (322.0 + 13.0 * 70.0f64.sqrt()) / 900.0,
        (322.0 - 13.0 * 70.0f64.sqrt()) / 900.0,
    ];
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for i in 0..panels {
        let c = a + (i as f64 + 0.5) * h;
        let half = 0.5 * h;
        sum += w[0] * f(c);
        for j in 1..3 {
            sum += w[j] * (f(c - half * x[j]) + f(c + half * x[j]));
        }
    }
    sum * 0.5 * h
}

pub use danaus_test_support::rel;
