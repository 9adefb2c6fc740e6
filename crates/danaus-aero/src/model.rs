//! The quasi-steady blade-element model of paper section III.

//!
//! - this file: the model, its constructors, the span discretisation and the loads;
//! - `accumulate`: the hot path summing the load over the span nodes;
//! - `element`: the per-element forces and the spanwise distribution;
//! - `chordwise`: the chordwise points of application and the hinge load.

mod accumulate;
mod chord;
mod chordwise;
mod element;

use std::sync::Arc;

use danaus_lie::Vec3;
use danaus_morphology::Insect;

use crate::velocity::{ChordVelocity, side_sign};
use chord::Chord;
use nalgebra::SMatrix;

use crate::{
    AeroError, AeroOptions, AffineWingLoad, BladeElements, CoefficientModel, CoefficientTable,
    ForceCoefficients, SpanQuadrature, ThoraxState, WingLoad, WingState, gauss_legendre,
};

/// A chord function `r -> c(r)` shared by clones of a model.
type ChordFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// The quasi-steady aerodynamic model of one wing planform (both wings: the left is the
/// mirror of the right), eqs. (18)-(38), with optional added mass and rotational drag.
///
/// Built once (quadrature rules, chords and coefficients are fixed then);
/// [`Self::wing_load`] evaluates without allocating. Generic over the coefficient model;
/// the default [`CoefficientModel`] is the one selected by [`AeroOptions::coefficients`].
///
/// With [`AeroOptions::split_span`] (default) and a chord function (models from
/// [`Self::new`] or [`Self::from_chord`]), the span is cut where `e1.U(r)` or `e3.U(r)`
/// changes sign. `U` is affine in `r`, so there are at most two such stations; there the
/// integrands of eqs. (23), (25) and (37) have jumps or kinks (the sign factors and the
/// folded angle of attack), which cap a single Gauss rule at algebraic convergence and make
/// the load jump in time whenever a station crosses a node. Each smooth piece gets its own
/// `n`-node rule (`n = options.nodes`), so the convergence is geometric again and the load
/// is continuous in time (the pieces' end points move continuously and a piece of length
/// zero contributes zero). Without a sign change inside the span the fixed `n`-node rule is
/// used, so between one and three times `n` nodes are evaluated.
#[derive(Clone)]
pub struct QuasiSteadyModel<C: ForceCoefficients = CoefficientModel> {
    elements: BladeElements,
    /// The chord at the state-dependent nodes of a split span (`None` without a chord
    /// function).
    chord: Option<Chord>,
    /// The `nodes`-point Gauss-Legendre rule on [-1, 1] as `(x + 1, w)` (empty without a
    /// chord function), applied to each piece of the split span.
    rule: Vec<(f64, f64)>,
    air_density: f64,
    options: AeroOptions,
    coefficients: C,
    /// `C_L`, `C_D` as a piecewise polynomial when `coefficients` is analytic and the table
    /// reproduces it to round-off ([`CoefficientTable::build`]); else `None` (exact).
    table: Option<CoefficientTable>,
    c_rot: f64,
    /// `(x0^3 - (1 - x0)^3) / 3`: chordwise lever integral of the rotational drag.
    rotational_drag_lever: f64,
    /// The spanwise twist at the tip (rad), [`AeroOptions::twist_deg`].
    twist: f64,
    /// The leading edge `c_LE(r)` of the planform the model was built from (for
    /// [`Self::hinge_load`]), `None` for a model built from a chord alone.
    leading_edge: Option<ChordFn>,
}

impl<C: ForceCoefficients + std::fmt::Debug> std::fmt::Debug for QuasiSteadyModel<C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QuasiSteadyModel")
            .field("elements", &self.elements)
            .field("has_chord_function", &self.chord.is_some())
            .field("air_density", &self.air_density)
            .field("options", &self.options)
            .field("coefficients", &self.coefficients)
            .finish()
    }
}

