//! # danaus-control
//!
//! Free flight of the Danaus butterfly: the prescribed kinematics become controls. A
//! parameter vector `p` modulates the wingbeat ([`params`]); the stroke-to-stroke
//! Poincare map of the free models (62) and (63) and its sensitivities to the state and
//! to `p` come from variational equations with central-difference Jacobians of the
//! right-hand side ([`plant`], [`sensitivity`], `danaus_dynamics::variational`).
//!
//! - [`params`]: [`Parameter`], [`Params`], [`Bounds`], [`Modulated`] (the kinematics at `p`).
//! - [`plant`]: the [`Plant`] trait and the parameterised right-hand sides of (62) and (63)
//!   on a borrowed [`danaus_dynamics::Multibody`]; [`FullPlant`], the full model (57)
//!   with the joints under computed torques ([`ComputedTorque`], gains [`JointGains`]).
//! - [`sensitivity`]: `dP/dx` and `dP/dp` by variational equations.
//!   [`power_sensitivities`]: the mean aerodynamic power and its gradient.
//! - [`trim`](mod@trim): [`trim()`] for a commanded mean velocity (hover or forward flight);
//!   [`trim_with_cost`] with the [`Cost`]: minimum change or minimum mean aerodynamic power;
//!   at each model's own sizes [`trim_prescribed_thorax`] (63), [`trim_prescribed_wings`]
//!   (62) and [`trim_full`] (57, by way of (62)).
//! - [`lqr`](mod@lqr): [`linearise`] (A, B, controllability, open-loop multipliers) and [`lqr()`]
//!   (discrete Riccati by structured doubling).
//! - [`flight`]: [`Controller`], [`WindSensing`], [`fly_plant`] (the one closed-loop
//!   flight loop, any plant, with a [`FlightObserver`]), [`fly`] (closed loop of (62) with wind),
//!   [`monte_carlo`], the [`ClosedLoopReport`].
//! - [`update`]: smooth control updates: [`UpdateOptions`] ([`UpdateMode::Blend`] or
//!   [`UpdateMode::Jump`]), the [`Blended`] kinematics of a [`Schedule`], the
//!   [`BlendedPlant`]s, [`blended_sensitivities`], [`linearise_blended`] and
//!   [`lqr_blended`] (the LQR on the map with the blend), the [`SmoothController`].
//! - [`estimation`]: sensors ([`SensorOptions`]), delay and the per-wingbeat Kalman
//!   filter ([`EstimationOptions`], [`EstimatorDesign`]), [`fly_smooth`] (the loop with
//!   smooth updates on the true state or on estimates), [`delayed_closed_loop`].
//! - [`manoeuvre`]: manoeuvres and tracking: a [`TrimFamily`] over forward speed, climb
//!   rate and turn rate (coordinated turns, `trim::turn`) on a [`TrimGrid`] with the LQR
//!   gains scheduled over it
//!   ([`TrimFamily::schedule`]), the [`OuterLoop`] (position and heading to a commanded
//!   velocity), [`fly_profile`] (a command profile of [`Leg`]s, its [`Tracked`] errors).
//! - [`abdomen`]: [`AbdomenFeedbackWings`] ((62) with abdomen-on-thorax pitch feedback)
//!   and [`abdomen_feedback_comparison`] against the LQR.
//! - [`study`]: [`closed_loop_abdomen_study`] (the paper's Fig. 13 cases for (62) under the
//!   LQR) and [`wingbeat_mean`] (mean aerodynamic force and power of an orbit).
//! - [`environment`]: [`WingbeatEnvironments`], a batch of (62) flights about a trim
//!   stepped a wingbeat per action (the LQR's stage cost as the reward, the sensors as the
//!   observation), for learning; [`EnvironmentOptions`].
//! - [`steady`]: [`hover`] trims of each species and the Monarch's [`power_curve`] P(U)
//!   with model (63).
//! - [`error`](mod@error): the error type [`ControlError`].

