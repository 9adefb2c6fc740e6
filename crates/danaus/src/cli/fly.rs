//! `danaus fly` and `danaus fly-merge`: a closed-loop flight (or a Monte Carlo of them,
//! possibly one shard) written as one run directory, and the merge of shards.

use std::path::{Path, PathBuf};

use danaus_analysis::sweep::Shard;
use danaus_dynamics::ModelKind;

use super::trim::{add_trim_files, run_trim};
use super::{TrimArgs, Ui, list_written, progress_bar, resolve};
use crate::control::monte_carlo::{file_stem, monte_carlo_shard};
use crate::control::robustness::merge::{merge_regions, region_stem};
use crate::control::wingbeats::wingbeats_csv;
use crate::control::{FlyControl, FlyRequest, MonteCarloTable, estimation_csv, merge_monte_carlo};
use crate::control::{RegionOfAttraction, region_of_attraction};
use crate::error::{Error, Result};
use crate::output::{RunDir, TrajectoryWriter, add_figures};
use crate::scenario::control::with_flags;
use danaus_control::UpdateMode;

/// The flags `--update`, `--delay`, `--estimate` of `danaus fly`.
pub(super) type ControlFlags = (Option<UpdateMode>, Option<f64>, bool);

/// `danaus fly`: one flight, or with `monte_carlo = Some((runs, shard))` a Monte Carlo,
/// or with `region` too the region of attraction at those scales; the update and the
/// feedback from the scenario's `[control]` and `flags`, the mismatch from the scenario's
/// `[control.robustness]` unless `mismatch_given` (`--mismatch`).
#[allow(clippy::too_many_arguments)]
pub(super) fn fly(
    ui: &Ui,
    scenario: Option<&Path>,
    trim: &TrimArgs,
    request: &FlyRequest,
    mismatch_given: bool,
    monte_carlo: Option<(usize, Option<String>)>,
    region: Option<Vec<f64>>,
    (update, delay, estimate): ControlFlags,
    out: &Path,
    figures: bool,
) -> Result<()> {
    let mut resolved = resolve(&crate::analysis::load_scenario(scenario)?)?;
    ui.warn_resolved(&resolved)?;
    let control = FlyControl::of(&with_flags(
        &resolved.scenario.control,
        update,
        delay,
        estimate,
    )?);
    if monte_carlo.is_some() && !control.is_jump_on_state() {
        return Err(Error::Invalid(
            "fly --monte-carlo flies the jump on the true state: --update blend, --estimate \
             and the scenario's [control] blend or estimate are single flights"
                .into(),
        ));
    }
    let model = trim.model.unwrap_or(ModelKind::PrescribedWings);
    if !matches!(model, ModelKind::PrescribedWings | ModelKind::Full) {
        return Err(Error::Invalid(format!(
            "fly --model {model}: danaus-control flies the closed loop of the models (62) \
             and (57) only (--model thorax or --model full)"
        )));
    }
    resolved.scenario.model = model;
    let trimmed = run_trim(ui, &resolved, trim)?;
    let mut request = request.clone();
    if !mismatch_given {
        request.mismatch = resolved.scenario.control.robustness;
    }
    request.validate()?;
    let request = &request;
    if let (Some(scales), Some((runs, shard))) = (region, &monte_carlo) {
        let shard = match shard {
            Some(s) => Shard::parse(s)?,
            None => Shard::ALL,
        };
        let mine = (0..*runs).filter(|r| shard.contains(*r)).count();
        let bar = progress_bar(ui, "region of attraction");
        bar.set_length((mine * scales.len()) as u64);
        let mut run = RunDir::create_with(out, "fly", ui.force)?;
        let roa =
            region_of_attraction(&resolved, &trimmed, request, *runs, &scales, shard, &|| {
                bar.inc(1)
            });
        bar.finish_and_clear();
        let roa = roa?;
        run.note("scenario", resolved.scenario.display_name());
        add_trim_files(&mut run, &trimmed)?;
        let written = write_region(ui, run, &region_stem(shard), &roa, figures)?;
        list_written(ui, out, &written);
        return Ok(());
    }
    if let Some((runs, shard)) = monte_carlo {
        let shard = match shard {
            Some(s) => Shard::parse(&s)?,
            None => Shard::ALL,
        };
        let mine = (0..runs).filter(|r| shard.contains(*r)).count();
        let bar = progress_bar(ui, "Monte Carlo");
        bar.set_length(mine as u64);
        let mut run = RunDir::create_with(out, "fly", ui.force)?;
        let table = monte_carlo_shard(&resolved, &trimmed, request, runs, shard, &|| bar.inc(1));
        bar.finish_and_clear();
        let table = table?;
        run.note("scenario", resolved.scenario.display_name());
        run.note(
            "aero_profile",
            resolved.scenario.dynamics.aero.profile.name(),
        );
        run.note("shard", &format!("{}/{}", shard.index, shard.count));
        add_trim_files(&mut run, &trimmed)?;
        let written = write_monte_carlo(ui, run, &file_stem(shard), &table, figures)?;
        list_written(ui, out, &written);
        return Ok(());
    }
    let request = FlyRequest {
        samples_per_wingbeat: resolved.scenario.output.samples_per_wingbeat as usize,
        ..request.clone()
    };
    let mut run = RunDir::create_with(out, "fly", ui.force)?;
    run.note("scenario", resolved.scenario.display_name());
    run.note(
        "aero_profile",
        resolved.scenario.dynamics.aero.profile.name(),
    );
    let mut writer = TrajectoryWriter::create(&mut run, &resolved.insect)?;
    let mut write_error = None;
    let bar = progress_bar(ui, "flying");
    let flight = crate::control::fly_trimmed_with(
        &resolved,
        &trimmed,
        &request,
        &control,
        &mut |s| {
            if write_error.is_none()
                && let Err(e) = writer.push(s)
            {
                write_error = Some(e);
            }
        },
        &mut |f| bar.set_position((f * 1000.0) as u64),
    );
    bar.finish_and_clear();
    let flight = flight?;
    if let Some(e) = write_error {
        return Err(e);
    }
    writer.finish()?;
    add_trim_files(&mut run, &trimmed)?;
    run.write_bytes("wingbeats.csv", wingbeats_csv(&flight)?.as_bytes())?;
    if !flight.estimation.is_empty() {
        run.write_bytes(
            "estimation.csv",
            estimation_csv(&flight.estimation)?.as_bytes(),
        )?;
    }
    let json = serde_json::to_string_pretty(&flight.report)
        .map_err(|e| Error::Invalid(format!("closed_loop.json: {e}")))?;
    run.write_bytes("closed_loop.json", (json + "\n").as_bytes())?;
    let mut warnings = Vec::new();
    if figures {
        let title = format!(
            "closed loop ({}) of {} at its (62) trim",
            flight.report.controller.name(),
            resolved.scenario.display_name()
        );
        let fig = crate::figures::flight_figure(&flight, &title);
        add_figures(&mut run, &[("closed_loop", fig)], &mut |w| warnings.push(w))?;
    }
    if flight.report.closed_loop.parameters_saturated {
        warnings.push("fly: the bounds clipped the commanded parameters".into());
    }
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    let r = &flight.report;
    let update = match r.update.mode {
        UpdateMode::Jump => "jump",
        UpdateMode::Blend => "blend",
    };
    let feedback = match &r.estimation {
        None => "true state".to_string(),
        Some(e) => format!(
            "Kalman estimate, delay {} wingbeats",
            e.settings.delay_wingbeats
        ),
    };
    ui.say(&format!(
        "{} wingbeats flown ({}, {update} update, {feedback}): max closed-loop |mu| {:.4}, RMS \
         velocity error over the last 10 {:.3e} m/s, max attitude error {:.3} deg, success {}",
        r.wingbeats_flown,
        r.controller.name(),
        r.closed_loop.max_closed_loop_modulus,
        r.closed_loop.velocity_error_rms_last10_mps,
        r.closed_loop.max_attitude_error_deg,
        r.closed_loop.success
    ));
    list_written(ui, out, &written);
    if !r.closed_loop.success {
        let t = flight.records.last().map_or(0.0, |w| w.t);
        let why = r.diverged.clone().unwrap_or_else(|| {
            format!(
                "RMS errors over the last 10 wingbeats (velocity {:.3e} m/s, attitude {:.3e} \
                 deg, rates {:.3e} rad/s) are not all below {:.1e} m/s, {:.1e} deg, {:.1e} \
                 rad/s or the closed loop is unstable (max |mu| {:.4})",
                r.closed_loop.velocity_error_rms_last10_mps,
                r.closed_loop.attitude_error_rms_last10_deg,
                r.closed_loop.angular_velocity_error_rms_last10_radps,
                r.success_velocity_mps,
                r.success_attitude_deg,
                r.success_rate_radps,
                r.closed_loop.max_closed_loop_modulus
            )
        });
        return Err(Error::Simulation {
            t,
            message: format!(
                "the flight failed: {why}; outputs written to {}",
                out.display()
            ),
        });
    }
    Ok(())
}

