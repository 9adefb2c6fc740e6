//! The measured planform (shape-preserving piecewise cubics through edge samples) against
//! closed forms: a rectangle and a linear taper (reproduced exactly), an ellipse (converging
//! at the order its square-root tip allows), no overshoot, exact integrals, TOML, errors.

use danaus_morphology::{MeasuredPlanform, MorphologyError, PlanformSpec, WingPlanform};

use super::common::{gauss5, rel};

fn planform(r: &[f64], le: impl Fn(f64) -> f64, te: impl Fn(f64) -> f64) -> WingPlanform {
    WingPlanform::from_measured(&MeasuredPlanform {
        r: r.to_vec(),
        leading_edge: r.iter().map(|&x| le(x)).collect(),
        trailing_edge: r.iter().map(|&x| te(x)).collect(),
    })
    .unwrap()
}

/// Uneven stations on [0, l]: r_i = l (i/n + 0.3 sin(pi i/n) / n).
fn stations(l: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64;
            l * (s + 0.3 * (std::f64::consts::PI * s).sin() / n as f64)
        })
        .collect()
}

#[test]
fn a_linear_taper_is_reproduced_exactly() {
    // c_LE = a + b r, c_TE = -(p + q r): linear edges are their own monotone cubics.
    let (l, a, b, p, q) = (0.05, 0.004, 0.1, 0.012, 0.2);
    let w = planform(&stations(l, 7), |r| a + b * r, |r| -(p + q * r));
    let (c0, c1) = (a + p, b + q); // c(r) = c0 + c1 r
    for k in 0..4u32 {
        let kf = k as f64;
        // int_0^l r^k (c0 + c1 r) dr
        let want = l.powi(k as i32 + 1) * (c0 / (kf + 1.0) + c1 * l / (kf + 2.0));
        assert!(rel(w.chord_integral(k, 1), want) < 1e-14, "k = {k}");
    }
    // int (c_LE^2 - c_TE^2) dr and the plate mass centre, by independent Gauss quadrature
    // of the exact edges (the integrand is a quadratic: 5-point Gauss is exact).
    let e2 = gauss5(&|r| (a + b * r).powi(2) - (p + q * r).powi(2), 0.0, l, 1);
    assert!(rel(w.edge_integral(0, 2), e2) < 1e-13);
    // A rectangle is the taper with b = q = 0.
    let rect = planform(&stations(l, 4), |_| a, |_| -p);
    assert!(rel(rect.area(), l * (a + p)) < 1e-15);
    assert!(rel(rect.plate_mass_centre().y, 0.5 * l) < 1e-15);
    assert!(rel(rect.plate_mass_centre().x, 0.5 * (a - p)) < 1e-14);
    assert!(rel(rect.chord_integral(2, 3), l.powi(3) / 3.0 * (a + p).powi(3)) < 1e-14);
}

#[test]
fn an_ellipse_converges_to_its_closed_form_area() {
    // c_LE = -c_TE = (c0/2) sqrt(1 - (r/l)^2): area pi l c0 / 4. The square-root tip limits
    // any piecewise polynomial: the last segment carries an error of order h^(3/2), so
    // doubling the stations divides the area error by about 2^(3/2) = 2.83.
    let (l, c0) = (0.06, 0.03);
    let half = move |r: f64| 0.5 * c0 * (1.0 - (r / l).powi(2)).max(0.0).sqrt();
    let exact = std::f64::consts::PI * l * c0 / 4.0;
    let error = |n: usize| {
        let r: Vec<f64> = (0..=n).map(|i| l * i as f64 / n as f64).collect();
        (planform(&r, half, move |r| -half(r)).area() - exact).abs() / exact
    };
    let (e1, e2, e3) = (error(40), error(80), error(160));
    assert!(e1 < 5e-3, "{e1}");
    for ratio in [e1 / e2, e2 / e3] {
        assert!((ratio - 2f64.powf(1.5)).abs() < 0.35, "ratio {ratio}");
    }
}

