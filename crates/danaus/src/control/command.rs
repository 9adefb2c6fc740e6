//! `danaus fly --command FILE` as a library: a command profile (TOML: the trim family's
//! grid, the outer loop's gains, `[[segment]]`s of commanded velocity and `[[waypoint]]`s)
//! flown by the free thorax (62) under the family's scheduled LQR and the outer loop of
//! danaus-control's [`danaus_control::manoeuvre`], with the tracking error per leg
//! (`command.json`) and per wingbeat (`command.csv`).
//!
//! The file (every key checked; an unknown key, a bad number or an empty profile is a
//! one-line error naming the file and the key):
//!
//! ```toml
//! [family]                       # the trim grid (required)
//! forward_speeds = [1.0, 1.5]    # m/s, increasing, within +-10
//! climb_rates = [0.0, 0.4]       # m/s up, increasing, within +-10
//! turn_rates_deg_s = [0.0, 20.0] # deg/s, right positive, increasing (optional: [0.0])
//!
//! [outer]                        # the outer loop (optional; these are the defaults)
//! position_gain = 0.5            # 1/s: commanded m/s per m of position error
//! max_correction = 0.2           # m/s: the largest velocity correction on a segment
//! max_heading_step_deg = 0.5     # deg per wingbeat
//! max_velocity_step = 0.01       # m/s per wingbeat: the reference's acceleration
//! min_heading_speed = 0.2        # m/s: the heading is held below this speed
//! max_turn_rate_step_deg = 2.0   # deg/s per wingbeat: the reference's turn-rate change
//!
//! [[segment]]                    # flown first, in order
//! wingbeats = 40                 # the duration in wingbeats (a whole number >= 1)
//! velocity = [1.0, 0.0, 0.0]     # F_I NED m/s; or speed, climb and heading_deg
//!
//! [[segment]]                    # a coordinated turn from the heading reached
//! wingbeats = 100
//! speed = 1.6                    # m/s along the circle
//! climb = 0.38                   # m/s up
//! turn_rate_deg_s = 20.0         # deg/s, right positive (not with heading_deg)
//!
//! [[waypoint]]                   # flown after the segments, in order
//! position = [8.0, 0.0, -1.0]    # F_I NED m, from the start position (0, 0, 0)
//! speed = 1.3                    # m/s
//! reach_radius = 0.2             # m
//! max_wingbeats = 100
//! ```

use std::path::Path;
use std::time::Instant;

use danaus_control::manoeuvre::{Leg, OuterLoop, Tracked, TrimGrid};
use danaus_control::trim::turn::MAX_TURN_RATE;
use danaus_control::{PrescribedWings, TrimFamily, fly_profile, trim_prescribed_wings};
use danaus_dynamics::{InitialCondition, ModelKind};
use danaus_lie::Vec3;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::control::design::FLY_CONTROLS;
use crate::control::trim::{TrimRequest, honour_scenario_tolerances};
use crate::error::{Error, Result};
use crate::resolve::Resolved;

