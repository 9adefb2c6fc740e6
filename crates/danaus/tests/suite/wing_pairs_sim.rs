//! `simulate` on the four-winged test insect (`data/scenarios/dragonfly_like_hover.toml`):
//! models (63) and (62) run on every wing pair, (57) is a typed error saying why, and the
//! binary writes its trajectory.

use std::path::Path;
use std::process::Command;

use danaus::{Duration, ModelKind, Resolved, Scenario, simulate};
use danaus_lie::Vec3;

fn scenario_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenarios/dragonfly_like_hover.toml")
}

fn scenario(model: ModelKind, wingbeats: f64) -> Scenario {
    let mut s = Scenario::load(&scenario_path()).unwrap();
    s.model = model;
    s.duration = Duration::Wingbeats(wingbeats);
    s
}

/// The whole insect's mass centre at a sample, from every link of the linked body.
fn mass_centre(resolved: &Resolved, t: f64, x: &Vec3, r: &danaus_lie::Mat3) -> Vec3 {
    let body = danaus::pairs::linked_body(resolved).unwrap();
    let mut c = Vec3::zeros();
    for (i, l) in body.links().iter().enumerate() {
        let q = body.link_motion(i, t).attitude;
        c += (l.body.joint + q * l.body.centre_of_mass) * l.body.mass;
    }
    x + r * c / body.total_mass()
}

/// Model (63) without air: the thorax attitude is prescribed, so the x-rows are the whole
/// insect's linear momentum and its mass centre falls at g on a parabola, whatever the four
/// wings do; a run that dropped the hind pair would put the mass centre elsewhere.
#[test]
fn four_wing_63_in_vacuum_drops_the_whole_mass_centre_at_g() {
    let mut s = scenario(ModelKind::PrescribedThorax, 1.0);
    s.dynamics.aerodynamics = false;
    s.integrator.rtol = 1e-11;
    s.integrator.atol = 1e-14;
    let resolved = s.resolve().unwrap();
    assert_eq!(resolved.insect.wing_pair_count(), 2);
    let traj = danaus::simulate::simulate_resolved(&resolved, &mut |_| {}).unwrap();
    assert_eq!(traj.samples.len(), resolved.output_times().len());
    let c = |k: usize| {
        let p = &traj.samples[k];
        mass_centre(&resolved, p.t, &p.position, &p.attitude)
    };
    let (c0, c1, t1) = (c(0), c(1), traj.samples[1].t - traj.samples[0].t);
    // The mass-centre velocity at t0 from the first interval, with the parabola's term.
    let g = resolved.insect.gravity;
    let v0 = (c1 - c0) / t1 - Vec3::z() * (0.5 * g * t1);
    let mut worst = 0.0f64;
    for (k, p) in traj.samples.iter().enumerate() {
        let t = p.t - traj.samples[0].t;
        let expect = c0 + v0 * t + Vec3::z() * (0.5 * g * t * t);
        worst = worst.max((c(k) - expect).norm());
    }
    // rtol 1e-11 on positions of ~1e-3 m (the fall over 1/36 s is 4 mm): 1e-10 m is ten
    // times the tolerance on the largest coordinate.
    assert!(worst < 1e-10, "mass centre off the parabola by {worst:e} m");
    // The thorax itself does not fall on a parabola: the wings shake it.
    let p = &traj.samples[traj.samples.len() / 2];
    let t = p.t - traj.samples[0].t;
    let thorax_parabola =
        traj.samples[0].position + (traj.samples[1].position - traj.samples[0].position) / t1 * t;
    assert!((p.position - thorax_parabola).norm() > 1e-6);
}

/// Model (62) with air and gravity on the symmetric hover: lateral motion, roll and yaw
/// stay at rounding (both pairs are mirror pairs on symmetric laws).
#[test]
fn four_wing_62_hover_keeps_its_plane_of_symmetry() {
    let traj = simulate(&scenario(ModelKind::PrescribedWings, 2.0)).unwrap();
    let mut worst = 0.0f64;
    for s in &traj.samples {
        let [roll, _, yaw] = s.euler_angles();
        worst = worst
            .max(s.position.y.abs() / 1e-3)
            .max(s.velocity.y.abs())
            .max(roll.abs())
            .max(yaw.abs())
            .max(s.angular_velocity.x.abs() / 100.0)
            .max(s.angular_velocity.z.abs() / 100.0);
        assert!(s.aero_force.iter().all(|v| v.is_finite()));
    }
    // Rounding: 1e-12 of the unit scales (mm, m/s, rad, 100 rad/s).
    assert!(worst < 1e-12, "symmetry broken by {worst:e}");
    // The four wings carry the insect: an upward mean force of the order of its weight.
    let n = traj.samples.len() - 1;
    let mean_up = -traj.samples[..n]
        .iter()
        .map(|s| s.aero_force.z)
        .sum::<f64>()
        / n as f64;
    let resolved = scenario(ModelKind::PrescribedWings, 2.0).resolve().unwrap();
    let weight = resolved.insect.total_mass() * resolved.insect.gravity;
    assert!(
        mean_up > 0.1 * weight && mean_up < 10.0 * weight,
        "{mean_up} vs {weight}"
    );
}

#[test]
fn four_wing_57_is_a_typed_error_saying_why() {
    let e = simulate(&scenario(ModelKind::Full, 0.5))
        .unwrap_err()
        .to_string();
    assert!(e.contains("dragonfly_like_hover"), "{e}");
    assert!(
        e.contains("(57)") && e.contains("wing, hind") && e.contains("SO(3)^4"),
        "{e}"
    );
    assert!(e.contains("(62)") && e.contains("(63)"), "{e}");
}

#[test]
fn danaus_simulate_writes_the_four_wing_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("four");
    let o = Command::new(env!("CARGO_BIN_EXE_danaus"))
        .args(["--quiet", "simulate"])
        .arg(scenario_path())
        .arg("--out")
        .arg(&out)
        .arg("--no-figures")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    // Three wingbeats at the scenario's samples per wingbeat, plus the header and t0.
    let resolved = Scenario::load(&scenario_path()).unwrap().resolve().unwrap();
    assert_eq!(csv.lines().count(), resolved.output_times().len() + 1);
    assert!(out.join("trajectory.mcap").exists());
}

/// The commands built on the one-pair multibody model refuse a four-winged insect with
/// exit 1 and one line naming the pairs, instead of analysing its fore pair alone.
#[test]
fn one_pair_commands_refuse_the_four_wing_insect() {
    let dir = tempfile::tempdir().unwrap();
    for (k, command) in [
        &["floquet", "--model", "thorax"][..],
        &["trim", "--model", "position"][..],
        &["abdomen-study", "--wingbeats", "2"][..],
    ]
    .iter()
    .enumerate()
    {
        let out = dir.path().join(format!("o{k}"));
        let o = Command::new(env!("CARGO_BIN_EXE_danaus"))
            .arg("--quiet")
            .arg(command[0])
            .arg(scenario_path())
            .args(&command[1..])
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{command:?}: {err}");
        assert!(
            err.contains("one wing pair") && err.contains("hind"),
            "{command:?}: {err}"
        );
        assert!(!out.exists(), "{command:?}");
    }
}
