//! The Berman & Wang (2007) laws against their published shapes: the sine and triangle
//! limits of the flapping shape K, the sine and square limits of the pitch shape C, their
//! convergence orders, exact derivatives against Richardson differences, and the
//! conversion between B&W's sine time origin and a cosine origin (a quarter period).

use std::f64::consts::PI;

use danaus_kinematics::AngleLaw;
use danaus_test_support::richardson;

const F: f64 = 10.0;
const OMEGA: f64 = 2.0 * PI * F;

fn flap(k: f64, phase_deg: f64) -> AngleLaw {
    AngleLaw::BermanWangFlapping {
        amplitude_deg: 60.0,
        shape_k: k,
        phase_deg,
        offset_deg: 0.0,
    }
}

fn pitch(c: f64, phase_deg: f64) -> AngleLaw {
    AngleLaw::BermanWangPitch {
        amplitude_deg: 45.0,
        shape_c: c,
        phase_deg,
        offset_deg: 0.0,
    }
}

/// The largest deviation of a law from a reference shape over 2000 instants of a period.
fn max_error(law: &AngleLaw, shape: impl Fn(f64) -> f64) -> f64 {
    let c = law.compile(F);
    (0..2000)
        .map(|i| i as f64 / 2000.0 / F)
        .map(|t| (c.evaluate(t).value - shape(OMEGA * t)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn flapping_shape_k_goes_from_the_sine_to_the_triangle() {
    let a = 60f64.to_radians();
    // K -> 0: asin(K s)/asin(K) = s (1 + K^2 (s^2 - 1)/6 + O(K^4)), error O(K^2): halving
    // K quarters the distance to the sine (ratio 4 up to O(K^2)).
    let e = |k: f64| max_error(&flap(k, 0.0), |x| a * x.sin());
    let (e1, e2) = (e(0.2), e(0.1));
    assert!((e1 / e2 - 4.0).abs() < 0.1, "ratio {}", e1 / e2);
    // Leading term: max over s of |s (s^2 - 1)| K^2 / 6 = (2 / (3 sqrt 3)) K^2 / 6.
    let lead = a * 2.0 / (3.0 * 3f64.sqrt()) * 0.01 / 6.0;
    assert!((e2 / lead - 1.0).abs() < 0.02, "{e2} vs {lead}");
    // K -> 1: the triangle (2A/pi) asin(sin x); the distance vanishes like sqrt(1 - K)
    // (the asin's square-root cusp at the reversals), ratio 2 per factor-4 step.
    let tri = |x: f64| 2.0 * a / PI * x.sin().asin();
    let (t1, t2) = (
        max_error(&flap(1.0 - 1e-4, 0.0), tri),
        max_error(&flap(1.0 - 0.25e-4, 0.0), tri),
    );
    assert!((t1 / t2 - 2.0).abs() < 0.2, "ratio {}", t1 / t2);
    assert!(max_error(&flap(1.0, 0.0), tri) < 1e-13);
}

#[test]
fn pitch_shape_c_goes_from_the_sine_to_the_square_wave() {
    let a = 45f64.to_radians();
    // C -> 0: tanh(C s)/tanh(C) = s (1 + C^2 (1 - s^2)/3 + O(C^4)): ratio 4 per halving.
    let e = |c: f64| max_error(&pitch(c, 0.0), |x| a * x.sin());
    assert!((e(0.1) / e(0.05) - 4.0).abs() < 0.05);
    // C -> infinity: away from the reversals (|sin x| >= d) the distance to the square
    // wave A sgn(sin x) is A (1 - tanh(C |s|)/tanh C) <= 2 A exp(-2 C d) (1 + small).
    let d = 0.2;
    for c in [5.0, 10.0, 20.0] {
        let law = pitch(c, 0.0).compile(F);
        let mut worst = 0.0f64;
        for i in 0..2000 {
            let t = i as f64 / 2000.0 / F;
            let s = (OMEGA * t).sin();
            if s.abs() >= d {
                let square = a * s.signum();
                worst = worst.max((law.evaluate(t).value - square).abs());
            }
        }
        let bound = 2.0 * a * (-2.0 * c * d).exp() * 1.01;
        assert!(worst <= bound, "C = {c}: {worst} > {bound}");
        // and it is that close: the bound is reached at the sampled |s| nearest d.
        assert!(worst > 0.5 * bound * (-2.0 * c * 0.01).exp(), "C = {c}");
    }
}

#[test]
fn derivatives_are_exact_against_richardson_differences() {
    // h = 1e-5 T: Richardson's O(h^4) truncation ~ (omega h)^4 |a^(5)| ~ 1e-16 relative for
    // these shapes (|a^(5)| <~ 1e3 omega^5 A at K = 0.9, C = 3), round-off ~1e-16 / 1e-5
    // relative: 1e-9 of the derivative's scale is a wide margin that a wrong formula
    // (an error of order one in some term) cannot meet.
    let h = 1e-5 / F;
    for law in [
        flap(0.3, 20.0),
        flap(0.9, -40.0),
        pitch(0.5, 30.0),
        pitch(3.0, 100.0),
    ] {
        let c = law.compile(F);
        let scale_rate = 10.0 * OMEGA;
        let scale_acc = 100.0 * OMEGA * OMEGA;
        for i in 0..97 {
            let t = (i as f64 + 0.31) / 97.0 / F;
            let s = c.evaluate(t);
            let rate = richardson(
                |h| (c.evaluate(t + h).value - c.evaluate(t - h).value) / (2.0 * h),
                h,
            );
            let acc = richardson(
                |h| (c.evaluate(t + h).rate - c.evaluate(t - h).rate) / (2.0 * h),
                h,
            );
            assert!(
                (rate - s.rate).abs() < 1e-9 * scale_rate,
                "{law:?} t={t}: {rate} vs {}",
                s.rate
            );
            assert!(
                (acc - s.acceleration).abs() < 1e-9 * scale_acc,
                "{law:?} t={t}: {acc} vs {}",
                s.acceleration
            );
        }
    }
}

#[test]
fn sine_origin_and_cosine_origin_differ_by_a_quarter_period() {
    // Berman & Wang write every angle with sin(2 pi f t + phase); a fit with a cosine
    // origin (as the authors' Fourier series, a(t) = A0 + AN cos + BN sin) starts a quarter
    // period earlier: the law with phase p + 90 deg at t equals the law with phase p at
    // t + T/4, and phase 90 deg puts the top of the stroke at t = 0 (an even function).
    let quarter = 0.25 / F;
    for (a, b) in [
        (flap(0.7, 10.0), flap(0.7, 100.0)),
        (pitch(2.0, -30.0), pitch(2.0, 60.0)),
    ] {
        let (a, b) = (a.compile(F), b.compile(F));
        for i in 0..50 {
            let t = i as f64 * 0.0037;
            let (x, y) = (a.evaluate(t + quarter), b.evaluate(t));
            assert!((x.value - y.value).abs() < 1e-14);
            assert!((x.rate - y.rate).abs() < 1e-10 * OMEGA);
        }
    }
    let even = flap(0.7, 90.0).compile(F);
    assert!((even.evaluate(0.0).value - 60f64.to_radians()).abs() < 1e-15);
    for t in [0.003, 0.017, 0.041] {
        assert!((even.evaluate(t).value - even.evaluate(-t).value).abs() < 1e-14);
    }
    // B&W's deviation theta_m cos(2 pi N f t + Phi) is Danaus's deviation law with
    // phase Phi + 90 deg.
    let dev = AngleLaw::BermanWangDeviation {
        amplitude_deg: 5.0,
        harmonic: 2,
        phase_deg: 30.0 + 90.0,
        offset_deg: 0.0,
    }
    .compile(F);
    for i in 0..50 {
        let t = i as f64 * 0.0021;
        let bw = 5f64.to_radians() * (2.0 * OMEGA * t + 30f64.to_radians()).cos();
        assert!((dev.evaluate(t).value - bw).abs() < 1e-15);
    }
}
