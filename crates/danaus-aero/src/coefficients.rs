//! Translational force coefficients `C_L(alpha)`, `C_D(alpha)` (paper section III.C).
//!
//! The angle of attack handed to a model is the paper's `alpha in [0, pi/2]` in radians,
//! eqs. (19)-(22). Four models are provided behind [`ForceCoefficients`]:
//! [`SaneDickinson`] (the paper's choice and the Monarch default), [`BermanWang`], a
//! [`Tabulated`] curve, and [`SignedTabulated`], a curve over the signed angle for cambered
//! wings (through [`ForceCoefficients::signed`]); [`CoefficientModel`] selects one in
//! [`crate::AeroOptions`].

use serde::{Deserialize, Serialize};

use crate::AeroError;

pub mod lifting_line;

pub use lifting_line::{
    FittedRange, LiftingLineSuction, ProfileDrag, helmbold_lift_slope, mean_tip_speed,
    wing_reynolds_number,
};

/// A lift/drag coefficient model: `C_L(alpha)` and `C_D(alpha)`, alpha in radians.
pub trait ForceCoefficients {
    /// Lift coefficient `C_L(alpha)` of eq. (23).
    fn lift(&self, alpha: f64) -> f64;
    /// Drag coefficient `C_D(alpha)` of eq. (25).
    fn drag(&self, alpha: f64) -> f64;
    /// Whether `C_L` and `C_D` are analytic in `alpha`, so that the model may evaluate them
    /// through a [`crate::CoefficientTable`] (a piecewise polynomial, checked against this
    /// model to `1e-14` when built). Default `false`: evaluated exactly at every element.
    fn is_analytic(&self) -> bool {
        false
    }
    /// The signed lift coefficient and the drag coefficient of a chord whose velocity
    /// relative to the air has the in-plane components `(u1, u3) = (e1.U, e3.U)`, not both
    /// zero: the lift acts along `C_L_signed (e2 x U)` (eq. 23 with its sign rule folded
    /// in). The default folds the angle of attack into `[0, pi/2]` (eqs. 19-22) and applies
    /// the paper's sign `sgn(U1 U3)`, so lift is odd in the signed angle: a flat plate. A
    /// model over the signed angle (a cambered wing, [`SignedTabulated`]) overrides it.
    #[inline]
    fn signed(&self, u1: f64, u3: f64) -> (f64, f64) {
        let (a1, a3) = (u1.abs(), u3.abs());
        // alpha (eqs. 19-22) through one `atan` of a ratio in [0, 1] (cheaper than
        // `atan2`'s special cases).
        let alpha = if a3 <= a1 {
            (a3 / a1).atan()
        } else {
            std::f64::consts::FRAC_PI_2 - (a1 / a3).atan()
        };
        (
            self.lift(alpha) * crate::velocity::sgn(u1 * u3),
            self.drag(alpha),
        )
    }
    /// Whether [`Self::signed`] is the model's own (over the signed angle) rather than the
    /// folded default. Default `false`.
    fn is_signed(&self) -> bool {
        false
    }
}

/// The Sane & Dickinson (2001) robotic-wing fit, with alpha in **degrees inside the
/// formula** (the fit as its authors published it; `docs/equations/danaus-aero.md`):
/// `C_L = 0.225 + 1.58 sin(2.13 alpha - 7.2)`, `C_D = 1.92 - 1.55 cos(2.04 alpha - 9.82)`,
/// i.e. `C_L = lift_mean + lift_amplitude sin(lift_slope alpha_deg + lift_offset_deg)` and
/// `C_D = drag_mean - drag_amplitude cos(drag_slope alpha_deg + drag_offset_deg)`, the
/// trigonometric arguments in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SaneDickinson {
    /// Mean lift coefficient (0.225).
    pub lift_mean: f64,
    /// Lift amplitude (1.58).
    pub lift_amplitude: f64,
    /// Lift slope in degrees per degree (2.13).
    pub lift_slope: f64,
    /// Lift phase in degrees (-7.2).
    pub lift_offset_deg: f64,
    /// Mean drag coefficient (1.92).
    pub drag_mean: f64,
    /// Drag amplitude (1.55).
    pub drag_amplitude: f64,
    /// Drag slope in degrees per degree (2.04).
    pub drag_slope: f64,
    /// Drag phase in degrees (-9.82).
    pub drag_offset_deg: f64,
}

