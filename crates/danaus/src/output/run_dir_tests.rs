//! The all-or-nothing cases: a failure part-way publishes nothing, a rerun replaces the
//! whole previous run, planted symbolic links are never followed, irreplaceable targets
//! are refused; what `force` keeps, the lock, stale temporaries, slices.

use super::*;

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn manifest(dir: &Path) -> Manifest {
    serde_json::from_slice(&fs::read(dir.join(MANIFEST)).unwrap()).unwrap()
}

/// A complete run at `target` with the given files.
fn publish(target: &Path, command: &str, files: &[(&str, &str)]) -> Vec<PathBuf> {
    let mut run = RunDir::create(target, command).unwrap();
    for (name, text) in files {
        run.write_bytes(name, text.as_bytes()).unwrap();
    }
    run.commit().unwrap()
}

#[test]
fn a_committed_run_has_its_files_and_a_manifest_with_their_sizes() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("deep").join("run");
    let written = publish(&target, "simulate", &[("a.csv", "t_s\n0\n"), ("b.txt", "")]);
    assert_eq!(
        written,
        [
            target.join("a.csv"),
            target.join("b.txt"),
            target.join(MANIFEST)
        ]
    );
    assert_eq!(names(&target), ["a.csv", "b.txt", "manifest.json"]);
    let m = manifest(&target);
    assert_eq!(m.format, MANIFEST_FORMAT);
    assert_eq!(m.command, "simulate");
    assert!(m.producer.starts_with("danaus "));
    assert_eq!(
        m.files,
        [
            ManifestFile {
                name: "a.csv".into(),
                bytes: 6,
                slice: None
            },
            ManifestFile {
                name: "b.txt".into(),
                bytes: 0,
                slice: None
            }
        ]
    );
    // Only the run is left beside it: no temporary directories.
    assert_eq!(names(&parent.path().join("deep")), ["run"]);
}

#[test]
fn a_failure_part_way_publishes_nothing_and_keeps_the_previous_run() {
    // The mocap case: frames.csv and kinematics.toml written, summary.txt fails.
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("trial");
    publish(&target, "mocap", &[("frames.csv", "old")]);
    {
        let mut run = RunDir::create(&target, "mocap").unwrap();
        run.write_bytes("frames.csv", b"new").unwrap();
        run.write_bytes("kinematics.toml", b"new").unwrap();
        // A name that cannot be created fails the run...
        assert!(run.write_bytes("summary.txt/x", b"new").is_err());
        // ...which is dropped without commit.
    }
    assert_eq!(names(&target), ["frames.csv", "manifest.json"]);
    assert_eq!(
        fs::read_to_string(target.join("frames.csv")).unwrap(),
        "old"
    );
    assert_eq!(names(parent.path()), ["trial"]);
}

#[test]
fn an_unfinished_file_fails_the_commit_and_publishes_nothing() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("run");
    let mut run = RunDir::create(&target, "simulate").unwrap();
    let mut f = run.create_file("trajectory.csv").unwrap();
    f.write_all(b"t_s\n").unwrap();
    let e = run.commit().unwrap_err();
    assert!(e.to_string().contains("trajectory.csv"), "{e}");
    assert!(e.to_string().contains("not finished"), "{e}");
    drop(f);
    assert!(!target.exists());
    assert!(names(parent.path()).is_empty());
}

#[test]
fn a_rerun_into_an_old_run_replaces_every_file() {
    // The (62) run wrote trajectory.csv and a figure; the (63) rerun writes no figure.
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("out");
    publish(
        &target,
        "simulate",
        &[
            ("trajectory.csv", "62"),
            ("thorax.png", "62"),
            ("scenario.toml", "62"),
        ],
    );
    publish(
        &target,
        "simulate",
        &[("trajectory.csv", "63"), ("scenario.toml", "63")],
    );
    assert_eq!(
        names(&target),
        ["manifest.json", "scenario.toml", "trajectory.csv"]
    );
    for f in ["scenario.toml", "trajectory.csv"] {
        assert_eq!(fs::read_to_string(target.join(f)).unwrap(), "63");
    }
    assert_eq!(manifest(&target).files.len(), 2);
    assert_eq!(names(parent.path()), ["out"]);
}

