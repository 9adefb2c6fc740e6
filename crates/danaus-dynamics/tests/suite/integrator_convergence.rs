//! Convergence orders of the fixed-step methods, measured against closed-form solutions,
//! and the order of the dense output.

use super::integrator_problems::{
    Flapper, Oscillator, SymmetricTop, body_initial_state, distance, log_log_slope,
};
use danaus_dynamics::integrate::{
    IntegratorOptions, LieOde, Method, State, Stats, dopri5_step, integrate, rkmk4_step,
};
use nalgebra::Vector2;

/// Final-time errors of `method` on the symmetric top over `t_end` for each step count.
fn top_errors(method: Method, t_end: f64, steps: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let exact = top.exact(&y0, t_end);
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for &n in steps {
        let h = t_end / n as f64;
        let sol = integrate(
            &top,
            0.0,
            &y0,
            &[t_end],
            &IntegratorOptions::fixed(method, h),
        )
        .expect("integration succeeds");
        assert_eq!(sol.stats.accepted_steps, n);
        hs.push(h);
        errs.push(distance(&sol.states[0], &exact));
    }
    (hs, errs)
}

#[test]
fn closed_form_of_the_symmetric_top_solves_its_ode() {
    // The reference solution itself: its time derivative by central differences must match
    // the right-hand side (left-trivialised), else the order tests prove nothing.
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    for &t in &[0.0, 0.7, 3.1] {
        let e = 1e-5;
        let (a, b) = (top.exact(&y0, t - e), top.exact(&y0, t + e));
        let y = top.exact(&y0, t);
        let d = a.difference(&b);
        let f = top.eval(t, &y).unwrap();
        let w_fd = d.rotations[0] / (2.0 * e);
        let v_fd = d.vector / (2.0 * e);
        assert!(
            (w_fd - f.rotations[0]).norm() < 1e-8,
            "{w_fd} vs {}",
            f.rotations[0]
        );
        assert!((v_fd - f.vector).norm() < 1e-8);
    }
}

#[test]
fn rkmk4_is_fourth_order_on_the_symmetric_top() {
    let (hs, errs) = top_errors(Method::Rkmk4, 4.0, &[40, 56, 80, 113, 160, 226, 320]);
    let slope = log_log_slope(&hs, &errs);
    eprintln!("RKMK4 errors {errs:?}, slope {slope:.3}");
    assert!((slope - 4.0).abs() < 0.3, "RKMK4 slope {slope}");
    assert!(errs.last().unwrap() < &1e-6);
}

#[test]
fn dopri5_pair_is_fifth_order_on_the_symmetric_top() {
    let (hs, errs) = top_errors(Method::Dopri5Fixed, 4.0, &[20, 28, 40, 56, 80, 113]);
    let slope = log_log_slope(&hs, &errs);
    eprintln!("DP5 errors {errs:?}, slope {slope:.3}");
    assert!((slope - 5.0).abs() < 0.3, "DP5 slope {slope}");
}

#[test]
fn embedded_fourth_order_solution_has_order_four() {
    // y1 - error = the b_hat solution; its one-step (local) error is O(h^5).
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let mut hs = Vec::new();
    let mut local5 = Vec::new();
    let mut local4 = Vec::new();
    for &h in &[0.2, 0.1414, 0.1, 0.0707, 0.05] {
        let mut stats = Stats::default();
        let step = dopri5_step(&top, 0.0, &y0, h, &mut stats).unwrap();
        let exact = top.exact(&y0, h);
        hs.push(h);
        local5.push(distance(&step.state, &exact));
        // The error estimate approximates the local error of the fourth-order solution.
        local4.push(step.error.max_abs());
        assert_eq!(stats.rhs_evaluations, 7);
    }
    let s5 = log_log_slope(&hs, &local5);
    let s4 = log_log_slope(&hs, &local4);
    eprintln!("DP5 local error slope {s5:.3}, error-estimate slope {s4:.3}");
    assert!(
        (s5 - 6.0).abs() < 0.4,
        "local order of the 5th-order solution {s5}"
    );
    assert!(
        (s4 - 5.0).abs() < 0.3,
        "local order of the error estimate {s4}"
    );
}

