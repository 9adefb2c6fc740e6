//! The wing planform: chord, leading and trailing edges along the span, and the
//! morphological parameters of paper section III.A (eqs. 10-17).
//!
//! - this file: the planform descriptions ([`PlanformSpec`]) and [`WingPlanform`] with its
//!   constructors and edges;
//! - `moments`: the exact spanwise integrals, the parameters of eqs. (10)-(17)
//!   ([`WingParameters`]) and the thin-plate mass centre and inertia of section V.A.

mod limits;
mod moments;

pub use limits::{CHORD_ROUND_OFF, MAX_LENGTH, MIN_LENGTH};
use limits::{check_length, largest};

pub use moments::WingParameters;

use serde::{Deserialize, Serialize};

use crate::MorphologyError;
use crate::contour::{Contour, ContourPlanform};
use crate::error::{finite, positive};
use crate::measured::{MeasuredPlanform, MonotoneCubic, check_samples};
use crate::polynomial::{Polynomial, negative_minimum};
use crate::special::ln_beta;

/// Measured planform samples: span positions and the leading and trailing edges there
/// (metres, the right wing in F_R: the leading edge along +r_x), fitted by least-squares
/// polynomials of degree `order` (the paper uses 6, section V.A).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanformSamples {
    /// Degree of the least-squares polynomials for c_LE and c_TE.
    pub order: usize,
    /// Span positions r (m), strictly increasing, `r[0] >= 0`; the last is the span l.
    pub r: Vec<f64>,
    /// Leading edge c_LE(r) (m), along +r_x.
    pub leading_edge: Vec<f64>,
    /// Trailing edge c_TE(r) (m), along +r_x (negative behind the span axis).
    pub trailing_edge: Vec<f64>,
}

/// Ellington's beta-distribution planform: a wing known only by its span, area and the
/// non-dimensional radii of the first and second moments of area.
///
/// The normalised chord is `c~(r~) = r~^(p-1) (1 - r~)^(q-1) / B(p, q)` with
/// `p = r1 nu`, `q = (1 - r1) nu`, `nu = (r1 - r2^2) / (r2^2 - r1^2)`, so that its mean
/// is `r1` and its root mean square `r2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BetaPlanform {
    /// Span l (m).
    pub span: f64,
    /// Area S (m^2).
    pub area: f64,
    /// Non-dimensional radius of the first moment of area, r~_1 (eq. 15).
    pub r1: f64,
    /// Non-dimensional radius of the second moment of area, r~_2 (eq. 15).
    pub r2: f64,
    /// Fraction of the chord ahead of the span axis: `c_LE = f c`, `c_TE = -(1 - f) c`.
    /// Defaults to 0.5, the pitching-axis position x0 = 0.5 that the rotational force
    /// coefficient assumes for the Monarch.
    #[serde(default = "default_leading_edge_fraction")]
    pub leading_edge_fraction: f64,
}

fn default_leading_edge_fraction() -> f64 {
    0.5
}

/// How a planform is defined, as stored in TOML (`kind = "samples"`, `"beta"`,
/// `"measured"` or `"contour"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlanformSpec {
    /// Measured samples fitted by polynomials.
    Samples(PlanformSamples),
    /// Ellington's beta distribution.
    Beta(BetaPlanform),
    /// Measured samples interpolated by shape-preserving piecewise cubics.
    Measured(MeasuredPlanform),
    /// A closed contour of points: a polygon, integrated exactly.
    Contour(ContourPlanform),
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// c_LE, c_TE and c as polynomials in s = r / l, values in metres.
    Polynomial {
        leading_edge: Polynomial,
        trailing_edge: Polynomial,
        chord: Polynomial,
    },
    /// c_LE, c_TE as monotone piecewise cubics in r (m) through the measured samples.
    Measured {
        leading_edge: MonotoneCubic,
        trailing_edge: MonotoneCubic,
    },
    /// c(r) = c_bar r~^(p-1) (1 - r~)^(q-1) / B(p, q).
    Beta {
        mean_chord: f64,
        p: f64,
        q: f64,
        ln_b: f64,
        leading_edge_fraction: f64,
    },
    /// A span-monotone polygon: piecewise-linear edges, exact polygon integrals.
    Contour(Contour),
}