#[test]
fn an_old_run_with_a_directory_its_manifest_does_not_list_is_refused() {
    // A directory where a file of the run goes is not the run's: it is never removed.
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("out");
    publish(&target, "simulate", &[("trajectory.csv", "old")]);
    fs::create_dir(target.join("trajectory.mcap")).unwrap();
    fs::write(target.join("trajectory.mcap").join("junk"), "x").unwrap();
    let e = RunDir::create(&target, "simulate").unwrap_err().to_string();
    assert!(
        e.contains("trajectory.mcap/") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(
        fs::read_to_string(target.join("trajectory.mcap").join("junk")).unwrap(),
        "x"
    );
    // With force the file cannot take the directory's place: an error, the junk stays.
    let mut run = RunDir::create_with(&target, "simulate", true).unwrap();
    run.write_bytes("trajectory.mcap", b"new").unwrap();
    assert!(run.commit().is_err());
    assert!(target.join("trajectory.mcap").join("junk").is_file());
}

#[test]
fn an_empty_directory_is_replaced_but_other_directories_and_files_are_refused() {
    let parent = tempfile::tempdir().unwrap();
    let empty = parent.path().join("empty");
    fs::create_dir(&empty).unwrap();
    publish(&empty, "simulate", &[("a.txt", "a")]);
    assert_eq!(names(&empty), ["a.txt", "manifest.json"]);

    let home = parent.path().join("home");
    fs::create_dir(&home).unwrap();
    fs::write(home.join("thesis.tex"), "precious").unwrap();
    let e = RunDir::create(&home, "simulate").unwrap_err();
    assert!(e.to_string().contains("home"), "{e}");
    assert!(e.to_string().contains("not a Danaus run"), "{e}");
    assert!(e.to_string().contains("thesis.tex"), "{e}");
    assert_eq!(names(&home), ["thesis.tex"]);

    let file = parent.path().join("file");
    fs::write(&file, "x").unwrap();
    let e = RunDir::create(&file, "simulate").unwrap_err();
    assert!(e.to_string().contains("not a directory"), "{e}");
    assert_eq!(names(parent.path()), ["empty", "file", "home"]);
}

#[test]
fn bad_file_names_are_refused() {
    let parent = tempfile::tempdir().unwrap();
    let mut run = RunDir::create(&parent.path().join("run"), "x").unwrap();
    for bad in ["../escape", "a/b", "", ".hidden", MANIFEST, "/abs"] {
        let e = run.write_bytes(bad, b"x").unwrap_err();
        assert!(
            e.to_string().contains("plain output file name"),
            "{bad}: {e}"
        );
    }
    run.write_bytes("a.txt", b"x").unwrap();
    let e = run.write_bytes("a.txt", b"y").unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    assert!(!parent.path().join("escape").exists());
}

#[cfg(unix)]
#[test]
fn symbolic_links_are_never_followed() {
    use std::os::unix::fs::symlink;
    let parent = tempfile::tempdir().unwrap();
    let victim = parent.path().join("victim.txt");
    fs::write(&victim, "precious").unwrap();
    let target = parent.path().join("out");
    publish(&target, "simulate", &[("trajectory.csv", "old")]);
    // A link at the old fixed temporary name inside the target is not the run's: the
    // rerun is refused and the link stays.
    symlink(&victim, target.join(".trajectory.csv.partial")).unwrap();
    let e = RunDir::create(&target, "simulate").unwrap_err().to_string();
    assert!(e.contains(".trajectory.csv.partial"), "{e}");
    fs::remove_file(target.join(".trajectory.csv.partial")).unwrap();
    // A link at the old fixed name beside the target is neither followed nor removed.
    symlink(&victim, parent.path().join(".out.partial")).unwrap();
    publish(&target, "simulate", &[("trajectory.csv", "new")]);
    assert!(fs::symlink_metadata(parent.path().join(".out.partial")).is_ok());
    assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    assert_eq!(
        fs::read_to_string(target.join("trajectory.csv")).unwrap(),
        "new"
    );
    // A target that is itself a link is refused rather than replaced.
    let link = parent.path().join("link");
    symlink(&target, &link).unwrap();
    let e = RunDir::create(&link, "simulate").unwrap_err();
    assert!(e.to_string().contains("symbolic link"), "{e}");
    assert!(target.join(MANIFEST).is_file());
}

#[cfg(unix)]
#[test]
fn the_published_directory_is_readable_by_others_and_temporaries_are_not_predictable() {
    use std::os::unix::fs::PermissionsExt;
    let parent = tempfile::tempdir().unwrap();
    let a = RunDir::create(&parent.path().join("run"), "x").unwrap();
    let b = RunDir::create(&parent.path().join("run2"), "x").unwrap();
    assert_ne!(
        a.tmp.path().file_name().unwrap().to_string_lossy()[5..],
        b.tmp.path().file_name().unwrap().to_string_lossy()[6..]
    );
    // Private while it is written.
    let private = fs::metadata(a.tmp.path()).unwrap().permissions().mode();
    assert_eq!(private & 0o777, 0o700);
    drop(b);
    a.commit().unwrap();
    // Published with the mode a directory created here gets (0755 under umask 022).
    let probe = parent.path().join("probe");
    fs::create_dir(&probe).unwrap();
    let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&parent.path().join("run")), mode(&probe));
}

