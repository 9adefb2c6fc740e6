//! Physics of the N-link models (62)/(63) on a four-wing test insect: a Monarch-like
//! thorax and abdomen, a fore pair (the Monarch plate) hinged 3 mm ahead of the thorax
//! mass centre on the paper's kinematics and a smaller hind pair hinged 3 mm behind it on
//! Berman-Wang laws a quarter wingbeat ahead. Every body is a set of point masses whose
//! exact moments are the links' `m_i`, `nu_i`, `J_i`, so the kinetic energy and momenta
//! can be summed over mass elements.

use danaus_aero::body::InsectBodies;
use danaus_aero::{BodyAeroOptions, QuasiSteadyModel};
use danaus_dynamics::integrate::{IntegratorOptions, LieOde, State, integrate};
use danaus_dynamics::{
    DynamicsOptions, Link, LinkedBody, LinkedThoraxModel, LinkedWingsModel, PrescribedLink,
    PrescribedWingsModel, ThoraxMotion,
};
use danaus_kinematics::{FlightKinematics, KinematicsSpec};
use danaus_lie::so3::exp;
use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;
use danaus_test_support::{Rng, allocations, central_difference, richardson};

use super::common::{PointSet, sampled_butterfly};

/// The test insect: the body and the point sets of the thorax and of every link.
struct FourWing {
    body: LinkedBody,
    thorax: PointSet,
    links: Vec<PointSet>,
}

/// The hind pair's kinematics: Berman-Wang flapping and pitch (the dragonfly-like hover
/// scenario's laws) at the Monarch's frequency and stroke plane, a quarter wingbeat ahead.
fn hind_kinematics(fore: &FlightKinematics) -> FlightKinematics {
    let toml = format!(
        "frequency_hz = {}\nstroke_plane_angle_deg = {}\n\
         [right_wing.phi]\nlaw = \"berman_wang_flapping\"\namplitude_deg = 50.0\nshape_k = 0.7\nphase_deg = 90.0\n\
         [right_wing.theta]\nlaw = \"berman_wang_pitch\"\namplitude_deg = 40.0\nshape_c = 2.0\nphase_deg = 0.0\n\
         [right_wing.psi]\nlaw = \"constant\"\nvalue_deg = 5.0\n",
        fore.frequency(),
        fore.stroke_plane_angle().to_degrees()
    );
    let spec: KinematicsSpec = toml::from_str(&toml).unwrap();
    FlightKinematics::new(spec).unwrap()
}

fn four_wing(options: DynamicsOptions) -> FourWing {
    let b = sampled_butterfly();
    let half_width = b.model.right_wing.joint.y;
    // The hind wing: the fore plate shrunk by 0.8 in every direction, 0.8 of its mass.
    let hind = PointSet {
        points: b
            .right
            .points
            .iter()
            .map(|(p, m)| (p * 0.8, m * 0.8))
            .collect(),
    };
    let sets = [
        (
            b.right.clone(),
            Vec3::new(3e-3, half_width, 0.0),
            Link::RightWing,
            0,
        ),
        (
            b.left.clone(),
            Vec3::new(3e-3, -half_width, 0.0),
            Link::LeftWing,
            0,
        ),
        (
            hind.clone(),
            Vec3::new(-3e-3, half_width, 0.0),
            Link::RightWing,
            1,
        ),
        (
            hind.mirrored_y(),
            Vec3::new(-3e-3, -half_width, 0.0),
            Link::LeftWing,
            1,
        ),
        (b.abdomen.clone(), b.model.abdomen.joint, Link::Abdomen, 0),
    ];
    let names = ["right", "left", "hind_right", "hind_left", "abdomen"];
    let links = sets
        .iter()
        .zip(names)
        .map(|((set, joint, part, k), name)| PrescribedLink {
            name: name.into(),
            body: set.link(*joint),
            kinematics: *k,
            part: *part,
            aero: (*part != Link::Abdomen).then_some(*k),
        })
        .collect();
    let insect = Insect::monarch();
    let fore_model =
        QuasiSteadyModel::new(insect.wing(), insect.air_density, options.aero.clone()).unwrap();
    // The hind wings' aerodynamics: the Monarch planform model as well (the planform only
    // sets the loads; their physics is checked through the power and the momenta).
    let aero = vec![fore_model.clone(), fore_model];
    let fore = FlightKinematics::monarch_paper();
    let kinematics = vec![fore.clone(), hind_kinematics(&fore)];
    let body = LinkedBody::new(
        b.model.thorax_mass,
        b.model.thorax_inertia,
        b.model.gravity,
        links,
        kinematics,
        aero,
        options,
    )
    .unwrap();
    FourWing {
        body,
        thorax: b.thorax,
        links: sets.into_iter().map(|s| s.0).collect(),
    }
}

