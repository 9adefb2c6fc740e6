//! Smooth control updates: how a new parameter vector takes over at a wingbeat start.
//!
//! The wingbeat-start law of [`crate::flight`] switches the parameters from `p_{k-1}` to
//! `p_k` at once, so the wing angles and rates of [`crate::Modulated`] jump (an angle
//! `a + k (a - a_m) + o` jumps by `dk (a - a_m) + do`, its rate by `d(s (1 + k)) a_dot`),
//! and model (62) changes the whole-body momentum without an impulse on the thorax. With
//! [`UpdateMode::Blend`] the parameters follow
//!
//! ```text
//! p(t) = p_{k-1} + sigma(t / d) (p_k - p_{k-1}),   0 <= t <= d,   p(t) = p_k after,
//! sigma(u) = 10 u^3 - 15 u^4 + 6 u^5               (sigma' = sigma'' = 0 at u = 0, 1)
//! ```
//!
//! over the blend length `d = beta T(p_k)` (`beta` = [`UpdateOptions::fraction`], `T(p_k)`
//! the new wingbeat's period), and the wingbeat phase is the integral of the time scaling,
//! `tau(t) = int_0^t (1 + p_f(t')) dt'` (closed form: `int sigma = u^6 - 3 u^5 + 5 u^4 / 2`).
//! Every angle, rate and acceleration of [`Blended`] is the exact time derivative of the
//! modulated law along `p(t)` (the chain rule through `tau`, the phase shifts, the
//! amplitude and offset changes and the stroke-plane rotation), so at a wingbeat start the
//! kinematics, their rates and accelerations are those the previous wingbeat ended with:
//! C2 across wingbeat starts. The wingbeat ends when the phase reaches the base period
//! `T0`:
//!
//! ```text
//! T_end = d + (T0 - d (s0 + s1) / 2) / s1 = (T0 / s1) (1 + beta / 2 - beta s0 / (2 s1))
//! ```
//!
//! (`s0 = 1 + p_f` of `p_{k-1}`, `s1` of `p_k`), which needs `beta (s0 + s1) <= 2 s1` (the
//! blend ends inside the wingbeat). The wingbeat map then depends on `p_{k-1}` as well:
//! `e_{k+1} = A e_k + B_from u_{k-1} + B_to u_k` ([`blended_sensitivities`]), and the LQR
//! is designed on the map augmented with the previous command ([`linearise_blended`],
//! [`lqr_blended`]). With [`UpdateMode::Jump`] the kinematics are [`crate::Modulated`] at
//! `p_k` bit for bit, `B_from = 0`, and the design is the one of [`crate::lqr()`].
//!
//! ```
//! use danaus_control::{Blended, Parameter, Params, Schedule, UpdateOptions};
//! use danaus_dynamics::JointMotion;
//! use danaus_kinematics::FlightKinematics;
//!
//! let k = FlightKinematics::monarch_paper();
//! let (mut a, mut b, c) = (Params::zeros(), Params::zeros(), Params::zeros());
//! a[Parameter::StrokeAmplitude.index()] = 0.1;
//! b[Parameter::Frequency.index()] = 0.05;
//! let blend = UpdateOptions::default(); // a quarter of the wingbeat
//! let first = Blended::new(&k, Schedule::new(k.period(), &a, &b, &blend)?);
//! let next = Blended::new(&k, Schedule::new(k.period(), &b, &c, &blend)?);
//! // The wings end one wingbeat as they start the next: angle, rate, acceleration.
//! let (end, start) = (first.joint_motion(first.schedule().end_time()), next.joint_motion(0.0));
//! for (x, y) in end.iter().zip(&start) {
//!     assert!((x.attitude - y.attitude).norm() < 1e-12);
//!     assert!((x.angular_velocity - y.angular_velocity).norm() < 1e-10);
//! }
//! # Ok::<(), danaus_control::ControlError>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::error::{ControlError, Result};
use crate::params::{Parameter, Params};

pub mod design;
pub mod kinematics;
pub mod plant;

