//! The abdomen-feedback comparison of `docs/control.md`: the (62) Monarch trimmed for the
//! recorded forward flight (1.30 m/s forward, 0.38 m/s climb), its wingbeat-map
//! multipliers open loop, with abdomen-on-thorax pitch feedback inside the wingbeat, with
//! the per-wingbeat LQR, and with both, for a few gains.
//!
//! `cargo run -p danaus-control --example abdomen_feedback [K_THETA K_OMEGA ...]` prints
//! one JSON report per gain pair (default: a small set of pitch gains of both signs).

use danaus_control::{AbdomenFeedback, Parameter, TrimSpec, abdomen_feedback_comparison};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let gains: Vec<[f64; 2]> = if args.is_empty() {
        vec![[-1.0, 0.0], [-0.3, 0.0], [0.3, 0.0], [1.0, 0.0]]
    } else if args.len().is_multiple_of(2) {
        args.chunks(2).map(|c| [c[0], c[1]]).collect()
    } else {
        return Err("give gains in pairs K_THETA K_OMEGA".into());
    };
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
    let k = FlightKinematics::monarch_paper();
    let mut spec = TrimSpec::new(
        vec![
            Parameter::StrokeAmplitude,
            Parameter::MeanStroke,
            Parameter::PitchOffset,
        ],
        Vec3::new(1.30, 0.0, -0.38),
    );
    spec.integrator = IntegratorOptions::adaptive(1e-9, 1e-11);
    spec.tolerance = 1e-7;
    let controls = danaus_control::FLY_CONTROLS;
    for [k_theta, k_omega] in gains {
        let feedback = AbdomenFeedback {
            k_theta,
            k_omega,
            bandwidth_hz: 30.0,
            damping: 0.7,
        };
        let clock = std::time::Instant::now();
        // A gain pair whose trim fails is reported and the next one tried.
        match abdomen_feedback_comparison(&body, &k, &spec, &feedback, &controls) {
            Ok(report) => println!("{}", serde_json::to_string(&report)?),
            Err(e) => eprintln!("k_theta {k_theta}, k_omega {k_omega}: {e}"),
        }
        eprintln!("{:.1} s", clock.elapsed().as_secs_f64());
    }
    Ok(())
}
