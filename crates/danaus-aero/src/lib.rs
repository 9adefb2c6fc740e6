//! # danaus-aero
//!
//! Quasi-steady blade-element aerodynamics of a flapping wing (paper section III), without
//! the fast-flapping assumption: every chord sees the thorax's translation and rotation,
//! the wing's rotation and a uniform wind.
//!
//! - [`velocity`]: chord velocity relative to the wind `U(r)` and its rate `U_dot(r)`,
//!   eqs. (18), (21) (erratum 6); angle of attack, eqs. (19)-(22); `||U|| alpha_dot`,
//!   eq. (34); the rotational-force sign, eq. (36).
//! - [`coefficients`]: `C_L(alpha)`, `C_D(alpha)` behind [`ForceCoefficients`]:
//!   Sane-Dickinson (default), Berman-Wang, tabulated.
//! - [`quadrature`]: Gauss-Legendre nodes and weights, the spanwise [`BladeElements`].
//! - [`options`]: [`AeroOptions`] (serde, for the scenario TOML).
//! - [`state`]: inputs [`ThoraxState`], [`WingState`]; outputs [`WingLoad`],
//!   [`SpanwiseDistribution`].
//! - [`model`]: [`QuasiSteadyModel`]: lift (23)-(24), drag (25)-(26), their moments (27),
//!   (32), rotational force (33)-(38), optional added mass and rotational drag.
//!
//! ```
//! use danaus_aero::{AeroOptions, BladeElements, QuasiSteadyModel, ThoraxState, WingState};
//! use danaus_lie::{Mat3, Vec3, WingSide};
//!
//! // An elliptic wing of span 6 cm and root chord 3 cm, 16 nodes.
//! let (l, c0) = (0.06, 0.03);
//! let elements = BladeElements::from_chord(l, 16, |r| c0 * (1.0 - (r / l).powi(2)).sqrt()).unwrap();
//! let model = QuasiSteadyModel::from_elements(elements, 1.225, AeroOptions::default()).unwrap();
//! // Thorax flying forward at 1 m/s, right wing flat, flapping down at 20 rad/s.
//! let thorax = ThoraxState { velocity: Vec3::new(1.0, 0.0, 0.0), ..ThoraxState::at_rest() };
//! let wing = WingState {
//!     side: WingSide::Right,
//!     root: Vec3::new(0.0, 0.005, 0.0),
//!     attitude: Mat3::identity(),
//!     angular_velocity: Vec3::new(20.0, 0.0, 0.0),
//!     angular_acceleration: Vec3::zeros(),
//! };
//! let load = model.wing_load(&thorax, &wing, &Vec3::zeros());
//! assert!(load.force.z < 0.0); // lift points dorsally (-e3) on a downstroke
//! assert!((load.force - (load.lift + load.drag + load.rotational)).norm() < 1e-15);
//! ```

pub mod coefficients;
pub mod model;
pub mod options;
pub mod quadrature;
pub mod state;
pub mod velocity;

mod error;

pub use coefficients::{BermanWang, CoefficientModel, ForceCoefficients, SaneDickinson, Tabulated};
pub use error::AeroError;
pub use model::QuasiSteadyModel;
pub use options::{AeroOptions, DEFAULT_NODES, VelocityModel};
pub use quadrature::{BladeElement, BladeElements, gauss_legendre};
pub use state::{ElementLoad, SpanwiseDistribution, ThoraxState, WingLoad, WingState};
pub use velocity::{ChordVelocity, angle_of_attack, norm_u_alpha_dot};
