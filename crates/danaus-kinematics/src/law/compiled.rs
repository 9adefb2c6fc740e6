//! The compiled evaluation of an [`AngleLaw`]: radians, angular frequencies precomputed,
//! no allocation; the value and its exact first and second time derivatives.

use super::AngleLaw;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Below this shape parameter the Berman-Wang ratios `asin(K s)/asin(K)` and
/// `tanh(C s)/tanh(C)` are evaluated by their Taylor series (error `O(K^6)`, far below
/// round-off here), which also makes `C = 0` the exact sine.
const SHAPE_SERIES_BELOW: f64 = 1e-4;

impl AngleLaw {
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
