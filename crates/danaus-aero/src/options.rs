//! Model options, embeddable in a scenario TOML (`[aero]` table).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use danaus_morphology::{Insect, WingPlanform};

mod given;
mod profile;

pub use profile::AeroProfile;

use crate::{
    AeroError, BodyAeroOptions, CoefficientModel, InducedFlowOptions, model::CoefficientScales,
    quadrature::MAX_NODES,
};

/// Default number of spanwise Gauss-Legendre nodes; see `docs/equations/danaus-aero.md`
/// for the convergence study behind it.
pub const DEFAULT_NODES: usize = 12;

/// Which chord velocity the blade elements see.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityModel {
    /// The paper's velocity relative to the wind, eqs. (18) and (21) with erratum 6:
    /// thorax translation and rotation, wing rotation, and the wind (default).
    #[default]
    Full,
    /// The classical fast-flapping approximation `U = +-r Omega_i x e2` (text after
    /// eq. 18): only the wing's own rotation relative to the thorax.
    FastFlapping,
    /// Eq. (18) as printed and as the authors ran it: the thorax rotation enters the span
    /// term as `Q Omega` instead of erratum 6's `Q^T Omega`,
    /// `U_1 = s (Q Omega + Omega_i) x e2`, with the rate of that expression,
    /// `d/dt (Q Omega) = Q (Omega_i x Omega + Omega_dot)`. The root term is as in
    /// [`VelocityModel::Full`]. Identical to it whenever `Q Omega = Q^T Omega` (e.g.
    /// `Q = I`, or `Omega` along the axis of `Q`).
    FullAsPrinted,
}

/// How the span integrals of eqs. (24), (26), (27), (38) are evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpanQuadrature {
    /// Gauss-Legendre with [`AeroOptions::nodes`] nodes per smooth piece of the span
    /// (default; geometric convergence, see [`AeroOptions::split_span`]).
    #[default]
    GaussLegendre,
    /// The authors' as-run sum: `nodes` equally spaced stations `r_k = k l / (n - 1)`,
    /// `k = 0..n-1`, root and tip included, each weighted by the spacing `l / (n - 1)`
    /// (not a trapezoid rule: the end stations get the full weight). First order: it
    /// over-weights the tip by `f(l) l / (2 (n - 1))`. The span is never split.
    EqualStations,
}

/// The form of the added-mass force of a chord with virtual mass `m_a = rho pi c^2 / 4`
/// per unit span and normal `n = e3` of the wing frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AddedMassForm {
    /// Sane & Dickinson (2002): `-m_a (dU_n/dt) n` with `U_n = e3 . U` (default). Its
    /// mean over a wingbeat is not zero when `n` rotates.
    #[default]
    SaneDickinson,
    /// Kirchhoff's equations for each chord as a flat plate in potential flow (Newman,
    /// *Marine Hydrodynamics*, 1977, sections 4.13-4.17; Sedov, *Two-dimensional problems in
    /// hydrodynamics and aerodynamics*, 1965): the impulse `P = m_a V_m n`, `V_m` the
    /// normal velocity at mid-chord (`U_n` minus the pitch rate times the mid-chord's
    /// offset from the span axis: the rotational added mass), and the angular impulse
    /// `m_66 W_2 e2` about mid-chord, `m_66 = rho pi c^4 / 128`. Force
    /// `-d(m_a V_m n)/dt = -m_a (V_m_dot e3 + V_m W x e3)` at mid-chord, moment about it
    /// `-v_m x P - d(m_66 W_2 e2)/dt` (the first the Munk moment). The force and, for a
    /// fixed root, the moment are time derivatives of periodic quantities, and the power
    /// is `-dT/dt` of the fluid's kinetic energy: all three average to zero over any period.
    /// The mid-chord is the planform's (`c_LE - c / 2`), or `(x0 - 1/2) c` for a model built
    /// from a chord alone.
    Impulse,
}

