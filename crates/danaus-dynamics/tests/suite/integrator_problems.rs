//! Test problems with known solutions or invariants, shared by the integrator tests.
#![allow(dead_code)]

use danaus_dynamics::integrate::{LieOde, RhsError, State, Tangent};
use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::{Vector2, Vector3};

/// Free rigid body on SO(3) x R^3: `R_dot = R hat(Omega)`,
/// `J Omega_dot = J Omega x Omega` (Euler's equations, no torque).
pub struct FreeRigidBody {
    pub inertia: Mat3,
    pub inertia_inv: Mat3,
}

impl FreeRigidBody {
    pub fn new(inertia: Mat3) -> Self {
        let inertia_inv = inertia.try_inverse().expect("invertible inertia");
        Self {
            inertia,
            inertia_inv,
        }
    }

    /// An asymmetric, non-diagonal inertia (principal moments roughly 1, 2, 3).
    pub fn asymmetric() -> Self {
        let q = so3::exp(&Vec3::new(0.3, -0.5, 0.8));
        Self::new(q * Mat3::from_diagonal(&Vec3::new(1.0, 2.0, 3.2)) * q.transpose())
    }

    /// Kinetic energy `1/2 Omega . J Omega`.
    pub fn energy(&self, y: &State<1, 3>) -> f64 {
        0.5 * y.vector.dot(&(self.inertia * y.vector))
    }

    /// Spatial angular momentum `pi = R J Omega` (conserved).
    pub fn spatial_momentum(&self, y: &State<1, 3>) -> Vec3 {
        y.rotations[0] * (self.inertia * y.vector)
    }
}

impl LieOde<1, 3> for FreeRigidBody {
    fn eval(&self, _t: f64, y: &State<1, 3>) -> Result<Tangent<1, 3>, RhsError> {
        let omega: Vector3<f64> = y.vector;
        let omega_dot = self.inertia_inv * (self.inertia * omega).cross(&omega);
        Ok(Tangent::new([omega], omega_dot))
    }
}

/// Axisymmetric free rigid body, `J = diag(i1, i1, i3)`, which has the closed-form
/// solution `Omega(t) = exp(lambda t e3^) Omega_0`, `lambda = (i3 - i1) Omega_3 / i1`,
/// `R(t) = exp(t hat(pi) / i1) R_0 exp(-lambda t e3^)`, `pi = R_0 J Omega_0`.
pub struct SymmetricTop {
    pub body: FreeRigidBody,
    pub i1: f64,
    pub i3: f64,
}

impl SymmetricTop {
    pub fn new(i1: f64, i3: f64) -> Self {
        Self {
            body: FreeRigidBody::new(Mat3::from_diagonal(&Vec3::new(i1, i1, i3))),
            i1,
            i3,
        }
    }

    pub fn exact(&self, y0: &State<1, 3>, t: f64) -> State<1, 3> {
        let omega0 = y0.vector;
        let lambda = (self.i3 - self.i1) * omega0[2] / self.i1;
        let pi = y0.rotations[0] * (self.body.inertia * omega0);
        let r = so3::exp(&(pi * (t / self.i1)))
            * y0.rotations[0]
            * so3::exp(&(Vec3::z() * (-lambda * t)));
        let omega = so3::exp(&(Vec3::z() * (lambda * t))) * omega0;
        State::new([r], omega)
    }
}

impl LieOde<1, 3> for SymmetricTop {
    fn eval(&self, t: f64, y: &State<1, 3>) -> Result<Tangent<1, 3>, RhsError> {
        self.body.eval(t, y)
    }
}

/// Heavy top: a rigid body with a fixed point, mass centre at `chi` (body frame),
/// gravity `m g` along `-e3` of the spatial frame (body-frame force `-m g R^T e3`):
/// `J Omega_dot = J Omega x Omega - m g chi x (R^T e3)`.
pub struct HeavyTop {
    pub body: FreeRigidBody,
    pub mgl: f64,
    pub chi: Vec3,
}

