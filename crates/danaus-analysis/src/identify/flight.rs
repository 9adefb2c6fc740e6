//! The simulated flight of an identification: model (63) with the aerodynamic
//! coefficients scaled and the wing kinematics offset by the parameters, and its
//! trajectory with the sensitivities from the variational equations
//! ([`danaus_dynamics::variational`]).

use danaus_aero::model::CoefficientScales;
use danaus_dynamics::integrate::{
    IntegratorOptions, LieOde, RhsError, State, Stats, Tangent, integrate,
};
use danaus_dynamics::variational::{Augmented, ParametricOde, Spec, augmented_options};

use danaus_dynamics::{
    Configuration, DynamicsError, Multibody, PrescribedThoraxState, ThoraxAttitude, Velocity,
};

use super::bodies::ModelVariants;
use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Vec3, WingAngles, WingSide, wing};
use nalgebra::{SMatrix, SVector};

/// The number of ODE parameters `p`: the lift, drag and rotational scales, then the
/// offsets of the mean stroke angle, of the wing pitch angle and of the stroke-plane
/// angle (rad), then the offset of the wings' mass centre along their span (m), then the
/// added-mass scale and the body drag scale, in that order.
pub const ODE_PARAMETERS: usize = 9;
/// `p` with every scale 1 and every offset 0: the model as built.
pub const ODE_NEUTRAL: [f64; ODE_PARAMETERS] = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0];

/// The state `(x, x_dot)` of (63).
const M: usize = 6;
/// The augmented length `M + M^2 + M P` of the variational system.
const MA: usize = M + M * M + M * ODE_PARAMETERS;

/// Prescribed wing kinematics in the angles of eqs. (3)-(8), which an identification can
/// offset: the wing angles with their rates, the stroke-plane angle, the abdomen.
pub trait WingKinematics {
    /// `[angles, rates, accelerations]` of one wing at `t`
    /// ([`FlightKinematics::wing_angles`]).
    fn wing_angles(&self, side: WingSide, t: f64) -> [WingAngles; 3];
    /// The stroke-plane angle `beta` (rad) of eqs. (3) and (6).
    fn stroke_plane_angle(&self) -> f64;
    /// The abdomen relative to the thorax (eq. 9).
    fn abdomen(&self, t: f64) -> AttitudeMotion;
}

impl WingKinematics for FlightKinematics {
    fn wing_angles(&self, side: WingSide, t: f64) -> [WingAngles; 3] {
        FlightKinematics::wing_angles(self, side, t)
    }
    fn stroke_plane_angle(&self) -> f64 {
        FlightKinematics::stroke_plane_angle(self)
    }
    fn abdomen(&self, t: f64) -> AttitudeMotion {
        FlightKinematics::abdomen(self, t)
    }
}

impl<T: WingKinematics + ?Sized> WingKinematics for &T {
    fn wing_angles(&self, side: WingSide, t: f64) -> [WingAngles; 3] {
        (**self).wing_angles(side, t)
    }
    fn stroke_plane_angle(&self) -> f64 {
        (**self).stroke_plane_angle()
    }
    fn abdomen(&self, t: f64) -> AttitudeMotion {
        (**self).abdomen(t)
    }
}

/// The joint motions `[Q_R, Q_L, Q_A]` of `k` at `t` with the offsets
/// `(d_phi, d_theta, d_beta)` (rad) added to the flapping angle and the pitch angle of
/// both wings and to the stroke-plane angle: eqs. (3)-(8) at `phi + d_phi`,
/// `theta + d_theta`, `beta + d_beta`, the rates unchanged (a constant offset). With every
/// offset zero this is [`FlightKinematics`]'s own joint motion bit for bit (a sum with
/// `0.0` is exact).
pub fn offset_joint_motion<K: WingKinematics + ?Sized>(
    k: &K,
    t: f64,
    offsets: [f64; 3],
) -> [AttitudeMotion; 3] {
    let beta = k.stroke_plane_angle() + offsets[2];
    let wing_motion = |side| {
        let [mut a, r, acc] = k.wing_angles(side, t);
        a.phi += offsets[0];
        a.theta += offsets[1];
        AttitudeMotion {
            attitude: wing::attitude(side, beta, &a),
            angular_velocity: wing::angular_velocity(side, &a, &r),
            angular_acceleration: wing::angular_acceleration(side, &a, &r, &acc),
        }
    };
    [
        wing_motion(WingSide::Right),
        wing_motion(WingSide::Left),
        k.abdomen(t),
    ]
}

