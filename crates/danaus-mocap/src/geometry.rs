//! Per-frame geometry of paper section V.B: frame alignment, thorax and abdomen frames with
//! no roll, and least-squares wing planes.

use danaus_lie::WingSide;
use nalgebra::SymmetricEigen;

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
            rotation: danaus_lie::so3::exp_axis(2, -flight_heading) * flip,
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
/// abdomen frames. Fails where `axis` is (nearly) vertical or zero.
pub fn no_roll_frame(axis: &Vec3, frame: i64, body: &str) -> Result<Mat3> {
    let n = axis.norm();
    if n.is_nan() || n <= 1e-9 {
        return Err(MocapError::DegenerateAxis {
            frame,
            body: body.to_string(),
            reason: "the two markers that define the first axis coincide".into(),
        });
    }
    let bx = axis / n;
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

/// Thorax position `x` (midpoint of `T1`, `T2`) and attitude `R` (`b_x` along `T1 - T2`,
/// no roll), paper section V.B.
pub fn thorax_pose(t1: &Vec3, t2: &Vec3, frame: i64) -> Result<(Vec3, Mat3)> {
    Ok(((t1 + t2) / 2.0, no_roll_frame(&(t1 - t2), frame, "thorax")?))
}

/// Abdomen attitude in `F_I`: first axis from the midpoint of `A1`, `A2` toward `T2`,
/// second axis horizontal (section V.B).
pub fn abdomen_attitude(a1: &Vec3, a2: &Vec3, t2: &Vec3, frame: i64) -> Result<Mat3> {
    no_roll_frame(&(t2 - (a1 + a2) / 2.0), frame, "abdomen")
}

/// Pitch of a rotation's first axis about `+e2`: `atan2(-x_3, |(x_1, x_2)|)`. For
/// `exp(theta e2^)` it returns `theta` (positive nose up in NED).
pub fn pitch_of(q: &Mat3) -> f64 {
    let x = q.column(0);
    (-x[2]).atan2(x[0].hypot(x[1]))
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
/// Collinear markers (middle eigenvalue below [`DEGENERATE_PLANE_RATIO`] of the largest)
/// are [`MocapError::DegeneratePlane`].
pub fn wing_attitude(side: WingSide, root: &Vec3, markers: &[Vec3], frame: i64) -> Result<Mat3> {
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
    let mut winding = Vec3::zeros();
    for pair in markers.windows(2) {
        winding += (pair[0] - root).cross(&(pair[1] - root));
    }
    let sign = match side {
        WingSide::Right => 1.0,
        WingSide::Left => -1.0,
    };
    if sign * normal.dot(&winding) < 0.0 {
        normal = -normal;
    }
    let far = markers
        .iter()
        .map(|m| m - root)
        .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
        .expect("at least two markers");
    let span = far - normal * normal.dot(&far);
    if span.norm() < 1e-9 {
        return Err(degenerate);
    }
    let y = sign * span.normalize();
    let x = y.cross(&normal);
    Ok(Mat3::from_columns(&[x, y, normal]))
}