/// The induced velocities (F_B, m/s) [`with_air`] gives the fore and the hind pair: of the
/// size of the Monarch's momentum downwash, mostly along the body's +e3 (down).
const INDUCED: [Vec3; 2] = [Vec3::new(0.2, 0.0, 0.8), Vec3::new(0.1, 0.0, 0.9)];

/// The test insect with the air beyond the paper: the Monarch's thorax and abdomen as
/// slender bodies and the frozen induced flow [`INDUCED`] on each pair.
fn with_air(mut fw: FourWing) -> FourWing {
    let bodies = InsectBodies::new(&Insect::monarch(), &BodyAeroOptions::default()).unwrap();
    fw.body = fw
        .body
        .with_body_aerodynamics(bodies)
        .with_induced_flow(INDUCED.to_vec())
        .unwrap();
    fw
}

/// Kinetic energy, linear and angular momentum (about the origin), mass centre and
/// `sum m |v|` (the scale of the momenta) summed over the mass elements at `(t, s)`.
fn element_sums(fw: &FourWing, t: f64, s: &ThoraxMotion) -> (f64, Vec3, Vec3, Vec3, f64) {
    let (mut e, mut p, mut h, mut c, mut scale) =
        (0.0, Vec3::zeros(), Vec3::zeros(), Vec3::zeros(), 0.0);
    let mut add = |r: Vec3, v: Vec3, m: f64| {
        e += 0.5 * m * v.norm_squared();
        p += v * m;
        h += r.cross(&(v * m));
        c += r * m;
        scale += m * v.norm();
    };
    for (q, m) in &fw.thorax.points {
        add(s.x + s.r * q, s.x_dot + s.r * s.omega.cross(q), *m);
    }
    for (i, set) in fw.links.iter().enumerate() {
        let mo = fw.body.link_motion(i, t);
        let mu = fw.body.links()[i].body.joint;
        for (q, m) in &set.points {
            let b = mu + mo.attitude * q;
            let v =
                s.x_dot + s.r * (s.omega.cross(&b) + mo.attitude * mo.angular_velocity.cross(q));
            add(s.x + s.r * b, v, *m);
        }
    }
    (e, p, h, c / fw.body.total_mass(), scale)
}

/// Random thorax states over one wingbeat.
fn states(k: &FlightKinematics, seed: u64, n: usize) -> Vec<(f64, State<1, 9>)> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|j| {
            let t = k.period() * (j as f64 + 0.37) / n as f64;
            let r = exp(&rng.vec3(1.0));
            let y = PrescribedWingsModel::<FlightKinematics>::state(
                &rng.vec3(0.1),
                &r,
                &(Vec3::new(1.0, 0.0, -0.3) + rng.vec3(0.5)),
                &rng.vec3(20.0),
            );
            (t, y)
        })
        .collect()
}

