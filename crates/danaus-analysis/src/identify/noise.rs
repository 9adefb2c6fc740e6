//! Measurement-noise estimates from the recording itself: the scale of the residual
//! weights.
//!
//! A recorded series `y_k = s(t_k) + e_k` sampled at `h`, with `s` smooth and `e` white
//! with standard deviation `sigma`, has `n`-th differences
//! `D^n y_k = D^n s_k + D^n e_k`. `D^n e_k` has variance `C(2n, n) sigma^2` (the sum of
//! the squared binomial weights); `D^n s_k` is `h^n s^(n)`, which for a wingbeat harmonic
//! of angular frequency `w` is the harmonic times `(2 sin(w h / 2))^n`. With `n = 6` and
//! the Monarch's second harmonic at 200 Hz sampling (`w h = 0.63`) that factor is 0.056,
//! divided by `sqrt(C(12, 6)) = 30.4`: the signal leaks into the estimate at 0.2 % of its
//! amplitude. The estimate is robust: `sigma = MAD(D^6 y) / (0.6745 sqrt(924))`, the
//! median absolute deviation of a normal variable being `0.6745` of its standard
//! deviation, so that a few outliers (a marker swap) do not inflate it.

use danaus_lie::Vec3;
use serde::Serialize;

/// The difference order of [`difference_sigma`].
pub const DIFFERENCE_ORDER: usize = 6;
/// `C(2n, n)` for `n` = [`DIFFERENCE_ORDER`]: the variance gain of the `n`-th difference
/// of white noise.
const DIFFERENCE_GAIN: f64 = 924.0;
/// The median absolute deviation of a standard normal variable.
const MAD_NORMAL: f64 = 0.674_489_750_196_081_7;

/// The standard deviation of the white noise on `series` estimated from its
/// [`DIFFERENCE_ORDER`]-th differences (module documentation); `None` with fewer than
/// `DIFFERENCE_ORDER + 2` samples.
///
/// ```
/// use danaus_analysis::identify::difference_sigma;
/// // A smooth ramp with a +-1e-3 alternating error: D^6 of (-1)^k is 64 (-1)^k.
/// let y: Vec<f64> = (0..50).map(|k| 0.01 * k as f64 + 1e-3 * (-1f64).powi(k)).collect();
/// let sigma = difference_sigma(&y).unwrap();
/// assert!((sigma - 64e-3 / (0.6744897501960817 * 924f64.sqrt())).abs() < 1e-12);
/// ```
pub fn difference_sigma(series: &[f64]) -> Option<f64> {
    let n = DIFFERENCE_ORDER;
    if series.len() < n + 2 {
        return None;
    }
    let mut d = series.to_vec();
    for _ in 0..n {
        d = d.windows(2).map(|w| w[1] - w[0]).collect();
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let m = v.len() / 2;
        if v.len() % 2 == 1 {
            v[m]
        } else {
            0.5 * (v[m - 1] + v[m])
        }
    };
    let centre = median(&mut d.clone());
    let mut dev: Vec<f64> = d.iter().map(|x| (x - centre).abs()).collect();
    Some(median(&mut dev) / (MAD_NORMAL * DIFFERENCE_GAIN.sqrt()))
}

/// The measurement-noise standard deviations that weight the residual, per axis of
/// `F_I`: the residual of each position component is divided by `position[axis]`, of each
/// velocity component by `velocity[axis]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseModel {
    /// Position noise (m).
    pub position: [f64; 3],
    /// Velocity noise (m/s).
    pub velocity: [f64; 3],
    /// Acceleration noise (m/s^2), for the force rows (`None` without them); the force's
    /// is the total mass times it.
    pub acceleration: Option<[f64; 3]>,
    /// Where the numbers come from (e.g. `sixth differences` or `given`).
    pub source: &'static str,
}

