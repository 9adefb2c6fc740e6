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
//! - Non-dimensional units ([`LoadsOptions::nondimensional`]): the reference length `R`
//!   (the species file's `reference_length`, else the first pair's span:
//!   [`danaus_morphology::Insect::reference_length`]), wingbeat frequency `f` and air
//!   density `rho` are 1, so forces are divided by `rho f^2 R^4`,
//!   moments by `rho f^2 R^5`, powers by `rho f^3 R^5` and times multiplied by `f`.

use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, WingSide};

use crate::error::{Error, Result};
use crate::resolve::Resolved;

mod body;
pub mod induced;
mod output;
mod terms;
mod types;

pub use body::{BODY_NAMES, HeldBodies};
pub use output::summary_json;
use terms::term_instants;
pub use terms::{TERM_COUNT, TermInstant, TermMeans, Terms};
pub use types::{
    BodyMeans, HeldBody, InducedReport, LoadInstant, PowerSource, Scales, TetheredLoads,
    TetheredRun, TetheredWing, WingInstant, WingMeans,
};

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

impl LoadsOptions {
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
    /// periodic trapezoid rule needs two instants).
    pub fn for_scenario(
        scenario: &crate::Scenario,
        wingbeats: usize,
        nondimensional: bool,
    ) -> Result<Self> {
        let n = scenario.output.samples_per_wingbeat;
        if n < 2 {
            return Err(Error::Scenario {
                origin: scenario.display_name().to_string(),
                message: format!(
                    "[output] samples_per_wingbeat = {n}: tethered loads need at least 2 \
                     instants per wingbeat"
                ),
            });
        }
        Ok(Self {
            wingbeats,
            samples_per_wingbeat: n as usize,
            nondimensional,
        })
    }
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
    let aero = &scenario.dynamics.aero;
    let nu = aero.body.kinematic_viscosity_for(insect);
    let n = options.samples_per_wingbeat.max(2);
    let period = kinematics.period();
    let times: Vec<f64> = (0..n)
        .map(|k| scenario.initial.time + period * k as f64 / n as f64)
        .collect();
    // The wing models and Reynolds numbers of the free flight's (62)/(63), so that a
    // tethered and a free run of a scenario fly the same wings.
    let reynolds = danaus_dynamics::pair_reynolds_numbers(insect, &pair_kinematics, nu);
    let models = danaus_dynamics::pair_models_at(insect, &reynolds, aero)?;
    let mut wings = Vec::with_capacity(2 * pair_kinematics.len());
    let mut geometry = Vec::with_capacity(pair_kinematics.len());
    let mut warnings = Vec::new();
    for (k, (pair, motion)) in insect.wing_pairs().iter().zip(&pair_kinematics).enumerate() {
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
        name: scenario.display_name().to_string(),
        attitude,
        velocity: Vec3::from(scenario.initial.velocity),
        wind: Vec3::from(scenario.dynamics.wind),
        t0: scenario.initial.time,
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
        let mut run = run_held(&wings, &body, options, None, bodies.as_ref())?;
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
    let (air, pairs) = induced::solve_inflow(
        scenario.display_name(),
        &wings,
        &geometry,
        &setting,
        &aero.induced,
    )?;
    let mut run = run_held(&wings, &body, options, Some(&air), bodies.as_ref())?;
    let dry = run_held(&wings, &body, options, None, None)?.summary;
    let s = &mut run.summary;
    for (w, d) in s.per_wing.iter_mut().zip(&dry.per_wing) {
        w.wake_share = Some(w.terms.minus(&d.terms));
    }
    s.induced = Some(InducedReport {
        wake_share: s.terms.minus(&dry.terms),
        mean_power_without_wake_W: dry.per_wing.iter().map(|w| w.mean_power_W).sum(),
        induced_power_W: pairs.iter().map(|p| p.induced_power_W).sum::<f64>()
            / if options.nondimensional {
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
/// [`Error::Invalid`] for options out of range or no wings.
pub fn tethered_loads_of(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &LoadsOptions,
) -> Result<TetheredRun> {
    tethered_loads_in_air(wings, body, options, None)
}

/// [`tethered_loads_of`] with, per wing, an air velocity (`F_I`) added to the wind its
/// blade elements see (the induced flow of its pair, [`induced`]); `None` is the wind
/// alone.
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
    run_held(wings, body, options, air, None)
}

/// The run of [`tethered_loads_in_air`] with the bodies' own loads when `bodies` is given.
fn run_held(
    wings: &[TetheredWing<'_>],
    body: &HeldBody,
    options: &LoadsOptions,
    air: Option<&[Vec3]>,
    bodies: Option<&HeldBodies<'_>>,
) -> Result<TetheredRun> {
    if air.is_some_and(|a| a.len() != wings.len()) {
        return Err(Error::Invalid(
            "one induced air velocity per wing is needed".into(),
        ));
    }
    let winds: Vec<Vec3> = match air {
        Some(a) => a.iter().map(|v| body.wind + v).collect(),
        None => vec![body.wind; wings.len()],
    };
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
            .zip(&winds)
            .map(|(w, wind)| {
                let i = wing_instant(w, &thorax, wind, (w.motion)(t), chordwise);
                WingInstant {
                    force_body: i.force_body / fs,
                    moment_body: i.moment_body / ms,
                    power: i.power / ps,
                    terms: i.terms.map(|k| k.scaled(fs, ms, ps)),
                }
            })
            .collect();
        let bodies = bodies
            .map(|b| {
                b.instant(&body.attitude, &body.velocity, &body.wind, t)
                    .map(|i| i.scaled(fs, ms, ps))
                    .to_vec()
            })
            .unwrap_or_default();
        series.push(LoadInstant {
            t: t * ts,
            wings: loads,
            bodies,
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
        let terms = Terms::from_array(std::array::from_fn(|k| {
            TermMeans::mean_of(last.iter().map(|s| s.wings[i].terms[k]))
        }));
        per_wing.push(WingMeans {
            name: w.name.clone(),
            mean_force_body_N: f.into(),
            mean_force_inertial_N: (r * f).into(),
            mean_moment_body_Nm: m.into(),
            mean_power_W: p,
            terms,
            wake_share: None,
        });
    }
    // The bodies' loads join the totals only when there are any (so that the wings-only
    // sums keep their exact arithmetic).
    let with_bodies = |wings: Vec3, s: &LoadInstant, pick: fn(&TermInstant) -> Vec3| {
        if s.bodies.is_empty() {
            wings
        } else {
            wings + s.bodies.iter().map(pick).sum::<Vec3>()
        }
    };
    let force_of = |s: &LoadInstant| {
        with_bodies(s.wings.iter().map(|w| w.force_body).sum::<Vec3>(), s, |b| {
            b.force_body
        })
    };
    let f = mean(&force_of, 1);
    let quadrature_error = if n.is_multiple_of(2) {
        (f - mean(&force_of, 2)).norm()
    } else {
        0.0
    };
    let m = mean(
        &|s| {
            with_bodies(
                s.wings.iter().map(|w| w.moment_body).sum::<Vec3>(),
                s,
                |b| b.moment_body,
            )
        },
        1,
    );
    let body_count = last[0].bodies.len();
    let bodies: Vec<BodyMeans> = (0..body_count)
        .map(|k| BodyMeans {
            name: BODY_NAMES[k].to_string(),
            means: TermMeans::mean_of(last.iter().map(|s| s.bodies[k])),
        })
        .collect();
    let mut power: f64 = per_wing.iter().map(|w| w.mean_power_W).sum();
    if !bodies.is_empty() {
        power += bodies.iter().map(|b| b.means.power_W).sum::<f64>();
    }
    let terms = per_wing
        .iter()
        .fold(Terms::default(), |a, w| a.plus(&w.terms));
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
        profile: wings[0].model.options().profile.name().to_string(),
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
        terms,
        per_wing,
        bodies,
        induced: None,
        warnings: Vec::new(),
    };
    Ok(TetheredRun {
        summary,
        series,
        attitude: body.attitude,
    })
}

/// One wing's force in `F_B` (N) at `t` on a body held at `attitude` and `velocity`, its
/// blade elements seeing the air velocity `air` (`F_I`).
fn wing_instant_si(
    wing: &TetheredWing<'_>,
    attitude: &Mat3,
    velocity: &Vec3,
    air: &Vec3,
    t: f64,
) -> Vec3 {
    let thorax = ThoraxState {
        attitude: *attitude,
        velocity: *velocity,
        ..ThoraxState::at_rest()
    };
    let motion = (wing.motion)(t);
    let state = WingState {
        side: wing.side,
        root: wing.root,
        attitude: motion.attitude,
        angular_velocity: motion.angular_velocity,
        angular_acceleration: motion.angular_acceleration,
    };
    motion.attitude * wing.model.wing_load(&thorax, &state, air).force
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
    // -xi . f_a of this wing: F . v_root + M . (Q^T Omega + Omega_i), Omega = 0 here.
    let v_root = q.transpose()
        * (thorax.attitude.transpose() * thorax.velocity
            + thorax.angular_velocity.cross(&wing.root));
    let omega = q.transpose() * thorax.angular_velocity + motion.angular_velocity;
    let l = wing.model.wing_load(thorax, &state, wind);
    let terms = term_instants(&l, &q, &wing.root, &v_root, &omega);
    let (force, moment, power) = if chordwise {
        let h = wing.model.hinge_load(thorax, &state, wind);
        (h.force, h.moment, h.hinge_power)
    } else {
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
        terms,
    }
}
