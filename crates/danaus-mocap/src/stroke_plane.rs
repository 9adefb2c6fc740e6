//! The stroke plane of paper section V.B: the least-squares plane through the wing-span
//! directions `Q_R e2`, `Q_L e2` of all frames, its yaw offset and the stroke-plane angle
//! `beta` of section II.B.

use nalgebra::SymmetricEigen;

use crate::{Mat3, MocapError, Result, Vec3};

/// The fitted stroke plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrokePlane {
    /// Unit normal in `F_B` before the yaw correction, with the sign the paper prints it
    /// (`n . b_x <= 0`, i.e. `-s_x`). Recorded Monarch: the paper prints `[-0.8948, -0.1222,
    /// 0.4294]` (its `y` sign is the mirror image's), the fit gives `[-0.8940, 0.1109,
    /// 0.4341]`, 0.705 deg away with `y` mirrored (docs/equations/danaus-mocap.md).
    pub normal: Vec3,
    /// Yaw offset `delta` (rad): the heading of the uncorrected `s_x` about `+b_z`,
    /// `atan2(s_y, s_x)`. The correction `exp(-delta e3^)`, left-multiplied onto `Q_R` and
    /// `Q_L`, turns the normal into the `b_x`-`b_z` plane. The paper: -7.77 deg, corrected
    /// by `exp(7.77 deg e3^)`, the right wing tip ahead of the left.
    pub yaw_offset: f64,
    /// Stroke-plane angle `beta` (rad) of the corrected plane: `s_x = exp(beta e2^) e1`,
    /// positive when `s_x . b_z < 0` (section II.B).
    pub beta: f64,
    /// Eigenvalues of the direction scatter matrix, ascending: the first is the sum of the
    /// squared out-of-plane components.
    pub eigenvalues: [f64; 3],
}

impl StrokePlane {
    /// A stroke plane given by its angle and yaw offset (for trials whose plane is known).
    pub fn from_angles(beta: f64, yaw_offset: f64) -> Self {
        let s_x = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, yaw_offset)
            * Vec3::new(beta.cos(), 0.0, -beta.sin());
        Self {
            normal: -s_x,
            yaw_offset,
            beta,
            eigenvalues: [f64::NAN; 3],
        }
    }

    /// The correction `exp(-delta e3^)` that makes the wings symmetric.
    pub fn correction(&self) -> Mat3 {
        danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, -self.yaw_offset)
    }

    /// The stroke-plane angle of the uncorrected normal, `atan2(-s_3, s_1)` with
    /// `s = -normal`: what the authors' processing extracts its wing angles with (their
    /// first fit; [`crate::geometry::ThoraxFrame::Authors`]). It ignores the yaw offset, so
    /// `tan(first_fit_beta) = tan(beta) / cos(yaw_offset)`: on trial 196 25.635 deg
    /// against `beta` = 25.429 deg (docs/equations/danaus-mocap.md).
    pub fn first_fit_beta(&self) -> f64 {
        let s = -self.normal;
        (-s.z).atan2(s.x)
    }

    /// The normal after the correction (`-s_x`, in the `b_x`-`b_z` plane).
    pub fn corrected_normal(&self) -> Vec3 {
        self.correction() * self.normal
    }
}

/// Least-squares plane through the origin of the unit directions `directions` (the
/// smallest eigenvector of `sum d d^T`), then its yaw offset and `beta` (section V.B).
///
/// # Errors
/// [`MocapError::Fit`] when fewer than three directions are given or they do not span a
/// plane (middle eigenvalue below `1e-9` of the largest, or not finite).
pub fn fit_stroke_plane<'a>(directions: impl IntoIterator<Item = &'a Vec3>) -> Result<StrokePlane> {
    let mut scatter = Mat3::zeros();
    let mut count = 0usize;
    for d in directions {
        scatter += d * d.transpose();
        count += 1;
    }
    let eig = SymmetricEigen::new(scatter);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let eigenvalues = order.map(|i| eig.eigenvalues[i]);
    if count < 3 || eigenvalues[1].is_nan() || eigenvalues[1] <= 1e-9 * eigenvalues[2] {
        return Err(MocapError::Fit {
            source_name: String::new(),
            series: "stroke plane".into(),
            reason: format!("the wing directions of {count} samples do not span a plane"),
        });
    }
    let mut s_x: Vec3 = eig.eigenvectors.column(order[0]).into_owned();
    if s_x.x < 0.0 {
        s_x = -s_x;
    }
    let yaw_offset = s_x.y.atan2(s_x.x);
    let corrected = danaus_lie::so3::exp_axis(danaus_lie::Axis::Z, -yaw_offset) * s_x;
    let beta = (-corrected.z).atan2(corrected.x);
    Ok(StrokePlane {
        normal: -s_x,
        yaw_offset,
        beta,
        eigenvalues,
    })
}
