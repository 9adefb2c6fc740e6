//! End to end: a scenario file -> simulate -> trajectory.csv, checked against the
//! physics the columns must satisfy.

use std::path::PathBuf;

use danaus::output::csv::COLUMNS;
use danaus::{Duration, Scenario, simulate};

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn shipped_scenario_writes_csv_with_the_required_header_and_physical_values() {
    let path = workspace().join("data/scenarios/monarch_paper_x.toml");
    let mut s = Scenario::load(&path).unwrap();
    assert_eq!(s, {
        let mut d = Scenario::monarch_default();
        d.base_dir = s.base_dir.clone();
        d
    });
    s.duration = Duration::Wingbeats(2.0);
    let traj = simulate(&s).unwrap();
    let dir = tempfile::tempdir().unwrap();
    danaus::output::write_run(dir.path(), &s.resolve().unwrap(), &traj, false, &mut |_| {})
        .unwrap();
    let (header, rows) = read_csv(&dir.path().join("trajectory.csv"));
    assert_eq!(
        &header[..7],
        ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"]
    );
    assert_eq!(header, COLUMNS);
    assert_eq!(rows.len(), traj.samples.len());
    assert_eq!(rows.len(), 2 * 100 + 1);
    assert!(
        rows.iter().all(|r| r.len() == header.len()),
        "one value per column"
    );
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // Starts where the scenario says.
    assert_eq!(&rows[0][1..7], &[0.0, 0.0, 0.0, 1.0, 0.0, -0.3]);
    let col = |name: &str| COLUMNS.iter().position(|c| *c == name).unwrap();
    for r in &rows {
        // Symmetric wings in a symmetric flight: no side force, no lateral motion.
        assert!(r[col("y_m")].abs() < 1e-12 && r[col("vy_mps")].abs() < 1e-12);
    }
    // The velocity column is the derivative of the position column (central differences
    // of the dense output, O(dt^2) with dt = 1/(100 f)).
    for k in 1..rows.len() - 1 {
        let dt = rows[k + 1][0] - rows[k - 1][0];
        for (p, v) in [(1, 4), (3, 6)] {
            let fd = (rows[k + 1][p] - rows[k - 1][p]) / dt;
            assert!(
                (fd - rows[k][v]).abs() < 2e-2,
                "t = {}: {fd} vs {}",
                rows[k][0],
                rows[k][v]
            );
        }
    }
}

/// The coupling force of eq. (63), `-sum_i (J_i12 Omega_dot + J_i13 Omega_i_dot + K_i12
/// Omega + K_i13 Omega_i)`, is minus the second time derivative of the mass-weighted
/// relative position of the links, `c(t) = sum_i m_i R (mu_i + Q_i nu_i)` (the closed form
/// of `docs/equations/danaus.md`). Computed here from the sampled attitudes alone, by
/// Richardson-extrapolated central differences, and compared with the simulated
/// `coupling_force` (which the facade derives from the dynamics as
/// `m x_ddot - F_aero - m g`): an independent check of (63)'s coupling terms.
#[test]
fn coupling_force_is_minus_the_second_derivative_of_the_link_mass_moment() {
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(1.0);
    s.output.samples_per_wingbeat = 800;
    let traj = simulate(&s).unwrap();
    let mass = s.resolve().unwrap().insect.mass_model();
    let links = [mass.right_wing, mass.left_wing, mass.abdomen];
    let c: Vec<nalgebra::Vector3<f64>> = traj
        .samples
        .iter()
        .map(|x| {
            let q = [
                x.right_wing_attitude,
                x.left_wing_attitude,
                x.abdomen_attitude,
            ];
            links
                .iter()
                .zip(q)
                .map(|(l, q)| l.mass * (x.attitude * (l.joint + q * l.centre_of_mass)))
                .sum()
        })
        .collect();
    let dt = traj.samples[1].t - traj.samples[0].t;
    let d2 = |k: usize, m: usize| {
        let h = m as f64 * dt;
        (c[k + m] - 2.0 * c[k] + c[k - m]) / (h * h)
    };
    let peak = traj
        .samples
        .iter()
        .map(|x| x.coupling_force.norm())
        .fold(0.0, f64::max);
    assert!(peak > 1e-4, "the coupling force is not negligible: {peak}");
    let mut worst = 0.0f64;
    for k in 2..c.len() - 2 {
        // D(h) has error ~ h^2; (4 D(h) - D(2h)) / 3 removes it, and |D(h) - D(2h)| / 3
        // estimates D(h)'s own error (Richardson), which bounds the O(h^4) remainder.
        let (a, b) = (d2(k, 1), d2(k, 2));
        let extrapolated = (4.0 * a - b) / 3.0;
        let estimate = (a - b).norm() / 3.0;
        let err = (extrapolated + traj.samples[k].coupling_force).norm();
        worst = worst.max(err / peak);
        // The simulated force itself is exact to the integrator's tolerance (1e-8
        // relative), the differences to round-off |c| eps / h^2, far below the estimate.
        assert!(
            err <= estimate + 1e-6 * peak,
            "t = {}: |D + F_coupling| = {err:e} above the Richardson estimate {estimate:e}",
            traj.samples[k].t
        );
    }
    assert!(worst < 1e-3, "worst relative error {worst:e}");
}