/// Where the rotational force and the rotational drag take the pitching axis (the span
/// axis `e2`) on each chord.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PitchAxisSource {
    /// The scalar [`AeroOptions::pitch_axis`] `x0` at every station (default, the paper's
    /// `C_rot = pi (0.75 - x0)`): an explicit override of the planform.
    #[default]
    Scalar,
    /// Each station's own axis position from the planform, `x0(r) = c_LE(r) / c(r)`:
    /// `C_rot(r) c^2 = pi (0.75 c - c_LE) c` and the rotational drag's lever integral
    /// `int_{c_TE}^{c_LE} x |x| dx = (c_LE^2 |c_LE| - c_TE^2 |c_TE|) / 3` (see
    /// `docs/aerodynamics.md`, section 4). A model built from a chord alone has no planform
    /// and keeps the scalar.
    Planform,
}

/// Options of the quasi-steady model. Every field has a default (`AeroOptions::default()`
/// is the paper's model for the Monarch); unknown TOML keys are rejected.
///
/// Read from TOML, the table starts from its `profile`'s options ([`AeroProfile`],
/// default `"paper"`) and every key it gives overrides the profile's value (a sub-table
/// key by key, except `coefficients`, which replaces the profile's whole):
///
/// ```
/// use danaus_aero::{AeroOptions, AeroProfile, VelocityModel};
/// let o: AeroOptions = toml::from_str("profile = \"as-run\"\nnodes = 30\n")?;
/// assert_eq!(o.profile, AeroProfile::AsRun);
/// assert!(!o.rotational_force); // from the profile
/// assert_eq!(o.velocity, VelocityModel::FullAsPrinted);
/// assert_eq!(o.nodes, 30); // the explicit key wins
/// let e: AeroOptions = toml::from_str("profile = \"extended\"\n[induced]\ntolerance = 1e-10\n")?;
/// assert!(e.induced.enabled && e.body.enabled && e.induced.tolerance == 1e-10);
/// assert!(toml::from_str::<AeroOptions>("profile = \"fast\"").is_err());
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields, default)]
pub struct AeroOptions {
    /// The profile the other fields started from (default [`AeroProfile::Paper`]); a
    /// record of what ran, written to the outputs.
    pub profile: AeroProfile,
    /// Spanwise Gauss-Legendre nodes per smooth piece of the span (the whole span unless
    /// `split_span` cuts it; default [`DEFAULT_NODES`]); with
    /// [`SpanQuadrature::EqualStations`] the number of stations (at least 2).
    pub nodes: usize,
    /// Split the span where `e1.U` or `e3.U` changes sign and integrate each piece with its
    /// own Gauss rule (default `true`; see [`crate::QuasiSteadyModel`]): geometric
    /// convergence and a load continuous in time.
    pub split_span: bool,
    /// Translational coefficient model `C_L, C_D` (default Sane-Dickinson).
    pub coefficients: CoefficientModel,
    /// Chord velocity model (default [`VelocityModel::Full`]).
    pub velocity: VelocityModel,
    /// Non-dimensional position `x0` of the pitching axis aft of the leading edge, in
    /// `[0, 1]` (0.5 for the Monarch). Sets `C_rot = pi (0.75 - x0)` and the lever arms of
    /// the rotational drag.
    pub pitch_axis: f64,
    /// Where the rotational force and drag take the pitching axis (default
    /// [`PitchAxisSource::Scalar`]: `pitch_axis` everywhere).
    pub pitch_axis_source: PitchAxisSource,
    /// Include the rotational force of eqs. (33)-(38) (default `true`, as in the paper's
    /// text). `false` drops exactly that term (force, moment and its acceleration
    /// sensitivity are zero; nothing else changes): the authors' as-run choice.
    pub rotational_force: bool,
    /// Include the added-mass force (Sane & Dickinson 2002), off by default.
    pub added_mass: bool,
    /// The added-mass form (default [`AddedMassForm::SaneDickinson`]).
    pub added_mass_form: AddedMassForm,
    /// The span quadrature (default [`SpanQuadrature::GaussLegendre`]).
    pub span_quadrature: SpanQuadrature,
    /// Split the Gauss-Legendre span quadrature at the planform's breakpoints
    /// ([`danaus_morphology::WingPlanform::breakpoints`]: contour vertices, measured
    /// stations), where the edges have kinks (default `true`; no effect on a fitted or beta
    /// planform, which has none). Piece `k` of length `h_k` gets
    /// `max(2, ceil(nodes h_k / (l - r_0)))` nodes, `r_0` the root offset; each piece is
    /// smooth, so the quadrature converges geometrically instead of algebraically.
    pub split_planform: bool,
    /// Linear spanwise twist (deg): the chord at station `r` is pitched by
    /// `twist_deg r / l` about `e2` relative to the wing frame (positive nose-up like
    /// `theta`), zero at the root. Default 0. A twisted span is not split
    /// ([`AeroOptions::split_span`] is then ignored).
    pub twist_deg: f64,
    /// Include the rotational (pitch-damping) drag, off by default.
    pub rotational_drag: bool,
    /// Drag coefficient of the rotational drag; default 3.4, about the Sane-Dickinson
    /// `C_D(90 deg)` of a plate normal to the flow.
    pub rotational_drag_coefficient: f64,
    /// Where on the chord the forces act (TOML table `[aero.chordwise]`); `None` (default,
    /// omitted from the TOML) puts every force on the span axis as the paper does. When
    /// set, the moment of [`crate::QuasiSteadyModel::wing_load`] and
    /// [`crate::QuasiSteadyModel::wing_load_affine`] (and so the dynamics' generalised
    /// force, joint torques and power) includes the forces' chordwise lever arms, the
    /// feathering moment about the span axis, as [`crate::QuasiSteadyModel::hinge_load`]'s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chordwise: Option<ChordwiseOptions>,
    /// The momentum-theory induced flow of each wing pair (TOML table `[aero.induced]`;
    /// off by default).
    pub induced: InducedFlowOptions,
    /// The thorax's and abdomen's own aerodynamics (TOML table `[aero.body]`; off by
    /// default).
    pub body: BodyAeroOptions,
    /// Multipliers of the translational lift and drag coefficients and of the rotational
    /// coefficient, whatever the coefficient model (TOML table `[aero.scales]`, keys
    /// `lift`, `drag`, `rotational`, each in [`COEFFICIENT_SCALE_RANGE`]; default 1, omitted): a
    /// calibrated model, such as the scenario `danaus identify` writes. Applied with any
    /// scales a caller passes ([`CoefficientScales::then`]); every scale 1 is the model
    /// bit for bit.
    #[serde(skip_serializing_if = "CoefficientScales::is_unit")]
    pub scales: CoefficientScales,
}