/// Writes `<stem>.csv`, `<stem>.json` and the figure `<stem>` of a region of attraction
/// into `run`, commits it and prints the table.
fn write_region(
    ui: &Ui,
    mut run: RunDir,
    stem: &str,
    roa: &RegionOfAttraction,
    figures: bool,
) -> Result<Vec<PathBuf>> {
    run.write_bytes(&format!("{stem}.csv"), roa.to_csv()?.as_bytes())?;
    run.write_bytes(&format!("{stem}.json"), roa.to_json()?.as_bytes())?;
    let mut warnings = Vec::new();
    if figures {
        let fig = crate::figures::robustness::region_figure(roa);
        add_figures(&mut run, &[(stem, fig)], &mut |w| warnings.push(w))?;
    }
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    for r in &roa.rows {
        ui.say(&format!(
            "scale {}: {} of {} runs succeeded, rate {:.3} (95 % Wilson [{:.3}, {:.3}])",
            r.scale, r.successes, r.runs, r.success_rate, r.wilson_lower, r.wilson_upper
        ));
    }
    Ok(written)
}

/// The region-of-attraction JSON of a shard's output directory, if it holds exactly one.
fn region_file(dir: &Path) -> Option<PathBuf> {
    let found: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().is_some_and(|n| {
                let n = n.to_string_lossy();
                n.starts_with("region_of_attraction") && n.ends_with(".json")
            })
        })
        .collect();
    match found.as_slice() {
        [one] => Some(one.clone()),
        _ => None,
    }
}

