//! The wing planform: chord, leading and trailing edges along the span, and the
//! morphological parameters of paper section III.A (eqs. 10-17).

use serde::{Deserialize, Serialize};

use crate::error::{finite, positive};
use crate::measured::{MeasuredPlanform, MonotoneCubic, check_samples, integrate_segments};
use crate::polynomial::{Polynomial, integrate_exact, negative_minimum};
use crate::special::ln_beta;
use crate::{Mat3, MorphologyError, Vec3};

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

/// How a planform is defined, as stored in TOML (`kind = "samples"` or `kind = "beta"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PlanformSpec {
    /// Measured samples fitted by polynomials.
    Samples(PlanformSamples),
    /// Ellington's beta distribution.
    Beta(BetaPlanform),
    /// Measured samples interpolated by shape-preserving piecewise cubics.
    Measured(MeasuredPlanform),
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
}

/// The right wing's planform in F_R (lengths in metres): the chord between the trailing edge
/// c_TE(r) and the leading edge c_LE(r) at span position r in [0, l] along r_y. The left wing
/// is its mirror image.
#[derive(Debug, Clone, PartialEq)]
pub struct WingPlanform {
    span: f64,
    shape: Shape,
    spec: PlanformSpec,
}

/// The morphological parameters of paper section III.A, collected for reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingParameters {
    /// Span l (m).
    pub span: f64,
    /// Area S (m^2), eq. (10).
    pub area: f64,
    /// Aspect ratio AR = l^2 / S, eq. (11).
    pub aspect_ratio: f64,
    /// Mean chord c_bar = S / l (m), eq. (12).
    pub mean_chord: f64,
    /// Non-dimensional radii r~_1, r~_2, r~_3 of the moments of area, eq. (15).
    pub r: [f64; 3],
    /// Moments of area S_1, S_2, S_3 (m^3, m^4, m^5), eq. (14).
    pub area_moments: [f64; 3],
    /// Normalised virtual mass v~, eq. (16).
    pub virtual_mass: f64,
    /// Non-dimensional radii r~_1(v), r~_2(v) of the virtual-mass moments, eq. (17).
    pub r_virtual: [f64; 2],
    /// Centre of pressure of a force growing with r^2: S_3 / S_2 = l r~_3^3 / r~_2^2 (m).
    pub centre_of_pressure: f64,
    /// The quantity Table 1 prints as r_cp, l r~_3 / r~_2 (m); it lies beyond the tip.
    pub paper_centre_of_pressure: f64,
}

