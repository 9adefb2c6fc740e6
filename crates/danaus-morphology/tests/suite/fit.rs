//! The least-squares polynomial fit of the planform samples.

use danaus_morphology::polynomial::Polynomial;
use danaus_morphology::{Insect, PlanformSpec, WingPlanform};
use proptest::prelude::*;

#[test]
fn monarch_fit_satisfies_the_normal_equations() {
    // The least-squares solution leaves a residual orthogonal to every basis function s^j.
    let insect = Insect::monarch();
    let w = insect.wing();
    let PlanformSpec::Samples(samples) = w.spec() else {
        panic!("the Monarch planform comes from samples")
    };
    assert_eq!(samples.order, 6);
    let l = w.span();
    for (column, eval) in [
        (
            &samples.leading_edge,
            &(|r| w.leading_edge(r)) as &dyn Fn(f64) -> f64,
        ),
        (&samples.trailing_edge, &|r| w.trailing_edge(r)),
    ] {
        let residual: Vec<f64> = samples
            .r
            .iter()
            .zip(column.iter())
            .map(|(&r, &y)| y - eval(r))
            .collect();
        let rms = (residual.iter().map(|e| e * e).sum::<f64>() / residual.len() as f64).sqrt();
        // A sixth-order polynomial cannot follow the trailing edge's kink at r ~ 2.7 cm
        // closely: the rms residual is about 0.56 mm there (0.1 mm on the leading edge).
        assert!(rms < 1e-3, "rms residual {rms} m");
        let scale: f64 = column.iter().map(|y| y.abs()).sum();
        for j in 0..=6 {
            let dot: f64 = samples
                .r
                .iter()
                .zip(&residual)
                .map(|(&r, &e)| (r / l).powi(j) * e)
                .sum();
            assert!(dot.abs() < 1e-12 * scale, "normal equation {j}: {dot:e}");
        }
    }
    // The chord polynomial is c_LE - c_TE and positive over the span.
    for i in 0..=1000 {
        let r = l * i as f64 / 1000.0;
        assert!((w.chord(r) - (w.leading_edge(r) - w.trailing_edge(r))).abs() < 1e-14);
        assert!(w.chord(r) > 0.0);
    }
}

#[test]
fn perturbing_the_fit_increases_the_squared_residual() {
    let s: Vec<f64> = (0..15).map(|i| i as f64 / 14.0).collect();
    let y: Vec<f64> = s.iter().map(|&x| (3.0 * x).sin() + 0.1 * x).collect();
    let p = Polynomial::fit(&s, &y, 6, "y").unwrap();
    let sse = |q: &Polynomial| {
        s.iter()
            .zip(&y)
            .map(|(&x, &v)| (v - q.eval(x)).powi(2))
            .sum::<f64>()
    };
    let base = sse(&p);
    for j in 0..=6 {
        for &d in &[1e-4, -1e-4] {
            let mut c = p.coefficients().to_vec();
            c[j] += d;
            assert!(sse(&Polynomial::new(c)) > base);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Samples of a polynomial of degree <= order are fitted exactly.
    #[test]
    fn fit_recovers_an_exact_polynomial(
        coeffs in proptest::collection::vec(-2.0f64..2.0, 1..=7),
        extra in 0usize..8,
    ) {
        let order = 6;
        let n = order + 1 + extra;
        let s: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let truth = Polynomial::new(coeffs.clone());
        let y: Vec<f64> = s.iter().map(|&x| truth.eval(x)).collect();
        let p = Polynomial::fit(&s, &y, order, "y").unwrap();
        for i in 0..=100 {
            let x = i as f64 / 100.0;
            prop_assert!((p.eval(x) - truth.eval(x)).abs() < 1e-9);
        }
    }
}

#[test]
fn polynomial_algebra() {
    let p = Polynomial::new(vec![1.0, -2.0, 0.5]);
    let q = Polynomial::new(vec![0.3, 4.0]);
    for &x in &[-1.0, 0.0, 0.3, 2.0] {
        assert!((p.mul(&q).eval(x) - p.eval(x) * q.eval(x)).abs() < 1e-13);
        assert!((p.pow(3).eval(x) - p.eval(x).powi(3)).abs() < 1e-12);
        assert!(
            (p.combine(2.0, &q, -3.0).eval(x) - (2.0 * p.eval(x) - 3.0 * q.eval(x))).abs() < 1e-13
        );
        let h = 1e-6;
        let fd = (p.eval(x + h) - p.eval(x - h)) / (2.0 * h);
        assert!((p.eval_derivative(x) - fd).abs() < 1e-8);
    }
    // int_0^1 s^2 (1 - 2 s + s^2/2) ds = 1/3 - 1/2 + 1/10.
    assert!((p.moment(2) - (1.0 / 3.0 - 0.5 + 0.1)).abs() < 1e-15);
    assert_eq!(p.degree(), 2);
}

#[test]
fn higher_and_lower_orders_fit_the_monarch_too() {
    let insect = Insect::monarch();
    let PlanformSpec::Samples(s) = insect.wing().spec() else {
        unreachable!()
    };
    let areas: Vec<f64> = [4usize, 6, 8]
        .iter()
        .map(|&o| {
            WingPlanform::from_samples(&s.r, &s.leading_edge, &s.trailing_edge, o)
                .unwrap()
                .area()
        })
        .collect();
    // The area barely depends on the order: the data, not the basis, decide it.
    for a in &areas {
        assert!((a - areas[1]).abs() < 0.02 * areas[1], "{areas:?}");
    }
}

#[test]
fn gauss_legendre_rule_is_exact_to_its_degree() {
    use danaus_morphology::polynomial::{gauss_legendre_node, integrate_exact};
    for d in 0..=40usize {
        let exact = 1.0 / (d as f64 + 1.0);
        let q = integrate_exact(|s| s.powi(d as i32), d);
        assert!((q - exact).abs() < 1e-14, "degree {d}: {q} vs {exact}");
    }
    // Too few points for the degree: the rule is no longer exact (the test can fail).
    let n = 3;
    let q: f64 = (0..n)
        .map(|i| {
            let (s, w) = gauss_legendre_node(n, i);
            w * s.powi(6)
        })
        .sum();
    assert!((q - 1.0 / 7.0).abs() > 1e-6);
    // Weights are positive and sum to one; nodes inside (0, 1).
    for n in 1..20 {
        let mut sum = 0.0;
        for i in 0..n {
            let (s, w) = gauss_legendre_node(n, i);
            assert!(w > 0.0 && s > 0.0 && s < 1.0);
            sum += w;
        }
        assert!((sum - 1.0).abs() < 1e-14);
    }
}

#[test]
fn fit_input_errors() {
    use danaus_morphology::MorphologyError;
    let e = Polynomial::fit(&[0.0, 0.5, 1.0], &[1.0, 2.0], 1, "y").unwrap_err();
    assert!(
        matches!(
            e,
            MorphologyError::LengthMismatch {
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = Polynomial::fit(&[0.0, 1.0], &[1.0, 2.0], 2, "y").unwrap_err();
    assert!(
        matches!(e, MorphologyError::TooFewSamples { needed: 3, .. }),
        "{e}"
    );
    // Repeated abscissae leave too few distinct points.
    let e = Polynomial::fit(&[0.5, 0.5, 0.5], &[1.0, 2.0, 3.0], 2, "y").unwrap_err();
    assert!(matches!(e, MorphologyError::RankDeficient { .. }), "{e}");
}
