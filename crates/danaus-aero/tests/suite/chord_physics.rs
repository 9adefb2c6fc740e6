//! The chordwise physics in the wing load: the feathering moment of `wing_load` is the
//! per-element `hinge_load`'s and stays affine in the accelerations; the planform's own
//! pitching axis equals the scalar one where the planform puts the axis at a constant
//! chord fraction; the impulse-form added mass (Kirchhoff's equations of each chord) has
//! zero cycle-mean force, moment and power for periodic motion.

use std::f64::consts::{PI, TAU};

use super::common::*;
use danaus_aero::{
    AddedMassForm, AeroOptions, ChordVelocity, ChordwiseOptions, PitchAxisSource, QuasiSteadyModel,
    ThoraxState, VelocityModel, WingState,
};
use danaus_lie::{Mat3, Vec3, WingAngles, WingSide, so3, wing};
use danaus_morphology::WingPlanform;

fn options() -> AeroOptions {
    AeroOptions {
        added_mass: true,
        rotational_drag: true,
        chordwise: Some(ChordwiseOptions::default()),
        ..AeroOptions::default()
    }
}

#[test]
fn the_wing_load_carries_the_chordwise_moment_of_hinge_load() {
    // Two independent sums of the same moments: the hot path (per node scalars, lever arms
    // as e2 moments -x f3') and the per-element vectors (y + x e1) x f of hinge_load.
    // Round-off of a few dozen terms of the parts' size: 1e-13 of the largest part. The
    // untwisted impulse form is summed in closed form over the span's static nodes, so it
    // is compared here unsplit (same nodes); the split span has its own test below.
    for (form, twist_deg, split_span, source) in [
        (
            AddedMassForm::SaneDickinson,
            0.0,
            true,
            PitchAxisSource::Scalar,
        ),
        (
            AddedMassForm::SaneDickinson,
            0.0,
            false,
            PitchAxisSource::Planform,
        ),
        (
            AddedMassForm::Impulse,
            0.0,
            false,
            PitchAxisSource::Planform,
        ),
        (AddedMassForm::Impulse, 25.0, false, PitchAxisSource::Scalar),
    ] {
        let o = AeroOptions {
            added_mass_form: form,
            twist_deg,
            split_span,
            pitch_axis_source: source,
            ..options()
        };
        let model = QuasiSteadyModel::new(&monarch_wing(), RHO, o).unwrap();
        for k in 0..12 {
            let (thorax, wing) = alternating(k, 0.0023);
            let wind = Vec3::new(0.2, 0.0, -0.1);
            let load = model.wing_load(&thorax, &wing, &wind);
            let h = model.hinge_load(&thorax, &wing, &wind);
            let scale = load.lift_moment.norm()
                + load.drag_moment.norm()
                + load.rotational_moment.norm()
                + load.added_mass_moment.norm()
                + load.rotational_drag_moment.norm();
            assert!(
                close(&load.moment, &h.moment, 1e-13 * scale),
                "{form:?} twist {twist_deg} k {k}: {} vs {}",
                load.moment,
                h.moment
            );
            assert!(close(&load.force, &h.force, 1e-13 * load.force.norm()));
            // The feathering moment is there: a sizeable e2 part.
            assert!(load.moment.y.abs() > 1e-3 * load.moment.norm());
            // And it stays affine in the accelerations (the lever arms depend on U only).
            let affine = model.wing_load_affine(&thorax, &wing, &wind);
            assert_eq!(affine.load, load);
            let mut moved = wing;
            moved.angular_acceleration += Vec3::new(2e4, -3e4, 1e4);
            let mut t2 = thorax;
            t2.angular_acceleration += Vec3::new(100.0, -200.0, 50.0);
            t2.acceleration += Vec3::new(3.0, -1.0, 2.0);
            let want = model.wing_load(&t2, &moved, &wind);
            let mut da = nalgebra::SVector::<f64, 9>::zeros();
            for c in 0..3 {
                da[c] = t2.acceleration[c] - thorax.acceleration[c];
                da[3 + c] = t2.angular_acceleration[c] - thorax.angular_acceleration[c];
                da[6 + c] = moved.angular_acceleration[c] - wing.angular_acceleration[c];
            }
            let m = load.moment + affine.d_moment_d_accel * da;
            let tol = 1e-10 * (want.moment.norm() + (want.moment - load.moment).norm());
            assert!(close(&m, &want.moment, tol), "affine moment k {k}");
        }
    }
}

