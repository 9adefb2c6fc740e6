use super::*;

fn short() -> (Resolved, Trajectory) {
    let mut s = crate::Scenario::monarch_default();
    s.duration = crate::Duration::Wingbeats(0.2);
    let t = crate::simulate(&s).unwrap();
    (s.resolve().unwrap(), t)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_run_publishes_its_files_with_a_manifest_that_matches_them() {
    let (s, t) = short();
    let parent = tempfile::tempdir().unwrap();
    let out = parent.path().join("out");
    let written = write_run(&out, &s, &t, false, &mut |w| panic!("{w}")).unwrap();
    let mut expected = vec!["manifest.json", "scenario.toml", "trajectory.csv"];
    if cfg!(feature = "mcap") {
        expected.push("trajectory.mcap");
    }
    assert_eq!(names(&out), expected);
    assert_eq!(written.last().unwrap(), &out.join(MANIFEST));
    let m: Manifest = serde_json::from_slice(&std::fs::read(out.join(MANIFEST)).unwrap()).unwrap();
    assert_eq!(m.command, "simulate");
    assert_eq!(m.files.len(), expected.len() - 1); // the manifest does not list itself
    for f in &m.files {
        let len = std::fs::metadata(out.join(&f.name)).unwrap().len();
        assert_eq!(len, f.bytes, "{}", f.name);
        assert!(written.contains(&out.join(&f.name)));
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + t.samples.len());
}

#[test]
fn a_run_that_fails_part_way_leaves_the_previous_run_untouched() {
    let (s, t) = short();
    let parent = tempfile::tempdir().unwrap();
    let out = parent.path().join("out");
    write_run(&out, &s, &t, false, &mut |_| {}).unwrap();
    let before = std::fs::read(out.join("trajectory.csv")).unwrap();
    let mut bad = t.clone();
    let k = bad.samples.len() / 2;
    bad.samples[k].velocity.x = f64::NAN;
    let e = write_run(&out, &s, &bad, false, &mut |_| {}).unwrap_err();
    assert!(e.to_string().contains("vx_mps"), "{e}");
    assert_eq!(std::fs::read(out.join("trajectory.csv")).unwrap(), before);
    assert_eq!(names(parent.path()), ["out"], "no temporary directory left");
}

#[cfg(feature = "figures")]
#[test]
fn a_figure_that_cannot_be_written_is_a_warning_not_a_failure() {
    let (_, t) = short();
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no").join("such").join("dir");
    let mut warnings = Vec::new();
    let figs = [("thorax", crate::figures::thorax_figure(&t, None))];
    let written = write_figures(&missing, &figs, &mut |w| warnings.push(w));
    assert!(written.is_empty());
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("thorax"), "{}", warnings[0]);
    assert!(!warnings[0].contains('\n'));
}

/// A sink that accepts `room` bytes, then fails as a full disk does.
struct FullDisk {
    room: usize,
    pos: u64,
}

impl std::io::Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.room == 0 {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        let n = buf.len().min(self.room);
        self.room -= n;
        self.pos += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FullDisk {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        if let std::io::SeekFrom::Start(p) = pos {
            self.pos = p;
        }
        Ok(self.pos)
    }
}

/// The MCAP writer's I/O error reads "I/O error from writing ..."; the operating system's
/// cause (ENOSPC) is its source and must be in the message.
#[cfg(feature = "mcap")]
#[test]
fn an_mcap_write_error_keeps_its_cause() {
    let (resolved, t) = short();
    let sink = FullDisk { room: 64, pos: 0 };
    let path = Path::new("trajectory.mcap");
    let result = mcap::McapStream::new(sink, &resolved.insect, path).and_then(|mut m| {
        for s in &t.samples {
            m.push(s)?;
        }
        m.finish().map(|_| ())
    });
    let e = result.unwrap_err().to_string();
    let enospc = std::io::Error::from_raw_os_error(28).to_string();
    assert!(e.contains(&enospc) && e.contains("trajectory.mcap"), "{e}");
}