/// The range of each of [`AeroOptions::scales`]: zero (the force off) to ten times the
/// model's coefficient.
pub const COEFFICIENT_SCALE_RANGE: (f64, f64) = (0.0, 10.0);

impl Serialize for AeroOptions {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        AeroOptions::serialize(self, serializer)
    }
}

impl<'de> Deserialize<'de> for AeroOptions {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let given = deserializer.deserialize_map(given::GivenKeys)?;
        AeroOptions::from_table(given).map_err(serde::de::Error::custom)
    }
}

/// `base` with every key of `over` put over it: sub-tables key by key, except
/// `coefficients`, which is replaced whole (its keys belong to its `model`).
fn overlay(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) if key != "coefficients" => {
                overlay(b, o)
            }
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

impl AeroOptions {
    /// The options of a TOML table: its `profile`'s ([`AeroProfile::options`]) with every
    /// given key over them. The error is one line naming the key.
    fn from_table(mut given: toml::Table) -> Result<AeroOptions, String> {
        let one_line = |e: &dyn std::fmt::Display| {
            e.to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
        };
        let profile = match given.remove("profile") {
            None => AeroProfile::Paper,
            Some(toml::Value::String(name)) => {
                AeroProfile::from_name(&name).map_err(|e| one_line(&e))?
            }
            Some(other) => {
                return Err(format!(
                    "aero option `profile`: expected a string (\"paper\", \"as-run\", \"extended\"), got {other}"
                ));
            }
        };
        let mut table = toml::Table::try_from(profile.options()).map_err(|e| one_line(&e))?;
        table.remove("profile");
        overlay(&mut table, given);
        let mut options =
            AeroOptions::deserialize(toml::Value::Table(table)).map_err(|e| one_line(&e))?;
        options.profile = profile;
        Ok(options)
    }

