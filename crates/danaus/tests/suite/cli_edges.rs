//! The command line at its edges: shell completions, `--json` summaries that are the only
//! thing on stdout, default output folders under `out/`, `synthetic-trial` that keeps an
//! existing file, `abdomen-study --model` that offers only the models it runs.

use std::path::Path;
use std::process::{Command, Output};

use clap::Parser;
use danaus::cli::{Cli, Command as Sub};

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}, stderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// The whole of stdout is one JSON object (parsing the full text fails on any extra line).
fn json(o: &Output) -> serde_json::Value {
    let text = ok(o);
    let v: serde_json::Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("not one JSON document: {e}\n{text}"));
    assert!(v.is_object(), "{text}");
    v
}

/// A short run of the embedded Fig. 12 scenario (half a wingbeat keeps the test fast).
fn short_scenario(dir: &Path) -> std::path::PathBuf {
    let p = dir.join("short.toml");
    std::fs::write(
        &p,
        "model = \"prescribed-thorax\"\n[initial]\nvelocity = [1.0, 0.0, -0.3]\n\
         [duration]\nwingbeats = 0.5\n[output]\nsamples_per_wingbeat = 20\n",
    )
    .unwrap();
    p
}

#[test]
fn completions_are_scripts_naming_every_command() {
    for shell in ["bash", "zsh", "fish"] {
        let text = ok(&danaus().args(["completions", shell]).output().unwrap());
        for sub in [
            "simulate",
            "mocap",
            "floquet",
            "abdomen-study",
            "completions",
        ] {
            assert!(text.contains(sub), "{shell}: no {sub}");
        }
    }
    let bad = danaus().args(["completions", "cmd-exe"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(1));
}

#[test]
fn simulate_json_is_the_whole_stdout_and_matches_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = danaus()
        .arg("simulate")
        .arg(short_scenario(dir.path()))
        .args(["--no-figures", "--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let v = json(&o);
    assert_eq!(v["model"], "prescribed-thorax");
    // The mean forward speed is the CSV's end-to-end displacement over its span.
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(2).map(|c| c.parse().unwrap()).collect())
        .collect();
    let (a, b) = (&rows[0], &rows[rows.len() - 1]);
    let from_csv = (b[1] - a[1]) / (b[0] - a[0]);
    let reported = v["forward_speed_mps"].as_f64().unwrap();
    // Both are the same f64 arithmetic on the same samples, up to the CSV's shortest
    // round-trip text of each number (exact) and the summary's own evaluation order.
    assert!(
        (reported - from_csv).abs() < 1e-12,
        "{reported} vs {from_csv}"
    );
    assert!(v["outputs"].as_array().is_some_and(|a| !a.is_empty()));
}

#[test]
fn mocap_floquet_and_abdomen_study_json_are_the_whole_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let trial =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/trials/monarch_synthetic.csv");
    let m = json(
        &danaus()
            .arg("mocap")
            .arg(&trial)
            .args(["--no-figures", "--json", "--out"])
            .arg(dir.path().join("mocap"))
            .output()
            .unwrap(),
    );
    // The synthetic trial is generated at f = 10.2247 Hz and beta = 25.4292 deg; the
    // validation accepts 0.15 Hz and 0.5 deg (xtask validate's bands).
    assert!((m["frequency_hz"].as_f64().unwrap() - 10.2247).abs() < 0.15);
    assert!((m["beta_deg"].as_f64().unwrap() - 25.4292).abs() < 0.5);
    assert_eq!(m["fits"].as_array().unwrap().len(), 5);

    let f = json(
        &danaus()
            .args([
                "floquet",
                "--convergence-wingbeats",
                "0",
                "--no-figures",
                "--json",
                "--out",
            ])
            .arg(dir.path().join("floquet"))
            .output()
            .unwrap(),
    );
    assert_eq!(
        f["moduli"].as_array().unwrap().len(),
        3,
        "(63): 3 multipliers"
    );

    let a = json(
        &danaus()
            .args([
                "abdomen-study",
                "--model",
                "63",
                "--wingbeats",
                "2",
                "--no-figures",
                "--json",
                "--out",
            ])
            .arg(dir.path().join("abdomen"))
            .output()
            .unwrap(),
    );
    assert_eq!(
        a["cases"].as_array().unwrap().len(),
        3,
        "measured, fixed, opposite"
    );
}

