//! Bounded reading of the facade's input files (scenarios, marker sets, sweep specs, the
//! shard files of `sweep-merge` and `fly-merge`): only regular files, each within a
//! documented size, so that a path to `/dev/zero`, `/dev/urandom` or a FIFO is an error
//! naming it rather than a read that never ends (`docs/reliability.md`, "Limits").

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// The largest TOML file the facade reads (scenario, marker set, sweep spec), in bytes:
/// 4 MiB. The shipped scenarios are under 2 KB; a scenario with inline kinematics of
/// eight 1000-harmonic Fourier laws is about 0.4 MB.
pub const MAX_TOML_BYTES: u64 = 4 << 20;

/// The largest shard file (`sweep-merge`, `fly-merge`), in bytes: 256 MiB, about two
/// million rows of a sweep of a few parameters and outputs.
pub const MAX_SHARD_BYTES: u64 = 256 << 20;

/// The largest total of the shard files one merge reads, in bytes: 512 MiB, so that the
/// texts and the merged result stay within 1 GB of memory.
pub const MAX_MERGE_BYTES: u64 = 512 << 20;

/// The UTF-8 text of the regular file at `path`, at most `limit` bytes.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("s.toml");
/// std::fs::write(&p, "model = \"full\"\n").unwrap();
/// assert_eq!(danaus::files::read_text(&p, 1024)?, "model = \"full\"\n");
/// // A directory (or a device, a FIFO) is never read; nor is a file above the limit.
/// assert!(danaus::files::read_text(dir.path(), 1024).is_err());
/// assert!(danaus::files::read_text(&p, 4).unwrap_err().to_string().contains("limit of 4 bytes"));
/// # Ok::<(), danaus::Error>(())
/// ```
///
/// # Errors
/// [`Error::Read`] naming the file: the operating system's error, `InvalidInput` for a
/// path that is not a regular file (checked before it is opened: opening a FIFO blocks),
/// `FileTooLarge` above `limit`, `InvalidData` for text that is not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    read_bounded(path, limit).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn read_bounded(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::{Error as IoError, ErrorKind};
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(IoError::new(
                ErrorKind::InvalidInput,
                "not a regular file (a device, FIFO, socket or directory is never read)",
            ));
        }
        if meta.len() > limit {
            return Err(too_large(limit));
        }
        Ok(())
    };
    check(&std::fs::metadata(path)?)?;
    let file = std::fs::File::open(path)?;
    // Again on the open file: the path may have been replaced in between.
    let meta = file.metadata()?;
    check(&meta)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(limit));
    }
    String::from_utf8(bytes).map_err(|e| IoError::new(ErrorKind::InvalidData, e.utf8_error()))
}

fn too_large(limit: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::FileTooLarge,
        format!("larger than the limit of {limit} bytes"),
    )
}
