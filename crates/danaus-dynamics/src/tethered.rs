//! Tethered loads: the aerodynamic force, moment and power of the prescribed wingbeat with
//! the body held at a constant velocity and attitude, as on a force balance (not in the
//! paper, whose loads are those of free flight; the blade-element model is its section III,
//! eqs. (18)-(38), summed over the wings as in eq. (52)).
//!
//! Every wing pair of the insect flaps ([`danaus_morphology::Insect::wing_pairs`]), each on
//! its own [`FlightKinematics`]; the first pair's wings are `right` and `left`, a further
//! pair's `<name>_right` and `<name>_left`.
//!
//! [`tethered_loads`] holds the thorax at the given velocity and attitude (`Omega = 0`: a
//! held body does not rotate), blows the given wind, runs every wing on its prescribed
//! kinematics for `wingbeats` wingbeats and takes the cycle means over the last one by the
//! periodic trapezoid rule on `samples_per_wingbeat` instants ([`Sampling`]). The
//! quasi-steady loads have no memory, so with periodic kinematics every wingbeat gives the
//! same means; the last is the one reported. The wing models are those of the free
//! flight's (62)/(63) ([`crate::pair_models_at`] at [`crate::pair_reynolds_numbers`]), so a
//! tethered and a free run fly the same wings.
//!
//! - Forces are resolved in the body frame `F_B` and the inertial frame `F_I` (NED);
//!   moments are taken about the thorax mass centre: `mu_i x (Q_i F_i) + Q_i M_i` per
//!   wing (the moment block of eq. 52).
//! - Power, the power the insect supplies to the air: with the chordwise model on
//!   ([`danaus_aero::AeroOptions::chordwise`]) the hinge power of all wings
//!   `sum_i -M_hinge_i . Omega_i` ([`danaus_aero::QuasiSteadyModel::hinge_load`]); else the
//!   vehicle power `-xi . f_a = -sum_i (F_i . v_root_i + M_i . (Q_i^T Omega + Omega_i))`
//!   of eq. (52)'s generalised force. [`PowerSource`] says which.
//! - `weight_ratio` is the mean vertical (upward, `-e3` of `F_I`) force over the weight
//!   `m g` of the whole insect.
//! - Non-dimensional units ([`Sampling::nondimensional`]): the reference length `R`
//!   (the species file's `reference_length`, else the first pair's span:
//!   [`danaus_morphology::Insect::reference_length`]), wingbeat frequency `f` and air
//!   density `rho` are 1, so forces are divided by `rho f^2 R^4`,
//!   moments by `rho f^2 R^5`, powers by `rho f^3 R^5` and times multiplied by `f`.
//! - [`body`]: the thorax's and abdomen's own loads ([`HeldBodies`]); [`induced`]: the
//!   momentum induced flow of every pair as a fixed point of the wingbeat; [`Terms`]: the
//!   means term by term.

use danaus_aero::{AeroOptions, QuasiSteadyModel};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Mat3, Vec3, WingSide};
use danaus_morphology::Insect;

pub mod body;
mod error;
mod held;
pub mod induced;
mod terms;
mod types;

pub use body::{BODY_NAMES, HeldBodies};
pub use error::TetheredError;
use held::run_held;
pub use terms::{TERM_COUNT, TermInstant, TermMeans, Terms};
pub use types::{
    BodyMeans, HeldBody, InducedReport, LoadInstant, PowerSource, Scales, TetheredLoads,
    TetheredRun, TetheredWing, WingInstant, WingMeans,
};

/// The largest `--wingbeats` of a tethered run (every wingbeat is evaluated; the loads of
/// a held body are periodic after the first, so more only costs time).
pub const MAX_LOAD_WINGBEATS: usize = 1000;

/// The most instants per wingbeat of a tethered run (the bound of a scenario's `[output]
/// samples_per_wingbeat`, which `danaus loads` samples at).
pub const MAX_SAMPLES_PER_WINGBEAT: usize = 10_000;

