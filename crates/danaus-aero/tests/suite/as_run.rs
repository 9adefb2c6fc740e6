//! The paper as its authors ran it: each option changes the load exactly as its formula
//! says (closed forms and hand-computed cases), and the defaults stay the paper's text.

use super::common::*;
use danaus_aero::{
    AeroOptions, BladeElements, ChordVelocity, QuasiSteadyModel, SpanQuadrature, ThoraxState,
    VelocityModel, WingState,
};
use danaus_lie::so3::Axis;
use danaus_lie::{Mat3, Vec3, WingSide, so3};
use danaus_test_support::richardson;

/// `w x e2 = (-w3, 0, w1)`, by hand.
fn cross_e2(w: &Vec3) -> Vec3 {
    Vec3::new(-w.z, 0.0, w.x)
}

#[test]
fn rotational_force_off_removes_exactly_that_term() {
    let on = QuasiSteadyModel::new(&monarch_wing(), RHO, AeroOptions::default()).unwrap();
    let off_options = AeroOptions {
        rotational_force: false,
        ..AeroOptions::default()
    };
    let off = QuasiSteadyModel::new(&monarch_wing(), RHO, off_options).unwrap();
    let mut seen = 0;
    for k in 0..30 {
        let (thorax, wing) = alternating(k, 0.0023);
        let wind = Vec3::new(0.2, 0.0, -0.1);
        let a = on.wing_load_affine(&thorax, &wing, &wind);
        let b = off.wing_load_affine(&thorax, &wing, &wind);
        // Same nodes, same lift and drag to the bit; no rotational force or moment.
        assert_eq!((a.load.lift, a.load.drag), (b.load.lift, b.load.drag));
        assert_eq!(
            (a.load.lift_moment, a.load.drag_moment),
            (b.load.lift_moment, b.load.drag_moment)
        );
        assert_eq!(b.load.rotational, Vec3::zeros());
        assert_eq!(b.load.rotational_moment, Vec3::zeros());
        // Only the rotational force depends on the accelerations (no added mass here).
        assert_eq!(b.d_force_d_accel.norm(), 0.0);
        assert_eq!(b.load.force, b.load.lift + b.load.drag);
        if a.load.rotational.norm() > 0.0 {
            seen += 1;
        }
    }
    assert!(
        seen > 20,
        "the default does have a rotational force ({seen})"
    );
}

#[test]
fn eq18_as_printed_uses_q_omega_and_its_exact_rate() {
    for side in [WingSide::Right, WingSide::Left] {
        let s = if side == WingSide::Right { 1.0 } else { -1.0 };
        for k in 0..12 {
            let t = 0.0031 * k as f64;
            let (thorax, wing) = trajectory(side, t);
            let wind = Vec3::new(0.1, 0.2, 0.0);
            let printed = ChordVelocity::new(&thorax, &wing, &wind, VelocityModel::FullAsPrinted);
            let fixed = ChordVelocity::new(&thorax, &wing, &wind, VelocityModel::Full);
            // The span term by hand: s (Q Omega + Omega_i) x e2 vs s (Q^T Omega + Omega_i) x e2.
            let (q, omega, omega_i) = (
                wing.attitude,
                thorax.angular_velocity,
                wing.angular_velocity,
            );
            let want = s * cross_e2(&(q * omega + omega_i));
            assert!(close(&printed.u1, &want, 1e-14 * want.norm()));
            let want_fixed = s * cross_e2(&(q.transpose() * omega + omega_i));
            assert!(close(&fixed.u1, &want_fixed, 1e-14 * want_fixed.norm()));
            // The root term is the same; the two differ since Q is not symmetric here.
            assert_eq!(printed.u0, fixed.u0);
            assert!((printed.u1 - fixed.u1).norm() > 1e-3 * fixed.u1.norm());
            // Its rate is the exact derivative of that expression along the trajectory:
            // Richardson-extrapolated central differences (O(h^4), h = 1e-4: truncation
            // ~1e-12 of the O(1e4) rates, round-off ~1e-12 / 1e-4 of the O(1) values).
            let u1_at = |t: f64| {
                let (th, w) = trajectory(side, t);
                ChordVelocity::new(&th, &w, &wind, VelocityModel::FullAsPrinted).u1
            };
            let fd = richardson(|h| (u1_at(t + h) - u1_at(t - h)) * (0.5 / h), 1e-4);
            assert!(
                close(&printed.u1_dot, &fd, 1e-7 * printed.u1_dot.norm()),
                "{side:?} k={k}: {} vs {fd}",
                printed.u1_dot
            );
        }
    }
    // Q = I: the printed and the corrected equation coincide.
    let (thorax, mut wing) = trajectory(WingSide::Right, 0.01);
    wing.attitude = Mat3::identity();
    let a = ChordVelocity::new(&thorax, &wing, &Vec3::zeros(), VelocityModel::FullAsPrinted);
    let b = ChordVelocity::new(&thorax, &wing, &Vec3::zeros(), VelocityModel::Full);
    assert!(close(&a.u1, &b.u1, 1e-15 * b.u1.norm()));
}

