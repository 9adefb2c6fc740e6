//! The air beyond the paper on a [`LinkedBody`]: the thorax's and abdomen's own loads
//! ([`danaus_aero::body`]) and the wings' induced flow ([`danaus_aero::induced`]).
//!
//! - Bodies: with [`LinkedBody::with_body_aerodynamics`] the thorax's load (about its mass
//!   centre) and the abdomen's (carried by the abdomen link) enter the thorax rows of (57)
//!   beside the wings' `f_a` (52), and the outputs report them apart. The slender-body
//!   loads depend on velocities only, so the acceleration coupling is unchanged.
//! - Induced flow: with [`LinkedBody::with_induced_flow`] every blade element of wing
//!   model `j` sees the air moving at `wind + R v_j`, `v_j` the induced velocity of its
//!   pair, constant in `F_B` (the disc turns with the thorax). It is the momentum solution
//!   the caller found, held over the run: a frozen wake, not a wake state (see
//!   `docs/aerodynamics.md`).

use danaus_aero::body::{BodyMotion, BodyPartLoad, InsectBodies, InsectBodyLoads};
use danaus_aero::coefficients::{mean_tip_speed, wing_reynolds_number};
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, WingSide};
use danaus_morphology::Insect;

use super::{LinkedBody, ThoraxMotion};
use crate::error::DynamicsError;

/// Instants per wingbeat over which [`pair_reynolds_numbers`] takes the stroke amplitude.
pub const AMPLITUDE_SAMPLES: usize = 256;

/// The Reynolds number of each wing pair of `insect` on its kinematics, `Re = 2 Phi f R
/// c_bar / nu` (Ellington 1984: the mean wingtip speed over the mean chord), `Phi` the
/// peak-to-peak flapping angle of the pair's right wing over one wingbeat from `t = 0`
/// (`AMPLITUDE_SAMPLES` instants) and `nu` the kinematic viscosity: what
/// [`danaus_aero::AeroOptions::resolved_for_wing`] takes for the first-principles
/// coefficients.
pub fn pair_reynolds_numbers(
    insect: &Insect,
    pair_kinematics: &[FlightKinematics],
    nu: f64,
) -> Vec<f64> {
    insect
        .wing_pairs()
        .iter()
        .zip(pair_kinematics)
        .map(|(pair, k)| {
            let (lo, hi) = (0..AMPLITUDE_SAMPLES)
                .map(|i| {
                    let t = k.period() * i as f64 / AMPLITUDE_SAMPLES as f64;
                    k.wing_angles(WingSide::Right, t)[0].phi
                })
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p), b.max(p))
                });
            let speed = mean_tip_speed(pair.planform.span(), hi - lo, k.frequency());
            wing_reynolds_number(&pair.planform, speed, nu)
        })
        .collect()
}

impl LinkedBody {
    /// The body with the thorax's and abdomen's own aerodynamic loads (module
    /// documentation); no effect with aerodynamics off.
    pub fn with_body_aerodynamics(mut self, bodies: InsectBodies) -> Self {
        if self.options.aerodynamics {
            self.bodies = Some(bodies);
        }
        self
    }

    /// The body whose wing model `j` sees the induced velocity `induced[j]` (`F_B`, m/s)
    /// added to the wind (module documentation).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidOption`] naming `induced_flow` for a count that is not the
    /// number of wing models or a non-finite velocity.
    pub fn with_induced_flow(mut self, induced: Vec<Vec3>) -> Result<Self, DynamicsError> {
        if induced.len() != self.aero.len() {
            return Err(DynamicsError::InvalidOption {
                field: "induced_flow".into(),
                reason: format!(
                    "{} induced velocities for {} wing models",
                    induced.len(),
                    self.aero.len()
                ),
            });
        }
        if let Some(j) = induced
            .iter()
            .position(|v| !v.iter().all(|x| x.is_finite()))
        {
            return Err(DynamicsError::InvalidOption {
                field: format!("induced_flow[{j}]"),
                reason: "not finite".into(),
            });
        }
        self.induced = Some(induced);
        Ok(self)
    }

    /// The induced velocity of each wing model (`F_B`), when set.
    pub fn induced_flow(&self) -> Option<&[Vec3]> {
        self.induced.as_deref()
    }

    /// `true` when the thorax and abdomen carry their own loads.
    pub fn has_body_aerodynamics(&self) -> bool {
        self.bodies.is_some()
    }

    /// The air velocity (`F_I`) the blade elements of wing model `j` see at thorax
    /// attitude `r`.
    #[inline]
    pub(in crate::prescribed_links) fn wing_wind(&self, j: usize, r: &Mat3) -> Vec3 {
        match &self.induced {
            Some(v) => self.wind + r * v[j],
            None => self.wind,
        }
    }

    /// What the bodies' loads depend on: the thorax at `s`, the abdomen on `abdomen`.
    #[inline]
    fn body_motion(s: &ThoraxMotion, abdomen: &AttitudeMotion) -> BodyMotion {
        BodyMotion {
            attitude: s.r,
            velocity: s.x_dot,
            angular_velocity: s.omega,
            abdomen_attitude: abdomen.attitude,
            abdomen_angular_velocity: abdomen.angular_velocity,
        }
    }

    /// The abdomen's own load when link `i` is the abdomen and the bodies carry loads.
    #[inline]
    pub(in crate::prescribed_links) fn abdomen_body_load(
        &self,
        i: usize,
        s: &ThoraxMotion,
        abdomen: &AttitudeMotion,
    ) -> Option<BodyPartLoad> {
        if Some(i) != self.abdomen_link {
            return None;
        }
        let bodies = self.bodies.as_ref()?;
        Some(bodies.abdomen_load(&Self::body_motion(s, abdomen), &self.wind))
    }

    /// The thorax's own load at `s`, when the bodies carry loads.
    #[inline]
    pub(in crate::prescribed_links) fn thorax_body_load(
        &self,
        s: &ThoraxMotion,
    ) -> Option<BodyPartLoad> {
        let bodies = self.bodies.as_ref()?;
        let m = BodyMotion {
            attitude: s.r,
            velocity: s.x_dot,
            angular_velocity: s.omega,
            ..BodyMotion::at_rest()
        };
        Some(bodies.thorax_load(&m, &self.wind))
    }

    /// Both bodies' loads at `t` for the thorax at `s` ([`InsectBodyLoads::ZERO`] without
    /// body aerodynamics).
    pub fn body_loads(&self, t: f64, s: &ThoraxMotion) -> InsectBodyLoads {
        InsectBodyLoads {
            thorax: self.thorax_body_load(s).unwrap_or(BodyPartLoad::ZERO),
            abdomen: self
                .abdomen_link
                .and_then(|a| self.abdomen_body_load(a, s, &self.link_motion(a, t)))
                .unwrap_or(BodyPartLoad::ZERO),
        }
    }
}
