//! [`CoefficientScales`]: multipliers of the translational lift and drag coefficients and
//! of the rotational coefficient, applied inside the hot path so that a calibration can
//! evaluate the model at any scales without rebuilding it or allocating.

/// Multipliers of `C_L` (eq. 23), `C_D` (eq. 25) and `C_rot` (eqs. 33-37) applied by
/// [`super::QuasiSteadyModel::wing_load_scaled`] and
/// [`super::QuasiSteadyModel::wing_load_affine_scaled`]. [`Self::UNIT`] (every scale 1)
/// is the model itself, bit for bit: a product with `1.0` is exact in IEEE arithmetic.
///
/// Each force is linear in its coefficient, so a scale `s` multiplies that force (and its
/// moments and its acceleration sensitivity) by `s` exactly; the added mass and the
/// rotational drag are not scaled.
///
/// ```
/// use danaus_aero::model::CoefficientScales;
/// let s = CoefficientScales { lift: 0.8, ..CoefficientScales::UNIT };
/// assert_eq!((s.lift, s.drag, s.rotational), (0.8, 1.0, 1.0));
/// assert!(CoefficientScales::UNIT.is_unit());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoefficientScales {
    /// Multiplier of the translational lift coefficient `C_L(alpha)`.
    pub lift: f64,
    /// Multiplier of the translational drag coefficient `C_D(alpha)`.
    pub drag: f64,
    /// Multiplier of the rotational coefficient `C_rot`.
    pub rotational: f64,
}

impl CoefficientScales {
    /// Every scale 1: the model as built.
    pub const UNIT: Self = Self {
        lift: 1.0,
        drag: 1.0,
        rotational: 1.0,
    };

    /// `true` when every scale is exactly 1.
    pub fn is_unit(&self) -> bool {
        *self == Self::UNIT
    }

    /// These scales applied after `other`: the products, scale by scale (`UNIT.then(s)`
    /// is `s` bit for bit). The options' scales ([`crate::AeroOptions::scales`]) then a
    /// caller's.
    pub fn then(&self, other: &Self) -> Self {
        Self {
            lift: self.lift * other.lift,
            drag: self.drag * other.drag,
            rotational: self.rotational * other.rotational,
        }
    }

    /// `true` when every scale is finite.
    pub fn is_finite(&self) -> bool {
        self.lift.is_finite() && self.drag.is_finite() && self.rotational.is_finite()
    }
}

impl Default for CoefficientScales {
    fn default() -> Self {
        Self::UNIT
    }
}

#[cfg(test)]
mod tests {
    use super::CoefficientScales;
    use crate::{AeroOptions, QuasiSteadyModel, ThoraxState, WingState};
    use danaus_lie::{Vec3, WingSide, so3};
    use danaus_morphology::Insect;

    /// A mid-stroke state with a pitching, accelerating wing in forward flight, so that
    /// every term (lift, drag, rotational, added mass) is non-zero.
    fn state() -> (ThoraxState, WingState) {
        let mut thorax = ThoraxState::at_rest();
        thorax.velocity = Vec3::new(1.1, 0.05, -0.3);
        thorax.acceleration = Vec3::new(0.4, -0.2, 2.0);
        let wing = WingState {
            side: WingSide::Right,
            root: Vec3::new(0.0, 0.004, 0.0),
            attitude: so3::exp(&Vec3::new(0.3, 0.4, -0.2)),
            angular_velocity: Vec3::new(25.0, 30.0, -4.0),
            angular_acceleration: Vec3::new(-300.0, 800.0, 120.0),
        };
        (thorax, wing)
    }

    fn model() -> QuasiSteadyModel {
        let options = AeroOptions {
            rotational_force: true,
            added_mass: true,
            ..AeroOptions::default()
        };
        QuasiSteadyModel::new(Insect::monarch().wing(), 1.225, options).unwrap()
    }

