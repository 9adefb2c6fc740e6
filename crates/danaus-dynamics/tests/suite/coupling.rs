//! The implicit treatment of the unknown accelerations in the aerodynamic loads: the loads
//! are affine in the accelerations, and the reduced Jacobian used by the models equals
//! the one obtained by perturbing every acceleration component.

use danaus_dynamics::forces::{aerodynamic_force, gravity_force, torque_force};
use danaus_dynamics::inertia::InertiaTerms;
use danaus_dynamics::options::AccelerationCoupling;
use danaus_dynamics::{
    Configuration, DynamicsOptions, JointMotion, Mat15, Multibody, Vec15, Velocity,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn states() -> Vec<(f64, Configuration, Velocity, Vec15)> {
    let k = FlightKinematics::monarch_paper();
    [0.0, 0.011, 0.027, 0.043, 0.061, 0.08]
        .iter()
        .map(|&t| {
            let m = k.joint_motion(t);
            let th = k.thorax(t);
            let g = Configuration {
                x: Vec3::zeros(),
                r: th.attitude,
                q: m.map(|a| a.attitude),
            };
            let xi = Velocity {
                x_dot: Vec3::new(1.0, 0.1, -0.3),
                omega: th.angular_velocity + Vec3::new(0.5, 0.0, -0.7),
                omega_links: m.map(|a| a.angular_velocity),
            };
            let mut acc = Vec15::zeros();
            acc.fixed_rows_mut::<3>(3)
                .copy_from(&th.angular_acceleration);
            for (i, mi) in m.iter().enumerate() {
                acc.fixed_rows_mut::<3>(6 + 3 * i)
                    .copy_from(&mi.angular_acceleration);
            }
            (t, g, xi, acc)
        })
        .collect()
}

fn f_a(body: &Multibody, g: &Configuration, xi: &Velocity, acc: &Vec15) -> Vec15 {
    aerodynamic_force(body.mass_model(), g, &body.loads(g, xi, acc).bodies)
}

#[test]
fn aerodynamic_loads_are_affine_in_the_accelerations() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    for (_, g, xi, acc) in states() {
        let f0 = f_a(&body, &g, &xi, &acc);
        let mut moved = false;
        for c in 0..15 {
            let mut a1 = acc;
            a1[c] += 37.0;
            let mut a2 = acc;
            a2[c] += 74.0;
            let d1 = f_a(&body, &g, &xi, &a1) - f0;
            let d2 = f_a(&body, &g, &xi, &a2) - f0;
            assert!(
                (d2 - d1 * 2.0).norm() <= 1e-9 * d1.norm().max(1e-20),
                "column {c}"
            );
            moved |= d1.norm() > 1e-9 * f0.norm();
        }
        assert!(moved, "the loads depend on the accelerations at all");
    }
}

/// The brute-force solve of the first `n` rows: every unknown acceleration perturbed.
fn brute_force(
    body: &Multibody,
    g: &Configuration,
    xi: &Velocity,
    acc_known: &Vec15,
    n: usize,
    tau: &[Vec3; 3],
) -> Vec15 {
    let terms = InertiaTerms::new(body.mass_model(), g, xi);
    let mut acc = *acc_known;
    for k in 0..n {
        acc[k] = 0.0;
    }
    let f0 = f_a(body, g, xi, &acc);
    let mut a = Mat15::zeros();
    for c in 0..n {
        let mut t = acc;
        t[c] += 1.0;
        a.set_column(c, &(f_a(body, g, xi, &t) - f0));
    }
    let rhs = f0 + gravity_force(body.mass_model(), g, body.gravity()) + torque_force(g, tau)
        - terms.h
        - terms.j * acc;
    let m = (terms.j - a).view((0, 0), (n, n)).into_owned();
    let x = m.lu().solve(&rhs.rows(0, n).into_owned()).unwrap();
    for k in 0..n {
        acc[k] = x[k];
    }
    acc
}

#[test]
fn reduced_jacobian_solve_equals_the_brute_force_solve() {
    for velocity in [
        danaus_aero::VelocityModel::Full,
        danaus_aero::VelocityModel::FastFlapping,
    ] {
        let mut options = DynamicsOptions::default();
        options.aero.velocity = velocity;
        options.aero.added_mass = true;
        let body = Multibody::new(&Insect::monarch(), options).unwrap();
        let tau = [
            Vec3::new(1e-6, -2e-6, 3e-7),
            Vec3::new(-1e-6, -2e-6, -3e-7),
            Vec3::new(0.0, 1e-7, 0.0),
        ];
        for (t, g, xi, acc) in states() {
            let joints = [
                acc.fixed_rows::<3>(6).into_owned(),
                acc.fixed_rows::<3>(9).into_owned(),
                acc.fixed_rows::<3>(12).into_owned(),
            ];
            let omega_dot = acc.fixed_rows::<3>(3).into_owned();
            let cases = [
                (
                    3,
                    body.position_acceleration(t, &g, &xi, &omega_dot, &joints),
                ),
                (6, body.thorax_acceleration(t, &g, &xi, &joints)),
                (15, body.full_acceleration(t, &g, &xi, &tau)),
            ];
            for (n, got) in cases {
                let got = got.unwrap().acceleration;
                let tq = if n == 15 { tau } else { [Vec3::zeros(); 3] };
                let want = brute_force(&body, &g, &xi, &acc, n, &tq);
                let err = (got - want).norm();
                assert!(
                    err <= 1e-9 * want.norm(),
                    "{velocity:?}, N = {n}, t = {t}: |diff| = {err:e}, |a| = {:e}",
                    want.norm()
                );
            }
        }
    }
}

#[test]
fn fixed_point_converges_to_the_implicit_solution_for_63() {
    let k = FlightKinematics::monarch_paper();
    let implicit = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let mut errors = Vec::new();
    for iterations in [0, 2, 4, 8] {
        let body = Multibody::new(
            &Insect::monarch(),
            DynamicsOptions {
                acceleration_coupling: AccelerationCoupling::FixedPoint,
                fixed_point_iterations: iterations,
                ..DynamicsOptions::default()
            },
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for (t, g, xi, acc) in states() {
            let joints = k.joint_motion(t).map(|a| a.angular_acceleration);
            let om = acc.fixed_rows::<3>(3).into_owned();
            let a = body
                .position_acceleration(t, &g, &xi, &om, &joints)
                .unwrap();
            let b = implicit
                .position_acceleration(t, &g, &xi, &om, &joints)
                .unwrap();
            worst = worst.max((a.acceleration - b.acceleration).norm() / b.acceleration.norm());
        }
        errors.push(worst);
    }
    // Geometric convergence (contraction about 0.2 per pass for (63)).
    for w in errors.windows(2) {
        assert!(w[1] < 0.2 * w[0], "{errors:?}");
    }
    assert!(errors[3] < 1e-5, "{errors:?}");
}
