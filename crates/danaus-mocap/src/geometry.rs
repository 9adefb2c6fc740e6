//! Per-frame geometry of paper section V.B: frame alignment, thorax and abdomen frames with
//! no roll, and least-squares wing planes.

use danaus_lie::WingSide;
use nalgebra::SymmetricEigen;
use serde::{Deserialize, Serialize};

use crate::{Mat3, MocapError, Result, Vec3};

/// Which way the capture volume's third axis points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LabVertical {
    /// `z` up, the VICON convention: NED is reached by flipping `y` and `z`
    /// (a half turn about the lab `x` axis).
    #[default]
    ZUp,
    /// `z` already down (the lab frame is right-handed NED-like).
    ZDown,
}

/// The rigid map from lab coordinates to the aligned NED frame `F_I` (paper section II.A):
/// `p_I = rotation (p_lab - origin)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alignment {
    /// The thorax centre at the first frame, lab coordinates (m).
    pub origin: Vec3,
    /// `exp(-yaw e3^) F`, with `F = diag(1, -1, -1)` for a z-up lab.
    pub rotation: Mat3,
    /// Heading of the flight line in the NED-flipped lab frame before the yaw (rad).
    pub flight_heading: f64,
}

impl Alignment {
    /// The alignment that puts the thorax start `start` at the origin and the horizontal
    /// part of `end - start` along `+i_x`, with the third axis down.
    ///
    /// A flight line shorter than 1 micrometre horizontally (hover) keeps the lab heading.
    pub fn from_flight_line(start: &Vec3, end: &Vec3, vertical: LabVertical) -> Self {
        let flip = match vertical {
            LabVertical::ZUp => Mat3::from_diagonal(&Vec3::new(1.0, -1.0, -1.0)),
            LabVertical::ZDown => Mat3::identity(),
        };
        let d = flip * (end - start);
        let flight_heading = if d.xy().norm() > 1e-6 {
            d.y.atan2(d.x)
        } else {
            0.0
        };
        Self {
            origin: *start,
            rotation: danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, -flight_heading) * flip,
            flight_heading,
        }
    }

    /// A lab point in the aligned frame.
    pub fn apply(&self, p: &Vec3) -> Vec3 {
        self.rotation * (p - self.origin)
    }
}

/// A right-handed frame whose first axis is along `axis` and whose second axis is
/// horizontal (`e3 x b_x`, normalised), so there is no roll: the paper's thorax and
/// abdomen frames ([`ThoraxFrame::Orthonormal`]).
///
/// # Errors
/// [`MocapError::DegenerateAxis`] where `axis` is zero, not finite or (nearly) vertical.
pub fn no_roll_frame(axis: &Vec3, frame: i64, body: &str) -> Result<Mat3> {
    let bx = unit_axis(axis, frame, body)?;
    let y = Vec3::z().cross(&bx);
    if y.norm() < 1e-6 {
        return Err(MocapError::DegenerateAxis {
            frame,
            body: body.to_string(),
            reason: "the first axis is vertical, so the no-roll second axis is undefined".into(),
        });
    }
    let by = y.normalize();
    let bz = bx.cross(&by);
    Ok(Mat3::from_columns(&[bx, by, bz]))
}

/// How the thorax and abdomen frames are built, and with them the rest of the authors'
/// processing (paper section V.B; docs/equations/danaus-mocap.md, "The authors'
/// processing").
///
/// `Orthonormal` is physically right and the default. `Authors` reproduces the processing
/// behind the paper's printed stroke plane (yaw -7.77 deg, `beta` 25.42 deg): a thorax
/// frame that is not a rotation, the wing-plane rules of their code and the stroke-plane
/// angle of the uncorrected fit for the wing angles. In text (TOML, the command line) the
/// choices are `orthonormal` and `authors`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThoraxFrame {
    /// `b_x = (T1 - T2)/|.|`, `b_y = e3 x b_x / |.|` (horizontal, no roll),
    /// `b_z = b_x x b_y`: a rotation ([`no_roll_frame`]).
    #[default]
    Orthonormal,
    /// The authors' frame: `b_x = (T1 - T2)/|.|`, `b_y = e2` of the aligned inertial frame
    /// (not orthogonalised against `b_x`), `b_z = b_x x e2` (not normalised)
    /// ([`authors_frame`]). Wing planes take their normal's sign from
    /// `(m_1 - root) x (m_last - root)` and their span from the second marker; the wing
    /// angles use the uncorrected stroke-plane fit's `beta`
    /// ([`crate::StrokePlane::first_fit_beta`]).
    Authors,
}

