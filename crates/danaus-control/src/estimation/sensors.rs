//! Sensor models: body rates with noise and bias, an attitude sensor, the ground or air
//! velocity, and the position from motion capture at its frame rate; seeded and
//! reproducible ([`Noise`]).
//!
//! At a measurement time each sensor reads the true state `y` against the reference
//! orbit `z*` at the same phase, in the error coordinates of the wingbeat map
//! (`crate::sensitivity`: velocity, angular velocities, then attitude deviations):
//!
//! ```text
//! velocity  y_v = (x_dot - w_s) - x_dot* + n_v        (w_s = 0 on the ground, the wind in the air)
//! rates     y_w = (Omega + b) - Omega* + n_w          (b: the gyro bias, drawn once per flight)
//! attitude  y_a = log(R*^T R exp(n_a^))               (= eta + n_a to first order)
//! ```
//!
//! with independent zero-mean Gaussian noises of the standard deviations of the options
//! per axis. Motion capture samples `x + n_x` at the frames `t = i / f` of its clock
//! (a [`MocapFrame`] each); the filter of this crate does not fuse it (the position is
//! not part of the wingbeat map's state).

use danaus_dynamics::integrate::State;
use danaus_lie::{Vec3, so3};
use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::error::{ControlError, Result};

/// A seeded Gaussian noise source: ChaCha8 (whose stream for a seed is fixed across
/// versions) and the Box-Muller transform.
#[derive(Debug, Clone)]
pub struct Noise {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl Noise {
    /// The source of `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// A uniform sample in `(0, 1]` (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        ((self.rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// A standard normal sample (Box-Muller: `sqrt(-2 ln u1) (cos, sin)(2 pi u2)`).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * self.uniform()).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// Three independent normal samples of standard deviation `std`.
    pub fn vec3(&mut self, std: f64) -> Vec3 {
        Vec3::new(self.normal(), self.normal(), self.normal()) * std
    }
}

/// Which velocity the velocity sensor measures.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocityFrame {
    /// The ground velocity `x_dot` (e.g. optic flow over a textured ground).
    #[default]
    Ground,
    /// The airspeed `x_dot - w` (antennae): in a constant wind the wingbeat map of the
    /// airspeed is the map of the still air (`crate::WindSensing::Airspeed`).
    Air,
}

/// A rate gyro on the thorax: `Omega + b + n`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RateGyro {
    /// Whether it is fitted (default yes).
    pub enabled: bool,
    /// The noise's standard deviation per axis (rad/s; default 0.02).
    pub noise_std: f64,
    /// The standard deviation of the bias `b`, drawn once per flight per axis (rad/s;
    /// default 0.01); the filter estimates it.
    pub bias_std: f64,
}

impl Default for RateGyro {
    fn default() -> Self {
        Self {
            enabled: true,
            noise_std: 0.02,
            bias_std: 0.01,
        }
    }
}

/// An attitude sensor on the thorax: `R exp(n^)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeSensor {
    /// Whether it is fitted (default yes).
    pub enabled: bool,
    /// The standard deviation of the rotation vector `n` per axis (rad; default 3.5e-3,
    /// about 0.2 deg).
    pub noise_std: f64,
}

impl Default for AttitudeSensor {
    fn default() -> Self {
        Self {
            enabled: true,
            noise_std: 3.5e-3,
        }
    }
}

/// A velocity sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VelocitySensor {
    /// Whether it is fitted (default yes).
    pub enabled: bool,
    /// Ground or air velocity (default ground).
    pub frame: VelocityFrame,
    /// The noise's standard deviation per axis (m/s; default 2e-3).
    pub noise_std: f64,
}

impl Default for VelocitySensor {
    fn default() -> Self {
        Self {
            enabled: true,
            frame: VelocityFrame::Ground,
            noise_std: 2e-3,
        }
    }
}

/// Motion capture of the thorax position at its frame rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionCapture {
    /// Whether it records (default no).
    pub enabled: bool,
    /// Frames per second (Hz; default 200).
    pub frame_rate_hz: f64,
    /// The position noise's standard deviation per axis (m; default 1e-4).
    pub noise_std: f64,
}

impl Default for MotionCapture {
    fn default() -> Self {
        Self {
            enabled: false,
            frame_rate_hz: 200.0,
            noise_std: 1e-4,
        }
    }
}

/// The sensors and their noise, seeded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorOptions {
    /// The rate gyro.
    pub rate_gyro: RateGyro,
    /// The attitude sensor.
    pub attitude: AttitudeSensor,
    /// The velocity sensor.
    pub velocity: VelocitySensor,
    /// Motion capture.
    pub motion_capture: MotionCapture,
    /// The seed of the noise (default 0): the same seed, the same flight.
    pub seed: u64,
}

/// A non-negative finite number, or a typed error naming `field`.
pub(crate) fn non_negative(field: &str, x: f64) -> Result<()> {
    if !(x.is_finite() && x >= 0.0) {
        return Err(ControlError::invalid(
            field,
            format!("{x} must be finite and non-negative"),
        ));
    }
    Ok(())
}

impl SensorOptions {
    /// The sensors of the whole map state of (62), velocity, rates and attitude, without
    /// noise or bias (motion capture off, as by default).
    pub fn exact() -> Self {
        let mut s = Self::default();
        s.rate_gyro.noise_std = 0.0;
        s.rate_gyro.bias_std = 0.0;
        s.attitude.noise_std = 0.0;
        s.velocity.noise_std = 0.0;
        s
    }

