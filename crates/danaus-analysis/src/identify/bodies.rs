//! The bodies of model (63) at the parameters of an identification that need a body of
//! their own ([`ModelVariants`]): the wings' mass centre moved, the added mass scaled, the
//! bodies' own drag on or off.

use std::sync::{Arc, Mutex};

use danaus_aero::body::InsectBodies;
use danaus_dynamics::Multibody;
use danaus_dynamics::integrate::RhsError;
use danaus_kinematics::FlightKinematics;
use danaus_morphology::{Insect, MassModel, mass::parallel_axis};

/// The lower bound of the added-mass scale (see [`ModelVariants`]): the scale is realised
/// through the air density of the wing model, which must stay positive.
pub const ADDED_MASS_LOWER_BOUND: f64 = 0.1;

/// `mass` with the right wing's mass centre `nu_R` (eq. 43) moved by `delta` (m) along
/// `e2` of `F_R` (the span) and the left wing's by `-delta e2` of `F_L` (its mirror), each
/// wing's inertia about its own mass centre kept (eq. 44 by the parallel-axis theorem):
/// the body the parameter `wing_mass_centre` flies, and the scenario key
/// `wing_mass_centre_offset_m`. `delta = 0` is `mass` bit for bit.
pub fn moved_wing_mass_centres(mass: &MassModel, delta: f64) -> MassModel {
    let mut m = *mass;
    if delta == 0.0 {
        return m;
    }
    for (link, sign) in [(&mut m.right_wing, 1.0), (&mut m.left_wing, -1.0)] {
        let about_centre = link.inertia_about_mass_centre();
        link.centre_of_mass.y += sign * delta;
        link.inertia = about_centre + parallel_axis(link.mass, &link.centre_of_mass);
    }
    m
}

/// The bodies of model (63) that the parameters `wing_mass_centre`, `added_mass` and
/// `body_drag` of [`super::ScaledThorax`] fly, built from the flight's own body and kept
/// (the variational equations visit each parameter at `p` and `p +- h`).
///
/// - **Wing mass centre** `delta` (m): the right wing's `nu_R` (eq. 43) moved by `delta`
///   along `e2` of `F_R` (the span), the left wing's by its mirror, each wing's inertia
///   about its own mass centre kept (eq. 44 by the parallel-axis theorem,
///   [`Self::mass_model`]). The mass matrix of (63) holds `nu_i` in its coupling of the
///   thorax translation to the wings, so each value is a body of its own
///   ([`Multibody::with_mass_model`]).
/// - **Added-mass scale** `s`: every blade-element force of the quasi-steady model is
///   proportional to the air density `rho` (eqs. 18-38: the translational, rotational,
///   added-mass and rotational-drag terms alike), and the lift, drag and rotational
///   coefficients carry their own scales (`CoefficientScales`). The wing model built at
///   the density `s rho`, with the lift, drag and rotational scales divided by `s` and the
///   rotational-drag coefficient divided by `s`, is therefore the model with the added mass
///   (and only it) multiplied by `s`, to round-off. The Reynolds number that resolves the
///   wing model's options is held at the flight's (the kinematic viscosity fixed), and the
///   bodies' own loads are built at the true density. `s = 1` is the body itself, bit for
///   bit.
/// - **Body drag scale** `b`: the thorax's and abdomen's loads (`danaus_aero::body`) are
///   cross-flow drag and skin friction, each proportional to its drag coefficient, so `b`
///   multiplies both loads. They do not depend on the accelerations and join the known side
///   of the solve of (63), whose acceleration is therefore affine in them:
///   `x_ddot(b) = x_ddot_0 + b (x_ddot_1 - x_ddot_0)` exactly, `x_ddot_1` the flight with
///   the bodies' loads and `x_ddot_0` without ([`Self::body`] with `bodies = false`).
///
/// [`Self::new`] knows the body only: it carries the mass-centre offset. The added mass
/// and the body drag need the insect and the kinematics the body was built from
/// ([`Self::with_source`]).
#[derive(Debug)]
pub struct ModelVariants {
    mass: MassModel,
    base: Multibody,
    source: Option<(Insect, FlightKinematics)>,
    cache: Mutex<Vec<(Key, Arc<Multibody>)>>,
}

/// A body: the mass-centre offset and the added-mass scale (bits), with the bodies' loads.
type Key = (u64, u64, bool);