#[test]
fn equal_stations_are_the_authors_plain_sum() {
    // 50 stations from the root to the tip, both included, each weighted by l/49.
    let l = 0.06;
    let b = BladeElements::equal_stations(l, 50, |r| 0.01 + 0.2 * r).unwrap();
    let e = b.elements();
    assert_eq!(e.len(), 50);
    assert_eq!((e[0].r, e[49].r), (0.0, l));
    assert!(e.iter().all(|e| e.weight == l / 49.0));
    assert!(BladeElements::equal_stations(l, 1, |_| 1.0).is_err());

    // Fast flapping with a constant wing rotation: alpha is the same at every
    // station and each force density is proportional to r^2 c(r), its moment to r^3 c(r).
    // For c = a + b r the plain sum has the closed form
    // h^3 (a S2 + b h S3) with S2 = sum k^2 = m(m+1)(2m+1)/6, S3 = (m(m+1)/2)^2, m = n - 1,
    // against the integral l^3 (a/3 + b l/4) that the (exact) Gauss rule gives.
    let (a_c, b_c) = (0.01, 0.2);
    let chord = move |r: f64| a_c + b_c * r;
    let gauss = QuasiSteadyModel::from_chord(
        l,
        chord,
        RHO,
        AeroOptions {
            velocity: VelocityModel::FastFlapping,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    for n in [2usize, 7, 50] {
        let plain = QuasiSteadyModel::from_chord(
            l,
            chord,
            RHO,
            AeroOptions {
                velocity: VelocityModel::FastFlapping,
                span_quadrature: SpanQuadrature::EqualStations,
                nodes: n,
                ..AeroOptions::default()
            },
        )
        .unwrap();
        let (m, h) = ((n - 1) as f64, l / (n - 1) as f64);
        let s2 = m * (m + 1.0) * (2.0 * m + 1.0) / 6.0;
        let s3 = (m * (m + 1.0) / 2.0).powi(2);
        let s4 = m * (m + 1.0) * (2.0 * m + 1.0) * (3.0 * m * m + 3.0 * m - 1.0) / 30.0;
        let force_ratio =
            h.powi(3) * (a_c * s2 + b_c * h * s3) / (l.powi(3) * (a_c / 3.0 + b_c * l / 4.0));
        let moment_ratio =
            h.powi(4) * (a_c * s3 + b_c * h * s4) / (l.powi(4) * (a_c / 4.0 + b_c * l / 5.0));
        let wing = WingState {
            side: WingSide::Right,
            root: Vec3::zeros(),
            attitude: so3::exp_axis(Axis::Y, 0.3),
            // U = r (10, 0, 25): alpha = atan(2.5) at every station, lift and drag both on.
            angular_velocity: Vec3::new(25.0, 0.0, -10.0),
            angular_acceleration: Vec3::zeros(),
        };
        let thorax = ThoraxState::at_rest();
        let p = plain.wing_load(&thorax, &wing, &Vec3::zeros());
        let g = gauss.wing_load(&thorax, &wing, &Vec3::zeros());
        // Round-off of n terms: 1e-13 relative.
        assert!(
            close(&p.lift, &(force_ratio * g.lift), 1e-13 * g.lift.norm()),
            "n={n}"
        );
        assert!(
            close(&p.drag, &(force_ratio * g.drag), 1e-13 * g.drag.norm()),
            "n={n}"
        );
        assert!(
            close(
                &p.lift_moment,
                &(moment_ratio * g.lift_moment),
                1e-13 * g.lift_moment.norm()
            ),
            "n={n}"
        );
        // First order: the plain sum overshoots by about f(l) h / 2, here (n=50) ~4%.
        assert!(force_ratio > 1.0);
    }
}