#[test]
fn the_closed_form_added_mass_is_the_split_spans_integral() {
    // With the span split at the sign changes of U1, U3, the other terms are sampled at
    // the split nodes while the untwisted impulse-form added mass is summed in closed form
    // over the static nodes (planform moments). Its integrand is smooth, so both are
    // Gauss quadratures of one integral: they differ by the rules' error, which the static
    // rule's own change from n to 4n nodes bounds (4 times it, for the split rule's part).
    // Everything else agrees to round-off.
    let with = |added_mass: bool, nodes: usize| {
        let o = AeroOptions {
            added_mass,
            added_mass_form: AddedMassForm::Impulse,
            split_span: true,
            pitch_axis_source: PitchAxisSource::Planform,
            nodes,
            ..options()
        };
        QuasiSteadyModel::new(&monarch_wing(), RHO, o).unwrap()
    };
    let n0 = AeroOptions::default().nodes;
    let (on, off, fine) = (with(true, n0), with(false, n0), with(true, 4 * n0));
    let mut split_states = 0;
    for k in 0..12 {
        let (thorax, wing) = alternating(k, 0.0023);
        let wind = Vec3::new(0.2, 0.0, -0.1);
        let load = on.wing_load(&thorax, &wing, &wind);
        // The per-element sum on the split nodes, added mass alone.
        let h_am = on.hinge_load(&thorax, &wing, &wind).moment
            - off.hinge_load(&thorax, &wing, &wind).moment;
        let rest = load.moment - load.added_mass_moment;
        let h_rest = off.hinge_load(&thorax, &wing, &wind).moment;
        assert!(close(&rest, &h_rest, 1e-13 * rest.norm()), "k {k}");
        let rule_error = (load.added_mass_moment
            - fine.wing_load(&thorax, &wing, &wind).added_mass_moment)
            .norm();
        let diff = (load.added_mass_moment - h_am).norm();
        assert!(
            diff <= 4.0 * rule_error + 1e-13 * load.moment.norm(),
            "k {k}: {diff:e} against the rule's error {rule_error:e}"
        );
        if diff > 1e-13 * load.moment.norm() {
            split_states += 1;
        }
    }
    // The states do split the span (else the test proves nothing new).
    assert!(split_states > 0);
}

#[test]
fn the_planform_axis_is_the_scalar_one_at_a_constant_chord_fraction() {
    // A beta planform with the span axis at the fraction f of every chord: c_LE = f c, so
    // x0(r) = f at every station, and C_rot(r) c^2 = pi (0.75 c - f c) c = pi (0.75 - f) c^2,
    // the rotational drag's lever (c_LE^3 + |c_TE|^3 signs) = (f^3 - (1 - f)^3) c^3 / 3:
    // the two forms are the same sums in another order (1e-13 of the load).
    for f in [0.25, 0.5, 0.62] {
        let planform = WingPlanform::from_beta_spec(&danaus_morphology::BetaPlanform {
            span: 0.05,
            area: 6e-4,
            r1: 0.45,
            r2: 0.52,
            leading_edge_fraction: f,
        })
        .unwrap();
        let build = |source| {
            let o = AeroOptions {
                pitch_axis: f,
                pitch_axis_source: source,
                rotational_drag: true,
                ..AeroOptions::default()
            };
            QuasiSteadyModel::new(&planform, RHO, o).unwrap()
        };
        let (scalar, station) = (
            build(PitchAxisSource::Scalar),
            build(PitchAxisSource::Planform),
        );
        for k in 0..10 {
            let (thorax, w) = trajectory(WingSide::Right, 0.0031 * k as f64);
            let a = scalar.wing_load(&thorax, &w, &Vec3::zeros());
            let b = station.wing_load(&thorax, &w, &Vec3::zeros());
            for (x, y) in [
                (a.rotational, b.rotational),
                (a.rotational_drag, b.rotational_drag),
                (a.force, b.force),
                (a.moment, b.moment),
            ] {
                assert!(close(&x, &y, 1e-13 * a.force.norm().max(a.moment.norm())));
            }
        }
        // A scalar that contradicts the planform gives a different rotational force.
        let wrong = QuasiSteadyModel::new(
            &planform,
            RHO,
            AeroOptions {
                pitch_axis: 0.5 * f,
                ..AeroOptions::default()
            },
        )
        .unwrap();
        let (thorax, w) = trajectory(WingSide::Right, 0.004);
        let a = wrong.wing_load(&thorax, &w, &Vec3::zeros()).rotational;
        let b = station.wing_load(&thorax, &w, &Vec3::zeros()).rotational;
        assert!((a - b).norm() > 1e-3 * b.norm());
    }
}

