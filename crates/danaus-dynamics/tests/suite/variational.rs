//! The variational engine: closed forms of `Phi`, `Psi` and the quadrature for a system
//! whose flow is known (a constant body rotation and a linear decay), the forward
//! quotient's `O(h)` error, the parameter mask, parallel columns equal to serial ones bit
//! for bit, bad sizes as errors, and the measured error of the central-difference
//! Jacobian of the (62) right-hand side against a Richardson-extrapolated one.

use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent};
use danaus_dynamics::variational::{
    Augmented, ParametricOde, Spec, Unparameterised, integrate_variational,
    integrate_variational_parallel,
};
use danaus_dynamics::{DynamicsOptions, Multibody, PrescribedWingsModel};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, so3};
use danaus_morphology::Insect;
use nalgebra::{SMatrix, SVector, Vector1, Vector2};

/// Decay rate `a` of `v0' = -a v0`.
const A: f64 = 2.0;

/// `R' = R hat(w)`, `w = (p, 0.3, -0.2)`; `v0' = -a v0`, `v1' = v0`; integrand
/// `Q = v0^2 + p`.
struct Spin;

impl ParametricOde<1, 2, 1> for Spin {
    fn eval(
        &self,
        _t: f64,
        y: &State<1, 2>,
        p: &SVector<f64, 1>,
    ) -> Result<Tangent<1, 2>, RhsError> {
        let v = y.vector;
        Ok(Tangent::new(
            [Vec3::new(p[0], 0.3, -0.2)],
            Vector2::new(-A * v[0], v[0]),
        ))
    }

    fn integrand(&self, _t: f64, y: &State<1, 2>, p: &SVector<f64, 1>) -> Result<f64, RhsError> {
        Ok(y.vector[0] * y.vector[0] + p[0])
    }
}

fn spin_start() -> State<1, 2> {
    State::new(
        [so3::exp(&Vec3::new(0.2, -0.5, 0.1))],
        Vector2::new(0.7, -0.4),
    )
}

/// `N = 5` flat coordinates (v0, v1, eta), one parameter, the quadrature.
const MQ: usize = Spec::<5, 1>::augmented_len(2, true);

fn spin_spec(forward: bool) -> Spec<5, 1> {
    let mut spec = Spec::<5, 1>::all_coordinates(1e-6);
    spec.forward = forward;
    spec.quadrature = Some(1.0); // T = 1: the mean over [0, 1]
    spec
}

/// The closed forms at `T = 1`: the vector block of `Phi` is the flow of the linear decay,
/// the attitude block `exp(-T hat(w))` (`eta' = -w x eta`), `Psi`'s attitude column
/// `T J_r(T w) e1` (`eta' = e1 - w x eta`), `q = v0^2 (1 - e^(-2aT)) / (2aT) + p`.
/// Every quotient here is of a function at most quadratic in the displaced coordinate,
/// for which the central quotient is exact: what is left is rounding, `eps |f| / h ~
/// 3e-10` per entry of `A`, integrated over `T = 1` with `|Phi| <= 1.3`, and the
/// integrator's `1e-11`: bound `2e-9`.
#[test]
fn closed_forms_of_phi_psi_and_the_quadrature() {
    let p = Vector1::new(0.8);
    let y0 = spin_start();
    let opts = IntegratorOptions::adaptive(1e-11, 1e-13);
    let v = integrate_variational::<_, 1, 2, 5, 1, MQ>(
        &Spin,
        0.0,
        1.0,
        &y0,
        &p,
        &spin_spec(false),
        &opts,
    )
    .unwrap();
    let t = 1.0;
    let w = Vec3::new(p[0], 0.3, -0.2);
    let e = (-A * t).exp();
    let mut phi = SMatrix::<f64, 5, 5>::zeros();
    phi[(0, 0)] = e;
    phi[(1, 0)] = (1.0 - e) / A;
    phi[(1, 1)] = 1.0;
    phi.fixed_view_mut::<3, 3>(2, 2)
        .copy_from(&so3::exp(&(-t * w)));
    let mut psi = SMatrix::<f64, 5, 1>::zeros();
    psi.fixed_view_mut::<3, 1>(2, 0)
        .copy_from(&(so3::right_jacobian(&(t * w)) * Vec3::x() * t));
    let d_phi = (v.phi.clone() - phi).amax();
    let d_psi = (v.psi.clone() - psi).amax();
    assert!(
        d_phi < 2e-9 && d_psi < 2e-9,
        "Phi off by {d_phi:e}, Psi by {d_psi:e}"
    );
    // The end state is the flow itself.
    assert!((v.end.rotations[0] - y0.rotations[0] * so3::exp(&(t * w))).amax() < 1e-10);
    let (q, g_y, g_p) = v.quadrature.unwrap();
    let v0 = y0.vector[0];
    let mean_sq = (1.0 - (-2.0 * A * t).exp()) / (2.0 * A * t);
    assert!((q - (v0 * v0 * mean_sq + p[0])).abs() < 2e-9);
    assert!((g_y[0] - 2.0 * v0 * mean_sq).abs() < 2e-9);
    assert!(g_y.rows(1, 4).amax() < 2e-9);
    assert!((g_p[0] - 1.0).abs() < 2e-9);
}

