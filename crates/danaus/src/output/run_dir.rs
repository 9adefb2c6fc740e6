//! [`RunDir`]: a run's outputs are published all together or not at all.
//!
//! Every file of a run is written into a fresh temporary directory beside the target
//! (`.<name>.XXXXXX`, an unpredictable name created exclusively, mode 0700 while it is
//! being written), files inside it are created with `O_EXCL` (no symbolic link is ever
//! followed), and [`RunDir::commit`] writes `manifest.json` last, then renames the
//! directory onto the target. An existing target is moved aside first and removed after,
//! so a reader sees the old run, or nothing, or the complete new run, never a mix. A
//! `RunDir` dropped without `commit` (an error part-way, a panic) removes its temporary
//! directory and publishes nothing.
//!
//! The manifest names every file with its size in bytes, the program and command that
//! produced the run and optional notes (e.g. the scenario); a directory without
//! `manifest.json` is not a complete Danaus run. An existing target is replaced only if it
//! is an empty directory or a Danaus run (it has a `manifest.json`), so `--out .` cannot
//! wipe a directory of other files.

use std::fs;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::Serialize;

use crate::error::{Error, Result};

/// The manifest's file name, written last into every run directory.
pub const MANIFEST: &str = "manifest.json";

/// The manifest's `format` value (bumped when its fields change).
pub const MANIFEST_FORMAT: &str = "danaus-run/1";

/// One published file: its name in the run directory and its size.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct ManifestFile {
    /// File name inside the run directory.
    pub name: String,
    /// Size in bytes.
    pub bytes: u64,
}

/// The content of `manifest.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Manifest {
    /// Always [`MANIFEST_FORMAT`].
    pub format: String,
    /// The program and version, e.g. `danaus 0.1.0`.
    pub producer: String,
    /// The command that produced the run (`simulate`, `mocap`, `floquet`, ...).
    pub command: String,
    /// Free-form notes, in the order given (e.g. `("scenario", "monarch_paper_x")`).
    pub notes: Vec<(String, String)>,
    /// Every file of the run except the manifest, in the order written.
    pub files: Vec<ManifestFile>,
}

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
}

fn write_err(path: &Path) -> impl Fn(io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

fn refuse(path: &Path, why: &str) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: io::Error::other(why.to_string()),
    }
}

/// Checks that an existing `target` may be replaced by a run: a real directory (not a
/// symbolic link) that is empty or holds a manifest.
fn check_replaceable(target: &Path) -> Result<()> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(write_err(target)(e)),
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            target,
            "is a symbolic link; give the directory it points to",
        ));
    }
    if !meta.is_dir() {
        return Err(refuse(target, "exists and is not a directory"));
    }
    let mut entries = fs::read_dir(target).map_err(write_err(target))?;
    if entries.next().is_none() || target.join(MANIFEST).is_file() {
        return Ok(());
    }
    Err(refuse(
        target,
        "exists, is not empty and is not a Danaus run (no manifest.json); refusing to replace it",
    ))
}

impl RunDir {
    /// Starts a run that will be published at `target` by `command` (named in the
    /// manifest). Creates the parent directories and the temporary directory beside
    /// `target`; nothing appears at `target` before [`commit`](Self::commit).
    ///
    /// # Errors
    /// [`Error::Write`] naming `target` when it exists and is not replaceable (a file, a
    /// symbolic link, a non-empty directory without a manifest), or when the parent or
    /// the temporary directory cannot be created.
    pub fn create(target: &Path, command: &str) -> Result<Self> {
        let name = match target.components().next_back() {
            Some(Component::Normal(n)) => n.to_string_lossy().into_owned(),
            _ => return Err(refuse(target, "is not a directory name")),
        };
        check_replaceable(target)?;
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(write_err(&parent))?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".partial")
            .tempdir_in(&parent)
            .map_err(write_err(target))?;
        Ok(Self {
            target: target.to_path_buf(),
            tmp,
            command: command.to_string(),
            notes: Vec::new(),
            ledger: Arc::default(),
        })
    }

    /// The directory the run will be published at.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Adds a note to the manifest (e.g. `("scenario", name)`).
    pub fn note(&mut self, key: &str, value: &str) {
        self.notes.push((key.to_string(), value.to_string()));
    }

    fn checked_name(&self, name: &str) -> Result<()> {
        let mut parts = Path::new(name).components();
        let plain = matches!(parts.next(), Some(Component::Normal(_))) && parts.next().is_none();
        if !plain || name == MANIFEST || name.starts_with('.') {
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
    /// [`Error::Write`] naming the final path when `name` is not a plain file name (a path,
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
    /// As [`create_file`](Self::create_file), and [`Error::Write`] when writing fails.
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
    /// [`Error::Write`] naming the file or directory when a created file was not finished,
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
                });
            }
            files
        };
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

    /// Renames the finished temporary directory onto the target.
    fn publish(self) -> Result<()> {
        let target = self.target;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            fs::set_permissions(self.tmp.path(), fs::Permissions::from_mode(0o755))
                .map_err(write_err(&target))?;
        }
        check_replaceable(&target)?;
        let parent = self
            .tmp
            .path()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        // The previous run, if any, goes into a fresh directory of its own first.
        let aside = if target.exists() {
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
        if let Ok(d) = fs::File::open(&parent) {
            // Make the renames durable where the platform can sync a directory.
            let _ = d.sync_all();
        }
        // `aside` (the previous run) is removed when dropped here.
        drop(aside);
        Ok(())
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
    /// [`Error::Write`] naming the file when flushing or syncing fails.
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
