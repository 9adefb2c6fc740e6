//! The facade's error type: every failure names the file, field or time and the cause.

use std::path::PathBuf;

/// Everything that can go wrong in the facade: reading scenarios, simulating, writing
/// outputs. The `Display` text of every variant is one line that names what failed and why,
/// so the command line can print `error: <text>` and exit.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A file or directory could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A scenario file is malformed or inconsistent (unknown key, missing key, bad value).
    #[error("scenario {origin}: {message}")]
    Scenario {
        /// The file, or `<embedded>` / `<string>`.
        origin: String,
        /// What is wrong, with the TOML line and key where the parser knows it.
        message: String,
    },
    /// The morphology could not be loaded or is invalid.
    #[error("morphology: {0}")]
    Morphology(#[from] danaus_morphology::MorphologyError),
    /// The kinematics could not be loaded or is invalid.
    #[error("kinematics: {0}")]
    Kinematics(#[from] danaus_kinematics::KinematicsError),
    /// The motion-capture trial could not be read or processed.
    #[error("motion capture: {0}")]
    Mocap(#[from] danaus_mocap::MocapError),
    /// The aerodynamic model could not be built, or a species' `[aero]` table is invalid.
    #[error("aerodynamics: {0}")]
    Aero(#[from] danaus_aero::AeroError),
    /// The equations of motion could not be built or evaluated.
    #[error("dynamics: {0}")]
    Dynamics(#[from] danaus_dynamics::DynamicsError),
    /// The integration failed (non-finite state, step-size underflow, ...).
    #[error("simulation failed at t = {t:.6} s: {message}")]
    Simulation {
        /// Simulated time of the failure (s).
        t: f64,
        /// The cause.
        message: String,
    },
    /// An MCAP file could not be written or read.
    #[error("MCAP {path}: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A figure could not be drawn.
    #[error("figure {path}: {message}")]
    Figure {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// An analysis (Floquet, abdomen study, sweep) failed.
    #[error("analysis: {0}")]
    Analysis(#[from] danaus_analysis::AnalysisError),
    /// Trim, linearisation, LQR design or closed-loop flight failed (danaus-control).
    #[error("control: {0}")]
    Control(#[from] danaus_control::ControlError),
    /// An argument or an input value is invalid.
    #[error("{0}")]
    Invalid(String),
    /// An error in the content of a file that the inner error does not name itself (a
    /// morphology, aerodynamics or marker-set file): `<path>: <inner>`.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        source: Box<Error>,
    },
    /// A warning turned into an error by `--strict`.
    #[error("{0} (--strict: warnings are errors)")]
    Strict(String),
    /// The command line does not parse (unknown subcommand or flag, bad value, missing
    /// argument): clap's message folded to one line.
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// `inner`, naming the file it came from (unless it is already a read error of it).
    pub fn in_file(path: &std::path::Path, inner: Error) -> Error {
        match inner {
            Error::Read { .. } | Error::InFile { .. } => inner,
            other => Error::InFile {
                path: path.to_path_buf(),
                source: Box::new(other),
            },
        }
    }
}

impl Error {
    /// A morphology error from the file at `path`, naming the file: danaus-morphology's
    /// read and TOML errors name it already, its validation errors (`thorax.mass: must be
    /// positive`) and `[aero]` section errors name only the key, so they become
    /// `<path>: morphology: <key>: <cause>`.
    pub fn morphology_file(
        path: &std::path::Path,
        error: danaus_morphology::MorphologyError,
    ) -> Error {
        use danaus_morphology::MorphologyError as M;
        match error {
            M::Io { .. } | M::Toml { path: Some(_), .. } => Error::Morphology(error),
            other => Error::in_file(path, Error::Morphology(other)),
        }
    }
}

/// The facade's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A tethered run's error ([`danaus_dynamics::tethered::TetheredError`]) of the scenario
    /// or body `origin`: the aerodynamics' and the dynamics' as theirs, an induced flow that
    /// does not converge as [`Error::Scenario`] naming its key, the rest as
    /// [`Error::Invalid`].
    pub(crate) fn tethered(origin: &str, e: danaus_dynamics::tethered::TetheredError) -> Error {
        use danaus_dynamics::tethered::TetheredError;
        match e {
            TetheredError::Aero(e) => Error::Aero(e),
            TetheredError::Dynamics(e) => Error::Dynamics(e),
            e @ TetheredError::InducedFlow { .. } => Error::Scenario {
                origin: origin.to_string(),
                message: e.to_string(),
            },
            e => Error::Invalid(e.to_string()),
        }
    }
}
