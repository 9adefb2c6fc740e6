//! A marker generator: known kinematics, a morphology-like placement of the 12 Monarch
//! markers and a thorax path give a synthetic [`Trial`] (optionally with Gaussian marker
//! noise and gaps) that the pipeline must turn back into the same stroke plane, angles and
//! Fourier coefficients.
//!
//! The geometry is the pipeline's own model of the insect, so a noise-free round trip is
//! exact: both wing roots sit at the thorax centre (the paper's assumption in section
//! V.B), the farthest wing marker lies on the span axis, `T2` sits at the abdomen joint
//! and the abdomen markers on the abdomen axis.

use danaus_kinematics::FlightKinematics;
use danaus_lie::{WingSide, so3::exp_axis};
use rand::{Rng, SeedableRng, rngs::StdRng};

use crate::{MarkerSet, Mat3, MocapError, Result, Trial, Vec3};

/// Where the markers sit on the bodies (metres).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerPlacement {
    /// `T1 = x + h R e1`, `T2 = x - h R e1`: half the thorax marker spacing `h`.
    pub thorax_half_spacing: f64,
    /// Distances of `A1`, `A2` behind the abdomen joint (at `T2`) along `-a_x`.
    pub abdomen_distances: [f64; 2],
    /// Right forewing markers in `F_R` (`z = 0`, `y > 0`), in marker-set order; the one
    /// farthest from the root must lie on the span axis (`x = 0`).
    pub right_wing: Vec<Vec3>,
    /// Right hindwing markers in `F_R`.
    pub right_hindwing: Vec<Vec3>,
}

impl MarkerPlacement {
    /// Morphology-like Monarch placement (Table 1: `h_B` = 14.6 mm, `h_A` = 17.4 mm,
    /// span `l` = 61 mm): `T1`, `T2` 7.3 mm apart, `A1`, `A2` at 0.4 and 0.8 `h_A`, `RW1` near
    /// the leading edge, `RW2` at 0.8 `l` on the span axis, `RW3` on the trailing side, the
    /// hindwing marker behind. The left wing is the mirror image (`y -> -y` in `F_L`).
    pub fn monarch() -> Self {
        let (h_b, h_a, l) = (1.463e-2, 1.738e-2, 6.0996e-2);
        Self {
            thorax_half_spacing: h_b / 4.0,
            abdomen_distances: [0.4 * h_a, 0.8 * h_a],
            right_wing: vec![
                Vec3::new(0.010, 0.35 * l, 0.0),
                Vec3::new(0.0, 0.8 * l, 0.0),
                Vec3::new(-0.014, 0.55 * l, 0.0),
            ],
            right_hindwing: vec![Vec3::new(-0.022, 0.3 * l, 0.0)],
        }
    }
}

/// A run of samples to blank out in a synthetic trial.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SyntheticGap {
    /// Marker label.
    pub marker: String,
    /// First sample index.
    pub start: usize,
    /// Number of samples.
    pub len: usize,
}

/// Everything the generator needs.
#[derive(Debug, Clone)]
pub struct SyntheticSpec {
    /// The kinematics to encode: wing angles, `beta`, thorax and abdomen pitch.
    pub kinematics: FlightKinematics,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// Number of frames.
    pub n_frames: usize,
    /// VICON number of the first frame.
    pub first_frame: i64,
    /// Yaw offset `delta` of the stroke plane (rad): the markers carry
    /// `exp(delta e3^) Q_R`, `exp(delta e3^) Q_L`.
    pub yaw_offset: f64,
    /// Forward speed along the flight line (m/s).
    pub forward_speed: f64,
    /// Climb rate (m/s, up positive).
    pub climb_rate: f64,
    /// Vertical bob amplitude at the wingbeat frequency (m, `x_3 = -A sin(2 pi f t)`).
    pub bob_amplitude: f64,
    /// Lab position of the thorax at the first frame (m).
    pub lab_origin: Vec3,
    /// Heading of the flight line in the lab (rad, about the lab's up axis).
    pub lab_heading: f64,
    /// Marker placement.
    pub placement: MarkerPlacement,
    /// Marker labels.
    pub marker_set: MarkerSet,
    /// Standard deviation of isotropic Gaussian noise on every coordinate (m).
    pub noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Gaps to cut.
    pub gaps: Vec<SyntheticGap>,
}

impl SyntheticSpec {
    /// The authors' Monarch kinematics (`FlightKinematics::monarch_paper`), 200 Hz, 99
    /// frames from frame 48, the paper's yaw offset -7.77 deg, 1 m/s forward and 0.3 m/s
    /// climb, no noise, no gaps: a stand-in for the recorded trial.
    pub fn monarch() -> Self {
        Self {
            kinematics: FlightKinematics::monarch_paper(),
            rate: 200.0,
            n_frames: 99,
            first_frame: 48,
            yaw_offset: (-7.77f64).to_radians(),
            forward_speed: 1.0,
            climb_rate: 0.3,
            bob_amplitude: 2e-3,
            lab_origin: Vec3::new(0.59, 0.61, 0.32),
            lab_heading: 3.0,
            placement: MarkerPlacement::monarch(),
            marker_set: MarkerSet::monarch(),
            noise: 0.0,
            seed: 196,
            gaps: Vec::new(),
        }
    }
}

