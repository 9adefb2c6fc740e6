//! The `danaus` command line, as a library module so that it can be tested and extended:
//! simulate scenarios, process motion capture, inspect the morphology, analyse periodic
//! orbits (Floquet), run the abdomen study and parameter sweeps. Errors print as one
//! line `error: <cause>` on stderr with exit code 1, clap's usage errors included
//! ([`parse_args`]); warnings as `warning: <text>`, errors under `--strict` ([`Ui::warn`]).
//!
//! - `args`: [`Cli`] and [`Command`], the arguments and their value parsers.
//! - `entry`: [`parse_args`], [`run_args`] (failing with a [`CliFailure`]: the one line and
//!   the exit code), [`main_entry`]: the one error contract.
//! - `abdomen`: `danaus abdomen-study`, open and closed loop.
//! - `floquet`, `sweep`: `danaus floquet` and `danaus sweep` (and its shards).
//! - `trim`, `fly`, `loads`: `danaus trim`, `danaus fly` / `fly-merge`, `danaus loads`.
//! - [`stdio`]: stdout and stderr that never panic (a closed pipe, a full device).
//!
//! Every command writes its outputs as a run directory ([`crate::output::RunDir`]) or,
//! `sweep-merge` and `synthetic-trial`, as one file ([`crate::output::publish_file`]):
//! an existing target that is not exactly the previous run of the same command is refused
//! unless the global `--force` (`docs/outputs.md`).
//!
//! To add a command: a variant in [`Command`] and an arm in [`run`].

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::{Error, Result, Scenario};

mod abdomen;
mod args;
mod entry;
mod floquet;
mod fly;
mod identify;
mod loads;
pub mod stdio;
mod sweep;
mod trim;

use abdomen::abdomen_study;
use floquet::floquet;
use sweep::sweep;

pub use args::{
    Cli, Command, DEFAULT_JOINT_FREQUENCY_HZ, FloquetArgs, FlyArgs, FreeList, MocapArgs, TrimArgs,
};
pub use entry::{CliFailure, Parsed, main_entry, one_line, parse_args, run_args};

/// What every command needs to know about the terminal.
pub struct Ui {
    /// `--quiet`: print nothing but errors.
    pub quiet: bool,
    /// Show progress bars (not quiet and stderr is a terminal).
    pub progress: bool,
    /// `--strict`: warnings are errors.
    pub strict: bool,
    /// `--force`: write into an output target that holds other content (keeping every
    /// file no Danaus manifest there lists), or replace an existing output file.
    pub force: bool,
}

impl Ui {
    /// Prints `text` on stdout unless quiet. A failed write (a closed pipe, a full
    /// device) is not a panic: it is remembered, later lines are dropped, and the command
    /// ends with it ([`stdio`]).
    pub fn say(&self, text: &str) {
        if !self.quiet {
            stdio::out_or_remember(text);
        }
    }

    /// A warning: `warning: <text>` on stderr (even when quiet: only stdout and progress
    /// are silenced), or, under `--strict`, [`Error::Strict`].
    ///
    /// # Errors
    /// [`Error::Strict`] under `--strict`.
    pub fn warn(&self, text: &str) -> Result<()> {
        let line = text.split_whitespace().collect::<Vec<_>>().join(" ");
        if self.strict {
            return Err(Error::Strict(line));
        }
        stdio::err(&format!("warning: {line}"));
        Ok(())
    }

    /// The terminal for a command run with `--json` (`json` true): stdout carries only
    /// the JSON document, so every other line ([`Self::say`]) is silenced; warnings and
    /// progress stay on stderr.
    pub fn for_json(&self, json: bool) -> Ui {
        Ui {
            quiet: self.quiet || json,
            progress: self.progress,
            strict: self.strict,
            force: self.force,
        }
    }

    /// [`Self::warn`] for each of `warnings`, stopping at the first error.
    ///
    /// # Errors
    /// [`Error::Strict`] under `--strict` if there is any warning.
    pub fn warn_all<S: AsRef<str>>(&self, warnings: impl IntoIterator<Item = S>) -> Result<()> {
        warnings.into_iter().try_for_each(|w| self.warn(w.as_ref()))
    }

