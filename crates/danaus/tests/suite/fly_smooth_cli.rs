//! `danaus fly --update blend|jump`, `--estimate`, `--delay`: the smooth update makes the
//! written wing motion continuous across wingbeat starts (the jump does not), the loop
//! flown on a filter's estimate from exact sensors without delay is the true-state loop,
//! the run directory names the settings and holds `estimation.csv`, and bad settings are
//! one-line errors naming the flag or the key.

use std::path::Path;

use danaus::Scenario;
use danaus::control::{ControllerKind, FlyControl, FlyRequest, Perturbation, fly_trimmed_with};
use danaus::trajectory::Sample;
use danaus_control::{EstimationOptions, SensorOptions, UpdateMode, UpdateOptions};

use super::control_cli::{danaus, json, trim_62};

/// The command line's default flight of `wingbeats` from its default perturbation, with
/// `samples` samples per wingbeat.
fn request(wingbeats: usize, samples: usize) -> FlyRequest {
    FlyRequest {
        controller: ControllerKind::Lqr,
        wingbeats,
        perturbation: danaus::control::perturb::DEFAULT_PERTURBATION
            .parse::<Perturbation>()
            .unwrap(),
        gust: None,
        sensing: danaus_control::WindSensing::Ground,
        success_velocity_mps: 1e-4,
        samples_per_wingbeat: samples,
        ..Default::default()
    }
}

/// Flies `control` and returns the flight with its written samples.
fn fly(
    control: &FlyControl,
    wingbeats: usize,
    samples: usize,
) -> (danaus::control::Flight, Vec<Sample>) {
    let (resolved, trimmed) = trim_62();
    let mut written = Vec::new();
    let f = fly_trimmed_with(
        resolved,
        trimmed,
        &request(wingbeats, samples),
        control,
        &mut |s| written.push(*s),
        &mut |_| {},
    )
    .unwrap();
    (f, written)
}

/// The largest residual of the quadratic extrapolation of `v` from three samples to the
/// next, `v_j - (3 v_{j-1} - 3 v_{j-2} + v_{j-3})` (`O(h^3 v''')` where `v` is smooth),
/// over the sample indices `js`.
fn extrapolation_residual(v: &[f64], js: impl Iterator<Item = usize>) -> f64 {
    js.map(|j| (v[j] - (3.0 * v[j - 1] - 3.0 * v[j - 2] + v[j - 3])).abs())
        .fold(0.0, f64::max)
}

/// For the right wing's stroke angle and flapping rate of the written samples (`n` per
/// wingbeat, `w` wingbeats): the largest extrapolation residual onto a wingbeat start
/// (from the three samples before it), and the largest inside the wingbeats (the scale
/// of `h^3 v'''` of a smooth motion).
fn start_and_inside(samples: &[Sample], n: usize, w: usize) -> [(f64, f64); 2] {
    let phi: Vec<f64> = samples.iter().map(|s| s.right_wing.phi).collect();
    let rate: Vec<f64> = samples.iter().map(|s| s.flapping_rate).collect();
    assert_eq!(phi.len(), n * w + 1);
    let starts = || (1..w).map(|k| k * n);
    let inside = || (0..w).flat_map(|k| (k * n + 3..k * n + n).filter(|j| *j >= 3));
    [&phi, &rate].map(|v| {
        (
            extrapolation_residual(v, starts()),
            extrapolation_residual(v, inside()),
        )
    })
}

