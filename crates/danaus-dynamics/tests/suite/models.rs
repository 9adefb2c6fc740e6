//! The three models: conservation laws of the free system, energy balance with joint
//! torques, free fall, symmetry, the loads of a wingbeat, and bad input (the consistency
//! between (57), (62) and (63) is in `models_consistency`).

use super::common;

use danaus_dynamics::integrate::{IntegrationError, IntegratorOptions, Method, State};
use danaus_dynamics::simulate::linspace;
use danaus_dynamics::{
    Configuration, DynamicsError, DynamicsOptions, FullModel, JointMotion, Model, Multibody,
    PrescribedThoraxModel, PrescribedWingsModel, RecordedAttitude, Velocity, ZeroTorques, simulate,
};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, so3};
use danaus_morphology::Insect;

pub(super) fn monarch(options: DynamicsOptions) -> Multibody {
    Multibody::new(&Insect::monarch(), options).unwrap()
}

use danaus_test_support::rel;

/// The (62) start of the paper: the thorax law's attitude and rate at t = 0, x_dot(0) =
/// [1.0, 0, -0.3] m/s.
pub(super) fn thorax_start(k: &FlightKinematics) -> State<1, 9> {
    let th = k.thorax(0.0);
    PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    )
}

/// A moderately fast random state of the whole vehicle.
fn random_state(seed: u64) -> (Configuration, Velocity) {
    let mut rng = common::rng(seed);
    let g = common::random_configuration(&mut rng);
    let xi = Velocity {
        x_dot: common::random_vec(&mut rng, 0.5),
        omega: common::random_vec(&mut rng, 3.0),
        omega_links: [
            common::random_vec(&mut rng, 8.0),
            common::random_vec(&mut rng, 8.0),
            common::random_vec(&mut rng, 3.0),
        ],
    };
    (g, xi)
}

#[test]
fn free_system_conserves_energy_and_momenta_over_100_wingbeats() {
    let body = monarch(DynamicsOptions::vacuum());
    let model = FullModel::new(body, ZeroTorques);
    let period = FlightKinematics::monarch_paper().period();
    let (g, xi) = random_state(11);
    let y0 = FullModel::<ZeroTorques>::state(&g, &xi);
    let times = linspace(0.0, 100.0 * period, 10);
    let opts = IntegratorOptions::adaptive(1e-12, 1e-15);
    let traj = simulate(&model, 0.0, &y0, &times, &opts).unwrap();
    let first = traj.samples[0].outputs;
    assert!(first.kinetic_energy > 0.0);
    for s in &traj.samples {
        let o = &s.outputs;
        assert!(
            rel(o.kinetic_energy, first.kinetic_energy) < 1e-8,
            "t = {}: T drifted by {:e}",
            s.t,
            rel(o.kinetic_energy, first.kinetic_energy)
        );
        assert!(
            (o.linear_momentum - first.linear_momentum).norm()
                < 1e-8 * first.linear_momentum.norm()
        );
        assert!(
            (o.angular_momentum - first.angular_momentum).norm()
                < 1e-8 * first.angular_momentum.norm()
        );
    }
    // The wings really moved relative to the thorax (the test is not of a rigid body).
    let last = traj.samples.last().unwrap();
    let turn = so3::log(&(g.q[0].transpose() * last.configuration.q[0])).norm();
    assert!(turn > 0.1, "wing turned by {turn} only");
    assert!(traj.states.last().unwrap().orthogonality_error() < 1e-12);
}

#[test]
fn gravity_alone_conserves_energy_and_horizontal_momenta() {
    let mut o = DynamicsOptions::vacuum();
    o.gravity = true;
    let model = FullModel::new(monarch(o), ZeroTorques);
    let (g, xi) = random_state(12);
    let y0 = FullModel::<ZeroTorques>::state(&g, &xi);
    let times = linspace(0.0, 1.0, 10);
    let traj = simulate(
        &model,
        0.0,
        &y0,
        &times,
        &IntegratorOptions::adaptive(1e-12, 1e-15),
    )
    .unwrap();
    let f = traj.samples[0].outputs;
    let m = Insect::monarch().mass_model().total_mass();
    for s in &traj.samples {
        let o = &s.outputs;
        // Energy relative to the kinetic scale: U alone changes by m g dz.
        assert!(
            (o.total_energy() - f.total_energy()).abs()
                < 1e-8 * f.kinetic_energy.max(o.kinetic_energy),
            "t = {}: E drift {:e}",
            s.t,
            o.total_energy() - f.total_energy()
        );
        // P_z grows at m g; P_x, P_y and the vertical angular momentum stay.
        let dp = o.linear_momentum - f.linear_momentum;
        assert!((dp.x.abs() + dp.y.abs()) < 1e-9 * f.linear_momentum.norm());
        assert!(rel(dp.z, m * 9.81 * s.t.max(1e-30)) < 1e-8 || s.t == 0.0);
        assert!(
            (o.angular_momentum.z - f.angular_momentum.z).abs() < 1e-8 * f.angular_momentum.norm()
        );
    }
}

