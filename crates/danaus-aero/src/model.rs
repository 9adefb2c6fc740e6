//! The quasi-steady blade-element model of paper section III.

//!
//! - this file: the model, its constructors, the span discretisation and the loads;
//! - `accumulate`: the hot path summing the load over the span nodes;
//! - `element`: the per-element forces and the spanwise distribution;
//! - `chordwise`: the chordwise points of application and the hinge load;
//! - `scales`: [`CoefficientScales`], the multipliers of `C_L`, `C_D`, `C_rot` applied by
//!   [`QuasiSteadyModel::wing_load_scaled`] (for calibrations);
//! - `span`: the span's pieces (planform breakpoints, root offset) and the node loop.

mod accumulate;
mod added_mass;
mod chord;
mod chordwise;
mod element;
mod scales;
mod span;

pub use scales::CoefficientScales;

use std::sync::Arc;

use danaus_lie::Vec3;
use danaus_morphology::Insect;

use crate::velocity::{ChordVelocity, side_sign};
use chord::Chord;
use nalgebra::SMatrix;
use span::Piece;

use crate::{
    AddedMassForm, AeroError, AeroOptions, AffineWingLoad, BladeElements, CoefficientModel,
    CoefficientTable, ForceCoefficients, PitchAxisSource, ThoraxState, WingLoad, WingState,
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
///
/// The span is `[r_0, l]`, `r_0` the planform's root offset
/// ([`danaus_morphology::WingPlanform::root_offset`]); with [`AeroOptions::split_planform`]
/// (default) it is first cut at the planform's breakpoints (contour vertices, measured
/// stations), each piece with its own rule, and the sign changes then cut each piece
/// again. A smooth planform has one piece `[0, l]` and the rules above exactly.
#[derive(Clone)]
pub struct QuasiSteadyModel<C: ForceCoefficients = CoefficientModel> {
    elements: BladeElements,
    /// The chord at the state-dependent nodes of a split span (`None` without a chord
    /// function).
    chord: Option<Chord>,
    /// The Gauss-Legendre rules on [-1, 1] as `(x + 1, w)` of the span's pieces (empty
    /// without a chord function), applied to each sub-piece of a split span.
    rules: Vec<Vec<(f64, f64)>>,
    /// The static pieces of the span (between the root offset, the planform's breakpoints
    /// and the tip; one piece `[0, l]` for a smooth planform), each with its rule and its
    /// range of `elements`; empty when the elements are not built from pieces.
    pieces: Vec<Piece>,
    /// The leading edge `c_LE` at each element (m): the planform's, or `x0 c`.
    leading: Vec<f64>,
    /// The leading edge at the state-dependent nodes of a split span (`None`: `x0 c`).
    edge: Option<Chord>,
    /// The planform moments of the impulse-form added mass over `elements` with
    /// `leading` (kept with them: `set_leading_edge` renews both).
    added_mass_moments: added_mass::AddedMassMoments,
    /// Whether a term needs the chordwise geometry (the chordwise points, the planform's
    /// pitching axis, the impulse-form added mass): the hot path's extended variant.
    extended: bool,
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
        let breaks = if options.split_planform {
            planform.breakpoints()
        } else {
            vec![planform.root_offset(), span]
        };
        let edges = planform.clone();
        let leading: ChordFn = Arc::new(move |r| edges.leading_edge(r));
        let inline = Chord::of_planform(&planform);
        let inline_edge = Chord::leading_edge_of(&planform);
        let chord: ChordFn = Arc::new(move |r| planform.chord(r));
        let mut model = Self::build(span, &breaks, chord, air_density, options)?;
        if model.chord.is_some()
            && let Some(chord) = inline
        {
            // The same values, evaluated inline instead of through the boxed closure.
            model.chord = Some(chord);
        }
        model.set_leading_edge(inline_edge.unwrap_or(Chord::Function(leading)));
        Ok(model)
    }

    /// One model per mirror pair of `insect`'s wings ([`Insect::wing_pairs`]: the first
    /// pair, then its `[[wing_pairs]]`), each of its own planform with the insect's air
    /// density and `options`, overlaid, for a further pair with its own
    /// `[wing_pairs.aero]` table, by that table key by key (`chordwise` merged key by key,
    /// `coefficients` replaced whole): a pair's own pitch axis, coefficients, nodes, twist. The loads of a many-winged insect are the sums of the loads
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
        (0..insect.wing_pair_count())
            .map(|k| Self::for_wing_pair(insect, k, options))
            .collect()
    }

    /// The model of pair `k` alone of [`Self::for_wing_pairs`] (its planform, the
    /// insect's air density, `options` with the pair's own `[wing_pairs.aero]` over
    /// them).
    ///
    /// # Errors
    /// As [`Self::new`]; [`AeroError::InvalidOption`] naming `wing_pair` for a `k` beyond
    /// the insect's pairs.
    pub fn for_wing_pair(
        insect: &Insect,
        k: usize,
        options: &AeroOptions,
    ) -> Result<Self, AeroError> {
        let pairs = insect.wing_pairs();
        let p = pairs.get(k).ok_or(AeroError::InvalidOption {
            field: "wing_pair",
            value: k as f64,
            reason: "beyond the insect's wing pairs",
        })?;
        let section = format!("wing_pairs[{}].aero", k.saturating_sub(1));
        let options = pair_options(options, p.aero.as_ref(), &section)?;
        Self::new(&p.planform, insect.air_density, options)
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
        Self::build(span, &[0.0, span], Arc::new(chord), air_density, options)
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
        let leading: Vec<f64> = elements.elements().iter().map(|e| x0 * e.chord).collect();
        let added_mass_moments = added_mass::AddedMassMoments::new(elements.elements(), &leading);
        let extended = options.chordwise.is_some()
            || options.pitch_axis_source == PitchAxisSource::Planform
            || (options.added_mass && options.added_mass_form == AddedMassForm::Impulse);
        Ok(Self {
            elements,
            chord: None,
            rules: Vec::new(),
            pieces: Vec::new(),
            leading,
            edge: None,
            added_mass_moments,
            extended,
            air_density,
            c_rot: options.rotational_coefficient(),
            rotational_drag_lever: (x0.powi(3) - (1.0 - x0).powi(3)) / 3.0,
            twist: options.twist_deg.to_radians(),
            table: table_for(&options.coefficients),
            coefficients: options.coefficients.clone(),
            options,
        })
    }
}