/// A manifest counts only when it is Danaus's own: its format and its producer.
#[test]
fn a_run_is_recognised_by_its_manifests_format_and_producer() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("run");
    publish(&target, "simulate", &[("a.csv", "x")]);
    let good = fs::read_to_string(target.join(MANIFEST)).unwrap();
    for bad in [
        good.replace(MANIFEST_FORMAT, "danaus-run/0"),
        good.replace("\"danaus ", "\"webpack "),
        "{\"name\": \"app\"}".to_string(),
        good.replace("\"a.csv\"", "\"../a.csv\""),
    ] {
        fs::write(target.join(MANIFEST), &bad).unwrap();
        let e = RunDir::create(&target, "simulate").unwrap_err().to_string();
        assert!(e.contains("not a Danaus run"), "{bad}: {e}");
        // Not even force overwrites another program's manifest.
        let e = RunDir::create_with(&target, "simulate", true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("another program"), "{e}");
        assert_eq!(names(&target), ["a.csv", "manifest.json"]);
    }
}

/// `force` writes the run's files into a directory of other content: the user's files
/// stay, the files the previous manifest listed and this run does not write go.
#[test]
fn force_keeps_every_file_no_manifest_lists() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("run");
    publish(
        &target,
        "simulate",
        &[("old.png", "62"), ("trajectory.csv", "62")],
    );
    fs::write(target.join("notes.txt"), "mine").unwrap();
    fs::create_dir(target.join("src")).unwrap();
    fs::write(target.join("src").join("app.js"), "y").unwrap();
    let mut run = RunDir::create_with(&target, "simulate", true).unwrap();
    run.write_bytes("trajectory.csv", b"63").unwrap();
    run.commit().unwrap();
    assert_eq!(
        names(&target),
        ["manifest.json", "notes.txt", "src", "trajectory.csv"]
    );
    assert_eq!(
        fs::read_to_string(target.join("trajectory.csv")).unwrap(),
        "63"
    );
    assert_eq!(
        fs::read_to_string(target.join("src").join("app.js")).unwrap(),
        "y"
    );
    let m = manifest(&target);
    assert_eq!(m.files.len(), 1);
    assert_eq!(names(parent.path()), ["run"]);
}

