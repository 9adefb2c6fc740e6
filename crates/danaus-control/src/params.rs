//! The kinematic parameter vector `p` and the kinematics it modulates.
//!
//! `p` acts on any [`FlightKinematics`] (Fourier or Berman-Wang laws alike) as modifiers
//! of each sampled angle about its law's exact mean, a time scaling for the frequency and
//! time shifts for the abdomen and wing-pitch phases; the attitudes then follow from the wing Euler
//! angles through [`danaus_lie::wing`] (eqs. 3-8) and from the pitch angles (eqs. 1, 9).
//! For an angle `a(t)` with mean `a_m`, a relative amplitude change `k` and an offset `o`,
//! evaluated at the scaled time `tau = s t` (`s = 1 + p_f`):
//!
//! ```text
//! a'(t)      = a(tau) + k (a(tau) - a_m) + o
//! a'_dot(t)  = s (1 + k) a_dot(tau)
//! a'_ddot(t) = s^2 (1 + k) a_ddot(tau)
//! ```
//!
//! so `p = 0` gives back the kinematics exactly (bit for bit), and every derivative is
//! exact. The left-right differences add half their value to the right wing and subtract
//! half from the left.

use danaus_dynamics::{DynamicsError, JointMotion, ThoraxAttitude};
use danaus_kinematics::{Angle, AngleLaw, AngleSample, AttitudeMotion, FlightKinematics};
use danaus_lie::{Axis, Vec3, WingAngles, WingSide, so3, wing};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::error::{ControlError, Result};

/// The number of kinematic parameters.
pub const NP: usize = 14;

/// The parameter vector `p` (entries in the order of [`Parameter::ALL`]).
pub type Params = SVector<f64, NP>;

/// One kinematic parameter. Angles in radians; `*Amplitude*` and `Frequency` are relative
/// changes (`0.1` = 10 % more).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Relative change of the stroke (flapping) amplitude of both wings, `k_phi`.
    StrokeAmplitude,
    /// Offset of the mean stroke angle `phi` of both wings (rad).
    MeanStroke,
    /// Offset of the stroke-plane angle `beta` of eqs. (3), (6) (rad).
    StrokePlane,
    /// Relative change of the wing pitch amplitude, `k_theta`.
    PitchAmplitude,
    /// Offset of the wing pitch angle `theta` (rad).
    PitchOffset,
    /// Offset of the deviation angle `psi` (rad).
    DeviationOffset,
    /// Relative change of the wingbeat frequency, `s = 1 + p_f` (the time scaling).
    Frequency,
    /// Offset of the abdomen pitch `theta_A` (rad, eq. 9).
    AbdomenMean,
    /// Relative change of the abdomen pitch amplitude.
    AbdomenAmplitude,
    /// Phase lead of the abdomen (rad of wingbeat phase; a time shift of its law).
    AbdomenPhase,
    /// Phase lead of the wing pitch `theta` of both wings (rad of wingbeat phase; a time
    /// shift of its law): the timing of the wing rotation relative to the stroke, which
    /// sets the sign and size of the angle of attack at mid-stroke.
    PitchPhase,
    /// Right-minus-left relative stroke amplitude (roll authority).
    StrokeAmplitudeDifference,
    /// Right-minus-left mean stroke angle (rad; yaw authority).
    MeanStrokeDifference,
    /// Right-minus-left pitch offset (rad; roll and yaw authority).
    PitchOffsetDifference,
}

impl Parameter {
    /// Every parameter, in the order of the entries of [`Params`].
    pub const ALL: [Parameter; NP] = [
        Parameter::StrokeAmplitude,
        Parameter::MeanStroke,
        Parameter::StrokePlane,
        Parameter::PitchAmplitude,
        Parameter::PitchOffset,
        Parameter::DeviationOffset,
        Parameter::Frequency,
        Parameter::AbdomenMean,
        Parameter::AbdomenAmplitude,
        Parameter::AbdomenPhase,
        Parameter::PitchPhase,
        Parameter::StrokeAmplitudeDifference,
        Parameter::MeanStrokeDifference,
        Parameter::PitchOffsetDifference,
    ];

