//! What an output may do to what is already at its target: the rules shared by
//! [`super::RunDir`] and [`publish_file`] (`docs/outputs.md`, "What a run may replace").
//!
//! - [`Existing`]: what is at a run directory's target ([`classify`]): nothing, an empty
//!   directory, a Danaus run of the same command whose entries are exactly the files its
//!   manifest lists, or something else (a run of another command, a run with files a user
//!   added, a directory of other files, a `manifest.json` of another program).
//! - [`TargetLock`]: the advisory lock of a target, `flock(2)` (through `std`'s
//!   `File::try_lock`) on the hidden file `.<name>.lock` beside it, held from the start of
//!   a run to its publication, so two runs into one target never mix: the second fails
//!   at once with one line naming the target.
//! - [`clean_stale`]: the temporaries `.<name>.XXXXXX.partial` / `.previous` that a killed
//!   run left beside the target; removed by the next run of the same target, which holds
//!   the lock and so knows that no live run owns them.
//! - [`publish_file`]: a single output file (`sweep-merge --out FILE`, `synthetic-trial`)
//!   under the same lock: an existing file is replaced only with `force`, a symbolic link
//!   or a directory never.

use std::fs;
use std::io::{self, Read};
use std::path::{Component, Path, PathBuf};

use super::manifest::{MANIFEST, MANIFEST_FORMAT, Manifest};
use crate::error::{Error, Result};

/// The largest `manifest.json` read back when a target is classified (bytes): a run's
/// manifest lists a few dozen files in a few kilobytes.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// What is at a run directory's target.
#[derive(Debug, Clone, PartialEq)]
pub enum Existing {
    /// Nothing: the run is published by renaming its directory there.
    Absent,
    /// An empty directory: replaced whole.
    Empty,
    /// A Danaus run of the same command, holding exactly its manifest's files: replaced
    /// whole (the previous run's files all go, none other is there).
    SameRun(Manifest),
    /// Anything else that is a directory: refused unless `--force`, which publishes the
    /// run's files into it one by one and removes only files the earlier Danaus manifest
    /// there listed (`previous`), never another entry.
    Other {
        /// Why it is not replaceable whole, for the error line.
        why: String,
        /// The Danaus manifest in the directory, if there is one.
        previous: Option<Manifest>,
        /// The directory holds a `manifest.json` that is not a Danaus manifest (another
        /// program's): not even `--force` overwrites it.
        foreign_manifest: bool,
    },
}

/// A refusal naming `path`: [`Error::Write`] with `why` as its cause.
pub(crate) fn refuse(path: &Path, why: &str) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: io::Error::other(why.to_string()),
    }
}

