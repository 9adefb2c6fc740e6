//! The Monarch's power curve: model (63) trimmed for level forward flight at 0.5 to
//! 3 m/s (authors' kinematics; free: stroke amplitude, mean stroke, pitch offset, frequency), each
//! trim warm-started from the previous speed, and the mean aerodynamic and joint power of
//! each trimmed wingbeat.
//!
//! `cargo run -p danaus-control --example power_curve` prints the table as CSV.

use danaus_control::steady::power_curve_spec;
use danaus_control::{Parameter, power_curve};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let spec = power_curve_spec();
    let speeds: Vec<f64> = (0..=10).map(|i| 0.5 + 0.25 * i as f64).collect();
    let curve = power_curve(
        &Insect::monarch(),
        &FlightKinematics::monarch_paper(),
        &spec,
        &speeds,
    )?;
    println!(
        "speed_mps,residual,iterations,stroke_amplitude,mean_stroke_deg,pitch_offset_deg,\
         frequency,mean_force_z_over_weight,aerodynamic_power_w,joint_power_w"
    );
    for point in &curve {
        let Some(f) = &point.flight else {
            eprintln!(
                "{} m/s: {}",
                point.speed_mps,
                point.failure.as_deref().unwrap_or("")
            );
            continue;
        };
        let p = |q: Parameter| f.parameters[q.name()];
        println!(
            "{},{:.1e},{},{:.4},{:.3},{:.3},{:.4},{:.6},{:.4e},{:.4e}",
            point.speed_mps,
            f.residual,
            f.iterations,
            p(Parameter::StrokeAmplitude),
            p(Parameter::MeanStroke).to_degrees(),
            p(Parameter::PitchOffset).to_degrees(),
            p(Parameter::Frequency),
            -f.means.aerodynamic_force[2] / f.weight,
            f.means.aerodynamic_power,
            f.means.joint_power,
        );
    }
    Ok(())
}