#[test]
fn crouch_grossman3_is_third_order() {
    let (hs, errs) = top_errors(Method::CrouchGrossman3, 4.0, &[80, 113, 160, 226, 320, 453]);
    let slope = log_log_slope(&hs, &errs);
    eprintln!("CG3 errors {errs:?}, slope {slope:.3}");
    assert!((slope - 3.0).abs() < 0.3, "CG3 slope {slope}");
}

#[test]
fn rkmk4_on_a_prescribed_flapping_rotation() {
    // Time-dependent body rate at 10 Hz: the attitude error must fall as h^4.
    let flapper = Flapper {
        frequency: 10.0,
        amplitude: 0.8,
    };
    let y0 = State::new([flapper.attitude(0.0)], Default::default());
    let t_end = 0.25;
    let exact = flapper.attitude(t_end);
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for &n in &[40usize, 56, 80, 113, 160] {
        let h = t_end / n as f64;
        let sol = integrate(
            &flapper,
            0.0,
            &y0,
            &[t_end],
            &IntegratorOptions::fixed(Method::Rkmk4, h),
        )
        .unwrap();
        let d = danaus_lie::so3::log(&(exact.transpose() * sol.states[0].rotations[0]));
        hs.push(h);
        errs.push(d.norm());
    }
    let slope = log_log_slope(&hs, &errs);
    eprintln!("flapper RKMK4 errors {errs:?}, slope {slope:.3}");
    assert!((slope - 4.0).abs() < 0.3, "slope {slope}");
}

#[test]
fn vector_only_problem_converges_with_both_methods() {
    let osc = Oscillator { omega: 3.0 };
    let y0 = State::<0, 2>::new([], Vector2::new(1.0, 0.5));
    let t_end = 5.0;
    let exact = osc.exact(&y0, t_end);
    for (method, order, steps) in [
        (Method::Rkmk4, 4.0, [100usize, 141, 200, 283, 400]),
        (Method::Dopri5Fixed, 5.0, [50usize, 71, 100, 141, 200]),
    ] {
        let mut hs = Vec::new();
        let mut errs = Vec::new();
        for &n in &steps {
            let h = t_end / n as f64;
            let sol = integrate(
                &osc,
                0.0,
                &y0,
                &[t_end],
                &IntegratorOptions::fixed(method, h),
            )
            .unwrap();
            hs.push(h);
            errs.push(distance(&sol.states[0], &exact));
        }
        let slope = log_log_slope(&hs, &errs);
        eprintln!("oscillator {method:?} errors {errs:?}, slope {slope:.3}");
        assert!((slope - order).abs() < 0.3, "{method:?} slope {slope}");
    }
}

/// One adaptive step of exactly `h` (tolerances so loose it is accepted), with output at
/// `theta h` (dense) and at `h` (the step itself).
fn one_dense_step(
    top: &SymmetricTop,
    y0: &State<1, 3>,
    h: f64,
    theta: f64,
) -> (State<1, 3>, State<1, 3>) {
    let options = IntegratorOptions {
        method: Method::Dopri5,
        rtol: 1.0,
        atol: 1.0,
        h: Some(h),
        h_max: Some(h),
        ..IntegratorOptions::default()
    };
    let sol = integrate(top, 0.0, y0, &[theta * h, h], &options).unwrap();
    assert_eq!(sol.stats.accepted_steps, 1, "exactly one step");
    (sol.states[0], sol.states[1])
}

#[test]
fn dense_output_is_fourth_order() {
    // A continuous extension of order 4 has local error O(h^5) at interior points,
    // against O(h^6) for the step itself.
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    for &theta in &[0.3, 0.5, 0.8] {
        let mut hs = Vec::new();
        let mut errs = Vec::new();
        for &h in &[0.1, 0.0707, 0.05, 0.0354, 0.025] {
            let (mid, end) = one_dense_step(&top, &y0, h, theta);
            hs.push(h);
            errs.push(distance(&mid, &top.exact(&y0, theta * h)));
            // The dense output ends where the step does.
            let mut stats = Stats::default();
            let step = dopri5_step(&top, 0.0, &y0, h, &mut stats).unwrap();
            assert!(distance(&end, &step.state) < 1e-15);
        }
        let slope = log_log_slope(&hs, &errs);
        eprintln!("dense output theta {theta}: errors {errs:?}, local slope {slope:.3}");
        assert!(
            (slope - 5.0).abs() < 0.4,
            "dense local slope {slope} at theta {theta}"
        );
    }
}