/// How a tethered run is sampled and reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Wingbeats run (at least 1, at most [`MAX_LOAD_WINGBEATS`]); the means are over the
    /// last.
    pub wingbeats: usize,
    /// Instants per wingbeat (at least 2, at most [`MAX_SAMPLES_PER_WINGBEAT`]): the
    /// periodic trapezoid rule of the means.
    pub samples_per_wingbeat: usize,
    /// Report in the units `R = f = rho = 1`.
    pub nondimensional: bool,
}

impl Sampling {
    /// The default number of wingbeats: three, so that the last (the one averaged) starts
    /// two wingbeats after any start transient of a wake or a held body.
    pub const DEFAULT_WINGBEATS: usize = 3;
    /// The default instants per wingbeat (the default of a scenario's `[output]
    /// samples_per_wingbeat`).
    pub const DEFAULT_SAMPLES_PER_WINGBEAT: usize = 200;

    /// Checks the bounds of the fields: `wingbeats` in `1..=`[`MAX_LOAD_WINGBEATS`],
    /// `samples_per_wingbeat` in `2..=`[`MAX_SAMPLES_PER_WINGBEAT`].
    ///
    /// # Errors
    /// [`TetheredError::Sampling`] naming the field and its bounds.
    pub fn validate(&self) -> Result<(), TetheredError> {
        if !(1..=MAX_LOAD_WINGBEATS).contains(&self.wingbeats) {
            return Err(TetheredError::Sampling(format!(
                "--wingbeats {} is outside [1, {MAX_LOAD_WINGBEATS}]",
                self.wingbeats
            )));
        }
        let n = self.samples_per_wingbeat;
        if !(2..=MAX_SAMPLES_PER_WINGBEAT).contains(&n) {
            return Err(TetheredError::Sampling(format!(
                "samples per wingbeat {n} is outside [2, {MAX_SAMPLES_PER_WINGBEAT}]"
            )));
        }
        Ok(())
    }
}

impl Default for Sampling {
    /// [`Sampling::DEFAULT_WINGBEATS`] wingbeats of
    /// [`Sampling::DEFAULT_SAMPLES_PER_WINGBEAT`] instants, dimensional.
    fn default() -> Self {
        Self {
            wingbeats: Self::DEFAULT_WINGBEATS,
            samples_per_wingbeat: Self::DEFAULT_SAMPLES_PER_WINGBEAT,
            nondimensional: false,
        }
    }
}

/// What a tethered run of a whole insect holds fixed: the insect, each pair's kinematics,
/// the aerodynamic options (with their `body` and `induced` parts), the held state and
/// the air.
#[derive(Debug, Clone, Copy)]
pub struct HeldInsect<'a> {
    /// A name for the report (the scenario's).
    pub name: &'a str,
    /// The insect (every wing pair flaps).
    pub insect: &'a Insect,
    /// One kinematics per wing pair of `insect`, in the order of
    /// [`Insect::wing_pairs`]; the first also sets the period, the start of the averaging
    /// and the abdomen's motion.
    pub pair_kinematics: &'a [FlightKinematics],
    /// The aerodynamic options: the wings' ([`crate::pair_models_at`] resolves them per
    /// pair), the bodies' own loads when `body.enabled`, the induced flow when
    /// `induced.enabled`.
    pub aero: &'a AeroOptions,
    /// The held attitude `R` (`F_B -> F_I`).
    pub attitude: Mat3,
    /// The held velocity `x_dot` in `F_I` (m/s).
    pub velocity: Vec3,
    /// The wind in `F_I` (m/s).
    pub wind: Vec3,
    /// The start time `t0` of the run (s).
    pub t0: f64,
}

