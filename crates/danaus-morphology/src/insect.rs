//! The insect: body segments, wings, air and gravity; TOML load and save.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::positive;
use crate::mass::{
    MassModel, RigidLink, cylinder_inertia_about_centre, cylinder_inertia_about_end,
};
use crate::planform::{PlanformSpec, WingPlanform};
use crate::{MorphologyError, Vec3};

mod pairs;

use pairs::{ExtraPair, check_root};
pub use pairs::{WingPair, WingPairSpec};

/// The Monarch's description (paper Table 1 and the chord table of the reference facts).
const MONARCH_TOML: &str = include_str!("../monarch.toml");

/// A body segment modelled as a solid circular cylinder (the head/thorax or the abdomen,
/// section V.A).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Mass (kg).
    pub mass: f64,
    /// Length h along the body axis b_x (m).
    pub length: f64,
    /// Width (diameter) w (m).
    pub width: f64,
}

/// One wing as stored in TOML: its mass and planform (the right wing; the left is its
/// mirror).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingSpec {
    /// Mass of one wing m_R = m_L (kg), forewing and hindwing together.
    pub mass: f64,
    /// The planform.
    pub planform: PlanformSpec,
    /// Which spanwise mass centre `nu_Ry` the wing link gets (TOML key
    /// `wing.mass_centre`, default `"thin-plate"`; omitted from the TOML when default).
    #[serde(default, skip_serializing_if = "WingMassCentre::is_thin_plate")]
    pub mass_centre: WingMassCentre,
    /// The right wing's hinge `mu_R` in F_B (m), TOML key `wing.root`; default (omitted)
    /// `(0, w_B/2, 0)`, the thorax's side (section V.A). The left hinge is its mirror.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root: Option<[f64; 3]>,
}

/// The spanwise coordinate `nu_Ry` of the wing's mass centre (section V.A).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WingMassCentre {
    /// The uniform thin plate of section V.A's formula,
    /// `nu_Ry = (1/S) int_0^l (c_LE - c_TE) y dy = r~_1 l` (default; erratum 7).
    #[default]
    ThinPlate,
    /// Table 1's printed value, which the authors' simulations use: half the formula,
    /// `nu_Ry = r~_1 l / 2` (1.5176e-2 m for the Monarch). `nu_Rx` and the inertia `J_R`
    /// stay the thin plate's (Table 1's agree with the formulas).
    Table1,
}

impl WingMassCentre {
    fn is_thin_plate(&self) -> bool {
        *self == WingMassCentre::ThinPlate
    }
}

/// The TOML form of an [`Insect`]; unknown keys are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InsectSpec {
    /// A human-readable name.
    pub name: String,
    /// Air density rho (kg/m^3).
    pub air_density: f64,
    /// Dynamic viscosity of the air mu (Pa s), optional (TOML key `air_viscosity`; the
    /// paper's model does not use it; Reynolds numbers do).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_viscosity: Option<f64>,
    /// Gravitational acceleration g (m/s^2).
    pub gravity: f64,
    /// The reference length `R` of non-dimensional results (m), TOML key
    /// `reference_length`; default (omitted) the span of the first pair's wing
    /// ([`Insect::reference_length`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_length: Option<f64>,
    /// The head and thorax.
    pub thorax: Segment,
    /// The abdomen.
    pub abdomen: Segment,
    /// One wing (the right) of the first (fore) pair, the one the paper's models use.
    pub wing: WingSpec,
    /// Further mirror pairs of wings (hind wings, ...), TOML `[[wing_pairs]]`; empty (the
    /// default, omitted) for a two-winged insect such as the Monarch.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wing_pairs: Vec<WingPairSpec>,
    /// An optional `[aero]` table carried for the aerodynamics layer (a species' own
    /// coefficient model, pitching axis, ...). Morphology does not read it (it does not
    /// depend on the aerodynamics); [`Insect::aero_section`] hands it to whoever does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero: Option<toml::Table>,
    /// Every segment's inertia about its own mass centre times this (the thorax, the
    /// abdomen, each wing), the masses and mass centres kept: for an insect whose measured
    /// inertias differ from the cylinders' and thin plates' of section V.A, or a
    /// robustness study. TOML key `inertia_scale`, default (omitted) 1, within
    /// [`INERTIA_SCALE_RANGE`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_scale: Option<f64>,
}

