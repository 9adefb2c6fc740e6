//! The thorax's and abdomen's own aerodynamic loads on a tethered insect
//! ([`danaus_aero::body`], slender bodies of revolution; `[dynamics.aero.body] enabled`).
//!
//! - The thorax is the cylinder along `b_x` centred at the thorax mass centre (the origin
//!   of `F_B`); held, it does not rotate, and the air moves past it at `R^T (w - x_dot)`
//!   in `F_B` (`w` the wind, `x_dot` the held velocity).
//! - The abdomen is the cylinder along `a_x` hanging from the joint `mu_A`, centred at
//!   `c_A = mu_A + Q_A (-h_A / 2, 0, 0)` in `F_B`, moving with its prescribed pitch
//!   `Q_A(t)`, `Omega_A(t)` (eq. 9): in its frame the air moves past its centre at
//!   `Q_A^T R^T (w - x_dot) - Omega_A x (-h_A / 2, 0, 0)` and the body rotates at
//!   `Omega_A` ([`danaus_aero::body::SlenderBody::load_rotating`]).
//!
//! Forces are reported in `F_B`, moments about the thorax mass centre
//! (`c x F + Q_A M` for the abdomen), and each body's power to the air
//! `-(F . v_c + M . omega)` with `v_c`, `omega` the centre's velocity and the body's
//! angular velocity relative to the ground (zero for a body at rest in still air). The
//! bodies see the free stream only: the wings' induced flow is not added to them (the
//! wake's path past the body is outside momentum theory).

use danaus_aero::body::SlenderBody;
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;

use super::TermInstant;
use crate::error::Result;

/// The body names in the outputs, in the order of [`HeldBodies::instant`].
pub const BODY_NAMES: [&str; 2] = ["thorax", "abdomen"];

/// The two bodies of a held insect and what their loads need.
pub struct HeldBodies<'a> {
    thorax: SlenderBody,
    abdomen: SlenderBody,
    joint: Vec3,
    half_abdomen: f64,
    rho: f64,
    nu: f64,
    abdomen_motion: Box<dyn Fn(f64) -> AttitudeMotion + Send + Sync + 'a>,
}

impl std::fmt::Debug for HeldBodies<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeldBodies")
            .field("thorax", &self.thorax)
            .field("abdomen", &self.abdomen)
            .finish_non_exhaustive()
    }
}

impl<'a> HeldBodies<'a> {
    /// The thorax and abdomen of `insect` on `kinematics`' abdomen law, in air of density
    /// `rho` and kinematic viscosity `nu`.
    ///
    /// # Errors
    /// [`crate::Error::Aero`] for a body the aerodynamics refuses.
    pub fn new(
        insect: &Insect,
        kinematics: &'a FlightKinematics,
        rho: f64,
        nu: f64,
    ) -> Result<Self> {
        Ok(Self {
            thorax: SlenderBody::thorax(insect)?,
            abdomen: SlenderBody::abdomen(insect)?,
            joint: insect.abdomen_joint(),
            half_abdomen: 0.5 * insect.abdomen_length(),
            rho,
            nu,
            abdomen_motion: Box::new(move |t| kinematics.abdomen(t)),
        })
    }

    /// The loads of the thorax and the abdomen at `t` for the held attitude `r`, velocity
    /// `velocity` and wind `wind` (`F_I`), in SI units (see the module documentation).
    pub fn instant(&self, r: &Mat3, velocity: &Vec3, wind: &Vec3, t: f64) -> [TermInstant; 2] {
        let air_b = r.transpose() * (wind - velocity);
        let v_b = r.transpose() * velocity;
        let thorax = self.thorax.load(&air_b, self.rho, self.nu);
        let thorax = TermInstant {
            force_body: thorax.force,
            moment_body: thorax.moment,
            power: -thorax.force.dot(&v_b),
        };
        let a = (self.abdomen_motion)(t);
        let q = a.attitude;
        let local = Vec3::new(-self.half_abdomen, 0.0, 0.0);
        let spin = a.angular_velocity.cross(&local);
        let air_a = q.transpose() * air_b - spin;
        let load = self
            .abdomen
            .load_rotating(&air_a, &a.angular_velocity, self.rho, self.nu);
        let centre = self.joint + q * local;
        let force_body = q * load.force;
        let v_centre = q.transpose() * v_b + spin;
        let abdomen = TermInstant {
            force_body,
            moment_body: centre.cross(&force_body) + q * load.moment,
            power: -(load.force.dot(&v_centre) + load.moment.dot(&a.angular_velocity)),
        };
        [thorax, abdomen]
    }
}
