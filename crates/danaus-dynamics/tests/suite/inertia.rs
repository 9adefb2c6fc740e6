//! `J_g` (eq. 54) against kinetic energies and momenta summed over mass elements, `K_g`
//! (eqs. 40, 55) against finite differences of `J_g` along the group, and the generalised
//! forces (eqs. 49, 52, 53) against virtual work / power summed over points.

use super::common::*;
use danaus_dynamics::config::{Configuration, Link, Vec15, Velocity};
use danaus_dynamics::forces::{BodyLoad, aerodynamic_force, gravity_force, torque_force};
use danaus_dynamics::inertia::{
    InertiaTerms, configuration_coupling_matrix, inertia_derivative_matrix, inertia_matrix,
    kinetic_energy, momentum, potential_energy,
};
use danaus_lie::Vec3;
use danaus_morphology::Insect;

/// Velocity (F_I) of the element at `nu` (F_i) of link `l`, and its position (F_I).
fn element_motion(
    b: &SampledButterfly,
    g: &Configuration,
    xi: &Velocity,
    l: Link,
    nu: &Vec3,
) -> (Vec3, Vec3) {
    let link = match l {
        Link::RightWing => &b.model.right_wing,
        Link::LeftWing => &b.model.left_wing,
        Link::Abdomen => &b.model.abdomen,
    };
    let q = g.q(l);
    let rel = link.joint + q * nu;
    let pos = g.x + g.r * rel;
    let vel = xi.x_dot + g.r * (xi.omega.cross(&rel) + q * xi.omega_link(l).cross(nu));
    (pos, vel)
}

/// Kinetic energy, linear and angular momentum (about the origin) summed over elements.
fn sampled_totals(b: &SampledButterfly, g: &Configuration, xi: &Velocity) -> (f64, Vec3, Vec3) {
    let mut t = 0.0;
    let mut p = Vec3::zeros();
    let mut h = Vec3::zeros();
    for (rho, dm) in &b.thorax.points {
        let pos = g.x + g.r * rho;
        let vel = xi.x_dot + g.r * xi.omega.cross(rho);
        t += 0.5 * dm * vel.norm_squared();
        p += vel * *dm;
        h += pos.cross(&vel) * *dm;
    }
    for (l, set) in [
        (Link::RightWing, &b.right),
        (Link::LeftWing, &b.left),
        (Link::Abdomen, &b.abdomen),
    ] {
        for (nu, dm) in &set.points {
            let (pos, vel) = element_motion(b, g, xi, l, nu);
            t += 0.5 * dm * vel.norm_squared();
            p += vel * *dm;
            h += pos.cross(&vel) * *dm;
        }
    }
    (t, p, h)
}

#[test]
fn kinetic_energy_and_momentum_match_mass_elements() {
    let b = sampled_butterfly();
    let mut rng = rng(1);
    for _ in 0..25 {
        let g = random_configuration(&mut rng);
        let xi = random_velocity(&mut rng);
        let (t_pts, p_pts, h_pts) = sampled_totals(&b, &g, &xi);
        let t = kinetic_energy(&b.model, &g, &xi);
        assert!(
            ((t - t_pts) / t_pts).abs() < 1e-10,
            "T = {t:e}, elements {t_pts:e}"
        );
        let (p, h) = momentum(&b.model, &g, &xi);
        assert!(
            (p - p_pts).norm() <= 1e-10 * p_pts.norm(),
            "P {p} vs {p_pts}"
        );
        assert!(
            (h - h_pts).norm() <= 1e-10 * h_pts.norm(),
            "H {h} vs {h_pts}"
        );
    }
}

