//! Physics tests of the quasi-steady model: issue 3 items (a)-(f) and the derivatives.

use super::common::*;
use danaus_aero::{
    AeroError, AeroOptions, BermanWang, BladeElements, ChordVelocity, CoefficientModel,
    ForceCoefficients, QuasiSteadyModel, SaneDickinson, Tabulated, ThoraxState, VelocityModel,
    WingLoad, WingState, angle_of_attack, norm_u_alpha_dot,
};
use danaus_lie::so3::Axis;
use danaus_lie::{Mat3, Vec3, WingSide, so3, wing};

fn model(options: AeroOptions) -> QuasiSteadyModel {
    QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap()
}

fn all_terms() -> AeroOptions {
    AeroOptions {
        added_mass: true,
        rotational_drag: true,
        pitch_axis: 0.25,
        ..AeroOptions::default()
    }
}

fn sign(side: WingSide) -> f64 {
    if side == WingSide::Right { 1.0 } else { -1.0 }
}

// (a) fast-flapping limit with constant alpha: the closed form with S2 and S3.
#[test]
fn fast_flapping_closed_form_uses_s2_and_s3() {
    let planform = monarch_wing();
    let s2 = planform.chord_integral(2, 1);
    let s3 = planform.chord_integral(3, 1);
    let s = planform.area();
    let l = planform.span();
    let r2 = (s2 / (s * l * l)).sqrt();
    let coefficient_models = [
        CoefficientModel::SaneDickinson(SaneDickinson::default()),
        CoefficientModel::BermanWang(BermanWang::default()),
        CoefficientModel::Tabulated(Tabulated {
            alpha_deg: vec![0.0, 20.0, 45.0, 90.0],
            lift: vec![0.1, 1.0, 1.6, 0.2],
            drag: vec![0.3, 0.8, 1.9, 3.1],
        }),
    ];
    for coefficients in coefficient_models {
        let options = AeroOptions {
            velocity: VelocityModel::FastFlapping,
            coefficients: coefficients.clone(),
            ..AeroOptions::default()
        };
        let m = model(options);
        for side in [WingSide::Right, WingSide::Left] {
            for omega_i in [
                Vec3::new(30.0, 5.0, 12.0),
                Vec3::new(-25.0, 0.0, 8.0),
                Vec3::new(4.0, -3.0, -40.0),
            ] {
                // Even with the thorax moving: the fast-flapping model ignores it.
                let mut rng = Rng::new(7);
                let thorax = ThoraxState {
                    attitude: random_rotation(&mut rng),
                    velocity: rng.vec3(2.0),
                    angular_velocity: rng.vec3(5.0),
                    acceleration: rng.vec3(3.0),
                    angular_acceleration: rng.vec3(9.0),
                };
                let wing_state = WingState {
                    side,
                    root: Vec3::new(0.0, sign(side) * 0.004, 0.0),
                    attitude: random_rotation(&mut rng),
                    angular_velocity: omega_i,
                    angular_acceleration: Vec3::zeros(),
                };
                let load = m.wing_load(&thorax, &wing_state, &rng.vec3(1.0));
                // U(r) = r V with V = s Omega_i x e2: constant direction, constant alpha.
                let v = sign(side) * omega_i.cross(&Vec3::y());
                let alpha = angle_of_attack(&v);
                let omega_perp2 = omega_i.x.powi(2) + omega_i.z.powi(2);
                let q = 0.5 * RHO * omega_perp2 * s * l * l * r2 * r2; // 1/2 rho |Omega|^2 S l^2 r2^2
                let lift_mag = q * coefficients.lift(alpha);
                let drag_mag = q * coefficients.drag(alpha);
                assert!((load.lift.norm() - lift_mag.abs()).abs() < 1e-12 * lift_mag.abs());
                assert!((load.drag.norm() - drag_mag).abs() < 1e-12 * drag_mag);
                let e2 = Vec3::y();
                let lift_dir = (v.x * v.z).signum() * e2.cross(&v) / v.norm();
                assert!(close(&load.lift, &(lift_mag * lift_dir), 1e-12 * lift_mag));
                assert!(close(
                    &load.drag,
                    &(-drag_mag * v / v.norm()),
                    1e-12 * drag_mag
                ));
                // Moment: the same force density times r, i.e. S3 in place of S2, at +-r e2.
                let f = load.lift + load.drag;
                let expected = sign(side) * (s3 / s2) * e2.cross(&f);
                assert!(close(&load.moment, &expected, 1e-12 * f.norm() * l));
                // No angular acceleration, constant alpha: no rotational force.
                assert!(load.rotational.norm() < 1e-15);
            }
        }
    }
}

