//! The abdomen study of the paper's section V.D (Fig. 13) for the free thorax (62), in
//! closed loop: open loop, (62) tumbles within a few wingbeats (its orbit is unstable), so
//! its open-loop wingbeat means describe a falling insect, not the abdomen's effect. Here
//! each abdomen mode (measured, fixed, opposite) is trimmed for the recorded forward
//! flight, held by the per-wingbeat LQR around its own trim, and flown from the default
//! perturbed start ([`crate::control::perturb::DEFAULT_PERTURBATION`]); the comparison is in
//! what each mode needs (its trimmed parameters, its mean aerodynamic power) and how
//! readily it is held (its closed-loop multipliers).

use danaus_control::{AbdomenStudy, closed_loop_abdomen_study};
use danaus_dynamics::ModelKind;

use crate::control::design::FLY_CONTROLS;
use crate::control::perturb::{DEFAULT_PERTURBATION, Perturbation};
use crate::control::trim::TrimRequest;
use crate::report::TextTable;
use crate::{Resolved, Result};

/// A mode is steady when its closed loop is stable and its velocity error at the start of
/// the last wingbeat is below this (m/s): the default success threshold of `danaus fly`.
pub const STEADY_THRESHOLD_MPS: f64 = 1e-4;

/// The closed-loop abdomen study of a resolved scenario's insect, `[dynamics]` and
/// kinematics (section V.D, Fig. 13, with the thorax free, model (62)): each abdomen mode
/// trimmed for the recorded forward flight (1.30 m/s forward, 0.38 m/s climb) with the
/// default free set of [`TrimRequest::forward`], stabilised by the LQR on
/// [`FLY_CONTROLS`], and flown for `wingbeats` wingbeats (at least 10).
///
/// # Errors
/// Fewer than 10 wingbeats; a trim that does not converge, a failing design or flight,
/// named by the abdomen mode ([`crate::Error::Control`]).
pub fn closed_loop_abdomen(resolved: &Resolved, wingbeats: usize) -> Result<AbdomenStudy> {
    crate::resolve::require_one_pair(resolved, "the closed-loop abdomen study")?;
    let spec = TrimRequest::default().spec(ModelKind::PrescribedWings)?;
    let perturbation: Perturbation = DEFAULT_PERTURBATION.parse()?;
    Ok(closed_loop_abdomen_study(
        &resolved.insect,
        resolved.dynamics(),
        &resolved.kinematics,
        &spec,
        &FLY_CONTROLS,
        wingbeats,
        &perturbation.tangent(),
        STEADY_THRESHOLD_MPS,
    )?)
}

/// The study as a text table ([`TextTable`], like the other reports): a title line, then
/// one row per abdomen mode.
pub fn render_table(study: &AbdomenStudy) -> String {
    let mut t = TextTable::new([
        "mode",
        "trim residual",
        "max |mu| open",
        "max |mu| closed",
        "forward (m/s)",
        "climb (m/s)",
        "power (mW)",
        "steady",
    ]);
    for c in &study.cases {
        t.row([
            c.mode.clone(),
            format!("{:.2e}", c.trim_residual),
            format!("{:.3}", c.open_loop_max_modulus),
            format!("{:.3}", c.closed_loop_max_modulus),
            format!("{:.4}", c.forward_speed_mps),
            format!("{:.4}", c.climb_rate_mps),
            format!("{:.3}", c.trimmed_means.aerodynamic_power * 1e3),
            (if c.steady { "yes" } else { "NO" }).to_string(),
        ]);
    }
    format!(
        "Closed-loop abdomen study, model (62), LQR per wingbeat, {} wingbeats, trimmed for \
         v = [{:.2}, {:.2}, {:.2}] m/s\n{}",
        study.wingbeats,
        study.velocity[0],
        study.velocity[1],
        study.velocity[2],
        t.render()
    )
}

#[cfg(test)]
mod tests {
    use danaus_control::{AbdomenCase, WingbeatMean};

    use super::*;

    fn case(mode: &str, steady: bool, power: f64) -> AbdomenCase {
        AbdomenCase {
            mode: mode.into(),
            trim_residual: 1.5e-11,
            trim_iterations: 4,
            parameters: Default::default(),
            trimmed_means: WingbeatMean {
                aerodynamic_force: [0.0; 3],
                aerodynamic_power: power,
                joint_power: 0.0,
                quadrature_error: 0.0,
            },
            open_loop_max_modulus: 12.345,
            closed_loop_max_modulus: 0.5,
            mean_velocity_last10: [1.3, 0.0, -0.38],
            forward_speed_mps: 1.3,
            climb_rate_mps: 0.38,
            final_velocity_error: 0.0,
            steady,
        }
    }

    #[test]
    fn the_table_has_a_title_a_header_and_one_aligned_row_per_mode() {
        let study = AbdomenStudy {
            velocity: [1.3, 0.0, -0.38],
            free: vec![],
            controls: vec![],
            wingbeats: 20,
            steady_threshold_mps: STEADY_THRESHOLD_MPS,
            cases: vec![
                case("measured", true, 1.234e-3),
                case("opposite", false, 0.5e-3),
            ],
        };
        let text = render_table(&study);
        let lines: Vec<&str> = text.lines().collect();
        // Title, header, rule, two rows.
        assert_eq!(lines.len(), 5, "{text}");
        assert!(lines[0].contains("20 wingbeats") && lines[0].contains("[1.30, 0.00, -0.38]"));
        assert!(lines[1].starts_with("mode") && lines[1].ends_with("steady"));
        // TextTable aligns every row to the header's width.
        assert!(
            lines[1..]
                .iter()
                .all(|l| l.chars().count() == lines[1].chars().count())
        );
        assert!(lines[3].starts_with("measured") && lines[3].ends_with("yes"));
        assert!(
            lines[4].contains("0.500") && lines[4].ends_with("NO"),
            "{text}"
        );
        assert!(lines[3].contains("1.234"), "power in mW: {text}");
    }
}
