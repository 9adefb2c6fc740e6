//! Figures as pure functions of data: each builds a [`Figure`] (panels of curves) that
//! [`render_png`] and [`render_svg`] draw into bytes; [`crate::output`] writes the files.
//!
//! - [`chart`]: [`Figure`], [`Panel`], [`Curve`], the rendering.
//! - [`trajectory`]: a simulated run: wing kinematics (paper Fig. 11), thorax motion
//!   (Fig. 12, against the recorded flight when a trial is given), loads.
//! - [`abdomen`]: the abdomen study (Fig. 13).
//! - [`control`]: a closed-loop flight and a Monte Carlo of them (`danaus fly`).
//! - [`floquet`]: Floquet multipliers and the convergence to the periodic orbit.
//! - [`heat_map`]: the sweep heat map.
//! - [`identify`]: an identification: recorded vs simulated, the correlation matrix.
//! - [`loads`]: a tethered run: force components over the wingbeat, per wing.
//! - [`mocap`]: a motion-capture trial: fitted kinematics, measured thorax motion.

pub mod abdomen;
pub mod chart;
pub mod control;
pub mod floquet;
pub mod heat_map;
pub mod identify;
pub mod loads;
pub mod mocap;
pub mod robustness;
pub mod trajectory;

pub use abdomen::{
    AbdomenSeries, abdomen_figure, abdomen_series_figure, wingbeat_mean, wingbeat_mean_velocity,
};
pub use chart::{Curve, Figure, PALETTE, Panel, intervals, panel, render_png, render_svg};
pub use control::{flight_figure, monte_carlo_figure};
pub use floquet::{convergence_figure, multipliers_figure};
pub use heat_map::{HEAT_MAP_SIZE, HeatMap, render_heat_map_png, render_heat_map_svg};
pub use identify::{correlation_heat_map, identify_trajectory_figure};
pub use mocap::{fitted_kinematics_figure, measured_downstrokes, measured_thorax_figure};
pub use trajectory::{downstrokes, loads_figure, thorax_figure, wing_kinematics_figure};

/// Writing moved to [`crate::output`]; re-exported here for the existing callers.
pub use crate::output::{write_figure, write_heat_map};
