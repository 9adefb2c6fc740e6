//! Error paths: bad right-hand sides, step-size underflow, step limits, bad options.

use super::integrator_problems::{SymmetricTop, body_initial_state};
use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, Method, RhsError, State, Tangent, integrate,
};
use nalgebra::{Vector1, Vector2};
use serde::Deserialize;
use serde::de::IntoDeserializer;
use serde::de::value::{Error as ValueError, MapDeserializer};
use std::time::Instant;

/// `x' = x^2`, `x(0) = 1`: blows up at t = 1.
fn blow_up(_t: f64, y: &State<0, 1>) -> Result<Tangent<0, 1>, RhsError> {
    Ok(Tangent::new([], Vector1::new(y.vector[0] * y.vector[0])))
}

#[test]
fn nan_in_the_right_hand_side_names_the_time_and_component() {
    let rhs = |t: f64, y: &State<0, 2>| -> Result<Tangent<0, 2>, RhsError> {
        let p = if t > 0.37 { f64::NAN } else { y.vector[1] };
        Ok(Tangent::new([], Vector2::new(y.vector[1], p)))
    };
    let y0 = State::new([], Vector2::new(1.0, 0.0));
    for options in [
        IntegratorOptions::adaptive(1e-8, 1e-10),
        IntegratorOptions::fixed(Method::Rkmk4, 0.01),
        IntegratorOptions::fixed(Method::CrouchGrossman3, 0.01),
    ] {
        let err = integrate(&rhs, 0.0, &y0, &[1.0], &options).unwrap_err();
        let text = err.to_string();
        match err {
            IntegrationError::NonFinite { t, what } => {
                assert!(t > 0.37 && t < 0.4, "{t}");
                assert!(what.contains("vector component 1"), "{what}");
                assert!(text.contains("t = 0.3"), "{text}");
            }
            e => panic!("expected NonFinite, got {e:?}"),
        }
    }
}

#[test]
fn nan_in_an_angular_velocity_is_reported() {
    let top = SymmetricTop::new(1.0, 2.5);
    let rhs = |t: f64, y: &State<1, 3>| -> Result<Tangent<1, 3>, RhsError> {
        let mut f = danaus_dynamics::integrate::LieOde::eval(&top.body, t, y)?;
        if t > 0.5 {
            f.rotations[0][2] = f64::INFINITY;
        }
        Ok(f)
    };
    let err = integrate(
        &rhs,
        0.0,
        &body_initial_state(),
        &[2.0],
        &IntegratorOptions::default(),
    )
    .unwrap_err();
    match err {
        IntegrationError::NonFinite { t, what } => {
            assert!(t > 0.5 && t < 0.6, "{t}");
            assert!(what.contains("attitude 0, component 2"), "{what}");
        }
        e => panic!("expected NonFinite, got {e:?}"),
    }
}

#[test]
fn nan_initial_state_is_rejected_before_any_step() {
    let y0 = State::<0, 1>::new([], Vector1::new(f64::NAN));
    let err = integrate(&blow_up, 0.25, &y0, &[1.0], &IntegratorOptions::default()).unwrap_err();
    match err {
        IntegrationError::NonFinite { t, what } => {
            assert_eq!(t, 0.25);
            assert!(what.contains("initial state"), "{what}");
        }
        e => panic!("expected NonFinite, got {e:?}"),
    }
}

#[test]
fn rhs_error_is_passed_on_with_its_time_and_cause() {
    let rhs = |t: f64, _y: &State<0, 1>| -> Result<Tangent<0, 1>, RhsError> {
        if t > 0.6 {
            Err(RhsError::Singular {
                what: "mass matrix J_g".into(),
            })
        } else {
            Ok(Tangent::new([], Vector1::new(1.0)))
        }
    };
    let y0 = State::new([], Vector1::new(0.0));
    // The reported time is that of the failing evaluation: the first stage past 0.6.
    for (options, latest) in [
        (IntegratorOptions::default(), 1.0),
        (IntegratorOptions::fixed(Method::Rkmk4, 0.05), 0.65 + 1e-12),
    ] {
        let err = integrate(&rhs, 0.0, &y0, &[1.0], &options).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("singular mass matrix J_g"), "{text}");
        match err {
            IntegrationError::Rhs { t, source } => {
                assert!(t > 0.6 && t <= latest, "{t}");
                assert!(matches!(source, RhsError::Singular { .. }));
            }
            e => panic!("expected Rhs, got {e:?}"),
        }
    }
}

