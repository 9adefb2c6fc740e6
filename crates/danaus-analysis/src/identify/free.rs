//! The free-thorax flight of an identification: model (62) (the thorax position and
//! attitude free, the wings and abdomen prescribed) with the same coefficient scales,
//! kinematic offsets and body variants as model (63) ([`super::ScaledThorax`]), and its
//! segments with the sensitivities from the variational equations
//! ([`danaus_dynamics::variational`], one free rigid body, `K = 1`).

use danaus_dynamics::integrate::{
    IntegrationError, IntegratorOptions, LieOde, RhsError, State, Stats, Tangent, integrate,
};
use danaus_dynamics::variational::{Augmented, ParametricOde, Spec, augmented_options};
use danaus_dynamics::{Configuration, Multibody, PrescribedWingsState, Velocity};
use danaus_lie::{Mat3, Vec3};
use nalgebra::{SMatrix, SVector};

use super::bodies::ModelVariants;
use super::flight::{ODE_PARAMETERS, WingKinematics, offset_joint_motion, scaled_solve};

/// The vector part `(x, x_dot, Omega)` of the state of (62).
const M: usize = 9;
/// The differentiated coordinates of (62): the vector part, then the attitude
/// (`R = R* exp(eta)`), in the flat order of [`Tangent::to_flat`].
pub const FREE_COORDINATES: usize = 12;
const N: usize = FREE_COORDINATES;
/// The augmented length `M + N^2 + N P` of the variational system of (62).
const MA: usize = M + N * N + N * ODE_PARAMETERS;

/// Model (62) of `body` with its joints following `joints`, as a [`ParametricOde`] on
/// `SO(3) x R^9` (the thorax attitude `R`; `x`, `x_dot`, `Omega`) in the parameters of
/// [`super::ScaledThorax`] (`lift, drag, rotational, stroke, pitch, stroke_plane,
/// wing_mass_centre, added_mass, body_drag`): eq. (62), the first six rows of (57) solved
/// for `(x_ddot, Omega_dot)` with the joint accelerations given
/// ([`Multibody::thorax_acceleration_scaled`]), `R_dot = R hat(Omega)`.
///
/// ```
/// use danaus_analysis::identify::{ODE_NEUTRAL, ScaledFree};
/// use danaus_dynamics::integrate::LieOde;
/// use danaus_dynamics::variational::ParametricOde;
/// use danaus_dynamics::{DynamicsOptions, Multibody, PrescribedWingsModel};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
/// use nalgebra::SVector;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let th = k.thorax(0.01);
/// let y = PrescribedWingsModel::<FlightKinematics>::state(
///     &Vec3::zeros(), &th.attitude, &Vec3::new(1.0, 0.0, -0.3), &th.angular_velocity);
/// let flight = ScaledFree { body: &body, joints: &k, variants: None };
/// // At the neutral parameters this is danaus-dynamics' own (62), bit for bit.
/// let f = flight.eval(0.01, &y, &SVector::from(ODE_NEUTRAL))?;
/// let reference = PrescribedWingsModel::new(body.clone(), k.clone()).eval(0.01, &y)?;
/// assert_eq!(f.vector, reference.vector);
/// let mut half = SVector::from(ODE_NEUTRAL);
/// half[0] = 0.5; // the lift coefficient halved
/// assert!(flight.eval(0.01, &y, &half)?.vector != reference.vector);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct ScaledFree<'a, P: WingKinematics> {
    /// The multibody model (its aerodynamics are the ones scaled).
    pub body: &'a Multibody,
    /// The prescribed joint motion (wings, abdomen).
    pub joints: P,
    /// The bodies at other parameter values (`None`: only the scales and the kinematic
    /// offsets are modelled), as for [`super::ScaledThorax`].
    pub variants: Option<&'a ModelVariants>,
}

impl<P: WingKinematics> ScaledFree<'_, P> {
    /// `(R Omega; x_dot, x_ddot, Omega_dot)` at `(t, y)` with the parameters `p`.
    pub(super) fn derivative(
        &self,
        t: f64,
        y: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Tangent<1, M>, RhsError> {
        let m = offset_joint_motion(&self.joints, t, [p[3], p[4], p[5]]);
        let v = &y.vector;
        let x_dot = Vec3::new(v[3], v[4], v[5]);
        let omega = Vec3::new(v[6], v[7], v[8]);
        let g = Configuration {
            x: Vec3::new(v[0], v[1], v[2]),
            r: y.rotations[0],
            q: m.map(|a| a.attitude),
        };
        let xi = Velocity {
            x_dot,
            omega,
            omega_links: m.map(|a| a.angular_velocity),
        };
        let joint_acceleration = m.map(|a| a.angular_acceleration);
        let acceleration = scaled_solve(self.body, self.variants, p, |b, scales| {
            b.thorax_acceleration_scaled(t, &g, &xi, &joint_acceleration, scales)
                .map(|e| e.acceleration.fixed_rows::<6>(0).into_owned())
        })?;
        let mut d = SVector::<f64, M>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&x_dot);
        d.fixed_rows_mut::<6>(3).copy_from(&acceleration);
        Ok(Tangent::new([omega], d))
    }
}