#[test]
fn default_output_folders_are_under_out() {
    let parse = |args: &[&str]| Cli::try_parse_from(args).unwrap().command;
    let outs = [
        match parse(&["danaus", "simulate"]) {
            Sub::Simulate { out, .. } => out,
            c => panic!("{c:?}"),
        },
        match parse(&["danaus", "mocap", "t.csv"]) {
            Sub::Mocap { out, .. } => out,
            c => panic!("{c:?}"),
        },
        match parse(&["danaus", "floquet"]) {
            Sub::Floquet { out, .. } => out,
            c => panic!("{c:?}"),
        },
        match parse(&["danaus", "abdomen-study"]) {
            Sub::AbdomenStudy { out, .. } => out,
            c => panic!("{c:?}"),
        },
        match parse(&["danaus", "sweep", "s.toml"]) {
            Sub::Sweep { out, .. } => out,
            c => panic!("{c:?}"),
        },
        match parse(&["danaus", "synthetic-trial"]) {
            Sub::SyntheticTrial { out, .. } => out,
            c => panic!("{c:?}"),
        },
    ];
    for out in outs {
        assert!(out.starts_with("out"), "{}", out.display());
    }
    // Every out/ directory is ignored by git.
    let gitignore =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.gitignore"))
            .unwrap();
    assert!(gitignore.lines().any(|l| l.trim() == "out/"), "{gitignore}");
}

#[test]
fn synthetic_trial_keeps_an_existing_file_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("trial.csv");
    std::fs::write(&p, "keep me").unwrap();
    let o = danaus().arg("synthetic-trial").arg(&p).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("--force") && err.contains("trial.csv"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "keep me");
    ok(&danaus()
        .args(["-q", "synthetic-trial", "--force"])
        .arg(&p)
        .output()
        .unwrap());
    // The shipped stand-in, byte for byte.
    let shipped =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/trials/monarch_synthetic.csv");
    assert_eq!(std::fs::read(&p).unwrap(), std::fs::read(shipped).unwrap());
}

#[test]
fn abdomen_study_model_offers_only_what_it_runs() {
    for m in [
        "prescribed-thorax",
        "63",
        "position",
        "prescribed-wings",
        "62",
        "thorax",
    ] {
        assert!(
            Cli::try_parse_from(["danaus", "abdomen-study", "--model", m]).is_ok(),
            "{m}"
        );
    }
    for m in ["full", "57"] {
        let o = danaus()
            .args(["abdomen-study", "--model", m])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{m}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(err.contains("not full"), "{m}: {err}");
    }
    let help = ok(&danaus().args(["abdomen-study", "--help"]).output().unwrap());
    assert!(help.contains("not studied"), "{help}");
}

