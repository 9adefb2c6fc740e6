//! The run directory of every command, through the binary (issue 24, data loss): a
//! directory is replaced only when it is exactly the previous run of the same command, a
//! user's files are never removed, `--force` writes beside them, a link at `--out` is
//! never followed, concurrent runs never mix, a killed run's temporary is removed by the
//! next run, files get ordinary modes; and a closed or full stdout is not a panic.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn danaus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_danaus"))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) {
    assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
}

/// A refusal: exit 1, one `error:` line naming `what`, no panic.
fn refused(o: &Output, what: &str) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: ") && err.contains(what),
        "{what}: {err}"
    );
    err
}

/// The sorted entries of `dir` (directories with a trailing `/`).
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let n = e.file_name().to_string_lossy().into_owned();
            if e.file_type().unwrap().is_dir() {
                format!("{n}/")
            } else {
                n
            }
        })
        .collect();
    v.sort();
    v
}

/// The manifest's file names and sizes.
fn manifest(dir: &Path) -> (String, Vec<(String, u64)>) {
    let m: serde_json::Value =
        serde_json::from_slice(&fs::read(dir.join("manifest.json")).unwrap()).unwrap();
    let files = m["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["name"].as_str().unwrap().to_string(),
                f["bytes"].as_u64().unwrap(),
            )
        })
        .collect();
    (m["command"].as_str().unwrap().to_string(), files)
}

/// The directory is a complete run: exactly the manifest's files plus the manifest, each
/// of the size the manifest says (a mix of two runs fails the sizes).
fn complete_run(dir: &Path) -> String {
    let (command, files) = manifest(dir);
    let mut names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
    names.push("manifest.json".into());
    names.sort();
    assert_eq!(entries(dir), names);
    for (n, bytes) in files {
        assert_eq!(fs::metadata(dir.join(&n)).unwrap().len(), bytes, "{n}");
    }
    command
}

fn trial() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/trials/monarch_synthetic.csv")
}

/// A scenario of a tenth of a wingbeat (the fastest simulate).
fn tiny_scenario(dir: &Path) -> PathBuf {
    let p = dir.join("tiny.toml");
    fs::write(
        &p,
        "model = \"prescribed-thorax\"\n[duration]\nwingbeats = 0.1\n[output]\n\
         samples_per_wingbeat = 10\n",
    )
    .unwrap();
    p
}