impl QuasiSteadyModel<CoefficientModel> {
    /// The model of a wing planform with `options.nodes` Gauss-Legendre nodes and the
    /// coefficient model of `options.coefficients` (the planform is copied).
    ///
    /// # Errors
    /// Invalid options, density, span or chord.
    pub fn new(
        planform: &danaus_morphology::WingPlanform,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        let planform = planform.clone();
        let span = planform.span();
        let edges = planform.clone();
        let chord = Chord::of_planform(&planform);
        let mut model = Self::from_chord(span, move |r| planform.chord(r), air_density, options)?;
        if model.chord.is_some()
            && let Some(chord) = chord
        {
            // The same values, evaluated inline instead of through the boxed closure.
            model.chord = Some(chord);
        }
        model.leading_edge = Some(Arc::new(move |r| edges.leading_edge(r)));
        Ok(model)
    }

    /// One model per mirror pair of `insect`'s wings ([`Insect::wing_pairs`]: the first
    /// pair, then its `[[wing_pairs]]`), each of its own planform with the insect's air
    /// density and `options`. The loads of a many-winged insect are the sums of the loads
    /// of its wings, each from its pair's model.
    ///
    /// ```
    /// use danaus_aero::{AeroOptions, QuasiSteadyModel};
    /// use danaus_morphology::Insect;
    /// let models = QuasiSteadyModel::for_wing_pairs(&Insect::monarch(), &AeroOptions::default())?;
    /// assert_eq!(models.len(), 1); // the Monarch: fore- and hindwing as one pair
    /// # Ok::<(), danaus_aero::AeroError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn for_wing_pairs(insect: &Insect, options: &AeroOptions) -> Result<Vec<Self>, AeroError> {
        insect
            .wing_pairs()
            .iter()
            .map(|p| Self::new(&p.planform, insect.air_density, options.clone()))
            .collect()
    }

    /// The model of any planform given by its span `l` (m) and chord `c(r)` (m) on `[0, l]`,
    /// with the span quadrature of `options.span_quadrature`.
    ///
    /// # Errors
    /// Invalid options, density, span, or a negative / non-finite chord at a node.
    pub fn from_chord(
        span: f64,
        chord: impl Fn(f64) -> f64 + Send + Sync + 'static,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        options.validate()?;
        if options.span_quadrature == SpanQuadrature::EqualStations {
            // A plain sum over fixed stations: never split, so no chord function kept.
            let elements = BladeElements::equal_stations(span, options.nodes, &chord)?;
            return Self::from_elements(elements, air_density, options);
        }
        let elements = BladeElements::from_chord(span, options.nodes, &chord)?;
        let (x, w) = gauss_legendre(options.nodes)?;
        let rule = x.into_iter().map(|x| x + 1.0).zip(w).collect();
        let mut model = Self::from_elements(elements, air_density, options)?;
        model.chord = Some(Chord::Function(Arc::new(chord)));
        model.rule = rule;
        Ok(model)
    }

    /// The model on given blade elements (any planform, any quadrature, e.g.
    /// [`BladeElements::composite`]); `options.nodes` is ignored in favour of the elements
    /// and the span is never split (there is no chord function to sample).
    ///
    /// # Errors
    /// Invalid options or density.
    pub fn from_elements(
        elements: BladeElements,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        options.validate()?;
        if !(air_density.is_finite() && air_density > 0.0) {
            return Err(AeroError::InvalidDensity {
                density: air_density,
            });
        }
        let x0 = options.pitch_axis;
        Ok(Self {
            elements,
            chord: None,
            rule: Vec::new(),
            air_density,
            c_rot: options.rotational_coefficient(),
            rotational_drag_lever: (x0.powi(3) - (1.0 - x0).powi(3)) / 3.0,
            twist: options.twist_deg.to_radians(),
            leading_edge: None,
            table: table_for(&options.coefficients),
            coefficients: options.coefficients.clone(),
            options,
        })
    }
}

