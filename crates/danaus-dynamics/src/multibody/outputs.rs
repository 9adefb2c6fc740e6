//! What is derived from an [`Evaluation`]: the joint torques of eq. (61) and the
//! [`DerivedOutputs`] of one instant (loads, powers, energies, momenta).

use danaus_aero::WingLoad;
use danaus_lie::Vec3;

use super::{Evaluation, Multibody};
use crate::config::{Link, block3};
use crate::inertia::{InertiaTerms, kinetic_energy, momentum, potential_energy};

impl Multibody {
    /// The joint torques `[tau_R, tau_L, tau_A]` (F_B) of eq. (61): the last nine rows of
    /// (57) solved for `f_tau_2 = Q_i^T tau_i` at a known `(g, xi, xi_dot)`, with the loads
    /// evaluated at that `xi_dot`.
    pub fn joint_torques(&self, e: &Evaluation) -> [Vec3; 3] {
        let g = &e.configuration;
        let terms = InertiaTerms::new(&self.mass, g, &e.velocity);
        let loads = self.loads(g, &e.velocity, &e.acceleration);
        let f = self.external_force(g, &loads);
        let lhs = terms.j * e.acceleration + terms.h - f;
        Link::ALL.map(|l| g.q(l) * block3(&lhs, 2 + l.index()))
    }

    /// The outputs of one instant (eq. 61 torques, powers, energies, momenta, loads).
    pub fn outputs(&self, e: &Evaluation) -> DerivedOutputs {
        let g = &e.configuration;
        let xi = &e.velocity;
        let tau = self.joint_torques(e);
        let loads = self.loads(g, xi, &e.acceleration);
        let mut out = DerivedOutputs {
            wing_loads: loads.wings,
            wing_force_body: [Vec3::zeros(); 2],
            wing_force_inertial: [Vec3::zeros(); 2],
            wing_moment_body: [Vec3::zeros(); 2],
            wing_moment_inertial: [Vec3::zeros(); 2],
            joint_torques: tau,
            joint_power: [0.0; 3],
            aerodynamic_power: 0.0,
            kinetic_energy: kinetic_energy(&self.mass, g, xi),
            potential_energy: potential_energy(&self.mass, g, self.gravity),
            linear_momentum: Vec3::zeros(),
            angular_momentum: Vec3::zeros(),
        };
        for (k, link) in [Link::RightWing, Link::LeftWing].into_iter().enumerate() {
            let q = g.q(link);
            let w = &loads.wings[k];
            out.wing_force_body[k] = q * w.force;
            out.wing_moment_body[k] = q * w.moment;
            out.wing_force_inertial[k] = g.r * out.wing_force_body[k];
            out.wing_moment_inertial[k] = g.r * out.wing_moment_body[k];
        }
        for link in Link::ALL {
            out.joint_power[link.index()] =
                tau[link.index()].dot(&(g.q(link) * xi.omega_link(link)));
        }
        if self.aero.is_some() {
            out.aerodynamic_power = xi.to_vector().dot(&self.loads_force(g, &loads));
        }
        let (p, h) = momentum(&self.mass, g, xi);
        out.linear_momentum = p;
        out.angular_momentum = h;
        out
    }
}

/// Quantities derived along a trajectory at one instant.
#[derive(Debug, Clone, Copy)]
pub struct DerivedOutputs {
    /// `[right, left]` wing loads as danaus-aero returns them (F_i, moments about the root,
    /// with the lift / drag / rotational breakdown).
    pub wing_loads: [WingLoad; 2],
    /// Aerodynamic force of each wing in F_B, `Q_i F_i`.
    pub wing_force_body: [Vec3; 2],
    /// Aerodynamic force of each wing in F_I, `R Q_i F_i`.
    pub wing_force_inertial: [Vec3; 2],
    /// Aerodynamic moment of each wing about its root in F_B, `Q_i M_i`.
    pub wing_moment_body: [Vec3; 2],
    /// Aerodynamic moment of each wing about its root in F_I, `R Q_i M_i`.
    pub wing_moment_inertial: [Vec3; 2],
    /// Joint torques `[tau_R, tau_L, tau_A]` in F_B, eq. (61) (for the full model: the
    /// applied torques, recovered).
    pub joint_torques: [Vec3; 3],
    /// Power each joint delivers to its body, `tau_i . (Q_i Omega_i)` (W): both in F_B, the
    /// relative angular velocity carried from F_i by `Q_i`.
    pub joint_power: [f64; 3],
    /// Power of the aerodynamic loads on the vehicle, `xi . f_a` (W; negative when the air
    /// takes energy).
    pub aerodynamic_power: f64,
    /// Kinetic energy `1/2 xi^T J_g xi` (J).
    pub kinetic_energy: f64,
    /// Potential energy `U` of eq. (48) (J; 0 when gravity is off).
    pub potential_energy: f64,
    /// Total linear momentum in F_I (kg m/s).
    pub linear_momentum: Vec3,
    /// Total angular momentum about the inertial origin, in F_I (kg m^2/s).
    pub angular_momentum: Vec3,
}

impl DerivedOutputs {
    /// Kinetic plus potential energy (J).
    pub fn total_energy(&self) -> f64 {
        self.kinetic_energy + self.potential_energy
    }

    /// Total joint power (W).
    pub fn total_joint_power(&self) -> f64 {
        self.joint_power.iter().sum()
    }
}