/// The defaults of `danaus fly` are `FlyRequest::default()`'s, read from one place, and
/// the request's own limits refuse what the command line refuses.
#[test]
fn fly_defaults_and_limits_live_on_the_request() {
    use danaus::control::FlyRequest;
    let f = match Cli::try_parse_from(["danaus", "fly"]).unwrap().command {
        Sub::Fly(f) => f,
        c => panic!("{c:?}"),
    };
    let d = FlyRequest::default();
    assert_eq!(f.controller, d.controller);
    assert_eq!(f.wingbeats, d.wingbeats);
    assert_eq!(f.perturb, d.perturbation);
    assert_eq!(f.gust, d.gust);
    assert_eq!(f.wind_sensing, d.sensing);
    assert_eq!(f.success_velocity, d.success_velocity_mps);
    d.validate().unwrap();
    for (bad, key) in [
        (
            FlyRequest {
                wingbeats: 0,
                ..d.clone()
            },
            "wingbeats",
        ),
        (
            FlyRequest {
                wingbeats: FlyRequest::MAX_WINGBEATS + 1,
                ..d.clone()
            },
            "wingbeats",
        ),
        (
            FlyRequest {
                success_velocity_mps: f64::NAN,
                ..d.clone()
            },
            "success_velocity",
        ),
        (
            FlyRequest {
                success_velocity_mps: 0.0,
                ..d.clone()
            },
            "success_velocity",
        ),
    ] {
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
        // The command line refuses the same values before any request is built.
        let arg = match key {
            "wingbeats" => format!("--wingbeats={}", bad.wingbeats),
            _ => format!("--success-velocity={}", bad.success_velocity_mps),
        };
        assert!(
            Cli::try_parse_from(["danaus", "fly", arg.as_str()]).is_err(),
            "{arg}"
        );
    }
}

/// `danaus trim` without flags asks for `TrimRequest::default()` (the scenario's model,
/// forward flight at the recorded velocity, the default free set, the minimum change),
/// and the request's limits are its own: a velocity for hover, a component beyond the
/// largest speed or not a number are one-line errors naming the velocity.
#[test]
fn trim_defaults_and_limits_live_on_the_request() {
    use danaus::control::{Target, TrimRequest};
    let t = match Cli::try_parse_from(["danaus", "trim"]).unwrap().command {
        Sub::Trim { trim, .. } => trim,
        c => panic!("{c:?}"),
    };
    let d = TrimRequest::default();
    assert_eq!(t.request(), d);
    d.validate().unwrap();
    // No model asked for: the scenario's, whichever it is.
    let mut scenario = danaus::Scenario::monarch_default();
    for model in [
        danaus::ModelKind::PrescribedThorax,
        danaus::ModelKind::PrescribedWings,
    ] {
        scenario.model = model;
        let resolved = scenario.resolve().unwrap();
        assert_eq!(d.model_for(&resolved), model);
        assert_eq!(
            TrimRequest::forward(danaus::ModelKind::Full).model_for(&resolved),
            danaus::ModelKind::Full
        );
    }
    let over = TrimRequest::MAX_SPEED_MPS * (1.0 + 1e-9);
    for (bad, needle) in [
        (
            TrimRequest {
                target: Target::Hover,
                velocity: Some([1.0, 0.0, 0.0]),
                ..d.clone()
            },
            "--velocity",
        ),
        (
            TrimRequest {
                velocity: Some([over, 0.0, 0.0]),
                ..d.clone()
            },
            "velocity component",
        ),
        (
            TrimRequest {
                velocity: Some([0.0, f64::NAN, 0.0]),
                ..d.clone()
            },
            "velocity component",
        ),
    ] {
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains(needle) && !e.contains('\n'), "{e}");
        // The spec a trim is built from refuses it too, before any work.
        assert!(bad.spec(danaus::ModelKind::PrescribedThorax).is_err());
    }
    // The command line's parser holds the same limit.
    for v in [format!("{over},0,0"), "0,nan,0".to_string()] {
        assert!(
            Cli::try_parse_from(["danaus", "trim", "--velocity", v.as_str()]).is_err(),
            "{v}"
        );
    }
    assert!(
        Cli::try_parse_from([
            "danaus",
            "trim",
            "--velocity",
            &format!("{},0,0", TrimRequest::MAX_SPEED_MPS)
        ])
        .is_ok()
    );
}