// (b) quadrature convergence: geometric for a smooth chord and a flow without sign changes.
#[test]
fn quadrature_error_decreases_geometrically() {
    let l = 0.06;
    let thorax = ThoraxState {
        velocity: Vec3::new(1.0, 0.1, 0.3),
        acceleration: Vec3::new(0.5, 0.0, 2.0),
        ..ThoraxState::at_rest()
    };
    let wing_state = WingState {
        side: WingSide::Right,
        root: Vec3::new(0.0, 0.004, 0.0),
        attitude: Mat3::identity(),
        angular_velocity: Vec3::new(20.0, 0.0, 3.0),
        angular_acceleration: Vec3::new(100.0, 50.0, 0.0),
    };
    // U1 = 1 - 3 r > 0 and U3 = 0.3 + 20 r > 0 on [0, l]: the integrand is analytic.
    let options = all_terms();
    let reference = QuasiSteadyModel::from_elements(
        BladeElements::composite(l, 16, 24, smooth_chord(l)).unwrap(),
        RHO,
        options.clone(),
    )
    .unwrap()
    .wing_load(&thorax, &wing_state, &Vec3::zeros());
    let scale = reference.force.norm();
    let mut errors = Vec::new();
    for n in [2usize, 4, 6, 8, 10, 12] {
        let m = QuasiSteadyModel::from_elements(
            BladeElements::from_chord(l, n, smooth_chord(l)).unwrap(),
            RHO,
            options.clone(),
        )
        .unwrap();
        let load = m.wing_load(&thorax, &wing_state, &Vec3::zeros());
        let e = (load.force - reference.force).norm() / scale;
        let em = (load.moment - reference.moment).norm() / reference.moment.norm();
        errors.push(e.max(em));
    }
    eprintln!("relative errors at 2..12 nodes: {errors:?}");
    // Every two nodes at least a factor 10 better until round-off.
    for k in 1..errors.len() {
        assert!(
            errors[k] < 0.1 * errors[k - 1] || errors[k] < 1e-13,
            "not geometric: {errors:?}"
        );
    }
    assert!(errors[0] > 1e-4, "test cannot fail: {errors:?}");
    assert!(errors[5] < 1e-12);
}

// (c) mirror symmetry.
#[test]
fn symmetric_kinematics_give_mirrored_loads_and_no_side_force() {
    let m = model(all_terms());
    let beta = 0.44;
    let mirror = |v: &Vec3| Vec3::new(v.x, -v.y, v.z);
    let mut worst_side = 0.0f64;
    for k in 0..40 {
        let t = k as f64 / 40.0 / 10.2;
        let angles = angle_law(t, [1.0, 0.6, 0.1], [64.0, 64.0, 128.0], [0.0, 1.3, 0.5]);
        // Thorax in its plane of symmetry: pitch only, velocity and wind in x-z.
        let theta_b = 0.3 + 0.1 * (64.0 * t).sin();
        let thorax = ThoraxState {
            attitude: so3::exp_axis(Axis::Y, theta_b),
            velocity: Vec3::new(1.0, 0.0, -0.3 + 0.2 * t),
            angular_velocity: Vec3::new(0.0, 6.4 * (64.0 * t).cos(), 0.0),
            acceleration: Vec3::new(0.3, 0.0, 2.0),
            angular_acceleration: Vec3::new(0.0, -40.0, 0.0),
        };
        let wind = Vec3::new(0.4, 0.0, 0.1);
        let state = |side: WingSide| WingState {
            side,
            root: Vec3::new(0.001, sign(side) * 0.004, -0.0015),
            attitude: wing::attitude(side, beta, &angles[0]),
            angular_velocity: wing::angular_velocity(side, &angles[0], &angles[1]),
            angular_acceleration: wing::angular_acceleration(
                side, &angles[0], &angles[1], &angles[2],
            ),
        };
        let (right, left) = (state(WingSide::Right), state(WingSide::Left));
        let lr = m.wing_load(&thorax, &right, &wind);
        let ll = m.wing_load(&thorax, &left, &wind);
        let tol = 1e-12 * (lr.force.norm() + 1e-9);
        let mtol = 1e-12 * (lr.moment.norm() + 1e-12);
        // Forces are vectors: F_L = S F_R in wing components; moments pseudovectors: M_L = -S M_R.
        for (a, b) in [
            (lr.force, ll.force),
            (lr.lift, ll.lift),
            (lr.drag, ll.drag),
            (lr.rotational, ll.rotational),
            (lr.added_mass, ll.added_mass),
            (lr.rotational_drag, ll.rotational_drag),
        ] {
            assert!(close(&mirror(&a), &b, tol), "{a} vs {b}");
        }
        assert!(close(&(-mirror(&lr.moment)), &ll.moment, mtol));
        // Body frame: no net side force, no net roll or yaw moment about the thorax.
        let f_body = right.attitude * lr.force + left.attitude * ll.force;
        worst_side = worst_side.max(f_body.y.abs() / lr.force.norm());
        let m_body = right.attitude * lr.moment
            + right.root.cross(&(right.attitude * lr.force))
            + left.attitude * ll.moment
            + left.root.cross(&(left.attitude * ll.force));
        assert!(m_body.x.abs() < mtol * 10.0 && m_body.z.abs() < mtol * 10.0);
        assert!(lr.added_mass.norm() > 0.0 && lr.rotational_drag.norm() > 0.0);
    }
    assert!(worst_side < 1e-13, "side force {worst_side}");
    // And the test can fail: a roll rate breaks the symmetry.
    let angles = angle_law(0.01, [1.0, 0.6, 0.1], [64.0, 64.0, 128.0], [0.0, 1.3, 0.5]);
    let thorax = ThoraxState {
        angular_velocity: Vec3::new(5.0, 0.0, 0.0),
        velocity: Vec3::new(1.0, 0.0, 0.0),
        ..ThoraxState::at_rest()
    };
    let loads = [WingSide::Right, WingSide::Left].map(|side| {
        let w = WingState {
            side,
            root: Vec3::new(0.0, sign(side) * 0.004, 0.0),
            attitude: wing::attitude(side, beta, &angles[0]),
            angular_velocity: wing::angular_velocity(side, &angles[0], &angles[1]),
            angular_acceleration: Vec3::zeros(),
        };
        w.attitude * m.wing_load(&thorax, &w, &Vec3::zeros()).force
    });
    assert!((loads[0] + loads[1]).y.abs() > 1e-3 * loads[0].norm());
}

