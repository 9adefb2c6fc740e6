//! The contour planform (a closed polygon, exact polygon integrals) against closed forms: a
//! rectangle with a root offset and right triangles (exact to rounding), a regular polygon
//! inscribed in an ellipse (second-order convergence), the Monarch's polynomial planform
//! sampled as a contour (within the linear-interpolation bound), the same polygon as a
//! `Measured` table, point order and orientation, independent quadrature, TOML.

use danaus_morphology::{ContourPlanform, Insect, MeasuredPlanform, PlanformSpec, WingPlanform};

use super::common::{rel, simpson};

fn contour(points: Vec<[f64; 2]>) -> WingPlanform {
    WingPlanform::from_contour(&ContourPlanform { points }).unwrap()
}

fn factorial(n: u32) -> f64 {
    (1..=n).map(f64::from).product()
}

/// Every integral the planform provides: `int r^k c^n dr` and `int r^k (c_LE^n - c_TE^n) dr`
/// for `k <= 4`, `n <= 3`.
fn all_integrals(w: &WingPlanform) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 0..=4 {
        for n in 0..=3 {
            out.push(w.chord_integral(k, n));
            out.push(w.edge_integral(k, n));
        }
    }
    out
}

/// `|a - b|` relative to the larger magnitude, zero when both are zero.
fn close(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { rel(a, b) }
}

#[test]
fn a_rectangle_with_a_root_offset_has_its_closed_form_moments() {
    // Root at r0 = 1 cm (a root offset), tip l = 6 cm, c_LE = 5 mm, c_TE = -15 mm, listed
    // clockwise in (r, x) starting mid-way round: orientation and start do not matter.
    let (r0, l, a, p) = (0.01, 0.06, 0.005, 0.015);
    let w = contour(vec![[l, a], [l, -p], [r0, -p], [r0, a]]);
    assert_eq!(w.span(), l);
    for k in 0..=4u32 {
        // int_r0^l r^k dr, the factor every moment carries.
        let span_k = (l.powi(k as i32 + 1) - r0.powi(k as i32 + 1)) / f64::from(k + 1);
        for n in 0..=3u32 {
            let chord_n = (a + p).powi(n as i32) * span_k;
            let edge_n = (a.powi(n as i32) - (-p).powi(n as i32)) * span_k;
            // Rounding only: a handful of products and sums per edge.
            assert!(
                close(w.chord_integral(k, n), chord_n) < 1e-14,
                "k {k} n {n}"
            );
            assert!(close(w.edge_integral(k, n), edge_n) < 1e-14, "k {k} n {n}");
        }
    }
    // The strips: chord zero between the hinge and the root, c inside.
    assert_eq!(w.chord(0.5 * r0), 0.0);
    assert!(rel(w.chord(0.03), a + p) < 1e-15);
    assert!(rel(w.leading_edge(0.03), a) < 1e-15);
    assert!(rel(w.trailing_edge(0.03), -p) < 1e-15);
    // Centroid = plate mass centre: ((a - p) / 2, (r0 + l) / 2).
    let nu = w.plate_mass_centre();
    assert!(rel(nu.x, 0.5 * (a - p)) < 1e-14 && rel(nu.y, 0.5 * (r0 + l)) < 1e-14);
}

