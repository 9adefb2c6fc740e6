//! `danaus trim`: trim a scenario's free model and write `trim.json`, `kinematics.toml`
//! and `trimmed.toml` (a scenario flying the trim open loop) as one run directory.
//! Warnings (`--strict`: errors): a scenario start time, met before the trim runs, and
//! free parameters that end on their bounds.

use std::path::Path;

use super::{TrimArgs, Ui, list_written, resolve, spinner};
pub(super) use crate::control::trim::add_trim_files;
use crate::control::trim::{bound_warnings, start_time_warning};
use crate::control::{Trimmed, trim_scenario};
use crate::error::Result;
use crate::output::RunDir;
use crate::resolve::Resolved;

/// Trims and says so (a spinner on stderr while the trim runs), with its warnings.
pub(super) fn run_trim(ui: &Ui, resolved: &Resolved, args: &TrimArgs) -> Result<Trimmed> {
    ui.warn_all(start_time_warning(resolved))?;
    let request = args.request();
    let s = spinner(
        ui,
        &format!("trimming model {}", request.model_for(resolved)),
    );
    let trimmed = trim_scenario(resolved, &request);
    s.finish_and_clear();
    let trimmed = trimmed?;
    ui.warn_all(bound_warnings(&trimmed))?;
    let used = trimmed.report.integrator;
    if used.source == "scenario" {
        ui.say(&format!(
            "integrator: the scenario's [integrator] is tighter than the trim's: rtol {:e}, \
             atol {:e}",
            used.rtol, used.atol
        ));
    }
    let r = &trimmed.report;
    ui.say(&format!(
        "trim of {} ({}, cost {}): residual {:.2e} after {} iterations, {:.1} s; mean power \
         {}; mean velocity [{:.4}, {:.4}, {:.4}] m/s; max open-loop |mu| {:.4}",
        resolved.scenario.display_name(),
        trimmed.model,
        r.cost.name(),
        r.residual,
        r.iterations,
        r.wall_time_s,
        r.mean_power_w
            .map_or("not computed".to_string(), |p| format!("{:.4} mW", 1e3 * p)),
        r.mean_velocity[0],
        r.mean_velocity[1],
        r.mean_velocity[2],
        r.open_loop_multipliers.first().copied().unwrap_or(0.0)
    ));
    if let Some(w) = &r.wake {
        let v = w.induced_velocity_body_mps;
        ui.say(&format!(
            "wake: induced velocity [{:.6}, {:.6}, {:.6}] m/s (F_B) at its fixed point after {} \
             outer iterations, |G(v) - v| = {:.2e} m/s (relative tolerance {:.0e})",
            v[0], v[1], v[2], w.iterations, w.residual_mps, w.tolerance
        ));
    }
    Ok(trimmed)
}

/// `danaus trim`.
pub(super) fn trim(ui: &Ui, scenario: Option<&Path>, args: &TrimArgs, out: &Path) -> Result<()> {
    let resolved = resolve(&crate::analysis::load_scenario(scenario)?)?;
    ui.warn_resolved(&resolved)?;
    let mut run = RunDir::create_with(out, "trim", ui.force)?;
    let trimmed = run_trim(ui, &resolved, args)?;
    run.note("scenario", resolved.scenario.display_name());
    run.note(
        "aero_profile",
        resolved.scenario.dynamics.aero.profile.name(),
    );
    run.note("model", &trimmed.model.to_string());
    add_trim_files(&mut run, &trimmed)?;
    let scenario = trimmed.scenario(&resolved, "kinematics.toml")?;
    run.write_bytes("trimmed.toml", scenario.to_toml_string()?.as_bytes())?;
    let written = run.commit()?;
    list_written(ui, out, &written);
    Ok(())
}
