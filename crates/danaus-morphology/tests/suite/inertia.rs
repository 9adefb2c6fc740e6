//! Thin-plate and cylinder inertias: mirror symmetry, parallel-axis consistency, and
//! convergence of a sampled plate of mass elements to the polynomial formulas.

use super::common::rel;
use danaus_lie::so3::hat;
use danaus_morphology::mass::{
    cylinder_inertia_about_centre, cylinder_inertia_about_end, parallel_axis,
};
use danaus_morphology::{Insect, Mat3, Vec3, WingPlanform};

/// Mass, first moment and inertia (eq. 44: int hat(nu)^T hat(nu) dm) of the plate sampled as
/// an `n x n` grid of mass elements (midpoints in y, and in x between the edges), each at
/// `(x, sign * y, 0)`.
fn sampled_plate(w: &WingPlanform, mass: f64, n: usize, sign: f64) -> (f64, Vec3, Mat3) {
    sampled_plate_stretched(w, mass, n, sign, 1.0, &Vec3::zeros())
}

/// [`sampled_plate`] with every element moved `stretch` times as far from `centre`.
fn sampled_plate_stretched(
    w: &WingPlanform,
    mass: f64,
    n: usize,
    sign: f64,
    stretch: f64,
    centre: &Vec3,
) -> (f64, Vec3, Mat3) {
    let l = w.span();
    let density = mass / w.area();
    let dy = l / n as f64;
    let (mut m, mut first, mut j) = (0.0, Vec3::zeros(), Mat3::zeros());
    for iy in 0..n {
        let y = (iy as f64 + 0.5) * dy;
        let (te, le) = (w.trailing_edge(y), w.leading_edge(y));
        let dx = (le - te) / n as f64;
        for ix in 0..n {
            let x = te + (ix as f64 + 0.5) * dx;
            let dm = density * dx * dy;
            let nu = centre + stretch * (Vec3::new(x, sign * y, 0.0) - centre);
            let h = hat(&nu);
            m += dm;
            first += dm * nu;
            j += dm * h.transpose() * h;
        }
    }
    (m, first, j)
}

fn mat_rel(a: &Mat3, b: &Mat3) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn sampled_plate_converges_to_the_polynomial_formulas_at_second_order() {
    let insect = Insect::monarch();
    let w = insect.wing();
    let link = insect.mass_model().right_wing;
    let mut errors = Vec::new();
    for &n in &[50usize, 100, 200, 400] {
        let (m, first, j) = sampled_plate(w, link.mass, n, 1.0);
        let e_j = mat_rel(&j, &link.inertia);
        let e_nu = (first / m - link.centre_of_mass).norm() / link.centre_of_mass.norm();
        let e_m = rel(m, link.mass);
        errors.push((e_j, e_nu, e_m));
    }
    for k in 1..errors.len() {
        let ratio = errors[k - 1].0 / errors[k].0;
        // Midpoint rule: error ~ h^2, so halving h divides it by ~4.
        assert!(
            ratio > 3.5 && ratio < 4.5,
            "inertia error ratio {ratio} ({errors:?})"
        );
    }
    let last = errors.last().unwrap();
    assert!(last.0 < 1e-5 && last.1 < 1e-5 && last.2 < 1e-5, "{last:?}");
}

#[test]
fn left_wing_is_the_mirror_of_the_right() {
    let insect = Insect::monarch();
    let m = insect.mass_model();
    let (r, l) = (m.right_wing, m.left_wing);
    assert_eq!(l.mass, r.mass);
    // mu_L = (0, -w_B/2, 0), nu_Ly = -nu_Ry, J_Lxy = -J_Rxy, the rest equal (erratum 2).
    assert_eq!(r.joint, Vec3::new(0.0, insect.thorax_width() / 2.0, 0.0));
    assert_eq!(l.joint, Vec3::new(0.0, -insect.thorax_width() / 2.0, 0.0));
    assert_eq!(
        l.centre_of_mass,
        Vec3::new(r.centre_of_mass.x, -r.centre_of_mass.y, 0.0)
    );
    assert_eq!(l.inertia[(0, 1)], -r.inertia[(0, 1)]);
    assert_eq!(l.inertia[(1, 0)], -r.inertia[(1, 0)]);
    for i in 0..3 {
        assert_eq!(l.inertia[(i, i)], r.inertia[(i, i)]);
    }
    // Independently: a plate of mass elements at (x, -y, 0) in F_L (the frame contract).
    let (mass, first, j) = sampled_plate(insect.wing(), l.mass, 400, -1.0);
    assert!(mat_rel(&j, &l.inertia) < 1e-5);
    assert!((first / mass - l.centre_of_mass).norm() < 1e-5 * l.centre_of_mass.norm());
    // Mirroring twice is the identity.
    assert_eq!(l.mirrored(), r);
}

