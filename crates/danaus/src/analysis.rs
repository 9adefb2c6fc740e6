//! The analysis commands of the command line (danaus-analysis wired to scenarios and
//! files): the Floquet multipliers of the periodic orbit, the abdomen study of Fig. 13 and
//! parameter sweeps that shard across machines.
//!
//! Every writer publishes a run directory ([`crate::output::RunDir`]: all files or none,
//! a manifest, the target's lock); figures that fail are warnings.

use std::path::{Path, PathBuf};

use danaus_analysis::abdomen::{self, AbdomenStudyInput, AbdomenStudyReport};
use danaus_analysis::sweep::{BuiltinEvaluator, Design, Shard, SweepResult, SweepSpec};
use danaus_dynamics::ModelKind;

use crate::error::{Error, Result};
use crate::output::RunDir;
use crate::resolve::Resolved;
use crate::scenario::{MAX_WINGBEATS, Scenario};

mod floquet_run;

pub use floquet_run::{
    DEFAULT_JOINT_DAMPING, DEFAULT_JOINT_FREQUENCY_HZ, FloquetRequest, add_floquet,
    floquet_integrator, floquet_joint_feedback, floquet_json, floquet_problem, run_floquet,
    write_floquet,
};

/// The scenario at `path`, or the embedded Monarch default.
///
/// # Errors
/// A file that cannot be read or is not a valid scenario.
pub fn load_scenario(path: Option<&Path>) -> Result<Scenario> {
    match path {
        Some(p) => Scenario::load(p),
        None => Ok(Scenario::monarch_default()),
    }
}

/// Checks the options of the abdomen study: `open_loop` (`--open-loop`) chooses how the
/// free-thorax model (62) is flown, so with only the prescribed-thorax model (63), which
/// always runs open loop, it is an error rather than silently unused.
///
/// # Errors
/// [`Error::Invalid`] naming `--open-loop` and the model.
pub fn check_abdomen_options(model: Option<ModelKind>, open_loop: bool) -> Result<()> {
    match model {
        Some(m) if open_loop && m != ModelKind::PrescribedWings => Err(Error::Invalid(format!(
            "--open-loop applies to the prescribed-wings model (62) only (got --model {m}, \
             which always runs open loop)"
        ))),
        _ => Ok(()),
    }
}

/// The abdomen study of a resolved scenario's insect, kinematics, `[dynamics]`,
/// `[integrator]` and `[initial]`.
///
/// # Errors
/// `wingbeats` outside `[1, MAX_WINGBEATS]`, a failing simulation.
pub fn run_abdomen_study(
    resolved: &Resolved,
    models: Vec<ModelKind>,
    wingbeats: usize,
) -> Result<AbdomenStudyReport> {
    if wingbeats == 0 || wingbeats as f64 > MAX_WINGBEATS {
        return Err(Error::Invalid(format!(
            "--wingbeats {wingbeats} is outside [1, {MAX_WINGBEATS:e}]"
        )));
    }
    crate::resolve::require_one_pair(resolved, "the abdomen study")?;
    let mut input = AbdomenStudyInput::new(resolved.insect.clone(), resolved.kinematics.clone());
    input.dynamics = resolved.dynamics().clone();
    input.integrator = crate::resolve::integrator_for(resolved.integrator(), wingbeats as f64);
    input.initial = resolved.scenario.initial.clone();
    input.models = models;
    input.wingbeats = wingbeats;
    input.average_wingbeats = input.average_wingbeats.min(wingbeats.div_ceil(2)).max(1);
    Ok(abdomen::study(&input)?)
}

/// The columns of `abdomen_study.csv` (`docs/outputs.md`), under the CSV convention of
/// [`crate::output::csv`].
pub const ABDOMEN_COLUMNS: [&str; 9] = [
    "model_name",
    "abdomen_name",
    "forward_speed_mps",
    "climb_rate_mps",
    "power_right_W",
    "power_left_W",
    "power_abdomen_W",
    "power_total_W",
    "diverged_flag",
];

