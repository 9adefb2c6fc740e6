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

use danaus_aero::body::{BodyMotion, InsectBodies};
use danaus_aero::{AeroError, BodyAeroOptions};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;

use super::TermInstant;

/// The body names in the outputs, in the order of [`HeldBodies::instant`].
pub const BODY_NAMES: [&str; 2] = ["thorax", "abdomen"];

/// The two bodies of a held insect ([`InsectBodies`], the same as in free flight) and the
/// abdomen's joint motion.
pub struct HeldBodies<'a> {
    bodies: InsectBodies,
    abdomen_motion: Box<dyn Fn(f64) -> AttitudeMotion + Send + Sync + 'a>,
}

impl std::fmt::Debug for HeldBodies<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeldBodies")
            .field("bodies", &self.bodies)
            .finish_non_exhaustive()
    }
}

impl<'a> HeldBodies<'a> {
    /// The thorax and abdomen of `insect` on `kinematics`' abdomen law, in the insect's
    /// air with the viscosity of `options`.
    ///
    /// # Errors
    /// [`AeroError`] for a body or viscosity the aerodynamics refuses.
    pub fn new(
        insect: &Insect,
        kinematics: &'a FlightKinematics,
        options: &BodyAeroOptions,
    ) -> Result<Self, AeroError> {
        Ok(Self {
            bodies: InsectBodies::new(insect, options)?,
            abdomen_motion: Box::new(move |t| kinematics.abdomen(t)),
        })
    }

    /// The loads of the thorax and the abdomen at `t` for the held attitude `r`, velocity
    /// `velocity` and wind `wind` (`F_I`), in SI units (see the module documentation).
    pub fn instant(&self, r: &Mat3, velocity: &Vec3, wind: &Vec3, t: f64) -> [TermInstant; 2] {
        let a = (self.abdomen_motion)(t);
        let motion = BodyMotion {
            attitude: *r,
            velocity: *velocity,
            angular_velocity: Vec3::zeros(),
            abdomen_attitude: a.attitude,
            abdomen_angular_velocity: a.angular_velocity,
        };
        let loads = self.bodies.loads(&motion, wind);
        [loads.thorax, loads.abdomen].map(|b| TermInstant {
            force_body: b.force_body,
            moment_body: b.moment_body,
            power: b.power_to_air,
        })
    }
}
