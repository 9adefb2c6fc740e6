//! The N-link prescribed models against the three-link Lagrangian models: for the Monarch
//! (one wing pair and the abdomen as links) `LinkedWingsModel` and `LinkedThoraxModel`
//! (Newton-Euler, link by link) equal `PrescribedWingsModel` and `PrescribedThoraxModel`
//! (`J_g`, `L_g`, `ad*` of eqs. 54-57) to rounding over a wingbeat of states, for every
//! acceleration coupling. The two are independent derivations of the same rows of (57).

use danaus_aero::QuasiSteadyModel;
use danaus_dynamics::integrate::{LieOde, State};
use danaus_dynamics::{
    AccelerationCoupling, DynamicsOptions, Link, LinkedBody, LinkedThoraxModel, LinkedWingsModel,
    Multibody, PrescribedLink, PrescribedThoraxModel, PrescribedWingsModel,
};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_lie::so3::exp;
use danaus_morphology::Insect;
use danaus_test_support::Rng;
use nalgebra::SVector;

/// The agreement asked of two implementations of the same equations: 1e-12 relative,
/// about 5e3 ulps, room for the different order of the sums (the wing inertia about its
/// mass centre is a difference of terms four times larger) and the 6x6 solves.
const AGREEMENT: f64 = 1e-12;

fn options(coupling: AccelerationCoupling) -> DynamicsOptions {
    DynamicsOptions {
        acceleration_coupling: coupling,
        ..DynamicsOptions::default()
    }
}

/// The Monarch's three links taken from its mass model, in `Multibody`'s order.
fn monarch_links(options: &DynamicsOptions) -> LinkedBody {
    let insect = Insect::monarch();
    let mass = insect.mass_model();
    let link = |name: &str, body, part, aero| PrescribedLink {
        name: name.into(),
        body,
        kinematics: 0,
        part,
        aero,
    };
    let aero = vec![
        QuasiSteadyModel::new(insect.wing(), insect.air_density, options.aero.clone()).unwrap(),
    ];
    LinkedBody::new(
        mass.thorax_mass,
        mass.thorax_inertia,
        mass.gravity,
        vec![
            link("right", mass.right_wing, Link::RightWing, Some(0)),
            link("left", mass.left_wing, Link::LeftWing, Some(0)),
            link("abdomen", mass.abdomen, Link::Abdomen, None),
        ],
        vec![FlightKinematics::monarch_paper()],
        aero,
        options.clone(),
    )
    .unwrap()
}

fn rel_block<const M: usize>(a: &SVector<f64, M>, b: &SVector<f64, M>, k: usize) -> f64 {
    let (x, y) = (a.fixed_rows::<3>(k), b.fixed_rows::<3>(k));
    (x - y).norm() / y.norm().max(f64::MIN_POSITIVE)
}

/// Thorax states over one wingbeat: `t = k T / 16`, the pitch law's attitude turned by a
/// random rotation of up to 0.5 rad, velocities of the order of the recorded flight.
fn states(k: &FlightKinematics, seed: u64) -> Vec<(f64, State<1, 9>)> {
    let mut rng = Rng::new(seed);
    (0..16)
        .map(|j| {
            let t = k.period() * j as f64 / 16.0;
            let th = k.thorax(t);
            let r = th.attitude * exp(&rng.vec3(0.5));
            let x_dot = Vec3::new(1.0, 0.0, -0.3) + rng.vec3(0.5);
            let omega = th.angular_velocity + rng.vec3(5.0);
            let y =
                PrescribedWingsModel::<FlightKinematics>::state(&rng.vec3(0.1), &r, &x_dot, &omega);
            (t, y)
        })
        .collect()
}