#[test]
fn the_planform_axis_is_mirror_symmetric() {
    // The Monarch's axis is not at a constant fraction; the mirrored wing state (y -> -y)
    // gives the mirrored load: force (a, b, c) -> (a, -b, c), moment (a, b, c) -> (-a, b, -c).
    let o = AeroOptions {
        pitch_axis_source: PitchAxisSource::Planform,
        rotational_drag: true,
        ..options()
    };
    let model = QuasiSteadyModel::new(&monarch_wing(), RHO, o).unwrap();
    let m = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
    let thorax = ThoraxState {
        velocity: Vec3::new(1.0, 0.0, -0.3),
        angular_velocity: Vec3::new(0.0, 2.0, 0.0),
        acceleration: Vec3::new(0.5, 0.0, 1.0),
        angular_acceleration: Vec3::new(0.0, -20.0, 0.0),
        attitude: so3::exp(&Vec3::new(0.0, 0.3, 0.0)),
    };
    let q = so3::exp(&Vec3::new(0.4, 0.5, 0.1));
    let right = WingState {
        side: WingSide::Right,
        root: Vec3::new(0.0, 0.002, 0.0),
        attitude: q,
        angular_velocity: Vec3::new(25.0, 40.0, 5.0),
        angular_acceleration: Vec3::new(300.0, -800.0, 50.0),
    };
    let left = WingState {
        side: WingSide::Left,
        root: m * right.root,
        attitude: m * q * m,
        angular_velocity: Vec3::new(-25.0, 40.0, -5.0),
        angular_acceleration: Vec3::new(-300.0, -800.0, -50.0),
    };
    let (r, l) = (
        model.wing_load(&thorax, &right, &Vec3::zeros()),
        model.wing_load(&thorax, &left, &Vec3::zeros()),
    );
    let tol = 1e-13 * r.moment.norm();
    assert!(close(&r.force, &(m * l.force), 1e-13 * r.force.norm()));
    assert!(close(&r.moment, &(-(m * l.moment)), tol));
}

/// A periodic angle `a0 + a1 sin(w t + p) + a2 sin(2 w t + q)` with its two derivatives.
fn law(c: [f64; 5], w: f64, t: f64) -> [f64; 3] {
    let (s1, c1) = (w * t + c[3]).sin_cos();
    let (s2, c2) = (2.0 * w * t + c[4]).sin_cos();
    [
        c[0] + c[1] * s1 + c[2] * s2,
        w * (c[1] * c1 + 2.0 * c[2] * c2),
        -w * w * (c[1] * s1 + 4.0 * c[2] * s2),
    ]
}

/// A wing flapping, feathering and deviating periodically about a root that moves with
/// the thorax at constant velocity `v` relative to the air (thorax not turning).
fn periodic_state(side: WingSide, w: f64, t: f64, v: Vec3) -> (ThoraxState, WingState) {
    let a = [
        law([0.1, 1.0, 0.15, 0.0, 0.4], w, t),
        law([0.2, 0.6, 0.1, 1.3, 0.2], w, t),
        law([0.0, 0.15, 0.05, 0.7, -0.3], w, t),
    ];
    let angles = [0, 1, 2].map(|d| WingAngles::new(a[0][d], a[1][d], a[2][d]));
    let thorax = ThoraxState {
        velocity: v,
        ..ThoraxState::at_rest()
    };
    let sign = if side == WingSide::Right { 1.0 } else { -1.0 };
    let wing_state = WingState {
        side,
        root: Vec3::new(0.001, sign * 0.003, 0.0),
        attitude: wing::attitude(side, 0.44, &angles[0]),
        angular_velocity: wing::angular_velocity(side, &angles[0], &angles[1]),
        angular_acceleration: wing::angular_acceleration(side, &angles[0], &angles[1], &angles[2]),
    };
    (thorax, wing_state)
}

