//! Options of the equations of motion, embeddable in a scenario TOML (`[dynamics]`).

use danaus_aero::AeroOptions;
use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;

/// How the unknown accelerations enter the aerodynamic loads (see
/// `docs/equations/danaus-dynamics.md` for the measured effect of each choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AccelerationCoupling {
    /// Exact: the quasi-steady loads are affine in the accelerations (the rotational force
    /// of eqs. 33-37 and the added mass are linear in `U_dot`). Each wing's load and its
    /// exact sensitivity to the accelerations come from one
    /// `QuasiSteadyModel::wing_load_affine` pass, the Jacobian `A` of `f_a` with respect
    /// to the `N` unknown accelerations follows through eq. (52), and `(J_NN - A) a = b`
    /// is solved in one step: 2 wing-load evaluations per right-hand side for (63), (62)
    /// and (57). The default, because the loads' "added inertia" is of the order of
    /// the wings' own inertia, so iterating on it converges slowly or not at all.
    #[default]
    Implicit,
    /// Evaluate the loads with the unknown accelerations at zero, solve, then re-evaluate
    /// with the solved accelerations `fixed_point_iterations` times. Converges for (63)
    /// (contraction about 0.2), slowly or not at all for (62) and (57).
    FixedPoint,
    /// Evaluate the loads with the unknown accelerations set to zero (prescribed ones are
    /// always exact).
    Neglect,
}

/// Options shared by the three models (57), (62) and (63). Every field has a default;
/// unknown TOML keys are rejected.
///
/// ```
/// let o: danaus_dynamics::DynamicsOptions =
///     toml::from_str("gravity = false\nwind = [1.0, 0.0, 0.0]").unwrap();
/// assert!(!o.gravity && o.aerodynamics);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsOptions {
    /// Include the aerodynamic loads `f_a` of eq. (52) (default `true`).
    pub aerodynamics: bool,
    /// Include gravity `f_g` of eq. (49) (default `true`); `g` comes from the mass model.
    pub gravity: bool,
    /// Uniform wind velocity `v_wind` in F_I (m/s), eqs. (18), (21) (default zero).
    pub wind: [f64; 3],
    /// How the accelerations that are unknowns of the model (`x_ddot` in (63); also
    /// `Omega_dot` in (62); all of `xi_dot` in (57)) enter the aerodynamic loads, which
    /// depend on them through `U_dot` (rotational force, added mass). Default
    /// [`AccelerationCoupling::Implicit`].
    pub acceleration_coupling: AccelerationCoupling,
    /// Number of load re-evaluations of [`AccelerationCoupling::FixedPoint`] (default 3).
    pub fixed_point_iterations: usize,
    /// Options of the quasi-steady aerodynamic model (danaus-aero).
    pub aero: AeroOptions,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        Self {
            aerodynamics: true,
            gravity: true,
            wind: [0.0; 3],
            acceleration_coupling: AccelerationCoupling::Implicit,
            fixed_point_iterations: 3,
            aero: AeroOptions::default(),
        }
    }
}

impl DynamicsOptions {
    /// No aerodynamics and no gravity: the free articulated body.
    pub fn vacuum() -> Self {
        Self {
            aerodynamics: false,
            gravity: false,
            ..Self::default()
        }
    }

    /// Checks the fields, naming the first bad one.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidOption`] naming the field and why it is bad.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        if let Some(k) = self.wind.iter().position(|w| !w.is_finite()) {
            return Err(DynamicsError::InvalidOption {
                field: format!("wind[{k}]"),
                reason: format!("{} is not finite", self.wind[k]),
            });
        }
        if self.fixed_point_iterations > 100 {
            return Err(DynamicsError::InvalidOption {
                field: "fixed_point_iterations".into(),
                reason: format!("{} is above the limit 100", self.fixed_point_iterations),
            });
        }
        Ok(())
    }
}
