//! Motion capture: read a VICON trial, run danaus-mocap's section V.B pipeline, and fit
//! the prescribed kinematics the simulations use.

use std::path::Path;

use danaus_kinematics::FlightKinematics;
use danaus_mocap::pipeline::ProcessedTrial;

use crate::error::{Error, Result};

/// A processed trial and the kinematics fitted to it.
#[derive(Debug, Clone)]
pub struct MocapFit {
    /// Per-frame attitudes, angles, velocity, acceleration and measured force.
    pub processed: ProcessedTrial,
    /// Fourier fits of the wing, thorax and abdomen angles (paper section V.B).
    pub kinematics: FlightKinematics,
}

/// Reads the trial at `path`, processes it and fits the kinematics.
pub fn fit_trial(path: &Path) -> Result<MocapFit> {
    Err(Error::Invalid(format!(
        "{}: fitting kinematics to a trial is not available yet",
        path.display()
    )))
}
