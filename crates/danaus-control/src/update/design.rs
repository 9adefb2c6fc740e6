//! The LQR on the blended wingbeat map, and the wingbeat-start law with the memory of the
//! previous command that it needs.
//!
//! With the blend the map is `e_{k+1} = A e_k + B_from u_{k-1} + B_to u_k` (`u = p - p*`
//! on the controls), a map of the augmented state `xi_k = (e_k, u_{k-1})`:
//!
//! ```text
//! xi_{k+1} = [A  B_from] xi_k + [B_to] u_k,      u_k = -K xi_k = -K_e e_k - K_u u_{k-1}
//!            [0  0     ]        [I   ]
//! ```
//!
//! The LQR of [`crate::lqr()`] on it, with the weight `diag(Q, 0)` on `xi` and `R` on `u`,
//! gives `K = [K_e, K_u]`. At the trim `p_{k-1} = p_k = p*` the blended wingbeat is the
//! wingbeat at `p*` (the same orbit), so `A` is the monodromy of [`crate::linearise`] and
//! `B_from + B_to` its `B`. With [`crate::UpdateMode::Jump`] `B_from = 0`, `K_u = 0` and
//! `K_e` is the gain of [`crate::lqr()`].

use danaus_dynamics::integrate::State;
use nalgebra::{DMatrix, DVector};

use crate::error::{ControlError, Result};
use crate::flight::Controller;
use crate::lqr::{Linearisation, Lqr, check_controls, lqr};
use crate::params::{Parameter, Params};
use crate::update::{BlendSensitivity, UpdateOptions, on_controls};

/// The blended wingbeat map linearised at a trim, and its augmentation with the previous
/// command.
#[derive(Debug, Clone)]
pub struct BlendedLinearisation {
    /// `A = dP/de` (`n x n`, `n = N - 3`).
    pub a: DMatrix<f64>,
    /// `B_from = dP/du_{k-1}` (`n x m`).
    pub b_from: DMatrix<f64>,
    /// `B_to = dP/du_k` (`n x m`).
    pub b_to: DMatrix<f64>,
    /// The control parameters.
    pub controls: Vec<Parameter>,
    /// The map of `(e_k, u_{k-1})` (module documentation), with its multipliers and
    /// controllability.
    pub augmented: Linearisation,
}

/// The rows `3..` (without the position) of the columns `controls` of `psi`.
fn columns_on(psi: &DMatrix<f64>, controls: &[Parameter]) -> DMatrix<f64> {
    let n = psi.nrows() - 3;
    DMatrix::from_fn(n, controls.len(), |i, j| psi[(3 + i, controls[j].index())])
}

/// Linearises the blended wingbeat map at a trim's blended sensitivities (a whole
/// wingbeat, `fraction = 1`, from and to the trim parameters).
///
/// # Errors
/// An empty or repeated control list, a sensitivity to less than the whole wingbeat, or
/// the eigenvalue solver's failure.
pub fn linearise_blended<const K: usize, const M: usize>(
    s: &BlendSensitivity<K, M>,
    controls: &[Parameter],
) -> Result<BlendedLinearisation> {
    check_controls(controls)?;
    if s.fraction != 1.0 {
        return Err(ControlError::invalid(
            "sensitivity.fraction",
            format!("{} must be 1 (the whole wingbeat)", s.fraction),
        ));
    }
    let n = s.phi.nrows() - 3;
    let m = controls.len();
    let a = s.phi.view((3, 3), (n, n)).into_owned();
    let b_from = columns_on(&s.psi_from, controls);
    let b_to = columns_on(&s.psi_to, controls);
    let mut a_aug = DMatrix::zeros(n + m, n + m);
    a_aug.view_mut((0, 0), (n, n)).copy_from(&a);
    a_aug.view_mut((0, n), (n, m)).copy_from(&b_from);
    let mut b_aug = DMatrix::zeros(n + m, m);
    b_aug.view_mut((0, 0), (n, m)).copy_from(&b_to);
    b_aug.view_mut((n, 0), (m, m)).fill_with_identity();
    let augmented = Linearisation::from_matrices(a_aug, b_aug, controls)?;
    Ok(BlendedLinearisation {
        a,
        b_from,
        b_to,
        controls: controls.to_vec(),
        augmented,
    })
}