// (d) directions per element: lift normal to U and the span, on the other side of the
// chord line; drag antiparallel to U; rotational force and added mass normal to the wing.
#[test]
fn element_force_directions() {
    let m = model(all_terms());
    let mut rng = Rng::new(42);
    let mut checked = 0;
    for _ in 0..200 {
        let side = if rng.next_f64() > 0.0 {
            WingSide::Right
        } else {
            WingSide::Left
        };
        let thorax = ThoraxState {
            attitude: random_rotation(&mut rng),
            velocity: rng.vec3(2.0),
            angular_velocity: rng.vec3(10.0),
            acceleration: rng.vec3(10.0),
            angular_acceleration: rng.vec3(100.0),
        };
        let w = WingState {
            side,
            root: rng.vec3(0.005),
            attitude: random_rotation(&mut rng),
            angular_velocity: rng.vec3(60.0),
            angular_acceleration: rng.vec3(3000.0),
        };
        let d = m.spanwise(&thorax, &w, &rng.vec3(1.0));
        for e in &d.elements {
            let u = e.velocity;
            let un = u.norm();
            assert_eq!(u.y, 0.0);
            let q = 0.5 * RHO * e.chord * un * un;
            let cl = m.coefficients().lift(e.alpha);
            let cd = m.coefficients().drag(e.alpha);
            assert!((e.lift.norm() - q * cl).abs() <= 1e-12 * q * cl.max(1.0));
            assert!(e.lift.dot(&u).abs() <= 1e-12 * e.lift.norm() * un);
            assert_eq!(e.lift.y, 0.0);
            // opposite sides of the chord line (C_L > 0 for the Sane-Dickinson fit)
            assert!(e.lift.z * u.z <= 0.0);
            assert!(close(&e.drag, &(-q * cd / un * u), 1e-12 * q * cd));
            assert!(e.rotational.x == 0.0 && e.rotational.y == 0.0);
            assert!(e.added_mass.x == 0.0 && e.added_mass.y == 0.0);
            assert!(e.rotational_drag.x == 0.0 && e.rotational_drag.y == 0.0);
            assert!((0.0..=std::f64::consts::FRAC_PI_2).contains(&e.alpha));
            checked += 1;
        }
    }
    assert!(checked >= 200 * m.elements().len());
}