/// Smooth joint torques (F_B), a function of time only.
fn wiggle(t: f64, _g: &Configuration, _xi: &Velocity) -> [Vec3; 3] {
    let s = (40.0 * t).sin();
    let c = (25.0 * t).cos();
    [
        Vec3::new(2e-7 * s, -1e-7 * c, 3e-7 * s * c),
        Vec3::new(-1e-7 * c, 2e-7 * s, 1e-7),
        Vec3::new(0.0, 5e-8 * s, 0.0),
    ]
}

#[test]
fn joint_torques_are_internal_and_their_power_is_the_energy_rate() {
    // Internal torques cannot change the total linear or angular momentum (this is what
    // fixes the Omega-block of eq. 53), and the energy changes by the joint work
    // int sum_i tau_i . Q_i Omega_i dt.
    let model = FullModel::new(monarch(DynamicsOptions::vacuum()), wiggle);
    let (g, xi) = random_state(13);
    let y0 = FullModel::<fn(f64, &Configuration, &Velocity) -> [Vec3; 3]>::state(&g, &xi);
    let n = 2000;
    let t1 = 0.3;
    let times = linspace(0.0, t1, n);
    let traj = simulate(
        &model,
        0.0,
        &y0,
        &times,
        &IntegratorOptions::adaptive(1e-11, 1e-15),
    )
    .unwrap();
    let f = traj.samples[0].outputs;
    let mut work = 0.0;
    let h = t1 / n as f64;
    for (k, s) in traj.samples.iter().enumerate() {
        let o = &s.outputs;
        assert!((o.linear_momentum - f.linear_momentum).norm() < 1e-9 * f.linear_momentum.norm());
        assert!(
            (o.angular_momentum - f.angular_momentum).norm() < 1e-9 * f.angular_momentum.norm()
        );
        // Simpson's rule.
        let wgt = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        work += wgt * o.total_joint_power() * h / 3.0;
        // The recovered torques (61) are the applied ones.
        let tau = wiggle(s.t, &s.configuration, &s.velocity);
        for (got, applied) in o.joint_torques.iter().zip(tau.iter()) {
            assert!((got - applied).norm() < 1e-9 * 3e-7);
        }
    }
    let de = traj.samples[n].outputs.total_energy() - f.total_energy();
    assert!(
        work.abs() > 1e-3 * f.kinetic_energy,
        "the torques did work {work:e}"
    );
    assert!(
        (de - work).abs() < 1e-6 * work.abs(),
        "dE = {de:e}, work = {work:e}"
    );
}

/// Joints frozen at the kinematics' attitudes at t = 0.
struct Frozen([AttitudeMotion; 3]);
impl JointMotion for Frozen {
    fn joint_motion(&self, _t: f64) -> [AttitudeMotion; 3] {
        self.0
    }
}
fn frozen() -> Frozen {
    let k = FlightKinematics::monarch_paper();
    Frozen(k.joint_motion(0.0).map(|a| AttitudeMotion {
        attitude: a.attitude,
        angular_velocity: Vec3::zeros(),
        angular_acceleration: Vec3::zeros(),
    }))
}