#[test]
fn coupling_force_has_zero_mean_over_a_wingbeat() {
    // The coupling force of eq. (63) is minus the second derivative of the mass-weighted
    // relative position of the wings and abdomen, a periodic function: its mean over one
    // wingbeat vanishes (the trapezoid rule on a periodic integrand is spectrally exact).
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(1.0);
    s.output.samples_per_wingbeat = 400;
    let traj = simulate(&s).unwrap();
    let n = traj.samples.len() - 1;
    let mean: nalgebra::Vector3<f64> = traj.samples[..n]
        .iter()
        .map(|s| s.coupling_force)
        .sum::<nalgebra::Vector3<f64>>()
        / n as f64;
    let peak = traj
        .samples
        .iter()
        .map(|s| s.coupling_force.norm())
        .fold(0.0, f64::max);
    assert!(peak > 1e-4, "the coupling force is not negligible: {peak}");
    assert!(
        mean.norm() < 1e-9 * peak.max(1.0),
        "mean {mean:?} vs peak {peak}"
    );
}

#[test]
fn scenario_with_kinematics_from_the_shipped_synthetic_trial_simulates() {
    let trial = workspace().join("data/trials/monarch_synthetic.csv");
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        format!(
            "name = \"from-trial\"\nkinematics = {{ trial = {:?} }}\n[duration]\nwingbeats = 1\n",
            trial.display().to_string()
        ),
    )
    .unwrap();
    let s = Scenario::load(&scenario).unwrap();
    let k = s.resolve().unwrap().kinematics;
    // The synthetic trial encodes the authors' kinematics at 10.2247 Hz, beta 25.43 deg.
    assert!(
        (k.frequency() - 10.2247).abs() < 0.05,
        "f = {}",
        k.frequency()
    );
    assert!((k.stroke_plane_angle().to_degrees() - 25.4292).abs() < 1.0);
    let traj = simulate(&s).unwrap();
    assert!(
        traj.samples
            .iter()
            .all(|s| s.position.iter().all(|v| v.is_finite()))
    );
}

#[test]
fn prescribed_wings_and_full_models_run_and_agree() {
    // (57) driven by the computed torques of (61) from a state on the prescribed motion
    // reproduces (62); the thorax then pitches freely, unlike (63).
    let mut s = Scenario::monarch_default();
    s.duration = Duration::Wingbeats(1.0);
    s.model = danaus::ModelKind::PrescribedWings;
    let w = simulate(&s).unwrap();
    s.model = danaus::ModelKind::Full;
    let f = simulate(&s).unwrap();
    for (x, y) in w.samples.iter().zip(&f.samples) {
        assert!((x.position - y.position).norm() < 1e-5, "t = {}", x.t);
        assert!((x.attitude - y.attitude).norm() < 1e-5, "t = {}", x.t);
        assert!(
            x.joint_torques
                .iter()
                .all(|v| v.iter().all(|c| c.is_finite()))
        );
    }
    let dir = tempfile::tempdir().unwrap();
    danaus::output::write_run(dir.path(), &s.resolve().unwrap(), &f, false, &mut |_| {}).unwrap();
}
