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

/// Runs the Floquet analysis of a scenario.
pub fn run_floquet(
    scenario: &Scenario,
    model: OrbitModel,
    convergence_wingbeats: usize,
) -> Result<floquet::FloquetReport> {
    let problem = floquet_problem(scenario, model)?;
    let options = FloquetOptions {
        convergence_wingbeats,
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
        let model = match c.model {
            OrbitModel::Position => "position",
            OrbitModel::Thorax => "thorax",
        };
        s.push_str(&format!(
            "{model},{},{:?},{:?},{:?},{:?},{:?},{:?}\n",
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
