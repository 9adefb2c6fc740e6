//! The analysis commands of the command line (danaus-analysis wired to scenarios and
//! files): the Floquet multipliers of the periodic orbit, the abdomen study of Fig. 13 and
//! parameter sweeps that shard across machines.
//!
//! Every writer is atomic ([`crate::output::atomic`]); figures that fail are warnings.

use std::path::{Path, PathBuf};

use danaus_analysis::OrbitModel;
use danaus_analysis::abdomen::{self, AbdomenStudyInput, AbdomenStudyReport};
use danaus_analysis::floquet::{self, FloquetOptions, FloquetProblem, InitialCondition};
use danaus_analysis::sweep::{BuiltinEvaluator, Design, Shard, SweepResult, SweepSpec};
use danaus_analysis::torques::JointFeedback;

use crate::error::{Error, Result};
use crate::output::atomic::{create_dir, write_bytes_atomic};
use crate::scenario::Scenario;

/// The scenario at `path`, or the embedded Monarch default.
pub fn load_scenario(path: Option<&Path>) -> Result<Scenario> {
    match path {
        Some(p) => Scenario::load(p),
        None => Ok(Scenario::monarch_default()),
    }
}

/// The analysis crate's initial condition from a scenario's `[initial]` table (the
/// position is irrelevant: the dynamics do not depend on it).
pub fn initial_condition(scenario: &Scenario) -> InitialCondition {
    InitialCondition {
        time: scenario.initial.time,
        velocity: scenario.initial.velocity,
        thorax_pitch: scenario.initial.thorax_pitch_deg.map(f64::to_radians),
        angular_velocity: scenario.initial.angular_velocity,
    }
}

/// The Floquet problem of a scenario: its insect, kinematics (with the abdomen override),
/// dynamics options (aerodynamics, wind) and initial condition, for `model`.
pub fn floquet_problem(scenario: &Scenario, model: OrbitModel) -> Result<FloquetProblem> {
    Ok(FloquetProblem {
        insect: scenario.insect()?,
        kinematics: scenario.flight_kinematics()?,
        dynamics: crate::simulate::dynamics_options(scenario),
        model,
        initial: initial_condition(scenario),
    })
}

/// The JSON summary written as `floquet.json`: the whole [`floquet::FloquetReport`]
/// (multipliers, verdict, decay time, fixed point, Newton history, convergence) plus the
/// moduli of the multipliers for convenience. Non-finite numbers are written as `null`.
pub fn floquet_json(report: &floquet::FloquetReport) -> Result<String> {
    let mut value = serde_json::to_value(report)
        .map_err(|e| Error::Invalid(format!("floquet report to JSON: {e}")))?;
    if let Some(obj) = value.as_object_mut() {
        let moduli: Vec<f64> = report.multipliers.iter().map(|m| m.modulus()).collect();
        obj.insert("moduli".into(), serde_json::json!(moduli));
    }
    serde_json::to_string_pretty(&value)
        .map_err(|e| Error::Invalid(format!("floquet report to JSON: {e}")))
}

/// Writes `floquet.md`, `floquet.json` and the two figures into `out`; figure failures go
/// to `warn`. Returns the files written.
pub fn write_floquet(
    out: &Path,
    report: &floquet::FloquetReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    create_dir(out)?;
    let md = out.join("floquet.md");
    let table = format!("```text\n{}```\n", report.render_table());
    write_bytes_atomic(&md, table.as_bytes())?;
    let json = out.join("floquet.json");
    write_bytes_atomic(&json, floquet_json(report)?.as_bytes())?;
    let mut written = vec![md, json];
    if figures {
        let figs = [
            (
                "floquet_multipliers",
                crate::figures::multipliers_figure(report),
            ),
            (
                "floquet_convergence",
                crate::figures::convergence_figure(report),
            ),
        ];
        written.extend(crate::output::write_figures(out, &figs, warn));
    }
    Ok(written)
}

/// Runs the Floquet analysis of a scenario (`joint_feedback`: the full model's joint
/// feedback, ignored by the other models; a non-default one with another model is an
/// error rather than silently unused).
pub fn run_floquet(
    scenario: &Scenario,
    model: OrbitModel,
    convergence_wingbeats: usize,
    joint_feedback: JointFeedback,
) -> Result<floquet::FloquetReport> {
    if model != OrbitModel::Full && !joint_feedback.is_open_loop() {
        return Err(Error::Invalid(format!(
            "--joint-frequency applies to --model full only (got --model {model})"
        )));
    }
    let problem = floquet_problem(scenario, model)?;
    let options = FloquetOptions {
        convergence_wingbeats,
        joint_feedback,
        ..FloquetOptions::default()
    };
    Ok(floquet::analyse(&problem, &options)?)
}

/// The abdomen study of a scenario's insect, kinematics, dynamics and initial condition.
pub fn run_abdomen_study(
    scenario: &Scenario,
    models: Vec<OrbitModel>,
    wingbeats: usize,
) -> Result<AbdomenStudyReport> {
    if wingbeats == 0 {
        return Err(Error::Invalid("--wingbeats must be at least 1".into()));
    }
    let mut input = AbdomenStudyInput::new(scenario.insect()?, scenario.flight_kinematics()?);
    input.dynamics = crate::simulate::dynamics_options(scenario);
    input.initial = initial_condition(scenario);
    input.models = models;
    input.wingbeats = wingbeats;
    input.average_wingbeats = input.average_wingbeats.min(wingbeats.div_ceil(2)).max(1);
    Ok(abdomen::study(&input)?)
}