// Eq. (36): with U3 > 0 an increasing alpha gives a rotational force along -e3 (with the
// lift); decreasing alpha reverses it; and the force is continuous across alpha = 0.
#[test]
fn rotational_force_sign_rule() {
    let m = model(AeroOptions::default());
    let load = |u: Vec3, u_dot: Vec3| {
        let thorax = ThoraxState {
            velocity: u,
            acceleration: u_dot,
            ..ThoraxState::at_rest()
        };
        let w = WingState {
            side: WingSide::Right,
            root: Vec3::zeros(),
            attitude: Mat3::identity(),
            angular_velocity: Vec3::zeros(),
            angular_acceleration: Vec3::zeros(),
        };
        m.wing_load(&thorax, &w, &Vec3::zeros())
    };
    let up = load(Vec3::new(1.0, 0.0, 0.2), Vec3::new(0.0, 0.0, 1.0));
    assert!(up.rotational.z < 0.0 && up.lift.z < 0.0);
    let down = load(Vec3::new(1.0, 0.0, 0.2), Vec3::new(0.0, 0.0, -1.0));
    assert!(down.rotational.z > 0.0);
    assert!((up.rotational + down.rotational).norm() < 1e-15);
    // Edge reversed (U1 < 0): same U3, increasing alpha still pushes to the lift side.
    let rev = load(Vec3::new(-1.0, 0.0, 0.2), Vec3::new(0.0, 0.0, 1.0));
    assert!(rev.rotational.z < 0.0);
    for u_dot in [Vec3::new(0.3, 0.0, 2.0), Vec3::new(-0.5, 0.0, -1.5)] {
        let at = load(Vec3::new(1.0, 0.0, 0.0), u_dot).rotational;
        assert!(at.norm() > 0.0);
        for eps in [1e-9, -1e-9] {
            let near = load(Vec3::new(1.0, 0.0, eps), u_dot).rotational;
            assert!(close(&near, &at, 1e-7 * at.norm()), "{near} vs {at}");
        }
        // Magnitude at alpha = 0: rho C_rot S_c2 |U3_dot|.
        let s_c2 = monarch_integral(0, 2);
        let expected = RHO * m.rotational_coefficient() * s_c2 * u_dot.z.abs();
        assert!((at.norm() - expected).abs() < 1e-12 * expected);
    }
}

// (e) zero relative velocity: zero force, no NaN, even with accelerations.
#[test]
fn zero_relative_velocity_gives_zero_force() {
    let m = model(AeroOptions::default());
    let mut rng = Rng::new(3);
    let wind = rng.vec3(2.0);
    let thorax = ThoraxState {
        attitude: random_rotation(&mut rng),
        velocity: wind,
        angular_velocity: Vec3::zeros(),
        acceleration: rng.vec3(5.0),
        angular_acceleration: rng.vec3(50.0),
    };
    let w = WingState {
        side: WingSide::Left,
        root: Vec3::zeros(),
        attitude: random_rotation(&mut rng),
        angular_velocity: Vec3::zeros(),
        angular_acceleration: rng.vec3(500.0),
    };
    let load = m.wing_load(&thorax, &w, &wind);
    assert!(load.is_finite());
    assert_eq!(load.force, Vec3::zeros());
    assert_eq!(load.moment, Vec3::zeros());
    for e in m.spanwise(&thorax, &w, &wind).elements {
        assert_eq!(e.alpha, 0.0);
        assert_eq!(e.norm_u_alpha_dot, 0.0);
    }
    // A vanishing but non-zero velocity stays finite and tiny.
    let tiny = ThoraxState {
        velocity: wind + Vec3::new(1e-200, 0.0, 3e-200),
        ..thorax
    };
    let load = m.wing_load(&tiny, &w, &wind);
    assert!(load.is_finite());
    assert!(load.lift.norm() < 1e-300 && load.drag.norm() < 1e-300);
}

// (f) wind equal to the wing-root velocity, wing not rotating in space: zero force.
#[test]
fn wind_at_root_velocity_with_non_rotating_wing_gives_zero_force() {
    let m = model(all_terms());
    let mut rng = Rng::new(11);
    for side in [WingSide::Right, WingSide::Left] {
        for _ in 0..10 {
            let thorax = ThoraxState {
                attitude: random_rotation(&mut rng),
                velocity: rng.vec3(2.0),
                angular_velocity: rng.vec3(10.0),
                acceleration: Vec3::zeros(),
                angular_acceleration: Vec3::zeros(),
            };
            let q = random_rotation(&mut rng);
            let mu = rng.vec3(0.005);
            let wing_state = WingState {
                side,
                root: mu,
                attitude: q,
                // Q^T Omega + Omega_i = 0: the wing does not rotate in F_I.
                angular_velocity: -(q.transpose() * thorax.angular_velocity),
                angular_acceleration: Vec3::zeros(),
            };
            let wind = thorax.velocity + thorax.attitude * thorax.angular_velocity.cross(&mu);
            let load = m.wing_load(&thorax, &wing_state, &wind);
            assert!(load.is_finite());
            assert!(
                load.lift.norm() + load.drag.norm() < 1e-25,
                "{:?}",
                load.force
            );
            // U is zero up to round-off but U_dot is not (the root turns with the thorax):
            // the rotational force must not pick up the random direction of round-off U.
            assert_eq!(load.rotational, Vec3::zeros());
            let paper = model(AeroOptions::default()).wing_load(&thorax, &wing_state, &wind);
            assert_eq!(paper.force, Vec3::zeros());
            assert_eq!(paper.moment, Vec3::zeros());
            // (the added mass sees the real normal acceleration and is not zero)
            // Without wind the same wing is loaded:
            let loaded = m.wing_load(&thorax, &wing_state, &Vec3::zeros());
            assert!(loaded.lift.norm() > 1e-6);
        }
    }
}