/// The right wing's planform in F_R (lengths in metres): the chord between the trailing edge
/// c_TE(r) and the leading edge c_LE(r) at span position r in [0, l] along r_y. The left wing
/// is its mirror image.
#[derive(Debug, Clone, PartialEq)]
pub struct WingPlanform {
    span: f64,
    shape: Shape,
    spec: PlanformSpec,
    /// The round-off allowance of `c = c_LE - c_TE` for the piecewise shapes (m): a chord
    /// in `[-chord_round_off, 0)` is returned as 0 ([`CHORD_ROUND_OFF`]).
    chord_round_off: f64,
}

impl WingPlanform {
    /// A planform from its stored definition.
    ///
    /// # Errors
    /// The errors of [`WingPlanform::from_samples`], [`WingPlanform::from_beta_spec`],
    /// [`WingPlanform::from_measured`] or [`WingPlanform::from_contour`], whichever the
    /// description names.
    pub fn from_spec(spec: &PlanformSpec) -> Result<Self, MorphologyError> {
        match spec {
            PlanformSpec::Samples(s) => {
                Self::from_samples(&s.r, &s.leading_edge, &s.trailing_edge, s.order)
            }
            PlanformSpec::Beta(b) => Self::from_beta_spec(b),
            PlanformSpec::Measured(m) => Self::from_measured(m),
            PlanformSpec::Contour(c) => Self::from_contour(c),
        }
    }

    /// A planform from a closed contour of points `[r, x]` in F_R (metres; r along the
    /// span from the hinge, x along +r_x, the leading edge positive): a simple polygon,
    /// either orientation, closed implicitly. Every moment is an exact polygon integral
    /// (Green's theorem per edge: `int int r^p x^q dA` in closed form); the contour must be
    /// span-monotone (each line r = const meets it in one interval), and then c_LE(r) and
    /// c_TE(r) are the piecewise-linear upper and lower boundary, `int r^k c^n dr` exact per
    /// linear piece. The span l is the largest r; the chord is zero between the hinge and
    /// the smallest r (a root offset).
    ///
    /// ```
    /// use danaus_morphology::{ContourPlanform, WingPlanform};
    /// // A right triangle: root chord 2 cm at the hinge, tip at r = 5 cm on the span axis.
    /// let w = WingPlanform::from_contour(&ContourPlanform {
    ///     points: vec![[0.0, 0.005], [0.0, -0.015], [0.05, 0.0]],
    /// })?;
    /// assert!((w.area() - 0.5 * 0.05 * 0.02).abs() < 1e-18);
    /// // The centroid sits a third of the way out: S_1 / S = l / 3.
    /// assert!((w.plate_mass_centre().y - 0.05 / 3.0).abs() < 1e-16);
    /// assert!((w.chord(0.025) - 0.01).abs() < 1e-17);
    /// # Ok::<(), danaus_morphology::MorphologyError>(())
    /// ```
    ///
    /// # Errors
    /// [`MorphologyError::PointCount`] (fewer than 3 or more than
    /// [`MAX_CONTOUR_POINTS`](crate::contour::MAX_CONTOUR_POINTS) points),
    /// [`MorphologyError::NotFinite`] (`points[i][j]`), [`MorphologyError::OutOfRange`]
    /// (`points[i][0] < 0`), [`MorphologyError::RepeatedPoint`],
    /// [`MorphologyError::NonPositive`] (no enclosed area),
    /// [`MorphologyError::SelfIntersection`] (naming the two edges) or
    /// [`MorphologyError::NotSpanMonotone`] (naming the vertex).
    pub fn from_contour(c: &ContourPlanform) -> Result<Self, MorphologyError> {
        let contour = Contour::new(&c.points)?;
        let extent = c
            .points
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
        check_length("points (largest coordinate)", extent, 0.0)?;
        check_length("points (the span, largest r)", contour.span(), MIN_LENGTH)?;
        Ok(WingPlanform {
            span: contour.span(),
            shape: Shape::Contour(contour),
            spec: PlanformSpec::Contour(c.clone()),
            chord_round_off: CHORD_ROUND_OFF * extent,
        })
    }

