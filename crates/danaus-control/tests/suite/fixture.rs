//! The shared setup of the trim tests: the Monarch body and kinematics.

use danaus_dynamics::{DynamicsOptions, Multibody};
use danaus_kinematics::FlightKinematics;
use danaus_morphology::Insect;

/// The Monarch of Table 1 with the default dynamics options, and the authors' kinematics.
pub fn monarch() -> (Multibody, FlightKinematics) {
    (body(), FlightKinematics::monarch_paper())
}

/// The Monarch of Table 1 with the default dynamics options.
pub fn body() -> Multibody {
    Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap()
}