/// The hot-path table of an analytic coefficient model, if it reproduces it to round-off.
fn table_for<C: ForceCoefficients>(coefficients: &C) -> Option<CoefficientTable> {
    if coefficients.is_analytic() {
        CoefficientTable::build(coefficients)
    } else {
        None
    }
}

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The same model with another coefficient model (`options.coefficients` then no longer
    /// describes the coefficients in use).
    pub fn with_coefficients<D: ForceCoefficients>(self, coefficients: D) -> QuasiSteadyModel<D> {
        QuasiSteadyModel {
            elements: self.elements,
            chord: self.chord,
            rule: self.rule,
            air_density: self.air_density,
            options: self.options,
            table: table_for(&coefficients),
            coefficients,
            c_rot: self.c_rot,
            rotational_drag_lever: self.rotational_drag_lever,
            twist: self.twist,
            leading_edge: self.leading_edge,
        }
    }

    /// Call `f(r, weight, chord)` for every quadrature node of this state's span
    /// discretisation (split at the sign changes of `U1`, `U3` when enabled). No allocation.
    #[inline]
    fn for_each_node(&self, field: &ChordVelocity, mut f: impl FnMut(f64, f64, f64)) {
        // With twist the sign changes of the element-frame U are not the affine roots below.
        if let (true, 0.0, Some(chord)) = (self.options.split_span, self.twist, &self.chord) {
            let l = self.elements.span();
            let mut cuts = [0.0, l, l, l];
            let mut count = 1;
            for (a, b) in [(field.u0.x, field.u1.x), (field.u0.z, field.u1.z)] {
                if b != 0.0 {
                    let r = -a / b;
                    if r > 0.0 && r < l {
                        cuts[count] = r;
                        count += 1;
                    }
                }
            }
            if count > 1 {
                if count == 3 && cuts[1] > cuts[2] {
                    cuts.swap(1, 2);
                }
                for k in 0..count {
                    let (a, b) = (cuts[k], cuts[k + 1]);
                    let len = b - a;
                    if len <= 0.0 {
                        continue;
                    }
                    let half = 0.5 * len;
                    for &(x1, w) in &self.rule {
                        let r = a + half * x1;
                        f(r, half * w, chord.at(r).max(0.0));
                    }
                }
                return;
            }
        }
        for e in self.elements.elements() {
            f(e.r, e.weight, e.chord);
        }
    }

    /// The blade elements (nodes, weights, chords).
    pub fn elements(&self) -> &BladeElements {
        &self.elements
    }

    /// Air density `rho` (kg/m^3).
    pub fn air_density(&self) -> f64 {
        self.air_density
    }

    /// The options the model was built with.
    pub fn options(&self) -> &AeroOptions {
        &self.options
    }

    /// The coefficient model.
    pub fn coefficients(&self) -> &C {
        &self.coefficients
    }

    /// `C_rot = pi (0.75 - x0)`.
    pub fn rotational_coefficient(&self) -> f64 {
        self.c_rot
    }

    /// The aerodynamic load on one wing, resolved in its frame, moments about its root:
    /// eqs. (18)-(38) summed over the blade elements. `wind` is the uniform wind velocity
    /// in F_I (assumed constant in time). Never allocates; finite inputs give finite output.
    ///
    /// ```
    /// use danaus_aero::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState, Vec3, Mat3, WingSide};
    /// use danaus_morphology::Insect;
    /// let monarch = Insect::monarch();
    /// let model = QuasiSteadyModel::new(monarch.wing(), 1.225, AeroOptions::default())?;
    /// let wing = |side, sign: f64| WingState {
    ///     side,
    ///     root: Vec3::zeros(),
    ///     attitude: Mat3::identity(),
    ///     angular_velocity: Vec3::new(sign * 20.0, 0.0, 0.0), // both wings flap down
    ///     angular_acceleration: Vec3::zeros(),
    /// };
    /// let hover = ThoraxState::at_rest();
    /// let right = model.wing_load(&hover, &wing(WingSide::Right, 1.0), &Vec3::zeros());
    /// let left = model.wing_load(&hover, &wing(WingSide::Left, -1.0), &Vec3::zeros());
    /// // Mirror symmetry: the same force, the moments mirrored (e2 component flips sign).
    /// assert!((right.force - left.force).norm() < 1e-15 * right.force.norm());
    /// assert!((right.moment.x + left.moment.x).abs() < 1e-15 * right.moment.norm());
    /// # Ok::<(), danaus_aero::AeroError>(())
    /// ```
    pub fn wing_load(&self, thorax: &ThoraxState, wing: &WingState, wind: &Vec3) -> WingLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        if self.twist == 0.0 {
            self.accumulate::<false, false>(&field, s).0
        } else {
            self.accumulate::<false, true>(&field, s).0
        }
    }

    /// [`Self::wing_load`] together with its exact linear sensitivity to the accelerations
    /// that enter `U_dot` (`x_ddot`, `Omega_dot`, `Omega_i_dot`), in the same single pass
    /// over the span nodes (see [`AffineWingLoad`] for where the load is affine). For a
    /// dynamics that solves for accelerations the loads depend on: one call instead of a
    /// load per unit perturbation. Never allocates.
    pub fn wing_load_affine(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
    ) -> AffineWingLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        let (load, [mz, mx]) = if self.twist == 0.0 {
            self.accumulate::<true, false>(&field, s)
        } else {
            self.accumulate::<true, true>(&field, s)
        };
        // The sensitivity is a force in the e1-e3 plane per unit span (along e3 without
        // twist); the moment of (fx, 0, fz) at s r e2 is s r (fz, 0, -fx).
        let mut d_force_d_rate = SMatrix::<f64, 3, 4>::zeros();
        let mut d_moment_d_rate = SMatrix::<f64, 3, 4>::zeros();
        for k in 0..4 {
            d_force_d_rate[(2, k)] = mz[k];
            d_moment_d_rate[(0, k)] = s * mz[k + 2];
            d_force_d_rate[(0, k)] = mx[k];
            d_moment_d_rate[(2, k)] = -s * mx[k + 2];
        }
        let map = ChordVelocity::rate_sensitivity(thorax, wing, self.options.velocity);
        AffineWingLoad {
            load,
            d_force_d_accel: d_force_d_rate * map,
            d_moment_d_accel: d_moment_d_rate * map,
            d_force_d_rate,
            d_moment_d_rate,
        }
    }

    /// [`Self::wing_load`] with the inputs checked first: every component finite, `R` and
    /// `Q_i` rotations (orthogonality error below `1e-6`), and the result finite.
    ///
    /// # Errors
    /// [`AeroError::InvalidState`] naming the offending field.
    pub fn checked_wing_load(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
    ) -> Result<WingLoad, AeroError> {
        let finite = |field: &'static str, v: &[f64]| {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(AeroError::InvalidState {
                    field,
                    reason: "not finite",
                })
            }
        };
        finite("thorax.attitude", thorax.attitude.as_slice())?;
        finite("thorax.velocity", thorax.velocity.as_slice())?;
        finite(
            "thorax.angular_velocity",
            thorax.angular_velocity.as_slice(),
        )?;
        finite("thorax.acceleration", thorax.acceleration.as_slice())?;
        finite(
            "thorax.angular_acceleration",
            thorax.angular_acceleration.as_slice(),
        )?;
        finite("wing.root", wing.root.as_slice())?;
        finite("wing.attitude", wing.attitude.as_slice())?;
        finite("wing.angular_velocity", wing.angular_velocity.as_slice())?;
        finite(
            "wing.angular_acceleration",
            wing.angular_acceleration.as_slice(),
        )?;
        finite("wind", wind.as_slice())?;
        for (field, q) in [
            ("thorax.attitude", &thorax.attitude),
            ("wing.attitude", &wing.attitude),
        ] {
            if danaus_lie::so3::check_rotation(q, 1e-6).is_err() {
                return Err(AeroError::InvalidState {
                    field,
                    reason: "not a rotation matrix",
                });
            }
        }
        let load = self.wing_load(thorax, wing, wind);
        if load.is_finite() {
            Ok(load)
        } else {
            Err(AeroError::InvalidState {
                field: "load",
                reason: "non-finite result",
            })
        }
    }
}
