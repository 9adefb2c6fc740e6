//! Output files: the only module of the facade that writes files.
//!
//! - [`run_dir`]: [`RunDir`], a run's files published all together with a
//!   `manifest.json`, or not at all.
//! - [`csv`]: the CSV convention (units in every column name) and `trajectory.csv`.
//! - [`mcap`]: `trajectory.mcap` for Foxglove, streamed sample by sample (feature `mcap`).
//! - [`atomic`]: one file written atomically (for single-file outputs).
//! - [`mocap_run`]: the run directory of `danaus mocap` and the synthetic trial file.
//! - [`target`]: what a run may replace, the lock of a target, stale temporaries, and
//!   [`publish_file`] (a single output file under the same rules).
//! - [`TrajectoryWriter`]: `trajectory.csv` and `trajectory.mcap` (feature `mcap`)
//!   together, one [`Sample`] at a time, in constant memory.
//! - [`write_run`], [`finish_run`]: the outputs of a `simulate` run; `add_figures`,
//!   `write_figures` and the other figure writers (feature `figures`).
//!
//! `docs/outputs.md` describes the files, the CSV convention and the cost per sample.

pub mod atomic;
pub mod csv;
mod manifest;
#[cfg(feature = "mcap")]
pub mod mcap;
pub mod mocap_run;
pub mod run_dir;
pub mod target;

pub use atomic::{write_atomic, write_bytes_atomic};
pub use csv::write_trajectory_csv;
pub use run_dir::{MANIFEST, Manifest, ManifestFile, RunDir, RunFile};
pub use target::publish_file;

use std::path::{Path, PathBuf};

use danaus_morphology::Insect;

use crate::error::Result;
#[cfg(feature = "figures")]
use crate::figures::{Figure, HeatMap};
use crate::resolve::Resolved;
use crate::trajectory::{Sample, Trajectory};

/// `trajectory.csv` and `trajectory.mcap` of a [`RunDir`], written as the samples come
/// (e.g. from the integrator's per-sample callback): memory does not grow with the run.
/// Without the feature `mcap` only `trajectory.csv` is written.
///
/// ```
/// # use danaus::{Duration, Scenario, simulate};
/// use danaus::output::{RunDir, TrajectoryWriter};
/// let mut scenario = Scenario::monarch_default();
/// scenario.duration = Duration::Wingbeats(0.2);
/// let trajectory = simulate(&scenario)?;
/// let parent = tempfile::tempdir().unwrap();
/// let mut run = RunDir::create(&parent.path().join("run"), "simulate")?;
/// let mut writer = TrajectoryWriter::create(&mut run, &scenario.resolve()?.insect)?;
/// for s in &trajectory.samples {
///     writer.push(s)?;
/// }
/// writer.finish()?;
/// let files = run.commit()?;
/// // trajectory.csv, trajectory.mcap (feature `mcap`), manifest.json
/// assert_eq!(files.len(), if cfg!(feature = "mcap") { 3 } else { 2 });
/// # Ok::<(), danaus::Error>(())
/// ```
#[derive(Debug)]
pub struct TrajectoryWriter {
    csv: csv::TrajectoryCsv<RunFile>,
    #[cfg(feature = "mcap")]
    mcap: mcap::McapStream<RunFile>,
}

impl TrajectoryWriter {
    /// File name of the trajectory table.
    pub const CSV: &'static str = "trajectory.csv";
    /// File name of the MCAP recording (written with the feature `mcap`).
    pub const MCAP: &'static str = "trajectory.mcap";

    /// Creates `trajectory.csv` and (feature `mcap`) `trajectory.mcap` in `run` for
    /// `insect`.
    ///
    /// # Errors
    /// [`crate::Error::Write`] / [`crate::Error::Mcap`] when a file cannot be created or
    /// its header written.
    pub fn create(run: &mut RunDir, insect: &Insect) -> Result<Self> {
        let csv_file = run.create_file(Self::CSV)?;
        let csv_path = csv_file.final_path().to_path_buf();
        #[cfg(feature = "mcap")]
        let mcap = {
            let mcap_file = run.create_file(Self::MCAP)?;
            let mcap_path = mcap_file.final_path().to_path_buf();
            mcap::McapStream::new(mcap_file, insect, &mcap_path)?
        };
        #[cfg(not(feature = "mcap"))]
        let _ = insect;
        Ok(Self {
            csv: csv::TrajectoryCsv::new(csv_file, &csv_path)?,
            #[cfg(feature = "mcap")]
            mcap,
        })
    }