impl HeavyTop {
    pub fn new() -> Self {
        Self {
            body: FreeRigidBody::new(Mat3::from_diagonal(&Vec3::new(1.0, 1.3, 0.6))),
            mgl: 2.0,
            chi: Vec3::new(0.1, 0.05, 1.0),
        }
    }

    /// Total energy: kinetic plus `m g e3 . R chi`.
    pub fn energy(&self, y: &State<1, 3>) -> f64 {
        self.body.energy(y) + self.mgl * Vec3::z().dot(&(y.rotations[0] * self.chi))
    }

    /// The conserved vertical angular momentum `e3 . R J Omega`.
    pub fn vertical_momentum(&self, y: &State<1, 3>) -> f64 {
        Vec3::z().dot(&self.body.spatial_momentum(y))
    }
}

impl LieOde<1, 3> for HeavyTop {
    fn eval(&self, _t: f64, y: &State<1, 3>) -> Result<Tangent<1, 3>, RhsError> {
        let omega = y.vector;
        let gamma = y.rotations[0].transpose() * Vec3::z();
        let torque = -self.chi.cross(&gamma) * self.mgl;
        let omega_dot =
            self.body.inertia_inv * ((self.body.inertia * omega).cross(&omega) + torque);
        Ok(Tangent::new([omega], omega_dot))
    }
}

/// Harmonic oscillator on R^2 (no attitudes): `x' = p`, `p' = -w^2 x`.
pub struct Oscillator {
    pub omega: f64,
}

impl Oscillator {
    pub fn exact(&self, y0: &State<0, 2>, t: f64) -> State<0, 2> {
        let (s, c) = (self.omega * t).sin_cos();
        let (x, p) = (y0.vector[0], y0.vector[1]);
        State::new(
            [],
            Vector2::new(x * c + p / self.omega * s, -x * self.omega * s + p * c),
        )
    }
}

impl LieOde<0, 2> for Oscillator {
    fn eval(&self, _t: f64, y: &State<0, 2>) -> Result<Tangent<0, 2>, RhsError> {
        Ok(Tangent::new(
            [],
            Vector2::new(y.vector[1], -self.omega * self.omega * y.vector[0]),
        ))
    }
}

/// A prescribed "flapping" rotation with a time-dependent, state-independent body rate,
/// plus a vector part that depends on the attitude:
/// `R(t) = exp(a(t) e3^) exp(b(t) e1^)`, `a = 2 pi f t`, `b = b0 sin(2 pi f t)`,
/// `Omega = a' exp(-b e1^) e3 + b' e1`; `v' = R e1` (so `v` integrates the rotating axis).
pub struct Flapper {
    pub frequency: f64,
    pub amplitude: f64,
}

impl Flapper {
    pub fn attitude(&self, t: f64) -> Mat3 {
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        so3::exp_axis(danaus_lie::Axis::Z, w * t)
            * so3::exp_axis(danaus_lie::Axis::X, self.amplitude * (w * t).sin())
    }
}

impl LieOde<1, 3> for Flapper {
    fn eval(&self, t: f64, y: &State<1, 3>) -> Result<Tangent<1, 3>, RhsError> {
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let b = self.amplitude * (w * t).sin();
        let b_dot = self.amplitude * w * (w * t).cos();
        let omega = so3::exp_axis(danaus_lie::Axis::X, -b) * Vec3::z() * w + Vec3::x() * b_dot;
        Ok(Tangent::new([omega], y.rotations[0] * Vec3::x()))
    }
}

/// A group distance between two states: `|log(R_a^T R_b)|` summed over the attitudes
/// plus the Euclidean norm of the vector difference.
pub fn distance<const K: usize, const M: usize>(a: &State<K, M>, b: &State<K, M>) -> f64 {
    let d = a.difference(b);
    d.rotations.iter().map(|w| w.norm()).sum::<f64>() + d.vector.norm()
}

/// Least-squares slope of `log(y)` against `log(x)`.
pub fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// A fixed, generic initial state of the rigid-body problems.
pub fn body_initial_state() -> State<1, 3> {
    State::new(
        [so3::exp(&Vec3::new(0.4, -0.2, 1.1))],
        Vector3::new(1.3, -0.7, 2.1),
    )
}
