//! Spanwise quadrature convergence study for the Monarch (docs/equations/danaus-aero.md).
//!
//! Monarch planform and the authors' kinematics fit (danaus-kinematics), thorax pitching as
//! fitted and translating at the paper's initial velocity [1.0, 0, -0.3] m/s (forward
//! flight) or at rest (hover), 400 instants over one wingbeat. For each node count the
//! error of the right-wing force and root moment against a 64 x 16-node composite rule:
//! the worst instant (relative to the largest reference value over the beat) and the
//! wingbeat-mean force (relative to the mean force's norm).
//!
//! Run: `cargo run --release -p danaus-aero --example convergence`

use danaus_aero::{AeroOptions, BladeElements, QuasiSteadyModel, ThoraxState, WingState};
use danaus_kinematics::FlightKinematics;
use danaus_lie::{Vec3, WingSide};
use danaus_morphology::Insect;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let insect = Insect::monarch();
    let planform = insect.wing();
    let kinematics = FlightKinematics::monarch_paper();
    let period = 1.0 / kinematics.frequency();
    let samples = 400;
    let options = AeroOptions {
        added_mass: true,
        ..AeroOptions::default()
    };
    // Reference: the split rule at 256 nodes; cross-checked below against a 64 x 16 composite.
    let reference = QuasiSteadyModel::new(
        planform,
        insect.air_density,
        AeroOptions {
            nodes: 256,
            ..options.clone()
        },
    )?;
    let composite = QuasiSteadyModel::from_elements(
        BladeElements::composite(planform.span(), 64, 16, |r| planform.chord(r))?,
        insect.air_density,
        options.clone(),
    )?;
    for (name, velocity) in [
        (
            "forward flight, x_dot = [1.0, 0, -0.3] m/s",
            Vec3::new(1.0, 0.0, -0.3),
        ),
        ("hover, thorax translation at rest", Vec3::zeros()),
    ] {
        let states: Vec<(ThoraxState, WingState)> = (0..samples)
            .map(|k| {
                let t = period * k as f64 / samples as f64;
                let body = kinematics.thorax(t);
                let w = kinematics.right_wing(t);
                (
                    ThoraxState {
                        attitude: body.attitude,
                        velocity,
                        angular_velocity: body.angular_velocity,
                        acceleration: Vec3::zeros(),
                        angular_acceleration: body.angular_acceleration,
                    },
                    WingState {
                        side: WingSide::Right,
                        root: insect.right_wing_root(),
                        attitude: w.attitude,
                        angular_velocity: w.angular_velocity,
                        angular_acceleration: w.angular_acceleration,
                    },
                )
            })
            .collect();
        let wind = Vec3::zeros();
        let refs: Vec<_> = states
            .iter()
            .map(|(b, w)| reference.wing_load(b, w, &wind))
            .collect();
        let f_max = refs.iter().map(|l| l.force.norm()).fold(0.0, f64::max);
        let m_max = refs.iter().map(|l| l.moment.norm()).fold(0.0, f64::max);
        let f_mean: Vec3 = refs.iter().map(|l| l.force).sum::<Vec3>() / samples as f64;
        let composite_error = states
            .iter()
            .zip(&refs)
            .map(|((b, w), r)| (composite.wing_load(b, w, &wind).force - r.force).norm())
            .fold(0.0, f64::max);
        println!(
            "\n{name}: max |F| = {f_max:.4e} N, |mean F| = {:.4e} N; 64x16 composite vs reference: {:.2e}",
            f_mean.norm(),
            composite_error / f_max
        );
        println!(
            "| nodes | split | mean nodes used | max force error | max moment error | mean force error |"
        );
        println!("|---|---|---|---|---|---|");
        for (nodes, split_span) in [2usize, 4, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64]
            .into_iter()
            .flat_map(|n| [(n, true), (n, false)])
        {
            let model = QuasiSteadyModel::new(
                planform,
                insect.air_density,
                AeroOptions {
                    nodes,
                    split_span,
                    ..options.clone()
                },
            )?;
            let (mut ef, mut em) = (0.0f64, 0.0f64);
            let mut mean = Vec3::zeros();
            let used: usize = states
                .iter()
                .map(|(b, w)| model.spanwise(b, w, &wind).elements.len())
                .sum();
            for ((b, w), r) in states.iter().zip(&refs) {
                let l = model.wing_load(b, w, &wind);
                ef = ef.max((l.force - r.force).norm());
                em = em.max((l.moment - r.moment).norm());
                mean += l.force / samples as f64;
            }
            println!(
                "| {nodes} | {split_span} | {:.1} | {:.2e} | {:.2e} | {:.2e} |",
                used as f64 / samples as f64,
                ef / f_max,
                em / m_max,
                (mean - f_mean).norm() / f_mean.norm()
            );
        }
    }
    Ok(())
}
