//! Linearisation of the stroke-to-stroke map at a trim and discrete-time LQR per
//! wingbeat.
//!
//! At a trim `(z*, p*)` the map `z_{k+1} = P(z_k, p_k)` (start state without the position)
//! linearises to `e_{k+1} = A e_k + B u_k` with `A = dP/dz` (the monodromy matrix, whose
//! eigenvalues are the open-loop Floquet multipliers) and `B = dP/dp` on the chosen
//! control parameters, both read off the variational equations of the trim
//! ([`crate::sensitivity`]). The LQR gain minimises `sum e^T Q e + u^T R u`:
//! `K = (R + B^T X B)^{-1} B^T X A` with `X` the stabilising solution of the discrete
//! algebraic Riccati equation `X = A^T X A - A^T X B K + Q`, computed by the structured
//! doubling algorithm (Chu, Fan, Lin & Wang 2004) with faer's LU:
//!
//! ```text
//! A_0 = A, G_0 = B R^{-1} B^T, H_0 = Q,  W_k = I + G_k H_k
//! A_{k+1} = A_k W_k^{-1} A_k
//! G_{k+1} = G_k + A_k W_k^{-1} G_k A_k^T
//! H_{k+1} = H_k + A_k^T H_k W_k^{-1} A_k      -> X (quadratically)
//! ```

use danaus_analysis::floquet::{Complex, eigen};
use faer::Mat;
use faer::linalg::solvers::Solve;
use nalgebra::DMatrix;

use crate::error::{ControlError, Result};
use crate::params::Parameter;
use crate::sensitivity::Sensitivity;

/// The control parameters of the per-wingbeat LQR of the (62) Monarch (`danaus fly`, the
/// learning environment's actions): the symmetric stroke amplitude, mean stroke and pitch
/// offset and their three left-right differences (controllable, rank 9 of 9, at the (62)
/// forward-flight trim: `docs/control.md`).
pub const FLY_CONTROLS: [Parameter; 6] = [
    Parameter::StrokeAmplitude,
    Parameter::MeanStroke,
    Parameter::PitchOffset,
    Parameter::StrokeAmplitudeDifference,
    Parameter::MeanStrokeDifference,
    Parameter::PitchOffsetDifference,
];

/// The linearised wingbeat map at a trim.
#[derive(Debug, Clone)]
pub struct Linearisation {
    /// `A = dP/dz` (`n x n`, `n = N - 3`).
    pub a: DMatrix<f64>,
    /// `B = dP/dp` on the controls (`n x m`).
    pub b: DMatrix<f64>,
    /// The control parameters, one per column of `B`.
    pub controls: Vec<Parameter>,
    /// The open-loop multipliers (eigenvalues of `A`), by decreasing modulus.
    pub open_loop_multipliers: Vec<Complex>,
    /// The rank of `[B, AB, ..., A^{n-1} B]` (singular values above `1e-9` of the largest).
    pub controllability_rank: usize,
    /// The condition number of the `n`-step controllability Gramian
    /// `sum_{k<n} A^k B B^T A^kT` (infinite when singular).
    pub gramian_condition: f64,
}

/// A control list that is not empty and lists no parameter twice.
pub(crate) fn check_controls(controls: &[Parameter]) -> Result<()> {
    if controls.is_empty() {
        return Err(ControlError::invalid("controls", "at least one is needed"));
    }
    for (i, c) in controls.iter().enumerate() {
        if controls[..i].contains(c) {
            return Err(ControlError::invalid(
                format!("controls[{i}]"),
                format!("{c} is listed twice"),
            ));
        }
    }
    Ok(())
}

/// Linearises at a trim's sensitivities for the `controls`.
///
/// # Errors
/// An empty or repeated control list, or the eigenvalue solver's failure.
pub fn linearise<const K: usize, const M: usize>(
    s: &Sensitivity<K, M>,
    controls: &[Parameter],
) -> Result<Linearisation> {
    check_controls(controls)?;
    let n = s.phi.nrows() - 3;
    let a = s.phi.view((3, 3), (n, n)).into_owned();
    let b = DMatrix::from_fn(n, controls.len(), |i, j| {
        s.psi[(3 + i, controls[j].index())]
    });
    Linearisation::from_matrices(a, b, controls)
}

impl Linearisation {
    /// The linearisation `e_{k+1} = A e_k + B u_k` of given matrices (e.g. a map
    /// augmented with a memory, [`crate::update::linearise_blended`]): the open-loop
    /// multipliers, the controllability rank and the Gramian's condition.
    ///
    /// # Errors
    /// `A` not square, `B` with other rows or not one column per control, non-finite
    /// entries, or the eigenvalue solver's failure.
    pub fn from_matrices(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        controls: &[Parameter],
    ) -> Result<Linearisation> {
        let n = a.nrows();
        if a.ncols() != n || b.nrows() != n || b.ncols() != controls.len() {
            return Err(ControlError::invalid(
                "a, b",
                format!(
                    "need A n x n and B n x {}, got {:?} and {:?}",
                    controls.len(),
                    a.shape(),
                    b.shape()
                ),
            ));
        }
        if a.iter().chain(b.iter()).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite {
                what: "linearisation matrices".into(),
            });
        }
        let open = eigen(&a).map_err(|source| ControlError::Analysis {
            context: "open-loop multipliers".into(),
            source,
        })?;
        let mut blocks = Vec::with_capacity(n);
        let mut ak_b = b.clone();
        let mut gramian = DMatrix::zeros(n, n);
        for _ in 0..n {
            gramian += &ak_b * ak_b.transpose();
            blocks.push(ak_b.clone());
            ak_b = &a * ak_b;
        }
        let ctrb = DMatrix::from_columns(
            &blocks
                .iter()
                .flat_map(|m| m.column_iter().map(|c| c.into_owned()))
                .collect::<Vec<_>>(),
        );
        let sv = ctrb.singular_values();
        let smax = sv.max();
        let rank = sv.iter().filter(|s| **s > 1e-9 * smax).count();
        let ev = gramian.symmetric_eigenvalues();
        let (lo, hi) = (ev.min(), ev.max());
        let gramian_condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
        Ok(Linearisation {
            a,
            b,
            controls: controls.to_vec(),
            open_loop_multipliers: open.into_iter().map(|(l, _)| l).collect(),
            controllability_rank: rank,
            gramian_condition,
        })
    }
}

