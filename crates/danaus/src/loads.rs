//! Tethered loads: the aerodynamic force, moment and power of the prescribed wingbeat with
//! the body held at a constant velocity and attitude, as on a force balance (not in the
//! paper, whose loads are those of free flight; the blade-element model is its section III,
//! eqs. (18)-(38), summed over the wings as in eq. (52)).
//!
//! Every wing pair of the insect flaps ([`danaus_morphology::Insect::wing_pairs`]): the
//! first on the scenario's kinematics, a further pair on its `[pair_kinematics]` entry
//! (else the same kinematics); the first pair's wings are `right` and `left`, a further
//! pair's `<name>_right` and `<name>_left`.
//!
//! [`tethered_loads`] holds the thorax at the scenario's `[initial]` velocity and attitude
//! (`R = exp(theta_B e2^)` with `thorax_pitch_deg`, else the thorax pitch law at `t0`;
//! `Omega = 0`: a held body does not rotate), blows the scenario's wind, runs every wing on
//! its prescribed kinematics for `wingbeats` wingbeats and takes the cycle means over the
//! last one by the periodic trapezoid rule on `samples_per_wingbeat` instants. The
//! quasi-steady loads have no memory, so with periodic kinematics every wingbeat gives the
//! same means; the last is the one reported.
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
//! - Non-dimensional units ([`LoadsOptions::nondimensional`]): wing length `R`, wingbeat
//!   frequency `f` and air density `rho` are 1, so forces are divided by `rho f^2 R^4`,
//!   moments by `rho f^2 R^5`, powers by `rho f^3 R^5` and times multiplied by `f`.

use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, WingSide};
use serde::Serialize;

use crate::error::{Error, Result};
use crate::resolve::Resolved;

/// The largest `--wingbeats` of a tethered run (every wingbeat is evaluated; the loads of
/// a held body are periodic after the first, so more only costs time).
pub const MAX_LOAD_WINGBEATS: usize = 1000;

/// How a tethered run is sampled and reported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadsOptions {
    /// Wingbeats run (at least 1, at most [`MAX_LOAD_WINGBEATS`]); the means are over the
    /// last.
    pub wingbeats: usize,
    /// Instants per wingbeat (at least 2): the periodic trapezoid rule of the means.
    pub samples_per_wingbeat: usize,
    /// Report in the units `R = f = rho = 1`.
    pub nondimensional: bool,
}

impl Default for LoadsOptions {
    fn default() -> Self {
        Self {
            wingbeats: 3,
            samples_per_wingbeat: 200,
            nondimensional: false,
        }
    }
}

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
    /// Wing length `R` (m): the span of the first pair's wing.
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
}

/// The summary of a tethered run: what `loads.json` holds (its keys are the interface).
/// In non-dimensional units ([`Self::units`]) every `_N`, `_Nm`, `_W` value is divided by
/// the matching scale of [`Self::scales`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct TetheredLoads {
    /// The scenario's name.
    pub scenario: String,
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
    /// Every wing's means.
    pub per_wing: Vec<WingMeans>,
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
}

/// The loads at one instant of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadInstant {
    /// Time (s; wingbeats when non-dimensional).
    pub t: f64,
    /// Per wing, in the order of [`TetheredLoads::per_wing`].
    pub wings: Vec<WingInstant>,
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

