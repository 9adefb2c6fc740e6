//! Every angle law against finite differences, periodicity, exact means by quadrature,
//! the Berman-Wang limits and the modifiers.

use std::f64::consts::PI;

use danaus_kinematics::{AngleLaw, AngleSample};

const F: f64 = 10.2247;

/// One law of every kind, including the shape-parameter limits.
fn zoo() -> Vec<(&'static str, AngleLaw)> {
    vec![
        ("constant", AngleLaw::Constant { value_deg: 12.5 }),
        (
            "fourier",
            AngleLaw::Fourier {
                a0_deg: -0.8,
                an_deg: vec![59.7, -0.13, 0.14, 0.43, -0.07],
                bn_deg: vec![-6.5, 6.4, -2.0, 0.22, 0.06],
                harmonic: 1,
                fitted_frequency_hz: None,
            },
        ),
        (
            "fourier h=2",
            AngleLaw::Fourier {
                a0_deg: -1.97,
                an_deg: vec![-2.06, 0.5],
                bn_deg: vec![-2.6, -0.3],
                harmonic: 2,
                fitted_frequency_hz: Some(20.3),
            },
        ),
        (
            "sinusoid",
            AngleLaw::Sinusoid {
                amplitude_deg: 30.0,
                phase_deg: 40.0,
                offset_deg: -5.0,
                harmonic: 3,
            },
        ),
        bw_flap("bw flap K=1e-7", 1e-7),
        bw_flap("bw flap K=0.99e-4", 0.99e-4),
        bw_flap("bw flap K=1.01e-4", 1.01e-4),
        bw_flap("bw flap K=0.5", 0.5),
        bw_flap("bw flap K=0.99", 0.99),
        bw_pitch("bw pitch C=0", 0.0),
        bw_pitch("bw pitch C=1e-6", 1e-6),
        bw_pitch("bw pitch C=2", 2.0),
        bw_pitch("bw pitch C=8", 8.0),
        (
            "bw deviation",
            AngleLaw::BermanWangDeviation {
                amplitude_deg: 7.0,
                harmonic: 2,
                phase_deg: 30.0,
                offset_deg: 1.0,
            },
        ),
    ]
}

fn bw_flap(name: &'static str, k: f64) -> (&'static str, AngleLaw) {
    (
        name,
        AngleLaw::BermanWangFlapping {
            amplitude_deg: 60.0,
            shape_k: k,
            phase_deg: 10.0,
            offset_deg: 3.0,
        },
    )
}

fn bw_pitch(name: &'static str, c: f64) -> (&'static str, AngleLaw) {
    (
        name,
        AngleLaw::BermanWangPitch {
            amplitude_deg: 40.0,
            shape_c: c,
            phase_deg: 75.0,
            offset_deg: -2.0,
        },
    )
}

fn samples(n: usize) -> impl Iterator<Item = f64> {
    // Irregular instants over two periods, avoiding a lattice.
    (0..n).map(move |i| (i as f64 + 0.37) / n as f64 * 2.0 / F - 0.3 / F)
}

#[test]
fn derivatives_match_central_differences() {
    let h = 1e-6 / F;
    for (name, law) in zoo() {
        law.validate(name).unwrap();
        let c = law.compile(F);
        let ev = |t: f64| c.evaluate(t);
        let (mut rate_scale, mut acc_scale) = (1e-300_f64, 1e-300_f64);
        for t in samples(400) {
            rate_scale = rate_scale.max(ev(t).rate.abs());
            acc_scale = acc_scale.max(ev(t).acceleration.abs());
        }
        for t in samples(400) {
            let (p, m, s) = (ev(t + h), ev(t - h), ev(t));
            let fd_rate = (p.value - m.value) / (2.0 * h);
            let fd_acc = (p.rate - m.rate) / (2.0 * h);
            assert!(
                (fd_rate - s.rate).abs() <= 1e-6 * rate_scale + 1e-9,
                "{name}: t = {t}: rate {} vs FD {fd_rate}",
                s.rate
            );
            assert!(
                (fd_acc - s.acceleration).abs() <= 1e-6 * acc_scale + 1e-9,
                "{name}: t = {t}: acceleration {} vs FD {fd_acc}",
                s.acceleration
            );
        }
    }
}