//! ```
//! use danaus_control::{Parameter, Params, PrescribedThorax, TrimSpec, apply, trim_prescribed_thorax};
//! use danaus_dynamics::{DynamicsOptions, Multibody};
//! use danaus_kinematics::FlightKinematics;
//! use danaus_lie::Vec3;
//! use danaus_morphology::Insect;
//!
//! let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default())?;
//! let k = FlightKinematics::monarch_paper();
//! let plant = PrescribedThorax::new(&body, &k);
//! // Trim (63) for the recorded 1.30 m/s forward and 0.38 m/s climb (NED: z down).
//! let spec = TrimSpec::new(
//!     vec![Parameter::StrokeAmplitude, Parameter::MeanStroke, Parameter::PitchOffset],
//!     Vec3::new(1.30, 0.0, -0.38),
//! );
//! let y0 = PrescribedThorax::state(&Vec3::zeros(), &Vec3::new(1.0, 0.0, -0.3));
//! let t = trim_prescribed_thorax(&plant, &y0, &Params::zeros(), &spec)?;
//! assert!(t.residual < spec.tolerance);
//! assert!((t.mean_velocity - Vec3::new(1.30, 0.0, -0.38)).norm() < 1e-8);
//! let trimmed = apply(&k, &t.params)?; // the trim as a kinematics file
//! assert!(trimmed.to_toml_string().contains("frequency_hz"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod abdomen;
pub mod environment;
pub mod error;
pub mod estimation;
pub mod flight;
pub mod lqr;
pub mod manoeuvre;
pub mod params;
pub mod plant;
pub mod sensitivity;
pub mod steady;
pub mod study;
pub mod trim;
pub mod update;

pub use abdomen::{
    AbdomenFeedback, AbdomenFeedbackReport, AbdomenFeedbackWings, abdomen_feedback_comparison,
};
pub use danaus_dynamics::{ComputedTorque, JointGains};
pub use environment::{EnvironmentOptions, Step, WingbeatEnvironments};
pub use error::{ControlError, Result};
pub use estimation::{
    BlendedPlantOn, EstimationOptions, EstimatorDesign, Feedback, FilterOptions, PlantSource,
    SensorOptions, SmoothFlight, delayed_closed_loop, fly_loop, fly_smooth,
};
pub use flight::{
    ClosedLoopReport, Controller, MonteCarlo, SuccessTolerances, WindSensing, WingbeatLog, fly,
    monte_carlo,
};
pub use flight::{FlightObserver, FlightSample, Flown, PlantOn, fly_plant};
pub use lqr::{FLY_CONTROLS, Linearisation, Lqr, linearise, lqr};
pub use manoeuvre::{
    Leg, LegSummary, OuterLoop, Scheduled, TrackRecord, Tracked, TrimFamily, TrimGrid, fly_profile,
};
pub use params::{Bounds, Modulated, NP, Parameter, Params, apply};
pub use plant::{FullPlant, JointMeans};
pub use plant::{Plant, PrescribedThorax, PrescribedWings};
pub use sensitivity::{
    PowerSensitivity, aerodynamic_power, power_augmented_len, power_sensitivities,
};
pub use sensitivity::{Sensitivity, Variational, flow, sensitivities, sensitivities_with};
pub use steady::{PowerPoint, SPECIES_FREQUENCIES_HZ, SteadyFlight, hover, power_curve};
pub use study::{
    AbdomenCase, AbdomenStudy, WingbeatMean, closed_loop_abdomen_study, wingbeat_mean,
};
pub use trim::{
    AnyTrim, Cost, KKT_TOLERANCE, Optimality, trim_full, trim_prescribed_thorax,
    trim_prescribed_wings, trim_with_cost,
};
pub use trim::{Trim, TrimReport, TrimSpec, trim};
pub use update::{
    BlendSensitivity, Blended, BlendedLinearisation, BlendedPlant, Schedule, SmoothController,
    UpdateMode, UpdateOptions, blended_flow, blended_sensitivities, linearise_blended, lqr_blended,
};
