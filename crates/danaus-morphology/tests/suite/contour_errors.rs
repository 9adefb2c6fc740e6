//! Bad contours: typed errors that name the key and the point or edge.

use danaus_morphology::contour::MAX_CONTOUR_POINTS;
use danaus_morphology::{ContourPlanform, Insect, MorphologyError, WingPlanform};

fn build(points: Vec<[f64; 2]>) -> Result<WingPlanform, MorphologyError> {
    WingPlanform::from_contour(&ContourPlanform { points })
}

/// The Monarch with its planform replaced by `kind = "contour"`, `points = <points>`.
fn monarch_with_points(points: &str) -> Result<Insect, MorphologyError> {
    let text = Insect::monarch_toml();
    let start = text.find("[wing.planform]").unwrap();
    Insect::from_toml_str(&format!(
        "{}[wing.planform]\nkind = \"contour\"\npoints = {points}\n",
        &text[..start]
    ))
}

#[test]
fn a_bow_tie_is_a_self_intersection_naming_the_edges() {
    // (0,0) -> (0.05,0.01) crosses (0.05,0) -> (0,0.01): edges 0 and 2.
    let e = build(vec![[0.0, 0.0], [0.05, 0.01], [0.05, 0.0], [0.0, 0.01]]).unwrap_err();
    assert_eq!(
        e,
        MorphologyError::SelfIntersection {
            field: "points".into(),
            edge: 0,
            other: 2
        }
    );
    // Through a file the field carries its path.
    let e =
        monarch_with_points("[[0.0, 0.0], [0.05, 0.01], [0.05, 0.0], [0.0, 0.01]]").unwrap_err();
    assert_eq!(e.field(), Some("wing.planform.points"), "{e}");
    assert!(
        e.to_string().contains("edge 0") && e.to_string().contains("edge 2"),
        "{e}"
    );
}

#[test]
fn touching_and_folding_back_are_self_intersections() {
    // A vertex on a non-adjacent edge: points[3] = (0.02, 0) lies on edge 0.
    let e = build(vec![
        [0.0, 0.0],
        [0.05, 0.0],
        [0.05, 0.01],
        [0.02, 0.0],
        [0.0, 0.01],
    ])
    .unwrap_err();
    assert!(
        matches!(e, MorphologyError::SelfIntersection { edge: 0, .. }),
        "{e}"
    );
    // A spike: edge 1 runs back along edge 0.
    let e = build(vec![[0.0, 0.0], [0.05, 0.0], [0.03, 0.0], [0.0, 0.01]]).unwrap_err();
    assert!(
        matches!(
            e,
            MorphologyError::SelfIntersection {
                edge: 0,
                other: 1,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn too_few_or_too_many_points_are_rejected() {
    let e = build(vec![[0.0, 0.0], [0.05, 0.0]]).unwrap_err();
    assert!(
        matches!(
            e,
            MorphologyError::PointCount {
                points: 2,
                min: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = monarch_with_points("[[0.0, 0.0], [0.05, 0.0]]").unwrap_err();
    assert_eq!(e.field(), Some("wing.planform.points"), "{e}");
    // Above the limit the input is refused before the quadratic check runs.
    let many: Vec<[f64; 2]> = (0..=MAX_CONTOUR_POINTS)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / (MAX_CONTOUR_POINTS + 1) as f64;
            [0.03 * (1.0 + t.cos()), 0.01 * t.sin()]
        })
        .collect();
    let e = build(many).unwrap_err();
    assert!(
        matches!(e, MorphologyError::PointCount { points, .. } if points == MAX_CONTOUR_POINTS + 1),
        "{e}"
    );
}

#[test]
fn nan_and_negative_span_positions_name_the_point() {
    let e = monarch_with_points("[[0.0, 0.0], [0.05, nan], [0.0, 0.01]]").unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotFinite { ref field, .. } if field == "wing.planform.points[1][1]"),
        "{e}"
    );
    let e = build(vec![[0.0, 0.0], [0.05, 0.0], [-0.001, 0.01]]).unwrap_err();
    assert!(
        matches!(e, MorphologyError::OutOfRange { ref field, .. } if field == "points[2][0]"),
        "{e}"
    );
}

#[test]
fn zero_area_and_repeated_points_are_rejected() {
    // Three points on one line enclose nothing.
    let e = build(vec![[0.0, 0.0], [0.02, 0.004], [0.05, 0.01]]).unwrap_err();
    assert!(
        matches!(e, MorphologyError::NonPositive { ref field, .. } if field.contains("area")),
        "{e}"
    );
    // The first point repeated at the end: the contour closes itself.
    let e = build(vec![[0.0, 0.0], [0.05, 0.0], [0.0, 0.01], [0.0, 0.0]]).unwrap_err();
    assert_eq!(
        e,
        MorphologyError::RepeatedPoint {
            field: "points".into(),
            index: 0,
            previous: 3
        }
    );
}

#[test]
fn a_contour_a_span_line_crosses_twice_is_not_span_monotone() {
    // A "C": out along the trailing edge, back in, out again, and home along the leading
    // edge; the line r = 0.04 crosses two lobes. The span direction turns back at
    // points[4] (0.02, 0.0): the trailing edge starts over there.
    let c = vec![
        [0.0, -0.01],
        [0.05, -0.01],
        [0.05, -0.005],
        [0.02, -0.005],
        [0.02, 0.005],
        [0.05, 0.005],
        [0.05, 0.01],
        [0.0, 0.01],
    ];
    let e = build(c.clone()).unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotSpanMonotone { index: 4, r, .. } if r == 0.02),
        "{e}"
    );
    // The same shape listed the other way round names the same vertex.
    let mut reversed = c;
    reversed.reverse();
    let e = build(reversed).unwrap_err();
    assert!(
        matches!(e, MorphologyError::NotSpanMonotone { index, .. } if index == 3 || index == 4),
        "{e}"
    );
}
