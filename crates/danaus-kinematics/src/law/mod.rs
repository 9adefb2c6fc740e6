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

use serde::{Deserialize, Serialize};

use crate::KinematicsError;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Below this shape parameter the Berman-Wang ratios `asin(K s)/asin(K)` and
/// `tanh(C s)/tanh(C)` are evaluated by their Taylor series (error `O(K^6)`, far below
/// round-off here), which also makes `C = 0` the exact sine.
const SHAPE_SERIES_BELOW: f64 = 1e-4;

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

    /// The exact mean over one wingbeat, in degrees: `A0` for the Fourier series, the
    /// offset for the sinusoid and the Berman-Wang laws (their oscillating parts are odd
    /// under a half-period shift, `g(x + pi) = -g(x)`, so they average to zero).
    pub fn mean_deg(&self) -> f64 {
        match self {
            AngleLaw::Constant { value_deg } => *value_deg,
            AngleLaw::Fourier { a0_deg, .. } => *a0_deg,
            AngleLaw::Sinusoid { offset_deg, .. }
            | AngleLaw::BermanWangFlapping { offset_deg, .. }
            | AngleLaw::BermanWangPitch { offset_deg, .. }
            | AngleLaw::BermanWangDeviation { offset_deg, .. } => *offset_deg,
        }
    }

    /// The law `mean + factor (a(t) - mean)`: the oscillation about the mean scaled by
    /// `factor` (negative flips it). A constant is unchanged.
    pub fn scaled(&self, factor: f64) -> AngleLaw {
        let mut law = self.clone();
        match &mut law {
            AngleLaw::Constant { .. } => {}
            AngleLaw::Fourier { an_deg, bn_deg, .. } => {
                an_deg.iter_mut().for_each(|a| *a *= factor);
                bn_deg.iter_mut().for_each(|b| *b *= factor);
            }
            AngleLaw::Sinusoid { amplitude_deg, .. }
            | AngleLaw::BermanWangFlapping { amplitude_deg, .. }
            | AngleLaw::BermanWangPitch { amplitude_deg, .. }
            | AngleLaw::BermanWangDeviation { amplitude_deg, .. } => *amplitude_deg *= factor,
        }
        law
    }

    /// The law in opposite phase about its mean, `2 mean - a(t)` (the authors' definition,
    /// the abdomen study of paper section VI.D). Same as `scaled(-1.0)`.
    pub fn opposite(&self) -> AngleLaw {
        self.scaled(-1.0)
    }

    /// The constant law at this law's exact mean.
    pub fn fixed_at_mean(&self) -> AngleLaw {
        AngleLaw::Constant {
            value_deg: self.mean_deg(),
        }
    }

    /// The law shifted in time by `delta` radians of wingbeat phase:
    /// `a'(t) = a(t + delta / (2 pi f))`, so a positive `delta` makes the angle lead.
    /// Every harmonic moves with the fundamental, so the shape is kept.
    pub fn phase_shifted(&self, delta: f64) -> AngleLaw {
        let mut law = self.clone();
        match &mut law {
            AngleLaw::Constant { .. } => {}
            AngleLaw::Fourier {
                an_deg,
                bn_deg,
                harmonic,
                ..
            } => {
                for (q, (a, b)) in an_deg.iter_mut().zip(bn_deg.iter_mut()).enumerate() {
                    let (s, c) = ((q as f64 + 1.0) * f64::from(*harmonic) * delta).sin_cos();
                    let (a0, b0) = (*a, *b);
                    *a = a0 * c + b0 * s;
                    *b = b0 * c - a0 * s;
                }
            }
            AngleLaw::Sinusoid {
                phase_deg,
                harmonic,
                ..
            }
            | AngleLaw::BermanWangDeviation {
                phase_deg,
                harmonic,
                ..
            } => *phase_deg += f64::from(*harmonic) * delta.to_degrees(),
            AngleLaw::BermanWangFlapping { phase_deg, .. }
            | AngleLaw::BermanWangPitch { phase_deg, .. } => *phase_deg += delta.to_degrees(),
        }
        law
    }

    /// Compiles the law for evaluation at the common wingbeat frequency `frequency_hz`:
    /// degrees become radians and every coefficient is stored once, so that
    /// [`CompiledLaw::evaluate`] never allocates. The law should be validated first.
    pub fn compile(&self, frequency_hz: f64) -> CompiledLaw {
        let omega = TWO_PI * frequency_hz;
        let kind = match self {
            AngleLaw::Constant { value_deg } => LawKind::Constant(value_deg.to_radians()),
            AngleLaw::Fourier {
                a0_deg,
                an_deg,
                bn_deg,
                harmonic,
                ..
            } => LawKind::Fourier {
                a0: a0_deg.to_radians(),
                omega: omega * f64::from(*harmonic),
                coefficients: an_deg
                    .iter()
                    .zip(bn_deg)
                    .map(|(a, b)| [a.to_radians(), b.to_radians()])
                    .collect(),
            },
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
            } => LawKind::Sinusoid {
                offset: offset_deg.to_radians(),
                amplitude: amplitude_deg.to_radians(),
                omega: omega * f64::from(*harmonic),
                phase: phase_deg.to_radians(),
            },
            AngleLaw::BermanWangFlapping {
                amplitude_deg,
                shape_k,
                phase_deg,
                offset_deg,
            } => {
                let k = *shape_k;
                let series = k < SHAPE_SERIES_BELOW;
                let k2 = k * k;
                // ratio = K / asin(K) -> 1 as K -> 0.
                let ratio = if series {
                    1.0 / (1.0 + k2 / 6.0 + 3.0 * k2 * k2 / 40.0)
                } else {
                    k / k.asin()
                };
                LawKind::BermanWangFlapping {
                    offset: offset_deg.to_radians(),
                    amplitude: amplitude_deg.to_radians(),
                    omega,
                    phase: phase_deg.to_radians(),
                    k,
                    ratio,
                    series,
                }
            }
            AngleLaw::BermanWangPitch {
                amplitude_deg,
                shape_c,
                phase_deg,
                offset_deg,
            } => {
                let c = *shape_c;
                let series = c < SHAPE_SERIES_BELOW;
                let c2 = c * c;
                // ratio = C / tanh(C) -> 1 as C -> 0.
                let ratio = if series {
                    1.0 / (1.0 - c2 / 3.0 + 2.0 * c2 * c2 / 15.0)
                } else {
                    c / c.tanh()
                };
                LawKind::BermanWangPitch {
                    offset: offset_deg.to_radians(),
                    amplitude: amplitude_deg.to_radians(),
                    omega,
                    phase: phase_deg.to_radians(),
                    c,
                    ratio,
                    series,
                }
            }
        };
        CompiledLaw { kind }
    }
}

