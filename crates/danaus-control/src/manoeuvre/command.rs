//! The outer loop: per wingbeat, the position error (and the path) becomes a commanded
//! mean velocity for the schedule ([`crate::manoeuvre::family`]).
//!
//! A command profile is a list of [`Leg`]s. On a velocity leg the reference velocity
//! `v_r` is the leg's, reached from the last one at the heading rate limit
//! [`OuterLoop::max_heading_step`] and the acceleration limit
//! [`OuterLoop::max_velocity_step`] (a feasible reference: the LQR's linear region is
//! about 0.1 m/s, and a step of the scheduled trim is an error of its size), the
//! reference position `x_r` advances with it (`x_r += v_r T` per wingbeat of period
//! `T`) and the commanded velocity is
//!
//! ```text
//! v_c = v_r + sat_{dv_max}( k_x (x_r - x) )
//! ```
//!
//! (`sat_a(w) = w min(1, a / |w|)`); on a waypoint leg towards `x_w` at the leg's speed
//! `s` it is the pursuit `v_c = s (x_w - x) / |x_w - x|` (the family has no slow trims to
//! brake on, so the speed is held), and the leg ends when `|x_w - x|` is within the
//! reach radius. From `v_c` the schedule takes the forward speed
//! `u = |(v_cx, v_cy)|`, the climb rate `c = -v_cz` and the heading
//! `psi_c = atan2(v_cy, v_cx)` (held below [`OuterLoop::min_heading_speed`]), the heading
//! slewed by at most [`OuterLoop::max_heading_step`] per wingbeat. The inner LQR of the
//! scheduled trim then regulates the velocity, the body rates and the whole attitude,
//! yaw included, to those of the scheduled (turned) trim: the heading is regulated
//! through the scheduled trim's yaw, the position through the commanded velocity.
//! With `x_r` the integral of `v_r`, a steady velocity offset `d` of the inner loop
//! (e.g. the interpolation error of the schedule) leaves the position lagging by
//! `d / k_x` and the mean velocity at `v_r` exactly.
//!
//! A turn leg ([`Leg::Turn`]) flies a coordinated turn at the rate `r` (reached from the
//! last leg's at [`OuterLoop::max_turn_rate_step`] per wingbeat) from the reference
//! heading it starts on: the reference heading `psi_r` advances by `r T` per wingbeat
//! and the reference velocity is the chord of the arc,
//! `v_r = R_z(psi_r) chord((u_r, 0, v_zr), r T)` ([`crate::trim::turn::chord_velocity`]),
//! so `x_r` steps along the circle of radius `u_r / r`. The scheduled trim is the turn
//! trim at `r`, its start heading `psi` advancing by `r T` per wingbeat plus the
//! correction towards `atan2(v_cy, v_cx) - r T / 2` (the chord is half the turn angle
//! ahead of the start heading), limited to [`OuterLoop::max_heading_step`]; the
//! forward speed scheduled is the command's along the chord over `sinc(r T / 2)`.

use danaus_lie::Vec3;

use crate::error::{ControlError, Result};

/// The gains and limits of the outer loop.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OuterLoop {
    /// `k_x` (1/s): the commanded velocity per metre of position error.
    pub position_gain: f64,
    /// `dv_max` (m/s): the largest velocity correction on a velocity leg.
    pub max_correction: f64,
    /// The largest heading change per wingbeat (rad).
    pub max_heading_step: f64,
    /// The largest change of the reference speed and vertical velocity per wingbeat
    /// (m/s).
    pub max_velocity_step: f64,
    /// Below this horizontal commanded speed (m/s) the heading is held.
    pub min_heading_speed: f64,
    /// The largest change of the reference turn rate per wingbeat (rad/s).
    pub max_turn_rate_step: f64,
}

