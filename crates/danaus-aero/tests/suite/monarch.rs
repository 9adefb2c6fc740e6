//! The model along the Monarch's fitted wingbeat (danaus-kinematics): the load is continuous
//! in time with the split span and jumps with a fixed rule; the model is thread-safe.

use super::common::*;
use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::Insect;

fn forces(model: &QuasiSteadyModel, times: &[f64]) -> Vec<Vec3> {
    let insect = Insect::monarch();
    let kinematics = FlightKinematics::monarch_paper();
    times
        .iter()
        .map(|&t| {
            let body = kinematics.thorax(t);
            let w = kinematics.right_wing(t);
            let thorax = ThoraxState {
                attitude: body.attitude,
                velocity: Vec3::new(1.0, 0.0, -0.3),
                angular_velocity: body.angular_velocity,
                acceleration: Vec3::zeros(),
                angular_acceleration: body.angular_acceleration,
            };
            let wing = WingState {
                side: WingSide::Right,
                root: insect.right_wing_root(),
                attitude: w.attitude,
                angular_velocity: w.angular_velocity,
                angular_acceleration: w.angular_acceleration,
            };
            model.wing_load(&thorax, &wing, &Vec3::zeros()).force
        })
        .collect()
}

/// Largest second difference |F(t+h) - 2F(t) + F(t-h)| over one wingbeat sampled every `h`.
fn worst_second_difference(model: &QuasiSteadyModel, h: f64) -> f64 {
    let period = 1.0 / FlightKinematics::monarch_paper().frequency();
    let n = (period / h) as usize;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
    let f = forces(model, &times);
    f.windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).norm())
        .fold(0.0, f64::max)
}

#[test]
fn load_is_continuous_in_time_along_the_monarch_wingbeat() {
    let split = QuasiSteadyModel::new(&monarch_wing(), RHO, AeroOptions::default()).unwrap();
    let fixed = QuasiSteadyModel::new(
        &monarch_wing(),
        RHO,
        AeroOptions {
            split_span: false,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    // A jump J in F shows as a second difference ~J whatever h; a kink (a jump in dF/dt, as
    // when a sign-change station enters the span) as ~h; a smooth load as ~h^2.
    let h = 4e-6;
    let s1 = worst_second_difference(&split, h);
    let s2 = worst_second_difference(&split, h / 2.0);
    let f1 = worst_second_difference(&fixed, h);
    let f2 = worst_second_difference(&fixed, h / 2.0);
    eprintln!(
        "worst second difference over a wingbeat at h, h/2 (h = {h} s): split {s1:.2e} {s2:.2e} N, fixed {f1:.2e} {f2:.2e} N"
    );
    assert!(s2 < 0.6 * s1, "split load not continuous: {s1:e} {s2:e}");
    assert!(
        f2 > 0.8 * f1 && f1 > 100.0 * s1,
        "the fixed rule shows no jump: {f1:e} {f2:e}"
    );
}

#[test]
fn model_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<QuasiSteadyModel>();
}