/// Forward quotients are `O(h)`: of the quadratic integrand, `(Q(v + h) - Q(v)) / h =
/// 2v + h`, so `dPbar/dv0` is high by the mean of `h (1 + |v0|) Phi_00 <= 1.7e-6`; the
/// linear parts stay exact to rounding.
#[test]
fn forward_quotients_err_by_the_step() {
    let p = Vector1::new(0.8);
    let y0 = spin_start();
    let opts = IntegratorOptions::adaptive(1e-11, 1e-13);
    let central = integrate_variational::<_, 1, 2, 5, 1, MQ>(
        &Spin,
        0.0,
        1.0,
        &y0,
        &p,
        &spin_spec(false),
        &opts,
    )
    .unwrap();
    let forward = integrate_variational::<_, 1, 2, 5, 1, MQ>(
        &Spin,
        0.0,
        1.0,
        &y0,
        &p,
        &spin_spec(true),
        &opts,
    )
    .unwrap();
    let gc = central.quadrature.unwrap().1[0];
    let gf = forward.quadrature.unwrap().1[0];
    assert!(gf > gc && gf - gc < 1.7e-6, "{gf} vs {gc}");
    assert!((forward.phi - central.phi).amax() < 1e-8);
}

/// A parameter left out of the mask keeps its `Psi` column and gradient zero.
#[test]
fn masked_parameters_stay_zero() {
    let mut spec = spin_spec(false);
    spec.parameters = [false];
    let v = integrate_variational::<_, 1, 2, 5, 1, MQ>(
        &Spin,
        0.0,
        1.0,
        &spin_start(),
        &Vector1::new(0.8),
        &spec,
        &IntegratorOptions::adaptive(1e-9, 1e-12),
    )
    .unwrap();
    assert_eq!(v.psi.amax(), 0.0);
    assert_eq!(v.quadrature.unwrap().2[0], 0.0);
}

/// A wrong augmented length, a coordinate out of range or twice, and a bad step are
/// typed errors, not panics.
#[test]
fn bad_sizes_are_errors() {
    let opts = IntegratorOptions::adaptive(1e-9, 1e-12);
    let p = Vector1::new(0.8);
    let y0 = spin_start();
    let wrong = integrate_variational::<_, 1, 2, 5, 1, { MQ + 1 }>(
        &Spin,
        0.0,
        1.0,
        &y0,
        &p,
        &spin_spec(false),
        &opts,
    );
    assert!(wrong.unwrap_err().to_string().contains("augmented length"));
    let mut spec = spin_spec(false);
    spec.coordinates[4] = 0;
    assert!(
        integrate_variational::<_, 1, 2, 5, 1, MQ>(&Spin, 0.0, 1.0, &y0, &p, &spec, &opts).is_err()
    );
    spec.coordinates[4] = 5;
    assert!(
        integrate_variational::<_, 1, 2, 5, 1, MQ>(&Spin, 0.0, 1.0, &y0, &p, &spec, &opts).is_err()
    );
    let mut spec = spin_spec(false);
    spec.step = 0.0;
    assert!(
        integrate_variational::<_, 1, 2, 5, 1, MQ>(&Spin, 0.0, 1.0, &y0, &p, &spec, &opts).is_err()
    );
}

/// `v' = C v` on R^20 (`C_ij = sin(i + 2j) / 4`).
struct Linear20;

impl LieOde<0, 20> for Linear20 {
    fn eval(&self, _t: f64, y: &State<0, 20>) -> Result<Tangent<0, 20>, RhsError> {
        let c = SMatrix::<f64, 20, 20>::from_fn(|i, j| ((i + 2 * j) as f64).sin() / 4.0);
        Ok(Tangent::new([], c * y.vector))
    }
}

