//! The chordwise physics in the dynamics: with `[aero.chordwise]` the wing moment that
//! enters the generalised force (52), the torques (61) and the joint power carries the
//! feathering moment, and the energy balance `dE/dt = aerodynamic power + joint power`
//! holds along (62) and along the full model (57) driven by the torques (61).

use super::models::{monarch, thorax_start};

use danaus_aero::{AddedMassForm, AeroOptions, ChordwiseOptions};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::simulate::linspace;
use danaus_dynamics::{
    ComputedTorque, DynamicsOptions, FullModel, PrescribedWingsModel, ZeroTorques, simulate,
};
use danaus_kinematics::FlightKinematics;

fn chordwise(form: AddedMassForm) -> DynamicsOptions {
    DynamicsOptions {
        aero: AeroOptions {
            chordwise: Some(ChordwiseOptions::default()),
            added_mass: true,
            added_mass_form: form,
            ..AeroOptions::default()
        },
        ..DynamicsOptions::default()
    }
}

/// `(dE, int (P_aero + P_joint) dt, int |P_aero| + |P_joint| dt)` by Simpson's rule over the
/// `n + 1` samples of a trajectory (n even).
fn balance(samples: &[danaus_dynamics::Sample], h: f64) -> (f64, f64, f64) {
    let n = samples.len() - 1;
    let (mut work, mut scale) = (0.0, 0.0);
    for (i, s) in samples.iter().enumerate() {
        let o = &s.outputs;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        work += w * (o.aerodynamic_power + o.total_joint_power()) * h / 3.0;
        scale += w * (o.aerodynamic_power.abs() + o.total_joint_power().abs()) * h / 3.0;
    }
    let de = samples[n].outputs.total_energy() - samples[0].outputs.total_energy();
    (de, work, scale)
}

#[test]
fn the_feathering_moment_reaches_the_loads_of_the_dynamics() {
    let k = FlightKinematics::monarch_paper();
    let y0 = thorax_start(&k);
    let times = linspace(0.0, 0.25 * k.period(), 4);
    let opts = IntegratorOptions::adaptive(1e-9, 1e-12);
    let run = |o: DynamicsOptions| {
        let model = PrescribedWingsModel::new(monarch(o), k.clone());
        simulate(&model, 0.0, &y0, &times, &opts).unwrap()
    };
    let off_options = DynamicsOptions {
        aero: AeroOptions {
            added_mass: true,
            ..AeroOptions::default()
        },
        ..DynamicsOptions::default()
    };
    let (on, off) = (
        run(chordwise(AddedMassForm::SaneDickinson)),
        run(off_options.clone()),
    );
    // At one state (configuration, velocity, accelerations) both bodies' loads: the same
    // forces, the moments different only about e2 (the chordwise points lie on e1').
    let s = &on.samples[2];
    let (body_on, body_off) = (
        monarch(chordwise(AddedMassForm::SaneDickinson)),
        monarch(off_options),
    );
    let la = body_on.loads(&s.configuration, &s.velocity, &s.acceleration);
    let lb = body_off.loads(&s.configuration, &s.velocity, &s.acceleration);
    for w in 0..2 {
        let (a, b) = (&la.wings[w], &lb.wings[w]);
        assert_eq!(a.force, b.force);
        assert_eq!((a.moment.x, a.moment.z), (b.moment.x, b.moment.z));
        assert!(b.moment.y == 0.0 && a.moment.y.abs() > 1e-3 * a.moment.norm());
        assert_eq!(la.bodies[w].moment, a.moment);
    }
    // Along the runs, the wing joint torques (61) differ by the feathering moment's share.
    let (a, b) = (&on.samples[0].outputs, &off.samples[0].outputs);
    for w in 0..2 {
        let d = (a.joint_torques[w] - b.joint_torques[w]).norm();
        assert!(d > 1e-3 * b.joint_torques[w].norm(), "wing {w}: {d}");
    }
}

#[test]
fn energy_balance_with_the_feathering_moment_along_62_and_57() {
    // The energy pattern of models_consistency: Simpson over a half wingbeat of samples
    // (kinks of the load at the sign changes cost Simpson its order; 1e-3 of the
    // integrated power magnitudes as there). The full model (57) driven by the torques
    // (61) of the same chordwise loads closes the balance through all 15 rows.
    let k = FlightKinematics::monarch_paper();
    let period = k.period();
    let n = 1000;
    let t1 = 0.5 * period;
    let times = linspace(0.0, t1, n);
    let opts = IntegratorOptions::adaptive(1e-10, 1e-13);
    for form in [AddedMassForm::SaneDickinson, AddedMassForm::Impulse] {
        let body = monarch(chordwise(form));
        let reduced = PrescribedWingsModel::new(body.clone(), k.clone());
        let tr = simulate(&reduced, 0.0, &thorax_start(&k), &times, &opts).unwrap();
        let (de, work, scale) = balance(&tr.samples, t1 / n as f64);
        assert!(
            (de - work).abs() < 1e-3 * scale,
            "(62) {form:?}: dE = {de:e}, work = {work:e}, scale {scale:e}"
        );
        let full = FullModel::new(body.clone(), ComputedTorque::new(body, k.clone()));
        let s0 = &tr.samples[0];
        let yf = FullModel::<ZeroTorques>::state(&s0.configuration, &s0.velocity);
        let tf = simulate(&full, 0.0, &yf, &times, &opts).unwrap();
        let (de, work, scale) = balance(&tf.samples, t1 / n as f64);
        assert!(
            (de - work).abs() < 1e-3 * scale,
            "(57) {form:?}: dE = {de:e}, work = {work:e}, scale {scale:e}"
        );
        assert!(work.abs() > 1e-2 * scale);
    }
}
