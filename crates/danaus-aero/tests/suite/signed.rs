//! Coefficient tables over the signed angle of attack (cambered wings): a table with a flat
//! plate's symmetries gives the folded model's load; a cambered table lifts at zero angle
//! of attack as its closed form says.

use danaus_aero::{
    AeroOptions, BermanWang, CoefficientModel, ForceCoefficients, QuasiSteadyModel,
    SignedTabulated, Tabulated, ThoraxState, WingState,
};
use danaus_lie::so3;
use danaus_lie::{Mat3, Vec3, WingSide};
use danaus_morphology::Insect;

fn model(coefficients: CoefficientModel) -> QuasiSteadyModel {
    let monarch = Insect::monarch();
    let options = AeroOptions {
        coefficients,
        ..Default::default()
    };
    QuasiSteadyModel::new(monarch.wing(), monarch.air_density, options).unwrap()
}

/// Flapping, feathering and deviating wings on a pitched, climbing thorax: every chord's
/// flow lies in some quadrant of (U1, U3) somewhere in the sample.
fn states() -> Vec<(ThoraxState, WingState)> {
    let monarch = Insect::monarch();
    (0..12)
        .map(|k| {
            let t = k as f64 / 12.0 * std::f64::consts::TAU;
            let thorax = ThoraxState {
                attitude: so3::exp(&Vec3::new(0.0, 0.3, 0.0)),
                velocity: Vec3::new(1.0, 0.0, -0.3),
                angular_velocity: Vec3::new(0.0, 2.0, 0.0),
                ..ThoraxState::at_rest()
            };
            let wing = WingState {
                side: if k % 2 == 0 {
                    WingSide::Right
                } else {
                    WingSide::Left
                },
                root: monarch.right_wing_root(),
                attitude: so3::exp(&Vec3::new(0.8 * t.sin(), 0.6 * t.cos(), 0.1)),
                angular_velocity: Vec3::new(30.0 * t.cos(), -40.0 * t.sin(), 3.0),
                angular_acceleration: Vec3::new(-200.0 * t.sin(), -300.0 * t.cos(), 0.0),
            };
            (thorax, wing)
        })
        .collect()
}

#[test]
fn a_table_with_flat_plate_symmetries_gives_the_folded_load() {
    let bw = BermanWang::HAWKMOTH;
    let deg = |k: i32| (k as f64).to_radians();
    // The folded curve on whole degrees 0..=90, and the signed one on -180..=180 with
    // C_L(-a) = -C_L(a), C_L(180 - a) = -C_L(a), C_D even: B&W's C_T sin 2a and
    // C_D(0) cos^2 a + C_D(pi/2) sin^2 a are exactly that, evaluated at the signed angle.
    let folded = Tabulated {
        alpha_deg: (0..=90).map(f64::from).collect(),
        lift: (0..=90).map(|k| bw.lift(deg(k))).collect(),
        drag: (0..=90).map(|k| bw.drag(deg(k))).collect(),
    };
    let signed = SignedTabulated {
        alpha_deg: (-180..=180).map(f64::from).collect(),
        lift: (-180..=180).map(|k| bw.lift(deg(k))).collect(),
        drag: (-180..=180).map(|k| bw.drag(deg(k))).collect(),
    };
    let a = model(CoefficientModel::Tabulated(folded));
    let b = model(CoefficientModel::SignedTabulated(signed));
    for (thorax, wing) in states() {
        let la = a.wing_load(&thorax, &wing, &Vec3::zeros());
        let lb = b.wing_load(&thorax, &wing, &Vec3::zeros());
        // Both interpolate the same nodes linearly (the signed grid is the folded one
        // reflected), so they differ by round-off in the angle only: 1e-12 relative.
        let scale = la.force.norm() + la.moment.norm() / 0.05;
        assert!(
            (la.force - lb.force).norm() < 1e-12 * scale,
            "{la:?}\n{lb:?}"
        );
        assert!((la.moment - lb.moment).norm() < 1e-12 * scale * 0.05);
        // The per-element path (spanwise) agrees with the hot path for the signed model.
        let d = b.spanwise(&thorax, &wing, &Vec3::zeros());
        let sum: Vec3 = d.elements.iter().map(|e| e.weight * e.force()).sum();
        assert!((sum - lb.force).norm() < 1e-12 * scale);
    }
}

#[test]
fn a_cambered_section_lifts_at_zero_angle_of_attack() {
    // Pure forward translation of a flat wing: U = (V, 0, 0) at every chord, alpha_s = 0.
    let (c_l0, c_d0, v) = (0.3, 0.1, 1.5);
    let camber = SignedTabulated {
        alpha_deg: vec![-180.0, 0.0, 180.0],
        lift: vec![c_l0, c_l0, c_l0],
        drag: vec![c_d0, c_d0, c_d0],
    };
    let m = model(CoefficientModel::SignedTabulated(camber));
    let monarch = Insect::monarch();
    let thorax = ThoraxState {
        velocity: Vec3::new(v, 0.0, 0.0),
        ..ThoraxState::at_rest()
    };
    let wing = WingState {
        side: WingSide::Right,
        root: monarch.right_wing_root(),
        attitude: Mat3::identity(),
        angular_velocity: Vec3::zeros(),
        angular_acceleration: Vec3::zeros(),
    };
    let load = m.wing_load(&thorax, &wing, &Vec3::zeros());
    // Lift C_L q (e2 x U) = -(1/2) rho S V^2 C_L e3, drag -(1/2) rho S V^2 C_D e1: exact
    // up to the quadrature of S (the default rule integrates the degree-6 chord exactly).
    let k = 0.5 * monarch.air_density * monarch.wing().area() * v * v;
    assert!((load.lift - Vec3::new(0.0, 0.0, -k * c_l0)).norm() < 1e-13 * k);
    assert!((load.drag - Vec3::new(-k * c_d0, 0.0, 0.0)).norm() < 1e-13 * k);
    // The folded models give no lift there: sgn(U1 U3) = 0.
    let flat = model(CoefficientModel::default()).wing_load(&thorax, &wing, &Vec3::zeros());
    assert_eq!(flat.lift, Vec3::zeros());
}

#[test]
fn signed_tables_read_from_toml_and_must_cover_the_circle() {
    let o: AeroOptions = toml::from_str(
        "[coefficients]\nmodel = \"signed-tabulated\"\nalpha_deg = [-180.0, 180.0]\n\
         lift = [0.0, 0.0]\ndrag = [1.0, 1.0]\n",
    )
    .unwrap();
    o.validate().unwrap();
    let short = SignedTabulated {
        alpha_deg: vec![0.0, 180.0],
        lift: vec![0.0, 0.0],
        drag: vec![1.0, 1.0],
    };
    assert!(short.validate().is_err());
    let short = SignedTabulated {
        alpha_deg: vec![-180.0, 90.0],
        ..short
    };
    assert!(short.validate().is_err());
}
