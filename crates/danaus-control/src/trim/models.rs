//! The trims of each free model at its own sizes (the coordinates and augmented vector
//! lengths of its sensitivities, so callers name none): (63) [`trim_prescribed_thorax`],
//! (62) [`trim_prescribed_wings`] and (57) [`trim_full`].
//!
//! The trim of the full model (57) goes by way of (62): the computed torque makes the joints of
//! (57) follow the kinematics exactly from a start on them, so a trim of (62) lifted to
//! the full state (joints on the kinematics at the trimmed `p`) is a trim of (57) to the
//! integration error. Trimming (62) first and then (57) from that lift replaces the
//! Newton iterations of (57) (30 coordinates, 44 Jacobian columns per stage) by those of
//! (62) (12 coordinates, 26 columns); (57) is left to confirm the trim and give its
//! sensitivities.

use danaus_dynamics::integrate::State;

use crate::error::Result;
use crate::params::{NP, Params};
use crate::plant::{FullPlant, PrescribedThorax, PrescribedWings};
use crate::sensitivity::power_augmented_len;
use crate::trim::{Trim, TrimSpec, trim_with_cost};

/// The augmented vector length of (63)'s sensitivities (`N = 6` coordinates).
const MA_63: usize = 6 + 36 + 6 * NP;
/// The augmented vector length of (62)'s sensitivities (`N = 12` coordinates).
const MA_62: usize = 9 + 144 + 12 * NP;
/// The augmented vector length of (57)'s sensitivities (`N = 30` coordinates).
const MA_57: usize = 18 + 900 + 30 * NP;

/// Trims (63) ([`trim_with_cost`] with `spec`, from the (63) state `y_guess` and
/// `p_guess`).
///
/// # Errors
/// As [`trim_with_cost`].
pub fn trim_prescribed_thorax(
    plant: &PrescribedThorax<'_>,
    y_guess: &State<0, 6>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> Result<Trim<0, 6>> {
    trim_with_cost::<_, 0, 6, 6, MA_63, { power_augmented_len(6, 6) }>(
        plant, y_guess, p_guess, spec,
    )
}

/// Trims (62) ([`trim_with_cost`] with `spec`, from the (62) state `y_guess` and
/// `p_guess`).
///
/// # Errors
/// As [`trim_with_cost`].
pub fn trim_prescribed_wings(
    plant: &PrescribedWings<'_>,
    y_guess: &State<1, 9>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> Result<Trim<1, 9>> {
    trim_with_cost::<_, 1, 9, 12, MA_62, { power_augmented_len(9, 12) }>(
        plant, y_guess, p_guess, spec,
    )
}

/// Trims the full model (57) for `spec` from the (62) start `y_guess` (the thorax state;
/// the joints start on the kinematics) and `p_guess`: first (62)
/// ([`FullPlant::prescribed_wings`], [`trim_prescribed_wings`]), then (57) by
/// [`trim_with_cost`] from the lifted (62) trim ([`FullPlant::from_thorax`]). The result
/// is (57)'s trim, its sensitivities and optimality those of (57); its `iterations`
/// count both stages and its `wall_time_s` is the whole.
///
/// # Errors
/// As [`trim_with_cost`], from either stage.
pub fn trim_full(
    plant: &FullPlant<'_>,
    y_guess: &State<1, 9>,
    p_guess: &Params,
    spec: &TrimSpec,
) -> Result<Trim<4, 18>> {
    let thorax = trim_prescribed_wings(&plant.prescribed_wings(), y_guess, p_guess, spec)?;
    let lifted = plant.from_thorax(&thorax.params, &thorax.start);
    let mut full = trim_with_cost::<_, 4, 18, 30, MA_57, { power_augmented_len(18, 30) }>(
        plant,
        &lifted,
        &thorax.params,
        spec,
    )?;
    full.iterations += thorax.iterations;
    full.wall_time_s += thorax.wall_time_s;
    Ok(full)
}
