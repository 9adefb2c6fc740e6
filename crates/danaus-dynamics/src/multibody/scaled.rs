//! The solves of the prescribed models with the aerodynamic coefficients scaled
//! ([`CoefficientScales`]): what a calibration evaluates at every parameter vector,
//! without rebuilding the body or allocating.

use danaus_aero::model::CoefficientScales;
use danaus_lie::Vec3;

use super::{Evaluation, Multibody};
use crate::config::{Configuration, Link, Vec15, Velocity};
use crate::error::DynamicsError;

impl Multibody {
    /// Eq. (63) as [`Multibody::position_acceleration`], with the translational lift and
    /// drag coefficients and the rotational coefficient multiplied by `scales` in every
    /// wing load (and in the acceleration sensitivity of the implicit coupling).
    /// [`CoefficientScales::UNIT`] is [`Multibody::position_acceleration`] bit for bit.
    ///
    /// ```
    /// use danaus_aero::model::CoefficientScales;
    /// use danaus_dynamics::{DynamicsOptions, Model, Multibody, PrescribedThoraxModel};
    /// use danaus_kinematics::FlightKinematics;
    /// use danaus_lie::Vec3;
    /// use danaus_morphology::Insect;
    /// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
    /// let k = FlightKinematics::monarch_paper();
    /// let model = PrescribedThoraxModel::new(body.clone(), k.clone(), k);
    /// let y = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
    ///     &Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
    /// let e = model.evaluate(0.01, &y)?; // (g, xi, xi_dot) at t = 0.01 s
    /// let (g, xi) = (&e.configuration, &e.velocity);
    /// let omega_dot: Vec3 = e.acceleration.fixed_rows::<3>(3).into_owned();
    /// let joints = [6, 9, 12].map(|o| e.acceleration.fixed_rows::<3>(o).into_owned());
    /// let unit = CoefficientScales::UNIT;
    /// let s = body.position_acceleration_scaled(0.01, g, xi, &omega_dot, &joints, &unit)?;
    /// assert_eq!(s.acceleration, e.acceleration); // bit for bit
    /// let half = CoefficientScales { lift: 0.5, ..unit };
    /// let h = body.position_acceleration_scaled(0.01, g, xi, &omega_dot, &joints, &half)?;
    /// assert!(h.acceleration != e.acceleration);
    /// # Ok::<(), danaus_dynamics::DynamicsError>(())
    /// ```
    ///
    /// # Errors
    /// Non-finite state or an attitude off SO(3).
    pub fn position_acceleration_scaled(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        omega_dot: &Vec3,
        joint_acceleration: &[Vec3; 3],
        scales: &CoefficientScales,
    ) -> Result<Evaluation, DynamicsError> {
        let mut acc = Vec15::zeros();
        acc.fixed_rows_mut::<3>(3).copy_from(omega_dot);
        for link in Link::ALL {
            acc.fixed_rows_mut::<3>(link.offset())
                .copy_from(&joint_acceleration[link.index()]);
        }
        self.solve_prefix::<3>(t, g, xi, acc, None, scales)
    }

    /// Eqs. (60)/(62) as [`Multibody::thorax_acceleration`], with the coefficients scaled
    /// as in [`Self::position_acceleration_scaled`].
    ///
    /// # Errors
    /// Non-finite state, an attitude off SO(3) or a singular `J_11`.
    pub fn thorax_acceleration_scaled(
        &self,
        t: f64,
        g: &Configuration,
        xi: &Velocity,
        joint_acceleration: &[Vec3; 3],
        scales: &CoefficientScales,
    ) -> Result<Evaluation, DynamicsError> {
        let mut acc = Vec15::zeros();
        for link in Link::ALL {
            acc.fixed_rows_mut::<3>(link.offset())
                .copy_from(&joint_acceleration[link.index()]);
        }
        self.solve_prefix::<6>(t, g, xi, acc, None, scales)
    }
}