/// The two wings of one mirror pair on the prescribed kinematics: `right` and `left` with
/// the given name prefix (`""` or e.g. `"hind_"`).
///
/// # Errors
/// [`Error::Aero`] for options the aerodynamic model rejects.
pub fn wing_pair<'a>(
    prefix: &str,
    planform: &danaus_morphology::WingPlanform,
    right_root: Vec3,
    air_density: f64,
    options: &AeroOptions,
    kinematics: &'a FlightKinematics,
) -> Result<[TetheredWing<'a>; 2]> {
    let model = QuasiSteadyModel::new(planform, air_density, options.clone())?;
    Ok([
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
    ])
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
/// errors of the aerodynamic model and of the thorax kinematics at `t0`.
pub fn tethered_loads(resolved: &Resolved, options: &LoadsOptions) -> Result<TetheredRun> {
    let scenario = &resolved.scenario;
    if !scenario.dynamics.aerodynamics {
        return Err(Error::Invalid(format!(
            "scenario {}: [dynamics] aerodynamics = false leaves no loads to compute",
            scenario.display_name()
        )));
    }
    let insect = &resolved.insect;
    let kinematics = &resolved.kinematics;
    let (attitude, _) = scenario.initial.thorax_start(kinematics)?;
    let pair_kinematics = resolved.pair_kinematics()?;
    let mut wings = Vec::with_capacity(2 * pair_kinematics.len());
    for (k, (pair, motion)) in insect.wing_pairs().iter().zip(&pair_kinematics).enumerate() {
        let prefix = if k == 0 {
            String::new()
        } else {
            format!("{}_", pair.name)
        };
        wings.extend(wing_pair(
            &prefix,
            &pair.planform,
            pair.right.joint,
            insect.air_density,
            &scenario.dynamics.aero,
            motion,
        )?);
    }
    let body = HeldBody {
        name: scenario.display_name().to_string(),
        attitude,
        velocity: Vec3::from(scenario.initial.velocity),
        wind: Vec3::from(scenario.dynamics.wind),
        t0: scenario.initial.time,
        frequency: kinematics.frequency(),
        weight: insect.total_mass() * insect.gravity,
        scales: Scales::new(
            insect.wing().span(),
            kinematics.frequency(),
            insect.air_density,
        ),
    };
    tethered_loads_of(&wings, &body, options)
}

/// The tethered loads of any set of wings on a held body.
///
/// # Errors
/// [`Error::Invalid`] for options out of range or no wings.
pub fn tethered_loads_of(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &LoadsOptions,
) -> Result<TetheredRun> {
    if !(1..=MAX_LOAD_WINGBEATS).contains(&options.wingbeats) {
        return Err(Error::Invalid(format!(
            "--wingbeats {} is outside [1, {MAX_LOAD_WINGBEATS}]",
            options.wingbeats
        )));
    }
    let n = options.samples_per_wingbeat;
    if !(2..=crate::scenario::MAX_SAMPLES_PER_WINGBEAT as usize).contains(&n) {
        return Err(Error::Invalid(format!(
            "samples per wingbeat {n} is outside [2, {}]",
            crate::scenario::MAX_SAMPLES_PER_WINGBEAT
        )));
    }
    if wings.is_empty() {
        return Err(Error::Invalid("a tethered insect needs wings".into()));
    }
    let period = 1.0 / body.frequency;
    let chordwise = wings.iter().any(|w| w.model.options().chordwise.is_some());
    let thorax = ThoraxState {
        attitude: body.attitude,
        velocity: body.velocity,
        ..ThoraxState::at_rest()
    };
    let total = options.wingbeats * n;
    let (fs, ms, ps, ts) = if options.nondimensional {
        let s = &body.scales;
        (s.force_N, s.moment_Nm, s.power_W, body.frequency)
    } else {
        (1.0, 1.0, 1.0, 1.0)
    };
    let mut series = Vec::with_capacity(total + 1);
    for k in 0..=total {
        let t = body.t0 + period * k as f64 / n as f64;
        let loads = wings
            .iter()
            .map(|w| {
                let i = wing_instant(w, &thorax, &body.wind, (w.motion)(t), chordwise);
                WingInstant {
                    force_body: i.force_body / fs,
                    moment_body: i.moment_body / ms,
                    power: i.power / ps,
                }
            })
            .collect();
        series.push(LoadInstant {
            t: t * ts,
            wings: loads,
        });
    }
    // The last wingbeat: instants total-n .. total-1 (the periodic trapezoid rule).
    let last = &series[total - n..total];
    let mean = |pick: &dyn Fn(&LoadInstant) -> Vec3, every: usize| {
        let picked: Vec<Vec3> = last.iter().step_by(every).map(pick).collect();
        picked.iter().sum::<Vec3>() / picked.len() as f64
    };
    let r = body.attitude;
    let mut per_wing = Vec::with_capacity(wings.len());
    for (i, w) in wings.iter().enumerate() {
        let f = mean(&|s| s.wings[i].force_body, 1);
        let m = mean(&|s| s.wings[i].moment_body, 1);
        let p = last.iter().map(|s| s.wings[i].power).sum::<f64>() / n as f64;
        per_wing.push(WingMeans {
            name: w.name.clone(),
            mean_force_body_N: f.into(),
            mean_force_inertial_N: (r * f).into(),
            mean_moment_body_Nm: m.into(),
            mean_power_W: p,
        });
    }
    let force_of = |s: &LoadInstant| s.wings.iter().map(|w| w.force_body).sum::<Vec3>();
    let f = mean(&force_of, 1);
    let quadrature_error = if n % 2 == 0 {
        (f - mean(&force_of, 2)).norm()
    } else {
        0.0
    };
    let m = mean(&|s| s.wings.iter().map(|w| w.moment_body).sum::<Vec3>(), 1);
    let power = per_wing.iter().map(|w| w.mean_power_W).sum();
    let f_inertial = r * f;
    let weight = body.weight / fs;
    let (power_source, power_definition) = if chordwise {
        (
            PowerSource::Hinge,
            "sum over the wings of -M_hinge . Omega_i (the forces at their chordwise points)",
        )
    } else {
        (
            PowerSource::Vehicle,
            "-xi . f_a = -sum over the wings of (F_i . v_root_i + M_i . (Q_i^T Omega + \
             Omega_i)), the forces on the span axes",
        )
    };
    let summary = TetheredLoads {
        scenario: body.name.clone(),
        units: if options.nondimensional {
            "nondimensional: R = f = rho = 1 (force / (rho f^2 R^4), moment / (rho f^2 R^5), \
             power / (rho f^3 R^5), time * f)"
                .into()
        } else {
            "SI".into()
        },
        scales: body.scales,
        wingbeats: options.wingbeats,
        samples_per_wingbeat: n,
        window: [series[total - n].t, series[total].t],
        thorax_pitch_deg: danaus_lie::euler::pitch_about_e2(&body.attitude).to_degrees(),
        velocity_mps: body.velocity.into(),
        wind_mps: body.wind.into(),
        mean_force_body_N: f.into(),
        mean_force_inertial_N: f_inertial.into(),
        mean_moment_body_Nm: m.into(),
        mean_moment_inertial_Nm: (r * m).into(),
        mean_power_W: power,
        power_source,
        power_definition: power_definition.into(),
        weight_N: weight,
        weight_ratio: -f_inertial.z / weight,
        quadrature_error_estimate_N: quadrature_error,
        per_wing,
    };
    Ok(TetheredRun {
        summary,
        series,
        attitude: body.attitude,
    })
}

/// One wing's load at one instant in SI units: the model's wing-frame load turned into the
/// body frame, the moment moved to the thorax mass centre, and the power to the air.
fn wing_instant(
    wing: &TetheredWing<'_>,
    thorax: &ThoraxState,
    wind: &Vec3,
    motion: AttitudeMotion,
    chordwise: bool,
) -> WingInstant {
    let state = WingState {
        side: wing.side,
        root: wing.root,
        attitude: motion.attitude,
        angular_velocity: motion.angular_velocity,
        angular_acceleration: motion.angular_acceleration,
    };
    let q = motion.attitude;
    let (force, moment, power) = if chordwise {
        let h = wing.model.hinge_load(thorax, &state, wind);
        (h.force, h.moment, h.hinge_power)
    } else {
        let l = wing.model.wing_load(thorax, &state, wind);
        // -xi . f_a of this wing: F . v_root + M . (Q^T Omega + Omega_i), Omega = 0 here.
        let v_root = q.transpose()
            * (thorax.attitude.transpose() * thorax.velocity
                + thorax.angular_velocity.cross(&wing.root));
        let omega = q.transpose() * thorax.angular_velocity + motion.angular_velocity;
        (
            l.force,
            l.moment,
            -(l.force.dot(&v_root) + l.moment.dot(&omega)),
        )
    };
    let force_body = q * force;
    WingInstant {
        force_body,
        moment_body: wing.root.cross(&force_body) + q * moment,
        power,
    }
}

impl TetheredRun {
    /// The CSV columns of [`Self::series`]: time, then per wing its body-frame force,
    /// moment and power, then the totals in `F_B` and `F_I` (units in the names; `nd` when
    /// non-dimensional).
    pub fn csv_header(&self) -> Vec<String> {
        let nd = self.summary.units != "SI";
        let u = |si: &str| if nd { "nd".to_string() } else { si.to_string() };
        let mut h = vec![format!("t_{}", u("s"))];
        let xyz = ["x", "y", "z"];
        for w in &self.summary.per_wing {
            for a in xyz {
                h.push(format!("f_{}_body_{a}_{}", w.name, u("N")));
            }
            for a in xyz {
                h.push(format!("m_{}_body_{a}_{}", w.name, u("Nm")));
            }
            h.push(format!("power_{}_{}", w.name, u("W")));
        }
        for frame in ["body", "inertial"] {
            for a in xyz {
                h.push(format!("f_{frame}_{a}_{}", u("N")));
            }
        }
        for a in xyz {
            h.push(format!("m_body_{a}_{}", u("Nm")));
        }
        h.push(format!("power_{}", u("W")));
        h
    }

    /// One CSV row of `s`, in the order of [`Self::csv_header`].
    pub fn csv_row(&self, s: &LoadInstant) -> Vec<f64> {
        let mut row = vec![s.t];
        let (mut f, mut m, mut p) = (Vec3::zeros(), Vec3::zeros(), 0.0);
        for w in &s.wings {
            row.extend(w.force_body.iter());
            row.extend(w.moment_body.iter());
            row.push(w.power);
            f += w.force_body;
            m += w.moment_body;
            p += w.power;
        }
        row.extend(f.iter());
        row.extend((self.attitude * f).iter());
        row.extend(m.iter());
        row.push(p);
        row
    }
}

/// `loads.json`: the summary, pretty-printed (`danaus loads` and the Python package).
///
/// # Errors
/// [`crate::Error::Invalid`] if a value cannot be written as JSON (a non-finite mean).
pub fn summary_json(run: &TetheredRun) -> Result<String> {
    if !run.series.iter().all(|s| {
        s.wings.iter().all(|w| {
            w.force_body
                .iter()
                .chain(w.moment_body.iter())
                .all(|v| v.is_finite())
                && w.power.is_finite()
        })
    }) {
        return Err(crate::Error::Invalid(format!(
            "scenario {}: the tethered loads are not finite",
            run.summary.scenario
        )));
    }
    serde_json::to_string_pretty(&run.summary)
        .map_err(|e| crate::Error::Invalid(format!("loads.json: {e}")))
}