impl OuterLoop {
    /// `k_x = 0.5 /s` (about 0.05 per Monarch wingbeat of 0.098 s: the position loop is
    /// ten times slower than the inner loop's slowest closed-loop multiplier, 0.876 per
    /// wingbeat at the recorded trim, i.e. 0.13 per wingbeat), `dv_max = 0.2 m/s`,
    /// 0.5 deg of heading per wingbeat (a turned trim is a new lateral velocity error of
    /// `u sin(step)` each wingbeat, 0.014 m/s at 1.6 m/s; at 2 deg per wingbeat the (62)
    /// Monarch tumbles), 0.01 m/s of reference speed per wingbeat (0.1 m/s^2; a step of
    /// 0.3 m/s in the commanded forward speed makes it tumble), heading held below
    /// 0.2 m/s, the turn rate moving by 2 deg/s per wingbeat (a 20 deg/s turn entered
    /// in 10 wingbeats, the bank moving by about 0.3 deg per wingbeat).
    pub const DEFAULT: OuterLoop = OuterLoop {
        position_gain: 0.5,
        max_correction: 0.2,
        max_heading_step: 0.5 * std::f64::consts::PI / 180.0,
        max_velocity_step: 0.01,
        min_heading_speed: 0.2,
        max_turn_rate_step: 2.0 * std::f64::consts::PI / 180.0,
    };

    /// Checks the gains.
    ///
    /// # Errors
    /// [`ControlError::InvalidInput`] naming a gain or limit that is not finite and
    /// positive (`max_correction` may be zero: no position correction).
    pub fn validate(&self) -> Result<()> {
        for (name, v, zero_ok) in [
            ("position_gain", self.position_gain, false),
            ("max_correction", self.max_correction, true),
            ("max_heading_step", self.max_heading_step, false),
            ("max_velocity_step", self.max_velocity_step, false),
            ("min_heading_speed", self.min_heading_speed, true),
            ("max_turn_rate_step", self.max_turn_rate_step, false),
        ] {
            if !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0))) {
                return Err(ControlError::invalid(name, format!("{v} must be positive")));
            }
        }
        Ok(())
    }

    /// The commanded velocity on a velocity leg: `v_r + sat(k_x (x_r - x), dv_max)`.
    pub fn velocity_leg(&self, v_ref: &Vec3, x_ref: &Vec3, x: &Vec3) -> Vec3 {
        v_ref + saturate(&((x_ref - x) * self.position_gain), self.max_correction)
    }

    /// The commanded velocity towards the waypoint `x_w` at the speed `speed`: the
    /// pursuit `speed (x_w - x) / |x_w - x|` (zero at the waypoint).
    pub fn waypoint_leg(&self, x_w: &Vec3, speed: f64, x: &Vec3) -> Vec3 {
        let d = x_w - x;
        let n = d.norm();
        if n > 0.0 {
            d * (speed / n)
        } else {
            Vec3::zeros()
        }
    }

    /// The heading of the next wingbeat from the commanded velocity `v_c` and the last
    /// heading `psi` (rad): `atan2(v_cy, v_cx)` reached by steps of at most
    /// `max_heading_step`, `psi` held when the horizontal speed is below
    /// `min_heading_speed`.
    pub fn heading(&self, v_c: &Vec3, psi: f64) -> f64 {
        let speed = v_c.x.hypot(v_c.y);
        if speed < self.min_heading_speed || speed == 0.0 {
            return psi;
        }
        let target = v_c.y.atan2(v_c.x);
        let mut d = (target - psi).rem_euclid(std::f64::consts::TAU);
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        psi + d.clamp(-self.max_heading_step, self.max_heading_step)
    }
}

