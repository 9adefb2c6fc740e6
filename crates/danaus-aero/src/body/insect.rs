//! The two bodies of an insect, thorax and abdomen, moving with the thorax state and the
//! abdomen's joint motion: one place for the kinematics of their loads, used by the
//! tethered loads and by the equations of motion alike.

use danaus_lie::{Mat3, Vec3};
use danaus_morphology::Insect;

use super::{BodyAeroOptions, BodyLoad, SlenderBody};
use crate::AeroError;

/// The thorax and the abdomen of an insect as slender bodies, with the air they fly in.
///
/// - The thorax is the cylinder along `b_x` centred at the thorax mass centre (the origin
///   of `F_B`); it moves at `x_dot` (`F_I`) and turns at `Omega` (`F_B`).
/// - The abdomen is the cylinder along `a_x` hanging from the joint `mu_A`, centred at
///   `c_A = mu_A + Q_A (-h_A / 2, 0, 0)` in `F_B`, turning at `Q_A^T Omega + Omega_A` in
///   its own frame (eq. 9 for its joint motion).
///
/// ```
/// use danaus_aero::body::{BodyMotion, InsectBodies};
/// use danaus_aero::{BodyAeroOptions, Mat3, Vec3};
/// use danaus_morphology::Insect;
/// let bodies = InsectBodies::new(&Insect::monarch(), &BodyAeroOptions::default())?;
/// let mut motion = BodyMotion::at_rest();
/// motion.velocity = Vec3::new(1.0, 0.0, 0.0); // flying forward, abdomen in line
/// let loads = bodies.loads(&motion, &Vec3::zeros());
/// assert!(loads.thorax.force_body.x < 0.0 && loads.abdomen.force_body.x < 0.0); // drag
/// assert!(loads.thorax.power_to_air > 0.0);
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsectBodies {
    /// The thorax (head included), [`SlenderBody::thorax`].
    pub thorax: SlenderBody,
    /// The abdomen, [`SlenderBody::abdomen`].
    pub abdomen: SlenderBody,
    /// The abdomen joint `mu_A` in `F_B`.
    pub abdomen_joint: Vec3,
    /// Air density `rho` (kg/m^3).
    pub air_density: f64,
    /// Kinematic viscosity `nu` (m^2/s), [`BodyAeroOptions::kinematic_viscosity_for`].
    pub kinematic_viscosity: f64,
}

/// What the bodies' loads depend on at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Thorax attitude `R` (`F_B -> F_I`).
    pub attitude: Mat3,
    /// Thorax velocity `x_dot` (`F_I`, m/s).
    pub velocity: Vec3,
    /// Thorax angular velocity `Omega` (`F_B`, rad/s).
    pub angular_velocity: Vec3,
    /// Abdomen attitude relative to the thorax `Q_A`.
    pub abdomen_attitude: Mat3,
    /// Abdomen angular velocity relative to the thorax `Omega_A` (`F_A`, rad/s).
    pub abdomen_angular_velocity: Vec3,
}

impl BodyMotion {
    /// Everything at rest, every attitude the identity.
    pub fn at_rest() -> Self {
        Self {
            attitude: Mat3::identity(),
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            abdomen_attitude: Mat3::identity(),
            abdomen_angular_velocity: Vec3::zeros(),
        }
    }
}

/// One body's load as the insect feels it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPartLoad {
    /// The load in the body's own frame, moment about its centre.
    pub own: BodyLoad,
    /// The force in `F_B` (N).
    pub force_body: Vec3,
    /// The moment about the thorax mass centre in `F_B` (N m).
    pub moment_body: Vec3,
    /// The moment about the abdomen joint in `F_A` (N m; the thorax's own moment for the
    /// thorax), what the joint torque of eq. (61) balances.
    pub moment_hinge: Vec3,
    /// The power the body gives to the air, `-(F . v_c + M . omega)` with `v_c` and
    /// `omega` the centre's velocity and the body's angular velocity relative to the
    /// ground (W): never negative when the air is still (module documentation of
    /// [`super`]).
    pub power_to_air: f64,
}