    /// A planform through measured `(r, c_LE, c_TE)` samples (metres): each edge the
    /// shape-preserving (monotone) piecewise-cubic Hermite interpolant of its samples, so
    /// the edges pass through every sample without the overshoot of a global fit; every
    /// spanwise integral is exact (per segment, Gauss-Legendre of the integrand's degree).
    /// The span l is the last station.
    ///
    /// ```
    /// use danaus_morphology::{MeasuredPlanform, WingPlanform};
    /// // A rectangle 5 cm by 2 cm, sampled at uneven stations.
    /// let w = WingPlanform::from_measured(&MeasuredPlanform {
    ///     r: vec![0.0, 0.01, 0.035, 0.05],
    ///     leading_edge: vec![0.005; 4],
    ///     trailing_edge: vec![-0.015; 4],
    /// })?;
    /// assert!((w.area() - 0.05 * 0.02).abs() < 1e-17);
    /// assert!((w.plate_mass_centre().y - 0.025).abs() < 1e-16);
    /// # Ok::<(), danaus_morphology::MorphologyError>(())
    /// ```
    ///
    /// # Errors
    /// [`MorphologyError::LengthMismatch`], [`MorphologyError::NotFinite`],
    /// [`MorphologyError::OutOfRange`] (`r[0] < 0`), [`MorphologyError::NonMonotonic`],
    /// [`MorphologyError::TooFewSamples`] (fewer than two stations),
    /// [`MorphologyError::NegativeChord`] (at a sample or between samples),
    /// [`MorphologyError::NonPositive`] (span or area).
    pub fn from_measured(m: &MeasuredPlanform) -> Result<Self, MorphologyError> {
        let (r, le, te) = (&m.r, &m.leading_edge, &m.trailing_edge);
        check_samples(r, le, te)?;
        if r.len() < 2 {
            return Err(MorphologyError::TooFewSamples {
                field: "r".to_string(),
                samples: r.len(),
                order: 1,
                needed: 2,
            });
        }
        let span = positive("r (last sample, the span)", r[r.len() - 1])?;
        check_length("r (last sample, the span)", span, MIN_LENGTH)?;
        let extent = largest(&[le, te]);
        check_length(
            "leading_edge, trailing_edge (largest magnitude)",
            extent,
            0.0,
        )?;
        let (leading_edge, trailing_edge) = (MonotoneCubic::new(r, le), MonotoneCubic::new(r, te));
        // Two monotone cubics can still cross between samples: check each segment's chord.
        for ((x0, h, p), (_, _, q)) in leading_edge.segments().zip(trailing_edge.segments()) {
            if let Some((t, c)) = negative_minimum(&p.combine(1.0, q, -1.0)) {
                return Err(MorphologyError::NegativeChord {
                    field: "leading_edge - trailing_edge (interpolated)".to_string(),
                    r: x0 + t * h,
                    chord: c,
                });
            }
        }
        let planform = WingPlanform {
            span,
            shape: Shape::Measured {
                leading_edge,
                trailing_edge,
            },
            spec: PlanformSpec::Measured(m.clone()),
            chord_round_off: CHORD_ROUND_OFF * extent,
        };
        positive("area (interpolated chord)", planform.area())?;
        Ok(planform)
    }