/// The two wings of one mirror pair on the prescribed kinematics: `right` and `left` with
/// the given name prefix (`""` or e.g. `"hind_"`).
///
/// # Errors
/// [`TetheredError::Aero`] for options the aerodynamic model rejects.
pub fn wing_pair<'a>(
    prefix: &str,
    planform: &danaus_morphology::WingPlanform,
    right_root: Vec3,
    air_density: f64,
    options: &AeroOptions,
    kinematics: &'a FlightKinematics,
) -> Result<[TetheredWing<'a>; 2], TetheredError> {
    let model = QuasiSteadyModel::new(planform, air_density, options.clone())?;
    Ok(wing_pair_of(prefix, model, right_root, kinematics))
}

/// [`wing_pair`] with the pair's wing model given.
fn wing_pair_of<'a>(
    prefix: &str,
    model: QuasiSteadyModel,
    right_root: Vec3,
    kinematics: &'a FlightKinematics,
) -> [TetheredWing<'a>; 2] {
    [
        TetheredWing {
            name: format!("{prefix}right"),
            side: WingSide::Right,
            root: right_root,
            model: model.clone(),
            motion: Box::new(move |t| kinematics.right_wing(t)),
        },
        TetheredWing {
            name: format!("{prefix}left"),
            side: WingSide::Left,
            root: Vec3::new(right_root.x, -right_root.y, right_root.z),
            model,
            motion: Box::new(move |t| kinematics.left_wing(t)),
        },
    ]
}

