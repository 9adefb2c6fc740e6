//! Whether a scenario lies inside the validity range of the quasi-steady aerodynamics
//! (paper section III): [`danaus_aero::validity`] on the advance ratio and the Reynolds
//! number of its initial flight condition. Outside them the run is still made, with a
//! warning (the command line's `--strict` makes it an error; the Python package issues it
//! with `warnings.warn`); `docs/cli.md` gives the sources of the thresholds.

use danaus_aero::validity::{self, CHECK_KINEMATIC_VISCOSITY, FlightCondition};
use danaus_kinematics::Angle;

pub use danaus_aero::validity::{
    MAX_ADVANCE_RATIO, MAX_REYNOLDS, MIN_REYNOLDS, ValidityWarning, check,
};

use crate::Resolved;

/// The flight condition of a resolved scenario at its initial time: the airspeed of the
/// `[initial]` velocity in the scenario's wind, the peak-to-peak flapping amplitude of
/// the first pair's right wing over the wingbeat from `t0`
/// ([`danaus_aero::validity::stroke_amplitude`]), the first pair's wing, and the insect's
/// kinematic viscosity (else [`CHECK_KINEMATIC_VISCOSITY`]).
pub fn flight_condition(resolved: &Resolved) -> FlightCondition {
    let k = &resolved.kinematics;
    let f = k.frequency();
    let t0 = resolved.scenario.initial.time;
    let amplitude = validity::stroke_amplitude(|t| k.angle(Angle::Phi, t).value, t0, f);
    let airspeed = validity::airspeed(
        &resolved.scenario.initial.velocity,
        &resolved.scenario.dynamics.wind,
    );
    let nu = resolved
        .insect
        .kinematic_viscosity()
        .unwrap_or(CHECK_KINEMATIC_VISCOSITY);
    FlightCondition::new(resolved.insect.wing(), airspeed, amplitude, f, nu)
}

/// The warnings of a scenario outside the quasi-steady model's validity range (empty when
/// inside): [`check`] of its [`flight_condition`], each naming the scenario, the value
/// and the range.
pub fn validity_warnings(resolved: &Resolved) -> Vec<String> {
    let name = resolved.scenario.display_name();
    check(&flight_condition(resolved))
        .iter()
        .map(|w| format!("scenario {name}: {w}"))
        .collect()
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
