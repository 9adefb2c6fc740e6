//! The checks of the validation: each metric, its accepted interval and where the
//! interval comes from.

use super::paper;

/// The metrics written to metrics.json.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Metrics {
    /// Trial processed.
    pub trial: String,
    /// `true` when the synthetic stand-in was used.
    pub synthetic: bool,
    /// Stroke-plane angle (deg).
    pub beta_deg: f64,
    /// Stroke-plane yaw offset (deg).
    pub stroke_yaw_offset_deg: f64,
    /// Stroke-plane normal in F_B before the yaw correction.
    pub stroke_plane_normal: [f64; 3],
    /// Fitted wingbeat frequency (Hz).
    pub flapping_hz: f64,
    /// RMS position error (m).
    pub position_rms_m: f64,
    /// RMS velocity error (m/s).
    pub velocity_rms_mps: f64,
    /// Measured mean forward speed (m/s).
    pub measured_forward_speed_mps: f64,
    /// Measured mean climb rate (m/s).
    pub measured_climb_rate_mps: f64,
    /// Uncertainty of the measured forward speed (m/s), [`measured_uncertainty`](super::measured_uncertainty).
    pub measured_forward_speed_uncertainty_mps: f64,
    /// Uncertainty of the measured climb rate (m/s).
    pub measured_climb_rate_uncertainty_mps: f64,
    /// Simulated mean forward speed (m/s).
    pub simulated_forward_speed_mps: f64,
    /// Simulated mean climb rate (m/s).
    pub simulated_climb_rate_mps: f64,
    /// Simulated/measured forward speed.
    pub forward_speed_ratio: f64,
    /// Simulated/measured climb rate.
    pub climb_rate_ratio: f64,
    /// Abdomen study: measured undulation, mean forward speed (m/s) over the last 10 of 50 wingbeats.
    pub abdomen_measured_forward_speed_mps: f64,
    /// Measured undulation, climb rate (m/s).
    pub abdomen_measured_climb_rate_mps: f64,
    /// Abdomen fixed at its mean: forward speed (m/s).
    pub abdomen_fixed_forward_speed_mps: f64,
    /// Abdomen fixed: climb rate (m/s).
    pub abdomen_fixed_climb_rate_mps: f64,
    /// Opposite phase: forward speed (m/s).
    pub abdomen_opposite_forward_speed_mps: f64,
    /// Opposite phase: climb rate (m/s).
    pub abdomen_opposite_climb_rate_mps: f64,
    /// Whether measured > fixed > opposite holds for both speeds (the paper's finding).
    pub abdomen_ordering_as_paper: bool,
    /// RHS evaluations of the trial simulation.
    pub rhs_evaluations: usize,
    /// Wall time of the whole validation (s).
    pub wall_time_s: f64,
}

/// One check: a metric, its accepted interval and why.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Check {
    /// Metric name (key in metrics.json).
    pub metric: String,
    /// Measured value.
    pub value: f64,
    /// Accepted interval `[lo, hi]`.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Where the threshold comes from.
    pub rationale: String,
    /// `lo <= value <= hi`.
    pub pass: bool,
}

pub(super) fn check(metric: &str, value: f64, lo: f64, hi: f64, rationale: &str) -> Check {
    Check {
        metric: metric.to_string(),
        value,
        lo,
        hi,
        rationale: rationale.to_string(),
        pass: value.is_finite() && value >= lo && value <= hi,
    }
}

