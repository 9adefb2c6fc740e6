//! Marker sets: which label plays which role (paper Fig. 10(a)), as TOML.
//!
//! ```toml
//! thorax_front = "T1"          # toward the head
//! thorax_back = "T2"
//! abdomen = ["A1", "A2"]       # the abdomen axis runs from their midpoint toward T2
//! right_wing = ["RW1", "RW2", "RW3"]
//! left_wing = ["LW1", "LW2", "LW3"]
//! right_hindwing = ["RHW1"]    # optional
//! left_hindwing = ["LHW1"]     # optional
//! hindwings_in_wing_plane = false
//! thorax_spacing = [0.001, 0.02]  # plausible T1-T2 distance (m); optional
//! marker_reach = 0.1           # farthest plausible marker from the thorax centre (m); optional
//! ```
//!
//! The roles are checked against the body they imply (`crate::process_trial`): the
//! abdomen must lie behind the thorax (`thorax_front` ahead of `thorax_back`), the right
//! wing's markers on the body's right and the left wing's on its left, and every marker
//! within `marker_reach` of the thorax; otherwise a [`MocapError::Anatomy`] names the
//! roles.
//!
//! The order of the wing markers fixes the sign of the wing normal: for the right wing the
//! normal `r_z` has a non-negative dot product with the polygon normal
//! `sum_i (m_i - root) x (m_(i+1) - root)`, for the left wing a non-positive one (its frame is
//! the mirror image, paper section II.B). The default order makes `r_z`, `l_z` ventral at
//! rest for the recorded Monarch.

use serde::{Deserialize, Serialize};

use crate::{MocapError, Result, Trial};

/// The roles of the markers of a trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerSet {
    /// Thorax marker toward the head (`T1`); `b_x` runs along `T1 - T2`.
    pub thorax_front: String,
    /// Thorax marker toward the abdomen (`T2`).
    pub thorax_back: String,
    /// The two abdomen markers (`A1`, `A2`); their midpoint is the abdomen's far point.
    pub abdomen: Vec<String>,
    /// Right forewing markers, at least two; their order fixes the normal's sign.
    pub right_wing: Vec<String>,
    /// Left forewing markers, at least two; their order fixes the normal's sign.
    pub left_wing: Vec<String>,
    /// Optional right hindwing markers.
    #[serde(default)]
    pub right_hindwing: Vec<String>,
    /// Optional left hindwing markers.
    #[serde(default)]
    pub left_hindwing: Vec<String>,
    /// Fit the wing planes through the hindwing markers as well (the paper uses the three
    /// forewing markers only; default `false`).
    #[serde(default)]
    pub hindwings_in_wing_plane: bool,
    /// The plausible range `[min, max]` (m) of the median `thorax_front`-`thorax_back`
    /// distance; outside it the trial's length unit is taken to be wrong
    /// ([`MocapError::ImplausibleScale`]). Default [`MONARCH_THORAX_SPACING`].
    #[serde(default = "monarch_thorax_spacing")]
    pub thorax_spacing: [f64; 2],
    /// The largest plausible median distance (m) of any marker of the set from the thorax
    /// centre (the midpoint of `thorax_front` and `thorax_back`); a marker beyond it is
    /// taken to be in another length unit than the rest ([`MocapError::Anatomy`]).
    /// Default [`MONARCH_MARKER_REACH`].
    #[serde(default = "monarch_marker_reach")]
    pub marker_reach: f64,
}

/// The Monarch's plausible thorax-marker distance, 1 to 20 mm: the recorded trial has
/// 3.6 mm, the synthetic Monarch 7.3 mm, the thorax is about a centimetre long. The range
/// lies within a factor 10 of both, so a units row off by 10 (`cm` for `mm`) or 1000
/// (`m` for `mm`) falls outside it.
pub const MONARCH_THORAX_SPACING: [f64; 2] = [1e-3, 2e-2];

fn monarch_thorax_spacing() -> [f64; 2] {
    MONARCH_THORAX_SPACING
}

/// The Monarch's marker reach, 0.1 m: a marker on the body lies within a wing length
/// plus half a thorax of the thorax centre (61 mm + 7 mm, paper Table 1: span `l` =
/// 61 mm, `h_B` = 14.6 mm), and 0.1 m leaves half as much again for where the markers
/// sit. A marker whose coordinates are in metres or centimetres under a millimetre row
/// lands at a thousandth or tenth of its lab position, near the lab origin, as far from
/// the body as the flight is from that origin (metres in a capture volume).
pub const MONARCH_MARKER_REACH: f64 = 0.1;

fn monarch_marker_reach() -> f64 {
    MONARCH_MARKER_REACH
}

impl Default for MarkerSet {
    fn default() -> Self {
        Self::monarch()
    }
}

/// Indices of the roles in a particular trial.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MarkerIndices {
    /// `T1`.
    pub thorax_front: usize,
    /// `T2`.
    pub thorax_back: usize,
    /// `A1`, `A2`.
    pub abdomen: Vec<usize>,
    /// Markers of the right wing plane (forewing, then hindwing if used).
    pub right_wing: Vec<usize>,
    /// Markers of the left wing plane.
    pub left_wing: Vec<usize>,
}

