//! The named starting points of [`AeroOptions`]: `paper`, `as-run`, `extended`.

use serde::{Deserialize, Serialize};

use super::{
    AddedMassForm, AeroOptions, ChordwiseOptions, PitchAxisSource, SpanQuadrature, VelocityModel,
};
use crate::{AeroError, BodyAeroOptions, CoefficientModel, InducedFlowOptions, LiftingLineSuction};

/// A named starting point of [`AeroOptions`] (TOML `profile`, kebab-case).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AeroProfile {
    /// The model as the paper prints it, errata applied: `AeroOptions::default()`
    /// (default).
    #[default]
    Paper,
    /// The paper's model as its authors ran it: no rotational force, eq. (18) as printed,
    /// the plain sum over 50 equal span stations (the aerodynamic choices of
    /// `data/scenarios/monarch_paper_asrun.toml`; its hand-tuned kinematics and Table 1
    /// wing mass centre belong to the kinematics and morphology).
    AsRun,
    /// Everything beyond the paper this crate has: the momentum induced flow, the body
    /// aerodynamics, the first-principles coefficients [`LiftingLineSuction`] (whose
    /// aspect ratio and Reynolds number are resolved against each wing,
    /// [`AeroOptions::resolved_for_wing`]) and the chordwise physics: the impulse-form
    /// added mass with its Munk moment, each station's own pitching axis from the
    /// planform ([`PitchAxisSource::Planform`]) and the forces at their chordwise points
    /// ([`ChordwiseOptions`], the feathering moment).
    Extended,
}

impl AeroProfile {
    /// The TOML name (`"paper"`, `"as-run"`, `"extended"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::AsRun => "as-run",
            Self::Extended => "extended",
        }
    }

    /// The profile of a TOML name.
    ///
    /// # Errors
    /// [`AeroError::UnknownProfile`].
    pub fn from_name(name: &str) -> Result<Self, AeroError> {
        match name {
            "paper" => Ok(Self::Paper),
            "as-run" => Ok(Self::AsRun),
            "extended" => Ok(Self::Extended),
            _ => Err(AeroError::UnknownProfile {
                name: name.to_owned(),
            }),
        }
    }

    /// The options of the profile, before any explicit key.
    pub fn options(self) -> AeroOptions {
        let paper = AeroOptions::default();
        match self {
            Self::Paper => paper,
            Self::AsRun => AeroOptions {
                profile: self,
                rotational_force: false,
                velocity: VelocityModel::FullAsPrinted,
                span_quadrature: SpanQuadrature::EqualStations,
                nodes: 50,
                ..paper
            },
            Self::Extended => AeroOptions {
                profile: self,
                coefficients: CoefficientModel::LiftingLine(LiftingLineSuction::default()),
                added_mass: true,
                added_mass_form: AddedMassForm::Impulse,
                pitch_axis_source: PitchAxisSource::Planform,
                chordwise: Some(ChordwiseOptions::default()),
                induced: InducedFlowOptions {
                    enabled: true,
                    ..InducedFlowOptions::default()
                },
                body: BodyAeroOptions {
                    enabled: true,
                    ..BodyAeroOptions::default()
                },
                ..paper
            },
        }
    }
}