    /// The options with what depends on the wing filled in: the first-principles
    /// coefficients' unset aspect ratio (the planform's `l^2 / S`, eq. 11) and Reynolds
    /// number (`reynolds`, e.g. [`crate::coefficients::wing_reynolds_number`] at the mean
    /// wingtip speed). Other options are returned unchanged. One call per wing pair.
    pub fn resolved_for_wing(&self, planform: &WingPlanform, reynolds: f64) -> AeroOptions {
        let mut out = self.clone();
        if let CoefficientModel::LiftingLine(m) = &self.coefficients {
            out.coefficients =
                CoefficientModel::LiftingLine(m.resolved(planform.aspect_ratio(), reynolds));
        }
        out
    }

    /// A one-line warning when the coefficient model is a fit
    /// ([`CoefficientModel::fitted_range`]) and the wing (`planform`, at `reynolds`) lies
    /// outside the ranges it was fitted in; `None` otherwise.
    pub fn fitted_range_warning(&self, planform: &WingPlanform, reynolds: f64) -> Option<String> {
        self.coefficients
            .fitted_range()?
            .warning(reynolds, planform.aspect_ratio())
    }
}

/// The chordwise points of application of the blade-element forces, each a fraction of the
/// chord from the edge that meets the flow (not in the paper; see
/// `docs/equations/danaus-aero.md`). The added-mass force acts at mid-chord (the
/// non-circulatory pressure of a plate accelerating normal to itself is symmetric about
/// it); the rotational drag stays on the span axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChordwiseOptions {
    /// The translational (lift and drag) centre of pressure
    /// `x_cp / c = cp_offset + cp_slope |alpha| / pi`: Dickinson, Lehmann & Sane (1999,
    /// Science 284), robotic-wing fit `0.05 + 0.82 |alpha| / pi` (default `0.05`).
    pub cp_offset: f64,
    /// The slope of that fit (default `0.82`).
    pub cp_slope: f64,
    /// The rotational force's point: the quarter chord (default `0.25`), where thin-airfoil
    /// theory puts the circulatory force of a pitching plate.
    pub rotational_point: f64,
}

impl Default for ChordwiseOptions {
    fn default() -> Self {
        Self {
            cp_offset: 0.05,
            cp_slope: 0.82,
            rotational_point: 0.25,
        }
    }
}

impl Default for AeroOptions {
    fn default() -> Self {
        Self {
            profile: AeroProfile::Paper,
            nodes: DEFAULT_NODES,
            split_span: true,
            coefficients: CoefficientModel::default(),
            velocity: VelocityModel::Full,
            pitch_axis: 0.5,
            pitch_axis_source: PitchAxisSource::Scalar,
            rotational_force: true,
            added_mass: false,
            added_mass_form: AddedMassForm::SaneDickinson,
            span_quadrature: SpanQuadrature::GaussLegendre,
            split_planform: true,
            twist_deg: 0.0,
            rotational_drag: false,
            rotational_drag_coefficient: 3.4,
            chordwise: None,
            induced: InducedFlowOptions::default(),
            body: BodyAeroOptions::default(),
            scales: CoefficientScales::UNIT,
        }
    }
}

/// The error of an insect's `[aero.coefficients]` table read as its `model`'s own type,
/// which names the offending key (the tagged [`CoefficientModel`] reads the table as a
/// whole and loses the key); `None` when that table reads (the error is elsewhere).
fn coefficients_error(insect: &Insect) -> Option<AeroError> {
    let table = insect.aero_table()?.get("coefficients")?.as_table()?;
    let mut fields = table.clone();
    let model = fields.remove("model")?;
    let value = toml::Value::Table(fields);
    let result = match model.as_str()? {
        "sane-dickinson" => value.try_into::<crate::SaneDickinson>().map(|_| ()),
        "berman-wang" => value.try_into::<crate::BermanWang>().map(|_| ()),
        "tabulated" => value.try_into::<crate::Tabulated>().map(|_| ()),
        "signed-tabulated" => value.try_into::<crate::SignedTabulated>().map(|_| ()),
        "lifting-line" => value.try_into::<crate::LiftingLineSuction>().map(|_| ()),
        _ => return None,
    };
    let e = result.err()?;
    Some(AeroError::Species(
        danaus_morphology::MorphologyError::Section {
            section: "aero.coefficients".to_owned(),
            message: e
                .to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" "),
        },
    ))
}

