//! The construction of a [`LinkedBody`]: from its parts, validated link by link, or from
//! an insect's wing pairs and abdomen.

use danaus_aero::AeroOptions;

use super::*;

impl LinkedBody {
    /// The body from its parts: thorax mass `m_B` and inertia `J_B` (eq. 42), the gravity
    /// of the mass model (used when `options.gravity`), the links, the kinematics and the
    /// wing models they index. With `options.aerodynamics` false no wing carries a load.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidOption`] naming the link or quantity: invalid options, a
    /// non-positive or non-finite mass, a non-finite hinge, mass centre or inertia, a
    /// kinematics or wing-model index out of range, or a wing model on the abdomen.
    pub fn new(
        thorax_mass: f64,
        thorax_inertia: Mat3,
        gravity: f64,
        links: Vec<PrescribedLink>,
        kinematics: Vec<FlightKinematics>,
        aero: Vec<QuasiSteadyModel>,
        options: DynamicsOptions,
    ) -> Result<Self, DynamicsError> {
        options.validate()?;
        let bad = |field: String, reason: String| DynamicsError::InvalidOption { field, reason };
        if !(thorax_mass.is_finite() && thorax_mass > 0.0) {
            return Err(bad(
                "thorax.mass".into(),
                format!("{thorax_mass} is not > 0"),
            ));
        }
        if !thorax_inertia.iter().all(|v| v.is_finite()) || !gravity.is_finite() {
            return Err(bad(
                "thorax".into(),
                "inertia and gravity must be finite".into(),
            ));
        }
        for l in &links {
            let b = &l.body;
            let field = |k: &str| format!("links.{}.{k}", l.name);
            if !(b.mass.is_finite() && b.mass > 0.0) {
                return Err(bad(field("mass"), format!("{} is not > 0", b.mass)));
            }
            let finite = b.joint.iter().all(|v| v.is_finite())
                && b.centre_of_mass.iter().all(|v| v.is_finite())
                && b.inertia.iter().all(|v| v.is_finite());
            if !finite {
                return Err(bad(
                    field("body"),
                    "hinge, mass centre and inertia must be finite".into(),
                ));
            }
            if l.kinematics >= kinematics.len() {
                return Err(bad(
                    field("kinematics"),
                    format!(
                        "index {} but only {} kinematics given",
                        l.kinematics,
                        kinematics.len()
                    ),
                ));
            }
            match (l.aero, l.part) {
                (Some(_), Link::Abdomen) => {
                    return Err(bad(
                        field("aero"),
                        "the abdomen carries no wing model".into(),
                    ));
                }
                (Some(k), _) if k >= aero.len() => {
                    return Err(bad(
                        field("aero"),
                        format!("index {k} but only {} wing models given", aero.len()),
                    ));
                }
                _ => {}
            }
        }
        let total_mass = thorax_mass + links.iter().map(|l| l.body.mass).sum::<f64>();
        let abdomen_link = links.iter().position(|l| l.part == Link::Abdomen);
        Ok(Self {
            thorax_mass,
            thorax_inertia,
            centre_inertia: links
                .iter()
                .map(|l| l.body.inertia_about_mass_centre())
                .collect(),
            links,
            kinematics,
            aero: if options.aerodynamics {
                aero
            } else {
                Vec::new()
            },
            gravity: if options.gravity { gravity } else { 0.0 },
            wind: Vec3::from(options.wind),
            bodies: None,
            abdomen_link,
            induced: None,
            options,
            total_mass,
        })
    }