// Galilean invariance: a uniform wind is the same as the opposite thorax velocity.
#[test]
fn wind_is_relative_velocity() {
    let m = model(all_terms());
    let (thorax, w) = trajectory(WingSide::Right, 0.013);
    let wind = Vec3::new(0.7, -0.2, 0.4);
    let a = m.wing_load(&thorax, &w, &wind);
    let moved = ThoraxState {
        velocity: thorax.velocity - wind,
        ..thorax
    };
    let b = m.wing_load(&moved, &w, &Vec3::zeros());
    assert!(close(&a.force, &b.force, 1e-15 * a.force.norm()));
    assert!(close(&a.moment, &b.moment, 1e-15 * a.moment.norm()));
}

// With the thorax at rest and no wind the full model is the fast-flapping one.
#[test]
fn full_model_reduces_to_fast_flapping_for_resting_thorax() {
    let full = model(all_terms());
    let fast = model(AeroOptions {
        velocity: VelocityModel::FastFlapping,
        ..all_terms()
    });
    for side in [WingSide::Right, WingSide::Left] {
        let (moving, w) = trajectory(side, 0.021);
        let thorax = ThoraxState {
            attitude: moving.attitude,
            ..ThoraxState::at_rest()
        };
        let a = full.wing_load(&thorax, &w, &Vec3::zeros());
        let b = fast.wing_load(&thorax, &w, &Vec3::zeros());
        assert!(close(&a.force, &b.force, 1e-14 * a.force.norm()));
        assert!(close(&a.moment, &b.moment, 1e-14 * a.moment.norm()));
        // ... and differs when the thorax moves.
        let c = full.wing_load(&moving, &w, &Vec3::zeros());
        assert!((c.force - b.force).norm() > 1e-3 * b.force.norm());
    }
}

/// U(r, t) and U_dot(r, t) along the common trajectory.
fn u_at(side: WingSide, model: VelocityModel, t: f64, r: f64) -> (Vec3, Vec3) {
    let (thorax, w) = trajectory(side, t);
    let wind = Vec3::new(0.3, -0.1, 0.05);
    let f = ChordVelocity::new(&thorax, &w, &wind, model);
    (f.velocity(r), f.velocity_rate(r))
}

// Eqs. (18), (21) with erratum 6 against the velocity of the chord point itself:
// central differences of its inertial position x + R mu + R Q (s r e2), taken to F_i.
#[test]
fn chord_velocity_is_the_material_velocity_of_the_chord_point() {
    let h = 1e-6;
    let wind = Vec3::new(0.3, -0.1, 0.05);
    for side in [WingSide::Right, WingSide::Left] {
        let point = |t: f64, r: f64| {
            let (thorax, w) = trajectory(side, t);
            trajectory_position(t)
                + thorax.attitude * (w.root + w.attitude * Vec3::new(0.0, sign(side) * r, 0.0))
        };
        for k in 0..20 {
            let t = 0.0041 * k as f64;
            for r in [0.0, 0.02, 0.06] {
                let v_inertial = (point(t + h, r) - point(t - h, r)) / (2.0 * h);
                let (thorax, w) = trajectory(side, t);
                let v_wing =
                    w.attitude.transpose() * thorax.attitude.transpose() * (v_inertial - wind);
                let expected = Vec3::new(v_wing.x, 0.0, v_wing.z);
                let (u, _) = u_at(side, VelocityModel::Full, t, r);
                assert!(
                    close(&u, &expected, 1e-7 * (1.0 + u.norm())),
                    "{side:?} t={t} r={r}: {u} vs {expected}"
                );
            }
        }
    }
}

// U_dot against central differences of U along a trajectory.
#[test]
fn velocity_rate_matches_finite_differences() {
    let h = 1e-6;
    for side in [WingSide::Right, WingSide::Left] {
        for model in [VelocityModel::Full, VelocityModel::FastFlapping] {
            for k in 0..25 {
                let t = 0.0037 * k as f64;
                for r in [0.0, 0.013, 0.06] {
                    let (_, u_dot) = u_at(side, model, t, r);
                    let fd =
                        (u_at(side, model, t + h, r).0 - u_at(side, model, t - h, r).0) / (2.0 * h);
                    let err = (fd - u_dot).norm();
                    assert!(
                        err < 1e-6 * (1.0 + u_dot.norm()),
                        "{side:?} {model:?} t={t} r={r}: {u_dot} vs {fd}"
                    );
                }
            }
        }
    }
}

