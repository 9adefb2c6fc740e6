//! The momentum induced flow: closed forms (hover, axial climb, edgewise flight), Glauert's
//! high-advance-ratio limit and its rate, continuity, the energy flux, the dynamic inflow's
//! relaxation and time constant, the tandem wake's limits, and the typed errors.

use danaus_aero::induced::{
    ActuatorDisc, DynamicInflow, InducedFlowOptions, InflowSolution, circle_overlap_fraction,
    induced_power, momentum_inflow, tandem_geometry, tandem_wake, wake_development,
};
use danaus_aero::{AeroError, Vec3};
use danaus_test_support::Rng;

const RHO: f64 = 1.225;

fn disc() -> ActuatorDisc {
    // A Monarch-sized pair: wings of 61 mm sweeping 120 deg.
    ActuatorDisc::swept(0.061, 120f64.to_radians(), Vec3::new(0.3, 0.0, -1.0)).unwrap()
}

fn solve(force: &Vec3, air: &Vec3) -> InflowSolution {
    momentum_inflow(&disc(), force, air, RHO, &InducedFlowOptions::default()).unwrap()
}

/// The residual of the momentum balance recomputed from the solution alone.
fn balance_residual(force: &Vec3, air: &Vec3, v: &Vec3) -> f64 {
    let t = force.norm();
    (2.0 * RHO * disc().area * (air + v).norm() * v.norm() - t).abs() / t
}

fn unit(rng: &mut Rng) -> Vec3 {
    rng.vec3(1.0).normalize()
}

#[test]
fn hover_is_the_closed_form_opposite_to_the_force() {
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let force = unit(&mut rng) * 10f64.powf(rng.uniform(-5.0, -1.0));
        let s = solve(&force, &Vec3::zeros());
        let v_h = (force.norm() / (2.0 * RHO * disc().area)).sqrt();
        assert!(
            (s.magnitude() - v_h).abs() <= 1e-12 * v_h,
            "{} vs {v_h}",
            s.magnitude()
        );
        // Opposite to the force.
        assert!((s.velocity / v_h + force.normalize()).norm() < 1e-12);
        assert!(balance_residual(&force, &Vec3::zeros(), &s.velocity) <= 1e-12);
        assert!(s.residual <= 1e-12 && s.iterations <= 5, "{s:?}");
        assert_eq!(disc().hover_velocity(force.norm(), RHO), v_h);
    }
}

#[test]
fn axial_climb_and_edgewise_flight_match_their_closed_forms() {
    let force = Vec3::new(0.0, 0.0, -2e-3);
    let v_h = disc().hover_velocity(2e-3, RHO);
    for k in 0..=20 {
        let speed = 0.25 * k as f64 * v_h;
        // Climb along the force: the air comes from above, V = -V_c f.
        let climb = solve(&force, &Vec3::new(0.0, 0.0, speed));
        let exact = -0.5 * speed + (0.25 * speed * speed + v_h * v_h).sqrt();
        assert!(
            (climb.magnitude() - exact).abs() <= 1e-11 * v_h,
            "climb {k}"
        );
        // Edgewise: v^4 + V^2 v^2 = v_h^4.
        let edge = solve(&force, &Vec3::new(-speed, 0.0, 0.0));
        let v2 = 0.5 * (-speed * speed + (speed.powi(4) + 4.0 * v_h.powi(4)).sqrt());
        assert!(
            (edge.magnitude() - v2.sqrt()).abs() <= 1e-11 * v_h,
            "edgewise {k}"
        );
        for (s, air) in [
            (climb, Vec3::new(0.0, 0.0, speed)),
            (edge, Vec3::new(-speed, 0.0, 0.0)),
        ] {
            assert!(balance_residual(&force, &air, &s.velocity) <= 1e-11);
            assert!(s.iterations <= 10, "{s:?}");
        }
    }
}

