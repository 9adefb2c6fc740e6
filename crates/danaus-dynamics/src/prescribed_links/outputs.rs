//! Derived quantities of a [`LinkedBody`] at one instant: loads, the joint torques of (61),
//! powers, energies (42, 47, 48) and momenta, link by link.

use danaus_aero::WingLoad;
use danaus_aero::body::BodyPartLoad;
use danaus_lie::Vec3;

use super::body::{LinkedBody, LinkedEvaluation, ThoraxMotion, Vec6};

/// The outputs of one instant; every `Vec` is per link, in the order of
/// [`LinkedBody::links`]. Allocates (one sample, not the right-hand side).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkedOutputs {
    /// Each link's aerodynamic load (F_i, moment about its hinge); zero for a link without
    /// a wing model.
    pub link_loads: Vec<WingLoad>,
    /// Each link's aerodynamic force in F_B, `Q_i F_i`.
    pub link_force_body: Vec<Vec3>,
    /// The thorax's own load ([`LinkedBody::with_body_aerodynamics`]; zero without).
    pub thorax_load: BodyPartLoad,
    /// The abdomen's own load (zero without body aerodynamics), carried by the abdomen
    /// link: its torque and power below include it.
    pub abdomen_load: BodyPartLoad,
    /// Total aerodynamic force in F_I, `R sum Q_i F_i` (the right side of eq. 63), the
    /// bodies' loads included.
    pub aero_force_inertial: Vec3,
    /// Total aerodynamic moment about the thorax mass centre in F_B,
    /// `sum (mu_i x Q_i F_i + Q_i M_i)` (the `Omega`-block of eq. 52), the bodies' loads
    /// included.
    pub aero_moment_body: Vec3,
    /// Joint torques `tau_i` (F_B) of eq. (61): what the thorax applies to link `i` for it
    /// to follow its prescribed motion.
    pub joint_torques: Vec<Vec3>,
    /// Power each joint delivers to its link, `tau_i . (Q_i Omega_i)` (W).
    pub joint_power: Vec<f64>,
    /// Power of the aerodynamic loads on the vehicle, `xi . f_a` (W).
    pub aerodynamic_power: f64,
    /// Kinetic energy of the whole vehicle (J).
    pub kinetic_energy: f64,
    /// Potential energy `U` of eq. (48) (J; 0 when gravity is off).
    pub potential_energy: f64,
    /// Total linear momentum in F_I (kg m/s).
    pub linear_momentum: Vec3,
    /// Total angular momentum about the inertial origin, in F_I (kg m^2/s).
    pub angular_momentum: Vec3,
}

impl LinkedOutputs {
    /// Kinetic plus potential energy (J).
    pub fn total_energy(&self) -> f64 {
        self.kinetic_energy + self.potential_energy
    }

    /// Total joint power (W).
    pub fn total_joint_power(&self) -> f64 {
        self.joint_power.iter().sum()
    }
}

impl LinkedBody {
    /// The kinetic energy of thorax and links at `t` (eqs. 42, 45, 47 as a sum over
    /// bodies): `1/2 m_B |x_dot|^2 + 1/2 Omega . J_B Omega + sum_i (1/2 m_i |v_i|^2 + 1/2
    /// omega_i . J_ci omega_i)`, `v_i = x_dot + R (Omega x c_i + c_i')` the link's
    /// mass-centre velocity, `omega_i = Q_i^T Omega + Omega_i`.
    pub fn kinetic_energy(&self, t: f64, s: &ThoraxMotion) -> f64 {
        let (m_b, j_b) = self.thorax();
        let mut e = 0.5 * m_b * s.x_dot.norm_squared() + 0.5 * s.omega.dot(&(j_b * s.omega));
        for i in 0..self.links().len() {
            let li = self.link_instant(i, t);
            let m = self.links()[i].body.mass;
            let v = s.x_dot + s.r * (s.omega.cross(&li.c) + li.c_dot);
            let q = &li.motion.attitude;
            let w = q.tr_mul(&s.omega) + li.motion.angular_velocity;
            e += 0.5 * m * v.norm_squared() + 0.5 * w.dot(&(self.centre_inertia(i) * w));
        }
        e
    }

    /// The potential energy `U` of eq. (48): `-g e3 . sum m_j r_j` over the thorax and the
    /// links' mass centres (`g` along `+e3`, NED).
    pub fn potential_energy(&self, t: f64, s: &ThoraxMotion) -> f64 {
        let mut h = self.total_mass() * s.x.z;
        for i in 0..self.links().len() {
            let li = self.link_instant(i, t);
            h += self.links()[i].body.mass * (s.r * li.c).z;
        }
        -self.gravity() * h
    }