pub use design::{BlendedLinearisation, SmoothController, linearise_blended, lqr_blended};
pub use kinematics::Blended;
pub use plant::{BlendSensitivity, BlendedPlant, NP2, blended_flow, blended_sensitivities, stack};

/// How the parameters change at a wingbeat start.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UpdateMode {
    /// At once: the wing angles and rates jump at the wingbeat start (as [`crate::fly`]
    /// flies). Kept for comparison.
    Jump,
    /// Blended in by the quintic smoothstep over [`UpdateOptions::fraction`] of the new
    /// wingbeat (module documentation): angles, rates and accelerations continuous.
    #[default]
    Blend,
}

/// The default blend length: a quarter of the new wingbeat's period (a design choice:
/// the blend is over within the first half of the downstroke).
pub const DEFAULT_BLEND_FRACTION: f64 = 0.25;

/// How a new parameter vector takes over at a wingbeat start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UpdateOptions {
    /// Jump or blend (default: blend).
    pub mode: UpdateMode,
    /// The blend length as a fraction `beta` of the new wingbeat's period `T(p_k)`, in
    /// `(0, 1]` (default [`DEFAULT_BLEND_FRACTION`]); ignored by [`UpdateMode::Jump`].
    pub fraction: f64,
}

impl Default for UpdateOptions {
    fn default() -> Self {
        Self {
            mode: UpdateMode::Blend,
            fraction: DEFAULT_BLEND_FRACTION,
        }
    }
}

impl UpdateOptions {
    /// The jump of [`crate::fly`].
    pub const JUMP: UpdateOptions = UpdateOptions {
        mode: UpdateMode::Jump,
        fraction: DEFAULT_BLEND_FRACTION,
    };

    /// Checks the fraction.
    ///
    /// # Errors
    /// `update.fraction` not in `(0, 1]`.
    pub fn validate(&self) -> Result<()> {
        if self.mode == UpdateMode::Blend && !(self.fraction > 0.0 && self.fraction <= 1.0) {
            return Err(ControlError::invalid(
                "update.fraction",
                format!("{} must be in (0, 1]", self.fraction),
            ));
        }
        Ok(())
    }
}

/// The smoothstep `sigma(u)`, `sigma'(u)`, `sigma''(u)` and `int_0^u sigma` on `[0, 1]`
/// (clamped outside).
#[inline]
pub fn smoothstep(u: f64) -> [f64; 4] {
    if u <= 0.0 {
        return [0.0; 4];
    }
    if u >= 1.0 {
        return [1.0, 0.0, 0.0, 0.5 + (u - 1.0)];
    }
    let u2 = u * u;
    let u3 = u2 * u;
    [
        u3 * (10.0 + u * (-15.0 + 6.0 * u)),
        30.0 * u2 * (1.0 - u) * (1.0 - u),
        60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
        u2 * u2 * (2.5 + u * (-3.0 + u)),
    ]
}

/// The parameter schedule of one wingbeat: from `p_{k-1}` to `p_k` (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// The previous wingbeat's parameters `p_{k-1}`.
    pub from: Params,
    /// The new parameters `p_k`.
    pub to: Params,
    /// The blend length `d` (s); 0 for a jump.
    pub duration: f64,
    /// The base period `T0` of the unmodulated kinematics (s).
    pub base_period: f64,
}

impl Schedule {
    /// The schedule from `from` to `to` for kinematics of base period `base_period`.
    ///
    /// # Errors
    /// Invalid options, non-finite parameters, a frequency change of `-1` or below, or a
    /// blend that would not end inside the wingbeat (`beta (s0 + s1) > 2 s1`).
    pub fn new(
        base_period: f64,
        from: &Params,
        to: &Params,
        options: &UpdateOptions,
    ) -> Result<Self> {
        options.validate()?;
        let f = Parameter::Frequency.index();
        for (name, p) in [("from", from), ("to", to)] {
            if p.iter().any(|x| !x.is_finite()) {
                return Err(ControlError::invalid(
                    format!("schedule.{name}"),
                    "parameters must be finite",
                ));
            }
            if p[f] <= -1.0 {
                return Err(ControlError::invalid(
                    format!("schedule.{name}.frequency"),
                    format!("{} must be above -1", p[f]),
                ));
            }
        }
        let s = Self::unchecked(base_period, from, to, options);
        let (s0, s1) = (1.0 + from[f], 1.0 + to[f]);
        if options.mode == UpdateMode::Blend && options.fraction * (s0 + s1) > 2.0 * s1 {
            return Err(ControlError::invalid(
                "update.fraction",
                format!(
                    "a blend of {} of the wingbeat from the time scaling {s0} to {s1} does not end inside the wingbeat",
                    options.fraction
                ),
            ));
        }
        Ok(s)
    }

