//! `wingbeats.csv` of a closed-loop flight: one row per wingbeat start with the state,
//! danaus-control's errors, the saturation flag, the wind and every parameter flown (`_rad`
//! angles, `_nd` relative changes). One writer serves `danaus fly` and the Python package.

use std::path::Path;

use danaus_control::Parameter;

use crate::control::Flight;
use crate::error::{Error, Result};
use crate::output::csv::{Cell, CsvTable, Unit, column_name};

/// The columns of `wingbeats.csv` before the parameters: the state at the wingbeat
/// start, danaus-control's errors, the saturation flag and the wind.
pub const LOG_COLUMNS: [&str; 19] = [
    "wingbeat_count",
    "t_s",
    "vx_mps",
    "vy_mps",
    "vz_mps",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "p_radps",
    "q_radps",
    "r_radps",
    "velocity_error_mps",
    "airspeed_error_mps",
    "attitude_error_deg",
    "angular_velocity_error_radps",
    "saturated_flag",
    "wind_x_mps",
    "wind_y_mps",
    "wind_z_mps",
];

/// The unit of a parameter's value: relative changes are dimensionless, the rest radians
/// (`docs/control.md`).
pub fn parameter_unit(p: Parameter) -> Unit {
    use Parameter as P;
    match p {
        P::StrokeAmplitude
        | P::PitchAmplitude
        | P::Frequency
        | P::AbdomenAmplitude
        | P::StrokeAmplitudeDifference => Unit::Dimensionless,
        _ => Unit::Radian,
    }
}

/// The header of `wingbeats.csv`: [`LOG_COLUMNS`], then every parameter flown.
pub fn log_header() -> Vec<String> {
    let mut h: Vec<String> = LOG_COLUMNS.map(String::from).to_vec();
    h.extend(
        Parameter::ALL
            .iter()
            .map(|p| column_name(p.name(), parameter_unit(*p))),
    );
    h
}

/// One row of `wingbeats.csv` per wingbeat start flown, in [`log_header`] order.
pub fn log_rows(flight: &Flight) -> Vec<Vec<Cell<'static>>> {
    flight
        .records
        .iter()
        .map(|r| {
            let mut cells = vec![Cell::Int(r.wingbeat as i64), Cell::Real(r.t)];
            cells.extend(r.velocity.iter().map(|v| Cell::Real(*v)));
            cells.extend(r.euler.iter().map(|v| Cell::Real(v.to_degrees())));
            cells.extend(r.angular_velocity.iter().map(|v| Cell::Real(*v)));
            cells.extend([
                Cell::Real(r.log.velocity_error),
                Cell::Real(r.log.airspeed_error),
                Cell::Real(r.log.attitude_error_deg),
                Cell::Real(r.log.angular_velocity_error),
                Cell::Flag(r.log.saturated),
            ]);
            cells.extend(r.log.wind.iter().map(|v| Cell::Real(*v)));
            cells.extend(r.log.params.iter().map(|v| Cell::Real(*v)));
            cells
        })
        .collect()
}

/// The command line's `wingbeats.csv` text of `flight`.
///
/// # Errors
/// A non-finite value (named by line and column).
pub fn wingbeats_csv(flight: &Flight) -> Result<String> {
    let header = log_header();
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = CsvTable::new(Vec::new(), Path::new("wingbeats.csv"), &names)?;
    for row in log_rows(flight) {
        t.write_row(&row)?;
    }
    String::from_utf8(t.finish()?).map_err(|e| Error::Invalid(format!("wingbeats.csv: {e}")))
}
