//! The state space SO(3)^K x R^M and its left-trivialised tangent vectors.

use core::ops::{Add, Mul, Neg, Sub};

use danaus_lie::{Mat3, Vec3, so3};
use nalgebra::{DVector, SVector};

/// A point of SO(3)^K x R^M: `K` attitudes (rotation matrices) and an `M`-vector.
///
/// For model (63) `K = 0, M = 6` (x, x_dot); for model (62) `K = 1, M = 9`
/// (R; x, x_dot, Omega); for the full model (57) `K = 4, M = 18`
/// (R, Q_R, Q_L, Q_A; x, x_dot, Omega, Omega_R, Omega_L, Omega_A).
///
/// This is the one state manifold of the workspace: [`State::retract`] and
/// [`State::difference`] are its retraction and its inverse, [`Tangent::to_flat`] and
/// [`Tangent::from_flat`] its one flat ordering (vector part, then attitude axes); the
/// integrators, the variational equations, the Poincare maps, the trims and the
/// controllers all move and measure on it through them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const K: usize, const M: usize> {
    /// The attitudes `R_1 .. R_K`, each in SO(3).
    pub rotations: [Mat3; K],
    /// The vector part in R^M.
    pub vector: SVector<f64, M>,
}

/// A left-trivialised tangent vector at a [`State`]: a body angular velocity `w_k` per
/// attitude (`R_k_dot = R_k hat(w_k)`, eq. 1) and a plain vector derivative.
///
/// The same type also carries Lie-algebra increments `u_k` (the Munthe-Kaas coordinates
/// `R_k = R_k0 exp(u_k)`) inside the integrators, and supports the vector-space
/// arithmetic those need (`+`, `-`, scalar `*`, [`Tangent::axpy`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent<const K: usize, const M: usize> {
    /// Body angular velocities (or algebra increments) `w_1 .. w_K`, each in so(3) ~ R^3.
    pub rotations: [Vec3; K],
    /// The derivative (or increment) of the vector part.
    pub vector: SVector<f64, M>,
}

impl<const K: usize, const M: usize> State<K, M> {
    /// A state from its parts.
    pub fn new(rotations: [Mat3; K], vector: SVector<f64, M>) -> Self {
        Self { rotations, vector }
    }

    /// All attitudes the identity, the vector part zero.
    pub fn identity() -> Self {
        Self {
            rotations: [Mat3::identity(); K],
            vector: SVector::zeros(),
        }
    }

    /// The retraction `(R_k exp(u_k), v + dv)`: moves along a tangent vector `u` by the
    /// group exponential (right multiplication, the left-trivialised convention).
    ///
    /// Evaluated as `R + R (exp(u) - I)` with `exp(u) - I = a hat(u) + b hat(u)^2`
    /// formed without the identity: the small correction is then rounded relative to its
    /// own size and only the final sum rounds at the size of `R`. Over 1e5 steps this
    /// keeps `|R^T R - I|` about ten times smaller than forming `exp(u)` first.
    pub fn retract(&self, u: &Tangent<K, M>) -> Self {
        let mut out = *self;
        for (r, uk) in out.rotations.iter_mut().zip(u.rotations.iter()) {
            let correction = *r * exp_minus_identity(uk);
            *r += correction;
        }
        out.vector += u.vector;
        out
    }

    /// The inverse of [`State::retract`] near `self`: the `u` with
    /// `other = self.retract(u)`, `u_k = log(R_k^T R'_k)`, `dv = v' - v` (for attitudes
    /// less than half a turn apart). Useful to measure distances between states on the
    /// group; [`Tangent::to_flat`] gives it as one vector.
    pub fn difference(&self, other: &Self) -> Tangent<K, M> {
        let mut u = Tangent::zero();
        for k in 0..K {
            u.rotations[k] = so3::log(&(self.rotations[k].transpose() * other.rotations[k]));
        }
        u.vector = other.vector - self.vector;
        u
    }

    /// The largest orthogonality defect `|R_k^T R_k - I|` (Frobenius) over the attitudes;
    /// 0 when `K = 0`.
    pub fn orthogonality_error(&self) -> f64 {
        self.rotations
            .iter()
            .map(so3::orthogonality_error)
            .fold(0.0, f64::max)
    }

    /// Replaces every attitude by its nearest rotation (polar factor).
    ///
    /// The integrators never call this: each step multiplies by `exp(.)`, which keeps the
    /// attitudes on SO(3) to round-off. It is an explicit opt-in for states that come from
    /// outside (measured data, hand-written matrices).
    pub fn orthonormalize(&mut self) {
        for r in self.rotations.iter_mut() {
            *r = so3::orthonormalize(r);
        }
    }

    /// `true` when every entry of every attitude and of the vector is finite.
    pub fn is_finite(&self) -> bool {
        self.rotations
            .iter()
            .all(|r| r.iter().all(|x| x.is_finite()))
            && self.vector.iter().all(|x| x.is_finite())
    }
}

/// `exp(hat(w)) - I = sin t / t hat(w) + (1 - cos t) / t^2 hat(w)^2`, `t = |w|`
/// (Rodrigues' formula without its identity term), with Taylor series below `t = 0.1`.
#[inline]
pub(crate) fn exp_minus_identity(w: &Vec3) -> Mat3 {
    let theta = w.norm();
    let t2 = theta * theta;
    let (a, b) = if theta < 0.1 {
        // The first omitted terms are below 1e-17 relative at t = 0.1.
        (
            1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))),
            0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0 * (1.0 - t2 / 90.0)))),
        )
    } else {
        let half = (0.5 * theta).sin();
        (theta.sin() / theta, 2.0 * half * half / t2)
    };
    let w_hat = so3::hat(w);
    w_hat * a + w_hat * w_hat * b
}