    /// [`Schedule::new`] without the checks (inside right-hand sides).
    #[inline]
    pub(crate) fn unchecked(
        base_period: f64,
        from: &Params,
        to: &Params,
        options: &UpdateOptions,
    ) -> Self {
        let s1 = 1.0 + to[Parameter::Frequency.index()];
        let duration = match options.mode {
            UpdateMode::Jump => 0.0,
            UpdateMode::Blend => options.fraction * base_period / s1,
        };
        Self {
            from: *from,
            to: *to,
            duration,
            base_period,
        }
    }

    /// Whether the new parameters apply at once.
    #[inline]
    pub fn is_jump(&self) -> bool {
        self.duration == 0.0
    }

    /// `(p, p_dot, p_ddot)` at the local time `t`.
    #[inline]
    pub fn params(&self, t: f64) -> (Params, Params, Params) {
        if self.is_jump() || t >= self.duration {
            return (self.to, Params::zeros(), Params::zeros());
        }
        let d = self.duration;
        let [s, ds, dds, _] = smoothstep(t / d);
        let dp = self.to - self.from;
        (self.from + dp * s, dp * (ds / d), dp * (dds / (d * d)))
    }

    /// The phase `tau(t) = int_0^t (1 + p_f)` with `tau_dot` and `tau_ddot`.
    #[inline]
    pub fn phase(&self, t: f64) -> [f64; 3] {
        let f = Parameter::Frequency.index();
        let (s0, s1) = (1.0 + self.from[f], 1.0 + self.to[f]);
        if self.is_jump() {
            return [t * s1, s1, 0.0];
        }
        let d = self.duration;
        let df = self.to[f] - self.from[f];
        if t >= d {
            return [d * (s0 + 0.5 * df) + (t - d) * s1, s1, 0.0];
        }
        let [s, ds, _, int] = smoothstep(t / d);
        [t * s0 + df * d * int, s0 + df * s, df * ds / d]
    }

    /// The end of the wingbeat, where the phase reaches `T0` (module documentation).
    pub fn end_time(&self) -> f64 {
        let f = Parameter::Frequency.index();
        let (s0, s1) = (1.0 + self.from[f], 1.0 + self.to[f]);
        if self.is_jump() {
            return self.base_period / s1;
        }
        let d = self.duration;
        d + (self.base_period - d * (s0 + s1) * 0.5) / s1
    }

    /// `(dT_end/dp_f(from), dT_end/dp_f(to))` with the blend length `beta T0 / s1`.
    pub fn end_time_derivatives(&self) -> [f64; 2] {
        let f = Parameter::Frequency.index();
        let (s0, s1) = (1.0 + self.from[f], 1.0 + self.to[f]);
        let t0 = self.base_period;
        if self.is_jump() {
            return [0.0, -t0 / (s1 * s1)];
        }
        let beta = self.duration * s1 / t0;
        let t_end = self.end_time();
        [
            -beta * t0 / (2.0 * s1 * s1),
            -t_end / s1 + beta * s0 * t0 / (2.0 * s1 * s1 * s1),
        ]
    }
}

/// The entries of `p` on `controls`.
pub(crate) fn on_controls(p: &Params, controls: &[Parameter]) -> nalgebra::DVector<f64> {
    nalgebra::DVector::from_iterator(controls.len(), controls.iter().map(|c| p[c.index()]))
}
