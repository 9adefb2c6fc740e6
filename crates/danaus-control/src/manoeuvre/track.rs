//! The tracking flight: per wingbeat the outer loop ([`crate::manoeuvre::command`])
//! commands a mean velocity, the family's schedule gives the law at it
//! ([`TrimFamily::schedule`]), the law `p = sat(p* - K e)` sets the wingbeat's
//! parameters and the wingbeat of the plant is flown with them held (the jump update on
//! the true state, as [`crate::fly_plant`]). The position is carried on.

use danaus_dynamics::integrate::{IntegratorOptions, State};
use danaus_lie::Vec3;
use serde::Serialize;

use crate::error::Result;
use crate::flight::{DIVERGED_ATTITUDE_DEG, DIVERGED_VELOCITY_MPS};
use crate::manoeuvre::command::{Leg, OuterLoop};
use crate::manoeuvre::family::{TrimFamily, TrimGrid, yaw};
use crate::plant::Plant;
use crate::sensitivity::flow;
use crate::trim::turn::{chord_velocity, sinc};

/// One wingbeat of a tracking flight.
#[derive(Debug, Clone, Serialize)]
pub struct TrackRecord {
    /// The wingbeat index.
    pub wingbeat: usize,
    /// The leg index.
    pub leg: usize,
    /// The wingbeat's start time (s).
    pub t: f64,
    /// The thorax position at the wingbeat start (F_I, m).
    pub position: [f64; 3],
    /// The reference: the velocity leg's reference position, or the waypoint (F_I, m).
    pub reference_position: [f64; 3],
    /// The reference velocity of a velocity leg (the leg's, reached from the last
    /// leg's with the heading moving by at most [`OuterLoop::max_heading_step`] and the
    /// speed and vertical velocity by at most [`OuterLoop::max_velocity_step`] per
    /// wingbeat) or the outer loop's command (a
    /// waypoint leg) (F_I, m/s): what the mean velocity is compared with.
    pub reference_velocity: [f64; 3],
    /// The outer loop's commanded mean velocity (F_I, m/s).
    pub commanded_velocity: [f64; 3],
    /// The mean velocity over the wingbeat flown, `(x(T) - x(0)) / T` (F_I, m/s).
    pub mean_velocity: [f64; 3],
    /// `|mean_velocity - reference_velocity|` (m/s).
    pub velocity_error: f64,
    /// `|reference_position - position|` at the wingbeat start (m).
    pub position_error: f64,
    /// The scheduled heading (deg).
    pub heading_deg: f64,
    /// The attitude error to the scheduled trim at the wingbeat start (deg).
    pub attitude_error_deg: f64,
    /// Whether the command was clamped to the family's grid.
    pub clamped: bool,
    /// Whether the bounds clipped the law's parameters.
    pub saturated: bool,
}

/// The tracking of one leg.
#[derive(Debug, Clone, Serialize)]
pub struct LegSummary {
    /// The leg index.
    pub leg: usize,
    /// The leg as commanded.
    pub command: Leg,
    /// Wingbeats flown in the leg.
    pub wingbeats: usize,
    /// RMS of the per-wingbeat velocity errors over the leg (m/s).
    pub rms_velocity_error: f64,
    /// Their largest (m/s).
    pub max_velocity_error: f64,
    /// The velocity error of the leg's last wingbeat (m/s).
    pub final_velocity_error: f64,
    /// The position error at the leg's end (m): to the reference position of a velocity
    /// leg, to the waypoint of a waypoint leg.
    pub final_position_error: f64,
    /// For a waypoint: whether it was reached within its radius.
    pub reached: Option<bool>,
}

/// A flown command profile.
#[derive(Debug, Clone, Serialize)]
pub struct Tracked {
    /// Every wingbeat flown.
    pub records: Vec<TrackRecord>,
    /// One summary per leg flown (fewer than the legs when the flight diverged).
    pub legs: Vec<LegSummary>,
    /// Why the flight stopped early, if it did.
    pub diverged: Option<String>,
}