/// How many bodies [`ModelVariants`] keeps: every combination the variational equations
/// visit at one iterate with the three parameters free (with and without the bodies'
/// loads).
const CACHE: usize = 16;

impl ModelVariants {
    /// The bodies like `body` (everything but the wings' mass centres:
    /// [`Multibody::with_mass_model`]); the added mass and the body drag need
    /// [`Self::with_source`].
    pub fn new(body: &Multibody) -> Self {
        Self {
            mass: *body.mass_model(),
            base: body.clone(),
            source: None,
            cache: Mutex::new(Vec::new()),
        }
    }

    /// The same, knowing the insect and the kinematics `body` was built from with
    /// [`Multibody::for_flight`] (its options are `body`'s): the added-mass scale and the
    /// body drag scale can then be flown too.
    pub fn with_source(mut self, insect: &Insect, kinematics: &FlightKinematics) -> Self {
        self.source = Some((insect.clone(), kinematics.clone()));
        self
    }

    /// `true` when the added-mass and body drag scales can be flown ([`Self::with_source`]).
    pub fn has_source(&self) -> bool {
        self.source.is_some()
    }

    /// The mass model with the right wing's mass centre `nu_R` moved by `delta` along
    /// `e2` of `F_R` (the span) and the left wing's by `-delta e2` of `F_L` (its mirror),
    /// each wing's inertia about its own mass centre kept (eq. 44 by the parallel-axis
    /// theorem).
    pub fn mass_model(&self, delta: f64) -> MassModel {
        moved_wing_mass_centres(&self.mass, delta)
    }

    /// The body at the mass-centre offset `delta`, the added-mass scale `added_mass`, with
    /// or without the bodies' own loads (built once, then from the cache; the flight's own
    /// body when nothing differs).
    ///
    /// # Errors
    /// A scale other than 1 or the bodies' loads removed without [`Self::with_source`]; the
    /// errors of building the body.
    pub fn body(
        &self,
        delta: f64,
        added_mass: f64,
        bodies: bool,
    ) -> Result<Arc<Multibody>, RhsError> {
        let bodies = bodies && self.base.has_body_aerodynamics();
        let key = (delta.to_bits(), added_mass.to_bits(), bodies);
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, b)) = cache.iter().find(|(k, _)| *k == key) {
            return Ok(b.clone());
        }
        let rebuilt = added_mass != 1.0 || bodies != self.base.has_body_aerodynamics();
        let body = if rebuilt {
            self.rebuilt(added_mass, bodies)?
        } else {
            self.base.clone()
        };
        let body = Arc::new(if delta == 0.0 {
            body
        } else {
            body.with_mass_model(self.mass_model(delta))
        });
        if cache.len() >= CACHE {
            cache.remove(0);
        }
        cache.push((key, body.clone()));
        Ok(body)
    }

    /// The flight's body rebuilt with its wing model at the density `added_mass rho` (the
    /// Reynolds number and the rotational drag held, see the type's documentation), the
    /// bodies' own loads at the true density when `bodies`, the induced flow and the mass
    /// model kept.
    fn rebuilt(&self, added_mass: f64, bodies: bool) -> Result<Multibody, RhsError> {
        let Some((insect, kinematics)) = &self.source else {
            return Err(RhsError::msg(
                "the added-mass and body drag scales need the insect the body was built from \
                 (ModelVariants::with_source)",
            ));
        };
        if !(added_mass.is_finite() && added_mass > 0.0) {
            return Err(RhsError::msg(format!(
                "added-mass scale {added_mass} must be positive"
            )));
        }
        let build = |e: danaus_dynamics::DynamicsError| RhsError::wrap("rebuilding the body", e);
        let mut scaled = insect.clone();
        scaled.air_density *= added_mass;
        let mut options = self.base.options().clone();
        let body_options = options.aero.body;
        options.aero.body.kinematic_viscosity = Some(body_options.kinematic_viscosity_for(insect));
        options.aero.body.enabled = false;
        options.aero.rotational_drag_coefficient /= added_mass;
        let mut body = Multibody::for_flight(&scaled, kinematics, options).map_err(build)?;
        if bodies {
            let own = InsectBodies::new(insect, &body_options)
                .map_err(|e| RhsError::wrap("the bodies' loads", e))?;
            body = body.with_body_aerodynamics(own);
        }
        if let Some(v) = self.base.induced_flow() {
            body = body.with_induced_flow(v).map_err(build)?;
        }
        Ok(body.with_mass_model(self.mass))
    }
}
