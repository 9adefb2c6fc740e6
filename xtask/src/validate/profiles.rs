//! The aerodynamic-profile table: what each term of the `extended` profile does to the
//! trial run, alone over the paper's model and removed from the whole profile
//! (`docs/aerodynamics.md`, "Effect on the recorded flight").
//!
//! The terms: the momentum induced flow (`danaus_dynamics::wake::Wake`, updated every
//! wingbeat; one more row holds it frozen at the start),
//! the thorax's and abdomen's own loads, and the first-principles (lifting-line and
//! leading-edge suction) coefficients in place of the Sane-Dickinson fit, and the chordwise
//! physics (the impulse-form added mass with its Munk moment, each station's own pitching
//! axis from the planform, the forces at their chordwise points).

use danaus::Resolved;
use danaus::aero::induced::FreeFlightWake;
use danaus::aero::{AeroOptions, AeroProfile, CoefficientModel, ProfileDrag};
use danaus::simulate::FlightSummary;

use super::errata::{ErrataRow, relative_rows};
use crate::error::XtaskError;

/// One term of the `extended` profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// `[aero.induced]`.
    Induced,
    /// `[aero.body]`.
    Bodies,
    /// `coefficients = lifting-line`.
    Coefficients,
    /// The chordwise physics: the impulse-form added mass, the planform's pitching axis,
    /// the forces at their chordwise points.
    Chordwise,
}

impl Term {
    /// The three, in the order of the table.
    pub const ALL: [Term; 4] = [
        Term::Induced,
        Term::Bodies,
        Term::Coefficients,
        Term::Chordwise,
    ];

    /// The row label.
    pub fn label(self) -> &'static str {
        match self {
            Term::Induced => "the induced flow (momentum wake, per wingbeat)",
            Term::Bodies => "the thorax's and abdomen's own loads",
            Term::Coefficients => "lifting-line coefficients (for Sane-Dickinson)",
            Term::Chordwise => "the chordwise physics (impulse added mass, planform axis)",
        }
    }

    /// Sets the term in `to` to its value in `from`.
    fn copy(self, from: &AeroOptions, to: &mut AeroOptions) {
        match self {
            Term::Induced => to.induced = from.induced,
            Term::Bodies => to.body = from.body,
            Term::Coefficients => to.coefficients = from.coefficients.clone(),
            Term::Chordwise => {
                to.added_mass = from.added_mass;
                to.added_mass_form = from.added_mass_form;
                to.pitch_axis_source = from.pitch_axis_source;
                to.chordwise = from.chordwise;
            }
        }
    }
}

/// Runs the table on the validation's trial run `base` (paper profile) against the
/// measured means: the paper, `extended`, each term alone over the paper, the profile
/// without each term, the profile with the wake frozen at the start. The excess explained is relative to the paper's row.
///
/// # Errors
/// A failing simulation (or induced-flow fixed point).
pub fn profile_impact(
    base: &Resolved,
    measured: &FlightSummary,
) -> Result<Vec<ErrataRow>, XtaskError> {
    let paper = AeroProfile::Paper.options();
    let extended = AeroProfile::Extended.options();
    let with = |aero: AeroOptions| {
        let mut r = base.clone();
        r.scenario.dynamics.aero = aero;
        r
    };
    let mut cases = vec![
        ("paper".to_string(), with(paper.clone())),
        ("extended".to_string(), with(extended.clone())),
    ];
    for t in Term::ALL {
        let mut o = paper.clone();
        t.copy(&extended, &mut o);
        cases.push((format!("paper + {}", t.label()), with(o)));
    }
    for t in Term::ALL {
        let mut o = extended.clone();
        t.copy(&paper, &mut o);
        cases.push((format!("extended - {}", t.label()), with(o)));
    }
    let mut frozen = extended.clone();
    frozen.induced.free_flight = FreeFlightWake::Frozen;
    cases.push((
        "extended, the wake frozen at the start".into(),
        with(frozen),
    ));
    let mut plate = extended.clone();
    if let CoefficientModel::LiftingLine(c) = &mut plate.coefficients {
        c.profile_drag = ProfileDrag::LaminarPlate;
    }
    cases.push((
        "extended, the thin plate's laminar zero-lift drag".into(),
        with(plate),
    ));
    debug_assert!(matches!(
        extended.coefficients,
        CoefficientModel::LiftingLine(_)
    ));
    relative_rows(&cases, measured)
}