    /// The parameters that keep left and right wings alike.
    pub const SYMMETRIC: [Parameter; 11] = [
        Parameter::StrokeAmplitude,
        Parameter::MeanStroke,
        Parameter::StrokePlane,
        Parameter::PitchAmplitude,
        Parameter::PitchOffset,
        Parameter::DeviationOffset,
        Parameter::Frequency,
        Parameter::AbdomenMean,
        Parameter::AbdomenAmplitude,
        Parameter::AbdomenPhase,
        Parameter::PitchPhase,
    ];

    /// The index of the parameter in [`Params`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in reports and files, e.g. `stroke_amplitude`.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::StrokeAmplitude => "stroke_amplitude",
            Parameter::MeanStroke => "mean_stroke",
            Parameter::StrokePlane => "stroke_plane",
            Parameter::PitchAmplitude => "pitch_amplitude",
            Parameter::PitchOffset => "pitch_offset",
            Parameter::DeviationOffset => "deviation_offset",
            Parameter::Frequency => "frequency",
            Parameter::AbdomenMean => "abdomen_mean",
            Parameter::AbdomenAmplitude => "abdomen_amplitude",
            Parameter::AbdomenPhase => "abdomen_phase",
            Parameter::PitchPhase => "pitch_phase",
            Parameter::StrokeAmplitudeDifference => "stroke_amplitude_difference",
            Parameter::MeanStrokeDifference => "mean_stroke_difference",
            Parameter::PitchOffsetDifference => "pitch_offset_difference",
        }
    }

    /// The default bounds `[lo, hi]`: +-30 % for relative amplitudes and the frequency
    /// (+-20 %), +-20 deg for angle offsets, +-10 deg for differences, +-180 deg for the
    /// abdomen and wing-pitch phases. Physiological plausibility, not a measured envelope.
    pub fn default_bounds(self) -> [f64; 2] {
        let deg = std::f64::consts::PI / 180.0;
        match self {
            Parameter::StrokeAmplitude | Parameter::PitchAmplitude => [-0.3, 0.3],
            Parameter::AbdomenAmplitude => [-0.5, 0.5],
            Parameter::Frequency => [-0.2, 0.2],
            Parameter::MeanStroke
            | Parameter::StrokePlane
            | Parameter::PitchOffset
            | Parameter::AbdomenMean => [-20.0 * deg, 20.0 * deg],
            Parameter::DeviationOffset => [-10.0 * deg, 10.0 * deg],
            Parameter::AbdomenPhase | Parameter::PitchPhase => [-180.0 * deg, 180.0 * deg],
            Parameter::StrokeAmplitudeDifference => [-0.2, 0.2],
            Parameter::MeanStrokeDifference | Parameter::PitchOffsetDifference => {
                [-10.0 * deg, 10.0 * deg]
            }
        }
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Parameter {
    type Err = ControlError;
    fn from_str(s: &str) -> Result<Self> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| ControlError::invalid("parameter", format!("unknown name `{s}`")))
    }
}

/// Lower and upper bounds of every parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower bounds.
    pub lower: Params,
    /// Upper bounds.
    pub upper: Params,
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            lower: Params::from_fn(|i, _| Parameter::ALL[i].default_bounds()[0]),
            upper: Params::from_fn(|i, _| Parameter::ALL[i].default_bounds()[1]),
        }
    }
}

impl Bounds {
    /// Checks `lower <= 0 <= upper` (the unmodified kinematics must be admissible), finite,
    /// and `Frequency` and the amplitudes above `-1`.
    ///
    /// # Errors
    /// Names the first bad bound.
    pub fn validate(&self) -> Result<()> {
        for (i, p) in Parameter::ALL.iter().enumerate() {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if !(lo.is_finite() && hi.is_finite() && lo <= 0.0 && 0.0 <= hi) {
                return Err(ControlError::invalid(
                    format!("bounds.{p}"),
                    format!("[{lo}, {hi}] must be finite and contain 0"),
                ));
            }
            let relative = matches!(
                p,
                Parameter::Frequency
                    | Parameter::StrokeAmplitude
                    | Parameter::PitchAmplitude
                    | Parameter::AbdomenAmplitude
            );
            if relative && lo <= -1.0 {
                return Err(ControlError::invalid(
                    format!("bounds.{p}"),
                    format!("lower bound {lo} must be above -1 for a relative change"),
                ));
            }
        }
        Ok(())
    }

