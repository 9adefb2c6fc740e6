//! The one wingbeat-by-wingbeat flight in a wake that updates ([`Wake::updates`]),
//! shared by the linked runner ([`super::run_linked`], (62)/(63) on every pair) and the
//! one-pair runner ([`super::run_in_wake`], (57)/(62)/(63)): each wingbeat flies in the
//! wake of its start (its induced velocities held, `F_B`), gathers every pair's mean
//! force and the mean free stream (`F_B`) at [`WAKE_AVERAGING_INSTANTS`] instants and
//! ends with [`Wake::end_wingbeat`] (Pitt-Peters over the wingbeat). A last, partial
//! wingbeat is flown but does not update the wake.

use danaus_lie::Vec3;

use crate::error::DynamicsError;
use crate::integrate::{IntegratorOptions, LieOde, State, Stats, integrate_observed};
use crate::wake::{WAKE_AVERAGING_INSTANTS, Wake};

/// A right-hand side flown in a wake: its evaluation at a state and what the wake's
/// update gathers from it.
pub(crate) trait InWake<const K: usize, const M: usize>: LieOde<K, M> {
    /// What an output instant hands on.
    type Evaluation;
    /// The evaluation at `(t, y)`.
    fn evaluate_at(&self, t: f64, y: &State<K, M>) -> Result<Self::Evaluation, DynamicsError>;
    /// Adds every pair's aerodynamic force on the insect (`F_B`) to `force` and the free
    /// stream `R^T (wind - x_dot)` (`F_B`) to `free_stream`.
    fn add_air(
        &self,
        e: &Self::Evaluation,
        wind: &Vec3,
        force: &mut [Vec3],
        free_stream: &mut Vec3,
    );
}

/// What is emitted or gathered at an instant of a wingbeat segment.
#[derive(Clone, Copy, PartialEq)]
enum Gathered {
    Output,
    Average,
    End,
}

/// The flight of [`fly_wingbeats`]: its span, outputs, integrator and free stream.
pub(crate) struct Wingbeats<'a> {
    /// The wingbeat of the wake's updates (s).
    pub period: f64,
    /// The start time (s).
    pub t0: f64,
    /// The output times (non-decreasing, `>= t0`).
    pub times: &'a [f64],
    /// The integrator.
    pub options: &'a IntegratorOptions,
    /// The wind (`F_I`).
    pub wind: Vec3,
}

/// Flies `flight` from `y0` wingbeat by wingbeat in `wake` (module documentation):
/// `model_of` builds the right-hand side in the wake's induced velocities
/// ([`Wake::induced`]), `emit` receives each output instant's evaluation, the first
/// failing evaluation is kept in `failed` (the flight stops at the end of its wingbeat).
pub(crate) fn fly_wingbeats<const K: usize, const M: usize, O: InWake<K, M>>(
    flight: &Wingbeats<'_>,
    wake: &mut Wake,
    y0: &State<K, M>,
    model_of: &dyn Fn(Vec<Vec3>) -> Result<O, DynamicsError>,
    emit: &mut dyn FnMut(&O, O::Evaluation),
    failed: &mut Option<DynamicsError>,
) -> Result<Stats, DynamicsError> {
    let times = flight.times;
    let period = flight.period;
    let t_end = *times.last().unwrap_or(&flight.t0);
    let pairs = wake.own().len();
    let mut stats = Stats::default();
    let (mut t_k, mut y, mut next) = (flight.t0, *y0, 0);
    while next < times.len() {
        let model = model_of(wake.induced())?;
        let t_next = (t_k + period).min(t_end);
        let whole = t_k + period <= t_end;
        let mut instants: Vec<(f64, Gathered)> = Vec::new();
        while next < times.len() && times[next] <= t_next {
            instants.push((times[next], Gathered::Output));
            next += 1;
        }
        if whole {
            let n = WAKE_AVERAGING_INSTANTS;
            instants
                .extend((1..=n).map(|j| (t_k + period * j as f64 / n as f64, Gathered::Average)));
        }
        instants.push((t_next, Gathered::End));
        instants.sort_by(|a, b| a.0.total_cmp(&b.0));
        let at: Vec<f64> = instants.iter().map(|i| i.0).collect();
        let (mut force, mut free_stream) = (vec![Vec3::zeros(); pairs], Vec3::zeros());
        let mut y_end = y;
        let mut i = 0;
        let mut observe = |t: f64, state: &State<K, M>| {
            let what = instants[i].1;
            i += 1;
            if what == Gathered::End {
                y_end = *state;
                return;
            }
            if failed.is_some() {
                return;
            }
            let e = match model.evaluate_at(t, state) {
                Ok(e) => e,
                Err(err) => {
                    *failed = Some(err);
                    return;
                }
            };
            match what {
                Gathered::Output => emit(&model, e),
                _ => model.add_air(&e, &flight.wind, &mut force, &mut free_stream),
            }
        };
        let s = integrate_observed(&model, t_k, &y, &at, flight.options, &mut observe)?;
        stats.accepted_steps += s.accepted_steps;
        stats.rejected_steps += s.rejected_steps;
        stats.rhs_evaluations += s.rhs_evaluations;
        if failed.is_some() {
            break;
        }
        if whole {
            let n = WAKE_AVERAGING_INSTANTS as f64;
            let mean: Vec<Vec3> = force.iter().map(|f| f / n).collect();
            wake.end_wingbeat(&mean, &(free_stream / n));
        }
        t_k = t_next;
        y = y_end;
    }
    Ok(stats)
}