/// With the blend the written stroke angle and flapping rate extrapolate onto each
/// wingbeat start as smoothly as inside a wingbeat (within tenfold: the blend is C2, its
/// third derivative jumps by `60 dp / d^3`, `(4 / n)^3` smaller than a jump), while the
/// jump's step of the stroke angle `dk (a - a_m) + do` shows as a residual a hundred
/// times the smooth one. Three wingbeats from the command line's default perturbation, whose
/// commands change from wingbeat to wingbeat.
#[test]
fn blend_makes_the_written_wing_motion_continuous_across_wingbeat_starts() {
    let (n, w) = (200, 3);
    let blend = FlyControl {
        update: UpdateOptions::default(),
        estimation: None,
    };
    let (fb, sb) = fly(&blend, w, n);
    let (fj, sj) = fly(&FlyControl::default(), w, n);
    assert_eq!(fb.report.update.mode, UpdateMode::Blend);
    assert_eq!(fj.report.update.mode, UpdateMode::Jump);
    // The commands do change at the starts.
    let step = |f: &danaus::control::Flight| {
        (1..w)
            .map(|k| {
                f.records[k]
                    .log
                    .params
                    .iter()
                    .zip(&f.records[k - 1].log.params)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min)
    };
    assert!(step(&fb) > 1e-4 && step(&fj) > 1e-4);
    let b = start_and_inside(&sb, n, w);
    let j = start_and_inside(&sj, n, w);
    for (name, (bs, bi), (js, ji)) in [("stroke angle", b[0], j[0]), ("rate", b[1], j[1])] {
        eprintln!(
            "{name}: blend start {bs:.2e} inside {bi:.2e}; jump start {js:.2e} inside {ji:.2e}"
        );
        assert!(bs <= 10.0 * bi, "{name}: blend {bs:.2e} vs {bi:.2e}");
    }
    // The jump's step of the stroke angle, `dk (phi - phi_m) + do`, stands out. (Its
    // rate step `d(s (1 + k)) phi_dot` is small at the wingbeat start, near the stroke
    // reversal, and below the sampled rate's extrapolation residual there.)
    let ((js, ji), _) = (j[0], j[1]);
    assert!(js >= 100.0 * ji, "stroke angle: jump {js:.2e} vs {ji:.2e}");
}

/// Exact sensors (no noise, no gyro bias) read at the wingbeat start and no delay: the
/// filter's estimate is the state to round-off, so the loop on the estimate flies the
/// true-state loop's commands and states to 1e-12 (here with the jump: the default
/// flight of the command line).
#[test]
fn the_estimate_from_exact_sensors_without_delay_flies_the_true_state_loop() {
    let mut sensors = SensorOptions::default();
    sensors.rate_gyro.noise_std = 0.0;
    sensors.rate_gyro.bias_std = 0.0;
    sensors.attitude.noise_std = 0.0;
    sensors.velocity.noise_std = 0.0;
    let estimate = FlyControl {
        update: UpdateOptions::JUMP,
        estimation: Some(EstimationOptions {
            sensors,
            ..EstimationOptions::default()
        }),
    };
    let w = 4;
    let (fe, se) = fly(&estimate, w, 4);
    let (fs, ss) = fly(&FlyControl::default(), w, 4);
    assert_eq!(fe.records.len(), w);
    assert_eq!(fe.estimation.len(), w);
    assert!(fs.estimation.is_empty());
    for r in &fe.estimation {
        assert!(r.error_norm() <= 1e-12, "{}", r.error_norm());
    }
    for (a, b) in fe.records.iter().zip(&fs.records) {
        for (x, y) in a.log.params.iter().zip(&b.log.params) {
            assert!((x - y).abs() <= 1e-12, "{x} {y}");
        }
        assert!((a.velocity - b.velocity).norm() <= 1e-12);
    }
    assert_eq!(se.len(), ss.len());
    for (a, b) in se.iter().zip(&ss) {
        assert!((a.position - b.position).norm() <= 1e-12);
        assert!((a.right_wing.phi - b.right_wing.phi).abs() <= 1e-12);
    }
    let e = fe.report.estimation.as_ref().unwrap();
    assert_eq!(e.lag_wingbeats, 0);
    assert!(fs.report.estimation.is_none());
}

/// `fly --update blend --estimate --delay 0.5` writes the trajectory, `estimation.csv`
/// (one row per wingbeat: the true error, the estimate, their difference's norm, the
/// covariance's trace) and a `closed_loop.json` naming the update, the delay and the
/// estimator (lag 1: read at half the wingbeat, used a wingbeat later).
#[test]
fn fly_with_blend_and_estimate_writes_its_settings_and_estimation_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fly");
    let w = "2";
    let o = danaus(
        &[
            "-q",
            "fly",
            "--wingbeats",
            w,
            "--update",
            "blend",
            "--estimate",
            "--delay",
            "0.5",
            "--no-figures",
        ],
        Some(&out),
    );
    // Two wingbeats do not reach the success threshold: exit 1, outputs written.
    assert!(
        out.join("closed_loop.json").exists(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let r = json(&out.join("closed_loop.json"));
    assert_eq!(r["update"]["mode"], "blend");
    assert_eq!(r["estimation"]["settings"]["delay_wingbeats"], 0.5);
    assert_eq!(r["estimation"]["lag_wingbeats"], 1);
    assert_eq!(r["estimation"]["measurement_fraction"], 0.5);
    assert!(r["estimation"]["settings"]["sensors"]["rate_gyro"]["noise_std"].is_number());
    let text = std::fs::read_to_string(out.join("estimation.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "true_vx_mps",
        "estimate_eta_z_rad",
        "true_gyro_bias_x_radps",
        "covariance_trace_nd",
    ] {
        assert!(header.contains(&c), "{header:?}");
    }
    assert_eq!(lines.count(), 2);
    assert!(out.join("trajectory.csv").exists());
}

/// Bad settings: one line on stderr naming the flag or the key, exit 1, nothing written.
#[test]
fn bad_update_and_estimation_settings_are_one_line_errors_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let unknown = scenario("u.toml", "[control.update]\nmod = \"blend\"\n");
    let unknown_sensor = scenario(
        "s.toml",
        "[control.estimation.sensors.rate_gyro]\nnoise = 0.1\n",
    );
    let negative = scenario(
        "n.toml",
        "[control.estimation]\nestimate = true\ndelay_wingbeats = -0.5\n",
    );
    let fraction = scenario(
        "f.toml",
        "[control.update]\nmode = \"blend\"\nfraction = 0\n",
    );
    let noise = scenario(
        "z.toml",
        "[control.estimation.sensors.attitude]\nnoise_std = -1\n",
    );
    let bad_mode = scenario("m.toml", "[control.update]\nmode = \"smooth\"\n");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--delay".into(), "-1".into()], "--delay"),
        (vec!["--delay".into(), "nan".into()], "--delay"),
        (vec!["--update".into(), "smooth".into()], "--update"),
        (vec!["--delay".into(), "1".into()], "--delay"),
        (
            vec![
                "--update".into(),
                "blend".into(),
                "--monte-carlo".into(),
                "2".into(),
            ],
            "--monte-carlo",
        ),
        (vec![s(&unknown)], "mod"),
        (vec![s(&unknown_sensor)], "noise"),
        (vec![s(&negative)], "control.estimation.delay_wingbeats"),
        (vec![s(&fraction)], "control.update.fraction"),
        (vec![s(&noise)], "sensors.attitude.noise_std"),
        (vec![s(&bad_mode)], "smooth"),
    ];
    for (k, (args, named)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("o{k}"));
        let mut a = vec!["fly"];
        a.extend(args.iter().map(String::as_str));
        let o = danaus(&a, Some(&out));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(named),
            "{args:?}: {err}"
        );
        assert!(!out.exists(), "{args:?}");
    }
}

