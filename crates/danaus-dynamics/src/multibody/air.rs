//! The air beyond the paper's wing loads on the one-pair [`Multibody`]: the thorax's and
//! abdomen's own loads (`danaus_aero::body`, the same kinematics of the loads as the linked
//! body's) and the wing pair's induced velocity, which the blade elements see added to
//! the wind.
//!
//! - The abdomen's load enters eq. (52) as the abdomen's `[F_A, M_A]` (force in `F_A`,
//!   moment about its joint): the slot the paper leaves empty. It reaches the thorax rows,
//!   the abdomen's rows and so the joint torque of (61), and the aerodynamic power.
//! - The thorax's load enters the thorax rows: `R F` and the moment about the thorax mass
//!   centre.
//! - The induced velocity `v_i` is fixed in `F_B`: the wings see `wind + R v_i`; the bodies
//!   see the free stream only ([`InsectBodies::loads`]).
//!
//! Neither depends on the accelerations, so they join the known side of every solve.

use danaus_aero::body::{BodyMotion, InsectBodies, InsectBodyLoads};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;

use super::{Loads, Multibody};
use crate::config::{Configuration, Link, Vec15, Velocity};
use crate::error::DynamicsError;
use crate::forces::{BodyLoad, aerodynamic_force};
use crate::options::DynamicsOptions;

impl Multibody {
    /// The model of `insect` flying `kinematics` with `options`, everything the options
    /// ask for that a one-pair model carries: the wing model's options resolved against
    /// the first pair's wing at its Reynolds number on `kinematics`
    /// ([`crate::pair_models`]; [`Multibody::new`] takes the options as given) and, with
    /// `aero.body.enabled`, the bodies' own loads. What the analyses build their model
    /// with.
    ///
    /// # Errors
    /// As [`Multibody::new`]; [`DynamicsError::InvalidOption`] naming `aero.induced.enabled`
    /// with the induced flow on (the wake is a state of the flight that this model does
    /// not integrate; [`Multibody::with_induced_flow`] holds a given one).
    pub fn for_flight(
        insect: &Insect,
        kinematics: &FlightKinematics,
        options: DynamicsOptions,
    ) -> Result<Self, DynamicsError> {
        if !options.aerodynamics {
            return Self::new(insect, options);
        }
        if options.aero.induced.enabled {
            return Err(DynamicsError::InvalidOption {
                field: "aero.induced.enabled".into(),
                reason: "the multibody model does not integrate the wake (a state of the \
                         flight); the linked body's free flight carries it"
                    .into(),
            });
        }
        let mut models =
            crate::pair_models(insect, std::slice::from_ref(kinematics), &options.aero)?;
        let body = Self::from_parts(insect.mass_model(), Some(models.swap_remove(0)), options)?;
        if !body.options.aero.body.enabled {
            return Ok(body);
        }
        let bodies = InsectBodies::new(insect, &body.options.aero.body)?;
        Ok(body.with_body_aerodynamics(bodies))
    }

    /// [`Self::for_flight`] with the induced flow on (`aero.induced.enabled`, the
    /// `extended` profile), its wing pair's induced velocity held at `induced` (`F_B`,
    /// m/s; [`Self::with_induced_flow`]): the wake is a state of the flight that this
    /// model does not integrate, so the caller chooses what it holds (the start's momentum
    /// solution, [`crate::wake::Wake::start`], or a trim's fixed point) and updates it
    /// between wingbeats when it flies one ([`crate::run::run`] with a [`crate::wake::Wake`]).
    /// With `aero.induced.enabled` false or aerodynamics off this is [`Self::for_flight`]
    /// with `induced` held (zero reproduces it bit for bit). Models (57), (62), (63).
    ///
    /// # Errors
    /// As [`Self::for_flight`]; [`DynamicsError::InvalidOption`] naming `induced_flow` for
    /// a non-finite velocity.
    pub fn for_flight_in_wake(
        insect: &Insect,
        kinematics: &FlightKinematics,
        options: DynamicsOptions,
        induced: Vec3,
    ) -> Result<Self, DynamicsError> {
        let mut without = options.clone();
        without.aero.induced.enabled = false;
        let mut body = Self::for_flight(insect, kinematics, without)?;
        body.options.aero.induced.enabled = options.aero.induced.enabled;
        body.with_induced_flow(induced)
    }

