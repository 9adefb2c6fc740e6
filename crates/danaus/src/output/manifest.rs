//! The manifest of a run directory (`manifest.json`): its name, its format and content,
//! read by the target checks and written by [`super::RunDir`].

use serde::Serialize;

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
    /// The slice of the run that wrote it ([`RunDir::slice`](super::RunDir::slice), e.g. a sweep's shard `1/4`),
    /// absent for a run that is not sliced.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slice: Option<String>,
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
