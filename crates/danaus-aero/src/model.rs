//! The quasi-steady blade-element model of paper section III.

mod chordwise;

use std::sync::Arc;

use danaus_lie::Vec3;
use danaus_lie::so3::{self, Axis};

use crate::velocity::{
    ChordVelocity, angle_of_attack, norm_u_alpha_dot, rotational_sign, sgn, side_sign,
};
use nalgebra::SMatrix;

use crate::{
    AddedMassForm, AeroError, AeroOptions, AffineWingLoad, BladeElements, CoefficientModel,
    CoefficientTable, ElementLoad, ForceCoefficients, SpanQuadrature, SpanwiseDistribution,
    ThoraxState, WingLoad, WingState, gauss_legendre,
};

/// The per-unit-span terms of one element (N/m), wing frame.
struct Terms {
    alpha: f64,
    norm_u_alpha_dot: f64,
    lift: Vec3,
    drag: Vec3,
    rotational: Vec3,
    added_mass: Vec3,
    rotational_drag: Vec3,
}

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
    chord: Option<ChordFn>,
    /// The `nodes`-point Gauss-Legendre rule on [-1, 1] (empty without a chord function),
    /// applied to each piece of the split span.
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
        let mut model = Self::from_chord(span, move |r| planform.chord(r), air_density, options)?;
        model.leading_edge = Some(Arc::new(move |r| edges.leading_edge(r)));
        Ok(model)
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
        let rule = x.into_iter().zip(w).collect();
        let mut model = Self::from_elements(elements, air_density, options)?;
        model.chord = Some(Arc::new(chord));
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
                    for &(x, w) in &self.rule {
                        let r = a + 0.5 * len * (x + 1.0);
                        f(r, 0.5 * len * w, chord(r).max(0.0));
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

    /// The per-unit-span forces of one element seeing chord velocity `u` and rate `u_dot`.
    #[inline]
    fn terms(
        &self,
        c: f64,
        u: &Vec3,
        u_dot: &Vec3,
        (frame_rate, pitch_rate): (&Vec3, f64),
        floor: f64,
    ) -> Terms {
        let rho = self.air_density;
        let speed = (u.x * u.x + u.z * u.z).sqrt();
        let zero = Vec3::zeros();
        let (alpha, nad, lift, drag, rotational) = if speed > floor {
            let alpha = angle_of_attack(u);
            let q = 0.5 * rho * c * speed;
            // eq. (23): direction sgn(U1 U3) e2 x U, with ||e2 x U|| = ||U||.
            let e2_u = Vec3::new(u.z, 0.0, -u.x);
            let (c_l, c_d) = if self.coefficients.is_signed() {
                self.coefficients.signed(u.x, u.z)
            } else {
                (
                    self.coefficients.lift(alpha) * sgn(u.x * u.z),
                    self.coefficients.drag(alpha),
                )
            };
            let lift = (q * c_l) * e2_u;
            // eq. (25)
            let drag = (-q * c_d) * u;
            let nad = norm_u_alpha_dot(u, u_dot);
            let rotational = if self.options.rotational_force {
                // eqs. (33), (35)-(37)
                let sig = rotational_sign(u, u_dot, alpha, nad);
                Vec3::new(0.0, 0.0, rho * self.c_rot * nad.abs() * sig * c * c)
            } else {
                zero
            };
            (alpha, nad, lift, drag, rotational)
        } else {
            (0.0, 0.0, zero, zero, zero)
        };
        let added_mass = if self.options.added_mass {
            // Virtual mass of a plate section, rho pi c^2 / 4, times the normal acceleration.
            let m_a = 0.25 * std::f64::consts::PI * rho * c * c;
            let mut f = Vec3::new(0.0, 0.0, -m_a * u_dot.z);
            if self.options.added_mass_form == AddedMassForm::Impulse {
                // -m_a U_n (W x e3), W x e3 = (W2, -W1, 0).
                let w = frame_rate;
                f += -m_a * u.z * Vec3::new(w.y, -w.x, 0.0);
            }
            f
        } else {
            zero
        };
        let rotational_drag = if self.options.rotational_drag {
            let k = 0.5
                * rho
                * self.options.rotational_drag_coefficient
                * self.rotational_drag_lever
                * c
                * c
                * c;
            Vec3::new(0.0, 0.0, k * pitch_rate * pitch_rate.abs())
        } else {
            zero
        };
        Terms {
            alpha,
            norm_u_alpha_dot: nad,
            lift,
            drag,
            rotational,
            added_mass,
            rotational_drag,
        }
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

    /// The load summed over the span nodes and, with `SENS`, the moments of the gradient
    /// `(gx, gz) = d (e3 . dF) / d (e1.U_dot, e3.U_dot)` of each element's force per unit
    /// span: `[sum w gx, sum w gz, sum w r gx, sum w r gz, sum w r^2 gx, sum w r^2 gz]`.
    ///
    /// The hot path of [`Self::wing_load`]: per node only the in-plane components
    /// `(e1.U, e3.U)` and scalars are formed (every force density lies in the `e1, e3`
    /// plane, and the moment of a force `f` at `s r e2` is `s r (f3, 0, -f1)`), and the
    /// coefficients, from the [`CoefficientTable`] of an analytic model (no library call)
    /// or exactly through one `atan` otherwise. The rotational force of eqs. (33)-(37) is taken
    /// in its closed form `-sgn(U1) rho C_rot c^2 (U1 U3_dot - U3 U1_dot) / ||U||`, which
    /// is `-rho C_rot c^2 U3_dot` at `alpha = 0`; at `U1 = 0` (`alpha = pi/2`) eq. (34)'s
    /// one-sided value gives `rho C_rot c^2 |U1_dot| sgn(U3)`, with the slope of the given
    /// side. It equals the private per-element `terms` (used by [`Self::spanwise`]) to
    /// round-off (tested to 1e-14).
    #[inline(always)]
    fn accumulate<const SENS: bool, const TWIST: bool>(
        &self,
        field: &ChordVelocity,
        s: f64,
    ) -> (WingLoad, [[f64; 6]; 2]) {
        let rho = self.air_density;
        let rot_on = self.options.rotational_force;
        let am_on = self.options.added_mass;
        let am_impulse = self.options.added_mass_form == AddedMassForm::Impulse;
        let rd_on = self.options.rotational_drag;
        let k_rot = rho * self.c_rot;
        let k_am = -0.25 * std::f64::consts::PI * rho;
        let pr = field.pitch_rate;
        let k_rd = 0.5
            * rho
            * self.options.rotational_drag_coefficient
            * self.rotational_drag_lever
            * (pr * pr.abs());
        let (u0, u1, ud0, ud1) = (field.u0, field.u1, field.u0_dot, field.u1_dot);
        let w = field.frame_rate;
        // twist angle per metre of span: tau(r) = twist r / l
        let twist_rate = self.twist / self.elements.span();
        // [w f, w r f] sums, wing frame: lift x, lift z, drag x, drag z, rotational z,
        // added-mass z, rotational-drag z, added-mass x, (unused), rotational x,
        // rotational-drag x.
        let mut f = [[0.0f64; 2]; 11];
        // Moments of the sensitivity of the e3 (mz) and e1 (mx) force densities.
        let mut mz = [0.0; 6];
        let mut mx = [0.0; 6];
        // [w f, w r f] of the added mass along e2 (impulse form).
        let mut am_y = [0.0f64; 2];
        self.for_each_node(field, |r, wt, c| {
            // The element frame is the wing frame turned by tau(r) about e2: components
            // v' = Ry(tau)^T v, and back v = Ry(tau) v' (tau = 0 without twist).
            let (sn, cs) = if TWIST {
                (twist_rate * r).sin_cos()
            } else {
                (0.0, 1.0)
            };
            let (ux, uz) = (u0.x + r * u1.x, u0.z + r * u1.z);
            let (udx, udz) = (ud0.x + r * ud1.x, ud0.z + r * ud1.z);
            let (ux, uz, udx, udz) = if TWIST {
                (
                    cs * ux - sn * uz,
                    sn * ux + cs * uz,
                    cs * udx - sn * udz,
                    sn * udx + cs * udz,
                )
            } else {
                (ux, uz, udx, udz)
            };
            let wr = wt * r;
            // Add an element-frame force (vx', vz') to the wing-frame sums kx, kz.
            let mut add = |kx: usize, kz: usize, vx: f64, vz: f64| {
                let (x, z) = if TWIST {
                    (cs * vx + sn * vz, -sn * vx + cs * vz)
                } else {
                    (vx, vz)
                };
                f[kx][0] += wt * x;
                f[kx][1] += wr * x;
                f[kz][0] += wt * z;
                f[kz][1] += wr * z;
            };
            // The sensitivity (gx', gz') of an element-frame e3' force to (udx', udz'):
            // in wing-frame rates (Gx, Gz) = (c gx' + s gz', -s gx' + c gz'), the force
            // along Ry e3 = (s, 0, c).
            let mut sens = |gx: f64, gz: f64| {
                let (gx, gz) = if TWIST {
                    (cs * gx + sn * gz, -sn * gx + cs * gz)
                } else {
                    (gx, gz)
                };
                for (m, dir) in [(&mut mz, cs), (&mut mx, sn)] {
                    if TWIST || dir != 0.0 {
                        m[0] += wt * dir * gx;
                        m[1] += wt * dir * gz;
                        m[2] += wr * dir * gx;
                        m[3] += wr * dir * gz;
                        m[4] += wr * r * dir * gx;
                        m[5] += wr * r * dir * gz;
                    }
                }
            };
            let speed = (ux * ux + uz * uz).sqrt();
            if speed > field.speed_floor(r) {
                let (a1, a3) = (ux.abs(), uz.abs());
                let q = 0.5 * rho * c * speed;
                // C_L with the sign rule of eq. (23) applied (times +-1 or 0, exact), C_D.
                let (c_l, c_d) = match &self.table {
                    // C_L, C_D at alpha = atan2(|U3|, |U1|) without the arctangent.
                    Some(t) => {
                        let (l, d) = t.eval(a1, a3);
                        (l * sgn(ux * uz), d)
                    }
                    // The folded alpha through one `atan`, or a signed model's own angle.
                    None => self.coefficients.signed(ux, uz),
                };
                // eq. (23): C_L q e2 x U, e2 x U = (U3, 0, -U1); eq. (25).
                let cl = q * c_l;
                let cd = -q * c_d;
                add(0, 1, cl * uz, -cl * ux);
                add(2, 3, cd * ux, cd * uz);
                if rot_on {
                    let kc = k_rot * c * c;
                    let (rot, gx, gz) = if ux == 0.0 {
                        let side = if udx < 0.0 { -1.0 } else { 1.0 };
                        (kc * udx.abs() * sgn(uz), kc * sgn(uz) * side, 0.0)
                    } else {
                        let g = -sgn(ux) * kc / speed;
                        (g * (ux * udz - uz * udx), -g * uz, g * ux)
                    };
                    add(9, 4, 0.0, rot);
                    if SENS {
                        sens(gx, gz);
                    }
                }
            }
            if am_on {
                // Virtual mass of a plate section, rho pi c^2 / 4, times the normal rate.
                let g = k_am * c * c;
                add(7, 5, 0.0, g * udz);
                if am_impulse {
                    // -m_a U_n (W' x e3), W' x e3 = (W'2, -W'1, 0), W' = Ry^T W:
                    // velocities only, no acceleration sensitivity.
                    let w1 = if TWIST { cs * w.x - sn * w.z } else { w.x };
                    add(7, 5, g * uz * w.y, 0.0);
                    am_y[0] += wt * (-g * uz * w1);
                    am_y[1] += wr * (-g * uz * w1);
                }
                if SENS {
                    sens(0.0, g);
                }
            }
            if rd_on {
                add(10, 6, 0.0, k_rd * c * c * c);
            }
        });
        let lift = Vec3::new(f[0][0], 0.0, f[1][0]);
        let drag = Vec3::new(f[2][0], 0.0, f[3][0]);
        let xz = |kx: usize, kz: usize| Vec3::new(f[kx][0], 0.0, f[kz][0]);
        // moment of (fx, 0, fz) at s r e2: s r (fz, 0, -fx)
        let moment_xz = |kx: usize, kz: usize| Vec3::new(s * f[kz][1], 0.0, -s * f[kx][1]);
        let mut out = WingLoad {
            force: Vec3::zeros(),
            moment: Vec3::zeros(),
            lift,
            drag,
            rotational: xz(9, 4),
            added_mass: Vec3::new(f[7][0], am_y[0], f[5][0]),
            rotational_drag: xz(10, 6),
            lift_moment: moment_xz(0, 1),
            drag_moment: moment_xz(2, 3),
            rotational_moment: moment_xz(9, 4),
            // The spanwise part (am_y) has no moment about the root: it acts along e2.
            added_mass_moment: moment_xz(7, 5),
            rotational_drag_moment: moment_xz(10, 6),
        };
        out.force = out.lift + out.drag + out.rotational + out.added_mass + out.rotational_drag;
        out.moment = out.lift_moment
            + out.drag_moment
            + out.rotational_moment
            + out.added_mass_moment
            + out.rotational_drag_moment;
        (out, [mz, mx])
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

    /// The spanwise distribution of flow and force per unit span at every node, for plots.
    /// Allocates its result; `sum_k weight_k * element_k.force()` equals
    /// [`Self::wing_load`]'s force.
    pub fn spanwise(
        &self,
        thorax: &ThoraxState,
        wing: &WingState,
        wind: &Vec3,
    ) -> SpanwiseDistribution {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let mut elements = Vec::with_capacity(self.elements.len() + 4);
        self.for_each_node(&field, |r, weight, chord| {
            let u = field.velocity(r);
            let u_dot = field.velocity_rate(r);
            // The element frame: the wing frame turned by the twist tau(r) about e2.
            let ry = so3::exp_axis(Axis::Y, self.twist * r / self.elements.span());
            let back = ry.transpose();
            let mut t = self.terms(
                chord,
                &(back * u),
                &(back * u_dot),
                (&(back * field.frame_rate), field.pitch_rate),
                field.speed_floor(r),
            );
            for v in [
                &mut t.lift,
                &mut t.drag,
                &mut t.rotational,
                &mut t.added_mass,
                &mut t.rotational_drag,
            ] {
                *v = ry * *v;
            }
            elements.push(ElementLoad {
                r,
                weight,
                chord,
                velocity: u,
                velocity_rate: u_dot,
                alpha: t.alpha,
                norm_u_alpha_dot: t.norm_u_alpha_dot,
                lift: t.lift,
                drag: t.drag,
                rotational: t.rotational,
                added_mass: t.added_mass,
                rotational_drag: t.rotational_drag,
            });
        });
        SpanwiseDistribution {
            side: wing.side,
            elements,
        }
    }
}