impl NoiseModel {
    /// Each from [`difference_sigma`] of each recorded component (white noise on the
    /// position, the velocity and the acceleration, as in a synthetic trial). For a
    /// velocity or an acceleration obtained by smoothing the positions, the noise it
    /// carries is the position noise through the smoothing filter instead (see
    /// `danaus identify`).
    ///
    /// `None` when a series is too short.
    pub fn from_differences(
        position: &[Vec3],
        velocity: &[Vec3],
        acceleration: Option<&[Vec3]>,
    ) -> Option<Self> {
        let sigma =
            |s: &[Vec3], a: usize| difference_sigma(&s.iter().map(|v| v[a]).collect::<Vec<_>>());
        let acceleration = match acceleration {
            Some(s) => Some([sigma(s, 0)?, sigma(s, 1)?, sigma(s, 2)?]),
            None => None,
        };
        Some(Self {
            position: [
                sigma(position, 0)?,
                sigma(position, 1)?,
                sigma(position, 2)?,
            ],
            velocity: [
                sigma(velocity, 0)?,
                sigma(velocity, 1)?,
                sigma(velocity, 2)?,
            ],
            acceleration,
            source: "sixth differences of the recorded position, velocity and acceleration",
        })
    }

    /// The smallest weight a component may carry: every sigma is raised to this fraction
    /// of the largest sigma of its kind, so that an axis without noise (a perfect
    /// synthetic axis) does not get an infinite weight.
    pub const FLOOR: f64 = 1e-3;

    /// The six sigmas `(position, velocity)` with [`Self::FLOOR`] applied.
    pub fn sigmas(&self) -> [f64; 6] {
        let (p, v) = (floor(self.position), floor(self.velocity));
        [p[0], p[1], p[2], v[0], v[1], v[2]]
    }

    /// The sigmas of the measured force `m x_ddot - m g e3` (N) for the total mass `mass`:
    /// `mass` times the acceleration sigmas, with [`Self::FLOOR`] applied.
    pub fn force_sigmas(&self, mass: f64) -> Option<[f64; 3]> {
        self.acceleration.map(|a| floor(a).map(|s| mass * s))
    }

    /// `true` when every sigma (after the floor) is positive and finite.
    pub fn is_usable(&self) -> bool {
        let ok = |s: &f64| s.is_finite() && *s > 0.0;
        self.sigmas().iter().all(ok) && self.acceleration.is_none_or(|a| floor(a).iter().all(ok))
    }
}

/// Each sigma raised to [`NoiseModel::FLOOR`] of the largest.
fn floor(s: [f64; 3]) -> [f64; 3] {
    let top = s.iter().cloned().fold(0.0, f64::max);
    s.map(|x| x.max(NoiseModel::FLOOR * top))
}

#[cfg(test)]
mod tests {
    use super::difference_sigma;

    /// White noise of known sigma on a wingbeat signal: a first and a second harmonic of
    /// 10 sigma each at the Monarch's 200 Hz sampling (`w h = 0.31, 0.63`). A harmonic of
    /// amplitude `A` leaks `A (2 sin(w h / 2))^6 / sqrt(924)` into the sixth differences,
    /// here 0.02 sigma, added in quadrature to the noise (a 0.02 % bias). The MAD of 4000
    /// independent samples has a relative standard error near `1.17 / sqrt(4000) = 1.9 %`;
    /// the sixth differences are correlated, so the tolerance is five times that, 10 %.
    #[test]
    fn recovers_the_sigma_of_white_noise_on_a_wingbeat_signal() {
        let sigma = 1e-4;
        let mut state = 7u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let y: Vec<f64> = (0..4000)
            .map(|k| {
                let (u, v) = (uniform(), uniform());
                let e = (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos();
                let t = k as f64;
                10.0 * sigma * ((0.31 * t).sin() + (0.63 * t + 0.4).sin()) + sigma * e
            })
            .collect();
        let s = difference_sigma(&y).unwrap();
        assert!((s / sigma - 1.0).abs() < 0.1, "{s:e}");
    }
}
