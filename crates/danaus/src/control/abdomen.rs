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

use crate::control::fly::FLY_CONTROLS;
use crate::control::perturb::{DEFAULT_PERTURBATION, Perturbation};
use crate::control::trim::TrimRequest;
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
    let spec = TrimRequest::forward(ModelKind::PrescribedWings).spec()?;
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

/// The study as a text table: one row per abdomen mode.
pub fn render_table(study: &AbdomenStudy) -> String {
    let mut s = format!(
        "Closed-loop abdomen study, model (62), LQR per wingbeat, {} wingbeats, trimmed for \
         v = [{:.2}, {:.2}, {:.2}] m/s\n",
        study.wingbeats, study.velocity[0], study.velocity[1], study.velocity[2]
    );
    s.push_str(
        "mode      | trim residual | max |mu| open | max |mu| closed | forward (m/s) | climb (m/s) | power (mW) | steady\n",
    );
    for c in &study.cases {
        s.push_str(&format!(
            "{:<9} | {:>13.2e} | {:>13.3} | {:>15.3} | {:>13.4} | {:>11.4} | {:>10.3} | {}\n",
            c.mode,
            c.trim_residual,
            c.open_loop_max_modulus,
            c.closed_loop_max_modulus,
            c.forward_speed_mps,
            c.climb_rate_mps,
            c.trimmed_means.aerodynamic_power * 1e3,
            if c.steady { "yes" } else { "NO" },
        ));
    }
    s
}