#[test]
fn without_air_and_with_fixed_wings_the_thorax_falls_at_g() {
    let body = monarch(DynamicsOptions {
        aerodynamics: false,
        ..DynamicsOptions::default()
    });
    let r0 = so3::exp(&Vec3::new(0.1, 0.3, -0.2));
    let x_dot0 = Vec3::new(1.0, 0.0, -0.3);
    let times = [0.1, 0.2, 0.5];
    let opts = IntegratorOptions::adaptive(1e-10, 1e-13);
    let thorax = PrescribedWingsModel::new(body.clone(), frozen());
    let y0 = PrescribedWingsModel::<Frozen>::state(&Vec3::zeros(), &r0, &x_dot0, &Vec3::zeros());
    let traj = simulate(&thorax, 0.0, &y0, &times, &opts).unwrap();
    for s in &traj.samples {
        let expect = x_dot0 * s.t + Vec3::new(0.0, 0.0, 0.5 * 9.81 * s.t * s.t);
        assert!(
            (s.configuration.x - expect).norm() < 1e-10,
            "x = {}",
            s.configuration.x
        );
        assert!((s.acceleration.fixed_rows::<3>(0) - Vec3::new(0.0, 0.0, 9.81)).norm() < 1e-12);
        assert!(s.velocity.omega.norm() < 1e-12);
        assert!((s.configuration.r - r0).norm() < 1e-12);
        // Holding the wings against nothing takes no torque.
        assert!(s.outputs.joint_torques.iter().all(|t| t.norm() < 1e-18));
    }
    // The free full model with the wings at rest does the same: no relative motion.
    let k0 = frozen().0;
    let g0 = Configuration {
        x: Vec3::zeros(),
        r: r0,
        q: k0.map(|a| a.attitude),
    };
    let xi0 = Velocity {
        x_dot: x_dot0,
        ..Velocity::default()
    };
    let full = FullModel::new(body.clone(), ZeroTorques);
    let traj = simulate(
        &full,
        0.0,
        &FullModel::<ZeroTorques>::state(&g0, &xi0),
        &times,
        &opts,
    )
    .unwrap();
    for s in &traj.samples {
        let expect = x_dot0 * s.t + Vec3::new(0.0, 0.0, 0.5 * 9.81 * s.t * s.t);
        assert!((s.configuration.x - expect).norm() < 1e-10);
        assert!(s.velocity.omega_links.iter().all(|w| w.norm() < 1e-12));
    }
    // And the position model (63).
    let attitude = danaus_dynamics::RecordedAttitude::new(
        vec![0.0, 1.0],
        vec![
            AttitudeMotion {
                attitude: r0,
                angular_velocity: Vec3::zeros(),
                angular_acceleration: Vec3::zeros()
            };
            2
        ],
    )
    .unwrap();
    let pos = PrescribedThoraxModel::new(body, frozen(), attitude);
    let y0 = PrescribedThoraxModel::<Frozen, RecordedAttitude>::state(&Vec3::zeros(), &x_dot0);
    let traj = simulate(&pos, 0.0, &y0, &times, &opts).unwrap();
    for s in &traj.samples {
        let expect = x_dot0 * s.t + Vec3::new(0.0, 0.0, 0.5 * 9.81 * s.t * s.t);
        assert!((s.configuration.x - expect).norm() < 1e-10);
    }
}

#[test]
fn symmetric_flight_stays_in_the_symmetry_plane() {
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let reduced = PrescribedWingsModel::new(body, k.clone());
    let tr = simulate(
        &reduced,
        0.0,
        &thorax_start(&k),
        &linspace(0.0, 2.0 * k.period(), 10),
        &IntegratorOptions::adaptive(1e-9, 1e-12),
    )
    .unwrap();
    for s in &tr.samples {
        assert!(s.configuration.x.y.abs() < 1e-9);
        assert!(s.velocity.omega.x.abs() < 1e-7 && s.velocity.omega.z.abs() < 1e-7);
        let t = &s.outputs.joint_torques;
        // Mirror torques: tau_L = -S tau_R S-ish: x and z flip, y stays (pseudo-vector).
        assert!((t[0].x + t[1].x).abs() < 1e-9 * t[0].norm());
        assert!((t[0].y - t[1].y).abs() < 1e-9 * t[0].norm());
        assert!((t[0].z + t[1].z).abs() < 1e-9 * t[0].norm());
    }
}

#[test]
fn nan_state_stops_with_an_error_naming_time_and_cause() {
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let model = PrescribedWingsModel::new(body.clone(), k.clone());
    let mut y0 = thorax_start(&k);
    y0.vector[3] = f64::NAN;
    let err = simulate(&model, 0.0, &y0, &[0.1], &IntegratorOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("t = 0") && msg.to_lowercase().contains("non-finite"),
        "{msg}"
    );

    // Direct evaluation names the quantity.
    let e = model.evaluate(0.25, &y0).unwrap_err();
    assert!(
        matches!(e, DynamicsError::NonFinite { t, .. } if t == 0.25),
        "{e}"
    );
    assert!(e.to_string().contains("velocity"), "{e}");

    // A non-rotation attitude.
    let mut y1 = thorax_start(&k);
    y1.rotations[0] = Mat3::identity() * 1.1;
    let e = model.evaluate(0.5, &y1).unwrap_err();
    assert!(matches!(e, DynamicsError::NotARotation { .. }), "{e}");
    assert!(e.to_string().contains("t = 0.5"), "{e}");
}

#[test]
fn singular_mass_matrix_stops_the_integration() {
    let mut mass = Insect::monarch().mass_model();
    mass.thorax_mass = 0.0;
    mass.right_wing.mass = 0.0;
    mass.left_wing.mass = 0.0;
    mass.abdomen.mass = 0.0;
    let body = Multibody::from_parts(mass, None, DynamicsOptions::vacuum()).unwrap();
    let model = FullModel::new(body, ZeroTorques);
    let y0 = FullModel::<ZeroTorques>::state(&Configuration::default(), &Velocity::default());
    let err = simulate(
        &model,
        0.0,
        &y0,
        &[0.1],
        &IntegratorOptions::fixed(Method::Rkmk4, 0.01),
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("singular") && msg.contains("J_g") && msg.contains("t = 0"),
        "{msg}"
    );
    assert!(matches!(
        err,
        DynamicsError::Integration(IntegrationError::Rhs { .. })
    ));
}