    /// The total linear momentum (F_I) and angular momentum about the inertial origin
    /// (F_I) at `t`: `sum m_j v_j` and `sum (r_j x m_j v_j + R Q_j J_cj omega_j)` over the
    /// thorax and the links.
    pub fn momentum(&self, t: f64, s: &ThoraxMotion) -> (Vec3, Vec3) {
        let (m_b, j_b) = self.thorax();
        let mut p = s.x_dot * m_b;
        let mut h = s.x.cross(&p) + s.r * (j_b * s.omega);
        for i in 0..self.links().len() {
            let li = self.link_instant(i, t);
            let m = self.links()[i].body.mass;
            let v = s.x_dot + s.r * (s.omega.cross(&li.c) + li.c_dot);
            let q = &li.motion.attitude;
            let w = q.tr_mul(&s.omega) + li.motion.angular_velocity;
            p += v * m;
            h += (s.x + s.r * li.c).cross(&(v * m)) + s.r * (q * (self.centre_inertia(i) * w));
        }
        (p, h)
    }

    /// Loads, joint torques (61), powers, energies and momenta at an evaluation.
    ///
    /// The torque on link `i` is its angular-momentum balance about its hinge:
    /// `tau_i = m_i Q_i nu_i x (R^T a_i - g R^T e3) + Q_i (J_ci omega_i_dot + omega_i x J_ci
    /// omega_i) - Q_i M_i`, with `a_i` the inertial acceleration of its mass centre and
    /// `omega_i_dot = Q_i^T Omega_dot - Omega_i x Q_i^T Omega + Omega_i_dot` (F_i).
    pub fn outputs(&self, e: &LinkedEvaluation) -> LinkedOutputs {
        let s = &e.thorax;
        let (r, w, wd) = (&s.r, &s.omega, &e.omega_dot);
        let mut acc = Vec6::zeros();
        acc.fixed_rows_mut::<3>(0).copy_from(&e.x_ddot);
        acc.fixed_rows_mut::<3>(3).copy_from(wd);
        let down_b = r.tr_mul(&Vec3::z()) * self.gravity();
        let x_ddot_b = r.tr_mul(&e.x_ddot);
        let n = self.links().len();
        let mut out = LinkedOutputs {
            link_loads: Vec::with_capacity(n),
            link_force_body: Vec::with_capacity(n),
            thorax_load: BodyPartLoad::ZERO,
            abdomen_load: BodyPartLoad::ZERO,
            aero_force_inertial: Vec3::zeros(),
            aero_moment_body: Vec3::zeros(),
            joint_torques: Vec::with_capacity(n),
            joint_power: Vec::with_capacity(n),
            aerodynamic_power: 0.0,
            kinetic_energy: self.kinetic_energy(e.t, s),
            potential_energy: self.potential_energy(e.t, s),
            linear_momentum: Vec3::zeros(),
            angular_momentum: Vec3::zeros(),
        };
        (out.linear_momentum, out.angular_momentum) = self.momentum(e.t, s);
        for i in 0..n {
            let li = self.link_instant(i, e.t);
            let body = &self.links()[i].body;
            let q = &li.motion.attitude;
            let (wi, wid) = (&li.motion.angular_velocity, &li.motion.angular_acceleration);
            let load = self
                .wing_load(i, s, &acc, &li.motion)
                .unwrap_or_else(WingLoad::zero);
            let mut fq = q * load.force;
            let mut qm = q * load.moment;
            let v_root = r.tr_mul(&s.x_dot) + w.cross(&body.joint);
            let qt_w = q.tr_mul(w);
            let omega_i = qt_w + wi;
            if let Some(b) = self.abdomen_body_load(i, s, &li.motion) {
                // The abdomen's own load, about its hinge: a rigid body's power is the
                // same about any of its points.
                fq += b.force_body;
                qm += q * b.moment_hinge;
                out.aerodynamic_power += b.force_body.dot(&v_root) + b.moment_hinge.dot(&omega_i);
                out.abdomen_load = b;
            }
            let omega_i_dot = q.tr_mul(wd) - wi.cross(&qt_w) + wid;
            let a_b = x_ddot_b
                + wd.cross(&li.c)
                + w.cross(&w.cross(&li.c))
                + w.cross(&li.c_dot) * 2.0
                + li.c_ddot;
            let jc = self.centre_inertia(i);
            let tau = (q * body.centre_of_mass).cross(&((a_b - down_b) * body.mass))
                + q * (jc * omega_i_dot + omega_i.cross(&(jc * omega_i)))
                - qm;
            out.aerodynamic_power += (q * load.force).dot(&v_root) + load.moment.dot(&omega_i);
            out.aero_force_inertial += r * fq;
            out.aero_moment_body += body.joint.cross(&fq) + qm;
            out.joint_power.push(tau.dot(&(q * wi)));
            out.joint_torques.push(tau);
            out.link_force_body.push(fq);
            out.link_loads.push(load);
        }
        if let Some(b) = self.thorax_body_load(s) {
            out.aero_force_inertial += r * b.force_body;
            out.aero_moment_body += b.moment_body;
            out.aerodynamic_power += b.force_body.dot(&r.tr_mul(&s.x_dot)) + b.moment_body.dot(w);
            out.thorax_load = b;
        }
        out
    }
}