#[test]
fn kinetic_energy_of_each_velocity_component_alone() {
    // Exercises each block of J_g separately (one velocity block non-zero at a time) and
    // the cross blocks pairwise, so a wrong block cannot hide behind a large diagonal.
    let b = sampled_butterfly();
    let mut rng = rng(2);
    let g = random_configuration(&mut rng);
    for i in 0..5 {
        for j in i..5 {
            let full = random_velocity(&mut rng).to_vector();
            let mut v = Vec15::zeros();
            v.fixed_rows_mut::<3>(3 * i)
                .copy_from(&full.fixed_rows::<3>(3 * i));
            v.fixed_rows_mut::<3>(3 * j)
                .copy_from(&full.fixed_rows::<3>(3 * j));
            let xi = Velocity::from_vector(&v);
            let (t_pts, _, _) = sampled_totals(&b, &g, &xi);
            let t = kinetic_energy(&b.model, &g, &xi);
            assert!(
                ((t - t_pts) / t_pts).abs() < 1e-10,
                "blocks ({i},{j}): T = {t:e}, elements {t_pts:e}"
            );
        }
    }
}

#[test]
fn inertia_is_symmetric_positive_definite() {
    let b = sampled_butterfly();
    let mut rng = rng(3);
    for _ in 0..10 {
        let g = random_configuration(&mut rng);
        let j = inertia_matrix(&b.model, &g);
        assert!((j - j.transpose()).norm() <= 1e-15 * j.norm());
        assert!(j.cholesky().is_some());
    }
}

/// Column `k` of `K_g(xi)` against `(J_{g exp(e e_k)} - J_{g exp(-e e_k)}) xi / (2e)`.
fn check_k_against_finite_differences(model: &danaus_dynamics::mass::MassModel, seed: u64) {
    let mut rng = rng(seed);
    for _ in 0..5 {
        let g = random_configuration(&mut rng);
        let xi = random_velocity(&mut rng);
        let v = xi.to_vector();
        let k = inertia_derivative_matrix(model, &g, &xi);
        let eps = 1e-5;
        let mut worst: f64 = 0.0;
        for c in 0..15 {
            let mut e = Vec15::zeros();
            e[c] = 1.0;
            let jp = inertia_matrix(model, &g.retract(&e, eps));
            let jm = inertia_matrix(model, &g.retract(&e, -eps));
            let fd = (jp - jm) * v / (2.0 * eps);
            worst = worst.max((k.column(c) - fd).norm());
        }
        let scale = k.norm();
        assert!(scale > 0.0);
        assert!(
            worst <= 1e-8 * scale,
            "K_g column error {worst:e} vs |K_g| = {scale:e}"
        );
    }
}

#[test]
fn k_matches_finite_differences_of_j_random_bodies() {
    let mut rng = rng(4);
    for seed in 0..4 {
        let model = random_mass_model(&mut rng);
        check_k_against_finite_differences(&model, 100 + seed);
    }
}

#[test]
fn k_matches_finite_differences_of_j_butterfly() {
    let b = sampled_butterfly();
    check_k_against_finite_differences(&b.model, 5);
}

#[test]
fn l_is_k_minus_half_k_transpose() {
    let b = sampled_butterfly();
    let mut rng = rng(6);
    let g = random_configuration(&mut rng);
    let xi = random_velocity(&mut rng);
    let k = inertia_derivative_matrix(&b.model, &g, &xi);
    let l = configuration_coupling_matrix(&b.model, &g, &xi);
    assert!((l - (k - k.transpose() * 0.5)).norm() <= 1e-15 * k.norm());
    // The first column block of K_g vanishes (J_g does not depend on x), so the first
    // row block of K_g^T does too: the x-row of L_g is the x-row of K_g (used in eq. 63).
    assert_eq!(k.fixed_columns::<3>(0).norm(), 0.0);
    assert!((l.fixed_rows::<3>(0) - k.fixed_rows::<3>(0)).norm() == 0.0);
}