/// `danaus floquet` without flags asks for `FloquetRequest::default()`, and the request's
/// limits are its own: tolerances that are not positive numbers, negative or non-finite
/// joint options, joint options with a model without joints are one-line errors naming
/// the flag, before any integration.
#[test]
fn floquet_defaults_and_limits_live_on_the_request() {
    use danaus::analysis::FloquetRequest;
    let Sub::Floquet { request, .. } = Cli::try_parse_from(["danaus", "floquet"]).unwrap().command
    else {
        panic!("not floquet")
    };
    let parsed = request.request();
    let d = FloquetRequest::default();
    assert_eq!(parsed, d);
    d.validate().unwrap();
    let full = FloquetRequest {
        model: danaus::ModelKind::Full,
        ..d
    };
    full.validate().unwrap();
    for (bad, needle) in [
        (
            FloquetRequest {
                tolerances: Some((0.0, 1e-12)),
                ..d
            },
            "--rtol",
        ),
        (
            FloquetRequest {
                tolerances: Some((1e-10, f64::NAN)),
                ..d
            },
            "--atol",
        ),
        (
            FloquetRequest {
                joint_frequency_hz: Some(-1.0),
                ..full
            },
            "--joint-frequency",
        ),
        (
            FloquetRequest {
                joint_damping: Some(f64::INFINITY),
                ..full
            },
            "--joint-damping",
        ),
        (
            FloquetRequest {
                joint_damping: Some(0.5),
                ..d
            },
            "--model full",
        ),
    ] {
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains(needle) && !e.contains('\n'), "{needle}: {e}");
        // `run` checks before it integrates: the error is the same.
        let resolved = danaus::Scenario::monarch_default().resolve().unwrap();
        assert_eq!(bad.run(&resolved).unwrap_err().to_string(), e);
    }
}

/// `danaus loads` without flags runs `LoadsOptions::default()`'s wingbeats, and the
/// options' bounds are danaus-dynamics' `Sampling`'s, checked up front by
/// `LoadsOptions::for_scenario` (what the command line and Python build the options
/// with) as by `validate`.
#[test]
fn loads_defaults_and_limits_live_on_the_options() {
    use danaus::dynamics::tethered::{MAX_LOAD_WINGBEATS, MAX_SAMPLES_PER_WINGBEAT, Sampling};
    use danaus::loads::LoadsOptions;
    let Sub::Loads { wingbeats, .. } = Cli::try_parse_from(["danaus", "loads"]).unwrap().command
    else {
        panic!("not loads")
    };
    let d = LoadsOptions::default();
    assert_eq!(wingbeats, d.wingbeats);
    assert_eq!(d.sampling(), Sampling::default());
    d.validate().unwrap();
    let scenario = danaus::Scenario::monarch_default();
    for (bad, needle) in [
        (0, "--wingbeats 0"),
        (MAX_LOAD_WINGBEATS + 1, "--wingbeats"),
    ] {
        let e = LoadsOptions::for_scenario(&scenario, bad, false)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle) && !e.contains('\n'), "{e}");
    }
    for (n, ok) in [
        (1, false),
        (2, true),
        (MAX_SAMPLES_PER_WINGBEAT, true),
        (MAX_SAMPLES_PER_WINGBEAT + 1, false),
    ] {
        let o = LoadsOptions {
            samples_per_wingbeat: n,
            ..d
        };
        assert_eq!(o.validate().is_ok(), ok, "{n}");
        if !ok {
            assert!(
                o.validate()
                    .unwrap_err()
                    .to_string()
                    .contains("samples per wingbeat")
            );
        }
    }
}

/// `danaus mocap TRIAL` without flags fits the orders and thorax frame of
/// `MocapOptions::default()` (the paper's processing).
#[test]
fn mocap_defaults_live_on_the_options() {
    let Sub::Mocap { fit, .. } = Cli::try_parse_from(["danaus", "mocap", "trial.csv"])
        .unwrap()
        .command
    else {
        panic!("not mocap")
    };
    assert_eq!(
        fit.options(false).unwrap(),
        danaus::mocap::MocapOptions::default()
    );
}
