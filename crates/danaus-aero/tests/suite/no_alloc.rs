//! `wing_load` (and `wing_load_affine`, `hinge_load`) must not touch the heap: a counting global allocator proves it.

use super::common::*;
use danaus_aero::{AeroOptions, QuasiSteadyModel, VelocityModel};
use danaus_lie::{Vec3, WingSide};
use danaus_test_support::{CountingAllocator, allocations};

// Counts the allocations of each thread of this test binary; only this module reads it.
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn wing_load_does_not_allocate() {
    for options in [
        AeroOptions::default(),
        AeroOptions {
            nodes: 50,
            added_mass: true,
            rotational_drag: true,
            velocity: VelocityModel::FastFlapping,
            twist_deg: 15.0,
            chordwise: Some(danaus_aero::ChordwiseOptions::default()),
            coefficients: danaus_aero::CoefficientModel::Tabulated(danaus_aero::Tabulated {
                alpha_deg: vec![0.0, 45.0, 90.0],
                lift: vec![0.0, 1.5, 0.0],
                drag: vec![0.2, 1.5, 3.0],
            }),
            ..AeroOptions::default()
        },
    ] {
        let model = QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap();
        let states: Vec<_> = (0..20)
            .map(|k| {
                trajectory(
                    if k % 2 == 0 {
                        WingSide::Right
                    } else {
                        WingSide::Left
                    },
                    0.003 * k as f64,
                )
            })
            .collect();
        let wind = Vec3::new(0.2, 0.0, 0.0);
        let before = allocations();
        let mut sum = Vec3::zeros();
        for (thorax, wing) in &states {
            sum += model.wing_load(thorax, wing, &wind).force;
            let a = model.wing_load_affine(thorax, wing, &wind);
            sum += a.load.force + a.d_force_d_accel.column(6);
            sum += model.hinge_load(thorax, wing, &wind).moment;
        }
        let after = allocations();
        assert_eq!(
            after - before,
            0,
            "wing_load, wing_load_affine or hinge_load allocated"
        );
        assert!(sum.norm() > 0.0);
        // The counter works: the spanwise distribution allocates.
        let d = model.spanwise(&states[0].0, &states[0].1, &wind);
        assert!(allocations() > after && !d.elements.is_empty());
    }
}
