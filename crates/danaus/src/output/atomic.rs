//! Atomic single-file output: write into a fresh temporary file beside the target, then
//! rename it onto the target.
//!
//! A reader (or a crashed run) never sees a half-written file: either the old file, or
//! nothing, or the complete new file. The temporary file has an unpredictable name and is
//! created exclusively (`O_EXCL`, by the `tempfile` crate), so a symbolic link planted
//! beside the target is never followed. A command that writes several files publishes
//! them together through [`super::RunDir`] instead. The file gets the mode of an ordinary
//! new file (0o666 less the umask, 0644 under the usual 022), as the target would have had
//! if written in place.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::{Error, Result};

/// Maps an I/O error while writing `path` into [`Error::Write`].
pub fn io_err(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes a file atomically: `body` writes into a buffered temporary file in the target's
/// directory, which is flushed, synced and renamed onto `path` only when `body`
/// succeeds. On failure the temporary file is removed and `path` is left untouched.
///
/// # Errors
/// [`Error::Write`] naming `path` when the temporary file cannot be created, written,
/// synced or renamed; any error of `body`.
pub fn write_atomic<F>(path: &Path, body: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<fs::File>) -> Result<()>,
{
    let err = io_err(path);
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".partial");
    #[cfg(unix)]
    {
        // The mode of an ordinary new file (0o666 less the umask), not tempfile's 0600.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let tmp = builder.tempfile_in(dir).map_err(&err)?;
    let (file, tmp_path) = tmp.into_parts();
    // `tmp_path` removes the temporary file when dropped, unless it is persisted.
    let mut writer = BufWriter::with_capacity(1 << 16, file);
    body(&mut writer)?;
    let file = writer.into_inner().map_err(|e| err(e.into_error()))?;
    file.sync_all().map_err(&err)?;
    drop(file);
    tmp_path.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

/// Writes bytes atomically (see [`write_atomic`]).
///
/// # Errors
/// As [`write_atomic`].
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic(path, |w| w.write_all(bytes).map_err(io_err(path)))
}

/// Creates an output directory (and its parents).
///
/// # Errors
/// [`Error::Write`] naming `path`.
pub fn create_dir(path: &Path) -> Result<()> {
    fs::create_dir_all(path).map_err(io_err(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn failed_body_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let r = write_atomic(&path, |w| {
            w.write_all(b"half").unwrap();
            Err(Error::Invalid("boom".into()))
        });
        assert!(r.is_err());
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn successful_body_replaces_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        fs::write(&path, "old").unwrap();
        write_bytes_atomic(&path, b"new").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(entries(dir.path()), ["out.txt"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_at_the_old_temporary_name_is_not_followed() {
        // The old writer used the fixed name `.<name>.partial` and followed a link there.
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        fs::write(&victim, "precious").unwrap();
        std::os::unix::fs::symlink(&victim, dir.path().join(".trajectory.csv.partial")).unwrap();
        let path = dir.path().join("trajectory.csv");
        write_bytes_atomic(&path, b"t_s\n0\n").unwrap();
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        assert_eq!(fs::read_to_string(&path).unwrap(), "t_s\n0\n");
    }

    #[test]
    fn a_target_that_is_a_directory_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trajectory.mcap");
        fs::create_dir(&path).unwrap();
        let e = write_bytes_atomic(&path, b"x").unwrap_err();
        assert!(e.to_string().contains("trajectory.mcap"), "{e}");
        assert_eq!(entries(dir.path()), ["trajectory.mcap"]);
    }
}