/// The abdomen study's cases as CSV: one row per (model, abdomen mode).
pub fn abdomen_csv(report: &AbdomenStudyReport) -> String {
    let mut s = String::from(
        "model,abdomen,forward_speed,climb_rate,power_right,power_left,power_abdomen,power_total\n",
    );
    for c in &report.cases {
        s.push_str(&format!(
            "{},{},{:?},{:?},{:?},{:?},{:?},{:?}\n",
            c.model.name(),
            abdomen::mode_name(c.mode),
            c.forward_speed,
            c.climb_rate,
            c.joint_power[0],
            c.joint_power[1],
            c.joint_power[2],
            c.total_power
        ));
    }
    s
}

/// Writes `abdomen_study.md`, `abdomen_study.csv` and a Fig. 13-like figure per model.
pub fn write_abdomen_study(
    out: &Path,
    report: &AbdomenStudyReport,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    create_dir(out)?;
    let md = out.join("abdomen_study.md");
    write_bytes_atomic(
        &md,
        format!("```text\n{}```\n", report.render_table()).as_bytes(),
    )?;
    let csv = out.join("abdomen_study.csv");
    write_bytes_atomic(&csv, abdomen_csv(report).as_bytes())?;
    let mut written = vec![md, csv];
    if figures {
        let mut figs = Vec::new();
        for model in OrbitModel::ALL {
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
                OrbitModel::Position => "abdomen_study_position",
                OrbitModel::Thorax => "abdomen_study_thorax",
                OrbitModel::Full => "abdomen_study_full",
            };
            let mut fig = crate::figures::abdomen_series_figure(&series);
            fig.title = format!("{} — {model}", fig.title);
            figs.push((stem, fig));
        }
        written.extend(crate::output::write_figures(out, &figs, warn));
    }
    Ok(written)
}

/// The evaluator of a sweep: the built-in one on the scenario's insect, kinematics and
/// dynamics options (the embedded Monarch without a scenario), with the spec's base case.
pub fn sweep_evaluator(spec: &SweepSpec, scenario: Option<&Scenario>) -> Result<BuiltinEvaluator> {
    let mut e = BuiltinEvaluator::monarch(spec.base.clone());
    if let Some(s) = scenario {
        e.insect = s.insect()?;
        e.kinematics = s.flight_kinematics()?;
        e.dynamics = crate::simulate::dynamics_options(s);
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

/// Writes the sweep CSV (and, for a complete 2-D grid, a heat map of the first output).
pub fn write_sweep(
    out: &Path,
    spec: &SweepSpec,
    shard: Shard,
    result: &SweepResult,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    create_dir(out)?;
    let csv = out.join(sweep_file_name(shard));
    write_bytes_atomic(&csv, result.to_csv().as_bytes())?;
    let mut written = vec![csv];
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
        match crate::figures::write_heat_map(out, &stem, &map) {
            Ok(p) => written.extend(p),
            Err(e) => warn(format!("figure {stem} not written: {e}")),
        }
    }
    Ok(written)
}

/// Reads the shard CSVs and merges them ([`danaus_analysis::merge_shards`]) into the
/// single-run CSV text.
pub fn merge_shard_files(shards: &[PathBuf]) -> Result<String> {
    let mut texts = Vec::new();
    for p in shards {
        let text = std::fs::read_to_string(p).map_err(|source| Error::Read {
            path: p.clone(),
            source,
        })?;
        texts.push((p.display().to_string(), text));
    }
    Ok(danaus_analysis::merge_shards(&texts)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_condition_takes_the_scenario_values_in_radians() {
        let mut s = Scenario::monarch_default();
        s.initial.time = 0.01;
        s.initial.velocity = [0.5, 0.1, -0.2];
        s.initial.thorax_pitch_deg = Some(90.0);
        let ic = initial_condition(&s);
        assert_eq!(ic.time, 0.01);
        assert_eq!(ic.velocity, [0.5, 0.1, -0.2]);
        assert!((ic.thorax_pitch.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(ic.angular_velocity, None);
    }

    /// The full model's joint feedback with another model is a typed error, not silently
    /// unused; bad gains and the abdomen study of the full model are rejected with the
    /// cause named, before any integration.
    #[test]
    fn full_model_options_are_checked() {
        let s = Scenario::monarch_default();
        let stiff = JointFeedback {
            frequency_hz: 120.0,
            damping_ratio: 0.7,
        };
        let e = run_floquet(&s, OrbitModel::Position, 0, stiff).unwrap_err();
        assert!(e.to_string().contains("--model full"), "{e}");
        let bad = JointFeedback {
            frequency_hz: -1.0,
            damping_ratio: 0.7,
        };
        let e = run_floquet(&s, OrbitModel::Full, 0, bad).unwrap_err();
        assert!(e.to_string().contains("frequency_hz"), "{e}");
        let e = run_abdomen_study(&s, vec![OrbitModel::Full], 2).unwrap_err();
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
        let s = Scenario::monarch_default();
        let report = run_abdomen_study(&s, vec![OrbitModel::Position], 2).unwrap();
        let csv = abdomen_csv(&report);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 3, "{csv}");
        let power_abdomen = |mode: &str| -> f64 {
            let row = lines
                .iter()
                .find(|l| l.starts_with(&format!("position,{mode},")))
                .unwrap();
            row.split(',').nth(6).unwrap().parse().unwrap()
        };
        assert_eq!(power_abdomen("fixed"), 0.0);
        assert!(power_abdomen("measured").abs() > 0.0);
        assert!(power_abdomen("opposite").abs() > 0.0);
        assert!(run_abdomen_study(&s, vec![OrbitModel::Position], 0).is_err());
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
        // Either the heat map is drawn (PNG + SVG) or the missing font is one warning.
        assert_eq!(
            written.len() + 2 * warnings.len(),
            3,
            "{written:?} {warnings:?}"
        );
        assert!(written[0].ends_with("sweep.csv"));
    }
}