#[test]
fn glauert_high_advance_ratio_limit_and_its_rate() {
    // Edgewise flight at V >> v_h: v -> T / (2 rho A V), with the relative deviation
    // 1 - v / (v_h^2 / V) = (v_h / V)^4 / 2 + O((v_h / V)^8) (from v^4 + V^2 v^2 = v_h^4),
    // so it falls by 2^4 each time V doubles.
    let force = Vec3::new(0.0, 0.0, -2e-3);
    let v_h = disc().hover_velocity(2e-3, RHO);
    let deviation = |ratio: f64| {
        let speed = ratio * v_h;
        let s = solve(&force, &Vec3::new(-speed, 0.0, 0.0));
        1.0 - s.magnitude() / (2e-3 / (2.0 * RHO * disc().area * speed))
    };
    let mut last = deviation(4.0);
    for k in 3..8 {
        let d = deviation(2f64.powi(k));
        // x = v V / v_h^2 solves x = (1 + eps x^2)^(-1/2), eps = (v_h / V)^4, so
        // 1 - x = eps / 2 - 7 eps^2 / 8 + O(eps^3); the solver's 1e-12 adds its own.
        let eps = 2f64.powi(-4 * k);
        assert!((d - 0.5 * eps).abs() <= eps * eps + 1e-11, "{k}: {d}");
        assert!((last / d - 16.0).abs() < 0.5, "{k}: slope {}", last / d);
        last = d;
    }
}

#[test]
fn hover_to_forward_flight_is_continuous() {
    // For a free stream without a component along the force (forward flight, climb),
    // |dv/dV| <= v / (g + v (v - a) / g) <= 1 (g = |V + v_i| >= v when a <= 0), so each
    // step of the sweep moves v by at most the step of V.
    let mut rng = Rng::new(11);
    let force = Vec3::new(0.2e-3, 0.0, -2e-3);
    let f = force.normalize();
    for _ in 0..5 {
        let mut dir = unit(&mut rng);
        if dir.dot(&f) > 0.0 {
            dir -= 2.0 * dir.dot(&f) * f;
        }
        let v_h = disc().hover_velocity(force.norm(), RHO);
        let step = 0.01 * v_h;
        let mut last = solve(&force, &Vec3::zeros()).magnitude();
        assert!((last - v_h).abs() < 1e-12 * v_h);
        for k in 1..=500 {
            let v = solve(&force, &(dir * (k as f64 * step))).magnitude();
            assert!((v - last).abs() <= step * (1.0 + 1e-9), "step {k}");
            assert!(
                v <= last * (1.0 + 1e-12),
                "v_i grows with the speed at step {k}"
            );
            last = v;
        }
    }
}

#[test]
fn vacuum_and_zero_force_give_no_induced_flow() {
    let o = InducedFlowOptions::default();
    let air = Vec3::new(-1.0, 0.0, 0.3);
    let z = momentum_inflow(&disc(), &Vec3::new(0.0, 0.0, -1e-3), &air, 0.0, &o).unwrap();
    assert_eq!(z, InflowSolution::ZERO);
    let z = momentum_inflow(&disc(), &Vec3::zeros(), &air, RHO, &o).unwrap();
    assert_eq!(z, InflowSolution::ZERO);
    assert_eq!(induced_power(1.2, 0.0, &z.velocity), 0.0);
}

#[test]
fn induced_power_is_the_wake_energy_flux_beyond_the_free_stream_work() {
    // Far wake 2 v_i, mass flow rho A |V + v_i|: the kinetic-energy flux it adds is
    // 1/2 m_dot (|V + 2 v_i|^2 - |V|^2) = T |v_i| + T (V . v_i / |v_i|), the ideal induced
    // power plus the work on the free stream (climb power).
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let force = unit(&mut rng) * 1e-3;
        let air = rng.vec3(2.0);
        let s = solve(&force, &air);
        let w = s.velocity;
        let m_dot = RHO * disc().area * (air + w).norm();
        let flux = 0.5 * m_dot * ((air + 2.0 * w).norm_squared() - air.norm_squared());
        let work = force.norm() * air.dot(&w.normalize());
        let ideal = induced_power(1.0, force.norm(), &w);
        assert!(
            (flux - work - ideal).abs() <= 1e-10 * ideal,
            "{flux} {work} {ideal}"
        );
        assert!((induced_power(1.2, force.norm(), &w) - 1.2 * ideal).abs() <= 1e-15 * ideal);
    }
}

