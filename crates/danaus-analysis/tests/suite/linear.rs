//! Floquet analysis of linear periodic systems whose monodromy is known in closed form.

use danaus_analysis::floquet::{FloquetOptions, MonodromyMethod, Verdict, analyse_map, eigen};
use danaus_analysis::shooting::{Coordinate, PoincareMap};
use danaus_dynamics::integrate::{IntegratorOptions, RhsError, State, Tangent};
use nalgebra::{DMatrix, SVector};

fn options(method: MonodromyMethod) -> FloquetOptions {
    FloquetOptions {
        method,
        convergence_wingbeats: 30,
        ..FloquetOptions::default()
    }
}

/// `y' = A y + b(t)` with constant `A` (eigenvalues -0.3 +- 2i and -1.1) and a periodic
/// forcing: the monodromy is `exp(A T)`, the multipliers `exp(lambda T)`, and the fixed
/// point solves `(I - exp(AT)) y* = int_0^T exp(A (T - s)) b(s) ds`.
#[test]
fn constant_coefficients_give_exp_lambda_t() {
    let period = 1.3;
    let w = 2.0 * std::f64::consts::PI / period;
    let a = nalgebra::Matrix3::new(-0.3, 2.0, 0.0, -2.0, -0.3, 0.0, 0.5, 0.0, -1.1);
    let ode = move |t: f64, y: &State<0, 3>| -> Result<Tangent<0, 3>, RhsError> {
        let b = SVector::<f64, 3>::new((w * t).cos(), 0.5 * (2.0 * w * t).sin(), 1.0);
        Ok(Tangent::new([], a * y.vector + b))
    };
    let coords = (0..3).map(Coordinate::Vector).collect();
    let labels = vec!["y0".into(), "y1".into(), "y2".into()];
    let map = PoincareMap::new(
        &ode,
        0.0,
        period,
        coords,
        labels,
        State::identity(),
        IntegratorOptions::adaptive(1e-11, 1e-13),
    )
    .unwrap();
    let y0 = State::<0, 3>::new([], SVector::<f64, 3>::new(3.0, -2.0, 1.0));
    let expected = [
        (-0.3 * period).exp(),
        (-0.3 * period).exp(),
        (-1.1 * period).exp(),
    ];
    for method in [
        MonodromyMethod::Variational,
        MonodromyMethod::CentralDifferences,
    ] {
        let r =
            analyse_map::<_, 0, 3, 3, 12>(&map, &y0, &options(method), "linear", &|_| Vec::new())
                .unwrap();
        // exp(AT) by the eigen-decomposition of A: moduli exp(Re(lambda) T), arguments
        // +-2T (mod 2 pi) for the complex pair.
        let mut moduli: Vec<f64> = r.multipliers.iter().map(|m| m.modulus()).collect();
        moduli.sort_by(|a, b| b.total_cmp(a));
        for (m, e) in moduli.iter().zip(expected) {
            assert!(
                (m - e).abs() < 1e-6,
                "{method:?}: |mu| = {m}, exp(Re lambda T) = {e}"
            );
        }
        let arg = r.multipliers[0].argument().abs();
        let want = (2.0 * period).rem_euclid(2.0 * std::f64::consts::PI);
        let want = if want > std::f64::consts::PI {
            2.0 * std::f64::consts::PI - want
        } else {
            want
        };
        assert!((arg - want).abs() < 1e-6, "arg {arg} vs {want}");
        assert_eq!(r.verdict, Verdict::Stable);
        assert!((r.decay_time_wingbeats - 1.0 / (0.3 * period)).abs() < 1e-4);
        // The fixed point is periodic: one more period returns to it.
        let p = State::<0, 3>::new([], SVector::<f64, 3>::from_column_slice(&r.fixed_point));
        let (e, _) = map.residual(&p).unwrap();
        assert!(e.norm() < 1e-8, "residual {e}");
        // Brute force: the forward run contracts at the slowest rate exp(-0.3 T).
        let rate = r.measured_rate.unwrap();
        assert!(
            (rate - expected[0]).abs() < 0.02 * expected[0],
            "rate {rate} vs {}",
            expected[0]
        );
        // Both methods agree with each other.
        assert!(r.cross_check_difference.unwrap() < 1e-6);
    }
}

