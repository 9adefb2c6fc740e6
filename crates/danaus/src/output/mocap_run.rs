//! The run directory of `danaus mocap` and the synthetic trial file: the writing half of
//! [`crate::mocap`], whose fitting half the scenario resolution uses without any writer.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::mocap::{MocapFit, synthetic_trial_csv, trial_name};
use crate::output::RunDir;
use crate::output::atomic::{create_dir, write_bytes_atomic};

/// Writes [`crate::mocap::synthetic_trial_csv`] to `path` atomically.
pub fn write_synthetic_trial(path: &Path) -> Result<PathBuf> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    write_bytes_atomic(path, synthetic_trial_csv()?.as_bytes())?;
    Ok(path.to_path_buf())
}

/// Writes the outputs of `danaus mocap` as the run directory `dir` ([`add_outputs`]):
/// all files or none, with a manifest, under the target's lock. Returns the files
/// published, the manifest last.
///
/// # Errors
/// As [`crate::output::RunDir::create`] (e.g. `dir` holds files that are not a `mocap`
/// run's) and [`crate::output::RunDir::commit`].
pub fn write_outputs(
    dir: &Path,
    fit: &MocapFit,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut run = RunDir::create(dir, "mocap")?;
    add_outputs(&mut run, fit, figures, warn)?;
    run.commit()
}

/// Adds the outputs of `danaus mocap` to `run`: `frames.csv` (the per-frame table),
/// `kinematics.toml` (the fit, loadable as a scenario's `kinematics = { file = .. }`),
/// `summary.txt` and, if `figures`, the fitted-kinematics and measured-thorax figures;
/// figure failures become warnings.
///
/// # Errors
/// A file that cannot be written into the run.
#[cfg_attr(not(feature = "figures"), allow(unused_variables, unused_mut))]
pub fn add_outputs(
    run: &mut RunDir,
    fit: &MocapFit,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    run.note("trial", &trial_name(&fit.processed.source));
    run.write_bytes(
        "frames.csv",
        danaus_mocap::frames_csv(&fit.processed).as_bytes(),
    )?;
    run.write_bytes(
        "kinematics.toml",
        fit.kinematics.to_toml_string().as_bytes(),
    )?;
    let text = danaus_mocap::summary_table(&fit.processed, Some(&fit.fit));
    run.write_bytes("summary.txt", text.as_bytes())?;
    #[cfg(feature = "figures")]
    if figures {
        // Figure titles name the trial by its file stem, not by the path it was given as.
        let mut titled = fit.clone();
        titled.processed.source = trial_name(&fit.processed.source);
        let fit = &titled;
        let figs = [
            (
                "mocap_kinematics",
                crate::figures::fitted_kinematics_figure(fit),
            ),
            (
                "mocap_thorax",
                crate::figures::measured_thorax_figure(&fit.processed),
            ),
        ];
        crate::output::add_figures(run, &figs, warn)?;
    }
    Ok(())
}