impl MarkerSet {
    /// The paper's 12-marker Monarch set (section V.B, Fig. 10(a)).
    pub fn monarch() -> Self {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        Self {
            thorax_front: "T1".into(),
            thorax_back: "T2".into(),
            abdomen: s(&["A1", "A2"]),
            right_wing: s(&["RW1", "RW2", "RW3"]),
            left_wing: s(&["LW1", "LW2", "LW3"]),
            right_hindwing: s(&["RHW1"]),
            left_hindwing: s(&["LHW1"]),
            hindwings_in_wing_plane: false,
            thorax_spacing: MONARCH_THORAX_SPACING,
            marker_reach: MONARCH_MARKER_REACH,
        }
    }

    /// Parses and validates a marker-set TOML document.
    ///
    /// # Errors
    /// [`MocapError::MarkerSet`] for bad TOML or as [`MarkerSet::validate`].
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let set: Self = toml::from_str(text).map_err(|e| MocapError::MarkerSet(e.to_string()))?;
        set.validate()?;
        Ok(set)
    }

    /// The marker set as TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a marker set always serialises")
    }

    /// Checks counts, that no label has two roles and that the thorax spacing range is a
    /// positive interval.
    ///
    /// # Errors
    /// [`MocapError::MarkerSet`] naming the role or label.
    pub fn validate(&self) -> Result<()> {
        let [min, max] = self.thorax_spacing;
        if !(min > 0.0 && min < max && max.is_finite()) {
            return Err(MocapError::MarkerSet(format!(
                "thorax_spacing [{min}, {max}] is not a positive interval"
            )));
        }
        if !(self.marker_reach > max && self.marker_reach.is_finite()) {
            return Err(MocapError::MarkerSet(format!(
                "marker_reach {} m is not finite and above the largest thorax spacing {max} m",
                self.marker_reach
            )));
        }
        if self.abdomen.len() != 2 {
            return Err(MocapError::MarkerSet(format!(
                "abdomen needs exactly 2 markers, has {}",
                self.abdomen.len()
            )));
        }
        for (role, v) in [
            ("right_wing", &self.right_wing),
            ("left_wing", &self.left_wing),
        ] {
            if v.len() < 2 {
                return Err(MocapError::MarkerSet(format!(
                    "{role} needs at least 2 markers, has {}",
                    v.len()
                )));
            }
        }
        let all = self.roles();
        for (i, (name, role)) in all.iter().enumerate() {
            if name.is_empty() {
                return Err(MocapError::MarkerSet(format!("{role} has an empty label")));
            }
            if let Some((_, other)) = all[..i].iter().find(|(n, _)| n == name) {
                return Err(MocapError::MarkerSet(format!(
                    "label {name:?} is both {other} and {role}"
                )));
            }
        }
        Ok(())
    }

    /// Every label with its role name.
    pub fn roles(&self) -> Vec<(String, String)> {
        let mut out = vec![
            (self.thorax_front.clone(), "thorax_front".to_string()),
            (self.thorax_back.clone(), "thorax_back".to_string()),
        ];
        for (role, v) in [
            ("abdomen", &self.abdomen),
            ("right_wing", &self.right_wing),
            ("left_wing", &self.left_wing),
            ("right_hindwing", &self.right_hindwing),
            ("left_hindwing", &self.left_hindwing),
        ] {
            out.extend(v.iter().map(|n| (n.clone(), role.to_string())));
        }
        out
    }

    /// The labels the pipeline needs (thorax, abdomen, wing-plane markers).
    pub fn required(&self) -> Vec<(String, String)> {
        self.roles()
            .into_iter()
            .filter(|(_, role)| self.hindwings_in_wing_plane || !role.ends_with("hindwing"))
            .collect()
    }

    /// Looks the roles up in a trial.
    ///
    /// # Errors
    /// [`MocapError::MissingMarker`] for a required marker that is absent, or as
    /// [`MarkerSet::validate`].
    pub fn resolve(&self, trial: &Trial) -> Result<MarkerIndices> {
        self.validate()?;
        let find = |name: &String, role: &str| {
            trial
                .marker_index(name)
                .ok_or_else(|| MocapError::MissingMarker {
                    source_name: trial.source.clone(),
                    name: name.clone(),
                    role: role.to_string(),
                })
        };
        let list =
            |v: &[String], role: &str| v.iter().map(|n| find(n, role)).collect::<Result<Vec<_>>>();
        let thorax_front = find(&self.thorax_front, "thorax_front")?;
        let thorax_back = find(&self.thorax_back, "thorax_back")?;
        let abdomen = list(&self.abdomen, "abdomen")?;
        let mut right_wing = list(&self.right_wing, "right_wing")?;
        let mut left_wing = list(&self.left_wing, "left_wing")?;
        if self.hindwings_in_wing_plane {
            right_wing.extend(list(&self.right_hindwing, "right_hindwing")?);
            left_wing.extend(list(&self.left_hindwing, "left_hindwing")?);
        }
        Ok(MarkerIndices {
            thorax_front,
            thorax_back,
            abdomen,
            right_wing,
            left_wing,
        })
    }
}