/// An angle and its first two time derivatives at one instant (rad, rad/s, rad/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AngleSample {
    /// The angle (rad).
    pub value: f64,
    /// Its rate (rad/s).
    pub rate: f64,
    /// Its second derivative (rad/s^2).
    pub acceleration: f64,
}

/// An [`AngleLaw`] compiled for one wingbeat frequency: radians, angular frequencies
/// precomputed, evaluation without allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledLaw {
    kind: LawKind,
}

#[derive(Debug, Clone, PartialEq)]
enum LawKind {
    Constant(f64),
    Fourier {
        a0: f64,
        omega: f64,
        coefficients: Vec<[f64; 2]>,
    },
    Sinusoid {
        offset: f64,
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    BermanWangFlapping {
        offset: f64,
        amplitude: f64,
        omega: f64,
        phase: f64,
        k: f64,
        ratio: f64,
        series: bool,
    },
    BermanWangPitch {
        offset: f64,
        amplitude: f64,
        omega: f64,
        phase: f64,
        c: f64,
        ratio: f64,
        series: bool,
    },
}

impl CompiledLaw {
    /// The angle, its rate and its second derivative at time `t` (s), all in closed form.
    ///
    /// The Fourier series uses the angle-addition recurrence for `cos(q x), sin(q x)`.
    /// Berman-Wang flapping writes `1 - K^2 sin^2 x` as `(1 - K)(1 + K) + K^2 cos^2 x`, so
    /// it keeps full precision near `K = 1`. At `K = 1` exactly the law is the triangle
    /// wave: the rate is `+-2 phi_m omega / pi` and the second derivative 0 (its Dirac
    /// impulses at the stroke reversals are not representable); at an instant where
    /// `cos x` is exactly 0 the one-sided rates disagree and this returns their mean, 0.
    #[inline]
    pub fn evaluate(&self, t: f64) -> AngleSample {
        match &self.kind {
            LawKind::Constant(v) => AngleSample {
                value: *v,
                rate: 0.0,
                acceleration: 0.0,
            },
            LawKind::Fourier {
                a0,
                omega,
                coefficients,
            } => {
                let (s1, c1) = (omega * t).sin_cos();
                let (mut s, mut c) = (s1, c1);
                let (mut value, mut rate, mut acceleration) = (*a0, 0.0, 0.0);
                for (q, [a, b]) in coefficients.iter().enumerate() {
                    let w = (q as f64 + 1.0) * omega;
                    value += a * c + b * s;
                    rate += w * (b * c - a * s);
                    acceleration -= w * w * (a * c + b * s);
                    let next_c = c * c1 - s * s1;
                    s = s * c1 + c * s1;
                    c = next_c;
                }
                AngleSample {
                    value,
                    rate,
                    acceleration,
                }
            }
            LawKind::Sinusoid {
                offset,
                amplitude,
                omega,
                phase,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                AngleSample {
                    value: offset + amplitude * s,
                    rate: amplitude * omega * c,
                    acceleration: -amplitude * omega * omega * s,
                }
            }
            LawKind::BermanWangFlapping {
                offset,
                amplitude,
                omega,
                phase,
                k,
                ratio,
                series,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                let k2 = k * k;
                let shape = if *series {
                    let (s2, k4) = (s * s, k2 * k2);
                    s * (1.0 + k2 * s2 / 6.0 + 3.0 * k4 * s2 * s2 / 40.0)
                        / (1.0 + k2 / 6.0 + 3.0 * k4 / 40.0)
                } else {
                    (k * s).asin() / k.asin()
                };
                // d = 1 - K^2 sin^2 x without cancellation near K = 1.
                let d = (1.0 - k) * (1.0 + k) + k2 * c * c;
                let (d1, d2) = if d > 0.0 {
                    let sd = d.sqrt();
                    (ratio * c / sd, ratio * s * (k2 - 1.0) / (d * sd))
                } else {
                    (0.0, 0.0)
                };
                AngleSample {
                    value: offset + amplitude * shape,
                    rate: amplitude * omega * d1,
                    acceleration: amplitude * omega * omega * d2,
                }
            }
            LawKind::BermanWangPitch {
                offset,
                amplitude,
                omega,
                phase,
                c: shape_c,
                ratio,
                series,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                let y = shape_c * s;
                let th = y.tanh();
                let shape = if *series {
                    let (c2, s2) = (shape_c * shape_c, s * s);
                    let c4 = c2 * c2;
                    s * (1.0 - c2 * s2 / 3.0 + 2.0 * c4 * s2 * s2 / 15.0)
                        / (1.0 - c2 / 3.0 + 2.0 * c4 / 15.0)
                } else {
                    th / shape_c.tanh()
                };
                let ch = y.cosh();
                let sech2 = 1.0 / (ch * ch);
                AngleSample {
                    value: offset + amplitude * shape,
                    rate: amplitude * omega * ratio * c * sech2,
                    acceleration: amplitude
                        * omega
                        * omega
                        * ratio
                        * sech2
                        * (-s - 2.0 * shape_c * c * c * th),
                }
            }
        }
    }
}