    /// The model with the thorax's and abdomen's own aerodynamic loads (module
    /// documentation); no effect with aerodynamics off.
    pub fn with_body_aerodynamics(mut self, bodies: InsectBodies) -> Self {
        if self.aero.is_some() {
            self.bodies = Some(bodies);
        }
        self
    }

    /// The model whose wings see the induced velocity `induced` (`F_B`, m/s) added to the
    /// wind (module documentation).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidOption`] naming `induced_flow` for a non-finite velocity.
    pub fn with_induced_flow(mut self, induced: Vec3) -> Result<Self, DynamicsError> {
        if !induced.iter().all(|x| x.is_finite()) {
            return Err(DynamicsError::InvalidOption {
                field: "induced_flow".into(),
                reason: "not finite".into(),
            });
        }
        self.induced = Some(induced);
        Ok(self)
    }

    /// The induced velocity (`F_B`), when set.
    pub fn induced_flow(&self) -> Option<Vec3> {
        self.induced
    }

    /// `true` when the thorax and abdomen carry their own loads.
    pub fn has_body_aerodynamics(&self) -> bool {
        self.bodies.is_some()
    }

    /// The air velocity (`F_I`) the blade elements see at the configuration `g`.
    #[inline]
    pub(super) fn wing_wind(&self, g: &Configuration) -> Vec3 {
        match &self.induced {
            Some(v) => self.wind + g.r * v,
            None => self.wind,
        }
    }

    /// Both bodies' own loads at `(g, xi)` ([`InsectBodyLoads::ZERO`] without body
    /// aerodynamics).
    pub fn body_part_loads(&self, g: &Configuration, xi: &Velocity) -> InsectBodyLoads {
        let Some(bodies) = &self.bodies else {
            return InsectBodyLoads::ZERO;
        };
        let m = BodyMotion {
            attitude: g.r,
            velocity: xi.x_dot,
            angular_velocity: xi.omega,
            abdomen_attitude: *g.q(Link::Abdomen),
            abdomen_angular_velocity: *xi.omega_link(Link::Abdomen),
        };
        bodies.loads(&m, &self.wind)
    }

    /// `loads` with the bodies' own loads put in (the abdomen's slot and the thorax's).
    #[inline]
    pub(super) fn add_body_loads(&self, g: &Configuration, xi: &Velocity, loads: &mut Loads) {
        if self.bodies.is_none() {
            return;
        }
        let b = self.body_part_loads(g, xi);
        loads.bodies[Link::Abdomen.index()] = BodyLoad {
            force: b.abdomen.own.force,
            moment: b.abdomen.moment_hinge,
        };
        loads.thorax = BodyLoad {
            force: b.thorax.force_body,
            moment: b.thorax.moment_body,
        };
    }

    /// The generalised force of the bodies' own loads alone (zero without them).
    #[inline]
    pub(super) fn body_force(&self, g: &Configuration, xi: &Velocity) -> Vec15 {
        let mut loads = Loads::zero();
        self.add_body_loads(g, xi, &mut loads);
        self.loads_force(g, &loads)
    }

    /// `f_a` of eq. (52) for `loads`, with the thorax's own load on the thorax rows.
    #[inline]
    pub(super) fn loads_force(&self, g: &Configuration, loads: &Loads) -> Vec15 {
        let mut f = aerodynamic_force(&self.mass, g, &loads.bodies);
        if self.bodies.is_some() {
            let force = g.r * loads.thorax.force;
            for k in 0..3 {
                f[k] += force[k];
                f[3 + k] += loads.thorax.moment[k];
            }
        }
        f
    }
}