#[test]
fn linked_62_equals_prescribed_wings_model_for_the_monarch() {
    let k = FlightKinematics::monarch_paper();
    for coupling in [
        AccelerationCoupling::Implicit,
        AccelerationCoupling::Neglect,
        AccelerationCoupling::FixedPoint,
    ] {
        let o = options(coupling);
        let lagrange = PrescribedWingsModel::new(
            Multibody::new(&Insect::monarch(), o.clone()).unwrap(),
            k.clone(),
        );
        let newton = LinkedWingsModel::new(monarch_links(&o));
        let from_insect = LinkedWingsModel::new(
            LinkedBody::from_insect(&Insect::monarch(), vec![k.clone()], o).unwrap(),
        );
        let mut worst = [0.0f64; 2];
        for (t, y) in states(&k, 62) {
            let a = lagrange.eval(t, &y).unwrap();
            for m in [&newton, &from_insect] {
                let b = m.eval(t, &y).unwrap();
                assert_eq!(a.rotations, b.rotations);
                assert_eq!(a.vector.fixed_rows::<3>(0), b.vector.fixed_rows::<3>(0));
                worst[0] = worst[0].max(rel_block(&b.vector, &a.vector, 3));
                worst[1] = worst[1].max(rel_block(&b.vector, &a.vector, 6));
            }
        }
        eprintln!(
            "(62) {coupling:?}: worst relative difference x_ddot {:.2e}, Omega_dot {:.2e}",
            worst[0], worst[1]
        );
        assert!(
            worst[0] < AGREEMENT && worst[1] < AGREEMENT,
            "{coupling:?}: {worst:?}"
        );
    }
}

#[test]
fn linked_63_equals_prescribed_thorax_model_for_the_monarch() {
    let k = FlightKinematics::monarch_paper();
    for coupling in [
        AccelerationCoupling::Implicit,
        AccelerationCoupling::Neglect,
        AccelerationCoupling::FixedPoint,
    ] {
        let o = options(coupling);
        let lagrange = PrescribedThoraxModel::new(
            Multibody::new(&Insect::monarch(), o.clone()).unwrap(),
            k.clone(),
            k.clone(),
        );
        let newton = LinkedThoraxModel::new(monarch_links(&o), k.clone());
        let mut worst = 0.0f64;
        for (t, y) in states(&k, 63) {
            let x_dot = y.vector.fixed_rows::<3>(3).into_owned();
            let y63 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
                &y.vector.fixed_rows::<3>(0).into_owned(),
                &x_dot,
            );
            let a = lagrange.eval(t, &y63).unwrap();
            let b = newton.eval(t, &y63).unwrap();
            assert_eq!(a.vector.fixed_rows::<3>(0), b.vector.fixed_rows::<3>(0));
            worst = worst.max(rel_block(&b.vector, &a.vector, 3));
        }
        eprintln!("(63) {coupling:?}: worst relative difference x_ddot {worst:.2e}");
        assert!(worst < AGREEMENT, "{coupling:?}: {worst:e}");
    }
}

/// Without aerodynamics and gravity too (the inertial terms alone).
#[test]
fn linked_62_equals_prescribed_wings_model_in_vacuum() {
    let k = FlightKinematics::monarch_paper();
    let o = DynamicsOptions::vacuum();
    let lagrange = PrescribedWingsModel::new(
        Multibody::new(&Insect::monarch(), o.clone()).unwrap(),
        k.clone(),
    );
    let newton = LinkedWingsModel::new(monarch_links(&o));
    for (t, y) in states(&k, 7) {
        let (a, b) = (lagrange.eval(t, &y).unwrap(), newton.eval(t, &y).unwrap());
        let e = [
            rel_block(&b.vector, &a.vector, 3),
            rel_block(&b.vector, &a.vector, 6),
        ];
        assert!(e[0] < AGREEMENT && e[1] < AGREEMENT, "t = {t}: {e:?}");
    }
}

#[test]
fn bad_links_are_typed_errors_naming_the_link() {
    let o = DynamicsOptions::default();
    let insect = Insect::monarch();
    let mass = insect.mass_model();
    let mk = |kinematics, part, aero| {
        LinkedBody::new(
            mass.thorax_mass,
            mass.thorax_inertia,
            mass.gravity,
            vec![PrescribedLink {
                name: "hind_right".into(),
                body: mass.right_wing,
                kinematics,
                part,
                aero,
            }],
            vec![FlightKinematics::monarch_paper()],
            Vec::new(),
            o.clone(),
        )
        .unwrap_err()
        .to_string()
    };
    let e = mk(1, Link::RightWing, None);
    assert!(
        e.contains("links.hind_right.kinematics") && e.contains("index 1"),
        "{e}"
    );
    let e = mk(0, Link::RightWing, Some(0));
    assert!(e.contains("links.hind_right.aero"), "{e}");
    let e = mk(0, Link::Abdomen, Some(0));
    assert!(e.contains("abdomen carries no wing model"), "{e}");
    let e = LinkedBody::from_insect(&insect, Vec::new(), o)
        .unwrap_err()
        .to_string();
    assert!(e.contains("0 kinematics for 1 wing pairs"), "{e}");
    // A state off SO(3) or non-finite is an error of the right-hand side, not a NaN.
    let m = LinkedWingsModel::new(monarch_links(&DynamicsOptions::default()));
    let mut y = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &danaus_lie::Mat3::identity(),
        &Vec3::new(f64::NAN, 0.0, 0.0),
        &Vec3::zeros(),
    );
    assert!(m.eval(0.0, &y).is_err());
    y.vector[3] = 1.0;
    y.rotations[0] *= 1.1;
    assert!(m.eval(0.0, &y).is_err());
}