    /// The warnings of a resolved scenario, before anything runs: those of its measured
    /// trial and fit (if its kinematics come from one) and those of
    /// [`crate::validity::validity_warnings`].
    ///
    /// # Errors
    /// [`Error::Strict`] under `--strict` if there is any warning.
    pub fn warn_resolved(&self, resolved: &crate::Resolved) -> Result<()> {
        if let Some(fit) = &resolved.measured {
            self.warn_all(fit.warnings())?;
        }
        self.warn_all(crate::validity::validity_warnings(resolved))
    }
}

/// Runs a parsed command line. A write to stdout or stderr that failed on the way (and
/// could not fail the command where it happened) fails the command at the end.
///
/// # Errors
/// The command's error, else the first failed write to stdout or stderr.
pub fn run(cli: Cli) -> Result<()> {
    let result = dispatch(cli);
    match (result, stdio::take_failure()) {
        (Err(e), _) | (Ok(()), Some(e)) => Err(e),
        (Ok(()), None) => Ok(()),
    }
}

fn dispatch(cli: Cli) -> Result<()> {
    let ui = Ui {
        quiet: cli.quiet,
        progress: !cli.quiet && std::io::stderr().is_terminal(),
        strict: cli.strict,
        force: cli.force,
    };
    match cli.command {
        Command::Simulate {
            scenario,
            out,
            no_figures,
            json,
        } => simulate(
            &ui.for_json(json),
            scenario.as_deref(),
            &out,
            !no_figures,
            json,
        ),
        Command::Mocap {
            trial,
            out,
            no_figures,
            fit,
            json,
        } => {
            let options = fit.options(ui.strict)?;
            mocap(
                &ui.for_json(json),
                &trial,
                &options,
                &out,
                !no_figures,
                json,
            )
        }
        Command::SyntheticTrial { out } => {
            let csv = crate::mocap::synthetic_trial_csv()?;
            crate::output::publish_file(&out, csv.as_bytes(), ui.force)?;
            ui.say(&format!("synthetic trial written to {}", out.display()));
            Ok(())
        }
        Command::Morphology { file } => {
            let insect = match file {
                Some(p) => crate::morphology::Insect::load(&p)
                    .map_err(|e| Error::morphology_file(&p, e))?,
                None => crate::morphology::Insect::monarch(),
            };
            ui.say(&crate::report::morphology_table(&insect));
            Ok(())
        }
        Command::Floquet {
            scenario,
            request,
            out,
            no_figures,
            json,
        } => floquet(
            &ui.for_json(json),
            scenario.as_deref(),
            &request.request(),
            &out,
            !no_figures,
            json,
        ),
        Command::AbdomenStudy {
            scenario,
            out,
            wingbeats,
            model,
            open_loop,
            no_figures,
            json,
        } => abdomen_study(
            &ui.for_json(json),
            scenario.as_deref(),
            model,
            open_loop,
            wingbeats,
            &out,
            !no_figures,
            json,
        ),
        Command::Sweep {
            spec,
            shard,
            scenario,
            out,
            no_figures,
        } => sweep(
            &ui,
            &spec,
            shard.as_deref(),
            scenario.as_deref(),
            &out,
            !no_figures,
        ),
        Command::Loads {
            scenario,
            json,
            wingbeats,
            nondimensional,
            profile,
            out,
            no_figures,
        } => loads::run_loads(
            &ui,
            scenario.as_deref(),
            profile.as_deref(),
            (wingbeats, nondimensional),
            json,
            &out,
            !no_figures,
        ),
        Command::Trim {
            scenario,
            trim: t,
            out,
        } => trim::trim(&ui, scenario.as_deref(), &t, &out),
        Command::Identify(args) => identify::identify(&ui, &args),
        Command::Fly(f) if f.command.is_some() => fly::fly_command(
            &ui,
            f.scenario.as_deref(),
            &f.trim,
            f.command.as_deref().expect("matched"),
            &f.out,
            !f.no_figures,
        ),
        Command::Fly(f) => fly::fly(
            &ui,
            f.scenario.as_deref(),
            &f.trim,
            &crate::control::FlyRequest {
                controller: f.controller,
                wingbeats: f.wingbeats,
                perturbation: f.perturb,
                gust: f.gust,
                sensing: f.wind_sensing,
                success_velocity_mps: f.success_velocity,
                success_attitude_deg: f.success_attitude,
                success_rate_radps: f.success_rate,
                mismatch: f.mismatch.unwrap_or_default(),
                ..crate::control::FlyRequest::default()
            },
            f.mismatch.is_some(),
            f.monte_carlo.map(|n| (n, f.shard.clone())),
            f.region_of_attraction.clone().map(|s| s.0),
            (f.update, f.delay, f.estimate),
            &f.out,
            !f.no_figures,
        ),
        Command::FlyMerge {
            shards,
            out,
            no_figures,
        } => fly::fly_merge(&ui, &shards, &out, !no_figures),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "danaus", &mut script);
            stdio::out_raw(&String::from_utf8_lossy(&script))
        }
        Command::SweepMerge { shards, out } => {
            let merged = crate::analysis::merge_shard_files(&shards)?;
            crate::output::publish_file(&out, merged.as_bytes(), ui.force)?;
            ui.say(&format!(
                "{} shards merged into {}",
                shards.len(),
                out.display()
            ));
            Ok(())
        }
    }
}

