//! The named free parameters and the training window.

use serde::Serialize;

use super::error::IdentifyError;

/// A parameter an identification can free, by name.
///
/// | name | meaning | default bounds |
/// |---|---|---|
/// | `x0_x`, `x0_y`, `x0_z` | start position (m, `F_I`), nuisance | unbounded |
/// | `v0_x`, `v0_y`, `v0_z` | start velocity (m/s, `F_I`), nuisance | `[-20, 20]` |
/// | `lift` | scale of the translational lift coefficient `C_L` | `[0, 10]` |
/// | `drag` | scale of the translational drag coefficient `C_D` | `[0, 10]` |
/// | `rotational` | scale of the rotational coefficient `C_rot` | `[0, 10]` |
/// | `stroke` | offset of the flapping angle `phi` of both wings (rad), nuisance | `[-0.35, 0.35]` |
/// | `pitch` | offset of the wing pitch angle `theta` of both wings (rad), nuisance | `[-0.35, 0.35]` |
/// | `stroke_plane` | offset of the stroke-plane angle `beta` (rad), nuisance | `[-0.35, 0.35]` |
/// | `wing_mass_centre` | offset of the wings' mass centre along their span (m) | `[-0.01, 0.01]` |
/// | `added_mass` | scale of the added-mass force (Sane-Dickinson `-m_a U_n_dot n`, not in the paper) | `[0.1, 10]` |
/// | `body_drag` | scale of the thorax's and abdomen's drag coefficients | `[0, 10]` |
///
/// `x0` and `v0` name the three components at once. The kinematic offsets act on the
/// fitted kinematics through eqs. (3)-(8) ([`super::offset_joint_motion`]); their bound,
/// 0.35 rad (20 deg), is several times the few degrees by which a marker-based fit of the
/// wing angles can be off (a marker a millimetre from its place on a 5 cm wing), and
/// small enough that the offset wing stays the recorded one and not another flight. The
/// mass-centre offset ([`super::ModelVariants`]) is bounded by 1 cm, a fifth of the
/// Monarch's wing length, keeping the centre on the wing. The added-mass scale
/// ([`super::ModelVariants`]) is realised through the air density of the wing model, so
/// its lower bound is positive, [`super::ADDED_MASS_LOWER_BOUND`]; its upper bound, like
/// the other scales', 10, an order of magnitude beyond the flat-plate coefficient
/// `pi / 4` of the added mass. The body drag scale multiplies the cross-flow drag and the
/// skin friction of the bodies (`danaus_aero::body`), whose correlations are the
/// cylinder's and the flat plate's: `[0, 10]` as the wing coefficients.
///
/// The induced-power factor `k` is not a parameter: in Danaus it enters only the induced
/// power `P_i = k T |v_i|` (a diagnostic of `danaus loads`), never the loads or the motion,
/// so no recording can see it ([`Parameter::parse_list`] refuses it naming why).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Parameter {
    /// Component `0..3` of the start position.
    Position(usize),
    /// Component `0..3` of the start velocity.
    Velocity(usize),
    /// The lift-coefficient scale.
    Lift,
    /// The drag-coefficient scale.
    Drag,
    /// The rotational-coefficient scale.
    Rotational,
    /// The offset of the mean stroke (flapping) angle `phi` (rad).
    Stroke,
    /// The offset of the wing pitch angle `theta` (rad).
    Pitch,
    /// The offset of the stroke-plane angle `beta` (rad).
    StrokePlane,
    /// The offset of the wings' mass centre along their span (m).
    WingMassCentre,
    /// The scale of the added-mass force.
    AddedMass,
    /// The scale of the thorax's and abdomen's drag coefficients.
    BodyDrag,
}

/// The number of parameters of the full vector: the start state and the
/// [`super::ODE_PARAMETERS`].
pub const FULL_PARAMETERS: usize = 6 + super::ODE_PARAMETERS;