/// Model (63) of `body` with its joints following `joints` and its thorax turning as
/// `attitude` prescribe, as a [`ParametricOde`] in
/// `p = (lift, drag, rotational, stroke, pitch, stroke_plane, wing_mass_centre,
/// added_mass, body_drag)`: the coefficient scales ([`CoefficientScales`]), the kinematic
/// offsets of [`offset_joint_motion`], and the wings' mass-centre offset, the added-mass
/// scale and the body drag scale of [`ModelVariants`]. Without `variants` the body is
/// `body` whatever the mass-centre offset (its column is zero), and an added-mass or body
/// drag scale other than 1 is an error of the right-hand side.
#[derive(Debug, Clone)]
pub struct ScaledThorax<'a, P: WingKinematics, A: ThoraxAttitude> {
    /// The multibody model (its aerodynamics are the ones scaled).
    pub body: &'a Multibody,
    /// The prescribed joint motion (wings, abdomen).
    pub joints: P,
    /// The prescribed thorax attitude.
    pub attitude: A,
    /// The bodies at other parameter values (`None`: only the scales and the kinematic
    /// offsets are modelled).
    pub variants: Option<&'a ModelVariants>,
}

impl<P: WingKinematics, A: ThoraxAttitude> ScaledThorax<'_, P, A> {
    /// `(x_dot, x_ddot)` at `(t, y)` with the parameters `p`.
    pub(super) fn derivative(
        &self,
        t: f64,
        y: &PrescribedThoraxState,
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Tangent<0, M>, RhsError> {
        let m = offset_joint_motion(&self.joints, t, [p[3], p[4], p[5]]);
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
        let acceleration = scaled_solve(self.body, self.variants, p, |b, scales| {
            b.position_acceleration_scaled(
                t,
                &g,
                &xi,
                &th.angular_acceleration,
                &m.map(|a| a.angular_acceleration),
                scales,
            )
            .map(|e| e.acceleration.fixed_rows::<3>(0).into_owned())
        })?;
        let mut d = SVector::<f64, M>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&x_dot);
        d.fixed_rows_mut::<3>(3).copy_from(&acceleration);
        Ok(Tangent::new([], d))
    }
}

/// The accelerations `solve` returns for the body at the parameters `p` (the lift, drag
/// and rotational scales, the wing mass-centre offset, the added-mass and body drag
/// scales; [`ModelVariants`]), shared by (63) ([`ScaledThorax`]) and (62)
/// ([`super::ScaledFree`]): the coefficient scales over the added-mass scale (the wing
/// model at the density `added_mass rho`; exact at 1), the body of the mass-centre offset
/// and added-mass scale, and the bodies' loads scaled by `body_drag` (the acceleration is
/// affine in them: they join the known side of the solve of (62) and (63) alike). Without
/// `variants`, an added-mass or body drag scale other than 1 is an error.
pub(super) fn scaled_solve<const R: usize>(
    body: &Multibody,
    variants: Option<&ModelVariants>,
    p: &SVector<f64, ODE_PARAMETERS>,
    solve: impl Fn(&Multibody, &CoefficientScales) -> Result<SVector<f64, R>, DynamicsError>,
) -> Result<SVector<f64, R>, RhsError> {
    let (delta, added_mass, body_drag) = (p[6], p[7], p[8]);
    let scales = CoefficientScales {
        lift: p[0] / added_mass,
        drag: p[1] / added_mass,
        rotational: p[2] / added_mass,
    };
    let bodies = body.has_body_aerodynamics();
    Ok(match variants {
        Some(v) if delta != 0.0 || added_mass != 1.0 || (bodies && body_drag != 1.0) => {
            let with = solve(&*v.body(delta, added_mass, true)?, &scales)?;
            if bodies && body_drag != 1.0 {
                let without = solve(&*v.body(delta, added_mass, false)?, &scales)?;
                without + (with - without) * body_drag
            } else {
                with
            }
        }
        None if added_mass != 1.0 || (bodies && body_drag != 1.0) => {
            return Err(RhsError::msg(
                "the added-mass and body drag scales need the flight's variants \
                 (ModelVariants::with_source)",
            ));
        }
        _ => solve(body, &scales)?,
    })
}