// ||U|| alpha_dot of eq. (34) against finite differences of alpha, on both branches.
#[test]
fn norm_u_alpha_dot_matches_finite_differences() {
    let h = 1e-7;
    let (mut low, mut high) = (0, 0);
    for side in [WingSide::Right, WingSide::Left] {
        for k in 0..200 {
            let t = 0.00047 * k as f64;
            for r in [0.005, 0.02, 0.04, 0.06] {
                let (u, u_dot) = u_at(side, VelocityModel::Full, t, r);
                let alpha = angle_of_attack(&u);
                let speed = u.norm();
                // away from the kinks of the folded angle and from U = 0
                if !(0.02..=std::f64::consts::FRAC_PI_2 - 0.02).contains(&alpha) || speed < 0.05 {
                    continue;
                }
                let fd = (angle_of_attack(&u_at(side, VelocityModel::Full, t + h, r).0)
                    - angle_of_attack(&u_at(side, VelocityModel::Full, t - h, r).0))
                    / (2.0 * h);
                let got = norm_u_alpha_dot(&u, &u_dot);
                let scale = u_dot.norm() + speed;
                assert!(
                    (got - speed * fd).abs() < 1e-5 * scale,
                    "t={t} r={r} alpha={alpha}: {got} vs {}",
                    speed * fd
                );
                if alpha < std::f64::consts::FRAC_PI_4 {
                    low += 1;
                } else {
                    high += 1;
                }
            }
        }
    }
    assert!(low > 50 && high > 50, "branches: {low} {high}");
}

// The two expressions of eq. (34) agree (with e1 in the first) where both are regular, and
// the one-sided values at the kinks are the limits from the side the flow moves toward.
#[test]
fn norm_u_alpha_dot_branches_and_kinks() {
    let mut rng = Rng::new(5);
    for _ in 0..1000 {
        let u = Vec3::new(rng.next_f64(), 0.0, rng.next_f64());
        let ud = Vec3::new(rng.next_f64(), 0.0, rng.next_f64()) * 10.0;
        // closed form: -sgn(U1) sgn(U3) (U x U_dot).e2 / ||U|| ... i.e. d/dt atan2(|U3|,|U1|)
        let k = u.x * ud.z - u.z * ud.x;
        let expected = u.x.signum() * u.z.signum() * k / u.norm();
        let got = norm_u_alpha_dot(&u, &ud);
        assert!(
            (got - expected).abs() < 1e-12 * (1.0 + ud.norm()),
            "{got} {expected}"
        );
    }
    // alpha = 0: forward derivative |U3_dot|; alpha = pi/2: -|U1_dot|.
    assert_eq!(
        norm_u_alpha_dot(&Vec3::new(2.0, 0.0, 0.0), &Vec3::new(1.0, 0.0, -3.0)),
        3.0
    );
    assert_eq!(
        norm_u_alpha_dot(&Vec3::new(0.0, 0.0, 2.0), &Vec3::new(-1.5, 0.0, 3.0)),
        -1.5
    );
    assert_eq!(
        norm_u_alpha_dot(&Vec3::zeros(), &Vec3::new(1.0, 0.0, 1.0)),
        0.0
    );
}

// Added mass (Sane & Dickinson 2002) against the virtual-mass closed form of eqs. (16)-(17).
#[test]
fn added_mass_matches_virtual_mass_closed_form() {
    let planform = monarch_wing();
    let m = model(AeroOptions {
        velocity: VelocityModel::FastFlapping,
        added_mass: true,
        ..AeroOptions::default()
    });
    let a = 800.0; // rad/s^2 flapping acceleration from rest
    for side in [WingSide::Right, WingSide::Left] {
        let w = WingState {
            side,
            root: Vec3::zeros(),
            attitude: Mat3::identity(),
            angular_velocity: Vec3::zeros(),
            angular_acceleration: Vec3::new(a, 0.0, 0.0),
        };
        let load = m.wing_load(&ThoraxState::at_rest(), &w, &Vec3::zeros());
        // U = 0: nothing but added mass.
        assert_eq!(load.lift + load.drag + load.rotational, Vec3::zeros());
        // U_dot3 = s r a: F = -(pi/4) rho s a int r c^2 dr e3, M = -(pi/4) rho a int r^2 c^2 e1.
        let l = planform.span();
        let c_bar = planform.area() / l;
        let v_tilde = monarch_integral(0, 2) / (c_bar * c_bar * l);
        let r1v = monarch_integral(1, 2) / (v_tilde * c_bar * c_bar * l * l);
        let f = -0.25
            * std::f64::consts::PI
            * RHO
            * sign(side)
            * a
            * v_tilde
            * r1v
            * c_bar.powi(2)
            * l
            * l;
        assert!(close(
            &load.added_mass,
            &Vec3::new(0.0, 0.0, f),
            1e-12 * f.abs()
        ));
        let mx = -0.25 * std::f64::consts::PI * RHO * a * monarch_integral(2, 2);
        assert!(close(
            &load.moment,
            &Vec3::new(mx, 0.0, 0.0),
            1e-12 * mx.abs()
        ));
        // The reaction opposes the wing's acceleration (right wing accelerates along s e3).
        assert!(load.added_mass.z * sign(side) < 0.0);
    }
}