/// The file as written (every key optional here, checked in [`CommandProfile::parse`]).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    family: Option<RawFamily>,
    outer: Option<RawOuter>,
    #[serde(default)]
    segment: Vec<RawSegment>,
    #[serde(default)]
    waypoint: Vec<RawWaypoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFamily {
    forward_speeds: Vec<f64>,
    climb_rates: Vec<f64>,
    turn_rates_deg_s: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOuter {
    position_gain: Option<f64>,
    max_correction: Option<f64>,
    max_heading_step_deg: Option<f64>,
    max_velocity_step: Option<f64>,
    min_heading_speed: Option<f64>,
    max_turn_rate_step_deg: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSegment {
    wingbeats: f64,
    velocity: Option<[f64; 3]>,
    speed: Option<f64>,
    climb: Option<f64>,
    heading_deg: Option<f64>,
    turn_rate_deg_s: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWaypoint {
    position: [f64; 3],
    speed: f64,
    reach_radius: f64,
    max_wingbeats: f64,
}

/// A parsed command profile.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CommandProfile {
    /// Where it came from (the file, or `<string>`).
    pub origin: String,
    /// The trim family's forward speeds (m/s).
    pub forward_speeds: Vec<f64>,
    /// The trim family's climb rates (m/s, up).
    pub climb_rates: Vec<f64>,
    /// The trim family's turn rates (rad/s, right positive; the file's
    /// `turn_rates_deg_s`, default `[0]`).
    pub turn_rates: Vec<f64>,
    /// The outer loop's gains and limits.
    pub outer: OuterLoop,
    /// The legs: the segments, then the waypoints.
    pub legs: Vec<Leg>,
}

/// The largest leg length accepted (wingbeats): as `danaus fly --wingbeats`.
pub const MAX_LEG_WINGBEATS: f64 = crate::control::FlyRequest::MAX_WINGBEATS as f64;

impl CommandProfile {
    /// Reads and parses the command file `path`.
    ///
    /// # Errors
    /// [`Error::Read`]; as [`Self::parse`] with the file named.
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::files::read_text(path, crate::files::MAX_TOML_BYTES)?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses a command profile from `text` (named `origin` in errors).
    ///
    /// # Errors
    /// [`Error::Invalid`] `command ORIGIN: KEY: why`: TOML that does not parse or an
    /// unknown key (with its line), no `[family]`, no segment and no waypoint, a
    /// non-finite number, a duration that is not a whole number in
    /// `1..=`[`MAX_LEG_WINGBEATS`], a speed beyond [`TrimRequest::MAX_SPEED_MPS`], a
    /// segment with both `velocity` and `speed`/`climb`/`heading_deg` or with neither, a
    /// gain that is not positive, a grid that does not increase or has more than
    /// [`danaus_control::manoeuvre::TrimGrid::MAX_TRIMS`] points, legs of more wingbeats
    /// together than [`MAX_LEG_WINGBEATS`].
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let bad =
            |key: &str, why: String| Error::Invalid(format!("command {origin}: {key}: {why}"));
        let raw: RawFile = toml::from_str(text).map_err(|e| {
            Error::Invalid(format!(
                "command {origin}: {}",
                crate::scenario::toml_error_line(text, &e)
            ))
        })?;
        let family = raw.family.ok_or_else(|| {
            bad(
                "family",
                "missing: the trim grid (forward_speeds, climb_rates)".into(),
            )
        })?;
        let turn_rates_deg = family.turn_rates_deg_s.unwrap_or_else(|| vec![0.0]);
        let grid = TrimGrid {
            forward_speeds: family.forward_speeds,
            climb_rates: family.climb_rates,
            turn_rates: turn_rates_deg.iter().map(|r| r.to_radians()).collect(),
        };
        grid.validate().map_err(|e| {
            let why = e.to_string().replace("invalid ", "");
            // The grid names the rates in rad/s; the file gives them in deg/s.
            match why.strip_prefix("turn_rates") {
                Some(rest) => {
                    let i = rest
                        .strip_prefix('[')
                        .and_then(|r| r.split(']').next())
                        .and_then(|i| i.parse::<usize>().ok());
                    match i.and_then(|i| turn_rates_deg.get(i).map(|v| (i, v))) {
                        Some((i, v)) => bad(
                            &format!("family.turn_rates_deg_s[{i}]"),
                            format!(
                                "{v} deg/s: each must be a number within +-{:.0} deg/s and \
                                 increase on the one before",
                                MAX_TURN_RATE.to_degrees()
                            ),
                        ),
                        None => bad(
                            "family.turn_rates_deg_s",
                            rest.trim_start_matches(": ").into(),
                        ),
                    }
                }
                None => bad("family", why),
            }
        })?;
        let d = OuterLoop::DEFAULT;
        let o = raw.outer.unwrap_or(RawOuter {
            position_gain: None,
            max_correction: None,
            max_heading_step_deg: None,
            max_velocity_step: None,
            min_heading_speed: None,
            max_turn_rate_step_deg: None,
        });
        let outer = OuterLoop {
            position_gain: o.position_gain.unwrap_or(d.position_gain),
            max_correction: o.max_correction.unwrap_or(d.max_correction),
            max_heading_step: o
                .max_heading_step_deg
                .map_or(d.max_heading_step, f64::to_radians),
            max_velocity_step: o.max_velocity_step.unwrap_or(d.max_velocity_step),
            min_heading_speed: o.min_heading_speed.unwrap_or(d.min_heading_speed),
            max_turn_rate_step: o
                .max_turn_rate_step_deg
                .map_or(d.max_turn_rate_step, f64::to_radians),
        };
        outer
            .validate()
            .map_err(|e| bad("outer", e.to_string().replace("invalid ", "")))?;
        if raw.segment.is_empty() && raw.waypoint.is_empty() {
            return Err(bad(
                "segment",
                "the profile is empty: give at least one [[segment]] or [[waypoint]]".into(),
            ));
        }
        let count = |key: &str, v: f64| -> Result<usize> {
            if (1.0..=MAX_LEG_WINGBEATS).contains(&v) && v.fract() == 0.0 {
                Ok(v as usize)
            } else {
                Err(bad(
                    key,
                    format!("{v} is not a whole number of wingbeats in [1, {MAX_LEG_WINGBEATS}]"),
                ))
            }
        };
        let mut legs = Vec::new();
        for (i, s) in raw.segment.iter().enumerate() {
            let key = |k: &str| format!("segment[{i}].{k}");
            let wingbeats = count(&key("wingbeats"), s.wingbeats)?;
            if let Some(r) = s.turn_rate_deg_s {
                let k = key("turn_rate_deg_s");
                if !(r.is_finite() && r.abs() <= MAX_TURN_RATE.to_degrees()) {
                    return Err(bad(
                        &k,
                        format!(
                            "{r} is not a number within +-{:.0} deg/s",
                            MAX_TURN_RATE.to_degrees()
                        ),
                    ));
                }
                let (Some(u), None, None) = (s.speed, s.velocity, s.heading_deg) else {
                    return Err(bad(
                        &k,
                        "a turn starts on the heading reached: give speed (and climb), not \
                         velocity or heading_deg"
                            .into(),
                    ));
                };
                let c = s.climb.unwrap_or(0.0);
                for (name, x) in [("speed", u), ("climb", c)] {
                    if !x.is_finite() {
                        return Err(bad(&key(name), format!("{x} is not finite")));
                    }
                }
                check_speeds(&key("speed"), &[u, c], &bad)?;
                legs.push(Leg::Turn {
                    speed: u,
                    climb: c,
                    turn_rate: r.to_radians(),
                    wingbeats,
                });
                continue;
            }
            let velocity = match (s.velocity, s.speed, s.climb, s.heading_deg) {
                (Some(v), None, None, None) => v,
                (None, Some(u), c, h) => {
                    let (c, h) = (c.unwrap_or(0.0), h.unwrap_or(0.0));
                    for (k, x) in [("speed", u), ("climb", c), ("heading_deg", h)] {
                        if !x.is_finite() {
                            return Err(bad(&key(k), format!("{x} is not finite")));
                        }
                    }
                    let h = h.to_radians();
                    [u * h.cos(), u * h.sin(), -c]
                }
                (None, None, ..) => {
                    return Err(bad(
                        &key("velocity"),
                        "missing: give velocity or speed".into(),
                    ));
                }
                _ => {
                    return Err(bad(
                        &key("velocity"),
                        "give velocity or speed (with climb, heading_deg), not both".into(),
                    ));
                }
            };
            check_speeds(&key("velocity"), &velocity, &bad)?;
            legs.push(Leg::Velocity {
                velocity,
                wingbeats,
            });
        }
        for (i, w) in raw.waypoint.iter().enumerate() {
            let key = |k: &str| format!("waypoint[{i}].{k}");
            let max_wingbeats = count(&key("max_wingbeats"), w.max_wingbeats)?;
            if let Some(x) = w.position.iter().find(|x| !x.is_finite()) {
                return Err(bad(&key("position"), format!("{x} is not finite")));
            }
            check_speeds(&key("speed"), &[w.speed], &bad)?;
            for (k, v) in [("speed", w.speed), ("reach_radius", w.reach_radius)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(&key(k), format!("{v} is not a number > 0")));
                }
            }
            legs.push(Leg::Waypoint {
                position: w.position,
                speed: w.speed,
                reach_radius: w.reach_radius,
                max_wingbeats,
            });
        }
        let total: usize = legs.iter().map(Leg::max_wingbeats).sum();
        if total as f64 > MAX_LEG_WINGBEATS {
            return Err(bad(
                "segment",
                format!(
                    "the legs add up to {total} wingbeats, more than the {MAX_LEG_WINGBEATS} \
                     of one flight"
                ),
            ));
        }
        Ok(Self {
            origin: origin.to_string(),
            forward_speeds: grid.forward_speeds,
            climb_rates: grid.climb_rates,
            turn_rates: grid.turn_rates,
            outer,
            legs,
        })
    }

    /// The trim family's grid.
    pub fn grid(&self) -> TrimGrid {
        TrimGrid {
            forward_speeds: self.forward_speeds.clone(),
            climb_rates: self.climb_rates.clone(),
            turn_rates: self.turn_rates.clone(),
        }
    }
}

