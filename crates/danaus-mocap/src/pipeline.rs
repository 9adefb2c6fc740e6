//! The whole of paper section V.B on one trial: gap filling, alignment, per-frame
//! `(x, R, Q_R, Q_L, Q_A)`, stroke plane, wing angles, thorax and abdomen pitch, thorax
//! velocity, acceleration and the measured force.

use danaus_lie::{WingAngles, WingSide};

use crate::checks::{BodyOffsets, check_marker_reach, check_thorax_spacing};
use crate::gaps::{GapReport, fill_gaps};
use crate::geometry::{
    Alignment, LabVertical, ThoraxFrame, abdomen_attitude, pitch_of, relative_pitch_of,
    thorax_pose, wing_attitude,
};
use crate::savitzky_golay::SavitzkyGolay;
use crate::stroke_plane::{StrokePlane, fit_stroke_plane};
use crate::{MarkerSet, Mat3, MocapError, Result, Trial, Vec3};

/// How the stroke plane is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StrokePlaneChoice {
    /// Least-squares fit through the wing-span directions of all frames (section V.B).
    #[default]
    Fit,
    /// A known plane (e.g. a previous trial's, or the paper's).
    Given(StrokePlane),
}

/// Options of [`process_trial`].
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineOptions {
    /// Which way the lab's `z` points (VICON: up).
    pub vertical: LabVertical,
    /// Longest interior gap (frames) filled by the spline; default 10 (50 ms at 200 Hz,
    /// half a wingbeat: longer gaps of a flapping wing are guesses).
    pub max_gap: usize,
    /// Stroke-plane fit or a given plane.
    pub stroke_plane: StrokePlaneChoice,
    /// The smoothing differentiator for the thorax velocity and acceleration.
    pub smoothing: SavitzkyGolay,
    /// Total mass (kg) for the measured force `m a - m g e3` (Fig. 12); `None` skips it.
    pub total_mass: Option<f64>,
    /// Gravitational acceleration (m/s^2), along `+e3` (down).
    pub gravity: f64,
    /// The thorax frame and with it the whole processing: orthonormal (default) or the
    /// authors' (reproduces the paper's printed stroke plane; command line
    /// `--thorax-frame authors|orthonormal`).
    pub thorax_frame: ThoraxFrame,
    /// Turn every warning (the reader's, the pipeline's, and [`crate::fit_kinematics`]'s fit
    /// quality checks) into a [`MocapError::Strict`] error; default `false`, the warnings are
    /// then listed in [`ProcessedTrial::warnings`] and `KinematicsFit::warnings`.
    pub strict: bool,
    /// Check that the marker roles fit the body they imply ([`MocapError::Anatomy`]: the
    /// abdomen behind the thorax, the right wing on the body's right, the left on its
    /// left); default `true`. `false` only to process a deliberately mirrored trial (a
    /// mirror image puts the right wing on the left).
    pub check_roles: bool,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        Self {
            vertical: LabVertical::ZUp,
            max_gap: 10,
            stroke_plane: StrokePlaneChoice::Fit,
            smoothing: SavitzkyGolay::default(),
            total_mass: None,
            gravity: 9.81,
            thorax_frame: ThoraxFrame::Orthonormal,
            strict: false,
            check_roles: true,
        }
    }
}

/// Everything computed for one frame, in the aligned NED frame `F_I` (angles in radians).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRecord {
    /// VICON frame number.
    pub frame: i64,
    /// Time from the first frame (s).
    pub time: f64,
    /// Thorax centre `x` (m, `F_I`): the midpoint of `T1`, `T2`.
    pub x: Vec3,
    /// Thorax attitude `R` (`F_B -> F_I`).
    pub r: Mat3,
    /// Abdomen attitude relative to the thorax, `Q_A = R^T R_abdomen`.
    pub q_a: Mat3,
    /// Right wing attitude relative to the thorax as measured, before the yaw correction.
    pub q_r_measured: Mat3,
    /// Left wing attitude as measured.
    pub q_l_measured: Mat3,
    /// `exp(-delta e3^) Q_R`: the right wing after the yaw correction (used for the angles).
    pub q_r: Mat3,
    /// `exp(-delta e3^) Q_L`.
    pub q_l: Mat3,
    /// Right-wing angles by the inverse of eq. (3).
    pub right: WingAngles,
    /// Left-wing angles by the inverse of eq. (6).
    pub left: WingAngles,
    /// Their average, the symmetric kinematics the paper fits.
    pub mean: WingAngles,
    /// Thorax pitch `theta_B` about `+e2` (positive nose up).
    pub theta_b: f64,
    /// Abdomen pitch relative to the thorax, `theta_A`, about `+e2`.
    pub theta_a: f64,
    /// Thorax velocity `x_dot` (m/s, Savitzky-Golay).
    pub velocity: Vec3,
    /// Thorax acceleration `x_ddot` (m/s^2, Savitzky-Golay).
    pub acceleration: Vec3,
    /// Measured resultant force `m x_ddot - m g e3` (N), if a mass was given.
    pub force: Option<Vec3>,
}