/// The damped Mathieu equation `x'' + 2 zeta x' + (delta + 2 q cos 2t) x = 0`: Liouville's
/// formula fixes the product of the multipliers, `det M = exp(-2 zeta pi)`, whatever
/// `delta` and `q`; and for `q = 0` the multipliers are `exp(lambda pi)` with
/// `lambda = -zeta +- i sqrt(delta - zeta^2)`. In the first instability tongue
/// (`delta = 1`, `q = 0.6`, small damping) the zero solution is unstable.
#[test]
fn damped_mathieu_obeys_liouville_and_the_tongue() {
    let period = std::f64::consts::PI;
    for (delta, q, zeta, unstable) in [
        (2.0, 0.0, 0.1, false),
        (2.0, 0.4, 0.1, false),
        (1.0, 0.6, 0.05, true),
    ] {
        let ode = move |t: f64, y: &State<0, 2>| -> Result<Tangent<0, 2>, RhsError> {
            let (x, v) = (y.vector[0], y.vector[1]);
            Ok(Tangent::new(
                [],
                SVector::<f64, 2>::new(
                    v,
                    -2.0 * zeta * v - (delta + 2.0 * q * (2.0 * t).cos()) * x,
                ),
            ))
        };
        let map = PoincareMap::new(
            &ode,
            0.0,
            period,
            vec![Coordinate::Vector(0), Coordinate::Vector(1)],
            vec!["x".into(), "v".into()],
            State::identity(),
            IntegratorOptions::adaptive(1e-11, 1e-13),
        )
        .unwrap();
        let y0 = State::<0, 2>::new([], SVector::<f64, 2>::new(0.3, 0.0));
        let r = analyse_map::<_, 0, 2, 2, 6>(
            &map,
            &y0,
            &options(MonodromyMethod::Variational),
            "mathieu",
            &|_| Vec::new(),
        )
        .unwrap();
        let m = DMatrix::from_fn(2, 2, |i, j| r.monodromy[i][j]);
        let det = m.determinant();
        let liouville = (-2.0 * zeta * period).exp();
        assert!((det - liouville).abs() < 1e-7, "det {det} vs {liouville}");
        let prod = r.multipliers[0].modulus() * r.multipliers[1].modulus();
        assert!((prod - liouville).abs() < 1e-7);
        assert!(
            r.fixed_point.iter().all(|x| x.abs() < 1e-8),
            "the fixed point is the origin"
        );
        assert_eq!(
            r.verdict == Verdict::Unstable,
            unstable,
            "delta {delta} q {q}: {:?}",
            r.multipliers
        );
        if q == 0.0 {
            for mu in &r.multipliers {
                assert!((mu.modulus() - (-zeta * period).exp()).abs() < 1e-7);
                let arg = mu.argument().abs();
                let want =
                    ((delta - zeta * zeta).sqrt() * period).rem_euclid(2.0 * std::f64::consts::PI);
                let want = if want > std::f64::consts::PI {
                    2.0 * std::f64::consts::PI - want
                } else {
                    want
                };
                assert!((arg - want).abs() < 1e-6, "arg {arg} vs {want}");
            }
        }
    }
}