/// Writes `<stem>.csv`, `<stem>.json` and the figure `<stem>` of a Monte Carlo into `run`
/// and commits it.
fn write_monte_carlo(
    ui: &Ui,
    mut run: RunDir,
    stem: &str,
    table: &MonteCarloTable,
    figures: bool,
) -> Result<Vec<PathBuf>> {
    let csv_name = format!("{stem}.csv");
    run.write_bytes(&csv_name, table.to_csv(&csv_name)?.as_bytes())?;
    run.write_bytes(&format!("{stem}.json"), table.summary_json()?.as_bytes())?;
    let mut warnings = Vec::new();
    if figures {
        let fig = crate::figures::monte_carlo_figure(table);
        add_figures(&mut run, &[(stem, fig)], &mut |w| warnings.push(w))?;
    }
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    let s = table.summary();
    ui.say(&format!(
        "Monte Carlo: {} of {} runs here, success rate {:.3}, worst final velocity error \
         {:.3e} m/s, worst attitude error {:.3} deg",
        s.rows,
        s.settings.runs,
        s.success_rate,
        s.worst_final_velocity_error_mps,
        s.worst_max_attitude_error_deg
    ));
    Ok(written)
}

/// The shard CSV and JSON of a shard's output directory (`monte_carlo-shard-I-of-N.*`,
/// or `monte_carlo.*`); exactly one pair.
fn shard_files(dir: &Path) -> Result<(PathBuf, PathBuf)> {
    let read_err = |source| Error::Read {
        path: dir.to_path_buf(),
        source,
    };
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(read_err)? {
        let name = entry.map_err(read_err)?.file_name();
        let name = name.to_string_lossy();
        if name.starts_with("monte_carlo") && name.ends_with(".csv") {
            found.push(dir.join(name.as_ref()));
        }
    }
    match found.as_slice() {
        [csv] => Ok((csv.clone(), csv.with_extension("json"))),
        _ => Err(Error::Invalid(format!(
            "fly-merge: {} holds {} Monte Carlo CSV files, not one (give the output \
             directories of danaus fly --monte-carlo N --shard I/N)",
            dir.display(),
            found.len()
        ))),
    }
}