#[test]
fn options_round_trip_and_reject_unknown_fields() {
    let o = DynamicsOptions {
        wind: [0.5, -0.25, 0.0],
        fixed_point_iterations: 5,
        acceleration_coupling: danaus_dynamics::options::AccelerationCoupling::FixedPoint,
        ..DynamicsOptions::default()
    };
    let text = toml::to_string(&o).unwrap();
    let back: DynamicsOptions = toml::from_str(&text).unwrap();
    assert_eq!(o, back);
    assert!(toml::from_str::<DynamicsOptions>("gravty = true").is_err());
    let mut bad = DynamicsOptions::default();
    bad.wind[1] = f64::INFINITY;
    let e = Multibody::new(&Insect::monarch(), bad).unwrap_err();
    assert!(e.to_string().contains("wind[1]"), "{e}");
}

#[test]
fn downstrokes_lift_and_upstrokes_push_forward_as_the_paper_reports() {
    // Section V.C: "the downstrokes generate the lift upward, and the upstrokes generate
    // thrust forward, while yielding a climbing trajectory". Model (63) from the paper's
    // initial condition, five wingbeats.
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let body = monarch(DynamicsOptions::default());
    let model = PrescribedThoraxModel::new(body, k.clone(), k.clone());
    let y0 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
        &Vec3::zeros(),
        &Vec3::new(1.0, 0.0, -0.3),
    );
    let n = 1000;
    let traj = simulate(
        &model,
        0.0,
        &y0,
        &linspace(0.0, 5.0 * period, n),
        &IntegratorOptions::adaptive(1e-8, 1e-11),
    )
    .unwrap();
    let (mut down, mut up) = (Vec3::zeros(), Vec3::zeros());
    for s in &traj.samples {
        let f = s.outputs.wing_force_inertial[0] + s.outputs.wing_force_inertial[1];
        let phi_rate = k.wing_angles(danaus_lie::WingSide::Right, s.t)[1].phi;
        if phi_rate > 0.0 {
            down += f;
        } else {
            up += f;
        }
    }
    assert!(
        down.z < 0.0 && down.z.abs() > down.x.abs(),
        "downstroke force {down}"
    );
    assert!(up.x > 0.0, "upstroke force {up}");
    let last = traj.samples.last().unwrap();
    assert!(
        last.configuration.x.x > 0.0 && last.configuration.x.z < 0.0,
        "climbs forward"
    );
}

#[test]
fn flapping_in_vacuum_the_mass_centre_falls_at_g_and_spin_about_it_is_conserved() {
    // Model (62) with the paper's flapping and abdomen motion, no air: the joint torques are
    // internal, so the whole vehicle's mass centre falls freely and its angular momentum
    // about the mass centre is constant, however the wings drag the thorax around.
    let body = monarch(DynamicsOptions {
        aerodynamics: false,
        ..DynamicsOptions::default()
    });
    let mass = *body.mass_model();
    let k = FlightKinematics::monarch_paper();
    let model = PrescribedWingsModel::new(body, k.clone());
    let traj = simulate(
        &model,
        0.0,
        &thorax_start(&k),
        &linspace(0.0, 3.0 * k.period(), 30),
        &IntegratorOptions::adaptive(1e-11, 1e-14),
    )
    .unwrap();
    let m = mass.total_mass();
    let s0 = &traj.samples[0];
    let c0 = danaus_dynamics::inertia::centre_of_mass(&mass, &s0.configuration);
    let v0 = s0.outputs.linear_momentum / m;
    let spin = |s: &danaus_dynamics::Sample| {
        let c = danaus_dynamics::inertia::centre_of_mass(&mass, &s.configuration);
        s.outputs.angular_momentum - c.cross(&s.outputs.linear_momentum)
    };
    let h0 = spin(s0);
    let mut thorax_turned: f64 = 0.0;
    for s in &traj.samples {
        let c = danaus_dynamics::inertia::centre_of_mass(&mass, &s.configuration);
        let expect = c0 + v0 * s.t + Vec3::new(0.0, 0.0, 0.5 * 9.81 * s.t * s.t);
        assert!(
            (c - expect).norm() < 1e-9,
            "t = {}: mass centre off by {:e}",
            s.t,
            (c - expect).norm()
        );
        assert!(
            (spin(s) - h0).norm() < 1e-9 * h0.norm().max(1e-12),
            "t = {}",
            s.t
        );
        thorax_turned = thorax_turned
            .max(so3::log(&(s0.configuration.r.transpose() * s.configuration.r)).norm());
    }
    assert!(
        thorax_turned > 0.05,
        "the thorax should be rocked by the wings: {thorax_turned}"
    );
}
