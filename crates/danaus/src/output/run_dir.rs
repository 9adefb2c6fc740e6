//! [`RunDir`]: a run's outputs are published all together or not at all.
//!
//! Every file of a run is written into a fresh temporary directory beside the target
//! (`.<name>.XXXXXX.partial`, an unpredictable name created exclusively, mode 0700 while it
//! is being written), files inside it are created with `O_EXCL` (no symbolic link is ever
//! followed), and [`RunDir::commit`] writes `manifest.json` last, then renames the
//! directory onto the target. A previous run there is moved aside first and removed after,
//! so a reader sees the old run, or nothing, or the complete new run, never a mix. A
//! `RunDir` dropped without `commit` (an error part-way, a panic) removes its temporary
//! directory and publishes nothing.
//!
//! The manifest names every file with its size in bytes, the program and command that
//! produced the run and optional notes (e.g. the scenario). What an existing target may
//! be ([`super::target`]): nothing, an empty directory, or a Danaus run of the same
//! command (a manifest of [`MANIFEST_FORMAT`] from a `danaus` producer) holding exactly the
//! files it lists; anything else is refused with one line unless `force`
//! ([`RunDir::create_with`]), and no file that a Danaus manifest does not list is ever
//! removed. The target's lock ([`super::target::TargetLock`]) is held from `create` to the
//! end, and the temporaries of killed runs of the same target are removed at `create`.

use std::fs;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::target::{
    Existing, TargetLock, check_other, classify, clean_stale, is_plain_name, refuse, split_target,
    write_err,
};
use crate::error::Result;

pub use super::manifest::{MANIFEST, MANIFEST_FORMAT, Manifest, ManifestFile};

/// Name and final size (`None` while the file is open) of every file created.
type Ledger = Arc<Mutex<Vec<(String, Option<u64>)>>>;

/// A run directory being written; see the [module documentation](self).
///
/// ```
/// use danaus::output::RunDir;
/// let parent = tempfile::tempdir()?;
/// let target = parent.path().join("run");
/// let mut run = RunDir::create(&target, "example")?;
/// run.write_bytes("a.txt", b"hello")?;
/// let mut f = run.create_file("b.txt")?;
/// std::io::Write::write_all(&mut f, b"world").unwrap();
/// f.finish()?;
/// let written = run.commit()?;
/// assert_eq!(written.last().unwrap(), &target.join("manifest.json"));
/// assert_eq!(std::fs::read_to_string(target.join("b.txt")).unwrap(), "world");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct RunDir {
    target: PathBuf,
    tmp: tempfile::TempDir,
    command: String,
    notes: Vec<(String, String)>,
    ledger: Ledger,
    force: bool,
    slice: Option<String>,
    /// The mode the temporary directory had when created (the umask's), restored when
    /// published; `None` off Unix.
    publish_mode: Option<u32>,
    /// Declared last: dropped after `tmp` is removed.
    lock: TargetLock,
}

impl RunDir {
    /// Starts a run that will be published at `target` by `command` (named in the
    /// manifest), refusing a target that is not replaceable whole: as
    /// [`create_with`](Self::create_with) without `force`.
    ///
    /// # Errors
    /// As [`create_with`](Self::create_with).
    pub fn create(target: &Path, command: &str) -> Result<Self> {
        Self::create_with(target, command, false)
    }

