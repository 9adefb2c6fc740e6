//! Thorax and abdomen aerodynamics as slender bodies of revolution (not in the paper,
//! which gives the body no aerodynamic load).
//!
//! Each segment is the circular cylinder of the morphology (length `L`, diameter `d`,
//! section V.A), its axis `e1` of its own frame, its centre at mid-length. The air's
//! velocity relative to the body is split into the axial part `u = V . e1` and the
//! cross-flow `V_c = V - u e1` (`|V_c| = |V| sin alpha`, alpha the incidence):
//!
//! - cross-flow drag, after Allen & Perkins (1951, NACA Rep. 1048): every slice `ds` of
//!   the body is a circular cylinder in the cross-flow, `dF_c = 1/2 rho eta C_dc(Re_c) d
//!   |V_c| V_c ds`, with the drag coefficient of an infinite circular cylinder at its own
//!   Reynolds number `Re_c = |V_c| d / nu` by White's correlation
//!   `C_dc = 1 + 10 Re_c^(-2/3)` (White, Viscous Fluid Flow, 2nd ed. 1991, eq. 3-225;
//!   `1 <= Re_c <= 2e5`) and `eta` the finite-length factor of a cylinder of aspect
//!   `L / d` ([`finite_length_factor`]). At a fixed `Re_c` the normal force is
//!   `1/2 rho |V|^2 sin^2 alpha eta C_dc d L`, the `sin^2` of the incidence. Allen & Perkins'
//!   potential (slender-body) term `sin 2 alpha cos(alpha / 2)` is proportional to the
//!   base area and vanishes for a closed body, so it is absent.
//! - axial drag: skin friction of a laminar boundary layer on the wetted area `pi d L`,
//!   Blasius' `C_f = 1.328 / sqrt(Re_L)`, `Re_L = |u| L / nu` (Schlichting & Gersten 2017,
//!   ch. 7), times Hoerner's (1965, Fluid-Dynamic Drag, ch. 6) form factor of a body of
//!   revolution, `1 + 1.5 (d / L)^1.5 + 7 (d / L)^3`, for its pressure drag:
//!   `F_a = 1/2 rho C_f (1 + ...) pi d L |u| u e1`.
//!
//! The forces act along the air's relative velocity, so they take energy from the motion
//! relative to the air and never give it (the tests check it). A body rotating with
//! angular velocity `omega` sees `V(s) = V - omega x (s e1)` along its axis; the
//! cross-flow load is then integrated over the length by 8-point Gauss rules on the two
//! pieces either side of the station where the cross-flow is smallest, which gives its
//! moment about the centre.

use danaus_lie::Vec3;
use danaus_morphology::Insect;
use serde::{Deserialize, Serialize};

use crate::AeroError;

mod insect;

pub use insect::{BodyMotion, BodyPartLoad, InsectBodies, InsectBodyLoads};

/// Kinematic viscosity of sea-level standard air, `nu = mu / rho = 1.7894e-5 / 1.225`
/// (m^2/s): ISO 2533 International Standard Atmosphere at 15 degC. The default when
/// neither the options nor the insect give one.
pub const AIR_KINEMATIC_VISCOSITY: f64 = 1.7894e-5 / 1.225;

/// Eight-point Gauss-Legendre nodes and weights on `[-1, 1]` (positive half).
const GAUSS8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Options of the body aerodynamics (TOML table `[aero.body]`); every field has a default
/// and unknown keys are rejected.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BodyAeroOptions {
    /// Give the thorax and the abdomen their own aerodynamic loads (default `false`: the
    /// paper's model; the `extended` profile turns it on).
    pub enabled: bool,
    /// Kinematic viscosity of the air `nu` (m^2/s) for the Reynolds numbers; `None`
    /// (default, omitted from the TOML) takes the insect file's `air_viscosity / air_density`
    /// when it has one, else [`AIR_KINEMATIC_VISCOSITY`]
    /// ([`BodyAeroOptions::kinematic_viscosity_for`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinematic_viscosity: Option<f64>,
}

impl BodyAeroOptions {
    /// The kinematic viscosity to use for `insect`: the option's, else the insect's
    /// `air_viscosity / air_density`, else [`AIR_KINEMATIC_VISCOSITY`].
    pub fn kinematic_viscosity_for(&self, insect: &Insect) -> f64 {
        self.kinematic_viscosity
            .or_else(|| insect.kinematic_viscosity())
            .unwrap_or(AIR_KINEMATIC_VISCOSITY)
    }

