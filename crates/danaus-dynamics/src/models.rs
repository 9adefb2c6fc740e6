//! The three models, each a [`LieOde`] right-hand side on its own state:
//!
//! | model | equations | state `State<K, M>` | driven by |
//! |---|---|---|---|
//! | [`FullModel`] | (57) | `K = 4` (R, Q_R, Q_L, Q_A), `M = 18` (x, x_dot, Omega, Omega_R, Omega_L, Omega_A) | [`JointTorques`] |
//! | [`PrescribedWingsModel`] | (60)/(62), torques (61) | `K = 1` (R), `M = 9` (x, x_dot, Omega) | [`JointMotion`] |
//! | [`PrescribedThoraxModel`] | (63), torques (61) | `K = 0`, `M = 6` (x, x_dot) | [`JointMotion`] + [`ThoraxAttitude`] |
//!
//! (The brief's `M = 21` for the full model counts one block too many: the six 3-vectors
//! make 18.) Every model also reconstructs the whole vehicle state at `(t, y)`
//! ([`Model::evaluate`]), from which [`Multibody::outputs`] derives torques, powers,
//! energies and momenta.

use std::borrow::Borrow;

use danaus_kinematics::{AttitudeMotion, FlightKinematics};
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::SVector;

use crate::config::{Configuration, Link, Velocity, block3};
use crate::error::DynamicsError;
use crate::integrate::{LieOde, RhsError, State, Tangent};
use crate::joints::{JointTorques, ZeroTorques};
use crate::multibody::{Evaluation, Multibody};

/// The state of the full model (57).
pub type FullState = State<4, 18>;
/// The state of the prescribed-joint model (62).
pub type PrescribedWingsState = State<1, 9>;
/// The state of the prescribed-attitude model (63).
pub type PrescribedThoraxState = State<0, 6>;

pub use crate::joints::JointMotion;

/// The whole configuration and velocity at `t` of a vehicle whose joints follow `joints`,
/// with the thorax at `(x, R)` moving with `(x_dot, Omega)`: e.g. to start the
/// [`FullModel`] on the prescribed motion.
pub fn configuration_on_motion<P: JointMotion + ?Sized>(
    joints: &P,
    t: f64,
    x: &Vec3,
    r: &Mat3,
    x_dot: &Vec3,
    omega: &Vec3,
) -> (Configuration, Velocity) {
    let m = joints.joint_motion(t);
    (
        Configuration {
            x: *x,
            r: *r,
            q: m.map(|a| a.attitude),
        },
        Velocity {
            x_dot: *x_dot,
            omega: *omega,
            omega_links: m.map(|a| a.angular_velocity),
        },
    )
}

/// A prescribed thorax attitude `R(t)` with `Omega` and `Omega_dot` (F_B), for model (63).
pub trait ThoraxAttitude {
    /// The thorax attitude motion at `t`.
    ///
    /// # Errors
    /// When the source cannot answer at `t` (e.g. outside a recording).
    fn thorax_attitude(&self, t: f64) -> Result<AttitudeMotion, DynamicsError>;
}

impl ThoraxAttitude for FlightKinematics {
    fn thorax_attitude(&self, t: f64) -> Result<AttitudeMotion, DynamicsError> {
        Ok(self.thorax(t))
    }
}

impl<T: ThoraxAttitude + ?Sized> ThoraxAttitude for &T {
    fn thorax_attitude(&self, t: f64) -> Result<AttitudeMotion, DynamicsError> {
        (**self).thorax_attitude(t)
    }
}

/// A thorax attitude given by samples `(t_k, R_k, Omega_k, Omega_dot_k)` (a recorded or
/// computed trajectory), interpolated on SO(3): in each interval `Omega` is the cubic
/// Hermite interpolant of the sampled `Omega`, `Omega_dot`, and
/// `R = R_k exp(u(s))` with `u` the cubic Hermite curve from `0` to `log(R_k^T R_k+1)`
/// whose end slopes match `Omega_k` and `J_r(u_1)^{-1} Omega_k+1`. Exact at the samples,
/// fourth-order accurate between them.
#[derive(Debug, Clone)]
pub struct RecordedAttitude {
    times: Vec<f64>,
    motions: Vec<AttitudeMotion>,
}