    /// Starts a run that will be published at `target` by `command`: creates the parent
    /// directories, takes the target's lock, removes the temporaries that killed runs of
    /// this target left beside it, and creates the temporary directory; nothing appears at
    /// `target` before [`commit`](Self::commit). With `force` (`--force`) a target that
    /// is a directory of other content is accepted: the run's files are then published
    /// into it one by one, keeping every entry a Danaus manifest there does not list.
    ///
    /// # Errors
    /// [`Error::Write`](crate::Error::Write)(crate::Error::Write) naming `target` when it is a file or a
    /// symbolic link, when it holds anything but exactly the files of a Danaus run of
    /// `command` (without `force`), when another run holds its lock, or when the parent
    /// or the temporary directory cannot be created.
    pub fn create_with(target: &Path, command: &str, force: bool) -> Result<Self> {
        let (parent, name) = split_target(target)?;
        // A link or a file at the target is refused before anything is created.
        classify(target, command)?;
        fs::create_dir_all(&parent).map_err(write_err(&parent))?;
        let lock = TargetLock::acquire(&parent, &name, target)?;
        clean_stale(&parent, &name);
        check_other(target, &classify(target, command)?, force)?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempdir_in(&parent)
            .map_err(write_err(target))?;
        #[cfg(unix)]
        let publish_mode = {
            use std::os::unix::fs::PermissionsExt;
            // Created with the umask's mode (0755 under umask 022), kept to publish with;
            // private while it is written.
            let mode = fs::metadata(tmp.path())
                .map_err(write_err(target))?
                .permissions()
                .mode()
                & 0o7777;
            fs::set_permissions(tmp.path(), fs::Permissions::from_mode(0o700))
                .map_err(write_err(target))?;
            Some(mode)
        };
        #[cfg(not(unix))]
        let publish_mode = None;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            command: command.to_string(),
            notes: Vec::new(),
            ledger: Arc::default(),
            force,
            slice: None,
            publish_mode,
            lock,
        })
    }

    /// The directory the run will be published at.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Makes this run one slice (`key`, e.g. a sweep's shard `1/4`) of a run directory
    /// that several runs of the command share: publishing it replaces only the files the
    /// previous run of the same slice wrote there (the manifest records each file's
    /// slice) and keeps the other slices' files, hard-linked (or copied) into the new
    /// directory so that the replacement stays one rename.
    pub fn slice(&mut self, key: &str) {
        self.slice = Some(key.to_string());
    }

    /// Adds a note to the manifest (e.g. `("scenario", name)`).
    pub fn note(&mut self, key: &str, value: &str) {
        self.notes.push((key.to_string(), value.to_string()));
    }

    fn checked_name(&self, name: &str) -> Result<()> {
        if !is_plain_name(name) {
            return Err(refuse(
                &self.target.join(name),
                "is not a plain output file name",
            ));
        }
        let ledger = self.ledger.lock().unwrap_or_else(|p| p.into_inner());
        if ledger.iter().any(|(n, _)| n == name) {
            return Err(refuse(
                &self.target.join(name),
                "is written twice in one run",
            ));
        }
        Ok(())
    }

    /// Creates the file `name` of the run for streaming. It must be closed with
    /// [`RunFile::finish`] before [`commit`](Self::commit).
    ///
    /// # Errors
    /// [`Error::Write`](crate::Error::Write) naming the final path when `name` is not a plain file name (a path,
    /// hidden, `manifest.json`), was already created in this run, or cannot be created.
    pub fn create_file(&mut self, name: &str) -> Result<RunFile> {
        self.checked_name(name)?;
        let final_path = self.target.join(name);
        let file = fs::OpenOptions::new()
            .write(true)
            .read(true)
            .create_new(true)
            .open(self.tmp.path().join(name))
            .map_err(write_err(&final_path))?;
        let mut ledger = self.ledger.lock().unwrap_or_else(|p| p.into_inner());
        ledger.push((name.to_string(), None));
        let index = ledger.len() - 1;
        Ok(RunFile {
            inner: BufWriter::with_capacity(1 << 16, file),
            final_path,
            index,
            ledger: Arc::clone(&self.ledger),
        })
    }

    /// Writes the whole file `name` of the run.
    ///
    /// # Errors
    /// As [`create_file`](Self::create_file), and [`Error::Write`](crate::Error::Write) when writing fails.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        let mut f = self.create_file(name)?;
        f.write_all(bytes)
            .map_err(write_err(&f.final_path.clone()))?;
        f.finish()
    }

    /// Writes `manifest.json` and publishes the run at the target, replacing a previous
    /// run there. Returns the published paths, the manifest last.
    ///
    /// # Errors
    /// [`Error::Write`](crate::Error::Write) naming the file or directory when a created file was not finished,
    /// the manifest cannot be written, the target became irreplaceable, or a rename fails
    /// (the previous run is then put back).
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let files: Vec<ManifestFile> = {
            let ledger = self.ledger.lock().unwrap_or_else(|p| p.into_inner());
            let mut files = Vec::with_capacity(ledger.len());
            for (name, bytes) in ledger.iter() {
                let Some(bytes) = bytes else {
                    return Err(refuse(
                        &self.target.join(name),
                        "was created but not finished",
                    ));
                };
                files.push(ManifestFile {
                    name: name.clone(),
                    bytes: *bytes,
                    slice: self.slice.clone(),
                });
            }
            files
        };
        let carried = self.carry_other_slices(&files)?;
        let mut files = files;
        files.extend(carried);
        let manifest = Manifest {
            format: MANIFEST_FORMAT.to_string(),
            producer: concat!("danaus ", env!("CARGO_PKG_VERSION")).to_string(),
            command: self.command.clone(),
            notes: self.notes.clone(),
            files,
        };
        let manifest_path = self.target.join(MANIFEST);
        let mut json = serde_json::to_vec_pretty(&manifest).map_err(|e| {
            refuse(
                &manifest_path,
                &format!("cannot serialise the manifest: {e}"),
            )
        })?;
        json.push(b'\n');
        {
            let mut f = fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(self.tmp.path().join(MANIFEST))
                .map_err(write_err(&manifest_path))?;
            f.write_all(&json).map_err(write_err(&manifest_path))?;
            f.sync_all().map_err(write_err(&manifest_path))?;
        }
        let mut published: Vec<PathBuf> = manifest
            .files
            .iter()
            .map(|f| self.target.join(&f.name))
            .collect();
        published.push(manifest_path);
        self.publish()?;
        Ok(published)
    }

    /// The files that other slices of this command wrote at the target (none for a run
    /// that is not a slice), which this run keeps: the previous manifest's files of
    /// another slice that this run does not write. When the target will be replaced
    /// whole they are hard-linked (or copied) into the temporary directory first.
    fn carry_other_slices(&self, new: &[ManifestFile]) -> Result<Vec<ManifestFile>> {
        if self.slice.is_none() {
            return Ok(Vec::new());
        }
        let (previous, whole) = match classify(&self.target, &self.command)? {
            Existing::SameRun(m) => (m, true),
            Existing::Other {
                previous: Some(m), ..
            } if self.force && m.command == self.command => (m, false),
            _ => return Ok(Vec::new()),
        };
        let mut carried = Vec::new();
        for f in previous.files {
            if f.slice == self.slice || new.iter().any(|n| n.name == f.name) {
                continue;
            }
            let from = self.target.join(&f.name);
            if !fs::symlink_metadata(&from).is_ok_and(|m| m.is_file()) {
                continue;
            }
            if whole {
                let to = self.tmp.path().join(&f.name);
                if fs::hard_link(&from, &to).is_err() {
                    fs::copy(&from, &to).map_err(write_err(&from))?;
                }
            }
            carried.push(f);
        }
        Ok(carried)
    }

    /// Publishes the finished temporary directory at the target: renamed onto it when it
    /// is absent, empty or the previous run of this command; with `force`, into a
    /// directory of other content file by file.
    fn publish(self) -> Result<()> {
        let existing = classify(&self.target, &self.command)?;
        check_other(&self.target, &existing, self.force)?;
        let listed: Vec<String> = match existing {
            Existing::Other { previous, .. } => {
                // Of the earlier manifest's files, those of this slice (all of them for
                // a run that is not a slice) are this run's to replace or remove.
                previous
                    .map(|m| {
                        m.files
                            .into_iter()
                            .filter(|f| self.slice.is_none() || f.slice == self.slice)
                            .map(|f| f.name)
                            .collect()
                    })
                    .unwrap_or_default()
            }
            _ => return self.publish_whole(),
        };
        self.publish_into(&listed)
    }

    /// `--force` into a directory of other content: every file of the run is renamed
    /// onto its name there (each atomically), then the files an earlier Danaus manifest
    /// listed that this run did not write are removed, then the manifest is renamed last.
    /// No other entry is touched.
    fn publish_into(self, listed: &[String]) -> Result<()> {
        let names: Vec<String> = {
            let ledger = self.ledger.lock().unwrap_or_else(|p| p.into_inner());
            ledger.iter().map(|(n, _)| n.clone()).collect()
        };
        for name in &names {
            let to = self.target.join(name);
            fs::rename(self.tmp.path().join(name), &to).map_err(write_err(&to))?;
        }
        for old in listed.iter().filter(|n| !names.contains(n)) {
            let path = self.target.join(old);
            if fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
                fs::remove_file(&path).map_err(write_err(&path))?;
            }
        }
        let manifest = self.target.join(MANIFEST);
        fs::rename(self.tmp.path().join(MANIFEST), &manifest).map_err(write_err(&manifest))?;
        sync_dir(&self.target);
        Ok(())
    }

    /// Renames the finished temporary directory onto the target (absent, empty, or the
    /// previous run of this command, which is moved aside first and removed after).
    fn publish_whole(self) -> Result<()> {
        let target = self.target;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = self.publish_mode.unwrap_or(0o755);
            fs::set_permissions(self.tmp.path(), fs::Permissions::from_mode(mode))
                .map_err(write_err(&target))?;
        }
        let parent = self
            .tmp
            .path()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        // The previous run, if any, goes into a fresh directory of its own first.
        let aside = if fs::symlink_metadata(&target).is_ok() {
            let name = target
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let aside = tempfile::Builder::new()
                .prefix(&format!(".{name}."))
                .suffix(".previous")
                .tempdir_in(&parent)
                .map_err(write_err(&target))?;
            let old = aside.path().join("run");
            fs::rename(&target, &old).map_err(write_err(&target))?;
            Some((aside, old))
        } else {
            None
        };
        let tmp_path = self.tmp.path().to_path_buf();
        if let Err(e) = fs::rename(&tmp_path, &target) {
            if let Some((_, old)) = &aside {
                // Best effort: put the previous run back; the error reported is the first.
                let _ = fs::rename(old, &target);
            }
            return Err(write_err(&target)(e));
        }
        // Published: the temporary directory is now the target and must not be removed.
        let _ = self.tmp.keep();
        sync_dir(&parent);
        // `aside` (the previous run) is removed when dropped here, then the lock.
        drop(aside);
        drop(self.lock);
        Ok(())
    }
}

