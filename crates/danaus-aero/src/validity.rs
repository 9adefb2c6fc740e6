//! Whether a flight condition lies inside the validity range of the quasi-steady
//! aerodynamics (paper section III): the advance ratio and the Reynolds number of a flight
//! condition, against the ranges of insect flight. Outside them a run is still made, with
//! a warning ([`ValidityWarning`]); `docs/cli.md` gives the sources of the thresholds.
//!
//! ```
//! use danaus_aero::validity::{FlightCondition, MAX_ADVANCE_RATIO, check};
//! use danaus_morphology::Insect;
//! let monarch = Insect::monarch();
//! // 1 m/s through the air, a 2 rad stroke at 10 Hz: J = 1 / (2 * 2 * 10 * R).
//! let c = FlightCondition::new(monarch.wing(), 1.0, 2.0, 10.0, 1.5e-5);
//! assert!(c.advance_ratio < MAX_ADVANCE_RATIO);
//! assert!(check(&c).is_empty());
//! ```

use std::fmt;

use danaus_morphology::WingPlanform;

use crate::coefficients::{mean_tip_speed, wing_reynolds_number};

/// Above this advance ratio `J = U / (2 Phi f R)` the scenario is far outside flapping
/// flight: forward-flying insects fly at `J` between 0 (hover) and about 1, butterflies
/// (slow, large strokes) at the upper end (Ellington 1984; Dudley 2000); the
/// Monarch's Fig. 12 run starts at `J` = 0.38. 5 is a factor 5 beyond the highest of them,
/// where the wing is a glider in a fast stream and the quasi-steady flapping model's
/// premises (the wing's own motion dominates the flow) fail.
pub const MAX_ADVANCE_RATIO: f64 = 5.0;

/// The Reynolds numbers of insect flight, `Re = U_ref c_bar / nu`, span about 10 (the
/// smallest flying insects) to 1e4 (large moths and butterflies) (Ellington 1999; Shyy et
/// al. 2010); the quasi-steady coefficients of section III are fitted in that
/// range. A scenario a decade or more outside it, below this or above
/// [`MAX_REYNOLDS`], gets a warning.
pub const MIN_REYNOLDS: f64 = 1.0;

/// The upper end of the Reynolds numbers accepted without a warning (see
/// [`MIN_REYNOLDS`]): a decade above the largest insects.
pub const MAX_REYNOLDS: f64 = 1e5;

/// The kinematic viscosity of air at 20 deg C and 1 atm (m^2/s), the check's value when
/// the morphology gives no `air_viscosity` (a round value, not the sea-level
/// [`crate::body::AIR_KINEMATIC_VISCOSITY`] of the bodies' loads: the check looks for a
/// decade outside the range, which the 3 % between them does not move).
pub const CHECK_KINEMATIC_VISCOSITY: f64 = 1.5e-5;

/// Instants over one wingbeat on which [`stroke_amplitude`] takes the peak-to-peak
/// flapping angle (the laws are smooth Fourier series of at most a few harmonics, so this
/// resolves the extremes to < 0.1 %).
pub const AMPLITUDE_INSTANTS: usize = 256;

/// The flight condition a validity check looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// Flight speed through the air `U = |x_dot - v_wind|` (m/s).
    pub airspeed: f64,
    /// Mean wingtip speed `2 Phi f R` (m/s): `Phi` the peak-to-peak stroke amplitude of
    /// `phi` over one wingbeat (rad), `f` the wingbeat frequency, `R` the wing span
    /// ([`mean_tip_speed`]).
    pub mean_tip_speed: f64,
    /// Advance ratio `J = U / (2 Phi f R)` (infinite for a wing that does not flap).
    pub advance_ratio: f64,
    /// Reynolds number `(U + 2 Phi f R) c_bar / nu` with the mean chord `c_bar`, eq. (12)
    /// ([`wing_reynolds_number`] at `U + 2 Phi f R`).
    pub reynolds: f64,
}

impl FlightCondition {
    /// The flight condition of `wing` flapping with the peak-to-peak amplitude
    /// `stroke_amplitude` (rad) at `frequency` (Hz) through air moving past the body at
    /// `airspeed` (m/s), kinematic viscosity `nu` (m^2/s).
    pub fn new(
        wing: &WingPlanform,
        airspeed: f64,
        stroke_amplitude: f64,
        frequency: f64,
        nu: f64,
    ) -> Self {
        let mean_tip_speed = mean_tip_speed(wing.span(), stroke_amplitude, frequency);
        let advance_ratio = if mean_tip_speed > 0.0 {
            airspeed / mean_tip_speed
        } else {
            f64::INFINITY
        };
        let reynolds = wing_reynolds_number(wing, airspeed + mean_tip_speed, nu);
        Self {
            airspeed,
            mean_tip_speed,
            advance_ratio,
            reynolds,
        }
    }
}