/// The processed trial.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessedTrial {
    /// The input's source name.
    pub source: String,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// The lab-to-`F_I` alignment.
    pub alignment: Alignment,
    /// The stroke plane: its yaw offset corrects `Q_R`, `Q_L`; its `beta` is the angle of
    /// the yaw-corrected plane (the authors' second fit), the one simulations use.
    pub stroke_plane: StrokePlane,
    /// The stroke-plane angle the wing angles were extracted with (rad): `stroke_plane.beta`
    /// with the orthonormal frame, [`StrokePlane::first_fit_beta`] with the authors'.
    pub angle_beta: f64,
    /// Gaps met (filled and not).
    pub gaps: GapReport,
    /// One record per frame.
    pub frames: Vec<FrameRecord>,
    /// Every warning met, the reader's ([`Trial::warnings`]) first, each naming its line or
    /// frame. Empty in strict mode (a warning is an error there).
    pub warnings: Vec<String>,
    /// [`PipelineOptions::strict`], honoured by [`crate::fit_kinematics`].
    pub strict: bool,
}

impl ProcessedTrial {
    /// Sample times (s).
    pub fn times(&self) -> Vec<f64> {
        self.frames.iter().map(|f| f.time).collect()
    }

    /// A per-frame scalar series.
    pub fn series(&self, get: impl Fn(&FrameRecord) -> f64) -> Vec<f64> {
        self.frames.iter().map(get).collect()
    }
}

/// Removes `2 pi` jumps from an angle history in place.
fn unwrap(angles: &mut [f64]) {
    let two_pi = 2.0 * std::f64::consts::PI;
    for k in 1..angles.len() {
        let d = angles[k] - angles[k - 1];
        angles[k] -= two_pi * (d / two_pi).round();
    }
}

/// Records `warning` or, in strict mode, fails with it.
pub(crate) fn warn(
    warnings: &mut Vec<String>,
    strict: bool,
    source_name: &str,
    warning: String,
) -> Result<()> {
    if strict {
        return Err(MocapError::Strict {
            source_name: source_name.to_string(),
            warning,
        });
    }
    warnings.push(warning);
    Ok(())
}