#[test]
fn right_triangles_have_their_closed_form_moments() {
    // Legs l along the span and h along the chord, the right angle at the hinge:
    // c(r) = h (1 - r / l), so int_0^l r^k c^n dr = h^n l^(k+1) k! n! / (k + n + 1)!.
    let (l, h) = (0.05, 0.02);
    let beta = |k: u32, n: u32| factorial(k) * factorial(n) / factorial(k + n + 1);
    // Ahead of the span axis (c_TE = 0) and behind it (c_LE = 0).
    let ahead = contour(vec![[0.0, 0.0], [l, 0.0], [0.0, h]]);
    let behind = contour(vec![[0.0, 0.0], [0.0, -h], [l, 0.0]]);
    for k in 0..=4u32 {
        for n in 0..=3u32 {
            let want = h.powi(n as i32) * l.powi(k as i32 + 1) * beta(k, n);
            assert!(rel(ahead.chord_integral(k, n), want) < 1e-14, "k {k} n {n}");
            assert!(
                rel(behind.chord_integral(k, n), want) < 1e-14,
                "k {k} n {n}"
            );
            // c_LE^n - c_TE^n = c^n ahead, -(-c)^n behind (and 0 for n = 0).
            let (want_ahead, want_behind) = if n == 0 {
                (0.0, 0.0)
            } else {
                (want, -(-1f64).powi(n as i32) * want)
            };
            assert!(close(ahead.edge_integral(k, n), want_ahead) < 1e-14);
            assert!(close(behind.edge_integral(k, n), want_behind) < 1e-14);
        }
    }
    // Section III.A: r~_1 = 1/3, r~_2 = 1/sqrt(6), v~ = l (h^2 l / 3) / (h l / 2)^2 = 4/3.
    let par = ahead.parameters();
    assert!(rel(par.r[0], 1.0 / 3.0) < 1e-14);
    assert!(rel(par.r[1], 1.0 / 6f64.sqrt()) < 1e-14);
    assert!(rel(par.virtual_mass, 4.0 / 3.0) < 1e-14);
    // The plate inertia J_yy = (m/S) int (c_LE^3 - c_TE^3)/3 = (m/S) h^4 l / 12 ... / 3.
    let m = 1e-5;
    let j = ahead.plate_inertia(m);
    let s = 0.5 * h * l;
    assert!(rel(j[(1, 1)], m / s * h.powi(3) * l / 4.0 / 3.0) < 1e-14);
    assert!(rel(j[(0, 0)], m / s * h * l.powi(3) / 12.0) < 1e-14);
}

/// The regular n-gon inscribed in the ellipse with centre (a, x_c) and semi-axes a (span)
/// and b (chord), hinged at its root end: vertices at angles pi (2 i / n).
fn ellipse_polygon(a: f64, b: f64, xc: f64, n: usize) -> WingPlanform {
    let points = (0..n)
        .map(|i| {
            let t = std::f64::consts::PI * (2.0 * i as f64 / n as f64);
            [a * (1.0 + t.cos()), xc + b * t.sin()]
        })
        .collect();
    contour(points)
}

#[test]
fn an_inscribed_polygon_converges_to_the_ellipse_at_second_order() {
    use std::f64::consts::PI;
    let (a, b, xc) = (0.03, 0.01, -0.004);
    let s = PI * a * b;
    // The ellipse's moments (u = r - a, E[u^2] = a^2/4, E[x^2] = x_c^2 + b^2/4 over the
    // area) and, with c(r) = 2 b sqrt(1 - (u/a)^2), int c^2 dr = 16 a b^2 / 3,
    // int r c^2 dr = 16 a^2 b^2 / 3, int c^3 dr = 3 pi a b^3.
    let moments = |w: &WingPlanform| {
        [
            w.area(),
            w.area_moment(1),
            w.area_moment(2),
            w.area_moment(3),
            w.chord_integral(0, 2),
            w.chord_integral(1, 2),
            w.chord_integral(0, 3),
            w.edge_integral(0, 2) / 2.0,
            w.edge_integral(1, 2) / 2.0,
            w.edge_integral(0, 3) / 3.0,
        ]
    };
    let exact = [
        s,
        s * a,
        s * 1.25 * a * a,
        s * 1.75 * a.powi(3),
        16.0 * a * b * b / 3.0,
        16.0 * a * a * b * b / 3.0,
        3.0 * PI * a * b.powi(3),
        s * xc,
        s * a * xc,
        s * (xc * xc + 0.25 * b * b),
    ];
    let n = 64;
    let (coarse, fine) = (
        moments(&ellipse_polygon(a, b, xc, n)),
        moments(&ellipse_polygon(a, b, xc, 2 * n)),
    );
    for i in 0..exact.len() {
        let (e1, e2) = ((coarse[i] - exact[i]).abs(), (fine[i] - exact[i]).abs());
        // The chord of each side deviates from the arc by O(n^-2); the next term is
        // O(n^-4), so at n = 64 the measured order is 2 to about 1e-3: 0.2 is the task's
        // margin, not a fitted one.
        let order = (e1 / e2).log2();
        assert!((order - 2.0).abs() < 0.2, "moment {i}: order {order}");
        assert!(e1 / exact[i].abs() < 1e-2, "moment {i}: error {e1}");
    }
}