#[test]
fn step_size_underflow_is_an_error_not_a_hang() {
    let y0 = State::new([], Vector1::new(1.0));
    let start = Instant::now();
    let options = IntegratorOptions {
        h_min: 1e-9,
        ..IntegratorOptions::adaptive(1e-8, 1e-10)
    };
    let err = integrate(&blow_up, 0.0, &y0, &[2.0], &options).unwrap_err();
    match err {
        IntegrationError::StepSizeUnderflow { t, h } => {
            assert!(
                (t - 1.0).abs() < 1e-3,
                "stops near the singularity, t = {t}"
            );
            assert!(h < 1e-9);
        }
        e => panic!("expected StepSizeUnderflow, got {e:?}"),
    }
    // With only the round-off floor it still stops, with an underflow or an overflow.
    let err = integrate(&blow_up, 0.0, &y0, &[2.0], &IntegratorOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            IntegrationError::StepSizeUnderflow { .. } | IntegrationError::NonFinite { .. }
        ),
        "{err:?}"
    );
    assert!(start.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn a_discontinuous_right_hand_side_is_an_underflow_when_h_min_is_large() {
    // A jump in x' at t = 0.5 forces ever smaller steps there.
    let rhs = |t: f64, _y: &State<0, 1>| -> Result<Tangent<0, 1>, RhsError> {
        Ok(Tangent::new(
            [],
            Vector1::new(if t < 0.5 { 0.0 } else { 1e6 }),
        ))
    };
    let options = IntegratorOptions {
        h_min: 1e-6,
        ..IntegratorOptions::adaptive(1e-10, 1e-12)
    };
    let err = integrate(
        &rhs,
        0.0,
        &State::new([], Vector1::new(0.0)),
        &[1.0],
        &options,
    )
    .unwrap_err();
    match err {
        IntegrationError::StepSizeUnderflow { t, .. } => assert!((t - 0.5).abs() < 1e-3, "{t}"),
        e => panic!("expected StepSizeUnderflow, got {e:?}"),
    }
}

#[test]
fn max_steps_is_an_error() {
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let options = IntegratorOptions {
        max_steps: 20,
        ..IntegratorOptions::adaptive(1e-10, 1e-12)
    };
    let err = integrate(&top, 0.0, &y0, &[10.0], &options).unwrap_err();
    match err {
        IntegrationError::MaxStepsExceeded { t, max_steps } => {
            assert_eq!(max_steps, 20);
            assert!(t > 0.0 && t < 10.0);
        }
        e => panic!("expected MaxStepsExceeded, got {e:?}"),
    }
    let options = IntegratorOptions {
        max_steps: 50,
        ..IntegratorOptions::fixed(Method::Rkmk4, 0.01)
    };
    // 100 fixed steps of 0.01 to t = 1 are more than 50: refused before the first step,
    // naming the step (the count is known beforehand).
    let err = integrate(&top, 0.0, &y0, &[0.25, 1.0], &options).unwrap_err();
    match err {
        IntegrationError::InvalidInput { field, reason } => {
            assert_eq!(field, "h");
            assert!(reason.contains("max_steps = 50"), "{reason}");
        }
        e => panic!("expected InvalidInput for h, got {e:?}"),
    }
}

#[test]
fn a_fixed_step_that_turns_half_a_turn_is_refused() {
    let spin = |_t: f64, _y: &State<1, 0>| -> Result<Tangent<1, 0>, RhsError> {
        Ok(Tangent::new(
            [nalgebra::Vector3::new(0.0, 0.0, 10.0)],
            Default::default(),
        ))
    };
    let err = integrate(
        &spin,
        0.0,
        &State::identity(),
        &[1.0],
        &IntegratorOptions::fixed(Method::Rkmk4, 0.5),
    )
    .unwrap_err();
    assert!(
        matches!(err, IntegrationError::StepTooLarge { .. }),
        "{err:?}"
    );
    // The adaptive method shrinks such a step instead, and gets the exact rotation.
    let options = IntegratorOptions {
        h: Some(0.5),
        ..IntegratorOptions::default()
    };
    let sol = integrate(&spin, 0.0, &State::identity(), &[1.0], &options).unwrap();
    let exact = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, 10.0);
    assert!((sol.states[0].rotations[0] - exact).norm() < 1e-9);
    assert!(sol.stats.rejected_steps >= 1);
}