impl RecordedAttitude {
    /// A recording from strictly increasing times and their motions.
    ///
    /// # Errors
    /// Fewer than two samples, mismatched lengths, non-increasing or non-finite times.
    pub fn new(times: Vec<f64>, motions: Vec<AttitudeMotion>) -> Result<Self, DynamicsError> {
        if times.len() != motions.len() || times.len() < 2 {
            return Err(DynamicsError::Recorded(format!(
                "need at least two samples with one motion per time, got {} times and {} motions",
                times.len(),
                motions.len()
            )));
        }
        for (k, w) in times.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
                return Err(DynamicsError::Recorded(format!(
                    "times must be finite and increasing: t[{k}] = {}, t[{}] = {}",
                    w[0],
                    k + 1,
                    w[1]
                )));
            }
        }
        Ok(Self { times, motions })
    }

    /// The time span `[t_first, t_last]` covered.
    pub fn span(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }
}

impl ThoraxAttitude for RecordedAttitude {
    fn thorax_attitude(&self, t: f64) -> Result<AttitudeMotion, DynamicsError> {
        let (t0, t1) = self.span();
        let tol = 1e-12 * (t1 - t0).abs().max(1.0);
        if !(t >= t0 - tol && t <= t1 + tol) {
            return Err(DynamicsError::Recorded(format!(
                "t = {t} is outside the recorded span [{t0}, {t1}]"
            )));
        }
        let k = match self.times.partition_point(|&s| s <= t) {
            0 => 0,
            n => (n - 1).min(self.times.len() - 2),
        };
        let (ta, tb) = (self.times[k], self.times[k + 1]);
        let (a, b) = (&self.motions[k], &self.motions[k + 1]);
        let h = tb - ta;
        let s = ((t - ta) / h).clamp(0.0, 1.0);
        // Cubic Hermite basis and derivatives (d/ds).
        let (h00, h10, h01, h11) = (
            2.0 * s * s * s - 3.0 * s * s + 1.0,
            s * s * s - 2.0 * s * s + s,
            -2.0 * s * s * s + 3.0 * s * s,
            s * s * s - s * s,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s * s - 6.0 * s,
            3.0 * s * s - 4.0 * s + 1.0,
            -6.0 * s * s + 6.0 * s,
            3.0 * s * s - 2.0 * s,
        );
        let omega = a.angular_velocity * h00
            + a.angular_acceleration * (h * h10)
            + b.angular_velocity * h01
            + b.angular_acceleration * (h * h11);
        let omega_dot = (a.angular_velocity * d00
            + a.angular_acceleration * (h * d10)
            + b.angular_velocity * d01
            + b.angular_acceleration * (h * d11))
            / h;
        let u1 = so3::log(&(a.attitude.transpose() * b.attitude));
        let v0 = a.angular_velocity;
        let v1 = so3::right_jacobian_inverse(&u1) * b.angular_velocity;
        let u = v0 * (h * h10) + u1 * h01 + v1 * (h * h11);
        Ok(AttitudeMotion {
            attitude: a.attitude * so3::exp(&u),
            angular_velocity: omega,
            angular_acceleration: omega_dot,
        })
    }
}

/// What every model offers besides its right-hand side: the whole vehicle state at
/// `(t, y)` and the multibody model it runs on.
pub trait Model<const K: usize, const M: usize>: LieOde<K, M> {
    /// The configuration, velocity, acceleration and loads at `(t, y)`.
    ///
    /// # Errors
    /// Non-finite or invalid state, singular mass matrix, failing prescribed input.
    fn evaluate(&self, t: f64, y: &State<K, M>) -> Result<Evaluation, DynamicsError>;
    /// The multibody model.
    fn multibody(&self) -> &Multibody;
}

#[inline]
fn v3<const M: usize>(v: &SVector<f64, M>, k: usize) -> Vec3 {
    Vec3::new(v[k], v[k + 1], v[k + 2])
}

/// The full model, eq. (57): thorax, wings and abdomen all free, driven by joint torques.
/// The body is owned (`B = Multibody`) or borrowed (`B = &Multibody`, no clone).
#[derive(Debug, Clone)]
pub struct FullModel<T: JointTorques = ZeroTorques, B: Borrow<Multibody> = Multibody> {
    body: B,
    torques: T,
}

impl<T: JointTorques, B: Borrow<Multibody>> FullModel<T, B> {
    /// The full model of `body` driven by `torques`.
    pub fn new(body: B, torques: T) -> Self {
        Self { body, torques }
    }

    /// The torque source.
    pub fn torques(&self) -> &T {
        &self.torques
    }