#[test]
fn edges_do_not_overshoot_monotone_data() {
    // Shape preservation: on a segment where the samples rise (fall) the interpolant rises
    // (falls) and stays between them; a polynomial fit would ripple near the sharp tip.
    let (l, c0) = (0.06, 0.03);
    let half = move |r: f64| 0.5 * c0 * (1.0 - (r / l).powi(2)).max(0.0).sqrt();
    let r = stations(l, 12);
    let w = planform(&r, half, move |r| -half(r));
    for seg in r.windows(2) {
        let (lo, hi) = (
            half(seg[0]).min(half(seg[1])),
            half(seg[0]).max(half(seg[1])),
        );
        // Round-off of the cubic's monomial sum: a few ulp of the segment's values.
        let tol = 1e-15 * hi;
        let mut previous = w.leading_edge(seg[0]);
        for j in 1..=50 {
            let x = seg[0] + (seg[1] - seg[0]) * j as f64 / 50.0;
            let v = w.leading_edge(x);
            assert!(
                v >= lo - tol && v <= hi + tol,
                "overshoot at {x}: {v} not in [{lo}, {hi}]"
            );
            assert!(v <= previous + tol, "not monotone at {x}");
            previous = v;
        }
        // and it interpolates
        assert!((w.leading_edge(seg[1]) - half(seg[1])).abs() <= tol);
    }
}

#[test]
fn integrals_are_exact_against_independent_quadrature() {
    // A wavy measured wing: every moment int r^k c^n and int r^k (c_LE^n - c_TE^n) against
    // 5-point Gauss on 64 panels per segment (exact to round-off for these cubics' powers
    // up to degree 9, and converged far below 1e-12 for the higher ones).
    let r = stations(0.05, 9);
    let w = planform(
        &r,
        |x| 0.01 + 0.004 * (120.0 * x).sin(),
        |x| -0.02 + 0.003 * (90.0 * x).cos(),
    );
    for k in 0..4u32 {
        for n in 1..4u32 {
            let mut c = 0.0;
            let mut e = 0.0;
            for seg in r.windows(2) {
                c += gauss5(
                    &|x| x.powi(k as i32) * w.chord(x).powi(n as i32),
                    seg[0],
                    seg[1],
                    64,
                );
                e += gauss5(
                    &|x| {
                        x.powi(k as i32)
                            * (w.leading_edge(x).powi(n as i32) - w.trailing_edge(x).powi(n as i32))
                    },
                    seg[0],
                    seg[1],
                    64,
                );
            }
            assert!(rel(w.chord_integral(k, n), c) < 1e-12, "k={k} n={n}");
            assert!(rel(w.edge_integral(k, n), e) < 1e-12, "k={k} n={n}");
        }
    }
}

#[test]
fn toml_round_trip_and_errors() {
    let spec = PlanformSpec::Measured(MeasuredPlanform {
        r: vec![0.0, 0.02, 0.05],
        leading_edge: vec![0.004, 0.008, 0.002],
        trailing_edge: vec![-0.01, -0.02, -0.001],
    });
    let text = toml::to_string(&spec).unwrap();
    assert!(text.contains("kind = \"measured\""));
    let back: PlanformSpec = toml::from_str(&text).unwrap();
    assert_eq!(back, spec);
    let w = WingPlanform::from_spec(&back).unwrap();
    assert_eq!(w.span(), 0.05);
    let bad = |r: Vec<f64>, le: Vec<f64>, te: Vec<f64>| {
        WingPlanform::from_measured(&MeasuredPlanform {
            r,
            leading_edge: le,
            trailing_edge: te,
        })
        .unwrap_err()
    };
    assert!(matches!(
        bad(vec![0.0], vec![0.1], vec![0.0]),
        MorphologyError::TooFewSamples { .. }
    ));
    assert!(matches!(
        bad(vec![0.0, 0.02, 0.01], vec![0.1; 3], vec![0.0; 3]),
        MorphologyError::NonMonotonic { index: 2, .. }
    ));
    assert!(matches!(
        bad(vec![0.0, 0.02], vec![0.1, f64::NAN], vec![0.0; 2]),
        MorphologyError::NotFinite { .. }
    ));
    assert!(matches!(
        bad(vec![0.0, 0.02], vec![0.1, -0.1], vec![0.0; 2]),
        MorphologyError::NegativeChord { .. }
    ));
    assert!(matches!(
        bad(vec![0.0, 0.02], vec![0.1; 3], vec![0.0; 2]),
        MorphologyError::LengthMismatch { .. }
    ));
}
