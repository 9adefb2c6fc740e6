//! Fixed-step Lie-group Runge-Kutta methods: RKMK4 (the classical RK4 tableau in
//! Munthe-Kaas form) and the third-order Crouch-Grossman method, kept for comparison.

use super::rk::{combine, eval_checked, stages};
use super::{IntegrationError, LieOde, State, Stats, Tangent};

/// Nodes `c` of the classical fourth-order Runge-Kutta method (Kutta 1901).
pub const RK4_C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
/// Coefficients `a_ij` of the classical fourth-order Runge-Kutta method.
pub const RK4_A: [[f64; 4]; 4] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.5, 0.0, 0.0, 0.0],
    [0.0, 0.5, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
];
/// Weights `b` of the classical fourth-order Runge-Kutta method.
pub const RK4_B: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];

/// One step of RKMK4: the classical RK4 tableau applied to the Munthe-Kaas coordinates
/// `u_k` (`R_k = R_k0 exp(u_k)`, `u_k' = J_r(u_k)^{-1} w_k`), exact `dexp^{-1}`, then
/// `R_k1 = R_k0 exp(u_k(h))`. Global order 4; four right-hand-side evaluations.
///
/// # Errors
/// [`IntegrationError::StepTooLarge`] if a stage would turn an attitude by `pi` or more;
/// the right-hand side's error ([`IntegrationError::Rhs`]) or
/// [`IntegrationError::NonFinite`] otherwise.
pub fn rkmk4_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t: f64,
    y: &State<K, M>,
    h: f64,
    stats: &mut Stats,
) -> Result<State<K, M>, IntegrationError> {
    let st = stages(ode, t, y, h, &RK4_A, &RK4_C, None, stats)?
        .map_err(|angle| IntegrationError::StepTooLarge { t, h, angle })?;
    let u = combine(h, &RK4_B, &st.k);
    finish(t, h, y, &u)
}

/// Applies a step increment, refusing one that turns an attitude by `pi` or more.
pub(crate) fn finish<const K: usize, const M: usize>(
    t: f64,
    h: f64,
    y: &State<K, M>,
    u: &Tangent<K, M>,
) -> Result<State<K, M>, IntegrationError> {
    let angle = u.max_angle();
    if angle.is_nan() || angle >= super::rk::MAX_STAGE_ANGLE {
        return Err(IntegrationError::StepTooLarge { t, h, angle });
    }
    Ok(y.retract(u))
}

/// Nodes `c` of the three-stage, third-order Crouch-Grossman method
/// (Crouch & Grossman 1993, J. Nonlinear Sci. 3, 1-33).
pub const CG3_C: [f64; 3] = [0.0, 3.0 / 4.0, 17.0 / 24.0];
/// Coefficients `a_ij` of the third-order Crouch-Grossman method.
pub const CG3_A: [[f64; 3]; 3] = [
    [0.0, 0.0, 0.0],
    [3.0 / 4.0, 0.0, 0.0],
    [119.0 / 216.0, 17.0 / 108.0, 0.0],
];
/// Weights `b` of the third-order Crouch-Grossman method.
pub const CG3_B: [f64; 3] = [13.0 / 51.0, -2.0 / 3.0, 24.0 / 17.0];

/// One step of the third-order Crouch-Grossman method: the stage attitudes are products
/// of exponentials of the frozen body velocities,
/// `R_i = R_0 exp(h a_i1 w_1) ... exp(h a_i,i-1 w_i-1)`, and
/// `R_1 = R_0 exp(h b_1 w_1) ... exp(h b_s w_s)`; the vector part is plain Runge-Kutta.
/// No `dexp^{-1}` is needed. Three right-hand-side evaluations per step.
///
/// # Errors
/// The right-hand side's error ([`IntegrationError::Rhs`]) or
/// [`IntegrationError::NonFinite`].
pub fn crouch_grossman3_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    ode: &O,
    t: f64,
    y: &State<K, M>,
    h: f64,
    stats: &mut Stats,
) -> Result<State<K, M>, IntegrationError> {
    let mut w = [Tangent::<K, M>::zero(); 3];
    w[0] = eval_checked(ode, t, y, stats)?;
    for i in 1..3 {
        let yi = cg_product(y, h, &CG3_A[i][..i], &w[..i]);
        w[i] = eval_checked(ode, t + CG3_C[i] * h, &yi, stats)?;
    }
    Ok(cg_product(y, h, &CG3_B, &w))
}

/// `(R_0 prod_j exp(h c_j w_j), v_0 + h sum_j c_j f_j)`.
fn cg_product<const K: usize, const M: usize>(
    y: &State<K, M>,
    h: f64,
    coefficients: &[f64],
    w: &[Tangent<K, M>],
) -> State<K, M> {
    let mut out = *y;
    for (c, wj) in coefficients.iter().zip(w.iter()) {
        for (r, wk) in out.rotations.iter_mut().zip(wj.rotations.iter()) {
            *r *= danaus_lie::so3::exp(&(wk * (h * c)));
        }
        out.vector.axpy(h * c, &wj.vector, 1.0);
    }
    out
}
