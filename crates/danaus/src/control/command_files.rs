//! The files and warnings of a flown command profile (`danaus fly --command FILE` and
//! Python's `danaus.control.fly_command` write them through these, so both say the same).

use crate::control::command::{CommandFlight, CommandReport, command_csv};
use crate::error::{Error, Result};
use crate::output::RunDir;

/// Writes `command.json` (the tracking per leg and the family, [`CommandReport`]) and
/// `command.csv` (per wingbeat, [`command_csv`]) of `flight` into `run`.
///
/// # Errors
/// The run directory's write errors; a report with no JSON form.
pub fn add_command_files(run: &mut RunDir, flight: &CommandFlight) -> Result<()> {
    let json = serde_json::to_string_pretty(&flight.report)
        .map_err(|e| Error::Invalid(format!("command.json: {e}")))?;
    run.write_bytes("command.json", (json + "\n").as_bytes())?;
    run.write_bytes("command.csv", command_csv(&flight.tracked)?.as_bytes())
}

/// The warnings of a flown profile, one line each: wingbeats whose command the family's
/// grid clamped, wingbeats whose parameters the bounds clipped, waypoints not reached.
pub fn command_warnings(report: &CommandReport) -> Vec<String> {
    let mut warnings = Vec::new();
    if report.clamped_wingbeats > 0 {
        warnings.push(format!(
            "fly --command: {} wingbeats commanded outside the family's grid were clamped to it",
            report.clamped_wingbeats
        ));
    }
    if report.saturated_wingbeats > 0 {
        warnings.push(format!(
            "fly --command: the bounds clipped the parameters in {} wingbeats",
            report.saturated_wingbeats
        ));
    }
    for l in &report.legs {
        if l.reached == Some(false) {
            warnings.push(format!(
                "fly --command: waypoint leg {} not reached ({:.3} m away after {} wingbeats)",
                l.leg, l.final_position_error, l.wingbeats
            ));
        }
    }
    warnings
}
