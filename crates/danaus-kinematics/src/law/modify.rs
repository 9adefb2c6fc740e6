//! Laws derived from a law: its exact mean, the oscillation scaled or in opposite phase,
//! the law fixed at its mean, the law shifted in time (the modifiers of the abdomen study).

use super::AngleLaw;

impl AngleLaw {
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
}
