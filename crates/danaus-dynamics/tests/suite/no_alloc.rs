//! Zero heap allocations per right-hand-side evaluation of each model, proved with a
//! counting global allocator. Only the allocations of the thread under test are counted:
//! the test harness's main thread allocates now and then while a test runs (seen in CI as
//! 4 stray allocations in one of 50-evaluation windows, intermittently).

use danaus_dynamics::integrate::LieOde;
use danaus_dynamics::options::AccelerationCoupling;
use danaus_dynamics::{
    ComputedTorque, DynamicsOptions, FullModel, Multibody, PrescribedThoraxModel,
    PrescribedWingsModel,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use danaus_test_support::allocations;

/// The allocations the calling thread makes while running `f` (the counting allocator is
/// the test binary's global allocator, see `tests/main.rs`).
fn count<F: FnMut()>(mut f: F) -> usize {
    let before = allocations();
    f();
    allocations() - before
}

#[test]
fn right_hand_sides_do_not_allocate() {
    let k = FlightKinematics::monarch_paper();
    let th = k.thorax(0.0);
    let x_dot = Vec3::new(1.0, 0.0, -0.3);
    for coupling in [
        AccelerationCoupling::Implicit,
        AccelerationCoupling::FixedPoint,
        AccelerationCoupling::Neglect,
    ] {
        let options = DynamicsOptions {
            acceleration_coupling: coupling,
            ..DynamicsOptions::default()
        };
        let body = Multibody::new(&Insect::monarch(), options).unwrap();

        let m63 = PrescribedThoraxModel::new(body.clone(), k.clone(), k.clone());
        let y63 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
            &Vec3::zeros(),
            &x_dot,
        );
        let m62 = PrescribedWingsModel::new(body.clone(), k.clone());
        let y62 = PrescribedWingsModel::<FlightKinematics>::state(
            &Vec3::zeros(),
            &th.attitude,
            &x_dot,
            &th.angular_velocity,
        );
        let full = FullModel::new(body.clone(), ComputedTorque::new(body.clone(), k.clone()));
        let e = m62.evaluate_for_test(0.0, &y62);
        let yf = FullModel::<ComputedTorque>::state(&e.0, &e.1);

        // Warm up (lazy statics, if any), then count.
        let _ = m63.eval(0.0, &y63).unwrap();
        let _ = m62.eval(0.0, &y62).unwrap();
        let _ = full.eval(0.0, &yf).unwrap();
        let n63 = count(|| {
            for i in 0..50 {
                std::hint::black_box(m63.eval(i as f64 * 1e-3, &y63).unwrap());
            }
        });
        let n62 = count(|| {
            for i in 0..50 {
                std::hint::black_box(m62.eval(i as f64 * 1e-3, &y62).unwrap());
            }
        });
        let nf = count(|| {
            for i in 0..50 {
                std::hint::black_box(full.eval(i as f64 * 1e-3, &yf).unwrap());
            }
        });
        assert_eq!((n63, n62, nf), (0, 0, 0), "allocations with {coupling:?}");
    }
    // The counter works: a Vec allocates.
    assert!(
        count(|| {
            std::hint::black_box(vec![1u8; 16]);
        }) > 0
    );
}

/// The full state on the prescribed motion (to start the full model there).
trait EvalForTest {
    fn evaluate_for_test(
        &self,
        t: f64,
        y: &danaus_dynamics::PrescribedWingsState,
    ) -> (danaus_dynamics::Configuration, danaus_dynamics::Velocity);
}

impl EvalForTest for PrescribedWingsModel<FlightKinematics> {
    fn evaluate_for_test(
        &self,
        t: f64,
        y: &danaus_dynamics::PrescribedWingsState,
    ) -> (danaus_dynamics::Configuration, danaus_dynamics::Velocity) {
        use danaus_dynamics::Model;
        let e = self.evaluate(t, y).unwrap();
        (e.configuration, e.velocity)
    }
}
