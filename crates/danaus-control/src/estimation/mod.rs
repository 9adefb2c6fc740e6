//! Sensors, measurement delay and a per-wingbeat Kalman filter on the wingbeat map, so
//! that the loop runs on estimates, not on the true state.
//!
//! - [`sensors`]: [`SensorOptions`] (a rate gyro with noise and bias, an attitude sensor,
//!   the ground or air velocity, motion capture at its frame rate; seeded by [`Noise`]),
//!   the measurement [`Layout`].
//! - [`filter`]: [`EstimationOptions`] (sensors, [`FilterOptions`], the delay),
//!   [`EstimatorDesign`] (the filter of a trim on the blended map of
//!   [`crate::update`]) and the running [`Estimator`].
//! - [`flight`]: [`fly_loop`], the one closed-loop loop (jump or smooth updates, on the
//!   true state or on the estimates: [`Feedback`]; samples to a
//!   [`crate::FlightObserver`]), and [`fly_smooth`], its call without an observer.
//! - [`delay`]: [`delayed_closed_loop`], the delay-augmented linear closed loop whose
//!   eigenvalues are the loop's multipliers.

pub mod delay;
pub mod filter;
pub mod flight;
pub mod sensors;

pub use delay::delayed_closed_loop;
pub use filter::{
    EstimationOptions, Estimator, EstimatorDesign, FilterOptions, MAX_DELAY_WINGBEATS,
};
pub use flight::{BlendedPlantOn, Feedback, PlantSource, SmoothFlight, fly_loop, fly_smooth};
pub use sensors::{
    AttitudeSensor, Channel, Layout, MocapFrame, MotionCapture, Noise, RateGyro, SensorOptions,
    VelocityFrame, VelocitySensor,
};