#[test]
fn bad_options_and_output_times_are_named() {
    let y0 = State::new([], Vector1::new(1.0));
    let cases: [(IntegratorOptions, &[f64], &str); 6] = [
        (
            IntegratorOptions {
                rtol: -1.0,
                ..Default::default()
            },
            &[1.0],
            "rtol",
        ),
        (
            IntegratorOptions {
                atol: f64::NAN,
                ..Default::default()
            },
            &[1.0],
            "atol",
        ),
        (
            IntegratorOptions {
                method: Method::Rkmk4,
                ..Default::default()
            },
            &[1.0],
            "h",
        ),
        (
            IntegratorOptions {
                max_steps: 0,
                ..Default::default()
            },
            &[1.0],
            "max_steps",
        ),
        (
            IntegratorOptions {
                h_max: Some(-1.0),
                ..Default::default()
            },
            &[1.0],
            "h_max",
        ),
        (IntegratorOptions::default(), &[0.5, 0.4], "output_times[1]"),
    ];
    for (options, times, field) in cases {
        match integrate(&blow_up, 0.0, &y0, times, &options).unwrap_err() {
            IntegrationError::InvalidInput { field: f, .. } => assert_eq!(f, field),
            e => panic!("expected InvalidInput for {field}, got {e:?}"),
        }
    }
    // Times before t0.
    let err = integrate(&blow_up, 1.0, &y0, &[0.5], &IntegratorOptions::default()).unwrap_err();
    assert!(matches!(err, IntegrationError::InvalidInput { .. }));
}

#[test]
fn outputs_at_t0_and_repeated_times_are_served() {
    let osc = super::integrator_problems::Oscillator { omega: 2.0 };
    let y0 = State::<0, 2>::new([], Vector2::new(1.0, 0.0));
    for options in [
        IntegratorOptions::default(),
        IntegratorOptions::fixed(Method::Rkmk4, 0.01),
    ] {
        let sol = integrate(&osc, 0.0, &y0, &[0.0, 0.3, 0.3, 1.0], &options).unwrap();
        assert_eq!(sol.states.len(), 4);
        assert_eq!(sol.states[0], y0);
        assert_eq!(sol.states[1], sol.states[2]);
        assert!((sol.states[3].vector - osc.exact(&y0, 1.0).vector).norm() < 1e-5);
        let empty = integrate(&osc, 0.0, &y0, &[], &options).unwrap();
        assert!(empty.states.is_empty());
        assert_eq!(empty.stats.rhs_evaluations, 0);
    }
}

#[test]
fn options_deserialise_with_defaults_and_reject_unknown_fields() {
    let map =
        |pairs: Vec<(&'static str, f64)>| MapDeserializer::<_, ValueError>::new(pairs.into_iter());
    let o = IntegratorOptions::deserialize(map(vec![("rtol", 1e-8), ("h_min", 1e-12)])).unwrap();
    assert_eq!(o.rtol, 1e-8);
    assert_eq!(o.h_min, 1e-12);
    assert_eq!(o.atol, IntegratorOptions::default().atol);
    assert_eq!(o.method, Method::Dopri5);
    let err =
        IntegratorOptions::deserialize(map(vec![("rtol", 1e-8), ("r_tol", 1e-8)])).unwrap_err();
    assert!(err.to_string().contains("r_tol"), "{err}");
    let m: Result<Method, ValueError> = Method::deserialize("rkmk4".into_deserializer());
    assert_eq!(m.unwrap(), Method::Rkmk4);
    let m: Result<Method, ValueError> = Method::deserialize("crouch_grossman3".into_deserializer());
    assert_eq!(m.unwrap(), Method::CrouchGrossman3);
    let m: Result<Method, ValueError> = Method::deserialize("rk45".into_deserializer());
    assert!(m.is_err());
}