impl WingPlanform {
    /// A planform from its stored definition.
    ///
    /// # Errors
    /// The errors of [`WingPlanform::from_samples`] or [`WingPlanform::from_beta_spec`],
    /// whichever the description names.
    pub fn from_spec(spec: &PlanformSpec) -> Result<Self, MorphologyError> {
        match spec {
            PlanformSpec::Samples(s) => {
                Self::from_samples(&s.r, &s.leading_edge, &s.trailing_edge, s.order)
            }
            PlanformSpec::Beta(b) => Self::from_beta_spec(b),
            PlanformSpec::Measured(m) => Self::from_measured(m),
        }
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
            Shape::Beta { .. } | Shape::Measured { .. } => None,
        }
    }

    /// The beta shape parameters `(p, q)`, if the planform is Ellington's beta distribution.
    pub fn beta_shape(&self) -> Option<(f64, f64)> {
        match self.shape {
            Shape::Beta { p, q, .. } => Some((p, q)),
            Shape::Polynomial { .. } | Shape::Measured { .. } => None,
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
            } => leading_edge.eval(r) - trailing_edge.eval(r),
            Shape::Beta {
                mean_chord,
                p,
                q,
                ln_b,
                ..
            } => mean_chord * beta_density(s, *p, *q, *ln_b),
        }
    }

    /// The leading edge c_LE(r) (m), along +r_x of F_R. Zero outside `[0, l]`.
    pub fn leading_edge(&self, r: f64) -> f64 {
        if !(0.0..=self.span).contains(&r) {
            return 0.0;
        }
        match &self.shape {
            Shape::Polynomial { leading_edge, .. } => leading_edge.eval(r / self.span),
            Shape::Measured { leading_edge, .. } => leading_edge.eval(r),
            Shape::Beta {
                leading_edge_fraction,
                ..
            } => leading_edge_fraction * self.chord(r),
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
            Shape::Measured { trailing_edge, .. } => trailing_edge.eval(r),
            Shape::Beta {
                leading_edge_fraction,
                ..
            } => -(1.0 - leading_edge_fraction) * self.chord(r),
        }
    }

    /// The spanwise integral `int_0^l r^k c(r)^n dr`, exact: for a fitted planform by the
    /// Gauss-Legendre rule that is exact for the integrand's degree, for Ellington's planform
    /// by the beta function `l^(k+1) c_bar^n B(n(p-1)+k+1, n(q-1)+1) / B(p,q)^n`.
    pub fn chord_integral(&self, k: u32, n: u32) -> f64 {
        let l = self.span;
        match &self.shape {
            Shape::Polynomial { chord, .. } => {
                let degree = k as usize + n as usize * chord.degree();
                let f = |s: f64| s.powi(k as i32) * chord.eval(s).powi(n as i32);
                l.powi(k as i32 + 1) * integrate_exact(f, degree)
            }
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } => integrate_segments(leading_edge, trailing_edge, k, n, |a, b| {
                (a - b).powi(n as i32)
            }),
            Shape::Beta {
                mean_chord,
                p,
                q,
                ln_b,
                ..
            } => {
                let nf = n as f64;
                let a = nf * (p - 1.0) + k as f64 + 1.0;
                let b = nf * (q - 1.0) + 1.0;
                l.powi(k as i32 + 1) * mean_chord.powi(n as i32) * (ln_beta(a, b) - nf * ln_b).exp()
            }
        }
    }

    /// The spanwise integral `int_0^l r^k (c_LE(r)^n - c_TE(r)^n) dr`, exact. With `n = 1`
    /// it is [`chord_integral`](Self::chord_integral)`(k, 1)`; `n = 2, 3` enter the plate's
    /// mass centre and inertia (section V.A).
    pub fn edge_integral(&self, k: u32, n: u32) -> f64 {
        match &self.shape {
            Shape::Polynomial {
                leading_edge,
                trailing_edge,
                ..
            } => {
                let degree =
                    k as usize + n as usize * leading_edge.degree().max(trailing_edge.degree());
                let f = |s: f64| {
                    s.powi(k as i32)
                        * (leading_edge.eval(s).powi(n as i32)
                            - trailing_edge.eval(s).powi(n as i32))
                };
                self.span.powi(k as i32 + 1) * integrate_exact(f, degree)
            }
            Shape::Measured {
                leading_edge,
                trailing_edge,
            } => integrate_segments(leading_edge, trailing_edge, k, n, |a, b| {
                a.powi(n as i32) - b.powi(n as i32)
            }),
            Shape::Beta {
                leading_edge_fraction: a,
                ..
            } => {
                let factor = a.powi(n as i32) - (-(1.0 - a)).powi(n as i32);
                factor * self.chord_integral(k, n)
            }
        }
    }

    /// The area S = int_0^l c(r) dr (m^2), eq. (10).
    pub fn area(&self) -> f64 {
        self.chord_integral(0, 1)
    }

    /// The aspect ratio AR = l^2 / S, eq. (11).
    pub fn aspect_ratio(&self) -> f64 {
        self.span * self.span / self.area()
    }

    /// The mean chord c_bar = S / l (m), eq. (12).
    pub fn mean_chord(&self) -> f64 {
        self.area() / self.span
    }

    /// The k-th moment of area S_k = int_0^l r^k c(r) dr (m^(k+2)), eq. (14).
    pub fn area_moment(&self, k: u32) -> f64 {
        self.chord_integral(k, 1)
    }

    /// The non-dimensional radius of the k-th moment of area,
    /// r~_k = (S_k / (S l^k))^(1/k), eq. (15). `k >= 1`.
    pub fn radius_of_moment(&self, k: u32) -> f64 {
        let kf = k as f64;
        (self.area_moment(k) / (self.area() * self.span.powi(k as i32))).powf(1.0 / kf)
    }

    /// The normalised virtual mass v~ = int_0^1 c~^2 dr~ = l int_0^l c^2 dr / S^2, eq. (16).
    pub fn virtual_mass(&self) -> f64 {
        let s = self.area();
        self.span * self.chord_integral(0, 2) / (s * s)
    }

    /// The non-dimensional radius of the k-th moment of virtual mass,
    /// r~_k(v) = ((1/v~) int_0^1 c~^2 r~^k dr~)^(1/k), eq. (17). `k >= 1`.
    pub fn virtual_mass_radius(&self, k: u32) -> f64 {
        let ratio =
            self.chord_integral(k, 2) / (self.chord_integral(0, 2) * self.span.powi(k as i32));
        ratio.powf(1.0 / k as f64)
    }

    /// The centre of pressure of a force per unit span proportional to r^2 c(r) (a wing in
    /// pure flapping): S_3 / S_2 = l r~_3^3 / r~_2^2 (m). See erratum 1: Table 1's r_cp is
    /// [`paper_centre_of_pressure`](Self::paper_centre_of_pressure) instead.
    pub fn centre_of_pressure(&self) -> f64 {
        self.area_moment(3) / self.area_moment(2)
    }

    /// The quantity Table 1 prints as r_cp: l r~_3 / r~_2 (m). It lies beyond the wing tip
    /// for the Monarch (erratum 1) and is kept only for the comparison with Table 1.
    pub fn paper_centre_of_pressure(&self) -> f64 {
        self.span * self.radius_of_moment(3) / self.radius_of_moment(2)
    }

    /// All the parameters of section III.A at once.
    pub fn parameters(&self) -> WingParameters {
        WingParameters {
            span: self.span,
            area: self.area(),
            aspect_ratio: self.aspect_ratio(),
            mean_chord: self.mean_chord(),
            r: [
                self.radius_of_moment(1),
                self.radius_of_moment(2),
                self.radius_of_moment(3),
            ],
            area_moments: [
                self.area_moment(1),
                self.area_moment(2),
                self.area_moment(3),
            ],
            virtual_mass: self.virtual_mass(),
            r_virtual: [self.virtual_mass_radius(1), self.virtual_mass_radius(2)],
            centre_of_pressure: self.centre_of_pressure(),
            paper_centre_of_pressure: self.paper_centre_of_pressure(),
        }
    }

    /// The mass centre nu_R of the right wing as a uniform thin plate, from the joint, in
    /// F_R (m), section V.A with eq. (43):
    /// `nu_x = (1/S) int (c_LE^2 - c_TE^2)/2 dy`, `nu_y = (1/S) int c y dy = r~_1 l`, `nu_z = 0`.
    pub fn plate_mass_centre(&self) -> Vec3 {
        let s = self.area();
        Vec3::new(
            0.5 * self.edge_integral(0, 2) / s,
            self.chord_integral(1, 1) / s,
            0.0,
        )
    }

    /// The inertia J_R of the right wing as a uniform thin plate of mass `mass`, about the
    /// joint, in F_R (kg m^2), section V.A with eq. (44):
    /// `J_xx = (m/S) int y^2 c dy`, `J_xy = -(m/S) int y (c_LE^2 - c_TE^2)/2 dy`,
    /// `J_yy = (m/S) int (c_LE^3 - c_TE^3)/3 dy`, `J_zz = J_xx + J_yy`, the rest zero.
    pub fn plate_inertia(&self, mass: f64) -> Mat3 {
        let density = mass / self.area();
        let j_xx = density * self.chord_integral(2, 1);
        let j_xy = -density * 0.5 * self.edge_integral(1, 2);
        let j_yy = density * self.edge_integral(0, 3) / 3.0;
        Mat3::new(j_xx, j_xy, 0.0, j_xy, j_yy, 0.0, 0.0, 0.0, j_xx + j_yy)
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