/// The range of [`InsectSpec::inertia_scale`]: a factor of four either way (beyond it the
/// segments are not the cylinders and plates their shapes describe).
pub const INERTIA_SCALE_RANGE: (f64, f64) = (0.25, 4.0);

/// A flapping-wing insect: thorax, abdomen and a pair of mirror-image wings (and any
/// further pairs, [`Insect::wing_pairs`]), the air it flies in and gravity. Build it with [`Insect::monarch`], from TOML, or from an
/// [`InsectSpec`].
///
/// ```
/// use danaus_morphology::Insect;
/// let monarch = Insect::monarch();
/// // TOML round trip: the same insect back.
/// let back = Insect::from_toml_str(&monarch.to_toml_string())?;
/// assert_eq!(back, monarch);
/// // The wing root sits on the thorax's side, half its width out along b_y.
/// assert_eq!(monarch.right_wing_root().y, 0.5 * monarch.thorax_width());
/// # Ok::<(), danaus_morphology::MorphologyError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InsectSpec", into = "InsectSpec")]
pub struct Insect {
    /// A human-readable name.
    pub name: String,
    /// Air density rho (kg/m^3).
    pub air_density: f64,
    /// Gravitational acceleration g (m/s^2), along +e3 of the inertial (NED) frame.
    pub gravity: f64,
    air_viscosity: Option<f64>,
    reference_length: Option<f64>,
    aero: Option<toml::Table>,
    thorax: Segment,
    abdomen: Segment,
    wing_mass: f64,
    wing_mass_centre: WingMassCentre,
    wing: WingPlanform,
    wing_root: Option<Vec3>,
    pairs: Vec<ExtraPair>,
    inertia_scale: f64,
}

impl TryFrom<InsectSpec> for Insect {
    type Error = MorphologyError;
    fn try_from(spec: InsectSpec) -> Result<Self, Self::Error> {
        Insect::from_spec(&spec)
    }
}

impl From<Insect> for InsectSpec {
    fn from(insect: Insect) -> Self {
        insect.to_spec()
    }
}

fn check_segment(name: &str, s: &Segment) -> Result<(), MorphologyError> {
    positive(&format!("{name}.mass"), s.mass)?;
    positive(&format!("{name}.length"), s.length)?;
    positive(&format!("{name}.width"), s.width)?;
    Ok(())
}

impl Insect {
    /// The Monarch butterfly of the paper's Table 1, from the embedded `monarch.toml` of this crate
    /// (wing planform: sixth-order fits of the measured leading and trailing edges).
    pub fn monarch() -> Insect {
        // Parsed and fitted once per process. The embedded file is checked by the crate's
        // tests; failing here is a build defect, not a user-input error.
        static MONARCH: std::sync::OnceLock<Insect> = std::sync::OnceLock::new();
        MONARCH
            .get_or_init(|| {
                Insect::from_toml_str(MONARCH_TOML).expect("the embedded monarch.toml is valid")
            })
            .clone()
    }