#[test]
fn kinetic_energy_and_momenta_equal_the_sums_over_mass_elements() {
    let fw = four_wing(DynamicsOptions::default());
    let k = &fw.body.kinematics()[0];
    for (t, y) in states(k, 11, 12) {
        let s = LinkedWingsModel::thorax(&y);
        let (e, p, h, _, scale) = element_sums(&fw, t, &s);
        let (p_m, h_m) = fw.body.momentum(t, &s);
        let e_m = fw.body.kinetic_energy(t, &s);
        // The link moments are the point sets' exact moments: equal to rounding (1e-12
        // relative: a few thousand ulps of sums over ~1500 elements).
        assert!((e_m - e).abs() <= 1e-12 * e, "t = {t}: T {e_m} vs {e}");
        assert!((p_m - p).norm() <= 1e-12 * scale, "t = {t}: P {p_m} vs {p}");
        let h_scale = scale * (s.x.norm() + 0.1);
        assert!(
            (h_m - h).norm() <= 1e-12 * h_scale,
            "t = {t}: H {h_m} vs {h}"
        );
    }
}

/// The curve `h -> (t + h, y exp(h f(t, y)))` through `(t, y)` with the model's velocity:
/// its derivative at 0 is the derivative along the flow, and a function on it is smooth,
/// so Richardson-extrapolated central differences converge as `h^4`.
fn along<F: Fn(f64, &ThoraxMotion) -> T, T>(
    m: &LinkedWingsModel,
    t: f64,
    y: &State<1, 9>,
    h: f64,
    f: F,
) -> T {
    let mut u = m.eval(t, y).unwrap();
    u.scale_mut(h);
    f(t + h, &LinkedWingsModel::thorax(&y.retract(&u)))
}

#[test]
fn energy_balance_and_momentum_rates_by_richardson() {
    // The exact (implicit) coupling only: with `Neglect` the loads of the solve see zero
    // thorax accelerations, those of the outputs the solved ones, so no balance is exact.
    // Third: with the bodies' own loads and the induced flow, which must enter the
    // right-hand side and the outputs alike.
    for (options, air) in [
        (DynamicsOptions::vacuum(), false),
        (DynamicsOptions::default(), false),
        (DynamicsOptions::default(), true),
    ] {
        let aero = options.aerodynamics;
        let fw = if air {
            with_air(four_wing(options))
        } else {
            four_wing(options)
        };
        if air {
            let s = LinkedWingsModel::thorax(&states(&fw.body.kinematics()[0], 5, 1)[0].1);
            let b = fw.body.body_loads(0.0, &s);
            assert!(b.thorax.force_body.norm() > 0.0 && b.abdomen.force_body.norm() > 0.0);
        }
        let m = LinkedWingsModel::new(fw.body.clone());
        let k = fw.body.kinematics()[0].clone();
        // h = 2e-5 T: truncation (h^4 f^(5)) and round-off (eps E / h) both below 1e-9 of
        // the rates.
        let h = 2e-5 * k.period();
        let (mut worst_e, mut worst_p, mut worst_h) = (0.0f64, 0.0f64, 0.0f64);
        for (t, y) in states(&k, 5, 10) {
            let e = m.evaluate(t, &y).unwrap();
            let o = fw.body.outputs(&e);
            let s = e.thorax;
            let d = |g: &dyn Fn(f64, &ThoraxMotion) -> f64| {
                richardson(
                    |h| central_difference(|h| along(&m, t, &y, h, g), 0.0, h),
                    h,
                )
            };
            let de = d(&|t, s| fw.body.kinetic_energy(t, s) + fw.body.potential_energy(t, s));
            let power = o.total_joint_power() + o.aerodynamic_power;
            let power_scale =
                o.joint_power.iter().map(|p| p.abs()).sum::<f64>() + o.aerodynamic_power.abs();
            worst_e = worst_e.max((de - power).abs() / power_scale);
            let dv = |g: &dyn Fn(f64, &ThoraxMotion) -> Vec3| {
                richardson(
                    |h| central_difference(|h| along(&m, t, &y, h, g), 0.0, h),
                    h,
                )
            };
            let dp = dv(&|t, s| fw.body.momentum(t, s).0);
            let dh = dv(&|t, s| fw.body.momentum(t, s).1);
            let (_, _, _, com, _) = element_sums(&fw, t, &s);
            let weight = Vec3::z() * (fw.body.gravity() * fw.body.total_mass());
            let force = o.aero_force_inertial + weight;
            let moment =
                s.x.cross(&o.aero_force_inertial) + s.r * o.aero_moment_body + com.cross(&weight);
            // Scales: the largest inertial force of a link, m_i |a_i| ~ total mass x the
            // solved and prescribed accelerations.
            let f_scale =
                fw.body.total_mass() * (e.x_ddot.norm() + 1.0) + o.aero_force_inertial.norm();
            worst_p = worst_p.max((dp - force).norm() / f_scale);
            worst_h = worst_h.max((dh - moment).norm() / (f_scale * (s.x.norm() + 0.05)));
        }
        eprintln!(
            "aero {aero}, bodies and induced flow {air}: |dE/dt - P| / P {worst_e:.2e}, |dP/dt - F| / F {worst_p:.2e}, |dH/dt - M| / M {worst_h:.2e}"
        );
        // Richardson's O(h^4) truncation and the round-off of the differences: 1e-7
        // relative is two orders above what h = 2e-5 T leaves.
        assert!(
            worst_e < 1e-7 && worst_p < 1e-7 && worst_h < 1e-7,
            "{worst_e} {worst_p} {worst_h}"
        );
    }
}