    /// Each force is linear in its coefficient: the scaled load is the unscaled parts
    /// recombined with the scales, to round-off; the unit scales are the model bit for bit.
    #[test]
    fn scaled_load_is_the_parts_recombined() {
        let m = model();
        let (th, w) = state();
        let wind = Vec3::zeros();
        let base = m.wing_load(&th, &w, &wind);
        assert!(base.rotational.norm() > 0.0 && base.added_mass.norm() > 0.0);
        let unit = m.wing_load_scaled(&th, &w, &wind, &CoefficientScales::UNIT);
        assert_eq!(unit.force, base.force);
        assert_eq!(unit.moment, base.moment);
        let s = CoefficientScales {
            lift: 0.7,
            drag: 1.3,
            rotational: 0.4,
        };
        let l = m.wing_load_scaled(&th, &w, &wind, &s);
        let expect = base.lift * s.lift
            + base.drag * s.drag
            + base.rotational * s.rotational
            + base.added_mass
            + base.rotational_drag;
        let expect_m = base.lift_moment * s.lift
            + base.drag_moment * s.drag
            + base.rotational_moment * s.rotational
            + base.added_mass_moment
            + base.rotational_drag_moment;
        // A few roundings of sums of O(|load|) terms.
        let tol = 1e-14 * (base.lift.norm() + base.drag.norm() + base.rotational.norm());
        assert!(
            (l.force - expect).norm() < tol,
            "{}",
            (l.force - expect).norm()
        );
        let tol_m = 1e-14
            * (base.lift_moment.norm() + base.drag_moment.norm() + base.rotational_moment.norm());
        assert!((l.moment - expect_m).norm() < tol_m);
    }

    /// The acceleration sensitivity holds the rotational force and the added mass: it is
    /// affine in the rotational scale and independent of the lift and drag scales.
    #[test]
    fn affine_sensitivity_scales_with_the_rotational_coefficient() {
        let m = model();
        let (th, w) = state();
        let wind = Vec3::zeros();
        let at = |lift: f64, drag: f64, rotational: f64| {
            m.wing_load_affine_scaled(
                &th,
                &w,
                &wind,
                &CoefficientScales {
                    lift,
                    drag,
                    rotational,
                },
            )
            .d_force_d_accel
        };
        let s0 = at(1.0, 1.0, 0.0);
        let s1 = at(1.0, 1.0, 1.0);
        assert_eq!(s1, m.wing_load_affine(&th, &w, &wind).d_force_d_accel);
        let s = at(0.5, 2.0, 0.35);
        let expect = s0 + (s1 - s0) * 0.35;
        assert!(
            (s - expect).norm() < 1e-14 * s1.norm(),
            "{}",
            (s - expect).norm()
        );
        assert!((s1 - s0).norm() > 1e-6 * s1.norm());
    }

    /// The options' scales (`[aero.scales]`) are the caller's scales applied inside the
    /// model: the same load bit for bit on the hot path, and the per-element hinge load
    /// (another sum of the same terms) scaled alike; the keys read from TOML and bad
    /// values are named.
    #[test]
    fn the_options_scales_are_the_callers_applied_in_the_model() {
        let s = CoefficientScales {
            lift: 0.7,
            drag: 1.3,
            rotational: 0.4,
        };
        let options: AeroOptions = toml::from_str(
            "added_mass = true\n[scales]\nlift = 0.7\ndrag = 1.3\nrotational = 0.4\n",
        )
        .unwrap();
        assert_eq!(options.scales, s);
        let scaled = QuasiSteadyModel::new(Insect::monarch().wing(), 1.225, options).unwrap();
        let m = model();
        let (th, w) = state();
        let wind = Vec3::new(0.1, 0.0, 0.2);
        let a = scaled.wing_load(&th, &w, &wind);
        let b = m.wing_load_scaled(&th, &w, &wind, &s);
        assert_eq!((a.force, a.moment), (b.force, b.moment));
        let h = scaled.hinge_load(&th, &w, &wind);
        assert!((h.force - a.force).norm() < 1e-13 * a.force.norm());
        let back: AeroOptions =
            toml::from_str(&toml::to_string(&scaled.options().clone()).unwrap()).unwrap();
        assert_eq!(back.scales, s);
        for bad in ["lift = -0.1", "drag = 11.0", "rotational = nan"] {
            let text = format!("[scales]\n{bad}\n");
            let e = toml::from_str::<AeroOptions>(&text)
                .map_err(|e| e.to_string())
                .and_then(|o| o.validate().map_err(|e| e.to_string()))
                .unwrap_err();
            assert!(e.contains("scales."), "{e}");
        }
    }
}