    /// Check every field.
    ///
    /// # Errors
    /// [`AeroError::InvalidOption`] naming `body.kinematic_viscosity`.
    pub fn validate(&self) -> Result<(), AeroError> {
        if let Some(nu) = self.kinematic_viscosity
            && !(nu.is_finite() && nu > 0.0)
        {
            return Err(AeroError::InvalidOption {
                field: "body.kinematic_viscosity",
                value: nu,
                reason: "must be positive and finite (m^2/s)",
            });
        }
        Ok(())
    }
}

/// The drag coefficient of an infinite circular cylinder in cross-flow at the Reynolds
/// number `re = U d / nu`: White's correlation `1 + 10 re^(-2/3)` (White 1991, eq. 3-225,
/// for `1 <= re <= 2e5`; it tends to 1 at high `re`, and its Stokes-like growth at low
/// `re` keeps the force `~ U^(4/3)` finite). Infinite at `re = 0` (the force is zero there;
/// [`SlenderBody::load`] skips it).
pub fn cylinder_cross_flow_drag(re: f64) -> f64 {
    // This runs at every slice of both bodies in every right-hand side: `re^(-2/3)` as the
    // square of `re^(-1/3)` from `inverse_cube_root` (a third of the library `cbrt`'s
    // instructions and no division), outside its range through `cbrt`.
    if (1e-200..=1e200).contains(&re) {
        let y = inverse_cube_root(re);
        1.0 + 10.0 * y * y
    } else {
        let c = re.cbrt();
        1.0 + 10.0 / (c * c)
    }
}

/// `x^(-1/3)` for `1e-200 <= x <= 1e200`: a first guess from the exponent bits
/// (`bits(y) = C - bits(x) / 3`, relative error below 4 %) and four Newton steps on
/// `y^-3 = x`, `y <- y (4 - x y^3) / 3`, each squaring the relative error (times 2), to
/// within 1e-15 of the exact value (tested against `cbrt` over the range).
#[inline(always)]
fn inverse_cube_root(x: f64) -> f64 {
    const GUESS: u64 = 0x553f_0400_0000_0000;
    let mut y = f64::from_bits(GUESS - x.to_bits() / 3);
    for _ in 0..4 {
        y *= (4.0 - x * y * y * y) * (1.0 / 3.0);
    }
    y
}

#[cfg(test)]
mod tests {
    use super::inverse_cube_root;

    #[test]
    fn the_inverse_cube_root_is_cbrts_to_a_few_ulp() {
        // Every binade from 1e-200 to 1e200, 64 points in each: the first guess's error
        // is periodic in the binade, so this covers it.
        let mut worst = 0.0f64;
        let mut x = 1e-200f64;
        while x <= 1e200 {
            for k in 0..64 {
                let v = x * (1.0 + k as f64 / 64.0);
                let exact = 1.0 / v.cbrt();
                worst = worst.max((inverse_cube_root(v) - exact).abs() / exact);
            }
            x *= 2.0;
        }
        assert!(worst < 1e-15, "worst relative error {worst:e}");
    }
}

/// Wieselsberger's (1922) ratio of the drag of a circular cylinder of finite length to that
/// of an infinite one in subcritical cross-flow, as tabulated by Goldstein (1938, Modern
/// Developments in Fluid Dynamics, vol. 2) and used by Allen & Perkins (1951) as `eta`:
/// `L/d` = 1, 2, 5, 10, 20, 40 give 0.63, 0.68, 0.74, 0.82, 0.90, 0.98.
const FINITE_LENGTH: [(f64, f64); 6] = [
    (1.0, 0.63),
    (2.0, 0.68),
    (5.0, 0.74),
    (10.0, 0.82),
    (20.0, 0.90),
    (40.0, 0.98),
];

/// The finite-length factor `eta(L / d)` of the cross-flow drag: Wieselsberger's ratios
/// (`L/d` = 1, 2, 5, 10, 20, 40 give 0.63, 0.68, 0.74, 0.82, 0.90, 0.98) interpolated
/// linearly in `ln(L / d)`, held at its end values outside `[1, 40]`.
pub fn finite_length_factor(slenderness: f64) -> f64 {
    let t = &FINITE_LENGTH;
    if slenderness <= t[0].0 {
        return t[0].1;
    }
    for w in t.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if slenderness <= x1 {
            let s = (slenderness.ln() - x0.ln()) / (x1.ln() - x0.ln());
            return y0 + s * (y1 - y0);
        }
    }
    t[t.len() - 1].1
}

