//! Figures of the free-flight commands: a closed-loop flight (velocity and attitude at the
//! wingbeat starts against the trimmed target, their errors, the control parameters flown) and a Monte
//! Carlo (final velocity error per run against the success threshold).

use super::chart::{Curve, Figure, panel};
use crate::control::design::FLY_CONTROLS;
use crate::control::fly::Flight;
use crate::control::monte_carlo::{MonteCarloRow, MonteCarloTable};

/// The flight at its wingbeat starts: velocity (F_I) and 3-2-1 Euler angles against the
/// trim (dashed), the velocity and attitude errors (log10) against the success threshold,
/// and the control parameters flown minus the trimmed ones.
pub fn flight_figure(flight: &Flight, title: &str) -> Figure {
    let k: Vec<f64> = flight.records.iter().map(|r| r.wingbeat as f64).collect();
    let flat = |v: f64| vec![v; k.len()];
    let names = ["x", "y", "z"];
    let mut velocity = Vec::new();
    let mut attitude = Vec::new();
    for a in 0..3 {
        velocity.push(Curve::line(
            &format!("v_{}", names[a]),
            k.clone(),
            flight.records.iter().map(|r| r.velocity[a]).collect(),
            a,
        ));
        velocity.push(Curve::dashed(
            &format!("target v_{}", names[a]),
            k.clone(),
            flat(flight.target_velocity[a]),
            a,
        ));
        let euler = ["roll", "pitch", "yaw"][a];
        attitude.push(Curve::line(
            euler,
            k.clone(),
            flight
                .records
                .iter()
                .map(|r| r.euler[a].to_degrees())
                .collect(),
            a,
        ));
        attitude.push(Curve::dashed(
            &format!("target {euler}"),
            k.clone(),
            flat(flight.target_euler[a].to_degrees()),
            a,
        ));
    }
    let params = FLY_CONTROLS
        .iter()
        .enumerate()
        .map(|(c, p)| {
            let i = p.index();
            Curve::line(
                p.name(),
                k.clone(),
                flight
                    .records
                    .iter()
                    .map(|r| r.log.params[i] - flight.trim_params[i])
                    .collect(),
                c,
            )
        })
        .collect();
    let log = |v: f64| v.max(1e-300).log10();
    let errors = vec![
        Curve::line(
            "|v - v*| (m/s)",
            k.clone(),
            flight
                .records
                .iter()
                .map(|r| log(r.log.velocity_error))
                .collect(),
            0,
        ),
        Curve::line(
            "|log(R*^T R)| (deg)",
            k.clone(),
            flight
                .records
                .iter()
                .map(|r| log(r.log.attitude_error_deg))
                .collect(),
            1,
        ),
        Curve::dashed(
            "success threshold (m/s)",
            k.clone(),
            flat(log(flight.report.success_velocity_mps)),
            5,
        ),
    ];
    Figure {
        title: title.to_string(),
        grid: (4, 1),
        panels: vec![
            panel(
                "thorax velocity at the wingbeat starts (F_I, NED)",
                "wingbeat",
                "velocity (m/s)",
                velocity,
                &[],
            ),
            panel(
                "thorax attitude at the wingbeat starts (3-2-1 Euler angles)",
                "wingbeat",
                "angle (deg)",
                attitude,
                &[],
            ),
            panel(
                "errors at the wingbeat starts",
                "wingbeat",
                "log10 error",
                errors,
                &[],
            ),
            panel(
                "control parameters flown minus the trim",
                "wingbeat",
                "p - p* (rad or relative)",
                params,
                &[],
            ),
        ],
        size: (1000, 1400),
    }
}

/// The final velocity error of each run (log10) against the success threshold.
pub fn monte_carlo_figure(table: &MonteCarloTable) -> Figure {
    let (ok, failed): (Vec<&MonteCarloRow>, Vec<&MonteCarloRow>) =
        table.rows.iter().partition(|r| r.success);
    let log = |v: f64| v.max(1e-300).log10();
    let runs = table.settings.runs.max(1) as f64;
    let threshold = log(table.settings.success_velocity_mps);
    let mut curves = vec![Curve::dashed(
        &format!(
            "success threshold {:.1e} m/s",
            table.settings.success_velocity_mps
        ),
        vec![0.0, runs - 1.0],
        vec![threshold, threshold],
        5,
    )];
    curves.push(Curve::markers(
        &format!("success ({} runs)", ok.len()),
        ok.iter().map(|r| r.run as f64).collect(),
        ok.iter().map(|r| log(r.final_velocity_error)).collect(),
        2,
    ));
    if !failed.is_empty() {
        curves.push(Curve::markers(
            &format!("failure ({} runs)", failed.len()),
            failed.iter().map(|r| r.run as f64).collect(),
            failed.iter().map(|r| log(r.final_velocity_error)).collect(),
            1,
        ));
    }
    Figure {
        title: format!(
            "Monte Carlo: {} runs of {} wingbeats, controller {}",
            table.settings.runs, table.settings.wingbeats, table.settings.controller
        ),
        grid: (1, 1),
        panels: vec![panel(
            "final velocity error per run",
            "run",
            "log10 |v - v*| (m/s)",
            curves,
            &[],
        )],
        size: (900, 600),
    }
}
