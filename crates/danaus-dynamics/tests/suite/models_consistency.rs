//! Consistency of the three models: the full model (57) driven by the torques (61) of a
//! (62) solution (closed and open loop) reproduces it, (63) fed the attitude of a (62)
//! solution gives its position, the energy balance with air along (62), and the
//! recorded-attitude input (its interpolation order, a recording too short).

use super::models::{monarch, thorax_start};

use danaus_dynamics::integrate::{IntegrationError, IntegratorOptions};
use danaus_dynamics::simulate::linspace;
use danaus_dynamics::{
    ComputedTorque, Configuration, DynamicsError, DynamicsOptions, FullModel, JointMotion,
    PrescribedThoraxModel, PrescribedWingsModel, RecordedAttitude, Velocity, ZeroTorques, simulate,
};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Vec3, so3};

#[test]
fn full_model_driven_by_the_torques_of_61_reproduces_the_62_solution() {
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let times = linspace(0.0, period, 8);
    // Both runs integrate the same motion through different equations and step sequences,
    // and the (62) pitch dynamics is unstable, so their difference is integration error
    // amplified along the orbit: at rtol 1e-10 it reached 3.7e-9 in R (a thin margin under
    // 1e-8); at rtol 1e-12 it is at most 3.5e-11 in R, 2.5e-12 in x, 1.4e-12 in Q_i,
    // 5.5e-11 in Omega_i and 5e-11 relative in the torques. Bounds are 30x or more above.
    let opts = IntegratorOptions::adaptive(1e-12, 1e-15);
    let reduced = PrescribedWingsModel::new(body.clone(), k.clone());
    let y0 = thorax_start(&k);
    let tr = simulate(&reduced, 0.0, &y0, &times, &opts).unwrap();

    let full = FullModel::new(body.clone(), ComputedTorque::new(body.clone(), k.clone()));
    let s0 = &tr.samples[0];
    let yf = FullModel::<ZeroTorques>::state(&s0.configuration, &s0.velocity);
    let tf = simulate(&full, 0.0, &yf, &times, &opts).unwrap();
    for (a, b) in tr.samples.iter().zip(tf.samples.iter()) {
        let ga = &a.configuration;
        let gb = &b.configuration;
        assert!(
            (ga.x - gb.x).norm() < 1e-10,
            "t = {}: x {} vs {}",
            a.t,
            ga.x,
            gb.x
        );
        assert!(so3::log(&(ga.r.transpose() * gb.r)).norm() < 1e-9);
        for i in 0..3 {
            assert!(
                so3::log(&(ga.q[i].transpose() * gb.q[i])).norm() < 1e-10,
                "joint {i}"
            );
            assert!((a.velocity.omega_links[i] - b.velocity.omega_links[i]).norm() < 2e-9);
            assert!(
                (a.outputs.joint_torques[i] - b.outputs.joint_torques[i]).norm()
                    < 2e-9 * a.outputs.joint_torques[i].norm().max(1e-9)
            );
        }
    }
    // The flight moved and turned: the comparison is not of a trivial trajectory.
    let last = tr.samples.last().unwrap();
    assert!(last.configuration.x.norm() > 0.01);
}

