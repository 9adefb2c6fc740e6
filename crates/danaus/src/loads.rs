//! Tethered loads of a scenario: the aerodynamic force, moment and power of the prescribed
//! wingbeat with the body held at the scenario's start, as on a force balance. The
//! computation is [`danaus_dynamics::tethered`] (the blade-element model of section III,
//! eqs. (18)-(38), summed over the wings as in eq. (52)); this module is its adapter from a
//! [`Resolved`] scenario and the written forms (`loads.json`, the CSV columns).
//!
//! Every wing pair of the insect flaps ([`danaus_morphology::Insect::wing_pairs`]): the
//! first on the scenario's kinematics, a further pair on its `[pair_kinematics]` entry
//! (else the same kinematics); the first pair's wings are `right` and `left`, a further
//! pair's `<name>_right` and `<name>_left`.
//!
//! [`tethered_loads`] holds the thorax at the scenario's `[initial]` velocity and attitude
//! (`R = exp(theta_B e2^)` with `thorax_pitch_deg`, else the thorax pitch law at `t0`;
//! `Omega = 0`: a held body does not rotate), blows the scenario's wind and runs every wing
//! on its prescribed kinematics for `wingbeats` wingbeats; the cycle means are over the
//! last one (see [`danaus_dynamics::tethered`] for the frames, the power and the
//! non-dimensional units).

use danaus_dynamics::tethered::{self as engine, Sampling};
use danaus_lie::Vec3;

use crate::error::{Error, Result};
use crate::resolve::Resolved;

mod output;

pub use danaus_dynamics::tethered::{
    BODY_NAMES, BodyMeans, HeldBodies, HeldBody, InducedReport, LoadInstant, MAX_LOAD_WINGBEATS,
    PowerSource, Scales, TERM_COUNT, TermInstant, TermMeans, Terms, TetheredLoads, TetheredRun,
    TetheredWing, WingInstant, WingMeans, induced,
};
pub use output::{LoadsTable, summary_json};

// The tethered run's bound on the instants per wingbeat is the scenario's.
const _: () =
    assert!(crate::scenario::MAX_SAMPLES_PER_WINGBEAT as usize == engine::MAX_SAMPLES_PER_WINGBEAT);

/// How a tethered run is sampled and reported, as `danaus loads` and `danaus.loads()` ask
/// for it. [`Default`] holds every field's default, which both read; [`Self::validate`]
/// holds the limits both check (danaus-dynamics' [`Sampling`], which the run checks
/// again).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadsOptions {
    /// Wingbeats run (at least 1, at most [`MAX_LOAD_WINGBEATS`]); the means are over the
    /// last. Default [`Self::DEFAULT_WINGBEATS`].
    pub wingbeats: usize,
    /// Instants per wingbeat (at least 2, at most the scenario's bound): the periodic
    /// trapezoid rule of the means. Default [`Sampling::DEFAULT_SAMPLES_PER_WINGBEAT`]
    /// (the command line and Python take the scenario's `[output] samples_per_wingbeat`,
    /// [`Self::for_scenario`]).
    pub samples_per_wingbeat: usize,
    /// Report in the units `R = f = rho = 1`. Default `false`.
    pub nondimensional: bool,
}

impl LoadsOptions {
    /// The default number of wingbeats run ([`Sampling::DEFAULT_WINGBEATS`]).
    pub const DEFAULT_WINGBEATS: usize = Sampling::DEFAULT_WINGBEATS;

    /// Checks the fields' bounds ([`Sampling::validate`]).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field and its bounds.
    pub fn validate(&self) -> Result<()> {
        self.sampling()
            .validate()
            .map_err(|e| Error::Invalid(format!("loads: {e}")))
    }

    /// The options of a tethered run of `scenario`: its `[output] samples_per_wingbeat`
    /// instants per wingbeat (what `danaus loads` uses), `wingbeats` and the units.
    ///
    /// ```
    /// use danaus::Scenario;
    /// use danaus::loads::LoadsOptions;
    /// let mut scenario = Scenario::monarch_default();
    /// scenario.output.samples_per_wingbeat = 48;
    /// let o = LoadsOptions::for_scenario(&scenario, 2, false)?;
    /// assert_eq!(o.samples_per_wingbeat, 48);
    /// # Ok::<(), danaus::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Scenario`] naming `[output] samples_per_wingbeat` when it is below 2 (the
    /// periodic trapezoid rule needs two instants); [`Self::validate`]'s errors.
    pub fn for_scenario(
        scenario: &crate::Scenario,
        wingbeats: usize,
        nondimensional: bool,
    ) -> Result<Self> {
        let options = Self {
            wingbeats,
            samples_per_wingbeat: crate::resolve::tethered_samples(scenario)?,
            nondimensional,
        };
        options.validate()?;
        Ok(options)
    }

