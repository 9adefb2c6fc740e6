//! Exact spanwise integrals against independent numerical quadrature of the evaluated
//! chord and edges.

use super::common::{gauss5, rel, simpson};
use danaus_morphology::{Insect, WingPlanform};

fn check_planform(w: &WingPlanform, tol: f64, label: &str) {
    let l = w.span();
    for n in 1..=3u32 {
        for k in 0..=3u32 {
            let f = |r: f64| r.powi(k as i32) * w.chord(r).powi(n as i32);
            let q = simpson(&f, 0.0, l, 1e-14);
            let exact = w.chord_integral(k, n);
            assert!(
                rel(exact, q) < tol,
                "{label}: int r^{k} c^{n}: exact {exact:e}, quadrature {q:e}"
            );
            let g = |r: f64| {
                r.powi(k as i32)
                    * (w.leading_edge(r).powi(n as i32) - w.trailing_edge(r).powi(n as i32))
            };
            let q = simpson(&g, 0.0, l, 1e-14);
            let exact = w.edge_integral(k, n);
            assert!(
                (exact - q).abs() < tol * q.abs().max(1e-3 * w.chord_integral(k, n).abs()),
                "{label}: int r^{k} (c_LE^{n} - c_TE^{n}): exact {exact:e}, quadrature {q:e}"
            );
        }
    }
}

#[test]
fn monarch_polynomial_integrals_match_adaptive_simpson() {
    check_planform(Insect::monarch().wing(), 1e-12, "monarch");
}

#[test]
fn monarch_polynomial_integrals_match_gauss_legendre_exactly() {
    // c^3 r^3 has degree 21: 5-point Gauss on 4 panels is exact only up to degree 9 per
    // panel, so use the low-degree ones, where a single panel must already be exact.
    let w = Insect::monarch().wing().clone();
    let l = w.span();
    for k in 0..=3u32 {
        let f = |r: f64| r.powi(k as i32) * w.chord(r);
        let q = gauss5(&f, 0.0, l, 1);
        assert!(rel(w.chord_integral(k, 1), q) < 1e-13, "k = {k}");
    }
    // Degree 21 integrand: converge with panels (Gauss error falls like h^10).
    let f = |r: f64| r.powi(3) * w.chord(r).powi(3);
    let q = gauss5(&f, 0.0, l, 64);
    assert!(rel(w.chord_integral(3, 3), q) < 1e-13);
}

#[test]
fn area_and_moments_are_the_paper_definitions() {
    let w = Insect::monarch().wing().clone();
    let l = w.span();
    let s = simpson(&|r| w.chord(r), 0.0, l, 1e-14);
    assert!(rel(w.area(), s) < 1e-12);
    for k in 1..=3u32 {
        let sk = simpson(&|r: f64| r.powi(k as i32) * w.chord(r), 0.0, l, 1e-14);
        let rk = (sk / (s * l.powi(k as i32))).powf(1.0 / k as f64);
        assert!(rel(w.radius_of_moment(k), rk) < 1e-11, "r{k}");
        // S_k = (r_k l)^k S, eq. (15).
        assert!(
            rel(
                w.area_moment(k),
                (w.radius_of_moment(k) * l).powi(k as i32) * w.area()
            ) < 1e-12
        );
    }
    // Normalised chord c~ = c l / S has unit mean, eq. (12); v~ = int c~^2, eq. (16).
    let ct = |x: f64| w.chord(x * l) * l / w.area();
    assert!((simpson(&ct, 0.0, 1.0, 1e-14) - 1.0).abs() < 1e-12);
    let v = simpson(&|x| ct(x).powi(2), 0.0, 1.0, 1e-14);
    assert!(rel(w.virtual_mass(), v) < 1e-11);
    for k in 1..=2u32 {
        let m = simpson(&|x: f64| ct(x).powi(2) * x.powi(k as i32), 0.0, 1.0, 1e-14);
        assert!(rel(w.virtual_mass_radius(k), (m / v).powf(1.0 / k as f64)) < 1e-11);
    }
    // The radii of moments are power means of r~ weighted by c~: strictly increasing in k.
    assert!(w.radius_of_moment(1) < w.radius_of_moment(2));
    assert!(w.radius_of_moment(2) < w.radius_of_moment(3));
}