/// Each speed finite and within [`TrimRequest::MAX_SPEED_MPS`].
fn check_speeds(key: &str, v: &[f64], bad: &dyn Fn(&str, String) -> Error) -> Result<()> {
    match v
        .iter()
        .find(|x| !(x.is_finite() && x.abs() <= TrimRequest::MAX_SPEED_MPS))
    {
        Some(x) => Err(bad(
            key,
            format!(
                "{x} is not a number within the trim's limit +-{} m/s",
                TrimRequest::MAX_SPEED_MPS
            ),
        )),
        None => Ok(()),
    }
}

/// One member of the family in `command.json`.
#[derive(Debug, Clone, Serialize)]
pub struct MemberReport {
    /// Forward speed (m/s).
    pub forward_speed_mps: f64,
    /// Climb rate (m/s, up).
    pub climb_rate_mps: f64,
    /// Turn rate (deg/s, right positive; 0 straight).
    pub turn_rate_deg_s: f64,
    /// The bank (roll) of the trim's start attitude (deg, right wing down positive).
    pub bank_deg: f64,
    /// The mean aerodynamic power over the trimmed wingbeat (W).
    #[serde(rename = "mean_power_W")]
    pub mean_power_w: Option<f64>,
    /// The trim's residual.
    pub residual: f64,
    /// Its iterations (warm-started from the neighbour).
    pub iterations: usize,
    /// The largest closed-loop multiplier modulus of its LQR.
    pub max_closed_loop_modulus: f64,
    /// The trimmed parameters ([`danaus_control::Parameter::ALL`] order).
    pub params: Vec<f64>,
}