    /// `p` clamped into the bounds, and whether any entry was clamped.
    pub fn clamp(&self, p: &Params) -> (Params, bool) {
        let mut out = *p;
        let mut hit = false;
        for i in 0..NP {
            let c = p[i].clamp(self.lower[i], self.upper[i]);
            hit |= c != p[i];
            out[i] = c;
        }
        (out, hit)
    }
}

/// A [`FlightKinematics`] modulated by a parameter vector `p` (see the module
/// documentation): implements the dynamics' [`JointMotion`] and [`ThoraxAttitude`], and
/// evaluates without allocating. Cheap to build (a reference and a few numbers), so one
/// is made for every `p` the controller tries.
#[derive(Debug, Clone, Copy)]
pub struct Modulated<'a> {
    base: &'a FlightKinematics,
    p: Params,
    /// Exact means of `phi_R, theta_R, psi_R, phi_L, theta_L, psi_L, theta_A`.
    means: [f64; 7],
    /// `T / (2 pi)`: a phase lead (rad) as a time shift of the base laws (s).
    phase_to_time: f64,
}

/// One angle modifier: `a + k (a - mean) + o`, rates scaled by `s (1 + k)`.
#[inline]
fn modify(a: AngleSample, mean: f64, k: f64, o: f64, s: f64) -> AngleSample {
    let r = s * (1.0 + k);
    AngleSample {
        value: a.value + (k * (a.value - mean) + o),
        rate: a.rate * r,
        acceleration: a.acceleration * (r * s),
    }
}

impl<'a> Modulated<'a> {
    /// `base` modulated by `p`.
    pub fn new(base: &'a FlightKinematics, p: Params) -> Self {
        let means = [
            Angle::RightPhi,
            Angle::RightTheta,
            Angle::RightPsi,
            Angle::LeftPhi,
            Angle::LeftTheta,
            Angle::LeftPsi,
            Angle::AbdomenPitch,
        ]
        .map(|a| base.mean(a));
        let phase_to_time = base.period() / (2.0 * std::f64::consts::PI);
        Self {
            base,
            p,
            means,
            phase_to_time,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.p
    }

    /// The unmodified kinematics.
    pub fn base(&self) -> &'a FlightKinematics {
        self.base
    }

    /// The time scaling `s = 1 + p_f`.
    #[inline]
    pub fn time_scale(&self) -> f64 {
        1.0 + self.p[Parameter::Frequency.index()]
    }

    /// The wingbeat period `T / s` (s).
    pub fn period(&self) -> f64 {
        self.base.period() / self.time_scale()
    }

    /// The wing Euler angles of one wing with their rates and accelerations at `t`.
    #[inline]
    pub fn wing_angles(&self, side: WingSide, t: f64) -> [WingAngles; 3] {
        let p = &self.p;
        let s = self.time_scale();
        let tau = t * s;
        let (sign, angles, range) = wing_angle_set(side);
        let m = &self.means[range];
        let k_phi = p[Parameter::StrokeAmplitude.index()]
            + sign * p[Parameter::StrokeAmplitudeDifference.index()];
        let o_phi =
            p[Parameter::MeanStroke.index()] + sign * p[Parameter::MeanStrokeDifference.index()];
        let k_th = p[Parameter::PitchAmplitude.index()];
        let o_th =
            p[Parameter::PitchOffset.index()] + sign * p[Parameter::PitchOffsetDifference.index()];
        let o_psi = p[Parameter::DeviationOffset.index()];
        let tau_th = tau + p[Parameter::PitchPhase.index()] * self.phase_to_time;
        let phi = modify(self.base.angle(angles[0], tau), m[0], k_phi, o_phi, s);
        let th = modify(self.base.angle(angles[1], tau_th), m[1], k_th, o_th, s);
        let psi = modify(self.base.angle(angles[2], tau), m[2], 0.0, o_psi, s);
        [
            WingAngles::new(phi.value, th.value, psi.value),
            WingAngles::new(phi.rate, th.rate, psi.rate),
            WingAngles::new(phi.acceleration, th.acceleration, psi.acceleration),
        ]
    }

    /// The stroke-plane angle `beta + p_beta` (rad).
    #[inline]
    pub fn stroke_plane_angle(&self) -> f64 {
        self.base.stroke_plane_angle() + self.p[Parameter::StrokePlane.index()]
    }