#[test]
fn dense_output_is_continuous_and_matches_the_solution() {
    // Adaptive run with many output times: each interpolated state is within the
    // tolerance-scale of the exact solution, and the interpolant at a step end reproduces
    // the step.
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let times: Vec<f64> = (1..=2000).map(|i| i as f64 * 0.002).collect();
    let options = IntegratorOptions::adaptive(1e-9, 1e-12);
    let sol = integrate(&top, 0.0, &y0, &times, &options).unwrap();
    assert!(
        sol.stats.accepted_steps < times.len() / 4,
        "dense output, not one step per output: {:?}",
        sol.stats
    );
    let worst = times
        .iter()
        .zip(&sol.states)
        .map(|(&t, y)| distance(y, &top.exact(&y0, t)))
        .fold(0.0, f64::max);
    eprintln!(
        "dense worst error {worst:e} over {} steps",
        sol.stats.accepted_steps
    );
    assert!(worst < 1e-7, "dense output error {worst}");
    // The same times hit as step ends by a fixed-step run agree to the same scale.
    let fixed = integrate(
        &top,
        0.0,
        &y0,
        &times,
        &IntegratorOptions::fixed(Method::Rkmk4, 0.002),
    )
    .unwrap();
    for (a, b) in sol.states.iter().zip(&fixed.states) {
        assert!(distance(a, b) < 1e-7);
    }
}

#[test]
fn step_functions_agree_with_the_driver() {
    let top = SymmetricTop::new(1.0, 2.5);
    let y0 = body_initial_state();
    let h = 0.01;
    let mut stats = Stats::default();
    let mut y = y0;
    for i in 0..10 {
        y = rkmk4_step(&top, i as f64 * h, &y, h, &mut stats).unwrap();
    }
    let sol = integrate(
        &top,
        0.0,
        &y0,
        &[0.1],
        &IntegratorOptions::fixed(Method::Rkmk4, h),
    )
    .unwrap();
    assert!(distance(&y, &sol.states[0]) < 1e-14);
    assert_eq!(stats.rhs_evaluations, 40);
    assert_eq!(sol.stats.rhs_evaluations, 40);
}

/// `sum_i b_i prod(c_i^p)`-type order conditions of an explicit tableau up to order 5
/// (all 17 rooted trees through order 5), returning the largest residual.
fn order_residual<const S: usize>(
    a: &[[f64; S]; S],
    b: &[f64; S],
    c: &[f64; S],
    order: usize,
) -> f64 {
    let dot = |x: &[f64; S], y: &[f64; S]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let mul = |x: &[f64; S], y: &[f64; S]| {
        let mut z = [0.0; S];
        for i in 0..S {
            z[i] = x[i] * y[i];
        }
        z
    };
    let av = |x: &[f64; S]| {
        let mut z = [0.0; S];
        for i in 0..S {
            z[i] = (0..S).map(|j| a[i][j] * x[j]).sum();
        }
        z
    };
    let one = [1.0; S];
    let c2 = mul(c, c);
    let c3 = mul(&c2, c);
    let ac = av(c);
    let ac2 = av(&c2);
    let aac = av(&ac);
    let mut res: Vec<f64> = vec![dot(b, &one) - 1.0];
    if order >= 2 {
        res.push(dot(b, c) - 0.5);
    }
    if order >= 3 {
        res.push(dot(b, &c2) - 1.0 / 3.0);
        res.push(dot(b, &ac) - 1.0 / 6.0);
    }
    if order >= 4 {
        res.push(dot(b, &c3) - 0.25);
        res.push(dot(b, &mul(c, &ac)) - 1.0 / 8.0);
        res.push(dot(b, &ac2) - 1.0 / 12.0);
        res.push(dot(b, &aac) - 1.0 / 24.0);
    }
    if order >= 5 {
        res.push(dot(b, &mul(&c3, c)) - 0.2);
        res.push(dot(b, &mul(&c2, &ac)) - 0.1);
        res.push(dot(b, &mul(&ac, &ac)) - 1.0 / 20.0);
        res.push(dot(b, &mul(c, &ac2)) - 1.0 / 15.0);
        res.push(dot(b, &mul(c, &aac)) - 1.0 / 30.0);
        res.push(dot(b, &av(&c3)) - 1.0 / 20.0);
        res.push(dot(b, &av(&mul(c, &ac))) - 1.0 / 40.0);
        res.push(dot(b, &av(&ac2)) - 1.0 / 60.0);
        res.push(dot(b, &av(&aac)) - 1.0 / 120.0);
    }
    res.iter().fold(0.0, |m, r| m.max(r.abs()))
}