/// The LQR of the augmented blended map with the weights `q` (`n x n`) on the state
/// error and `r` (`m x m`) on the command; the gain is `[K_e, K_u]` (`m x (n + m)`).
///
/// # Errors
/// As [`crate::lqr()`].
pub fn lqr_blended(lin: &BlendedLinearisation, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Lqr> {
    let n = lin.a.nrows();
    if q.shape() != (n, n) {
        return Err(ControlError::invalid(
            "q",
            format!("need {n}x{n}, got {:?}", q.shape()),
        ));
    }
    let m = lin.controls.len();
    let mut q_aug = DMatrix::zeros(n + m, n + m);
    q_aug.view_mut((0, 0), (n, n)).copy_from(q);
    lqr(&lin.augmented, &q_aug, r)
}

/// The wingbeat-start law on the blended map: `p_k = sat(p* + u_k)`,
/// `u_k = -K_e e_k - K_u u_{k-1}`, the parameters blended in as `update` says; `u_{k-1}`
/// is the command flown in the previous wingbeat (after saturation), `0` before the
/// first.
#[derive(Debug, Clone)]
pub struct SmoothController<const K: usize, const M: usize> {
    /// The trim, the controls, `K_e` (as [`Controller::gain`]), the bounds and the wind
    /// sensing.
    pub law: Controller<K, M>,
    /// `K_u` (`m x m`).
    pub previous_gain: DMatrix<f64>,
    /// How the parameters change at each wingbeat start.
    pub update: UpdateOptions,
}

impl<const K: usize, const M: usize> SmoothController<K, M> {
    /// The law of an augmented gain `[K_e, K_u]` ([`lqr_blended`]) at the trim
    /// `(start, params)`.
    ///
    /// # Errors
    /// A gain that is not `m x (n + m)` for `n = N - 3` and `m` controls, or invalid
    /// update options.
    pub fn new(
        start: State<K, M>,
        params: Params,
        controls: Vec<Parameter>,
        gain: &DMatrix<f64>,
        bounds: crate::Bounds,
        update: UpdateOptions,
    ) -> Result<Self> {
        update.validate()?;
        let n = M + 3 * K - 3;
        let m = controls.len();
        if gain.shape() != (m, n + m) {
            return Err(ControlError::invalid(
                "gain",
                format!("need {m}x{} ([K_e, K_u]), got {:?}", n + m, gain.shape()),
            ));
        }
        Ok(Self {
            law: Controller {
                start,
                params,
                controls,
                gain: gain.columns(0, n).into_owned(),
                bounds,
                sensing: crate::WindSensing::Ground,
            },
            previous_gain: gain.columns(n, m).into_owned(),
            update,
        })
    }

    /// `u_{k-1} = p_{k-1} - p*` on the controls.
    pub fn deviation(&self, p: &Params) -> DVector<f64> {
        on_controls(&(p - self.law.params), &self.law.controls)
    }

    /// The command `sat(p* - K_e e - K_u u_prev)` for the state error `e` (without the
    /// position) and the previous command `u_prev`, and whether the bounds clipped it.
    /// Without memory (`K_u = 0`) it is [`Controller::command`]'s law, bit for bit.
    pub fn command(&self, e: &DVector<f64>, u_prev: &DVector<f64>) -> (Params, bool) {
        if self.previous_gain.iter().all(|g| *g == 0.0) {
            return self.law.command_from_error(e);
        }
        let u = -(&self.law.gain * e) - &self.previous_gain * u_prev;
        let mut p = self.law.params;
        for (c, v) in self.law.controls.iter().zip(u.iter()) {
            p[c.index()] += v;
        }
        self.law.bounds.clamp(&p)
    }
}
