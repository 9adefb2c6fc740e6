//! Rigid bodies hinged to the thorax and the whole mass model (paper section IV.B, eqs.
//! 42-44, and the cylinder models of section V.A).

use crate::{Mat3, Vec3};

/// One body hinged to the thorax by a spherical joint: a wing or the abdomen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidLink {
    /// Mass m_i (kg).
    pub mass: f64,
    /// mu_i: thorax mass centre -> joint, in F_B (m).
    pub joint: Vec3,
    /// nu_i: joint -> mass centre, in F_i (m), eq. (43).
    pub centre_of_mass: Vec3,
    /// J_i = int hat(nu)^T hat(nu) dm about the joint, in F_i (kg m^2), eq. (44).
    pub inertia: Mat3,
}

impl RigidLink {
    /// The inertia about the link's own mass centre, in F_i, by the parallel-axis theorem:
    /// `J_c = J_i - m (|nu|^2 I - nu nu^T)`.
    pub fn inertia_about_mass_centre(&self) -> Mat3 {
        self.inertia - parallel_axis(self.mass, &self.centre_of_mass)
    }

    /// The same link with its inertia about its own mass centre times `scale`, the mass
    /// and mass centre kept: `J_i' = scale J_c + m (|nu|^2 I - nu nu^T)`. `scale = 1` is
    /// the link itself, bit for bit.
    pub fn with_centroidal_inertia_scaled(self, scale: f64) -> RigidLink {
        if scale == 1.0 {
            return self;
        }
        let point = parallel_axis(self.mass, &self.centre_of_mass);
        RigidLink {
            inertia: scale * (self.inertia - point) + point,
            ..self
        }
    }

    /// The mirror image of the link in the b_x-b_z plane of F_B (and of its own frame):
    /// the right wing becomes the left wing (`y -> -y` in both `mu` and `nu`, and the
    /// products of inertia with one y index change sign).
    pub fn mirrored(&self) -> RigidLink {
        let m = Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
        RigidLink {
            mass: self.mass,
            joint: m * self.joint,
            centre_of_mass: m * self.centre_of_mass,
            inertia: m * self.inertia * m,
        }
    }
}

/// `m (|d|^2 I - d d^T)`: the inertia of a point mass `m` at `d`, and the parallel-axis
/// shift between an inertia about the mass centre and one about a point `-d` from it.
pub fn parallel_axis(mass: f64, d: &Vec3) -> Mat3 {
    mass * (Mat3::identity() * d.norm_squared() - d * d.transpose())
}

/// Inertia of a solid circular cylinder of mass `mass`, length `length` and diameter
/// `diameter`, with its axis along x, about its mass centre:
/// `m diag[w^2/8, w^2/16 + h^2/12, w^2/16 + h^2/12]` (section V.A, J_B).
pub fn cylinder_inertia_about_centre(mass: f64, length: f64, diameter: f64) -> Mat3 {
    let w2 = diameter * diameter;
    let h2 = length * length;
    let t = w2 / 16.0 + h2 / 12.0;
    mass * Mat3::from_diagonal(&Vec3::new(w2 / 8.0, t, t))
}

/// Inertia of the same cylinder about the centre of one end face:
/// `m diag[w^2/8, w^2/16 + h^2/3, w^2/16 + h^2/3]` (section V.A, J_A, with w_A in every
/// entry as erratum 3 corrects).
pub fn cylinder_inertia_about_end(mass: f64, length: f64, diameter: f64) -> Mat3 {
    let w2 = diameter * diameter;
    let h2 = length * length;
    let t = w2 / 16.0 + h2 / 3.0;
    mass * Mat3::from_diagonal(&Vec3::new(w2 / 8.0, t, t))
}

/// The masses, mass centres and inertias of the thorax, both wings and the abdomen: what
/// the equations of motion (paper section IV) need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassModel {
    /// Thorax (with head) mass m_B (kg).
    pub thorax_mass: f64,
    /// J_B about the thorax mass centre, in F_B (kg m^2), eq. (42).
    pub thorax_inertia: Mat3,
    /// The right wing (F_R).
    pub right_wing: RigidLink,
    /// The left wing (F_L), the mirror of the right.
    pub left_wing: RigidLink,
    /// The abdomen (F_A).
    pub abdomen: RigidLink,
    /// Gravitational acceleration g (m/s^2), along +e3 of F_I (NED, down).
    pub gravity: f64,
}

impl MassModel {
    /// The total mass m = m_B + m_R + m_L + m_A (kg), eq. (50).
    pub fn total_mass(&self) -> f64 {
        self.thorax_mass + self.right_wing.mass + self.left_wing.mass + self.abdomen.mass
    }
}