/// Maps an I/O error on `path` into [`Error::Write`].
pub(crate) fn write_err(path: &Path) -> impl Fn(io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Whether `name` is a plain file name a run may hold (no path, not hidden, not the
/// manifest).
pub(crate) fn is_plain_name(name: &str) -> bool {
    let mut parts = Path::new(name).components();
    matches!(parts.next(), Some(Component::Normal(_)))
        && parts.next().is_none()
        && name != MANIFEST
        && !name.starts_with('.')
}

/// Reads `dir/manifest.json` if it is a regular file (a link is not followed) and is a
/// Danaus manifest: [`MANIFEST_FORMAT`], a `danaus ` producer, plain file names only.
/// `Ok(None)`: there is none; `Err(why)`: there is one but it is not Danaus's.
fn danaus_manifest(dir: &Path) -> Result<std::result::Result<Option<Manifest>, String>> {
    let path = dir.join(MANIFEST);
    let meta = match fs::symlink_metadata(&path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Ok(None)),
        Err(e) => return Err(write_err(&path)(e)),
    };
    if !meta.is_file() {
        return Ok(Err(format!("{MANIFEST} is not a regular file")));
    }
    if meta.len() > MAX_MANIFEST_BYTES {
        return Ok(Err(format!(
            "{MANIFEST} is {} bytes, larger than any Danaus manifest ({MAX_MANIFEST_BYTES})",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    fs::File::open(&path)
        .and_then(|f| f.take(MAX_MANIFEST_BYTES).read_to_end(&mut bytes))
        .map_err(write_err(&path))?;
    let not_ours = || format!("{MANIFEST} is not a Danaus run manifest");
    let Ok(m) = serde_json::from_slice::<Manifest>(&bytes) else {
        return Ok(Err(not_ours()));
    };
    if m.format != MANIFEST_FORMAT
        || !m.producer.starts_with("danaus ")
        || !m.files.iter().all(|f| is_plain_name(&f.name))
    {
        return Ok(Err(not_ours()));
    }
    Ok(Ok(Some(m)))
}

/// At most this many foreign entries are named in an error line.
const NAMED: usize = 3;

/// What is at `target` for a run of `command`.
///
/// # Errors
/// [`Error::Write`] naming `target` when it is a symbolic link or not a directory (never
/// replaceable, not even with `--force`), or cannot be read.
pub fn classify(target: &Path, command: &str) -> Result<Existing> {
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Existing::Absent),
        Err(e) => return Err(write_err(target)(e)),
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            target,
            "is a symbolic link; a run is never written through one (give the directory it \
             points to)",
        ));
    }
    if !meta.is_dir() {
        return Err(refuse(target, "exists and is not a directory"));
    }
    let manifest = danaus_manifest(target)?;
    let listed: Vec<String> = match &manifest {
        Ok(Some(m)) => m.files.iter().map(|f| f.name.clone()).collect(),
        _ => Vec::new(),
    };
    let mut foreign = Vec::new();
    let mut entries = 0usize;
    for entry in fs::read_dir(target).map_err(write_err(target))? {
        let entry = entry.map_err(write_err(target))?;
        entries += 1;
        let name = entry.file_name().to_string_lossy().into_owned();
        let kind = entry.file_type().map_err(write_err(target))?;
        let ours =
            kind.is_file() && (listed.contains(&name) || (name == MANIFEST && !listed.is_empty()));
        if !ours {
            let shown = if kind.is_dir() {
                format!("{name}/")
            } else {
                name
            };
            foreign.push(shown);
        }
    }
    if entries == 0 {
        return Ok(Existing::Empty);
    }
    let previous = manifest.as_ref().ok().cloned().flatten();
    let why = match (&manifest, foreign.is_empty()) {
        (Ok(Some(m)), true) if m.command == command => {
            return Ok(Existing::SameRun(m.clone()));
        }
        (Ok(Some(m)), true) => format!("is a Danaus `{}` run, not a `{command}` run", m.command),
        (Ok(Some(_)), false) => format!(
            "is a Danaus run holding files its manifest does not list ({})",
            name_some(&foreign)
        ),
        (Ok(None), _) => format!(
            "is not empty and is not a Danaus run (no {MANIFEST}; it holds {})",
            name_some(&foreign)
        ),
        (Err(why), _) => format!("is not a Danaus run ({why})"),
    };
    Ok(Existing::Other {
        why,
        previous,
        foreign_manifest: manifest.is_err(),
    })
}

/// `a, b, c and 4 more`.
fn name_some(names: &[String]) -> String {
    let mut shown: Vec<&str> = names.iter().take(NAMED).map(String::as_str).collect();
    shown.sort_unstable();
    let mut s = shown.join(", ");
    if names.len() > NAMED {
        s.push_str(&format!(" and {} more", names.len() - NAMED));
    }
    s
}

/// Whether a run may be published at a target that is `existing` with or without `force`:
/// `Err` with the error line when it may not.
///
/// # Errors
/// [`Error::Write`] naming `target` for [`Existing::Other`] without `force`, and for one
/// holding another program's `manifest.json` even with `force`.
pub fn check_other(target: &Path, existing: &Existing, force: bool) -> Result<()> {
    match existing {
        Existing::Other {
            foreign_manifest: true,
            why,
            ..
        } if force => Err(refuse(
            target,
            &format!(
                "{why}; nothing was written (--force does not overwrite another program's \
                 {MANIFEST}: choose another --out)"
            ),
        )),
        Existing::Other { why, .. } if !force => Err(refuse_other(target, why)),
        _ => Ok(()),
    }
}

/// The error line of a target that is [`Existing::Other`] and no `--force`.
pub fn refuse_other(target: &Path, why: &str) -> Error {
    refuse(
        target,
        &format!(
            "{why}; nothing was written (choose another --out, remove it, or pass --force to \
             write the run's files into it, keeping every file a Danaus manifest there does \
             not list)"
        ),
    )
}

/// The directory holding `target` (`.` for a bare name) and `target`'s last component.
///
/// # Errors
/// [`Error::Write`] when `target` does not end in a name (`.`, `..`, `/`).
pub fn split_target(target: &Path) -> Result<(PathBuf, String)> {
    let name = match target.components().next_back() {
        Some(Component::Normal(n)) => n.to_string_lossy().into_owned(),
        _ => {
            return Err(refuse(
                target,
                "does not end in a directory or file name (give e.g. out/run, not . or ..)",
            ));
        }
    };
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// The advisory lock of one target: `flock(2)` on `.<name>.lock` beside it, removed when
/// the holder ends (unlinked before it is unlocked, so a waiting opener finds the inode
/// gone and retries on a fresh file). A run killed with `kill -9` leaves the empty file;
/// the kernel drops its lock, so the next run takes it.
#[derive(Debug)]
pub struct TargetLock {
    file: fs::File,
    path: PathBuf,
}

/// Whether `a` (an open file) is the file at `path` (not following a link).
#[cfg(unix)]
fn same_file(a: &fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (a.metadata(), fs::symlink_metadata(path)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino() && y.file_type().is_file(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &fs::File, path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file())
}

impl TargetLock {
    /// Takes the lock of `target` (`.<name>.lock` in `parent`), or fails at once when
    /// another run holds it.
    ///
    /// # Errors
    /// [`Error::Write`] naming `target`: another run holds the lock, the lock file is a
    /// symbolic link, or the file system refuses the lock.
    pub fn acquire(parent: &Path, name: &str, target: &Path) -> Result<Self> {
        let path = parent.join(format!(".{name}.lock"));
        for _ in 0..16 {
            // `create_new` never follows a link; an existing file is opened and checked to
            // be the file at the path (not a link's target).
            let file = match fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(f) => f,
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    match fs::OpenOptions::new().read(true).write(true).open(&path) {
                        Ok(f) => f,
                        Err(e) if e.kind() == io::ErrorKind::NotFound => continue,
                        Err(e) => return Err(write_err(&path)(e)),
                    }
                }
                Err(e) => return Err(write_err(&path)(e)),
            };
            if !same_file(&file, &path) {
                if fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
                    return Err(refuse(&path, "is a symbolic link, not a lock file"));
                }
                continue;
            }
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    return Err(refuse(
                        target,
                        &format!(
                            "another danaus run is writing it now (it holds {}); nothing was \
                             written",
                            path.display()
                        ),
                    ));
                }
                Err(fs::TryLockError::Error(e)) => return Err(write_err(&path)(e)),
            }
            // The holder before us may have unlinked the file between our open and lock.
            if same_file(&file, &path) {
                return Ok(Self { file, path });
            }
        }
        Err(refuse(
            target,
            &format!("its lock file {} keeps changing", path.display()),
        ))
    }

    /// The mode a file created here by `open(2)` gets (0o666 less the umask), read from
    /// the lock file when this run created it.
    #[cfg(unix)]
    pub fn file_mode(&self) -> Option<u32> {
        use std::os::unix::fs::PermissionsExt;
        self.file
            .metadata()
            .ok()
            .map(|m| m.permissions().mode() & 0o777)
    }
}