fn arr(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn position<const K: usize, const M: usize>(y: &State<K, M>) -> Vec3 {
    Vec3::new(y.vector[0], y.vector[1], y.vector[2])
}

/// The summary of the records of leg `leg` ending at the position error `end_error`.
fn summarise(leg: usize, command: Leg, records: &[TrackRecord], end_error: f64) -> LegSummary {
    let mine: Vec<f64> = records
        .iter()
        .filter(|r| r.leg == leg)
        .map(|r| r.velocity_error)
        .collect();
    let n = mine.len();
    let reached = match command {
        Leg::Waypoint { reach_radius, .. } => Some(end_error <= reach_radius),
        Leg::Velocity { .. } | Leg::Turn { .. } => None,
    };
    LegSummary {
        leg,
        command,
        wingbeats: n,
        rms_velocity_error: if n == 0 {
            0.0
        } else {
            (mine.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt()
        },
        max_velocity_error: mine.iter().copied().fold(0.0, f64::max),
        final_velocity_error: mine.last().copied().unwrap_or(0.0),
        final_position_error: end_error,
        reached,
    }
}

/// Flies the `legs` of a command profile with the plant from `y0` (position carried on,
/// the heading starting at 0, the family's; `y0` on the first leg's scheduled trim), the outer loop `outer` feeding the
/// family's schedule, each wingbeat at `integrator`. Each leg's legs are checked against
/// [`TrimGrid::MAX_SPEED_MPS`]. A flight whose error to the scheduled trim passes
/// [`DIVERGED_VELOCITY_MPS`] or [`DIVERGED_ATTITUDE_DEG`], or whose integration fails,
/// stops there and is reported in [`Tracked::diverged`].
///
/// # Errors
/// Bad legs or gains ([`crate::ControlError::InvalidInput`] naming them), an empty profile.
pub fn fly_profile<P: Plant<K, M> + ?Sized, const K: usize, const M: usize>(
    family: &TrimFamily<K, M>,
    plant: &P,
    legs: &[Leg],
    outer: &OuterLoop,
    y0: &State<K, M>,
    integrator: &IntegratorOptions,
) -> Result<Tracked> {
    outer.validate()?;
    if legs.is_empty() {
        return Err(crate::ControlError::invalid("legs", "the profile is empty"));
    }
    for (i, l) in legs.iter().enumerate() {
        l.validate(i, TrimGrid::MAX_SPEED_MPS)?;
    }
    let (mut y, mut t, mut psi, mut psi_ref, mut k) = (*y0, 0.0, 0.0, 0.0, 0usize);
    let mut x_ref = position(y0);
    // The reference speed and vertical velocity start at the start state's mean
    // (the caller starts on the first leg's scheduled trim).
    let (mut u_ref, mut vz_ref) = match legs[0] {
        Leg::Velocity { velocity, .. } => (velocity[0].hypot(velocity[1]), velocity[2]),
        Leg::Turn { speed, climb, .. } => (speed, -climb),
        Leg::Waypoint { speed, .. } => (speed, 0.0),
    };
    // The reference turn rate (rad/s) starts straight; `advance` is the heading the
    // last wingbeat's scheduled trim turned by (rad), `period` the last wingbeat's.
    let (mut r_ref, mut advance) = (0.0, 0.0);
    let mut period = family
        .members
        .first()
        .map_or(1.0, |m| plant.period(&m.trim.params));
    let mut records = Vec::new();
    let mut summaries = Vec::new();
    let mut diverged = None;
    'legs: for (li, leg) in legs.iter().enumerate() {
        for _ in 0..leg.max_wingbeats() {
            let x = position(&y);
            let b = outer.max_turn_rate_step;
            let leg_rate = match *leg {
                Leg::Turn { turn_rate, .. } => turn_rate,
                _ => 0.0,
            };
            r_ref += (leg_rate - r_ref).clamp(-b, b);
            // The reference heading's turn over this wingbeat (zero on the other legs,
            // whose reference heading is slewed instead).
            let mut ref_turn = 0.0;
            let (v_c, reference, v_ref) = match *leg {
                Leg::Turn { speed, climb, .. } => {
                    let a = outer.max_velocity_step;
                    u_ref += (speed - u_ref).clamp(-a, a);
                    vz_ref += (-climb - vz_ref).clamp(-a, a);
                    ref_turn = r_ref * period;
                    let v_r =
                        yaw(psi_ref) * chord_velocity(&Vec3::new(u_ref, 0.0, vz_ref), ref_turn);
                    (outer.velocity_leg(&v_r, &x_ref, &x), x_ref, v_r)
                }
                Leg::Velocity { velocity, .. } => {
                    // The reference turns to the leg's heading at the heading rate limit
                    // and reaches its speed and climb at the acceleration limit.
                    let v = Vec3::from(velocity);
                    psi_ref = outer.heading(&v, psi_ref);
                    let a = outer.max_velocity_step;
                    u_ref += (v.x.hypot(v.y) - u_ref).clamp(-a, a);
                    vz_ref += (v.z - vz_ref).clamp(-a, a);
                    let v_r = yaw(psi_ref) * Vec3::new(u_ref, 0.0, vz_ref);
                    (outer.velocity_leg(&v_r, &x_ref, &x), x_ref, v_r)
                }
                Leg::Waypoint {
                    position: w,
                    speed,
                    reach_radius,
                    ..
                } => {
                    let w = Vec3::from(w);
                    if (w - x).norm() <= reach_radius {
                        break;
                    }
                    let a = outer.max_velocity_step;
                    u_ref += (speed - u_ref).clamp(-a, a);
                    let v = outer.waypoint_leg(&w, u_ref, &x);
                    (v, w, v)
                }
            };
            // The scheduled start heading: the last one advanced by the last wingbeat's
            // turn, corrected towards the command (whose chord a turn flies half its
            // angle ahead of the start heading).
            let half = r_ref * period / 2.0;
            let s = if r_ref == 0.0 {
                psi = outer.heading(&v_c, psi + advance);
                // The speed along the scheduled heading (the trims fly along it).
                let u = v_c.x * psi.cos() + v_c.y * psi.sin();
                family.schedule(u, -v_c.z, psi)
            } else {
                psi = outer.heading(&(yaw(-half) * v_c), psi + advance);
                // The speed along the circle: the command's along the chord over the
                // chord's sinc.
                let along = v_c.x * (psi + half).cos() + v_c.y * (psi + half).sin();
                family.schedule_turn(along / sinc(half), -v_c.z, r_ref, psi)
            };
            let e = s.controller.error(&y);
            let attitude = if K > 0 {
                e.rows(M - 3, 3).norm().to_degrees()
            } else {
                0.0
            };
            let v_err = e.fixed_rows::<3>(0).norm();
            if !(v_err <= DIVERGED_VELOCITY_MPS && attitude <= DIVERGED_ATTITUDE_DEG) {
                diverged = Some(format!(
                    "wingbeat {k}: velocity error {v_err:.3e} m/s, attitude error \
                     {attitude:.1} deg to the scheduled trim"
                ));
                break 'legs;
            }
            let (p, saturated) = s.controller.command(&y);
            let y1 = match flow(plant, &y, &p, integrator) {
                Ok(y1) => y1,
                Err(err) => {
                    diverged = Some(format!("wingbeat {k}: {err}"));
                    break 'legs;
                }
            };
            period = plant.period(&p);
            advance = s.turn_rate * period;
            let mean = (position(&y1) - x) / period;
            if let Leg::Velocity { .. } | Leg::Turn { .. } = leg {
                x_ref += v_ref * period;
            }
            psi_ref += ref_turn;
            records.push(TrackRecord {
                wingbeat: k,
                leg: li,
                t,
                position: arr(&x),
                reference_position: arr(&reference),
                reference_velocity: arr(&v_ref),
                commanded_velocity: arr(&v_c),
                mean_velocity: arr(&mean),
                velocity_error: (mean - v_ref).norm(),
                position_error: (reference - x).norm(),
                heading_deg: psi.to_degrees(),
                attitude_error_deg: attitude,
                clamped: s.clamped,
                saturated,
            });
            y = y1;
            t += period;
            k += 1;
        }
        let x = position(&y);
        let end_error = match *leg {
            Leg::Velocity { .. } | Leg::Turn { .. } => (x_ref - x).norm(),
            Leg::Waypoint { position: w, .. } => {
                // The next leg's reference starts where this one ended.
                x_ref = x;
                (Vec3::from(w) - x).norm()
            }
        };
        summaries.push(summarise(li, *leg, &records, end_error));
    }
    Ok(Tracked {
        records,
        legs: summaries,
        diverged,
    })
}