#[test]
fn every_law_is_periodic_in_the_wingbeat() {
    let period = 1.0 / F;
    for (name, law) in zoo() {
        let c = law.compile(F);
        for t in samples(50) {
            let (a, b) = (c.evaluate(t), c.evaluate(t + 3.0 * period));
            let close = |x: f64, y: f64, s: f64| (x - y).abs() <= 1e-9 * (1.0 + s);
            assert!(close(a.value, b.value, 1.0), "{name}: value at {t}");
            assert!(close(a.rate, b.rate, a.rate.abs()), "{name}: rate at {t}");
            assert!(
                close(a.acceleration, b.acceleration, a.acceleration.abs()),
                "{name}: acceleration at {t}"
            );
        }
    }
}

/// Trapezoid rule over one period: spectrally accurate for smooth periodic functions.
fn quadrature_mean(law: &AngleLaw, n: usize) -> f64 {
    let c = law.compile(F);
    let period = 1.0 / F;
    (0..n)
        .map(|i| c.evaluate(0.013 + i as f64 * period / n as f64).value)
        .sum::<f64>()
        / n as f64
}

#[test]
fn mean_is_exact_against_quadrature() {
    for (name, law) in zoo() {
        let q = quadrature_mean(&law, 4096);
        assert!(
            (q - law.mean_deg().to_radians()).abs() < 1e-12,
            "{name}: quadrature mean {q} vs {}",
            law.mean_deg().to_radians()
        );
    }
    // The triangle wave is not smooth: the trapezoid rule converges only algebraically.
    let (_, tri) = bw_flap("", 1.0);
    assert!((quadrature_mean(&tri, 1 << 14) - 3f64.to_radians()).abs() < 1e-6);
}

#[test]
fn opposite_keeps_the_mean_and_flips_the_oscillation() {
    for (name, law) in zoo() {
        let opp = law.opposite();
        assert_eq!(opp.mean_deg(), law.mean_deg(), "{name}");
        let (c, o) = (law.compile(F), opp.compile(F));
        let mean = law.mean_deg().to_radians();
        for t in samples(60) {
            let (a, b) = (c.evaluate(t), o.evaluate(t));
            assert!((b.value - (2.0 * mean - a.value)).abs() < 1e-13, "{name}");
            assert!(
                (b.rate + a.rate).abs() <= 1e-12 * (1.0 + a.rate.abs()),
                "{name}"
            );
            assert!(
                (b.acceleration + a.acceleration).abs() <= 1e-12 * (1.0 + a.acceleration.abs()),
                "{name}"
            );
        }
    }
}

#[test]
fn scaled_amplitude_scales_the_oscillation_about_the_mean() {
    for (name, law) in zoo() {
        let s = law.scaled(0.6);
        let (c, d) = (law.compile(F), s.compile(F));
        let mean = law.mean_deg().to_radians();
        for t in samples(40) {
            let (a, b) = (c.evaluate(t), d.evaluate(t));
            assert!(
                (b.value - (mean + 0.6 * (a.value - mean))).abs() < 1e-13,
                "{name}"
            );
            assert!(
                (b.rate - 0.6 * a.rate).abs() <= 1e-12 * (1.0 + a.rate.abs()),
                "{name}"
            );
        }
    }
}

#[test]
fn phase_shift_is_a_time_shift() {
    let delta = 0.7;
    let dt = delta / (2.0 * PI * F);
    for (name, law) in zoo() {
        let (c, d) = (law.compile(F), law.phase_shifted(delta).compile(F));
        for t in samples(40) {
            let (a, b) = (c.evaluate(t + dt), d.evaluate(t));
            assert!((a.value - b.value).abs() < 1e-12, "{name}: value at {t}");
            assert!(
                (a.rate - b.rate).abs() <= 1e-11 * (1.0 + a.rate.abs()),
                "{name}: rate"
            );
            assert!(
                (a.acceleration - b.acceleration).abs() <= 1e-11 * (1.0 + a.acceleration.abs()),
                "{name}: acceleration"
            );
        }
    }
}

