//! # danaus-mocap
//!
//! Motion-capture processing for flapping flight: what section V.B of the paper does by
//! hand, as a library a lab can run on every trial. Markers from a VICON export go in;
//! the thorax position and attitude `(x, R)`, the wing and abdomen attitudes
//! `(Q_R, Q_L, Q_A)`, the stroke plane, the wing angles of eqs. (3) and (6), their Fourier
//! fits (a `danaus-kinematics` TOML) and the measured force of Fig. 12 come out.
//!
//! Readers and data:
//! - [`format`](mod@format): [`read_trial`], any of the three formats, told apart by their content.
//! - [`input`]: the bounded file read every reader uses (regular files only, at most
//!   [`input::MAX_FILE_BYTES`]).
//! - [`trial`]: the trial model (labels, rate, frames, positions in metres with gaps as
//!   `None`, never NaN).
//! - [`vicon_csv`]: the VICON Nexus Trajectories CSV reader (all export variants).
//! - [`xlsx`]: the same table saved as an Excel workbook (calamine).
//! - [`c3d`]: C3D point data (own reader and writer; negative residual = gap).
//! - [`marker_set`]: marker roles as TOML, with the paper's 12-marker Monarch default.
//! - [`gaps`]: natural-cubic-spline gap filling up to a limit, and the gap report.
//!
//! Pipeline (section V.B):
//! - [`geometry`]: alignment to NED along the flight line, no-roll thorax and abdomen
//!   frames (or the authors' non-orthogonal ones, [`ThoraxFrame`]), least-squares wing planes.
//! - [`stroke_plane`]: the stroke plane through all wing-span directions, its yaw offset
//!   and `beta`.
//! - [`pipeline`]: [`process_trial`]: every frame's `x, R, Q_R, Q_L, Q_A`, wing angles,
//!   pitch angles, velocity, acceleration and measured force.
//! - [`savitzky_golay`]: the smoothing differentiator for the thorax path.
//! - [`fourier`]: periodogram and variable-projection Fourier fits.
//! - [`kinematics_fit`]: the section V.B fits as a `FlightKinematics` TOML.
//!
//! Output and tests:
//! - [`output`]: per-frame CSV, a VICON-layout CSV writer, the summary table.
//! - [`synthetic`]: the marker generator (known kinematics -> synthetic trial).
//! - [`MocapError`]: typed errors naming file, line, field, marker or frame.
//!
//! ```
//! use danaus_mocap::{MarkerSet, process_trial, PipelineOptions};
//! use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
//! use danaus_mocap::kinematics_fit::{fit_kinematics, FitOrders};
//!
//! // A synthetic Monarch trial from the authors' kinematics, then back again.
//! let trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
//! let out = process_trial(&trial, &MarkerSet::monarch(), &PipelineOptions::default()).unwrap();
//! assert_eq!(out.frames.len(), 99);
//! let fit = fit_kinematics(&out, &FitOrders::default()).unwrap();
//! assert!((fit.frequency - 10.2247).abs() < 0.05);
//! let toml = fit.to_toml_string().unwrap(); // loads with FlightKinematics::from_toml_str
//! assert!(toml.contains("frequency_hz"));
//! ```

#![warn(missing_docs)]

pub mod c3d;
pub mod format;
pub mod fourier;
pub mod gaps;
pub mod geometry;
pub mod input;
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

mod checks;
mod error;
mod xlsx_limits;

pub use c3d::{parse_c3d, read_c3d};
pub use error::{MocapError, Result};
pub use format::{TrialFormat, parse_trial, read_trial};
pub use geometry::ThoraxFrame;
pub use kinematics_fit::{FitOrders, KinematicsFit, fit_kinematics};
pub use marker_set::{MarkerIndices, MarkerSet};
pub use output::{frame_columns, frames_csv, summary_table, write_vicon_csv};
pub use pipeline::{
    FrameRecord, PipelineOptions, ProcessedTrial, StrokePlaneChoice, process_trial,
};
pub use stroke_plane::StrokePlane;
pub use trial::{LengthUnit, Trial};
pub use vicon_csv::{parse_vicon_csv, read_vicon_csv};
pub use xlsx::{parse_vicon_xlsx, read_vicon_xlsx};

/// Types of the layers below that this crate's public items take or return.
pub use danaus_kinematics::{FlightKinematics, KinematicsSpec};
pub use danaus_lie::{WingAngles, WingSide};

/// A 3-vector of `f64` (positions in metres, axes).
pub type Vec3 = danaus_lie::Vec3;
/// A 3x3 matrix of `f64` (rotations).
pub type Mat3 = danaus_lie::Mat3;