// Rotational drag: zero for a mid-chord axis, opposing the trailing part otherwise.
#[test]
fn rotational_drag_closed_form() {
    let c3 = monarch_integral(0, 3);
    let w = WingState {
        side: WingSide::Right,
        root: Vec3::zeros(),
        attitude: Mat3::identity(),
        angular_velocity: Vec3::new(0.0, 50.0, 0.0),
        angular_acceleration: Vec3::zeros(),
    };
    for (x0, factor) in [
        (0.0, -1.0 / 3.0),
        (0.5, 0.0),
        (1.0, 1.0 / 3.0),
        (0.25, (0.25f64.powi(3) - 0.75f64.powi(3)) / 3.0),
    ] {
        let m = model(AeroOptions {
            rotational_drag: true,
            pitch_axis: x0,
            ..AeroOptions::default()
        });
        let load = m.wing_load(&ThoraxState::at_rest(), &w, &Vec3::zeros());
        let expected = 0.5 * RHO * 3.4 * 2500.0 * factor * c3;
        assert!((load.rotational_drag.z - expected).abs() <= 1e-12 * expected.abs().max(1e-12));
        // Pure pitching about the span: no lift/drag (U = 0).
        assert_eq!(load.lift, Vec3::zeros());
    }
}

// The spanwise distribution sums to the resultant.
#[test]
fn spanwise_distribution_sums_to_load() {
    let m = model(all_terms());
    for side in [WingSide::Right, WingSide::Left] {
        let (thorax, w) = trajectory(side, 0.031);
        let load = m.wing_load(&thorax, &w, &Vec3::zeros());
        let d = m.spanwise(&thorax, &w, &Vec3::zeros());
        assert!(d.elements.len() >= m.options().nodes);
        let span: f64 = d.elements.iter().map(|e| e.weight).sum();
        assert!((span - monarch_wing().span()).abs() < 1e-15);
        let f: Vec3 = d.elements.iter().map(|e| e.weight * e.force()).sum();
        let mo: Vec3 = d
            .elements
            .iter()
            .map(|e| sign(side) * e.r * e.weight * Vec3::y().cross(&e.force()))
            .sum();
        assert!(close(&f, &load.force, 1e-14 * load.force.norm()));
        assert!(close(&mo, &load.moment, 1e-14 * load.moment.norm()));
        let parts =
            load.lift + load.drag + load.rotational + load.added_mass + load.rotational_drag;
        assert!(close(&parts, &load.force, 1e-15 * load.force.norm()));
    }
}

#[test]
fn construction_errors_are_typed() {
    let p = monarch_wing();
    assert!(matches!(
        QuasiSteadyModel::new(&p, -1.0, AeroOptions::default()),
        Err(AeroError::InvalidDensity { .. })
    ));
    assert!(matches!(
        QuasiSteadyModel::new(&p, f64::NAN, AeroOptions::default()),
        Err(AeroError::InvalidDensity { .. })
    ));
    let bad = AeroOptions {
        nodes: 100_000,
        ..AeroOptions::default()
    };
    assert!(matches!(
        QuasiSteadyModel::new(&p, RHO, bad),
        Err(AeroError::InvalidNodeCount { field: "nodes", .. })
    ));
    let bad = AeroOptions {
        coefficients: CoefficientModel::BermanWang(BermanWang {
            c_t: f64::INFINITY,
            ..Default::default()
        }),
        ..AeroOptions::default()
    };
    let err = QuasiSteadyModel::new(&p, RHO, bad).unwrap_err();
    assert!(err.to_string().contains("coefficients.c_t"), "{err}");
    let m = model(AeroOptions::default());
    assert_eq!(m.elements().len(), danaus_aero::DEFAULT_NODES);
    assert!((m.elements().area_moment(0) - p.area()).abs() < 1e-12 * p.area());
    let _: WingLoad = WingLoad::zero();
}