impl<P: WingKinematics> ParametricOde<1, M, ODE_PARAMETERS> for ScaledFree<'_, P> {
    fn eval(
        &self,
        t: f64,
        y: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Tangent<1, M>, RhsError> {
        self.derivative(t, y, p)
    }
}

/// [`ScaledFree`] at fixed parameters, as a plain [`LieOde`].
struct AtParameters<'s, 'a, P: WingKinematics> {
    flight: &'s ScaledFree<'a, P>,
    p: SVector<f64, ODE_PARAMETERS>,
}

impl<P: WingKinematics> LieOde<1, M> for AtParameters<'_, '_, P> {
    fn eval(&self, t: f64, y: &PrescribedWingsState) -> Result<Tangent<1, M>, RhsError> {
        self.flight.derivative(t, y, &self.p)
    }
}

/// One sample of a segment of (62) with its sensitivities, in the coordinates
/// `(x, x_dot, Omega, eta)` ([`FREE_COORDINATES`]; `eta` the attitude perturbation
/// `R = R* exp(eta)`, left-trivialised).
#[derive(Debug, Clone, Copy)]
pub struct FreeSample {
    /// `y(t) = (R; x, x_dot, Omega)`.
    pub state: PrescribedWingsState,
    /// `dy(t)/dy(t0)` (`Phi`).
    pub phi: SMatrix<f64, N, N>,
    /// `dy(t)/dp` (`Psi`), `p` the [`ODE_PARAMETERS`] parameters.
    pub psi: SMatrix<f64, N, ODE_PARAMETERS>,
}

impl FreeSample {
    /// The attitude `R` of the sample.
    pub fn attitude(&self) -> Mat3 {
        self.state.rotations[0]
    }
}

impl<P: WingKinematics> ScaledFree<'_, P> {
    /// The states at `times` (non-decreasing, from `t0`) of the segment of (62) from `y0` at
    /// `t0` with the parameters `p`.
    ///
    /// # Errors
    /// The integrator's error.
    pub fn states(
        &self,
        t0: f64,
        y0: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<Vec<PrescribedWingsState>, IntegrationError> {
        Ok(self.states_with_stats(t0, y0, p, times, integrator)?.0)
    }

    /// [`Self::states`] with the integrator's work statistics.
    ///
    /// # Errors
    /// The integrator's error.
    pub fn states_with_stats(
        &self,
        t0: f64,
        y0: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<(Vec<PrescribedWingsState>, Stats), IntegrationError> {
        let ode = AtParameters {
            flight: self,
            p: *p,
        };
        let sol = integrate(&ode, t0, y0, times, integrator)?;
        Ok((sol.states, sol.stats))
    }

    /// The states at `times` with their sensitivities to the start state (`Phi`, in the
    /// coordinates `(x, x_dot, Omega, eta)`) and to the parameters flagged in `free`
    /// (`Psi`; the other columns zero), from the variational equations of
    /// [`danaus_dynamics::variational`] with difference step `step` (the position columns
    /// of `A = df/dy` are frozen: (62) does not depend on `x`).
    ///
    /// # Errors
    /// The integrator's error.
    #[allow(clippy::too_many_arguments)]
    pub fn sensitivities(
        &self,
        t0: f64,
        y0: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
        free: [bool; ODE_PARAMETERS],
        step: f64,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<Vec<FreeSample>, IntegrationError> {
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
        y0: &PrescribedWingsState,
        p: &SVector<f64, ODE_PARAMETERS>,
        free: [bool; ODE_PARAMETERS],
        step: f64,
        times: &[f64],
        integrator: &IntegratorOptions,
    ) -> Result<(Vec<FreeSample>, Stats), IntegrationError> {
        let mut spec = Spec::<N, ODE_PARAMETERS>::all_coordinates(step);
        spec.frozen = 3;
        spec.parameters = free;
        let aug = Augmented::new(self, *p, spec);
        let mut v0 = SVector::<f64, MA>::zeros();
        v0.fixed_rows_mut::<M>(0).copy_from(&y0.vector);
        for j in 0..N {
            v0[M + j * N + j] = 1.0;
        }
        let sol = integrate(
            &aug,
            t0,
            &State::<1, MA>::new(y0.rotations, v0),
            times,
            &augmented_options(integrator),
        )?;
        let samples = sol
            .states
            .iter()
            .map(|s| {
                let v = s.vector.as_slice();
                FreeSample {
                    state: State::new(s.rotations, SVector::<f64, M>::from_column_slice(&v[..M])),
                    phi: SMatrix::<f64, N, N>::from_column_slice(&v[M..M + N * N]),
                    psi: SMatrix::<f64, N, ODE_PARAMETERS>::from_column_slice(&v[M + N * N..]),
                }
            })
            .collect();
        Ok((samples, sol.stats))
    }
}
