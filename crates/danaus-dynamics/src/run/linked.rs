//! [`run_linked`]: one run of the linked body ([`LinkedBody`]: the thorax carrying every
//! wing pair and the abdomen as prescribed links) with model (62) or (63), streaming every
//! output sample to an observer as the integrator reaches it, in the free flight's wake
//! ([`Wake`]) when there is one: the multi-pair counterpart of [`super::run()`].
//!
//! With a wake that updates ([`Wake::updates`]) the flight is integrated wingbeat by
//! wingbeat (`run::wingbeats`, the same flight as the one-pair
//! [`super::run_in_wake`]): each wingbeat flies in the wake of its start, gathers every
//! pair's mean force and the mean free stream (`F_B`) at
//! [`crate::wake::WAKE_AVERAGING_INSTANTS`] instants and ends with
//! [`Wake::end_wingbeat`] (Pitt-Peters over the wingbeat). A frozen wake, or none, is one
//! integration.

use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;

use crate::error::DynamicsError;
use crate::initial::{InitialCondition, StartState};
use crate::integrate::{
    IntegratorOptions, LieOde, RhsError, State, Stats, Tangent, integrate_observed,
};
use crate::kind::ModelKind;
use crate::prescribed_links::{
    LinkedBody, LinkedEvaluation, LinkedOutputs, LinkedThoraxModel, LinkedWingsModel,
};
use crate::run::wingbeats::{InWake, Wingbeats, fly_wingbeats};
use crate::wake::Wake;

/// What one linked run integrates: the model kind ((62) or (63)), the linked body without
/// its induced flow (the wake sets it), the first pair's kinematics (the thorax law of
/// (63), the start state, the wingbeat of the wake's updates), the start's wake, the
/// initial condition and the integrator options.
#[derive(Debug, Clone, Copy)]
pub struct LinkedRun<'a> {
    /// Which equations of motion: [`ModelKind::PrescribedWings`] (62) or
    /// [`ModelKind::PrescribedThorax`] (63).
    pub kind: ModelKind,
    /// The linked body (links, their kinematics and wing models, options; its wind is the
    /// free stream's).
    pub body: &'a LinkedBody,
    /// The first pair's kinematics.
    pub kinematics: &'a FlightKinematics,
    /// The wake the flight starts in ([`Wake::start`]), `None` without the induced flow.
    pub wake: Option<&'a Wake>,
    /// The start of the run.
    pub initial: &'a InitialCondition,
    /// The integrator.
    pub integrator: &'a IntegratorOptions,
}

/// The linked body's state at one output time: what [`run_linked`] hands its observer.
#[derive(Debug, Clone, Copy)]
pub struct LinkedSample<'a> {
    /// The body flown at this time (with the wake's induced flow of the wingbeat).
    pub body: &'a LinkedBody,
    /// The thorax state and its accelerations.
    pub evaluation: &'a LinkedEvaluation,
    /// Every link's loads, torques (61) and powers, the energies and momenta.
    pub outputs: &'a LinkedOutputs,
}