/// The bound of the kinematic offsets (rad, 20 deg; see [`Parameter`]).
pub const OFFSET_BOUND: f64 = 0.35;
/// The bound of the wing mass-centre offset (m; see [`Parameter`]).
pub const MASS_CENTRE_BOUND: f64 = 0.01;

const AXES: [&str; 3] = ["x", "y", "z"];

/// Why `induced_power_factor` is not a free parameter.
const INDUCED_POWER_FACTOR: &str = "the induced-power factor k enters only the induced \
    power P_i = k T |v_i| (`[dynamics.aero.induced] induced_power_factor`), not the blade \
    elements' velocity (the momentum solution v_i) nor any load, so no recorded motion or \
    force depends on it";

impl Parameter {
    /// Every parameter, in the order of the full parameter vector.
    pub const ALL: [Self; FULL_PARAMETERS] = [
        Self::Position(0),
        Self::Position(1),
        Self::Position(2),
        Self::Velocity(0),
        Self::Velocity(1),
        Self::Velocity(2),
        Self::Lift,
        Self::Drag,
        Self::Rotational,
        Self::Stroke,
        Self::Pitch,
        Self::StrokePlane,
        Self::WingMassCentre,
        Self::AddedMass,
        Self::BodyDrag,
    ];

    /// The default free set: the start state (nuisance) and the three scales.
    pub const DEFAULT_FREE: &'static str = "x0,v0,lift,drag,rotational";

    /// The parameter's name (`v0_x`, `lift`, ...).
    pub fn name(self) -> String {
        match self {
            Self::Position(a) => format!("x0_{}", AXES[a]),
            Self::Velocity(a) => format!("v0_{}", AXES[a]),
            Self::Lift => "lift".into(),
            Self::Drag => "drag".into(),
            Self::Rotational => "rotational".into(),
            Self::Stroke => "stroke".into(),
            Self::Pitch => "pitch".into(),
            Self::StrokePlane => "stroke_plane".into(),
            Self::WingMassCentre => "wing_mass_centre".into(),
            Self::AddedMass => "added_mass".into(),
            Self::BodyDrag => "body_drag".into(),
        }
    }

    /// The index in the full parameter vector ([`Self::ALL`]).
    pub fn index(self) -> usize {
        match self {
            Self::Position(a) => a,
            Self::Velocity(a) => 3 + a,
            Self::Lift => 6,
            Self::Drag => 7,
            Self::Rotational => 8,
            Self::Stroke => 9,
            Self::Pitch => 10,
            Self::StrokePlane => 11,
            Self::WingMassCentre => 12,
            Self::AddedMass => 13,
            Self::BodyDrag => 14,
        }
    }

    /// `true` for the start state and the kinematic offsets (nuisance parameters).
    pub fn is_nuisance(self) -> bool {
        matches!(
            self,
            Self::Position(_) | Self::Velocity(_) | Self::Stroke | Self::Pitch | Self::StrokePlane
        )
    }

    /// The default bounds `(lower, upper)` (table above).
    pub fn default_bounds(self) -> (f64, f64) {
        match self {
            Self::Position(_) => (f64::NEG_INFINITY, f64::INFINITY),
            Self::Velocity(_) => (-20.0, 20.0),
            Self::Lift | Self::Drag | Self::Rotational | Self::BodyDrag => (0.0, 10.0),
            Self::AddedMass => (super::ADDED_MASS_LOWER_BOUND, 10.0),
            Self::Stroke | Self::Pitch | Self::StrokePlane => (-OFFSET_BOUND, OFFSET_BOUND),
            Self::WingMassCentre => (-MASS_CENTRE_BOUND, MASS_CENTRE_BOUND),
        }
    }