/// Twenty columns (over `PARALLEL_COLUMNS`) on the rayon pool give the serial values bit
/// for bit: each column is the same pure computation, only the thread differs.
#[test]
fn parallel_columns_equal_serial_ones_bit_for_bit() {
    const MA: usize = Spec::<20, 0>::augmented_len(20, false);
    let y0 = State::<0, 20>::new([], SVector::from_fn(|i, _| 0.1 * i as f64 - 0.5));
    let mut spec = Spec::<20, 0>::all_coordinates(1e-6);
    let opts = IntegratorOptions::adaptive(1e-8, 1e-10);
    let ode = Unparameterised(&Linear20);
    let zero = SVector::<f64, 0>::zeros();
    let serial =
        integrate_variational::<_, 0, 20, 20, 0, MA>(&ode, 0.0, 0.5, &y0, &zero, &spec, &opts)
            .unwrap();
    spec.parallel = true;
    let parallel = integrate_variational_parallel::<_, 0, 20, 20, 0, MA>(
        &ode, 0.0, 0.5, &y0, &zero, &spec, &opts,
    )
    .unwrap();
    assert_eq!(serial.augmented, parallel.augmented);
}

/// The Jacobian of the (62) right-hand side is a central difference, not an exact
/// derivative. Measured here against a Richardson extrapolation of central differences
/// at `h = 1e-3` and `h / 2` (error `O(h^4)`, about `1e-12` of the Jacobian's scale),
/// column by column, at a mid-stroke state of the Monarch.
///
/// The bound: a central quotient at step `h_e` errs by its truncation `|c| h_e^2`, with
/// `c` measured from the two coarse quotients (`D(h) - D(h/2) = 3 c h^2 / 4`), plus its
/// rounding `delta_f / h_e`, `delta_f` the rounding of one evaluation of `f`. The
/// right-hand side solves the 6x6 system of (62) after a span quadrature of the
/// aerodynamic loads; `delta_f` is taken as `1e-13` of the largest `|f|` (the accuracy
/// `danaus_control::sensitivity::RHS_STEP` is chosen for) and the bound doubled for the
/// two evaluations of each quotient.
#[test]
fn jacobian_error_is_the_central_difference_bound() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let t = 0.3 * k.period();
    let th = k.thorax(t);
    let model = PrescribedWingsModel::new(body, k);
    let y = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let coords = [3, 4, 5, 6, 7, 8, 9, 10, 11];
    let mut spec = Spec::<9, 0>::all_coordinates(1e-6);
    spec.coordinates = coords;
    let ode = Unparameterised(&model);
    let lin = Augmented::new(&ode, SVector::zeros(), spec)
        .linearise(t, &y)
        .unwrap();
    let f0 = model.eval(t, &y).unwrap();
    let f_max = f0.max_abs();
    let pick = |u: &Tangent<1, 9>| SVector::<f64, 9>::from_fn(|i, _| u.flat(coords[i]));
    let quotient = |c: usize, h: f64| {
        let mut e = [0.0; 12];
        e[c] = h;
        let plus = model.eval(t, &y.retract(&Tangent::from_flat(&e))).unwrap();
        e[c] = -h;
        let minus = model.eval(t, &y.retract(&Tangent::from_flat(&e))).unwrap();
        (pick(&plus) - pick(&minus)) / (2.0 * h)
    };
    let mut worst = 0.0_f64;
    let mut scale = 0.0_f64;
    for (j, &c) in coords.iter().enumerate() {
        let grow = if c < 9 { 1.0 + y.vector[c].abs() } else { 1.0 };
        let h = 1e-3 * grow;
        let (d1, d2) = (quotient(c, h), quotient(c, h / 2.0));
        let reference = (d2 * 4.0 - d1) / 3.0;
        let curvature = (d1 - d2).amax() / (0.75 * h * h);
        let h_e = spec.step * grow;
        let bound = curvature * h_e * h_e + 2.0 * 1e-13 * f_max / h_e;
        // The engine's column without its -hat(w) correction (the same on both sides).
        let mut column = lin.a.column(j).into_owned();
        if c >= 9 {
            let w_hat = so3::hat(&f0.rotations[0]);
            for (r, &cr) in coords.iter().enumerate() {
                if cr >= 9 {
                    column[r] += w_hat[(cr - 9, c - 9)];
                }
            }
        }
        let err = (column - reference).amax();
        assert!(
            err <= bound,
            "column {j}: error {err:e} above the bound {bound:e}"
        );
        worst = worst.max(err);
        scale = scale.max(reference.amax());
    }
    eprintln!(
        "(62) Jacobian at h = 1e-6: worst error {worst:.2e}, relative to its largest entry {:.2e}",
        worst / scale
    );
}
