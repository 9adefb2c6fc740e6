//! # danaus-mocap
//!
//! Motion-capture processing for flapping flight (paper section V.B).
//!
//! - [`trial`]: the trial model (labels, rate, frames, positions with gaps as `None`).
//! - [`vicon_csv`]: the VICON Nexus Trajectories CSV reader.
//! - [`marker_set`]: marker roles as TOML, with the paper's 12-marker Monarch default.

pub mod c3d;
pub mod fourier;
pub mod gaps;
pub mod geometry;
pub mod kinematics_fit;
pub mod marker_set;
pub mod output;
pub mod pipeline;
pub mod savitzky_golay;
pub mod stroke_plane;
pub mod synthetic;
pub mod trial;
pub mod vicon_csv;
pub mod xlsx;

mod error;

pub use c3d::{parse_c3d, read_c3d};
pub use error::{MocapError, Result};
pub use marker_set::{MarkerIndices, MarkerSet};
pub use output::{frames_csv, summary_table, write_vicon_csv};
pub use trial::{LengthUnit, Trial};
pub use vicon_csv::{parse_vicon_csv, read_vicon_csv};
pub use xlsx::{parse_vicon_xlsx, read_vicon_xlsx};

/// A 3-vector of `f64` (positions in metres, axes).
pub type Vec3 = danaus_lie::Vec3;
/// A 3x3 matrix of `f64` (rotations).
pub type Mat3 = danaus_lie::Mat3;