/// [`Scenario::resolve`] (whose morphology errors name the scenario's morphology file,
/// [`Error::morphology_file`]).
///
/// # Errors
/// Those of [`Scenario::resolve`].
pub fn resolve(scenario: &Scenario) -> Result<crate::Resolved> {
    scenario.resolve()
}

/// Prints `value` as pretty JSON on stdout (`--json`), with `outputs`, the files written,
/// added to an object.
///
/// # Errors
/// [`Error::Invalid`] when the value has no JSON form.
fn print_json(value: impl serde::Serialize, outputs: &[PathBuf]) -> Result<()> {
    let mut value =
        serde_json::to_value(value).map_err(|e| Error::Invalid(format!("summary to JSON: {e}")))?;
    if let Some(obj) = value.as_object_mut() {
        let files: Vec<String> = outputs.iter().map(|p| p.display().to_string()).collect();
        obj.insert("outputs".into(), serde_json::json!(files));
    }
    let text = serde_json::to_string_pretty(&value)
        .map_err(|e| Error::Invalid(format!("summary to JSON: {e}")))?;
    stdio::out(&text)
}

fn list_written(ui: &Ui, out: &Path, written: &[PathBuf]) {
    ui.say(&format!("outputs in {}:", out.display()));
    for p in written {
        ui.say(&format!("  {}", p.display()));
    }
}

