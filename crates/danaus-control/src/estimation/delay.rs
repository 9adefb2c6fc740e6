//! The delay-augmented closed loop: the linear map whose eigenvalues are the multipliers
//! of the loop flown on delayed estimates.
//!
//! With a lag of `L` wingbeats and a filter whose update recovers `e_{k-L}` exactly
//! (noise-free sensors that see the whole map state; `C` invertible), the estimate at `k`
//! is the prediction `e^_k = A^L e_{k-L} + sum_{i<L} A^{L-1-i} (B_from u_{k-L+i-1} +
//! B_to u_{k-L+i})` and the loop is linear in
//! `X_k = (e_k, e_{k-1}, ..., e_{k-L}, u_{k-1}, ..., u_{k-L-1})`:
//!
//! ```text
//! u_k     = -K_e e^_k - K_u u_{k-1}
//! e_{k+1} = A e_k + B_from u_{k-1} + B_to u_k,   the e and u blocks shifted by one
//! ```
//!
//! For `L = 0` it is `[A B_from; 0 0] - [B_to; I] [K_e K_u]`, the map of the LQR design.
//! Since the prediction is exact for the linear map, its eigenvalues are those of the
//! delay-free closed loop and `L (n + m)` zeros.

use nalgebra::DMatrix;

use crate::error::{ControlError, Result};
use crate::update::BlendedLinearisation;

/// The delay-augmented closed-loop matrix (module documentation) of the blended map
/// `lin` under the gains `k_e` (`m x n`) and `k_u` (`m x m`) with the lag `lag`.
///
/// # Errors
/// Gains of the wrong shape.
pub fn delayed_closed_loop(
    lin: &BlendedLinearisation,
    k_e: &DMatrix<f64>,
    k_u: &DMatrix<f64>,
    lag: usize,
) -> Result<DMatrix<f64>> {
    let (n, m) = (lin.a.nrows(), lin.b_to.ncols());
    if k_e.shape() != (m, n) || k_u.shape() != (m, m) {
        return Err(ControlError::invalid(
            "gains",
            format!(
                "need K_e {m}x{n} and K_u {m}x{m}, got {:?} and {:?}",
                k_e.shape(),
                k_u.shape()
            ),
        ));
    }
    let l = lag;
    let dim = (l + 1) * (n + m);
    let e_at = |i: usize| i * n;
    let u_at = |i: usize| (l + 1) * n + i * m;
    // The command row u_k.
    let mut u_row = DMatrix::zeros(m, dim);
    let mut a_pow = vec![DMatrix::identity(n, n)];
    for i in 1..=l {
        a_pow.push(&lin.a * &a_pow[i - 1]);
    }
    u_row
        .view_mut((0, e_at(l)), (m, n))
        .copy_from(&(-k_e * &a_pow[l]));
    for i in 0..l {
        let ka = -k_e * &a_pow[l - 1 - i];
        let mut from = u_row.view_mut((0, u_at(l - i)), (m, m)).into_owned();
        from += &ka * &lin.b_from;
        u_row.view_mut((0, u_at(l - i)), (m, m)).copy_from(&from);
        let mut to = u_row.view_mut((0, u_at(l - i - 1)), (m, m)).into_owned();
        to += &ka * &lin.b_to;
        u_row.view_mut((0, u_at(l - i - 1)), (m, m)).copy_from(&to);
    }
    let mut prev = u_row.view((0, u_at(0)), (m, m)).into_owned();
    prev -= k_u;
    u_row.view_mut((0, u_at(0)), (m, m)).copy_from(&prev);
    let mut out = DMatrix::zeros(dim, dim);
    // e_{k+1} = A e_k + B_from u_{k-1} + B_to u_k.
    let mut e_next = &lin.b_to * &u_row;
    let mut a_part = e_next.view((0, e_at(0)), (n, n)).into_owned();
    a_part += &lin.a;
    e_next.view_mut((0, e_at(0)), (n, n)).copy_from(&a_part);
    let mut b_part = e_next.view((0, u_at(0)), (n, m)).into_owned();
    b_part += &lin.b_from;
    e_next.view_mut((0, u_at(0)), (n, m)).copy_from(&b_part);
    out.view_mut((0, 0), (n, dim)).copy_from(&e_next);
    for i in 1..=l {
        for r in 0..n {
            out[(e_at(i) + r, e_at(i - 1) + r)] = 1.0;
        }
    }
    out.view_mut((u_at(0), 0), (m, dim)).copy_from(&u_row);
    for i in 1..=l {
        for r in 0..m {
            out[(u_at(i) + r, u_at(i - 1) + r)] = 1.0;
        }
    }
    Ok(out)
}