/// The extended air on both implementations: with the thorax's and abdomen's own loads and
/// an induced velocity (`F_B`) added to the wings' wind, `Multibody`'s (62) and (63) equal
/// the linked body's to [`AGREEMENT`] over a wingbeat of states, and so do the joint
/// torques of (61) (the abdomen's carries its own load) and the aerodynamic power. The
/// loads are zero in neither: the states move at ~1 m/s through still air.
#[test]
fn body_aerodynamics_and_induced_flow_agree_between_the_implementations() {
    use danaus_aero::AeroProfile;
    use danaus_aero::body::InsectBodies;
    use danaus_dynamics::Model;
    let k = FlightKinematics::monarch_paper();
    let insect = Insect::monarch();
    let o = DynamicsOptions {
        aero: AeroProfile::Extended.options(),
        ..DynamicsOptions::default()
    };
    let bodies = InsectBodies::new(&insect, &o.aero.body).unwrap();
    let induced = Vec3::new(-0.1, 0.02, 0.25);
    let models = danaus_dynamics::pair_models(&insect, std::slice::from_ref(&k), &o.aero).unwrap();
    let lagrange = Multibody::from_parts(insect.mass_model(), models.into_iter().next(), o.clone())
        .unwrap()
        .with_body_aerodynamics(bodies)
        .with_induced_flow(induced)
        .unwrap();
    let linked = LinkedBody::from_insect(&insect, vec![k.clone()], o)
        .unwrap()
        .with_body_aerodynamics(bodies)
        .with_induced_flow(vec![induced])
        .unwrap();
    let wings = PrescribedWingsModel::new(&lagrange, k.clone());
    let newton = LinkedWingsModel::new(linked.clone());
    let (mut worst, mut body_force) = ([0.0f64; 4], 0.0f64);
    for (t, y) in states(&k, 57) {
        let a = wings.eval(t, &y).unwrap();
        let b = newton.eval(t, &y).unwrap();
        worst[0] = worst[0].max(rel_block(&b.vector, &a.vector, 3));
        worst[1] = worst[1].max(rel_block(&b.vector, &a.vector, 6));
        let oa = lagrange.outputs(&wings.evaluate(t, &y).unwrap());
        let ob = linked.outputs(&newton.evaluate(t, &y).unwrap());
        let abdomen = ob.joint_torques.len() - 1;
        worst[2] = worst[2].max(
            (oa.joint_torques[2] - ob.joint_torques[abdomen]).norm()
                / ob.joint_torques[abdomen].norm(),
        );
        worst[3] = worst[3]
            .max((oa.aerodynamic_power - ob.aerodynamic_power).abs() / ob.aerodynamic_power.abs());
        body_force =
            body_force.max(ob.abdomen_load.force_body.norm() + ob.thorax_load.force_body.norm());
    }
    eprintln!(
        "extended (62): worst relative difference x_ddot {:.2e}, Omega_dot {:.2e}, tau_A {:.2e}, \
         power {:.2e}; largest bodies' force {body_force:.2e} N",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(
        body_force > 1e-6,
        "the bodies carry no load: {body_force:e}"
    );
    assert!(worst.iter().all(|w| *w < AGREEMENT), "{worst:?}");
    // (63) alike.
    let thorax = PrescribedThoraxModel::new(&lagrange, k.clone(), k.clone());
    let newton = LinkedThoraxModel::new(linked, k.clone());
    for (t, y) in states(&k, 63) {
        let y63 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
            &y.vector.fixed_rows::<3>(0).into_owned(),
            &y.vector.fixed_rows::<3>(3).into_owned(),
        );
        let a = thorax.eval(t, &y63).unwrap();
        let b = newton.eval(t, &y63).unwrap();
        let w = rel_block(&b.vector, &a.vector, 3);
        assert!(w < AGREEMENT, "(63) at t = {t}: {w:e}");
    }
}