/// The abdomen study's cases as CSV: one row per (model, abdomen mode), columns
/// [`ABDOMEN_COLUMNS`].
///
/// # Errors
/// A non-finite mean (a diverged case's) is refused by [`crate::output::csv::CsvTable`],
/// naming the line and column.
pub fn abdomen_csv(report: &AbdomenStudyReport) -> Result<String> {
    use crate::output::csv::{Cell, CsvTable};
    let mut t = CsvTable::new(Vec::new(), Path::new("abdomen_study.csv"), &ABDOMEN_COLUMNS)?;
    for c in &report.cases {
        t.write_row(&[
            Cell::Text(c.model.name()),
            Cell::Text(abdomen::mode_name(c.mode)),
            Cell::Real(c.forward_speed),
            Cell::Real(c.climb_rate),
            Cell::Real(c.joint_power[0]),
            Cell::Real(c.joint_power[1]),
            Cell::Real(c.joint_power[2]),
            Cell::Real(c.total_power),
            Cell::Flag(c.steadiness.diverged),
        ])?;
    }
    String::from_utf8(t.finish()?)
        .map_err(|e| Error::Invalid(format!("abdomen_study.csv is not UTF-8: {e}")))
}

/// Writes `abdomen_study.md`, `abdomen_study.csv` and the figures as the run directory
/// `out` ([`add_abdomen_study`]). Returns the files published, the manifest last.
///
/// # Errors
/// As [`RunDir::create`] and [`RunDir::commit`].
pub fn write_abdomen_study(
    out: &Path,
    report: &AbdomenStudyReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut run = RunDir::create(out, "abdomen-study")?;
    add_abdomen_study(&mut run, report, figures, warn)?;
    run.commit()
}

/// Adds `abdomen_study.md`, `abdomen_study.csv` and a Fig. 13-like figure per model the
/// report holds (`abdomen_study_position` for (63), `abdomen_study_thorax` for (62) when
/// it ran open loop) to `run`. Every case whose free run diverged is reported through
/// `warn` ([`AbdomenStudyReport::warnings`]), as is a figure that cannot be drawn.
///
/// # Errors
/// A file that cannot be written into the run.
#[cfg_attr(not(feature = "figures"), allow(unused_variables, unused_mut))]
pub fn add_abdomen_study(
    run: &mut RunDir,
    report: &AbdomenStudyReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    for w in report.warnings() {
        warn(w);
    }
    run.write_bytes(
        "abdomen_study.md",
        format!("```text\n{}```\n", report.render_table()).as_bytes(),
    )?;
    run.write_bytes("abdomen_study.csv", abdomen_csv(report)?.as_bytes())?;
    #[cfg(feature = "figures")]
    if figures {
        let mut figs = Vec::new();
        for model in abdomen::DEFAULT_MODELS {
            let series: Vec<crate::figures::AbdomenSeries> = report
                .cases
                .iter()
                .filter(|c| c.model == model)
                .map(|c| crate::figures::AbdomenSeries::from_study_case(c, report))
                .collect();
            if series.is_empty() {
                continue;
            }
            let stem = match model {
                ModelKind::PrescribedThorax => "abdomen_study_position",
                ModelKind::PrescribedWings => "abdomen_study_thorax",
                ModelKind::Full => "abdomen_study_full",
            };
            let mut fig = crate::figures::abdomen_series_figure(&series);
            fig.title = format!("{} — {model}", fig.title);
            figs.push((stem, fig));
        }
        crate::output::add_figures(run, &figs, warn)?;
    }
    Ok(())
}

/// The evaluator of a sweep: the built-in one on the scenario's insect, kinematics,
/// `[dynamics]` and `[integrator]` (the embedded Monarch and the defaults without a
/// scenario), with the spec's base case (whose own `integrator`, if given, wins).
///
/// # Errors
/// A scenario whose insect has more than one wing pair
/// ([`crate::resolve::require_one_pair`]).
pub fn sweep_evaluator(spec: &SweepSpec, scenario: Option<&Resolved>) -> Result<BuiltinEvaluator> {
    let mut e = BuiltinEvaluator::monarch(spec.base.clone());
    if let Some(r) = scenario {
        crate::resolve::require_one_pair(r, "a sweep")?;
        e.insect = r.insect.clone();
        e.kinematics = r.kinematics.clone();
        e.dynamics = r.dynamics().clone();
        e.integrator = *r.integrator();
    }
    // The step limit follows the base case's duration, as a scenario's does.
    let wingbeats = spec.base.wingbeats as f64;
    e.integrator = crate::resolve::integrator_for(&e.integrator, wingbeats);
    if let Some(i) = &mut e.base.integrator {
        *i = crate::resolve::integrator_for(i, wingbeats);
    }
    Ok(e)
}

/// The CSV file name of a sweep run: `sweep.csv`, or `sweep-shard-I-of-N.csv` for a shard.
pub fn sweep_file_name(shard: Shard) -> String {
    if shard.count == 1 {
        "sweep.csv".to_string()
    } else {
        format!("sweep-shard-{}-of-{}.csv", shard.index, shard.count)
    }
}