    /// The state `(R, Q_R, Q_L, Q_A; x, x_dot, Omega, Omega_R, Omega_L, Omega_A)`.
    pub fn state(g: &Configuration, xi: &Velocity) -> FullState {
        let mut v = SVector::<f64, 18>::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&g.x);
        v.fixed_rows_mut::<3>(3).copy_from(&xi.x_dot);
        v.fixed_rows_mut::<3>(6).copy_from(&xi.omega);
        for l in Link::ALL {
            v.fixed_rows_mut::<3>(9 + 3 * l.index())
                .copy_from(xi.omega_link(l));
        }
        State::new([g.r, g.q[0], g.q[1], g.q[2]], v)
    }

    /// The configuration and velocity of a state.
    pub fn unpack(y: &FullState) -> (Configuration, Velocity) {
        let v = &y.vector;
        (
            Configuration {
                x: v3(v, 0),
                r: y.rotations[0],
                q: [y.rotations[1], y.rotations[2], y.rotations[3]],
            },
            Velocity {
                x_dot: v3(v, 3),
                omega: v3(v, 6),
                omega_links: [v3(v, 9), v3(v, 12), v3(v, 15)],
            },
        )
    }
}

impl<T: JointTorques, B: Borrow<Multibody>> Model<4, 18> for FullModel<T, B> {
    fn evaluate(&self, t: f64, y: &FullState) -> Result<Evaluation, DynamicsError> {
        let (g, xi) = Self::unpack(y);
        let body = self.body.borrow();
        // A computed-torque law: (57) with the torques of (61) that realise the commanded
        // joint accelerations, in one pass.
        if let Some(acc) = self.torques.commanded_accelerations(t, &g, &xi) {
            return body.commanded_acceleration(t, &g, &xi, &acc);
        }
        let tau = self.torques.torques(t, &g, &xi);
        if tau.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(DynamicsError::NonFinite {
                t,
                what: "joint torques".into(),
            });
        }
        body.full_acceleration(t, &g, &xi, &tau)
    }

    fn multibody(&self) -> &Multibody {
        self.body.borrow()
    }
}

impl<T: JointTorques, B: Borrow<Multibody>> LieOde<4, 18> for FullModel<T, B> {
    fn eval(&self, t: f64, y: &FullState) -> Result<Tangent<4, 18>, RhsError> {
        let e = self.evaluate(t, y)?;
        let xi = &e.velocity;
        let mut d = SVector::<f64, 18>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&xi.x_dot);
        d.fixed_rows_mut::<15>(3).copy_from(&e.acceleration);
        Ok(Tangent::new(
            [
                xi.omega,
                xi.omega_links[0],
                xi.omega_links[1],
                xi.omega_links[2],
            ],
            d,
        ))
    }
}

/// Prescribed wings and abdomen, eq. (62): the thorax position and attitude are free.
///
/// ```
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::{DynamicsOptions, Multibody, PrescribedWingsModel, simulate};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_lie::Vec3;
/// use danaus_morphology::Insect;
///
/// let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
/// let k = FlightKinematics::monarch_paper();
/// let (th, period) = (k.thorax(0.0), k.period());
/// let y0 = PrescribedWingsModel::<FlightKinematics>::state(
///     &Vec3::zeros(), &th.attitude, &Vec3::new(1.0, 0.0, -0.3), &th.angular_velocity);
/// let model = PrescribedWingsModel::new(body, k);
/// let opts = IntegratorOptions::adaptive(1e-9, 1e-12);
/// let traj = simulate(&model, 0.0, &y0, &[0.5 * period, period], &opts)?;
/// // Mirror-symmetric wings: the thorax stays in its plane of symmetry, y = 0.
/// assert!(traj.samples.iter().all(|s| s.configuration.x.y.abs() < 1e-9));
/// # Ok::<(), danaus_dynamics::DynamicsError>(())
/// ```
///
/// The body is owned (`B = Multibody`) or borrowed (`B = &Multibody`): a borrowed body
/// lets a caller build the model per parameter vector without cloning the body.
#[derive(Debug, Clone)]
pub struct PrescribedWingsModel<P: JointMotion = FlightKinematics, B: Borrow<Multibody> = Multibody>
{
    body: B,
    joints: P,
}

impl<P: JointMotion, B: Borrow<Multibody>> PrescribedWingsModel<P, B> {
    /// The model of `body` with the joints moving as `joints` prescribes.
    pub fn new(body: B, joints: P) -> Self {
        Self { body, joints }
    }

    /// The joint-motion source.
    pub fn joints(&self) -> &P {
        &self.joints
    }

