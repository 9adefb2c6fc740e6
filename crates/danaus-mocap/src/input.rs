//! Reading input files with bounded resources: regular files only, at most a documented
//! number of bytes, so that `/dev/zero`, `/dev/urandom`, a FIFO or a directory given as a
//! trial is an error at once instead of a read that never ends or blocks.
//!
//! ```
//! use danaus_mocap::input::{MAX_FILE_BYTES, read_file};
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("t.csv");
//! std::fs::write(&path, "Trajectories\n").unwrap();
//! assert_eq!(read_file(&path, MAX_FILE_BYTES)?, b"Trajectories\n");
//! assert!(read_file(dir.path(), MAX_FILE_BYTES).is_err()); // a directory
//! # Ok::<(), danaus_mocap::MocapError>(())
//! ```

use std::io::Read;
use std::path::Path;

use crate::{MocapError, Result};

/// The largest trial file read (256 MiB). A VICON CSV cell takes about 10 bytes (the
/// recorded trial: 99 frames of 12 markers in 26 KB, 22 bytes per marker sample), so
/// [`crate::trial::MAX_SAMPLES`] marker samples take at most about 180 MB: the limit
/// refuses only files that could not become a trial anyway, before reading them.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// What a non-regular file is, for the error message.
fn kind_of(file_type: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() {
            return "character device";
        }
        if file_type.is_block_device() {
            return "block device";
        }
        if file_type.is_fifo() {
            return "FIFO";
        }
        if file_type.is_socket() {
            return "socket";
        }
    }
    if file_type.is_dir() {
        "directory"
    } else {
        "not a regular file"
    }
}

/// Reads the regular file at `path` (symbolic links followed), at most `limit` bytes.
///
/// The type is checked before the file is opened (opening a FIFO would block until a
/// writer comes) and again on the open handle; the read itself stops after `limit + 1`
/// bytes, so a file that grows while it is read costs no more either.
///
/// # Errors
/// [`MocapError::Io`] if it cannot be read, [`MocapError::NotAFile`] for a directory,
/// device, FIFO or socket, [`MocapError::TooLarge`] (what: `bytes`) past `limit`.
pub fn read_file(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let io = |source| MocapError::Io {
        path: path.to_path_buf(),
        source,
    };
    let not_a_file = |file_type| MocapError::NotAFile {
        path: path.to_path_buf(),
        kind: kind_of(file_type).to_string(),
    };
    let too_large = || MocapError::TooLarge {
        source_name: path.display().to_string(),
        what: "bytes".into(),
        limit: usize::try_from(limit).unwrap_or(usize::MAX),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(meta.file_type()));
    }
    if meta.len() > limit {
        return Err(too_large());
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(meta.file_type()));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len().min(limit)).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}
