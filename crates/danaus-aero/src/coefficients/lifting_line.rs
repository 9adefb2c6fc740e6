//! Translational coefficients from first principles for the wing's aspect ratio: a
//! lifting-line lift slope and the leading-edge suction analogy (not a fit).

use serde::{Deserialize, Serialize};

use danaus_morphology::WingPlanform;

use super::ForceCoefficients;
use crate::AeroError;

/// The translational coefficients of a low-aspect-ratio flat plate with separated,
/// leading-edge-vortex flow, built from its aspect ratio alone (no robotic-wing fit):
///
/// - the attached-flow (potential) lift slope from Helmbold's (1942) lifting-surface
///   correction of Prandtl's lifting line, `K_p = a0 / (sqrt(1 + (a0 / (pi AR))^2) +
///   a0 / (pi AR))`, with the section slope `a0` (thin-airfoil theory: `2 pi`): it tends to
///   `a0` as `AR -> infinity` and to Jones' (1946) slender-wing `pi AR / 2` as `AR -> 0`;
/// - Polhamus' (1966, NASA TN D-3767) leading-edge suction analogy for the separated flow:
///   the suction the sharp leading edge cannot sustain reappears as a normal force, so the
///   resultant pressure force is normal to the plate,
///   `C_N = K_p sin a cos a + K_v sin^2 a`, giving
///   `C_L = C_N cos a = K_p sin a cos^2 a + K_v sin^2 a cos a` and
///   `C_D = C_N sin a + C_D0`, with the vortex-lift constant `K_v` (about `pi` for thin
///   low-aspect-ratio plates, Polhamus 1966; the value Taha, Hajj & Beran 2014, Aerosp.
///   Sci. Technol. 34, use for insect wings);
/// - the zero-lift (profile) drag `C_D0 = k / sqrt(Re)` at the wing's Reynolds number
///   ([`wing_reynolds_number`]), [`ProfileDrag`]: by default Ellington's (1984, part VI)
///   `k = 7` for insect wings, or the laminar (Blasius) skin friction of an infinitely
///   thin plate on both faces, `k = 2 x 1.328`, its lower bound.
///
/// The aspect ratio is that of **one wing**, `AR = l^2 / S` (eq. 11,
/// [`WingPlanform::aspect_ratio`]): a revolving or flapping wing sheds a root vortex as
/// well as a tip vortex (its wings are apart at the roots by the thorax and meet only at
/// stroke reversal), so each wing bounds its own wake, and the robotic-wing measurements the
/// model replaces were made on a single wing. Validity: attached-plus-LEV flow of a thin
/// plate, `AR` of order 1 to 10 (Helmbold's formula holds to a few per cent for unswept
/// wings there), `Re` from about 100 (Blasius' friction is a high-`Re` asymptote and
/// underestimates below; Ellington's correlation was drawn from insect wings at `Re` 10 to
/// 1e4) to the laminar limit `~ 5e5`.
///
/// `aspect_ratio` and `reynolds` may be left unset (`None`) in a scenario and resolved
/// against the wing ([`crate::AeroOptions::resolved_for_wing`]); a model is only built from
/// resolved values ([`crate::AeroOptions::validate`] refuses unset ones).
///
/// ```
/// use danaus_aero::{ForceCoefficients, LiftingLineSuction};
/// let m = LiftingLineSuction { aspect_ratio: Some(3.0), reynolds: Some(150.0), ..Default::default() };
/// // Small angles: C_L = K_p alpha + K_v alpha^2 + O(alpha^3), the lifting-line slope.
/// let a = 1e-4;
/// assert!((m.lift(a) / a - m.potential_lift_slope()).abs() < 4.0 * a);
/// // Broadside: no lift, the drag is K_v + C_D0.
/// let broadside = std::f64::consts::FRAC_PI_2;
/// assert!(m.lift(broadside).abs() < 1e-15);
/// assert!((m.drag(broadside) - (std::f64::consts::PI + m.zero_lift_drag())).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LiftingLineSuction {
    /// Aspect ratio of one wing `AR = l^2 / S`; `None` (default, omitted from the TOML):
    /// the planform's, set by [`crate::AeroOptions::resolved_for_wing`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
    /// The wing's Reynolds number for the friction drag; `None` (default, omitted): set by
    /// [`crate::AeroOptions::resolved_for_wing`] from the mean chord and the mean wingtip
    /// speed ([`wing_reynolds_number`], [`mean_tip_speed`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reynolds: Option<f64>,
    /// The section lift slope `a0` (1/rad), default `2 pi` (thin-airfoil theory).
    pub section_lift_slope: f64,
    /// The vortex-lift constant `K_v`, default `pi` (Polhamus 1966).
    pub vortex_lift: f64,
    /// The zero-lift drag `C_D0 = k / sqrt(Re)`, default [`ProfileDrag::InsectWings`].
    pub profile_drag: ProfileDrag,
}