/// A rigid body spinning at a periodic body rate, `R' = R hat(w(t))`, with `w` in the
/// vector part relaxing to a periodic forcing: `w' = -c (w - w_p(t))`. The attitude
/// returns to itself only for special rates, but the reduced map on `(eta, w)` checks
/// the attitude rows of the variational equations against central differences.
#[test]
fn attitude_rows_of_the_variational_equations_match_central_differences() {
    let period = 0.8;
    let c = 1.7;
    let ode = move |t: f64, y: &State<1, 3>| -> Result<Tangent<1, 3>, RhsError> {
        let wp = SVector::<f64, 3>::new(0.4 * (7.0 * t).sin(), 0.2, -0.3 * (3.0 * t).cos());
        let w = y.vector;
        // The rate also feels the attitude (a gravity-like torque), so eta couples back.
        let g = y.rotations[0].transpose() * nalgebra::Vector3::z();
        Ok(Tangent::new(
            [w],
            -(w - wp) * c + g.cross(&nalgebra::Vector3::x()) * 0.5,
        ))
    };
    let mut coords = vec![];
    coords.extend((0..3).map(|axis| Coordinate::Rotation { k: 0, axis }));
    coords.extend((0..3).map(Coordinate::Vector));
    let labels = ["ex", "ey", "ez", "wx", "wy", "wz"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let map = PoincareMap::new(
        &ode,
        0.0,
        period,
        coords,
        labels,
        State::identity(),
        IntegratorOptions::adaptive(1e-11, 1e-13),
    )
    .unwrap();
    let p = State::<1, 3>::new(
        [danaus_lie::so3::exp(&nalgebra::Vector3::new(
            0.3, -0.2, 0.5,
        ))],
        SVector::<f64, 3>::new(0.1, 0.4, -0.2),
    );
    let (q1, a) = map.jacobian_variational::<6, 39>(&p).unwrap();
    let (q2, b) = map.jacobian_central(&p, 1e-4).unwrap();
    assert!(map.difference(&q1, &q2).norm() < 1e-9);
    let d = (&a - &b).amax();
    assert!(
        d < 1e-6 * a.amax().max(1.0),
        "variational vs central: {d}\n{a}\n{b}"
    );
    // A wrong augmented size is an error, not a panic.
    assert!(map.jacobian_variational::<6, 40>(&p).is_err());
    // The eigen solver returns A's own eigenpairs: A v = mu v.
    for (mu, v) in eigen(&a).unwrap() {
        for i in 0..6 {
            let (mut re, mut im) = (0.0, 0.0);
            for j in 0..6 {
                re += a[(i, j)] * v[j].re;
                im += a[(i, j)] * v[j].im;
            }
            assert!((re - (mu.re * v[i].re - mu.im * v[i].im)).abs() < 1e-9);
            assert!((im - (mu.re * v[i].im + mu.im * v[i].re)).abs() < 1e-9);
        }
    }
}

#[test]
fn bad_maps_and_options_are_typed_errors() {
    let ode = |_t: f64, y: &State<0, 2>| -> Result<Tangent<0, 2>, RhsError> {
        Ok(Tangent::new([], -y.vector))
    };
    let o = IntegratorOptions::default();
    assert!(
        PoincareMap::new(
            &ode,
            0.0,
            -1.0,
            vec![Coordinate::Vector(0)],
            vec!["x".into()],
            State::identity(),
            o
        )
        .is_err()
    );
    assert!(
        PoincareMap::new(
            &ode,
            0.0,
            1.0,
            vec![Coordinate::Vector(2)],
            vec!["x".into()],
            State::identity(),
            o
        )
        .is_err()
    );
    assert!(
        PoincareMap::new(
            &ode,
            0.0,
            1.0,
            vec![Coordinate::Vector(0), Coordinate::Vector(0)],
            vec!["x".into(), "y".into()],
            State::identity(),
            o
        )
        .is_err()
    );
    assert!(
        PoincareMap::new(
            &ode,
            0.0,
            1.0,
            vec![Coordinate::Vector(0)],
            vec![],
            State::identity(),
            o
        )
        .is_err()
    );
    let bad = FloquetOptions {
        newton_tolerance: f64::NAN,
        ..FloquetOptions::default()
    };
    assert!(bad.validate().is_err());
}
