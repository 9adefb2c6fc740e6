//! `danaus sweep`: a parameter sweep (or one shard `I/N` of it) with a progress bar, written
//! as `sweep.csv` (or the shard's file) and figures into the run directory.

use std::path::Path;

use super::{Ui, list_written, resolve};
use crate::{Result, Scenario};

pub(super) fn sweep(
    ui: &Ui,
    spec_path: &Path,
    shard: Option<&str>,
    scenario: Option<&Path>,
    out: &Path,
    figures: bool,
) -> Result<()> {
    use danaus_analysis::sweep::{Shard, SweepSpec, run_sweep};
    let spec = SweepSpec::load(spec_path)?;
    let shard = match shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    let scenario = match scenario {
        Some(p) => Some(resolve(&Scenario::load(p)?)?),
        None => None,
    };
    if let Some(resolved) = &scenario {
        ui.warn_resolved(resolved)?;
    }
    let evaluator = crate::analysis::sweep_evaluator(&spec, scenario.as_ref())?;
    // The target is checked and locked before the points run.
    let mut run = crate::output::RunDir::create_with(out, "sweep", ui.force)?;
    run.note("spec", &spec_path.display().to_string());
    // The whole sweep and each of its shards are slices of one run directory: shards run
    // one after the other into one --out keep each other's files.
    run.slice(&format!("{}/{}", shard.index, shard.count));
    let bar = if ui.progress {
        let total = (0..spec.total_points())
            .filter(|k| shard.contains(*k))
            .count();
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg:>12} [{bar:40}] {pos}/{len} points {elapsed}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b.set_message("sweeping");
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let result = run_sweep(&spec, shard, &evaluator, &|done, _total| {
        bar.set_position(done as u64)
    });
    bar.finish_and_clear();
    let result = result?;
    let mut warnings = Vec::new();
    crate::analysis::add_sweep(&mut run, &spec, shard, &result, figures, &mut |w| {
        warnings.push(w)
    })?;
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    ui.say(&format!(
        "sweep {}: {} of {} points (shard {}/{})",
        spec_path.display(),
        result.rows.len(),
        result.total_points,
        shard.index,
        shard.count
    ));
    list_written(ui, out, &written);
    Ok(())
}