/// Makes the renames in `dir` durable where the platform can sync a directory.
fn sync_dir(dir: &Path) {
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// A file of a [`RunDir`] being streamed: buffered, seekable (the MCAP writer seeks back
/// to patch its header). Close it with [`finish`](Self::finish).
#[derive(Debug)]
pub struct RunFile {
    inner: BufWriter<fs::File>,
    final_path: PathBuf,
    index: usize,
    ledger: Ledger,
}

impl RunFile {
    /// The path the file will have once the run is committed (for error messages).
    pub fn final_path(&self) -> &Path {
        &self.final_path
    }

    /// Flushes and syncs the file and records its size for the manifest.
    ///
    /// # Errors
    /// [`Error::Write`](crate::Error::Write) naming the file when flushing or syncing fails.
    pub fn finish(self) -> Result<()> {
        let path = self.final_path.clone();
        let file = self
            .inner
            .into_inner()
            .map_err(|e| write_err(&path)(e.into_error()))?;
        file.sync_all().map_err(write_err(&path))?;
        let bytes = file.metadata().map_err(write_err(&path))?.len();
        let mut ledger = self.ledger.lock().unwrap_or_else(|p| p.into_inner());
        ledger[self.index].1 = Some(bytes);
        Ok(())
    }
}

impl Write for RunFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.inner.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.inner.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

impl Seek for RunFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.inner.seek(pos)
    }
}

#[cfg(test)]
#[path = "run_dir_tests.rs"]
mod tests;