    /// The embedded Monarch TOML text.
    pub fn monarch_toml() -> &'static str {
        MONARCH_TOML
    }

    /// Builds and validates an insect from its description: every mass, length, density
    /// and g must be positive and finite, and the planform valid.
    ///
    /// # Errors
    /// [`MorphologyError::NonPositive`] or [`MorphologyError::NotFinite`] naming the field
    /// (`thorax.mass`, `air_density`, ...), or the planform's error with its field prefixed.
    pub fn from_spec(spec: &InsectSpec) -> Result<Insect, MorphologyError> {
        positive("air_density", spec.air_density)?;
        positive("gravity", spec.gravity)?;
        if let Some(mu) = spec.air_viscosity {
            positive("air_viscosity", mu)?;
        }
        if let Some(l) = spec.reference_length {
            positive("reference_length", l)?;
        }
        check_segment("thorax", &spec.thorax)?;
        check_segment("abdomen", &spec.abdomen)?;
        positive("wing.mass", spec.wing.mass)?;
        let wing = WingPlanform::from_spec(&spec.wing.planform)
            .map_err(|e| e.in_field("wing.planform"))?;
        let wing_root = spec
            .wing
            .root
            .map(|r| check_root("wing.root", r))
            .transpose()?;
        let pairs = pairs::extra_pairs(&spec.wing_pairs)?;
        let inertia_scale = spec.inertia_scale.unwrap_or(1.0);
        let (lo, hi) = INERTIA_SCALE_RANGE;
        if !(lo..=hi).contains(&inertia_scale) {
            return Err(MorphologyError::OutOfRange {
                field: "inertia_scale".into(),
                value: inertia_scale,
                reason: format!("must be a factor in [{lo}, {hi}]"),
            });
        }
        Ok(Insect {
            name: spec.name.clone(),
            air_density: spec.air_density,
            gravity: spec.gravity,
            air_viscosity: spec.air_viscosity,
            reference_length: spec.reference_length,
            aero: spec.aero.clone(),
            thorax: spec.thorax,
            abdomen: spec.abdomen,
            wing_mass: spec.wing.mass,
            wing_mass_centre: spec.wing.mass_centre,
            wing,
            wing_root,
            pairs,
            inertia_scale,
        })
    }

    /// The description this insect can be saved as and rebuilt from.
    pub fn to_spec(&self) -> InsectSpec {
        InsectSpec {
            name: self.name.clone(),
            air_density: self.air_density,
            air_viscosity: self.air_viscosity,
            gravity: self.gravity,
            reference_length: self.reference_length,
            thorax: self.thorax,
            abdomen: self.abdomen,
            wing: WingSpec {
                mass: self.wing_mass,
                planform: self.wing.spec().clone(),
                mass_centre: self.wing_mass_centre,
                root: self.wing_root.map(Into::into),
            },
            wing_pairs: self.pairs.iter().map(ExtraPair::to_spec).collect(),
            aero: self.aero.clone(),
            inertia_scale: (self.inertia_scale != 1.0).then_some(self.inertia_scale),
        }
    }

    /// Parses and validates a TOML description (unknown keys are errors).
    ///
    /// # Errors
    /// [`MorphologyError::Toml`] for malformed TOML or an unknown or missing key (with line
    /// and column), then the errors of [`Insect::from_spec`].
    pub fn from_toml_str(text: &str) -> Result<Insect, MorphologyError> {
        let spec: InsectSpec = toml::from_str(text).map_err(|e| MorphologyError::Toml {
            path: None,
            message: e.to_string(),
        })?;
        Insect::from_spec(&spec)
    }

    /// The TOML description (round-trips exactly through [`from_toml_str`](Self::from_toml_str)).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.to_spec()).expect("an InsectSpec of plain numbers always serialises")
    }

    /// Loads a TOML file; errors name the file and the key or line. Only a regular file
    /// of at most [`Insect::MAX_FILE_BYTES`] is read (a device such as `/dev/zero` never
    /// ends); a parse error gives the line and column without quoting the file, which may
    /// be any file a path pointed at.
    ///
    /// # Errors
    /// [`MorphologyError::Io`] if the file cannot be read, is not a regular file or is too
    /// large; the errors of [`Insect::from_toml_str`] with the file named.
    pub fn load(path: &Path) -> Result<Insect, MorphologyError> {
        use std::io::Read;
        let io = |message: String| MorphologyError::Io {
            path: path.to_path_buf(),
            message,
        };
        let regular = |m: &std::fs::Metadata| {
            if !m.is_file() {
                return Err(io(
                    "not a regular file (a device, FIFO or directory is never read)".into(),
                ));
            }
            if m.len() > Self::MAX_FILE_BYTES {
                return Err(io(format!(
                    "larger than the limit of {} bytes",
                    Self::MAX_FILE_BYTES
                )));
            }
            Ok(())
        };
        regular(&std::fs::metadata(path).map_err(|e| io(e.to_string()))?)?;
        let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
        regular(&file.metadata().map_err(|e| io(e.to_string()))?)?;
        let mut text = String::new();
        file.take(Self::MAX_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| io(e.to_string()))?;
        if text.len() as u64 > Self::MAX_FILE_BYTES {
            return Err(io(format!(
                "larger than the limit of {} bytes",
                Self::MAX_FILE_BYTES
            )));
        }
        let spec: InsectSpec = toml::from_str(&text).map_err(|e| {
            let at = e.span().map_or(String::new(), |s| {
                let before = &text[..s.start.min(text.len())];
                let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                format!(
                    "line {}, column {column}: ",
                    before.matches('\n').count() + 1
                )
            });
            MorphologyError::Toml {
                path: Some(path.to_path_buf()),
                message: format!("{at}{}", e.message().trim().replace('\n', " ")),
            }
        })?;
        Insect::from_spec(&spec)
    }

    /// The largest morphology file [`Insect::load`] reads (bytes): 4 MiB. The Monarch's
    /// file is 3 KB; a measured edge table of 10 000 points per edge is about 0.5 MB.
    pub const MAX_FILE_BYTES: u64 = 4 << 20;

    /// Saves as TOML, writing a temporary file beside `path` and renaming it over `path`,
    /// so that a failure never leaves a half-written file.
    ///
    /// # Errors
    /// [`MorphologyError::Io`] naming the file if the temporary file cannot be written or
    /// renamed (then `path` is left as it was).
    pub fn save(&self, path: &Path) -> Result<(), MorphologyError> {
        let io = |e: std::io::Error| MorphologyError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let file_name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
        std::fs::write(&tmp, self.to_toml_string()).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })
    }

    /// The dynamic viscosity of the air mu (Pa s), if the description gives one.
    pub fn air_viscosity(&self) -> Option<f64> {
        self.air_viscosity
    }

    /// The kinematic viscosity of the air nu = mu / rho (m^2/s), if the description gives
    /// the dynamic viscosity.
    pub fn kinematic_viscosity(&self) -> Option<f64> {
        self.air_viscosity.map(|mu| mu / self.air_density)
    }

    /// The reference length `R` of non-dimensional results (m): the file's
    /// `reference_length`, else the span of the first pair's wing.
    pub fn reference_length(&self) -> f64 {
        self.reference_length.unwrap_or_else(|| self.wing.span())
    }

    /// The raw `[aero]` table of the description, if any.
    pub fn aero_table(&self) -> Option<&toml::Table> {
        self.aero.as_ref()
    }

    /// The `[aero]` table read as `T` (the aerodynamics layer's options type): `None` when
    /// the description has no such table. Morphology does not know `T`; the aerodynamics
    /// crate calls this with its own options type.
    ///
    /// ```
    /// use danaus_morphology::Insect;
    /// #[derive(serde::Deserialize)]
    /// struct Pitch { pitch_axis: f64 }
    /// let text = Insect::monarch_toml().to_owned() + "\n[aero]\npitch_axis = 0.25\n";
    /// let insect = Insect::from_toml_str(&text)?;
    /// let p: Pitch = insect.aero_section()?.unwrap();
    /// assert_eq!(p.pitch_axis, 0.25);
    /// assert!(Insect::monarch().aero_section::<Pitch>()?.is_none());
    /// # Ok::<(), danaus_morphology::MorphologyError>(())
    /// ```
    ///
    /// # Errors
    /// [`MorphologyError::Section`] naming `aero` and the cause (an unknown or mistyped key,
    /// as `T`'s deserializer reports it).
    pub fn aero_section<T: serde::de::DeserializeOwned>(
        &self,
    ) -> Result<Option<T>, MorphologyError> {
        let Some(table) = &self.aero else {
            return Ok(None);
        };
        toml::Value::Table(table.clone())
            .try_into()
            .map(Some)
            .map_err(|e: toml::de::Error| MorphologyError::Section {
                section: "aero".to_owned(),
                // One line: the deserializer puts the key on a line of its own.
                message: e
                    .to_string()
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" "),
            })
    }

    /// The right wing's planform; the left wing is its mirror image.
    pub fn wing(&self) -> &WingPlanform {
        &self.wing
    }

    /// Mass of one wing m_R = m_L (kg).
    pub fn wing_mass(&self) -> f64 {
        self.wing_mass
    }

    /// Thorax (with head) mass m_B (kg).
    pub fn thorax_mass(&self) -> f64 {
        self.thorax.mass
    }

    /// Thorax length h_B (m).
    pub fn thorax_length(&self) -> f64 {
        self.thorax.length
    }

    /// Thorax width w_B (m).
    pub fn thorax_width(&self) -> f64 {
        self.thorax.width
    }

    /// Abdomen mass m_A (kg).
    pub fn abdomen_mass(&self) -> f64 {
        self.abdomen.mass
    }

    /// Abdomen length h_A (m).
    pub fn abdomen_length(&self) -> f64 {
        self.abdomen.length
    }

    /// Abdomen width w_A (m).
    pub fn abdomen_width(&self) -> f64 {
        self.abdomen.width
    }

    /// The right wing root mu_R in F_B: `(0, w_B/2, 0)` (section V.A) unless the file
    /// gives `wing.root`.
    pub fn right_wing_root(&self) -> Vec3 {
        self.wing_root
            .unwrap_or_else(|| Vec3::new(0.0, 0.5 * self.thorax.width, 0.0))
    }

    /// The abdomen joint mu_A = (-h_B/2, 0, 0) in F_B (section V.A).
    pub fn abdomen_joint(&self) -> Vec3 {
        Vec3::new(-0.5 * self.thorax.length, 0.0, 0.0)
    }

    /// The right wing as a rigid link: mass, root mu_R, thin-plate mass centre nu_R (with
    /// `nu_Ry` halved under [`WingMassCentre::Table1`]) and inertia J_R about the root
    /// (section V.A).
    pub fn right_wing(&self) -> RigidLink {
        pairs::plate_link(
            &self.wing,
            self.wing_mass,
            self.right_wing_root(),
            self.wing_mass_centre,
        )
        .with_centroidal_inertia_scaled(self.inertia_scale)
    }

    /// The factor on every segment's inertia about its own mass centre
    /// ([`InsectSpec::inertia_scale`]; 1 unless the file gives one).
    pub fn inertia_scale(&self) -> f64 {
        self.inertia_scale
    }

    /// The wing mass-centre choice.
    pub fn wing_mass_centre(&self) -> WingMassCentre {
        self.wing_mass_centre
    }

    /// The same insect with another wing mass-centre choice (e.g.
    /// [`WingMassCentre::Table1`], the paper as run).
    pub fn with_wing_mass_centre(mut self, choice: WingMassCentre) -> Insect {
        self.wing_mass_centre = choice;
        self
    }

    /// The left wing: the mirror of the right, mu_L = (0, -w_B/2, 0), nu_Ly = -nu_Ry,
    /// J_Lxy = -J_Rxy (section V.A with erratum 2).
    pub fn left_wing(&self) -> RigidLink {
        self.right_wing().mirrored()
    }

    /// The abdomen as a rigid link: a cylinder hanging from the joint mu_A along -a_x, so
    /// nu_A = (-h_A/2, 0, 0) and J_A about the joint (section V.A with erratum 3).
    pub fn abdomen(&self) -> RigidLink {
        let a = &self.abdomen;
        RigidLink {
            mass: a.mass,
            joint: self.abdomen_joint(),
            centre_of_mass: Vec3::new(-0.5 * a.length, 0.0, 0.0),
            inertia: cylinder_inertia_about_end(a.mass, a.length, a.width),
        }
        .with_centroidal_inertia_scaled(self.inertia_scale)
    }

    /// The whole mass model for the equations of motion.
    pub fn mass_model(&self) -> MassModel {
        let t = &self.thorax;
        MassModel {
            thorax_mass: t.mass,
            thorax_inertia: self.inertia_scale
                * cylinder_inertia_about_centre(t.mass, t.length, t.width),
            right_wing: self.right_wing(),
            left_wing: self.left_wing(),
            abdomen: self.abdomen(),
            gravity: self.gravity,
        }
    }
}
