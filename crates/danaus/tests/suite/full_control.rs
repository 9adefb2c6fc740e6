//! `danaus trim --model full`: the full model (57) with computed torques trimmed from the
//! command line; `trim.json` carries the joint means, and the trimmed scenario (model (57)
//! on the trimmed kinematics) returns to its start after one wingbeat.

use super::control_cli::{danaus, first_last, json};

/// A cheap spec: the (62) trim of the recorded forward flight (`trim --model thorax`,
/// seconds), whose `trimmed.toml` is the start of `trim --model full` (the (62) orbit is a
/// (57) orbit: no iteration, only the variational system of (57) at the start and at the
/// end; about 30 s in the test profile), at the facade's (57) integrator (rtol 1e-9) and tolerance 1e-7. The trimmed
/// scenario flies one wingbeat of (57) with the dynamics'
/// computed torques: its end velocity, attitude and angular velocity return to the start
/// within the trim tolerance plus the integration error of one wingbeat at rtol 1e-9 over
/// some 200 adaptive steps (the simulation steps to its output times, the trim did not):
/// `tol + 200 rtol (1 + |y|)` with `|y|` the O(10 rad/s) thorax rate.
#[test]
fn trim_of_the_full_model_and_its_trimmed_scenario_return_after_one_wingbeat() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("trim62");
    let o = danaus(&["-q", "trim", "--model", "thorax"], Some(&first));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.path().join("trim");
    let o = danaus(
        &[
            "-q",
            "trim",
            first.join("trimmed.toml").to_str().unwrap(),
            "--model",
            "full",
        ],
        Some(&out),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = json(&out.join("trim.json"));
    let tolerance = 1e-7;
    let residual = t["residual"].as_f64().unwrap();
    assert!(residual < tolerance, "{residual}");
    // The (57) state has 27 coordinates besides the position: 27 multipliers.
    assert_eq!(t["open_loop_multipliers"].as_array().unwrap().len(), 27);
    // The joint means: the energy balance of the trimmed wingbeat (docs/control.md) makes
    // the joint power exceed the power given to the air by the weight times the climb,
    // 0.0030205 N x 0.38 m/s = 1.15 mW; 5 % covers the 400-sample trapezoid rule and the
    // kinetic-energy change of a residual-1e-7 orbit.
    let j = &t["joints"];
    let (pj, pa) = (
        j["total_joint_power_w"].as_f64().unwrap(),
        j["aerodynamic_power_w"].as_f64().unwrap(),
    );
    let climb = 0.0030205 * 0.38;
    assert!(((pj - pa) - climb).abs() < 0.05 * climb, "{pj} {pa}");
    assert_eq!(j["mean_torque_nm"].as_array().unwrap().len(), 3);

    let sim = dir.path().join("sim");
    let o = danaus(
        &[
            "-q",
            "simulate",
            out.join("trimmed.toml").to_str().unwrap(),
            "--no-figures",
        ],
        Some(&sim),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (header, first, last) = first_last(&sim.join("trajectory.csv"));
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let bound = tolerance + 200.0 * 1e-9 * 10.0;
    for c in [
        "vx_mps",
        "vy_mps",
        "vz_mps",
        "roll_rad",
        "pitch_rad",
        "yaw_rad",
        "omega_x_radps",
        "omega_y_radps",
        "omega_z_radps",
        "phi_r_rad",
        "theta_r_rad",
        "psi_r_rad",
    ] {
        let d = (last[col(c)] - first[col(c)]).abs();
        assert!(d < bound, "{c}: {d:e} >= {bound:e}");
    }
    let period = last[col("t_s")] - first[col("t_s")];
    let dx = last[col("x_m")] - first[col("x_m")];
    assert!((dx / period - 1.30).abs() < bound, "{}", dx / period);
}
