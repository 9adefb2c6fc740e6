//! The data of a tethered run: the cycle means ([`TetheredLoads`], per wing and per
//! body), the instants, the held body and its wings (moved out of the facade's `loads`,
//! unchanged).

#![allow(non_snake_case)]

use danaus_aero::{QuasiSteadyModel, WingSide};
use danaus_kinematics::AttitudeMotion;
use danaus_lie::{Mat3, Vec3};
use serde::Serialize;

use super::induced;
use super::terms::{TERM_COUNT, TermInstant, TermMeans, Terms};

/// Which power [`TetheredLoads::mean_power_W`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PowerSource {
    /// `sum_i -M_hinge_i . Omega_i`, the forces at their chordwise points.
    Hinge,
    /// `-xi . f_a`, the forces on the span axes (eq. 52).
    Vehicle,
}

/// The reference scales of the non-dimensional units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Scales {
    /// Reference length `R` (m): the species file's `reference_length`, else the span of
    /// the first pair's wing.
    pub length_m: f64,
    /// Wingbeat frequency `f` (Hz).
    pub frequency_Hz: f64,
    /// Air density `rho` (kg/m^3).
    pub air_density_kgpm3: f64,
    /// `rho f^2 R^4` (N).
    pub force_N: f64,
    /// `rho f^2 R^5` (N m).
    pub moment_Nm: f64,
    /// `rho f^3 R^5` (W).
    pub power_W: f64,
}

impl Scales {
    /// The scales of `R`, `f`, `rho`.
    pub fn new(length: f64, frequency: f64, air_density: f64) -> Self {
        let force = air_density * frequency.powi(2) * length.powi(4);
        Self {
            length_m: length,
            frequency_Hz: frequency,
            air_density_kgpm3: air_density,
            force_N: force,
            moment_Nm: force * length,
            power_W: force * length * frequency,
        }
    }
}

/// One wing's cycle means.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct WingMeans {
    /// The wing's name (`right`, `left`, `hind_right`, ...).
    pub name: String,
    /// Mean force in `F_B`.
    pub mean_force_body_N: [f64; 3],
    /// Mean force in `F_I`.
    pub mean_force_inertial_N: [f64; 3],
    /// Mean moment about the thorax mass centre in `F_B`.
    pub mean_moment_body_Nm: [f64; 3],
    /// Mean power supplied to the air by this wing ([`PowerSource`]).
    pub mean_power_W: f64,
    /// The means term by term ([`Terms`]; their forces and moments sum to this wing's,
    /// their powers to its vehicle power).
    pub terms: Terms,
    /// The wake's share of this wing's terms (with minus without the induced velocity),
    /// when the induced flow is on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wake_share: Option<Terms>,
}

/// The summary of a tethered run: what `loads.json` holds (its keys are the interface).
/// In non-dimensional units ([`Self::units`]) every `_N`, `_Nm`, `_W` value is divided by
/// the matching scale of [`Self::scales`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct TetheredLoads {
    /// The scenario's name.
    pub scenario: String,
    /// The aerodynamic profile that ran (`paper`, `as-run`, `extended`;
    /// [`danaus_aero::AeroProfile`]).
    pub profile: String,
    /// `"SI"` or the non-dimensional units used.
    pub units: String,
    /// The scales of the non-dimensional units (always given).
    pub scales: Scales,
    /// Wingbeats run.
    pub wingbeats: usize,
    /// Instants per wingbeat of the means.
    pub samples_per_wingbeat: usize,
    /// The averaging window `[t_start, t_end]` (s; wingbeats when non-dimensional).
    pub window: [f64; 2],
    /// The held thorax pitch `theta_B` (deg).
    pub thorax_pitch_deg: f64,
    /// The held velocity `x_dot` in `F_I` (m/s, NED).
    pub velocity_mps: [f64; 3],
    /// The wind in `F_I` (m/s, NED).
    pub wind_mps: [f64; 3],
    /// Mean total force in `F_B`.
    pub mean_force_body_N: [f64; 3],
    /// Mean total force in `F_I`.
    pub mean_force_inertial_N: [f64; 3],
    /// Mean total moment about the thorax mass centre in `F_B`.
    pub mean_moment_body_Nm: [f64; 3],
    /// Mean total moment in `F_I`.
    pub mean_moment_inertial_Nm: [f64; 3],
    /// Mean power supplied to the air by all wings.
    pub mean_power_W: f64,
    /// Which power `mean_power_W` is.
    pub power_source: PowerSource,
    /// The formula of `mean_power_W`, in words.
    pub power_definition: String,
    /// The weight `m g` of the whole insect.
    pub weight_N: f64,
    /// Mean upward force (`-e3` of `F_I`) over the weight.
    pub weight_ratio: f64,
    /// `|mean force (N samples) - mean force (N/2 samples)|` in `F_B`: an estimate of the
    /// averaging error of the force (0 when N is odd).
    pub quadrature_error_estimate_N: f64,
    /// The means term by term, summed over the wings.
    pub terms: Terms,
    /// Every wing's means.
    pub per_wing: Vec<WingMeans>,
    /// The thorax's and abdomen's own loads (`[dynamics.aero.body] enabled`), each
    /// separately; they are included in the totals above. Empty (omitted) otherwise.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodyMeans>,
    /// The induced flow (`[dynamics.aero.induced] enabled`): per pair the fixed point, and
    /// the wake's share of the means. Omitted otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub induced: Option<InducedReport>,
    /// Validity warnings of the run (a fitted coefficient model outside its ranges).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// One body's cycle means ([`super::body`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyMeans {
    /// `thorax` or `abdomen`.
    pub name: String,
    /// The means: force in `F_B`, moment about the thorax mass centre, power to the air.
    #[serde(flatten)]
    pub means: TermMeans,
}

