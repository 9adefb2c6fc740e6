//! The all-or-nothing cases: a failure part-way publishes nothing, a rerun replaces the
//! whole previous run, planted symbolic links are never followed, irreplaceable targets
//! are refused.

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
                bytes: 6
            },
            ManifestFile {
                name: "b.txt".into(),
                bytes: 0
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
fn an_old_run_with_a_directory_where_a_file_goes_is_replaced_whole() {
    // `trajectory.mcap` being a directory used to fail the run after trajectory.csv.
    let parent = tempfile::tempdir().unwrap();
    let target = parent.path().join("out");
    publish(&target, "simulate", &[("trajectory.csv", "old")]);
    fs::create_dir(target.join("trajectory.mcap")).unwrap();
    fs::write(target.join("trajectory.mcap").join("junk"), "x").unwrap();
    publish(
        &target,
        "simulate",
        &[("trajectory.csv", "new"), ("trajectory.mcap", "new")],
    );
    assert!(target.join("trajectory.mcap").is_file());
    assert_eq!(
        fs::read_to_string(target.join("trajectory.csv")).unwrap(),
        "new"
    );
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
    // Links at the old fixed temporary names, inside and beside the target.
    symlink(&victim, target.join(".trajectory.csv.partial")).unwrap();
    symlink(&victim, parent.path().join(".out.partial")).unwrap();
    publish(&target, "simulate", &[("trajectory.csv", "new")]);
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
    let b = RunDir::create(&parent.path().join("run"), "x").unwrap();
    assert_ne!(a.tmp.path(), b.tmp.path());
    drop(b);
    a.commit().unwrap();
    let mode = fs::metadata(parent.path().join("run"))
        .unwrap()
        .permissions()
        .mode();
    assert_eq!(mode & 0o777, 0o755);
}
