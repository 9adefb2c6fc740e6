//! The `danaus` command line, as a library module so that it can be tested and extended:
//! simulate scenarios, process motion capture, inspect the morphology, analyse periodic
//! orbits (Floquet), run the abdomen study and parameter sweeps. Errors print as one
//! line `error: <cause>` on stderr with exit code 1.
//!
//! To add a command: a variant in [`Command`] and an arm in [`run`].

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::{Error, ModelKind, Result, Scenario};
use clap::{Parser, Subcommand};

/// Parses `--model`: the kebab-case names of [`ModelKind`] and their aliases
/// (`position`, `thorax`, `63`, `62`, `57`).
fn parse_model(s: &str) -> std::result::Result<ModelKind, danaus_dynamics::kind::UnknownModelKind> {
    s.parse()
}

/// Flight dynamics of flapping-wing flyers (the Monarch butterfly).
#[derive(Debug, Parser)]
#[command(name = "danaus", version, about, long_about = None)]
pub struct Cli {
    /// Print nothing but errors; no progress bars.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scenario (default: the embedded Monarch, paper Fig. 12) and write the
    /// trajectory CSV, an MCAP file for Foxglove and figures into DIR.
    Simulate {
        /// A scenario TOML file (default: the embedded `monarch_paper_x.toml`).
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "danaus-out")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Process a VICON motion-capture trial (paper section V.B): writes the per-frame
    /// table, the fitted kinematics TOML and figures into DIR.
    Mocap {
        /// The trial: a VICON Nexus "Trajectories" CSV export.
        trial: PathBuf,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "danaus-mocap-out")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Write the synthetic stand-in for trial 196 (danaus-mocap's marker generator driven by
    /// the authors' kinematics) as a VICON CSV.
    SyntheticTrial {
        /// Output file.
        #[arg(default_value = "data/trials/monarch_synthetic.csv")]
        out: PathBuf,
    },
    /// Print the insect's derived parameters beside the paper's Table 1.
    Morphology {
        /// A morphology TOML file (default: the embedded Monarch).
        file: Option<PathBuf>,
    },
    /// Floquet analysis of the periodic orbit of the stroke-to-stroke Poincare map: writes
    /// floquet.md, floquet.json and figures of the multipliers and the convergence.
    Floquet {
        /// A scenario TOML file (default: the embedded Monarch); its insect, kinematics,
        /// `[dynamics]`, `[integrator]` and `[initial]` are used.
        scenario: Option<PathBuf>,
        /// The model: `prescribed-thorax` (alias `position`, `63`) = eq. (63) (3x3, fast),
        /// `prescribed-wings` (`thorax`, `62`) = eq. (62) (9x9, a few seconds) or `full`
        /// (`57`) = eq. (57) driven by the (61) torques of the (62) orbit (27x27, about a
        /// minute with joint feedback).
        #[arg(long, default_value = "prescribed-thorax", value_parser = parse_model)]
        model: ModelKind,
        /// Relative tolerance of the integrator, overriding the scenario's `[integrator]`
        /// (default: the scenario's, tightened to at most 1e-10, which Newton needs).
        #[arg(long, requires = "atol")]
        rtol: Option<f64>,
        /// Absolute tolerance, with `--rtol` (default: the scenario's, at most 1e-12).
        #[arg(long, requires = "rtol")]
        atol: Option<f64>,
        /// Wingbeats of the forward simulation checking the convergence (0 skips it).
        #[arg(long, default_value_t = 20)]
        convergence_wingbeats: usize,
        /// `--model full` only: the natural frequency (Hz) of a PD joint feedback about the
        /// prescribed kinematics, gains `K_i = w^2 J_i`, `C_i = 2 zeta w J_i` (default 120;
        /// 0: open-loop torques, whose orbit is violently unstable, |mu| ~ 2e5, and on which
        /// Newton may not converge).
        #[arg(long)]
        joint_frequency: Option<f64>,
        /// `--model full` only: the damping ratio `zeta` of the joint feedback.
        #[arg(long, default_value_t = 0.7)]
        joint_damping: f64,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "danaus-floquet-out")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// The abdomen study of paper Fig. 13: measured / fixed / opposite abdomen undulation
    /// for the models (63) and (62); writes abdomen_study.md, .csv and figures.
    AbdomenStudy {
        /// A scenario TOML file (default: the embedded Monarch).
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "danaus-abdomen-out")]
        out: PathBuf,
        /// Wingbeats simulated per case (the paper: 50).
        #[arg(long, default_value_t = 50)]
        wingbeats: usize,
        /// Only this model (`prescribed-thorax`/`position`/`63` or
        /// `prescribed-wings`/`thorax`/`62`; default: both). The scenario's `[dynamics]`,
        /// `[integrator]` and `[initial]` are used.
        #[arg(long, value_parser = parse_model)]
        model: Option<ModelKind>,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Run a parameter sweep (grid or Latin hypercube) from a sweep TOML file, or one
    /// shard of it; writes sweep.csv (sweep-shard-I-of-N.csv) and, for a 2-D grid, a heat
    /// map of the first output.
    Sweep {
        /// The sweep TOML file.
        spec: PathBuf,
        /// Run only the points k with k mod N == I.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// A scenario whose insect, kinematics and dynamics options the sweep modifies
        /// (default: the embedded Monarch).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, default_value = "danaus-sweep-out")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
    },
    /// Merge shard CSVs of `danaus sweep --shard` into the CSV of the whole sweep (byte
    /// for byte the unsharded run's).
    SweepMerge {
        /// The shard CSV files.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The merged CSV file.
        #[arg(short, long)]
        out: PathBuf,
    },
}

