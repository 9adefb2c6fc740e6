//! The hot path (`right_wing`, `left_wing`, `abdomen`, `thorax`) allocates nothing. Only
//! the allocations of the thread under test are counted (the test harness's own thread
//! allocates now and then while a test runs).

use danaus_kinematics::FlightKinematics;
use danaus_test_support::{CountingAllocator, allocations};

// Counts the allocations of each thread of this test binary; only this module reads it.
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn evaluation_does_not_allocate() {
    let k = FlightKinematics::monarch_paper();
    let mut sum = 0.0;
    let before = allocations();
    for i in 0..1000 {
        let t = i as f64 * 1e-4;
        sum += k.right_wing(t).angular_velocity[0]
            + k.left_wing(t).angular_acceleration[1]
            + k.abdomen(t).attitude[(0, 0)]
            + k.thorax(t).angular_velocity[1];
    }
    let after = allocations();
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "allocations on the evaluation path");
    // The counter does count.
    let v: Vec<f64> = std::iter::repeat_n(1.0, 10).collect();
    assert!(allocations() > after && v.len() == 10);
}
