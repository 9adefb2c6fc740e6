//! The fore pair's wake at the hind disc of a tandem (four-winged) insect.
//!
//! The interaction model: the fore disc's wake is the wake of a uniformly loaded actuator
//! disc, a semi-infinite cylindrical vortex sheet of the disc's radius. On its axis, at a
//! distance `z` downstream of the disc, that sheet induces
//! `w(z) = v_i (1 + z / sqrt(z^2 + R^2))` (the Biot-Savart integral of the sheet; e.g.
//! Branlard & Gaunaa 2015, Wind Energy 18, the right vortex cylinder): `v_i` at the disc,
//! `2 v_i` far downstream (momentum theory's far wake, the "fully developed wake" tandem
//! rotors are analysed in, Stepniewski & Keys 1984), and `v_i / 2 .. 0` upstream. The hind
//! disc sees that velocity over the fraction of its area inside the fore wake's cylinder.
//! Neglected: the wake's contraction (to `R / sqrt 2` far downstream), its skew in forward
//! flight beyond what the `separation` and `overlap` of [`tandem_geometry`] capture, and
//! the radial variation of `w` across the hind disc (the axis value is used).

use danaus_lie::Vec3;

use super::{ActuatorDisc, InflowSolution};
use crate::AeroError;

/// The development of an actuator disc's wake along its axis: `w(z) / v_i =
/// 1 + z / sqrt(z^2 + R^2)` at the signed distance `separation` = z (m, downstream
/// positive) from a disc of radius `radius` = R (m). 1 at the disc, 2 far downstream, 0 far
/// upstream.
pub fn wake_development(separation: f64, radius: f64) -> f64 {
    1.0 + separation / (separation * separation + radius * radius).sqrt()
}

/// The fraction of a circle of radius `r_hind` that lies inside a circle of radius
/// `r_fore` whose centre is `distance` away (the lens area of two circles over
/// `pi r_hind^2`), in `[0, 1]`.
pub fn circle_overlap_fraction(distance: f64, r_fore: f64, r_hind: f64) -> f64 {
    let (d, a, b) = (distance.abs(), r_fore, r_hind);
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        // One inside the other.
        return if a >= b { 1.0 } else { (a / b).powi(2) };
    }
    // Lens area of two intersecting circles.
    let alpha = ((d * d + a * a - b * b) / (2.0 * d * a))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((d * d + b * b - a * a) / (2.0 * d * b))
        .clamp(-1.0, 1.0)
        .acos();
    let lens =
        a * a * (alpha - alpha.sin() * alpha.cos()) + b * b * (beta - beta.sin() * beta.cos());
    (lens / (std::f64::consts::PI * b * b)).clamp(0.0, 1.0)
}

/// The overlap fraction and the downstream separation of a hind disc in a fore disc's
/// wake: the wake runs from `fore_centre` along `wake_direction` (the direction of the fore
/// induced velocity); `separation` is the hind centre's distance along it, and `overlap`
/// the fraction of the hind disc's equal-area circle inside the fore wake's cylinder
/// (equal-area radius), the centres' distance measured across the wake. Returns
/// `(overlap, separation)`.
///
/// # Errors
/// [`AeroError::InvalidDisc`] for a zero or non-finite wake direction or a non-finite
/// centre.
pub fn tandem_geometry(
    fore: &ActuatorDisc,
    fore_centre: &Vec3,
    hind: &ActuatorDisc,
    hind_centre: &Vec3,
    wake_direction: &Vec3,
) -> Result<(f64, f64), AeroError> {
    let n = wake_direction.norm();
    if !(n.is_finite() && n > 0.0) {
        return Err(AeroError::InvalidDisc {
            field: "wake_direction",
            value: n,
            reason: "must be a finite non-zero vector",
        });
    }
    let offset = hind_centre - fore_centre;
    if !offset.iter().all(|x| x.is_finite()) {
        return Err(AeroError::InvalidDisc {
            field: "disc centre",
            value: offset.norm(),
            reason: "must be finite",
        });
    }
    let along = wake_direction / n;
    let separation = offset.dot(&along);
    let across = (offset - separation * along).norm();
    let overlap =
        circle_overlap_fraction(across, fore.equivalent_radius(), hind.equivalent_radius());
    Ok((overlap, separation))
}

/// The fore pair's wake velocity averaged over the hind disc (m/s), to be added to the
/// hind pair's own induced velocity and free stream: `overlap w(z)` along the fore
/// solution, with `w(z) = |v_i| (1 + z / sqrt(z^2 + R^2))` ([`wake_development`]) at the
/// downstream `separation` = z (m) of the hind disc from `fore_disc` (radius R, the
/// equal-area radius), over the `overlap` fraction of the hind disc inside the fore wake
/// (see the module notes and [`tandem_geometry`]).
///
/// ```
/// use danaus_aero::induced::{ActuatorDisc, InflowSolution, tandem_wake};
/// use danaus_aero::Vec3;
/// let disc = ActuatorDisc::new(1e-3, Vec3::z())?;
/// let fore = InflowSolution { velocity: Vec3::new(0.0, 0.0, 0.5), ..InflowSolution::ZERO };
/// // Coplanar discs, half overlapped: half the fore downwash over the hind disc.
/// let w = tandem_wake(&fore, 0.5, 0.0, &disc)?;
/// assert!((w - Vec3::new(0.0, 0.0, 0.25)).norm() < 1e-15);
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
///
/// # Errors
/// [`AeroError::InvalidDisc`] for an overlap outside `[0, 1]` or a non-finite separation.
pub fn tandem_wake(
    fore: &InflowSolution,
    overlap: f64,
    separation: f64,
    fore_disc: &ActuatorDisc,
) -> Result<Vec3, AeroError> {
    if !(overlap.is_finite() && (0.0..=1.0).contains(&overlap)) {
        return Err(AeroError::InvalidDisc {
            field: "overlap",
            value: overlap,
            reason: "must be a fraction in [0, 1]",
        });
    }
    if !separation.is_finite() {
        return Err(AeroError::InvalidDisc {
            field: "separation",
            value: separation,
            reason: "must be finite",
        });
    }
    Ok(overlap * wake_development(separation, fore_disc.equivalent_radius()) * fore.velocity)
}