    /// Checks every noise level and the frame rate.
    ///
    /// # Errors
    /// The first negative or non-finite level (e.g. `sensors.rate_gyro.noise_std`), or a
    /// frame rate that is not positive.
    pub fn validate(&self) -> Result<()> {
        non_negative("sensors.rate_gyro.noise_std", self.rate_gyro.noise_std)?;
        non_negative("sensors.rate_gyro.bias_std", self.rate_gyro.bias_std)?;
        non_negative("sensors.attitude.noise_std", self.attitude.noise_std)?;
        non_negative("sensors.velocity.noise_std", self.velocity.noise_std)?;
        non_negative(
            "sensors.motion_capture.noise_std",
            self.motion_capture.noise_std,
        )?;
        let f = self.motion_capture.frame_rate_hz;
        if self.motion_capture.enabled && !(f.is_finite() && f > 0.0) {
            return Err(ControlError::invalid(
                "sensors.motion_capture.frame_rate_hz",
                format!("{f} must be positive"),
            ));
        }
        Ok(())
    }
}

/// One motion-capture frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MocapFrame {
    /// Time (s).
    pub t: f64,
    /// The measured position (m, F_I).
    pub position: [f64; 3],
}

/// What one row block of the measurement is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Velocity (3 rows).
    Velocity,
    /// Body rates (3 rows).
    Rates,
    /// Attitude (3 rows).
    Attitude,
}

/// The measurement layout of a model with `K` attitudes and `M` vector components.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The channels, three rows each, in order.
    pub channels: Vec<Channel>,
    /// `n = M + 3K - 3`, the map state's size.
    pub n: usize,
    /// The first error index of the thorax attitude (`M - 3`).
    pub attitude: usize,
}

impl Layout {
    /// The channels `sensors` fits on a model of `K` attitudes and `M` vector components.
    ///
    /// # Errors
    /// A rate gyro or attitude sensor on a model without a free attitude, or no channel.
    pub fn new<const K: usize, const M: usize>(sensors: &SensorOptions) -> Result<Self> {
        let free_attitude = K >= 1 && M >= 9;
        let mut channels = Vec::new();
        if sensors.velocity.enabled {
            channels.push(Channel::Velocity);
        }
        for (on, ch, name) in [
            (sensors.rate_gyro.enabled, Channel::Rates, "rate_gyro"),
            (sensors.attitude.enabled, Channel::Attitude, "attitude"),
        ] {
            if on && !free_attitude {
                return Err(ControlError::invalid(
                    format!("sensors.{name}.enabled"),
                    "the model has no free thorax attitude",
                ));
            }
            if on {
                channels.push(ch);
            }
        }
        if channels.is_empty() {
            return Err(ControlError::invalid("sensors", "no sensor is enabled"));
        }
        Ok(Self {
            channels,
            n: M + 3 * K - 3,
            attitude: M - 3,
        })
    }

    /// The number of measurement rows.
    pub fn rows(&self) -> usize {
        3 * self.channels.len()
    }

    /// The measurement matrix on the filter state `(e, b)` (`n + 3` columns).
    pub fn matrix(&self) -> DMatrix<f64> {
        let mut h = DMatrix::zeros(self.rows(), self.n + 3);
        for (i, ch) in self.channels.iter().enumerate() {
            for a in 0..3 {
                match ch {
                    Channel::Velocity => h[(3 * i + a, a)] = 1.0,
                    Channel::Rates => {
                        h[(3 * i + a, 3 + a)] = 1.0;
                        h[(3 * i + a, self.n + a)] = 1.0;
                    }
                    Channel::Attitude => h[(3 * i + a, self.attitude + a)] = 1.0,
                }
            }
        }
        h
    }

    /// The noise covariance of the rows (diagonal).
    pub fn noise(&self, sensors: &SensorOptions) -> DMatrix<f64> {
        let mut r = DMatrix::zeros(self.rows(), self.rows());
        for (i, ch) in self.channels.iter().enumerate() {
            let s = match ch {
                Channel::Velocity => sensors.velocity.noise_std,
                Channel::Rates => sensors.rate_gyro.noise_std,
                Channel::Attitude => sensors.attitude.noise_std,
            };
            for a in 0..3 {
                r[(3 * i + a, 3 * i + a)] = s * s;
            }
        }
        r
    }

    /// One measurement of the true state `y` against the reference `reference` at the
    /// same phase, in the wind `wind`, with the gyro bias `bias` and fresh noise (module
    /// documentation).
    pub fn measure<const K: usize, const M: usize>(
        &self,
        sensors: &SensorOptions,
        y: &State<K, M>,
        reference: &State<K, M>,
        wind: &Vec3,
        bias: &Vec3,
        noise: &mut Noise,
    ) -> DVector<f64> {
        let mut out = DVector::zeros(self.rows());
        for (i, ch) in self.channels.iter().enumerate() {
            let v = match ch {
                Channel::Velocity => {
                    let mut v = Vec3::new(
                        y.vector[3] - reference.vector[3],
                        y.vector[4] - reference.vector[4],
                        y.vector[5] - reference.vector[5],
                    );
                    if sensors.velocity.frame == VelocityFrame::Air {
                        v -= wind;
                    }
                    v + noise.vec3(sensors.velocity.noise_std)
                }
                Channel::Rates => {
                    Vec3::new(
                        y.vector[6] - reference.vector[6],
                        y.vector[7] - reference.vector[7],
                        y.vector[8] - reference.vector[8],
                    ) + bias
                        + noise.vec3(sensors.rate_gyro.noise_std)
                }
                Channel::Attitude => {
                    let n = noise.vec3(sensors.attitude.noise_std);
                    so3::log(&(reference.rotations[0].transpose() * y.rotations[0] * so3::exp(&n)))
                }
            };
            out.fixed_rows_mut::<3>(3 * i).copy_from(&v);
        }
        out
    }
}