#[test]
fn tableaux_satisfy_their_order_conditions() {
    use danaus_dynamics::integrate::{
        DP5_A, DP5_B, DP5_B_HAT, DP5_C, DP5_DENSE_D, DP5_E, RK4_A, RK4_B, RK4_C,
    };
    // Row sums equal the nodes.
    for i in 0..7 {
        assert!((DP5_A[i].iter().sum::<f64>() - DP5_C[i]).abs() < 1e-15);
    }
    for i in 0..4 {
        assert!((RK4_A[i].iter().sum::<f64>() - RK4_C[i]).abs() < 1e-15);
    }
    assert!(order_residual(&RK4_A, &RK4_B, &RK4_C, 4) < 1e-15);
    assert!(
        order_residual(&RK4_A, &RK4_B, &RK4_C, 5) > 1e-3,
        "RK4 is not fifth order"
    );
    assert!(order_residual(&DP5_A, &DP5_B, &DP5_C, 5) < 1e-14);
    assert!(order_residual(&DP5_A, &DP5_B_HAT, &DP5_C, 4) < 1e-14);
    assert!(
        order_residual(&DP5_A, &DP5_B_HAT, &DP5_C, 5) > 1e-5,
        "b_hat is only fourth order"
    );
    // FSAL: the last row is the fifth-order weights; the error weights are b - b_hat.
    for i in 0..7 {
        assert_eq!(DP5_A[6][i], DP5_B[i]);
        assert!((DP5_E[i] - (DP5_B[i] - DP5_B_HAT[i])).abs() < 1e-16);
    }
    // The dense-output bubble term integrates consistently: sum d_i = 0 (it must vanish
    // on a constant vector field, where u(theta) = theta h f).
    assert!(DP5_DENSE_D.iter().sum::<f64>().abs() < 1e-13);
}

mod properties {
    use super::*;
    use danaus_dynamics::integrate::{RhsError, Tangent};
    use danaus_lie::{Vec3, so3};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A constant body rate has the exact solution `R0 exp(t w)`; in Munthe-Kaas
        /// coordinates `u' = J_r(u)^{-1} w = w` along `u = t w`, which every Runge-Kutta
        /// method integrates exactly. So all methods must agree with it to round-off.
        #[test]
        fn constant_body_rate_is_exact(
            wx in -3.0..3.0f64, wy in -3.0..3.0f64, wz in -3.0..3.0f64,
            rx in -2.0..2.0f64, ry in -2.0..2.0f64, rz in -2.0..2.0f64,
        ) {
            let w = Vec3::new(wx, wy, wz);
            let rhs = move |_t: f64, _y: &State<1, 1>| -> Result<Tangent<1, 1>, RhsError> {
                Ok(Tangent::new([w], nalgebra::Vector1::new(1.0)))
            };
            let r0 = so3::exp(&Vec3::new(rx, ry, rz));
            let y0 = State::new([r0], nalgebra::Vector1::new(0.0));
            let exact = r0 * so3::exp(&w);
            for options in [
                IntegratorOptions::fixed(Method::Rkmk4, 0.05),
                IntegratorOptions::fixed(Method::Dopri5Fixed, 0.1),
                IntegratorOptions::fixed(Method::CrouchGrossman3, 0.05),
                IntegratorOptions::adaptive(1e-6, 1e-9),
            ] {
                let sol = integrate(&rhs, 0.0, &y0, &[1.0], &options).unwrap();
                let y = sol.states[0];
                prop_assert!((y.rotations[0] - exact).norm() < 1e-12,
                    "{:?}: {}", options.method, (y.rotations[0] - exact).norm());
                prop_assert!((y.vector[0] - 1.0).abs() < 1e-13);
            }
        }