/// The zero-lift (profile) drag coefficient `C_D0 = k / sqrt(Re)` of
/// [`LiftingLineSuction`], `Re` the wing's Reynolds number.
///
/// ```
/// use danaus_aero::ProfileDrag;
/// assert_eq!(ProfileDrag::InsectWings.coefficient(100.0), 0.7);
/// assert_eq!(ProfileDrag::LaminarPlate.coefficient(100.0), 0.2656);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProfileDrag {
    /// `k = 7`: Ellington's (1984, Phil. Trans. R. Soc. Lond. B 305, part VI) profile drag
    /// coefficient of insect wings, drawn from drag measured on wings near zero incidence
    /// over `Re` 10 to 1e4 (thickness, veins, the leading edge and the low-`Re` boundary
    /// layer included). Used there as the whole profile drag, it leaves out the pressure
    /// drag at a stroke's large angles of attack, which the normal force `C_N sin a`
    /// supplies here.
    #[default]
    InsectWings,
    /// `k = 2 x 1.328`: Blasius' laminar skin friction on both faces of an infinitely thin
    /// flat plate aligned with the flow, the lower bound of the profile drag.
    LaminarPlate,
}

impl ProfileDrag {
    /// The constant `k` of `C_D0 = k / sqrt(Re)`.
    pub fn constant(self) -> f64 {
        match self {
            Self::InsectWings => 7.0,
            Self::LaminarPlate => 2.0 * 1.328,
        }
    }

    /// `C_D0 = k / sqrt(Re)` at the Reynolds number `re`.
    pub fn coefficient(self, re: f64) -> f64 {
        self.constant() / re.sqrt()
    }
}

impl Default for LiftingLineSuction {
    fn default() -> Self {
        Self {
            aspect_ratio: None,
            reynolds: None,
            section_lift_slope: 2.0 * std::f64::consts::PI,
            vortex_lift: std::f64::consts::PI,
            profile_drag: ProfileDrag::default(),
        }
    }
}

/// Helmbold's (1942) lift slope of an unswept wing of aspect ratio `aspect_ratio` with the
/// section slope `a0`: `a0 / (sqrt(1 + (a0 / (pi AR))^2) + a0 / (pi AR))` (1/rad).
pub fn helmbold_lift_slope(aspect_ratio: f64, a0: f64) -> f64 {
    let x = a0 / (std::f64::consts::PI * aspect_ratio);
    a0 / ((1.0 + x * x).sqrt() + x)
}

/// The mean wingtip speed `2 Phi f R` (m/s) of a wing of length `span` = R (m) flapping
/// with the peak-to-peak amplitude `stroke_amplitude` = Phi (rad) at `frequency` f (Hz):
/// the tip travels `2 Phi R` per wingbeat (Ellington 1984, part III).
pub fn mean_tip_speed(span: f64, stroke_amplitude: f64, frequency: f64) -> f64 {
    2.0 * stroke_amplitude * frequency * span
}

/// The wing's Reynolds number `Re = U c_bar / nu` for a reference speed `U` (m/s; the
/// mean wingtip speed [`mean_tip_speed`] in hover, as Ellington 1984 defines it), the mean
/// chord `c_bar = S / l` of `planform` and the kinematic viscosity `nu` (m^2/s).
pub fn wing_reynolds_number(planform: &WingPlanform, reference_speed: f64, nu: f64) -> f64 {
    reference_speed * planform.mean_chord() / nu
}

impl LiftingLineSuction {
    /// The attached-flow lift slope `K_p` ([`helmbold_lift_slope`] at the aspect ratio);
    /// NaN while the aspect ratio is unset.
    pub fn potential_lift_slope(&self) -> f64 {
        self.aspect_ratio.map_or(f64::NAN, |ar| {
            helmbold_lift_slope(ar, self.section_lift_slope)
        })
    }

    /// The zero-lift drag `C_D0 = k / sqrt(Re)` ([`ProfileDrag`]); NaN while the Reynolds
    /// number is unset.
    pub fn zero_lift_drag(&self) -> f64 {
        self.reynolds
            .map_or(f64::NAN, |re| self.profile_drag.coefficient(re))
    }

    /// The same model with `aspect_ratio` and `reynolds` set where they are unset.
    pub fn resolved(&self, aspect_ratio: f64, reynolds: f64) -> Self {
        Self {
            aspect_ratio: self.aspect_ratio.or(Some(aspect_ratio)),
            reynolds: self.reynolds.or(Some(reynolds)),
            ..*self
        }
    }