/// `options` overlaid by a wing pair's own `aero` table (see
/// [`QuasiSteadyModel::for_wing_pairs`]).
///
/// # Errors
/// [`AeroError::Species`] naming `section` for an unknown or mistyped key; the errors of
/// [`AeroOptions::validate`].
fn pair_options(
    options: &AeroOptions,
    table: Option<&toml::Table>,
    section: &str,
) -> Result<AeroOptions, AeroError> {
    let Some(table) = table else {
        return Ok(options.clone());
    };
    let error = |message: String| {
        AeroError::Species(danaus_morphology::MorphologyError::Section {
            section: section.to_owned(),
            message: message.split_whitespace().collect::<Vec<_>>().join(" "),
        })
    };
    let mut merged = match toml::Value::try_from(options) {
        Ok(toml::Value::Table(t)) => t,
        Ok(_) => return Err(error("the options do not serialise as a table".into())),
        Err(e) => return Err(error(e.to_string())),
    };
    for (key, value) in table {
        match (key.as_str(), merged.get_mut(key), value) {
            ("chordwise", Some(toml::Value::Table(base)), toml::Value::Table(over)) => {
                for (k, v) in over {
                    base.insert(k.clone(), v.clone());
                }
            }
            _ => {
                merged.insert(key.clone(), value.clone());
            }
        }
    }
    let out: AeroOptions = toml::Value::Table(merged)
        .try_into()
        .map_err(|e: toml::de::Error| error(e.to_string()))?;
    out.validate()?;
    Ok(out)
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
            rules: self.rules,
            pieces: self.pieces,
            leading: self.leading,
            edge: self.edge,
            added_mass_moments: self.added_mass_moments,
            extended: self.extended,
            air_density: self.air_density,
            options: self.options,
            table: table_for(&coefficients),
            coefficients,
            c_rot: self.c_rot,
            rotational_drag_lever: self.rotational_drag_lever,
            twist: self.twist,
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
        self.wing_load_scaled(thorax, wing, wind, &CoefficientScales::UNIT)
    }

    /// [`Self::wing_load`] with the lift, drag and rotational coefficients multiplied by
    /// `scales` ([`CoefficientScales::UNIT`] gives [`Self::wing_load`] bit for bit). Never
    /// allocates.
    pub fn wing_load_scaled(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
        scales: &CoefficientScales,
    ) -> WingLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        let scales = &self.options.scales.then(scales);
        match (self.twist == 0.0, self.extended) {
            (true, false) => self.accumulate::<false, false, false>(&field, s, scales).0,
            (false, false) => self.accumulate::<false, true, false>(&field, s, scales).0,
            (true, true) => self.accumulate::<false, false, true>(&field, s, scales).0,
            (false, true) => self.accumulate::<false, true, true>(&field, s, scales).0,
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
        self.wing_load_affine_scaled(thorax, wing, wind, &CoefficientScales::UNIT)
    }

    /// [`Self::wing_load_affine`] with the lift, drag and rotational coefficients
    /// multiplied by `scales` (the rotational part of the sensitivity scales with it;
    /// [`CoefficientScales::UNIT`] gives [`Self::wing_load_affine`] bit for bit). Never
    /// allocates.
    pub fn wing_load_affine_scaled(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
        scales: &CoefficientScales,
    ) -> AffineWingLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        let scales = &self.options.scales.then(scales);
        let (load, sens) = match (self.twist == 0.0, self.extended) {
            (true, false) => self.accumulate::<true, false, false>(&field, s, scales),
            (false, false) => self.accumulate::<true, true, false>(&field, s, scales),
            (true, true) => self.accumulate::<true, false, true>(&field, s, scales),
            (false, true) => self.accumulate::<true, true, true>(&field, s, scales),
        };
        let (mz, mx, my) = (sens.mz, sens.mx, sens.my);
        // The sensitivity is a force in the e1-e3 plane per unit span (along e3 without
        // twist); the moment of (fx, 0, fz) at s r e2 is s r (fz, 0, -fx); the chordwise
        // lever arms add the e2 part `my`.
        let mut d_force_d_rate = SMatrix::<f64, 3, 4>::zeros();
        let mut d_moment_d_rate = SMatrix::<f64, 3, 4>::zeros();
        for k in 0..4 {
            d_force_d_rate[(2, k)] = mz[k];
            d_moment_d_rate[(0, k)] = s * mz[k + 2];
            d_force_d_rate[(0, k)] = mx[k];
            d_moment_d_rate[(2, k)] = -s * mx[k + 2];
            d_moment_d_rate[(1, k)] = my[k];
        }
        let map = ChordVelocity::rate_sensitivity(thorax, wing, self.options.velocity);
        let mut d_force_d_accel = d_force_d_rate * map;
        let mut d_moment_d_accel = d_moment_d_rate * map;
        if self.extended {
            // The impulse form's rotational added mass sees the pitch acceleration e2.W_dot.
            let pitch = ChordVelocity::pitch_acceleration_sensitivity(wing, self.options.velocity);
            d_force_d_accel += sens.force_pitch * pitch;
            d_moment_d_accel += sens.moment_pitch * pitch;
        }
        AffineWingLoad {
            load,
            d_force_d_accel,
            d_moment_d_accel,
            d_force_d_rate,
            d_moment_d_rate,
            d_force_d_pitch_acceleration: sens.force_pitch,
            d_moment_d_pitch_acceleration: sens.moment_pitch,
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