/// Integrates `run` and hands the linked body's state at each of `output_times`
/// (non-decreasing, `>= initial.time`) to `observer`, in order, as the integrator reaches
/// it: nothing is stored (module documentation for the wake).
///
/// ```
/// use danaus_dynamics::integrate::IntegratorOptions;
/// use danaus_dynamics::run::{LinkedRun, run_linked, wingbeat_times};
/// use danaus_dynamics::{DynamicsOptions, InitialCondition, LinkedBody, ModelKind};
/// use danaus_kinematics::FlightKinematics;
/// use danaus_morphology::Insect;
///
/// let k = FlightKinematics::monarch_paper();
/// let body = LinkedBody::from_insect(&Insect::monarch(), vec![k.clone()], DynamicsOptions::default())?;
/// let initial = InitialCondition::default();
/// let spec = LinkedRun { kind: ModelKind::PrescribedThorax, body: &body, kinematics: &k,
///                        wake: None, initial: &initial, integrator: &IntegratorOptions::default() };
/// let mut last = None;
/// run_linked(&spec, &wingbeat_times(0.0, k.period(), 1, 16), &mut |s| last = Some(s.evaluation.thorax.x))?;
/// assert!(last.unwrap()[0] > 0.0); // it flew forward (+x, NED)
/// # Ok::<(), danaus_dynamics::DynamicsError>(())
/// ```
///
/// # Errors
/// [`DynamicsError::InvalidOption`] naming `model` for the full model (57), which carries
/// one wing pair; a bad initial condition; an induced flow the body refuses; the
/// integration's error (it names the time and the cause), or a failing evaluation at an
/// output or averaging time (the first one; later samples are not observed).
pub fn run_linked(
    run: &LinkedRun<'_>,
    output_times: &[f64],
    observer: &mut dyn FnMut(&LinkedSample<'_>),
) -> Result<Stats, DynamicsError> {
    if run.kind == ModelKind::Full {
        return Err(full_model_error());
    }
    run.initial.validate()?;
    let k = run.kinematics;
    let mut failed: Option<DynamicsError> = None;
    let mut emit = |body: &LinkedBody, e: LinkedEvaluation| {
        let outputs = body.outputs(&e);
        observer(&LinkedSample {
            body,
            evaluation: &e,
            outputs: &outputs,
        });
    };
    let flight = Flight {
        body: run.body,
        wake: run.wake.cloned(),
        wind: Vec3::from(run.body.options().wind),
        period: k.period(),
        t0: run.initial.time,
        times: output_times,
        options: run.integrator,
    };
    let stats = match run.initial.start_state(run.kind, k)? {
        StartState::PrescribedThorax(y0) => flight.fly(
            &|b| LinkedThoraxModel::new(b, k),
            &y0,
            &mut emit,
            &mut failed,
        ),
        StartState::PrescribedWings(y0) => {
            flight.fly(&LinkedWingsModel::new, &y0, &mut emit, &mut failed)
        }
        StartState::Full(_) => return Err(full_model_error()),
    }?;
    match failed {
        Some(e) => Err(e),
        None => Ok(stats),
    }
}

/// The error of the full model (57) on the linked body.
fn full_model_error() -> DynamicsError {
    DynamicsError::InvalidOption {
        field: "model".into(),
        reason: "full (57) carries one wing pair; the linked body runs prescribed-wings (62) \
                 and prescribed-thorax (63)"
            .into(),
    }
}

/// A linked right-hand side (62) or (63) and its evaluation at a state.
trait LinkedRhs<const K: usize, const M: usize>: LieOde<K, M> {
    fn evaluate_at(&self, t: f64, y: &State<K, M>) -> Result<LinkedEvaluation, DynamicsError>;
}

impl LinkedRhs<0, 6> for LinkedThoraxModel<&FlightKinematics> {
    fn evaluate_at(&self, t: f64, y: &State<0, 6>) -> Result<LinkedEvaluation, DynamicsError> {
        self.evaluate(t, y)
    }
}

impl LinkedRhs<1, 9> for LinkedWingsModel {
    fn evaluate_at(&self, t: f64, y: &State<1, 9>) -> Result<LinkedEvaluation, DynamicsError> {
        self.evaluate(t, y)
    }
}

/// The evaluation at `(t, y)`, or `None` with the first error kept in `failed` (the
/// integration's observer cannot return one).
fn evaluated<const K: usize, const M: usize, O: LinkedRhs<K, M>>(
    model: &O,
    t: f64,
    y: &State<K, M>,
    failed: &mut Option<DynamicsError>,
) -> Option<LinkedEvaluation> {
    if failed.is_some() {
        return None;
    }
    match model.evaluate_at(t, y) {
        Ok(e) => Some(e),
        Err(err) => {
            *failed = Some(err);
            None
        }
    }
}

/// A linked right-hand side with the body it was built on: what the wingbeat flight
/// ([`fly_wingbeats`]) flies and gathers the pairs' forces from.
struct Linked<R> {
    body: LinkedBody,
    model: R,
}

impl<const K: usize, const M: usize, R: LinkedRhs<K, M>> LieOde<K, M> for Linked<R> {
    fn eval(&self, t: f64, y: &State<K, M>) -> Result<Tangent<K, M>, RhsError> {
        self.model.eval(t, y)
    }
}

impl<const K: usize, const M: usize, R: LinkedRhs<K, M>> InWake<K, M> for Linked<R> {
    type Evaluation = LinkedEvaluation;

    fn evaluate_at(&self, t: f64, y: &State<K, M>) -> Result<LinkedEvaluation, DynamicsError> {
        self.model.evaluate_at(t, y)
    }

    fn add_air(
        &self,
        e: &LinkedEvaluation,
        wind: &Vec3,
        force: &mut [Vec3],
        free_stream: &mut Vec3,
    ) {
        let o = self.body.outputs(e);
        for (p, f) in force.iter_mut().enumerate() {
            *f += o.link_force_body[2 * p] + o.link_force_body[2 * p + 1];
        }
        *free_stream += e.thorax.r.tr_mul(&(wind - e.thorax.x_dot));
    }
}

/// A free flight of the linked body, in one integration, or wingbeat by wingbeat when the
/// wake follows the flight ([`Wake::updates`], [`fly_wingbeats`]).
struct Flight<'a> {
    body: &'a LinkedBody,
    wake: Option<Wake>,
    wind: Vec3,
    period: f64,
    t0: f64,
    times: &'a [f64],
    options: &'a IntegratorOptions,
}

impl Flight<'_> {
    fn fly<const K: usize, const M: usize, O: LinkedRhs<K, M>>(
        mut self,
        model_of: &dyn Fn(LinkedBody) -> O,
        y0: &State<K, M>,
        emit: &mut dyn FnMut(&LinkedBody, LinkedEvaluation),
        failed: &mut Option<DynamicsError>,
    ) -> Result<Stats, DynamicsError> {
        let Some(mut wake) = self.wake.take_if(|w| w.updates()) else {
            let body = match &self.wake {
                Some(w) => self.body.clone().with_induced_flow(w.induced())?,
                None => self.body.clone(),
            };
            let model = model_of(body.clone());
            let stats = integrate_observed(
                &model,
                self.t0,
                y0,
                self.times,
                self.options,
                &mut |t, y: &State<K, M>| {
                    if let Some(e) = evaluated(&model, t, y, failed) {
                        emit(&body, e);
                    }
                },
            )?;
            return Ok(stats);
        };
        let flight = Wingbeats {
            period: self.period,
            t0: self.t0,
            times: self.times,
            options: self.options,
            wind: self.wind,
        };
        fly_wingbeats(
            &flight,
            &mut wake,
            y0,
            &|induced| {
                let body = self.body.clone().with_induced_flow(induced)?;
                Ok(Linked {
                    model: model_of(body.clone()),
                    body,
                })
            },
            &mut |l: &Linked<O>, e| emit(&l.body, e),
            failed,
        )
    }
}
