//! The free thorax (62) in `danaus identify`: the recorded attitude the residual compares
//! with and its noise, the fit, and the start of `identified.toml`.

use danaus_analysis::identify::{
    Identification, IdentifyOptions, ModelVariants, Recording, ScaledFree, ThoraxRecording,
    difference_sigma, identify_thorax,
};
use danaus_dynamics::Multibody;
use danaus_kinematics::FlightKinematics;
use danaus_lie::so3;

use super::analysis;
use crate::error::Result;
use crate::mocap::MocapFit;
use crate::scenario::{Duration, Scenario};

/// Where the attitude noise of a trial comes from.
pub const ATTITUDE_NOISE_SOURCE: &str = "sixth differences of log(R_fit^T R_measured), the \
    marker-measured thorax attitude of every frame about the fitted thorax attitude law";

/// The recorded thorax attitude of a fitted trial for the free thorax (62): the attitude
/// and body rate of the fitted kinematics `k` (the trial's thorax law) at every frame,
/// the reference of the attitude residual, and the attitude noise per body axis, the
/// [`difference_sigma`] of the components of `log(R_fit(t_k)^T R_k)`, `R_k` the
/// marker-measured attitude of frame `k` (the law is smooth, so the sixth differences
/// see the measurement's noise only). Each sigma is raised to 1e-3 of the largest, as the
/// position and velocity sigmas are.
///
/// # Errors
/// A trial too short for sixth differences (naming the trial).
pub fn thorax_recording_of(
    fit: &MocapFit,
    k: &FlightKinematics,
    recording: &Recording,
) -> Result<ThoraxRecording> {
    let frames = &fit.processed.frames;
    let motions: Vec<_> = recording.times.iter().map(|&t| k.thorax(t)).collect();
    let errors: Vec<_> = frames
        .iter()
        .zip(&motions)
        .map(|(f, m)| so3::log(&(m.attitude.transpose() * f.r)))
        .collect();
    let mut noise = [0.0; 3];
    for (a, s) in noise.iter_mut().enumerate() {
        let series: Vec<f64> = errors.iter().map(|e| e[a]).collect();
        *s = difference_sigma(&series).ok_or_else(|| {
            analysis(danaus_analysis::identify::IdentifyError::Recording {
                field: "attitude",
                index: frames.len(),
                reason: "too few frames to estimate the attitude noise".into(),
            })
        })?;
    }
    let top = noise.iter().cloned().fold(0.0, f64::max);
    let noise = noise.map(|s| s.max(1e-3 * top));
    Ok(ThoraxRecording {
        attitude: motions.iter().map(|m| m.attitude).collect(),
        angular_velocity: motions.iter().map(|m| m.angular_velocity).collect(),
        noise,
        source: ATTITUDE_NOISE_SOURCE,
    })
}

/// Fits the free thorax (62) of `body` (its variants `variants`) under the fitted
/// kinematics `k` of the trial `fit` to `recording` by multiple shooting
/// ([`identify_thorax`]).
///
/// # Errors
/// The identification's errors.
pub(super) fn fit_thorax(
    body: &Multibody,
    variants: &ModelVariants,
    k: &FlightKinematics,
    fit: &MocapFit,
    recording: &Recording,
    options: &IdentifyOptions,
) -> Result<Identification> {
    let thorax = thorax_recording_of(fit, k, recording)?;
    let flight = ScaledFree {
        body,
        joints: k,
        variants: Some(variants),
    };
    identify_thorax(&flight, k.period(), recording, &thorax, options).map_err(analysis)
}

/// The start of a calibrated (62) scenario: the first training node's time, position,
/// velocity, thorax pitch and body rate, one wingbeat long (model (62) flies open loop and
/// tumbles within a few wingbeats; the fit is per wingbeat). Returns what the scenario
/// cannot carry: the node's roll and yaw (the key `thorax_pitch_deg` holds a pitch only).
pub(super) fn start_at_node(s: &mut Scenario, id: &Identification) -> Option<String> {
    let node = id.thorax.as_ref()?.nodes.first()?;
    let v = &node.values;
    s.initial.time = node.time;
    s.initial.position = [v[0], v[1], v[2]];
    s.initial.velocity = [v[3], v[4], v[5]];
    s.initial.angular_velocity = Some([v[6], v[7], v[8]]);
    s.initial.thorax_pitch = Some(node.thorax_pitch);
    s.duration = Duration::Seconds(id.period);
    let eta = [v[9], v[10], v[11]];
    Some(format!(
        "from the node of wingbeat {} at t = {:.6} s (attitude offset eta = [{:+.5}, {:+.5}, \
         {:+.5}] rad about the fitted attitude; the scenario carries its pitch {:+.4} deg \
         only), one wingbeat",
        node.wingbeat,
        node.time,
        eta[0],
        eta[1],
        eta[2],
        node.thorax_pitch.to_degrees()
    ))
}