    /// The normal-force coefficient `C_N = K_p sin a cos a + K_v sin^2 a`.
    #[inline]
    pub fn normal(&self, alpha: f64) -> f64 {
        let (s, c) = alpha.sin_cos();
        self.potential_lift_slope() * s * c + self.vortex_lift * s * s
    }

    /// Check the parameters.
    ///
    /// # Errors
    /// [`AeroError::Unresolved`] for an unset aspect ratio or Reynolds number,
    /// [`AeroError::InvalidOption`] for a value out of range.
    pub fn validate(&self) -> Result<(), AeroError> {
        let positive = |field: &'static str, v: Option<f64>| match v {
            None => Err(AeroError::Unresolved {
                field,
                reason: "set it, or resolve it from the wing with AeroOptions::resolved_for_wing",
            }),
            Some(v) if v.is_finite() && v > 0.0 => Ok(()),
            Some(v) => Err(AeroError::InvalidOption {
                field,
                value: v,
                reason: "must be positive and finite",
            }),
        };
        positive("coefficients.aspect_ratio", self.aspect_ratio)?;
        positive("coefficients.reynolds", self.reynolds)?;
        if !(self.section_lift_slope.is_finite() && self.section_lift_slope > 0.0) {
            return Err(AeroError::InvalidOption {
                field: "coefficients.section_lift_slope",
                value: self.section_lift_slope,
                reason: "must be positive and finite (1/rad)",
            });
        }
        if !(self.vortex_lift.is_finite() && self.vortex_lift >= 0.0) {
            return Err(AeroError::InvalidOption {
                field: "coefficients.vortex_lift",
                value: self.vortex_lift,
                reason: "must be finite and non-negative",
            });
        }
        Ok(())
    }
}

impl ForceCoefficients for LiftingLineSuction {
    #[inline]
    fn lift(&self, alpha: f64) -> f64 {
        self.normal(alpha) * alpha.cos()
    }
    #[inline]
    fn drag(&self, alpha: f64) -> f64 {
        self.normal(alpha) * alpha.sin() + self.zero_lift_drag()
    }
    fn is_analytic(&self) -> bool {
        true
    }
}

/// Where a fitted coefficient model was measured: the Reynolds-number and aspect-ratio
/// ranges of its data, so that a scenario running it elsewhere can be warned
/// ([`crate::CoefficientModel::fitted_range`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedRange {
    /// The Reynolds numbers of the data `(lo, hi)`.
    pub reynolds: (f64, f64),
    /// The aspect ratios (one wing, `l^2 / S`) of the data `(lo, hi)`.
    pub aspect_ratio: (f64, f64),
    /// Where the fit and the ranges come from.
    pub source: &'static str,
}

impl FittedRange {
    /// The robotic fruit-fly wing of Dickinson, Lehmann & Sane (1999) and Sane & Dickinson
    /// (2001): `Re` about 100 to 200, and the Drosophila planform's aspect ratio
    /// `R / c_bar = 2.02 / 0.67` mm (Berman & Wang 2007, Table 1), whose last digits give the
    /// interval `[2.015 / 0.675, 2.025 / 0.665]`.
    pub const ROBOTIC_FRUIT_FLY: FittedRange = FittedRange {
        reynolds: (100.0, 200.0),
        aspect_ratio: (2.015 / 0.675, 2.025 / 0.665),
        source: "Sane & Dickinson 2001 (J. Exp. Biol. 204), one robotic Drosophila wing",
    };

    /// Whether a wing of Reynolds number `reynolds` and aspect ratio `aspect_ratio` lies
    /// in the fitted ranges (bounds included).
    pub fn contains(&self, reynolds: f64, aspect_ratio: f64) -> bool {
        (self.reynolds.0..=self.reynolds.1).contains(&reynolds)
            && (self.aspect_ratio.0..=self.aspect_ratio.1).contains(&aspect_ratio)
    }

    /// A one-line warning when the wing lies outside the fitted ranges, `None` inside.
    pub fn warning(&self, reynolds: f64, aspect_ratio: f64) -> Option<String> {
        if self.contains(reynolds, aspect_ratio) {
            return None;
        }
        Some(format!(
            "the fitted coefficient model ({}) was measured at Re {:.0}-{:.0} and aspect \
             ratio {:.2}-{:.2}; this wing has Re {reynolds:.0} and aspect ratio {aspect_ratio:.2}",
            self.source, self.reynolds.0, self.reynolds.1, self.aspect_ratio.0, self.aspect_ratio.1
        ))
    }
}