/// Box-Muller standard normal sample.
fn gaussian(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Generates the synthetic trial (positions in metres in a z-up lab frame, markers in the
/// marker set's role order: thorax, abdomen, right wing, left wing, hindwings).
///
/// # Errors
/// [`MocapError::InvalidArgument`] naming the field of `spec` that is out of range, or as
/// [`Trial::new`].
pub fn generate_trial(spec: &SyntheticSpec) -> Result<Trial> {
    let bad = |name: &str, reason: String| MocapError::InvalidArgument {
        name: name.to_string(),
        reason,
    };
    if !(spec.rate > 0.0 && spec.rate.is_finite()) || spec.n_frames < 2 {
        return Err(bad(
            "rate/n_frames",
            format!("{} Hz, {} frames", spec.rate, spec.n_frames),
        ));
    }
    if !(spec.noise >= 0.0 && spec.noise.is_finite()) {
        return Err(bad("noise", format!("{}", spec.noise)));
    }
    let set = &spec.marker_set;
    set.validate()?;
    let p = &spec.placement;
    if p.right_wing.len() != set.right_wing.len()
        || p.right_wing.len() != set.left_wing.len()
        || p.right_hindwing.len() != set.right_hindwing.len()
        || p.right_hindwing.len() != set.left_hindwing.len()
    {
        return Err(bad(
            "placement",
            "marker counts differ from the marker set".into(),
        ));
    }
    let k = &spec.kinematics;
    let beta = k.stroke_plane_angle();
    let f = k.frequency();
    let yaw = exp_axis(danaus_lie::Axis::Z, spec.yaw_offset);
    // Aligned NED frame -> z-up lab: inverse of Alignment::rotation = exp(-heading e3^) F.
    let flip = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0));
    let to_lab = flip * exp_axis(danaus_lie::Axis::Z, spec.lab_heading);
    let mirror = |v: &Vec3| Vec3::new(v.x, -v.y, v.z);

    let roles = set.roles();
    let mut columns: Vec<Vec<Option<Vec3>>> = vec![Vec::with_capacity(spec.n_frames); roles.len()];
    let mut rng = StdRng::seed_from_u64(spec.seed);
    for n in 0..spec.n_frames {
        let t = n as f64 / spec.rate;
        let x = Vec3::new(
            spec.forward_speed * t,
            0.0,
            -spec.climb_rate * t - spec.bob_amplitude * (2.0 * std::f64::consts::PI * f * t).sin(),
        );
        let r = k.thorax(t).attitude;
        let q_a = k.abdomen(t).attitude;
        let q_r = yaw
            * danaus_lie::wing::attitude(
                WingSide::Right,
                beta,
                &k.wing_angles(WingSide::Right, t)[0],
            );
        let q_l = yaw
            * danaus_lie::wing::attitude(
                WingSide::Left,
                beta,
                &k.wing_angles(WingSide::Left, t)[0],
            );
        let h = p.thorax_half_spacing;
        let t2 = x - h * r.column(0);
        let mut points: Vec<Vec3> = vec![x + h * r.column(0), t2];
        for d in p.abdomen_distances {
            points.push(t2 - d * (r * q_a).column(0));
        }
        points.extend(p.right_wing.iter().map(|m| x + r * q_r * m));
        points.extend(p.right_wing.iter().map(|m| x + r * q_l * mirror(m)));
        points.extend(p.right_hindwing.iter().map(|m| x + r * q_r * m));
        points.extend(p.right_hindwing.iter().map(|m| x + r * q_l * mirror(m)));
        for (column, point) in columns.iter_mut().zip(points) {
            let mut lab = spec.lab_origin + to_lab * point;
            if spec.noise > 0.0 {
                for c in lab.iter_mut() {
                    *c += spec.noise * gaussian(&mut rng);
                }
            }
            column.push(Some(lab));
        }
    }
    let markers: Vec<String> = roles.into_iter().map(|(name, _)| name).collect();
    for g in &spec.gaps {
        let m = markers
            .iter()
            .position(|name| *name == g.marker)
            .ok_or_else(|| bad("gaps", format!("no marker {:?}", g.marker)))?;
        if g.start + g.len > spec.n_frames {
            return Err(bad(
                "gaps",
                format!("{:?} runs past the last frame", g.marker),
            ));
        }
        for slot in &mut columns[m][g.start..g.start + g.len] {
            *slot = None;
        }
    }
    Trial::new("synthetic", spec.rate, spec.first_frame, markers, columns)
}
