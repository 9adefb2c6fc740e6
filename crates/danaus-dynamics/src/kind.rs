//! [`ModelKind`]: which of the three equations of motion of section IV is integrated.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The three models of the paper's section IV, by what is prescribed.
///
/// TOML and the command line name them in kebab case (`prescribed-thorax`,
/// `prescribed-wings`, `full`); the aliases `position` (63), `thorax` (62) and the
/// equation numbers `63`, `62`, `57` are accepted too.
///
/// ```
/// use danaus_dynamics::ModelKind;
/// assert_eq!("thorax".parse::<ModelKind>()?, ModelKind::PrescribedWings);
/// assert_eq!(ModelKind::PrescribedThorax.equation(), "(63)");
/// assert_eq!(ModelKind::Full.to_string(), "full (57)");
/// # Ok::<(), danaus_dynamics::kind::UnknownModelKind>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// Prescribed wings, abdomen and thorax attitude; only the thorax position is free,
    /// eq. (63) ([`crate::PrescribedThoraxModel`]).
    #[default]
    #[serde(alias = "position", alias = "63")]
    PrescribedThorax,
    /// Prescribed wings and abdomen; the thorax position and attitude are free, eq. (62)
    /// ([`crate::PrescribedWingsModel`]).
    #[serde(alias = "thorax", alias = "62")]
    PrescribedWings,
    /// Thorax, both wings and abdomen all free, driven by joint torques, eq. (57)
    /// ([`crate::FullModel`]).
    #[serde(alias = "57")]
    Full,
}

impl ModelKind {
    /// The three models, from the most to the least prescribed: (63), (62), (57).
    pub const ALL: [ModelKind; 3] = [
        ModelKind::PrescribedThorax,
        ModelKind::PrescribedWings,
        ModelKind::Full,
    ];

    /// The name used in TOML, on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::PrescribedThorax => "prescribed-thorax",
            ModelKind::PrescribedWings => "prescribed-wings",
            ModelKind::Full => "full",
        }
    }

    /// The paper's equation number: `"(63)"`, `"(62)"` or `"(57)"`.
    pub fn equation(self) -> &'static str {
        match self {
            ModelKind::PrescribedThorax => "(63)",
            ModelKind::PrescribedWings => "(62)",
            ModelKind::Full => "(57)",
        }
    }
}

impl fmt::Display for ModelKind {
    /// `"<name> <equation>"`, e.g. `"prescribed-thorax (63)"`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.name(), self.equation())
    }
}

/// A model name that is none of [`ModelKind`]'s names or aliases.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown model `{0}` (expected prescribed-thorax | position | 63, \
     prescribed-wings | thorax | 62, or full | 57)"
)]
pub struct UnknownModelKind(pub String);

impl FromStr for ModelKind {
    type Err = UnknownModelKind;

    /// The kebab-case names and the aliases of [`ModelKind`], ASCII case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "prescribed-thorax" | "position" | "63" | "(63)" => Ok(ModelKind::PrescribedThorax),
            "prescribed-wings" | "thorax" | "62" | "(62)" => Ok(ModelKind::PrescribedWings),
            "full" | "57" | "(57)" => Ok(ModelKind::Full),
            _ => Err(UnknownModelKind(s.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every name and alias parses the same way through `FromStr` and serde, and the
    /// canonical name round-trips.
    #[test]
    fn names_and_aliases_agree_between_from_str_and_serde() {
        #[derive(Deserialize)]
        struct T {
            model: ModelKind,
        }
        let cases = [
            ("prescribed-thorax", ModelKind::PrescribedThorax),
            ("position", ModelKind::PrescribedThorax),
            ("63", ModelKind::PrescribedThorax),
            ("prescribed-wings", ModelKind::PrescribedWings),
            ("thorax", ModelKind::PrescribedWings),
            ("62", ModelKind::PrescribedWings),
            ("full", ModelKind::Full),
            ("57", ModelKind::Full),
        ];
        for (name, kind) in cases {
            assert_eq!(name.parse::<ModelKind>().unwrap(), kind, "{name}");
            let t: T = toml::from_str(&format!("model = \"{name}\"")).unwrap();
            assert_eq!(t.model, kind, "{name}");
        }
        for kind in ModelKind::ALL {
            assert_eq!(kind.name().parse::<ModelKind>().unwrap(), kind);
            assert!(kind.to_string().ends_with(kind.equation()));
        }
        assert_eq!(ModelKind::ALL.len(), 3);
        let e = "rigid".parse::<ModelKind>().unwrap_err().to_string();
        assert!(e.contains("rigid") && e.contains("prescribed-wings"), "{e}");
        assert!(toml::from_str::<T>("model = \"rigid\"").is_err());
    }
}
