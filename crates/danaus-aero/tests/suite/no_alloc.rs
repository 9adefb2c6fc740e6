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

#[test]
fn induced_flow_body_loads_and_the_lifting_line_model_do_not_allocate() {
    use danaus_aero::body::{AIR_KINEMATIC_VISCOSITY, SlenderBody};
    use danaus_aero::induced::{ActuatorDisc, DynamicInflow, InducedFlowOptions, momentum_inflow};
    use danaus_aero::{CoefficientModel, LiftingLineSuction};
    let disc = ActuatorDisc::swept(0.061, 2.0, Vec3::new(0.3, 0.0, -1.0)).unwrap();
    let dynamic = DynamicInflow::new(disc);
    let insect = danaus_morphology::Insect::monarch();
    let bodies = [
        SlenderBody::thorax(&insect).unwrap(),
        SlenderBody::abdomen(&insect).unwrap(),
    ];
    let options = AeroOptions {
        coefficients: CoefficientModel::LiftingLine(LiftingLineSuction::default()),
        ..AeroOptions::default()
    }
    .resolved_for_wing(&monarch_wing(), 3000.0);
    let model = QuasiSteadyModel::new(&monarch_wing(), RHO, options).unwrap();
    let (thorax, wing) = trajectory(WingSide::Right, 0.01);
    let o = InducedFlowOptions::default();
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..50 {
        let air = Vec3::new(-0.05 * k as f64, 0.0, 0.1);
        let force = Vec3::new(1e-4, 0.0, -2e-3);
        let s = momentum_inflow(&disc, &force, &air, RHO, &o).unwrap();
        sum += s.velocity.norm() + dynamic.rate(&s.velocity, &force, &air, RHO).norm();
        for b in &bodies {
            let l = b.load_rotating(
                &air,
                &Vec3::new(0.0, 10.0, 1.0),
                RHO,
                AIR_KINEMATIC_VISCOSITY,
            );
            sum += l.force.norm() + l.moment.norm();
        }
        sum += model.wing_load(&thorax, &wing, &air).force.norm();
    }
    assert_eq!(allocations() - before, 0, "the new terms allocated");
    assert!(sum > 0.0);
}