#[test]
fn the_impulse_form_has_zero_mean_force_moment_and_power() {
    // Kirchhoff: F = -dP/dt and, about a root at rest in the air, M = -dL/dt, with P, L
    // periodic; the power F.v + M.W = -dT/dt, T the fluid's kinetic energy, periodic also
    // when the root moves at constant velocity. With fixed nodes (no state-dependent split)
    // each node's impulse is a periodic function of time, so the means vanish up to the
    // time quadrature: the N-point trapezoid rule of a periodic analytic function, whose
    // error decays like the Fourier coefficients at harmonic N; the angle laws' composed
    // sines at amplitude <= 1.3 rad have coefficients ~ 1.3^N / N! at harmonic N, below
    // 1e-100 at N = 256. What is left is round-off: a few hundred operations per sample
    // (eps = 2.2e-16) and the sum of N terms of the peak's size, below 1e-12 of the peak.
    let w = TAU * 10.0;
    let n = 256;
    let period = TAU / w;
    for (side, velocity) in [
        (WingSide::Right, VelocityModel::Full),
        (WingSide::Left, VelocityModel::Full),
        (WingSide::Right, VelocityModel::FastFlapping),
    ] {
        let model = QuasiSteadyModel::new(
            &monarch_wing(),
            RHO,
            AeroOptions {
                added_mass: true,
                added_mass_form: AddedMassForm::Impulse,
                split_span: false,
                velocity,
                ..AeroOptions::default()
            },
        )
        .unwrap();
        for v in [Vec3::zeros(), Vec3::new(1.2, 0.3, -0.4)] {
            if velocity == VelocityModel::FastFlapping && v != Vec3::zeros() {
                continue;
            }
            let (mut force, mut moment, mut power) = (Vec3::zeros(), Vec3::zeros(), 0.0);
            let (mut peak_f, mut peak_m, mut peak_p) = (0.0f64, 0.0f64, 0.0f64);
            for k in 0..n {
                let t = period * k as f64 / n as f64;
                let (thorax, wing_state) = periodic_state(side, w, t, v);
                let load = model.wing_load(&thorax, &wing_state, &Vec3::zeros());
                let field = ChordVelocity::new(&thorax, &wing_state, &Vec3::zeros(), velocity);
                // Inertial frame (the thorax does not turn: R = I).
                let q = wing_state.attitude;
                let f = q * load.added_mass;
                let m = q * load.added_mass_moment;
                // The root's velocity relative to the air in F_i (spanwise part included).
                let v_root = q.transpose() * v;
                let p =
                    load.added_mass.dot(&v_root) + load.added_mass_moment.dot(&field.frame_rate);
                force += f;
                moment += m;
                power += p;
                peak_f = peak_f.max(f.norm());
                peak_m = peak_m.max(m.norm());
                peak_p = peak_p.max(p.abs());
            }
            let nf = n as f64;
            assert!(peak_f > 0.0 && peak_m > 0.0 && peak_p > 0.0);
            assert!(
                (power / nf).abs() <= 1e-12 * peak_p,
                "{side:?} {velocity:?} v {v}: mean power {} of peak {peak_p}",
                power / nf
            );
            assert!((force / nf).norm() <= 1e-12 * peak_f, "mean force");
            if v == Vec3::zeros() {
                assert!(
                    (moment / nf).norm() <= 1e-12 * peak_m,
                    "{side:?} {velocity:?}: mean moment {} of peak {peak_m}",
                    (moment / nf).norm()
                );
            }
        }
    }
}

#[test]
fn the_munk_moment_turns_a_translating_plate_broadside() {
    // A wing translating at constant velocity at incidence alpha, not rotating: no force
    // (the impulse is constant), and the moment about the mid-chord line is the Munk moment
    // m_a U1 U3 per unit span (Newman 1977, eq. 4.171 for a plate), which turns the normal
    // towards the flow. The moment about the root adds the mid-chord lever of a zero force.
    let model = QuasiSteadyModel::new(
        &monarch_wing(),
        RHO,
        AeroOptions {
            added_mass: true,
            added_mass_form: AddedMassForm::Impulse,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    let alpha: f64 = 0.3;
    let speed = 2.0;
    let thorax = ThoraxState {
        velocity: Vec3::new(speed * alpha.cos(), 0.0, speed * alpha.sin()),
        ..ThoraxState::at_rest()
    };
    let wing_state = WingState {
        side: WingSide::Right,
        root: Vec3::zeros(),
        attitude: Mat3::identity(),
        angular_velocity: Vec3::zeros(),
        angular_acceleration: Vec3::zeros(),
    };
    let load = model.wing_load(&thorax, &wing_state, &Vec3::zeros());
    assert!(load.added_mass.norm() < 1e-18);
    // int c^2 dr by an independent composite rule (both exact for the degree-12 c^2).
    let int_c2 = monarch_integral(0, 2);
    let want = 0.25 * PI * RHO * int_c2 * (speed * alpha.cos()) * (speed * alpha.sin());
    assert!(
        (load.added_mass_moment.y - want).abs() < 1e-12 * want,
        "{} vs {want}",
        load.added_mass_moment.y
    );
    assert!(load.added_mass_moment.x.abs() < 1e-12 * want);
    assert!(want > 0.0);
}
