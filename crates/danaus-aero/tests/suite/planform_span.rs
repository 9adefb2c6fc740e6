//! The span quadrature on piecewise planforms: only where the planform exists (a root
//! offset), split at its breakpoints (geometric instead of algebraic convergence), and a
//! contour's single-point tip accepted (its chord there is zero, not round-off below it).

use super::common::*;
use danaus_aero::{AeroOptions, QuasiSteadyModel, SpanQuadrature, ThoraxState, WingState};
use danaus_lie::{Vec3, WingAngles, WingSide, wing};
use danaus_morphology::{ContourPlanform, MeasuredPlanform, WingPlanform};

/// A measured wing starting 1 cm out from the hinge (a root offset), with a pointed tip.
fn offset_wing() -> WingPlanform {
    WingPlanform::from_measured(&MeasuredPlanform {
        r: vec![0.01, 0.02, 0.03, 0.04, 0.05],
        leading_edge: vec![0.004, 0.007, 0.008, 0.006, 0.001],
        trailing_edge: vec![-0.006, -0.012, -0.013, -0.009, -0.001],
    })
    .unwrap()
}

fn flapping() -> (ThoraxState, WingState) {
    let a = WingAngles::new(0.3, 0.5, 0.05);
    let r = WingAngles::new(-40.0, 25.0, 3.0);
    let acc = WingAngles::new(-800.0, 300.0, 40.0);
    let thorax = ThoraxState {
        velocity: Vec3::new(1.5, 0.0, -0.3),
        ..ThoraxState::at_rest()
    };
    let w = WingState {
        side: WingSide::Right,
        root: Vec3::new(0.0, 0.002, 0.0),
        attitude: wing::attitude(WingSide::Right, 0.4, &a),
        angular_velocity: wing::angular_velocity(WingSide::Right, &a, &r),
        angular_acceleration: wing::angular_acceleration(WingSide::Right, &a, &r, &acc),
    };
    (thorax, w)
}