impl Default for OuterLoop {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `w` scaled down to the norm `a` if longer.
pub fn saturate(w: &Vec3, a: f64) -> Vec3 {
    let n = w.norm();
    if n > a { w * (a / n) } else { *w }
}

/// One leg of a command profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Leg {
    /// Fly the mean velocity `velocity` (F_I, NED, m/s) for `wingbeats` wingbeats.
    Velocity {
        /// The commanded mean velocity (F_I, NED, m/s).
        velocity: [f64; 3],
        /// Wingbeats, at least one.
        wingbeats: usize,
    },
    /// A coordinated turn at `turn_rate` (rad/s about the vertical, positive to the
    /// right) from the reference heading the leg starts on, at the forward speed `speed`
    /// (m/s, along the circle) and the climb rate `climb` (m/s, up), for `wingbeats`
    /// wingbeats (module documentation).
    Turn {
        /// The forward speed along the circle (m/s).
        speed: f64,
        /// The climb rate (m/s, up positive).
        climb: f64,
        /// The turn rate (rad/s, positive to the right).
        turn_rate: f64,
        /// Wingbeats, at least one.
        wingbeats: usize,
    },
    /// Fly to `position` (F_I, NED, m) at `speed` (m/s) until within `reach_radius` (m),
    /// for at most `max_wingbeats`.
    Waypoint {
        /// The waypoint (F_I, NED, m).
        position: [f64; 3],
        /// The cruise speed (m/s).
        speed: f64,
        /// The reach radius (m).
        reach_radius: f64,
        /// The most wingbeats the leg may take.
        max_wingbeats: usize,
    },
}

impl Leg {
    /// The most wingbeats the leg flies.
    pub fn max_wingbeats(&self) -> usize {
        match self {
            Leg::Velocity { wingbeats, .. } | Leg::Turn { wingbeats, .. } => *wingbeats,
            Leg::Waypoint { max_wingbeats, .. } => *max_wingbeats,
        }
    }

    /// Checks the leg (`i` its index in the profile).
    ///
    /// # Errors
    /// [`ControlError::InvalidInput`] naming `legs[i].field`: a non-finite number, zero
    /// wingbeats, a speed component beyond `max_speed`, a non-positive speed or radius,
    /// a turn rate beyond [`crate::trim::turn::MAX_TURN_RATE`].
    pub fn validate(&self, i: usize, max_speed: f64) -> Result<()> {
        let field = |f: &str| format!("legs[{i}].{f}");
        let finite = |f: &str, v: &[f64]| -> Result<()> {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(ControlError::invalid(
                    field(f),
                    format!("{v:?} is not finite"),
                ))
            }
        };
        if self.max_wingbeats() == 0 {
            return Err(ControlError::invalid(
                field("wingbeats"),
                "must be at least 1",
            ));
        }
        match self {
            Leg::Velocity { velocity, .. } => {
                finite("velocity", velocity)?;
                if let Some(v) = velocity.iter().find(|v| v.abs() > max_speed) {
                    return Err(ControlError::invalid(
                        field("velocity"),
                        format!("component {v} is beyond +-{max_speed} m/s"),
                    ));
                }
            }
            Leg::Turn {
                speed,
                climb,
                turn_rate,
                ..
            } => {
                finite("speed", &[*speed, *climb])?;
                if let Some(v) = [speed, climb].iter().find(|v| v.abs() > max_speed) {
                    return Err(ControlError::invalid(
                        field("speed"),
                        format!("{v} is beyond +-{max_speed} m/s"),
                    ));
                }
                crate::trim::turn::validate_turn_rate(*turn_rate).map_err(|_| {
                    ControlError::invalid(
                        field("turn_rate"),
                        format!(
                            "{turn_rate} rad/s is not a number within +-{} rad/s",
                            crate::trim::turn::MAX_TURN_RATE
                        ),
                    )
                })?;
            }
            Leg::Waypoint {
                position,
                speed,
                reach_radius,
                ..
            } => {
                finite("position", position)?;
                if !(speed.is_finite() && *speed > 0.0 && *speed <= max_speed) {
                    return Err(ControlError::invalid(
                        field("speed"),
                        format!("{speed} is not a number in (0, {max_speed}] m/s"),
                    ));
                }
                if !(reach_radius.is_finite() && *reach_radius > 0.0) {
                    return Err(ControlError::invalid(
                        field("reach_radius"),
                        format!("{reach_radius} is not a number > 0"),
                    ));
                }
            }
        }
        Ok(())
    }
}