impl ThoraxFrame {
    /// The frame of a body whose first axis is along `axis` (thorax: `T1 - T2`; abdomen:
    /// toward `T2`), built as `self` says.
    ///
    /// # Errors
    /// [`MocapError::DegenerateAxis`] naming `frame` and `body` where `axis` is zero or
    /// not finite, or (orthonormal) vertical, or (authors) along `e2`.
    pub fn body_frame(self, axis: &Vec3, frame: i64, body: &str) -> Result<Mat3> {
        match self {
            Self::Orthonormal => no_roll_frame(axis, frame, body),
            Self::Authors => authors_frame(axis, frame, body),
        }
    }

    /// The name used in text: `orthonormal` or `authors`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Orthonormal => "orthonormal",
            Self::Authors => "authors",
        }
    }
}

impl std::fmt::Display for ThoraxFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ThoraxFrame {
    type Err = MocapError;

    /// Parses `orthonormal` or `authors` (the `--thorax-frame` values).
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "orthonormal" => Ok(Self::Orthonormal),
            "authors" => Ok(Self::Authors),
            other => Err(MocapError::InvalidArgument {
                name: "thorax_frame".into(),
                reason: format!("{other:?} is neither `orthonormal` nor `authors`"),
            }),
        }
    }
}

/// The authors' body frame (section V.B as their processing builds it): first column
/// `axis / |axis|`, second column `e2`, third column `axis / |axis| x e2`, unnormalised.
/// Not a rotation unless `axis` is in the `e1`-`e3` plane.
///
/// # Errors
/// [`MocapError::DegenerateAxis`] where `axis` is zero or not finite, or along `e2`.
pub fn authors_frame(axis: &Vec3, frame: i64, body: &str) -> Result<Mat3> {
    let bx = unit_axis(axis, frame, body)?;
    let bz = bx.cross(&Vec3::y());
    if bz.norm() < 1e-6 {
        return Err(MocapError::DegenerateAxis {
            frame,
            body: body.to_string(),
            reason: "the first axis is along e2, so the authors' third axis vanishes".into(),
        });
    }
    Ok(Mat3::from_columns(&[bx, Vec3::y(), bz]))
}

fn unit_axis(axis: &Vec3, frame: i64, body: &str) -> Result<Vec3> {
    let n = axis.norm();
    if !n.is_finite() || n <= 1e-9 {
        return Err(MocapError::DegenerateAxis {
            frame,
            body: body.to_string(),
            reason: if n.is_finite() {
                "the two markers that define the first axis coincide".into()
            } else {
                format!("the first axis {:?} is not finite", axis.as_slice())
            },
        });
    }
    Ok(axis / n)
}

/// Thorax position `x` (midpoint of `T1`, `T2`) and attitude `R` (`b_x` along `T1 - T2`,
/// second axis as `kind` says), paper section V.B.
///
/// # Errors
/// [`MocapError::DegenerateAxis`] as [`ThoraxFrame::body_frame`].
pub fn thorax_pose(kind: ThoraxFrame, t1: &Vec3, t2: &Vec3, frame: i64) -> Result<(Vec3, Mat3)> {
    Ok((
        (t1 + t2) / 2.0,
        kind.body_frame(&(t1 - t2), frame, "thorax")?,
    ))
}

/// Abdomen attitude in `F_I`: first axis from the midpoint of `A1`, `A2` toward `T2`,
/// second axis as `kind` says (section V.B).
///
/// # Errors
/// [`MocapError::DegenerateAxis`] as [`ThoraxFrame::body_frame`].
pub fn abdomen_attitude(
    kind: ThoraxFrame,
    a1: &Vec3,
    a2: &Vec3,
    t2: &Vec3,
    frame: i64,
) -> Result<Mat3> {
    kind.body_frame(&(t2 - (a1 + a2) / 2.0), frame, "abdomen")
}