/// The tethered loads of a held insect (see the [module documentation](self)).
///
/// ```
/// use danaus_dynamics::tethered::{HeldInsect, Sampling, tethered_loads};
/// use danaus_aero::AeroOptions;
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::{Mat3, Vec3};
/// use danaus_morphology::Insect;
/// let insect = Insect::monarch();
/// let kinematics = [FlightKinematics::monarch_paper()];
/// let held = HeldInsect {
///     name: "monarch",
///     insect: &insect,
///     pair_kinematics: &kinematics,
///     aero: &AeroOptions::default(),
///     attitude: Mat3::identity(),
///     velocity: Vec3::new(1.0, 0.0, -0.3),
///     wind: Vec3::zeros(),
///     t0: 0.0,
/// };
/// let sampling = Sampling { wingbeats: 1, samples_per_wingbeat: 100, nondimensional: false };
/// let s = tethered_loads(&held, &sampling)?.summary;
/// assert!(s.mean_force_body_N[1].abs() < 1e-12 * s.weight_N); // symmetric wingbeat
/// # Ok::<(), danaus_dynamics::tethered::TetheredError>(())
/// ```
///
/// # Errors
/// [`TetheredError::NoKinematics`] without a kinematics per pair,
/// [`TetheredError::Sampling`] for a sampling out of range, the errors of the wing models
/// ([`TetheredError::Dynamics`]) and of the bodies' and the induced flow's aerodynamics
/// ([`TetheredError::Aero`]), and [`TetheredError::InducedFlow`] for an induced flow that
/// does not converge.
pub fn tethered_loads(
    held: &HeldInsect<'_>,
    sampling: &Sampling,
) -> Result<TetheredRun, TetheredError> {
    let insect = held.insect;
    let pair_kinematics = held.pair_kinematics;
    if pair_kinematics.is_empty() || pair_kinematics.len() != insect.wing_pair_count() {
        return Err(TetheredError::NoKinematics {
            pairs: insect.wing_pair_count(),
            kinematics: pair_kinematics.len(),
        });
    }
    let kinematics = &pair_kinematics[0];
    let aero = held.aero;
    let nu = aero.body.kinematic_viscosity_for(insect);
    let n = sampling.samples_per_wingbeat.max(2);
    let period = kinematics.period();
    let times: Vec<f64> = (0..n)
        .map(|k| held.t0 + period * k as f64 / n as f64)
        .collect();
    // The wing models and Reynolds numbers of the free flight's (62)/(63), so that a
    // tethered and a free run of a scenario fly the same wings.
    let reynolds = crate::pair_reynolds_numbers(insect, pair_kinematics, nu);
    let models = crate::pair_models_at(insect, &reynolds, aero)?;
    let mut wings = Vec::with_capacity(2 * pair_kinematics.len());
    let mut geometry = Vec::with_capacity(pair_kinematics.len());
    let mut warnings = Vec::new();
    for (k, (pair, motion)) in insect.wing_pairs().iter().zip(pair_kinematics).enumerate() {
        let prefix = if k == 0 {
            String::new()
        } else {
            format!("{}_", pair.name)
        };
        let phi = move |t: f64| motion.wing_angles(WingSide::Right, t)[0].phi;
        let span = pair.planform.span();
        if let Some(w) = aero.fitted_range_warning(&pair.planform, reynolds[k]) {
            warnings.push(format!("{} pair: {w}", pair.name));
        }
        wings.extend(wing_pair_of(
            &prefix,
            models[k].clone(),
            pair.right.joint,
            motion,
        ));
        geometry.push(induced::PairGeometry {
            name: pair.name.clone(),
            wings: [2 * k, 2 * k + 1],
            span,
            beta: motion.stroke_plane_angle(),
            phi: Box::new(phi),
        });
    }
    let body = HeldBody {
        name: held.name.to_string(),
        attitude: held.attitude,
        velocity: held.velocity,
        wind: held.wind,
        t0: held.t0,
        frequency: kinematics.frequency(),
        weight: insect.total_mass() * insect.gravity,
        scales: Scales::new(
            insect.reference_length(),
            kinematics.frequency(),
            insect.air_density,
        ),
    };
    let bodies = if aero.body.enabled {
        Some(HeldBodies::new(insect, kinematics, &aero.body)?)
    } else {
        None
    };
    if !aero.induced.enabled {
        let mut run = run_held(&wings, &body, sampling, None, bodies.as_ref())?;
        run.summary.warnings = warnings;
        return Ok(run);
    }
    let setting = induced::InflowSetting {
        attitude: &body.attitude,
        velocity: &body.velocity,
        wind: &body.wind,
        air_density: insect.air_density,
        times: &times,
    };
    let (air, pairs) = induced::solve_inflow(&wings, &geometry, &setting, &aero.induced)?;
    let mut run = run_held(&wings, &body, sampling, Some(&air), bodies.as_ref())?;
    let dry = run_held(&wings, &body, sampling, None, None)?.summary;
    let s = &mut run.summary;
    for (w, d) in s.per_wing.iter_mut().zip(&dry.per_wing) {
        w.wake_share = Some(w.terms.minus(&d.terms));
    }
    s.induced = Some(InducedReport {
        wake_share: s.terms.minus(&dry.terms),
        mean_power_without_wake_W: dry.per_wing.iter().map(|w| w.mean_power_W).sum(),
        induced_power_W: pairs.iter().map(|p| p.induced_power_W).sum::<f64>()
            / if sampling.nondimensional {
                body.scales.power_W
            } else {
                1.0
            },
        pairs,
    });
    s.warnings = warnings;
    Ok(run)
}

/// The tethered loads of any set of wings on a held body.
///
/// # Errors
/// [`TetheredError::Sampling`] for a sampling out of range, [`TetheredError::NoWings`].
pub fn tethered_loads_of(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    sampling: &Sampling,
) -> Result<TetheredRun, TetheredError> {
    tethered_loads_in_air(wings, body, sampling, None)
}

/// [`tethered_loads_of`] with, per wing, an air velocity (`F_I`) added to the wind its
/// blade elements see (the induced flow of its pair, [`induced`]); `None` is the wind
/// alone.
///
/// # Errors
/// [`TetheredError::Sampling`] for a sampling out of range, [`TetheredError::NoWings`],
/// or [`TetheredError::AirPerWing`] for an `air` of another length than `wings`.
pub fn tethered_loads_in_air(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    sampling: &Sampling,
    air: Option<&[Vec3]>,
) -> Result<TetheredRun, TetheredError> {
    run_held(wings, body, sampling, air, None)
}