    /// One wing's `Q_i`, `Omega_i`, `Omega_i_dot` (eqs. 3-8) at `t`.
    #[inline]
    pub fn wing(&self, side: WingSide, t: f64) -> AttitudeMotion {
        let [a, r, acc] = self.wing_angles(side, t);
        AttitudeMotion {
            attitude: wing::attitude(side, self.stroke_plane_angle(), &a),
            angular_velocity: wing::angular_velocity(side, &a, &r),
            angular_acceleration: wing::angular_acceleration(side, &a, &r, &acc),
        }
    }

    /// The abdomen pitch `theta_A` with rate and acceleration at `t` (eq. 9).
    #[inline]
    pub fn abdomen_pitch(&self, t: f64) -> AngleSample {
        let p = &self.p;
        let s = self.time_scale();
        let tau = t * s + p[Parameter::AbdomenPhase.index()] * self.phase_to_time;
        modify(
            self.base.angle(Angle::AbdomenPitch, tau),
            self.means[6],
            p[Parameter::AbdomenAmplitude.index()],
            p[Parameter::AbdomenMean.index()],
            s,
        )
    }

    /// The thorax pitch motion `R(t) = exp(theta_B(s t) e2^)` of model (63), time scaled.
    #[inline]
    pub fn thorax(&self, t: f64) -> AttitudeMotion {
        let s = self.time_scale();
        let a = self.base.angle(Angle::ThoraxPitch, t * s);
        pitch_motion(AngleSample {
            value: a.value,
            rate: a.rate * s,
            acceleration: a.acceleration * (s * s),
        })
    }
}

#[inline]
pub(crate) fn pitch_motion(a: AngleSample) -> AttitudeMotion {
    AttitudeMotion {
        attitude: so3::exp_axis(Axis::Y, a.value),
        angular_velocity: Vec3::new(0.0, a.rate, 0.0),
        angular_acceleration: Vec3::new(0.0, a.acceleration, 0.0),
    }
}

impl JointMotion for Modulated<'_> {
    #[inline]
    fn joint_motion(&self, t: f64) -> [AttitudeMotion; 3] {
        [
            self.wing(WingSide::Right, t),
            self.wing(WingSide::Left, t),
            pitch_motion(self.abdomen_pitch(t)),
        ]
    }
}

impl ThoraxAttitude for Modulated<'_> {
    #[inline]
    fn thorax_attitude(&self, t: f64) -> std::result::Result<AttitudeMotion, DynamicsError> {
        Ok(self.thorax(t))
    }
}

/// `law + o` (rad): the law's mean moved by `o`.
fn offset(law: &AngleLaw, o: f64) -> AngleLaw {
    let mut l = law.clone();
    let d = o.to_degrees();
    match &mut l {
        AngleLaw::Constant { value_deg } => *value_deg += d,
        AngleLaw::Fourier { a0_deg, .. } => *a0_deg += d,
        AngleLaw::Sinusoid { offset_deg, .. }
        | AngleLaw::BermanWangFlapping { offset_deg, .. }
        | AngleLaw::BermanWangPitch { offset_deg, .. }
        | AngleLaw::BermanWangDeviation { offset_deg, .. } => *offset_deg += d,
    }
    l
}