    /// The insect with every wing pair ([`Insect::wing_pairs`]) and the abdomen: pair `k`
    /// follows the wings of `pair_kinematics[k]` (its right and left wing laws), the abdomen
    /// follows `pair_kinematics[0]`; the wing models are
    /// [`QuasiSteadyModel::for_wing_pairs`] with `options.aero`. Links are named `right`,
    /// `left` (the first pair), `<pair>_right`, `<pair>_left`, then `abdomen`.
    ///
    /// ```
    /// use danaus_dynamics::{DynamicsOptions, LinkedBody};
    /// use danaus_kinematics::FlightKinematics;
    /// use danaus_morphology::Insect;
    /// let body = LinkedBody::from_insect(
    ///     &Insect::monarch(), vec![FlightKinematics::monarch_paper()], DynamicsOptions::default())?;
    /// assert_eq!(body.links().len(), 3); // one pair and the abdomen
    /// # Ok::<(), danaus_dynamics::DynamicsError>(())
    /// ```
    ///
    /// # Errors
    /// A kinematics count that is not the pair count, the errors of the wing models and of
    /// [`Self::new`].
    pub fn from_insect(
        insect: &Insect,
        pair_kinematics: Vec<FlightKinematics>,
        options: DynamicsOptions,
    ) -> Result<Self, DynamicsError> {
        let pairs = insect.wing_pairs();
        if pair_kinematics.len() != pairs.len() {
            return Err(DynamicsError::InvalidOption {
                field: "pair_kinematics".into(),
                reason: format!(
                    "{} kinematics for {} wing pairs",
                    pair_kinematics.len(),
                    pairs.len()
                ),
            });
        }
        let aero = if options.aerodynamics {
            pair_models(insect, &pair_kinematics, &options.aero)?
        } else {
            Vec::new()
        };
        let bodies = if options.aerodynamics && options.aero.body.enabled {
            Some(InsectBodies::new(insect, &options.aero.body)?)
        } else {
            None
        };
        let has_aero = options.aerodynamics;
        let mut links = Vec::with_capacity(2 * pairs.len() + 1);
        for (k, p) in pairs.iter().enumerate() {
            let prefix = if k == 0 {
                String::new()
            } else {
                format!("{}_", p.name)
            };
            for (side, body, part) in [
                ("right", p.right, Link::RightWing),
                ("left", p.left, Link::LeftWing),
            ] {
                links.push(PrescribedLink {
                    name: format!("{prefix}{side}"),
                    body,
                    kinematics: k,
                    part,
                    aero: has_aero.then_some(k),
                });
            }
        }
        let mass = insect.mass_model();
        links.push(PrescribedLink {
            name: "abdomen".into(),
            body: mass.abdomen,
            kinematics: 0,
            part: Link::Abdomen,
            aero: None,
        });
        let body = Self::new(
            mass.thorax_mass,
            mass.thorax_inertia,
            mass.gravity,
            links,
            pair_kinematics,
            aero,
            options,
        )?;
        Ok(match bodies {
            Some(b) => body.with_body_aerodynamics(b),
            None => body,
        })
    }
}

/// The wing models of every pair ([`QuasiSteadyModel::for_wing_pairs`]), each with the
/// options resolved against its own wing ([`AeroOptions::resolved_for_wing`], at the
/// pair's Reynolds number on its kinematics, [`pair_reynolds_numbers`]) when they hold
/// something to resolve: the models of [`LinkedBody::from_insect`], and of a
/// [`crate::Multibody`] built with [`crate::Multibody::from_parts`].
///
/// # Errors
/// The wing models' errors.
pub fn pair_models(
    insect: &Insect,
    pair_kinematics: &[FlightKinematics],
    options: &AeroOptions,
) -> Result<Vec<QuasiSteadyModel>, DynamicsError> {
    let nu = options.body.kinematic_viscosity_for(insect);
    let reynolds = pair_reynolds_numbers(insect, pair_kinematics, nu);
    pair_models_at(insect, &reynolds, options)
}

/// [`pair_models`] at given pair Reynolds numbers (those of [`pair_reynolds_numbers`], for
/// a caller that reports them too and so computes them once).
///
/// # Errors
/// The wing models' errors.
pub fn pair_models_at(
    insect: &Insect,
    reynolds: &[f64],
    options: &AeroOptions,
) -> Result<Vec<QuasiSteadyModel>, DynamicsError> {
    let pairs = insect.wing_pairs();
    let resolved: Vec<AeroOptions> = pairs
        .iter()
        .zip(reynolds)
        .map(|(p, &re)| options.resolved_for_wing(&p.planform, re))
        .collect();
    if resolved.iter().all(|o| o == options) {
        return Ok(QuasiSteadyModel::for_wing_pairs(insect, options)?);
    }
    // Pair k's model from its own resolved options (the per-pair `[wing_pairs.aero]`
    // tables apply over them as always).
    resolved
        .iter()
        .enumerate()
        .map(|(k, o)| Ok(QuasiSteadyModel::for_wing_pair(insect, k, o)?))
        .collect()
}
