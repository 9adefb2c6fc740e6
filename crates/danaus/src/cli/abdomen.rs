//! `danaus abdomen-study`: the Fig. 13 study of the abdomen's effect (measured, fixed and
//! opposite abdomen) on each model, the prescribed-wings model (62) flown closed loop unless
//! `--open-loop`; tables on stdout, files in the run directory, or one JSON document.

use std::path::Path;

use super::{Ui, list_written, print_json, resolve, spinner};
use crate::{Error, ModelKind, Result};

#[allow(clippy::too_many_arguments)]
pub(super) fn abdomen_study(
    ui: &Ui,
    scenario: Option<&Path>,
    model: Option<ModelKind>,
    open_loop: bool,
    wingbeats: usize,
    out: &Path,
    figures: bool,
    json: bool,
) -> Result<()> {
    crate::analysis::check_abdomen_options(model, open_loop)?;
    let resolved = resolve(&crate::analysis::load_scenario(scenario)?)?;
    ui.warn_resolved(&resolved)?;
    let mut models = match model {
        Some(m) => vec![m],
        None => danaus_analysis::abdomen::DEFAULT_MODELS.to_vec(),
    };
    // (62) open loop tumbles: unless asked for, it is flown closed loop (danaus-control).
    let closed_loop = !open_loop && models.contains(&ModelKind::PrescribedWings);
    if closed_loop {
        models.retain(|m| *m != ModelKind::PrescribedWings);
    }
    // One run directory for both halves, checked and locked before anything runs.
    let mut run = crate::output::RunDir::create_with(out, "abdomen-study", ui.force)?;
    run.note("scenario", resolved.scenario.display_name());
    let mut value = serde_json::Map::new();
    if !models.is_empty() {
        let s = spinner(ui, &format!("abdomen study, {wingbeats} wingbeats"));
        let report = crate::analysis::run_abdomen_study(&resolved, models, wingbeats);
        s.finish_and_clear();
        let report = report?;
        let mut warnings = Vec::new();
        crate::analysis::add_abdomen_study(&mut run, &report, figures, &mut |w| warnings.push(w))?;
        ui.warn_all(&warnings)?;
        if !json {
            ui.say(&report.render_table());
        }
        if let serde_json::Value::Object(m) = serde_json::to_value(&report)
            .map_err(|e| Error::Invalid(format!("abdomen study to JSON: {e}")))?
        {
            value = m;
        }
    }
    if closed_loop {
        let s = spinner(
            ui,
            &format!("closed-loop abdomen study (62), {wingbeats} wingbeats"),
        );
        let study = crate::control::closed_loop_abdomen(&resolved, wingbeats);
        s.finish_and_clear();
        let study = study?;
        let table = crate::control::abdomen::render_table(&study);
        let text = serde_json::to_string_pretty(&study)
            .map_err(|e| Error::Invalid(format!("closed-loop abdomen study to JSON: {e}")))?;
        run.write_bytes("abdomen_study_closed_loop.md", table.as_bytes())?;
        run.write_bytes(
            "abdomen_study_closed_loop.json",
            format!("{text}\n").as_bytes(),
        )?;
        let unsteady: Vec<&str> = study
            .cases
            .iter()
            .filter(|c| !c.steady)
            .map(|c| c.mode.as_str())
            .collect();
        if !unsteady.is_empty() {
            ui.warn_all(&[format!(
                "closed-loop abdomen study (62): not steady for {}",
                unsteady.join(", ")
            )])?;
        }
        if !json {
            ui.say(&table);
        }
        value.insert(
            "closed_loop_prescribed_wings".into(),
            serde_json::to_value(&study)
                .map_err(|e| Error::Invalid(format!("abdomen study to JSON: {e}")))?,
        );
    }
    let written = run.commit()?;
    if json {
        return print_json(serde_json::Value::Object(value), &written);
    }
    list_written(ui, out, &written);
    Ok(())
}