impl Default for SaneDickinson {
    fn default() -> Self {
        Self {
            lift_mean: 0.225,
            lift_amplitude: 1.58,
            lift_slope: 2.13,
            lift_offset_deg: -7.2,
            drag_mean: 1.92,
            drag_amplitude: 1.55,
            drag_slope: 2.04,
            drag_offset_deg: -9.82,
        }
    }
}

impl ForceCoefficients for SaneDickinson {
    #[inline]
    fn lift(&self, alpha: f64) -> f64 {
        let a = alpha.to_degrees();
        self.lift_mean
            + self.lift_amplitude
                * (self.lift_slope * a + self.lift_offset_deg)
                    .to_radians()
                    .sin()
    }
    #[inline]
    fn drag(&self, alpha: f64) -> f64 {
        let a = alpha.to_degrees();
        self.drag_mean
            - self.drag_amplitude
                * (self.drag_slope * a + self.drag_offset_deg)
                    .to_radians()
                    .cos()
    }
    fn is_analytic(&self) -> bool {
        true
    }
}

/// The Berman & Wang (2007, J. Fluid Mech. 582) form `C_L = C_T sin 2 alpha`,
/// `C_D = C_D(0) cos^2 alpha + C_D(pi/2) sin^2 alpha` (the second coefficient is the drag
/// coefficient *at* `alpha = pi/2`, not `C_D pi / 2`), with the per-insect values of their
/// table: [`BermanWang::FRUIT_FLY`] (the default), [`BermanWang::BUMBLEBEE`],
/// [`BermanWang::HAWKMOTH`]. (Their rotational coefficient `C_R = pi` belongs to their
/// rotational force, not to these translational coefficients; see the crate's equation
/// notes.)
///
/// ```
/// use danaus_aero::{BermanWang, ForceCoefficients};
/// let fly = BermanWang::default();
/// assert_eq!(fly, BermanWang::FRUIT_FLY);
/// let a = 45f64.to_radians();
/// assert!((fly.lift(a) - 1.833).abs() < 1e-15); // C_T sin 90 deg
/// assert!((fly.drag(a) - 0.5 * (0.21 + 3.35)).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BermanWang {
    /// Lift amplitude `C_T` (fruit fly 1.833).
    pub c_t: f64,
    /// Drag at zero angle of attack `C_D(0)` (fruit fly 0.21).
    pub c_d0: f64,
    /// Drag at ninety degrees `C_D(pi/2)` (fruit fly 3.35).
    pub c_d_pi2: f64,
}

impl BermanWang {
    /// Fruit fly (*Drosophila*): `C_T = 1.833`, `C_D(0) = 0.21`, `C_D(pi/2) = 3.35`
    /// (Berman & Wang 2007, as transcribed; from Dickinson's robotic-wing data).
    pub const FRUIT_FLY: BermanWang = BermanWang {
        c_t: 1.833,
        c_d0: 0.21,
        c_d_pi2: 3.35,
    };
    /// Bumblebee: `C_T = 1.341`, `C_D(0) = 0`, `C_D(pi/2) = 2.93` (Berman & Wang 2007, as
    /// transcribed).
    pub const BUMBLEBEE: BermanWang = BermanWang {
        c_t: 1.341,
        c_d0: 0.0,
        c_d_pi2: 2.93,
    };
    /// Hawkmoth: `C_T = 1.678`, `C_D(0) = 0.07`, `C_D(pi/2) = 3.06` (Berman & Wang 2007, as
    /// transcribed).
    pub const HAWKMOTH: BermanWang = BermanWang {
        c_t: 1.678,
        c_d0: 0.07,
        c_d_pi2: 3.06,
    };
}

impl Default for BermanWang {
    /// [`BermanWang::FRUIT_FLY`].
    fn default() -> Self {
        Self::FRUIT_FLY
    }
}