/// Pitch of a rotation's first axis about `+e2`: `atan2(-x_3, |(x_1, x_2)|)`. For
/// `exp(theta e2^)` it returns `theta` (positive nose up in NED).
pub fn pitch_of(q: &Mat3) -> f64 {
    danaus_lie::euler::euler_321(q)[1]
}

/// Pitch about `+e2` of a relative attitude's first axis in its parent's `x`-`z` plane:
/// `atan2(-x_3, x_1)`; for `Q_A = exp(theta_A e2^)` it returns `theta_A`.
pub fn relative_pitch_of(q: &Mat3) -> f64 {
    let x = q.column(0);
    (-x[2]).atan2(x[0])
}

/// Relative size of the middle eigenvalue below which wing markers count as collinear.
pub const DEGENERATE_PLANE_RATIO: f64 = 1e-8;

/// Attitude of a wing frame in the frame the points are given in (paper section V.B).
///
/// The plane passes exactly through `root` and minimises the squared distances of the
/// `markers` to it: its normal is the eigenvector of the smallest eigenvalue of
/// `sum_i (m_i - root)(m_i - root)^T`. The normal's sign follows the marker order: the
/// right wing's `r_z` has a non-negative dot product with `sum_i (m_i - root) x (m_(i+1) -
/// root)`, the left wing's `l_z` a non-positive one. The span direction is from the root
/// to the marker farthest from it, projected onto the plane: `r_y` for the right wing,
/// `-l_y` for the left (whose `l_y` points toward the right wing). The first axis completes
/// the right-handed frame, `x = y cross z`.
///
/// With [`ThoraxFrame::Authors`] the authors' rules apply instead: the sign from
/// `(m_1 - root) x (m_last - root)` alone, and the span from the second marker (the tip,
/// `RW2`/`LW2`), whether or not it is the farthest.
///
/// # Errors
/// Collinear markers (middle eigenvalue below [`DEGENERATE_PLANE_RATIO`] of the largest),
/// fewer than two markers or a span along the normal are [`MocapError::DegeneratePlane`]
/// naming `frame` and the wing.
pub fn wing_attitude(
    kind: ThoraxFrame,
    side: WingSide,
    root: &Vec3,
    markers: &[Vec3],
    frame: i64,
) -> Result<Mat3> {
    let wing = match side {
        WingSide::Right => "right",
        WingSide::Left => "left",
    };
    let mut scatter = Mat3::zeros();
    for m in markers {
        let d = m - root;
        scatter += d * d.transpose();
    }
    let eig = SymmetricEigen::new(scatter);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let eigenvalues = order.map(|i| eig.eigenvalues[i]);
    let degenerate = MocapError::DegeneratePlane {
        frame,
        wing: wing.to_string(),
        eigenvalues,
    };
    if markers.len() < 2
        || eigenvalues[1].is_nan()
        || eigenvalues[1] <= DEGENERATE_PLANE_RATIO * eigenvalues[2]
    {
        return Err(degenerate);
    }
    let mut normal: Vec3 = eig.eigenvectors.column(order[0]).into_owned();
    let winding = match kind {
        ThoraxFrame::Orthonormal => markers
            .windows(2)
            .map(|pair| (pair[0] - root).cross(&(pair[1] - root)))
            .sum::<Vec3>(),
        ThoraxFrame::Authors => (markers[0] - root).cross(&(markers[markers.len() - 1] - root)),
    };
    let sign = match side {
        WingSide::Right => 1.0,
        WingSide::Left => -1.0,
    };
    if sign * normal.dot(&winding) < 0.0 {
        normal = -normal;
    }
    let far = match kind {
        ThoraxFrame::Orthonormal => markers
            .iter()
            .map(|m| m - root)
            .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
            .expect("at least two markers"),
        ThoraxFrame::Authors => markers[1] - root,
    };
    let span = far - normal * normal.dot(&far);
    if span.norm() < 1e-9 {
        return Err(degenerate);
    }
    let y = sign * span.normalize();
    let x = y.cross(&normal);
    Ok(Mat3::from_columns(&[x, y, normal]))
}