#[test]
fn gravity_force_is_minus_the_gradient_of_the_potential() {
    let b = sampled_butterfly();
    let mut rng = rng(7);
    for _ in 0..5 {
        let g = random_configuration(&mut rng);
        let f = gravity_force(&b.model, &g, 9.81);
        let eps = 1e-6;
        for c in 0..15 {
            let mut e = Vec15::zeros();
            e[c] = 1.0;
            let up = potential_energy(&b.model, &g.retract(&e, eps), 9.81);
            let um = potential_energy(&b.model, &g.retract(&e, -eps), 9.81);
            let fd = -(up - um) / (2.0 * eps);
            assert!(
                (f[c] - fd).abs() <= 1e-7 * f.norm(),
                "component {c}: {} vs {fd}",
                f[c]
            );
        }
    }
}

#[test]
fn potential_energy_matches_mass_elements() {
    let b = sampled_butterfly();
    let mut rng = rng(8);
    let g = random_configuration(&mut rng);
    let mut h = 0.0;
    for (rho, dm) in &b.thorax.points {
        h += dm * (g.x + g.r * rho)[2];
    }
    let zero = Velocity::default();
    for (l, set) in [
        (Link::RightWing, &b.right),
        (Link::LeftWing, &b.left),
        (Link::Abdomen, &b.abdomen),
    ] {
        for (nu, dm) in &set.points {
            h += dm * element_motion(&b, &g, &zero, l, nu).0[2];
        }
    }
    let u = potential_energy(&b.model, &g, 9.81);
    assert!((u + 9.81 * h).abs() <= 1e-12 * u.abs());
}

#[test]
fn aerodynamic_force_is_the_power_of_point_forces() {
    // Point forces dF_k (F_i) at elements nu_k of each body: for every velocity xi the power
    // sum_k v_k . R Q_i dF_k must equal xi . f_a (eq. 51). This fixes the Omega-block of
    // eq. (52), which needs Q_i M_i besides hat(mu_i) Q_i F_i.
    let b = sampled_butterfly();
    let mut rng = rng(9);
    for _ in 0..10 {
        let g = random_configuration(&mut rng);
        let mut loads = [BodyLoad::default(); 3];
        let mut forces = Vec::new();
        for l in Link::ALL {
            for _ in 0..4 {
                let nu = random_vec(&mut rng, 0.03);
                let df = random_vec(&mut rng, 1e-3);
                loads[l.index()].force += df;
                loads[l.index()].moment += nu.cross(&df);
                forces.push((l, nu, df));
            }
        }
        let f = aerodynamic_force(&b.model, &g, &loads);
        for _ in 0..3 {
            let xi = random_velocity(&mut rng);
            let power: f64 = forces
                .iter()
                .map(|(l, nu, df)| {
                    element_motion(&b, &g, &xi, *l, nu)
                        .1
                        .dot(&(g.r * g.q(*l) * df))
                })
                .sum();
            let p = xi.to_vector().dot(&f);
            assert!(
                (p - power).abs() <= 1e-12 * power.abs().max(1e-9),
                "{p} vs {power}"
            );
        }
    }
}

#[test]
fn joint_torques_do_work_only_through_the_relative_rotation() {
    // tau_i on body i and -tau_i on the thorax: the power is sum_i tau_i . (Q_i Omega_i),
    // whatever the thorax does (eq. 53 with the internal pair's locked-joint work removed).
    let b = sampled_butterfly();
    let mut rng = rng(10);
    let g = random_configuration(&mut rng);
    let tau = [
        random_vec(&mut rng, 1e-6),
        random_vec(&mut rng, 1e-6),
        random_vec(&mut rng, 1e-6),
    ];
    let f = torque_force(&g, &tau);
    for _ in 0..5 {
        let xi = random_velocity(&mut rng);
        // Absolute angular velocities in F_I: thorax R Omega, body i R (Omega + Q_i Omega_i).
        let w_b = g.r * xi.omega;
        let mut power = 0.0;
        for l in Link::ALL {
            let w_i = g.r * (xi.omega + g.q(l) * xi.omega_link(l));
            let t = g.r * tau[l.index()];
            power += t.dot(&w_i) - t.dot(&w_b);
        }
        let p = xi.to_vector().dot(&f);
        assert!((p - power).abs() <= 1e-12 * power.abs(), "{p} vs {power}");
    }
    let _ = b;
}