    /// The parameters of a comma-separated list of names (groups `x0`, `v0` expand to
    /// their three components), in the order given.
    ///
    /// ```
    /// use danaus_analysis::identify::Parameter;
    /// let p = Parameter::parse_list("v0, lift")?;
    /// assert_eq!(p.len(), 4);
    /// let e = Parameter::parse_list("lift,camber").unwrap_err();
    /// assert!(e.to_string().starts_with("unknown parameter `camber`"));
    /// # Ok::<(), danaus_analysis::identify::IdentifyError>(())
    /// ```
    ///
    /// # Errors
    /// [`IdentifyError::UnknownParameter`] naming the first unknown name,
    /// [`IdentifyError::DuplicateParameter`] for a parameter named twice,
    /// [`IdentifyError::Unavailable`] for `induced_power_factor` (see [`Parameter`]).
    pub fn parse_list(list: &str) -> Result<Vec<Self>, IdentifyError> {
        let mut out: Vec<Self> = Vec::new();
        for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let group: Vec<Self> = match name {
                "x0" => (0..3).map(Self::Position).collect(),
                "v0" => (0..3).map(Self::Velocity).collect(),
                "induced_power_factor" => {
                    return Err(IdentifyError::Unavailable {
                        name: name.to_string(),
                        reason: INDUCED_POWER_FACTOR.to_string(),
                    });
                }
                _ => match Self::ALL.iter().find(|p| p.name() == name) {
                    Some(p) => vec![*p],
                    None => {
                        return Err(IdentifyError::UnknownParameter {
                            name: name.to_string(),
                            known: Self::known_names(),
                        });
                    }
                },
            };
            for p in group {
                if out.contains(&p) {
                    return Err(IdentifyError::DuplicateParameter { name: p.name() });
                }
                out.push(p);
            }
        }
        Ok(out)
    }

    /// Every accepted name, comma-separated.
    pub fn known_names() -> String {
        let mut names = vec!["x0".to_string(), "v0".to_string()];
        names.extend(Self::ALL.iter().map(|p| p.name()));
        names.join(", ")
    }
}

/// A range of whole wingbeats, `first..=last`, counted from 1 at the recording's first
/// sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct WingbeatRange {
    /// The first wingbeat (from 1).
    pub first: usize,
    /// The last wingbeat (inclusive).
    pub last: usize,
}

impl WingbeatRange {
    /// `first-last` or a single `n`.
    ///
    /// ```
    /// use danaus_analysis::identify::WingbeatRange;
    /// assert_eq!(WingbeatRange::parse("1-3")?, WingbeatRange { first: 1, last: 3 });
    /// assert_eq!(WingbeatRange::parse("2")?, WingbeatRange { first: 2, last: 2 });
    /// assert!(WingbeatRange::parse("3-1").is_err());
    /// # Ok::<(), danaus_analysis::identify::IdentifyError>(())
    /// ```
    ///
    /// # Errors
    /// [`IdentifyError::TrainingWindow`] naming the text.
    pub fn parse(text: &str) -> Result<Self, IdentifyError> {
        let bad = |reason: &str| IdentifyError::TrainingWindow {
            window: text.to_string(),
            reason: reason.to_string(),
        };
        let number = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad("expected `FIRST-LAST` or `N`, wingbeats counted from 1"))
        };
        let (first, last) = match text.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => {
                let n = number(text)?;
                (n, n)
            }
        };
        if first == 0 || last < first {
            return Err(bad(
                "wingbeats count from 1 and the last may not precede the first",
            ));
        }
        Ok(Self { first, last })
    }

    /// Checks the range against the `available` complete wingbeats of a recording.
    ///
    /// # Errors
    /// [`IdentifyError::TrainingWindow`] when `last > available`.
    pub fn check(&self, available: usize) -> Result<(), IdentifyError> {
        if self.last > available {
            return Err(IdentifyError::TrainingWindow {
                window: self.to_string(),
                reason: format!(
                    "the recording holds only {available} complete wingbeat{}",
                    if available == 1 { "" } else { "s" }
                ),
            });
        }
        Ok(())
    }

    /// `true` when wingbeat `k` (from 1) is in the range.
    pub fn contains(&self, k: usize) -> bool {
        (self.first..=self.last).contains(&k)
    }
}

impl std::fmt::Display for WingbeatRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}-{}", self.first, self.last)
    }
}