#[test]
fn parallel_axis_consistency() {
    let m = Insect::monarch().mass_model();
    for link in [m.right_wing, m.left_wing, m.abdomen] {
        let jc = link.inertia_about_mass_centre();
        let back = jc + parallel_axis(link.mass, &link.centre_of_mass);
        assert!(mat_rel(&back, &link.inertia) < 1e-14);
        // About the mass centre the inertia is still symmetric positive definite and obeys
        // the triangle inequalities of principal moments.
        assert!((jc - jc.transpose()).norm() < 1e-20);
        let e = jc.symmetric_eigen().eigenvalues;
        let (a, b, c) = (e[0], e[1], e[2]);
        assert!(a > 0.0 && b > 0.0 && c > 0.0, "{e:?}");
        assert!(
            a + b >= c * (1.0 - 1e-12) && b + c >= a * (1.0 - 1e-12) && a + c >= b * (1.0 - 1e-12)
        );
        // The inertia about the joint exceeds that about the mass centre (Steiner).
        assert!(link.inertia.trace() > jc.trace());
    }
    // The abdomen: about the end = about the centre shifted by h_A/2 along the axis.
    let insect = Insect::monarch();
    let (ma, ha, wa) = (
        insect.abdomen_mass(),
        insect.abdomen_length(),
        insect.abdomen_width(),
    );
    let end = cylinder_inertia_about_end(ma, ha, wa);
    let centre = cylinder_inertia_about_centre(ma, ha, wa);
    let shifted = centre + parallel_axis(ma, &Vec3::new(-ha / 2.0, 0.0, 0.0));
    assert!(mat_rel(&end, &shifted) < 1e-14);
    assert_eq!(m.abdomen.centre_of_mass, Vec3::new(-ha / 2.0, 0.0, 0.0));
    assert_eq!(
        m.abdomen.joint,
        Vec3::new(-insect.thorax_length() / 2.0, 0.0, 0.0)
    );
    assert!(mat_rel(&m.abdomen.inertia, &end) < 1e-15);
}

#[test]
fn plate_inertia_obeys_the_perpendicular_axis_theorem() {
    let w = Insect::monarch().wing().clone();
    let j = w.plate_inertia(1.0);
    assert!((j[(2, 2)] - j[(0, 0)] - j[(1, 1)]).abs() < 1e-15 * j[(2, 2)]);
    assert_eq!(j[(0, 2)], 0.0);
    assert_eq!(j[(1, 2)], 0.0);
    assert_eq!(j, j.transpose());
    // J_xx = m (r2 l)^2: the radius of gyration about r_x is l r~_2.
    let r2l = w.radius_of_moment(2) * w.span();
    assert!(rel(j[(0, 0)], r2l * r2l) < 1e-13);
    // nu_y = r~_1 l (erratum 7).
    assert!(rel(w.plate_mass_centre().y, w.radius_of_moment(1) * w.span()) < 1e-13);
    // Linear in mass.
    assert!(mat_rel(&w.plate_inertia(3.0), &(3.0 * j)) < 1e-15);
}

/// Mass, first moment and inertia about the origin of a solid cylinder of diameter `d`
/// along x over `[x0, x0 + h]`, sampled in shells, sectors and slices.
fn sampled_cylinder(m: f64, h: f64, d: f64, x0: f64) -> (f64, Vec3, Mat3) {
    let (nr, nt, nx) = (60usize, 64usize, 60usize);
    let rad = d / 2.0;
    let vol = std::f64::consts::PI * rad * rad * h;
    let (mut total, mut first, mut j) = (0.0, Vec3::zeros(), Mat3::zeros());
    for ir in 0..nr {
        let r = (ir as f64 + 0.5) * rad / nr as f64;
        for it in 0..nt {
            let t = it as f64 * std::f64::consts::TAU / nt as f64;
            for ix in 0..nx {
                let x = x0 + (ix as f64 + 0.5) * h / nx as f64;
                let dv =
                    r * (rad / nr as f64) * (std::f64::consts::TAU / nt as f64) * (h / nx as f64);
                let dm = m * dv / vol;
                let p = Vec3::new(x, r * t.cos(), r * t.sin());
                let hp = hat(&p);
                j += dm * hp.transpose() * hp;
                first += dm * p;
                total += dm;
            }
        }
    }
    (total, first, j)
}