/// An LQR design.
#[derive(Debug, Clone)]
pub struct Lqr {
    /// The gain `K` (`m x n`): `u = -K e`.
    pub gain: DMatrix<f64>,
    /// The Riccati solution `X`.
    pub riccati: DMatrix<f64>,
    /// `||A^T X A - X - A^T X B K + Q|| / ||X||` (Frobenius).
    pub dare_residual: f64,
    /// Doubling iterations.
    pub iterations: usize,
    /// Eigenvalues of `A - B K`, by decreasing modulus.
    pub closed_loop_multipliers: Vec<Complex>,
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn to_na(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// `W^{-1} M` by faer's partially pivoted LU.
fn solve(w: &Mat<f64>, m: &Mat<f64>) -> Mat<f64> {
    w.partial_piv_lu().solve(m)
}

/// The discrete LQR of `lin` with weights `q` (`n x n`, symmetric positive
/// semi-definite) and `r` (`m x m`, symmetric positive definite).
///
/// The scalar map `e' = 2 e + u` with `Q = R = 1` has the Riccati solution in closed form,
/// `X^2 - 4 X - 1 = 0`, so `X = 2 + sqrt 5`, `K = 2 X / (1 + X)` and the closed-loop
/// multiplier `2 - K = 2 / (1 + X)`:
///
/// ```
/// use danaus_control::{Linearisation, Parameter, lqr};
/// use nalgebra::DMatrix;
///
/// let lin = Linearisation {
///     a: DMatrix::from_element(1, 1, 2.0),
///     b: DMatrix::from_element(1, 1, 1.0),
///     controls: vec![Parameter::StrokeAmplitude],
///     open_loop_multipliers: Vec::new(),
///     controllability_rank: 1,
///     gramian_condition: 1.0,
/// };
/// let one = DMatrix::identity(1, 1);
/// let design = lqr(&lin, &one, &one)?;
/// let x = 2.0 + 5f64.sqrt();
/// assert!((design.riccati[(0, 0)] - x).abs() < 1e-12 * x);
/// assert!((design.gain[(0, 0)] - 2.0 * x / (1.0 + x)).abs() < 1e-12);
/// assert!((design.closed_loop_multipliers[0].modulus() - 2.0 / (1.0 + x)).abs() < 1e-12);
/// # Ok::<(), danaus_control::ControlError>(())
/// ```
///
/// # Errors
/// Wrong shapes, non-finite weights, a singular `R`, or a doubling iteration that does not
/// converge in 60 steps (`(A, B)` not stabilisable).
pub fn lqr(lin: &Linearisation, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr> {
    let (n, m) = (lin.a.nrows(), lin.b.ncols());
    if q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(ControlError::invalid(
            "q, r",
            format!(
                "need Q {n}x{n} and R {m}x{m}, got {:?} and {:?}",
                q.shape(),
                r.shape()
            ),
        ));
    }
    if q.iter().chain(r.iter()).any(|x| !x.is_finite()) {
        return Err(ControlError::invalid("q, r", "entries must be finite"));
    }
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| ControlError::Riccati {
            reason: "R is singular".into(),
        })?;
    let (af, bf) = (to_faer(&lin.a), to_faer(&lin.b));
    let mut ak = af.clone();
    let mut gk = &bf * to_faer(&r_inv) * bf.transpose();
    let mut hk = to_faer(q);
    let eye = Mat::<f64>::identity(n, n);
    let mut iterations = 0;
    loop {
        iterations += 1;
        if iterations > 60 {
            return Err(ControlError::Riccati {
                reason: "the doubling iteration did not converge in 60 steps".into(),
            });
        }
        let w = &eye + &gk * &hk;
        let w_a = solve(&w, &ak);
        let w_g = solve(&w, &gk);
        let a_next = &ak * &w_a;
        let g_next = &gk + &ak * &w_g * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w_a;
        let change = (&h_next - &hk).norm_l2();
        let size = h_next.norm_l2();
        if !(size.is_finite() && change.is_finite()) {
            return Err(ControlError::Riccati {
                reason: "the doubling iteration diverged".into(),
            });
        }
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if change <= 1e-13 * size {
            break;
        }
    }
    let x = to_na(&hk);
    let x = (&x + x.transpose()) * 0.5;
    let (a, b) = (&lin.a, &lin.b);
    let lhs = r + b.transpose() * &x * b;
    let gain = lhs
        .lu()
        .solve(&(b.transpose() * &x * a))
        .ok_or_else(|| ControlError::Riccati {
            reason: "R + B^T X B is singular".into(),
        })?;
    let res = a.transpose() * &x * a - &x - a.transpose() * &x * b * &gain + q;
    let dare_residual = res.norm() / x.norm().max(f64::MIN_POSITIVE);
    let closed = eigen(&(a - b * &gain)).map_err(|source| ControlError::Analysis {
        context: "closed-loop multipliers".into(),
        source,
    })?;
    Ok(Lqr {
        gain,
        riccati: x,
        dare_residual,
        iterations,
        closed_loop_multipliers: closed.into_iter().map(|(l, _)| l).collect(),
    })
}
