//! The simulated flight of an identification: model (63) with the aerodynamic
//! coefficients scaled by the parameters, and its trajectory with the sensitivities from
//! the variational equations ([`danaus_dynamics::variational`]).

use danaus_aero::model::CoefficientScales;
use danaus_dynamics::integrate::{
    IntegratorOptions, LieOde, RhsError, State, Stats, Tangent, integrate,
};
use danaus_dynamics::variational::{Augmented, ParametricOde, Spec, augmented_options};
use danaus_dynamics::{
    Configuration, JointMotion, Multibody, PrescribedThoraxState, ThoraxAttitude, Velocity,
};
use danaus_lie::Vec3;
use nalgebra::{SMatrix, SVector};

/// The number of ODE parameters: the lift, drag and rotational scales.
pub const ODE_PARAMETERS: usize = 3;
/// The state `(x, x_dot)` of (63).
const M: usize = 6;
/// The augmented length `M + M^2 + M P` of the variational system.
const MA: usize = M + M * M + M * ODE_PARAMETERS;

/// Model (63) of `body` with its joints following `joints` and its thorax turning as
/// `attitude` prescribe, as a [`ParametricOde`] in the coefficient scales
/// `p = (lift, drag, rotational)` ([`CoefficientScales`]).
#[derive(Debug, Clone)]
pub struct ScaledThorax<'a, P: JointMotion, A: ThoraxAttitude> {
    /// The multibody model (its aerodynamics are the ones scaled).
    pub body: &'a Multibody,
    /// The prescribed joint motion (wings, abdomen).
    pub joints: P,
    /// The prescribed thorax attitude.
    pub attitude: A,
}

impl<P: JointMotion, A: ThoraxAttitude> ScaledThorax<'_, P, A> {
    /// `(x_dot, x_ddot)` at `(t, y)` with the scales `p`.
    fn derivative(
        &self,
        t: f64,
        y: &PrescribedThoraxState,
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Tangent<0, M>, RhsError> {
        let m = self.joints.joint_motion(t);
        let th = self.attitude.thorax_attitude(t)?;
        let v = &y.vector;
        let x_dot = Vec3::new(v[3], v[4], v[5]);
        let g = Configuration {
            x: Vec3::new(v[0], v[1], v[2]),
            r: th.attitude,
            q: m.map(|a| a.attitude),
        };
        let xi = Velocity {
            x_dot,
            omega: th.angular_velocity,
            omega_links: m.map(|a| a.angular_velocity),
        };
        let scales = CoefficientScales {
            lift: p[0],
            drag: p[1],
            rotational: p[2],
        };
        let e = self.body.position_acceleration_scaled(
            t,
            &g,
            &xi,
            &th.angular_acceleration,
            &m.map(|a| a.angular_acceleration),
            &scales,
        )?;
        let mut d = SVector::<f64, M>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&x_dot);
        d.fixed_rows_mut::<3>(3)
            .copy_from(&e.acceleration.fixed_rows::<3>(0));
        Ok(Tangent::new([], d))
    }
}