/// What the residual of an identification compares with the recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FitTarget {
    /// The thorax position and velocity (the default).
    #[default]
    Trajectory,
    /// The measured force `m x_ddot - m g e3` (Fig. 12) from the recorded acceleration.
    Force,
    /// Both, stacked.
    Both,
}

impl FitTarget {
    /// Every target's name, as [`Self::parse`] accepts them.
    pub const NAMES: &'static str = "trajectory, force, both";

    /// `trajectory`, `force` or `both`.
    ///
    /// ```
    /// use danaus_analysis::identify::FitTarget;
    /// assert_eq!(FitTarget::parse("both")?, FitTarget::Both);
    /// let e = FitTarget::parse("energy").unwrap_err().to_string();
    /// assert_eq!(e, "fit target `energy` does not exist (known: trajectory, force, both)");
    /// # Ok::<(), danaus_analysis::identify::IdentifyError>(())
    /// ```
    ///
    /// # Errors
    /// [`IdentifyError::UnknownFit`] naming the text.
    pub fn parse(text: &str) -> Result<Self, IdentifyError> {
        match text.trim() {
            "trajectory" => Ok(Self::Trajectory),
            "force" => Ok(Self::Force),
            "both" => Ok(Self::Both),
            other => Err(IdentifyError::UnknownFit {
                name: other.to_string(),
                known: Self::NAMES,
            }),
        }
    }

    /// The target's name (`trajectory`, `force`, `both`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Trajectory => "trajectory",
            Self::Force => "force",
            Self::Both => "both",
        }
    }

    /// Whether the residual holds the position and velocity rows.
    pub fn trajectory(self) -> bool {
        matches!(self, Self::Trajectory | Self::Both)
    }

    /// Whether the residual holds the force rows.
    pub fn force(self) -> bool {
        matches!(self, Self::Force | Self::Both)
    }
}

/// The equations of motion an identification flies (`--model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IdentifyModel {
    /// The prescribed thorax, model (63): the thorax attitude from the fitted kinematics,
    /// its position free; single shooting from the first frame ([`super::identify`]).
    #[default]
    Position,
    /// The free thorax, model (62): the thorax position and attitude free, the wings and
    /// abdomen prescribed; multiple shooting, one segment per training wingbeat
    /// ([`super::identify_thorax`]).
    Thorax,
}

impl IdentifyModel {
    /// Every model's name, as [`Self::parse`] accepts them.
    pub const NAMES: &'static str = "position, thorax";

    /// `position` (model (63)) or `thorax` (model (62)).
    ///
    /// ```
    /// use danaus_analysis::identify::IdentifyModel;
    /// assert_eq!(IdentifyModel::parse("position")?, IdentifyModel::Position);
    /// assert_eq!(IdentifyModel::parse("thorax")?, IdentifyModel::Thorax);
    /// assert_eq!(IdentifyModel::Thorax.equation(), "(62)");
    /// let e = IdentifyModel::parse("wings").unwrap_err().to_string();
    /// assert_eq!(e, "model `wings`: does not exist (known: position, thorax)");
    /// # Ok::<(), danaus_analysis::identify::IdentifyError>(())
    /// ```
    ///
    /// # Errors
    /// [`IdentifyError::Model`] naming the text and the known names.
    pub fn parse(text: &str) -> Result<Self, IdentifyError> {
        match text.trim() {
            "position" => Ok(Self::Position),
            "thorax" => Ok(Self::Thorax),
            other => Err(IdentifyError::Model {
                name: other.to_string(),
                reason: format!("does not exist (known: {})", Self::NAMES),
            }),
        }
    }

    /// The model's name (`position`, `thorax`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Position => "position",
            Self::Thorax => "thorax",
        }
    }

    /// The paper's equation: `(63)` or `(62)`.
    pub fn equation(self) -> &'static str {
        match self {
            Self::Position => "(63)",
            Self::Thorax => "(62)",
        }
    }
}