/// The Monarch's fitted planform sampled as a contour: the leading edge from root to tip
/// at `stations + 1` equal steps, then the trailing edge back.
fn monarch_contour(stations: usize) -> (WingPlanform, Vec<[f64; 2]>) {
    let wing = Insect::monarch().wing().clone();
    let l = wing.span();
    let r: Vec<f64> = (0..=stations)
        .map(|i| l * i as f64 / stations as f64)
        .collect();
    let points = r
        .iter()
        .map(|&x| [x, wing.leading_edge(x)])
        .chain(r.iter().rev().map(|&x| [x, wing.trailing_edge(x)]))
        .collect();
    (wing, points)
}

/// A rigorous upper bound of max |c''(r)| on [0, l] for a wing fitted by polynomials.
pub fn max_chord_curvature(wing: &WingPlanform) -> f64 {
    let l = wing.span();
    let (le, te) = wing.edge_polynomials().unwrap();
    let chord = le.combine(1.0, te, -1.0);
    // max |c''(r)| on [0, l] for c(s) = sum_j a_j s^j, s = r / l: the largest |c''| on a
    // grid of 4000 steps plus half a step times the crude bound of the third derivative,
    // sum_j j (j-1) (j-2) |a_j| / l^3: rigorous, and close to the true maximum.
    let a = chord.coefficients();
    let c2 = |s: f64| {
        (2..a.len())
            .map(|j| (j * (j - 1)) as f64 * a[j] * s.powi(j as i32 - 2))
            .sum::<f64>()
            / (l * l)
    };
    let c3_crude = (3..a.len())
        .map(|j| (j * (j - 1) * (j - 2)) as f64 * a[j].abs())
        .sum::<f64>()
        / l.powi(3);
    let grid = 4000;
    (0..=grid)
        .map(|i| c2(i as f64 / grid as f64).abs())
        .fold(0.0, f64::max)
        + 0.5 * l / grid as f64 * c3_crude
}

#[test]
fn the_monarch_sampled_as_a_contour_reproduces_its_moments_within_the_interpolation_bound() {
    let wing = Insect::monarch().wing().clone();
    let l = wing.span();
    let c2_max = max_chord_curvature(&wing);
    let mut previous: Option<[f64; 4]> = None;
    for stations in [40, 80, 160] {
        let (_, points) = monarch_contour(stations);
        let c = contour(points);
        let h = l / stations as f64;
        let mut errors = [0.0; 4];
        for k in 0..4u32 {
            // The contour's chord is the linear interpolant of c at the stations:
            // |c_h - c| <= h^2 / 8 max|c''| on each step, so
            // |S_k(contour) - S_k| <= h^2 / 8 max|c''| int_0^l r^k dr.
            let bound = h * h / 8.0 * c2_max * l.powi(k as i32 + 1) / f64::from(k + 1);
            let error = (c.area_moment(k) - wing.area_moment(k)).abs();
            assert!(
                error <= bound,
                "k {k}, {stations} stations: {error} > {bound}"
            );
            errors[k as usize] = error;
        }
        // And the error is second order: it falls by 4 per halving of the step (the
        // smooth polynomial's next term is O(h^4); 0.5 is a margin for the n = 40 range).
        if let Some(p) = previous {
            for k in 0..4 {
                let ratio = p[k] / errors[k];
                assert!((ratio - 4.0).abs() < 0.5, "k {k}: ratio {ratio}");
            }
        }
        previous = Some(errors);
    }
}