impl AeroOptions {
    /// The options an insect description asks for: its `[aero]` table read as
    /// `AeroOptions` (keys it omits keep their defaults), or the defaults when it has none
    /// (the Monarch). The species files of `data/species/` set their coefficient model and
    /// pitching axis this way; a scenario's own `[aero]` table is a separate, complete
    /// `AeroOptions` and is not merged with this one.
    ///
    /// ```
    /// use danaus_aero::{AeroOptions, BermanWang, CoefficientModel};
    /// use danaus_morphology::Insect;
    /// assert_eq!(AeroOptions::for_insect(&Insect::monarch())?, AeroOptions::default());
    /// let text = Insect::monarch_toml().to_owned()
    ///     + "\n[aero]\npitch_axis = 0.25\n[aero.coefficients]\nmodel = \"berman-wang\"\n";
    /// let o = AeroOptions::for_insect(&Insect::from_toml_str(&text)?)?;
    /// assert_eq!(o.coefficients, CoefficientModel::BermanWang(BermanWang::FRUIT_FLY));
    /// assert_eq!(o.rotational_coefficient(), std::f64::consts::FRAC_PI_2);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`AeroError::Species`] if the table has an unknown or mistyped key; then the errors
    /// of [`AeroOptions::validate`] for a value out of range.
    pub fn for_insect(insect: &Insect) -> Result<AeroOptions, AeroError> {
        let options = match insect.aero_section::<AeroOptions>() {
            Ok(o) => o.unwrap_or_default(),
            Err(e) => return Err(coefficients_error(insect).unwrap_or(AeroError::Species(e))),
        };
        options.validate()?;
        Ok(options)
    }

    /// The rotational force coefficient `C_rot = pi (0.75 - x0)` (Sane & Dickinson 2002).
    pub fn rotational_coefficient(&self) -> f64 {
        std::f64::consts::PI * (0.75 - self.pitch_axis)
    }