impl<P: JointMotion, A: ThoraxAttitude> ParametricOde<0, M, ODE_PARAMETERS>
    for ScaledThorax<'_, P, A>
{
    fn eval(
        &self,
        t: f64,
        y: &PrescribedThoraxState,
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Tangent<0, M>, RhsError> {
        self.derivative(t, y, p)
    }
}

/// [`ScaledThorax`] at fixed scales, as a plain [`LieOde`].
struct AtScales<'s, 'a, P: JointMotion, A: ThoraxAttitude> {
    flight: &'s ScaledThorax<'a, P, A>,
    p: SVector<f64, ODE_PARAMETERS>,
}

impl<P: JointMotion, A: ThoraxAttitude> LieOde<0, M> for AtScales<'_, '_, P, A> {
    fn eval(&self, t: f64, y: &PrescribedThoraxState) -> Result<Tangent<0, M>, RhsError> {
        self.flight.derivative(t, y, &self.p)
    }
}

/// One sample of a simulated trajectory with its sensitivities.
#[derive(Debug, Clone, Copy)]
pub struct SensitiveSample {
    /// `y(t) = (x, x_dot)`.
    pub state: SVector<f64, M>,
    /// `dy(t)/dy(t0)` (`Phi`).
    pub phi: SMatrix<f64, M, M>,
    /// `dy(t)/dp` (`Psi`), `p` the three scales.
    pub psi: SMatrix<f64, M, ODE_PARAMETERS>,
}

impl<P: JointMotion, A: ThoraxAttitude> ScaledThorax<'_, P, A> {
    /// The states `(x, x_dot)` at `times` (non-decreasing, from `t0`) of the flight from
    /// `y0` at `t0` with the scales `p`.
    ///
    /// # Errors
    /// The integrator's error.
    pub fn states(
        &self,
        t0: f64,
        y0: &SVector<f64, M>,
        p: &SVector<f64, ODE_PARAMETERS>,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<Vec<SVector<f64, M>>, danaus_dynamics::integrate::IntegrationError> {
        Ok(self.states_with_stats(t0, y0, p, times, integrator)?.0)
    }

    /// [`Self::states`] with the integrator's work statistics (the steps bound the
    /// global error: at most the sum of the local errors the step control allows).
    ///
    /// # Errors
    /// The integrator's error.
    pub fn states_with_stats(
        &self,
        t0: f64,
        y0: &SVector<f64, M>,
        p: &SVector<f64, ODE_PARAMETERS>,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<(Vec<SVector<f64, M>>, Stats), danaus_dynamics::integrate::IntegrationError> {
        let ode = AtScales {
            flight: self,
            p: *p,
        };
        let sol = integrate(&ode, t0, &State::new([], *y0), times, integrator)?;
        Ok((
            sol.states.into_iter().map(|s| s.vector).collect(),
            sol.stats,
        ))
    }

    /// The states at `times` with their sensitivities to the start state (`Phi`) and to
    /// the scales whose flag is set in `free` (`Psi`; the other columns zero), from the
    /// variational equations of [`danaus_dynamics::variational`] with difference step
    /// `step` (the position rows of `A = df/dy` are frozen: (63) does not depend on `x`).
    ///
    /// # Errors
    /// The integrator's error.
    #[allow(clippy::too_many_arguments)]
    pub fn sensitivities(
        &self,
        t0: f64,
        y0: &SVector<f64, M>,
        p: &SVector<f64, ODE_PARAMETERS>,
        free: [bool; ODE_PARAMETERS],
        step: f64,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<Vec<SensitiveSample>, danaus_dynamics::integrate::IntegrationError> {
        Ok(self
            .sensitivities_with_stats(t0, y0, p, free, step, times, integrator)?
            .0)
    }

    /// [`Self::sensitivities`] with the integrator's work statistics.
    ///
    /// # Errors
    /// The integrator's error.
    #[allow(clippy::too_many_arguments)]
    pub fn sensitivities_with_stats(
        &self,
        t0: f64,
        y0: &SVector<f64, M>,
        p: &SVector<f64, ODE_PARAMETERS>,
        free: [bool; ODE_PARAMETERS],
        step: f64,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<(Vec<SensitiveSample>, Stats), danaus_dynamics::integrate::IntegrationError> {
        let mut spec = Spec::<M, ODE_PARAMETERS>::all_coordinates(step);
        spec.frozen = 3;
        spec.parameters = free;
        let aug = Augmented::new(self, *p, spec);
        let mut v0 = SVector::<f64, MA>::zeros();
        v0.fixed_rows_mut::<M>(0).copy_from(y0);
        for j in 0..M {
            v0[M + j * M + j] = 1.0;
        }
        let sol = integrate(
            &aug,
            t0,
            &State::<0, MA>::new([], v0),
            times,
            &augmented_options(integrator),
        )?;
        let samples = sol
            .states
            .iter()
            .map(|s| {
                let v = s.vector.as_slice();
                SensitiveSample {
                    state: SVector::<f64, M>::from_column_slice(&v[..M]),
                    phi: SMatrix::<f64, M, M>::from_column_slice(&v[M..M + M * M]),
                    psi: SMatrix::<f64, M, ODE_PARAMETERS>::from_column_slice(&v[M + M * M..]),
                }
            })
            .collect();
        Ok((samples, sol.stats))
    }
}
