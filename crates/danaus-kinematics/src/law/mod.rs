//! Periodic angle laws: their serde description ([`AngleLaw`], degrees) and their compiled,
//! allocation-free evaluation ([`CompiledLaw`], radians) with exact first and second time
//! derivatives.
//!
//! Every law is periodic with the wingbeat period `T = 1/f`; `omega = 2 pi f`.
//!
//! | law | value `a(t)` |
//! |---|---|
//! | `constant` | `a0` |
//! | `fourier` | `A0 + sum_q AN_q cos(q h omega t) + BN_q sin(q h omega t)` |
//! | `sinusoid` | `offset + A sin(h omega t + phase)` |
//! | `berman_wang_flapping` | `offset + A asin(K sin(omega t + phase)) / asin(K)` |
//! | `berman_wang_pitch` | `offset + A tanh(C sin(omega t + phase)) / tanh(C)` |
//! | `berman_wang_deviation` | `offset + A sin(N omega t + phase)` |
//!
//! (`h` is the harmonic multiplier, `N` the deviation multiplier: 2 gives the figure-eight.)
//!
//! By concern: this module describes and validates a law ([`AngleLaw`]); `modify`
//! derives laws from it (mean, scaled, opposite, phase-shifted); `compiled` evaluates it
//! ([`CompiledLaw`], [`AngleSample`]).

mod compiled;
mod modify;

pub use compiled::{AngleSample, CompiledLaw};

use serde::{Deserialize, Serialize};

use crate::KinematicsError;

fn one() -> u32 {
    1
}
fn two() -> u32 {
    2
}
fn is_one(h: &u32) -> bool {
    *h == 1
}
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// One prescribed angle as a periodic function of time, as written in the TOML file
/// (angles and phases in degrees; the `law` key selects the variant).
///
/// The phase of every law is the argument offset of its fundamental; the
/// [`AngleLaw::phase_shifted`] modifier shifts the whole law in time instead.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum AngleLaw {
    /// A constant angle `a(t) = value`.
    Constant {
        /// The value (deg).
        value_deg: f64,
    },
    /// The Fourier series the paper's authors fit to the recorded angles
    /// (the authors' fits): `a(t) = A0 + sum_{q=1..n} AN_q cos(2 pi q h f t) +
    /// BN_q sin(2 pi q h f t)`, evaluated at the common wingbeat frequency `f`.
    Fourier {
        /// Mean `A0` (deg).
        a0_deg: f64,
        /// Cosine coefficients `AN_1..AN_n` (deg).
        #[serde(default)]
        an_deg: Vec<f64>,
        /// Sine coefficients `BN_1..BN_n` (deg), as many as `an_deg`.
        #[serde(default)]
        bn_deg: Vec<f64>,
        /// Harmonic multiplier `h >= 1`: the series runs at `h f` (2 for the deviation
        /// angle, whose single harmonic is the wingbeat's second). Default 1.
        #[serde(default = "one", skip_serializing_if = "is_one")]
        harmonic: u32,
        /// The frequency (Hz) the fit found for this angle alone. Documentation only: the
        /// model evaluates every law at the common `frequency_hz`, as the authors did.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        fitted_frequency_hz: Option<f64>,
    },
    /// A pure sinusoid `a(t) = offset + A sin(2 pi h f t + phase)`.
    Sinusoid {
        /// Amplitude `A` (deg).
        amplitude_deg: f64,
        /// Phase (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        phase_deg: f64,
        /// Offset, the mean (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_deg: f64,
        /// Harmonic multiplier `h >= 1`. Default 1.
        #[serde(default = "one", skip_serializing_if = "is_one")]
        harmonic: u32,
    },
    /// Berman & Wang (2007, paper ref. \[36\]) flapping angle
    /// `phi(t) = offset + phi_m asin(K sin(2 pi f t + phase)) / asin(K)`, `0 < K <= 1`:
    /// `K -> 0` is the sine, `K = 1` the triangle wave (constant rate, see
    /// [`CompiledLaw::evaluate`] for the reversal instants).
    BermanWangFlapping {
        /// Amplitude `phi_m` (deg).
        amplitude_deg: f64,
        /// Shape parameter `K` in `(0, 1]`.
        shape_k: f64,
        /// Phase (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        phase_deg: f64,
        /// Offset, the mean (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_deg: f64,
    },
    /// Berman & Wang pitch angle
    /// `theta(t) = offset + theta_m tanh(C sin(2 pi f t + phase)) / tanh(C)`, `C >= 0`:
    /// `C = 0` is the sine, `C -> infinity` the square wave.
    BermanWangPitch {
        /// Amplitude `theta_m` (deg).
        amplitude_deg: f64,
        /// Shape parameter `C >= 0`.
        shape_c: f64,
        /// Phase (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        phase_deg: f64,
        /// Offset, the mean (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_deg: f64,
    },
    /// Berman & Wang deviation angle `psi(t) = offset + psi_m sin(2 pi N f t + phase)`;
    /// `N = 2` (default) traces a figure-eight, `N = 1` an oval.
    BermanWangDeviation {
        /// Amplitude `psi_m` (deg).
        amplitude_deg: f64,
        /// Multiplier `N >= 1`. Default 2.
        #[serde(default = "two")]
        harmonic: u32,
        /// Phase (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        phase_deg: f64,
        /// Offset, the mean (deg). Default 0.
        #[serde(default, skip_serializing_if = "is_zero")]
        offset_deg: f64,
    },
}