fn sine(amplitude_deg: f64, phase_deg: f64, offset_deg: f64) -> AngleLaw {
    AngleLaw::Sinusoid {
        amplitude_deg,
        phase_deg,
        offset_deg,
        harmonic: 1,
    }
}

fn close_samples(a: AngleSample, b: AngleSample, tol: f64) -> bool {
    (a.value - b.value).abs() <= tol
        && (a.rate - b.rate).abs() <= tol * (1.0 + a.rate.abs())
        && (a.acceleration - b.acceleration).abs() <= tol * (1.0 + a.acceleration.abs())
}

#[test]
fn berman_wang_small_shape_limits_are_the_sine() {
    let s = sine(60.0, 10.0, 3.0).compile(F);
    let s2 = sine(40.0, 75.0, -2.0).compile(F);
    for k in [1e-12, 1e-7, 1e-5] {
        let c = bw_flap("", k).1.compile(F);
        for t in samples(50) {
            assert!(close_samples(c.evaluate(t), s.evaluate(t), 1e-9), "K = {k}");
        }
    }
    for c_shape in [0.0, 1e-12, 1e-7, 1e-5] {
        let c = bw_pitch("", c_shape).1.compile(F);
        for t in samples(50) {
            assert!(
                close_samples(c.evaluate(t), s2.evaluate(t), 1e-9),
                "C = {c_shape}"
            );
        }
    }
    // The series branch and the closed form agree across the switch.
    for (lo, hi) in [
        (bw_flap("", 0.999_999e-4).1, bw_flap("", 1.000_001e-4).1),
        (bw_pitch("", 0.999_999e-4).1, bw_pitch("", 1.000_001e-4).1),
    ] {
        let (lo, hi) = (lo.compile(F), hi.compile(F));
        for t in samples(50) {
            assert!(close_samples(lo.evaluate(t), hi.evaluate(t), 1e-12));
        }
    }
}

#[test]
fn berman_wang_flapping_at_k_one_is_the_triangle_wave() {
    let law = AngleLaw::BermanWangFlapping {
        amplitude_deg: 60.0,
        shape_k: 1.0,
        phase_deg: 0.0,
        offset_deg: 0.0,
    };
    let c = law.compile(F);
    let amp = 60f64.to_radians();
    let slope = 2.0 * amp * 2.0 * PI * F / PI; // 4 A f
    for t in samples(200) {
        let a = c.evaluate(t);
        // Triangle: 2A/pi asin(sin x), i.e. linear between the reversals.
        let x = 2.0 * PI * F * t;
        let tri = 2.0 * amp / PI * x.sin().asin();
        assert!((a.value - tri).abs() < 1e-12);
        assert!(
            (a.rate.abs() - slope).abs() < 1e-9 * slope,
            "rate {}",
            a.rate
        );
        assert_eq!(a.acceleration, 0.0);
    }
    // At and next to a stroke reversal (cos x = 0) nothing is NaN.
    for t in [0.25 / F, 0.25 / F + 1e-15, 0.75 / F] {
        let a = c.evaluate(t);
        assert!(a.value.is_finite() && a.rate.is_finite() && a.acceleration.is_finite());
        assert!((a.value.abs() - amp).abs() < 1e-6);
    }
    // K -> 1 from below: finite, with the rate approaching the triangle's slope mid-stroke.
    let near = AngleLaw::BermanWangFlapping {
        amplitude_deg: 60.0,
        shape_k: 1.0 - 1e-12,
        phase_deg: 0.0,
        offset_deg: 0.0,
    }
    .compile(F);
    for t in [0.0, 0.25 / F, 0.5 / F] {
        let a = near.evaluate(t);
        assert!(a.rate.is_finite() && a.acceleration.is_finite());
    }
    assert!((near.evaluate(0.0).rate - slope).abs() < 1e-4 * slope);
}

