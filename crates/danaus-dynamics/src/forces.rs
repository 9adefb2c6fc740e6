//! The generalised forces of eq. (57): gravity `f_g` (eq. 49), the aerodynamic loads `f_a`
//! (eq. 52) and the joint torques `f_tau` (eq. 53), each a 15-vector dual to
//! `xi = (x_dot, Omega, Omega_R, Omega_L, Omega_A)`.
//!
//! The virtual work of eq. (51) is redone here with the absolute rotation of each hinged
//! body, `delta(R Q_i) = R Q_i hat(Q_i^T eta + eta_i)`: a rotation `eta` of the thorax with
//! the joints locked turns the wings and the abdomen with it. Two blocks of the paper's
//! (52) and (53) change (see `docs/equations/danaus-dynamics.md`):
//!
//! - `f_a`, `Omega`-block: `sum_i (hat(mu_i) Q_i F_i + Q_i M_i)`; the paper drops
//!   `Q_i M_i`, the wing's own aerodynamic moment carried to the thorax through the joint.
//! - `f_tau`, `Omega`-block: `0`; the paper has `-sum_i tau_i`. A joint torque is internal:
//!   `tau_i` on body i and `-tau_i` on the thorax do no work in a locked-joint rotation, so
//!   they cannot change the total angular momentum. The tests check this conservation law.
//!
//! The two slips cancel in the paper's reduced model (62), whose right-hand side is right;
//! with the corrected forces (62) is simply the first six rows of (57) (`C = 0`).

use danaus_lie::Vec3;

use crate::config::{Configuration, Link, Vec15};
use crate::inertia::rigid_link;
use crate::mass::MassModel;

/// The aerodynamic load on one hinged body: the resultant force `F_i` and the moment `M_i`
/// about the joint, both resolved in the body's frame F_i (section IV.B, "Virtual Work").
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyLoad {
    /// `F_i`, in F_i.
    pub force: Vec3,
    /// `M_i`, about the joint, in F_i.
    pub moment: Vec3,
}

/// The gravitational generalised force `f_g = -T_e^* L_g U` of eq. (49), for gravity
/// `gravity` (m/s^2) along `+e3` of F_I.
pub fn gravity_force(mass: &MassModel, g: &Configuration, gravity: f64) -> Vec15 {
    let mut f = Vec15::zeros();
    let down_b = g.r.tr_mul(&Vec3::z()) * gravity; // g R^T e3
    f.fixed_rows_mut::<3>(0)
        .copy_from(&(Vec3::z() * (gravity * mass.total_mass())));
    let mut moment = Vec3::zeros();
    for link in Link::ALL {
        let b = rigid_link(mass, link);
        let q = g.q(link);
        let c = b.joint + q * b.centre_of_mass;
        moment += c.cross(&down_b) * b.mass;
        let down_i = q.tr_mul(&down_b);
        f.fixed_rows_mut::<3>(link.offset())
            .copy_from(&(b.centre_of_mass.cross(&down_i) * b.mass));
    }
    f.fixed_rows_mut::<3>(3).copy_from(&moment);
    f
}

/// The aerodynamic generalised force `f_a` of eq. (52) from the loads `[R, L, A]` on the
/// hinged bodies (the thorax itself carries none), with the `Omega`-block completed by
/// `Q_i M_i` (module documentation).
pub fn aerodynamic_force(mass: &MassModel, g: &Configuration, loads: &[BodyLoad; 3]) -> Vec15 {
    let mut f = Vec15::zeros();
    let mut force_b = Vec3::zeros();
    let mut moment_b = Vec3::zeros();
    for link in Link::ALL {
        let b = rigid_link(mass, link);
        let q = g.q(link);
        let load = &loads[link.index()];
        let fb = q * load.force;
        force_b += fb;
        moment_b += b.joint.cross(&fb) + q * load.moment;
        f.fixed_rows_mut::<3>(link.offset()).copy_from(&load.moment);
    }
    f.fixed_rows_mut::<3>(0).copy_from(&(g.r * force_b));
    f.fixed_rows_mut::<3>(3).copy_from(&moment_b);
    f
}

/// The joint-torque generalised force `f_tau` of eq. (53) for torques `[tau_R, tau_L,
/// tau_A]` resolved in F_B (each acts on its body, its reaction on the thorax): the
/// `Omega_i`-blocks are `Q_i^T tau_i` and the `Omega`-block is zero (module documentation).
pub fn torque_force(g: &Configuration, tau: &[Vec3; 3]) -> Vec15 {
    let mut f = Vec15::zeros();
    for link in Link::ALL {
        f.fixed_rows_mut::<3>(link.offset())
            .copy_from(&g.q(link).tr_mul(&tau[link.index()]));
    }
    f
}
