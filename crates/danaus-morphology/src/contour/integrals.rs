//! The exact integrals of a polygon: closed forms, no quadrature.
//!
//! **Region moments (Green's theorem per edge).** Split the polygon into the signed
//! triangles `(0, P_i, P_{i+1})` of its edges (Green's theorem for `int int f dA` with the
//! origin as the apex; the signs cancel what lies outside). On the triangle
//! `u P + v Q` (`u, v >= 0`, `u + v <= 1`, Jacobian `det[P Q]`) the monomial
//! `r^p x^q` expands binomially and `int int u^a v^b = a! b! / (a + b + 2)!`, so
//!
//! `int int_W r^p x^q dA = sum_i det_i sum_{a<=p, b<=q} C(p,a) C(q,b) r_i^a r_{i+1}^(p-a)
//! x_i^b x_{i+1}^(q-b) / ((N + 2)(N + 1) C(N, a + b))`, `N = p + q`,
//! `det_i = r_i x_{i+1} - r_{i+1} x_i`.
//!
//! **Chord powers (Bernstein form per linear piece).** On a piece `[r_a, r_b]` where the
//! chord is linear from `c_a` to `c_b`, with `r = (1 - t) r_a + t r_b`,
//!
//! `int r^k c^n dr = (r_b - r_a) sum_{i<=k, j<=n} C(k,i) C(n,j) r_a^(k-i) r_b^i
//! c_a^(n-j) c_b^j / ((N + 1) C(N, i + j))`, `N = k + n`
//!
//! (`int_0^1 (1 - t)^m t^l dt = m! l! / (m + l + 1)!`). With `r, c >= 0` every term is
//! non-negative: no cancellation.

/// The binomial coefficient `C(n, k)` as a float (exact below 2^53).
fn binomial(n: u32, k: u32) -> f64 {
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, j| acc * f64::from(n - j) / f64::from(j + 1))
}

/// `int int_W r^p x^q dA` over the polygon `vertices` (either orientation gives the signed
/// result; counter-clockwise in `(r, x)` is positive), exact: Green's theorem per edge, the
/// closed form in the module documentation.
pub(crate) fn region_moment(vertices: &[[f64; 2]], p: u32, q: u32) -> f64 {
    let n = vertices.len();
    let total = p + q;
    let scale = 1.0 / (f64::from(total + 2) * f64::from(total + 1));
    (0..n)
        .map(|i| {
            let ([r0, x0], [r1, x1]) = (vertices[i], vertices[(i + 1) % n]);
            let det = r0 * x1 - r1 * x0;
            let mut sum = 0.0;
            for a in 0..=p {
                let ra = binomial(p, a) * r0.powi(a as i32) * r1.powi((p - a) as i32);
                for b in 0..=q {
                    let xb = binomial(q, b) * x0.powi(b as i32) * x1.powi((q - b) as i32);
                    sum += ra * xb / binomial(total, a + b);
                }
            }
            det * sum
        })
        .sum::<f64>()
        * scale
}

/// `int_{r_a}^{r_b} r^k c(r)^n dr` for the linear chord `c` from `c_a` at `r_a` to `c_b` at
/// `r_b`, exact: the Bernstein closed form in the module documentation.
pub(crate) fn linear_piece_integral(ra: f64, rb: f64, ca: f64, cb: f64, k: u32, n: u32) -> f64 {
    let total = k + n;
    let mut sum = 0.0;
    for i in 0..=k {
        let r = binomial(k, i) * ra.powi((k - i) as i32) * rb.powi(i as i32);
        for j in 0..=n {
            let c = binomial(n, j) * ca.powi((n - j) as i32) * cb.powi(j as i32);
            sum += r * c / binomial(total, i + j);
        }
    }
    (rb - ra) * sum / f64::from(total + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binomials_are_pascals_triangle() {
        for n in 1..20u32 {
            for k in 1..n {
                let want = binomial(n - 1, k - 1) + binomial(n - 1, k);
                assert_eq!(binomial(n, k), want, "C({n}, {k})");
            }
            assert_eq!(binomial(n, 0), 1.0);
            assert_eq!(binomial(n, n), 1.0);
        }
    }

    #[test]
    fn a_linear_piece_integrates_monomials_exactly() {
        // int_1^3 r^2 (2 r)^1 dr = 2 (3^4 - 1) / 4 = 40: the chord c = 2r from 2 to 6.
        assert!((linear_piece_integral(1.0, 3.0, 2.0, 6.0, 2, 1) - 40.0).abs() < 1e-13);
        // int_0^2 (1 + r)^3 dr = (3^4 - 1) / 4 = 20.
        assert!((linear_piece_integral(0.0, 2.0, 1.0, 3.0, 0, 3) - 20.0).abs() < 1e-13);
    }

    #[test]
    fn the_unit_square_has_its_closed_form_moments() {
        // int_0^1 int_0^1 r^p x^q = 1 / ((p + 1)(q + 1)); clockwise gives the negative.
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let mut clockwise = square;
        clockwise.reverse();
        for p in 0..5 {
            for q in 0..5 {
                let want = 1.0 / f64::from((p + 1) * (q + 1));
                assert!((region_moment(&square, p, q) - want).abs() < 1e-15);
                assert!((region_moment(&clockwise, p, q) + want).abs() < 1e-15);
            }
        }
    }
}
