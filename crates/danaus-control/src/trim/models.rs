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

/// A converged trim of any of the three free models, each at its own state size: what a
/// caller that chooses the model at run time holds ([`Self::model`] says which).
#[derive(Debug, Clone)]
pub enum AnyTrim {
    /// (63): state `(x, x_dot)`.
    Position(Box<Trim<0, 6>>),
    /// (62): state `(R; x, x_dot, Omega)`.
    Thorax(Box<Trim<1, 9>>),
    /// (57) with computed torques ([`FullPlant`]): state `(R, Q_R, Q_L, Q_A; x, x_dot,
    /// Omega, Omega_R, Omega_L, Omega_A)`.
    Full(Box<Trim<4, 18>>),
}

impl AnyTrim {
    /// The model trimmed.
    pub fn model(&self) -> danaus_dynamics::ModelKind {
        use danaus_dynamics::ModelKind;
        match self {
            AnyTrim::Position(_) => ModelKind::PrescribedThorax,
            AnyTrim::Thorax(_) => ModelKind::PrescribedWings,
            AnyTrim::Full(_) => ModelKind::Full,
        }
    }

    /// The trimmed parameters `p*`.
    pub fn params(&self) -> &Params {
        match self {
            AnyTrim::Position(t) => &t.params,
            AnyTrim::Thorax(t) => &t.params,
            AnyTrim::Full(t) => &t.params,
        }
    }

    /// The thorax's start velocity `x_dot(0)` (F_I, m/s).
    pub fn start_velocity(&self) -> danaus_lie::Vec3 {
        let v = |y: &[f64]| danaus_lie::Vec3::new(y[3], y[4], y[5]);
        match self {
            AnyTrim::Position(t) => v(t.start.vector.as_slice()),
            AnyTrim::Thorax(t) => v(t.start.vector.as_slice()),
            AnyTrim::Full(t) => v(t.start.vector.as_slice()),
        }
    }

    /// The moduli of the open-loop multipliers: the eigenvalues of the linearised
    /// wingbeat map on every parameter ([`crate::linearise`]), by decreasing modulus.
    ///
    /// # Errors
    /// The eigenvalue solver's failure.
    pub fn open_loop_moduli(&self) -> Result<Vec<f64>> {
        fn moduli<const K: usize, const M: usize>(t: &Trim<K, M>) -> Result<Vec<f64>> {
            let lin = crate::lqr::linearise(&t.sensitivity, &crate::params::Parameter::ALL)?;
            Ok(lin
                .open_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect())
        }
        match self {
            AnyTrim::Position(t) => moduli(t),
            AnyTrim::Thorax(t) => moduli(t),
            AnyTrim::Full(t) => moduli(t),
        }
    }

    /// The trim's report ([`Trim::report`]) with its open-loop moduli.
    ///
    /// # Errors
    /// As [`Self::open_loop_moduli`].
    pub fn report(&self) -> Result<crate::trim::TrimReport> {
        let moduli = self.open_loop_moduli()?;
        Ok(match self {
            AnyTrim::Position(t) => t.report(moduli),
            AnyTrim::Thorax(t) => t.report(moduli),
            AnyTrim::Full(t) => t.report(moduli),
        })
    }
}
