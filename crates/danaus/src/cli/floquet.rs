//! `danaus floquet`: the periodic orbit of a model and its Floquet multipliers, with the
//! integrator it used; the table on stdout, files in the run directory, or one JSON
//! document.

use std::path::Path;

use super::{Ui, list_written, print_json, resolve, spinner};
use crate::analysis::FloquetRequest;
use crate::{Error, Result};

pub(super) fn floquet(
    ui: &Ui,
    scenario: Option<&Path>,
    request: &FloquetRequest,
    out: &Path,
    figures: bool,
    json: bool,
) -> Result<()> {
    // The options are checked before the scenario is read or the target locked.
    request.validate()?;
    let model = request.model;
    let resolved = resolve(&crate::analysis::load_scenario(scenario)?)?;
    ui.warn_resolved(&resolved)?;
    // The target is checked and locked before the analysis runs.
    let mut run = crate::output::RunDir::create_with(out, "floquet", ui.force)?;
    run.note("scenario", resolved.scenario.display_name());
    run.note("model", &model.to_string());
    let integrator = request.integrator(&resolved);
    ui.say(&format!(
        "integrator: {:?}, rtol {:e}, atol {:e} ({})",
        integrator.method,
        integrator.rtol,
        integrator.atol,
        if request.tolerances.is_some() {
            "--rtol/--atol"
        } else {
            "the scenario's [integrator], tightened to at most 1e-10 / 1e-12"
        }
    ));
    let s = spinner(ui, &format!("Floquet analysis, {model}"));
    let report = request.run(&resolved);
    s.finish_and_clear();
    let report = report?;
    let mut warnings = Vec::new();
    crate::analysis::add_floquet(&mut run, &report, figures, &mut |w| warnings.push(w))?;
    let written = run.commit()?;
    ui.warn_all(&warnings)?;
    if json {
        let value: serde_json::Value =
            serde_json::from_str(&crate::analysis::floquet_json(&report)?)
                .map_err(|e| Error::Invalid(format!("floquet report to JSON: {e}")))?;
        return print_json(value, &written);
    }
    ui.say(&report.render_table());
    list_written(ui, out, &written);
    Ok(())
}