/// A slender body of revolution: a circular cylinder of `length` L and `diameter` d along
/// `e1` of its own frame, centred at mid-length (the morphology's thorax and abdomen).
///
/// ```
/// use danaus_aero::body::{AIR_KINEMATIC_VISCOSITY, SlenderBody};
/// use danaus_aero::Vec3;
/// use danaus_morphology::Insect;
/// let thorax = SlenderBody::thorax(&Insect::monarch())?;
/// // Forward flight at 1 m/s, the thorax pitched 30 deg nose up: the air comes from ahead
/// // and below it.
/// let a = 30f64.to_radians();
/// let air = Vec3::new(-a.cos(), 0.0, -a.sin());
/// let load = thorax.load(&air, 1.225, AIR_KINEMATIC_VISCOSITY);
/// assert!(load.force.dot(&air) > 0.0); // a drag: along the air's relative velocity
/// assert_eq!(load.moment, Vec3::zeros()); // a uniform cross-flow acts at the centre
/// # Ok::<(), danaus_aero::AeroError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlenderBody {
    /// Length `L` along the axis (m).
    pub length: f64,
    /// Diameter `d` (m).
    pub diameter: f64,
    /// The finite-length factor `eta` of the cross-flow drag ([`finite_length_factor`]).
    pub finite_length_factor: f64,
}

/// The aerodynamic load on a [`SlenderBody`], in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyLoad {
    /// Resultant force (N): `axial + cross_flow`.
    pub force: Vec3,
    /// Moment about the body's centre (mid-length on the axis) (N m).
    pub moment: Vec3,
    /// The axial (friction and form) drag (N), along `e1`.
    pub axial: Vec3,
    /// The cross-flow drag (N), normal to `e1`.
    pub cross_flow: Vec3,
}

impl BodyLoad {
    /// No load.
    pub const ZERO: BodyLoad = BodyLoad {
        force: Vec3::new(0.0, 0.0, 0.0),
        moment: Vec3::new(0.0, 0.0, 0.0),
        axial: Vec3::new(0.0, 0.0, 0.0),
        cross_flow: Vec3::new(0.0, 0.0, 0.0),
    };

    /// The moment about another point: `M_P = M + (c - p) x F` for the body's centre at
    /// `centre` and the point `point`, both in the same frame as the load (e.g. the
    /// abdomen's centre and the thorax mass centre, in the thorax frame once the load is
    /// rotated there).
    pub fn moment_about(&self, centre: &Vec3, point: &Vec3) -> Vec3 {
        self.moment + (centre - point).cross(&self.force)
    }
}