/// The thresholds, documented in the report. The paper (section V.C, Fig. 12) says its
/// quasi-steady model "generates greater lift and thrust, and consequently causing higher
/// climb rate and forward velocity" while agreeing qualitatively. The ratio bands follow:
/// the lower bound is `1 - 2 u / v`, the simulation at least as fast as the measurement
/// within twice its uncertainty `u` ([`measured_uncertainty`](super::measured_uncertainty)); the upper bound reads
/// "qualitatively consistent" as within a factor two (the same order) for the forward
/// speed, and, since the climb rate is the small difference of lift and weight (a lift
/// excess `e` raises it by `e L / (L - W)`), within a factor three for the climb.
pub(super) fn checks(metrics: &Metrics, synthetic: bool) -> Vec<Check> {
    let (beta_ref, yaw_ref, f_ref, src) = if synthetic {
        (
            25.4292,
            -7.77,
            10.2247,
            "the values the synthetic trial encodes",
        )
    } else {
        (
            paper::BETA_DEG,
            paper::YAW_OFFSET_DEG,
            paper::FLAPPING_HZ,
            "the paper's value for trial 196",
        )
    };
    vec![
        check(
            "beta_deg",
            metrics.beta_deg,
            beta_ref - 0.5,
            beta_ref + 0.5,
            &format!(
                "within 0.5 deg of {beta_ref} deg, {src} (recorded trial: 0.31 deg off, the frame window alone moves it by 1 deg, docs/equations/danaus-mocap.md; the synthetic trial with 0.2 mm noise recovers its 25.43 deg to 0.2 deg)"
            ),
        ),
        check(
            "stroke_yaw_offset_deg",
            metrics.stroke_yaw_offset_deg,
            yaw_ref - 1.0,
            yaw_ref + 1.0,
            &format!(
                "within 1 deg of {yaw_ref} deg, {src} (recorded trial: 0.70 deg off, no window of 3+ wingbeats reaches the paper's value, docs/equations/danaus-mocap.md; a 0.1-0.2 mm marker error moves it by ~0.5 deg)"
            ),
        ),
        check(
            "flapping_hz",
            metrics.flapping_hz,
            f_ref - 0.15,
            f_ref + 0.15,
            &format!(
                "within 0.15 Hz of {f_ref} Hz, {src} (1/(3 T) of the 0.49 s trial is 0.7 Hz; the fit resolves far better)"
            ),
        ),
        check(
            "forward_speed_ratio",
            metrics.forward_speed_ratio,
            1.0 - 2.0 * metrics.measured_forward_speed_uncertainty_mps
                / metrics.measured_forward_speed_mps,
            2.0,
            &format!(
                "simulated/measured mean forward speed: the paper says its model over-predicts the forward velocity (sec. V.C), so at least 1 - 2 u / v with the measurement's uncertainty u = {:.3} m/s (end-to-end vs least-squares mean over a trial that is not a whole number of wingbeats, plus marker noise); 'qualitatively consistent' read as within a factor 2",
                metrics.measured_forward_speed_uncertainty_mps
            ),
        ),
        check(
            "climb_rate_ratio",
            metrics.climb_rate_ratio,
            1.0 - 2.0 * metrics.measured_climb_rate_uncertainty_mps
                / metrics.measured_climb_rate_mps,
            3.0,
            &format!(
                "simulated/measured mean climb rate: the paper says its model over-predicts the climb rate (sec. V.C), so at least 1 - 2 u / v with u = {:.3} m/s as for the forward speed; the climb is the small difference of lift and weight, which amplifies a lift excess e to e L / (L - W), so within a factor 3",
                metrics.measured_climb_rate_uncertainty_mps
            ),
        ),
        check(
            "position_rms_m",
            metrics.position_rms_m,
            0.0,
            0.30,
            "RMS position error over the trial (~0.65 m flown): the over-predicted speeds accumulate into a drift that grows linearly (Danaus: 0.11 m on trial 196, 0.18 m synthetic); 0.30 m bounds it at the paper's level of disagreement",
        ),
        check(
            "velocity_rms_mps",
            metrics.velocity_rms_mps,
            0.0,
            1.0,
            "RMS velocity error: the within-stroke velocity swing is ~+-0.5 m/s measured and ~+-0.4 m/s simulated, plus the mean-speed excess (Danaus: 0.43 m/s on trial 196, 0.79 synthetic); 1 m/s RMS is the paper's qualitative agreement",
        ),
        check(
            "abdomen_ordering",
            if metrics.abdomen_ordering_as_paper {
                1.0
            } else {
                0.0
            },
            1.0,
            1.0,
            "the paper's section V.D finding: measured undulation > fixed abdomen > opposite phase, for both the forward speed and the climb rate (1 = holds); Danaus finds margins of ~0.02 m/s forward and ~0.03 m/s climb between neighbours",
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_fails_outside_and_on_nan() {
        assert!(check("a", 1.0, 0.0, 2.0, "").pass);
        assert!(!check("a", 3.0, 0.0, 2.0, "").pass);
        assert!(!check("a", f64::NAN, 0.0, 2.0, "").pass);
    }
}