impl ForceCoefficients for BermanWang {
    #[inline]
    fn lift(&self, alpha: f64) -> f64 {
        self.c_t * (2.0 * alpha).sin()
    }
    #[inline]
    fn drag(&self, alpha: f64) -> f64 {
        let (s, c) = alpha.sin_cos();
        self.c_d0 * c * c + self.c_d_pi2 * s * s
    }
    fn is_analytic(&self) -> bool {
        true
    }
}

/// A measured coefficient curve: rows `(alpha_deg[k], lift[k], drag[k])` with strictly
/// increasing angles (degrees), interpolated linearly and held constant beyond the ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tabulated {
    /// Angles of attack in degrees, strictly increasing.
    pub alpha_deg: Vec<f64>,
    /// `C_L` at each angle.
    pub lift: Vec<f64>,
    /// `C_D` at each angle.
    pub drag: Vec<f64>,
}

impl Tabulated {
    /// Check the table: at least two rows, equal column lengths, finite values, strictly
    /// increasing angles.
    ///
    /// # Errors
    /// [`AeroError::InvalidTable`] naming the first bad row.
    pub fn validate(&self) -> Result<(), AeroError> {
        validate_rows(&self.alpha_deg, &self.lift, &self.drag)
    }

    /// Linear interpolation of column `y` at `a` degrees (binary search, no allocation).
    fn interpolate(&self, y: &[f64], a: f64) -> f64 {
        interpolate(&self.alpha_deg, y, a)
    }
}

impl ForceCoefficients for Tabulated {
    fn lift(&self, alpha: f64) -> f64 {
        self.interpolate(&self.lift, alpha.to_degrees())
    }
    fn drag(&self, alpha: f64) -> f64 {
        self.interpolate(&self.drag, alpha.to_degrees())
    }
}

fn validate_rows(alpha_deg: &[f64], lift: &[f64], drag: &[f64]) -> Result<(), AeroError> {
    let n = alpha_deg.len();
    if n < 2 {
        return Err(AeroError::InvalidTable {
            row: n,
            reason: "need at least two rows",
        });
    }
    if lift.len() != n || drag.len() != n {
        return Err(AeroError::InvalidTable {
            row: n.min(lift.len()).min(drag.len()),
            reason: "columns alpha_deg, lift, drag have different lengths",
        });
    }
    for k in 0..n {
        if !(alpha_deg[k].is_finite() && lift[k].is_finite() && drag[k].is_finite()) {
            return Err(AeroError::InvalidTable {
                row: k,
                reason: "value is not finite",
            });
        }
        if k > 0 && alpha_deg[k] <= alpha_deg[k - 1] {
            return Err(AeroError::InvalidTable {
                row: k,
                reason: "alpha_deg must be strictly increasing",
            });
        }
    }
    Ok(())
}

/// Linear interpolation of column `y` over the angles `x` (degrees) at `a` degrees, held
/// constant beyond the ends (binary search, no allocation).
fn interpolate(x: &[f64], y: &[f64], a: f64) -> f64 {
    let n = x.len();
    if a.is_nan() {
        return f64::NAN;
    }
    if a <= x[0] {
        return y[0];
    }
    if a >= x[n - 1] {
        return y[n - 1];
    }
    // first index with x[k] > a, in 1..n
    let k = x.partition_point(|&xi| xi <= a);
    let t = (a - x[k - 1]) / (x[k] - x[k - 1]);
    y[k - 1] + t * (y[k] - y[k - 1])
}