    /// Check every field.
    ///
    /// # Errors
    /// The first offending field as [`AeroError::InvalidNodeCount`],
    /// [`AeroError::InvalidOption`] or [`AeroError::InvalidTable`].
    pub fn validate(&self) -> Result<(), AeroError> {
        if self.span_quadrature == SpanQuadrature::EqualStations && self.nodes < 2 {
            return Err(AeroError::InvalidOption {
                field: "nodes",
                value: self.nodes as f64,
                reason: "span_quadrature = \"equal-stations\" needs at least 2 stations (root and tip)",
            });
        }
        if self.nodes == 0 || self.nodes > MAX_NODES {
            return Err(AeroError::InvalidNodeCount {
                field: "nodes",
                value: self.nodes,
                max: MAX_NODES,
            });
        }
        if !(self.pitch_axis.is_finite() && (0.0..=1.0).contains(&self.pitch_axis)) {
            return Err(AeroError::InvalidOption {
                field: "pitch_axis",
                value: self.pitch_axis,
                reason: "must lie in [0, 1] (fraction of the chord aft of the leading edge)",
            });
        }
        if !(self.twist_deg.is_finite() && self.twist_deg.abs() <= 90.0) {
            return Err(AeroError::InvalidOption {
                field: "twist_deg",
                value: self.twist_deg,
                reason: "must be finite and within [-90, 90] degrees",
            });
        }
        if !(self.rotational_drag_coefficient.is_finite()
            && self.rotational_drag_coefficient >= 0.0)
        {
            return Err(AeroError::InvalidOption {
                field: "rotational_drag_coefficient",
                value: self.rotational_drag_coefficient,
                reason: "must be finite and non-negative",
            });
        }
        if let Some(c) = &self.chordwise {
            let fraction = |field: &'static str, v: f64| {
                if v.is_finite() && (0.0..=1.0).contains(&v) {
                    Ok(())
                } else {
                    Err(AeroError::InvalidOption {
                        field,
                        value: v,
                        reason: "must be a chord fraction in [0, 1]",
                    })
                }
            };
            fraction("chordwise.cp_offset", c.cp_offset)?;
            // x_cp / c over alpha in [0, pi/2] runs from cp_offset to cp_offset + cp_slope / 2.
            fraction("chordwise.cp_slope", c.cp_offset + 0.5 * c.cp_slope)?;
            fraction("chordwise.rotational_point", c.rotational_point)?;
        }
        let (lo, hi) = COEFFICIENT_SCALE_RANGE;
        for (field, v) in [
            ("scales.lift", self.scales.lift),
            ("scales.drag", self.scales.drag),
            ("scales.rotational", self.scales.rotational),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(AeroError::InvalidOption {
                    field,
                    value: v,
                    reason: "must be a factor in [0, 10]",
                });
            }
        }
        self.induced.validate()?;
        self.body.validate()?;
        self.coefficients.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BermanWang, Tabulated};

    #[test]
    fn toml_round_trip_and_defaults() {
        let o = AeroOptions {
            nodes: 24,
            coefficients: CoefficientModel::BermanWang(BermanWang {
                c_t: 1.5,
                ..Default::default()
            }),
            velocity: VelocityModel::FastFlapping,
            added_mass: true,
            ..Default::default()
        };
        let s = toml::to_string(&o).unwrap();
        let back: AeroOptions = toml::from_str(&s).unwrap();
        assert_eq!(back, o);
        let t = AeroOptions {
            coefficients: CoefficientModel::Tabulated(Tabulated {
                alpha_deg: vec![0.0, 90.0],
                lift: vec![0.0, 0.0],
                drag: vec![0.1, 3.0],
            }),
            ..Default::default()
        };
        let back: AeroOptions = toml::from_str(&toml::to_string(&t).unwrap()).unwrap();
        assert_eq!(back, t);
        let empty: AeroOptions = toml::from_str("").unwrap();
        assert_eq!(empty, AeroOptions::default());
        let partial: AeroOptions =
            toml::from_str("nodes = 8\n[coefficients]\nmodel = \"berman-wang\"\nc_t = 2.0\n")
                .unwrap();
        assert_eq!(partial.nodes, 8);
        assert_eq!(
            partial.coefficients,
            CoefficientModel::BermanWang(BermanWang {
                c_t: 2.0,
                ..Default::default()
            })
        );
        let sd: AeroOptions =
            toml::from_str("[coefficients]\nmodel = \"sane-dickinson\"\n").unwrap();
        assert_eq!(sd, AeroOptions::default());
    }

    #[test]
    fn the_paper_as_run_reads_from_toml() {
        let o: AeroOptions = toml::from_str(
            "rotational_force = false\nvelocity = \"full-as-printed\"\n\
             span_quadrature = \"equal-stations\"\nnodes = 50\n\
             added_mass = true\nadded_mass_form = \"impulse\"\n",
        )
        .unwrap();
        assert!(!o.rotational_force);
        assert_eq!(o.velocity, VelocityModel::FullAsPrinted);
        assert_eq!(o.span_quadrature, SpanQuadrature::EqualStations);
        assert_eq!(o.added_mass_form, AddedMassForm::Impulse);
        o.validate().unwrap();
        let back: AeroOptions = toml::from_str(&toml::to_string(&o).unwrap()).unwrap();
        assert_eq!(back, o);
        // One station cannot span root and tip.
        let one = AeroOptions { nodes: 1, ..o };
        assert!(matches!(
            one.validate(),
            Err(AeroError::InvalidOption { field: "nodes", .. })
        ));
    }

    #[test]
    fn unknown_keys_and_bad_values_are_rejected() {
        assert!(toml::from_str::<AeroOptions>("node = 8").is_err());
        assert!(
            toml::from_str::<AeroOptions>("[coefficients]\nmodel = \"berman-wang\"\nct = 2.0\n")
                .is_err()
        );
        assert!(toml::from_str::<AeroOptions>("[coefficients]\nmodel = \"nope\"\n").is_err());
        assert!(toml::from_str::<AeroOptions>("velocity = \"slow\"").is_err());
        let bad = AeroOptions {
            pitch_axis: 1.5,
            ..Default::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(AeroError::InvalidOption {
                field: "pitch_axis",
                ..
            })
        ));
        let bad = AeroOptions {
            nodes: 0,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        AeroOptions::default().validate().unwrap();
        let c = AeroOptions::default().rotational_coefficient();
        assert!((c - std::f64::consts::PI * 0.25).abs() < 1e-15);
    }
}