/// Cylinders sampled as mass elements converge to the closed forms: the thorax about its
/// centre, and the abdomen about its joint with the body along -a_x (nu_A = (-h_A/2, 0, 0)).
#[test]
fn cylinder_inertia_from_mass_elements() {
    let (m, h, d) = (1.3, 0.7, 0.2);
    let (total, first, j) = sampled_cylinder(m, h, d, -h / 2.0);
    assert!(rel(total, m) < 1e-12);
    assert!(first.norm() < 1e-12);
    let closed = cylinder_inertia_about_centre(m, h, d);
    assert!(mat_rel(&j, &closed) < 1e-3, "{j} vs {closed}");

    let insect = Insect::monarch();
    let abdomen = insect.abdomen();
    let (ma, ha, wa) = (
        insect.abdomen_mass(),
        insect.abdomen_length(),
        insect.abdomen_width(),
    );
    let (total, first, j) = sampled_cylinder(ma, ha, wa, -ha);
    assert!(rel(total, ma) < 1e-12);
    assert!((first / total - abdomen.centre_of_mass).norm() < 1e-12 * ha);
    assert!(
        mat_rel(&j, &abdomen.inertia) < 1e-3,
        "{j} vs {}",
        abdomen.inertia
    );
}

#[test]
fn the_inertia_scale_is_every_mass_element_moved_further_from_its_centre() {
    // `inertia_scale = f` keeps each segment's mass and mass centre and multiplies its
    // inertia about the mass centre by f: the same body with every mass element sqrt(f)
    // times as far from that centre. Summed over the wing's mass elements so moved (about
    // the sampled plate's own centre), the inertia about the root converges to the scaled
    // link's as the unscaled one does (second order, 1e-5 at n = 400).
    let f = 1.7;
    let text = format!("inertia_scale = {f}\n{}", Insect::monarch_toml());
    let scaled = Insect::from_toml_str(&text).unwrap();
    let nominal = Insect::monarch();
    assert_eq!(scaled.inertia_scale(), f);
    let (w, link) = (nominal.wing(), scaled.right_wing());
    let (m, first, _) = sampled_plate(w, link.mass, 400, 1.0);
    let (_, _, j) = sampled_plate_stretched(w, link.mass, 400, 1.0, f.sqrt(), &(first / m));
    assert!(
        mat_rel(&j, &link.inertia) < 1e-5,
        "{}",
        mat_rel(&j, &link.inertia)
    );
    assert_eq!(link.mass, nominal.right_wing().mass);
    assert_eq!(link.centre_of_mass, nominal.right_wing().centre_of_mass);
    // The left wing stays the mirror, and the thorax and abdomen (cylinders) scale about
    // their centres: the abdomen's inertia about its joint less the point mass at its
    // centre is f times the nominal one's.
    assert_eq!(scaled.left_wing(), scaled.right_wing().mirrored());
    let (a, a0) = (scaled.abdomen(), nominal.abdomen());
    let centroidal =
        |l: &danaus_morphology::RigidLink| l.inertia - parallel_axis(l.mass, &l.centre_of_mass);
    assert!(mat_rel(&centroidal(&a), &(f * centroidal(&a0))) < 1e-14);
    let (t, t0) = (scaled.mass_model(), nominal.mass_model());
    assert!(mat_rel(&t.thorax_inertia, &(f * t0.thorax_inertia)) < 1e-15);
    assert_eq!(t.total_mass(), t0.total_mass());
    // The key survives a round trip, is omitted at 1, and is checked.
    let back = Insect::from_toml_str(&scaled.to_toml_string()).unwrap();
    assert_eq!(back, scaled);
    assert!(!nominal.to_toml_string().contains("inertia_scale"));
    for bad in ["0.1", "5.0", "nan"] {
        let text = format!("inertia_scale = {bad}\n{}", Insect::monarch_toml());
        let e = Insect::from_toml_str(&text).unwrap_err().to_string();
        assert!(e.contains("inertia_scale"), "{e}");
    }
}