/// A measured coefficient curve over the **signed** angle of attack, for a cambered wing
/// whose lift is not odd in the angle: rows `(alpha_deg[k], lift[k], drag[k])` over
/// `[-180, 180]` degrees (strictly increasing, the first row at most -180 and the last at
/// least 180), interpolated linearly.
///
/// The signed angle is `alpha_s = atan2(e3.U, e1.U)` in the wing (element) frame, `U` the
/// chord's velocity relative to the air, and the lift is `C_L(alpha_s) q (e2 x U)` (eq. 23
/// without its sign rule), the drag `-C_D(alpha_s) q U` (eq. 25). A flat plate's folded
/// curve `C_L(alpha), alpha in [0, 90 deg]` is the signed curve with `C_L(-a) = -C_L(a)`
/// and `C_L(180 - a) = -C_L(a)` (`C_D` even in both), and then this model gives the folded
/// model's load.
///
/// ```
/// use danaus_aero::{ForceCoefficients, SignedTabulated};
/// // A cambered section: lift 0.3 at zero angle of attack.
/// let t = SignedTabulated {
///     alpha_deg: vec![-180.0, 0.0, 180.0],
///     lift: vec![0.3, 0.3, 0.3],
///     drag: vec![0.1, 0.1, 0.1],
/// };
/// t.validate()?;
/// assert_eq!(t.signed(1.0, 0.0), (0.3, 0.1));
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignedTabulated {
    /// Signed angles of attack in degrees, strictly increasing, covering `[-180, 180]`.
    pub alpha_deg: Vec<f64>,
    /// `C_L` at each angle (along `e2 x U`).
    pub lift: Vec<f64>,
    /// `C_D` at each angle.
    pub drag: Vec<f64>,
}

impl SignedTabulated {
    /// Check the table: the rules of [`Tabulated::validate`] and the angles covering
    /// `[-180, 180]` degrees.
    ///
    /// # Errors
    /// [`AeroError::InvalidTable`] naming the first bad row.
    pub fn validate(&self) -> Result<(), AeroError> {
        validate_rows(&self.alpha_deg, &self.lift, &self.drag)?;
        let n = self.alpha_deg.len();
        if self.alpha_deg[0] > -180.0 {
            return Err(AeroError::InvalidTable {
                row: 0,
                reason: "a signed table must start at or below -180 degrees",
            });
        }
        if self.alpha_deg[n - 1] < 180.0 {
            return Err(AeroError::InvalidTable {
                row: n - 1,
                reason: "a signed table must end at or above 180 degrees",
            });
        }
        Ok(())
    }
}

impl ForceCoefficients for SignedTabulated {
    /// `C_L` at the signed angle `alpha` (radians; the folded angle of the other models is
    /// its non-negative half).
    fn lift(&self, alpha: f64) -> f64 {
        interpolate(&self.alpha_deg, &self.lift, alpha.to_degrees())
    }
    /// `C_D` at the signed angle `alpha` (radians).
    fn drag(&self, alpha: f64) -> f64 {
        interpolate(&self.alpha_deg, &self.drag, alpha.to_degrees())
    }
    #[inline]
    fn signed(&self, u1: f64, u3: f64) -> (f64, f64) {
        let a = u3.atan2(u1).to_degrees();
        (
            interpolate(&self.alpha_deg, &self.lift, a),
            interpolate(&self.alpha_deg, &self.drag, a),
        )
    }
    fn is_signed(&self) -> bool {
        true
    }
}

/// The coefficient model selected in [`crate::AeroOptions`]; in TOML an inline table with a
/// `model` tag, e.g. `{ model = "berman-wang", c_t = 1.2 }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
pub enum CoefficientModel {
    /// [`SaneDickinson`] (default).
    SaneDickinson(SaneDickinson),
    /// [`BermanWang`].
    BermanWang(BermanWang),
    /// [`Tabulated`].
    Tabulated(Tabulated),
    /// [`SignedTabulated`] (over the signed angle, for cambered wings).
    SignedTabulated(SignedTabulated),
    /// [`LiftingLineSuction`] (from first principles for the wing's aspect ratio; TOML
    /// `model = "lifting-line"`).
    LiftingLine(LiftingLineSuction),
}

impl Default for CoefficientModel {
    fn default() -> Self {
        Self::SaneDickinson(SaneDickinson::default())
    }
}

