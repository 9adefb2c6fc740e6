//! `danaus.control.fly_command`: a command profile flown on (62) under the scheduled LQR
//! (the facade's [`danaus::control::fly_command`], `danaus fly --command FILE`).

use std::path::PathBuf;

use danaus::control::{CommandProfile, add_command_files, command_warnings, fly_command as fly};
use danaus::output::RunDir;
use danaus::{ModelKind, Scenario};
use pyo3::prelude::*;

use crate::errors::IntoPyResult;
use crate::scenario::scenario_arg;
use crate::trim::{TrimOptions, request};

/// Flies the command profile in `command` (a TOML file as `danaus fly --command` reads:
/// `[family]`, `[outer]`, `[[segment]]`, `[[waypoint]]`) on the free thorax (62),
/// releasing the GIL: the family of trims over its forward speeds, climb rates and turn
/// rates, the LQR designed at each and scheduled over them, the outer loop on position
/// and heading.
///
/// - `scenario`: a `Scenario`, a path, or None (the embedded Monarch), flown as (62).
/// - `free`: the trims' free parameters (names), default the forward set.
/// - `out`: a directory to write `command.json` and `command.csv` into, as the command
///   line does (no figure).
///
/// Returns `command.json`'s object as a dict (`family`, `legs` with each leg's velocity
/// and position errors, `wingbeats_flown`, ...); the profile's warnings (clamped commands,
/// clipped parameters, a waypoint not reached) are Python `UserWarning`s. Raises
/// `InvalidInputError` (a command file with a bad key, naming the segment), the trims'
/// and designs' `AnalysisError` naming the grid point, and the scenario's errors.
#[pyfunction]
#[pyo3(signature = (command, scenario = None, *, free = None, out = None))]
pub fn fly_command<'py>(
    py: Python<'py>,
    command: PathBuf,
    scenario: Option<&Bound<'_, PyAny>>,
    free: Option<Vec<String>>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut s: Scenario = scenario_arg(scenario)?;
    s.model = ModelKind::PrescribedWings;
    let trim = request(
        TrimOptions {
            model: Some("thorax"),
            target: "forward",
            velocity: None,
            cost: "change",
        },
        free,
    )?;
    let flight = py
        .detach(|| -> danaus::Result<_> {
            let profile = CommandProfile::load(&command)?;
            let resolved = s.resolve()?;
            let flight = fly(&resolved, &trim, &profile)?;
            if let Some(dir) = &out {
                let mut run = RunDir::create(dir, "fly")?;
                run.note("scenario", resolved.scenario.display_name());
                run.note("command", &command.display().to_string());
                add_command_files(&mut run, &flight)?;
                run.commit()?;
            }
            Ok(flight)
        })
        .py()?;
    crate::warn_all(py, &command_warnings(&flight.report))?;
    crate::json::to_dict(py, &flight.report, "command.json")
}