#[test]
fn free_62_conserves_momentum_in_vacuum() {
    let fw = four_wing(DynamicsOptions::vacuum());
    let m = LinkedWingsModel::new(fw.body.clone());
    let k = fw.body.kinematics()[0].clone();
    let y0 = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &exp(&Vec3::new(0.1, 0.4, -0.2)),
        &Vec3::new(1.0, 0.2, -0.3),
        &Vec3::new(3.0, -5.0, 2.0),
    );
    let rtol = 1e-10;
    let times: Vec<f64> = (1..=64)
        .map(|j| 2.0 * k.period() * j as f64 / 64.0)
        .collect();
    let sol = integrate(
        &m,
        0.0,
        &y0,
        &times,
        &IntegratorOptions::adaptive(rtol, 1e-14),
    )
    .unwrap();
    let (p0, h0) = fw.body.momentum(0.0, &LinkedWingsModel::thorax(&y0));
    let (mut dp, mut dh, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for (t, y) in sol.times.iter().zip(&sol.states) {
        let s = LinkedWingsModel::thorax(y);
        let (p, h) = fw.body.momentum(*t, &s);
        scale = scale.max(element_sums(&fw, *t, &s).4);
        dp = dp.max((p - p0).norm());
        dh = dh.max((h - h0).norm());
    }
    // The momenta are linear in the velocities: the integrator's global error, at most
    // its tolerance rtol per step accumulated over the accepted steps, on the scale
    // sum m |v| of the momenta that cancel (and that scale times |x| < 0.2 m for H).
    let steps = sol.stats.accepted_steps as f64;
    let bound = steps * rtol * scale;
    eprintln!(
        "momentum drift over 2 wingbeats: |dP| {dp:.2e}, |dH| {dh:.2e} kg m(^2)/s; bound {bound:.2e} ({steps} steps); |P| {:.2e}",
        p0.norm()
    );
    assert!(dp < bound && dh < 0.2 * bound, "{dp:e} {dh:e} > {bound:e}");
    // The joints move the thorax: a run that did nothing would pass trivially.
    let last = LinkedWingsModel::thorax(sol.states.last().unwrap());
    assert!((last.omega - Vec3::new(3.0, -5.0, 2.0)).norm() > 1.0);
}