    /// Writes the next sample to both files.
    ///
    /// # Errors
    /// As [`csv::TrajectoryCsv::push`] and [`mcap::McapStream::push`].
    pub fn push(&mut self, s: &Sample) -> Result<()> {
        self.csv.push(s)?;
        #[cfg(feature = "mcap")]
        self.mcap.push(s)?;
        Ok(())
    }

    /// Finishes both files (the MCAP summary, flush, sync).
    ///
    /// # Errors
    /// As [`csv::TrajectoryCsv::finish`] and [`mcap::McapStream::finish`].
    pub fn finish(self) -> Result<()> {
        self.csv.finish()?.finish()?;
        #[cfg(feature = "mcap")]
        self.mcap.finish()?.finish()?;
        Ok(())
    }
}

/// Writes every output of a `simulate` run and publishes them together at `dir`:
/// `trajectory.csv`, `trajectory.mcap`, `scenario.toml` (the scenario as run), the
/// figures if `figures` (against the measured trial when the scenario's kinematics were
/// fitted to one) and `manifest.json`. Figure failures (e.g. no usable font, or a build
/// without the feature `figures`) are reported through `warn` and do not fail the run.
/// Returns the files published.
///
/// # Errors
/// Any error of [`RunDir`] or [`TrajectoryWriter`]; nothing is published then.
pub fn write_run(
    dir: &Path,
    resolved: &Resolved,
    trajectory: &Trajectory,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut run = RunDir::create(dir, "simulate")?;
    let mut writer = TrajectoryWriter::create(&mut run, &resolved.insect)?;
    for s in &trajectory.samples {
        writer.push(s)?;
    }
    writer.finish()?;
    run.note("samples", &trajectory.samples.len().to_string());
    finish_run(run, resolved, trajectory, figures, warn)
}

/// The rest of a `simulate` run once its samples went through a [`TrajectoryWriter`]:
/// `scenario.toml`, the figures if `figures`, the manifest, and the commit.
///
/// # Errors
/// Any error of [`RunDir`]; nothing is published then.
pub fn finish_run(
    mut run: RunDir,
    resolved: &Resolved,
    trajectory: &Trajectory,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    run.note("scenario", &trajectory.name);
    run.note(
        "aero_profile",
        resolved.scenario.dynamics.aero.profile.name(),
    );
    run.write_bytes(
        "scenario.toml",
        resolved.scenario.to_toml_string()?.as_bytes(),
    )?;
    #[cfg(not(feature = "figures"))]
    if figures {
        warn("figures not drawn: danaus was built without the feature `figures`".to_string());
    }
    #[cfg(feature = "figures")]
    if figures {
        // A scenario whose kinematics come from a trial is drawn against that trial
        // (fitted once, when the scenario was resolved).
        let measured = resolved.measured.as_ref().map(|f| &f.processed);
        let figs = [
            (
                "wing_kinematics",
                crate::figures::wing_kinematics_figure(trajectory, measured),
            ),
            (
                "thorax",
                crate::figures::thorax_figure(trajectory, measured),
            ),
            ("loads", crate::figures::loads_figure(trajectory)),
        ];
        add_figures(&mut run, &figs, warn)?;
    }
    run.commit()
}

