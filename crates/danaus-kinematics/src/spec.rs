//! The serde (TOML) description of a flight's prescribed kinematics.
//!
//! The file format, written by hand or by `danaus-mocap` from its fits:
//!
//! ```toml
//! frequency_hz = 10.2247            # common wingbeat frequency f (Hz), > 0
//! stroke_plane_angle_deg = 25.4292  # beta (deg)
//! abdomen_mode = "measured"         # optional: "measured" (default) | "fixed" | "opposite"
//! description = "..."               # optional free text
//!
//! [right_wing.phi]                  # flapping angle phi_R; also theta and psi
//! law = "fourier"
//! a0_deg = -0.83724
//! an_deg = [59.7558745992612, -0.137466978762473]
//! bn_deg = [-6.55441083419535, 6.435543953825]
//! fitted_frequency_hz = 10.2247     # optional, documentation only
//!
//! [right_wing.psi]
//! law = "fourier"
//! harmonic = 2                      # optional, default 1: the series runs at 2 f
//! a0_deg = -1.9753
//! an_deg = [-2.063160749463]
//! bn_deg = [-2.60158935092774]
//!
//! # [left_wing.phi] ...             # optional; when absent the left wing copies the right
//!
//! [thorax_pitch]                    # optional, default constant 0
//! law = "sinusoid"
//! amplitude_deg = 8.3
//! phase_deg = 8.3                   # optional, default 0
//! offset_deg = 18.6                 # optional, default 0
//!
//! [abdomen_pitch]                   # optional, default constant 0 (relative to thorax)
//! law = "constant"
//! value_deg = 17.3
//! ```
//!
//! The other laws are `berman_wang_flapping` (`amplitude_deg`, `shape_k`, optional
//! `phase_deg`, `offset_deg`), `berman_wang_pitch` (`amplitude_deg`, `shape_c`, ...) and
//! `berman_wang_deviation` (`amplitude_deg`, optional `harmonic` = N default 2, ...); see
//! [`AngleLaw`]. Unknown keys are errors.

use serde::{Deserialize, Serialize};

use crate::{AngleLaw, KinematicsError};

/// The three Euler-angle laws of one wing, eqs. (3) and (6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingKinematics {
    /// Flapping angle `phi(t)`.
    pub phi: AngleLaw,
    /// Pitch angle `theta(t)`.
    pub theta: AngleLaw,
    /// Deviation angle `psi(t)`.
    pub psi: AngleLaw,
}

impl WingKinematics {
    /// Validates the three laws; `field` is the wing's path (`right_wing`, `left_wing`).
    ///
    /// # Errors
    /// The first bad law's error, its field under `field` (e.g. `right_wing.phi`).
    pub fn validate(&self, field: &str) -> Result<(), KinematicsError> {
        self.phi.validate(&format!("{field}.phi"))?;
        self.theta.validate(&format!("{field}.theta"))?;
        self.psi.validate(&format!("{field}.psi"))
    }
}

/// What the abdomen does, for the abdomen study of paper section VI.D (Fig. 13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbdomenMode {
    /// The prescribed law `theta_A(t)` as given.
    #[default]
    Measured,
    /// Fixed at the law's exact mean over one wingbeat.
    Fixed,
    /// Opposite phase: `2 mean(theta_A) - theta_A(t)` (the authors' definition).
    Opposite,
}

impl std::str::FromStr for AbdomenMode {
    type Err = KinematicsError;
    /// Parses `measured`, `fixed` or `opposite` (the TOML spelling).
    fn from_str(s: &str) -> Result<Self, KinematicsError> {
        match s {
            "measured" => Ok(AbdomenMode::Measured),
            "fixed" => Ok(AbdomenMode::Fixed),
            "opposite" => Ok(AbdomenMode::Opposite),
            _ => Err(KinematicsError::UnknownName {
                what: "abdomen mode",
                name: s.to_string(),
                expected: "measured, fixed, opposite",
            }),
        }
    }
}

/// The whole kinematics file: everything a [`crate::FlightKinematics`] is built from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicsSpec {
    /// The common wingbeat frequency `f` (Hz) at which every law is evaluated.
    pub frequency_hz: f64,
    /// The stroke-plane angle `beta` of eqs. (3) and (6) (deg).
    pub stroke_plane_angle_deg: f64,
    /// How the abdomen law is applied. Default [`AbdomenMode::Measured`].
    #[serde(default)]
    pub abdomen_mode: AbdomenMode,
    /// Free text: source of the data, trial, fit settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The right wing's angle laws.
    pub right_wing: WingKinematics,
    /// The left wing's angle laws; `None` means symmetric kinematics (a copy of the right).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left_wing: Option<WingKinematics>,
    /// The thorax pitch `theta_B(t)`, `R = exp(theta_B e2^)` (positive nose-up). Default 0.
    #[serde(default)]
    pub thorax_pitch: AngleLaw,
    /// The abdomen pitch relative to the thorax `theta_A(t)`, `Q_A = exp(theta_A e2^)`.
    /// Default 0.
    #[serde(default)]
    pub abdomen_pitch: AngleLaw,
}

impl KinematicsSpec {
    /// Checks every value, naming the first bad field.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`], [`KinematicsError::OutOfRange`],
    /// [`KinematicsError::LengthMismatch`] or [`KinematicsError::UnknownName`] naming the
    /// first bad field by its dotted TOML path.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        if !self.frequency_hz.is_finite() {
            return Err(KinematicsError::NonFinite {
                field: "frequency_hz".into(),
                value: self.frequency_hz,
            });
        }
        if self.frequency_hz <= 0.0 {
            return Err(KinematicsError::OutOfRange {
                field: "frequency_hz".into(),
                value: self.frequency_hz,
                expected: "a frequency > 0 Hz",
            });
        }
        if !self.stroke_plane_angle_deg.is_finite() {
            return Err(KinematicsError::NonFinite {
                field: "stroke_plane_angle_deg".into(),
                value: self.stroke_plane_angle_deg,
            });
        }
        self.right_wing.validate("right_wing")?;
        if let Some(left) = &self.left_wing {
            left.validate("left_wing")?;
        }
        self.thorax_pitch.validate("thorax_pitch")?;
        self.abdomen_pitch.validate("abdomen_pitch")
    }

    /// The left wing's laws: its own, or the right wing's when symmetric.
    pub fn left_wing_or_right(&self) -> &WingKinematics {
        self.left_wing.as_ref().unwrap_or(&self.right_wing)
    }
}
