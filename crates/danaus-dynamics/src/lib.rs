//! # danaus-dynamics
//!
//! Multibody dynamics of the butterfly on `R^3 x SO(3)^4` (paper section IV): a thorax with
//! two wings and an abdomen on spherical joints, in the intrinsic Lagrangian form of
//! eq. (57), and the Lie-group integrators that advance it.
//!
//! - [`config`]: configuration `g = (x, R, Q_R, Q_L, Q_A)` and velocity `xi` (eq. 39).
//! - [`inertia`]: `J_i` (45), `K_i` (40, 46), `J_g` (54), `K_g` (55), `L_g` (57, 64),
//!   `ad*` (56), energies and momenta.
//! - [`forces`]: gravity `f_g` (49), aerodynamics `f_a` (52), joint torques `f_tau` (53).
//! - [`multibody`]: [`Multibody`], the solves of (57), (62), (63) and the torques (61),
//!   and the [`DerivedOutputs`].
//! - [`joints`]: what drives the joints of (57): [`JointTorques`], the one gain type
//!   [`JointGains`] of every joint driver and the computed-torque law [`ComputedTorque`].
//! - [`kind`]: [`ModelKind`], which of (63), (62), (57) is integrated.
//! - [`initial`]: [`InitialCondition`] and the start state of each model kind.
//! - [`models`]: the three right-hand sides [`FullModel`], [`PrescribedWingsModel`],
//!   [`PrescribedThoraxModel`] and their inputs ([`JointMotion`],
//!   [`ThoraxAttitude`], [`RecordedAttitude`]).
//! - [`run`](mod@run): [`run()`], one run of a [`ModelKind`] from an [`InitialCondition`]
//!   streaming samples to an observer, and [`WingbeatMeans`], the wingbeat averages;
//!   [`run_linked`], the same for the linked body of every wing pair ((62)/(63)) in the
//!   free flight's wake, streaming [`LinkedSample`]s.
//! - [`simulate`](mod@simulate): the driver [`simulate()`] returning sampled [`Trajectory`]s.
//! - [`options`]: [`DynamicsOptions`] (serde, for scenario files) and
//!   [`AccelerationCoupling`].
//! - [`error`]: [`DynamicsError`], naming the time and the cause.
//! - [`integrate`]: Lie-group Runge-Kutta integrators (RKMK4, Dormand-Prince 5(4)).
//! - [`mass`]: the mass model, re-exported from danaus-morphology.
//! - [`prescribed_links`]: (62) and (63) for a thorax carrying any number of prescribed
//!   links (every wing pair and the abdomen): [`LinkedBody`], [`LinkedWingsModel`],
//!   [`LinkedThoraxModel`], [`LinkedOutputs`]; beyond the paper, the thorax's and
//!   abdomen's own loads ([`LinkedBody::with_body_aerodynamics`]) and the wings' induced
//!   flow ([`LinkedBody::with_induced_flow`]).
//! - [`tethered`] (not in the paper): the loads of the prescribed wingbeat on a held body
//!   (a force balance), term by term, per body, with the momentum induced flow as a fixed
//!   point: [`tethered::tethered_loads`].
//! - [`wake`] (not in the paper): a free flight's wake, [`wake::Wake`]: each pair's
//!   induced velocity started at the tethered momentum fixed point (Glauert) and advanced
//!   at every wingbeat end by the Pitt-Peters dynamic inflow, or frozen.
//!
//! ```
//! use danaus_dynamics::{Multibody, DynamicsOptions, PrescribedThoraxModel, simulate};
//! use danaus_dynamics::integrate::IntegratorOptions;
//! use danaus_kinematics::FlightKinematics;
//! use danaus_lie::Vec3;
//! use danaus_morphology::Insect;
//!
//! let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
//! let k = FlightKinematics::monarch_paper();
//! let period = k.period();
//! let model = PrescribedThoraxModel::new(body, k.clone(), k);
//! let y0 = PrescribedThoraxModel::<FlightKinematics, FlightKinematics>::state(
//!     &Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
//! let traj = simulate(&model, 0.0, &y0, &[period], &IntegratorOptions::adaptive(1e-6, 1e-9))?;
//! assert!(traj.samples[0].configuration.x[0] > 0.0); // it flew forward
//! # Ok::<(), danaus_dynamics::DynamicsError>(())
//! ```

#![warn(missing_docs)]

pub mod config;
pub mod error;
pub mod forces;
pub mod inertia;
pub mod initial;
pub mod integrate;
pub mod joints;
pub mod kind;
pub mod mass;
pub mod models;
pub mod multibody;
pub mod options;
pub mod prescribed_links;
pub mod run;
pub mod simulate;
pub mod tethered;
pub mod variational;
pub mod wake;

pub use config::{Configuration, Link, Mat15, Vec15, Velocity};
pub use error::DynamicsError;
pub use initial::{InitialCondition, StartState};
pub use joints::{ComputedTorque, JointGains, JointTorques, ZeroTorques};
pub use kind::ModelKind;
pub use models::{
    FullModel, FullState, JointMotion, Model, PrescribedThoraxModel, PrescribedThoraxState,
    PrescribedWingsModel, PrescribedWingsState, RecordedAttitude, ThoraxAttitude,
    configuration_on_motion,
};
pub use multibody::{DerivedOutputs, Evaluation, Loads, Multibody};
pub use options::{AccelerationCoupling, DynamicsOptions};
pub use prescribed_links::{
    LinkedBody, LinkedEvaluation, LinkedOutputs, LinkedThoraxModel, LinkedWingsModel,
    PrescribedLink, ThoraxMotion, pair_models, pair_models_at, pair_reynolds_numbers,
};
pub use run::{
    LinkedRun, LinkedSample, Run, WingbeatAverager, WingbeatMeans, run, run_linked, wingbeat_times,
};
pub use simulate::{Sample, Trajectory, simulate};
