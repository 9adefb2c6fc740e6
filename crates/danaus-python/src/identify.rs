//! `danaus.identify`: the coefficient scales, kinematic offsets and start state of model
//! (63), or of the free thorax (62), fitted to a recorded trial (the facade's [`danaus::identify`], `danaus identify`).

use std::path::PathBuf;

use danaus::analysis_core::identify::IdentifyModel;
use danaus::identify::{
    IdentifyRequest, add_identify_figures, add_identify_files, identify_resolved,
    identify_scenario_for,
};
use danaus::output::RunDir;
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::scenario::scenario_arg;

/// Identifies a recorded trial (`danaus identify`), releasing the GIL: the scenario's
/// model (63) flies the trial's fitted kinematics from the trial's first frame, and the
/// free parameters (start state `x0`, `v0`; coefficient scales `lift`, `drag`,
/// `rotational`; kinematic offsets `stroke`, `pitch`, `stroke_plane`; the wing
/// mass-centre offset `wing_mass_centre`; with the scenario's added mass or bodies' loads
/// on, the scales `added_mass`, `body_drag`) are fitted to the recorded thorax position and
/// velocity and/or the measured force by Levenberg-Marquardt on the variational
/// sensitivities, weighted by the trial's own noise (`docs/identification.md`).
///
/// - `trial`: a VICON CSV or XLSX export or a C3D file.
/// - `scenario`: a `Scenario`, a path, or None (the embedded Fig. 12 scenario); its
///   kinematics are replaced by the trial's fit.
/// - `free`: comma-separated parameter names (default `"x0,v0,lift,drag,rotational"`).
/// - `train`: fit on these wingbeats only (`"1-3"`) and predict the others.
/// - `fit`: `"trajectory"` (default), `"force"` or `"both"`.
/// - `model`: `"position"` (default, model (63)) or `"thorax"` (the free thorax (62), by
///   multiple shooting; without `scenario` the embedded one flown as (62)).
/// - `max_iterations`: the iteration cap (default the library's).
/// - `out`: a directory to write `identify.json`, `identified.toml` and the figures
///   into, as `danaus identify` does (also when the fit does not converge).
///
/// Returns `identify.json`'s object as a dict (`converged`, `parameters`, `correlation`,
/// `training`, `prediction`, ...). Raises `InvalidInputError` (unknown names, a training
/// window beyond the trial), `MocapError` and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (trial, scenario = None, *, free = None, train = None, fit = None, model = None, max_iterations = None, out = None))]
#[allow(clippy::too_many_arguments)]
pub fn identify<'py>(
    py: Python<'py>,
    trial: PathBuf,
    scenario: Option<&Bound<'py, PyAny>>,
    free: Option<String>,
    train: Option<String>,
    fit: Option<String>,
    model: Option<String>,
    max_iterations: Option<usize>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = match scenario {
        Some(s) if !s.is_none() => Some(scenario_arg(Some(s))?),
        _ => None,
    };
    let mut request = IdentifyRequest::new(&trial);
    if let Some(f) = free {
        request.free = f;
    }
    request.train = train;
    if let Some(f) = fit {
        request.fit = f;
    }
    if let Some(m) = model {
        request.model = m;
    }
    request.max_iterations = max_iterations;
    let id = py
        .detach(|| -> danaus::Result<_> {
            let model = IdentifyModel::parse(&request.model)
                .map_err(|e| danaus::Error::Analysis(e.into()))?;
            let resolved = identify_scenario_for(base, &trial, model)?.resolve()?;
            let id = identify_resolved(&resolved, &request)?;
            if let Some(dir) = &out {
                let mut run = RunDir::create(dir, "identify")?;
                run.note("scenario", resolved.scenario.display_name());
                run.note("trial", &trial.display().to_string());
                add_identify_files(&mut run, &resolved, &id)?;
                // A figure that cannot be drawn (no font) does not fail the run.
                add_identify_figures(&mut run, &id, &mut |_| {})?;
                run.commit()?;
            }
            Ok(id)
        })
        .py()?;
    crate::json::to_dict(py, &id, "identify.json")
}