    /// A planform from measured `(r, c_LE, c_TE)` samples (metres), each edge fitted by a
    /// least-squares polynomial of degree `order` (section V.A; the paper uses 6). The span l
    /// is the last sample position.
    ///
    /// Errors: NaN or infinity, `r[0] < 0`, positions not strictly increasing, columns of
    /// different lengths, fewer than `order + 1` samples, or a fitted chord that is negative
    /// anywhere in `[0, l]`.
    ///
    /// # Errors
    /// [`MorphologyError::NotFinite`], [`MorphologyError::OutOfRange`] (`r[0] < 0`),
    /// [`MorphologyError::NonMonotonic`], [`MorphologyError::LengthMismatch`],
    /// [`MorphologyError::TooFewSamples`], [`MorphologyError::RankDeficient`] or
    /// [`MorphologyError::NegativeChord`], each naming the column.
    pub fn from_samples(
        r: &[f64],
        leading_edge: &[f64],
        trailing_edge: &[f64],
        order: usize,
    ) -> Result<Self, MorphologyError> {
        let n = r.len();
        check_samples(r, leading_edge, trailing_edge)?;
        if n < order + 1 {
            return Err(MorphologyError::TooFewSamples {
                field: "r".to_string(),
                samples: n,
                order,
                needed: order + 1,
            });
        }
        let span = positive("r (last sample, the span)", r[n - 1])?;
        check_length("r (last sample, the span)", span, MIN_LENGTH)?;
        check_length(
            "leading_edge, trailing_edge (largest magnitude)",
            largest(&[leading_edge, trailing_edge]),
            0.0,
        )?;
        let s: Vec<f64> = r.iter().map(|&x| x / span).collect();
        let le = Polynomial::fit(&s, leading_edge, order, "leading_edge")?;
        let te = Polynomial::fit(&s, trailing_edge, order, "trailing_edge")?;
        let chord = le.combine(1.0, &te, -1.0);
        if let Some((s_min, c_min)) = negative_minimum(&chord) {
            return Err(MorphologyError::NegativeChord {
                field: "leading_edge - trailing_edge (fitted)".to_string(),
                r: s_min * span,
                chord: c_min,
            });
        }
        let planform = WingPlanform {
            span,
            shape: Shape::Polynomial {
                leading_edge: le,
                trailing_edge: te,
                chord,
            },
            spec: PlanformSpec::Samples(PlanformSamples {
                order,
                r: r.to_vec(),
                leading_edge: leading_edge.to_vec(),
                trailing_edge: trailing_edge.to_vec(),
            }),
            chord_round_off: 0.0,
        };
        positive("area (fitted chord)", planform.area())?;
        Ok(planform)
    }

    /// Ellington's beta-distribution planform from span l, area S and the radii r~_1, r~_2
    /// of the first two moments of area; the chord is split evenly about the span axis.
    ///
    /// # Errors
    /// The errors of [`WingPlanform::from_beta_spec`].
    pub fn from_beta(span: f64, area: f64, r1: f64, r2: f64) -> Result<Self, MorphologyError> {
        Self::from_beta_spec(&BetaPlanform {
            span,
            area,
            r1,
            r2,
            leading_edge_fraction: default_leading_edge_fraction(),
        })
    }