#[test]
fn beta_planform_integrals_match_quadrature() {
    let w = WingPlanform::from_beta(0.061, 1.275e-3, 0.4976, 0.5433).unwrap();
    // The beta chord has a non-smooth r^(p-1) root and tip: Simpson converges slower.
    check_planform(&w, 1e-8, "beta");
    // Integer shape parameters p = q = 2 (r1 = 1/2, r2^2 = 3/10): c~ = 6 r (1 - r).
    let w = WingPlanform::from_beta(2.0, 1.0, 0.5, 0.3f64.sqrt()).unwrap();
    let (p, q) = w.beta_shape().unwrap();
    assert!((p - 2.0).abs() < 1e-12 && (q - 2.0).abs() < 1e-12);
    for &x in &[0.1, 0.37, 0.5, 0.9] {
        let exact = 0.5 * 6.0 * x * (1.0 - x);
        assert!((w.chord(2.0 * x) - exact).abs() < 1e-12);
    }
    check_planform(&w, 1e-12, "beta(2,2)");
}

#[test]
fn beta_planform_reproduces_its_own_r1_r2_span_and_area() {
    for &(l, s, r1, r2) in &[
        (0.061, 1.2751e-3, 0.49761, 0.54332),
        (0.01, 2.0e-5, 0.45, 0.50),
        (0.03, 3.0e-4, 0.55, 0.60),
    ] {
        let w = WingPlanform::from_beta(l, s, r1, r2).unwrap();
        assert!(rel(w.span(), l) < 1e-15);
        assert!(rel(w.area(), s) < 1e-13, "area {} vs {s}", w.area());
        assert!(rel(w.radius_of_moment(1), r1) < 1e-13);
        assert!(rel(w.radius_of_moment(2), r2) < 1e-13);
        // And by quadrature of the chord itself.
        let a = simpson(&|r| w.chord(r), 0.0, l, 1e-12);
        let m1 = simpson(&|r| r * w.chord(r), 0.0, l, 1e-12);
        let m2 = simpson(&|r| r * r * w.chord(r), 0.0, l, 1e-12);
        assert!(rel(a, s) < 1e-8);
        assert!(rel(m1 / (a * l), r1) < 1e-8);
        assert!(rel((m2 / (a * l * l)).sqrt(), r2) < 1e-8);
        // Edges split the chord about the span axis.
        let r = 0.4 * l;
        assert!((w.leading_edge(r) - w.trailing_edge(r) - w.chord(r)).abs() < 1e-15);
    }
}

#[test]
fn beta_fit_to_the_monarch_r1_r2_approximates_its_area_weighted_parameters() {
    // A user with only (l, S, r1, r2) gets the same first two moments as the measured wing.
    let m = Insect::monarch();
    let w = m.wing();
    let b = WingPlanform::from_beta(
        w.span(),
        w.area(),
        w.radius_of_moment(1),
        w.radius_of_moment(2),
    )
    .unwrap();
    assert!(rel(b.area_moment(1), w.area_moment(1)) < 1e-12);
    assert!(rel(b.area_moment(2), w.area_moment(2)) < 1e-12);
    // The third moment is not imposed but a smooth single-hump chord gets it close.
    assert!(rel(b.radius_of_moment(3), w.radius_of_moment(3)) < 0.02);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Any admissible (r1, r2) gives a beta planform with exactly those radii.
    #[test]
    fn beta_planform_reproduces_random_r1_r2(r1 in 0.3f64..0.7, t in 0.05f64..0.6, l in 0.005f64..0.2) {
        // r2 between r1 and the largest value that keeps p, q >= 1.
        let nu_min = 1.0 / r1.min(1.0 - r1);
        let r2_max = ((r1 + nu_min * r1 * r1) / (1.0 + nu_min)).sqrt();
        let r2 = r1 + t * (r2_max - r1);
        let s = 0.3 * l * l;
        let w = WingPlanform::from_beta(l, s, r1, r2).unwrap();
        proptest::prop_assert!(rel(w.area(), s) < 1e-12);
        proptest::prop_assert!(rel(w.radius_of_moment(1), r1) < 1e-12);
        proptest::prop_assert!(rel(w.radius_of_moment(2), r2) < 1e-12);
    }
}
