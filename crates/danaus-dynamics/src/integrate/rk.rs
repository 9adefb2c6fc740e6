//! The Munthe-Kaas stage machinery shared by every explicit method.
//!
//! One step from `(t, y)` with step `h` solves, on `s in [0, h]`, the ODE in the
//! Lie-algebra (Munthe-Kaas) coordinates
//!
//! ```text
//! R_k(t + s) = R_k(t) exp(u_k(s)),   u_k' = J_r(u_k)^{-1} w_k(t + s, Y(s)),   u_k(0) = 0,
//! v(t + s)   = v(t) + dv(s),         dv'  = f(t + s, Y(s)),                    dv(0) = 0,
//! ```
//!
//! which is an ODE on a vector space, by an explicit Runge-Kutta method. The stage
//! increments `u_i = h sum_j a_ij k_j` are mapped back to the group by `exp`, so every
//! stage and every step stays on SO(3) (Munthe-Kaas 1999).

use danaus_lie::so3;

use super::{IntegrationError, LieOde, State, Stats, Tangent};
use core::f64::consts::PI;

/// Checks a right-hand-side value for NaN or infinity and names the first bad component.
pub(crate) fn check_finite<const K: usize, const M: usize>(
    t: f64,
    x: &Tangent<K, M>,
    source: &str,
) -> Result<(), IntegrationError> {
    for (k, w) in x.rotations.iter().enumerate() {
        if let Some(j) = w.iter().position(|c| !c.is_finite()) {
            return Err(IntegrationError::NonFinite {
                t,
                what: format!(
                    "{source}: angular velocity of attitude {k}, component {j} is {}",
                    w[j]
                ),
            });
        }
    }
    if let Some(j) = x.vector.iter().position(|c| !c.is_finite()) {
        return Err(IntegrationError::NonFinite {
            t,
            what: format!("{source}: vector component {j} is {}", x.vector[j]),
        });
    }
    Ok(())
}

/// Checks a state for NaN or infinity and names the first bad component.
pub(crate) fn check_state<const K: usize, const M: usize>(
    t: f64,
    y: &State<K, M>,
    source: &str,
) -> Result<(), IntegrationError> {
    for (k, r) in y.rotations.iter().enumerate() {
        if r.iter().any(|c| !c.is_finite()) {
            return Err(IntegrationError::NonFinite {
                t,
                what: format!("{source}: attitude {k} has a non-finite entry"),
            });
        }
    }
    if let Some(j) = y.vector.iter().position(|c| !c.is_finite()) {
        return Err(IntegrationError::NonFinite {
            t,
            what: format!("{source}: vector component {j} is {}", y.vector[j]),
        });
    }
    Ok(())
}

/// Evaluates the right-hand side, counts it, and turns failures into typed errors.
#[inline]
pub(crate) fn eval_checked<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t: f64,
    y: &State<K, M>,
    stats: &mut Stats,
) -> Result<Tangent<K, M>, IntegrationError> {
    stats.rhs_evaluations += 1;
    let f = ode
        .eval(t, y)
        .map_err(|source| IntegrationError::Rhs { t, source })?;
    check_finite(t, &f, "right-hand side")?;
    Ok(f)
}

/// The Munthe-Kaas map from a left-trivialised velocity at `R0 exp(u)` to the derivative
/// of the algebra coordinates: `u' = dexp_{-u}^{-1} w = J_r(u)^{-1} w` per attitude, the
/// vector part unchanged.
#[inline]
pub(crate) fn dexp_inv<const K: usize, const M: usize>(
    u: &Tangent<K, M>,
    f: &Tangent<K, M>,
) -> Tangent<K, M> {
    let mut k = *f;
    for (kk, uk) in k.rotations.iter_mut().zip(u.rotations.iter()) {
        // J_r^{-1}(0) = I: skip the matrix for the first stage.
        if uk.iter().any(|c| *c != 0.0) {
            *kk = so3::right_jacobian_inverse(uk) * *kk;
        }
    }
    k
}

/// The largest stage rotation the Munthe-Kaas coordinates accept. `J_r(u)^{-1}` is
/// singular at `|u| = 2 pi`; a step that turns a body by more than half a turn is far
/// outside the accuracy region of any method anyway.
pub(crate) const MAX_STAGE_ANGLE: f64 = PI;

/// The outcome of the stages of one explicit Munthe-Kaas Runge-Kutta step.
pub(crate) struct Stages<const K: usize, const M: usize, const S: usize> {
    /// The stage slopes `k_i` in algebra coordinates.
    pub k: [Tangent<K, M>; S],
    /// The right-hand-side value at the last stage, before the `dexp^{-1}` map
    /// (for FSAL methods, the first stage of the next step).
    pub last_raw: Tangent<K, M>,
}

/// Runs the `S` stages of an explicit Runge-Kutta tableau `(a, c)` in Munthe-Kaas form.
///
/// `first` is the right-hand side at `(t, y)` when it is already known (FSAL); the first
/// stage has `u = 0`, so its slope is the raw value.
///
/// Returns `Ok(Err(angle))` when a stage increment rotates an attitude by more than
/// [`MAX_STAGE_ANGLE`]; the caller decides whether to shrink the step or fail.
#[allow(clippy::too_many_arguments)]
pub(crate) fn stages<const K: usize, const M: usize, const S: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t: f64,
    y: &State<K, M>,
    h: f64,
    a: &[[f64; S]; S],
    c: &[f64; S],
    first: Option<&Tangent<K, M>>,
    stats: &mut Stats,
) -> Result<Result<Stages<K, M, S>, f64>, IntegrationError> {
    let mut k = [Tangent::<K, M>::zero(); S];
    let mut last_raw = Tangent::zero();
    for i in 0..S {
        let raw = if i == 0 {
            match first {
                Some(f) => *f,
                None => eval_checked(ode, t, y, stats)?,
            }
        } else {
            let mut u = Tangent::zero();
            for j in 0..i {
                if a[i][j] != 0.0 {
                    u.axpy(h * a[i][j], &k[j]);
                }
            }
            let angle = u.max_angle();
            if angle.is_nan() || angle >= MAX_STAGE_ANGLE {
                return Ok(Err(angle));
            }
            let raw = eval_checked(ode, t + c[i] * h, &y.retract(&u), stats)?;
            k[i] = dexp_inv(&u, &raw);
            raw
        };
        if i == 0 {
            k[0] = raw;
        }
        if i == S - 1 {
            last_raw = raw;
        }
    }
    Ok(Ok(Stages { k, last_raw }))
}

/// The increment `h sum_i b_i k_i` of a step in algebra coordinates.
#[inline]
pub(crate) fn combine<const K: usize, const M: usize, const S: usize>(
    h: f64,
    b: &[f64; S],
    k: &[Tangent<K, M>; S],
) -> Tangent<K, M> {
    let mut u = Tangent::zero();
    for (bi, ki) in b.iter().zip(k.iter()) {
        if *bi != 0.0 {
            u.axpy(h * bi, ki);
        }
    }
    u
}
