//! The mean aerodynamic power over a wingbeat and its gradient from the quadrature that
//! rides along the variational equations, against central differences (with a
//! Richardson estimate) of an independent integration of the power alone.

use danaus_control::sensitivity::retract;
use danaus_control::{
    NP, Parameter, Params, Plant, PrescribedThorax, PrescribedWings, Variational,
    aerodynamic_power, power_augmented_len, power_sensitivities,
};
use danaus_dynamics::integrate::{IntegratorOptions, LieOde, RhsError, State, Tangent, integrate};
use danaus_lie::Vec3;
use nalgebra::SVector;

use super::fixture::monarch;

const RTOL: f64 = 1e-10;

fn integrator() -> IntegratorOptions {
    IntegratorOptions::adaptive(RTOL, 1e-12)
}

/// The plant's state plus one component `q' = P / T`: `q(T)` is the mean power, computed
/// without any variational equation (`M1 = M + 1`).
struct PowerOnly<'a, P, const M: usize> {
    plant: &'a P,
    p: Params,
}

impl<P: Plant<K, M>, const K: usize, const M: usize, const M1: usize> LieOde<K, M1>
    for PowerOnly<'_, P, M>
{
    fn eval(&self, t: f64, y: &State<K, M1>) -> Result<Tangent<K, M1>, RhsError> {
        let base = State::<K, M>::new(y.rotations, y.vector.fixed_rows::<M>(0).into_owned());
        let f = self.plant.rhs(t, &base, &self.p)?;
        let mut v = SVector::<f64, M1>::zeros();
        v.fixed_rows_mut::<M>(0).copy_from(&f.vector);
        v[M] = aerodynamic_power(self.plant, t, &base, &self.p)? / self.plant.period(&self.p);
        Ok(Tangent::new(f.rotations, v))
    }
}

fn mean_power<P: Plant<K, M>, const K: usize, const M: usize, const M1: usize>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
) -> f64 {
    let mut v = SVector::<f64, M1>::zeros();
    v.fixed_rows_mut::<M>(0).copy_from(&y0.vector);
    let ode = PowerOnly::<P, M> { plant, p: *p };
    let sol = integrate(
        &ode,
        0.0,
        &State::<K, M1>::new(y0.rotations, v),
        &[plant.period(p)],
        &integrator(),
    )
    .unwrap();
    sol.states[0].vector[M]
}

/// Every modifier active, small.
fn some_params() -> Params {
    Params::from_fn(|i, _| {
        let hi = Parameter::ALL[i].default_bounds()[1];
        if i % 2 == 0 { 0.05 * hi } else { -0.05 * hi }
    })
}

/// One gradient entry against `D(h)`, `D(h/2)`. Bound: three times the Richardson
/// estimate `|D(h) - D(h/2)|` (the O(h^2) error of `D(h/2)` is a third of it) plus the
/// integration floor `100 rtol |Pbar| / h` (each mean carries ~rtol relative error, the
/// adaptive controller's global error a few times its local tolerance). Returns the
/// error relative to the gradient's norm.
fn check_entry(label: &str, exact: f64, central: &dyn Fn(f64) -> f64, h: f64, p: f64, g: f64) {
    let (d1, d2) = (central(h), central(h / 2.0));
    let estimate = (d1 - d2).abs();
    let floor = 100.0 * RTOL * p.abs() / (h / 2.0);
    let err = (exact - d2).abs();
    assert!(
        err <= 3.0 * estimate + floor,
        "{label}: |quadrature - central| = {err:.3e} above 3 x {estimate:.3e} + {floor:.1e} \
         (exact {exact:.6e}, central {d2:.6e}, |grad| {g:.3e})"
    );
}

fn check<
    P: Plant<K, M>,
    const K: usize,
    const M: usize,
    const M1: usize,
    const N: usize,
    const MQ: usize,
>(
    plant: &P,
    y0: &State<K, M>,
    p: &Params,
) {
    let s = power_sensitivities::<P, K, M, N, MQ>(
        plant,
        y0,
        p,
        &integrator(),
        1e-6,
        &Variational::FULL,
    )
    .unwrap();
    let plain = mean_power::<P, K, M, M1>(plant, y0, p);
    // Two integrations with different steps: within the floor 100 rtol |Pbar|.
    assert!(
        (s.mean_power - plain).abs() < 100.0 * RTOL * plain.abs(),
        "{} vs {plain}",
        s.mean_power
    );
    let g = s.d_power_d_start.norm() + s.d_power_d_params.norm();
    eprintln!(
        "Pbar = {:.6e} W, |dPbar/dy0| {:.3e}, |dPbar/dp| {:.3e}",
        plain,
        s.d_power_d_start.norm(),
        s.d_power_d_params.norm()
    );
    assert!(g > 0.0);
    for j in 0..NP {
        let central = |h: f64| {
            let mut pp = *p;
            pp[j] += h;
            let plus = mean_power::<P, K, M, M1>(plant, y0, &pp);
            pp[j] = p[j] - h;
            (plus - mean_power::<P, K, M, M1>(plant, y0, &pp)) / (2.0 * h)
        };
        check_entry(
            Parameter::ALL[j].name(),
            s.d_power_d_params[j],
            &central,
            2e-3,
            plain,
            g,
        );
    }
    for j in 3..N {
        let central = |h: f64| {
            let mut d = vec![0.0; N];
            d[j] = h;
            let plus = mean_power::<P, K, M, M1>(plant, &retract(y0, &d), p);
            d[j] = -h;
            (plus - mean_power::<P, K, M, M1>(plant, &retract(y0, &d), p)) / (2.0 * h)
        };
        check_entry(
            &format!("state {j}"),
            s.d_power_d_start[j],
            &central,
            2e-3,
            plain,
            g,
        );
    }
    // Nothing depends on the position.
    assert_eq!(s.d_power_d_start.rows(0, 3).norm(), 0.0);
}

#[test]
fn mean_power_gradient_of_the_prescribed_thorax_model_matches_central_differences() {
    let (body, k) = monarch();
    let plant = PrescribedThorax::new(&body, &k);
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    check::<_, 0, 6, 7, 6, { power_augmented_len(6, 6) }>(&plant, &y0, &some_params());
}

#[test]
fn mean_power_gradient_of_the_prescribed_wings_model_matches_central_differences() {
    let (body, k) = monarch();
    let plant = PrescribedWings::new(&body, &k);
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    check::<_, 1, 9, 10, 12, { power_augmented_len(9, 12) }>(&plant, &y0, &some_params());
}

/// The instantaneous power is danaus-dynamics' output with its sign flipped (the same
/// arithmetic in another order: 1e-14 relative).
#[test]
fn the_power_is_the_dynamics_output_with_its_sign_flipped() {
    let (body, k) = monarch();
    let plant = PrescribedThorax::new(&body, &k);
    let p = some_params();
    let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    for t in [0.0, 0.011, 0.037] {
        let e = plant.evaluate(t, &y0, &p).unwrap();
        let out = body.outputs(&e).aerodynamic_power;
        let ours = aerodynamic_power(&plant, t, &y0, &p).unwrap();
        assert!(
            out != 0.0 && (ours + out).abs() <= 1e-14 * out.abs(),
            "{ours} vs {out}"
        );
    }
}