fn simulate(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    danaus()
        .arg("-q")
        .args(extra)
        .arg("simulate")
        .arg(scenario)
        .arg("--no-figures")
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn mocap(out: &Path, extra: &[&str]) -> Output {
    danaus()
        .args(["-q", "mocap"])
        .arg(trial())
        .arg("--no-figures")
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// The example: a web app with its own `manifest.json` is not a Danaus run; it is
/// refused, with or without `--force`, and every file of it stays.
#[test]
fn a_directory_with_another_programs_manifest_is_never_replaced() {
    let d = tempfile::tempdir().unwrap();
    let s = tiny_scenario(d.path());
    let w = d.path().join("W");
    fs::create_dir_all(w.join("src")).unwrap();
    fs::write(w.join("manifest.json"), "{\"name\":\"app\"}").unwrap();
    fs::write(w.join("index.html"), "x").unwrap();
    fs::write(w.join("src/app.js"), "y").unwrap();
    let err = refused(&simulate(&s, &w, &[]), "not a Danaus run");
    assert!(err.contains("--force"), "{err}");
    refused(
        &simulate(&s, &w, &["--force"]),
        "another program's manifest.json",
    );
    assert_eq!(entries(&w), ["index.html", "manifest.json", "src/"]);
    assert_eq!(fs::read_to_string(w.join("src/app.js")).unwrap(), "y");
    assert_eq!(
        fs::read_to_string(w.join("manifest.json")).unwrap(),
        "{\"name\":\"app\"}"
    );
    // Nothing is left beside it either (no temporary, no lock file).
    assert_eq!(entries(d.path()), ["W/", "tiny.toml"]);
}

/// A rerun over a run a user added a file to is refused; `--force` publishes the new run
/// and keeps the user's file, which the new manifest does not list.
#[test]
fn a_rerun_keeps_the_files_a_user_added() {
    let d = tempfile::tempdir().unwrap();
    let s = tiny_scenario(d.path());
    let r = d.path().join("run");
    ok(&simulate(&s, &r, &[]));
    assert_eq!(complete_run(&r), "simulate");
    fs::write(r.join("notes.txt"), "mine").unwrap();
    let before = fs::read(r.join("trajectory.csv")).unwrap();
    refused(&simulate(&s, &r, &[]), "notes.txt");
    assert_eq!(fs::read(r.join("trajectory.csv")).unwrap(), before);
    ok(&simulate(&s, &r, &["--force"]));
    assert_eq!(fs::read_to_string(r.join("notes.txt")).unwrap(), "mine");
    let (_, files) = manifest(&r);
    assert!(files.iter().all(|(n, _)| n != "notes.txt"), "{files:?}");
    assert!(files.iter().any(|(n, _)| n == "trajectory.csv"));
}

/// `mocap` writes a run directory with a manifest; `simulate` into it is refused (it is
/// another command's run) and every mocap file stays; a plain rerun of `mocap` replaces
/// its own run whole, and `--out .` or a directory of a user's files are refused.
#[test]
fn mocap_is_a_run_that_simulate_does_not_replace() {
    let d = tempfile::tempdir().unwrap();
    let s = tiny_scenario(d.path());
    let r = d.path().join("trial");
    ok(&mocap(&r, &[]));
    assert_eq!(complete_run(&r), "mocap");
    let frames = fs::read(r.join("frames.csv")).unwrap();
    refused(&simulate(&s, &r, &[]), "`mocap` run");
    assert_eq!(fs::read(r.join("frames.csv")).unwrap(), frames);
    assert_eq!(complete_run(&r), "mocap");
    ok(&mocap(&r, &["--frames", "48..100"]));
    assert_eq!(complete_run(&r), "mocap");
    assert_ne!(fs::read(r.join("frames.csv")).unwrap(), frames);

    let user = d.path().join("user");
    fs::create_dir(&user).unwrap();
    fs::write(user.join("frames.csv"), "my frames").unwrap();
    refused(&mocap(&user, &[]), "frames.csv");
    assert_eq!(
        fs::read_to_string(user.join("frames.csv")).unwrap(),
        "my frames"
    );
    let o = danaus()
        .current_dir(&user)
        .args(["-q", "mocap"])
        .arg(trial())
        .args(["--no-figures", "--out", "."])
        .output()
        .unwrap();
    refused(&o, "name");
    assert_eq!(entries(&user), ["frames.csv"]);
}

/// `floquet`, `abdomen-study` and `sweep` write run directories with manifests and
/// refuse a directory of a user's files.
#[test]
fn floquet_abdomen_study_and_sweep_are_runs() {
    let d = tempfile::tempdir().unwrap();
    let spec = d.path().join("sweep.toml");
    fs::write(
        &spec,
        "outputs = [\"forward_speed\"]\n[base]\nwingbeats = 1\naverage_wingbeats = 1\n\
         samples_per_wingbeat = 4\n[[parameters]]\nname = \"frequency_hz\"\nmin = 9.0\n\
         max = 11.0\ncount = 2\n",
    )
    .unwrap();
    let cases: [(&str, Vec<&str>); 3] = [
        (
            "floquet",
            vec!["floquet", "--convergence-wingbeats", "0", "--no-figures"],
        ),
        (
            "abdomen-study",
            vec![
                "abdomen-study",
                "--wingbeats",
                "1",
                "--model",
                "position",
                "--no-figures",
            ],
        ),
        (
            "sweep",
            vec!["sweep", spec.to_str().unwrap(), "--no-figures"],
        ),
    ];
    for (command, args) in cases {
        let out = d.path().join(command);
        let o = danaus()
            .arg("-q")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        ok(&o);
        assert_eq!(complete_run(&out), command);
        let user = d.path().join(format!("{command}-user"));
        fs::create_dir(&user).unwrap();
        fs::write(user.join("thesis.tex"), "precious").unwrap();
        let o = danaus()
            .arg("-q")
            .args(&args)
            .arg("--out")
            .arg(&user)
            .output()
            .unwrap();
        refused(&o, "thesis.tex");
        assert_eq!(entries(&user), ["thesis.tex"]);
    }
}

/// A symbolic link at `--out` is refused, even with `--force`; the directory it points
/// to is untouched.
#[cfg(unix)]
#[test]
fn an_out_symlink_is_never_followed() {
    let d = tempfile::tempdir().unwrap();
    let real = d.path().join("real");
    fs::create_dir(&real).unwrap();
    fs::write(real.join("data.txt"), "x").unwrap();
    let link = d.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    refused(&mocap(&link, &[]), "symbolic link");
    refused(&mocap(&link, &["--force"]), "symbolic link");
    assert_eq!(entries(&real), ["data.txt"]);
}

/// Published files and directories get the modes of ordinary new ones (the umask's, as a
/// file and a directory created here get), not tempfile's private 0600.
#[cfg(unix)]
#[test]
fn outputs_have_the_modes_of_ordinary_files() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempfile::tempdir().unwrap();
    let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
    let probe_file = d.path().join("probe.txt");
    fs::write(&probe_file, "").unwrap();
    let probe_dir = d.path().join("probe");
    fs::create_dir(&probe_dir).unwrap();
    let r = d.path().join("trial");
    ok(&mocap(&r, &[]));
    assert_eq!(mode(&r), mode(&probe_dir));
    for f in [
        "frames.csv",
        "kinematics.toml",
        "summary.txt",
        "manifest.json",
    ] {
        assert_eq!(mode(&r.join(f)), mode(&probe_file), "{f}");
    }
    let csv = d.path().join("synthetic.csv");
    ok(&danaus()
        .args(["-q", "synthetic-trial"])
        .arg(&csv)
        .output()
        .unwrap());
    assert_eq!(mode(&csv), mode(&probe_file));
}

/// Several `mocap` runs into one `--out` at once (two trials: all frames and a cut): each
/// either publishes its whole run or fails with one line naming the lock; the directory
/// is always one complete run.
#[test]
fn concurrent_mocap_runs_never_mix() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    for round in 0..2 {
        let children: Vec<_> = (0..4)
            .map(|k| {
                let mut c = danaus();
                c.args(["-q", "mocap"])
                    .arg(trial())
                    .args(["--no-figures", "--out"])
                    .arg(&out)
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped());
                if k % 2 == 1 {
                    c.args(["--frames", "48..120"]);
                }
                c.spawn().unwrap()
            })
            .collect();
        let mut won = 0;
        for c in children {
            let o = c.wait_with_output().unwrap();
            match o.status.code() {
                Some(0) => won += 1,
                _ => {
                    refused(&o, "another danaus run is writing it");
                }
            }
        }
        assert!(won >= 1, "round {round}");
        assert_eq!(complete_run(&out), "mocap");
        assert_eq!(entries(d.path()), ["out/"], "round {round}");
    }
}