        /// `difference` inverts `retract` for rotations below half a turn.
        #[test]
        fn retract_and_difference_round_trip(
            ux in -1.5..1.5f64, uy in -1.5..1.5f64, uz in -1.5..1.5f64, v in -10.0..10.0f64,
            rx in -2.0..2.0f64, ry in -2.0..2.0f64, rz in -2.0..2.0f64,
        ) {
            let y = State::<1, 1>::new([so3::exp(&Vec3::new(rx, ry, rz))], nalgebra::Vector1::new(0.3));
            let u = Tangent::new([Vec3::new(ux, uy, uz)], nalgebra::Vector1::new(v));
            let back = y.difference(&y.retract(&u));
            prop_assert!((back - u).max_abs() < 1e-12);
            // And the retraction is the group exponential: R exp(u).
            prop_assert!((y.retract(&u).rotations[0] - y.rotations[0] * so3::exp(&u.rotations[0])).norm() < 1e-14);
        }
    }
}

/// Four independent symmetric tops packed into one K = 4, M = 12 state (the full
/// model's shape): each attitude must follow its own closed form, which catches any
/// mixing of the per-attitude coordinates.
struct FourTops {
    top: SymmetricTop,
}

impl LieOde<4, 12> for FourTops {
    fn eval(
        &self,
        t: f64,
        y: &State<4, 12>,
    ) -> Result<danaus_dynamics::integrate::Tangent<4, 12>, danaus_dynamics::integrate::RhsError>
    {
        let mut f = danaus_dynamics::integrate::Tangent::<4, 12>::zero();
        for k in 0..4 {
            let yk = State::<1, 3>::new(
                [y.rotations[k]],
                y.vector.fixed_rows::<3>(3 * k).into_owned(),
            );
            let fk = self.top.eval(t, &yk)?;
            f.rotations[k] = fk.rotations[0];
            f.vector.fixed_rows_mut::<3>(3 * k).copy_from(&fk.vector);
        }
        Ok(f)
    }
}

#[test]
fn several_attitudes_are_integrated_independently() {
    use danaus_lie::{Vec3, so3};
    let tops = FourTops {
        top: SymmetricTop::new(1.0, 2.5),
    };
    let singles: Vec<State<1, 3>> = (0..4)
        .map(|k| {
            let s = k as f64;
            State::new(
                [so3::exp(&Vec3::new(0.3 * s, -0.2 + 0.1 * s, 1.0 - 0.4 * s))],
                nalgebra::Vector3::new(1.0 - 0.5 * s, 0.3 * s, 2.0 - s),
            )
        })
        .collect();
    let mut y0 = State::<4, 12>::identity();
    for (k, s) in singles.iter().enumerate() {
        y0.rotations[k] = s.rotations[0];
        y0.vector.fixed_rows_mut::<3>(3 * k).copy_from(&s.vector);
    }
    for options in [
        IntegratorOptions::fixed(Method::Rkmk4, 0.005),
        IntegratorOptions::adaptive(1e-10, 1e-12),
    ] {
        let sol = integrate(&tops, 0.0, &y0, &[3.0], &options).unwrap();
        let y = sol.states[0];
        for (k, s) in singles.iter().enumerate() {
            let exact = tops.top.exact(s, 3.0);
            let yk = State::<1, 3>::new(
                [y.rotations[k]],
                y.vector.fixed_rows::<3>(3 * k).into_owned(),
            );
            let d = distance(&yk, &exact);
            assert!(d < 1e-7, "{:?}: body {k} error {d}", options.method);
        }
    }
}