impl CoefficientModel {
    /// Check the parameters: finite numbers, a well-formed table.
    ///
    /// # Errors
    /// [`AeroError::InvalidOption`] or [`AeroError::InvalidTable`].
    pub fn validate(&self) -> Result<(), AeroError> {
        let check = |field: &'static str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(AeroError::InvalidOption {
                    field,
                    value: v,
                    reason: "must be finite",
                })
            }
        };
        match self {
            Self::SaneDickinson(m) => {
                check("coefficients.lift_mean", m.lift_mean)?;
                check("coefficients.lift_amplitude", m.lift_amplitude)?;
                check("coefficients.lift_slope", m.lift_slope)?;
                check("coefficients.lift_offset_deg", m.lift_offset_deg)?;
                check("coefficients.drag_mean", m.drag_mean)?;
                check("coefficients.drag_amplitude", m.drag_amplitude)?;
                check("coefficients.drag_slope", m.drag_slope)?;
                check("coefficients.drag_offset_deg", m.drag_offset_deg)
            }
            Self::BermanWang(m) => {
                check("coefficients.c_t", m.c_t)?;
                check("coefficients.c_d0", m.c_d0)?;
                check("coefficients.c_d_pi2", m.c_d_pi2)
            }
            Self::Tabulated(t) => t.validate(),
            Self::SignedTabulated(t) => t.validate(),
            Self::LiftingLine(m) => m.validate(),
        }
    }

    /// The ranges a fitted model was measured in, for a warning when a scenario runs it
    /// elsewhere: the Sane-Dickinson fit, and the Berman-Wang fruit-fly values taken from
    /// the same robotic-wing data, give [`FittedRange::ROBOTIC_FRUIT_FLY`]; the other
    /// Berman-Wang species and the tables carry no recorded range (`None`), and the
    /// first-principles [`LiftingLineSuction`] is not a fit (`None`).
    pub fn fitted_range(&self) -> Option<FittedRange> {
        match self {
            Self::SaneDickinson(_) => Some(FittedRange::ROBOTIC_FRUIT_FLY),
            Self::BermanWang(m) if *m == BermanWang::FRUIT_FLY => {
                Some(FittedRange::ROBOTIC_FRUIT_FLY)
            }
            _ => None,
        }
    }
}