/// Threads racing for one target: each run publishes whole or fails at `create` naming
/// the lock; the target is always exactly one complete run.
#[test]
fn concurrent_runs_into_one_target_never_mix() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("run");
    for _ in 0..4 {
        let outcomes: Vec<Result<usize>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..6usize)
                .map(|k| {
                    let target = &target;
                    s.spawn(move || -> Result<usize> {
                        let mut run = RunDir::create(target, "mocap")?;
                        // Different sizes per writer: a mix would fail the manifest sizes.
                        let body = format!("{k}").repeat(k + 1);
                        for f in ["frames.csv", "kinematics.toml", "summary.txt"] {
                            run.write_bytes(f, body.as_bytes())?;
                            std::thread::yield_now();
                        }
                        run.commit()?;
                        Ok(k)
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        assert!(outcomes.iter().any(Result::is_ok));
        for e in outcomes.iter().filter_map(|o| o.as_ref().err()) {
            assert!(e.to_string().contains("another danaus run"), "{e}");
        }
        let m = manifest(&target);
        let first = fs::read(target.join("frames.csv")).unwrap();
        for f in &m.files {
            let bytes = fs::read(target.join(&f.name)).unwrap();
            assert_eq!(bytes.len() as u64, f.bytes);
            assert_eq!(bytes, first, "{}", f.name);
        }
        assert_eq!(names(parent.path()), ["run"]);
    }
}

/// The temporaries a killed run left beside the target (its directory, a single file's
/// temporary, the previous run moved aside, an unlocked lock file) are removed by the next
/// run of that target; another target's are not, nor a live run's.
#[test]
fn stale_temporaries_of_the_same_target_are_removed() {
    let parent = tempfile::tempdir().unwrap();
    let p = parent.path();
    let partial = p.join(".run.Ab12Cd.partial");
    fs::create_dir(&partial).unwrap();
    fs::write(partial.join("trajectory.csv"), "half").unwrap();
    fs::write(p.join(".run.Zz99zz.partial"), "half a file").unwrap();
    fs::create_dir_all(p.join(".run.Qq11qq.previous").join("run")).unwrap();
    fs::write(p.join(".run.lock"), "").unwrap();
    // Not run's: another target's temporary, and a directory with a subdirectory.
    fs::write(p.join(".run.csv.Ab12Cd.partial"), "other").unwrap();
    fs::create_dir_all(p.join(".run.Xy34Zw.partial").join("sub")).unwrap();
    publish(&p.join("run"), "simulate", &[("a.csv", "x")]);
    assert_eq!(
        names(p),
        [".run.Xy34Zw.partial", ".run.csv.Ab12Cd.partial", "run"]
    );
    // A live run's temporary survives another run's attempt at the same target.
    let live = RunDir::create(&p.join("run"), "simulate").unwrap();
    let e = RunDir::create(&p.join("run"), "simulate").unwrap_err();
    assert!(e.to_string().contains("another danaus run"), "{e}");
    assert!(live.tmp.path().is_dir());
}

/// Slices (a sweep's shards) share one run directory: each keeps the others' files, and
/// a rerun of one slice replaces only its own.
#[test]
fn slices_keep_each_others_files() {
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("sweep");
    let slice = |key: &str, files: &[(&str, &str)]| {
        let mut run = RunDir::create(&target, "sweep").unwrap();
        run.slice(key);
        for (n, t) in files {
            run.write_bytes(n, t.as_bytes()).unwrap();
        }
        run.commit().unwrap();
    };
    slice(
        "0/1",
        &[("sweep.csv", "all"), ("sweep_forward_speed.png", "map")],
    );
    slice("0/2", &[("sweep-shard-0-of-2.csv", "a")]);
    slice("1/2", &[("sweep-shard-1-of-2.csv", "b")]);
    // The whole sweep rerun without its figure: its old figure goes, the shards stay.
    slice("0/1", &[("sweep.csv", "all again")]);
    assert_eq!(
        names(&target),
        [
            "manifest.json",
            "sweep-shard-0-of-2.csv",
            "sweep-shard-1-of-2.csv",
            "sweep.csv"
        ]
    );
    let m = manifest(&target);
    assert_eq!(m.files.len(), 3);
    assert_eq!(
        fs::read_to_string(target.join("sweep-shard-1-of-2.csv")).unwrap(),
        "b"
    );
}