#[test]
fn large_tanh_shape_approaches_the_square_wave() {
    let c = bw_pitch("", 50.0).1.compile(F);
    // x = omega t + 75 deg; mid-plateau the value is offset + amplitude.
    let t = (90.0f64 - 75.0).to_radians() / (2.0 * PI * F);
    let a = c.evaluate(t);
    assert!((a.value - 38f64.to_radians()).abs() < 1e-12);
    assert!(a.rate.abs() < 1e-12 && a.acceleration.is_finite());
}

#[test]
fn fourier_at_zero_is_a0_plus_cosine_sum() {
    let (_, law) = &zoo()[1];
    let AngleLaw::Fourier { a0_deg, an_deg, .. } = law else {
        panic!("zoo()[1] should be the Fourier law, got {law:?}");
    };
    let want = (a0_deg + an_deg.iter().sum::<f64>()).to_radians();
    assert!((law.compile(F).evaluate(0.0).value - want).abs() < 1e-14);
}

#[test]
fn sinusoid_equals_its_one_term_fourier_series() {
    // A sin(h x + p) = (A sin p) cos(h x) + (A cos p) sin(h x).
    let (a, p, h) = (13.8_f64, 253.5_f64.to_radians(), 2);
    let sine = AngleLaw::Sinusoid {
        amplitude_deg: a,
        phase_deg: p.to_degrees(),
        offset_deg: 17.3,
        harmonic: h,
    }
    .compile(F);
    let series = AngleLaw::Fourier {
        a0_deg: 17.3,
        an_deg: vec![a * p.sin()],
        bn_deg: vec![a * p.cos()],
        harmonic: h,
        fitted_frequency_hz: None,
    }
    .compile(F);
    for t in samples(50) {
        assert!(close_samples(sine.evaluate(t), series.evaluate(t), 1e-12));
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// Random Berman-Wang shapes, phases and instants: derivatives against central
    /// differences (Richardson-extrapolated, so the tolerance can be tight).
    #[test]
    fn random_berman_wang_derivatives(
        k in 1e-8_f64..0.98,
        c in 0.0_f64..12.0,
        phase in -360.0_f64..360.0,
        n in 1_u32..4,
        t in -1.0_f64..1.0,
    ) {
        let laws = [
            AngleLaw::BermanWangFlapping { amplitude_deg: 50.0, shape_k: k, phase_deg: phase, offset_deg: 1.0 },
            AngleLaw::BermanWangPitch { amplitude_deg: 30.0, shape_c: c, phase_deg: phase, offset_deg: -1.0 },
            AngleLaw::BermanWangDeviation { amplitude_deg: 6.0, harmonic: n, phase_deg: phase, offset_deg: 0.5 },
        ];
        for law in laws {
            let cl = law.compile(F);
            let d = |h: f64, g: &dyn Fn(AngleSample) -> f64| {
                (g(cl.evaluate(t + h)) - g(cl.evaluate(t - h))) / (2.0 * h)
            };
            let rich = |g: &dyn Fn(AngleSample) -> f64| {
                let h = 2e-5 / F;
                (4.0 * d(h / 2.0, g) - d(h, g)) / 3.0
            };
            let s = cl.evaluate(t);
            // Scales: the rate is at most ~ A omega / sqrt(1 - K^2), the acceleration its square.
            let w = 2.0 * PI * F * f64::from(n);
            let amp = 1.0_f64 / (1.0 - k * k).sqrt();
            let rate_scale = w * amp * (1.0 + c);
            let acc_scale = rate_scale * w * amp * amp * (1.0 + c);
            let fd_rate = rich(&|a| a.value);
            let fd_acc = rich(&|a| a.rate);
            proptest::prop_assert!((fd_rate - s.rate).abs() <= 1e-7 * rate_scale,
                "{law:?} t={t}: rate {} vs {fd_rate}", s.rate);
            proptest::prop_assert!((fd_acc - s.acceleration).abs() <= 1e-7 * acc_scale,
                "{law:?} t={t}: acc {} vs {fd_acc}", s.acceleration);
        }
    }
}