/// `command.json`.
#[derive(Debug, Clone, Serialize)]
pub struct CommandReport {
    /// The profile flown.
    pub profile: CommandProfile,
    /// The family's members.
    pub family: Vec<MemberReport>,
    /// Wall time of the family's trims and designs (s).
    pub family_wall_time_s: f64,
    /// The tracking per leg.
    pub legs: Vec<danaus_control::LegSummary>,
    /// Wingbeats flown.
    pub wingbeats_flown: usize,
    /// Wingbeats whose command the grid clamped.
    pub clamped_wingbeats: usize,
    /// Wingbeats whose parameters the bounds clipped.
    pub saturated_wingbeats: usize,
    /// Why the flight stopped early, if it did.
    pub diverged: Option<String>,
    /// Wall time of the flight (s).
    pub flight_wall_time_s: f64,
}

/// A flown command profile: the per-wingbeat records and `command.json`.
#[derive(Debug, Clone)]
pub struct CommandFlight {
    /// The flight.
    pub tracked: Tracked,
    /// `command.json`.
    pub report: CommandReport,
}

/// Builds the (62) trim family of `profile` on the resolved scenario (each member a trim
/// of `request`'s free set and integrator for its grid point, warm-started from its
/// neighbour; the first from the scenario's initial condition), designs the LQR of
/// `danaus fly` (`Q = I_9`, `R = I_6` on [`FLY_CONTROLS`]) at each, and flies the legs
/// from the family's start at the first leg's command (position 0, heading 0).
///
/// # Errors
/// A scenario with more than one wing pair; the trims' and designs' errors naming the
/// grid point; danaus-control's checks of the legs.
pub fn fly_command(
    resolved: &Resolved,
    request: &TrimRequest,
    profile: &CommandProfile,
) -> Result<CommandFlight> {
    let mut spec = request.spec(ModelKind::PrescribedWings)?;
    spec.integrator = honour_scenario_tolerances(&spec.integrator, resolved.integrator()).0;
    crate::resolve::require_one_pair(resolved, "the command's trim family")?;
    let body = resolved.multibody()?;
    let k = &resolved.kinematics;
    let plant = PrescribedWings::new(&body, k);
    let initial = InitialCondition {
        time: 0.0,
        ..resolved.scenario.initial.clone()
    };
    let y_guess = initial.prescribed_wings_state(k)?;
    let family = TrimFamily::build(
        &profile.grid(),
        &spec,
        &y_guess,
        &danaus_control::Params::zeros(),
        &FLY_CONTROLS,
        &DMatrix::identity(9, 9),
        &DMatrix::identity(FLY_CONTROLS.len(), FLY_CONTROLS.len()),
        &mut |y, p, s| trim_prescribed_wings(&plant, y, p, s),
    )?;
    // A first turn leg starts straight: the reference turn rate ramps from zero.
    let first = match profile.legs.first() {
        Some(Leg::Velocity { velocity, .. }) => Vec3::from(*velocity),
        Some(Leg::Turn { speed, climb, .. }) => Vec3::new(*speed, 0.0, -*climb),
        Some(Leg::Waypoint {
            position, speed, ..
        }) => danaus_control::manoeuvre::saturate(&(Vec3::from(*position) * 1e3), *speed),
        None => Vec3::zeros(),
    };
    let start = family.schedule(first.x, -first.z, 0.0).controller.start;
    let clock = Instant::now();
    let tracked = fly_profile(
        &family,
        &plant,
        &profile.legs,
        &profile.outer,
        &start,
        &spec.integrator,
    )?;
    let report = CommandReport {
        profile: profile.clone(),
        family: family
            .members
            .iter()
            .map(|m| MemberReport {
                forward_speed_mps: m.forward_speed,
                climb_rate_mps: m.climb_rate,
                turn_rate_deg_s: m.turn_rate.to_degrees(),
                bank_deg: danaus_lie::euler::euler_321(&m.trim.start.rotations[0])[0].to_degrees(),
                mean_power_w: m.trim.optimality.map(|o| o.mean_power),
                residual: m.trim.residual,
                iterations: m.trim.iterations,
                max_closed_loop_modulus: m.closed_loop_moduli.first().copied().unwrap_or(0.0),
                params: m.trim.params.as_slice().to_vec(),
            })
            .collect(),
        family_wall_time_s: family.wall_time_s,
        legs: tracked.legs.clone(),
        wingbeats_flown: tracked.records.len(),
        clamped_wingbeats: tracked.records.iter().filter(|r| r.clamped).count(),
        saturated_wingbeats: tracked.records.iter().filter(|r| r.saturated).count(),
        diverged: tracked.diverged.clone(),
        flight_wall_time_s: clock.elapsed().as_secs_f64(),
    };
    Ok(CommandFlight { tracked, report })
}