impl ForceCoefficients for CoefficientModel {
    #[inline]
    fn lift(&self, alpha: f64) -> f64 {
        match self {
            Self::SaneDickinson(m) => m.lift(alpha),
            Self::BermanWang(m) => m.lift(alpha),
            Self::Tabulated(m) => m.lift(alpha),
            Self::SignedTabulated(m) => m.lift(alpha),
            Self::LiftingLine(m) => m.lift(alpha),
        }
    }
    #[inline]
    fn drag(&self, alpha: f64) -> f64 {
        match self {
            Self::SaneDickinson(m) => m.drag(alpha),
            Self::BermanWang(m) => m.drag(alpha),
            Self::Tabulated(m) => m.drag(alpha),
            Self::SignedTabulated(m) => m.drag(alpha),
            Self::LiftingLine(m) => m.drag(alpha),
        }
    }
    fn is_analytic(&self) -> bool {
        match self {
            Self::SaneDickinson(m) => m.is_analytic(),
            Self::BermanWang(m) => m.is_analytic(),
            Self::Tabulated(m) => m.is_analytic(),
            Self::SignedTabulated(m) => m.is_analytic(),
            Self::LiftingLine(m) => m.is_analytic(),
        }
    }
    #[inline]
    fn signed(&self, u1: f64, u3: f64) -> (f64, f64) {
        match self {
            Self::SaneDickinson(m) => m.signed(u1, u3),
            Self::BermanWang(m) => m.signed(u1, u3),
            Self::Tabulated(m) => m.signed(u1, u3),
            Self::SignedTabulated(m) => m.signed(u1, u3),
            Self::LiftingLine(m) => m.signed(u1, u3),
        }
    }
    fn is_signed(&self) -> bool {
        matches!(self, Self::SignedTabulated(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn sane_dickinson_uses_degrees() {
        let m = SaneDickinson::default();
        // At 45 deg: 2.13*45 - 7.2 = 88.65 deg, near the lift maximum.
        let cl = 0.225 + 1.58 * 88.65f64.to_radians().sin();
        assert!((m.lift(45f64.to_radians()) - cl).abs() < 1e-14);
        assert!(m.lift(45f64.to_radians()) > 1.7);
        // At 0: 1.92 - 1.55 cos(-9.82 deg) ~ 0.393; at 90 deg: ~3.46 (flat plate normal).
        assert!((m.drag(0.0) - (1.92 - 1.55 * 9.82f64.to_radians().cos())).abs() < 1e-14);
        assert!(m.drag(FRAC_PI_2) > 3.4 && m.drag(FRAC_PI_2) < 3.5);
    }

    #[test]
    fn berman_wang_matches_double_angle_form() {
        for m in [
            BermanWang::FRUIT_FLY,
            BermanWang::BUMBLEBEE,
            BermanWang::HAWKMOTH,
        ] {
            // C_D = C_D(0) cos^2 a + C_D(pi/2) sin^2 a
            //     = (C_D(0) + C_D(pi/2))/2 - (C_D(pi/2) - C_D(0))/2 cos 2a.
            let (mean, half) = (0.5 * (m.c_d0 + m.c_d_pi2), 0.5 * (m.c_d_pi2 - m.c_d0));
            for k in 0..=20 {
                let a = FRAC_PI_2 * k as f64 / 20.0;
                assert!((m.lift(a) - m.c_t * (2.0 * a).sin()).abs() < 1e-15);
                assert!((m.drag(a) - (mean - half * (2.0 * a).cos())).abs() < 1e-14);
            }
            assert!((m.drag(FRAC_PI_2) - m.c_d_pi2).abs() < 1e-15);
            assert!((m.drag(0.0) - m.c_d0).abs() < 1e-15);
            // Lift peaks at 45 deg with C_T; drag grows monotonically to C_D(pi/2).
            assert!((m.lift(FRAC_PI_2 / 2.0) - m.c_t).abs() < 1e-15);
        }
        assert_eq!(BermanWang::default(), BermanWang::FRUIT_FLY);
        assert_eq!(
            (BermanWang::BUMBLEBEE.c_t, BermanWang::HAWKMOTH.c_d0),
            (1.341, 0.07)
        );
    }

    #[test]
    fn tabulated_interpolates_and_clamps() {
        let t = Tabulated {
            alpha_deg: vec![0.0, 30.0, 90.0],
            lift: vec![0.0, 1.5, 0.0],
            drag: vec![0.2, 1.0, 3.0],
        };
        t.validate().unwrap();
        assert!((t.lift(15f64.to_radians()) - 0.75).abs() < 1e-12);
        assert!((t.drag(60f64.to_radians()) - 2.0).abs() < 1e-12);
        assert!((t.lift(30f64.to_radians()) - 1.5).abs() < 1e-12);
        assert_eq!(t.drag(-1.0), 0.2);
        assert_eq!(t.drag(10.0), 3.0);
        // A table sampled from a linear function reproduces it exactly.
        let lin = Tabulated {
            alpha_deg: vec![0.0, 10.0, 50.0, 90.0],
            lift: vec![0.0, 1.0, 5.0, 9.0],
            drag: vec![1.0; 4],
        };
        for k in 0..=90 {
            assert!((lin.lift((k as f64).to_radians()) - k as f64 / 10.0).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_tables_are_rejected_with_row() {
        let mut t = Tabulated {
            alpha_deg: vec![0.0, 30.0, 20.0],
            lift: vec![0.0; 3],
            drag: vec![0.0; 3],
        };
        assert_eq!(
            t.validate(),
            Err(AeroError::InvalidTable {
                row: 2,
                reason: "alpha_deg must be strictly increasing"
            })
        );
        t.alpha_deg = vec![0.0, 30.0];
        assert!(t.validate().is_err());
        t.alpha_deg = vec![0.0, 30.0, f64::NAN];
        assert!(matches!(
            t.validate(),
            Err(AeroError::InvalidTable { row: 2, .. })
        ));
        t.alpha_deg = vec![0.0];
        t.lift = vec![0.0];
        t.drag = vec![0.0];
        assert!(t.validate().is_err());
    }
}
