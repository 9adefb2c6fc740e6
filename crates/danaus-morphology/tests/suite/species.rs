//! The species files in `data/species/`: each loads, its derived span, mean chord, area and
//! total mass equal the published table (Berman & Wang 2007, Table 1) to the table's
//! rounding, and the elliptic planform's area moments equal their closed forms.

use std::f64::consts::PI;
use std::path::PathBuf;

use danaus_morphology::{Insect, Vec3};

fn species(file: &str) -> Insect {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/species")
        .join(file);
    Insect::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One row of the published table with the half unit of its last printed digit.
struct Row {
    file: &'static str,
    mass_mg: (f64, f64),
    span_mm: (f64, f64),
    mean_chord_mm: (f64, f64),
}

const ROWS: [Row; 3] = [
    Row {
        file: "fruit_fly.toml",
        mass_mg: (0.72, 0.005),
        span_mm: (2.02, 0.005),
        mean_chord_mm: (0.67, 0.005),
    },
    Row {
        file: "bumblebee.toml",
        mass_mg: (175.0, 0.5),
        span_mm: (13.2, 0.05),
        mean_chord_mm: (4.02, 0.005),
    },
    Row {
        file: "hawkmoth.toml",
        mass_mg: (1648.0, 0.5),
        span_mm: (51.9, 0.05),
        mean_chord_mm: (18.26, 0.005),
    },
];

#[test]
fn the_monarch_species_file_is_the_embedded_default() {
    assert_eq!(species("monarch.toml"), Insect::monarch());
}

#[test]
fn berman_wang_species_match_the_published_table_to_its_rounding() {
    for row in &ROWS {
        let insect = species(row.file);
        let wing = insect.wing();
        let within = |got: f64, (want, half_unit): (f64, f64), what: &str| {
            assert!(
                (got - want).abs() <= half_unit,
                "{}: {what} = {got}, table {want} +- {half_unit}",
                row.file
            );
        };
        within(wing.span() * 1e3, row.span_mm, "R (mm)");
        within(
            wing.mean_chord() * 1e3,
            row.mean_chord_mm,
            "mean chord (mm)",
        );
        // S = R c_bar: the rounding of both factors propagates to first order.
        let (r, dr) = row.span_mm;
        let (c, dc) = row.mean_chord_mm;
        within(wing.area() * 1e6, (r * c, r * dc + c * dr), "area (mm^2)");
        within(
            insect.mass_model().total_mass() * 1e6,
            row.mass_mg,
            "total mass (mg)",
        );
        // No root offset: the elliptic chord vanishes at the hinge and the tip.
        assert_eq!(wing.chord(0.0), 0.0, "{}", row.file);
        assert!(wing.chord(wing.span()).abs() < 1e-12 * wing.mean_chord());
        // Air: the ISA sea-level values; kinematic viscosity mu / rho ~ 1.46e-5 m^2/s.
        let nu = insect
            .kinematic_viscosity()
            .expect("species files give air_viscosity");
        assert!((nu - 1.789e-5 / 1.225).abs() < 1e-20);
        assert!(
            insect.aero_table().is_some(),
            "{} has an [aero] table",
            row.file
        );
        // A TOML round trip keeps everything, the [aero] table included.
        let back = Insect::from_toml_str(&insect.to_toml_string()).unwrap();
        assert_eq!(back, insect);
    }
}

#[test]
fn elliptic_planform_moments_equal_their_closed_forms() {
    // The ellipse with major axis l, hinged at one end: c(r) = c_max 2 sqrt(s (1 - s)),
    // s = r / l, c_max = 4 c_bar / pi. Its moments, by the substitution s = (1 - cos t) / 2:
    // S = pi c_max l / 4, S_1 = S l / 2, S_2 = 5 S l^2 / 16, S_3 = 7 S l^3 / 32, and
    // int c^2 dr = 2 c_max^2 l / 3.
    for row in &ROWS {
        let wing = species(row.file).wing().clone();
        let l = wing.span();
        let s = wing.area();
        let c_max = 4.0 * wing.mean_chord() / PI;
        // Bound: the beta-function path evaluates ln Gamma to ~1e-16 relative and
        // exponentiates differences of O(10), so a few 1e-15 relative; 1e-12 leaves margin.
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                ((got - want) / want).abs() < 1e-12,
                "{}: {what} = {got:e}, closed form {want:e}",
                row.file
            );
        };
        close(wing.chord(0.5 * l), c_max, "c(l/2)");
        close(wing.chord(0.25 * l), c_max * 3f64.sqrt() / 2.0, "c(l/4)");
        close(s, PI * c_max * l / 4.0, "S");
        close(wing.area_moment(1), s * l / 2.0, "S_1");
        close(wing.area_moment(2), 5.0 * s * l * l / 16.0, "S_2");
        close(wing.area_moment(3), 7.0 * s * l.powi(3) / 32.0, "S_3");
        close(
            wing.chord_integral(0, 2),
            2.0 * c_max * c_max * l / 3.0,
            "int c^2",
        );
        close(wing.radius_of_moment(2), 5f64.sqrt() / 4.0, "r~_2");
    }
}

