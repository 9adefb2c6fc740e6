//! The summaries of a simulated trajectory against the recording: RMS errors and the
//! forward and climb speed ratios, over sample sets and per wingbeat.

use danaus_lie::Vec3;
use nalgebra::SVector;
use serde::Serialize;

use super::Recording;

/// How well a simulation matches the recording over a set of samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Agreement {
    /// The number of samples.
    pub samples: usize,
    /// `sqrt(sum r^2 / (6 n))` of the weighted residual (1 for a fit at the noise level).
    pub weighted_rms: f64,
    /// RMS of the position error `|x_rec - x_sim|` (m).
    pub position_rms: f64,
    /// RMS of the velocity error `|v_rec - v_sim|` (m/s).
    pub velocity_rms: f64,
    /// Mean simulated forward velocity over the mean recorded one (`e1` of `F_I`).
    pub forward_speed_ratio: f64,
    /// Mean simulated climb velocity over the mean recorded one (`-e3` of `F_I`, NED).
    pub climb_speed_ratio: f64,
    /// RMS of the error of the measured force `|F_rec - F_sim|`,
    /// `F = m x_ddot - m g e3` (N), when the recording has the acceleration.
    pub force_rms: Option<f64>,
    /// RMS of the attitude error `|log(R_rec^T R_sim)|` (rad), for the free thorax (62).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_rms: Option<f64>,
}

impl Agreement {
    /// The agreement of `simulated` (states at every recorded sample) with `recording`
    /// over the samples `indices`, weighted by `sigmas`; with `force` (the simulated
    /// accelerations at every sample and the total mass) and a recorded acceleration, the
    /// force error too. `None` without samples.
    pub fn over(
        recording: &Recording,
        simulated: &[SVector<f64, 6>],
        indices: &[usize],
        sigmas: &[f64; 6],
        force: Option<(&[Vec3], f64)>,
    ) -> Option<Self> {
        if indices.is_empty() {
            return None;
        }
        let (mut w, mut p, mut v) = (0.0, 0.0, 0.0);
        let (mut sim_fwd, mut rec_fwd, mut sim_climb, mut rec_climb) = (0.0, 0.0, 0.0, 0.0);
        for &i in indices {
            let s = &simulated[i];
            for a in 0..3 {
                let dp = recording.position[i][a] - s[a];
                let dv = recording.velocity[i][a] - s[3 + a];
                w += (dp / sigmas[a]).powi(2) + (dv / sigmas[3 + a]).powi(2);
                p += dp * dp;
                v += dv * dv;
            }
            sim_fwd += s[3];
            rec_fwd += recording.velocity[i][0];
            sim_climb -= s[5];
            rec_climb -= recording.velocity[i][2];
        }
        let n = indices.len() as f64;
        let force_rms = match (force, &recording.acceleration) {
            (Some((sim, mass)), Some(rec)) => Some(
                (indices
                    .iter()
                    .map(|&i| (mass * (rec[i] - sim[i])).norm_squared())
                    .sum::<f64>()
                    / n)
                    .sqrt(),
            ),
            _ => None,
        };
        Some(Self {
            samples: indices.len(),
            weighted_rms: (w / (6.0 * n)).sqrt(),
            position_rms: (p / n).sqrt(),
            velocity_rms: (v / n).sqrt(),
            forward_speed_ratio: sim_fwd / rec_fwd,
            climb_speed_ratio: sim_climb / rec_climb,
            force_rms,
            attitude_rms: None,
        })
    }
}

/// The agreement before and after the fit over one sample set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeforeAfter {
    /// At the initial parameters.
    pub before: Agreement,
    /// At the identified parameters.
    pub after: Agreement,
}

/// The agreement over one wingbeat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WingbeatError {
    /// The wingbeat, from 1.
    pub wingbeat: usize,
    /// Whether it is in the training window.
    pub training: bool,
    /// Its start time (s).
    pub t_start: f64,
    /// Its end time (s).
    pub t_end: f64,
    /// Before and after the fit.
    #[serde(flatten)]
    pub fit: BeforeAfter,
}