impl Drop for TargetLock {
    fn drop(&mut self) {
        // Unlink while holding the lock; closing the file then releases it.
        if same_file(&self.file, &self.path) {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Whether `entry` is `.<name>.XXXXXX.<suffix>` with the `tempfile` crate's six random
/// alphanumeric characters (so `.run.csv.abc123.partial`, another target's, is not
/// `run`'s).
fn is_temporary_of(entry: &str, name: &str, suffix: &str) -> bool {
    entry
        .strip_prefix(&format!(".{name}."))
        .and_then(|rest| rest.strip_suffix(suffix))
        .is_some_and(|mid| mid.len() == 6 && mid.bytes().all(|b| b.is_ascii_alphanumeric()))
}

/// Whether `dir` holds only regular files (what a run's temporary directory holds).
fn only_files(dir: &Path) -> bool {
    fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .into_iter()
            .all(|e| e.and_then(|e| e.file_type()).is_ok_and(|t| t.is_file()))
    })
}

/// Removes the temporaries a killed run of `name` left in `parent`: directories
/// `.<name>.XXXXXX.partial` holding only files, files `.<name>.XXXXXX.partial` (a single
/// output's), and `.<name>.XXXXXX.previous` directories holding only the replaced run.
/// Call it only while holding `name`'s [`TargetLock`]: every live run of `name` holds it,
/// so these belong to dead runs. Returns the paths removed.
pub fn clean_stale(parent: &Path, name: &str) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = fs::read_dir(parent) else {
        return removed;
    };
    for entry in entries.flatten() {
        let entry_name = entry.file_name().to_string_lossy().into_owned();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        let path = entry.path();
        let gone = if is_temporary_of(&entry_name, name, ".partial") {
            if kind.is_dir() && only_files(&path) {
                fs::remove_dir_all(&path).is_ok()
            } else {
                kind.is_file() && fs::remove_file(&path).is_ok()
            }
        } else if is_temporary_of(&entry_name, name, ".previous") && kind.is_dir() {
            let old = path.join("run");
            let lone = fs::read_dir(&path).is_ok_and(|e| e.count() == 1);
            lone && fs::symlink_metadata(&old).is_ok_and(|m| m.is_dir())
                && only_files(&old)
                && fs::remove_dir_all(&path).is_ok()
        } else {
            false
        };
        if gone {
            removed.push(path);
        }
    }
    removed
}

