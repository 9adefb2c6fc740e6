//! Whether a scenario lies inside the validity range of the quasi-steady aerodynamics
//! (paper section III): the advance ratio and the Reynolds number of its initial flight
//! condition, against the ranges of insect flight. Outside them the run is still made,
//! with a warning (an error under `--strict`); `docs/cli.md` gives the sources of the
//! thresholds.

use danaus_kinematics::Angle;

use crate::Resolved;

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

/// The kinematic viscosity of air at 20 deg C and 1 atm (m^2/s), used when the morphology
/// gives no `air_viscosity`.
pub const AIR_KINEMATIC_VISCOSITY: f64 = 1.5e-5;

/// The flight condition a validity check looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// Initial flight speed through the air `U = |x_dot(t0) - v_wind|` (m/s).
    pub airspeed: f64,
    /// Mean wingtip speed `2 Phi f R` (m/s): `Phi` the peak-to-peak stroke amplitude of
    /// `phi` over one wingbeat (rad), `f` the wingbeat frequency, `R` the wing span.
    pub mean_tip_speed: f64,
    /// Advance ratio `J = U / (2 Phi f R)`.
    pub advance_ratio: f64,
    /// Reynolds number `(U + 2 Phi f R) c_bar / nu` with the mean chord `c_bar`, eq. (12).
    pub reynolds: f64,
}

/// The flight condition of a resolved scenario at its initial time.
pub fn flight_condition(resolved: &Resolved) -> FlightCondition {
    let k = &resolved.kinematics;
    let f = k.frequency();
    let t0 = resolved.scenario.initial.time;
    // Peak-to-peak phi over one wingbeat, on 256 samples (the laws are smooth Fourier
    // series of at most a few harmonics, so this resolves the extremes to < 0.1 %).
    let n = 256;
    let (lo, hi) = (0..n)
        .map(|i| k.angle(Angle::Phi, t0 + i as f64 / (n as f64 * f)).value)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
    let amplitude = hi - lo;
    let wing = resolved.insect.wing();
    let mean_tip_speed = 2.0 * amplitude * f * wing.span();
    let v = resolved.scenario.initial.velocity;
    let w = resolved.scenario.dynamics.wind;
    let airspeed = (0..3).map(|i| (v[i] - w[i]).powi(2)).sum::<f64>().sqrt();
    let advance_ratio = if mean_tip_speed > 0.0 {
        airspeed / mean_tip_speed
    } else {
        f64::INFINITY
    };
    let nu = resolved
        .insect
        .kinematic_viscosity()
        .unwrap_or(AIR_KINEMATIC_VISCOSITY);
    let reynolds = (airspeed + mean_tip_speed) * wing.mean_chord() / nu;
    FlightCondition {
        airspeed,
        mean_tip_speed,
        advance_ratio,
        reynolds,
    }
}

/// The warnings of a scenario outside the quasi-steady model's validity range (empty when
/// inside): an advance ratio above [`MAX_ADVANCE_RATIO`], a Reynolds number outside
/// [`MIN_REYNOLDS`]..[`MAX_REYNOLDS`]. Each names the scenario, the value and the range.
pub fn validity_warnings(resolved: &Resolved) -> Vec<String> {
    let c = flight_condition(resolved);
    let name = resolved.scenario.display_name();
    let mut warnings = Vec::new();
    if c.advance_ratio > MAX_ADVANCE_RATIO || c.advance_ratio.is_nan() {
        warnings.push(format!(
            "scenario {name}: advance ratio J = U / (2 Phi f R) = {:.3e} (airspeed {:.3e} m/s \
             over mean wingtip speed {:.3e} m/s) is far above flapping flight (J <= \
             {MAX_ADVANCE_RATIO}); the quasi-steady aerodynamics are not valid there",
            c.advance_ratio, c.airspeed, c.mean_tip_speed
        ));
    }
    if !(MIN_REYNOLDS..=MAX_REYNOLDS).contains(&c.reynolds) {
        warnings.push(format!(
            "scenario {name}: Reynolds number {:.3e} is far outside insect flight \
             ({MIN_REYNOLDS:e} ..= {MAX_REYNOLDS:e}); the quasi-steady coefficients are \
             not valid there",
            c.reynolds
        ));
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    fn resolved_with_velocity(v: [f64; 3]) -> Resolved {
        let mut s = Scenario::monarch_default();
        s.initial.velocity = v;
        s.resolve().unwrap()
    }

    /// The Fig. 12 run is inside both ranges; its `J` is the closed form `U / (2 Phi f R)`
    /// (linear in `U`, so doubling the speed doubles it) and lies in butterfly flight's
    /// 0.3 .. 1.5 (Dudley 2000).
    #[test]
    fn the_monarch_run_is_valid_and_j_is_linear_in_the_airspeed() {
        let r = resolved_with_velocity([1.0, 0.0, -0.3]);
        assert!(
            validity_warnings(&r).is_empty(),
            "{:?}",
            validity_warnings(&r)
        );
        let c = flight_condition(&r);
        assert!((0.3..1.5).contains(&c.advance_ratio), "{c:?}");
        assert!((1e3..1e4).contains(&c.reynolds), "{c:?}");
        let u = (1.0f64 + 0.09).sqrt();
        assert!((c.airspeed - u).abs() < 1e-15);
        let c2 = flight_condition(&resolved_with_velocity([2.0, 0.0, -0.6]));
        // Same kinematics, so the same tip speed; J doubles up to rounding.
        assert_eq!(c2.mean_tip_speed, c.mean_tip_speed);
        assert!((c2.advance_ratio / c.advance_ratio - 2.0).abs() < 1e-12);
    }

    /// 1e6 m/s (the run that reported -3.6e5 W of aerodynamic power) is far outside both
    /// ranges: one warning for each, naming the value.
    #[test]
    fn a_million_metres_per_second_warns_of_both() {
        let w = validity_warnings(&resolved_with_velocity([1e6, 0.0, 0.0]));
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].contains("advance ratio") && w[0].contains("e5"),
            "{w:?}"
        );
        assert!(w[1].contains("Reynolds"), "{w:?}");
        // A wind that cancels the velocity leaves the airspeed, hence J, at zero.
        let mut s = Scenario::monarch_default();
        s.initial.velocity = [1e6, 0.0, 0.0];
        s.dynamics.wind = [1e6, 0.0, 0.0];
        let r = s.resolve().unwrap();
        assert_eq!(flight_condition(&r).advance_ratio, 0.0);
        assert!(validity_warnings(&r).is_empty());
    }
}
