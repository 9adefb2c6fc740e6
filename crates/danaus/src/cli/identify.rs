//! `danaus identify`: fit the coefficient scales, kinematic offsets, wing mass centre and
//! start state of model (63), or of the free thorax (62) by multiple shooting, to a
//! recorded trial and write `identify.json`, `identified.toml` and the figures as one run
//! directory.
//! A fit that does not converge still writes its outputs (`converged: false`) and then
//! fails with a one-line error.

use std::path::PathBuf;

use super::{Ui, list_written, spinner};
use crate::error::{Error, Result};
use crate::identify::{
    IdentifyRequest, add_identify_figures, add_identify_files, identify_resolved,
    identify_scenario_for,
};
use crate::output::RunDir;

/// The options of `danaus identify`.
#[derive(Debug, Clone, clap::Args)]
pub struct IdentifyArgs {
    /// The trial: a VICON CSV or XLSX export or a C3D file (as `danaus mocap` reads).
    pub trial: PathBuf,
    /// The scenario whose insect, aerodynamics and integrator fly the trial (default: the
    /// embedded Fig. 12 scenario); its kinematics are replaced by the trial's fit.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// The free parameters, comma-separated: x0, v0 (start state, nuisance), x0_x .. v0_z,
    /// lift, drag, rotational (coefficient scales), stroke, pitch, stroke_plane (offsets
    /// of the mean flapping angle, the wing pitch and the stroke-plane angle, rad,
    /// nuisance), wing_mass_centre (offset of the wings' mass centre along the span, m),
    /// added_mass (scale of the added-mass force, with `[dynamics.aero] added_mass`),
    /// body_drag (scale of the bodies' drag, with `[dynamics.aero.body] enabled`).
    #[arg(
        long,
        value_name = "NAMES",
        default_value = "x0,v0,lift,drag,rotational"
    )]
    pub free: String,
    /// Fit on these wingbeats only (`1-3`, counted from 1 at the first frame) and report
    /// the prediction error on the others.
    #[arg(long, value_name = "WINGBEATS")]
    pub train: Option<String>,
    /// What the residual compares: trajectory (position and velocity), force (the
    /// measured force m a - m g e3 from the trial's smoothed acceleration) or both.
    #[arg(long, value_name = "TARGET", default_value = "trajectory")]
    pub fit: String,
    /// The equations of motion: position (the prescribed thorax, model (63), flown from the
    /// first frame) or thorax (the free thorax (62), each training wingbeat flown from its
    /// own fitted node and compared with the recorded attitude too; there x0 and v0 free
    /// every node's position and velocity, its body rate and attitude always being free).
    /// A `--scenario` must have the matching model (`prescribed-thorax` or
    /// `prescribed-wings`).
    #[arg(long, value_name = "MODEL", default_value = "position")]
    pub model: String,
    /// Levenberg-Marquardt iterations at most (default 40); a fit that stops there writes
    /// its outputs with `converged: false` and fails.
    #[arg(long, value_name = "N")]
    pub max_iterations: Option<usize>,
    /// Output directory (created if missing).
    #[arg(short, long, default_value = "out/identify")]
    pub out: PathBuf,
}

/// `danaus identify`.
pub(super) fn identify(ui: &Ui, args: &IdentifyArgs) -> Result<()> {
    let model = danaus_analysis::identify::IdentifyModel::parse(&args.model)
        .map_err(|e| Error::Analysis(e.into()))?;
    let base = args
        .scenario
        .as_deref()
        .map(crate::scenario::Scenario::load)
        .transpose()?;
    let resolved = identify_scenario_for(base, &args.trial, model)?.resolve()?;
    ui.warn_resolved(&resolved)?;
    let mut run = RunDir::create_with(&args.out, "identify", ui.force)?;
    let request = IdentifyRequest {
        trial: args.trial.clone(),
        free: args.free.clone(),
        train: args.train.clone(),
        fit: args.fit.clone(),
        model: args.model.clone(),
        max_iterations: args.max_iterations,
    };
    let s = spinner(ui, &format!("identifying model {}", model.equation()));
    let id = identify_resolved(&resolved, &request);
    s.finish_and_clear();
    let id = id?;
    run.note("scenario", resolved.scenario.display_name());
    run.note(
        "aero_profile",
        resolved.scenario.dynamics.aero.profile.name(),
    );
    run.note("trial", &args.trial.display().to_string());
    add_identify_files(&mut run, &resolved, &id)?;
    let mut warnings = Vec::new();
    add_identify_figures(&mut run, &id, &mut |w| warnings.push(w))?;
    ui.warn_all(&warnings)?;
    let r = &id.result;
    let t = &r.training;
    ui.say(&format!(
        "identify {} on wingbeats {} of {}: {} after {} iterations, {:.1} s; weighted RMS \
         {:.3} -> {:.3}; forward speed ratio {:.3} -> {:.3}, climb {:.3} -> {:.3}",
        args.trial.display(),
        r.train,
        r.wingbeats_available,
        if r.converged {
            "converged"
        } else {
            "NOT converged"
        },
        r.iterations,
        id.wall_time_s,
        t.before.weighted_rms,
        t.after.weighted_rms,
        t.before.forward_speed_ratio,
        t.after.forward_speed_ratio,
        t.before.climb_speed_ratio,
        t.after.climb_speed_ratio,
    ));
    for e in &r.parameters {
        ui.say(&match (e.value, e.standard_error) {
            (Some(v), Some(se)) => format!(
                "  {:<11} {v:.6} +- {se:.2e}{}",
                e.name,
                if e.at_bound { " (on its bound)" } else { "" }
            ),
            (Some(v), None) => format!("  {:<11} {v:.6}", e.name),
            _ => format!("  {:<11} not identifiable from this trial", e.name),
        });
    }
    if let Some(p) = &r.prediction {
        ui.say(&format!(
            "prediction on the other wingbeats: weighted RMS {:.3} -> {:.3}; forward speed \
             ratio {:.3} -> {:.3}, climb {:.3} -> {:.3}",
            p.before.weighted_rms,
            p.after.weighted_rms,
            p.before.forward_speed_ratio,
            p.after.forward_speed_ratio,
            p.before.climb_speed_ratio,
            p.after.climb_speed_ratio,
        ));
    }
    let converged = r.converged;
    let (iterations, reason) = (r.iterations, r.stop_reason.clone());
    let written = run.commit()?;
    list_written(ui, &args.out, &written);
    if !converged {
        return Err(Error::Analysis(
            danaus_analysis::identify::IdentifyError::NotConverged { iterations, reason }.into(),
        ));
    }
    Ok(())
}