impl SlenderBody {
    /// A body of `length` and `diameter` (m), with `eta(L / d)`.
    ///
    /// # Errors
    /// [`AeroError::InvalidBody`] for a length or diameter that is not positive and finite.
    pub fn new(length: f64, diameter: f64) -> Result<Self, AeroError> {
        for (field, v) in [("body.length", length), ("body.diameter", diameter)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(AeroError::InvalidBody {
                    field,
                    value: v,
                    reason: "must be positive and finite (m)",
                });
            }
        }
        Ok(Self {
            length,
            diameter,
            finite_length_factor: finite_length_factor(length / diameter),
        })
    }

    /// The head and thorax of `insect`: length `h_B`, diameter `w_B`, axis `b_x`, centre
    /// at the origin of `F_B` (the thorax mass centre).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn thorax(insect: &Insect) -> Result<Self, AeroError> {
        Self::new(insect.thorax_length(), insect.thorax_width())
    }

    /// The abdomen of `insect`: length `h_A`, diameter `w_A`, axis `a_x`, centre at
    /// `mu_A - (h_A / 2) a_x`, i.e. `(-h_A / 2, 0, 0)` from the joint in the abdomen frame
    /// (section V.A).
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn abdomen(insect: &Insect) -> Result<Self, AeroError> {
        Self::new(insect.abdomen_length(), insect.abdomen_width())
    }

    /// The load of the air moving at `air_velocity` (m/s; the wind minus the body's
    /// velocity, in the body's frame) over the body at rest, in air of density `rho`
    /// (kg/m^3) and kinematic viscosity `nu` (m^2/s): the module's axial and cross-flow
    /// drag; the moment about the centre is zero (a uniform cross-flow acts there).
    /// Never allocates.
    pub fn load(&self, air_velocity: &Vec3, rho: f64, nu: f64) -> BodyLoad {
        self.load_rotating(air_velocity, &Vec3::zeros(), rho, nu)
    }

    /// [`Self::load`] for a body also rotating at `angular_velocity` (rad/s, body frame):
    /// the air's velocity relative to the axis point `s e1` is
    /// `air_velocity - angular_velocity x (s e1)`, the cross-flow drag is integrated over
    /// the length (8-point Gauss rules either side of the station of least cross-flow),
    /// and the moment about the centre is that of the
    /// slices. Never allocates.
    pub fn load_rotating(
        &self,
        air_velocity: &Vec3,
        angular_velocity: &Vec3,
        rho: f64,
        nu: f64,
    ) -> BodyLoad {
        if rho <= 0.0 {
            return BodyLoad::ZERO;
        }
        let (l, d) = (self.length, self.diameter);
        // Axial: the same at every slice (omega x e1 is normal to e1).
        let u = air_velocity.x;
        let mut axial = Vec3::zeros();
        if u != 0.0 {
            let re_l = u.abs() * l / nu;
            let c_f = 1.328 / re_l.sqrt();
            let ratio = d / l;
            let form = 1.0 + 1.5 * ratio * ratio.sqrt() + 7.0 * ratio.powi(3);
            axial.x = 0.5 * rho * c_f * form * std::f64::consts::PI * d * l * u.abs() * u;
        }
        let half = 0.5 * l;
        let q = 0.5 * rho * self.finite_length_factor * d;
        let mut cross = Vec3::zeros();
        let mut moment = Vec3::zeros();
        let slice = |s: f64| {
            let v = air_velocity - angular_velocity.cross(&Vec3::new(s, 0.0, 0.0));
            let vc = Vec3::new(0.0, v.y, v.z);
            let speed = vc.norm();
            if speed == 0.0 {
                return Vec3::zeros();
            }
            q * cylinder_cross_flow_drag(speed * d / nu) * speed * vc
        };
        if angular_velocity.y == 0.0 && angular_velocity.z == 0.0 {
            // Uniform cross-flow: the closed form, acting at the centre.
            cross = slice(0.0) * l;
        } else {
            // V_c(s) = V_c(0) + s b is affine in s; |V_c| has its minimum (a kink where it
            // reaches zero) at s*, so the length is cut there and each piece gets its own
            // rule (smooth inside, an integrable end-point kink at most).
            let b = Vec3::new(0.0, -angular_velocity.z, angular_velocity.y);
            let b2 = b.norm_squared();
            let star = (-(air_velocity.y * b.y + air_velocity.z * b.z) / b2).clamp(-half, half);
            for (lo, hi) in [(-half, star), (star, half)] {
                let (mid, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                if h <= 0.0 {
                    continue;
                }
                for &(x, w) in &GAUSS8 {
                    for s in [mid - h * x, mid + h * x] {
                        let f = slice(s) * (h * w);
                        cross += f;
                        moment += Vec3::new(s, 0.0, 0.0).cross(&f);
                    }
                }
            }
        }
        BodyLoad {
            force: axial + cross,
            moment,
            axial,
            cross_flow: cross,
        }
    }

    /// [`Self::load_rotating`] with its inputs checked.
    ///
    /// # Errors
    /// [`AeroError::InvalidBody`] for a non-finite velocity or angular velocity, a negative
    /// or non-finite density, or a viscosity that is not positive and finite.
    pub fn checked_load(
        &self,
        air_velocity: &Vec3,
        angular_velocity: &Vec3,
        rho: f64,
        nu: f64,
    ) -> Result<BodyLoad, AeroError> {
        let bad = |field, value, reason| {
            Err(AeroError::InvalidBody {
                field,
                value,
                reason,
            })
        };
        if !air_velocity.iter().all(|x| x.is_finite()) {
            return bad("air_velocity", air_velocity.norm(), "must be finite");
        }
        if !angular_velocity.iter().all(|x| x.is_finite()) {
            return bad(
                "angular_velocity",
                angular_velocity.norm(),
                "must be finite",
            );
        }
        if !(rho.is_finite() && rho >= 0.0) {
            return bad("rho", rho, "must be finite and non-negative (kg/m^3)");
        }
        if !(nu.is_finite() && nu > 0.0) {
            return bad("nu", nu, "must be positive and finite (m^2/s)");
        }
        Ok(self.load_rotating(air_velocity, angular_velocity, rho, nu))
    }
}

/// The load of `body` in the air moving at `air_velocity_in_body_frame` relative to it,
/// [`SlenderBody::load`]: moments about the body's own centre
/// ([`BodyLoad::moment_about`] moves them).
pub fn body_load(
    body: &SlenderBody,
    air_velocity_in_body_frame: &Vec3,
    rho: f64,
    nu: f64,
) -> BodyLoad {
    body.load(air_velocity_in_body_frame, rho, nu)
}