impl<P: WingKinematics, A: ThoraxAttitude> ParametricOde<0, M, ODE_PARAMETERS>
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
struct AtScales<'s, 'a, P: WingKinematics, A: ThoraxAttitude> {
    flight: &'s ScaledThorax<'a, P, A>,
    p: SVector<f64, ODE_PARAMETERS>,
}

impl<P: WingKinematics, A: ThoraxAttitude> LieOde<0, M> for AtScales<'_, '_, P, A> {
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
    /// `dy(t)/dp` (`Psi`), `p` the [`ODE_PARAMETERS`] parameters.
    pub psi: SMatrix<f64, M, ODE_PARAMETERS>,
}

impl<P: WingKinematics, A: ThoraxAttitude> ScaledThorax<'_, P, A> {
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
    /// the parameters whose flag is set in `free` (`Psi`; the other columns zero), from the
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

/// The thorax acceleration at one sample with its sensitivities.
#[derive(Debug, Clone, Copy)]
pub struct AccelerationSample {
    /// `x_ddot(t)` (m/s^2, `F_I`).
    pub acceleration: Vec3,
    /// `d x_ddot(t) / d y(t0)`.
    pub d_start: SMatrix<f64, 3, M>,
    /// `d x_ddot(t) / dp`.
    pub d_parameters: SMatrix<f64, 3, ODE_PARAMETERS>,
}

impl<P: WingKinematics, A: ThoraxAttitude> ScaledThorax<'_, P, A> {
    /// The thorax acceleration `x_ddot = f_v(t, y, p)` of (63) at each sample `(t_k, y_k)`.
    ///
    /// # Errors
    /// The right-hand side's error, with its time.
    pub fn accelerations(
        &self,
        times: &[f64],
        states: &[SVector<f64, M>],
        p: &SVector<f64, ODE_PARAMETERS>,
    ) -> Result<Vec<Vec3>, danaus_dynamics::integrate::IntegrationError> {
        times
            .iter()
            .zip(states)
            .map(|(&t, y)| {
                let d = self
                    .derivative(t, &State::new([], *y), p)
                    .map_err(|source| rhs(t, source))?;
                Ok(d.vector.fixed_rows::<3>(3).into_owned())
            })
            .collect()
    }

    /// The accelerations at the samples of [`Self::sensitivities`] with their
    /// sensitivities, by the chain rule through the same linearisation the variational
    /// equations integrate: `x_ddot(t) = f_v(t, y(t), p)`, so
    /// `d x_ddot / d y0 = A_v Phi` and `d x_ddot / dp = A_v Psi + B_v`, `A_v`, `B_v` the
    /// acceleration rows of `A = df/dy` and `B = df/dp` (central quotients of step `step`,
    /// only the columns of the parameters flagged in `free`).
    ///
    /// # Errors
    /// The right-hand side's error, with its time.
    pub fn acceleration_sensitivities(
        &self,
        times: &[f64],
        samples: &[SensitiveSample],
        p: &SVector<f64, ODE_PARAMETERS>,
        free: [bool; ODE_PARAMETERS],
        step: f64,
    ) -> Result<Vec<AccelerationSample>, danaus_dynamics::integrate::IntegrationError> {
        let mut spec = Spec::<M, ODE_PARAMETERS>::all_coordinates(step);
        spec.frozen = 3;
        spec.parameters = free;
        let aug = Augmented::new(self, *p, spec);
        times
            .iter()
            .zip(samples)
            .map(|(&t, s)| {
                let lin = aug
                    .linearise(t, &State::new([], s.state))
                    .map_err(|source| rhs(t, source))?;
                let a_v = lin.a.fixed_rows::<3>(3).into_owned();
                let b_v = lin.b.fixed_rows::<3>(3).into_owned();
                Ok(AccelerationSample {
                    acceleration: lin.f.vector.fixed_rows::<3>(3).into_owned(),
                    d_start: a_v * s.phi,
                    d_parameters: a_v * s.psi + b_v,
                })
            })
            .collect()
    }
}

fn rhs(t: f64, source: RhsError) -> danaus_dynamics::integrate::IntegrationError {
    danaus_dynamics::integrate::IntegrationError::Rhs { t, source }
}