/// Whether the sweep is a complete 2-D grid with at least 2 values per axis (so a heat map
/// of it makes sense).
pub fn is_full_2d_grid(spec: &SweepSpec, result: &SweepResult) -> bool {
    spec.design == Design::Grid
        && spec.parameters.len() == 2
        && spec.parameters.iter().all(|p| p.count.unwrap_or(0) >= 2)
        && result.rows.len() == result.total_points
        && !result.outputs.is_empty()
}

/// Writes the sweep CSV (and, for a complete 2-D grid, a heat map of the first output)
/// as the run directory `out` ([`add_sweep`]). Returns the files published, the manifest
/// last.
///
/// # Errors
/// As [`RunDir::create`] and [`RunDir::commit`].
pub fn write_sweep(
    out: &Path,
    spec: &SweepSpec,
    shard: Shard,
    result: &SweepResult,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut run = RunDir::create(out, "sweep")?;
    add_sweep(&mut run, spec, shard, result, figures, warn)?;
    run.commit()
}

/// Adds the sweep CSV ([`sweep_file_name`]) and, for a complete 2-D grid, a heat map of
/// the first output to `run`.
///
/// # Errors
/// A file that cannot be written into the run.
#[cfg_attr(not(feature = "figures"), allow(unused_variables, unused_mut))]
pub fn add_sweep(
    run: &mut RunDir,
    spec: &SweepSpec,
    shard: Shard,
    result: &SweepResult,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<()> {
    run.note("shard", &format!("{}/{}", shard.index, shard.count));
    run.write_bytes(&sweep_file_name(shard), result.to_csv().as_bytes())?;
    #[cfg(feature = "figures")]
    if figures && is_full_2d_grid(spec, result) {
        let nx = spec.parameters[0].count.unwrap_or(0);
        let ny = spec.parameters[1].count.unwrap_or(0);
        // The last parameter varies fastest: row k = i * ny + j.
        let values: Vec<f64> = result.rows.iter().map(|(_, _, o)| o[0]).collect();
        let map = crate::figures::HeatMap {
            title: format!("sweep: {}", result.outputs[0]),
            x_label: spec.parameters[0].name.clone(),
            y_label: spec.parameters[1].name.clone(),
            x_range: (spec.parameters[0].min, spec.parameters[0].max),
            y_range: (spec.parameters[1].min, spec.parameters[1].max),
            nx,
            ny,
            values,
        };
        let stem = format!("sweep_{}", result.outputs[0]);
        crate::output::add_heat_map(run, &stem, &map, warn)?;
    }
    Ok(())
}

/// Reads the shard CSVs (regular files of at most [`crate::files::MAX_SHARD_BYTES`] each,
/// [`crate::files::MAX_MERGE_BYTES`] together) and merges them
/// ([`danaus_analysis::merge_shards`]) into the single-run CSV text.
///
/// # Errors
/// A file that cannot be read or is beyond the limits (naming it); the merge's errors.
pub fn merge_shard_files(shards: &[PathBuf]) -> Result<String> {
    let mut texts = Vec::new();
    let mut total = 0u64;
    for p in shards {
        let budget = crate::files::MAX_SHARD_BYTES.min(crate::files::MAX_MERGE_BYTES - total);
        let text = crate::files::read_text(p, budget).map_err(|e| match e {
            Error::Read { source, .. }
                if budget < crate::files::MAX_SHARD_BYTES
                    && source.kind() == std::io::ErrorKind::FileTooLarge =>
            {
                Error::Invalid(format!(
                    "{}: the shards together are larger than the limit of {} bytes",
                    p.display(),
                    crate::files::MAX_MERGE_BYTES
                ))
            }
            other => other,
        })?;
        total += text.len() as u64;
        texts.push((p.display().to_string(), text));
    }
    Ok(danaus_analysis::merge_shards(&texts)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floquet_takes_the_scenario_initial_condition_and_tightens_its_tolerances() {
        let mut s = Scenario::monarch_default();
        s.initial.time = 0.01;
        s.initial.velocity = [0.5, 0.1, -0.2];
        s.initial.thorax_pitch = Some(std::f64::consts::FRAC_PI_2);
        let r = s.resolve().unwrap();
        let p = floquet_problem(&r, ModelKind::PrescribedWings);
        assert_eq!(p.initial, s.initial);
        let i = floquet_integrator(&r, None);
        assert!(i.rtol <= 1e-10 && i.atol <= 1e-12, "{i:?}");
        let i = floquet_integrator(&r, Some((1e-9, 1e-11)));
        assert_eq!((i.rtol, i.atol), (1e-9, 1e-11));
    }

    /// The full model's joint feedback with another model is a typed error, not silently
    /// unused; bad gains and the abdomen study of the full model are rejected with the
    /// cause named, before any integration.
    #[test]
    fn full_model_options_are_checked() {
        use danaus_dynamics::JointGains;
        let s = Scenario::monarch_default().resolve().unwrap();
        let i = floquet_integrator(&s, None);
        let stiff = JointGains {
            frequency_hz: 120.0,
            damping_ratio: 0.7,
        };
        let e = run_floquet(&s, ModelKind::PrescribedThorax, 0, stiff, i).unwrap_err();
        assert!(e.to_string().contains("--model full"), "{e}");
        let bad = JointGains {
            frequency_hz: -1.0,
            damping_ratio: 0.7,
        };
        let e = run_floquet(&s, ModelKind::Full, 0, bad, i).unwrap_err();
        assert!(e.to_string().contains("frequency_hz"), "{e}");
        let e = run_abdomen_study(&s, vec![ModelKind::Full], 2).unwrap_err();
        assert!(e.to_string().contains("full model (57)"), "{e}");
    }

    #[test]
    fn shard_file_names() {
        assert_eq!(sweep_file_name(Shard::ALL), "sweep.csv");
        let s = Shard::parse("3/16").unwrap();
        assert_eq!(sweep_file_name(s), "sweep-shard-3-of-16.csv");
    }

    /// The study's CSV has one row per case, and a fixed abdomen does no work: its mean
    /// joint power is exactly zero while the undulating ones are not.
    #[test]
    fn abdomen_study_csv_and_the_fixed_abdomen_does_no_work() {
        let s = Scenario::monarch_default().resolve().unwrap();
        let report = run_abdomen_study(&s, vec![ModelKind::PrescribedThorax], 2).unwrap();
        let csv = abdomen_csv(&report).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 3, "{csv}");
        let power_abdomen = |mode: &str| -> f64 {
            let row = lines
                .iter()
                .find(|l| l.starts_with(&format!("prescribed-thorax,{mode},")))
                .unwrap();
            row.split(',').nth(6).unwrap().parse().unwrap()
        };
        assert_eq!(power_abdomen("fixed"), 0.0);
        assert!(power_abdomen("measured").abs() > 0.0);
        assert!(power_abdomen("opposite").abs() > 0.0);
        assert!(run_abdomen_study(&s, vec![ModelKind::PrescribedThorax], 0).is_err());
    }

    /// A figure that cannot be written (missing directory) is a warning; the heat map is
    /// only drawn for a complete 2-D grid.
    #[test]
    fn heat_map_only_for_a_complete_two_dimensional_grid() {
        let spec = SweepSpec::from_toml_str(
            "outputs = [\"forward_speed\"]\n[base]\nwingbeats = 1\naverage_wingbeats = 1\n\
             samples_per_wingbeat = 4\n[[parameters]]\nname = \"frequency_hz\"\nmin = 9.0\n\
             max = 11.0\ncount = 2\n[[parameters]]\nname = \"stroke_plane_deg\"\nmin = 0.0\n\
             max = 10.0\ncount = 2\n",
            "<test>",
        )
        .unwrap();
        let full = SweepResult {
            total_points: 4,
            parameters: vec!["frequency_hz".into(), "stroke_plane_deg".into()],
            outputs: vec!["forward_speed".into()],
            rows: (0..4)
                .map(|k| (k, vec![0.0, 0.0], vec![k as f64]))
                .collect(),
            spec_hash: Some(spec.spec_hash()),
        };
        assert!(is_full_2d_grid(&spec, &full));
        let mut half = full.clone();
        half.rows.truncate(2);
        assert!(!is_full_2d_grid(&spec, &half));
        let dir = tempfile::tempdir().unwrap();
        let mut warnings = Vec::new();
        let written = write_sweep(dir.path(), &spec, Shard::ALL, &full, true, &mut |w| {
            warnings.push(w)
        })
        .unwrap();
        // Either the heat map is drawn (PNG + SVG) or the missing font is one warning;
        // the manifest comes last.
        assert_eq!(
            written.len() + 2 * warnings.len(),
            4,
            "{written:?} {warnings:?}"
        );
        assert!(written[0].ends_with("sweep.csv"));
    }
}