#[test]
fn position_model_fed_the_attitude_of_a_62_solution_gives_the_same_x() {
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let n = 2000;
    let times = linspace(0.0, 2.0 * period, n);
    let opts = IntegratorOptions::adaptive(1e-10, 1e-13);
    let reduced = PrescribedWingsModel::new(body.clone(), k.clone());
    let tr = simulate(&reduced, 0.0, &thorax_start(&k), &times, &opts).unwrap();
    let motions = tr
        .samples
        .iter()
        .map(|s| AttitudeMotion {
            attitude: s.configuration.r,
            angular_velocity: s.velocity.omega,
            angular_acceleration: s.acceleration.fixed_rows::<3>(3).into_owned(),
        })
        .collect();
    let rec = RecordedAttitude::new(times.clone(), motions).unwrap();
    let pos = PrescribedThoraxModel::new(body, k.clone(), rec);
    let y0 = PrescribedThoraxModel::<FlightKinematics, RecordedAttitude>::state(
        &Vec3::zeros(),
        &Vec3::new(1.0, 0.0, -0.3),
    );
    let out = linspace(0.0, 2.0 * period, 20);
    let tp = simulate(&pos, 0.0, &y0, &out, &opts).unwrap();
    let travelled = tr.samples.last().unwrap().configuration.x.norm();
    for s in &tp.samples {
        let j = ((s.t / (2.0 * period)) * n as f64).round() as usize;
        let xr = tr.samples[j].configuration.x;
        assert!(
            (s.configuration.x - xr).norm() < 1e-7 * travelled.max(1e-3),
            "t = {}: {} vs {}",
            s.t,
            s.configuration.x,
            xr
        );
    }
    // The thorax attitude really varied (pitch oscillation and drift).
    let turn =
        so3::log(&(tr.samples[0].configuration.r.transpose() * tr.samples[n / 3].configuration.r))
            .norm();
    assert!(turn > 1e-3);
}

#[test]
fn energy_balance_with_air_along_62() {
    // dE/dt = aerodynamic power + joint power, integrated along a (62) solution with the
    // torques recovered from (61): ties f_a (52), the wing loads and (61) together.
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let n = 4000;
    let times = linspace(0.0, period, n);
    let reduced = PrescribedWingsModel::new(body, k.clone());
    let tr = simulate(
        &reduced,
        0.0,
        &thorax_start(&k),
        &times,
        &IntegratorOptions::adaptive(1e-11, 1e-14),
    )
    .unwrap();
    let h = period / n as f64;
    let mut work = 0.0;
    let mut scale = 0.0;
    for (i, s) in tr.samples.iter().enumerate() {
        let o = &s.outputs;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let p = o.aerodynamic_power + o.total_joint_power();
        work += w * p * h / 3.0;
        scale += w * (o.aerodynamic_power.abs() + o.total_joint_power().abs()) * h / 3.0;
    }
    let de = tr.samples[n].outputs.total_energy() - tr.samples[0].outputs.total_energy();
    assert!(
        (de - work).abs() < 1e-3 * scale,
        "dE = {de:e}, work = {work:e}, scale {scale:e}"
    );
}

/// Torques sampled along a trajectory, interpolated in time (3-point Lagrange): an
/// open-loop torque law that knows nothing of the state.
struct SampledTorques {
    t0: f64,
    h: f64,
    tau: Vec<[Vec3; 3]>,
}

impl danaus_dynamics::JointTorques for SampledTorques {
    fn torques(&self, t: f64, _g: &Configuration, _xi: &Velocity) -> [Vec3; 3] {
        let s = (t - self.t0) / self.h;
        let k = (s.round() as usize).clamp(1, self.tau.len() - 2);
        let u = s - k as f64;
        let (wm, w0, wp) = (0.5 * u * (u - 1.0), 1.0 - u * u, 0.5 * u * (u + 1.0));
        let mut out = [Vec3::zeros(); 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.tau[k - 1][i] * wm + self.tau[k][i] * w0 + self.tau[k + 1][i] * wp;
        }
        out
    }
}

