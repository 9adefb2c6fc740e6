//! The quasi-steady blade-element model of paper section III.

use danaus_lie::Vec3;

use crate::velocity::{
    ChordVelocity, SPEED_FLOOR, angle_of_attack, norm_u_alpha_dot, rotational_sign, sgn, side_sign,
};
use crate::{
    AeroError, AeroOptions, BladeElement, BladeElements, CoefficientModel, ElementLoad,
    ForceCoefficients, SpanwiseDistribution, ThoraxState, WingLoad, WingState,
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

/// `e2 x f = (f3, 0, -f1)`.
#[inline]
fn e2_cross(f: &Vec3) -> Vec3 {
    Vec3::new(f.z, 0.0, -f.x)
}

/// The quasi-steady aerodynamic model of one wing planform (both wings: the left is the
/// mirror of the right), eqs. (18)-(38), with optional added mass and rotational drag.
///
/// Built once (quadrature nodes, chords and coefficients are fixed then); [`Self::wing_load`]
/// evaluates without allocating. Generic over the coefficient model; the default
/// [`CoefficientModel`] is the one selected by [`AeroOptions::coefficients`].
#[derive(Debug, Clone)]
pub struct QuasiSteadyModel<C: ForceCoefficients = CoefficientModel> {
    elements: BladeElements,
    air_density: f64,
    options: AeroOptions,
    coefficients: C,
    c_rot: f64,
    /// `(x0^3 - (1 - x0)^3) / 3`: chordwise lever integral of the rotational drag.
    rotational_drag_lever: f64,
}

impl QuasiSteadyModel<CoefficientModel> {
    /// The model of a wing planform with `options.nodes` Gauss-Legendre nodes and the
    /// coefficient model of `options.coefficients`.
    ///
    /// # Errors
    /// Invalid options, density, span or chord.
    pub fn new(
        planform: &danaus_morphology::WingPlanform,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        options.validate()?;
        let elements =
            BladeElements::from_chord(planform.span(), options.nodes, |r| planform.chord(r))?;
        Self::from_elements(elements, air_density, options)
    }

    /// The model on given blade elements (any planform, any quadrature); `options.nodes` is
    /// ignored in favour of the elements.
    ///
    /// # Errors
    /// Invalid options or density.
    pub fn from_elements(
        elements: BladeElements,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        let coefficients = options.coefficients.clone();
        Self::with_coefficients(elements, air_density, options, coefficients)
    }
}

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The model with a user-supplied coefficient model (`options.coefficients` is then
    /// ignored but still validated).
    ///
    /// # Errors
    /// Invalid options or density.
    pub fn with_coefficients(
        elements: BladeElements,
        air_density: f64,
        options: AeroOptions,
        coefficients: C,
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
            air_density,
            c_rot: options.rotational_coefficient(),
            rotational_drag_lever: (x0.powi(3) - (1.0 - x0).powi(3)) / 3.0,
            options,
            coefficients,
        })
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
    fn terms(&self, e: &BladeElement, u: &Vec3, u_dot: &Vec3, pitch_rate: f64) -> Terms {
        let rho = self.air_density;
        let c = e.chord;
        let speed = u.x.hypot(u.z);
        let zero = Vec3::zeros();
        let (alpha, nad, lift, drag, rotational) = if speed > SPEED_FLOOR {
            let alpha = angle_of_attack(u);
            let q = 0.5 * rho * c * speed;
            // eq. (23): direction sgn(U1 U3) e2 x U, with ||e2 x U|| = ||U||.
            let e2_u = Vec3::new(u.z, 0.0, -u.x);
            let lift = (q * self.coefficients.lift(alpha) * sgn(u.x * u.z)) * e2_u;
            // eq. (25)
            let drag = (-q * self.coefficients.drag(alpha)) * u;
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
            Vec3::new(
                0.0,
                0.0,
                -0.25 * std::f64::consts::PI * rho * c * c * u_dot.z,
            )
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
    pub fn wing_load(&self, thorax: &ThoraxState, wing: &WingState, wind: &Vec3) -> WingLoad {
        let field = ChordVelocity::new(thorax, wing, wind, self.options.velocity);
        let s = side_sign(wing.side);
        let mut out = WingLoad::zero();
        for e in self.elements.elements() {
            let u = field.velocity(e.r);
            let u_dot = field.velocity_rate(e.r);
            let t = self.terms(e, &u, &u_dot, field.pitch_rate);
            let w = e.weight;
            // Moments about the root: the chord sits at s r e2, eqs. (27), (32).
            let arm = s * e.r * w;
            out.lift += w * t.lift;
            out.drag += w * t.drag;
            out.rotational += w * t.rotational;
            out.added_mass += w * t.added_mass;
            out.rotational_drag += w * t.rotational_drag;
            out.lift_moment += arm * e2_cross(&t.lift);
            out.drag_moment += arm * e2_cross(&t.drag);
            out.rotational_moment += arm * e2_cross(&t.rotational);
            out.added_mass_moment += arm * e2_cross(&t.added_mass);
            out.rotational_drag_moment += arm * e2_cross(&t.rotational_drag);
        }
        out.force = out.lift + out.drag + out.rotational + out.added_mass + out.rotational_drag;
        out.moment = out.lift_moment
            + out.drag_moment
            + out.rotational_moment
            + out.added_mass_moment
            + out.rotational_drag_moment;
        out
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
        let elements = self
            .elements
            .elements()
            .iter()
            .map(|e| {
                let u = field.velocity(e.r);
                let u_dot = field.velocity_rate(e.r);
                let t = self.terms(e, &u, &u_dot, field.pitch_rate);
                ElementLoad {
                    r: e.r,
                    weight: e.weight,
                    chord: e.chord,
                    velocity: u,
                    velocity_rate: u_dot,
                    alpha: t.alpha,
                    norm_u_alpha_dot: t.norm_u_alpha_dot,
                    lift: t.lift,
                    drag: t.drag,
                    rotational: t.rotational,
                    added_mass: t.added_mass,
                    rotational_drag: t.rotational_drag,
                }
            })
            .collect();
        SpanwiseDistribution {
            side: wing.side,
            elements,
        }
    }
}