/// The airspeed `|velocity - wind|` (m/s) of a body moving at `velocity` in `wind`
/// (both in one frame, m/s).
pub fn airspeed(velocity: &[f64; 3], wind: &[f64; 3]) -> f64 {
    (0..3)
        .map(|i| (velocity[i] - wind[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The peak-to-peak amplitude (rad) of the flapping angle `phi(t)` over one wingbeat from
/// `t0` at `frequency` (Hz), on [`AMPLITUDE_INSTANTS`] instants.
pub fn stroke_amplitude(phi: impl Fn(f64) -> f64, t0: f64, frequency: f64) -> f64 {
    let n = AMPLITUDE_INSTANTS;
    let (lo, hi) = (0..n)
        .map(|i| phi(t0 + i as f64 / (n as f64 * frequency)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
    hi - lo
}

/// A flight condition outside the quasi-steady model's validity range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValidityWarning {
    /// An advance ratio above [`MAX_ADVANCE_RATIO`] (or NaN).
    AdvanceRatio {
        /// `J = U / (2 Phi f R)`.
        advance_ratio: f64,
        /// `U` (m/s).
        airspeed: f64,
        /// `2 Phi f R` (m/s).
        mean_tip_speed: f64,
    },
    /// A Reynolds number outside [`MIN_REYNOLDS`]..=[`MAX_REYNOLDS`].
    Reynolds {
        /// `(U + 2 Phi f R) c_bar / nu`.
        reynolds: f64,
    },
}

impl fmt::Display for ValidityWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::AdvanceRatio {
                advance_ratio,
                airspeed,
                mean_tip_speed,
            } => write!(
                f,
                "advance ratio J = U / (2 Phi f R) = {advance_ratio:.3e} (airspeed \
                 {airspeed:.3e} m/s over mean wingtip speed {mean_tip_speed:.3e} m/s) is far \
                 above flapping flight (J <= {MAX_ADVANCE_RATIO}); the quasi-steady \
                 aerodynamics are not valid there"
            ),
            Self::Reynolds { reynolds } => write!(
                f,
                "Reynolds number {reynolds:.3e} is far outside insect flight \
                 ({MIN_REYNOLDS:e} ..= {MAX_REYNOLDS:e}); the quasi-steady coefficients are \
                 not valid there"
            ),
        }
    }
}

/// The warnings of a flight condition outside the quasi-steady model's validity range
/// (empty when inside): an advance ratio above [`MAX_ADVANCE_RATIO`], a Reynolds number
/// outside [`MIN_REYNOLDS`]..=[`MAX_REYNOLDS`], in that order.
pub fn check(c: &FlightCondition) -> Vec<ValidityWarning> {
    let mut warnings = Vec::new();
    if c.advance_ratio > MAX_ADVANCE_RATIO || c.advance_ratio.is_nan() {
        warnings.push(ValidityWarning::AdvanceRatio {
            advance_ratio: c.advance_ratio,
            airspeed: c.airspeed,
            mean_tip_speed: c.mean_tip_speed,
        });
    }
    if !(MIN_REYNOLDS..=MAX_REYNOLDS).contains(&c.reynolds) {
        warnings.push(ValidityWarning::Reynolds {
            reynolds: c.reynolds,
        });
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;
    use danaus_morphology::Insect;

    /// `J` is the closed form `U / (2 Phi f R)`: linear in `U` at fixed kinematics.
    #[test]
    fn j_is_linear_in_the_airspeed_and_a_still_wing_has_no_finite_j() {
        let wing = Insect::monarch().wing().clone();
        let a = FlightCondition::new(&wing, 1.0, 2.0, 10.0, CHECK_KINEMATIC_VISCOSITY);
        let b = FlightCondition::new(&wing, 2.0, 2.0, 10.0, CHECK_KINEMATIC_VISCOSITY);
        assert_eq!(a.mean_tip_speed, 2.0 * 2.0 * 10.0 * wing.span());
        assert!((b.advance_ratio / a.advance_ratio - 2.0).abs() < 1e-15);
        let still = FlightCondition::new(&wing, 1.0, 0.0, 10.0, CHECK_KINEMATIC_VISCOSITY);
        assert_eq!(still.advance_ratio, f64::INFINITY);
        assert_eq!(check(&still).len(), 1);
    }

    /// The amplitude of `phi = A sin(2 pi f t)` is `2 A` (the sample grid hits both
    /// extremes: 256 instants per wingbeat, a multiple of 4).
    #[test]
    fn the_stroke_amplitude_of_a_sine_is_twice_its_amplitude() {
        let f = 10.0;
        let phi = |t: f64| 0.8 * (2.0 * std::f64::consts::PI * f * t).sin();
        assert!((stroke_amplitude(phi, 0.0, f) - 1.6).abs() < 1e-15);
    }

    /// Far outside both ranges: one warning each, in order, naming the values.
    #[test]
    fn a_million_metres_per_second_warns_of_both() {
        let wing = Insect::monarch().wing().clone();
        let c = FlightCondition::new(&wing, 1e6, 2.0, 10.0, CHECK_KINEMATIC_VISCOSITY);
        let w = check(&c);
        assert_eq!(w.len(), 2, "{w:?}");
        let text = w[0].to_string();
        assert!(
            text.contains("advance ratio") && text.contains("e5"),
            "{text}"
        );
        assert!(w[1].to_string().contains("Reynolds"), "{w:?}");
        assert_eq!(airspeed(&[1e6, 0.0, 0.0], &[1e6, 0.0, 0.0]), 0.0);
    }
}