// With the span split at the sign changes of U1 and U3 the load is continuous when such a
// station crosses a quadrature node; a fixed rule jumps there (C_L(0) != 0 and the sign
// factor of eq. (23) flip the lift of that node), and converges only algebraically.
#[test]
fn split_span_is_continuous_and_converges_geometrically() {
    let planform = monarch_wing();
    let split = model(AeroOptions::default());
    let fixed = model(AeroOptions {
        split_span: false,
        ..AeroOptions::default()
    });
    let omega = 40.0;
    let r_k = fixed.elements().elements()[9].r;
    let load = |m: &QuasiSteadyModel, r3: f64| {
        // U(r) = (1, 0, omega (r - r3)): e3.U changes sign at r3.
        let thorax = ThoraxState {
            velocity: Vec3::new(1.0, 0.0, -omega * r3),
            acceleration: Vec3::new(0.0, 0.0, 3.0),
            ..ThoraxState::at_rest()
        };
        let w = WingState {
            side: WingSide::Right,
            root: Vec3::zeros(),
            attitude: Mat3::identity(),
            angular_velocity: Vec3::new(omega, 0.0, 0.0),
            angular_acceleration: Vec3::new(200.0, 0.0, 0.0),
        };
        m.wing_load(&thorax, &w, &Vec3::zeros()).force
    };
    let jump = |m: &QuasiSteadyModel, eps: f64| (load(m, r_k + eps) - load(m, r_k - eps)).norm();
    let scale = load(&fixed, r_k).norm();
    let (fixed_1, fixed_2) = (jump(&fixed, 1e-11), jump(&fixed, 1e-13));
    let (split_1, split_2) = (jump(&split, 1e-11), jump(&split, 1e-13));
    eprintln!(
        "change over +-1e-11, +-1e-13 when a sign change crosses a node: fixed {:.2e} {:.2e}, split {:.2e} {:.2e} (relative)",
        fixed_1 / scale,
        fixed_2 / scale,
        split_1 / scale,
        split_2 / scale
    );
    // A jump does not shrink with the interval; a continuous load does, linearly.
    assert!(fixed_1 > 1e-4 * scale && fixed_2 > 0.9 * fixed_1);
    assert!(split_1 < 1e-5 * fixed_1 && split_2 < 0.05 * split_1);
    // Convergence with the station mid-span.
    let r3 = 0.37 * planform.span();
    let reference = load(
        &model(AeroOptions {
            nodes: 128,
            ..AeroOptions::default()
        }),
        r3,
    );
    let err = |split_span: bool, nodes: usize| {
        let m = model(AeroOptions {
            nodes,
            split_span,
            ..AeroOptions::default()
        });
        (load(&m, r3) - reference).norm() / reference.norm()
    };
    assert!(err(true, 16) < 1e-12, "{}", err(true, 16));
    assert!(err(false, 16) > 1e-6, "test cannot fail");
    let errors: Vec<_> = [4usize, 8, 12, 16]
        .iter()
        .map(|&n| (err(true, n), err(false, n)))
        .collect();
    eprintln!("(split, fixed) errors at 4, 8, 12, 16 nodes: {errors:?}");
    for k in 1..errors.len() {
        assert!(
            errors[k].0 < 0.02 * errors[k - 1].0 || errors[k].0 < 1e-13,
            "{errors:?}"
        );
        assert!(errors[k].1 > 0.02 * errors[k - 1].1, "{errors:?}");
    }
}

#[test]
fn checked_wing_load_names_bad_inputs() {
    let m = model(AeroOptions::default());
    let (thorax, w) = trajectory(WingSide::Left, 0.02);
    let ok = m.checked_wing_load(&thorax, &w, &Vec3::zeros()).unwrap();
    assert_eq!(ok, m.wing_load(&thorax, &w, &Vec3::zeros()));
    let bad = ThoraxState {
        velocity: Vec3::new(f64::NAN, 0.0, 0.0),
        ..thorax
    };
    let err = m.checked_wing_load(&bad, &w, &Vec3::zeros()).unwrap_err();
    assert_eq!(
        err,
        AeroError::InvalidState {
            field: "thorax.velocity",
            reason: "not finite"
        }
    );
    let skewed = WingState {
        attitude: w.attitude * 1.01,
        ..w
    };
    let err = m
        .checked_wing_load(&thorax, &skewed, &Vec3::zeros())
        .unwrap_err();
    assert!(err.to_string().contains("wing.attitude"), "{err}");
    let err = m
        .checked_wing_load(&thorax, &w, &Vec3::new(0.0, f64::INFINITY, 0.0))
        .unwrap_err();
    assert!(err.to_string().contains("wind"));
}
