//! The configuration `g = (x, R, Q_R, Q_L, Q_A)` on the Lie group `G = R^3 x SO(3)^4` and
//! the left-trivialised velocity `xi = (x_dot, Omega, Omega_R, Omega_L, Omega_A)` of
//! paper section IV.B (the kinematics `g_dot = g xi`, eq. 39).

use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::SVector;

/// A 15-vector: an element of the Lie algebra `g = R^3 x so(3)^4` (or its dual), ordered
/// `(x_dot, Omega, Omega_R, Omega_L, Omega_A)` as in eq. (54).
pub type Vec15 = SVector<f64, 15>;
/// A 15x15 matrix acting on [`Vec15`] (`J_g`, `K_g`, `L_g`, `ad*_xi`; eqs. 54-57).
pub type Mat15 = nalgebra::SMatrix<f64, 15, 15>;
/// A 9-vector `(x_dot, Omega, Omega_i)`: the velocity seen by one hinged body (eq. 45).
pub type Vec9 = SVector<f64, 9>;
/// A 9x9 matrix: the per-body inertia `J_i` (eq. 45) or its derivative `K_i` (eq. 46).
pub type Mat9 = nalgebra::SMatrix<f64, 9, 9>;

/// One of the three bodies hinged to the thorax by a spherical joint (`i in {R, L, A}`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Link {
    /// The right wing, frame F_R.
    RightWing = 0,
    /// The left wing, frame F_L.
    LeftWing = 1,
    /// The abdomen, frame F_A.
    Abdomen = 2,
}

impl Link {
    /// The three links in the order of the state vectors: right wing, left wing, abdomen.
    pub const ALL: [Link; 3] = [Link::RightWing, Link::LeftWing, Link::Abdomen];

    /// The position `0, 1, 2` of this link in `[_; 3]` arrays.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The offset of this link's block `Omega_i` in a [`Vec15`] (6, 9 or 12).
    #[inline]
    pub const fn offset(self) -> usize {
        6 + 3 * (self as usize)
    }

    /// A short name for messages ("right wing", "left wing", "abdomen").
    pub const fn name(self) -> &'static str {
        match self {
            Link::RightWing => "right wing",
            Link::LeftWing => "left wing",
            Link::Abdomen => "abdomen",
        }
    }
}

/// A configuration `g = (x, R, Q_R, Q_L, Q_A)` (section IV.B).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Position `x` of the thorax mass centre in the inertial frame F_I (NED), m.
    pub x: Vec3,
    /// Thorax attitude `R` (F_B -> F_I).
    pub r: Mat3,
    /// Relative attitudes `[Q_R, Q_L, Q_A]` (F_i -> F_B), indexed by [`Link::index`].
    pub q: [Mat3; 3],
}

impl Default for Configuration {
    fn default() -> Self {
        Self {
            x: Vec3::zeros(),
            r: Mat3::identity(),
            q: [Mat3::identity(); 3],
        }
    }
}

impl Configuration {
    /// The attitude `Q_i` of one link.
    #[inline]
    pub fn q(&self, link: Link) -> &Mat3 {
        &self.q[link.index()]
    }

    /// The group retraction `g exp(eps chi)`: `x + eps chi_x`, `R exp(eps chi_Omega)`,
    /// `Q_i exp(eps chi_i)` (left-trivialised, as in eq. 40).
    pub fn retract(&self, chi: &Vec15, eps: f64) -> Self {
        let block = |k: usize| Vec3::new(chi[k], chi[k + 1], chi[k + 2]) * eps;
        let mut out = *self;
        out.x += block(0);
        out.r *= so3::exp(&block(3));
        for link in Link::ALL {
            out.q[link.index()] *= so3::exp(&block(link.offset()));
        }
        out
    }

    /// `true` when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.x.iter().all(|v| v.is_finite())
            && self.r.iter().all(|v| v.is_finite())
            && self.q.iter().all(|q| q.iter().all(|v| v.is_finite()))
    }
}

/// A left-trivialised velocity `xi = (x_dot, Omega, Omega_R, Omega_L, Omega_A)` (eq. 39).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Velocity {
    /// `x_dot`, the thorax velocity in F_I.
    pub x_dot: Vec3,
    /// `Omega`, the thorax angular velocity in F_B (eq. 1).
    pub omega: Vec3,
    /// `[Omega_R, Omega_L, Omega_A]`, each relative to the thorax and resolved in its own
    /// frame F_i (eqs. 4, 7, 9).
    pub omega_links: [Vec3; 3],
}

impl Velocity {
    /// The angular velocity `Omega_i` of one link.
    #[inline]
    pub fn omega_link(&self, link: Link) -> &Vec3 {
        &self.omega_links[link.index()]
    }

    /// The 15-vector `xi` in the order of eq. (54).
    #[inline]
    pub fn to_vector(&self) -> Vec15 {
        let mut v = Vec15::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&self.x_dot);
        v.fixed_rows_mut::<3>(3).copy_from(&self.omega);
        for link in Link::ALL {
            v.fixed_rows_mut::<3>(link.offset())
                .copy_from(&self.omega_links[link.index()]);
        }
        v
    }

    /// The velocity from the 15-vector `xi` (inverse of [`Velocity::to_vector`]).
    #[inline]
    pub fn from_vector(v: &Vec15) -> Self {
        let block = |k: usize| Vec3::new(v[k], v[k + 1], v[k + 2]);
        Self {
            x_dot: block(0),
            omega: block(3),
            omega_links: [block(6), block(9), block(12)],
        }
    }

    /// `true` when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.to_vector().iter().all(|v| v.is_finite())
    }
}

/// The 3-block `k` (components `3k .. 3k+3`) of a [`Vec15`].
#[inline]
pub fn block3(v: &Vec15, k: usize) -> Vec3 {
    Vec3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2])
}
