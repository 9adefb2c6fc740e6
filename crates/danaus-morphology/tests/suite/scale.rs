//! The admissible scale of a planform (a contour scaled by 1e150 or 1e-150 gave NaN
//! moments and was accepted), and a measured planform's root offset (the chord is zero
//! between the hinge and the first station, as the moments assume).

use std::path::PathBuf;

use danaus_morphology::{
    ContourPlanform, Insect, MAX_LENGTH, MIN_LENGTH, MeasuredPlanform, MorphologyError,
    PlanformSpec, WingPlanform,
};

fn monarch_contour() -> ContourPlanform {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/species/monarch_contour.toml");
    let insect = Insect::load(&path).unwrap();
    let PlanformSpec::Contour(c) = insect.wing().spec() else {
        panic!("not a contour")
    };
    c.clone()
}

fn scaled(c: &ContourPlanform, k: f64) -> ContourPlanform {
    ContourPlanform {
        points: c.points.iter().map(|p| [k * p[0], k * p[1]]).collect(),
    }
}

#[test]
fn a_contour_scaled_out_of_range_is_refused_naming_the_points() {
    let c = monarch_contour();
    for k in [1e150, 1e-150] {
        let e = WingPlanform::from_contour(&scaled(&c, k)).unwrap_err();
        match &e {
            MorphologyError::OutOfRange { field, .. } => {
                assert!(field.starts_with("points"), "{e}")
            }
            other => panic!("{other}"),
        }
        // The one-line message names the key and the admissible range.
        let text = e.to_string();
        assert!(text.contains("points") && text.contains("1e60"), "{text}");
    }
}

#[test]
fn within_the_range_the_moments_scale_as_their_dimensions() {
    // Scaling every length by k multiplies S_k (m^(k+2)) by k^(k+2), the plate inertia of a
    // given mass (kg m^2) by k^2 and leaves the radii r~_k unchanged: at the ends of the
    // range (k = 1e55 and 1e-55 with a 6 cm span, l^5 within 1e-300..1e300) all finite and
    // within the round-off of a power of k (a few ulp per product: 1e-13).
    let c = monarch_contour();
    let base = WingPlanform::from_contour(&c).unwrap();
    for k in [1e55f64, 1e-55] {
        let w = WingPlanform::from_contour(&scaled(&c, k)).unwrap();
        let p = w.parameters();
        let q = base.parameters();
        for j in 0..3 {
            let want = q.area_moments[j] * k.powi(j as i32 + 3);
            assert!(
                ((p.area_moments[j] - want) / want).abs() < 1e-13,
                "k {k} S_{}",
                j + 1
            );
            assert!((p.r[j] - q.r[j]).abs() < 1e-13);
        }
        assert!((p.virtual_mass - q.virtual_mass).abs() < 1e-13 * q.virtual_mass);
        let (ji, jb) = (w.plate_inertia(2.5e-5), base.plate_inertia(2.5e-5));
        assert!(ji.iter().all(|x| x.is_finite()));
        assert!(((ji[(0, 0)] / (k * k) - jb[(0, 0)]) / jb[(0, 0)]).abs() < 1e-13);
    }
    assert!(MIN_LENGTH.powi(5) > f64::MIN_POSITIVE && MAX_LENGTH.powi(5) < f64::MAX);
}

#[test]
fn a_measured_planform_has_no_chord_before_its_first_station() {
    let w = WingPlanform::from_measured(&MeasuredPlanform {
        r: vec![0.01, 0.02, 0.04, 0.05],
        leading_edge: vec![0.004, 0.007, 0.006, 0.001],
        trailing_edge: vec![-0.006, -0.012, -0.009, -0.001],
    })
    .unwrap();
    for r in [0.0, 0.005, 0.0099] {
        assert_eq!(
            (w.chord(r), w.leading_edge(r), w.trailing_edge(r)),
            (0.0, 0.0, 0.0)
        );
    }
    assert!(w.chord(0.01) > 0.0);
    assert_eq!(w.root_offset(), 0.01);
    assert_eq!(w.breakpoints(), vec![0.01, 0.02, 0.04, 0.05]);
    // Out of range: the span and the edges, naming their keys.
    let huge = MeasuredPlanform {
        r: vec![0.0, 1e70],
        leading_edge: vec![1.0, 1.0],
        trailing_edge: vec![-1.0, -1.0],
    };
    let e = WingPlanform::from_measured(&huge).unwrap_err();
    assert!(
        e.to_string().starts_with("r (last sample, the span)"),
        "{e}"
    );
}