/// A progress bar over [0, 1] on stderr, or a no-op when progress is off.
pub fn progress_bar(ui: &Ui, message: &str) -> indicatif::ProgressBar {
    if !ui.progress {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>12} [{bar:40}] {percent:>3}% {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(message.to_string());
    bar
}

/// At most this many evenly spaced samples of a `simulate` run are kept in memory, for the
/// figures and the printed summary; `trajectory.csv` and `trajectory.mcap` receive every
/// sample as the integrator reaches it, so a long run is limited by disk, not by memory.
pub const KEPT_SAMPLES: usize = 20_000;

fn simulate(ui: &Ui, scenario: Option<&Path>, out: &Path, figures: bool, json: bool) -> Result<()> {
    let scenario = match scenario {
        Some(p) => Scenario::load(p)?,
        None => Scenario::monarch_default(),
    };
    let resolved = resolve(&scenario)?;
    ui.warn_resolved(&resolved)?;
    let total = resolved.output_times().len();
    let every = total.div_ceil(KEPT_SAMPLES).max(1);
    let mut run = crate::output::RunDir::create_with(out, "simulate", ui.force)?;
    let mut writer = crate::output::TrajectoryWriter::create(&mut run, &resolved.insect)?;
    let mut kept = Vec::with_capacity(total.min(KEPT_SAMPLES + 1));
    let mut write_error = None;
    let mut index = 0usize;
    let bar = progress_bar(ui, "simulating");
    let stats = crate::simulate::simulate_streaming(
        &resolved,
        &mut |f| bar.set_position((f * 1000.0) as u64),
        &mut |s| {
            if write_error.is_none()
                && let Err(e) = writer.push(s)
            {
                write_error = Some(e);
            }
            if index.is_multiple_of(every) || index + 1 == total {
                kept.push(*s);
            }
            index += 1;
        },
    );
    bar.finish_and_clear();
    let stats = stats?;
    if let Some(e) = write_error {
        return Err(e);
    }
    writer.finish()?;
    let trajectory = crate::trajectory::Trajectory {
        name: scenario.display_name().to_string(),
        model: scenario.model,
        frequency: resolved.frequency(),
        samples: kept,
        stats: stats.stats,
        wall_time: stats.wall_time,
    };
    run.note("samples", &total.to_string());
    if every > 1 {
        run.note("figure_samples_every", &every.to_string());
    }
    let spinner = spinner(ui, "writing figures");
    let mut warnings = Vec::new();
    let written = crate::output::finish_run(run, &resolved, &trajectory, figures, &mut |w| {
        warnings.push(w)
    });
    spinner.finish_and_clear();
    let written = written?;
    ui.warn_all(&warnings)?;
    let summary = crate::report::RunSummary::new(&scenario, &trajectory);
    if json {
        return print_json(&summary, &written);
    }
    ui.say(&summary.render());
    list_written(ui, out, &written);
    Ok(())
}

/// A spinner on stderr with `message`, or a no-op when progress is off.
pub fn spinner(ui: &Ui, message: &str) -> indicatif::ProgressBar {
    if !ui.progress {
        return indicatif::ProgressBar::hidden();
    }
    let s = indicatif::ProgressBar::new_spinner();
    s.set_message(message.to_string());
    s.enable_steady_tick(std::time::Duration::from_millis(100));
    s
}

fn mocap(
    ui: &Ui,
    trial: &Path,
    options: &crate::mocap::MocapOptions,
    out: &Path,
    figures: bool,
    json: bool,
) -> Result<()> {
    // The target is checked and locked before the trial is read: a refused or busy
    // output directory fails at once.
    let mut run = crate::output::RunDir::create_with(out, "mocap", ui.force)?;
    let spinner = spinner(ui, &format!("processing {}", trial.display()));
    let fit = crate::mocap::fit_trial_with(trial, &crate::morphology::Insect::monarch(), options);
    spinner.finish_and_clear();
    let fit = fit?;
    ui.warn_all(fit.warnings())?;
    let mut warnings = Vec::new();
    crate::output::mocap_run::add_outputs(&mut run, &fit, figures, &mut |w| warnings.push(w))?;
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    if json {
        return print_json(crate::mocap::MocapSummary::new(trial, &fit), &written);
    }
    ui.say(&crate::mocap_pipeline::summary_table(
        &fit.processed,
        Some(&fit.fit),
    ));
    list_written(ui, out, &written);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ModelKind;
    use clap::Parser;

    /// `floquet --model full` parses with its feedback options, the scenario's model keys
    /// are aliases, and the feedback frequency defaults to 120 Hz only for the full model
    /// (checked through the error a non-full model with a frequency gives).
    #[test]
    fn floquet_model_full_and_aliases_parse() {
        let parse = |args: &[&str]| Cli::try_parse_from(args).map(|c| c.command);
        let full = parse(&[
            "danaus",
            "floquet",
            "--model",
            "full",
            "--joint-frequency",
            "90",
        ]);
        match full {
            Ok(Command::Floquet { request, .. }) => {
                assert_eq!(request.model, ModelKind::Full);
                assert_eq!(request.joint_frequency, Some(90.0));
                assert_eq!(request.joint_damping, None);
            }
            other => panic!("{other:?}"),
        }
        for (alias, model) in [
            ("prescribed-thorax", ModelKind::PrescribedThorax),
            ("position", ModelKind::PrescribedThorax),
            ("63", ModelKind::PrescribedThorax),
            ("prescribed-wings", ModelKind::PrescribedWings),
            ("thorax", ModelKind::PrescribedWings),
            ("62", ModelKind::PrescribedWings),
            ("57", ModelKind::Full),
        ] {
            match parse(&["danaus", "floquet", "--model", alias]) {
                Ok(Command::Floquet { request, .. }) => assert_eq!(request.model, model),
                other => panic!("{alias}: {other:?}"),
            }
        }
        assert!(parse(&["danaus", "floquet", "--model", "rigid"]).is_err());
        let e = run_args([
            "danaus",
            "-q",
            "floquet",
            "--model",
            "position",
            "--joint-frequency",
            "50",
            "--no-figures",
        ])
        .unwrap_err();
        assert!(e.contains("--model full"), "{e}");
        assert_eq!(DEFAULT_JOINT_FREQUENCY_HZ, 120.0);
    }
}