/// The dynamic inflow at fixed force and free stream ([`DynamicInflow::advance`], RK4).
fn relax(model: &DynamicInflow, w0: Vec3, force: &Vec3, air: &Vec3, t: f64, n: usize) -> Vec3 {
    model.advance(&w0, force, air, RHO, t, n)
}

#[test]
fn dynamic_inflow_relaxes_to_the_momentum_solution_with_its_time_constant() {
    let model = DynamicInflow::new(disc());
    let force = Vec3::new(0.3e-3, 0.0, -2e-3);
    for air in [
        Vec3::zeros(),
        Vec3::new(-1.0, 0.0, 0.2),
        Vec3::new(-0.5, 0.2, 0.5),
    ] {
        let target = solve(&force, &air);
        let v = target.magnitude();
        // The fixed point: the rate vanishes at the momentum solution.
        let r = model.rate(&target.velocity, &force, &air, RHO);
        assert!(r.norm() * model.time_constant(v, &force, &air, RHO) <= 1e-11 * v);
        let tau = model.time_constant(v, &force, &air, RHO);
        // From rest: after 30 tau the linear decay leaves e^-30 ~ 1e-13 of the start.
        let w = relax(&model, Vec3::zeros(), &force, &air, 30.0 * tau, 3000);
        assert!((w - target.velocity).norm() <= 1e-10 * v, "{air}");
        // A small perturbation along v_i (an eigenvector of the linearised equation)
        // decays by e^-1 in one tau, up to its own size (the nonlinearity) and RK4's error.
        let eps = 1e-7;
        let w = relax(
            &model,
            target.velocity * (1.0 + eps),
            &force,
            &air,
            tau,
            400,
        );
        let ratio = (w - target.velocity).norm() / (eps * v);
        assert!((ratio - (-1f64).exp()).abs() < 1e-5, "{air}: {ratio}");
    }
    // Hover, circular disc: tau = 2 R / (3 pi v_h).
    let circle = DynamicInflow::new(ActuatorDisc::new(0.01, Vec3::z()).unwrap());
    let v_h = circle.disc.hover_velocity(2e-3, RHO);
    let r = (0.01 / std::f64::consts::PI).sqrt();
    let tau = circle.time_constant(v_h, &Vec3::new(0.0, 0.0, -2e-3), &Vec3::zeros(), RHO);
    assert!((tau - 2.0 * r / (3.0 * std::f64::consts::PI * v_h)).abs() <= 1e-14 * tau);
    let m_a = 8.0 / 3.0 * RHO * r.powi(3);
    assert!((circle.apparent_mass(RHO) - m_a).abs() <= 1e-15 * m_a);
}

#[test]
fn the_tandem_wake_develops_from_the_disc_to_the_far_wake() {
    let r = 0.03;
    assert_eq!(wake_development(0.0, r), 1.0);
    assert!((wake_development(1e4 * r, r) - 2.0).abs() < 1e-8);
    assert!(wake_development(-1e4 * r, r) < 1e-8);
    let mut last = 0.0;
    for k in -100..=100 {
        let w = wake_development(0.05 * k as f64 * r, r);
        assert!(w > last);
        last = w;
    }
    let fore = InflowSolution {
        velocity: Vec3::new(0.1, 0.0, 0.8),
        ..InflowSolution::ZERO
    };
    let d = ActuatorDisc::new(std::f64::consts::PI * r * r, Vec3::z()).unwrap();
    let far = tandem_wake(&fore, 0.4, 1e4 * r, &d).unwrap();
    assert!((far - 0.8 * fore.velocity).norm() < 1e-8);
    assert_eq!(tandem_wake(&fore, 0.0, 0.0, &d).unwrap(), Vec3::zeros());
    for bad in [-0.1, 1.5, f64::NAN] {
        assert!(matches!(
            tandem_wake(&fore, bad, 0.0, &d),
            Err(AeroError::InvalidDisc {
                field: "overlap",
                ..
            })
        ));
    }
    // Geometry: the hind disc 10 mm behind the fore one across the wake, 5 mm downstream.
    let (overlap, separation) = tandem_geometry(
        &d,
        &Vec3::zeros(),
        &d,
        &Vec3::new(-0.01, 0.0, 0.005),
        &Vec3::z(),
    )
    .unwrap();
    assert!((separation - 0.005).abs() < 1e-15);
    assert!((overlap - circle_overlap_fraction(0.01, r, r)).abs() < 1e-15);
}

