//! Motion capture: read a VICON trial, run danaus-mocap's section V.B pipeline, and fit
//! the prescribed kinematics the simulations use.

use std::path::{Path, PathBuf};

use danaus_kinematics::FlightKinematics;
use danaus_mocap::kinematics_fit::{FitOrders, KinematicsFit, fit_kinematics};
use danaus_mocap::pipeline::{PipelineOptions, ProcessedTrial, process_trial};
use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::{MarkerSet, read_vicon_csv};
use danaus_morphology::Insect;

use crate::error::Result;
use crate::output::atomic::{create_dir, write_bytes_atomic};

/// A processed trial and the kinematics fitted to it.
#[derive(Debug, Clone)]
pub struct MocapFit {
    /// Per-frame attitudes, angles, velocity, acceleration and measured force.
    pub processed: ProcessedTrial,
    /// The Fourier fits (degrees) with their frequencies and goodness of fit.
    pub fit: KinematicsFit,
    /// The fits as prescribed kinematics (paper section V.B).
    pub kinematics: FlightKinematics,
}

/// Reads the trial at `path`, processes it (measured force with the Monarch's total mass)
/// and fits the kinematics with the paper's Fourier orders.
pub fn fit_trial(path: &Path) -> Result<MocapFit> {
    fit_trial_for(path, &Insect::monarch())
}

/// [`fit_trial`] with the measured force `m x_ddot - m g e3` computed for `insect`.
pub fn fit_trial_for(path: &Path, insect: &Insect) -> Result<MocapFit> {
    let trial = read_vicon_csv(path)?;
    let options = PipelineOptions {
        total_mass: Some(insect.mass_model().total_mass()),
        gravity: insect.gravity,
        ..PipelineOptions::default()
    };
    let processed = process_trial(&trial, &MarkerSet::monarch(), &options)?;
    let fit = fit_kinematics(&processed, &FitOrders::default())?;
    let kinematics = fit.to_flight_kinematics()?;
    Ok(MocapFit {
        processed,
        fit,
        kinematics,
    })
}

/// The synthetic stand-in for trial 196 that the project ships in `data/trials/`: the
/// authors' kinematics through danaus-mocap's marker generator (200 Hz, 99 frames, yaw
/// offset -7.77 deg, 1 m/s forward, 0.3 m/s climb), with 0.2 mm marker noise.
pub fn synthetic_trial_csv() -> Result<String> {
    let spec = SyntheticSpec {
        noise: 2e-4,
        ..SyntheticSpec::monarch()
    };
    let trial = generate_trial(&spec)?;
    Ok(danaus_mocap::write_vicon_csv(&trial))
}

/// Writes [`synthetic_trial_csv`] to `path` atomically.
pub fn write_synthetic_trial(path: &Path) -> Result<PathBuf> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    write_bytes_atomic(path, synthetic_trial_csv()?.as_bytes())?;
    Ok(path.to_path_buf())
}

/// Writes the outputs of `danaus mocap` into `dir`: `frames.csv` (the per-frame table),
/// `kinematics.toml` (the fit, loadable as a scenario's `kinematics = { file = .. }`),
/// `summary.txt` and, if `figures`, the fitted-kinematics and measured-thorax figures.
/// Every file is written atomically; figure failures become warnings.
pub fn write_outputs(
    dir: &Path,
    fit: &MocapFit,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    create_dir(dir)?;
    let mut written = Vec::new();
    let frames = dir.join("frames.csv");
    write_bytes_atomic(&frames, danaus_mocap::frames_csv(&fit.processed).as_bytes())?;
    written.push(frames);
    let toml = dir.join("kinematics.toml");
    write_bytes_atomic(&toml, fit.kinematics.to_toml_string().as_bytes())?;
    written.push(toml);
    let summary = dir.join("summary.txt");
    let text = danaus_mocap::summary_table(&fit.processed, Some(&fit.fit));
    write_bytes_atomic(&summary, text.as_bytes())?;
    written.push(summary);
    if figures {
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
        written.extend(crate::output::write_figures(dir, &figs, warn));
    }
    Ok(written)
}