#[test]
fn sampled_plate_converges_to_the_morphology_wing() {
    // The midpoint-rule point set of the plate converges (second order) to the analytic
    // plate moments nu_R, J_R of danaus-morphology (section V.A with erratum 7): the same
    // body the kinetic-energy test samples.
    let insect = Insect::monarch();
    let exact = insect.right_wing();
    let mut errors = Vec::new();
    for n in [25usize, 50, 100] {
        let set = plate_wing(exact.mass, 2 * n, n / 5);
        let link = set.link(exact.joint);
        let e_nu =
            (link.centre_of_mass - exact.centre_of_mass).norm() / exact.centre_of_mass.norm();
        let e_j = (link.inertia - exact.inertia).norm() / exact.inertia.norm();
        errors.push(e_nu.max(e_j));
    }
    assert!(errors[2] < 2e-4, "{errors:?}");
    assert!(errors[1] / errors[2] > 3.0, "not converging: {errors:?}");
}

#[test]
fn velocity_terms_equal_the_dense_formula() {
    // InertiaTerms accumulates L_g xi - ad* J_g xi block by block; compare with the dense
    // matrices of eqs. (55)-(57).
    let b = sampled_butterfly();
    let mut rng = rng(12);
    for _ in 0..10 {
        let g = random_configuration(&mut rng);
        let xi = random_velocity(&mut rng);
        let v = xi.to_vector();
        let t = danaus_dynamics::inertia::InertiaTerms::new(&b.model, &g, &xi);
        let j = inertia_matrix(&b.model, &g);
        let l = configuration_coupling_matrix(&b.model, &g, &xi);
        let ad = danaus_dynamics::inertia::coadjoint_matrix(&xi);
        let dense = l * v - ad * (j * v);
        assert!((t.h - dense).norm() <= 1e-12 * dense.norm());
        assert!((t.j - j).norm() == 0.0);
    }
}

#[test]
fn leading_rows_are_the_rows_of_the_dense_formula() {
    // The reduced models form only the first 3 or 6 rows of J_g and of
    // h = L_g xi - ad* J_g xi; they must be the rows of the dense eqs. (54)-(57).
    let mut rng = rng(21);
    for k in 0..10 {
        let model = if k % 2 == 0 {
            sampled_butterfly().model
        } else {
            random_mass_model(&mut rng)
        };
        let g = random_configuration(&mut rng);
        let xi = random_velocity(&mut rng);
        let v = xi.to_vector();
        let j = inertia_matrix(&model, &g);
        let l = configuration_coupling_matrix(&model, &g, &xi);
        let ad = danaus_dynamics::inertia::coadjoint_matrix(&xi);
        let dense = l * v - ad * (j * v);
        let (j3, h3) = InertiaTerms::leading_rows::<3>(&model, &g, &xi);
        let (j6, h6) = InertiaTerms::leading_rows::<6>(&model, &g, &xi);
        let (j9, h9) = InertiaTerms::leading_rows::<9>(&model, &g, &xi);
        let tol = 1e-12 * dense.norm();
        assert!((h3 - dense.fixed_rows::<3>(0)).norm() <= tol, "{k}");
        assert!((h6 - dense.fixed_rows::<6>(0)).norm() <= tol, "{k}");
        assert!((h9 - dense.fixed_rows::<9>(0)).norm() <= tol, "{k}");
        assert!((j3 - j.fixed_rows::<3>(0)).norm() <= 1e-15 * j.norm());
        assert!((j6 - j.fixed_rows::<6>(0)).norm() <= 1e-15 * j.norm());
        assert!((j9 - j.fixed_rows::<9>(0)).norm() == 0.0);
        assert!(h6.fixed_rows::<3>(3).norm() > 0.0);
    }
}