/// The induced flow of a tethered run ([`induced`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct InducedReport {
    /// Per wing pair: disc, fixed point, induced power.
    pub pairs: Vec<induced::PairInflow>,
    /// The wake's share of the wings' means, term by term: the means with the induced
    /// velocity minus the means of the same wingbeat without it (all wings).
    pub wake_share: Terms,
    /// The wings' mean power without the induced velocity (`mean_power_W`'s source).
    pub mean_power_without_wake_W: f64,
    /// The sum over the pairs of `k T |v_i|` (in the run's units; the pairs' own values
    /// are SI).
    pub induced_power_W: f64,
}

/// One wing's load at one instant, body frame, moment about the thorax mass centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingInstant {
    /// Force in `F_B`.
    pub force_body: Vec3,
    /// Moment about the thorax mass centre in `F_B`.
    pub moment_body: Vec3,
    /// Power supplied to the air.
    pub power: f64,
    /// The load term by term ([`Terms::NAMES`]).
    pub terms: [TermInstant; TERM_COUNT],
}

/// The loads at one instant of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadInstant {
    /// Time (s; wingbeats when non-dimensional).
    pub t: f64,
    /// Per wing, in the order of [`TetheredLoads::per_wing`].
    pub wings: Vec<WingInstant>,
    /// Per body ([`super::BODY_NAMES`]) when the body aerodynamics is on, else empty.
    pub bodies: Vec<TermInstant>,
}

/// A tethered run: the summary and the time series of every wingbeat run (the last
/// wingbeat's `samples_per_wingbeat + 1` instants close the series).
#[derive(Debug, Clone, PartialEq)]
pub struct TetheredRun {
    /// The summary (`loads.json`).
    pub summary: TetheredLoads,
    /// The instants, in time order, `wingbeats * samples_per_wingbeat + 1` of them.
    pub series: Vec<LoadInstant>,
    /// The held attitude `R` (`F_B -> F_I`), for the inertial components of the series.
    pub attitude: Mat3,
}

/// One wing of a tethered insect: its aerodynamic model, hinge and prescribed motion.
pub struct TetheredWing<'a> {
    /// Name in the outputs (`right`, `left`, ...).
    pub name: String,
    /// Which side (sets the span direction `+-e2` of the wing frame).
    pub side: WingSide,
    /// The hinge `mu_i` in `F_B` (m).
    pub root: Vec3,
    /// The wing's quasi-steady model (its planform, the air, the options).
    pub model: QuasiSteadyModel,
    /// `Q_i(t)`, `Omega_i(t)`, `Omega_i_dot(t)` relative to the thorax.
    pub motion: Box<dyn Fn(f64) -> AttitudeMotion + Send + Sync + 'a>,
}

impl std::fmt::Debug for TetheredWing<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TetheredWing")
            .field("name", &self.name)
            .field("side", &self.side)
            .field("root", &self.root)
            .finish_non_exhaustive()
    }
}

/// The held body, the air and what the report needs besides the wings.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldBody {
    /// A name for the report.
    pub name: String,
    /// Attitude `R` (`F_B -> F_I`).
    pub attitude: Mat3,
    /// Velocity `x_dot` in `F_I` (m/s).
    pub velocity: Vec3,
    /// Wind in `F_I` (m/s).
    pub wind: Vec3,
    /// Start time `t0` (s).
    pub t0: f64,
    /// Wingbeat frequency `f` (Hz).
    pub frequency: f64,
    /// Weight `m g` (N).
    pub weight: f64,
    /// The scales of the non-dimensional units.
    pub scales: Scales,
}