/// `danaus fly-merge`.
pub(super) fn fly_merge(ui: &Ui, dirs: &[PathBuf], out: &Path, figures: bool) -> Result<()> {
    let regions: Vec<Option<PathBuf>> = dirs.iter().map(|d| region_file(d)).collect();
    if regions.iter().all(Option::is_some) {
        let mut parts = Vec::new();
        for json in regions.into_iter().flatten() {
            let text = crate::files::read_text(&json, crate::files::MAX_SHARD_BYTES)?;
            let name = json.display().to_string();
            parts.push((name.clone(), RegionOfAttraction::parse(&name, &text)?));
        }
        let merged = merge_regions(&parts)?;
        let mut run = RunDir::create_with(out, "fly-merge", ui.force)?;
        run.note("shards", &dirs.len().to_string());
        let written = write_region(ui, run, &region_stem(Shard::ALL), &merged, figures)?;
        list_written(ui, out, &written);
        return Ok(());
    }
    let mut tables = Vec::new();
    for dir in dirs {
        let (csv, json) = shard_files(dir)?;
        let read = |p: &Path| crate::files::read_text(p, crate::files::MAX_SHARD_BYTES);
        let name = csv.display().to_string();
        let table = MonteCarloTable::parse(&name, &read(&csv)?, &read(&json)?)?;
        tables.push((name, table));
    }
    let merged = merge_monte_carlo(&tables)?;
    let mut run = RunDir::create_with(out, "fly-merge", ui.force)?;
    run.note("shards", &dirs.len().to_string());
    let written = write_monte_carlo(ui, run, &file_stem(Shard::ALL), &merged, figures)?;
    list_written(ui, out, &written);
    Ok(())
}

/// `danaus fly --command FILE`: the trim family of the command file on (62), the legs
/// flown under the scheduled LQR and the outer loop, `command.json` (the tracking error
/// per leg, the family) and `command.csv` (per wingbeat) in the run directory.
pub(super) fn fly_command(
    ui: &Ui,
    scenario: Option<&Path>,
    trim: &TrimArgs,
    command: &Path,
    out: &Path,
    figures: bool,
) -> Result<()> {
    let profile = crate::control::CommandProfile::load(command)?;
    let model = trim.model.unwrap_or(ModelKind::PrescribedWings);
    if model != ModelKind::PrescribedWings {
        return Err(Error::Invalid(format!(
            "fly --command --model {model}: the trim family and its schedule fly the free \
             thorax (62) only (--model thorax)"
        )));
    }
    let mut resolved = resolve(&crate::analysis::load_scenario(scenario)?)?;
    ui.warn_resolved(&resolved)?;
    resolved.scenario.model = model;
    let s = super::spinner(
        ui,
        &format!(
            "trimming a family of {} (62) trims and flying {}",
            profile.forward_speeds.len() * profile.climb_rates.len(),
            command.display()
        ),
    );
    let flight = crate::control::fly_command(&resolved, &trim.request(), &profile);
    s.finish_and_clear();
    let flight = flight?;
    let mut run = RunDir::create_with(out, "fly", ui.force)?;
    run.note("scenario", resolved.scenario.display_name());
    run.note("command", &command.display().to_string());
    crate::control::add_command_files(&mut run, &flight)?;
    let mut warnings = Vec::new();
    if figures {
        let title = format!(
            "{} flown by {} (62) under the scheduled LQR",
            command.display(),
            resolved.scenario.display_name()
        );
        let fig = crate::control::command_figure::command_figure(&flight.tracked, &title);
        add_figures(&mut run, &[("command", fig)], &mut |w| warnings.push(w))?;
    }
    let written = run.commit()?;
    let r = &flight.report;
    warnings.extend(crate::control::command_warnings(r));
    ui.warn_all(&warnings)?;
    ui.say(&format!(
        "family of {} trims in {:.1} s; {} wingbeats flown in {:.1} s",
        r.family.len(),
        r.family_wall_time_s,
        r.wingbeats_flown,
        r.flight_wall_time_s
    ));
    for l in &r.legs {
        ui.say(&format!(
            "leg {}: {} wingbeats, velocity error RMS {:.3e} max {:.3e} final {:.3e} m/s, \
             position error at the end {:.3e} m{}",
            l.leg,
            l.wingbeats,
            l.rms_velocity_error,
            l.max_velocity_error,
            l.final_velocity_error,
            l.final_position_error,
            match l.reached {
                Some(true) => ", reached",
                Some(false) => ", not reached",
                None => "",
            }
        ));
    }
    list_written(ui, out, &written);
    match &r.diverged {
        Some(why) => Err(Error::Invalid(format!(
            "fly --command {}: the flight diverged: {why}",
            command.display()
        ))),
        None => Ok(()),
    }
}