#[test]
fn full_model_driven_open_loop_by_the_recorded_torques_of_61_follows_62() {
    let body = monarch(DynamicsOptions::default());
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let n = 1500;
    let t1 = 0.5 * period;
    let times = linspace(0.0, t1, n);
    let opts = IntegratorOptions::adaptive(1e-10, 1e-13);
    let reduced = PrescribedWingsModel::new(body.clone(), k.clone());
    let tr = simulate(&reduced, 0.0, &thorax_start(&k), &times, &opts).unwrap();
    let torques = SampledTorques {
        t0: 0.0,
        h: t1 / n as f64,
        tau: tr.samples.iter().map(|s| s.outputs.joint_torques).collect(),
    };
    let full = FullModel::new(body, torques);
    let s0 = &tr.samples[0];
    let yf = FullModel::<ZeroTorques>::state(&s0.configuration, &s0.velocity);
    let check = linspace(0.0, t1, 10);
    let tf = simulate(&full, 0.0, &yf, &check, &opts).unwrap();
    for s in &tf.samples {
        let j = ((s.t / t1) * n as f64).round() as usize;
        let r = &tr.samples[j];
        assert!(
            (s.configuration.x - r.configuration.x).norm() < 1e-7,
            "t = {}",
            s.t
        );
        assert!(so3::log(&(s.configuration.r.transpose() * r.configuration.r)).norm() < 1e-6);
        for i in 0..3 {
            let kin = k.joint_motion(s.t)[i].attitude;
            let err = so3::log(&(s.configuration.q[i].transpose() * kin)).norm();
            assert!(
                err < 1e-5,
                "t = {}: joint {i} off the prescribed motion by {err:e} rad",
                s.t
            );
        }
    }
}

#[test]
fn recorded_attitude_interpolation_is_fourth_order() {
    // A rotation with closed-form rates: R(t) = exp(w(t)) with w = (0.3 sin 5t, t^2, -0.4 t);
    // Omega = J_r(w) w_dot; Omega_dot by central differences of that closed form.
    let w = |t: f64| Vec3::new(0.3 * (5.0 * t).sin(), t * t, -0.4 * t);
    let wd = |t: f64| Vec3::new(1.5 * (5.0 * t).cos(), 2.0 * t, -0.4);
    let omega = |t: f64| so3::right_jacobian(&w(t)) * wd(t);
    let motion = |t: f64| {
        let e = 1e-5;
        AttitudeMotion {
            attitude: so3::exp(&w(t)),
            angular_velocity: omega(t),
            angular_acceleration: (omega(t + e) - omega(t - e)) / (2.0 * e),
        }
    };
    let mut errors = Vec::new();
    for n in [8usize, 16, 32] {
        let times = linspace(0.0, 1.0, n);
        let rec = RecordedAttitude::new(times.clone(), times.iter().map(|&t| motion(t)).collect())
            .unwrap();
        let mut worst: f64 = 0.0;
        for j in 0..200 {
            let t = (j as f64 + 0.37) / 200.0;
            let m = danaus_dynamics::ThoraxAttitude::thorax_attitude(&rec, t).unwrap();
            let exact = motion(t);
            worst = worst
                .max(so3::log(&(m.attitude.transpose() * exact.attitude)).norm())
                .max((m.angular_velocity - exact.angular_velocity).norm());
        }
        errors.push(worst);
    }
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 3.5, "observed order {order} ({errors:?})");
    }
    // Outside the recording: an error naming the time.
    let rec = RecordedAttitude::new(vec![0.0, 1.0], vec![motion(0.0), motion(1.0)]).unwrap();
    let e = danaus_dynamics::ThoraxAttitude::thorax_attitude(&rec, 1.5).unwrap_err();
    assert!(e.to_string().contains("1.5"), "{e}");
}

#[test]
fn a_recording_too_short_for_the_integration_is_an_error_naming_the_time() {
    let k = FlightKinematics::monarch_paper();
    let rec = RecordedAttitude::new(vec![0.0, 0.05], vec![k.thorax(0.0), k.thorax(0.05)]).unwrap();
    let pos = PrescribedThoraxModel::new(monarch(DynamicsOptions::default()), k.clone(), rec);
    let y0 = PrescribedThoraxModel::<FlightKinematics, RecordedAttitude>::state(
        &Vec3::zeros(),
        &Vec3::new(1.0, 0.0, -0.3),
    );
    let err = simulate(&pos, 0.0, &y0, &[0.1], &IntegratorOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("outside the recorded span"), "{msg}");
    assert!(
        matches!(
            err,
            DynamicsError::Integration(IntegrationError::Rhs { t, .. }) if t > 0.05 && t <= 0.1
        ),
        "{msg}"
    );
}
