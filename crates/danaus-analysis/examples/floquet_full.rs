//! Prints the Floquet analysis of the Monarch's full model (57) driven by the (61) torques
//! of the (62) orbit, open loop and with joint feedback (the numbers in
//! docs/equations/danaus-analysis.md):
//! `cargo run --release -p danaus-analysis --example floquet_full [FREQUENCY_HZ ...]`
//! (joint-feedback frequencies, default 120; 0 is open loop, where Newton's
//! central-difference Jacobian leaves the linear regime, |mu| ~ 2e5, and may not converge).

use danaus_analysis::floquet::{
    FloquetOptions, FloquetProblem, analyse, analyse_full_with, orbit_torques,
};
use danaus_dynamics::JointGains;
use danaus_dynamics::ModelKind;

fn main() {
    let mut problem = FloquetProblem::monarch(ModelKind::PrescribedWings);
    // The start where the (62) retry of `analyse` succeeds.
    problem.initial.velocity = [1.3434, 0.0, -1.1157];
    problem.initial.thorax_pitch = Some(40f64.to_radians());
    problem.initial.angular_velocity = Some([0.0; 3]);
    let base = FloquetOptions {
        cross_check: false,
        convergence_wingbeats: 0,
        ..FloquetOptions::default()
    };
    let t = std::time::Instant::now();
    let thorax = match analyse(&problem, &base) {
        Ok(r) => r,
        Err(e) => return println!("(62): {e}"),
    };
    println!(
        "(62) in {:.2} s: {:?}",
        t.elapsed().as_secs_f64(),
        thorax.multipliers
    );
    problem.model = ModelKind::Full;
    let t = std::time::Instant::now();
    let torques = match orbit_torques(&problem, &base, &thorax) {
        Ok(r) => r,
        Err(e) => return println!("torques: {e}"),
    };
    println!(
        "torques in {:.2} s: {} nodes, error {:.3e} of {:.3e}",
        t.elapsed().as_secs_f64(),
        torques.nodes(),
        torques.interpolation_error(),
        torques.scale()
    );
    let mut freqs: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if freqs.is_empty() {
        freqs.push(120.0);
    }
    for f in freqs {
        let options = FloquetOptions {
            cross_check: true,
            convergence_wingbeats: 0,
            joint_feedback: JointGains {
                frequency_hz: f,
                ..JointGains::default()
            },
            ..FloquetOptions::default()
        };
        let t = std::time::Instant::now();
        match analyse_full_with(&problem, &options, &thorax, &torques) {
            Ok(r) => println!(
                "{} Hz in {:.2} s\n{}",
                f,
                t.elapsed().as_secs_f64(),
                r.render_table()
            ),
            Err(e) => println!("full, {f} Hz: {e}"),
        }
    }
}
