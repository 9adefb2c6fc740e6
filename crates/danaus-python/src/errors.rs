//! The `danaus.DanausError` hierarchy: every [`danaus::Error`] becomes the exception of
//! its kind, with the same one-line message the command line prints after `error: `.

use danaus::Error;
use danaus::dynamics::DynamicsError as CoreDynamics;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

pyo3::create_exception!(
    danaus,
    DanausError,
    PyException,
    "Base of every error Danaus raises. `str(e)` is the one-line message the `danaus` \
     command line prints after `error: `, naming the file, line, key, frame or time and \
     the cause."
);
pyo3::create_exception!(
    danaus,
    ScenarioError,
    DanausError,
    "A scenario (TOML) is malformed or inconsistent: unknown or missing key, bad value, \
     too many output samples."
);
pyo3::create_exception!(
    danaus,
    ReadError,
    DanausError,
    "A file could not be read (missing, not permitted, ...)."
);
pyo3::create_exception!(
    danaus,
    WriteError,
    DanausError,
    "A file or directory could not be written (also an MCAP file or a figure)."
);
pyo3::create_exception!(
    danaus,
    MorphologyError,
    DanausError,
    "The insect's morphology could not be loaded or is invalid."
);
pyo3::create_exception!(
    danaus,
    KinematicsError,
    DanausError,
    "The prescribed kinematics could not be loaded or are invalid."
);
pyo3::create_exception!(
    danaus,
    AeroError,
    DanausError,
    "The aerodynamic model could not be built (its options or the planform are invalid)."
);
pyo3::create_exception!(
    danaus,
    MocapError,
    DanausError,
    "A motion-capture trial could not be read, processed or fitted."
);
pyo3::create_exception!(
    danaus,
    DynamicsError,
    DanausError,
    "The equations of motion could not be built or evaluated."
);
pyo3::create_exception!(
    danaus,
    IntegrationError,
    DanausError,
    "The integration failed (step limit or step-size underflow, a non-finite or singular \
     state); the message names the simulated time."
);
pyo3::create_exception!(
    danaus,
    AnalysisError,
    DanausError,
    "An analysis (Floquet, abdomen study, sweep, a trim or closed-loop flight) failed or was \
     given invalid options."
);
pyo3::create_exception!(
    danaus,
    InvalidInputError,
    DanausError,
    "An argument or input value is invalid (a frame range, a model name, an option)."
);

/// The Python exception of `e`, its message `e`'s one-line `Display`. An error naming its
/// file ([`Error::InFile`]) is raised as the class of the error inside; a file that
/// cannot be read is a [`ReadError`] whichever crate read it.
pub fn to_py(e: &Error) -> PyErr {
    let message = e.to_string();
    match kind(e) {
        Kind::Scenario => ScenarioError::new_err(message),
        Kind::Read => ReadError::new_err(message),
        Kind::Write => WriteError::new_err(message),
        Kind::Morphology => MorphologyError::new_err(message),
        Kind::Kinematics => KinematicsError::new_err(message),
        Kind::Aero => AeroError::new_err(message),
        Kind::Mocap => MocapError::new_err(message),
        Kind::Dynamics => DynamicsError::new_err(message),
        Kind::Integration => IntegrationError::new_err(message),
        Kind::Analysis => AnalysisError::new_err(message),
        Kind::Invalid => InvalidInputError::new_err(message),
    }
}

/// The exception classes, one per kind of [`Error`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// [`ScenarioError`].
    Scenario,
    /// [`ReadError`].
    Read,
    /// [`WriteError`].
    Write,
    /// [`MorphologyError`].
    Morphology,
    /// [`KinematicsError`].
    Kinematics,
    /// [`AeroError`].
    Aero,
    /// [`MocapError`].
    Mocap,
    /// [`DynamicsError`].
    Dynamics,
    /// [`IntegrationError`].
    Integration,
    /// [`AnalysisError`].
    Analysis,
    /// [`InvalidInputError`].
    Invalid,
}

/// The kind of `e` (the inner error's for [`Error::InFile`]).
pub fn kind(e: &Error) -> Kind {
    match e {
        Error::Read { .. }
        | Error::Morphology(danaus::morphology::MorphologyError::Io { .. })
        | Error::Kinematics(danaus::kinematics::KinematicsError::Io { .. })
        | Error::Mocap(danaus::mocap_pipeline::MocapError::Io { .. })
        | Error::Mocap(danaus::mocap_pipeline::MocapError::NotAFile { .. }) => Kind::Read,
        Error::Write { .. } | Error::Mcap { .. } | Error::Figure { .. } => Kind::Write,
        Error::Scenario { .. } => Kind::Scenario,
        Error::Morphology(_) => Kind::Morphology,
        Error::Kinematics(_) => Kind::Kinematics,
        Error::Mocap(_) => Kind::Mocap,
        Error::Dynamics(
            CoreDynamics::Integration(_)
            | CoreDynamics::NonFinite { .. }
            | CoreDynamics::Singular { .. }
            | CoreDynamics::NotARotation { .. },
        ) => Kind::Integration,
        Error::Dynamics(_) => Kind::Dynamics,
        Error::Simulation { .. } => Kind::Integration,
        Error::Aero(_) => Kind::Aero,
        Error::Analysis(_) | Error::Control(_) => Kind::Analysis,
        Error::InFile { source, .. } => kind(source),
        Error::Invalid(_) | Error::Strict(_) | Error::Usage(_) => Kind::Invalid,
    }
}

/// `Result<T, danaus::Error>` -> `PyResult<T>`.
pub trait IntoPyResult<T> {
    /// The value, or the exception of the error.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| to_py(&e))
    }
}

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("DanausError", py.get_type::<DanausError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ReadError", py.get_type::<ReadError>())?;
    m.add("WriteError", py.get_type::<WriteError>())?;
    m.add("MorphologyError", py.get_type::<MorphologyError>())?;
    m.add("KinematicsError", py.get_type::<KinematicsError>())?;
    m.add("AeroError", py.get_type::<AeroError>())?;
    m.add("MocapError", py.get_type::<MocapError>())?;
    m.add("DynamicsError", py.get_type::<DynamicsError>())?;
    m.add("IntegrationError", py.get_type::<IntegrationError>())?;
    m.add("AnalysisError", py.get_type::<AnalysisError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An error naming its file keeps the class of the error inside it.
    #[test]
    fn in_file_errors_take_the_inner_kind() {
        let inner = Error::Scenario {
            origin: "s.toml".into(),
            message: "bad".into(),
        };
        let e = Error::in_file(std::path::Path::new("f.toml"), inner);
        assert_eq!(kind(&e), Kind::Scenario);
        let e = Error::Simulation {
            t: 0.5,
            message: "step".into(),
        };
        assert_eq!(kind(&e), Kind::Integration);
    }
}