#[cfg(feature = "figures")]
/// Renders each figure as `<stem>.png` and `<stem>.svg` into `run`. A figure that cannot
/// be drawn (a missing font must not fail a run whose numbers are fine) is a warning.
///
/// # Errors
/// [`crate::Error::Write`] when a drawn figure cannot be written into the run.
pub fn add_figures(
    run: &mut RunDir,
    figures: &[(&str, Figure)],
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    // Drawing is the cost (plotters rasterises and lays out text); every PNG and SVG is
    // drawn on its own rayon task, then the files are written in order.
    use rayon::prelude::*;
    /// The PNG and SVG names of a figure and its drawn bytes and text.
    type Drawn = (String, String, Result<(Vec<u8>, String)>);
    let drawn: Vec<Drawn> = figures
        .par_iter()
        .map(|(stem, fig)| {
            let png = format!("{stem}.png");
            let svg = format!("{stem}.svg");
            let (p, s) = rayon::join(
                || crate::figures::render_png(fig, Path::new(&png)),
                || crate::figures::render_svg(fig, Path::new(&svg)),
            );
            (png, svg, p.and_then(|p| s.map(|s| (p, s))))
        })
        .collect();
    for ((stem, _), (png, svg, drawn)) in figures.iter().zip(drawn) {
        match drawn {
            Ok((p, s)) => {
                run.write_bytes(&png, &p)?;
                run.write_bytes(&svg, s.as_bytes())?;
            }
            Err(e) => warn(format!("figure {stem} not drawn: {e}")),
        }
    }
    Ok(())
}

#[cfg(feature = "figures")]
/// Renders a heat map as `<stem>.png` and `<stem>.svg` into `run`; a heat map that
/// cannot be drawn is a warning.
///
/// # Errors
/// [`crate::Error::Write`] when a drawn heat map cannot be written into the run.
pub fn add_heat_map(
    run: &mut RunDir,
    stem: &str,
    map: &HeatMap,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    let png = format!("{stem}.png");
    let svg = format!("{stem}.svg");
    let drawn = crate::figures::render_heat_map_png(map, Path::new(&png))
        .and_then(|p| crate::figures::render_heat_map_svg(map, Path::new(&svg)).map(|s| (p, s)));
    match drawn {
        Ok((p, s)) => {
            run.write_bytes(&png, &p)?;
            run.write_bytes(&svg, s.as_bytes())
        }
        Err(e) => {
            warn(format!("heat map {stem} not drawn: {e}"));
            Ok(())
        }
    }
}

#[cfg(feature = "figures")]
/// Writes figures into an existing directory, each file atomically, turning each failure
/// into a warning. Returns the files written. (For commands not yet on [`RunDir`]; a run
/// uses [`add_figures`].)
pub fn write_figures(
    dir: &Path,
    figures: &[(&str, Figure)],
    warn: &mut dyn FnMut(String),
) -> Vec<PathBuf> {
    let mut written = Vec::new();
    for (stem, fig) in figures {
        match write_figure(dir, stem, fig) {
            Ok(paths) => written.extend(paths),
            Err(e) => warn(format!("figure {stem} not written: {e}")),
        }
    }
    written
}

#[cfg(feature = "figures")]
/// Writes `fig` as `<stem>.png` and `<stem>.svg` in `dir`, each atomically. Returns the
/// two paths.
///
/// # Errors
/// [`crate::Error::Figure`] when drawing fails, [`crate::Error::Write`] when a file cannot
/// be written.
pub fn write_figure(dir: &Path, stem: &str, fig: &Figure) -> Result<Vec<PathBuf>> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let png_bytes = crate::figures::render_png(fig, &png)?;
    let svg_text = crate::figures::render_svg(fig, &svg)?;
    write_bytes_atomic(&png, &png_bytes)?;
    write_bytes_atomic(&svg, svg_text.as_bytes())?;
    Ok(vec![png, svg])
}

#[cfg(feature = "figures")]
/// Writes a heat map as `<stem>.png` and `<stem>.svg` in `dir`, each atomically.
///
/// # Errors
/// As [`crate::figures::render_heat_map_png`], and [`crate::Error::Write`] when a file
/// cannot be written.
pub fn write_heat_map(dir: &Path, stem: &str, map: &HeatMap) -> Result<Vec<PathBuf>> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    let png_bytes = crate::figures::render_heat_map_png(map, &png)?;
    let svg_text = crate::figures::render_heat_map_svg(map, &svg)?;
    write_bytes_atomic(&png, &png_bytes)?;
    write_bytes_atomic(&svg, svg_text.as_bytes())?;
    Ok(vec![png, svg])
}

#[cfg(test)]
mod tests;