/// A `simulate` killed with SIGKILL leaves its private temporary beside the target; the
/// next run of the same target removes it (nobody holds the target's lock any more).
#[cfg(unix)]
#[test]
fn a_killed_runs_temporary_is_removed_by_the_next_run() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempfile::tempdir().unwrap();
    let long = d.path().join("long.toml");
    fs::write(
        &long,
        "model = \"prescribed-thorax\"\n[duration]\nwingbeats = 2000\n",
    )
    .unwrap();
    let out = d.path().join("run");
    let mut child = danaus()
        .args(["-q", "simulate"])
        .arg(&long)
        .args(["--no-figures", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = || {
        fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.to_string_lossy().ends_with(".partial"))
    };
    let start = std::time::Instant::now();
    let found = loop {
        if let Some(p) = partial() {
            break p;
        }
        assert!(start.elapsed().as_secs() < 10, "no temporary appeared");
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    // While the run lives another run of the same target is refused, and its temporary
    // stays.
    let s = tiny_scenario(d.path());
    refused(&simulate(&s, &out, &[]), "another danaus run");
    assert!(found.exists());
    assert_eq!(
        fs::metadata(&found).unwrap().permissions().mode() & 0o777,
        0o700
    );
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(found.exists(), "SIGKILL runs no destructor");
    ok(&simulate(&s, &out, &[]));
    assert!(partial().is_none(), "{:?}", entries(d.path()));
    assert_eq!(entries(d.path()), ["long.toml", "run/", "tiny.toml"]);
    complete_run(&out);
}

/// `sweep-merge --out` and `synthetic-trial` keep an existing file unless `--force`.
#[test]
fn single_file_outputs_keep_an_existing_file_unless_forced() {
    let d = tempfile::tempdir().unwrap();
    let shard = d.path().join("shard.csv");
    let csv = danaus::analysis_core::sweep::SweepResult {
        total_points: 1,
        parameters: vec!["frequency_hz".into()],
        outputs: vec!["forward_speed".into()],
        rows: vec![(0, vec![10.0], vec![1.0])],
        spec_hash: Some("0123456789abcdef".into()),
    }
    .to_csv();
    fs::write(&shard, &csv).unwrap();
    let victim = d.path().join("thesis.tex");
    fs::write(&victim, "precious").unwrap();
    let merge = |extra: &[&str]| {
        danaus()
            .arg("-q")
            .args(extra)
            .arg("sweep-merge")
            .arg(&shard)
            .arg("--out")
            .arg(&victim)
            .output()
            .unwrap()
    };
    refused(&merge(&[]), "--force");
    assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    ok(&merge(&["--force"]));
    assert_eq!(fs::read_to_string(&victim).unwrap(), csv);
    assert_eq!(entries(d.path()), ["shard.csv", "thesis.tex"]);
}

/// A closed stdout ends quietly with 141 (as a tool ended by SIGPIPE), a full one is one
/// `error:` line with the cause; never a panic (exit 101).
#[cfg(unix)]
#[test]
fn a_closed_or_full_stdout_is_not_a_panic() {
    let cases: [&[&str]; 3] = [&["morphology"], &["completions", "bash"], &["--help"]];
    for args in cases {
        // A pipe whose reader is gone before the first write.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = danaus()
            .args(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
        if Path::new("/dev/full").exists() {
            let full = fs::File::create("/dev/full").unwrap();
            let o = danaus()
                .args(args)
                .stdout(full)
                .stderr(Stdio::piped())
                .output()
                .unwrap();
            let err = refused(&o, "standard output");
            assert!(err.contains("No space left"), "{args:?}: {err}");
        }
    }
    // A warning into a full stderr fails the command (exit 1) without a panic.
    if Path::new("/dev/full").exists() {
        let d = tempfile::tempdir().unwrap();
        let o = danaus()
            .args(["morphology", "--no-such-flag"])
            .current_dir(d.path())
            .stdout(Stdio::null())
            .stderr(fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
    }
}
