//! Output files: atomic writes, the trajectory CSV, MCAP for Foxglove, figures.

pub mod atomic;
pub mod csv;
pub mod mcap;

pub use atomic::{write_atomic, write_bytes_atomic};
pub use csv::write_trajectory_csv;

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::resolve::Resolved;
use crate::simulate::Trajectory;

/// Writes every output of a run into `dir`: `trajectory.csv`, `trajectory.mcap`,
/// `scenario.toml` (the scenario as run) and, if `figures`, the figures (against the
/// measured trial when the scenario's kinematics were fitted to one). Each file is
/// written atomically. Figure failures (e.g. no usable font) are reported through `warn`
/// and do not fail the run. Returns the files written.
pub fn write_run(
    dir: &Path,
    resolved: &Resolved,
    trajectory: &Trajectory,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    atomic::create_dir(dir)?;
    let mut written = Vec::new();
    let csv = dir.join("trajectory.csv");
    write_trajectory_csv(&csv, trajectory)?;
    written.push(csv);
    let scenario = &resolved.scenario;
    let mcap_path = dir.join("trajectory.mcap");
    mcap::write_mcap(&mcap_path, trajectory, &resolved.insect)?;
    written.push(mcap_path);
    let toml = dir.join("scenario.toml");
    write_bytes_atomic(&toml, scenario.to_toml_string()?.as_bytes())?;
    written.push(toml);
    if figures {
        // A scenario whose kinematics come from a trial is drawn against that trial.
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
        written.extend(write_figures(dir, &figs, warn));
    }
    Ok(written)
}

/// Writes figures, turning each failure into a warning (a missing font must not fail a
/// run whose numbers are fine). Returns the files written.
pub fn write_figures(
    dir: &Path,
    figures: &[(&str, crate::figures::Figure)],
    warn: &mut dyn FnMut(String),
) -> Vec<PathBuf> {
    let mut written = Vec::new();
    for (stem, fig) in figures {
        match crate::figures::write_figure(dir, stem, fig) {
            Ok(paths) => written.extend(paths),
            Err(e) => warn(format!("figure {stem} not written: {e}")),
        }
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_that_cannot_be_written_is_a_warning_not_a_failure() {
        let mut s = crate::Scenario::monarch_default();
        s.duration = crate::Duration::Wingbeats(0.2);
        let t = crate::simulate(&s).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no").join("such").join("dir");
        let mut warnings = Vec::new();
        let figs = [("thorax", crate::figures::thorax_figure(&t, None))];
        let written = write_figures(&missing, &figs, &mut |w| warnings.push(w));
        assert!(written.is_empty());
        assert_eq!(warnings.len(), 1);
        assert!(warnings[0].contains("thorax"), "{}", warnings[0]);
        assert!(!warnings[0].contains('\n'));
    }
}
