//! `danaus fly --model full`: the closed loop of the full model (57) from the command line,
//! a short flight from the (62) trim (whose orbit is a (57) orbit, so the (57) trim of
//! `fly` takes no step).

use super::control_cli::{danaus, json};

/// Sixty wingbeats of (57) under the LQR from the default perturbation (0.1 m/s forward,
/// 0.05 m/s vertical, 1 rad/s pitch rate, 1 deg roll, 2 deg pitch) return to the trim:
/// the command exits 0 (success), the design's largest closed-loop multiplier is below
/// 0.9, and, measured on `trajectory.csv` itself, the mean velocity over the last
/// wingbeat, `(x(t_end) - x(t_end - T)) / T`, is the commanded recorded flight
/// (1.30 m/s forward, 0.38 m/s climb). Bound: a start error of the perturbation's
/// 0.1 m/s contracts on the slowest mode to `0.1 x 0.9^59 = 2e-4` m/s, the mean over a
/// wingbeat deviates by the same order; 1e-3 m/s leaves a factor five, far above the
/// trim tolerance (1e-7) and the flight's integration error (rtol 1e-7 per wingbeat).
#[test]
fn fly_the_full_model_back_to_the_trim() {
    const WINGBEATS: usize = 60;
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("trim62");
    let o = danaus(&["-q", "trim", "--model", "thorax"], Some(&first));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.path().join("fly57");
    let clock = std::time::Instant::now();
    let o = danaus(
        &[
            "-q",
            "fly",
            first.join("trimmed.toml").to_str().unwrap(),
            "--model",
            "full",
            "--wingbeats",
            &WINGBEATS.to_string(),
            "--no-figures",
        ],
        Some(&out),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    eprintln!(
        "fly --model full, {WINGBEATS} wingbeats: {:.1} s",
        clock.elapsed().as_secs_f64()
    );
    let report = json(&out.join("closed_loop.json"));
    assert_eq!(report["success"], true);
    let modulus = report["max_closed_loop_modulus"].as_f64().unwrap();
    assert!(modulus < 0.9, "{modulus}");
    let trim = json(&out.join("trim.json"));
    // The (57) state has 27 coordinates besides the position: 27 multipliers.
    assert_eq!(trim["open_loop_multipliers"].as_array().unwrap().len(), 27);

    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    assert_eq!((rows.len() - 1) % WINGBEATS, 0, "{} rows", rows.len());
    let per_wingbeat = (rows.len() - 1) / WINGBEATS;
    let (a, b) = (&rows[rows.len() - 1 - per_wingbeat], &rows[rows.len() - 1]);
    let period = b[col("t_s")] - a[col("t_s")];
    let mean = |c: &str| (b[col(c)] - a[col(c)]) / period;
    for (c, want) in [("x_m", 1.30), ("y_m", 0.0), ("z_m", -0.38)] {
        let v = mean(c);
        assert!((v - want).abs() < 1e-3, "mean d{c}/dt = {v} (want {want})");
    }
    // The wings are integrated, not prescribed, and stay finite and on their joints.
    for c in ["phi_r_rad", "theta_r_rad", "psi_r_rad"] {
        assert!(rows.iter().all(|r| r[col(c)].is_finite()), "{c}");
    }
}
