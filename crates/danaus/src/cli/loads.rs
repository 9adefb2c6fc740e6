//! `danaus loads`: the tethered loads of a scenario ([`crate::loads`]) written as
//! `loads.json`, `loads.csv` and figures into one run directory (atomic, manifest last).

use std::path::{Path, PathBuf};

use super::Ui;
use crate::Result;
use crate::loads::{LoadsOptions, LoadsTable, TetheredRun, summary_json, tethered_loads};
use crate::output::RunDir;
use crate::output::csv::{Cell, CsvTable};

/// Runs `danaus loads`.
pub(super) fn run_loads(
    ui: &Ui,
    scenario: Option<&Path>,
    profile: Option<&str>,
    (wingbeats, nondimensional): (usize, bool),
    json: bool,
    out: &Path,
    figures: bool,
) -> Result<()> {
    let mut scenario = crate::analysis::load_scenario(scenario)?;
    if let Some(name) = profile {
        scenario.dynamics.aero = crate::species::with_profile(&scenario, name)?;
    }
    let resolved = super::resolve(&scenario)?;
    ui.warn_resolved(&resolved)?;
    let options = LoadsOptions::for_scenario(&resolved.scenario, wingbeats, nondimensional)?;
    let run = tethered_loads(&resolved, &options)?;
    let mut warnings = run.summary.warnings.clone();
    let written = write_loads(out, ui.force, &resolved, &run, figures, &mut |w| {
        warnings.push(w)
    })?;
    ui.warn_all(&warnings)?;
    let text = summary_json(&run)?;
    if json {
        // The JSON goes to stdout even under --quiet: it is the command's output.
        super::stdio::out(&text)?;
    } else {
        ui.say(&summary_text(&run));
        super::list_written(ui, out, &written);
    }
    Ok(())
}

fn summary_text(run: &TetheredRun) -> String {
    let s = &run.summary;
    let v = |a: &[f64; 3]| format!("[{:+.4e}, {:+.4e}, {:+.4e}]", a[0], a[1], a[2]);
    let mut t = format!(
        "tethered loads of {} over the last of {} wingbeats ({}):\n  mean force body     {}\n  \
         mean force inertial {}\n  mean moment body    {}\n  mean power          {:+.4e} ({:?})\n  \
         weight ratio        {:.4}\n",
        s.scenario,
        s.wingbeats,
        s.units,
        v(&s.mean_force_body_N),
        v(&s.mean_force_inertial_N),
        v(&s.mean_moment_body_Nm),
        s.mean_power_W,
        s.power_source,
        s.weight_ratio
    );
    for w in &s.per_wing {
        t.push_str(&format!(
            "  {:<12} force body {}  power {:+.4e}\n",
            w.name,
            v(&w.mean_force_body_N),
            w.mean_power_W
        ));
    }
    t.push_str("  term by term (all wings; power: share of -xi . f_a):\n");
    for (name, term) in crate::loads::Terms::NAMES.iter().zip(s.terms.as_array()) {
        t.push_str(&format!(
            "    {:<20} force body {}  power {:+.4e}\n",
            name,
            v(&term.force_body_N),
            term.power_W
        ));
    }
    t
}

/// Writes `loads.json`, `loads.csv`, `scenario.toml`, the figure (a warning if it cannot
/// be drawn) and the manifest into `out`, all published together.
fn write_loads(
    out: &Path,
    force: bool,
    resolved: &crate::Resolved,
    run: &TetheredRun,
    figures: bool,
    warn: &mut dyn FnMut(String),
) -> Result<Vec<PathBuf>> {
    let mut dir = RunDir::create_with(out, "loads", force)?;
    dir.note("scenario", &run.summary.scenario);
    dir.note("aero_profile", &run.summary.profile);
    dir.write_bytes("loads.json", summary_json(run)?.as_bytes())?;
    let header = run.csv_header();
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let csv_path = out.join("loads.csv");
    let mut table = CsvTable::new(Vec::new(), &csv_path, &names)?;
    for s in &run.series {
        let cells: Vec<Cell<'_>> = run.csv_row(s).into_iter().map(Cell::Real).collect();
        table.write_row(&cells)?;
    }
    dir.write_bytes("loads.csv", &table.finish()?)?;
    dir.write_bytes(
        "scenario.toml",
        resolved.scenario.to_toml_string()?.as_bytes(),
    )?;
    if figures {
        let fig = crate::figures::loads::tethered_loads_figure(run);
        crate::output::add_figures(&mut dir, &[("loads", fig)], warn)?;
    }
    dir.commit()
}