/// Runs the section V.B pipeline on `trial` with the marker roles of `set`.
///
/// ```
/// use danaus_mocap::{MarkerSet, PipelineOptions, ThoraxFrame, process_trial};
/// use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
///
/// let trial = generate_trial(&SyntheticSpec::monarch()).unwrap();
/// let set = MarkerSet::monarch();
/// let ours = process_trial(&trial, &set, &PipelineOptions::default()).unwrap();
/// assert!((ours.stroke_plane.yaw_offset.to_degrees() - -7.77).abs() < 1e-9);
/// assert!(ours.warnings.is_empty());
/// let options = PipelineOptions { thorax_frame: ThoraxFrame::Authors, ..Default::default() };
/// let authors = process_trial(&trial, &set, &options).unwrap();
/// // The synthetic thorax does not yaw against its flight line: the frames agree.
/// assert!((authors.stroke_plane.beta - ours.stroke_plane.beta).abs() < 1e-12);
/// ```
///
/// # Errors
/// [`MocapError::MissingMarker`] for an absent role, [`MocapError::UnfilledGap`] for a
/// required marker's gap longer than `max_gap`, [`MocapError::ImplausibleScale`] when the
/// thorax markers' spacing does not fit the marker set (a wrong units row),
/// [`MocapError::Anatomy`] for a marker beyond [`MarkerSet::marker_reach`] (one marker in
/// another unit) or roles the body contradicts (abdomen ahead of the thorax: thorax
/// markers swapped; right wing on the left: wings swapped),
/// [`MocapError::DegenerateAxis`] / [`MocapError::DegeneratePlane`] naming the frame,
/// [`MocapError::Fit`] when the stroke plane is undefined, [`MocapError::Angles`],
/// [`MocapError::InvalidArgument`] for bad options or fewer than 3 frames, and in strict
/// mode [`MocapError::Strict`] for the first warning.
pub fn process_trial(
    trial: &Trial,
    set: &MarkerSet,
    options: &PipelineOptions,
) -> Result<ProcessedTrial> {
    let idx = set.resolve(trial)?;
    let mut warnings = Vec::new();
    for w in &trial.warnings {
        warn(&mut warnings, options.strict, &trial.source, w.clone())?;
    }
    check_thorax_spacing(trial, set, idx.thorax_front, idx.thorax_back)?;
    check_marker_reach(trial, set, idx.thorax_front, idx.thorax_back)?;
    let mut filled = trial.clone();
    let gaps = fill_gaps(&mut filled, options.max_gap)?;
    let mut required = vec![idx.thorax_front, idx.thorax_back];
    required.extend(&idx.abdomen);
    required.extend(&idx.right_wing);
    required.extend(&idx.left_wing);
    for &m in &required {
        if let Some(g) = gaps.unfilled().find(|g| g.marker == filled.markers[m]) {
            return Err(MocapError::UnfilledGap {
                marker: g.marker.clone(),
                first_frame: g.first_frame,
                last_frame: g.last_frame,
            });
        }
    }
    for g in &gaps.gaps {
        let what = if g.filled {
            "filled by the cubic spline".to_string()
        } else {
            format!(
                "left unfilled (longer than {} frames, or at an end; the marker is not required)",
                options.max_gap
            )
        };
        warn(
            &mut warnings,
            options.strict,
            &trial.source,
            format!(
                "marker {}: frames {}..={} ({} frames) missing, {what}",
                g.marker,
                g.first_frame,
                g.last_frame,
                g.len()
            ),
        )?;
    }
    let n = filled.n_frames();
    if n < 3 {
        return Err(MocapError::InvalidArgument {
            name: "trial".into(),
            reason: format!("{n} frames; the pipeline needs at least 3"),
        });
    }
    options.smoothing.validate()?;
    let at = |m: usize, k: usize| filled.positions[m][k].expect("gaps checked above");
    let centre = |k: usize| (at(idx.thorax_front, k) + at(idx.thorax_back, k)) / 2.0;
    let alignment = Alignment::from_flight_line(&centre(0), &centre(n - 1), options.vertical);

    struct Raw {
        x: Vec3,
        r: Mat3,
        q_a: Mat3,
        q_r: Mat3,
        q_l: Mat3,
    }
    let mut raw = Vec::with_capacity(n);
    let mut offsets = BodyOffsets::default();
    for k in 0..n {
        let frame = filled.frame_number(k);
        let p = |m: usize| alignment.apply(&at(m, k));
        let (t1, t2) = (p(idx.thorax_front), p(idx.thorax_back));
        let kind = options.thorax_frame;
        let (x, r) = thorax_pose(kind, &t1, &t2, frame)?;
        let abdomen = abdomen_attitude(kind, &p(idx.abdomen[0]), &p(idx.abdomen[1]), &t2, frame)?;
        let right: Vec<Vec3> = idx.right_wing.iter().map(|&m| p(m)).collect();
        let left: Vec<Vec3> = idx.left_wing.iter().map(|&m| p(m)).collect();
        offsets.push(
            &x,
            &r.column(0).into_owned(),
            &r.column(1).into_owned(),
            [&p(idx.abdomen[0]), &p(idx.abdomen[1])],
            &right,
            &left,
        );
        let w_r = wing_attitude(kind, WingSide::Right, &x, &right, frame)?;
        let w_l = wing_attitude(kind, WingSide::Left, &x, &left, frame)?;
        raw.push(Raw {
            x,
            r,
            q_a: r.transpose() * abdomen,
            q_r: r.transpose() * w_r,
            q_l: r.transpose() * w_l,
        });
    }

    if options.check_roles {
        offsets.check(&trial.source, set)?;
    }
    let stroke_plane = match options.stroke_plane {
        StrokePlaneChoice::Given(plane) => plane,
        StrokePlaneChoice::Fit => {
            let dirs: Vec<Vec3> = raw
                .iter()
                .flat_map(|f| [f.q_r.column(1).into_owned(), f.q_l.column(1).into_owned()])
                .collect();
            fit_stroke_plane(&dirs).map_err(|e| e.in_source(&trial.source))?
        }
    };
    let correction = stroke_plane.correction();
    let angle_beta = match options.thorax_frame {
        ThoraxFrame::Orthonormal => stroke_plane.beta,
        ThoraxFrame::Authors => stroke_plane.first_fit_beta(),
    };
    let angles_of = |side: WingSide, q: &Mat3| match options.thorax_frame {
        ThoraxFrame::Orthonormal => danaus_lie::wing::angles_from_attitude(side, angle_beta, q),
        ThoraxFrame::Authors => Ok(authors_angles(side, angle_beta, q)),
    };

    let mut right = Vec::with_capacity(n);
    let mut left = Vec::with_capacity(n);
    for (k, f) in raw.iter().enumerate() {
        let frame = filled.frame_number(k);
        let angle_err = |wing: &str| {
            let wing = wing.to_string();
            move |source| MocapError::Angles {
                frame,
                wing,
                source,
            }
        };
        right.push(angles_of(WingSide::Right, &(correction * f.q_r)).map_err(angle_err("right"))?);
        left.push(angles_of(WingSide::Left, &(correction * f.q_l)).map_err(angle_err("left"))?);
    }
    for angles in [&mut right, &mut left] {
        for get in [0usize, 1, 2] {
            let mut v: Vec<f64> = angles.iter().map(|a| a.to_vector()[get]).collect();
            unwrap(&mut v);
            for (a, x) in angles.iter_mut().zip(v) {
                match get {
                    0 => a.phi = x,
                    1 => a.theta = x,
                    _ => a.psi = x,
                }
            }
        }
    }
    let mut theta_b: Vec<f64> = raw.iter().map(|f| pitch_of(&f.r)).collect();
    let mut theta_a: Vec<f64> = raw.iter().map(|f| relative_pitch_of(&f.q_a)).collect();
    unwrap(&mut theta_b);
    unwrap(&mut theta_a);

    let dt = 1.0 / filled.rate;
    let mut velocity = vec![Vec3::zeros(); n];
    let mut acceleration = vec![Vec3::zeros(); n];
    if n >= options.smoothing.window {
        for a in 0..3 {
            let xs: Vec<f64> = raw.iter().map(|f| f.x[a]).collect();
            let v = options.smoothing.apply(&xs, dt, 1)?;
            let acc = options.smoothing.apply(&xs, dt, 2)?;
            for k in 0..n {
                velocity[k][a] = v[k];
                acceleration[k][a] = acc[k];
            }
        }
    } else {
        return Err(MocapError::InvalidArgument {
            name: "smoothing.window".into(),
            reason: format!(
                "{} exceeds the {n} frames of the trial",
                options.smoothing.window
            ),
        });
    }
    if let Some(m) = options.total_mass
        && !(m.is_finite() && m > 0.0)
    {
        return Err(MocapError::InvalidArgument {
            name: "total_mass".into(),
            reason: format!("{m} kg is not positive"),
        });
    }

    let frames = (0..n)
        .map(|k| {
            let f = &raw[k];
            let (r_a, l_a) = (right[k], left[k]);
            FrameRecord {
                frame: filled.frame_number(k),
                time: filled.time(k),
                x: f.x,
                r: f.r,
                q_a: f.q_a,
                q_r_measured: f.q_r,
                q_l_measured: f.q_l,
                q_r: correction * f.q_r,
                q_l: correction * f.q_l,
                right: r_a,
                left: l_a,
                mean: WingAngles::from_vector(&((r_a.to_vector() + l_a.to_vector()) / 2.0)),
                theta_b: theta_b[k],
                theta_a: theta_a[k],
                velocity: velocity[k],
                acceleration: acceleration[k],
                force: options
                    .total_mass
                    .map(|m| m * acceleration[k] - m * options.gravity * Vec3::z()),
            }
        })
        .collect();
    Ok(ProcessedTrial {
        source: trial.source.clone(),
        rate: filled.rate,
        alignment,
        stroke_plane,
        angle_beta,
        gaps,
        frames,
        warnings,
        strict: options.strict,
    })
}

/// The inverse of eqs. (3), (6) read off the entries of `m = exp(beta e2^)^T q` as
/// [`danaus_lie::wing::angles_from_attitude`] does, without its rotation check: the
/// authors' `Q_R = R^T W_R` is not a rotation, since their `R` is not.
fn authors_angles(side: WingSide, beta: f64, q: &Mat3) -> WingAngles {
    let m = danaus_lie::so3::exp_axis(danaus_lie::Axis::Y, beta).transpose() * q;
    let sign = match side {
        WingSide::Right => 1.0,
        WingSide::Left => -1.0,
    };
    let psi = (sign * m[(0, 1)]).atan2(m[(1, 1)].hypot(m[(2, 1)]));
    let phi = (sign * m[(2, 1)]).atan2(m[(1, 1)]);
    let theta = m[(0, 2)].atan2(m[(0, 0)]);
    WingAngles::new(phi, theta, psi)
}
