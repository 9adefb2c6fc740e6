//! Wing pairs beyond the first: hind wings (or any number of further mirror pairs), each
//! with its own planform, mass and hinge in the body frame (not in the paper, whose
//! Monarch has one pair, fore- and hindwing together; section V.A's thin-plate formulas
//! apply to every wing).

use serde::{Deserialize, Serialize};

use super::{Insect, WingMassCentre};
use crate::error::{finite, positive};
use crate::mass::RigidLink;
use crate::planform::{PlanformSpec, WingPlanform};
use crate::{MorphologyError, Vec3};

/// A further mirror pair of wings as stored in TOML (`[[wing_pairs]]`): the right wing; the
/// left is its mirror in the `b_x`-`b_z` plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingPairSpec {
    /// The pair's name (`hind`, ...): lower-case letters, digits and `_`, unique, not
    /// `wing` (the first pair's). Outputs name its wings `<name>_right`, `<name>_left`.
    pub name: String,
    /// Mass of one wing of the pair (kg).
    pub mass: f64,
    /// The right wing's hinge in F_B (m), `y >= 0`.
    pub root: [f64; 3],
    /// The spanwise mass centre choice (default `"thin-plate"`).
    #[serde(default, skip_serializing_if = "WingMassCentre::is_thin_plate")]
    pub mass_centre: WingMassCentre,
    /// The planform.
    pub planform: PlanformSpec,
    /// This pair's own aerodynamic options (TOML `[wing_pairs.aero]`), read by the
    /// aerodynamics layer over the insect's (`danaus_aero::AeroOptions::for_pair`): pitch
    /// axis, coefficients, nodes, twist, ... of this pair only. Omitted: the insect's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<toml::Table>,
}

/// A validated further pair.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ExtraPair {
    name: String,
    mass: f64,
    root: Vec3,
    mass_centre: WingMassCentre,
    planform: WingPlanform,
    aero: Option<toml::Table>,
}

impl ExtraPair {
    pub(super) fn to_spec(&self) -> WingPairSpec {
        WingPairSpec {
            name: self.name.clone(),
            mass: self.mass,
            root: self.root.into(),
            mass_centre: self.mass_centre,
            planform: self.planform.spec().clone(),
            aero: self.aero.clone(),
        }
    }
}

/// One mirror pair of wings of an [`Insect`], as the other layers use it.
#[derive(Debug, Clone, PartialEq)]
pub struct WingPair {
    /// `wing` for the first pair (the `[wing]` table), else the `[[wing_pairs]]` name.
    pub name: String,
    /// The right wing's planform (the left is its mirror).
    pub planform: WingPlanform,
    /// The right wing as a rigid link: mass, hinge `mu_R`, thin-plate mass centre and
    /// inertia about the hinge (section V.A).
    pub right: RigidLink,
    /// The left wing, the mirror of the right (section V.A with erratum 2).
    pub left: RigidLink,
    /// The pair's own `aero` table (`[[wing_pairs]]` entries only; `None` for the first
    /// pair, whose options are the insect's `[aero]`).
    pub aero: Option<toml::Table>,
}

/// The hinge of a right wing: finite and on the right side (`y >= 0`).
pub(super) fn check_root(field: &str, r: [f64; 3]) -> Result<Vec3, MorphologyError> {
    for (k, v) in r.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *v)?;
    }
    if r[1] < 0.0 {
        return Err(MorphologyError::OutOfRange {
            field: format!("{field}[1]"),
            value: r[1],
            reason: "the right wing's hinge must lie on the right side, y >= 0".into(),
        });
    }
    Ok(Vec3::from(r))
}

/// Validates the `[[wing_pairs]]` of a description; errors name `wing_pairs[k].<key>`.
pub(super) fn extra_pairs(specs: &[WingPairSpec]) -> Result<Vec<ExtraPair>, MorphologyError> {
    let mut out: Vec<ExtraPair> = Vec::with_capacity(specs.len());
    for (k, p) in specs.iter().enumerate() {
        let field = |key: &str| format!("wing_pairs[{k}].{key}");
        let valid = !p.name.is_empty()
            && p.name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !valid || p.name == "wing" || out.iter().any(|q| q.name == p.name) {
            return Err(MorphologyError::Section {
                section: field("name"),
                message: format!(
                    "`{}` must be non-empty lower-case letters, digits or `_`, unique and not \
                     `wing`",
                    p.name
                ),
            });
        }
        positive(&field("mass"), p.mass)?;
        let root = check_root(&field("root"), p.root)?;
        let planform =
            WingPlanform::from_spec(&p.planform).map_err(|e| e.in_field(&field("planform")))?;
        out.push(ExtraPair {
            name: p.name.clone(),
            mass: p.mass,
            root,
            mass_centre: p.mass_centre,
            planform,
            aero: p.aero.clone(),
        });
    }
    Ok(out)
}

/// The thin-plate link of a right wing (section V.A, eqs. 43-44).
pub(super) fn plate_link(
    planform: &WingPlanform,
    mass: f64,
    root: Vec3,
    choice: WingMassCentre,
) -> RigidLink {
    let mut centre_of_mass = planform.plate_mass_centre();
    if choice == WingMassCentre::Table1 {
        centre_of_mass.y *= 0.5;
    }
    RigidLink {
        mass,
        joint: root,
        centre_of_mass,
        inertia: planform.plate_inertia(mass),
    }
}

impl Insect {
    /// Every mirror pair of wings, the first (`wing`, the paper's pair) first. The mass
    /// model of the equations of motion ([`Insect::mass_model`]) holds the first pair only.
    pub fn wing_pairs(&self) -> Vec<WingPair> {
        let first = self.right_wing();
        let mut out = vec![WingPair {
            name: "wing".into(),
            planform: self.wing.clone(),
            right: first,
            left: first.mirrored(),
            aero: None,
        }];
        for p in &self.pairs {
            let right = plate_link(&p.planform, p.mass, p.root, p.mass_centre)
                .with_centroidal_inertia_scaled(self.inertia_scale);
            out.push(WingPair {
                name: p.name.clone(),
                planform: p.planform.clone(),
                right,
                left: right.mirrored(),
                aero: p.aero.clone(),
            });
        }
        out
    }

    /// The number of mirror pairs of wings (1 for the Monarch).
    pub fn wing_pair_count(&self) -> usize {
        1 + self.pairs.len()
    }

    /// The mass of the whole insect, every wing included (kg); for one pair it equals
    /// [`crate::MassModel::total_mass`] (eq. 50).
    pub fn total_mass(&self) -> f64 {
        self.mass_model().total_mass() + self.pairs.iter().map(|p| 2.0 * p.mass).sum::<f64>()
    }
}