/// The default joint-feedback frequency of `floquet --model full` (Hz): about 12 times the
/// Monarch's wingbeat frequency, where the multipliers are within 3 % of those of (62).
pub const DEFAULT_JOINT_FREQUENCY_HZ: f64 = 120.0;

/// What every command needs to know about the terminal.
pub struct Ui {
    /// `--quiet`: print nothing but errors.
    pub quiet: bool,
    /// Show progress bars (not quiet and stderr is a terminal).
    pub progress: bool,
}

impl Ui {
    /// Prints `text` on stdout unless quiet.
    pub fn say(&self, text: &str) {
        if !self.quiet {
            println!("{text}");
        }
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    let ui = Ui {
        quiet: cli.quiet,
        progress: !cli.quiet && std::io::stderr().is_terminal(),
    };
    match cli.command {
        Command::Simulate {
            scenario,
            out,
            no_figures,
        } => simulate(&ui, scenario.as_deref(), &out, !no_figures),
        Command::Mocap {
            trial,
            out,
            no_figures,
        } => mocap(&ui, &trial, &out, !no_figures),
        Command::SyntheticTrial { out } => {
            let p = crate::mocap::write_synthetic_trial(&out)?;
            ui.say(&format!("synthetic trial written to {}", p.display()));
            Ok(())
        }
        Command::Morphology { file } => {
            let insect = match file {
                Some(p) => crate::morphology::Insect::load(&p)?,
                None => crate::morphology::Insect::monarch(),
            };
            ui.say(&crate::report::morphology_table(&insect));
            Ok(())
        }
        Command::Floquet {
            scenario,
            model,
            rtol,
            atol,
            convergence_wingbeats,
            joint_frequency,
            joint_damping,
            out,
            no_figures,
        } => floquet(
            &ui,
            scenario.as_deref(),
            model,
            rtol.zip(atol),
            convergence_wingbeats,
            danaus_analysis::torques::JointFeedback {
                frequency_hz: joint_frequency.unwrap_or(match model {
                    ModelKind::Full => DEFAULT_JOINT_FREQUENCY_HZ,
                    _ => 0.0,
                }),
                damping_ratio: joint_damping,
            },
            &out,
            !no_figures,
        ),
        Command::AbdomenStudy {
            scenario,
            out,
            wingbeats,
            model,
            no_figures,
        } => abdomen_study(
            &ui,
            scenario.as_deref(),
            model,
            wingbeats,
            &out,
            !no_figures,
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
        Command::SweepMerge { shards, out } => {
            let merged = crate::analysis::merge_shard_files(&shards)?;
            if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                crate::output::atomic::create_dir(dir)?;
            }
            crate::output::atomic::write_bytes_atomic(&out, merged.as_bytes())?;
            ui.say(&format!(
                "{} shards merged into {}",
                shards.len(),
                out.display()
            ));
            Ok(())
        }
    }
}

fn list_written(ui: &Ui, out: &Path, written: &[PathBuf]) {
    ui.say(&format!("outputs in {}:", out.display()));
    for p in written {
        ui.say(&format!("  {}", p.display()));
    }
}

#[allow(clippy::too_many_arguments)]
fn floquet(
    ui: &Ui,
    scenario: Option<&Path>,
    model: ModelKind,
    tolerances: Option<(f64, f64)>,
    convergence_wingbeats: usize,
    joint_feedback: danaus_analysis::torques::JointFeedback,
    out: &Path,
    figures: bool,
) -> Result<()> {
    let resolved = crate::analysis::load_scenario(scenario)?.resolve()?;
    let integrator = crate::analysis::floquet_integrator(&resolved, tolerances);
    ui.say(&format!(
        "integrator: {:?}, rtol {:e}, atol {:e} ({})",
        integrator.method,
        integrator.rtol,
        integrator.atol,
        if tolerances.is_some() {
            "--rtol/--atol"
        } else {
            "the scenario's [integrator], tightened to at most 1e-10 / 1e-12"
        }
    ));
    let s = spinner(ui, &format!("Floquet analysis, {model}"));
    let report = crate::analysis::run_floquet(
        &resolved,
        model,
        convergence_wingbeats,
        joint_feedback,
        integrator,
    );
    s.finish_and_clear();
    let report = report?;
    let mut warnings = Vec::new();
    let written = crate::analysis::write_floquet(out, &report, figures, &mut |w| warnings.push(w))?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    ui.say(&report.render_table());
    list_written(ui, out, &written);
    Ok(())
}

fn abdomen_study(
    ui: &Ui,
    scenario: Option<&Path>,
    model: Option<ModelKind>,
    wingbeats: usize,
    out: &Path,
    figures: bool,
) -> Result<()> {
    let resolved = crate::analysis::load_scenario(scenario)?.resolve()?;
    let models = match model {
        Some(m) => vec![m],
        None => danaus_analysis::abdomen::DEFAULT_MODELS.to_vec(),
    };
    let s = spinner(ui, &format!("abdomen study, {wingbeats} wingbeats"));
    let report = crate::analysis::run_abdomen_study(&resolved, models, wingbeats);
    s.finish_and_clear();
    let report = report?;
    let mut warnings = Vec::new();
    let written =
        crate::analysis::write_abdomen_study(out, &report, figures, &mut |w| warnings.push(w))?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    ui.say(&report.render_table());
    list_written(ui, out, &written);
    Ok(())
}

fn sweep(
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
        Some(p) => Some(Scenario::load(p)?.resolve()?),
        None => None,
    };
    let evaluator = crate::analysis::sweep_evaluator(&spec, scenario.as_ref());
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
    let written = crate::analysis::write_sweep(out, &spec, shard, &result, figures, &mut |w| {
        warnings.push(w)
    })?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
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

fn simulate(ui: &Ui, scenario: Option<&Path>, out: &Path, figures: bool) -> Result<()> {
    let scenario = match scenario {
        Some(p) => Scenario::load(p)?,
        None => Scenario::monarch_default(),
    };
    let resolved = scenario.resolve()?;
    let bar = progress_bar(ui, "simulating");
    let trajectory = crate::simulate::simulate_resolved(&resolved, &mut |f| {
        bar.set_position((f * 1000.0) as u64)
    });
    bar.finish_and_clear();
    let trajectory = trajectory?;
    let spinner = spinner(ui, "writing CSV, MCAP and figures");
    let mut warnings = Vec::new();
    let written = crate::output::write_run(out, &resolved, &trajectory, figures, &mut |w| {
        warnings.push(w)
    });
    spinner.finish_and_clear();
    for w in warnings {
        eprintln!("warning: {w}");
    }
    let written = written?;
    ui.say(&crate::report::run_summary(&scenario, &trajectory));
    ui.say(&format!("outputs in {}:", out.display()));
    for p in written {
        ui.say(&format!("  {}", p.display()));
    }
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

fn mocap(ui: &Ui, trial: &Path, out: &Path, figures: bool) -> Result<()> {
    let spinner = spinner(ui, &format!("processing {}", trial.display()));
    let fit = crate::mocap::fit_trial(trial);
    spinner.finish_and_clear();
    let fit = fit?;
    let written =
        crate::mocap::write_outputs(out, &fit, figures, &mut |w| eprintln!("warning: {w}"))?;
    ui.say(&danaus_mocap_summary(&fit));
    ui.say(&format!("outputs in {}:", out.display()));
    for p in written {
        ui.say(&format!("  {}", p.display()));
    }
    Ok(())
}

fn danaus_mocap_summary(fit: &crate::mocap::MocapFit) -> String {
    crate::mocap_pipeline::summary_table(&fit.processed, Some(&fit.fit))
}

/// One line: the error's text with any embedded newlines folded.
pub fn one_line(e: &Error) -> String {
    let text = e.to_string();
    text.split('\n')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Parses `args` (the first is the program name) and runs them; `Err` carries the
/// one-line message (`--help`/`--version` and usage errors too, as clap renders them).
pub fn run_args<I, T>(args: I) -> std::result::Result<(), String>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).map_err(|e| e.to_string())?;
    run(cli).map_err(|e| one_line(&e))
}

/// The binary's `main`: parse the process arguments, run, map an error to
/// `error: <one line>` on stderr and exit code 1.
pub fn main_entry() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            Ok(Command::Floquet {
                model: ModelKind::Full,
                joint_frequency: Some(f),
                joint_damping,
                ..
            }) => {
                assert_eq!(f, 90.0);
                assert_eq!(joint_damping, 0.7);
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
                Ok(Command::Floquet { model: m, .. }) => assert_eq!(m, model),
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