impl<const K: usize, const M: usize> Default for State<K, M> {
    fn default() -> Self {
        Self::identity()
    }
}

impl<const K: usize, const M: usize> Tangent<K, M> {
    /// The number of flat coordinates, `M + 3K` (see [`Tangent::to_flat`]).
    pub const DIM: usize = M + 3 * K;

    /// Flat coordinate `j` (the one ordering of the tangent space used by the variational
    /// equations, the trims and the controllers): the vector part at `0..M`, then axis `a`
    /// of attitude `k` at `M + 3k + a`.
    ///
    /// # Panics
    /// When `j >= M + 3K`.
    #[inline]
    pub fn flat(&self, j: usize) -> f64 {
        if j < M {
            self.vector[j]
        } else {
            self.rotations[(j - M) / 3][(j - M) % 3]
        }
    }

    /// A mutable reference to flat coordinate `j` (see [`Tangent::flat`]).
    ///
    /// # Panics
    /// When `j >= M + 3K`.
    #[inline]
    pub fn flat_mut(&mut self, j: usize) -> &mut f64 {
        if j < M {
            &mut self.vector[j]
        } else {
            &mut self.rotations[(j - M) / 3][(j - M) % 3]
        }
    }

    /// All `M + 3K` flat coordinates (see [`Tangent::flat`]).
    pub fn to_flat(&self) -> DVector<f64> {
        DVector::from_iterator(
            Self::DIM,
            self.vector
                .iter()
                .copied()
                .chain(self.rotations.iter().flat_map(|r| r.iter().copied())),
        )
    }

    /// The tangent vector of flat coordinates `delta` (the inverse of
    /// [`Tangent::to_flat`]).
    ///
    /// # Panics
    /// When `delta` does not have `M + 3K` entries.
    pub fn from_flat(delta: &[f64]) -> Self {
        assert_eq!(
            delta.len(),
            Self::DIM,
            "a flat tangent vector of State<{K}, {M}> has M + 3K entries"
        );
        let mut u = Self::zero();
        for (j, d) in delta.iter().enumerate() {
            *u.flat_mut(j) = *d;
        }
        u
    }

    /// A tangent vector from its parts.
    pub fn new(rotations: [Vec3; K], vector: SVector<f64, M>) -> Self {
        Self { rotations, vector }
    }

    /// The zero tangent vector.
    pub fn zero() -> Self {
        Self {
            rotations: [Vec3::zeros(); K],
            vector: SVector::zeros(),
        }
    }

    /// `self += a * x`, in place (BLAS "axpy").
    #[inline]
    pub fn axpy(&mut self, a: f64, x: &Self) {
        for (s, xk) in self.rotations.iter_mut().zip(x.rotations.iter()) {
            *s += xk * a;
        }
        self.vector.axpy(a, &x.vector, 1.0);
    }

    /// `self *= a`, in place.
    #[inline]
    pub fn scale_mut(&mut self, a: f64) {
        for s in self.rotations.iter_mut() {
            *s *= a;
        }
        self.vector *= a;
    }

    /// The linear combination `sum_i c_i x_i` (the stages of a Runge-Kutta method).
    #[inline]
    pub fn linear_combination(coefficients: &[f64], xs: &[Self]) -> Self {
        let mut out = Self::zero();
        for (c, x) in coefficients.iter().zip(xs.iter()) {
            if *c != 0.0 {
                out.axpy(*c, x);
            }
        }
        out
    }

    /// The largest absolute entry (infinity norm over all `3K + M` components).
    pub fn max_abs(&self) -> f64 {
        let r = self
            .rotations
            .iter()
            .flat_map(|w| w.iter())
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        self.vector.iter().fold(r, |m, x| m.max(x.abs()))
    }

    /// The largest rotation angle `|u_k|` over the attitude components; 0 when `K = 0`.
    pub fn max_angle(&self) -> f64 {
        self.rotations.iter().map(|w| w.norm()).fold(0.0, f64::max)
    }

    /// `true` when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.rotations
            .iter()
            .all(|w| w.iter().all(|x| x.is_finite()))
            && self.vector.iter().all(|x| x.is_finite())
    }
}

impl<const K: usize, const M: usize> Default for Tangent<K, M> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const K: usize, const M: usize> Add for Tangent<K, M> {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        self.axpy(1.0, &rhs);
        self
    }
}

impl<const K: usize, const M: usize> Sub for Tangent<K, M> {
    type Output = Self;
    fn sub(mut self, rhs: Self) -> Self {
        self.axpy(-1.0, &rhs);
        self
    }
}

impl<const K: usize, const M: usize> Neg for Tangent<K, M> {
    type Output = Self;
    fn neg(mut self) -> Self {
        self.scale_mut(-1.0);
        self
    }
}

impl<const K: usize, const M: usize> Mul<f64> for Tangent<K, M> {
    type Output = Self;
    fn mul(mut self, a: f64) -> Self {
        self.scale_mut(a);
        self
    }
}

impl<const K: usize, const M: usize> Mul<Tangent<K, M>> for f64 {
    type Output = Tangent<K, M>;
    fn mul(self, mut x: Tangent<K, M>) -> Tangent<K, M> {
        x.scale_mut(self);
        x
    }
}