#[test]
fn a_contour_and_a_measured_table_of_the_same_polygon_agree() {
    // A tapered wing with straight edges and a root offset: the monotone cubics of a
    // linear edge are the edge itself, so both describe the same polygon exactly.
    let r = [0.004, 0.011, 0.02, 0.037, 0.05];
    let le = |x: f64| 0.006 - 0.05 * (x - 0.004);
    let te = |x: f64| -0.014 + 0.2 * (x - 0.004);
    let measured = WingPlanform::from_measured(&MeasuredPlanform {
        r: r.to_vec(),
        leading_edge: r.iter().map(|&x| le(x)).collect(),
        trailing_edge: r.iter().map(|&x| te(x)).collect(),
    })
    .unwrap();
    // The contour keeps the collinear intermediate vertices.
    let points = r
        .iter()
        .map(|&x| [x, le(x)])
        .chain(r.iter().rev().map(|&x| [x, te(x)]))
        .collect();
    let polygon = contour(points);
    for (i, (a, b)) in all_integrals(&polygon)
        .into_iter()
        .zip(all_integrals(&measured))
        .enumerate()
    {
        // Rounding of two exact methods (Green / Bernstein against Gauss-Legendre).
        assert!(close(a, b) < 1e-13, "integral {i}: {a} vs {b}");
    }
    let (j1, j2) = (polygon.plate_inertia(2e-5), measured.plate_inertia(2e-5));
    assert!((j1 - j2).norm() < 1e-13 * j2.norm());
    for x in [0.004, 0.015, 0.037, 0.049] {
        assert!((polygon.chord(x) - measured.chord(x)).abs() < 1e-17);
    }
}

#[test]
fn point_order_and_orientation_do_not_change_the_moments() {
    let (_, points) = monarch_contour(30);
    let reference = all_integrals(&contour(points.clone()));
    let n = points.len();
    for shift in [1, 7, 31, n - 1] {
        let mut rotated = points.clone();
        rotated.rotate_left(shift);
        let mut reversed = rotated.clone();
        reversed.reverse();
        for w in [contour(rotated), contour(reversed)] {
            for (i, (a, b)) in all_integrals(&w).iter().zip(&reference).enumerate() {
                // Rounding only: the same terms summed in another order.
                assert!(close(*a, *b) < 1e-13, "shift {shift}, integral {i}");
            }
            for x in [0.0, 0.01, 0.027, 0.05, w.span()] {
                assert_eq!(w.chord(x), contour(points.clone()).chord(x));
            }
        }
    }
}

#[test]
fn the_integrals_match_independent_quadrature_of_the_edges() {
    // The exact integrals against adaptive Simpson of chord(r), c_LE(r), c_TE(r) as the
    // blade elements see them (tolerance 1e-13 relative; the kinks limit Simpson's order,
    // so 1e-10 is the check's margin).
    let (_, points) = monarch_contour(25);
    let w = contour(points);
    let l = w.span();
    for k in 0..=3 {
        for n in 1..=3 {
            let ki = k as i32;
            let ni = n as i32;
            let chord = simpson(&|r: f64| r.powi(ki) * w.chord(r).powi(ni), 0.0, l, 1e-13);
            let edge = simpson(
                &|r: f64| r.powi(ki) * (w.leading_edge(r).powi(ni) - w.trailing_edge(r).powi(ni)),
                0.0,
                l,
                1e-13,
            );
            assert!(
                rel(w.chord_integral(k, n), chord) < 1e-10,
                "chord k {k} n {n}"
            );
            assert!(rel(w.edge_integral(k, n), edge) < 1e-10, "edge k {k} n {n}");
        }
    }
}

#[test]
fn a_contour_planform_round_trips_through_toml() {
    let text = Insect::monarch_toml().to_owned();
    let start = text.find("[wing.planform]").unwrap();
    let contour_text = format!(
        "{}[wing.planform]\nkind = \"contour\"\npoints = [[0.0, 0.001], [0.0, -0.002], [0.05, -0.01], [0.06, 0.0], [0.03, 0.01]]\n",
        &text[..start]
    );
    let insect = Insect::from_toml_str(&contour_text).unwrap();
    let PlanformSpec::Contour(c) = insect.wing().spec() else {
        panic!("not a contour: {:?}", insect.wing().spec());
    };
    assert_eq!(c.points.len(), 5);
    let back = Insect::from_toml_str(&insect.to_toml_string()).unwrap();
    assert_eq!(back, insect);
}