impl BodyPartLoad {
    /// No load.
    pub const ZERO: BodyPartLoad = BodyPartLoad {
        own: BodyLoad::ZERO,
        force_body: Vec3::new(0.0, 0.0, 0.0),
        moment_body: Vec3::new(0.0, 0.0, 0.0),
        moment_hinge: Vec3::new(0.0, 0.0, 0.0),
        power_to_air: 0.0,
    };
}

/// The loads of both bodies at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsectBodyLoads {
    /// The thorax's.
    pub thorax: BodyPartLoad,
    /// The abdomen's.
    pub abdomen: BodyPartLoad,
}

impl InsectBodyLoads {
    /// No load on either body.
    pub const ZERO: InsectBodyLoads = InsectBodyLoads {
        thorax: BodyPartLoad::ZERO,
        abdomen: BodyPartLoad::ZERO,
    };
}

impl InsectBodies {
    /// The bodies of `insect` in its air, the viscosity from `options`.
    ///
    /// # Errors
    /// [`AeroError::InvalidBody`] for a thorax or abdomen of non-positive size, or
    /// [`AeroError::InvalidOption`] for a bad viscosity.
    pub fn new(insect: &Insect, options: &BodyAeroOptions) -> Result<Self, AeroError> {
        options.validate()?;
        Ok(Self {
            thorax: SlenderBody::thorax(insect)?,
            abdomen: SlenderBody::abdomen(insect)?,
            abdomen_joint: insect.abdomen_joint(),
            air_density: insect.air_density,
            kinematic_viscosity: options.kinematic_viscosity_for(insect),
        })
    }

    /// Both loads for the motion `m` in the uniform `wind` (`F_I`, m/s). The bodies see
    /// the free stream only (the wings' induced flow is not added: the wake's path past
    /// the body is outside momentum theory). Never allocates.
    pub fn loads(&self, m: &BodyMotion, wind: &Vec3) -> InsectBodyLoads {
        InsectBodyLoads {
            thorax: self.thorax_load(m, wind),
            abdomen: self.abdomen_load(m, wind),
        }
    }

    /// The thorax's load of [`Self::loads`] (the abdomen's motion does not enter).
    pub fn thorax_load(&self, m: &BodyMotion, wind: &Vec3) -> BodyPartLoad {
        let w = &m.angular_velocity;
        let air_b = m.attitude.tr_mul(&(wind - m.velocity));
        let v_b = m.attitude.tr_mul(&m.velocity);
        let own = self
            .thorax
            .load_rotating(&air_b, w, self.air_density, self.kinematic_viscosity);
        BodyPartLoad {
            own,
            force_body: own.force,
            moment_body: own.moment,
            moment_hinge: own.moment,
            power_to_air: -(own.force.dot(&v_b) + own.moment.dot(w)),
        }
    }

    /// The abdomen's load of [`Self::loads`].
    pub fn abdomen_load(&self, m: &BodyMotion, wind: &Vec3) -> BodyPartLoad {
        let w = &m.angular_velocity;
        let air_b = m.attitude.tr_mul(&(wind - m.velocity));
        let v_b = m.attitude.tr_mul(&m.velocity);
        let q = &m.abdomen_attitude;
        let local = Vec3::new(-0.5 * self.abdomen.length, 0.0, 0.0);
        let centre = self.abdomen_joint + q * local;
        let spin = m.abdomen_angular_velocity.cross(&local);
        let omega_a = q.tr_mul(w) + m.abdomen_angular_velocity;
        // Velocities of the abdomen's centre in F_A: relative to the air, and to the ground.
        let air_a = q.tr_mul(&(air_b - w.cross(&centre))) - spin;
        let v_c = q.tr_mul(&(v_b + w.cross(&centre))) + spin;
        let own = self.abdomen.load_rotating(
            &air_a,
            &omega_a,
            self.air_density,
            self.kinematic_viscosity,
        );
        let force_body = q * own.force;
        BodyPartLoad {
            own,
            force_body,
            moment_body: centre.cross(&force_body) + q * own.moment,
            moment_hinge: own.moment + local.cross(&own.force),
            power_to_air: -(own.force.dot(&v_c) + own.moment.dot(&omega_a)),
        }
    }
}
