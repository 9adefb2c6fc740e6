//! The first-principles coefficients (Helmbold lift slope, Polhamus suction analogy): the
//! small-angle slope by finite differences, the high- and low-aspect-ratio limits, no lift
//! broadside, the flat plate's symmetry, the fitted-range warnings, and the model built on
//! a resolved wing.

use danaus_aero::coefficients::{helmbold_lift_slope, mean_tip_speed, wing_reynolds_number};
use danaus_aero::{
    AeroError, AeroOptions, CoefficientModel, FittedRange, ForceCoefficients, LiftingLineSuction,
    ProfileDrag, QuasiSteadyModel, SaneDickinson,
};
use danaus_morphology::{Insect, WingPlanform};
use std::f64::consts::{FRAC_PI_2, PI};

fn model(ar: f64) -> LiftingLineSuction {
    LiftingLineSuction {
        aspect_ratio: Some(ar),
        reynolds: Some(1000.0),
        ..Default::default()
    }
}

#[test]
fn small_angle_slope_is_the_lifting_line_slope() {
    // Central differences of C_L at 0 cancel the K_v alpha^2 term; the rest is
    // K_p (1 - O(h^2)): with h = 1e-4 the error is below 2 K_p h^2 plus round-off
    // 1e-16 / h.
    for ar in [0.5, 1.0, 2.24, 3.0, 6.0, 20.0] {
        let m = model(ar);
        let h = 1e-4;
        let slope = (m.lift(h) - m.lift(-h)) / (2.0 * h);
        // Helmbold in the form 2 pi AR / (2 + sqrt(AR^2 + 4)) for a0 = 2 pi.
        let kp = 2.0 * PI * ar / (2.0 + (ar * ar + 4.0).sqrt());
        assert!(
            (slope - kp).abs() <= 2.0 * kp * h * h + 1e-11,
            "{ar}: {slope} vs {kp}"
        );
        assert!((m.potential_lift_slope() - kp).abs() <= 1e-14 * kp);
    }
}

#[test]
fn aspect_ratio_limits_are_two_pi_and_jones() {
    // K_p = 2 pi (1 - 2 / AR + O(AR^-2)) at large AR, pi AR / 2 (1 - AR / 4 + ...) at small.
    for ar in [1e3, 1e4, 1e5, 1e6] {
        let kp = helmbold_lift_slope(ar, 2.0 * PI);
        assert!(
            ((2.0 * PI - kp) * ar / (4.0 * PI) - 1.0).abs() < 4.0 / ar,
            "{ar}"
        );
    }
    for ar in [1e-3, 1e-4, 1e-5] {
        let kp = helmbold_lift_slope(ar, 2.0 * PI);
        assert!((kp / (PI * ar / 2.0) - 1.0).abs() < ar / 2.0, "{ar}");
    }
}

#[test]
fn no_lift_broadside_and_flat_plate_symmetry() {
    for ar in [1.0, 3.0, 8.0] {
        let m = model(ar);
        assert!(m.lift(FRAC_PI_2).abs() <= 1e-15 * m.vortex_lift);
        assert!((m.drag(FRAC_PI_2) - (m.vortex_lift + m.zero_lift_drag())).abs() < 1e-14);
        assert_eq!(m.drag(0.0), m.zero_lift_drag());
        // The resultant pressure force is normal to the plate: (C_D - C_D0) / C_L = tan a.
        for k in 1..18 {
            let a = (5.0 * k as f64).to_radians();
            assert!(((m.drag(a) - m.zero_lift_drag()) / m.lift(a) - a.tan()).abs() < 1e-12);
        }
        // Through the folded angle: lift odd in each velocity component, drag even.
        for (u1, u3) in [(1.0, 0.3), (0.4, 2.0), (2.0, 0.01)] {
            let (l, d) = m.signed(u1, u3);
            assert_eq!(m.signed(u1, -u3), (-l, d));
            assert_eq!(m.signed(-u1, u3), (-l, d));
            assert_eq!(m.signed(-u1, -u3), (l, d));
        }
    }
    // The zero-lift drag: Ellington's insect-wing correlation by default, Blasius' laminar
    // friction on both faces of a thin plate on request, both `k / sqrt(Re)`.
    let m = model(3.0);
    assert!((m.zero_lift_drag() - 7.0 / 1000f64.sqrt()).abs() < 1e-15);
    let plate = LiftingLineSuction {
        profile_drag: ProfileDrag::LaminarPlate,
        ..m
    };
    assert!((plate.zero_lift_drag() - 2.0 * 1.328 / 1000f64.sqrt()).abs() < 1e-15);
    assert_eq!(plate.lift(0.7), m.lift(0.7));
}

fn fruit_fly() -> Insect {
    Insect::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/species/fruit_fly.toml"
    )))
    .unwrap()
}

#[test]
fn fitted_models_report_their_range_and_warn_outside() {
    let sd = CoefficientModel::SaneDickinson(SaneDickinson::default());
    assert_eq!(sd.fitted_range(), Some(FittedRange::ROBOTIC_FRUIT_FLY));
    assert_eq!(
        CoefficientModel::LiftingLine(model(3.0)).fitted_range(),
        None
    );
    let o = AeroOptions::default();
    // The fruit fly's own wing at Re 150 is inside; the Monarch's wing is not.
    let fly = fruit_fly();
    assert!(o.fitted_range_warning(fly.wing(), 150.0).is_none());
    let monarch = Insect::monarch();
    let w = o.fitted_range_warning(monarch.wing(), 3000.0).unwrap();
    assert!(w.contains("Re 3000") && !w.contains('\n'), "{w}");
    // Ellington's Reynolds number from the mean tip speed.
    let u = mean_tip_speed(0.05, 2.0, 10.0);
    assert_eq!(u, 2.0 * 2.0 * 10.0 * 0.05);
    let re = wing_reynolds_number(monarch.wing(), u, 1.5e-5);
    assert!((re - u * monarch.wing().mean_chord() / 1.5e-5).abs() < 1e-9);
}

#[test]
fn a_model_is_built_only_from_a_resolved_wing() {
    let planform: WingPlanform = Insect::monarch().wing().clone();
    let mut options = AeroOptions {
        coefficients: CoefficientModel::LiftingLine(LiftingLineSuction::default()),
        ..AeroOptions::default()
    };
    assert!(matches!(
        QuasiSteadyModel::new(&planform, 1.225, options.clone()),
        Err(AeroError::Unresolved {
            field: "coefficients.aspect_ratio",
            ..
        })
    ));
    options = options.resolved_for_wing(&planform, 2000.0);
    let CoefficientModel::LiftingLine(m) = options.coefficients else {
        panic!("still the lifting-line model")
    };
    assert_eq!(m.aspect_ratio, Some(planform.aspect_ratio()));
    assert_eq!(m.reynolds, Some(2000.0));
    // An explicit value is kept.
    let explicit = AeroOptions {
        coefficients: CoefficientModel::LiftingLine(model(5.0)),
        ..AeroOptions::default()
    }
    .resolved_for_wing(&planform, 2000.0);
    assert_eq!(
        explicit.coefficients,
        CoefficientModel::LiftingLine(model(5.0))
    );
    let built = QuasiSteadyModel::new(&planform, 1.225, options).unwrap();
    assert!(built.coefficients().lift(0.3) > 0.0);
}
