//! The right-hand sides (62) and (63) of a [`LinkedBody`], on the same states as
//! [`crate::PrescribedWingsModel`] and [`crate::PrescribedThoraxModel`].

use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use nalgebra::SVector;

use super::body::{LinkedBody, LinkedEvaluation, ThoraxMotion};
use crate::error::DynamicsError;
use crate::integrate::{LieOde, RhsError, Tangent};
use crate::models::{PrescribedThoraxState, PrescribedWingsState, ThoraxAttitude};

#[inline]
fn v3<const M: usize>(v: &SVector<f64, M>, k: usize) -> Vec3 {
    Vec3::new(v[k], v[k + 1], v[k + 2])
}

/// Model (62) for any number of prescribed links: the thorax position and attitude are
/// free. State `(R; x, x_dot, Omega)`, built by [`crate::PrescribedWingsModel::state`].
///
/// ```
/// use danaus_dynamics::integrate::{IntegratorOptions, integrate};
/// use danaus_dynamics::{DynamicsOptions, LinkedBody, LinkedWingsModel, PrescribedWingsModel};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
///
/// let k = FlightKinematics::monarch_paper();
/// let body = LinkedBody::from_insect(&Insect::monarch(), vec![k.clone()], DynamicsOptions::default())?;
/// let th = k.thorax(0.0);
/// let y0 = PrescribedWingsModel::<FlightKinematics>::state(
///     &Vec3::zeros(), &th.attitude, &Vec3::new(1.0, 0.0, -0.3), &th.angular_velocity);
/// let sol = integrate(&LinkedWingsModel::new(body), 0.0, &y0, &[k.period()],
///                     &IntegratorOptions::adaptive(1e-8, 1e-11))?;
/// assert!(sol.states[0].vector[0] > 0.0); // it flew forward
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct LinkedWingsModel {
    body: LinkedBody,
}

impl LinkedWingsModel {
    /// The model of `body`.
    pub fn new(body: LinkedBody) -> Self {
        Self { body }
    }

    /// The body.
    pub fn body(&self) -> &LinkedBody {
        &self.body
    }

    /// The thorax state of a model state.
    pub fn thorax(y: &PrescribedWingsState) -> ThoraxMotion {
        ThoraxMotion {
            x: v3(&y.vector, 0),
            r: y.rotations[0],
            x_dot: v3(&y.vector, 3),
            omega: v3(&y.vector, 6),
        }
    }

    /// The thorax state and accelerations at `(t, y)`.
    ///
    /// # Errors
    /// As [`LinkedBody::thorax_acceleration`].
    pub fn evaluate(
        &self,
        t: f64,
        y: &PrescribedWingsState,
    ) -> Result<LinkedEvaluation, DynamicsError> {
        self.body.thorax_acceleration(t, &Self::thorax(y))
    }
}

impl LieOde<1, 9> for LinkedWingsModel {
    fn eval(&self, t: f64, y: &PrescribedWingsState) -> Result<Tangent<1, 9>, RhsError> {
        let e = self.evaluate(t, y)?;
        let mut d = SVector::<f64, 9>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&e.thorax.x_dot);
        d.fixed_rows_mut::<3>(3).copy_from(&e.x_ddot);
        d.fixed_rows_mut::<3>(6).copy_from(&e.omega_dot);
        Ok(Tangent::new([e.thorax.omega], d))
    }
}

/// Model (63) for any number of prescribed links: the thorax attitude follows `attitude`,
/// only the position is free. State `(x, x_dot)`, built by
/// [`crate::PrescribedThoraxModel::state`].
#[derive(Debug, Clone)]
pub struct LinkedThoraxModel<A: ThoraxAttitude = FlightKinematics> {
    body: LinkedBody,
    attitude: A,
}

impl<A: ThoraxAttitude> LinkedThoraxModel<A> {
    /// The model of `body` with the thorax turning as `attitude` prescribes.
    pub fn new(body: LinkedBody, attitude: A) -> Self {
        Self { body, attitude }
    }

    /// The body.
    pub fn body(&self) -> &LinkedBody {
        &self.body
    }

    /// The thorax state and accelerations at `(t, y)`.
    ///
    /// # Errors
    /// A failing attitude source and the errors of [`LinkedBody::position_acceleration`].
    pub fn evaluate(
        &self,
        t: f64,
        y: &PrescribedThoraxState,
    ) -> Result<LinkedEvaluation, DynamicsError> {
        let th = self.attitude.thorax_attitude(t)?;
        let s = ThoraxMotion {
            x: v3(&y.vector, 0),
            r: th.attitude,
            x_dot: v3(&y.vector, 3),
            omega: th.angular_velocity,
        };
        self.body
            .position_acceleration(t, &s, &th.angular_acceleration)
    }
}

impl<A: ThoraxAttitude> LieOde<0, 6> for LinkedThoraxModel<A> {
    fn eval(&self, t: f64, y: &PrescribedThoraxState) -> Result<Tangent<0, 6>, RhsError> {
        let e = self.evaluate(t, y)?;
        let mut d = SVector::<f64, 6>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&e.thorax.x_dot);
        d.fixed_rows_mut::<3>(3).copy_from(&e.x_ddot);
        Ok(Tangent::new([], d))
    }
}