/// The kinetic energy of one wing from its mass elements (a uniform plate of density
/// `m / S` over the planform, `x in [c_TE(r), c_LE(r)]` at span `s r e2`) against the rigid-body
/// formula of the link, `T = m |V_j|^2 / 2 + m V_j . Q (W x nu) + W . J W / 2` with `V_j` the
/// hinge velocity and `W = Q^T Omega + Omega_i` the wing's angular velocity (F_i). Composite
/// 5-point Gauss in r (8 panels) and in x (exact for the quadratic integrand): the planform
/// polynomials are cubic, the integrand of degree 11 in r, so 1e-12 is round-off plus a
/// quadrature error far below it.
fn kinetic_energy_check(
    pair: &danaus_morphology::WingPair,
    left: bool,
    v: Vec3,
    omega: Vec3,
    q: danaus_morphology::Mat3,
    omega_i: Vec3,
) {
    use crate::suite::common::gauss5;
    let link = if left { pair.left } else { pair.right };
    let s = if left { -1.0 } else { 1.0 };
    let w = &pair.planform;
    let density = link.mass / w.area();
    let v_joint = v + omega.cross(&link.joint);
    let speed2 = |x: f64, r: f64| {
        let p = Vec3::new(x, s * r, 0.0);
        (v + omega.cross(&(link.joint + q * p)) + q * omega_i.cross(&p)).norm_squared()
    };
    let elements = 0.5
        * density
        * gauss5(
            &|r| gauss5(&|x| speed2(x, r), w.trailing_edge(r), w.leading_edge(r), 1),
            0.0,
            w.span(),
            8,
        );
    let big_w = q.transpose() * omega + omega_i;
    let formula = 0.5 * link.mass * v_joint.norm_squared()
        + link.mass * v_joint.dot(&(q * big_w.cross(&link.centre_of_mass)))
        + 0.5 * big_w.dot(&(link.inertia * big_w));
    assert!(
        (elements - formula).abs() < 1e-12 * formula,
        "{} {}: elements {elements} vs formula {formula}",
        pair.name,
        if left { "left" } else { "right" }
    );
}

#[test]
fn four_wings_kinetic_energy_from_mass_elements_equals_the_inertia_formulas() {
    let insect = species("dragonfly_like.toml");
    let pairs = insect.wing_pairs();
    assert_eq!(pairs.len(), 2);
    assert_eq!(pairs[1].name, "hind");
    assert_eq!(pairs[0].right.joint, Vec3::new(2.0e-3, 3.5e-3, 0.0));
    assert_eq!(pairs[1].left.joint, Vec3::new(-3.0e-3, -3.5e-3, 0.0));
    let q = danaus_lie::so3::exp(&Vec3::new(0.3, -0.7, 0.4));
    for pair in &pairs {
        for left in [false, true] {
            kinetic_energy_check(
                pair,
                left,
                Vec3::new(1.2, -0.3, 0.5),
                Vec3::new(4.0, -2.0, 7.0),
                q,
                Vec3::new(60.0, 25.0, -40.0),
            );
        }
    }
    // The total mass counts all four wings; the dynamics' mass model the first pair.
    let wings: f64 = pairs.iter().map(|p| p.right.mass + p.left.mass).sum();
    let body = insect.thorax_mass() + insect.abdomen_mass();
    assert!((insect.total_mass() - (body + wings)).abs() < 1e-18);
    assert!((insect.mass_model().total_mass() - (body + 2.0 * 2.5e-6)).abs() < 1e-18);
    // TOML round trip with the extra pair and the explicit root.
    assert_eq!(
        Insect::from_toml_str(&insect.to_toml_string()).unwrap(),
        insect
    );
}