/// The scenario's `[control]` tables are read (and written back by the scenario's TOML
/// form unchanged), and the flags win over them: a scenario asking for the blend, the
/// estimate and a delay of one wingbeat, flown with `--update jump`, flies the jump on
/// estimates delayed by one wingbeat.
#[test]
fn the_scenarios_control_tables_are_read_and_the_flags_win() {
    let text = "[control.update]\nmode = \"blend\"\nfraction = 0.3\n\
                [control.estimation]\nestimate = true\ndelay_wingbeats = 1.0\n\
                [control.estimation.sensors]\nseed = 7\n";
    let sc = Scenario::from_toml_str(text, "c.toml").unwrap();
    assert_eq!(sc.control.update.mode, UpdateMode::Blend);
    assert_eq!(sc.control.update.fraction, 0.3);
    assert_eq!(sc.control.estimation.sensors.seed, 7);
    let back = Scenario::from_toml_str(&sc.to_toml_string().unwrap(), "rt").unwrap();
    assert_eq!(back.control, sc.control);
    // Omitted, the table is the jump on the true state and is not written.
    let plain = Scenario::monarch_default();
    assert!(plain.control.is_default());
    assert!(!plain.to_toml_string().unwrap().contains("[control"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("fly");
    danaus(
        &[
            "-q",
            "fly",
            path.to_str().unwrap(),
            "--update",
            "jump",
            "--wingbeats",
            "2",
            "--no-figures",
        ],
        Some(&out),
    );
    let r = json(&out.join("closed_loop.json"));
    assert_eq!(r["update"]["mode"], "jump");
    assert_eq!(r["estimation"]["settings"]["delay_wingbeats"], 1.0);
    assert_eq!(r["estimation"]["settings"]["sensors"]["seed"], 7);
    assert_eq!(r["estimation"]["lag_wingbeats"], 1);
}