    /// The sampling of [`danaus_dynamics::tethered`] these options ask for.
    pub fn sampling(&self) -> Sampling {
        Sampling {
            wingbeats: self.wingbeats,
            samples_per_wingbeat: self.samples_per_wingbeat,
            nondimensional: self.nondimensional,
        }
    }
}

impl Default for LoadsOptions {
    fn default() -> Self {
        let d = Sampling::default();
        Self {
            wingbeats: d.wingbeats,
            samples_per_wingbeat: d.samples_per_wingbeat,
            nondimensional: d.nondimensional,
        }
    }
}

/// The two wings of one mirror pair on the prescribed kinematics
/// ([`danaus_dynamics::tethered::wing_pair`]).
///
/// # Errors
/// [`Error::Aero`] for options the aerodynamic model rejects.
pub fn wing_pair<'a>(
    prefix: &str,
    planform: &danaus_morphology::WingPlanform,
    right_root: Vec3,
    air_density: f64,
    options: &danaus_aero::AeroOptions,
    kinematics: &'a danaus_kinematics::FlightKinematics,
) -> Result<[TetheredWing<'a>; 2]> {
    engine::wing_pair(
        prefix,
        planform,
        right_root,
        air_density,
        options,
        kinematics,
    )
    .map_err(|e| Error::tethered(prefix, e))
}

/// The tethered loads of a resolved scenario (see the [module documentation](self)).
///
/// ```
/// use danaus::Scenario;
/// use danaus::loads::{LoadsOptions, tethered_loads};
/// let resolved = Scenario::monarch_default().resolve()?;
/// let run = tethered_loads(&resolved, &LoadsOptions { wingbeats: 1, ..Default::default() })?;
/// let s = &run.summary;
/// assert!(s.weight_ratio > 0.0); // the Monarch's wings lift on a held body
/// assert!(s.mean_force_body_N[1].abs() < 1e-12 * s.weight_N); // symmetric wingbeat
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// [`Error::Invalid`] for options out of range or a scenario without aerodynamics; the
/// errors of the aerodynamic model and of the thorax kinematics at `t0`;
/// [`Error::Scenario`] naming `[dynamics.aero.induced]` for an induced flow that does not
/// converge.
pub fn tethered_loads(resolved: &Resolved, options: &LoadsOptions) -> Result<TetheredRun> {
    let scenario = &resolved.scenario;
    if !scenario.dynamics.aerodynamics {
        return Err(Error::Invalid(format!(
            "scenario {}: [dynamics] aerodynamics = false leaves no loads to compute",
            scenario.display_name()
        )));
    }
    let pair_kinematics = resolved.pair_kinematics()?;
    let held = resolved.held_insect(&pair_kinematics)?;
    engine::tethered_loads(&held, &options.sampling())
        .map_err(|e| Error::tethered(scenario.display_name(), e))
}

/// The tethered loads of any set of wings on a held body
/// ([`danaus_dynamics::tethered::tethered_loads_of`]).
///
/// # Errors
/// [`Error::Invalid`] for options out of range or no wings.
pub fn tethered_loads_of(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &LoadsOptions,
) -> Result<TetheredRun> {
    tethered_loads_in_air(wings, body, options, None)
}

/// [`tethered_loads_of`] with, per wing, an air velocity (`F_I`) added to the wind its
/// blade elements see ([`danaus_dynamics::tethered::tethered_loads_in_air`]).
///
/// # Errors
/// [`Error::Invalid`] for options out of range, no wings, or an `air` of another length
/// than `wings`.
pub fn tethered_loads_in_air(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &LoadsOptions,
    air: Option<&[Vec3]>,
) -> Result<TetheredRun> {
    engine::tethered_loads_in_air(wings, body, &options.sampling(), air)
        .map_err(|e| Error::tethered(&body.name, e))
}