    /// Ellington's beta-distribution planform from a full [`BetaPlanform`] description.
    ///
    /// Errors: non-positive span or area, `r1` outside (0, 1), `r2` not in
    /// `(r1, sqrt(r1))` (the bounds any non-negative chord obeys), shape parameters
    /// `p` or `q` below 1 (an infinite chord at the root or tip), or a leading-edge fraction
    /// outside [0, 1].
    ///
    /// # Errors
    /// [`MorphologyError::NonPositive`], [`MorphologyError::NotFinite`] or
    /// [`MorphologyError::OutOfRange`] naming the parameter, as listed above.
    pub fn from_beta_spec(b: &BetaPlanform) -> Result<Self, MorphologyError> {
        let span = positive("span", b.span)?;
        let area = positive("area", b.area)?;
        check_length("span", span, MIN_LENGTH)?;
        check_length(
            "area (its square root, the chord scale)",
            area.sqrt(),
            MIN_LENGTH,
        )?;
        let r1 = finite("r1", b.r1)?;
        let r2 = finite("r2", b.r2)?;
        let f = finite("leading_edge_fraction", b.leading_edge_fraction)?;
        if !(r1 > 0.0 && r1 < 1.0) {
            return Err(MorphologyError::OutOfRange {
                field: "r1".to_string(),
                value: r1,
                reason: "must lie in (0, 1)".to_string(),
            });
        }
        if !(r2 > r1 && r2 * r2 < r1) {
            return Err(MorphologyError::OutOfRange {
                field: "r2".to_string(),
                value: r2,
                reason: format!("must lie in (r1, sqrt(r1)) = ({r1}, {})", r1.sqrt()),
            });
        }
        if !(0.0..=1.0).contains(&f) {
            return Err(MorphologyError::OutOfRange {
                field: "leading_edge_fraction".to_string(),
                value: f,
                reason: "must lie in [0, 1]".to_string(),
            });
        }
        let nu = (r1 - r2 * r2) / (r2 * r2 - r1 * r1);
        let p = r1 * nu;
        let q = (1.0 - r1) * nu;
        if p < 1.0 || q < 1.0 {
            return Err(MorphologyError::OutOfRange {
                field: "r2".to_string(),
                value: r2,
                reason: format!(
                    "gives beta shape parameters p = {p}, q = {q}; both must be >= 1 for a finite chord (r2 too close to sqrt(r1))"
                ),
            });
        }
        Ok(WingPlanform {
            span,
            shape: Shape::Beta {
                mean_chord: area / span,
                p,
                q,
                ln_b: ln_beta(p, q),
                leading_edge_fraction: f,
            },
            spec: PlanformSpec::Beta(b.clone()),
            chord_round_off: 0.0,
        })
    }

    /// The definition this planform was built from (for saving).
    pub fn spec(&self) -> &PlanformSpec {
        &self.spec
    }

    /// The fitted polynomials `(c_LE, c_TE)` in `s = r / l` (values in metres), if the
    /// planform came from samples.
    pub fn edge_polynomials(&self) -> Option<(&Polynomial, &Polynomial)> {
        match &self.shape {
            Shape::Polynomial {
                leading_edge,
                trailing_edge,
                ..
            } => Some((leading_edge, trailing_edge)),
            Shape::Beta { .. } | Shape::Measured { .. } | Shape::Contour(_) => None,
        }
    }

    /// The beta shape parameters `(p, q)`, if the planform is Ellington's beta distribution.
    pub fn beta_shape(&self) -> Option<(f64, f64)> {
        match self.shape {
            Shape::Beta { p, q, .. } => Some((p, q)),
            Shape::Polynomial { .. } | Shape::Measured { .. } | Shape::Contour(_) => None,
        }
    }

    /// The span l (m), root to tip along r_y.
    pub fn span(&self) -> f64 {
        self.span
    }

