//! The step limits of the integrators: `max_steps` is bounded, and a step size that must
//! exceed it over the span is refused before any right-hand-side evaluation.

use std::cell::Cell;

use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, MAX_STEPS_LIMIT, Method, RhsError, State, Tangent,
    integrate,
};
use danaus_lie::Vec3;

/// A rotation at the constant body rate `(0, 0, 1)`, counting its evaluations; RKMK4 and
/// Dormand-Prince are exact for it (the Munthe-Kaas increment is `h omega`), so the end
/// attitude is `exp(t e3^)` to round-off.
fn spin(calls: &Cell<usize>) -> impl Fn(f64, &State<1, 0>) -> Result<Tangent<1, 0>, RhsError> + '_ {
    move |_t, _y| {
        calls.set(calls.get() + 1);
        Ok(Tangent::new([Vec3::new(0.0, 0.0, 1.0)], Default::default()))
    }
}

fn field(e: IntegrationError) -> String {
    match e {
        IntegrationError::InvalidInput { field, .. } => field,
        other => panic!("expected InvalidInput, got {other:?}"),
    }
}

/// `max_steps = 9e18` (with `h = 1e-12` it once hung `simulate`) is refused by its name;
/// the limit itself is accepted.
#[test]
fn max_steps_is_bounded() {
    let mut o = IntegratorOptions {
        max_steps: 9_000_000_000_000_000_000,
        ..IntegratorOptions::fixed(Method::Rkmk4, 1e-12)
    };
    assert_eq!(field(o.validate().unwrap_err()), "max_steps");
    o.max_steps = MAX_STEPS_LIMIT;
    o.validate().unwrap();
    o.max_steps = MAX_STEPS_LIMIT + 1;
    assert_eq!(field(o.validate().unwrap_err()), "max_steps");
}

/// A fixed step of 1e-12 s over 0.5 s needs 5e11 steps: refused naming `h` without a
/// single evaluation (it used to take every step it was allowed first).
#[test]
fn a_fixed_step_that_needs_too_many_steps_is_refused_before_the_first() {
    let calls = Cell::new(0);
    let o = IntegratorOptions {
        max_steps: MAX_STEPS_LIMIT,
        ..IntegratorOptions::fixed(Method::Rkmk4, 1e-12)
    };
    let e = integrate(&spin(&calls), 0.0, &State::identity(), &[0.5], &o).unwrap_err();
    assert_eq!(calls.get(), 0);
    assert_eq!(field(e), "h");
}

/// The count is exact: 100 steps of 0.01 to t = 1 run with `max_steps = 100` and reach the
/// exact rotation; with 99 they are refused up front.
#[test]
fn exactly_max_steps_fixed_steps_run() {
    let calls = Cell::new(0);
    let mut o = IntegratorOptions {
        max_steps: 100,
        ..IntegratorOptions::fixed(Method::Rkmk4, 0.01)
    };
    let sol = integrate(&spin(&calls), 0.0, &State::identity(), &[1.0], &o).unwrap();
    assert_eq!(sol.stats.accepted_steps, 100);
    let exact = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, 1.0);
    assert!((sol.states[0].rotations[0] - exact).norm() < 1e-13);
    o.max_steps = 99;
    calls.set(0);
    let e = integrate(&spin(&calls), 0.0, &State::identity(), &[1.0], &o).unwrap_err();
    assert_eq!((field(e), calls.get()), ("h".to_string(), 0));
}

/// The adaptive method with a largest step `h_max` takes at least `span / h_max` steps:
/// refused by `h_max` when that is above `max_steps`, run when it is not.
#[test]
fn an_adaptive_h_max_that_needs_too_many_steps_is_refused() {
    let calls = Cell::new(0);
    let mut o = IntegratorOptions {
        h_max: Some(1e-3),
        max_steps: 999,
        ..IntegratorOptions::default()
    };
    let e = integrate(&spin(&calls), 0.0, &State::identity(), &[1.0], &o).unwrap_err();
    assert_eq!((field(e), calls.get()), ("h_max".to_string(), 0));
    o.max_steps = 2000;
    let sol = integrate(&spin(&calls), 0.0, &State::identity(), &[1.0], &o).unwrap();
    assert!(sol.stats.accepted_steps >= 1000, "{:?}", sol.stats);
}