    /// The state `(R; x, x_dot, Omega)`.
    pub fn state(x: &Vec3, r: &Mat3, x_dot: &Vec3, omega: &Vec3) -> PrescribedWingsState {
        let mut v = SVector::<f64, 9>::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(x);
        v.fixed_rows_mut::<3>(3).copy_from(x_dot);
        v.fixed_rows_mut::<3>(6).copy_from(omega);
        State::new([*r], v)
    }
}

impl<P: JointMotion, B: Borrow<Multibody>> Model<1, 9> for PrescribedWingsModel<P, B> {
    fn evaluate(&self, t: f64, y: &PrescribedWingsState) -> Result<Evaluation, DynamicsError> {
        let m = self.joints.joint_motion(t);
        let g = Configuration {
            x: v3(&y.vector, 0),
            r: y.rotations[0],
            q: m.map(|a| a.attitude),
        };
        let xi = Velocity {
            x_dot: v3(&y.vector, 3),
            omega: v3(&y.vector, 6),
            omega_links: m.map(|a| a.angular_velocity),
        };
        self.body
            .borrow()
            .thorax_acceleration(t, &g, &xi, &m.map(|a| a.angular_acceleration))
    }

    fn multibody(&self) -> &Multibody {
        self.body.borrow()
    }
}

impl<P: JointMotion, B: Borrow<Multibody>> LieOde<1, 9> for PrescribedWingsModel<P, B> {
    fn eval(&self, t: f64, y: &PrescribedWingsState) -> Result<Tangent<1, 9>, RhsError> {
        let e = self.evaluate(t, y)?;
        let mut d = SVector::<f64, 9>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&e.velocity.x_dot);
        d.fixed_rows_mut::<6>(3)
            .copy_from(&e.acceleration.fixed_rows::<6>(0));
        Ok(Tangent::new([e.velocity.omega], d))
    }
}

/// Prescribed wings, abdomen and thorax attitude, eq. (63): only the position is free.
/// The body is owned (`B = Multibody`) or borrowed (`B = &Multibody`, no clone).
#[derive(Debug, Clone)]
pub struct PrescribedThoraxModel<
    P: JointMotion = FlightKinematics,
    A: ThoraxAttitude = FlightKinematics,
    B: Borrow<Multibody> = Multibody,
> {
    body: B,
    joints: P,
    attitude: A,
}

impl<P: JointMotion, A: ThoraxAttitude, B: Borrow<Multibody>> PrescribedThoraxModel<P, A, B> {
    /// The model of `body` with the joints moving as `joints` and the thorax turning as
    /// `attitude` prescribe.
    pub fn new(body: B, joints: P, attitude: A) -> Self {
        Self {
            body,
            joints,
            attitude,
        }
    }

    /// The state `(x, x_dot)`.
    pub fn state(x: &Vec3, x_dot: &Vec3) -> PrescribedThoraxState {
        let mut v = SVector::<f64, 6>::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(x);
        v.fixed_rows_mut::<3>(3).copy_from(x_dot);
        State::new([], v)
    }
}

impl<P: JointMotion, A: ThoraxAttitude, B: Borrow<Multibody>> Model<0, 6>
    for PrescribedThoraxModel<P, A, B>
{
    fn evaluate(&self, t: f64, y: &PrescribedThoraxState) -> Result<Evaluation, DynamicsError> {
        let m = self.joints.joint_motion(t);
        let th = self.attitude.thorax_attitude(t)?;
        let g = Configuration {
            x: v3(&y.vector, 0),
            r: th.attitude,
            q: m.map(|a| a.attitude),
        };
        let xi = Velocity {
            x_dot: v3(&y.vector, 3),
            omega: th.angular_velocity,
            omega_links: m.map(|a| a.angular_velocity),
        };
        self.body.borrow().position_acceleration(
            t,
            &g,
            &xi,
            &th.angular_acceleration,
            &m.map(|a| a.angular_acceleration),
        )
    }

    fn multibody(&self) -> &Multibody {
        self.body.borrow()
    }
}

impl<P: JointMotion, A: ThoraxAttitude, B: Borrow<Multibody>> LieOde<0, 6>
    for PrescribedThoraxModel<P, A, B>
{
    fn eval(&self, t: f64, y: &PrescribedThoraxState) -> Result<Tangent<0, 6>, RhsError> {
        let e = self.evaluate(t, y)?;
        let mut d = SVector::<f64, 6>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&e.velocity.x_dot);
        d.fixed_rows_mut::<3>(3)
            .copy_from(&block3(&e.acceleration, 0));
        Ok(Tangent::new([], d))
    }
}
