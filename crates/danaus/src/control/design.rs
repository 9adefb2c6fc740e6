//! The feedback law of `danaus fly`: the controls of the LQR ([`FLY_CONTROLS`]), the
//! `--controller` choice ([`Controller`]) and the design at a trim ([`design_at`]), which
//! the flight ([`crate::control::fly`]) and the smooth design
//! ([`crate::control::smooth`]) both use.

use danaus_control::{Controller as Law, Trim, WindSensing, linearise, lqr};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::{Error, Result};

pub use danaus_control::lqr::FLY_CONTROLS;

/// The feedback of `--controller`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Controller {
    /// The discrete LQR on [`FLY_CONTROLS`] with `Q = I_9`, `R = I_6`.
    Lqr,
    /// None: every wingbeat flies the trimmed parameters `p*` (open loop).
    None,
}

impl Controller {
    /// The command-line name: `lqr` or `none`.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Lqr => "lqr",
            Controller::None => "none",
        }
    }
}

/// `lqr` or `none` as a [`Controller`] (`danaus fly --controller`, the Python
/// `controller=`).
///
/// # Errors
/// [`Error::Invalid`] naming the value.
pub fn parse_controller(s: &str) -> Result<Controller> {
    match s {
        "lqr" => Ok(Controller::Lqr),
        "none" => Ok(Controller::None),
        other => Err(Error::Invalid(format!("`{other}` is not lqr or none"))),
    }
}

/// The LQR on [`FLY_CONTROLS`] with `Q = I`, `R = I_6` at the trim `t` (any free model
/// with an attitude), or for [`Controller::None`] the zero gain, and the moduli of the
/// closed-loop (or open-loop) multipliers.
///
/// # Errors
/// danaus-control's linearisation and Riccati errors.
pub fn design_at<const K: usize, const M: usize>(
    t: &Trim<K, M>,
    bounds: &danaus_control::Bounds,
    controller: Controller,
) -> Result<(Law<K, M>, Vec<f64>)> {
    let lin = linearise(&t.sensitivity, &FLY_CONTROLS)?;
    let n = lin.a.nrows();
    let (gain, moduli) = match controller {
        Controller::Lqr => {
            let d = lqr(
                &lin,
                &DMatrix::identity(n, n),
                &DMatrix::identity(FLY_CONTROLS.len(), FLY_CONTROLS.len()),
            )?;
            let m = d
                .closed_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect();
            (d.gain, m)
        }
        Controller::None => (
            DMatrix::zeros(FLY_CONTROLS.len(), n),
            lin.open_loop_multipliers
                .iter()
                .map(|m| m.modulus())
                .collect(),
        ),
    };
    let law = Law {
        start: t.start,
        params: t.params,
        controls: FLY_CONTROLS.to_vec(),
        gain,
        bounds: *bounds,
        sensing: WindSensing::Ground,
    };
    Ok((law, moduli))
}