/// The wing set's mass centre and inertia about the thorax mass centre (all wings flat,
/// `Q_i = I`): left/right mirror symmetry puts the centre on `y = 0` and zeroes the
/// products `I_xy`, `I_yz`; fore and hind pairs alike at `x = +-d` put the x-centre where
/// the two pairs at `x = 0` put it, leave `I_xx` unchanged and add `4 m d^2` (two wings on
/// each side) to `I_yy` and `I_zz`, the parallel-axis theorem. Bounds: round-off of sums of
/// a few terms (1e-12 of the scale).
#[test]
fn wing_pairs_mirror_left_right_and_fore_hind() {
    let base = species("dragonfly_like.toml");
    let set = |insect: &Insect| {
        let (mut m, mut first, mut inertia) =
            (0.0, Vec3::zeros(), danaus_morphology::Mat3::zeros());
        for p in insect.wing_pairs() {
            for l in [p.right, p.left] {
                let c = l.joint + l.centre_of_mass;
                m += l.mass;
                first += l.mass * c;
                inertia += l.inertia_about_mass_centre()
                    + danaus_morphology::mass::parallel_axis(l.mass, &c);
            }
        }
        (m, first / m, inertia)
    };
    let (_, c, j) = set(&base);
    assert!(c.y.abs() < 1e-15, "{c}");
    assert!(
        j[(0, 1)].abs() < 1e-12 * j.norm() && j[(1, 2)].abs() < 1e-12 * j.norm(),
        "{j}"
    );
    // Hind pair made identical to the fore pair at x = -d, fore at x = +d.
    let with_d = |d: f64| {
        let mut spec = base.to_spec();
        spec.wing.root = Some([d, 3.5e-3, 0.0]);
        spec.wing_pairs[0].planform = spec.wing.planform.clone();
        spec.wing_pairs[0].mass = spec.wing.mass;
        spec.wing_pairs[0].root = [-d, 3.5e-3, 0.0];
        Insect::from_spec(&spec).unwrap()
    };
    let d = 4.0e-3;
    let ((m, c0, j0), (_, cd, jd)) = (set(&with_d(0.0)), set(&with_d(d)));
    assert!((cd - c0).norm() < 1e-15, "{cd} vs {c0}");
    let scale = j0.norm();
    assert!((jd[(0, 0)] - j0[(0, 0)]).abs() < 1e-12 * scale);
    for k in [1, 2] {
        assert!(
            (jd[(k, k)] - j0[(k, k)] - m * d * d).abs() < 1e-12 * scale,
            "axis {k}"
        );
    }
    // m d^2 with m the four wings' mass is 4 m_wing d^2.
    assert!((m - 4.0 * base.wing_mass()).abs() < 1e-18);
    // Names must be unique and not the first pair's.
    let mut bad = base.to_spec();
    bad.wing_pairs[0].name = "wing".into();
    let e = Insect::from_spec(&bad).unwrap_err().to_string();
    assert!(e.contains("wing_pairs[0].name"), "{e}");
    let mut bad = base.to_spec();
    bad.wing_pairs[0].root[1] = -1e-3;
    let e = Insect::from_spec(&bad).unwrap_err().to_string();
    assert!(e.contains("wing_pairs[0].root[1]"), "{e}");
}