/// Publishes one output file at `path` under the rules of a run directory: `path`'s lock
/// is held while it is written (a concurrent writer fails with one line), stale
/// temporaries of earlier killed writes are removed, the bytes go to a temporary file
/// beside it (created exclusively, the mode of an ordinary new file) which is renamed onto
/// `path`. An existing file is replaced only if `force`; a directory or a symbolic link
/// at `path` never is.
///
/// # Errors
/// [`Error::Write`] naming `path`: it exists (without `force`), is a directory or a link,
/// another run holds its lock, or writing fails.
pub fn publish_file(path: &Path, bytes: &[u8], force: bool) -> Result<()> {
    let (parent, name) = split_target(path)?;
    fs::create_dir_all(&parent).map_err(write_err(&parent))?;
    let _lock = TargetLock::acquire(&parent, &name, path)?;
    clean_stale(&parent, &name);
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            return Err(refuse(
                path,
                "is a symbolic link; an output is never written through one",
            ));
        }
        Ok(m) if !m.is_file() => return Err(refuse(path, "exists and is not a file")),
        Ok(_) if !force => {
            return Err(refuse(
                path,
                "exists; nothing was written (pass --force to replace it)",
            ));
        }
        Ok(_) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(write_err(path)(e)),
    }
    super::atomic::write_bytes_atomic(path, bytes)
}