    /// The chord c(r) = c_LE(r) - c_TE(r) (m), section III.A. Zero outside `[0, l]`.
    pub fn chord(&self, r: f64) -> f64 {
        if !(0.0..=self.span).contains(&r) {
            return 0.0;
        }
        let s = r / self.span;
        match &self.shape {
            Shape::Polynomial { chord, .. } => chord.eval(s),
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } if r < leading_edge.start() => 0.0,
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } => self.clamp_round_off(leading_edge.eval(r) - trailing_edge.eval(r)),
            Shape::Beta {
                mean_chord,
                p,
                q,
                ln_b,
                ..
            } => mean_chord * beta_density(s, *p, *q, *ln_b),
            Shape::Contour(c) if r < c.root() => 0.0,
            Shape::Contour(c) => self.clamp_round_off(c.leading_edge(r) - c.trailing_edge(r)),
        }
    }

    /// A piecewise planform's chord with its round-off below zero removed
    /// ([`CHORD_ROUND_OFF`]).
    fn clamp_round_off(&self, c: f64) -> f64 {
        if c < 0.0 && c >= -self.chord_round_off {
            0.0
        } else {
            c
        }
    }

    /// Where the planform starts: the smallest span position of a measured planform or a
    /// contour (a root offset, the chord zero between the hinge and it), else 0 (a fitted
    /// or beta planform spans `[0, l]`). The aerodynamics integrate over
    /// `[root_offset, l]` only.
    pub fn root_offset(&self) -> f64 {
        match &self.shape {
            Shape::Measured { leading_edge, .. } => leading_edge.start(),
            Shape::Contour(c) => c.root(),
            Shape::Polynomial { .. } | Shape::Beta { .. } => 0.0,
        }
    }

    /// The span positions where the planform's edges are not smooth, root to tip, ends
    /// included: a contour's vertices (both edges' breakpoints, merged), a measured
    /// planform's stations (its piecewise cubics are only once continuously
    /// differentiable there), `[0, l]` for a fitted or beta planform. Between two
    /// consecutive positions the edges are polynomials (or, for the beta planform, smooth
    /// inside the span), so a span quadrature split there converges geometrically on
    /// each piece.
    pub fn breakpoints(&self) -> Vec<f64> {
        match &self.shape {
            Shape::Measured { leading_edge, .. } => leading_edge.stations().to_vec(),
            Shape::Contour(c) => c.breakpoints(),
            Shape::Polynomial { .. } | Shape::Beta { .. } => vec![0.0, self.span],
        }
    }

    /// The leading edge c_LE(r) (m), along +r_x of F_R. Zero outside `[0, l]`.
    pub fn leading_edge(&self, r: f64) -> f64 {
        if !(0.0..=self.span).contains(&r) {
            return 0.0;
        }
        match &self.shape {
            Shape::Polynomial { leading_edge, .. } => leading_edge.eval(r / self.span),
            Shape::Measured { leading_edge, .. } if r < leading_edge.start() => 0.0,
            Shape::Measured { leading_edge, .. } => leading_edge.eval(r),
            Shape::Beta {
                leading_edge_fraction,
                ..
            } => leading_edge_fraction * self.chord(r),
            Shape::Contour(c) if r < c.root() => 0.0,
            Shape::Contour(c) => c.leading_edge(r),
        }
    }

    /// The trailing edge c_TE(r) (m), along +r_x of F_R (negative behind the span axis).
    /// Zero outside `[0, l]`.
    pub fn trailing_edge(&self, r: f64) -> f64 {
        if !(0.0..=self.span).contains(&r) {
            return 0.0;
        }
        match &self.shape {
            Shape::Polynomial { trailing_edge, .. } => trailing_edge.eval(r / self.span),
            Shape::Measured { trailing_edge, .. } if r < trailing_edge.start() => 0.0,
            Shape::Measured { trailing_edge, .. } => trailing_edge.eval(r),
            Shape::Beta {
                leading_edge_fraction,
                ..
            } => -(1.0 - leading_edge_fraction) * self.chord(r),
            Shape::Contour(c) if r < c.root() => 0.0,
            Shape::Contour(c) => c.trailing_edge(r),
        }
    }
}

/// `s^(p-1) (1-s)^(q-1) / B(p, q)` for `s in [0, 1]`, `p, q >= 1`.
fn beta_density(s: f64, p: f64, q: f64, ln_b: f64) -> f64 {
    if (s <= 0.0 && p > 1.0) || (s >= 1.0 && q > 1.0) {
        return 0.0;
    }
    let mut log = -ln_b;
    if p != 1.0 {
        log += (p - 1.0) * s.ln();
    }
    if q != 1.0 {
        log += (q - 1.0) * (1.0 - s).ln();
    }
    log.exp()
}