/// The kinematics `p` produces, written back into the laws (for a `KinematicsSpec` /
/// TOML file): amplitudes by [`AngleLaw::scaled`], offsets on the law's mean, the abdomen
/// and wing-pitch phases by [`AngleLaw::phase_shifted`], the frequency and the stroke-plane angle in the
/// spec; asymmetric parameters give the spec its own `left_wing`. Exact: it evaluates as
/// [`Modulated`] does, up to rounding.
///
/// # Errors
/// A parameter that makes the spec invalid (e.g. a frequency change of `-1` or below).
pub fn apply(base: &FlightKinematics, p: &Params) -> Result<FlightKinematics> {
    let mut spec = base.spec().clone();
    let asym = [
        Parameter::StrokeAmplitudeDifference,
        Parameter::MeanStrokeDifference,
        Parameter::PitchOffsetDifference,
    ]
    .iter()
    .any(|a| p[a.index()] != 0.0);
    if asym && spec.left_wing.is_none() {
        spec.left_wing = Some(spec.right_wing.clone());
    }
    let wing = |w: &mut danaus_kinematics::WingKinematics, sign: f64| {
        let k_phi = p[Parameter::StrokeAmplitude.index()]
            + sign * p[Parameter::StrokeAmplitudeDifference.index()];
        let o_phi =
            p[Parameter::MeanStroke.index()] + sign * p[Parameter::MeanStrokeDifference.index()];
        let o_th =
            p[Parameter::PitchOffset.index()] + sign * p[Parameter::PitchOffsetDifference.index()];
        w.phi = offset(&w.phi.scaled(1.0 + k_phi), o_phi);
        w.theta = offset(
            &w.theta
                .scaled(1.0 + p[Parameter::PitchAmplitude.index()])
                .phase_shifted(p[Parameter::PitchPhase.index()]),
            o_th,
        );
        w.psi = offset(&w.psi, p[Parameter::DeviationOffset.index()]);
    };
    wing(&mut spec.right_wing, 0.5);
    if let Some(left) = spec.left_wing.as_mut() {
        wing(left, -0.5);
    }
    spec.abdomen_pitch = offset(
        &spec
            .abdomen_pitch
            .scaled(1.0 + p[Parameter::AbdomenAmplitude.index()])
            .phase_shifted(p[Parameter::AbdomenPhase.index()]),
        p[Parameter::AbdomenMean.index()],
    );
    spec.stroke_plane_angle_deg += p[Parameter::StrokePlane.index()].to_degrees();
    spec.frequency_hz *= 1.0 + p[Parameter::Frequency.index()];
    FlightKinematics::new(spec).map_err(|source| ControlError::Kinematics {
        context: "applying the parameters to the kinematics".into(),
        source,
    })
}

/// One wing's parameter set: the sign of the differential parameters (`+1/2` right,
/// `-1/2` left), its three angles and the range of their means in `[phi, theta, psi]`
/// right then left.
pub(crate) fn wing_angle_set(side: WingSide) -> (f64, [Angle; 3], std::ops::Range<usize>) {
    match side {
        WingSide::Right => (
            0.5,
            [Angle::RightPhi, Angle::RightTheta, Angle::RightPsi],
            0..3,
        ),
        WingSide::Left => (
            -0.5,
            [Angle::LeftPhi, Angle::LeftTheta, Angle::LeftPsi],
            3..6,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_parameters_are_bitwise_the_base() {
        let k = FlightKinematics::monarch_paper();
        let m = Modulated::new(&k, Params::zeros());
        for i in 0..50 {
            let t = 0.0123 * i as f64 - 0.1;
            assert_eq!(m.joint_motion(t), k.joint_motion(t), "t = {t}");
            assert_eq!(m.thorax(t), k.thorax(t), "t = {t}");
        }
    }

    #[test]
    fn applied_laws_evaluate_as_the_modulation() {
        for k in [
            FlightKinematics::monarch_paper(),
            FlightKinematics::monarch_paper()
                .with_abdomen(danaus_kinematics::AbdomenMode::Opposite),
        ] {
            let p = Params::from_fn(|i, _| {
                0.1 * Parameter::ALL[i].default_bounds()[1] * if i % 2 == 0 { 1.0 } else { -1.0 }
            });
            let m = Modulated::new(&k, p);
            let a = apply(&k, &p).unwrap();
            for i in 0..20 {
                let t = 0.0071 * i as f64;
                let (x, y) = (m.joint_motion(t), a.joint_motion(t));
                for l in 0..3 {
                    // Rounding of degree/radian conversions and of the rotated Fourier
                    // coefficients: 1e-12 rad relative to rates of ~1e3 rad/s^2 scale.
                    assert!((x[l].attitude - y[l].attitude).norm() < 1e-12);
                    assert!((x[l].angular_velocity - y[l].angular_velocity).norm() < 1e-10);
                    assert!((x[l].angular_acceleration - y[l].angular_acceleration).norm() < 1e-7);
                }
                assert!((m.thorax(t).attitude - a.thorax(t).attitude).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn bounds_validate() {
        assert!(Bounds::default().validate().is_ok());
        let mut b = Bounds::default();
        b.lower[Parameter::Frequency.index()] = -1.5;
        assert!(b.validate().is_err());
        let mut b = Bounds::default();
        b.upper[0] = -0.1;
        assert!(b.validate().is_err());
    }

    #[test]
    fn names_round_trip() {
        for p in Parameter::ALL {
            assert_eq!(p.name().parse::<Parameter>().unwrap(), p);
            assert_eq!(Parameter::ALL[p.index()], p);
        }
        assert!("nope".parse::<Parameter>().is_err());
    }
}
