//! Adaptive Dormand-Prince 5(4) in Munthe-Kaas form (work in progress).

use super::driver::{IntegratorOptions, Observer, Stats};
use super::{IntegrationError, LieOde, State, Tangent};

/// The result of one Dormand-Prince step.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Step<const K: usize, const M: usize> {
    /// The fifth-order solution at `t + h`.
    pub state: State<K, M>,
    /// The difference between the fifth- and fourth-order increments.
    pub error: Tangent<K, M>,
}

/// One fixed step of Dormand-Prince 5(4) in Munthe-Kaas form.
pub fn dopri5_step<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    _ode: &O,
    _t: f64,
    _y: &State<K, M>,
    _h: f64,
    _stats: &mut Stats,
) -> Result<Dopri5Step<K, M>, IntegrationError> {
    Err(IntegrationError::InvalidInput {
        field: "method".into(),
        reason: "dopri5 is not implemented yet".into(),
    })
}

pub(crate) fn integrate_adaptive<const K: usize, const M: usize, O: LieOde<K, M> + ?Sized>(
    _ode: &O,
    _t0: f64,
    _y0: &State<K, M>,
    _output_times: &[f64],
    _options: &IntegratorOptions,
    _observer: &mut dyn Observer<K, M>,
) -> Result<Stats, IntegrationError> {
    Err(IntegrationError::InvalidInput {
        field: "method".into(),
        reason: "dopri5 is not implemented yet".into(),
    })
}