#[test]
fn circle_overlap_is_the_lens_area() {
    let r: f64 = 1.0;
    // Equal circles: lens 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2).
    for k in 0..=20 {
        let d = 0.1 * k as f64;
        let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
        let f = circle_overlap_fraction(d, r, r);
        assert!((f - lens / std::f64::consts::PI).abs() < 1e-12, "{d}");
    }
    assert_eq!(circle_overlap_fraction(3.0, 1.0, 1.0), 0.0);
    assert_eq!(circle_overlap_fraction(0.1, 2.0, 1.0), 1.0);
    assert!((circle_overlap_fraction(0.1, 1.0, 2.0) - 0.25).abs() < 1e-15);
    // Unequal circles against a midpoint grid count of the hind circle (n^2 cells of side
    // h; the boundary cells, about 2 pi r_b / h of them, bound the error by
    // 2 pi r_b h / (pi r_b^2) = 2 h / r_b).
    let (a, b, d) = (1.0, 0.6, 1.1);
    let n = 800;
    let h = 2.0 * b / n as f64;
    let mut inside = 0usize;
    let mut total = 0usize;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (-b + (i as f64 + 0.5) * h, -b + (j as f64 + 0.5) * h);
            if x * x + y * y <= b * b {
                total += 1;
                if (x + d) * (x + d) + y * y <= a * a {
                    inside += 1;
                }
            }
        }
    }
    let grid = inside as f64 / total as f64;
    assert!((circle_overlap_fraction(d, a, b) - grid).abs() < 2.0 * h / b);
}

#[test]
fn bad_discs_inputs_and_non_convergence_are_typed_errors() {
    let n = Vec3::z();
    for (area, field) in [
        (0.0, "disc.area"),
        (-1.0, "disc.area"),
        (f64::NAN, "disc.area"),
    ] {
        assert!(
            matches!(ActuatorDisc::new(area, n), Err(AeroError::InvalidDisc { field: f, .. }) if f == field)
        );
    }
    assert!(matches!(
        ActuatorDisc::new(1.0, Vec3::zeros()),
        Err(AeroError::InvalidDisc {
            field: "disc.normal",
            ..
        })
    ));
    assert!(matches!(
        ActuatorDisc::swept(0.05, 4.0, n),
        Err(AeroError::InvalidDisc {
            field: "disc.stroke_amplitude",
            ..
        })
    ));
    assert!(matches!(
        ActuatorDisc::swept(0.0, 1.0, n),
        Err(AeroError::InvalidDisc {
            field: "disc.span",
            ..
        })
    ));
    let o = InducedFlowOptions::default();
    let f = Vec3::new(0.0, 0.0, -1e-3);
    assert!(matches!(
        momentum_inflow(&disc(), &f, &Vec3::zeros(), -1.0, &o),
        Err(AeroError::InvalidDensity { .. })
    ));
    assert!(matches!(
        momentum_inflow(
            &disc(),
            &Vec3::new(f64::NAN, 0.0, 0.0),
            &Vec3::zeros(),
            RHO,
            &o
        ),
        Err(AeroError::InvalidDisc { field: "force", .. })
    ));
    // One Newton step from the Glauert start cannot reach 1e-12 in oblique flow.
    let one = InducedFlowOptions {
        max_iterations: 1,
        ..o
    };
    let e = momentum_inflow(&disc(), &f, &Vec3::new(-0.5, 0.0, 0.4), RHO, &one).unwrap_err();
    assert!(
        matches!(e, AeroError::InflowNotConverged { iterations: 1, .. }),
        "{e}"
    );
    assert!(!e.to_string().contains('\n'));
    let bad = InducedFlowOptions {
        tolerance: 0.0,
        ..o
    };
    assert!(matches!(
        bad.validate(),
        Err(AeroError::InvalidOption {
            field: "induced.tolerance",
            ..
        })
    ));
}