#[test]
fn a_root_offset_is_integrated_only_where_the_wing_is() {
    // The blade elements' chord integrals are the planform's moments of area (eq. 14),
    // exact for the measured planform's piecewise cubics: with the span cut at the
    // stations, the 2..n-node rules on each cubic piece integrate r^k c exactly for
    // k + 3 <= 2 n - 1, so to round-off (1e-13). Before, the rule ran from the hinge with
    // the end cubic extrapolated below the first station.
    let planform = offset_wing();
    assert_eq!(planform.chord(0.005), 0.0);
    assert_eq!(planform.root_offset(), 0.01);
    for (split_planform, nodes) in [(true, 12), (false, 40)] {
        let model = QuasiSteadyModel::new(
            &planform,
            RHO,
            AeroOptions {
                split_planform,
                nodes,
                ..AeroOptions::default()
            },
        )
        .unwrap();
        let e = model.elements();
        assert!(e.elements().iter().all(|e| e.r > 0.01 && e.r < 0.05));
        for k in 0..3 {
            let exact = planform.area_moment(k as u32);
            // The single rule over [r0, l] sees the stations' kinks: about 1e-5 at 40 nodes
            // (second-order convergence, the test below); split, round-off.
            let tol = if split_planform { 1e-13 } else { 1e-4 };
            assert!(
                (e.area_moment(k) - exact).abs() < tol * exact,
                "split {split_planform} k {k}: {} vs {exact}",
                e.area_moment(k)
            );
        }
    }
    // The as-run equal stations also start at the root offset and end at the tip.
    let stations = QuasiSteadyModel::new(
        &planform,
        RHO,
        AeroOptions {
            span_quadrature: SpanQuadrature::EqualStations,
            nodes: 5,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    let r: Vec<f64> = stations.elements().elements().iter().map(|e| e.r).collect();
    assert_eq!(r, vec![0.01, 0.02, 0.03, 0.04, 0.05]);
}

#[test]
fn a_single_point_tip_is_a_zero_chord_not_a_negative_one() {
    // Leading and trailing edges meet at one tip vertex (0.06, 0.0015); each edge's
    // interpolation to it rounds, and c_LE(l) - c_TE(l) comes out at -1.7e-18: the chord
    // there is now zero (it was refused as negative), and the as-run rule (which samples
    // the tip) builds.
    let planform = WingPlanform::from_contour(&ContourPlanform {
        points: vec![
            [0.0, 0.003],
            [0.0213, 0.0091],
            [0.0417, 0.0083],
            [0.06, 0.0015],
            [0.0391, -0.0177],
            [0.0173, -0.0201],
            [0.0, -0.009],
        ],
    })
    .unwrap();
    let raw = planform.leading_edge(0.06) - planform.trailing_edge(0.06);
    assert!(raw < 0.0 && raw > -1e-17, "{raw}");
    // Round-off below zero, within 16 eps of the largest edge value
    // (danaus_morphology::CHORD_ROUND_OFF), is a zero chord.
    assert!(-raw < danaus_morphology::CHORD_ROUND_OFF * 0.0201);
    assert_eq!(planform.chord(0.06), 0.0);
    let model = QuasiSteadyModel::new(
        &planform,
        RHO,
        AeroOptions {
            span_quadrature: SpanQuadrature::EqualStations,
            nodes: 50,
            ..AeroOptions::default()
        },
    );
    let model = model.expect("the tip's chord is zero");
    assert_eq!(model.elements().elements().last().unwrap().chord, 0.0);
}

/// The relative force error of a `nodes` model against the reference.
fn error(planform: &WingPlanform, split_planform: bool, nodes: usize, want: &Vec3) -> f64 {
    let model = QuasiSteadyModel::new(
        planform,
        RHO,
        AeroOptions {
            split_planform,
            nodes,
            ..AeroOptions::default()
        },
    )
    .unwrap();
    let (thorax, w) = flapping();
    let got = model.wing_load(&thorax, &w, &Vec3::zeros()).force;
    (got - want).norm() / want.norm()
}

/// The least-squares slope of `log e` against `log n`: the algebraic convergence order.
fn order(samples: &[(usize, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = samples
        .iter()
        .map(|&(n, e)| ((n as f64).ln(), e.ln()))
        .collect();
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / m, sy / m);
    let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    -num / den
}

#[test]
fn splitting_at_the_breakpoints_restores_geometric_convergence() {
    // A contour (kinks in c(r) at its vertices) and a measured planform (c'' jumps at its
    // stations). A Gauss rule over a function whose k-th derivative jumps converges like
    // n^-(k+1) (Trefethen 2008, SIAM Review 50, theorem 5.1): order about 2 for the
    // contour's kinks, 3 for the cubics' curvature jumps. Split at the breakpoints, every
    // piece is analytic (the integrand is smooth in r away from the sign changes of U,
    // which the state split handles), so the error falls geometrically to round-off.
    // The reference: split, 64 nodes per unit of the allocation (converged to round-off,
    // as the split rows below show).
    let contour = WingPlanform::from_contour(&ContourPlanform {
        points: vec![
            [0.0, 0.002],
            [0.012, 0.006],
            [0.027, 0.0085],
            [0.043, 0.006],
            [0.05, 0.0],
            [0.041, -0.011],
            [0.022, -0.014],
            [0.007, -0.008],
            [0.0, -0.004],
        ],
    })
    .unwrap();
    for (planform, low, high) in [(contour, 1.5, 3.0), (offset_wing(), 2.0, 4.5)] {
        let (thorax, w) = flapping();
        let reference = QuasiSteadyModel::new(
            &planform,
            RHO,
            AeroOptions {
                nodes: 256,
                ..AeroOptions::default()
            },
        )
        .unwrap()
        .wing_load(&thorax, &w, &Vec3::zeros())
        .force;
        let nodes = [8usize, 12, 16, 24, 32, 48, 64];
        let single: Vec<(usize, f64)> = nodes
            .iter()
            .map(|&n| (n, error(&planform, false, n, &reference)))
            .collect();
        let split: Vec<(usize, f64)> = nodes
            .iter()
            .map(|&n| (n, error(&planform, true, n, &reference)))
            .collect();
        let p = order(&single);
        eprintln!("single rule: order {p:.2}, errors {single:?}; split: {split:?}");
        assert!(
            p > low && p < high,
            "single-rule order {p} outside ({low}, {high})"
        );
        // Split: each piece's rule converges geometrically in its node count (which grows
        // with `nodes` in steps, the shortest pieces last: the error falls in steps too);
        // at 64 nodes it is below 1e-11, where the single rule's n^-2 is at 1e-5.
        assert!(split[6].1 < 1e-11, "{split:?}");
        assert!(split[6].1 < 1e-6 * single[6].1);
        assert!(split[6].1 < 1e-4 * split[0].1);
    }
}