impl Default for AngleLaw {
    /// The zero angle.
    fn default() -> Self {
        AngleLaw::Constant { value_deg: 0.0 }
    }
}

fn finite(field: &str, name: &str, value: f64) -> Result<(), KinematicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(KinematicsError::NonFinite {
            field: format!("{field}.{name}"),
            value,
        })
    }
}

fn harmonic_ok(field: &str, h: u32) -> Result<(), KinematicsError> {
    if h == 0 {
        Err(KinematicsError::OutOfRange {
            field: format!("{field}.harmonic"),
            value: 0.0,
            expected: "an integer >= 1",
        })
    } else {
        Ok(())
    }
}

impl AngleLaw {
    /// Checks every value: finite numbers, harmonic multipliers `>= 1`, `0 < K <= 1`,
    /// `C >= 0`, matching Fourier coefficient lists, a positive fitted frequency.
    /// `field` is the law's dotted path, used in the error.
    ///
    /// # Errors
    /// [`KinematicsError::NonFinite`], [`KinematicsError::OutOfRange`] or
    /// [`KinematicsError::LengthMismatch`] naming the field under `field`.
    pub fn validate(&self, field: &str) -> Result<(), KinematicsError> {
        match self {
            AngleLaw::Constant { value_deg } => finite(field, "value_deg", *value_deg),
            AngleLaw::Fourier {
                a0_deg,
                an_deg,
                bn_deg,
                harmonic,
                fitted_frequency_hz,
            } => {
                finite(field, "a0_deg", *a0_deg)?;
                for (i, v) in an_deg.iter().enumerate() {
                    finite(field, &format!("an_deg[{i}]"), *v)?;
                }
                for (i, v) in bn_deg.iter().enumerate() {
                    finite(field, &format!("bn_deg[{i}]"), *v)?;
                }
                if an_deg.len() != bn_deg.len() {
                    return Err(KinematicsError::LengthMismatch {
                        field: field.to_string(),
                        an: an_deg.len(),
                        bn: bn_deg.len(),
                    });
                }
                harmonic_ok(field, *harmonic)?;
                if let Some(f) = fitted_frequency_hz {
                    finite(field, "fitted_frequency_hz", *f)?;
                    if *f <= 0.0 {
                        return Err(KinematicsError::OutOfRange {
                            field: format!("{field}.fitted_frequency_hz"),
                            value: *f,
                            expected: "a frequency > 0 Hz",
                        });
                    }
                }
                Ok(())
            }
            AngleLaw::Sinusoid {
                amplitude_deg,
                phase_deg,
                offset_deg,
                harmonic,
            }
            | AngleLaw::BermanWangDeviation {
                amplitude_deg,
                harmonic,
                phase_deg,
                offset_deg,
            } => {
                finite(field, "amplitude_deg", *amplitude_deg)?;
                finite(field, "phase_deg", *phase_deg)?;
                finite(field, "offset_deg", *offset_deg)?;
                harmonic_ok(field, *harmonic)
            }
            AngleLaw::BermanWangFlapping {
                amplitude_deg,
                shape_k,
                phase_deg,
                offset_deg,
            } => {
                finite(field, "amplitude_deg", *amplitude_deg)?;
                finite(field, "shape_k", *shape_k)?;
                finite(field, "phase_deg", *phase_deg)?;
                finite(field, "offset_deg", *offset_deg)?;
                if !(*shape_k > 0.0 && *shape_k <= 1.0) {
                    return Err(KinematicsError::OutOfRange {
                        field: format!("{field}.shape_k"),
                        value: *shape_k,
                        expected: "0 < K <= 1 (K -> 0 sine, K = 1 triangle)",
                    });
                }
                Ok(())
            }
            AngleLaw::BermanWangPitch {
                amplitude_deg,
                shape_c,
                phase_deg,
                offset_deg,
            } => {
                finite(field, "amplitude_deg", *amplitude_deg)?;
                finite(field, "shape_c", *shape_c)?;
                finite(field, "phase_deg", *phase_deg)?;
                finite(field, "offset_deg", *offset_deg)?;
                if *shape_c < 0.0 {
                    return Err(KinematicsError::OutOfRange {
                        field: format!("{field}.shape_c"),
                        value: *shape_c,
                        expected: "C >= 0 (C = 0 sine, C -> infinity square wave)",
                    });
                }
                Ok(())
            }
        }
    }
}
