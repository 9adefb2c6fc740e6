//! Free flight of the Monarch: trim model (62) for the recorded forward flight
//! (1.30 m/s forward, 0.38 m/s climb), design a per-wingbeat LQR on six kinematic
//! parameters, and fly 200 wingbeats from a perturbed start.
//!
//! `cargo run -p danaus-control --example monarch_free_flight [OUT_DIR]` prints the
//! `trim.json` and `closed_loop.json` reports and, with `OUT_DIR`, writes them with the
//! trimmed kinematics `kinematics.toml`.

use danaus_control::sensitivity::retract;
use danaus_control::{
    Bounds, ClosedLoopReport, Controller, NP, Parameter, Params, PrescribedWings, TrimSpec, apply,
    fly, linearise, lqr, trim,
};
use danaus_dynamics::integrate::IntegratorOptions;
use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
use nalgebra::DMatrix;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let insect = Insect::monarch();
    let options = DynamicsOptions::default();
    let body = Multibody::new(&insect, options.clone())?;
    let k = FlightKinematics::monarch_paper();
    let plant = PrescribedWings::new(&body, &k);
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
    let th = k.thorax(0.0);
    let y0 = PrescribedWings::state(
        &Vec3::zeros(),
        &th.attitude,
        &Vec3::new(1.0, 0.0, -0.3),
        &th.angular_velocity,
    );
    let t = trim::<_, 1, 9, 12, { 9 + 144 + 12 * NP }>(&plant, &y0, &Params::zeros(), &spec)?;
    let controls = danaus_control::FLY_CONTROLS;
    let lin = linearise(&t.sensitivity, &controls)?;
    let design = lqr(&lin, &DMatrix::identity(9, 9), &DMatrix::identity(6, 6))?;
    let trim_report = t.report(
        lin.open_loop_multipliers
            .iter()
            .map(|m| m.modulus())
            .collect(),
    );
    let ctrl = Controller {
        start: t.start,
        params: t.params,
        controls: controls.to_vec(),
        gain: design.gain.clone(),
        bounds: Bounds::default(),
        sensing: danaus_control::WindSensing::Ground,
    };
    // 0.1 m/s forward, 0.05 m/s vertical, 1 rad/s pitch rate, 1 deg roll, 2 deg pitch.
    let mut d = [0.0; 12];
    d[3] = 0.1;
    d[5] = 0.05;
    d[7] = 1.0;
    d[9] = 1f64.to_radians();
    d[10] = 2f64.to_radians();
    let clock = std::time::Instant::now();
    let log = fly(
        &insect,
        &options,
        &k,
        &ctrl,
        &retract(&t.start, &d),
        200,
        &|_| Vec3::zeros(),
        &spec.integrator,
    )?;
    let flight_time = clock.elapsed().as_secs_f64();
    let report = ClosedLoopReport::new(
        design
            .closed_loop_multipliers
            .iter()
            .map(|m| m.modulus())
            .collect(),
        &log,
        1e-4,
    );
    let trimmed = apply(&k, &t.params)?;
    println!("trim.json: {}", serde_json::to_string_pretty(&trim_report)?);
    println!(
        "closed_loop.json: {}",
        serde_json::to_string_pretty(&report)?
    );
    println!(
        "controllability rank {}, Gramian condition {:.2e}, DARE residual {:.1e}, 200 wingbeats in {flight_time:.2} s",
        lin.controllability_rank, lin.gramian_condition, design.dare_residual
    );
    if let Some(dir) = std::env::args().nth(1) {
        let dir = std::path::Path::new(&dir);
        std::fs::create_dir_all(dir)?;
        std::fs::write(
            dir.join("trim.json"),
            serde_json::to_string_pretty(&trim_report)?,
        )?;
        std::fs::write(
            dir.join("closed_loop.json"),
            serde_json::to_string_pretty(&report)?,
        )?;
        trimmed.save(&dir.join("kinematics.toml"))?;
    }
    Ok(())
}