#[test]
fn symmetric_four_wing_flight_keeps_its_plane_of_symmetry() {
    // The bodies' loads and an induced flow in the plane of symmetry keep it.
    let fw = with_air(four_wing(DynamicsOptions::default()));
    let m = LinkedWingsModel::new(fw.body.clone());
    let k = fw.body.kinematics()[0].clone();
    let th = k.thorax(0.0);
    let y0 = PrescribedWingsModel::<FlightKinematics>::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let times: Vec<f64> = (1..=32)
        .map(|j| 2.0 * k.period() * j as f64 / 32.0)
        .collect();
    let sol = integrate(
        &m,
        0.0,
        &y0,
        &times,
        &IntegratorOptions::adaptive(1e-9, 1e-12),
    )
    .unwrap();
    let (mut lateral, mut turn, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for y in &sol.states {
        let s = LinkedWingsModel::thorax(y);
        lateral = lateral.max(s.x.y.abs()).max(s.x_dot.y.abs() * k.period());
        // Roll and yaw: the components of R off the pitch plane, and Omega_x, Omega_z.
        let r: Mat3 = s.r;
        turn = turn
            .max(r[(0, 1)].abs())
            .max(r[(1, 0)].abs())
            .max(r[(1, 2)].abs())
            .max(r[(2, 1)].abs())
            .max(s.omega.x.abs() * k.period())
            .max(s.omega.z.abs() * k.period());
        scale = scale.max(s.x.norm());
    }
    eprintln!(
        "four-wing symmetric flight: lateral {lateral:.2e} m, roll/yaw {turn:.2e} (x up to {scale:.2e} m)"
    );
    // Exact mirror images: only rounding breaks the symmetry (1e-12 of the unit scales).
    assert!(lateral < 1e-12 && turn < 1e-12, "{lateral:e} {turn:e}");
    assert!(scale > 0.05, "the insect flew ({scale} m)");
}

#[test]
fn right_hand_sides_do_not_allocate() {
    let fw = with_air(four_wing(DynamicsOptions::default()));
    let k = fw.body.kinematics()[0].clone();
    let m62 = LinkedWingsModel::new(fw.body.clone());
    let m63 = LinkedThoraxModel::new(fw.body.clone(), k.clone());
    let (t, y) = states(&k, 3, 1)[0];
    let y63 = danaus_dynamics::PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
        &Vec3::zeros(),
        &Vec3::new(1.0, 0.0, -0.3),
    );
    let _ = (m62.eval(t, &y).unwrap(), m63.eval(t, &y63).unwrap());
    let before = allocations();
    for _ in 0..10 {
        std::hint::black_box(m62.eval(t, &y).unwrap());
        std::hint::black_box(m63.eval(t, &y63).unwrap());
    }
    assert_eq!(allocations(), before, "a right-hand side allocated");
}

#[test]
fn the_induced_flow_is_air_moving_with_the_thorax() {
    // A wing in the induced flow v (F_B) sees what it would in a wind R v: at any state the
    // two bodies solve the same (62) to the bit, and a different v changes the result.
    let fw = four_wing(DynamicsOptions::default());
    let k = fw.body.kinematics()[0].clone();
    for (t, y) in states(&k, 17, 4) {
        let s = LinkedWingsModel::thorax(&y);
        let v = Vec3::new(0.3, -0.1, 0.7);
        let induced = fw.body.clone().with_induced_flow(vec![v, v]).unwrap();
        let windy = four_wing(DynamicsOptions {
            wind: (s.r * v).into(),
            ..DynamicsOptions::default()
        });
        let a = induced.thorax_acceleration(t, &s).unwrap();
        let b = windy.body.thorax_acceleration(t, &s).unwrap();
        assert_eq!((a.x_ddot, a.omega_dot), (b.x_ddot, b.omega_dot), "t = {t}");
        let still = fw.body.thorax_acceleration(t, &s).unwrap();
        assert!((still.x_ddot - a.x_ddot).norm() > 1e-3, "t = {t}");
    }
    let e = fw
        .body
        .clone()
        .with_induced_flow(vec![Vec3::zeros()])
        .unwrap_err();
    assert!(e.to_string().contains("induced_flow"), "{e}");
}