/// The columns of `command.csv`, one row per wingbeat flown.
pub const COMMAND_COLUMNS: [&str; 24] = [
    "wingbeat_count",
    "leg_count",
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "x_ref_m",
    "y_ref_m",
    "z_ref_m",
    "vx_ref_mps",
    "vy_ref_mps",
    "vz_ref_mps",
    "vx_cmd_mps",
    "vy_cmd_mps",
    "vz_cmd_mps",
    "vx_mean_mps",
    "vy_mean_mps",
    "vz_mean_mps",
    "velocity_error_mps",
    "position_error_m",
    "heading_deg",
    "attitude_error_deg",
    "clamped_flag",
    "saturated_flag",
];

/// The text of `command.csv` of `tracked`.
///
/// # Errors
/// A non-finite value (named by line and column).
pub fn command_csv(tracked: &Tracked) -> Result<String> {
    use crate::output::csv::{Cell, CsvTable};
    let mut t = CsvTable::new(Vec::new(), Path::new("command.csv"), &COMMAND_COLUMNS)?;
    for r in &tracked.records {
        let mut cells = vec![
            Cell::Int(r.wingbeat as i64),
            Cell::Int(r.leg as i64),
            Cell::Real(r.t),
        ];
        for v in [
            r.position,
            r.reference_position,
            r.reference_velocity,
            r.commanded_velocity,
            r.mean_velocity,
        ] {
            cells.extend(v.iter().map(|x| Cell::Real(*x)));
        }
        cells.extend([
            Cell::Real(r.velocity_error),
            Cell::Real(r.position_error),
            Cell::Real(r.heading_deg),
            Cell::Real(r.attitude_error_deg),
            Cell::Flag(r.clamped),
            Cell::Flag(r.saturated),
        ]);
        t.write_row(&cells)?;
    }
    String::from_utf8(t.finish()?).map_err(|e| Error::Invalid(format!("command.csv: {e}")))
}
